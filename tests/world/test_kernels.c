/* test_kernels.c — the query kernels (world_internal.h, SHOAL_WORLD_DISPATCH) built for the
 * baseline and for AVX2 give the same bits: altitude (values and paths), the surface's depth and
 * the collision (hits and contacts) at random points, with random attitudes and hulls, over the
 * demo world (a procedural seabed with a trench, a wreck and an arch), a steep procedural seabed
 * without trenches and a bathymetry grid. Points reach off the seabed's extent, into the
 * ground and onto NaN. On a CPU without AVX2 there is one build, and the test says so. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shoal_test.h"
#include "world/world_internal.h"
#include "world_fixture.h"

enum { N = 20000 };

/* Same bits (NaN = NaN). */
static int same(double a, double b) {
    return memcmp(&a, &b, sizeof a) == 0 || (isnan(a) && isnan(b));
}

typedef struct answers {
    double alt[N], depth[N], cx[N], cy[N], cz[N];
    unsigned char path[N], hit[N];
} answers;

static double x[N], y[N], z[N], qw[N], qx[N], qy[N], qz[N];
static double nose[N], tail[N], rad[N], finx[N], fint[N];

static void ask(shoal_world *w, int avx2, answers *a) {
    w->avx2 = avx2;
    w->surf.avx2 = avx2;
    shoal_world_altitude(w, N, x, y, z, a->alt, a->path);
    shoal_world_surface_depth(w, N, x, y, a->depth);
    const shoal_world_hull hull = {nose, tail, rad, finx, fint, 3};
    shoal_world_collide(w, &hull, N, x, y, z, qw, qx, qy, qz, a->hit, a->cx, a->cy, a->cz);
}

static void check_world(const char *name, shoal_world *w) {
    /* points over the occupied box grown by 20 m, from 10 m above its top to 3 m into it; one in
     * 64 NaN in one coordinate; hulls of 1-4 m, every 8th lane with the same hull as the last */
    for (size_t i = 0; i < N; i++) {
        x[i] = uniform(w->min_m[0] - 20.0, w->max_m[0] + 20.0);
        y[i] = uniform(w->min_m[1] - 20.0, w->max_m[1] + 20.0);
        z[i] = uniform(w->min_m[2] - 10.0, w->max_m[2] + 3.0);
        if (i % 64 == 5) (i % 3 == 0 ? x : i % 3 == 1 ? y : z)[i] = NAN;
        double q[4], nn = 0;
        for (int k = 0; k < 4; k++) q[k] = uniform(-1, 1), nn += q[k] * q[k];
        qw[i] = q[0] / sqrt(nn), qx[i] = q[1] / sqrt(nn), qy[i] = q[2] / sqrt(nn),
        qz[i] = q[3] / sqrt(nn);
        if (i % 8 && i > 0) {
            nose[i] = nose[i - 1], tail[i] = tail[i - 1], rad[i] = rad[i - 1];
            finx[i] = finx[i - 1], fint[i] = fint[i - 1];
        } else {
            nose[i] = uniform(0.5, 2.0), tail[i] = -uniform(0.5, 2.0), rad[i] = uniform(0.1, 0.4);
            finx[i] = tail[i] + 0.2, fint[i] = i % 16 ? uniform(0.2, 0.5) : 0.0;
        }
    }
    static answers base, wide;
    const int had = w->avx2;
    ask(w, 0, &base);
    ask(w, 1, &wide);
    w->avx2 = w->surf.avx2 = had;
    long diff = 0, hits = 0, ray = 0;
    for (size_t i = 0; i < N; i++) {
        const int ok = same(base.alt[i], wide.alt[i]) && base.path[i] == wide.path[i] &&
                       same(base.depth[i], wide.depth[i]) && base.hit[i] == wide.hit[i] &&
                       same(base.cx[i], wide.cx[i]) && same(base.cy[i], wide.cy[i]) &&
                       same(base.cz[i], wide.cz[i]);
        if (!ok && diff < 3)
            fprintf(stderr,
                    "  %s point %zu (%.17g, %.17g, %.17g): baseline alt %.17g path %d hit %d, "
                    "AVX2 alt %.17g path %d hit %d\n",
                    name, i, x[i], y[i], z[i], base.alt[i], base.path[i], base.hit[i], wide.alt[i],
                    wide.path[i], wide.hit[i]);
        diff += !ok;
        hits += base.hit[i];
        ray += base.path[i] == SHOAL_WORLD_PATH_RAY;
    }
    printf("%s: %d points, %ld collide, %ld altitudes from the ray; %ld differ\n", name, N, hits,
           ray, diff);
    char what[200];
    snprintf(what, sizeof what, "%s: the baseline and AVX2 kernels give the same bits", name);
    CHECK_ABS((double)diff, 0, 0, what);
    snprintf(what, sizeof what, "%s: the points reach the ground", name);
    CHECK(hits > N / 50, what);
}

int main(void) {
    rng_s = 2207; /* this test's seed */
#ifdef SHOAL_WORLD_X86
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("avx2")) {
        printf(
            "test_kernels: this CPU has no AVX2: one build of the kernels, nothing to compare\n");
        return 0;
    }
#else
    printf("test_kernels: not x86-64 with GCC: one build of the kernels, nothing to compare\n");
    return 0;
#endif
    shoal_world *w = NULL;
    shoal_error err;
    REQUIRE(shoal_world_load("world/data/demo.yaml", &w, &err) == SHOAL_OK, "the demo loads");
    check_world("demo", w);
    shoal_world_destroy(w);

    shoal_world_def *d = malloc(sizeof *d);
    REQUIRE(d, "memory");
    procedural(d, 60.0, 30.0);
    d->procedural.slope[0] = 0.2;
    d->procedural.bump_count = 30;
    d->procedural.bump_height_m = 3;
    d->procedural.bump_radius_m = 5;
    d->procedural.bump_seed = 9;
    w = build(d);
    check_world("steep bumps", w);
    shoal_world_destroy(w);

    shoal_world_def_default(d);
    d->seabed = SHOAL_WORLD_SEABED_GRID;
    d->values = SHOAL_WORLD_DEPTH;
    snprintf(d->seabed_path, sizeof d->seabed_path, "tests/data/world/small.asc");
    w = build(d);
    check_world("small.asc", w);
    shoal_world_destroy(w);
    free(d);
    return shoal_test_finish("test_kernels");
}
