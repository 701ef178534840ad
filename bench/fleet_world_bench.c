/* fleet_world_bench.c — what the world costs the fleet step ("the fleet step's
 * slowdown with world queries on vs off").
 *
 *   build/<dir>/bench/fleet_world_bench [--large] [--side-km S] [--max-n N] [--n N] [--reps R]
 *                                       [--control-every K] [--passes K]
 *   (--n N: that one fleet size only, 10⁶ too; bench/all_bench.sh uses it)
 *   (--passes K: only K steps of the first fleet on one thread with the queries every step
 *   inside the block loop, no sonar, in calls of 100: what `perf record` of the queries wants,
 *   without the other modes and the casts)
 *
 * A fleet of N StarFish survey vehicles (vehicle/starfish_ctd.yaml, LQR on every loop, guidance
 * and control every 10th step by default (10 Hz; --control-every 1 for 100 Hz), the fleet_bench
 * uniform fleet) spread evenly over a procedural seabed, cruising at 1.5 m/s on a
 * 45° heading at 50 m depth, 10 m above the seabed on average (60 m at the origin, sloping 5 m
 * north and 2.5 m east across the side, ±2 m seeded bumps of σ ≈ 20 m, one per 2500 m²:
 * altitudes ≈ 4–16 m, none near enough for a collision), in a three-layer current. The sonar
 * looks 50 m ahead; level at 50 m it stays above the shallowest voxel (≈ 53 m), so the
 * fleet-side reject (fleet_world.c) answers it without a cast — the common case of a fleet
 * cruising above the seabed's highest point. Where terrain or obstacles reach the fleet's depth
 * every ray is cast: that cost is printed after each table ("casting every sonar ray"), per
 * vehicle and pass; divide by the sonar's rate for its share of a step. For N = 10⁴ and 10⁵ and 1
  * and 2 threads it times
 *   off                   shoal_fleet_step in calls of 100 steps (the fleet alone)
 *   off, 1 step/call      shoal_fleet_step one step per call: the chunking the separate pass
 *                         needs at rate 1, without a query (it loses the fleet's
 *                         block-through-all-steps cache locality and opens one OpenMP region
 *                         per step); the queries in the block loop do not chunk
 *   every 1, sonar /10    shoal_fleet_world_step with the defaults (queries every step, sonar
 *                         every 10th)
 *   every 1, separate     the same with the queries in a pass of their own at each query step
 *                         (shoal_fleet_world_opts.separate_pass: the former way, same bits)
 *   every 1, no sonar     queries every step, no forward range
 *   every 5, no sonar
 *   every 5, sonar /100   queries at 20 Hz, the sonar at 1 Hz
 *   every 10, sonar /100
 * (world modes in calls of 100 steps) and prints ns per vehicle-step and the slowdown against
 * "off", by wall and by process CPU time; then one query pass alone (altitude, current,
 * collision, surfaced; and with the sonar) in ns per vehicle. Each run is 2·10⁶ vehicle-steps
 * (at least 50 steps), with every lane put back at its start first so the fleet stays over the
 * seabed; the modes are interleaved run by run and the best of --reps (default 3) is kept: the
 * machine is shared, the load average is printed.
 *
 * World: 1 km × 1 km at 1 m by default (--side-km for another side at 1 m; ~55 MB of tree per
 * km², world/README.md). --large: 10 km × 10 km at 2 m, as world_bench's large row (≈ 50 s to
 * build, 1.2 GB of tree, 3.4 GB at peak); at 1 m it would need ~15 GB and is not offered.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fleet/shoal_fleet.h"
#include "world/shoal_world.h"
#include "shoal_math.h"

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double loadavg(void) {
    FILE *f = fopen("/proc/loadavg", "r");
    double l = NAN;
    if (f) {
        if (fscanf(f, "%lf", &l) != 1) l = NAN;
        fclose(f);
    }
    return l;
}

static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void die(const char *what, const shoal_error *err) {
    char buf[1024];
    fprintf(stderr, "fleet_world_bench: %s: %s\n", what, shoal_error_format(err, buf, sizeof buf));
    exit(1);
}

static shoal_world *build_world(double side_m, double res_m, double *build_s) {
    shoal_world_def *d = malloc(sizeof *d);
    if (!d) exit(1);
    shoal_world_def_default(d);
    d->resolution_m = res_m;
    d->thickness_m = 2 * res_m;
    d->seabed = SHOAL_WORLD_SEABED_PROCEDURAL;
    shoal_world_procedural *p = &d->procedural;
    p->extent_m[0] = p->extent_m[2] = -side_m / 2;
    p->extent_m[1] = p->extent_m[3] = side_m / 2;
    p->depth_m = 60;
    p->slope[0] = 5.0 / side_m; /* 5 m across the side, whatever its size */
    p->slope[1] = -2.5 / side_m;
    p->bump_count = (size_t)(side_m * side_m / 2500.0);
    p->bump_height_m = 2;
    p->bump_radius_m = 20;
    p->bump_seed = 1;
    shoal_world *w = NULL;
    shoal_error err;
    const double t0 = now_s();
    if (shoal_world_create(d, &w, &err)) die("world", &err);
    *build_s = now_s() - t0;
    free(d);
    return w;
}

