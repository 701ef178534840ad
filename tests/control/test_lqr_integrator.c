/* test_lqr_integrator.c — the optional extra integrator of the LQR loops,
 * for disturbance rejection, off by default.
 *
 * Each loop ẋ = A x + B u with tracked output y = C x is augmented with ξ̇ = y − y_d and designed
 * by the same CARE (SLICOT SB02MD) on [x, ξ], Q_aug = diag(Q, Q_int). Checked here:
 *   - off by default, and then bit-identical to the design and the runs before it existed;
 *   - the augmented pairs are controllable (rank n + 1), CARE residual < 1e-9, closed-loop poles
 *     in the left half-plane on StarFish (vehicle/starfish_ctd.yaml) and Prestero's REMUS, also
 *     on the full model's Jacobian;
 *   - hand-derived gains: |K_ξ| = √(Q_int/R) for every loop, and the speed loop's closed form;
 *   - anti-windup: ξ frozen while the actuator saturates and ξ would push it further;
 *   - the point of it: under constant disturbances (net buoyancy W − B ≠ 0, the propeller's roll
 *     torque) the plain LQR holds a steady-state error in depth, speed and heading, which a
 *     linearisation of the full model predicts, and the integrators remove it.
 * Needs SHOAL_CLI (set by ctest) for the control-file checks at the end. */
#define _POSIX_C_SOURCE 200809L
#include "shoal_test.h"

#include <stddef.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ctrl_vehicles.h"
#include "vehicle/control/shoal_ctrl.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* Same tolerance as test_lqr.c: the Schur method is backward stable and these 2–4 state
 * problems are well conditioned, so closed forms hold to a few ulps × cond. */
#define TOL_K 1e-9

#define CHECK_BITS(got, want, what)                                                        \
    do {                                                                                   \
        double g_ = (got), w_ = (want);                                                    \
        shoal_test_checks++;                                                               \
        if (memcmp(&g_, &w_, sizeof g_) != 0) {                                            \
            shoal_test_failures++;                                                         \
            fprintf(stderr, "%s:%d: FAIL %s: got %a, want %a (bit-identical)\n", __FILE__, \
                    __LINE__, (what), g_, w_);                                             \
        }                                                                                  \
    } while (0)

static shoal_vehicle_def def_sf, def_rm;
static shoal_vehicle sf, rm; /* StarFish ctd, Prestero's REMUS (vehicle/remus100_prestero.yaml) */

static int load(const char *path, shoal_vehicle_def *def, shoal_vehicle *v) {
    shoal_error err = {0};
    if (shoal_vehicle_def_load(path, def, &err) != SHOAL_OK ||
        shoal_vehicle_assemble(def, v, &err) != SHOAL_OK) {
        fprintf(stderr, "%s: %s\n", path, err.msg);
        return 0;
    }
    return 1;
}

static void all_integrators(shoal_ctrl_config *c) {
    shoal_ctrl_config_default(c);
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) c->lqr.integrator[i] = 1;
}

/* ---- off by default, and bit-identical to before ---- */

/* The capture run (a 5 m dive from the surface, a 1 rad heading step at 30 s, 60 s; LQR on every
 * loop) whose end state was recorded before the integrator existed. */
static shoal_ctrl_sample cap_log[6100];
static void capture_run(const shoal_vehicle *v, const shoal_ctrl_design *d, double out[5]) {
    shoal_ctrl_run_def r;
    shoal_ctrl_run_def_default(&r);
    r.duration_s = 60.0;
    r.x0[7] = 1.5;
    shoal_ctrl_thrust_to_rate(v, 1.5, d->lin.T_trim_N, &r.act0.n_rps);
    shoal_ctrl_schedule s = {0};
    s.n = 2;
    s.sp[0].u_m_s = 1.5;
    s.sp[0].z_m = 5.0;
    s.t_s[1] = 30.0;
    s.sp[1] = s.sp[0];
    s.sp[1].psi_rad = 1.0;
    shoal_ctrl_run_result res;
    REQUIRE(shoal_ctrl_run(v, d, &r, &s, cap_log, 6100, &res, NULL) == SHOAL_OK, "capture run");
    REQUIRE(res.nlog == 6001, "capture run length");
    const shoal_ctrl_sample *e = &cap_log[res.nlog - 1];
    out[0] = e->pos_m[2];
    out[1] = e->euler_rad[1];
    out[2] = e->euler_rad[2];
    out[3] = e->nu[0];
    out[4] = e->act.delta_s_rad;
}

