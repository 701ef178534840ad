/* test_ctrl_bits.c — the faster forms of control's arithmetic give the earlier forms' bits.
 *
 * 1. The heading wrap skips fmod where fmod returns its argument: against fmod itself.
 * 2. The thrust → rate inversion of many vehicles at once (interleaved, as the fleet runs it)
 *    against one vehicle at a time (as the single-vehicle reference runs it).
 * 3. The feedback-linearisation laws on their shared model evaluation (shoal_ctrl_fl_prepare +
 *    the _at laws, and the plain laws that now call them) give, bit for bit, what the laws gave
 *    with one full shoal_vehicle_deriv per evaluation: five per control step (speed with thrust
 *    off; depth at δs = 0 and 1; heading at δr = 0 and 1). The oracle below is that earlier
 *    form, kept here verbatim but for the angles' sines and cosines, which the laws now take
 *    from the quaternion's rotation matrix (fl.c's header; trig_of below).
 *    Those sines and cosines against libm's sin and cos of the angles, and shoal_arc.h's atan2
 *    and asin against libm's: tests/control/test_arc.c (a tolerance there, not bits).
 * Bit equality, not a tolerance: the
 * fleet and the single-vehicle reference are compared by hash, so the new form must round every
 * operation as the old one did. Random states over the five StarFish configurations, in still
 * water and in a current, with the propeller stopped and the vehicle at rest among them (the
 * no-authority branches).
 */
#include <stdint.h>

#include "shoal_test.h"

#include "ctrl_vehicles.h"
#include "shoal_math.h"
#include "vehicle/control/shoal_ctrl.h"

/* ---- the earlier laws, one shoal_vehicle_deriv per evaluation ---- */

static void nudot(const shoal_vehicle *v, const double x[SHOAL_NSTATE], const shoal_actuators *a,
                  const double nu_c[6], unsigned terms, double out[6]) {
    double xd[SHOAL_NSTATE];
    shoal_vehicle_deriv(v, x, a, nu_c, terms, xd);
    memcpy(out, xd + 7, 6 * sizeof(double));
}

/* sθ, cθ, sφ, cφ from the quaternion (fl.c's header), as the laws take them */
static void trig_of(const double x[SHOAL_NSTATE], double *st, double *ct, double *sp, double *cp) {
    const double *q = x + 3;
    double s = 2.0 * (q[0] * q[2] - q[1] * q[3]);
    s = s > 1.0 ? 1.0 : s;
    s = s < -1.0 ? -1.0 : s;
    *st = s;
    *ct = sqrt((1.0 - s) * (1.0 + s));
    const double r32 = 2.0 * (q[0] * q[1] + q[2] * q[3]),
                 r33 = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
    const double h = sqrt(r32 * r32 + r33 * r33);
    *sp = h > 0.0 ? r32 / h : 0.0;
    *cp = h > 0.0 ? r33 / h : 1.0;
}

static double old_speed(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                        const shoal_actuators *act, const double nu_c[6],
                        const shoal_ctrl_fl_gains *g, double u_d, int *no_authority) {
    double a[6];
    nudot(v, x, act, nu_c, SHOAL_TERM_ALL & ~SHOAL_TERM_THRUST, a);
    const double b = v->mass_inverse[0];
    *no_authority = !(fabs(b) > 1e-9);
    if (*no_authority) return 0.0;
    const double u_r = nu_c ? x[7] - nu_c[0] : x[7];
    const double udot_d = -g->lambda1 * (u_r - u_d);
    return (udot_d - a[0]) / b;
}

