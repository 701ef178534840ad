/* test_fl_lanes.c — the feedback-linearisation laws over lanes of one vehicle
 * (vehicle/control/fl_lanes.h) give every lane the bits the scalar laws give it:
 * shoal_ctrl_fl_prepare + shoal_ctrl_fl_{speed,depth,heading}_at, lane by lane.
 *
 * Bit equality (memcmp), not a tolerance: the fleet and the single-vehicle reference are compared
 * by hash. Three builds of the lanes' body are checked: the library's (shoal_ctrl_fl_lanes, the
 * baseline instruction set), a baseline copy compiled here, and a target("avx2") copy compiled
 * here when the CPU has AVX2 (the copies the fleet makes; this file has the fleet stepper's
 * -fno-math-errno -fno-trapping-math, tests/CMakeLists.txt, so the copies vectorise as there).
 * The vehicles: the five StarFish configurations (open-water propeller), REMUS 100 in both files
 * (remus100_prestero.yaml: Prestero's rated propeller), one with (M⁻¹)₁₁ ≈ 0, where the speed
 * law has no authority, and one whose (M_RB + M_A)⁻¹ has no zero entry, so every law reads every
 * τ component (the StarFish's inverse decouples (u, w, q) from (v, p, r)). Lane counts 1, 3, 4, 5, 63, 64 (whole vectors, remainders, one lane);
 * each call's lanes are different random states:
 *   attitudes anywhere (roll, pitch to ±90°, heading), pitch a hair off ±90°, pitch exactly ±90°
 *   (cθ = 0 and R₃₂ = R₃₃ = 0: the h = 0 select), a quaternion slightly off unit length past
 *   ±90° (sθ's clamps), exactly level;
 *   surges through −0.5..2.5 m/s, exactly 0, 1e-7 m/s (the depth law's u cθ test), at rest
 *   (every law without authority);
 *   currents zero (and then also against the scalar laws with no current, NULL) and not;
 *   fins anywhere in ±0.5 rad, ±0; propeller rates −5..30 rev/s and exactly 0;
 *   heading setpoints within ±π of the heading and beyond ±2π (the wrap's fmod lanes).
 * The loops on in all eight combinations; every output of a loop that is off, and every output
 * past count, must keep its sentinel. Counters check that each branch was taken.
 */
#include <stdint.h>

#include "shoal_test.h"

#include "ctrl_vehicles.h"
#include "shoal_math.h"
#include "vehicle/control/fl_lanes.h"
#include "vehicle/control/shoal_ctrl.h"

enum { NL = SHOAL_CTRL_LANES_MAX };

typedef void (*lanes_fn)(const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, int on_speed,
                         int on_depth, int on_heading, size_t count,
                         const shoal_ctrl_fl_lanes_in *in, double *T_N, double *ds_rad,
                         double *dr_rad);