static void test_default_off(void) {
    shoal_ctrl_lqr_weights w;
    shoal_ctrl_lqr_weights_default(&w);
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++)
        CHECK(w.integrator[i] == 0, "integrator off by default");
    /* Defaults when switched on (lqr.c): a tenth of the tracked output's published weight. */
    CHECK(w.Q_int[0] == 1.0 && w.Q_int[1] == 0.1 && w.Q_int[2] == 0.1, "default Q_int 1, 0.1, 0.1");
    shoal_ctrl_config c;
    shoal_ctrl_config_default(&c);
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) CHECK(c.lqr.integrator[i] == 0, "config: off");
    /* The records below predate reference shaping (on by default since): they are the raw-step
     * form, which shaping off must reproduce bit for bit. */
    c.shaping.enabled = 0;

    /* Recorded with %a from the tree at commit 7d5761a (before the integrator), this machine's
     * Debian 12 SLICOT/LAPACK/BLAS, by the same calls (design_make on the default config, then
     * capture_run). Bit-identity is what "every existing result unchanged" means; a different
     * BLAS may legitimately round differently and then these literals must be re-recorded.
     * The gains K are still those of 7d5761a. The run's end values were re-recorded once, when
     * thrust → propeller rate went from 60 halvings to safeguarded Newton (vehicle/control/
     * thrust.c): the rate moves by at most ~1 ulp (5.8e-16 relative over 2·10⁵ random demands),
     * which 60 s of closed loop carries to at most 2e-13 relative here (θ, ψ, u, δs). They were
 * re-recorded again when the Euler angles' atan2 and asin became vehicle/shoal_arc.h's plain
 * arithmetic (within 2 ulp of libm's; the laws' θ and ψ move by an ulp or two): at most 1.6e-14
 * relative here. Before that the end values were, starfish_ctd: −0x1.d502d40c03716p-7 (θ),
 * 0x1.fd4368744d64dp-1 (ψ), −0x1.e1f49b452d644p-5 (δs), z and u as now; remus100_prestero:
 * 0x1.43ee91d75af72p+2 (z), −0x1.9443e7d581a07p-5 (θ), 0x1.f7a4b92d0bcfap-1 (ψ),
 * 0x1.6fec322c10642p+0 (u), −0x1.5d8168df01de1p-3 (δs). */
    static const struct {
        const char *path;
        shoal_vehicle *v;
        double K[6];   /* K_speed, K_depth[3], K_heading[2] */
        double end[5]; /* z, θ, ψ, u, δs at 60 s */
    } before[2] = {
        {"vehicle/starfish_ctd.yaml",
         &sf,
         {0x1.c169a1ea4f451p-1, -0x1.1bf81afd9fce1p+1, 0x1.0000000000005p+0, -0x1.60d2393399119p+1,
          -0x1.6d22c7e099985p+0, -0x1.ffffffffffffep-1},
         {0x1.413e844b91f2cp+2, -0x1.d502d40c037p-7, 0x1.fd4368744d64ep-1, 0x1.7ce7abd5a4e0dp+0,
          -0x1.e1f49b452d63cp-5}},
        {"vehicle/remus100_prestero.yaml",
         &rm,
         {0x1.e061239cdfccp-1, -0x1.b5d2ce8fa6278p+0, 0x1.0000000000004p+0, -0x1.1b7d5be29c78cp+1,
          -0x1.489503575e7c9p+0, -0x1.ffffffffffff8p-1},
         {0x1.43ee91d75af71p+2, -0x1.9443e7d581a76p-5, 0x1.f7a4b92d0bcf5p-1, 0x1.6fec322c1063fp+0,
          -0x1.5d8168df01de3p-3}},
    };
    for (int k = 0; k < 2; k++) {
        const shoal_vehicle *v = before[k].v;
        shoal_ctrl_design d, di;
        shoal_error err = {0};
        REQUIRE(shoal_ctrl_design_make(v, &c, &d, &err) == SHOAL_OK, "default design");
        const double K[6] = {d.lqr.K_speed,    d.lqr.K_depth[0],   d.lqr.K_depth[1],
                             d.lqr.K_depth[2], d.lqr.K_heading[0], d.lqr.K_heading[1]};
        for (int i = 0; i < 6; i++) CHECK_BITS(K[i], before[k].K[i], before[k].path);
        for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) CHECK(d.lqr.integrator[i] == 0, "design: off");
        int zero = 1;
        for (int i = 0; i < 4; i++) zero &= d.lqr.K_depth_aug[i] == 0.0;
        for (int i = 0; i < 3; i++) zero &= d.lqr.K_heading_aug[i] == 0.0;
        zero &= d.lqr.K_speed_aug[0] == 0.0 && d.lqr.K_speed_aug[1] == 0.0;
        CHECK(zero, "augmented gains zero when off");
        double end[5];
        capture_run(v, &d, end);
        static const char *const nm[5] = {"z", "theta", "psi", "u", "delta_s"};
        char what[160];
        for (int i = 0; i < 5; i++) {
            snprintf(what, sizeof what, "%s: default run's %s at 60 s as before", before[k].path,
                     nm[i]);
            CHECK_BITS(end[i], before[k].end[i], what);
        }
        /* Switching the integrators on leaves the plain design's fields bit-identical (the plain
         * CARE runs first, exactly as before). */
        shoal_ctrl_config ci;
        all_integrators(&ci);
        REQUIRE(shoal_ctrl_design_make(v, &ci, &di, &err) == SHOAL_OK, "integrator design");
        CHECK(memcmp(&d.lqr, &di.lqr, offsetof(shoal_ctrl_lqr_gains, integrator)) == 0,
              "plain gains, poles and residuals unchanged by the integrators");
    }
}

/* ---- the augmented systems ---- */

