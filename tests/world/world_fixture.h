/* world_fixture.h — what the world tests share: a seeded generator, building a world that must
 * build, and a procedural seabed of a given size and depth. */
#ifndef SHOAL_WORLD_FIXTURE_H
#define SHOAL_WORLD_FIXTURE_H

#include <stdint.h>

#include "shoal_test.h"
#include "world/shoal_world.h"

/* The test's own generator (splitmix64); each test seeds it at the start of main. */
static uint64_t rng_s;
static inline double uniform(double lo, double hi) {
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * ((double)(z >> 11) * 0x1.0p-53);
}

static inline shoal_world *build(const shoal_world_def *d) {
    shoal_world *w = NULL;
    shoal_error err;
    char buf[1024];
    shoal_status st = shoal_world_create(d, &w, &err);
    if (st) fprintf(stderr, "build: %s\n", shoal_error_format(&err, buf, sizeof buf));
    REQUIRE(st == SHOAL_OK && w, "world builds");
    return w;
}

/* A procedural seabed over [-half, half]² m at depth_m (flat unless the caller adds features). */
static inline void procedural(shoal_world_def *d, double half_m, double depth_m) {
    shoal_world_def_default(d);
    d->seabed = SHOAL_WORLD_SEABED_PROCEDURAL;
    d->procedural.extent_m[0] = d->procedural.extent_m[2] = -half_m;
    d->procedural.extent_m[1] = d->procedural.extent_m[3] = half_m;
    d->procedural.depth_m = depth_m;
}

#endif
