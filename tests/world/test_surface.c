/* test_surface.c — the altitude is measured to the continuous seabed surface, not to voxel tops:
 * along a 200 m line over the demo seabed (world/data/demo.yaml) sampled every 0.1 m it changes
 * by no more than the surface's slope × 0.1 m + 1 mm between samples; over a procedural seabed
 * the closed form (shoal_world_surface_closed_form) is this file's own closed-form depth within
 * its taper's bound (and the taper itself on one seamount), and the altitude is that closed form
 * − z within the world's stated bound for its grid (shoal_world_info.surface_bound_m), which is
 * at most 0.5 mm for the demo's, the bench's and the scenarios' seabeds; over a grid seabed the
 * altitude is the bilinear interpolation of the grid's nodes − z to 1e-9 m; over an obstacle its
 * top is still seen, and under an arch the seabed. The references are this file's own. */
#define _DEFAULT_SOURCE /* mkstemps */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shoal_doc.h"
#include "shoal_test.h"
#include "world/shoal_world.h"
#include "world_fixture.h"

/* The procedural closed form of shoal_world.h, written out here from its documentation:
 *   depth(x, y) = depth_m + s_x x + s_y y − Σ_bumps h e^(−r²/2σ²) − Σ_mounds h e^(−r²/2σ²)
 *                 + Σ_trenches D e^(−d²/2w²),
 * the bumps drawn by splitmix64 of bump_seed: centre uniform in the extent, height uniform in
 * [−bump_height_m, bump_height_m], σ uniform in [radius/2, 3·radius/2], in that order. No
 * Gaussian is cut off here. grad (may be NULL) gets ∇depth: for a term a·e^(−ρ²/2σ²) with ρ the
 * distance to the nearest point c of the feature, ∇ = −a·e^(−ρ²/2σ²)·(p − c)/σ².
 * beyond (may be NULL) gets Σ |a|·e^(−ρ²/2σ²) over the features with ρ > 5σ: world/surface.c
 * sums each feature whole to 5σ and scales it by a weight in [0, 1] beyond (a taper to 0 at
 * 5.5σ), so the surface is the closed form to within this. */
static double closed_form_beyond(const shoal_world_procedural *p, double x, double y,
                                 double grad[2], double *beyond) {
    double far = 0;
    double d = p->depth_m + p->slope[0] * x + p->slope[1] * y, g[2] = {p->slope[0], p->slope[1]};
    uint64_t saved = rng_s;
    rng_s = p->bump_seed;
    for (size_t k = 0; k < p->bump_count + p->nmounds + p->ntrenches; k++) {
        double px, py, qx, qy, a, s;
        if (k < p->bump_count) {
            px = qx = uniform(p->extent_m[0], p->extent_m[1]);
            py = qy = uniform(p->extent_m[2], p->extent_m[3]);
            a = -uniform(-p->bump_height_m, p->bump_height_m);
            s = p->bump_radius_m * uniform(0.5, 1.5);
        } else if (k < p->bump_count + p->nmounds) {
            const shoal_world_mound *m = &p->mounds[k - p->bump_count];
            px = qx = m->x_m, py = qy = m->y_m, a = -m->height_m, s = m->radius_m;
        } else {
            const shoal_world_trench *t = &p->trenches[k - p->bump_count - p->nmounds];
            px = t->from_m[0], py = t->from_m[1], qx = t->to_m[0], qy = t->to_m[1];
            a = t->depth_m, s = t->width_m;
        }
        const double ux = qx - px, uy = qy - py, uu = ux * ux + uy * uy;
        double t = uu > 0 ? ((x - px) * ux + (y - py) * uy) / uu : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        const double ex = x - (px + t * ux), ey = y - (py + t * uy);
        const double e = a * exp(-(ex * ex + ey * ey) / (2 * s * s));
        if (ex * ex + ey * ey > 25 * s * s) far += fabs(e);
        d += e;
        g[0] -= e * ex / (s * s);
        g[1] -= e * ey / (s * s);
    }
    rng_s = saved;
    if (grad) grad[0] = g[0], grad[1] = g[1];
    if (beyond) *beyond = far;
    return d;
}

static double closed_form(const shoal_world_procedural *p, double x, double y, double grad[2]) {
    return closed_form_beyond(p, x, y, grad, NULL);
}