static void check_design(const shoal_vehicle *v, double U, const double qint[3]) {
    char what[200];
    shoal_ctrl_linear L;
    REQUIRE(shoal_ctrl_linearise(v, U, &L, NULL) == SHOAL_OK, "linearise");
    shoal_ctrl_lqr_weights w;
    shoal_ctrl_lqr_weights_default(&w);
    for (int i = 0; i < 3; i++) {
        w.integrator[i] = 1;
        w.Q_int[i] = qint[i];
    }
    /* Controllability of each augmented pair (rank n + 1; lqr.c: [[A, B], [C, 0]] has
     * determinant −b, U b, b), and its structure [[A, 0], [C, 0]], [B; 0]. */
    static const int n_of[3] = {1, 3, 2}, iy_of[3] = {0, 1, 1};
    const double *Ap[3] = {&L.speed_A, L.depth_A, L.heading_A};
    const double *Bp[3] = {&L.speed_B, L.depth_B, L.heading_B};
    for (int loop = 0; loop < 3; loop++) {
        double Aa[16], Ba[4];
        const int n = n_of[loop], na = shoal_ctrl_lqr_augment(&L, loop, Aa, Ba);
        snprintf(what, sizeof what, "%s U=%.1f %s: n_aug = n + 1", v->name, U,
                 shoal_ctrl_loop_name(loop));
        REQUIRE(na == n + 1, what);
        int ok = Ba[n] == 0.0;
        for (int i = 0; i < n; i++) {
            ok &= Ba[i] == Bp[loop][i] && Aa[i * na + n] == 0.0;
            for (int j = 0; j < n; j++) ok &= Aa[i * na + j] == Ap[loop][i * n + j];
        }
        for (int j = 0; j <= n; j++) ok &= Aa[n * na + j] == (j == iy_of[loop] ? 1.0 : 0.0);
        snprintf(what, sizeof what, "%s U=%.1f %s: A_aug = [[A 0] [C 0]], B_aug = [B; 0]", v->name,
                 U, shoal_ctrl_loop_name(loop));
        CHECK(ok, what);
        snprintf(what, sizeof what, "%s U=%.1f %s: augmented pair controllable (rank %d)", v->name,
                 U, shoal_ctrl_loop_name(loop), na);
        CHECK(shoal_ctrl_rank_ctrb(na, 1, Aa, Ba) == na, what);
    }
    CHECK(shoal_ctrl_lqr_augment(&L, 3, NULL, NULL) == -1, "unknown loop refused");

    shoal_ctrl_lqr_gains g;
    shoal_error err = {0};
    if (shoal_ctrl_lqr_design(&L, &w, &g, &err) != SHOAL_OK) {
        fprintf(stderr, "%s: design failed: %s\n", v->name, err.msg);
        CHECK(0, "augmented design");
        return;
    }
    printf("%-16s U=%.1f q_int %.3g/%.3g/%.3g  K_speed [%.4f %.4f]  K_depth [%.4f %.4f %.4f "
           "%.4f]  K_heading [%.4f %.4f %.4f]\n",
           v->name, U, qint[0], qint[1], qint[2], g.K_speed_aug[0], g.K_speed_aug[1],
           g.K_depth_aug[0], g.K_depth_aug[1], g.K_depth_aug[2], g.K_depth_aug[3],
           g.K_heading_aug[0], g.K_heading_aug[1], g.K_heading_aug[2]);
    printf("%-16s        poles speed %.4f%+.4fi %.4f%+.4fi  depth", "", g.poles_speed_aug_re[0],
           g.poles_speed_aug_im[0], g.poles_speed_aug_re[1], g.poles_speed_aug_im[1]);
    for (int i = 0; i < 4; i++)
        printf(" %.4f%+.4fi", g.poles_depth_aug_re[i], g.poles_depth_aug_im[i]);
    printf("  heading");
    for (int i = 0; i < 3; i++)
        printf(" %.4f%+.4fi", g.poles_heading_aug_re[i], g.poles_heading_aug_im[i]);
    printf("\n");

    snprintf(what, sizeof what, "%s U=%.1f: augmented CARE residuals < 1e-9", v->name, U);
    CHECK(g.residual_speed_aug < 1e-9 && g.residual_depth_aug < 1e-9 &&
              g.residual_heading_aug < 1e-9,
          what);
    int lhp = 1;
    for (int i = 0; i < 2; i++) lhp &= g.poles_speed_aug_re[i] < 0.0;
    for (int i = 0; i < 4; i++) lhp &= g.poles_depth_aug_re[i] < 0.0;
    for (int i = 0; i < 3; i++) lhp &= g.poles_heading_aug_re[i] < 0.0;
    snprintf(what, sizeof what, "%s U=%.1f: augmented closed-loop poles in the LHP", v->name, U);
    CHECK(lhp, what);

    /* ξ's column of A_aug is zero, so the (ξ, ξ) entry of the CARE is Q_int − (BᵀP)_ξ²/R = 0:
     * |K_ξ| = √(Q_int/R), whatever the vehicle. */
    snprintf(what, sizeof what, "%s U=%.1f: |K_xi| = sqrt(Q_int/R), speed", v->name, U);
    CHECK_REL(fabs(g.K_speed_aug[1]), sqrt(qint[0] / w.speed_R), TOL_K, what);
    snprintf(what, sizeof what, "%s U=%.1f: |K_xi| = sqrt(Q_int/R), depth", v->name, U);
    CHECK_REL(fabs(g.K_depth_aug[3]), sqrt(qint[1] / w.depth_R), TOL_K, what);
    snprintf(what, sizeof what, "%s U=%.1f: |K_xi| = sqrt(Q_int/R), heading", v->name, U);
    CHECK_REL(fabs(g.K_heading_aug[2]), sqrt(qint[2] / w.heading_R), TOL_K, what);

    /* Speed by hand: A = [[a 0] [1 0]], B = [b 0]ᵀ, Q = diag(q, q_i), P = [[p1 p2] [p2 p3]],
     * K = [b p1, b p2]/r. Entry (2,2): q_i − r k2² = 0; entry (1,1): 2(a p1 + p2) + q − r k1² = 0,
     * i.e. k1² − (2a/b) k1 − (2 k2/b + q/r) = 0. Stability of s² + (b k1 − a) s + b k2 (b > 0)
     * takes k2 = +√(q_i/r) and the larger root:
     *   k1 = a/b + √((a/b)² + 2 k2/b + q/r) = X_ul + √(X_ul² + 2 (m − X_u̇) k2 + Q/R). */
    const double a = L.speed_A, b = L.speed_B, k2 = sqrt(qint[0] / w.speed_R);
    snprintf(what, sizeof what, "%s U=%.1f: speed k1 closed form", v->name, U);
    CHECK_REL(g.K_speed_aug[0],
              a / b + sqrt(a * a / (b * b) + 2.0 * k2 / b + w.speed_Q / w.speed_R), TOL_K, what);
    snprintf(what, sizeof what, "%s U=%.1f: speed k2 = +sqrt(Q_int/R)", v->name, U);
    CHECK_REL(g.K_speed_aug[1], k2, TOL_K, what);

    /* The same poles from the gains (the design reports A_aug − B_aug K_aug's). */
    double Aa[16], Ba[4], re[4], im[4];
    shoal_ctrl_lqr_augment(&L, SHOAL_CTRL_DEPTH, Aa, Ba);
    REQUIRE(shoal_ctrl_closed_loop_poles(4, 1, Aa, Ba, g.K_depth_aug, re, im, NULL) == SHOAL_OK,
            "poles");
    for (int i = 0; i < 4; i++) CHECK_ABS(re[i], g.poles_depth_aug_re[i], 1e-12, "depth poles");

    /* On the full model's Jacobian (mass-coupled, depth [q z θ] and heading [r ψ] restricted as
     * in test_closed_loop.c), augmented with the same ξ rows: still in the LHP. */
    if (v->mass_matrix[0] > 0.0) {
        shoal_ctrl_jacobian J;
        REQUIRE(shoal_ctrl_jacobian_at(v, U, &J, &err) == SHOAL_OK, "jacobian");
        double Ad[9], Bd[3], Ah[4], Bh[2], Aj[16], Bj[4];
        shoal_ctrl_jacobian_depth(&J, 1, Ad, Bd);
        shoal_ctrl_jacobian_heading(&J, 1, Ah, Bh);
        memset(Aj, 0, sizeof Aj);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) Aj[i * 4 + j] = Ad[i * 3 + j];
            Bj[i] = Bd[i];
        }
        Aj[3 * 4 + 1] = 1.0;
        Bj[3] = 0.0;
        REQUIRE(shoal_ctrl_closed_loop_poles(4, 1, Aj, Bj, g.K_depth_aug, re, im, NULL) == SHOAL_OK,
                "poles");
        lhp = 1;
        for (int i = 0; i < 4; i++) lhp &= re[i] < 0.0;
        printf("%-16s        depth poles on the full model's Jacobian: %.4f%+.4fi %.4f%+.4fi "
               "%.4f%+.4fi %.4f%+.4fi\n",
               "", re[0], im[0], re[1], im[1], re[2], im[2], re[3], im[3]);
        snprintf(what, sizeof what, "%s U=%.1f: depth+xi poles on the Jacobian in the LHP", v->name,
                 U);
        CHECK(lhp, what);
        memset(Aj, 0, sizeof Aj);
        for (int i = 0; i < 2; i++) {
            for (int j = 0; j < 2; j++) Aj[i * 3 + j] = Ah[i * 2 + j];
            Bj[i] = Bh[i];
        }
        Aj[2 * 3 + 1] = 1.0;
        Bj[2] = 0.0;
        REQUIRE(shoal_ctrl_closed_loop_poles(3, 1, Aj, Bj, g.K_heading_aug, re, im, NULL) ==
                    SHOAL_OK,
                "poles");
        lhp = 1;
        for (int i = 0; i < 3; i++) lhp &= re[i] < 0.0;
        snprintf(what, sizeof what, "%s U=%.1f: heading+xi poles on the Jacobian in the LHP",
                 v->name, U);
        CHECK(lhp, what);
    }
}