static double old_depth(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                        const shoal_actuators *act, const double nu_c[6],
                        const shoal_ctrl_fl_gains *g, double z_d, int *no_authority) {
    const double u = x[7], q = x[11];
    double sth, cth, sph, cph;
    trig_of(x, &sth, &cth, &sph, &cph);
    double xd[SHOAL_NSTATE];
    shoal_actuators a0 = *act;
    a0.delta_s_rad = 0.0;
    shoal_vehicle_deriv(v, x, &a0, nu_c, SHOAL_TERM_ALL, xd);
    const double zdot = xd[2];
    const double aq = xd[11];
    shoal_actuators a1 = a0;
    a1.delta_s_rad = 1.0;
    double n1[6];
    nudot(v, x, &a1, nu_c, SHOAL_TERM_ALL, n1);
    const double bq = n1[4] - aq;
    const double uc = u * cth;
    *no_authority = !(fabs(bq) > 1e-9) || !(fabs(uc) > 1e-6);
    if (*no_authority) return 0.0;
    const double zdd = -uc * q;
    const double zddd_d = -g->lambda21 * zdd - g->lambda22 * zdot - g->lambda23 * (x[2] - z_d);
    const double qdot_d = (u * sth * q * q - zddd_d) / uc;
    return (qdot_d - aq) / bq;
}

static double old_heading(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                          const shoal_actuators *act, const double nu_c[6],
                          const shoal_ctrl_fl_gains *g, double psi_d, int *no_authority) {
    double eul[3];
    shoal_quat_to_euler(x + 3, eul);
    const double psi = eul[2], q = x[11], r = x[12];
    double sth, cth, sph, cph;
    trig_of(x, &sth, &cth, &sph, &cph);
    shoal_actuators a0 = *act, a1;
    a0.delta_r_rad = 0.0;
    a1 = a0;
    a1.delta_r_rad = 1.0;
    double n0[6], n1[6];
    nudot(v, x, &a0, nu_c, SHOAL_TERM_ALL, n0);
    nudot(v, x, &a1, nu_c, SHOAL_TERM_ALL, n1);
    const double ar = n0[5], br = n1[5] - n0[5];
    const double k = cph / cth;
    *no_authority = !(fabs(br * k) > 1e-9);
    if (*no_authority) return 0.0;
    const double psidot = (q * sph + r * cph) / cth;
    const double e = shoal_ctrl_wrap_pi(psi - psi_d);
    const double psidd_d = -g->lambda31 * psidot - g->lambda32 * e;
    return (psidd_d / k - ar) / br;
}

/* ---- random states ---- */

static uint64_t rng = 0x9e3779b97f4a7c15ULL; /* this test's seed */
static double uni(double lo, double hi) { return ctrl_uni(&rng, lo, hi); }

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* The earlier wrap: always fmod. */
static double old_wrap(double a) {
    double w = fmod(a + SHOAL_PI, 2.0 * SHOAL_PI);
    if (w < 0.0) w += 2.0 * SHOAL_PI;
    return w - SHOAL_PI;
}

static void check_wrap(void) {
    /* The edges: ±π, ±2π, ±3π and their neighbours (where a + π meets ±2π), ±0, the huge, the
     * non-finite; then random angles over ±20 rad. */
    const double pi = SHOAL_PI;
    const double base[] = {0.0,      -0.0,      pi,     -pi,     2 * pi, -2 * pi,
                           3 * pi,   -3 * pi,   5 * pi, -5 * pi, 1e300,  -1e300,
                           INFINITY, -INFINITY, NAN,    1e-320,  -1e-320};
    int bad = 0, n = 0;
    for (size_t i = 0; i < sizeof base / sizeof base[0]; i++) {
        double a = base[i];
        for (int s = 0; s < 9; s++, n++) { /* 4 doubles below to 4 above */
            double b = a;
            for (int j = s; j < 4; j++) b = nextafter(b, -INFINITY);
            for (int j = 4; j < s; j++) b = nextafter(b, INFINITY);
            const double o = old_wrap(b), w = shoal_ctrl_wrap_pi(b);
            if (!same(o, w) && !(isnan(o) && isnan(w))) {
                if (!bad) printf("  wrap(%.17g): fmod form %.17g, now %.17g\n", b, o, w);
                bad++;
            }
        }
    }
    for (int k = 0; k < 200000; k++, n++) {
        const double b = uni(-20.0, 20.0);
        if (!same(old_wrap(b), shoal_ctrl_wrap_pi(b))) {
            if (!bad)
                printf("  wrap(%.17g): fmod form %.17g, now %.17g\n", b, old_wrap(b),
                       shoal_ctrl_wrap_pi(b));
            bad++;
        }
    }
    char what[96];
    snprintf(what, sizeof what, "wrap to [-pi, pi) bit-equal to the fmod form (%d of %d differ)",
             bad, n);
    CHECK(bad == 0, what);
}

