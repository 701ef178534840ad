/* test_collide_reject.c — the collision's column map (world_internal.h, shoal_world_clear_at:
 * "nothing occupied at or above this voxel of this column") against the OctoMap search it
 * spares. It must be exact both ways:
 *   - safe: where the map says clear, the tree's search finds nothing (else a hull point in an
 *     obstacle would be missed);
 *   - tight: per column, the map is the column's own highest occupied voxel, found here by
 *     walking the column down through the tree: a point in that voxel (its centre, and just
 *     below its top face) is not called clear, a point exactly on its top face or in the voxel
 *     above is. A map one voxel too low fails the first, one too high or coarser than a column
 *     (a maximum over neighbouring columns) the second.
 * Worlds: arch_world.yaml (a flat seabed, an arch whose roof overhangs its tunnel, a sphere),
 * the demo world (bumps, a seamount, a trench, a wreck, an arch), a procedural seabed with a
 * box and an arch at 0.3 m (1/res not exact in binary, so the voxel index is OctoMap's own
 * floor(x·(1/res)), not x/res), and the arch world written as a .bt and read back (pruned
 * leaves spanning several columns, no seabed to say what is ground). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "shoal_test.h"
#include "world/world_internal.h"
#include "world_fixture.h"

#define DATA "tests/data/world/"

static shoal_world *load(const char *path) {
    shoal_world *w = NULL;
    shoal_error err;
    char buf[1024];
    shoal_status st = shoal_world_load(path, &w, &err);
    if (st) fprintf(stderr, "%s: %s\n", path, shoal_error_format(&err, buf, sizeof buf));
    REQUIRE(st == SHOAL_OK && w, "the world loads");
    return w;
}

/* The tree itself: is NED (x, y, z) in an occupied voxel (the search the map spares). */
static int tree_occupied(const shoal_world *w, double x, double y, double z) {
    return shoal_world_octree_occupied(w->tree, y, x, -z);
}

typedef struct tally {
    long points, cleared, occupied, unsafe;
    long columns, filled, tight_below, tight_above, printed;
} tally;

/* Random points over the occupied box grown by 3 m (and off it): clear ⇒ the tree finds
 * nothing. Half the points are put on voxel faces or a rounding step beside one, where an
 * index computed differently from OctoMap's would pick the neighbour. */
static void random_points(const shoal_world *w, long n, tally *t) {
    const double r = w->res_m;
    for (long k = 0; k < n; k++) {
        double p[3];
        for (int a = 0; a < 3; a++) {
            p[a] = uniform(w->min_m[a] - 3.0, w->max_m[a] + 3.0);
            if (k & 1) {
                const double face = floor(p[a] / r) * r;
                const int s = (int)uniform(0, 3);
                p[a] = s == 0   ? face
                       : s == 1 ? nextafter(face, -INFINITY)
                                : nextafter(face, INFINITY);
            }
        }
        const int clear = shoal_world_clear_at(w, p[0], p[1], p[2]);
        const int occ = tree_occupied(w, p[0], p[1], p[2]);
        t->points++;
        t->cleared += clear;
        t->occupied += occ;
        if (clear && occ) {
            if (t->unsafe < 5)
                fprintf(stderr, "  map says clear, tree says occupied at (%.17g, %.17g, %.17g)\n",
                        p[0], p[1], p[2]);
            t->unsafe++;
        }
    }
}

/* Every column of the grid: its highest occupied voxel by walking down through the tree, then
 * the map just below and just above that voxel's top face. */
static void columns(const shoal_world *w, tally *t) {
    const double r = w->res_m;
    /* the tree's Z index k of voxel [k·r, (k+1)·r) holding depth z is floor(−z/r) */
    const long khi = (long)floor(-w->min_m[2] / r + 0.5) - 1,
               klo = (long)floor(-w->max_m[2] / r + 0.5);
    for (size_t a = 0; a < w->gnx; a++)
        for (size_t b = 0; b < w->gny; b++) {
            /* the column's centre, north x and east y */
            const double x = ((double)w->j0 + (double)a + 0.5) * r;
            const double y = ((double)w->i0 + (double)b + 0.5) * r;
            long top = klo - 1;
            for (long k = khi; k >= klo; k--)
                if (tree_occupied(w, x, y, -((double)k + 0.5) * r)) {
                    top = k;
                    break;
                }
            t->columns++;
            const double above = -((double)top + 1.5) * r; /* the voxel above's centre, depth */
            if (top < klo) { /* nothing in the column: clear at any depth */
                t->tight_above += shoal_world_clear_at(w, x, y, -((double)khi + 0.5) * r) &&
                                  shoal_world_clear_at(w, x, y, -((double)klo + 0.5) * r);
                continue;
            }
            t->filled++;
            /* Near the top face, every point is in voxel top (occupied) or top + 1 (free), which
             * one by OctoMap's own rounding (at 0.3 m the face itself may fall either way), and
             * there the map must agree with the tree both ways: clear exactly where free. */
            const double face = -((double)top + 1.0) * r; /* depth of its top face */
            const double pz[5] = {-((double)top + 0.5) * r, nextafter(face, INFINITY), face,
                                  nextafter(face, -INFINITY), above};
            int ok_below = 1, ok_above = 1;
            for (int k = 0; k < 5; k++) {
                const int occ = tree_occupied(w, x, y, pz[k]);
                const int clear = shoal_world_clear_at(w, x, y, pz[k]);
                REQUIRE(k > 0 || occ, "the walk found the column's highest occupied voxel");
                REQUIRE(k < 4 || !occ, "the voxel above the column's highest is free");
                if (occ && clear) ok_below = 0;
                if (!occ && !clear) ok_above = 0;
            }
            if ((!ok_below || !ok_above) && t->printed++ < 3)
                fprintf(stderr, "  column (%zu, %zu), top voxel k = %ld: %s\n", a, b, top,
                        !ok_below ? "an occupied point is called clear"
                                  : "a free point above it is not called clear");
            t->tight_below += ok_below;
            t->tight_above += ok_above;
        }
}

