/* control_bench.c — the cost per lane of the control step's vectorised pieces against their
 * scalar references, on the demands of the dive-and-turn at 1.5 m/s (bench_common.h), for
 * starfish_ctd (open-water K_T of three terms) and remus100 (Prestero's rated form):
 *   thrust → rate   shoal_ctrl_thrust_to_rate one lane at a time; shoal_ctrl_thrust_to_rate_lanes
 *                   64 jobs at a time; thrust_lanes.h's body 64 lanes of one vehicle at a time,
 *                   through thrust.c's shoal_ctrl_thrust_to_rate_same and as this file's own
 *                   baseline and AVX2 copies (compiled as fleet/fleet_step.c compiles its
 *                   per-instruction-set bodies)
 * One table, one row per function: ns per lane (the median of the rounds, the rows interleaved
 * within each round so that a shared machine's load falls on all of them alike) and the ratio to
 * the first row of its group (the scalar reference). Asserts nothing; it does say whether every
 * row gave the reference's bits.
 *   control_bench [--rounds R (7)] [--ms MS per row and round (20)] [--only SUBSTRING]
 * --only runs the rows whose name contains SUBSTRING alone (for perf record / stat).
 * Run from the repository root. */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "vehicle/control/shoal_ctrl.h"
#include "vehicle/control/thrust_lanes.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BENCH_X86 1
#endif

enum { LANES = SHOAL_CTRL_LANES_MAX, NDEM = 64 * LANES, MAX_ROWS = 64, MAX_ROUNDS = 99 };

/* ---------------------------------------------------------------- the table */

/* A row: `once` does one pass of its work over `lanes` lanes (its inputs in arg); `check`, if
 * given, returns the number of lanes whose result differs from the reference's bits. */
typedef struct bench_row {
    char name[64];
    const char *group; /* rows of a group are compared with the group's first row */
    void (*once)(void *arg);
    size_t (*check)(void *arg);
    void *arg;
    size_t lanes;
    double ns[MAX_ROUNDS];
    size_t bad; /* lanes that differed, over every round */
} bench_row;

static bench_row rows[MAX_ROWS];
static int nrows;

static void add_row(const char *group, const char *name, void (*once)(void *),
                    size_t (*check)(void *), void *arg, size_t lanes) {
    if (nrows == MAX_ROWS) {
        fprintf(stderr, "control_bench: more than %d rows\n", MAX_ROWS);
        exit(1);
    }
    bench_row *r = &rows[nrows++];
    snprintf(r->name, sizeof r->name, "%s", name);
    r->group = group;
    r->once = once;
    r->check = check;
    r->arg = arg;
    r->lanes = lanes;
}

static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ---------------------------------------------------------------- thrust → rate rows */

/* One vehicle's demands: NDEM (u_r, T) of the dive-and-turn, and the rows' outputs. */
typedef struct thrust_case {
    const shoal_vehicle *v;
    double u[NDEM], T[NDEM];
    double n[NDEM], n_ref[NDEM];
    int ret[NDEM], ret_ref[NDEM];
    shoal_ctrl_thrust_job job[LANES];
} thrust_case;

static void thrust_scalar(void *arg) {
    thrust_case *c = arg;
    for (size_t j = 0; j < NDEM; j++)
        c->ret[j] = shoal_ctrl_thrust_to_rate(c->v, c->u[j], c->T[j], &c->n[j]);
}

static void thrust_lanes(void *arg) {
    thrust_case *c = arg;
    for (size_t j0 = 0; j0 < NDEM; j0 += LANES) {
        for (size_t j = 0; j < LANES; j++)
            c->job[j] = (shoal_ctrl_thrust_job){c->v, c->u[j0 + j], c->T[j0 + j], 0.0, 0};
        shoal_ctrl_thrust_to_rate_lanes(c->job, LANES);
        for (size_t j = 0; j < LANES; j++) {
            c->n[j0 + j] = c->job[j].n_rps;
            c->ret[j0 + j] = c->job[j].ret;
        }
    }
}

static void thrust_same(void *arg) {
    thrust_case *c = arg;
    for (size_t j0 = 0; j0 < NDEM; j0 += LANES)
        shoal_ctrl_thrust_to_rate_same(c->v, LANES, c->u + j0, c->T + j0, c->n + j0, c->ret + j0);
}

static void thrust_body_baseline(void *arg) {
    thrust_case *c = arg;
    for (size_t j0 = 0; j0 < NDEM; j0 += LANES)
        shoal_ctrl_thrust_to_rate_same_body(c->v, LANES, c->u + j0, c->T + j0, c->n + j0,
                                            c->ret + j0);
}

#ifdef BENCH_X86
__attribute__((target("avx2"), flatten)) static void thrust_body_avx2(void *arg) {
    thrust_case *c = arg;
    for (size_t j0 = 0; j0 < NDEM; j0 += LANES)
        shoal_ctrl_thrust_to_rate_same_body(c->v, LANES, c->u + j0, c->T + j0, c->n + j0,
                                            c->ret + j0);
}
#endif

static size_t thrust_check(void *arg) {
    thrust_case *c = arg;
    size_t bad = 0;
    for (size_t j = 0; j < NDEM; j++)
        bad += c->ret[j] != c->ret_ref[j] || memcmp(&c->n[j], &c->n_ref[j], sizeof c->n[j]) != 0;
    return bad;
}

static uint64_t rng_s = 0xc0417;
static double uniform(double lo, double hi) { /* splitmix64 */
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (double)(z >> 11) * 0x1.0p-53;
}