static void test_augmented(void) {
    /* The default weights, and a spread of other weights (test's choice). */
    static const double q_def[3] = {1.0, 0.1, 0.1}, q_alt[3] = {30.0, 0.005, 2.0};
    const double speeds[3] = {0.5, 1.5, 2.5};
    for (int k = 0; k < 3; k++) {
        check_design(&sf, speeds[k], q_def);
        check_design(&rm, speeds[k], q_def);
        check_design(&sf, speeds[k], q_alt);
    }
    /* Prestero's printed set by hand (ctrl_vehicles.h) and its invented variants, which change
     * every entry of A and B, one with open-loop unstable pitch and yaw. */
    shoal_vehicle v;
    ctrl_remus(&v);
    check_design(&v, 1.5, q_def);
    ctrl_variant_unstable_pitch(&v);
    check_design(&v, 1.5, q_def);
    ctrl_variant_long(&v);
    check_design(&v, 1.5, q_alt);

    /* A zero or non-finite weight on ξ leaves ξ's pole at 0 undetectable: refused, gains
     * untouched. */
    shoal_ctrl_linear L;
    REQUIRE(shoal_ctrl_linearise(&sf, 1.5, &L, NULL) == SHOAL_OK, "linearise");
    shoal_ctrl_lqr_weights w;
    shoal_ctrl_lqr_weights_default(&w);
    w.integrator[SHOAL_CTRL_HEADING] = 1;
    w.Q_int[SHOAL_CTRL_HEADING] = 0.0;
    shoal_ctrl_lqr_gains g;
    g.K_speed = 7.0;
    shoal_error err = {0};
    CHECK(shoal_ctrl_lqr_design(&L, &w, &g, &err) == SHOAL_ERR_RANGE, "Q_int = 0 refused");
    CHECK(strstr(err.msg, "heading") && strstr(err.msg, "q_int"), "message names loop and field");
    CHECK(g.K_speed == 7.0, "gains untouched on failure");
    w.Q_int[SHOAL_CTRL_HEADING] = NAN;
    CHECK(shoal_ctrl_lqr_design(&L, &w, &g, &err) == SHOAL_ERR_RANGE, "Q_int = NaN refused");
}

