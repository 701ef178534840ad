/* fl_lanes.h — the feedback-linearisation laws (fl.c) over lanes of ONE vehicle, written so that
 * a loop over the lanes vectorises: shoal_ctrl_fl_prepare and the three _at laws of every lane,
 * each lane's command the bits the scalar functions give it.
 *
 * The fleet steps control over runs of lanes that share one configuration (one vehicle, one
 * design): every coefficient is then one scalar broadcast across the lanes, and the per-lane
 * quantities (ν_r, the terms of shoal_vehicle_deriv's sum, ż, sθ cθ sφ cφ, the accelerations)
 * are vector registers. Per lane every expression is fl.c's, operand for operand and in its
 * order (the build has -ffp-contract=off and nothing reassociates, so every vector width rounds
 * as the scalar code does). What changes is only the control flow:
 *   - the branches are selects: sθ's clamps, h > 0, the no-authority tests (each law's value is
 *     formed on every lane and replaced by 0.0 where the law has no authority);
 *   - the propeller's choices are uniform across lanes (one vehicle): the rated or open-water
 *     form and the number of K_T, K_Q coefficients are loops outside the lanes, n = 0 a select;
 *   - the heading error's wrap (shoal_ctrl_wrap_pi) takes its fmod-free form on every lane and
 *     a scalar pass redoes the lanes where |ψ − ψ_d + π| ≥ 2π (or NaN) with the function itself;
 *   - the five model evaluations (fl.c's accel: speed with thrust off at the actuators' fins,
 *     depth at δs = 0 and 1, heading at δr = 0 and 1) share the τ components the scalar code
 *     computes with the same operands in the same order: τ_Y, τ_N at the actuators' δr (speed
 *     and depth), τ_Z, τ_M at the actuators' δs (speed and heading), τ_X, τ_K with thrust on
 *     (depth and heading). Thrust enters only X and K (terms/thrust.h): its Y, Z, M, N are
 *     0.0 + 0.0 = +0.0 in the scalar sum, so those components are the same with thrust on and
 *     off; the lift's X and K are 0.0. Each remaining sum is formed in dynamics.c's order,
 *     ((((t_res + t_drag) + t_lift) + t_am) + t_thr) + t_rb, then the row of (M_RB + M_A)⁻¹ τ.
 * Every lane's quantities are computed whichever loops are on (a run's loops are FL together in
 * practice); only the outputs of the loops that are on are written.
 *
 * shoal_ctrl_fl_lanes_body is header-only and always inlined, so a caller compiles it once per
 * instruction set (fleet/fleet_step.c: a baseline copy and target("avx2") / target("avx512f")
 * copies); the loops vectorise when sqrt need not set errno and a select may evaluate both arms
 * (-fno-math-errno -fno-trapping-math; neither changes a value). shoal_ctrl_fl_lanes (fl.c) is
 * the compiled baseline copy. tests/control/test_fl_lanes.c checks every lane against the scalar
 * functions, bit for bit.
 */
#ifndef SHOAL_CTRL_FL_LANES_H
#define SHOAL_CTRL_FL_LANES_H

#include <math.h>
#include <stddef.h>

#include "../shoal_terms.h"
#include "shoal_ctrl.h"
#include "shoal_math.h" /* SHOAL_ALWAYS_INLINE, SHOAL_PI */

/* |b| below this (per unit input) means the input has no authority: the fins at u ≈ 0. */
#define SHOAL_CTRL_FL_MIN_AUTHORITY 1e-9
/* |u cθ| below this: the depth chain has no authority (fl.c's depth law). */
#define SHOAL_CTRL_FL_MIN_UCOS 1e-6

/* The loops over lanes assert that lanes are independent after inlining (fleet/fleet_step.c's
 * SHOAL_FLEET_SIMD says why not `omp simd`). GCC only: clang warns of every loop it was told to
 * vectorise and could not (the fuzz build), so it is left to its own analysis of the restrict
 * pointers, as thrust_lanes.h does. */
#if defined(__GNUC__) && !defined(__clang__)
#define SHOAL_CTRL_FL_SIMD _Pragma("GCC ivdep")
#else
#define SHOAL_CTRL_FL_SIMD
#endif

