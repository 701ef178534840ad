/* nav_bench.c — the cost of navigation in the fleet step (fleet/fleet_nav.c): the mixed fleet
 * (the five StarFish configurations, their schemes, the dive-and-turn of the tests) stepped with
 * every lane on the truth, on dead reckoning and on the EKF, control at 10 Hz, dt 0.01 s; the
 * DVL (5 Hz, the catalogue's) bottom-locked (the altitude hook held at 20 m, no world). Prints
 * vehicle-steps/s of each (the three fleets timed in turn, best of five) and the slowdown
 * against the truth, per second of wall time and per second of the process's CPU time.
 *   nav_bench [--n N (100000)] [--threads T (2)] [--steps S (200)] [--only MODE]
 * --only truth|dead_reckoning|ekf steps that fleet alone (no comparison), for perf record / stat.
 * Run from the repository root. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"

static bench_vehicles bv;

static shoal_fleet *make(size_t n, unsigned threads, shoal_nav_mode mode) {
    static shoal_fleet_entry e[5];
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.control_every = 10;
    def.threads = threads;
    size_t left = n;
    for (size_t i = 0; i < 5; i++) {
        const size_t c = left / (5 - i);
        bench_entry(&e[i], &bv, (int)i, (unsigned)c, bv.scheme[i]);
        e[i].navigation = mode;
        e[i].nav_seed = 7 + i;
        left -= c;
    }
    def.entries = e;
    def.nentries = 5;
    shoal_fleet *f = NULL;
    shoal_error err;
    char buf[1024];
    if (shoal_fleet_create(&def, &f, &err)) {
        fprintf(stderr, "nav_bench: %s\n", shoal_error_format(&err, buf, sizeof buf));
        exit(1);
    }
    double *alt = shoal_fleet_altitude(f);
    for (size_t i = 0; i < shoal_fleet_size(f); i++) alt[i] = 20.0;
    return f;
}

/* Vehicle-steps/s of steps steps, one repetition: per second of wall time, and per second of
 * this process's CPU time (*per_cpu; every thread's, so the threads' waits for each other count
 * too, spinning at the parallel loop's end) */
static double rate_once(shoal_fleet *f, unsigned steps, double *per_cpu) {
    const double t0 = bench_now_s(), c0 = bench_cpu_s();
    for (unsigned s = 0; s < steps; s += 10) shoal_fleet_step(f, 10);
    const double vs = (double)shoal_fleet_size(f) * steps;
    *per_cpu = vs / (bench_cpu_s() - c0);
    return vs / (bench_now_s() - t0);
}

int main(int argc, char **argv) {
    size_t n = 100000;
    unsigned threads = 2, steps = 200;
    int only = -1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--n") && i + 1 < argc)
            n = (size_t)atof(argv[++i]);
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc)
            threads = (unsigned)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--steps") && i + 1 < argc)
            steps = (unsigned)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--only") && i + 1 < argc) {
            const char *w = argv[++i];
            for (int m = SHOAL_NAV_TRUTH; m <= SHOAL_NAV_EKF; m++)
                if (!strcmp(w, shoal_nav_mode_name(m))) only = m;
            if (only < 0) {
                fprintf(stderr, "nav_bench: --only '%s' (truth, dead_reckoning or ekf)\n", w);
                return 2;
            }
        } else {
            fprintf(stderr, "usage: nav_bench [--n N] [--threads T] [--steps S] [--only MODE]\n");
            return 2;
        }
    }
    if (n < 5 || steps < 10) {
        fprintf(stderr, "nav_bench: --n at least 5, --steps at least 10\n");
        return 2;
    }
    steps -= steps % 10;
    if (bench_vehicles_load(&bv, "nav_bench")) return 1;
    printf("nav_bench: mixed fleet of %zu, control 10 Hz, dt 0.01 s, %u threads, %u steps, "
           "load average %.2f\n",
           n, threads, steps, bench_loadavg());
    if (only >= 0) {
        /* one fleet alone, for a profiler: no comparison printed */
        shoal_fleet *g = make(n, threads, (shoal_nav_mode)only);
        shoal_fleet_step(g, 100);
        double best1 = 0.0, cpu1 = 0.0;
        for (int rep = 0; rep < 5; rep++) {
            double c;
            const double r = rate_once(g, steps, &c);
            if (r > best1) best1 = r;
            if (c > cpu1) cpu1 = c;
        }
        printf("%-16s %14.4g %14.4g (alone)\n", shoal_nav_mode_name(only), best1, cpu1);
        shoal_fleet_destroy(g);
        return 0;
    }
    printf("%-16s %14s %10s %14s %10s\n", "navigation", "veh-steps/s", "vs truth", "per CPU-s",
           "vs truth");
    const shoal_nav_mode modes[3] = {SHOAL_NAV_TRUTH, SHOAL_NAV_DEAD_RECKONING, SHOAL_NAV_EKF};
    /* the three fleets side by side, timed in turn, best of five turns: a shared machine's load
     * falls on all three alike */
    shoal_fleet *f[3];
    double best[3] = {0, 0, 0}, cpu[3] = {0, 0, 0};
    for (int m = 0; m < 3; m++) {
        f[m] = make(n, threads, modes[m]);
        shoal_fleet_step(f[m], 100); /* past the first control step and the first samples */
    }
    for (int rep = 0; rep < 5; rep++)
        for (int m = 0; m < 3; m++) {
            double c;
            const double r = rate_once(f[m], steps, &c);
            if (r > best[m]) best[m] = r;
            if (c > cpu[m]) cpu[m] = c;
        }
    for (int m = 0; m < 3; m++) {
        printf("%-16s %14.4g %+9.1f %% %14.4g %+9.1f %%\n", shoal_nav_mode_name(modes[m]), best[m],
               100.0 * (best[0] / best[m] - 1.0), cpu[m], 100.0 * (cpu[0] / cpu[m] - 1.0));
        shoal_fleet_destroy(f[m]);
    }
    printf("\nvs truth: the step's extra time, (t_nav - t_truth) / t_truth; per CPU-s: the same "
           "per second of CPU time (best of five each), steadier than wall time on a loaded "
           "machine\n");
    return 0;
}