static void check_world(const char *name, const shoal_world *w, long npoints) {
    tally t;
    memset(&t, 0, sizeof t);
    random_points(w, npoints, &t);
    columns(w, &t);
    printf("%s: %zu x %zu columns (%ld with voxels), map %zu bytes; %ld random points, %ld "
           "cleared by the map, %ld occupied\n",
           name, w->gnx, w->gny, t.filled, w->gnx * w->gny * sizeof *w->occ_top_k, t.points,
           t.cleared, t.occupied);
    char what[256];
    snprintf(what, sizeof what, "%s: no point the map clears is occupied", name);
    CHECK_ABS((double)t.unsafe, 0, 0, what);
    /* not vacuous: the map clears most of the water and the points reach into the voxels */
    snprintf(what, sizeof what, "%s: the map clears points and the tree holds some", name);
    CHECK(t.cleared > t.points / 4 && t.occupied > t.points / 100, what);
    snprintf(what, sizeof what, "%s: every column's top voxel is not cleared", name);
    CHECK_ABS((double)t.tight_below, (double)t.filled, 0, what);
    snprintf(what, sizeof what, "%s: every column is cleared on its top face and above", name);
    CHECK_ABS((double)t.tight_above, (double)t.columns, 0, what);
}

int main(void) {
    rng_s = 1906; /* this test's seed */
    shoal_world *arch = load(DATA "arch_world.yaml");
    check_world("arch_world", arch, 200000);

    shoal_world *demo = load("world/data/demo.yaml");
    check_world("demo", demo, 200000);
    /* its bytes, as world/README.md states them: 2 per column of the grid */
    shoal_world_info info;
    shoal_world_get_info(demo, &info);
    CHECK_ABS((double)info.reject_bytes, 2.0 * (double)(info.grid_nx * info.grid_ny), 0,
              "demo: the map's bytes are 2 per column");
    printf("demo: reject map %zu bytes (%zu x %zu columns)\n", info.reject_bytes, info.grid_nx,
           info.grid_ny);

    /* 0.3 m voxels: a box on a sloping seabed and an arch, yawed, so overhangs cut across
     * columns at every fraction of a voxel */
    shoal_world_def *d = malloc(sizeof *d);
    REQUIRE(d, "memory");
    procedural(d, 6.0, 10.0);
    d->resolution_m = 0.3;
    d->thickness_m = 0.6;
    d->procedural.slope[0] = 0.05;
    d->procedural.slope[1] = -0.03;
    d->nobstacles = 2;
    d->obstacles[0] = (shoal_world_obstacle){.shape = SHOAL_WORLD_BOX,
                                             .center_m = {2, -2, 9},
                                             .size_m = {2, 1.5, 1.2},
                                             .yaw_rad = 0.3};
    d->obstacles[1] = (shoal_world_obstacle){.shape = SHOAL_WORLD_ARCH,
                                             .center_m = {-2, 2, 8},
                                             .size_m = {4, 3, 3},
                                             .hole_m = {1.5, 2},
                                             .yaw_rad = 0.7};
    shoal_world *fine = build(d);
    check_world("0.3 m seabed", fine, 200000);

    /* the arch world as a .bt, read back */
    char dir[] = "/tmp/shoal_test_reject_XXXXXX", bt[256];
    REQUIRE(mkdtemp(dir), "temporary directory");
    snprintf(bt, sizeof bt, "%s/arch.bt", dir);
    shoal_error err;
    REQUIRE(shoal_world_save_bt(arch, bt, &err) == SHOAL_OK, "the .bt is written");
    shoal_world_def_default(d);
    d->seabed = SHOAL_WORLD_SEABED_OCTOMAP;
    d->resolution_m = 0;
    snprintf(d->seabed_path, sizeof d->seabed_path, "%s", bt);
    shoal_world *fromfile = build(d);
    check_world("arch_world.bt", fromfile, 200000);
    unlink(bt);
    rmdir(dir);

    shoal_world_destroy(fromfile);
    shoal_world_destroy(fine);
    shoal_world_destroy(demo);
    shoal_world_destroy(arch);
    free(d);
    return shoal_test_finish("test_collide_reject");
}
