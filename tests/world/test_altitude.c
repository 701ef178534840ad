/* test_altitude.c — altitude from the top-of-seabed grid and from the OctoMap ray: a flat seabed
 * at 50 m, the two paths against each other at 10⁴ random points on a bumpy procedural seabed
 * and on a steep seamount, a world built from the .asc grid, a no-data hole, and the key-range
 * refusal. Worlds are small (≤ 120 m × 120 m at 1 m) so the test stays fast under ASan. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shoal_test.h"
#include "world/shoal_world.h"
#include "world_fixture.h"

/* Grid-only and ray-only answers at n random points over [−half, half]², depth [z0, z1]; the
 * largest |grid − ray| and |dispatched − ray|. */
static void compare_paths(const shoal_world *w, size_t n, double half, double z0, double z1,
                          double *grid_vs_ray, double *disp_vs_ray, size_t *nray) {
    double *x = calloc(n, sizeof *x), *y = calloc(n, sizeof *y), *z = calloc(n, sizeof *z);
    double *ag = malloc(n * sizeof *ag), *ar = malloc(n * sizeof *ar), *ad = malloc(n * sizeof *ad);
    unsigned char *path = malloc(n);
    REQUIRE(x && y && z && ag && ar && ad && path, "memory");
    for (size_t i = 0; i < n; i++) {
        x[i] = uniform(-half, half);
        y[i] = uniform(-half, half);
        z[i] = uniform(z0, z1);
    }
    shoal_world_altitude_grid(w, n, x, y, z, ag);
    shoal_world_altitude_ray(w, n, x, y, z, ar);
    shoal_world_altitude(w, n, x, y, z, ad, path);
    *grid_vs_ray = *disp_vs_ray = 0;
    *nray = 0;
    for (size_t i = 0; i < n; i++) {
        *grid_vs_ray = fmax(*grid_vs_ray, fabs(ag[i] - ar[i]));
        *disp_vs_ray = fmax(*disp_vs_ray, fabs(ad[i] - ar[i]));
        *nray += path[i] == SHOAL_WORLD_PATH_RAY;
    }
    free(x), free(y), free(z), free(ag), free(ar), free(ad), free(path);
}

