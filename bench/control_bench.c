/* control_bench.c — the cost per lane of the control step's vectorised pieces against their
 * scalar references, on the demands of the dive-and-turn at 1.5 m/s (bench_common.h), for
 * starfish_ctd (open-water K_T of three terms) and remus100 (Prestero's rated form):
 *   thrust → rate   shoal_ctrl_thrust_to_rate one lane at a time; shoal_ctrl_thrust_to_rate_lanes
 *                   64 jobs at a time; thrust_lanes.h's body 64 lanes of one vehicle at a time,
 *                   through thrust.c's shoal_ctrl_thrust_to_rate_same and as this file's own
 *                   baseline and AVX2 copies (compiled as fleet/fleet_step.c compiles its
 *                   per-instruction-set bodies)
 *   FL laws         for starfish_sonar (the mixed fleet's feedback-linearisation vehicle), on
 *                   4096 states of a closed-loop FL run of the dive-and-turn in still water:
 *                   shoal_ctrl_fl_prepare + the speed, depth and heading _at laws one lane at a
 *                   time; fl_lanes.h's body 64 lanes at a time through fl.c's shoal_ctrl_fl_lanes
 *                   and as this file's own baseline and AVX2 copies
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
#include "vehicle/control/fl_lanes.h"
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

/* NDEM states of one vehicle, as lanes (AoS, for the scalar laws) and as rows of LANES (SoA,
 * for the lanes' body), and the rows' outputs. */
typedef struct fl_case {
    const shoal_vehicle *v;
    shoal_ctrl_fl_gains g;
    double x[NDEM][SHOAL_NSTATE];
    shoal_actuators act[NDEM];
    double psi[NDEM], u_d[NDEM], z_d[NDEM], psi_d[NDEM];
    /* SoA: block b's row k at rx[k][b * LANES] */
    double rx[SHOAL_NSTATE][NDEM], ract[3][NDEM], zero[NDEM];
    shoal_ctrl_fl_lanes_in in[NDEM / LANES];
    double out[3][NDEM], ref[3][NDEM];
} fl_case;

static void fl_scalar(void *arg) {
    fl_case *c = arg;
    for (size_t j = 0; j < NDEM; j++) {
        shoal_ctrl_fl_eval e;
        int na;
        shoal_ctrl_fl_prepare(c->v, c->x[j], &c->act[j], NULL, &e);
        c->out[0][j] = shoal_ctrl_fl_speed_at(c->v, &e, &c->act[j], &c->g, c->u_d[j], &na);
        c->out[1][j] = shoal_ctrl_fl_depth_at(c->v, &e, c->x[j], &c->act[j], &c->g, c->z_d[j], &na);
        c->out[2][j] = shoal_ctrl_fl_heading_at(c->v, &e, c->x[j], c->psi[j], &c->act[j], &c->g,
                                                c->psi_d[j], &na);
    }
}

static void fl_library(void *arg) {
    fl_case *c = arg;
    for (size_t b = 0; b < NDEM / LANES; b++)
        shoal_ctrl_fl_lanes(c->v, &c->g, 1, 1, 1, LANES, &c->in[b], c->out[0] + b * LANES,
                            c->out[1] + b * LANES, c->out[2] + b * LANES);
}

static void fl_body_baseline(void *arg) {
    fl_case *c = arg;
    for (size_t b = 0; b < NDEM / LANES; b++)
        shoal_ctrl_fl_lanes_body(c->v, &c->g, 1, 1, 1, LANES, &c->in[b], c->out[0] + b * LANES,
                                 c->out[1] + b * LANES, c->out[2] + b * LANES);
}

#ifdef BENCH_X86
__attribute__((target("avx2"), flatten)) static void fl_body_avx2(void *arg) {
    fl_case *c = arg;
    for (size_t b = 0; b < NDEM / LANES; b++)
        shoal_ctrl_fl_lanes_body(c->v, &c->g, 1, 1, 1, LANES, &c->in[b], c->out[0] + b * LANES,
                                 c->out[1] + b * LANES, c->out[2] + b * LANES);
}
#endif

static size_t fl_check(void *arg) {
    fl_case *c = arg;
    size_t bad = 0;
    for (size_t j = 0; j < NDEM; j++)
        bad += memcmp(&c->out[0][j], &c->ref[0][j], sizeof(double)) != 0 ||
               memcmp(&c->out[1][j], &c->ref[1][j], sizeof(double)) != 0 ||
               memcmp(&c->out[2][j], &c->ref[2][j], sizeof(double)) != 0;
    return bad;
}

/* The states: a closed-loop run of v under FL on every loop, the dive-and-turn's schedule,
 * sampled every control step from 1 s on (the run's first NDEM steps past it); the setpoints
 * the laws are given are the schedule's. */
