/* fl.c — feedback linearisation of the speed, depth and heading loops (vehicle/MODEL.md §10; the
 * published method's 6.23–6.45), on the vehicle's own nonlinear model.
 *
 * Each loop's input enters the accelerations affinely: ν̇ = a(x, act) + b(x)·input, with a and b
 * what shoal_vehicle_deriv gives, bit for bit: its terms and its sum, the parts the laws'
 * evaluations share computed once (shoal_ctrl_fl_prepare; so h, the couplings and the mass terms
 * are exactly the ones the dynamics integrates, M⁻¹ and all). The law picks the input that makes the tracked
 * output obey the published linear error dynamics:
 *   speed    ė + λ₁ e = 0                       e = u_r − u_d, u_r = u − u_c through the water
 *   depth    e⃛ + λ₂₁ ë + λ₂₂ ė + λ₂₃ e = 0      e = z − z_d
 *   heading  ë + λ₃₁ ė + λ₃₂ e = 0               e = wrap(ψ − ψ_d)
 * Kinematic chains (what is neglected, to second order at small angles and small w, v):
 *   ż ≈ −u sθ,  z̈ ≈ −u cθ q,  z⃛ ≈ −u cθ q̇ + u sθ q²  (u̇, w and φ terms dropped);
 *   ψ̇ = (q sφ + r cφ)/cθ (exact),  ψ̈ ≈ ṙ cφ/cθ      (φ̇, θ̇ products and q̇ sφ dropped).
 * sθ, cθ, sφ, cφ come from the quaternion without a trigonometric call: with R = R(q),
 *   sθ = −R₃₁ = 2(wy − xz) (clamped to ±1, as shoal_quat_pitch), cθ = √((1 − sθ)(1 + sθ)) ≥ 0,
 *   (sφ, cφ) = (R₃₂, R₃₃)/√(R₃₂² + R₃₃²),  R₃₂ = 2(wx + yz), R₃₃ = 1 − 2(x² + y²)
 * (R₃₂ = cθ sφ, R₃₃ = cθ cφ; φ = 0 when both vanish), the sines and cosines of the angles
 * shoal_quat_pitch and shoal_quat_to_euler take.
 * The laws return unclamped commands; the caller saturates and reports when the limits broke
 * the linearisation.
 */
#include <math.h>
#include <string.h>

#include "../shoal_terms.h"
#include "fl_lanes.h" /* SHOAL_CTRL_FL_MIN_AUTHORITY, SHOAL_CTRL_FL_MIN_UCOS; the lanes' laws */
#include "shoal_ctrl.h"

void shoal_ctrl_fl_gains_default(shoal_ctrl_fl_gains *g) {
    /* Published λ's (vehicle/MODEL.md §10). */
    g->lambda1 = 0.15;
    g->lambda21 = 8.0;
    g->lambda22 = 4.0;
    g->lambda23 = 0.6;
    g->lambda31 = 1.2;
    g->lambda32 = 0.36;
}

/* The five model evaluations of the three laws (speed: thrust off; depth: δs = 0 and 1; heading:
 * δr = 0 and 1) differ only in the lift term's fin angles and in whether thrust is on. Every
 * other term, the sum t_res + t_drag that shoal_vehicle_deriv forms first and the lift's parts
 * without the fins, is computed once here with dynamics.c's own expressions; each evaluation
 * then adds the lift's fin terms and finishes its sum in dynamics.c's
 * order, (((t_res + t_drag) + t_lift) + t_am) + t_thr) + t_rb, and forms only the row of
 * (M_RB + M_A)⁻¹ τ its law reads. So each a and b is the bits shoal_vehicle_deriv gives, for a
 * fifth of the work. */