/* ---- anti-windup ---- */

static void test_antiwindup(void) {
    shoal_ctrl_config c;
    all_integrators(&c);
    c.shaping.enabled = 0; /* raw setpoint steps: the laws see the 5 m and 90° errors at once */
    shoal_ctrl_design d;
    REQUIRE(shoal_ctrl_design_make(&sf, &c, &d, NULL) == SHOAL_OK, "design");
    const double dt = 0.01, Kxd = d.lqr.K_depth_aug[3], Kxh = d.lqr.K_heading_aug[2];
    double x[SHOAL_NSTATE] = {0};
    x[3] = 1.0;
    x[7] = 1.5;
    shoal_actuators act = {0, 0, 0}, cmd;
    shoal_ctrl_thrust_to_rate(&sf, 1.5, d.lin.T_trim_N, &act.n_rps);
    shoal_ctrl_setpoint sp = {1.5, 5.0, 90.0 * DEG};
    shoal_ctrl_state s;

    /* At the surface with the setpoint 5 m down: δs asks K_z·5 m ≈ 8 rad, clamped at +δ_max;
     * e = z − z_d = −5 and −K_ξ e > 0 push the same way: frozen. Heading 90° off: δr clamped at
     * −δ_max, −K_ξ e < 0: frozen too. Speed at the setpoint: not saturated, integrates e = 0. */
    shoal_ctrl_reset(&d, &s);
    shoal_ctrl_step(&d, &sf, &s, x, &act, NULL, &sp, dt, &cmd);
    CHECK(Kxd > 0.0 && Kxh < 0.0, "signs of K_xi (depth +, heading −) as the reasoning assumes");
    CHECK(cmd.delta_s_rad == d.delta_max_rad && cmd.delta_r_rad == -d.delta_max_rad,
          "both fins clamped");
    CHECK(s.lqr_int[SHOAL_CTRL_DEPTH] == 0.0 && s.int_frozen[SHOAL_CTRL_DEPTH] == 1,
          "depth xi frozen while saturated");
    CHECK(s.lqr_int[SHOAL_CTRL_HEADING] == 0.0 && s.int_frozen[SHOAL_CTRL_HEADING] == 1,
          "heading xi frozen while saturated");
    CHECK(s.int_frozen[SHOAL_CTRL_SPEED] == 0, "speed xi not frozen (not saturated)");

    /* Near the setpoint, not saturated: ξ += e dt exactly. */
    x[2] = 5.0 - 0.01;
    sp.psi_rad = 0.0;
    shoal_ctrl_reset(&d, &s);
    shoal_ctrl_step(&d, &sf, &s, x, &act, NULL, &sp, dt, &cmd);
    CHECK(fabs(cmd.delta_s_rad) < d.delta_max_rad, "not saturated near the setpoint");
    CHECK_BITS(s.lqr_int[SHOAL_CTRL_DEPTH], (x[2] - 5.0) * dt, "depth xi = e dt");
    CHECK(s.int_frozen[SHOAL_CTRL_DEPTH] == 0, "not frozen");

    /* Saturated by a wound-up ξ while the error has turned (e > 0): integrating unwinds it, so ξ
     * integrates: ξ = −100 m·s asks δs = +K_ξ·100 m·s ≈ 32 rad (clamped at +δ_max); e = +0.01 m
     * gives −K_ξ e < 0 against the positive excess. */
    x[2] = 5.0 + 0.01;
    shoal_ctrl_reset(&d, &s);
    s.lqr_int[SHOAL_CTRL_DEPTH] = -100.0;
    shoal_ctrl_step(&d, &sf, &s, x, &act, NULL, &sp, dt, &cmd);
    CHECK(cmd.delta_s_rad == d.delta_max_rad, "saturated by xi");
    CHECK_BITS(s.lqr_int[SHOAL_CTRL_DEPTH], -100.0 + (x[2] - 5.0) * dt, "unwinding xi integrates");
    CHECK(s.int_frozen[SHOAL_CTRL_DEPTH] == 0, "unwinding is not frozen");

    /* Speed: far below the setpoint with a wound-up ξ < 0 the thrust demand exceeds what n_max
     * gives (thrust_to_rate saturates high); e = u − u_d < 0 and −K_ξ e > 0: frozen. */
    x[2] = 5.0;
    x[7] = 0.5;
    shoal_ctrl_reset(&d, &s);
    s.lqr_int[SHOAL_CTRL_SPEED] = -1e4;
    shoal_ctrl_step(&d, &sf, &s, x, &act, NULL, &sp, dt, &cmd);
    CHECK(s.saturated[SHOAL_CTRL_SPEED] == 1, "thrust saturated");
    CHECK(s.lqr_int[SHOAL_CTRL_SPEED] == -1e4 && s.int_frozen[SHOAL_CTRL_SPEED] == 1,
          "speed xi frozen while the thrust saturates");

    /* A saturated dive with integrators: stable, fins within limits, and ξ frozen on the steps
     * the stern plane was clamped and pushed deeper (the saturation at the start). */
    shoal_ctrl_run_def r;
    shoal_ctrl_run_def_default(&r);
    r.duration_s = 120.0;
    r.x0[7] = 1.5;
    r.log_every = 10;
    shoal_ctrl_thrust_to_rate(&sf, 1.5, d.lin.T_trim_N, &r.act0.n_rps);
    shoal_ctrl_schedule sch = {0};
    sch.n = 1;
    sch.sp[0].u_m_s = 1.5;
    sch.sp[0].z_m = 5.0;
    shoal_ctrl_run_result res;
    REQUIRE(shoal_ctrl_run(&sf, &d, &r, &sch, cap_log, 6100, &res, NULL) == SHOAL_OK, "dive run");
    double max_ds = 0.0;
    for (size_t i = 0; i < res.nlog; i++) max_ds = fmax(max_ds, fabs(cap_log[i].act.delta_s_rad));
    const double z_end = cap_log[res.nlog - 1].pos_m[2];
    printf("dive 5 m with integrators: stern saturated %lu steps, xi frozen %lu, z(120 s) − 5 = "
           "%.3g m\n",
           res.ctrl.sat_steps[SHOAL_CTRL_DEPTH], res.ctrl.int_frozen[SHOAL_CTRL_DEPTH],
           z_end - 5.0);
    CHECK(!res.diverged, "dive with integrators: no divergence");
    CHECK(max_ds <= d.delta_max_rad, "dive with integrators: stern plane within its limit");
    CHECK(res.ctrl.int_frozen[SHOAL_CTRL_DEPTH] > 0 &&
              res.ctrl.int_frozen[SHOAL_CTRL_DEPTH] <= res.ctrl.sat_steps[SHOAL_CTRL_DEPTH],
          "xi frozen only on saturated steps, and on some");
    /* Settled (2 % band, 0.1 m, is left at ~32 s) and then ~90 s at the depth-integral pole
     * −0.32 1/s: the transient is gone (e^−28); what is left is forced by the undamped roll
     * swing, ~1e-5 m (test_disturbance). 1 mm is far below the plain LQR's 19 mm. */
    CHECK_ABS(z_end, 5.0, 1e-3, "dive with integrators ends at 5 m");
}