static void fl_rows(const char *vname, const shoal_vehicle *v) {
    fl_case *c = malloc(sizeof *c);
    shoal_ctrl_config cfg;
    shoal_ctrl_config_default(&cfg);
    for (int l = 0; l < SHOAL_CTRL_NLOOP; l++) cfg.scheme[l] = SHOAL_CTRL_FL;
    static shoal_ctrl_design d;
    shoal_ctrl_run_def run;
    shoal_ctrl_run_def_default(&run);
    run.duration_s = 1.0 + NDEM * run.dt_s + 1.0;
    run.x0[2] = 2.0;
    run.x0[7] = 1.5;
    run.act0.n_rps = 10.0;
    shoal_ctrl_schedule sched = {0};
    sched.n = 2;
    sched.sp[0] = (shoal_ctrl_setpoint){1.5, 5.0, 0.0};
    sched.t_s[1] = 20.0;
    sched.sp[1] = (shoal_ctrl_setpoint){1.5, 5.0, 1.5707963267948966};
    const size_t cap = (size_t)(run.duration_s / run.dt_s) + 8;
    shoal_ctrl_sample *log = malloc(cap * sizeof *log);
    shoal_ctrl_run_result res;
    shoal_error err = {0};
    char buf[1024];
    if (!c || !log || shoal_ctrl_design_make(v, &cfg, &d, &err) ||
        shoal_ctrl_run(v, &d, &run, &sched, log, cap, &res, &err)) {
        fprintf(stderr, "control_bench: %s\n",
                c && log ? shoal_error_format(&err, buf, sizeof buf) : "out of memory");
        exit(1);
    }
    const size_t first = (size_t)(1.0 / run.dt_s);
    if (res.diverged || res.nlog < first + NDEM) {
        fprintf(stderr, "control_bench: the run %s after %zu samples, %zu wanted\n",
                res.diverged ? "diverged" : "stopped", res.nlog, first + (size_t)NDEM);
        exit(1);
    }
    c->v = v;
    c->g = cfg.fl;
    for (size_t j = 0; j < NDEM; j++) {
        const shoal_ctrl_sample *s = &log[first + j];
        double *x = c->x[j];
        memcpy(x, s->pos_m, 3 * sizeof(double));
        shoal_euler_to_quat(s->euler_rad, x + 3);
        memcpy(x + 7, s->nu, 6 * sizeof(double));
        c->act[j] = s->act;
        c->psi[j] = shoal_quat_yaw(x + 3);
        c->u_d[j] = s->sp.u_m_s, c->z_d[j] = s->sp.z_m, c->psi_d[j] = s->sp.psi_rad;
        for (int k = 0; k < SHOAL_NSTATE; k++) c->rx[k][j] = x[k];
        c->ract[0][j] = s->act.delta_r_rad;
        c->ract[1][j] = s->act.delta_s_rad;
        c->ract[2][j] = s->act.n_rps;
        c->zero[j] = 0.0;
    }
    double u_lo = 1e300, u_hi = -1e300, z_lo = 1e300, z_hi = -1e300, th_max = 0.0;
    for (size_t j = 0; j < NDEM; j++) {
        const shoal_ctrl_sample *s = &log[first + j];
        u_lo = s->nu[0] < u_lo ? s->nu[0] : u_lo, u_hi = s->nu[0] > u_hi ? s->nu[0] : u_hi;
        z_lo = s->pos_m[2] < z_lo ? s->pos_m[2] : z_lo;
        z_hi = s->pos_m[2] > z_hi ? s->pos_m[2] : z_hi;
        th_max = fabs(s->euler_rad[1]) > th_max ? fabs(s->euler_rad[1]) : th_max;
    }
    printf("%s: %d states from %.2f s to %.2f s of the run: surge %.2f..%.2f m/s, depth "
           "%.2f..%.2f m, |pitch| up to %.1f deg\n",
           vname, NDEM, log[first].t_s, log[first + NDEM - 1].t_s, u_lo, u_hi, z_lo, z_hi,
           th_max * SHOAL_RAD_TO_DEG);
    free(log);
    for (size_t b = 0; b < NDEM / LANES; b++) {
        shoal_ctrl_fl_lanes_in *in = &c->in[b];
        for (int k = 0; k < SHOAL_NSTATE; k++) in->x[k] = c->rx[k] + b * LANES;
        for (int k = 0; k < 3; k++) in->act[k] = c->ract[k] + b * LANES;
        for (int k = 0; k < 6; k++) in->nu_c[k] = c->zero + b * LANES; /* still water */
        in->psi = c->psi + b * LANES;
        in->u_d = c->u_d + b * LANES, in->z_d = c->z_d + b * LANES;
        in->psi_d = c->psi_d + b * LANES;
    }
    fl_scalar(c);
    memcpy(c->ref, c->out, sizeof c->ref);
    static char group[64];
    snprintf(group, sizeof group, "%s fl", vname);
    char name[64];
    snprintf(name, sizeof name, "%s fl prepare+3 laws", vname);
    add_row(group, name, fl_scalar, fl_check, c, NDEM);
    snprintf(name, sizeof name, "%s fl_lanes (fl.c)", vname);
    add_row(group, name, fl_library, fl_check, c, NDEM);
    snprintf(name, sizeof name, "%s fl body baseline", vname);
    add_row(group, name, fl_body_baseline, fl_check, c, NDEM);
#ifdef BENCH_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) {
        snprintf(name, sizeof name, "%s fl body avx2", vname);
        add_row(group, name, fl_body_avx2, fl_check, c, NDEM);
    }
#endif
}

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
    fl_rows("starfish_sonar", load("vehicle/starfish_sonar.yaml"));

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
           "lane's result against the group's scalar reference (shoal_ctrl_thrust_to_rate's; "
           "the FL prepare + laws' three commands)\n");
    return 0;
}