int main(void) {
    rng_s = 12345; /* this test's seed */
    shoal_world_def *d = malloc(sizeof *d);
    REQUIRE(d, "memory");
    shoal_error err;
    char buf[1024];

    /* 1. Flat seabed at 50 m, 1 m voxels. A voxel is seabed when its centre is at or below 50 m,
     * so the top face is at exactly 50 m and a vehicle at 30 m is 20 m above it. The requirement:
     * 20 m within one cell (1 m), from both voxel paths; the altitude itself is measured to
     * the surface, 50 − z exactly, at 20 m and at 2 m alike (the margin no longer matters). */
    {
        procedural(d, 40, 50);
        shoal_world *w = build(d);
        double x[3] = {0.3, -12.7, 25.1}, y[3] = {0.0, 17.2, -30.4}, z[3] = {30, 30, 48};
        double ag[3], ar[3], ad[3];
        unsigned char path[3];
        shoal_world_altitude_grid(w, 3, x, y, z, ag);
        shoal_world_altitude_ray(w, 3, x, y, z, ar);
        shoal_world_altitude(w, 3, x, y, z, ad, path);
        for (int i = 0; i < 2; i++) {
            CHECK_ABS(ag[i], 20.0, 1.0, "flat 50 m, depth 30 m: grid altitude");
            CHECK_ABS(ar[i], 20.0, 1.0, "flat 50 m, depth 30 m: ray altitude");
            CHECK_ABS(ad[i], 20.0, 0, "flat 50 m, depth 30 m: altitude");
            CHECK(path[i] == SHOAL_WORLD_PATH_SURFACE, "20 m up: the surface answers");
        }
        CHECK_ABS(ad[2], 2.0, 0, "flat 50 m, depth 48 m: altitude");
        CHECK(path[2] == SHOAL_WORLD_PATH_SURFACE, "2 m up: the surface answers");
        /* Off the seabed there is nothing below. */
        double xo = 80, yo = 0, zo = 10, ao;
        unsigned char po;
        shoal_world_altitude(w, 1, &xo, &yo, &zo, &ao, &po);
        CHECK(isinf(ao) && ao > 0 && po == SHOAL_WORLD_PATH_OUTSIDE, "off the map: +inf");
        shoal_world_info info;
        shoal_world_get_info(w, &info);
        /* 80 × 80 columns, the seabed filled 2 m (thickness) from 50 to 52 m. */
        CHECK(info.grid_nx == 80 && info.grid_ny == 80, "flat: 80 x 80 columns");
        CHECK_ABS(info.min_m[2], 50.0, 0, "flat: shallowest occupied face at 50 m");
        CHECK_ABS(info.max_m[2], 52.0, 0, "flat: 2 m thick");
        CHECK(info.columns_overhang == 0, "flat: no overhang");
        shoal_world_destroy(w);
    }

    /* 2. Bumpy seabed: 40 m, a slope of 0.05 and 0.02, 30 seeded bumps of up to ±2 m with σ in
     * [4, 12] m. The steepest bump flank is h/σ·e^(−1/2) = 2/4·0.61 = 0.30, so neighbouring
     * columns differ by at most one voxel and no column should need the ray for steepness. The
     * surface lies within 40 ± (2·2 + 0.05·60 + 0.02·60) ≈ 40 ± 8 m, so points at 5–28 m are in
     * the water. The requirement: grid and ray agree to one cell (1 m) at 10⁴ random points. */
    {
        procedural(d, 60, 40);
        d->procedural.slope[0] = 0.05;
        d->procedural.slope[1] = 0.02;
        d->procedural.bump_count = 30;
        d->procedural.bump_height_m = 2;
        d->procedural.bump_radius_m = 8;
        d->procedural.bump_seed = 7;
        shoal_world *w = build(d);
        double gvr, dvr;
        size_t nray;
        compare_paths(w, 10000, 55, 5, 28, &gvr, &dvr, &nray);
        printf("bumpy: max |grid - ray| = %.3f m, max |altitude - ray| = %.3f m, %zu of 10000 by "
               "ray\n",
               gvr, dvr, nray);
        CHECK_ABS(gvr, 0, 1.0 + 1e-9, "bumpy: grid and ray agree to one cell");
        CHECK_ABS(dvr, 0, 1.0 + 1e-9, "bumpy: altitude and ray agree to one cell");
        /* The same seed builds the same seabed; another seed another one. */
        double x = 10, y = -20, z = 10, a1, a2, a3;
        shoal_world_altitude_ray(w, 1, &x, &y, &z, &a1);
        shoal_world *w2 = build(d);
        shoal_world_altitude_ray(w2, 1, &x, &y, &z, &a2);
        CHECK(a1 == a2, "bumpy: same seed, same seabed");
        shoal_world_destroy(w2);
        d->procedural.bump_seed = 8;
        w2 = build(d);
        double diff = 0;
        for (int k = 0; k < 50; k++) {
            double xx = -50 + 2 * k, yy = 0;
            shoal_world_altitude_ray(w, 1, &xx, &yy, &z, &a1);
            shoal_world_altitude_ray(w2, 1, &xx, &yy, &z, &a3);
            diff = fmax(diff, fabs(a1 - a3));
        }
        CHECK(diff >= 1.0, "bumpy: another seed moves the bumps");
        shoal_world_destroy(w2);
        shoal_world_destroy(w);
    }

    /* 3. A steep seamount (σ 6 m, 20 m high: flanks up to G = 20/6·0.61 = 2.0) where the
     * bilinear voxel grid is wrong by more than a cell. The altitude is measured to the surface
     * itself: the ray's voxel top is the surface at the column centre rounded to a face (≤ res/2
     * off), and the point is within res/√2 of that centre, so they differ by at most
     * 0.5 + 2.0·0.71 = 1.93 m. */
    {
        procedural(d, 40, 45);
        d->procedural.nmounds = 1;
        d->procedural.mounds[0] = (shoal_world_mound){0, 0, 20, 6};
        shoal_world *w = build(d);
        double gvr, dvr;
        size_t nray;
        compare_paths(w, 10000, 35, 1, 24, &gvr, &dvr, &nray);
        printf("seamount: max |grid - ray| = %.3f m, max |altitude - ray| = %.3f m, %zu of 10000 "
               "by ray\n",
               gvr, dvr, nray);
        CHECK(gvr > 1.0, "seamount: the grid alone is off by more than a cell somewhere");
        CHECK_ABS(dvr, 0, 0.5 + (20.0 / 6.0) * exp(-0.5) * sqrt(0.5),
                  "seamount: altitude and ray agree to half a cell + G·res/√2");
        /* Hand check at the summit: 45 − 20 = 25 m deep, a vehicle at 15 m is 10 m above. */
        double x = 0.5, y = 0.5, z = 15, a;
        shoal_world_altitude(w, 1, &x, &y, &z, &a, NULL);
        CHECK_ABS(a, 10.0, 1.0, "seamount summit: altitude");
        shoal_world_destroy(w);
    }

    /* 4. A world from small.asc (tests/data/world) at 0.5 m. Each column's top is its centre's
     * depth rounded to a voxel face (error ≤ res/2 = 0.25 m); interpolating between column
     * centres within res·√2/2 = 0.35 m of the point adds at most the grid's steepest gradient
     * times that (|∇d| ≤ √(0.5² + 0.3²) = 0.58 → 0.21 m): 0.46 m, within one cell (0.5 m). */
    {
        shoal_world_def_default(d);
        d->resolution_m = 0.5;
        d->seabed = SHOAL_WORLD_SEABED_GRID;
        snprintf(d->seabed_path, sizeof d->seabed_path, "tests/data/world/small.asc");
        d->values = SHOAL_WORLD_DEPTH;
        shoal_world *w = build(d);
        const struct {
            double x, y, d;
        } pts[] = {{15, 15, 46},
                   {15, 25, 47},
                   {20, 10, 42.75},
                   {17.5, 27.5, 45.8125},
                   {10, 20, 48.5}};
        for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
            double z = 10, a;
            shoal_world_altitude(w, 1, &pts[i].x, &pts[i].y, &z, &a, NULL);
            char what[96];
            snprintf(what, sizeof what, "small.asc world: depth at (%g, %g)", pts[i].x, pts[i].y);
            CHECK_ABS(a + z, pts[i].d, 0.5, what);
        }
        shoal_world_destroy(w);
        /* A malformed grid gives the loader's message and no world. */
        snprintf(d->seabed_path, sizeof d->seabed_path, "tests/data/world/short_row.asc");
        shoal_world *none = NULL;
        shoal_status st = shoal_world_create(d, &none, &err);
        shoal_error_format(&err, buf, sizeof buf);
        CHECK(st == SHOAL_ERR_PARSE && none == NULL, "short_row.asc: no world");
        CHECK(strstr(buf, "short_row.asc:7: row 2 has 3 values") != NULL, buf);
    }

    /* 5. No data: nodata.asc's node (north 25, east 5) is a hole; the columns of the cell
     * touching it hold no seabed, so a vehicle over it has nothing below (+inf), while one over
     * data does. */
    {
        shoal_world_def_default(d);
        d->seabed = SHOAL_WORLD_SEABED_GRID;
        snprintf(d->seabed_path, sizeof d->seabed_path, "tests/data/world/nodata.asc");
        d->values = SHOAL_WORLD_DEPTH;
        shoal_world *w = build(d);
        double x[2] = {20, 10}, y[2] = {10, 30}, z[2] = {10, 10}, a[2];
        shoal_world_altitude(w, 2, x, y, z, a, NULL);
        CHECK(isinf(a[0]), "nodata: over the hole nothing below");
        CHECK_ABS(a[1], 20.0, 1.0, "nodata: over data 30 m − 10 m");
        shoal_world_destroy(w);
    }

    /* 6. The key range: ±32768 cells. A seabed reaching 40 km north at 1 m is refused with a
     * clear message; at 2 m (±65.5 km) the same seabed builds. */
    {
        procedural(d, 5, 20);
        d->procedural.extent_m[0] = 39990;
        d->procedural.extent_m[1] = 40000;
        shoal_world *w = NULL;
        shoal_status st = shoal_world_create(d, &w, &err);
        shoal_error_format(&err, buf, sizeof buf);
        CHECK(st == SHOAL_ERR_RANGE && w == NULL, "40 km at 1 m: refused");
        CHECK(strstr(buf, "beyond OctoMap's key range of ±32768 cells × 1 m") != NULL, buf);
        d->resolution_m = 2;
        w = build(d);
        double x = 39995, y = 0, z = 10, a;
        shoal_world_altitude(w, 1, &x, &y, &z, &a, NULL);
        CHECK_ABS(a, 10.0, 2.0, "40 km at 2 m: builds, altitude 20 − 10 m");
        shoal_world_destroy(w);
    }

    free(d);
    return shoal_test_finish("world_altitude");
}
