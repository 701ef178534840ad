/* fleet_bench.c — throughput of the fleet stepper.
 *
 *   build/<dir>/bench/fleet_bench [--full] [--max-n N | --n N] [--max-gb G] [--work W]
 *                                 [--control-every K]
 *   (run from the repository root: it reads vehicle/starfish_*.yaml)
 *
 * For N ∈ {1, 10, …, 10⁶} vehicles, a uniform fleet (N × starfish_ctd, LQR) and a mixed one (the
 * five StarFish configurations of vehicle/, LQR / PID / feedback linearisation / LQR / PID), each
 * stepping the dive-and-turn schedule with guidance and control on, at 1 and 2 threads, it prints
 * vehicle-steps per second, the real-time factor at dt = 0.01 s, the memory per vehicle, and the
 * scalar single-vehicle reference (shoal_fleet_ref_step: the same guidance and control, then
 * shoal_actuators_step and shoal_vehicle_rk4) looping over the same vehicles on one thread in the
 * same run, as a ratio per core. Control runs every step (100 Hz) and every 10 steps (10 Hz) by
 * default (--control-every K for one rate), and a third row per point holds the commands (no
 * guidance or control after the warm-up): the stepper's own speed. Each point runs a whole number
  * of control periods.
 * The default run takes a few minutes: ~10⁶ vehicle-steps per point (fewer steps for large N, at
 * least one control period), the reference over at most the first 10⁵ vehicles; --full runs
 * 2·10⁷ vehicle-steps per point and the reference over every vehicle; --work W runs W
 * vehicle-steps per point (at most 20 000 steps). CPU% (process CPU time over
 * wall time) shows when the shared machine did not give the run its cores; "per CPU-s" (vehicle-
 * steps per second of process CPU time) and "/held" (that over the held row's, same N and
 * threads; the held row runs first) compare the rates by the CPU they took, which a shared
 * machine does not dilute as it does wall time.
 *
 * Arithmetic per vehicle-step, counted from the code (the force terms of vehicle/terms/ and the
 * RK4 of fleet_step.c; each +, −, ×, ÷, √ one flop):
 *   derivative: ν_r 6, ĝ 15, restoring 22, drag 20, lift 33, added mass 55, propeller ~30,
 *               rigid body 72, τ sum 30, M⁻¹τ 66, kinematics 69            = 418
 *   RK4: 4 derivatives 1672, stage updates 170, quaternion renormalisation 12 ≈ 1850
 * Guidance and control are extra (libm calls and the thrust → rate inversion of vehicle/control:
 * 4–6 propeller evaluations and slopes, ~30 flops each, per control update). The machine's peak is
  * measured
 * here by a register-resident multiply-add loop per instruction set (no FMA: -ffp-contract=off).
 * Figures are for one run on a shared machine; compare within a run.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_common.h"

#define FLOPS_PER_STEP 1850.0

/* ---------------------------------------------------------------- peak probe */

#define PEAK_BODY(NCH)                                                                     \
    double a[NCH];                                                                         \
    for (int i = 0; i < NCH; i++) a[i] = x[i % 8];                                         \
    for (long r = 0; r < reps; r++) {                                                      \
        _Pragma("GCC ivdep") for (int i = 0; i < NCH; i++) a[i] = a[i] * 0.9999999 + 1e-9; \
    }                                                                                      \
    double s = 0;                                                                          \
    for (int i = 0; i < NCH; i++) s += a[i];                                               \
    return s;

/* 12 independent vectors of mul + add chains: enough to cover the latency of both. */
static double peak_sse2(const double *x, long reps) { PEAK_BODY(24) }
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("avx2"))) static double peak_avx2(const double *x, long reps) {
    PEAK_BODY(48)
}
__attribute__((target("avx512f"))) static double peak_avx512(const double *x, long reps) {
    PEAK_BODY(96)
}
#endif