/* N vehicles on a square grid over the middle 90 % of the seabed. */
static shoal_fleet *make_fleet(const shoal_vehicle_def *vd, size_t n, double side_m,
                               unsigned every) {
    static shoal_fleet_entry e;
    memset(&e, 0, sizeof e);
    shoal_fleet_entry_default(&e);
    e.vehicle = *vd;
    e.count = (unsigned)n;
    const unsigned cols = (unsigned)ceil(sqrt((double)n));
    const double span = 0.9 * side_m, sp = span / cols;
    e.start.columns = cols;
    e.start.spacing_m[0] = e.start.spacing_m[1] = sp;
    e.start.origin_m[0] = e.start.origin_m[1] = -span / 2;
    e.start.origin_m[2] = 50.0;
    e.start.heading_rad = 0.25 * SHOAL_PI;
    e.start.speed_m_s = 1.5;
    e.mission.kind = SHOAL_FLEET_SCHEDULE;
    e.mission.schedule.n = 1;
    e.mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.5, 50.0, e.start.heading_rad};
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.control_every = every;
    def.threads = 1;
    def.entries = &e;
    def.nentries = 1;
    shoal_fleet *f = NULL;
    shoal_error err;
    if (shoal_fleet_create(&def, &f, &err)) die("fleet", &err);
    return f;
}

enum { OFF, OFF_1, EVERY1, EVERY1_SEP, EVERY1_NOSONAR, EVERY5_NOSONAR, EVERY5, EVERY10, NMODES };
static const char *const mode_name[NMODES] = {"off",
                                              "off, 1 step/call",
                                              "every 1, sonar /10",
                                              "every 1, separate",
                                              "every 1, no sonar",
                                              "every 5, no sonar",
                                              "every 5, sonar /100",
                                              "every 10, sonar /100"};
static const unsigned mode_every[NMODES] = {0, 0, 1, 1, 1, 5, 5, 10};
static const unsigned mode_range[NMODES] = {0, 0, 10, 10, 0, 0, 100, 100};

static double cpu_now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Seconds for `steps` steps in mode m (fw attached for the world modes); *cpu gets the
 * process CPU time. */
static double run(shoal_fleet *f, shoal_fleet_world *fw, int m, unsigned steps, double *cpu) {
    const double t0 = now_s(), c0 = cpu_now_s();
    if (m == OFF) {
        for (unsigned s = 0; s < steps; s += 100)
            shoal_fleet_step(f, steps - s < 100 ? steps - s : 100);
    } else if (m == OFF_1) {
        for (unsigned s = 0; s < steps; s++) shoal_fleet_step(f, 1);
    } else {
        /* In calls of 100 steps, as a logger at 1 Hz would. */
        for (unsigned s = 0; s < steps; s += 100)
            shoal_fleet_world_step(fw, steps - s < 100 ? steps - s : 100);
    }
    *cpu = cpu_now_s() - c0;
    return now_s() - t0;
}

/* Every lane back to where it started (between runs, untimed), so the fleet stays over the
 * seabed however many runs are made; the schedule mission does not depend on position. */
typedef struct lane0 {
    double x[SHOAL_NSTATE];
    shoal_actuators act;
} lane0;
static void reset_positions(shoal_fleet *f, const lane0 *s0) {
    const size_t n = shoal_fleet_size(f);
    for (size_t i = 0; i < n; i++) {
        double x[SHOAL_NSTATE];
        shoal_actuators act;
        shoal_fleet_get_lane(f, i, x, &act);
        for (int k = 0; k < 3; k++) x[k] = s0[i].x[k];
        shoal_fleet_set_lane(f, i, x, &act);
    }
}