/* 2: chunks of 1..64 vehicles drawn from the StarFish's open-water propeller (K_T of degree 2),
 * REMUS's rated one, a windmilling cubic K_T (Newton does not start on the root), two propellers
 * and none; demands from below zero to above n_max's thrust, surges from −0.5 to 3 m/s. */
static void check_thrust_lanes(const shoal_vehicle *starfish) {
    static shoal_vehicle pool[5];
    pool[0] = *starfish;
    ctrl_remus(&pool[1]);
    pool[2] = *starfish;
    pool[2].prop[0].nkt = 4;
    pool[2].prop[0].kt[3] = -0.05;
    pool[3] = *starfish;
    pool[3].nprop = 2;
    pool[3].prop[1] = pool[1].prop[0];
    ctrl_remus(&pool[4]);
    pool[4].nprop = 0;
    shoal_ctrl_thrust_job job[SHOAL_CTRL_LANES_MAX];
    int bad = 0, n = 0, iterated = 0, sat = 0;
    for (int rep = 0; rep < 3000; rep++) {
        const size_t count = 1 + (size_t)rep % SHOAL_CTRL_LANES_MAX;
        for (size_t i = 0; i < count; i++) {
            job[i].v = &pool[(size_t)uni(0, 5) % 5];
            job[i].u_r_m_s = uni(-0.5, 3.0);
            job[i].T_N = uni(-2.0, 60.0);
            if (i % 29 == 0) job[i].T_N = 0.0;
            job[i].n_rps = NAN;
            job[i].ret = 7;
        }
        shoal_ctrl_thrust_to_rate_lanes(job, count);
        for (size_t i = 0; i < count; i++, n++) {
            double r = NAN;
            const int ret = shoal_ctrl_thrust_to_rate(job[i].v, job[i].u_r_m_s, job[i].T_N, &r);
            iterated += ret == 0 && r > 0.0;
            sat += ret == 1;
            if (ret != job[i].ret || !same(r, job[i].n_rps)) {
                if (!bad)
                    printf("  T = %.17g N at u = %.17g m/s: one at a time %d, %.17g; together "
                           "%d, %.17g\n",
                           job[i].T_N, job[i].u_r_m_s, ret, r, job[i].ret, job[i].n_rps);
                bad++;
            }
        }
    }
    char what[128];
    snprintf(what, sizeof what,
             "thrust -> rate together == one at a time (%d of %d differ; %d iterated, %d "
             "saturated)",
             bad, n, iterated, sat);
    CHECK(bad == 0 && iterated > n / 4 && sat > n / 20, what);
}

