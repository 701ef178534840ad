/* fl_bench.c — the cost per lane of the feedback-linearisation laws (prepare + speed, depth and
 * heading) one lane at a time, as the single-vehicle step runs them, against
 * vehicle/control/fl_lanes.h's body over 64 lanes of one vehicle: through fl.c's
 * shoal_ctrl_fl_lanes and as this file's own baseline and AVX2 copies (compiled as
 * fleet/fleet_step.c compiles its per-instruction-set bodies). The states are starfish_sonar's
 * (the mixed fleet's FL vehicle) flying the dive-and-turn at 1.5 m/s (bench_common.h's: from 2 m
 * to 5 m, +90° at 20 s) under FL on every loop, sampled from a closed-loop run in still water.
 * One table, one row per function: ns per lane (the median of the rounds, the rows interleaved
 * within each round so that a shared machine's load falls on all of them alike) and the ratio to
 * the scalar row. Asserts nothing; it does say whether every row gave the scalar laws' bits.
 *   fl_bench [--rounds R (7)] [--ms MS per row and round (20)] [--only SUBSTRING]
 * Run from the repository root. */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "vehicle/control/fl_lanes.h"
#include "vehicle/control/shoal_ctrl.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BENCH_X86 1
#endif

enum { LANES = SHOAL_CTRL_LANES_MAX, NDEM = 64 * LANES, MAX_ROWS = 16, MAX_ROUNDS = 99 };

/* ---------------------------------------------------------------- the table */

typedef struct bench_row {
    char name[64];
    void (*once)(void *arg);
    size_t (*check)(void *arg);
    void *arg;
    size_t lanes;
    double ns[MAX_ROUNDS];
    size_t bad; /* lanes that differed, over every round */
} bench_row;

static bench_row rows[MAX_ROWS];
static int nrows;

static void add_row(const char *name, void (*once)(void *), size_t (*check)(void *), void *arg,
                    size_t lanes) {
    if (nrows == MAX_ROWS) {
        fprintf(stderr, "fl_bench: more than %d rows\n", MAX_ROWS);
        exit(1);
    }
    bench_row *r = &rows[nrows++];
    snprintf(r->name, sizeof r->name, "%s", name);
    r->once = once;
    r->check = check;
    r->arg = arg;
    r->lanes = lanes;
}

static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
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
        fprintf(stderr, "fl_bench: %s\n",
                c && log ? shoal_error_format(&err, buf, sizeof buf) : "out of memory");
        exit(1);
    }
    const size_t first = (size_t)(1.0 / run.dt_s);
    if (res.diverged || res.nlog < first + NDEM) {
        fprintf(stderr, "fl_bench: the run %s after %zu samples, %zu wanted\n",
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
    char name[64];
    snprintf(name, sizeof name, "%s fl prepare+3 laws", vname);
    add_row(name, fl_scalar, fl_check, c, NDEM);
    snprintf(name, sizeof name, "%s fl_lanes (fl.c)", vname);
    add_row(name, fl_library, fl_check, c, NDEM);
    snprintf(name, sizeof name, "%s fl_lanes_body baseline", vname);
    add_row(name, fl_body_baseline, fl_check, c, NDEM);
#ifdef BENCH_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) {
        snprintf(name, sizeof name, "%s fl_lanes_body avx2", vname);
        add_row(name, fl_body_avx2, fl_check, c, NDEM);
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
        fprintf(stderr, "fl_bench: %s (run from the repository root)\n",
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
            fprintf(stderr, "usage: fl_bench [--rounds R] [--ms MS] [--only SUBSTRING]\n");
            return 2;
        }
    }
    if (rounds < 1 || rounds > MAX_ROUNDS || !(ms > 0.0)) {
        fprintf(stderr, "fl_bench: --rounds 1..%d, --ms > 0\n", MAX_ROUNDS);
        return 2;
    }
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

    printf("fl_bench: %d rounds of ~%.0f ms per row, median; load average %.2f\n", rounds, ms,
           bench_loadavg());
    printf("%-40s %10s %10s %s\n", "function", "ns/lane", "vs first", "bits");
    double first = 0.0;
    for (int r = 0; r < nrows; r++) {
        if (only && !strstr(rows[r].name, only)) continue;
        qsort(rows[r].ns, (size_t)rounds, sizeof rows[r].ns[0], cmp_double);
        const double med = rows[r].ns[rounds / 2];
        if (first == 0.0) first = med;
        printf("%-40s %10.2f %10.3f %s\n", rows[r].name, med, first / med,
               !rows[r].check ? "-"
               : rows[r].bad  ? "DIFFER"
                              : "same");
    }
    printf("\nvs first: the first row's time over this row's (> 1: faster); bits: every lane's "
           "three commands against the scalar prepare + laws'\n");
    return 0;
}
