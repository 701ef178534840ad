/* test_seabed_covers.c — shoal_world_seabed_covers(w, x0, y0, x1, y1) says whether every point of
 * a rectangle has a seabed in its column: it must agree with shoal_world_seabed_depth at every
 * point of the rectangle. Truth by brute force: a lattice of points 1/4 of a voxel apart from
 * (x0, y0) to (x1, y1), both ends included, visits every column the rectangle touches (columns
 * are one voxel wide), so the rectangle is covered iff no lattice point gets NaN.
 *
 * Worlds: tests/data/world/nodata.asc (4 × 3 nodes 10 m apart, the node at north 25, east 5 is
 * NODATA: a hole inside the extent, as test_altitude.c uses it) at its default resolution, and a
 * flat procedural seabed over [−30, 30]² m at 1 m (only its edges bound it). Rectangles: fixed
 * ones (inside, across the hole, across an edge, off the world, inverted) and 2000 seeded random
 * ones reaching past every edge; an open-water world covers nothing.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "world_fixture.h"

/* Brute force: 1 when every lattice point of the rectangle has a seabed. */
static int covered_by_samples(const shoal_world *w, double res, double x0, double y0, double x1,
                              double y1) {
    if (!(x0 <= x1) || !(y0 <= y1)) return 0;
    const double step = 0.25 * res;
    const size_t nx = (size_t)ceil((x1 - x0) / step), ny = (size_t)ceil((y1 - y0) / step);
    for (size_t i = 0; i <= nx; i++)
        for (size_t j = 0; j <= ny; j++) {
            const double x = i == nx ? x1 : x0 + (double)i * step;
            const double y = j == ny ? y1 : y0 + (double)j * step;
            double D;
            shoal_world_seabed_depth(w, 1, &x, &y, &D);
            if (isnan(D)) return 0;
        }
    return 1;
}

static void check_world(const shoal_world *w, const char *what, double lo, double hi) {
    shoal_world_info info;
    shoal_world_get_info(w, &info);
    const double res = info.resolution_m;
    char msg[200];
    int mismatches = 0, covered = 0;
    for (int k = 0; k < 2000; k++) {
        double x0 = uniform(lo, hi), x1 = uniform(lo, hi), y0 = uniform(lo, hi),
               y1 = uniform(lo, hi);
        /* Small boxes too (a leg along one axis is a box one coordinate wide). */
        if (k % 3 == 0) x1 = x0 + uniform(0, 2 * res);
        if (k % 3 == 1) y1 = y0;
        if (x1 < x0) {
            const double t = x0;
            x0 = x1, x1 = t;
        }
        if (y1 < y0) {
            const double t = y0;
            y0 = y1, y1 = t;
        }
        const int want = covered_by_samples(w, res, x0, y0, x1, y1);
        const int got = shoal_world_seabed_covers(w, x0, y0, x1, y1);
        covered += want;
        if (got != want && mismatches++ < 5) {
            snprintf(msg, sizeof msg, "%s: covers([%g, %g] x [%g, %g]) got %d want %d", what, x0,
                     x1, y0, y1, got, want);
            CHECK(0, msg);
        }
    }
    snprintf(msg, sizeof msg, "%s: 2000 random rectangles agree with the samples (%d covered)",
             what, covered);
    CHECK(mismatches == 0, msg);
    /* Both answers occur, or the comparison would prove little. */
    snprintf(msg, sizeof msg, "%s: some rectangles covered, some not (%d of 2000)", what, covered);
    CHECK(covered > 20 && covered < 1980, msg);
}

int main(void) {
    rng_s = 19;
    shoal_world_def *d = malloc(sizeof *d);
    REQUIRE(d, "memory");

    /* The grid with a hole. Its nodes span north 0–20, east 0–30 (cells 10 m, 3 rows × 4
     * columns); the hole's columns are those of the cells touching the NODATA node. */
    shoal_world_def_default(d);
    d->seabed = SHOAL_WORLD_SEABED_GRID;
    snprintf(d->seabed_path, sizeof d->seabed_path, "tests/data/world/nodata.asc");
    d->values = SHOAL_WORLD_DEPTH;
    shoal_world *w = build(d);
    {
        /* Over data, away from the hole (north 5–10, east 20–28, as test_altitude's "over data"
         * point at north 10, east 30 is): covered; the point over the hole (north 20, east 10,
         * test_altitude's) is not, nor any box holding it. */
        double D;
        const double hx = 20, hy = 10;
        shoal_world_seabed_depth(w, 1, &hx, &hy, &D);
        CHECK(isnan(D), "nodata.asc: no seabed at north 20, east 10 (the hole)");
        CHECK(shoal_world_seabed_covers(w, 19.5, 9.5, 20.5, 10.5) == 0, "a box on the hole");
        CHECK(shoal_world_seabed_covers(w, 0, 0, 40, 40) == 0, "a box over everything");
        CHECK(shoal_world_seabed_covers(w, 20, 10, 20, 10) == 0, "the hole's point alone");
        CHECK(shoal_world_seabed_covers(w, 10, 20, 5, 28) == 0, "an inverted box is empty: 0");
        CHECK(shoal_world_seabed_covers(w, NAN, 20, 10, 28) == 0, "NaN corners: 0");
        CHECK(shoal_world_seabed_covers(w, -500, -500, -400, -400) == 0, "off the world");
    }
    check_world(w, "nodata.asc", -5, 45);
    shoal_world_destroy(w);

    /* The procedural seabed: a box inside covers, one across an edge does not. */
    procedural(d, 30, 50);
    d->thickness_m = 1.0;
    w = build(d);
    CHECK(shoal_world_seabed_covers(w, -10, -10, 10, 10) == 1, "procedural: a box inside");
    CHECK(shoal_world_seabed_covers(w, -10, -10, 10, 40) == 0, "procedural: across the east edge");
    check_world(w, "procedural", -35, 35);
    shoal_world_destroy(w);

    /* Open water: no seabed anywhere. */
    shoal_world_def_default(d);
    w = build(d);
    CHECK(shoal_world_seabed_covers(w, -10, -10, 10, 10) == 0, "open water covers nothing");
    shoal_world_destroy(w);
    free(d);
    return shoal_test_finish("world_seabed_covers");
}