/* ---- disturbance rejection ---- */

/* Solve M y = rhs (n ≤ 10) by Gaussian elimination with partial pivoting. Returns 0 if singular. */
static int solve(int n, double *M, double *rhs) {
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(M[i * n + k]) > fabs(M[p * n + k])) p = i;
        if (M[p * n + k] == 0.0) return 0;
        for (int j = 0; j < n; j++) {
            double t = M[k * n + j];
            M[k * n + j] = M[p * n + j];
            M[p * n + j] = t;
        }
        double t = rhs[k];
        rhs[k] = rhs[p];
        rhs[p] = t;
        for (int i = k + 1; i < n; i++) {
            const double f = M[i * n + k] / M[k * n + k];
            for (int j = k; j < n; j++) M[i * n + j] -= f * M[k * n + j];
            rhs[i] -= f * rhs[k];
        }
    }
    for (int k = n - 1; k >= 0; k--) {
        double acc = rhs[k];
        for (int j = k + 1; j < n; j++) acc -= M[k * n + j] * rhs[j];
        rhs[k] = acc / M[k * n + k];
    }
    return 1;
}

#define Z_D 5.0
#define U_D 1.5
enum { NY = 10 }; /* y = [z φ θ ψ u v w p q r] */

static double clampd(double a, double lim) { return a > lim ? lim : (a < -lim ? -lim : a); }

/* The plain-LQR closed loop's vector field on y at the setpoint (Z_D, U_D, ψ_d = 0): the laws of
 * ctrl.c (fins clamped, thrust → rate by thrust_to_rate, as the run does) fed to the full model,
 * ẏ = [ż, Euler rates (Fossen 2.29), ν̇]. x and y do not act back, so they are left out. */
static void closed_loop(const shoal_vehicle *v, const shoal_ctrl_design *d, const double y[NY],
                        double F[NY]) {
    double s13[SHOAL_NSTATE] = {0}, d13[SHOAL_NSTATE];
    s13[2] = y[0];
    shoal_euler_to_quat(&y[1], &s13[3]);
    for (int i = 0; i < 6; i++) s13[7 + i] = y[4 + i];
    const double z = y[0], ph = y[1], th = y[2], psi = y[3], u = y[4];
    const double p = y[7], q = y[8], r = y[9];
    const shoal_ctrl_lqr_gains *g = &d->lqr;
    shoal_actuators a;
    a.delta_s_rad = clampd(-(g->K_depth[0] * q + g->K_depth[1] * (z - Z_D) + g->K_depth[2] * th),
                           d->delta_max_rad);
    a.delta_r_rad = clampd(-(g->K_heading[0] * r + g->K_heading[1] * shoal_ctrl_wrap_pi(psi)),
                           d->delta_max_rad);
    shoal_ctrl_thrust_to_rate(v, u, -v->c.Xuu * U_D * U_D - g->K_speed * (u - U_D), &a.n_rps);
    shoal_vehicle_deriv(v, s13, &a, NULL, SHOAL_TERM_ALL, d13);
    F[0] = d13[2];
    F[1] = p + (q * sin(ph) + r * cos(ph)) * tan(th);
    F[2] = q * cos(ph) - r * sin(ph);
    F[3] = (q * sin(ph) + r * cos(ph)) / cos(th);
    for (int i = 0; i < 6; i++) F[4 + i] = d13[7 + i];
}

/* The steady state the plain LQR holds under the vehicle's constant disturbances (net buoyancy,
 * propeller torque): the root of the closed-loop field by Newton's method (central-difference
 * Jacobian), from the undisturbed trim. It does not use the time simulation. Returns the errors
 * z − z_d (m), u − u_d (m/s), ψ (rad), and the roll (rad). */