void shoal_ctrl_fl_prepare(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                           const shoal_actuators *act, const double nu_c[6],
                           shoal_ctrl_fl_eval *e) {
    const shoal_coeffs *c = &v->c;
    const double *quat = x + 3, *nu = x + 7;
    for (int i = 0; i < 6; i++) e->nu_r[i] = nu_c ? nu[i] - nu_c[i] : nu[i];
    double t_res[6], t_drag[6], down[3];
    shoal_quat_down(quat, down);
    shoal_term_restoring(v->weight_N, v->buoyancy_N, v->rg_m[0], v->rg_m[1], v->rg_m[2], 0.0, 0.0,
                         0.0, down, t_res);
    shoal_term_drag(c->Xuu, c->Yvv, c->Yrr, c->Zww, c->Zqq, c->Kpp, c->Mww, c->Mqq, c->Nvv, c->Nrr,
                    e->nu_r, t_drag);
    for (int i = 0; i < 6; i++) e->res_drag[i] = t_res[i] + t_drag[i];
    shoal_uprod comb, ampart, k_lift, k_am;
    shoal_uprod_of(c, &v->parts, &comb, &ampart);
    shoal_uprod_split(&comb, &ampart, 1, 1, &k_lift, &k_am);
    /* shoal_term_lift's Y, Z, M, N (terms/lift.h), each k₁ u v₁ + k₂ u v₂ + k_δ u² δ, which C
     * evaluates as (k₁ u v₁ + k₂ u v₂) + (k_δ u²) δ: the first sum and k_δ u² here, the last
     * product and sum per evaluation (accel), so each is lift.h's value bit for bit. */
    const double u = e->nu_r[0], vr = e->nu_r[1], w = e->nu_r[2], q = e->nu_r[4], r = e->nu_r[5];
    const double uu = u * u;
    e->lift_nu[0] = e->lift_nu[3] = e->lift_fin[0] = e->lift_fin[3] = 0.0; /* lift's X, K: 0 */
    e->lift_nu[1] = k_lift.Yuv * u * vr + k_lift.Yur * u * r;
    e->lift_nu[2] = k_lift.Zuw * u * w + k_lift.Zuq * u * q;
    e->lift_nu[4] = k_lift.Muw * u * w + k_lift.Muq * u * q;
    e->lift_nu[5] = k_lift.Nuv * u * vr + k_lift.Nur * u * r;
    e->lift_fin[1] = c->Yuudr * uu;
    e->lift_fin[2] = c->Zuuds * uu;
    e->lift_fin[4] = c->Muuds * uu;
    e->lift_fin[5] = c->Nuudr * uu;
    static const double still[6] = {0};
    double t_cur[6];
    shoal_term_added_mass(c->Xwq, c->Xqq, c->Xvr, c->Xrr, c->Ywp, c->Ypq, c->Zvp, c->Zrp, c->Mvp,
                          c->Mrp, c->Nwp, c->Npq, &k_am, e->nu_r, e->t_am);
    shoal_term_current_inertia(c->Xudot, c->Yvdot, c->Zwdot, c->Mwdot, c->Nvdot, nu,
                               nu_c ? nu_c : still, t_cur);
    for (int i = 0; i < 6; i++) e->t_am[i] += t_cur[i];
    for (int i = 0; i < 6; i++) e->t_thr[i] = 0.0;
    for (int k = 0; k < v->nprop && k < 2; k++) {
        double T, Q, tk[6];
        shoal_term_propeller(&v->prop[k], v->rho_kg_m3, e->nu_r[0], act->n_rps, &T, &Q);
        shoal_term_thrust(T, Q, tk);
        for (int i = 0; i < 6; i++) e->t_thr[i] += tk[i];
    }
    shoal_term_rigid_body(v->mass_kg, v->rg_m, v->inertia_kgm2, nu, e->t_rb);
    double pos_dot[3], quat_dot[4];
    shoal_term_kinematics(quat, nu, pos_dot, quat_dot);
    e->zdot = pos_dot[2];
    /* sθ, cθ, sφ, cφ (this file's header) */
    const double qw = quat[0], qx = quat[1], qy = quat[2], qz = quat[3];
    double st = 2.0 * (qw * qy - qx * qz);
    st = st > 1.0 ? 1.0 : st;
    st = st < -1.0 ? -1.0 : st;
    e->sin_th = st;
    e->cos_th = sqrt((1.0 - st) * (1.0 + st));
    const double r32 = 2.0 * (qw * qx + qy * qz), r33 = 1.0 - 2.0 * (qx * qx + qy * qy);
    const double h = sqrt(r32 * r32 + r33 * r33);
    e->sin_ph = h > 0.0 ? r32 / h : 0.0;
    e->cos_ph = h > 0.0 ? r33 / h : 1.0;
}

/* Row `row` of ν̇ = (M_RB + M_A)⁻¹ τ with the fins at (dr, ds), thrust on or off. */
static double accel(const shoal_vehicle *v, const shoal_ctrl_fl_eval *e, double dr, double ds,
                    int thrust_on, int row) {
    const double t_lift[6] = {0.0,
                              e->lift_nu[1] + e->lift_fin[1] * dr,
                              e->lift_nu[2] + e->lift_fin[2] * ds,
                              0.0,
                              e->lift_nu[4] + e->lift_fin[4] * ds,
                              e->lift_nu[5] + e->lift_fin[5] * dr};
    double tau[6];
    for (int i = 0; i < 6; i++)
        tau[i] = e->res_drag[i] + t_lift[i] + e->t_am[i] + (thrust_on ? e->t_thr[i] : 0.0) +
                 e->t_rb[i];
    const double *r = v->mass_inverse + 6 * row;
    return r[0] * tau[0] + r[1] * tau[1] + r[2] * tau[2] + r[3] * tau[3] + r[4] * tau[4] +
           r[5] * tau[5];
}