/* The world file's definition (seabed and obstacles), not built. */
static void load_def(const char *path, shoal_world_def *d) {
    shoal_doc *doc = NULL;
    shoal_error err;
    char buf[512];
    shoal_status st = shoal_doc_load(path, &doc, &err);
    if (!st) st = shoal_world_def_from_node(doc, shoal_doc_root(doc), "world/data", d, &err);
    if (st) fprintf(stderr, "%s\n", shoal_error_format(&err, buf, sizeof buf));
    REQUIRE(st == SHOAL_OK, "demo.yaml reads");
    shoal_doc_free(doc);
}

int main(void) {
    rng_s = 151; /* this test's seed */
    shoal_world_def *d = malloc(sizeof *d);
    REQUIRE(d, "memory");
    load_def("world/data/demo.yaml", d);
    REQUIRE(d->seabed == SHOAL_WORLD_SEABED_PROCEDURAL, "demo.yaml: a procedural seabed");
    const size_t nobst = d->nobstacles;
    d->nobstacles = 0; /* the seabed alone: an obstacle's top is a step by right */
    shoal_world *w = build(d);
    const shoal_world_procedural *p = &d->procedural;

    /* 1. A 200 m line over the demo seabed, (−60, −99) → (60, 61) (120² + 160² = 200²), sampled
     * every 0.1 m at 30 m depth: it passes over the seamount's flank (2.6σ from its centre),
     * crosses the trench and several bumps. Between two samples 0.1 m apart,
     * |Δdepth| = |∫ ∇depth·u ds| ≤ ∫ |∇depth(s)| ds, and |∇depth(s)| ≤ max(g_a, g_b) + H·min(s,
     * 0.1 − s) with g_a, g_b its values at the two samples and H the largest curvature, so
     * |Δdepth| ≤ max(g_a, g_b)·0.1 + H·0.1²/4. The sharpest feature is the trench, H ≈ D/w² =
     * 8/36 = 0.22 m⁻¹ (the seamount 25/15² = 0.11, a bump at most 1.5/5² = 0.06): 0.55 mm, inside
     * the required 1 mm. At constant depth Δaltitude = Δdepth. Voxel tops changed by up to 1 m.
     * The altitude interpolates the bumps and the seamount on a grid (C¹, cubic in each cell), so
     * its step differs from the closed form's by 0.1 m × its gradient's error, which a cubic
     * Hermite keeps to the order of its bound (≤ 0.5 mm) over a cell of metres: ~10⁻⁵ m here. */
    {
        const double x0 = -60, y0 = -99, ux = 0.6, uy = 0.8, z = 30;
        const int n = 2000;
        double prev = 0, gprev = 0, worst = -INFINITY, wstep = 0;
        int bad = 0, nonfinite = 0;
        for (int k = 0; k <= n; k++) {
            const double s = 0.1 * k, x = x0 + ux * s, y = y0 + uy * s;
            double g[2], a;
            closed_form(p, x, y, g);
            shoal_world_altitude(w, 1, &x, &y, &z, &a, NULL);
            nonfinite += !isfinite(a);
            const double gn = hypot(g[0], g[1]);
            if (k > 0) {
                const double step = fabs(a - prev), allow = fmax(gn, gprev) * 0.1 + 1e-3;
                if (step > allow) bad++;
                if (step - allow > worst) worst = step - allow, wstep = step;
            }
            prev = a, gprev = gn;
        }
        printf("demo line: %d of %d steps beyond slope x 0.1 m + 1 mm; worst step %.4f m "
               "(%.4f m beyond)\n",
               bad, n, wstep, worst);
        CHECK(nonfinite == 0, "demo line: a seabed below every sample");
        CHECK(bad == 0, "demo line: altitude changes by at most slope x 0.1 m + 1 mm per 0.1 m");
    }

    /* 2. The closed form itself at 10⁴ random points over the demo seabed (inside the outermost
     * column centres, ±99.5 m): shoal_world_surface_closed_form = depth(x, y) to the taper's
     * bound at the point (Σ |a|·e^(−ρ²/2σ²) over the features more than 5σ away,
     * closed_form_beyond) + 1e-9 m (the sum of a few dozen terms of ≤ 85 m rounds at ~1e-13 m);
     * and altitude + z is within the world's grid bound of it. */
    {
        shoal_world_info info;
        shoal_world_get_info(w, &info);
        double worst = 0, excess = -INFINITY, bound_max = 0, gworst = 0;
        for (int k = 0; k < 10000; k++) {
            double x = uniform(-99.4, 99.4), y = uniform(-99.4, 99.4), z = uniform(0, 30), a, c,
                   far;
            shoal_world_surface_closed_form(w, 1, &x, &y, &c);
            shoal_world_altitude(w, 1, &x, &y, &z, &a, NULL);
            const double diff = fabs(c - closed_form_beyond(p, x, y, NULL, &far));
            worst = fmax(worst, diff);
            excess = fmax(excess, diff - far);
            bound_max = fmax(bound_max, far);
            gworst = fmax(gworst, fabs(a + z - c));
        }
        printf("procedural: max |closed form - test's closed form| = %.3g m (largest bound %.3g "
               "m, max beyond its bound %.3g m); max |altitude + z - closed form| = %.3g m "
               "(grid of %.3g x %.3g m, bound %.3g m)\n",
               worst, bound_max, excess, gworst, info.surface_cell_m[0], info.surface_cell_m[1],
               info.surface_bound_m);
        CHECK(excess <= 1e-9, "procedural: the closed form, within the taper");
        /* each feature moves it by at most |a|·e^(−12.5): here 25 m (the seamount) + the rest */
        CHECK(worst <= 1e-4, "procedural: within 0.1 mm of the untapered form on the demo seabed");
        CHECK(info.surface_cell_m[0] > 0, "procedural: the demo's mounds are on a grid");
        CHECK(gworst <= info.surface_bound_m + 1e-9,
              "procedural: altitude + z = the closed form within the grid's bound");
    }

    /* 2c. The grid's bound against the closed form at 10⁵ random points of each library
     * seabed, copied from its file (extent, depth, slope, bumps, seamounts), and of
     * bench/fleet_world_bench.c's: the bound (world/surface.c, "the grid") must hold at every
     * point, and be at most 0.5 mm (what the grid is built to). */
    {
        static const struct {
            const char *src;
            double ext[4], depth, slope[2];
            size_t nb;
            double bh, br;
            uint64_t seed;
            double mound[4]; /* x, y, height, radius; height 0: none */
        } lib[] = {
            {"world/data/demo.yaml", {-100, 100, -100, 100}, 60, {0.02, -0.01}, 40, 1.5, 10, 2024,
             {40, -30, 25, 15}},
            {"scenarios/starfish_survey.yaml", {-150, 650, -150, 450}, 42, {0.01, 0.006}, 60, 2.5,
             18, 11, {0}},
            {"scenarios/starfish_search.yaml", {-150, 750, -150, 550}, 55, {0.0, -0.01}, 50, 3, 25,
             77, {150, 300, 18, 30}},
            {"scenarios/starfish_rendezvous.yaml", {-600, 600, -600, 600}, 70, {0, 0}, 40, 4, 40,
             4, {0}},
            {"scenarios/reconfigure.yaml", {-100, 1000, -200, 200}, 60, {0, 0}, 20, 2, 30, 8, {0}},
            {"scenarios/large_fleet.yaml", {-300, 12500, -300, 8300}, 120, {0, 0}, 200, 6, 200, 2,
             {0}},
            {"bench/fleet_world_bench.c", {-500, 500, -500, 500}, 60, {0.005, -0.0025}, 400, 2,
             20, 1, {0}},
        };
        for (size_t L = 0; L < sizeof lib / sizeof lib[0]; L++) {
            shoal_world_def_default(d);
            /* the altitude's surface is what is checked; coarse voxels keep the build short */
            d->resolution_m = L == 5 ? 16.0 : 2.0;
            d->thickness_m = d->resolution_m;
            d->seabed = SHOAL_WORLD_SEABED_PROCEDURAL;
            shoal_world_procedural *q = &d->procedural;
            memcpy(q->extent_m, lib[L].ext, sizeof q->extent_m);
            q->depth_m = lib[L].depth;
            q->slope[0] = lib[L].slope[0], q->slope[1] = lib[L].slope[1];
            q->bump_count = lib[L].nb, q->bump_height_m = lib[L].bh;
            q->bump_radius_m = lib[L].br, q->bump_seed = lib[L].seed;
            if (lib[L].mound[2] != 0) {
                q->nmounds = 1;
                q->mounds[0] = (shoal_world_mound){.x_m = lib[L].mound[0],
                                                   .y_m = lib[L].mound[1],
                                                   .height_m = lib[L].mound[2],
                                                   .radius_m = lib[L].mound[3]};
            }
            shoal_world *wl = build(d);
            shoal_world_info info;
            shoal_world_get_info(wl, &info);
            double gworst = 0;
            for (int k = 0; k < 100000; k++) {
                double x = uniform(q->extent_m[0], q->extent_m[1]),
                       y = uniform(q->extent_m[2], q->extent_m[3]), c, g;
                shoal_world_surface_closed_form(wl, 1, &x, &y, &c);
                shoal_world_surface_depth(wl, 1, &x, &y, &g);
                gworst = fmax(gworst, fabs(g - c));
            }
            printf("%s: grid %.3g x %.3g m (%.1f MB), bound %.3g m, max |grid - closed form| at "
                   "10^5 points %.3g m\n",
                   lib[L].src, info.surface_cell_m[0], info.surface_cell_m[1],
                   info.surface_bytes / 1e6, info.surface_bound_m, gworst);
            CHECK(info.surface_cell_m[0] > 0 && info.surface_cell_m[1] > 0,
                  "library seabed: its mounds are on a grid");
            CHECK(info.surface_bound_m <= 0.5e-3, "library seabed: the grid's bound is <= 0.5 mm");
            CHECK(gworst <= info.surface_bound_m, "library seabed: the grid within its bound");
            shoal_world_destroy(wl);
        }
    }

    /* 2b. The taper on one seamount alone (h = 2 m, σ = 10 m, at the origin, a flat 50 m
     * plane): depth(ρ) = 50 − 2·e^(−ρ²/200)·w, w = 1 to ρ = 5σ = 50 m, then
     * w = 1 − t²(3 − 2t), t = (ρ² − 25σ²)/(5.25σ²), and the plane exactly from 5.5σ = 55 m, in
     * the closed form. A term of 2 m rounds at ~1e-13 m (world/surface.c's exponential):
     * 1e-12 m. The altitude (the grid) is within the world's bound of it. */
    {
        shoal_world_def_default(d);
        d->seabed = SHOAL_WORLD_SEABED_PROCEDURAL;
        shoal_world_procedural *q = &d->procedural;
        q->extent_m[0] = q->extent_m[2] = -80;
        q->extent_m[1] = q->extent_m[3] = 80;
        q->depth_m = 50;
        q->nmounds = 1;
        q->mounds[0] = (shoal_world_mound){.x_m = 0, .y_m = 0, .height_m = 2, .radius_m = 10};
        shoal_world *wm = build(d);
        shoal_world_info info;
        shoal_world_get_info(wm, &info);
        const double rho[7] = {0, 20, 49.9, 51, 52.5, 55, 70};
        for (int k = 0; k < 7; k++) {
            /* along a diagonal, so both coordinates count */
            double x = rho[k] * 0.6, y = rho[k] * 0.8, z = 10, a, c;
            shoal_world_surface_closed_form(wm, 1, &x, &y, &c);
            shoal_world_altitude(wm, 1, &x, &y, &z, &a, NULL);
            double t = (rho[k] * rho[k] - 2500.0) / 525.0;
            t = t < 0 ? 0 : t > 1 ? 1 : t;
            const double want = 50 - 2 * exp(-rho[k] * rho[k] / 200.0) * (1 - t * t * (3 - 2 * t));
            printf("taper: rho %.1f m: depth %.15f m, want %.15f, altitude + z %.15f m\n", rho[k],
                   c, want, a + z);
            if (rho[k] >= 55)
                CHECK(c == 50.0, "taper: the plane exactly from 5.5 sigma");
            else
                CHECK_ABS(c, want, 1e-12, "taper: whole to 5 sigma, smoothstep to 5.5 sigma");
            CHECK_ABS(a + z, c, info.surface_bound_m, "taper: the grid within its bound");
        }
        shoal_world_destroy(wm);
    }
    shoal_world_destroy(w);

    /* 3. A grid seabed: an ESRI grid of 17 × 13 nodes 2.5 m apart (not a multiple of the 1 m
     * voxel), random depths 40–48 m, written here. Node (row r from the top, column c) is at
     * north N0 + (12 − r)·2.5, east E0 + c·2.5 (xllcenter/yllcenter). At 10⁴ random points
     * (a voxel inside the outer nodes) altitude + z is the bilinear interpolation of the four
     * nodes around the point, to 1e-9 m. */
    {
        enum { NC = 17, NR = 13 };
        const double E0 = -20, N0 = -15, cs = 2.5;
        double node[NR][NC]; /* [north index][east index] */
        char path[] = "/tmp/shoal_test_surface_XXXXXX.asc";
        int fd = mkstemps(path, 4);
        REQUIRE(fd >= 0, "temporary file");
        FILE *f = fdopen(fd, "w");
        REQUIRE(f, "temporary file opens");
        fprintf(f, "ncols %d\nnrows %d\nxllcenter %g\nyllcenter %g\ncellsize %g\n", NC, NR, E0, N0,
                cs);
        for (int r = 0; r < NR; r++)
            for (int c = 0; c < NC; c++) node[r][c] = 40 + 0.125 * (int)uniform(0, 64);
        for (int r = NR - 1; r >= 0; r--) /* the first row is the northmost */
            for (int c = 0; c < NC; c++) fprintf(f, "%g%c", node[r][c], c + 1 < NC ? ' ' : '\n');
        fclose(f);
        shoal_world_def_default(d);
        d->seabed = SHOAL_WORLD_SEABED_GRID;
        snprintf(d->seabed_path, sizeof d->seabed_path, "%s", path);
        d->values = SHOAL_WORLD_DEPTH;
        shoal_world *wg = build(d);
        remove(path);
        double worst = 0;
        for (int k = 0; k < 10000; k++) {
            double x = uniform(N0 + 1, N0 + (NR - 1) * cs - 1),
                   y = uniform(E0 + 1, E0 + (NC - 1) * cs - 1);
            double z = uniform(0, 35), a;
            shoal_world_altitude(wg, 1, &x, &y, &z, &a, NULL);
            const double u = (x - N0) / cs, v = (y - E0) / cs;
            const int i = (int)floor(u), j = (int)floor(v);
            const double fu = u - i, fv = v - j;
            const double want = (1 - fu) * (1 - fv) * node[i][j] + (1 - fu) * fv * node[i][j + 1] +
                                fu * (1 - fv) * node[i + 1][j] + fu * fv * node[i + 1][j + 1];
            worst = fmax(worst, fabs(a - (want - z)));
        }
        printf("grid: max |altitude - (bilinear - z)| = %.3g m\n", worst);
        CHECK_ABS(worst, 0, 1e-9, "grid: altitude = bilinear interpolation of the nodes - z");
        shoal_world_destroy(wg);
    }

    /* 4. Obstacles still come from the OctoMap: the demo with its obstacles. The wreck (box
     * centred (−40, −40, 57), 6 m tall) has its top at 54 m: voxels whose centres are inside
     * start at 54.5 m, so the top face is 54 m and a vehicle at 40 m over its centre is 14 m
     * above it (the seabed there is ~61 m: 21 m). The arch (centre (0, −60, 54), 14 m tall,
     * 47–61 m, a tunnel 9 m high from its base at 61 m) has its roof at 47 m: 7 m below a
     * vehicle at 40 m; inside the tunnel at 56 m the seabed answers, the closed form − z. The ray
     * casts in OctoMap's single precision (a few 1e-6 m at 60 m): 1e-5 m. */
    {
        load_def("world/data/demo.yaml", d);
        REQUIRE(d->nobstacles == nobst, "demo.yaml again");
        shoal_world *wo = build(d);
        double x = -40, y = -40, z = 40, a;
        shoal_world_altitude(wo, 1, &x, &y, &z, &a, NULL);
        CHECK_ABS(a, 14.0, 1e-5, "over the wreck at 40 m: 14 m to its top at 54 m");
        x = 0.3, y = -60.2, z = 40;
        shoal_world_altitude(wo, 1, &x, &y, &z, &a, NULL);
        CHECK_ABS(a, 7.0, 1e-5, "over the arch at 40 m: 7 m to its roof at 47 m");
        z = 56;
        shoal_world_altitude(wo, 1, &x, &y, &z, &a, NULL);
        double far;
        shoal_world_info info;
        shoal_world_get_info(wo, &info);
        const double want = closed_form_beyond(&d->procedural, x, y, NULL, &far) - z;
        CHECK_ABS(a, want, far + info.surface_bound_m + 1e-9,
                  "in the arch's tunnel at 56 m: the seabed below, not the roof (within the "
                  "taper's and the grid's bounds)");
        shoal_world_destroy(wo);
    }

    free(d);
    return shoal_test_finish("world_surface");
}