/* The lanes' inputs, each a row of count doubles (lane j at [j]). */
typedef struct shoal_ctrl_fl_lanes_in {
    const double *x[SHOAL_NSTATE]; /* row k of the lanes' states: x[k][j] is lane j's x[k] (pos 0-2,
                                      quat 3-6, ν over ground 7-12) */
    const double *act[3];          /* actuator state rows: δr (rad), δs (rad), n (rev/s) */
    const double *nu_c[6]; /* water current in the body frame, rows (never NULL: zeros in still
                              water, the same bits as fl.c's NULL) */
    const double *psi;     /* shoal_quat_yaw of each lane's x (the caller has it), rad */
    const double *u_d, *z_d, *psi_d; /* the speed setpoint (m/s, through the water), and the
                                        (shaped) depth (m) and heading (rad) the laws track */
} shoal_ctrl_fl_lanes_in;

/* Σ_k of the propellers' thrust T and roll reaction Q at surge u_r (m/s) and rate n (rev/s) of
 * every lane: terms/thrust.h's shoal_term_propeller per lane, summed from 0.0 as fl.c's prepare
 * sums shoal_term_thrust (τ_X += T, τ_K += Q). The propeller's form and its polynomials' lengths
 * are the vehicle's, so uniform: those branches and the Horner loops run outside the lanes.
 * The sums' 0.0 and Horner's start 0.0 are operands of the first propeller's and the first
 * coefficient's pass (0.0 + T, 0.0·J + c, the scalar code's operations), not stores of their
 * own: GCC makes a zeroing loop a `rep stos` over all 64 slots. */
static SHOAL_ALWAYS_INLINE void shoal_ctrl_fl_lanes_thrust(const shoal_vehicle *v, size_t count,
                                                           const double *restrict u_r,
                                                           const double *restrict n_rps,
                                                           double *restrict thr_X,
                                                           double *restrict thr_K) {
    double J[SHOAL_CTRL_LANES_MAX], kt[SHOAL_CTRL_LANES_MAX], kq[SHOAL_CTRL_LANES_MAX];
    const double rho = v->rho_kg_m3;
    const int nprop = v->nprop < 2 ? v->nprop : 2;
    if (nprop <= 0) {
        SHOAL_CTRL_FL_SIMD
        for (size_t j = 0; j < count; j++) thr_X[j] = thr_K[j] = 0.0;
        return;
    }
    for (int k = 0; k < nprop; k++) {
        const shoal_propeller *p = &v->prop[k];
        const int first = k == 0; /* the first propeller adds to 0.0 */
        if (p->rated) {
            const double nr = p->rated_rpm / 60.0; /* rev/s */
            const double xp = p->x_prop_N, kp = p->k_prop_Nm;
            if (nr > 0.0) {
                SHOAL_CTRL_FL_SIMD
                for (size_t j = 0; j < count; j++) {
                    const double x = n_rps[j] / nr;
                    const double s = x * fabs(x);
                    const double X0 = first ? 0.0 : thr_X[j], K0 = first ? 0.0 : thr_K[j];
                    thr_X[j] = X0 + xp * s;
                    thr_K[j] = K0 + kp * s;
                }
            } else {
                const double x = 0.0, s = x * fabs(x);
                const double T = xp * s, Q = kp * s;
                SHOAL_CTRL_FL_SIMD
                for (size_t j = 0; j < count; j++) {
                    const double X0 = first ? 0.0 : thr_X[j], K0 = first ? 0.0 : thr_K[j];
                    thr_X[j] = X0 + T;
                    thr_K[j] = K0 + Q;
                }
            }
            continue;
        }
        const double D = p->diameter_m, aw = 1.0 - p->wake_fraction;
        /* Horner, coefficient by coefficient, the first pass on kt = kq = 0.0 */
        const int nkt = p->nkt, nkq = p->nkq;
        const double kt_top = nkt > 0 ? p->kt[nkt - 1] : 0.0,
                     kq_top = nkq > 0 ? p->kq[nkq - 1] : 0.0;
        SHOAL_CTRL_FL_SIMD
        for (size_t j = 0; j < count; j++) {
            const double Jj = aw * u_r[j] / (n_rps[j] * D);
            J[j] = Jj;
            kt[j] = nkt > 0 ? 0.0 * Jj + kt_top : 0.0;
            kq[j] = nkq > 0 ? 0.0 * Jj + kq_top : 0.0;
        }
        for (int i = nkt - 2; i >= 0; i--) {
            const double c = p->kt[i];
            SHOAL_CTRL_FL_SIMD
            for (size_t j = 0; j < count; j++) kt[j] = kt[j] * J[j] + c;
        }
        for (int i = nkq - 2; i >= 0; i--) {
            const double c = p->kq[i];
            SHOAL_CTRL_FL_SIMD
            for (size_t j = 0; j < count; j++) kq[j] = kq[j] * J[j] + c;
        }
        /* rho D4 kt nn and −h rho D4 D kq nn, evaluated left to right: the scalar prefixes
         * once, the same roundings */
        const double D4 = D * D * D * D;
        const double cT = rho * D4, cQ = -(double)p->handedness * rho * D4 * D;
        SHOAL_CTRL_FL_SIMD
        for (size_t j = 0; j < count; j++) {
            const double n = n_rps[j];
            const double nn = n * fabs(n);
            const double T = cT * kt[j] * nn, Q = cQ * kq[j] * nn;
            const double X0 = first ? 0.0 : thr_X[j], K0 = first ? 0.0 : thr_K[j];
            thr_X[j] = X0 + (n == 0.0 ? 0.0 : T);
            thr_K[j] = K0 + (n == 0.0 ? 0.0 : Q);
        }
    }
}