static void plain_equilibrium(const shoal_vehicle *v, const shoal_ctrl_design *d, double out[4]) {
    double y[NY] = {Z_D, 0, 0, 0, U_D, 0, 0, 0, 0, 0}, F[NY], Fp[NY], Fm[NY], M[NY * NY];
    double fmax_ = HUGE_VAL;
    for (int it = 0; it < 30 && fmax_ > 1e-13; it++) {
        closed_loop(v, d, y, F);
        for (int j = 0; j < NY; j++) {
            const double h = 1e-7 * fmax(1.0, fabs(y[j])), y0 = y[j];
            y[j] = y0 + h;
            closed_loop(v, d, y, Fp);
            y[j] = y0 - h;
            closed_loop(v, d, y, Fm);
            y[j] = y0;
            for (int i = 0; i < NY; i++) M[i * NY + j] = (Fp[i] - Fm[i]) / (2.0 * h);
        }
        for (int i = 0; i < NY; i++) F[i] = -F[i];
        REQUIRE(solve(NY, M, F), "closed-loop Jacobian nonsingular");
        for (int i = 0; i < NY; i++) y[i] += F[i];
        closed_loop(v, d, y, F);
        fmax_ = 0.0;
        for (int i = 0; i < NY; i++) fmax_ = fmax(fmax_, fabs(F[i]));
    }
    REQUIRE(fmax_ <= 1e-13, "Newton converged to the closed-loop equilibrium");
    out[0] = y[0] - Z_D;
    out[1] = y[4] - U_D;
    out[2] = y[3];
    out[3] = y[1];
}

#define HOLD_S 300.0
#define WINDOW_S 50.0
static shoal_ctrl_sample hold_log[3100];

/* Hold z = 5 m, u = 1.5 m/s, ψ = 0 for 300 s from there (level, trim rate); the errors' means
 * over the last 50 s (an oscillation of the roll mode, which no loop damps, rides on them). */
static void hold(const shoal_vehicle *v, int integ, double mean[3], double peak[3],
                 shoal_ctrl_design *dout) {
    shoal_ctrl_config c;
    if (integ)
        all_integrators(&c);
    else
        shoal_ctrl_config_default(&c);
    shoal_ctrl_design d;
    REQUIRE(shoal_ctrl_design_make(v, &c, &d, NULL) == SHOAL_OK, "design");
    shoal_ctrl_run_def r;
    shoal_ctrl_run_def_default(&r);
    r.duration_s = HOLD_S;
    r.log_every = 10;
    r.x0[2] = 5.0;
    r.x0[7] = 1.5;
    shoal_ctrl_thrust_to_rate(v, 1.5, d.lin.T_trim_N, &r.act0.n_rps);
    shoal_ctrl_schedule s = {0};
    s.n = 1;
    s.sp[0].u_m_s = 1.5;
    s.sp[0].z_m = 5.0;
    shoal_ctrl_run_result res;
    REQUIRE(shoal_ctrl_run(v, &d, &r, &s, hold_log, 3100, &res, NULL) == SHOAL_OK, "hold run");
    REQUIRE(!res.diverged && res.nlog == 3001, "hold run complete");
    for (int k = 0; k < 3; k++) mean[k] = peak[k] = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < res.nlog; i++) {
        const shoal_ctrl_sample *q = &hold_log[i];
        if (q->t_s < HOLD_S - WINDOW_S - 1e-9) continue;
        const double e[3] = {q->pos_m[2] - 5.0, q->nu[0] - 1.5,
                             shoal_ctrl_wrap_pi(q->euler_rad[2])};
        for (int k = 0; k < 3; k++) {
            mean[k] += e[k];
            peak[k] = fmax(peak[k], fabs(e[k]));
        }
        n++;
    }
    for (int k = 0; k < 3; k++) mean[k] /= (double)n;
    if (dout) *dout = d;
}

static void test_disturbance(void) {
    /* Three constant disturbances: StarFish as assembled (B − W = 3.1 N buoyant, and the
     * propeller's roll torque), StarFish with 5 N more buoyancy (B − W = 8.1 N; the test's
     * choice), and Prestero's REMUS (B − W = 7 N, his Table 2.3; roll torque −0.543 N·m).
     * (A StarFish made 10 N heavy instead was tried and left out: flying nose-up with the stern
     * plane at +6°, its roll mode, which no loop controls, grows into a ±27° limit cycle with or
     * without the integrators.) */
    static shoal_vehicle light;
    light = sf;
    light.buoyancy_N += 5.0;
    const shoal_vehicle *vs[3] = {&sf, &light, &rm};
    const char *names[3] = {"starfish_ctd", "starfish +5 N", "remus-prestero"};
    static const char *const what[3] = {"depth (m)", "speed (m/s)", "heading (rad)"};
    /* The resolution of this measurement, R: how closely the 50 s mean at the end of a 300 s run
     * reproduces a steady state known exactly (the plain loop's, from Newton). A steady state is
     * an exact fixed point of the simulation (RK4 with the controls held; the discrete integral
     * ξ_{k+1} = ξ_k + e_k dt is fixed only at e = 0), so dt adds nothing; what the mean does not
     * resolve is the swing of the roll mode that the start excites and no loop damps (StarFish's
     * roll swing halves every ~100 s, still ±0.5° at 250–300 s), which forces depth by ~4e-6 m and
     * heading by ~5e-5 rad peak and averages out of the mean to ~1e-6. R = 1e-5 (m, m/s, rad)
     * covers that with a factor 10 for the other vehicles' swings. The check below holds the
     * plain loop's mean to its Newton steady state within R (so R is what this run resolves),
     * and the integrators' mean errors below R. */
    const double R = 1e-5;
    for (int k = 0; k < 3; k++) {
        double mp[3], pp[3], mi[3], pi_[3], eq[4];
        shoal_ctrl_design d;
        hold(vs[k], 0, mp, pp, &d);
        hold(vs[k], 1, mi, pi_, NULL);
        plain_equilibrium(vs[k], &d, eq);
        printf("%-15s B-W %5.2f N  plain LQR: mean error z %+.5e m, u %+.5e m/s, psi %+.5e deg; "
               "its steady state (Newton) %+.5e, %+.5e, %+.5e, roll %.2f deg\n",
               names[k], vs[k]->buoyancy_N - vs[k]->weight_N, mp[0], mp[1], mp[2] / DEG, eq[0],
               eq[1], eq[2] / DEG, eq[3] / DEG);
        printf("%-15s              integrators: mean error z %+.2e m, u %+.2e m/s, psi %+.2e "
               "rad; peak |e| in the last 50 s %.1e m, %.1e m/s, %.1e rad\n",
               "", mi[0], mi[1], mi[2], pi_[0], pi_[1], pi_[2]);
        char msg[200];
        for (int e = 0; e < 3; e++) {
            snprintf(msg, sizeof msg, "%s: plain LQR %s error = its steady state, within R",
                     names[k], what[e]);
            CHECK_ABS(mp[e], eq[e], R, msg);
            snprintf(msg, sizeof msg, "%s: plain LQR leaves a %s error (> 100 R)", names[k],
                     what[e]);
            CHECK(fabs(eq[e]) > 100.0 * R, msg);
            snprintf(msg, sizeof msg, "%s: the integrators remove the %s error (< R)", names[k],
                     what[e]);
            CHECK_ABS(mi[e], 0.0, R, msg);
        }
    }
}