int main(void) {
    check_wrap();
    static const char *const files[5] = {"vehicle/starfish_ctd.yaml",
                                         "vehicle/starfish_sidescan.yaml",
                                         "vehicle/starfish_sonar.yaml",
                                         "vehicle/starfish_long.yaml",
                                         "vehicle/starfish_modem.yaml"};
    shoal_ctrl_fl_gains g;
    shoal_ctrl_fl_gains_default(&g);
    const int N = 4000;
    for (int f = 0; f < 5; f++) {
        static shoal_vehicle_def def;
        static shoal_vehicle v;
        shoal_error err = {0};
        REQUIRE(shoal_vehicle_def_load(files[f], &def, &err) == SHOAL_OK &&
                    shoal_vehicle_assemble(&def, &v, &err) == SHOAL_OK,
                files[f]);
        if (f == 0) check_thrust_lanes(&v);
        int bad[3] = {0, 0, 0}, noauth_seen = 0;
        for (int k = 0; k < N; k++) {
            double x[SHOAL_NSTATE];
            x[0] = uni(-500, 500);
            x[1] = uni(-500, 500);
            x[2] = uni(0, 60);
            const double e[3] = {uni(-0.6, 0.6), uni(-0.7, 0.7), uni(-3.2, 3.2)};
            shoal_euler_to_quat(e, x + 3);
            x[7] = uni(-0.3, 2.5);
            for (int j = 8; j < 10; j++) x[j] = uni(-0.3, 0.3);
            for (int j = 10; j < 13; j++) x[j] = uni(-0.5, 0.5);
            shoal_actuators act = {uni(-0.3, 0.3), uni(-0.3, 0.3), uni(0, 25)};
            if (k % 17 == 0) act.n_rps = 0.0;                      /* propeller stopped */
            if (k % 23 == 0) memset(x + 7, 0, 6 * sizeof(double)); /* at rest: no authority */
            double cur[6];
            for (int j = 0; j < 6; j++) cur[j] = j < 3 ? uni(-0.5, 0.5) : 0.0;
            const double *nu_c = k % 2 ? cur : NULL;
            const double u_d = uni(0.5, 2.0), z_d = uni(0, 60), psi_d = uni(-3.2, 3.2);

            int na_o[3], na_n[3], na_w[3];
            const double o[3] = {old_speed(&v, x, &act, nu_c, &g, u_d, &na_o[0]),
                                 old_depth(&v, x, &act, nu_c, &g, z_d, &na_o[1]),
                                 old_heading(&v, x, &act, nu_c, &g, psi_d, &na_o[2])};
            shoal_ctrl_fl_eval ev;
            shoal_ctrl_fl_prepare(&v, x, &act, nu_c, &ev);
            const double psi = shoal_quat_yaw(x + 3);
            const double n[3] = {shoal_ctrl_fl_speed_at(&v, &ev, &act, &g, u_d, &na_n[0]),
                                 shoal_ctrl_fl_depth_at(&v, &ev, x, &act, &g, z_d, &na_n[1]),
                                 shoal_ctrl_fl_heading_at(&v, &ev, x, psi, &act, &g, psi_d,
                                                          &na_n[2])};
            const double w[3] = {shoal_ctrl_fl_speed(&v, x, &act, nu_c, &g, u_d, &na_w[0]),
                                 shoal_ctrl_fl_depth(&v, x, &act, nu_c, &g, z_d, &na_w[1]),
                                 shoal_ctrl_fl_heading(&v, x, &act, nu_c, &g, psi_d, &na_w[2])};
            for (int l = 0; l < 3; l++) {
                if (!same(o[l], n[l]) || !same(o[l], w[l]) || na_o[l] != na_n[l] ||
                    na_o[l] != na_w[l]) {
                    if (!bad[l])
                        printf("  %s loop %d state %d: old %.17g (no authority %d), shared %.17g "
                               "(%d), plain %.17g (%d)\n",
                               files[f], l, k, o[l], na_o[l], n[l], na_n[l], w[l], na_w[l]);
                    bad[l]++;
                }
                noauth_seen += na_o[l];
            }
        }
        char what[160];
        snprintf(what, sizeof what,
                 "%s: speed, depth, heading laws bit-equal over %d states "
                 "(mismatches %d %d %d)",
                 files[f], N, bad[0], bad[1], bad[2]);
        CHECK(bad[0] == 0 && bad[1] == 0 && bad[2] == 0, what);
        snprintf(what, sizeof what, "%s: the no-authority branch was taken (%d times)", files[f],
                 noauth_seen);
        CHECK(noauth_seen > 0, what);
    }
    return shoal_test_finish("control_test_ctrl_bits");
}