static void lanes_here(const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, int on_speed,
                       int on_depth, int on_heading, size_t count, const shoal_ctrl_fl_lanes_in *in,
                       double *T_N, double *ds_rad, double *dr_rad) {
    shoal_ctrl_fl_lanes_body(v, g, on_speed, on_depth, on_heading, count, in, T_N, ds_rad, dr_rad);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define TEST_X86 1
__attribute__((target("avx2"), flatten)) static void
lanes_avx2(const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, int on_speed, int on_depth,
           int on_heading, size_t count, const shoal_ctrl_fl_lanes_in *in, double *T_N,
           double *ds_rad, double *dr_rad) {
    shoal_ctrl_fl_lanes_body(v, g, on_speed, on_depth, on_heading, count, in, T_N, ds_rad, dr_rad);
}
#endif

/* ---- random states ---- */

static uint64_t rng = 0x2207f1a9e5c3b1d7ULL; /* this test's seed */
static double uni(double lo, double hi) { return ctrl_uni(&rng, lo, hi); }
static int pick(int n) { return (int)uni(0.0, (double)n) % n; }

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* A sentinel no law returns: a NaN with a payload of its own. */
static double sentinel(void) {
    const uint64_t bits = 0x7ff4deadbeef2207ULL;
    double d;
    memcpy(&d, &bits, sizeof d);
    return d;
}

/* One lane's inputs, in the scalar laws' layout. */
typedef struct lane {
    double x[SHOAL_NSTATE];
    shoal_actuators act;
    double nu_c[6];
    int still; /* nu_c is zero */
    double psi, u_d, z_d, psi_d;
} lane;

typedef struct counters {
    long lanes, noauth[3], level, pitch90, clamped, fmod_lanes, n_zero, still;
} counters;

static void random_lane(lane *L, counters *cnt) {
    double *x = L->x;
    x[0] = uni(-500, 500);
    x[1] = uni(-500, 500);
    x[2] = uni(0, 80);
    const int att = pick(10);
    if (att == 0) { /* exactly level */
        x[3] = 1.0, x[4] = x[5] = x[6] = 0.0;
        cnt->level++;
    } else if (att == 1) {
        /* pitch exactly ±90°: (½, ½, ±½, ∓½) gives sθ = ±1, R₃₂ = 2(wx + yz) = 0 and
         * R₃₃ = 1 − 2(x² + y²) = 0, every product exact */
        const double s = pick(2) ? 0.5 : -0.5;
        x[3] = 0.5, x[4] = 0.5, x[5] = s, x[6] = -s;
        cnt->pitch90++;
    } else if (att == 2) { /* the same a little off unit length: 2(wy − xz) past ±1, clamped */
        const double s = pick(2) ? 0.5 : -0.5, k = 1.0 + uni(1e-13, 1e-9);
        x[3] = 0.5 * k, x[4] = 0.5 * k, x[5] = s * k, x[6] = -s * k;
        cnt->clamped++;
    } else {
        double e[3] = {uni(-SHOAL_PI, SHOAL_PI), uni(-0.5 * SHOAL_PI, 0.5 * SHOAL_PI),
                       uni(-SHOAL_PI, SHOAL_PI)};
        if (att == 3) e[1] = (pick(2) ? 1.0 : -1.0) * (0.5 * SHOAL_PI - uni(0.0, 1e-6));
        if (att >= 6) e[0] = uni(-0.6, 0.6), e[1] = uni(-0.7, 0.7); /* flown attitudes */
        shoal_euler_to_quat(e, x + 3);
    }
    x[7] = uni(-0.5, 2.5);
    for (int j = 8; j < 10; j++) x[j] = uni(-0.3, 0.3);
    for (int j = 10; j < 13; j++) x[j] = uni(-0.5, 0.5);
    const int spd = pick(12);
    if (spd == 0) x[7] = 0.0;
    if (spd == 1) x[7] = pick(2) ? 1e-7 : -1e-7;
    if (spd == 2) memset(x + 7, 0, 6 * sizeof(double)); /* at rest: no authority */
    L->act.delta_r_rad = uni(-0.5, 0.5);
    L->act.delta_s_rad = uni(-0.5, 0.5);
    L->act.n_rps = uni(-5.0, 30.0);
    if (pick(8) == 0) L->act.n_rps = 0.0, cnt->n_zero++;
    if (pick(16) == 0) L->act.delta_r_rad = pick(2) ? 0.0 : -0.0;
    if (pick(16) == 0) L->act.delta_s_rad = pick(2) ? 0.0 : -0.0;
    L->still = pick(2);
    for (int j = 0; j < 6; j++)
        L->nu_c[j] = L->still ? 0.0 : (j < 3 ? uni(-0.5, 0.5) : pick(4) ? 0.0 : uni(-0.1, 0.1));
    cnt->still += L->still;
    L->psi = shoal_quat_yaw(x + 3);
    L->u_d = uni(-0.5, 2.5);
    L->z_d = uni(0, 80);
    L->psi_d = pick(4) ? L->psi + uni(-3.3, 3.3) : uni(-14.0, 14.0);
    const double y = (L->psi - L->psi_d) + SHOAL_PI;
    cnt->fmod_lanes += !(fabs(y) < 2.0 * SHOAL_PI);
    cnt->lanes++;
}

/* The scalar laws of one lane, with the current as given and, for a still lane, also with none
 * (NULL), which must agree. */
static int scalar_laws(const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, const lane *L,
                       double out[3], int na[3]) {
    shoal_ctrl_fl_eval e;
    shoal_ctrl_fl_prepare(v, L->x, &L->act, L->nu_c, &e);
    out[0] = shoal_ctrl_fl_speed_at(v, &e, &L->act, g, L->u_d, &na[0]);
    out[1] = shoal_ctrl_fl_depth_at(v, &e, L->x, &L->act, g, L->z_d, &na[1]);
    out[2] = shoal_ctrl_fl_heading_at(v, &e, L->x, L->psi, &L->act, g, L->psi_d, &na[2]);
    if (!L->still) return 1;
    int na0[3];
    shoal_ctrl_fl_prepare(v, L->x, &L->act, NULL, &e);
    const double o0[3] = {shoal_ctrl_fl_speed_at(v, &e, &L->act, g, L->u_d, &na0[0]),
                          shoal_ctrl_fl_depth_at(v, &e, L->x, &L->act, g, L->z_d, &na0[1]),
                          shoal_ctrl_fl_heading_at(v, &e, L->x, L->psi, &L->act, g, L->psi_d,
                                                   &na0[2])};
    return same(o0[0], out[0]) && same(o0[1], out[1]) && same(o0[2], out[2]);
}

/* The lanes' rows (SoA) of lanes L[0..count). */
typedef struct rows {
    double x[SHOAL_NSTATE][NL], act[3][NL], nu_c[6][NL], psi[NL], u_d[NL], z_d[NL], psi_d[NL];
} rows;

static void to_rows(const lane *L, size_t count, rows *R, shoal_ctrl_fl_lanes_in *in) {
    for (size_t j = 0; j < count; j++) {
        for (int k = 0; k < SHOAL_NSTATE; k++) R->x[k][j] = L[j].x[k];
        R->act[0][j] = L[j].act.delta_r_rad;
        R->act[1][j] = L[j].act.delta_s_rad;
        R->act[2][j] = L[j].act.n_rps;
        for (int k = 0; k < 6; k++) R->nu_c[k][j] = L[j].nu_c[k];
        R->psi[j] = L[j].psi, R->u_d[j] = L[j].u_d, R->z_d[j] = L[j].z_d;
        R->psi_d[j] = L[j].psi_d;
    }
    for (int k = 0; k < SHOAL_NSTATE; k++) in->x[k] = R->x[k];
    for (int k = 0; k < 3; k++) in->act[k] = R->act[k];
    for (int k = 0; k < 6; k++) in->nu_c[k] = R->nu_c[k];
    in->psi = R->psi, in->u_d = R->u_d, in->z_d = R->z_d, in->psi_d = R->psi_d;
}

static const char *const loop_name[3] = {"speed", "depth", "heading"};

/* One vehicle: reps calls of each count, each through every build, all eight on-combinations.
 * Returns the mismatches. */
static long check_vehicle(const char *name, const shoal_vehicle *v, const shoal_ctrl_fl_gains *g,
                          const lanes_fn *fn, const char *const *fn_name, int nfn, int reps,
                          counters *cnt) {
    static const size_t counts[] = {1, 3, 4, 5, 63, 64};
    static lane L[NL];
    static rows R;
    long bad = 0, null_bad = 0;
    for (int rep = 0; rep < reps; rep++) {
        for (size_t ci = 0; ci < sizeof counts / sizeof counts[0]; ci++) {
            const size_t count = counts[ci];
            double want[3][NL];
            for (size_t j = 0; j < count; j++) {
                random_lane(&L[j], cnt);
                double o[3];
                int na[3];
                if (!scalar_laws(v, g, &L[j], o, na)) null_bad++;
                for (int l = 0; l < 3; l++) want[l][j] = o[l], cnt->noauth[l] += na[l];
            }
            shoal_ctrl_fl_lanes_in in;
            to_rows(L, count, &R, &in);
            for (int f = 0; f < nfn; f++) {
                for (int on = 0; on < 8; on++) {
                    const int ons[3] = {on & 1, (on >> 1) & 1, (on >> 2) & 1};
                    double got[3][NL];
                    for (int l = 0; l < 3; l++)
                        for (size_t j = 0; j < NL; j++) got[l][j] = sentinel();
                    fn[f](v, g, ons[0], ons[1], ons[2], count, &in, got[0], got[1], got[2]);
                    for (int l = 0; l < 3; l++) {
                        for (size_t j = 0; j < NL; j++) {
                            const int written = ons[l] && j < count;
                            const double w = written ? want[l][j] : sentinel();
                            if (same(got[l][j], w)) continue;
                            if (bad < 3)
                                printf("  %s, %s build, loops on %d%d%d, count %zu, lane %zu, "
                                       "%s: got %.17g, want %.17g%s\n",
                                       name, fn_name[f], ons[0], ons[1], ons[2], count, j,
                                       loop_name[l], got[l][j], w,
                                       written ? "" : " (the sentinel: not to be written)");
                            bad++;
                        }
                    }
                }
            }
        }
    }
    char what[400];
    snprintf(what, sizeof what,
             "%s: with no current (NULL) the scalar laws give the bits they give with zeros "
             "(%ld lanes differ)",
             name, null_bad);
    CHECK(null_bad == 0, what);
    return bad;
}

static void load(const char *path, shoal_vehicle *v) {
    static shoal_vehicle_def def;
    shoal_error err = {0};
    REQUIRE(shoal_vehicle_def_load(path, &def, &err) == SHOAL_OK &&
                shoal_vehicle_assemble(&def, v, &err) == SHOAL_OK,
            path);
}

int main(void) {
    lanes_fn fn[3] = {shoal_ctrl_fl_lanes, lanes_here, NULL};
    const char *fn_name[3] = {"library", "baseline", "avx2"};
    int nfn = 2;
#ifdef TEST_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2"))
        fn[nfn++] = lanes_avx2;
    else
        printf("test_fl_lanes: this CPU has no AVX2: the baseline builds only\n");
#else
    printf("test_fl_lanes: not x86-64 with GCC: the baseline builds only\n");
#endif
    const char *const *files = ctrl_vehicle_files;
    const int nfile = (int)(sizeof ctrl_vehicle_files / sizeof ctrl_vehicle_files[0]);
    int rated = 0, open_water = 0;
    for (int f = 0; f <= nfile + 1; f++) {
        static shoal_vehicle v;
        char name[160];
        if (f < nfile) {
            load(files[f], &v);
            snprintf(name, sizeof name, "%s", files[f]);
        } else if (f == nfile + 1) {
            /* Every τ component reaching every law: the StarFish's (M_RB + M_A)⁻¹ couples only
             * (u, w, q) and (v, p, r), so the speed and depth laws multiply τ_Y, τ_K, τ_N by an
             * exact 0 and would not see their bits. A CG off the centre line and products of
             * inertia (numbers of this test's choosing) fill all 36 entries of the inverse. */
            load("vehicle/starfish_sonar.yaml", &v);
            v.rg_m[0] += 0.004, v.rg_m[1] = 0.006;
            v.inertia_kgm2[1] = v.inertia_kgm2[3] = -0.03;
            v.inertia_kgm2[2] = v.inertia_kgm2[6] = 0.05;
            v.inertia_kgm2[5] = v.inertia_kgm2[7] = -0.02;
            shoal_error err = {0};
            REQUIRE(shoal_vehicle_mass_matrix(&v, &err) == SHOAL_OK, "the coupled mass matrix");
            int dense = 0;
            for (int i = 0; i < 36; i++) dense += v.mass_inverse[i] != 0.0;
            CHECK_ABS(dense, 36, 0, "the coupled vehicle's inverse mass matrix has no zero entry");
            snprintf(name, sizeof name, "starfish_sonar with y_G and products of inertia");
        } else {
            /* the speed law without authority: (M⁻¹)₁₁ below 1e-9 (a vehicle no loader makes) */
            load("vehicle/starfish_sonar.yaml", &v);
            v.mass_inverse[0] = 1e-12;
            snprintf(name, sizeof name, "starfish_sonar with (M^-1)_11 = 1e-12");
        }
        for (int k = 0; k < v.nprop && k < 2; k++) rated += v.prop[k].rated != 0;
        for (int k = 0; k < v.nprop && k < 2; k++) open_water += v.prop[k].rated == 0;
        shoal_ctrl_fl_gains g;
        shoal_ctrl_fl_gains_default(&g);
        counters cnt = {0};
        long bad = check_vehicle(name, &v, &g, fn, fn_name, nfn, 80, &cnt);
        /* and gains of its own (any positive λ's: the laws' arithmetic is the same) */
        g.lambda1 = uni(0.05, 2.0), g.lambda21 = uni(1.0, 10.0), g.lambda22 = uni(1.0, 10.0);
        g.lambda23 = uni(0.1, 2.0), g.lambda31 = uni(0.5, 3.0), g.lambda32 = uni(0.1, 1.0);
        bad += check_vehicle(name, &v, &g, fn, fn_name, nfn, 20, &cnt);
        printf("%s: %ld lanes x %d builds x 8 loop sets; no authority speed %ld depth %ld "
               "heading %ld; level %ld, pitch exactly 90 deg %ld, clamped %ld; fmod wraps %ld; "
               "n = 0 %ld; still water %ld\n",
               name, cnt.lanes, nfn, cnt.noauth[0], cnt.noauth[1], cnt.noauth[2], cnt.level,
               cnt.pitch90, cnt.clamped, cnt.fmod_lanes, cnt.n_zero, cnt.still);
        char what[512];
        snprintf(what, sizeof what,
                 "%s: every lane of every build equals the scalar prepare + laws, bit for bit, "
                 "and nothing else is written (%ld outputs differ)",
                 name, bad);
        CHECK(bad == 0, what);
        snprintf(what, sizeof what,
                 "%s: the depth and heading laws' no-authority branches, the exact level and "
                 "90-degree attitudes, the clamps, the fmod wraps, n = 0 and still water were "
                 "all taken",
                 name);
        CHECK(cnt.noauth[1] > 0 && cnt.noauth[2] > 0 && cnt.level > 0 && cnt.pitch90 > 0 &&
                  cnt.clamped > 0 && cnt.fmod_lanes > 0 && cnt.n_zero > 0 && cnt.still > 0,
              what);
        if (f == nfile) {
            snprintf(what, sizeof what, "%s: the speed law's no-authority branch was taken", name);
            CHECK(cnt.noauth[0] == cnt.lanes, what);
        }
    }
    CHECK(rated > 0 && open_water > 0, "both propeller forms (rated, open-water) were stepped");
    return shoal_test_finish("control_test_fl_lanes");
}