/* ---- control files ---- */

static int run_cmd(const char *cmd, char *out, size_t n) {
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    size_t k = fread(out, 1, n - 1, p);
    out[k] = 0;
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_files(void) {
    const char *cli = getenv("SHOAL_CLI");
    REQUIRE(cli != NULL, "SHOAL_CLI set");
    static char cmd[4096], out[65536];
    snprintf(cmd, sizeof cmd, "%s control scenarios/control/dive5_lqr_int.yaml 2>&1", cli);
    CHECK(run_cmd(cmd, out, sizeof out) == 0, "dive5_lqr_int runs");
    /* |K_xi| = sqrt(q_int/R) = sqrt(0.1) = 0.3162 (depth, heading), 1 (speed, q_int 1). */
    CHECK(strstr(out, "LQR depth with integrator (q_int 0.1)") != NULL,
          "reports the depth integrator");
    CHECK(strstr(out, " 0.3162] (q, z, theta, xi)") != NULL, "depth K_xi = sqrt(0.1)");
    CHECK(strstr(out, " -0.3162] (r, psi, xi)") != NULL, "heading K_xi = -sqrt(0.1)");
    CHECK(strstr(out, " 1.0000] (u, xi)") != NULL, "speed K_xi = 1");
    snprintf(cmd, sizeof cmd, "%s control scenarios/control/dive5_lqr.yaml 2>&1", cli);
    CHECK(run_cmd(cmd, out, sizeof out) == 0, "dive5_lqr runs");
    CHECK(strstr(out, "with integrator") == NULL, "the plain file has none (off by default)");

    /* Bad integrator settings fail with file:line:column and the value. */
    static const struct {
        const char *lqr, *where, *word;
    } bad[] = {
        {"lqr: {integrator: [depth, sideways]}", ":3:37", "sideways"},
        {"lqr: {integrator: maybe}", ":3:29", "maybe"},
        {"lqr: {integrator: true, q_int: -1}", ":3:42", "q_int"},
        {"lqr: {integrator: true, q_int: {depth: 0}}", ":3:50", "depth"},
        {"lqr: {integrator: true, q_int: {pitch: 1}}", ":3:43", "pitch"},
    };
    char path[128];
    snprintf(path, sizeof path, "/tmp/shoal_test_lqr_int_%ld.yaml", (long)getpid());
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        FILE *f = fopen(path, "w"); /* the lqr entry on line 3, in `control: {` */
        REQUIRE(f != NULL, "write temp file");
        fprintf(f,
                "vehicle: %s/vehicle/starfish_ctd.yaml\nduration_s: 1\ncontrol: {%s}\n"
                "schedule:\n  - {t_s: 0, speed_m_s: 1.5}\n",
                getenv("PWD") ? getenv("PWD") : ".", bad[i].lqr);
        fclose(f);
        snprintf(cmd, sizeof cmd, "%s control %s 2>&1", cli, path);
        char msg[160];
        snprintf(msg, sizeof msg, "'%s': exit 1", bad[i].lqr);
        CHECK(run_cmd(cmd, out, sizeof out) == 1, msg);
        snprintf(msg, sizeof msg, "'%s': message at %s naming %s", bad[i].lqr, bad[i].where,
                 bad[i].word);
        CHECK(strstr(out, bad[i].where) != NULL && strstr(out, bad[i].word) != NULL, msg);
        if (!(strstr(out, bad[i].where) && strstr(out, bad[i].word)))
            fprintf(stderr, "  got: %s", out);
    }
    remove(path);
}

int main(void) {
    REQUIRE(load("vehicle/starfish_ctd.yaml", &def_sf, &sf), "load starfish_ctd");
    REQUIRE(load("vehicle/remus100_prestero.yaml", &def_rm, &rm), "load remus100_prestero");
    test_default_off();
    test_augmented();
    test_antiwindup();
    test_disturbance();
    test_files();
    return shoal_test_finish("control_test_lqr_integrator");
}