/* wrap(ψ − ψ_d) of every lane: shoal_ctrl_wrap_pi's fmod-free arm on all lanes, then the
 * function itself on the lanes that need fmod (|ψ − ψ_d + π| ≥ 2π, or NaN). */
static SHOAL_ALWAYS_INLINE void shoal_ctrl_fl_lanes_wrap(size_t count, const double *restrict psi,
                                                         const double *restrict psi_d,
                                                         double *restrict e_psi) {
    const double pi = 3.14159265358979323846; /* SHOAL_PI, as shoal_ctrl_wrap_pi */
    int nfix = 0;
    SHOAL_CTRL_FL_SIMD
    for (size_t j = 0; j < count; j++) {
        const double y = (psi[j] - psi_d[j]) + pi;
        nfix += !(fabs(y) < 2.0 * pi);
        const double w = y < 0.0 ? y + 2.0 * pi : y;
        e_psi[j] = w - pi;
    }
    if (nfix == 0) return;
    for (size_t j = 0; j < count; j++) {
        const double y = (psi[j] - psi_d[j]) + pi;
        if (!(fabs(y) < 2.0 * pi)) e_psi[j] = shoal_ctrl_wrap_pi(psi[j] - psi_d[j]);
    }
}

/* Row r of (M_RB + M_A)⁻¹ τ, summed left to right (fl.c's accel). */
static SHOAL_ALWAYS_INLINE double shoal_ctrl_fl_lanes_row(const double r[6], double t0, double t1,
                                                          double t2, double t3, double t4,
                                                          double t5) {
    return r[0] * t0 + r[1] * t1 + r[2] * t2 + r[3] * t3 + r[4] * t4 + r[5] * t5;
}

/* For each lane j < count (≤ SHOAL_CTRL_LANES_MAX) and each loop that is on:
 *   T_N[j]    = shoal_ctrl_fl_speed_at(v, &e, &act_j, g, u_d[j], &na)
 *   ds_rad[j] = shoal_ctrl_fl_depth_at(v, &e, x_j, &act_j, g, z_d[j], &na)
 *   dr_rad[j] = shoal_ctrl_fl_heading_at(v, &e, x_j, psi[j], &act_j, g, psi_d[j], &na)
 * with e = shoal_ctrl_fl_prepare(v, x_j, &act_j, nu_c_j), bit for bit (0.0 where the law has no
 * authority). The outputs of the loops that are off are not written. */