/* The demands of the dive-and-turn at U = 1.5 m/s: surge 1.35–1.65 m/s, thrust 0.6–1.6 times
 * the trim thrust −X_u|u| U|U| (the speed loop's output around its feed-forward), and the
 * reference results. */
static void thrust_rows(const char *vname, const shoal_vehicle *v) {
    thrust_case *c = malloc(sizeof *c);
    if (!c) {
        fprintf(stderr, "control_bench: out of memory\n");
        exit(1);
    }
    c->v = v;
    const double U = 1.5, T_trim = -v->c.Xuu * U * U;
    for (size_t j = 0; j < NDEM; j++) {
        c->u[j] = uniform(1.35, 1.65);
        c->T[j] = uniform(0.6, 1.6) * T_trim;
        c->ret_ref[j] = shoal_ctrl_thrust_to_rate(v, c->u[j], c->T[j], &c->n_ref[j]);
    }
    char name[64];
    snprintf(name, sizeof name, "%s thrust_to_rate", vname);
    add_row(vname, name, thrust_scalar, thrust_check, c, NDEM);
    snprintf(name, sizeof name, "%s thrust_to_rate_lanes", vname);
    add_row(vname, name, thrust_lanes, thrust_check, c, NDEM);
    snprintf(name, sizeof name, "%s thrust_to_rate_same", vname);
    add_row(vname, name, thrust_same, thrust_check, c, NDEM);
    snprintf(name, sizeof name, "%s same_body baseline", vname);
    add_row(vname, name, thrust_body_baseline, thrust_check, c, NDEM);
#ifdef BENCH_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) {
        snprintf(name, sizeof name, "%s same_body avx2", vname);
        add_row(vname, name, thrust_body_avx2, thrust_check, c, NDEM);
    }
#endif
}

/* ---------------------------------------------------------------- feedback-linearisation rows */

/* (FL rows: add them in a function of their own here, fl_rows(vname, v), with add_row, and call it
 * from main after thrust_rows.) */

/* ---------------------------------------------------------------- main */

static shoal_vehicle *load(const char *path) {
    shoal_vehicle_def def;
    shoal_vehicle *v = malloc(sizeof *v);
    shoal_error err;
    char buf[1024];
    if (!v || shoal_vehicle_def_load(path, &def, &err) || shoal_vehicle_assemble(&def, v, &err)) {
        fprintf(stderr, "control_bench: %s (run from the repository root)\n",
                v ? shoal_error_format(&err, buf, sizeof buf) : "out of memory");
        exit(1);
    }
    return v;
}

int main(int argc, char **argv) {
    int rounds = 7;
    double ms = 20.0;
    const char *only = NULL;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--rounds") && a + 1 < argc)
            rounds = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--ms") && a + 1 < argc)
            ms = atof(argv[++a]);
        else if (!strcmp(argv[a], "--only") && a + 1 < argc)
            only = argv[++a];
        else {
            fprintf(stderr, "usage: control_bench [--rounds R] [--ms MS] [--only SUBSTRING]\n");
            return 2;
        }
    }
    if (rounds < 1 || rounds > MAX_ROUNDS || !(ms > 0.0)) {
        fprintf(stderr, "control_bench: --rounds 1..%d, --ms > 0\n", MAX_ROUNDS);
        return 2;
    }
    shoal_vehicle *ctd = load("vehicle/starfish_ctd.yaml");
    shoal_vehicle *remus = load("vehicle/remus100.yaml");
    thrust_rows("starfish_ctd", ctd);
    thrust_rows("remus100", remus);

    /* calibrate: passes per sample so that one takes about `ms` */
    long reps[MAX_ROWS];
    for (int r = 0; r < nrows; r++) {
        if (only && !strstr(rows[r].name, only)) continue;
        long k = 1;
        for (;;) {
            const double t0 = bench_now_s();
            for (long i = 0; i < k; i++) rows[r].once(rows[r].arg);
            const double t = bench_now_s() - t0;
            if (t > 0.2e-3 * ms || k > (1L << 30)) {
                reps[r] = (long)(k * (1e-3 * ms / t)) + 1;
                break;
            }
            k *= 2;
        }
    }
    for (int q = 0; q < rounds; q++)
        for (int r = 0; r < nrows; r++) {
            if (only && !strstr(rows[r].name, only)) continue;
            const double t0 = bench_now_s();
            for (long i = 0; i < reps[r]; i++) rows[r].once(rows[r].arg);
            rows[r].ns[q] = 1e9 * (bench_now_s() - t0) / ((double)reps[r] * rows[r].lanes);
            if (rows[r].check) rows[r].bad += rows[r].check(rows[r].arg);
        }

    printf("control_bench: %d rounds of ~%.0f ms per row, median; load average %.2f\n", rounds, ms,
           bench_loadavg());
    printf("%-36s %10s %10s %s\n", "function", "ns/lane", "vs first", "bits");
    double first = 0.0;
    const char *group = NULL;
    for (int r = 0; r < nrows; r++) {
        if (only && !strstr(rows[r].name, only)) continue;
        qsort(rows[r].ns, (size_t)rounds, sizeof rows[r].ns[0], cmp_double);
        const double med = rows[r].ns[rounds / 2];
        if (!group || strcmp(group, rows[r].group)) group = rows[r].group, first = med;
        printf("%-36s %10.2f %10.3f %s\n", rows[r].name, med, first / med,
               !rows[r].check ? "-"
               : rows[r].bad  ? "DIFFER"
                              : "same");
    }
    printf("\nvs first: the group's first row's time over this row's (> 1: faster); bits: every "
           "lane's result against shoal_ctrl_thrust_to_rate's\n");
    return 0;
}