int main(int argc, char **argv) {
    int large = 0, reps = 3;
    double side_km = 1.0;
    size_t max_n = 100000, only_n = 0;
    unsigned control_every = 10;
    long passes = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--large"))
            large = 1;
        else if (!strcmp(argv[i], "--side-km") && i + 1 < argc)
            side_km = atof(argv[++i]);
        else if (!strcmp(argv[i], "--max-n") && i + 1 < argc)
            max_n = (size_t)atof(argv[++i]);
        else if (!strcmp(argv[i], "--n") && i + 1 < argc)
            only_n = (size_t)atof(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc)
            reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--control-every") && i + 1 < argc)
            control_every = (unsigned)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--passes") && i + 1 < argc)
            passes = atol(argv[++i]);
        else {
            fprintf(stderr, "usage: fleet_world_bench [--large] [--side-km S] [--max-n N] "
                            "[--n N] [--reps R] [--control-every K] [--passes K]\n");
            return 2;
        }
    }
    if (!(side_km > 0.05 && side_km <= 20) || reps < 1 || control_every < 1) {
        fprintf(stderr, "fleet_world_bench: --side-km in (0.05, 20], --reps >= 1, "
                        "--control-every >= 1\n");
        return 2;
    }
    const double side_m = large ? 10000.0 : 1000.0 * side_km, res_m = large ? 2.0 : 1.0;
    shoal_error err;
    shoal_vehicle_def *vd = malloc(sizeof *vd);
    if (!vd) return 1;
    if (shoal_vehicle_def_load("vehicle/starfish_ctd.yaml", vd, &err))
        die("vehicle/starfish_ctd.yaml (run from the repository root)", &err);

    const double load0 = loadavg();
    double build_s;
    shoal_world *w = build_world(side_m, res_m, &build_s);
    shoal_world_info info;
    shoal_world_get_info(w, &info);
    /* The current: the demo world's three layers (world/data/demo.yaml). */
    const double zd[3] = {0, 30, 70}, lv[9] = {0.4, 0.1, 0, 0.2, 0.05, 0, 0.05, 0, 0};
    shoal_world_current *cur = NULL;
    if (shoal_world_current_layered(3, zd, lv, &cur, &err)) die("current", &err);
    printf("fleet_world_bench: seabed %.0f m × %.0f m at %.0f m (built in %.1f s, tree %.0f MB, "
           "grids %.0f MB), three-layer current; starfish_ctd, LQR, control every %u step%s, "
           "dt 0.01 s; load average %.2f at the start\n",
           side_m, side_m, res_m, build_s, info.tree_bytes / 1e6, info.grid_bytes / 1e6,
           control_every, control_every > 1 ? "s" : "", load0);
    printf("\nns per vehicle-step and slowdown against \"off\", by wall time and by process CPU "
           "time (CPU time does not count being descheduled; with 2 threads it counts both, and "
           "their waits at the barriers)\n");
    printf("%7s %3s  %-20s %10s %9s %10s %9s\n", "N", "thr", "mode", "wall ns", "slowdown",
           "cpu ns", "slowdown");

    const size_t ns[2] = {only_n ? only_n : 10000, 100000};
    for (int ni = 0; ni < (only_n ? 1 : 2); ni++) {
        const size_t n = ns[ni];
        if (n > max_n && !only_n) continue;
        shoal_fleet *f = make_fleet(vd, n, side_m, control_every);
        lane0 *s0 = malloc(n * sizeof *s0);
        if (!s0) return 1;
        for (size_t i = 0; i < n; i++) shoal_fleet_get_lane(f, i, s0[i].x, &s0[i].act);
        if (passes > 0) {
            shoal_fleet_world_opts o;
            shoal_fleet_world_opts_default(&o);
            o.range_every = 0;
            o.current = cur;
            shoal_fleet_world *q = NULL;
            if (shoal_fleet_world_attach(f, w, &o, &q, &err)) die("attach", &err);
            const double t0 = now_s();
            for (long k = 0; k < passes; k += 100)
                shoal_fleet_world_step(q, passes - k < 100 ? (unsigned)(passes - k) : 100);
            printf("%7zu %3u  %ld steps, queries every step: %.1f ns/vehicle-step\n", n, 1u, passes,
                   (now_s() - t0) / ((double)passes * (double)n) * 1e9);
            shoal_fleet_world_detach(q);
            shoal_fleet_destroy(f);
            free(s0);
            break;
        }
        /* 2·10⁶ vehicle-steps per run (about a second on one core), at least 50 steps and a
         * multiple of 50, so every mode's rates divide it and each run makes the same passes. */
        unsigned steps = (unsigned)(2e6 / (double)n);
        steps = steps < 50 ? 50 : (steps + 49) / 50 * 50;
        for (unsigned thr = 1; thr <= 2; thr++) {
            if (shoal_fleet_set_threads(f, thr, &err)) die("threads", &err);
            double best[NMODES], best_cpu[NMODES];
            for (int m = 0; m < NMODES; m++) best[m] = best_cpu[m] = INFINITY;
            shoal_fleet_world *fw[NMODES] = {0};
            for (int m = EVERY1; m < NMODES; m++) {
                shoal_fleet_world_opts o;
                shoal_fleet_world_opts_default(&o);
                o.every = mode_every[m];
                o.range_every = mode_range[m];
                o.current = cur;
                o.separate_pass = m == EVERY1_SEP;
                if (shoal_fleet_world_attach(f, w, &o, &fw[m], &err)) die("attach", &err);
            }
            /* Warm up (first touch of the world's pages, the caches), then interleave the
             * modes rep by rep so a burst of someone else's load hits them all alike. Each
             * attachment writes the hooks only while it steps; they are equal (same world, same
             * current), so the modes see the same dynamics. */
            double c;
            run(f, fw[EVERY1], EVERY1, 100, &c);
            for (int r = 0; r < reps; r++)
                for (int m = 0; m < NMODES; m++) {
                    reset_positions(f, s0);
                    const double t = run(f, fw[m], m, steps, &c);
                    if (t < best[m]) best[m] = t;
                    if (c < best_cpu[m]) best_cpu[m] = c;
                }
            for (int m = 0; m < NMODES; m++) {
                const double vs = (double)n * steps;
                printf("%7zu %3u  %-20s %10.1f %8.1f%% %10.1f %8.1f%%\n", n, thr, mode_name[m],
                       best[m] / vs * 1e9, 100.0 * (best[m] / best[OFF] - 1.0),
                       best_cpu[m] / vs * 1e9, 100.0 * (best_cpu[m] / best_cpu[OFF] - 1.0));
            }
            /* One pass alone: queries only (altitude, current, collision, surfaced, then the
             * sonar), on the state as it is. */
            /* 21 passes each, without and with the sonar: the fastest and the median (a pass at
             * N = 10⁴ lasts well under a millisecond, so on a shared machine one thread being
             * descheduled for a time slice shows in the median, not in the minimum). */
            double tq[2][21];
            for (int k = 0; k < 2; k++) {
                shoal_fleet_world *qk = fw[k ? EVERY1 : EVERY1_NOSONAR];
                for (int j = 0; j < 21; j++) {
                    const double t0 = now_s();
                    shoal_fleet_world_query(qk);
                    tq[k][j] = (now_s() - t0) / (double)n * 1e9;
                }
                qsort(tq[k], 21, sizeof tq[k][0], cmp_double);
            }
            /* The cast the reject saves, on every lane: shoal_world_range straight on the
             * fleet's arrays, in blocks of 256 lanes over the same threads. */
            double tc[21];
            {
                shoal_fleet_view fv;
                shoal_fleet_get_view(f, &fv);
                double *rng = malloc(n * sizeof *rng);
                if (!rng) return 1;
                const long nb = (long)((n + 255) / 256);
                for (int j = 0; j < 21; j++) {
                    const double t0 = now_s();
#pragma omp parallel for schedule(static) num_threads(thr)
                    for (long b = 0; b < nb; b++) {
                        const size_t i0 = (size_t)b * 256, m = n - i0 < 256 ? n - i0 : 256;
                        shoal_world_range(w, m, fv.pos[0] + i0, fv.pos[1] + i0, fv.pos[2] + i0,
                                          fv.quat[0] + i0, fv.quat[1] + i0, fv.quat[2] + i0,
                                          fv.quat[3] + i0, 50.0, rng + i0);
                    }
                    tc[j] = (now_s() - t0) / (double)n * 1e9;
                }
                qsort(tc, 21, sizeof tc[0], cmp_double);
                free(rng);
            }
            shoal_fleet_world *q = fw[EVERY1];
            shoal_fleet_world_stats st;
            shoal_fleet_world_get_stats(q, &st);
            shoal_fleet_world_view v;
            shoal_fleet_world_get_view(q, &v);
            double amin = INFINITY, amax = -INFINITY, asum = 0;
            for (size_t i = 0; i < n; i++) {
                const double a = v.altitude_m[i];
                if (a < amin) amin = a;
                if (a > amax) amax = a;
                asum += a;
            }
            printf("%7zu %3u  one query pass alone, ns/vehicle, fastest / median of 21: "
                   "%.1f / %.1f (altitude, current, collision, surfaced), %.1f / %.1f with the "
                   "sonar; casting every sonar ray (no reject) %.0f / %.0f\n",
                   n, thr, tq[0][0], tq[0][10], tq[1][0], tq[1][10], tc[0], tc[10]);
            printf("%7zu %3u  altitude %.1f–%.1f m (mean %.1f), %zu of %zu from the ray, %zu "
                   "collided, %d hull stations\n",
                   n, thr, amin, amax, asum / (double)n, st.alt_ray, n, st.collided, st.stations);
            for (int m = EVERY1; m < NMODES; m++) shoal_fleet_world_detach(fw[m]);
        }
        shoal_fleet_destroy(f);
        free(s0);
    }
    printf("\nload average %.2f at the end\n", loadavg());
    shoal_world_current_free(cur);
    shoal_world_destroy(w);
    free(vd);
    return 0;
}