static SHOAL_ALWAYS_INLINE void
shoal_ctrl_fl_lanes_body(const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, int on_speed,
                         int on_depth, int on_heading, size_t count,
                         const shoal_ctrl_fl_lanes_in *in, double *restrict T_N,
                         double *restrict ds_rad, double *restrict dr_rad) {
    if (count == 0 || !(on_speed || on_depth || on_heading)) return;
    if (count > SHOAL_CTRL_LANES_MAX) count = SHOAL_CTRL_LANES_MAX; /* never past the scratch */
    const shoal_coeffs *c = &v->c;
    /* the vehicle's numbers as locals (read through v, the inertia and M⁻¹ keep GCC 12 from
     * vectorising the lane loop) */
    const double W = v->weight_N, Bu = v->buoyancy_N, mass = v->mass_kg;
    const double rG[3] = {v->rg_m[0], v->rg_m[1], v->rg_m[2]};
    double In[9], Mi[36];
    for (int i = 0; i < 9; i++) In[i] = v->inertia_kgm2[i];
    for (int i = 0; i < 36; i++) Mi[i] = v->mass_inverse[i];
    const double Xuu = c->Xuu, Yvv = c->Yvv, Yrr = c->Yrr, Zww = c->Zww, Zqq = c->Zqq;
    const double Kpp = c->Kpp, Mww = c->Mww, Mqq = c->Mqq, Nvv = c->Nvv, Nrr = c->Nrr;
    /* shoal_uprod_split with lift and added mass both on (fl.c's prepare): lift takes the
     * combined u-products, added mass zeros */
    const double Yuv = c->Yuv, Yur = c->Yur, Zuw = c->Zuw, Zuq = c->Zuq;
    const double Muw = c->Muw, Muq = c->Muq, Nuv = c->Nuv, Nur = c->Nur;
    const double Yuudr = c->Yuudr, Zuuds = c->Zuuds, Muuds = c->Muuds, Nuudr = c->Nuudr;
    const double Xwq = c->Xwq, Xqq = c->Xqq, Xvr = c->Xvr, Xrr = c->Xrr, Ywp = c->Ywp;
    const double Ypq = c->Ypq, Zvp = c->Zvp, Zrp = c->Zrp, Mvp = c->Mvp, Mrp = c->Mrp;
    const double Nwp = c->Nwp, Npq = c->Npq;
    const double Xudot = c->Xudot, Yvdot = c->Yvdot, Zwdot = c->Zwdot, Mwdot = c->Mwdot;
    const double Nvdot = c->Nvdot;
    const double l1 = g->lambda1, l21 = g->lambda21, l22 = g->lambda22, l23 = g->lambda23;
    const double l31 = g->lambda31, l32 = g->lambda32;
    /* the speed law's b = (M⁻¹)₁₁, the vehicle's: its authority is uniform */
    const double b_u = Mi[0];
    const int na_speed = !(fabs(b_u) > SHOAL_CTRL_FL_MIN_AUTHORITY);

    const double *restrict x2 = in->x[2];
    const double *restrict qw_ = in->x[3], *restrict qx_ = in->x[4];
    const double *restrict qy_ = in->x[5], *restrict qz_ = in->x[6];
    const double *restrict n0 = in->x[7], *restrict n1 = in->x[8], *restrict n2 = in->x[9];
    const double *restrict n3 = in->x[10], *restrict n4 = in->x[11], *restrict n5 = in->x[12];
    const double *restrict c0 = in->nu_c[0], *restrict c1 = in->nu_c[1];
    const double *restrict c2 = in->nu_c[2], *restrict c3 = in->nu_c[3];
    const double *restrict c4 = in->nu_c[4], *restrict c5 = in->nu_c[5];
    const double *restrict act_dr = in->act[0], *restrict act_ds = in->act[1];
    const double *restrict u_d = in->u_d, *restrict z_d = in->z_d;

    /* the propellers' τ_X, τ_K at each lane's surge through the water, and the heading error */
    double u_r[SHOAL_CTRL_LANES_MAX], thr_X[SHOAL_CTRL_LANES_MAX], thr_K[SHOAL_CTRL_LANES_MAX];
    double e_psi[SHOAL_CTRL_LANES_MAX];
    SHOAL_CTRL_FL_SIMD
    for (size_t j = 0; j < count; j++) u_r[j] = n0[j] - c0[j];
    shoal_ctrl_fl_lanes_thrust(v, count, u_r, in->act[2], thr_X, thr_K);
    shoal_ctrl_fl_lanes_wrap(count, in->psi, in->psi_d, e_psi);

    /* each law writes its output row when its loop is on, else a row of scratch (no copies:
     * GCC makes a copy loop a `rep movs`) */
    double dummy[3][SHOAL_CTRL_LANES_MAX];
    double *restrict oT = on_speed ? T_N : dummy[0];
    double *restrict oS = on_depth ? ds_rad : dummy[1];
    double *restrict oR = on_heading ? dr_rad : dummy[2];
    SHOAL_CTRL_FL_SIMD
    for (size_t j = 0; j < count; j++) {
        /* ---- fl.c's shoal_ctrl_fl_prepare ---- */
        const double quat[4] = {qw_[j], qx_[j], qy_[j], qz_[j]};
        const double nu[6] = {n0[j], n1[j], n2[j], n3[j], n4[j], n5[j]};
        const double nu_c[6] = {c0[j], c1[j], c2[j], c3[j], c4[j], c5[j]};
        double nu_r[6];
        for (int i = 0; i < 6; i++) nu_r[i] = nu[i] - nu_c[i];
        double t_res[6], t_drag[6], down[3], res_drag[6];
        shoal_quat_down(quat, down);
        shoal_term_restoring(W, Bu, rG[0], rG[1], rG[2], 0.0, 0.0, 0.0, down, t_res);
        shoal_term_drag(Xuu, Yvv, Yrr, Zww, Zqq, Kpp, Mww, Mqq, Nvv, Nrr, nu_r, t_drag);
        for (int i = 0; i < 6; i++) res_drag[i] = t_res[i] + t_drag[i];
        const double u = nu_r[0], vr = nu_r[1], w = nu_r[2], q = nu_r[4], r = nu_r[5];
        const double uu = u * u;
        const double lift_nu1 = Yuv * u * vr + Yur * u * r;
        const double lift_nu2 = Zuw * u * w + Zuq * u * q;
        const double lift_nu4 = Muw * u * w + Muq * u * q;
        const double lift_nu5 = Nuv * u * vr + Nur * u * r;
        const double lift_fin1 = Yuudr * uu, lift_fin2 = Zuuds * uu;
        const double lift_fin4 = Muuds * uu, lift_fin5 = Nuudr * uu;
        const shoal_uprod k_am = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        double t_am[6], t_cur[6], t_rb[6];
        shoal_term_added_mass(Xwq, Xqq, Xvr, Xrr, Ywp, Ypq, Zvp, Zrp, Mvp, Mrp, Nwp, Npq, &k_am,
                              nu_r, t_am);
        shoal_term_current_inertia(Xudot, Yvdot, Zwdot, Mwdot, Nvdot, nu, nu_c, t_cur);
        for (int i = 0; i < 6; i++) t_am[i] += t_cur[i];
        shoal_term_rigid_body(mass, rG, In, nu, t_rb);
        double pos_dot[3], quat_dot[4];
        shoal_term_kinematics(quat, nu, pos_dot, quat_dot);
        const double zdot = pos_dot[2];
        /* sθ, cθ, sφ, cφ (fl.c's header) */
        const double qw = quat[0], qx = quat[1], qy = quat[2], qz = quat[3];
        double st = 2.0 * (qw * qy - qx * qz);
        st = st > 1.0 ? 1.0 : st;
        st = st < -1.0 ? -1.0 : st;
        const double sin_th = st, cos_th = sqrt((1.0 - st) * (1.0 + st));
        const double r32 = 2.0 * (qw * qx + qy * qz), r33 = 1.0 - 2.0 * (qx * qx + qy * qy);
        const double h = sqrt(r32 * r32 + r33 * r33);
        const double sp_h = r32 / h, cp_h = r33 / h;
        const double sin_ph = h > 0.0 ? sp_h : 0.0, cos_ph = h > 0.0 ? cp_h : 1.0;

        /* ---- fl.c's accel, five times, the components they share formed once ---- */
        const double dr = act_dr[j], ds = act_ds[j];
        /* τ_Y, τ_N at the actuators' δr (speed, depth); τ_Z, τ_M at their δs (speed, heading);
         * thrust's Y, Z, M, N are +0.0 on or off */
        const double tY = res_drag[1] + (lift_nu1 + lift_fin1 * dr) + t_am[1] + 0.0 + t_rb[1];
        const double tN = res_drag[5] + (lift_nu5 + lift_fin5 * dr) + t_am[5] + 0.0 + t_rb[5];
        const double tZ = res_drag[2] + (lift_nu2 + lift_fin2 * ds) + t_am[2] + 0.0 + t_rb[2];
        const double tM = res_drag[4] + (lift_nu4 + lift_fin4 * ds) + t_am[4] + 0.0 + t_rb[4];
        /* τ_X, τ_K with thrust off (speed) and on (depth, heading); the lift's X, K are 0.0 */
        const double tX_off = res_drag[0] + 0.0 + t_am[0] + 0.0 + t_rb[0];
        const double tK_off = res_drag[3] + 0.0 + t_am[3] + 0.0 + t_rb[3];
        const double tX_on = res_drag[0] + 0.0 + t_am[0] + thr_X[j] + t_rb[0];
        const double tK_on = res_drag[3] + 0.0 + t_am[3] + thr_K[j] + t_rb[3];
        /* depth: δs = 0 and 1 */
        const double tZ0 = res_drag[2] + (lift_nu2 + lift_fin2 * 0.0) + t_am[2] + 0.0 + t_rb[2];
        const double tM0 = res_drag[4] + (lift_nu4 + lift_fin4 * 0.0) + t_am[4] + 0.0 + t_rb[4];
        const double tZ1 = res_drag[2] + (lift_nu2 + lift_fin2 * 1.0) + t_am[2] + 0.0 + t_rb[2];
        const double tM1 = res_drag[4] + (lift_nu4 + lift_fin4 * 1.0) + t_am[4] + 0.0 + t_rb[4];
        /* heading: δr = 0 and 1 */
        const double tY0 = res_drag[1] + (lift_nu1 + lift_fin1 * 0.0) + t_am[1] + 0.0 + t_rb[1];
        const double tN0 = res_drag[5] + (lift_nu5 + lift_fin5 * 0.0) + t_am[5] + 0.0 + t_rb[5];
        const double tY1 = res_drag[1] + (lift_nu1 + lift_fin1 * 1.0) + t_am[1] + 0.0 + t_rb[1];
        const double tN1 = res_drag[5] + (lift_nu5 + lift_fin5 * 1.0) + t_am[5] + 0.0 + t_rb[5];

        /* ---- speed (shoal_ctrl_fl_speed_at) ---- */
        const double a0 = shoal_ctrl_fl_lanes_row(Mi, tX_off, tY, tZ, tK_off, tM, tN);
        const double udot_d = -l1 * (u - u_d[j]);
        const double T = (udot_d - a0) / b_u;
        oT[j] = na_speed ? 0.0 : T;

        /* ---- depth (shoal_ctrl_fl_depth_at): u, q over ground ---- */
        const double ug = nu[0], qg = nu[4];
        const double aq = shoal_ctrl_fl_lanes_row(Mi + 24, tX_on, tY, tZ0, tK_on, tM0, tN);
        const double bq = shoal_ctrl_fl_lanes_row(Mi + 24, tX_on, tY, tZ1, tK_on, tM1, tN) - aq;
        const double uc = ug * cos_th;
        const int na_depth = !(fabs(bq) > SHOAL_CTRL_FL_MIN_AUTHORITY) ||
                             !(fabs(uc) > SHOAL_CTRL_FL_MIN_UCOS);
        const double zdd = -uc * qg;
        const double zddd_d = -l21 * zdd - l22 * zdot - l23 * (x2[j] - z_d[j]);
        const double qdot_d = (ug * sin_th * qg * qg - zddd_d) / uc;
        const double dsv = (qdot_d - aq) / bq;
        oS[j] = na_depth ? 0.0 : dsv;

        /* ---- heading (shoal_ctrl_fl_heading_at) ---- */
        const double rg = nu[5];
        const double ar = shoal_ctrl_fl_lanes_row(Mi + 30, tX_on, tY0, tZ, tK_on, tM, tN0);
        const double br = shoal_ctrl_fl_lanes_row(Mi + 30, tX_on, tY1, tZ, tK_on, tM, tN1) - ar;
        const double k = cos_ph / cos_th;
        const int na_heading = !(fabs(br * k) > SHOAL_CTRL_FL_MIN_AUTHORITY);
        const double psidot = (qg * sin_ph + rg * cos_ph) / cos_th;
        const double psidd_d = -l31 * psidot - l32 * e_psi[j];
        const double drv = (psidd_d / k - ar) / br;
        oR[j] = na_heading ? 0.0 : drv;
    }
}

#endif