double shoal_ctrl_fl_speed_at(const shoal_vehicle *v, const shoal_ctrl_fl_eval *e,
                              const shoal_actuators *act, const shoal_ctrl_fl_gains *g, double u_d,
                              int *no_authority) {
    /* u̇ = a_u + (M⁻¹)₁₁ T: thrust enters τ only in X (the disc is on the axis, terms/thrust.h);
     * its roll reaction reaches u̇ only through (M⁻¹)₁₄, zero unless y_G ≠ 0, and is left out. */
    const double a0 = accel(v, e, act->delta_r_rad, act->delta_s_rad, 0, 0);
    const double b = v->mass_inverse[0];
    *no_authority = !(fabs(b) > SHOAL_CTRL_FL_MIN_AUTHORITY);
    if (*no_authority) return 0.0;
    /* The error is on the surge through the water (shoal_ctrl_step): u_r = ν_r's surge. */
    const double udot_d = -g->lambda1 * (e->nu_r[0] - u_d);
    return (udot_d - a0) / b;
}

double shoal_ctrl_fl_depth_at(const shoal_vehicle *v, const shoal_ctrl_fl_eval *e,
                              const double x[SHOAL_NSTATE], const shoal_actuators *act,
                              const shoal_ctrl_fl_gains *g, double z_d, int *no_authority) {
    const double u = x[7], q = x[11];
    /* ż measured: the NED rate from the kinematics. The chain's u is over ground (z is a
     * position); a_q and b_q see ν_r (lift and drag are relative to the water). */
    const double zdot = e->zdot;
    const double aq = accel(v, e, act->delta_r_rad, 0.0, 1, 4);
    const double bq = accel(v, e, act->delta_r_rad, 1.0, 1, 4) - aq; /* exact: δs enters τ
                                                                          linearly (lift.h) */
    const double uc = u * e->cos_th;
    *no_authority = !(fabs(bq) > SHOAL_CTRL_FL_MIN_AUTHORITY) ||
                    !(fabs(uc) > SHOAL_CTRL_FL_MIN_UCOS);
    if (*no_authority) return 0.0;
    const double zdd = -uc * q;
    const double zddd_d = -g->lambda21 * zdd - g->lambda22 * zdot - g->lambda23 * (x[2] - z_d);
    const double qdot_d = (u * e->sin_th * q * q - zddd_d) / uc;
    return (qdot_d - aq) / bq;
}

double shoal_ctrl_fl_heading_at(const shoal_vehicle *v, const shoal_ctrl_fl_eval *e,
                                const double x[SHOAL_NSTATE], double psi_rad,
                                const shoal_actuators *act, const shoal_ctrl_fl_gains *g,
                                double psi_d, int *no_authority) {
    const double psi = psi_rad, q = x[11], r = x[12];
    const double cth = e->cos_th, sph = e->sin_ph, cph = e->cos_ph;
    const double ar = accel(v, e, 0.0, act->delta_s_rad, 1, 5);
    const double br = accel(v, e, 1.0, act->delta_s_rad, 1, 5) - ar;
    const double k = cph / cth; /* ψ̈ ≈ k ṙ */
    *no_authority = !(fabs(br * k) > SHOAL_CTRL_FL_MIN_AUTHORITY);
    if (*no_authority) return 0.0;
    const double psidot = (q * sph + r * cph) / cth;
    const double e_psi = shoal_ctrl_wrap_pi(psi - psi_d);
    const double psidd_d = -g->lambda31 * psidot - g->lambda32 * e_psi;
    return (psidd_d / k - ar) / br;
}

double shoal_ctrl_fl_speed(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                           const shoal_actuators *act, const double nu_c[6],
                           const shoal_ctrl_fl_gains *g, double u_d, int *no_authority) {
    shoal_ctrl_fl_eval e;
    shoal_ctrl_fl_prepare(v, x, act, nu_c, &e);
    return shoal_ctrl_fl_speed_at(v, &e, act, g, u_d, no_authority);
}

double shoal_ctrl_fl_depth(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                           const shoal_actuators *act, const double nu_c[6],
                           const shoal_ctrl_fl_gains *g, double z_d, int *no_authority) {
    shoal_ctrl_fl_eval e;
    shoal_ctrl_fl_prepare(v, x, act, nu_c, &e);
    return shoal_ctrl_fl_depth_at(v, &e, x, act, g, z_d, no_authority);
}

double shoal_ctrl_fl_heading(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                             const shoal_actuators *act, const double nu_c[6],
                             const shoal_ctrl_fl_gains *g, double psi_d, int *no_authority) {
    shoal_ctrl_fl_eval e;
    shoal_ctrl_fl_prepare(v, x, act, nu_c, &e);
    return shoal_ctrl_fl_heading_at(v, &e, x, shoal_quat_yaw(x + 3), act, g, psi_d, no_authority);
}

/* The lanes' laws compiled once, for the baseline instruction set (fl_lanes.h). */
void shoal_ctrl_fl_lanes(const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, int on_speed,
                         int on_depth, int on_heading, size_t count,
                         const shoal_ctrl_fl_lanes_in *in, double *T_N, double *ds_rad,
                         double *dr_rad) {
    shoal_ctrl_fl_lanes_body(v, g, on_speed, on_depth, on_heading, count, in, T_N, ds_rad, dr_rad);
}