/* Flops/s of one core with the kernel of this ISA (2 flops per element per rep). */
static double peak_of(shoal_fleet_isa isa) {
    const double x[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    int nch = 24;
    double (*fn)(const double *, long) = peak_sse2;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
    if (isa == SHOAL_FLEET_ISA_AVX2) fn = peak_avx2, nch = 48;
    if (isa == SHOAL_FLEET_ISA_AVX512) fn = peak_avx512, nch = 96;
#endif
    long reps = 1000000;
    volatile double sink = 0;
    double best = 0;
    for (int k = 0; k < 3; k++) {
        const double t0 = bench_now_s();
        sink += fn(x, reps);
        const double t = bench_now_s() - t0;
        const double f = 2.0 * nch * (double)reps / t;
        if (f > best) best = f;
    }
    (void)sink;
    return best;
}

/* ---------------------------------------------------------------- fleets */

static bench_vehicles bv;

/* vehicle-steps/s of f over `steps` steps (a multiple of the control period, starting on a
 * control step, so every lane runs its guidance and control steps/every times), in chunks of at
 * most 100 steps as a 1 Hz log would call it; best of two. */
static double time_fleet(shoal_fleet *f, unsigned steps, double *cpu_share, double *per_cpu) {
    double best = 0;
    *per_cpu = 0;
    for (int rep = 0; rep < 2; rep++) {
        const double t0 = bench_now_s(), c0 = bench_cpu_s();
        for (unsigned s = 0; s < steps;) {
            const unsigned c = steps - s < 100 ? steps - s : 100;
            shoal_fleet_step(f, c);
            s += c;
        }
        const double wall = bench_now_s() - t0, cpu = bench_cpu_s() - c0;
        const double v = (double)shoal_fleet_size(f) * steps / wall;
        const double vc = (double)shoal_fleet_size(f) * steps / cpu;
        if (v > best) {
            best = v;
            *cpu_share = cpu / wall;
        }
        if (vc > *per_cpu) *per_cpu = vc;
    }
    return best;
}

/* The reference over the first m lanes of f, from their present state, for `steps` steps; best
 * of two. */
static double time_ref(const shoal_fleet *f, size_t m, unsigned steps, shoal_fleet_ref *r) {
    double best = 0;
    for (int rep = 0; rep < 2; rep++) {
        for (size_t i = 0; i < m; i++) shoal_fleet_ref_from_lane(f, i, &r[i]);
        const double t0 = bench_now_s();
        for (unsigned s = 0; s < steps; s++)
            for (size_t i = 0; i < m; i++) shoal_fleet_ref_step(&r[i]);
        const double v = (double)m * steps / (bench_now_s() - t0);
        if (v > best) best = v;
    }
    return best;
}

/* Steps for about `work` vehicle-steps, a multiple of `every`, between every and hi. */
static unsigned steps_for(double work, size_t n, unsigned every, unsigned hi) {
    double s = work / (double)n;
    unsigned k = (unsigned)(s / every);
    if (k < 1) k = 1;
    if (k * every > hi) k = hi / every ? hi / every : 1;
    return k * every;
}

/* Step f until its step count is a multiple of `every` (the next step is a control step). */
static void align(shoal_fleet *f, unsigned every) {
    const unsigned r = (unsigned)(shoal_fleet_steps(f) % every);
    if (r) shoal_fleet_step(f, every - r);
}

int main(int argc, char **argv) {
    int full = 0;
    size_t max_n = 1000000, min_n = 1;
    double max_gb = 4.0;
    int every_only = 0;
    double work_arg = 0; /* --work: vehicle-steps per point, instead of --full's or the default */
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--full"))
            full = 1;
        else if (!strcmp(argv[i], "--max-n") && i + 1 < argc)
            max_n = (size_t)atof(argv[++i]);
        else if (!strcmp(argv[i], "--n") && i + 1 < argc)
            min_n = max_n = (size_t)atof(argv[++i]);
        else if (!strcmp(argv[i], "--max-gb") && i + 1 < argc)
            max_gb = atof(argv[++i]);
        else if (!strcmp(argv[i], "--work") && i + 1 < argc)
            work_arg = atof(argv[++i]);
        else if (!strcmp(argv[i], "--control-every") && i + 1 < argc)
            every_only = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: fleet_bench [--full] [--max-n N | --n N] [--max-gb G] "
                            "[--work VEHICLE_STEPS] [--control-every K]\n");
            return 2;
        }
    }
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (bench_vehicles_load(&bv, "fleet_bench")) return 1;
    shoal_error err;
    /* Vehicle-steps per point; the reference runs over at most ref_max lanes (all of them with
     * --full) for one control period or more. */
    const double work = work_arg > 0 ? work_arg : full ? 2e7 : 1e6, ref_work = full ? 2e6 : 2e5;
    const size_t ref_max = full ? (size_t)-1 : 100000;
    const shoal_fleet_isa isa = shoal_fleet_isa_best();
    const double peak = peak_of(isa), peak_sse = peak_of(SHOAL_FLEET_ISA_SSE2);
    printf("fleet_bench: dt = 0.01 s, %s kernel; measured peak per core (mul + add, no FMA): "
           "%.1f GFlop/s (%s), %.1f GFlop/s (sse2); load average at start %.2f\n",
           shoal_fleet_isa_name(isa), peak * 1e-9, shoal_fleet_isa_name(isa), peak_sse * 1e-9,
           bench_loadavg());
    printf("guidance + control + actuators + RK4 on every vehicle; control at 100 Hz (every "
           "step) or 10 Hz (every 10 steps); \"held\": commands held, no guidance or control "
           "(the stepper alone)\n\n");
    printf("%-8s %8s %4s %3s %6s %12s %10s %8s %12s %8s %7s %5s %12s %6s\n", "fleet", "N", "ctlHz",
           "thr", "steps", "veh-steps/s", "RTF", "B/veh", "ref steps/s", "x/core", "%peak", "CPU%",
           "per CPU-s", "/held");
    /* 100 Hz, 10 Hz, and "held": no guidance or control after the warm-up (commands held), the
     * stepper alone. */
    const unsigned HELD = 1000000000u;
    unsigned everies[3] = {HELD, 1, 10}; /* held first: the others' CPU ratio is over it */
    int nev = 3;
    if (every_only > 0) everies[0] = (unsigned)every_only, nev = 1;
    for (size_t n = min_n; n <= max_n; n *= 10) {
        for (int mixed = 0; mixed < 2; mixed++) {
            /* ~1.5 kB per vehicle in the fleet, ~0.8 kB per reference lane. */
            if ((double)n * 1.5e3 + (double)(n < ref_max ? n : ref_max) * 0.9e3 > max_gb * 1e9) {
                printf("%-8s %8zu   (skipped: over --max-gb %g)\n", mixed ? "mixed" : "uniform", n,
                       max_gb);
                continue;
            }
            shoal_fleet *f = bench_fleet(&bv, mixed, n, 1, 1, "fleet_bench");
            const size_t m = n < ref_max ? n : ref_max;
            shoal_fleet_ref *r = malloc(m * sizeof *r);
            if (!r) {
                fprintf(stderr, "fleet_bench: out of memory\n");
                return 1;
            }
            shoal_fleet_step(f, 10);     /* warm the caches and the thread pool */
            double held_cpu[2] = {0, 0}; /* held's vehicle-steps per CPU-second, 1 and 2 threads */
            for (int ev = 0; ev < nev; ev++) {
                const unsigned every = everies[ev];
                const unsigned per = every == HELD ? 1 : every; /* steps per period */
                shoal_fleet_set_control_every(f, every);
                if (every != HELD) align(f, every);
                const double ref = time_ref(f, m, steps_for(ref_work, m, per, 2000), r);
                const unsigned steps = steps_for(work, n, per, 20000);
                for (unsigned thr = 1; thr <= 2; thr++) {
                    if (shoal_fleet_set_threads(f, thr, &err)) return 1;
                    if (every != HELD) align(f, every);
                    double share = 0, per_cpu = 0;
                    const double vs = time_fleet(f, steps, &share, &per_cpu);
                    const double flops = FLOPS_PER_STEP * vs / thr;
                    char hz[16];
                    snprintf(hz, sizeof hz, every == HELD ? "held" : "%g", 100.0 / every);
                    char rel[16] = "-";
                    if (held_cpu[thr - 1] > 0)
                        snprintf(rel, sizeof rel, "%.2f", per_cpu / held_cpu[thr - 1]);
                    printf("%-8s %8zu %5s %3u %6u %12.4g %10.4g %8.0f %12.4g %8.2f %7.1f %5.0f "
                           "%12.4g %6s\n",
                           mixed ? "mixed" : "uniform", n, hz, thr, steps, vs,
                           vs / (double)n * 0.01, (double)shoal_fleet_bytes(f) / (double)n, ref,
                           vs / thr / ref, 100.0 * flops / peak, 100.0 * share, per_cpu, rel);
                    if (every == HELD) held_cpu[thr - 1] = per_cpu;
                }
            }
            if (m < n)
                printf("         (reference over the first %zu of the %zu vehicles)\n", m, n);
            if (shoal_fleet_count_status(f, SHOAL_FLEET_FROZEN))
                printf("         (%zu vehicles frozen during the run)\n",
                       shoal_fleet_count_status(f, SHOAL_FLEET_FROZEN));
            free(r);
            shoal_fleet_destroy(f);
        }
    }
    printf("\nx/core: the fleet's vehicle-steps/s per thread over the scalar reference's on one "
           "thread.\nCPU%%: process CPU time over wall time while timing (100 per busy thread; "
           "less "
           "means the machine was shared).\nper CPU-s: vehicle-steps per second of process CPU "
           "time (best of the two repetitions), which sharing the machine does not dilute; /held: "
           "that over the held row's at the same N and threads (at 2 threads the CPU time "
           "includes OpenMP's waiting at the end of each step).\n%%peak: the dynamics' %.0f flops "
           "per vehicle-step at "
           "the measured rate per "
           "core, over the measured peak; guidance and control are not counted. Load average at "
           "the end %.2f.\n",
           FLOPS_PER_STEP, bench_loadavg());
    return 0;
}
