/* test_current.c — the earth-frame current at SoA points: uniform, depth-layered (piecewise
 * linear in depth, constant beyond the end layers) and a 2-D grid from a file
 * (tests/data/world/current.txt), with the values worked by hand; bad definitions refused. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "shoal_test.h"
#include "world/shoal_world.h"

/* The layered profile as a scan for the interval, then the interpolation (current.c's way for
 * any number of layers, the file's head): the reference the faster path for few layers must
 * match bit for bit. */
static void layered_scan(size_t nl, const double *zd, const double *lv, double z, double o[3]) {
    size_t k = 0;
    while (k + 2 < nl && z > zd[k + 1]) k++;
    double f = 0.0;
    size_t k1 = k;
    if (nl > 1) {
        k1 = k + 1;
        f = (z - zd[k]) / (zd[k1] - zd[k]);
        f = f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
    }
    for (int c = 0; c < 3; c++) o[c] = lv[3 * k + c] + f * (lv[3 * k1 + c] - lv[3 * k + c]);
}

static double unit(uint64_t *s) { /* splitmix64 in [0, 1) */
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

int main(void) {
    shoal_error err;
    char buf[1024];
    shoal_world_current *c = NULL;
    double vn[6], ve[6], vd[6];

    /* Still water: no current object. */
    {
        double x[2] = {0, 1}, y[2] = {0, 2}, z[2] = {5, 6};
        shoal_world_current_at(NULL, 2, x, y, z, vn, ve, vd);
        CHECK(vn[0] == 0 && ve[1] == 0 && vd[1] == 0, "no current: zeros");
    }

    /* Uniform 0.5 m/s north (the drift case of tests/fleet/test_world_current.c): the same
     * everywhere. */
    {
        const double v[3] = {0.5, 0, 0};
        REQUIRE(shoal_world_current_uniform(v, &c, &err) == SHOAL_OK, "uniform");
        double x[3] = {0, 1000, -50}, y[3] = {0, 3, 7}, z[3] = {0, 30, 500};
        shoal_world_current_at(c, 3, x, y, z, vn, ve, vd);
        for (int i = 0; i < 3; i++) {
            CHECK_ABS(vn[i], 0.5, 0, "uniform: 0.5 m/s north");
            CHECK_ABS(ve[i], 0.0, 0, "uniform: no east");
            CHECK_ABS(vd[i], 0.0, 0, "uniform: no down");
        }
        shoal_world_current_free(c);
    }

    /* Layers at 0, 20, 50 m: (0.6, 0, 0), (0.2, 0.1, 0), (0, 0, 0.02) m/s.
     *   z = 10: halfway through the first interval: (0.4, 0.05, 0)
     *   z = 35: halfway through the second: (0.1, 0.05, 0.01)
     // clang-format off
     *   z = 20: exactly the second layer; z = −1 above the first: the first; z = 80: the last. */
    // clang-format on
    {
        const double depth[3] = {0, 20, 50};
        const double v[9] = {0.6, 0, 0, 0.2, 0.1, 0, 0, 0, 0.02};
        REQUIRE(shoal_world_current_layered(3, depth, v, &c, &err) == SHOAL_OK, "layered");
        double x[5] = {0}, y[5] = {0}, z[5] = {10, 35, 20, -1, 80};
        shoal_world_current_at(c, 5, x, y, z, vn, ve, vd);
        const double want[5][3] = {{0.4, 0.05, 0},
                                   {0.1, 0.05, 0.01},
                                   {0.2, 0.1, 0},
                                   {0.6, 0, 0},
                                   {0, 0, 0.02}};
        for (int i = 0; i < 5; i++) {
            char w[64];
            snprintf(w, sizeof w, "layered at %g m", z[i]);
            CHECK_ABS(vn[i], want[i][0], 1e-15, w);
            CHECK_ABS(ve[i], want[i][1], 1e-15, w);
            CHECK_ABS(vd[i], want[i][2], 1e-15, w);
        }
        shoal_world_current_free(c);
        /* One layer is a uniform profile. */
        REQUIRE(shoal_world_current_layered(1, depth, v, &c, &err) == SHOAL_OK, "one layer");
        shoal_world_current_at(c, 2, x, y, z, vn, ve, vd);
        CHECK(vn[0] == 0.6 && vn[1] == 0.6, "one layer: constant");
        shoal_world_current_free(c);
        const double bad_depth[2] = {10, 10};
        CHECK(shoal_world_current_layered(2, bad_depth, v, &c, &err) == SHOAL_ERR_RANGE &&
                  strstr(err.msg, "must increase"),
              "layer depths that do not increase: refused");
        const double bad_v[3] = {NAN, 0, 0};
        CHECK(shoal_world_current_uniform(bad_v, &c, &err) == SHOAL_ERR_RANGE, "NaN: refused");
    }

    /* One to six layers, random depths and velocities (some ±0, some equal), at random depths,
     * on each layer, one ulp either side, ±0, ±inf and NaN: the same bits as the scan. */
    {
        enum { NZ = 4096 };
        static double x[NZ], y[NZ], z[NZ], on[NZ], oe[NZ], od[NZ];
        uint64_t seed = 7;
        long bad = 0, total = 0;
        for (size_t nl = 1; nl <= 6; nl++)
            for (int trial = 0; trial < 20; trial++) {
                double zd[6], lv[18];
                double at = trial % 5 == 1 ? 0.0 : -5.0 + 10.0 * unit(&seed);
                for (size_t i = 0; i < nl; i++) {
                    zd[i] = at;
                    at += trial % 4 == 0 ? 1e-3 : 0.5 + 40.0 * unit(&seed);
                }
                for (size_t i = 0; i < 3 * nl; i++) {
                    const double r = unit(&seed);
                    lv[i] = r < 0.1 ? -0.0 : r < 0.2 ? 0.0 : r < 0.3 && i >= 3 ? lv[i - 3]
                                                                          : 2.0 * unit(&seed) - 1.0;
                }
                REQUIRE(shoal_world_current_layered(nl, zd, lv, &c, &err) == SHOAL_OK,
                        "random layers");
                for (size_t i = 0; i < NZ; i++) {
                    const double r = unit(&seed);
                    const double d = zd[(size_t)(unit(&seed) * (double)nl)];
                    x[i] = y[i] = 0.0;
                    z[i] = r < 0.4   ? zd[0] - 10.0 + (at - zd[0] + 20.0) * unit(&seed)
                           : r < 0.55 ? d
                           : r < 0.7  ? nextafter(d, INFINITY)
                           : r < 0.85 ? nextafter(d, -INFINITY)
                           : r < 0.9  ? (unit(&seed) < 0.5 ? 0.0 : -0.0)
                           : r < 0.95 ? (unit(&seed) < 0.5 ? INFINITY : -INFINITY)
                                      : NAN;
                }
                shoal_world_current_at(c, NZ, x, y, z, on, oe, od);
                for (size_t i = 0; i < NZ; i++) {
                    double want[3];
                    layered_scan(nl, zd, lv, z[i], want);
                    const double got[3] = {on[i], oe[i], od[i]};
                    total++;
                    if (memcmp(want, got, sizeof want) != 0) {
                        if (bad < 5)
                            printf("  %zu layers, z %a: got (%a, %a, %a), the scan (%a, %a, %a)\n",
                                   nl, z[i], got[0], got[1], got[2], want[0], want[1], want[2]);
                        bad++;
                    }
                }
                shoal_world_current_free(c);
            }
        printf("  layered, random: %ld of %ld points differ from the scan\n", bad, total);
        CHECK(bad == 0, "layered current: the scan's bits at every point");
    }

    // clang-format off
    /* The grid file: x (east) 0, 100; y (north) 0, 50; u eastward, v northward:
    // clang-format on
     *   (0, 0): u 0.1 v 0.5   (100, 0): u 0.3 v 0.5   (0, 50): u 0.1 v 0.2   (100, 50): u 0.5 v 0.2
     * NED: vn = v, ve = u. At north 25, east 50 (the centre): vn = 0.35, ve = (0.1+0.3+0.1+0.5)/4
     * = 0.25. At north 0, east 25: vn 0.5, ve 0.15. Outside it clamps: north 80, east 200 is the
     * (100, 50) node: vn 0.2, ve 0.5. */
    {
        REQUIRE(shoal_world_current_load_grid("tests/data/world/current.txt", &c, &err) == SHOAL_OK,
                shoal_error_format(&err, buf, sizeof buf));
        double x[4] = {25, 0, 80, 50}, y[4] = {50, 25, 200, 0}, z[4] = {10, 10, 10, 10};
        shoal_world_current_at(c, 4, x, y, z, vn, ve, vd);
        CHECK_ABS(vn[0], 0.35, 1e-15, "grid centre: north");
        CHECK_ABS(ve[0], 0.25, 1e-15, "grid centre: east");
        CHECK_ABS(vn[1], 0.5, 1e-15, "grid south edge: north");
        CHECK_ABS(ve[1], 0.15, 1e-15, "grid south edge: east");
        CHECK_ABS(vn[2], 0.2, 1e-15, "grid, clamped outside: north");
        CHECK_ABS(ve[2], 0.5, 1e-15, "grid, clamped outside: east");
        CHECK_ABS(vn[3], 0.2, 1e-15, "grid north-west node: north");
        CHECK_ABS(ve[3], 0.1, 1e-15, "grid north-west node: east");
        CHECK(vd[0] == 0 && vd[3] == 0, "grid: no vertical current");
        shoal_world_current_free(c);
        /* A bathymetry file has one value column too few. */
        shoal_status st = shoal_world_current_load_grid("tests/data/world/small.xyz", &c, &err);
        shoal_error_format(&err, buf, sizeof buf);
        CHECK(st == SHOAL_ERR_PARSE &&
                  strstr(buf, "small.xyz:3: expected 4 numbers (x y u v) on a line, got 3"),
              buf);
    }
    return shoal_test_finish("world_current");
}
