/* dynamics.c — the single-vehicle reference of the 6-DOF model (vehicle/MODEL.md §9):
 *
 *   (M_RB + M_A) ν̇ = τ_restoring + τ_drag + τ_lift + τ_added-mass + τ_thrust − C_RB(ν)ν
 *   η̇₁ = R(q) ν₁,  q̇ = ½ q ⊗ (0, ω)
 *
 * The terms are the functions of shoal_terms.h; they are summed here and nowhere else, in a
 * fixed order (determinism, CONTRIBUTING.md §9). Nothing here allocates or fails (CONTRIBUTING.md
  * §7).
 */
#include <math.h>

#include "shoal_arc.h"
#include "shoal_terms.h"
#include "shoal_vehicle.h"

void shoal_vehicle_deriv(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                         const shoal_actuators *a, const double nu_c[6], unsigned terms,
                         double xdot[SHOAL_NSTATE]) {
    const shoal_coeffs *c = &v->c;
    const double *quat = x + 3;
    const double *nu = x + 7;
    double nu_r[6];
    for (int i = 0; i < 6; i++) nu_r[i] = nu_c ? nu[i] - nu_c[i] : nu[i];

    double t_res[6] = {0}, t_drag[6] = {0}, t_lift[6] = {0}, t_am[6] = {0}, t_thr[6] = {0},
           t_rb[6] = {0};

    if (terms & SHOAL_TERM_RESTORING) {
        double down[3];
        shoal_quat_down(quat, down);
        shoal_term_restoring(v->weight_N, v->buoyancy_N, v->rg_m[0], v->rg_m[1], v->rg_m[2], 0.0,
                             0.0, 0.0, down, t_res);
    }
    if (terms & SHOAL_TERM_DRAG)
        shoal_term_drag(c->Xuu, c->Yvv, c->Yrr, c->Zww, c->Zqq, c->Kpp, c->Mww, c->Mqq, c->Nvv,
                        c->Nrr, nu_r, t_drag);

    const int lift_on = (terms & SHOAL_TERM_LIFT) != 0;
    const int am_on = (terms & SHOAL_TERM_ADDED_MASS_VEL) != 0;
    if (lift_on || am_on) {
        shoal_uprod comb, ampart, k_lift, k_am;
        shoal_uprod_of(c, &v->parts, &comb, &ampart);
        shoal_uprod_split(&comb, &ampart, lift_on, am_on, &k_lift, &k_am);
        if (lift_on)
            shoal_term_lift(&k_lift, c->Yuudr, c->Zuuds, c->Muuds, c->Nuudr, nu_r, a->delta_r_rad,
                            a->delta_s_rad, t_lift);
        if (am_on) {
            static const double still[6] = {0};
            double t_cur[6];
            shoal_term_added_mass(c->Xwq, c->Xqq, c->Xvr, c->Xrr, c->Ywp, c->Ypq, c->Zvp, c->Zrp,
                                  c->Mvp, c->Mrp, c->Nwp, c->Npq, &k_am, nu_r, t_am);
            shoal_term_current_inertia(c->Xudot, c->Yvdot, c->Zwdot, c->Mwdot, c->Nvdot, nu,
                                       nu_c ? nu_c : still, t_cur);
            for (int i = 0; i < 6; i++) t_am[i] += t_cur[i];
        }
    }
    if (terms & SHOAL_TERM_THRUST) {
        for (int k = 0; k < v->nprop && k < 2; k++) {
            double T, Q, tk[6];
            shoal_term_propeller(&v->prop[k], v->rho_kg_m3, nu_r[0], a->n_rps, &T, &Q);
            shoal_term_thrust(T, Q, tk);
            for (int i = 0; i < 6; i++) t_thr[i] += tk[i];
        }
    }
    if (terms & SHOAL_TERM_RIGID_BODY)
        shoal_term_rigid_body(v->mass_kg, v->rg_m, v->inertia_kgm2, nu, t_rb);

    /* The one sum. */
    double tau[6];
    for (int i = 0; i < 6; i++)
        tau[i] = t_res[i] + t_drag[i] + t_lift[i] + t_am[i] + t_thr[i] + t_rb[i];

    /* ν̇ = (M_RB + M_A)⁻¹ τ, the inverse computed once at assembly. */
    const double *Mi = v->mass_inverse;
    for (int i = 0; i < 6; i++) {
        const double *row = Mi + 6 * i;
        xdot[7 + i] = row[0] * tau[0] + row[1] * tau[1] + row[2] * tau[2] + row[3] * tau[3] +
                      row[4] * tau[4] + row[5] * tau[5];
    }
    shoal_term_kinematics(quat, nu, xdot, xdot + 3);
}

void shoal_vehicle_rk4(const shoal_vehicle *v, double x[SHOAL_NSTATE], const shoal_actuators *a,
                       const double nu_c[6], unsigned terms, double dt_s) {
    double k1[SHOAL_NSTATE], k2[SHOAL_NSTATE], k3[SHOAL_NSTATE], k4[SHOAL_NSTATE];
    double y[SHOAL_NSTATE];
    const double h = dt_s, h2 = 0.5 * dt_s;
    shoal_vehicle_deriv(v, x, a, nu_c, terms, k1);
    for (int i = 0; i < SHOAL_NSTATE; i++) y[i] = x[i] + h2 * k1[i];
    shoal_vehicle_deriv(v, y, a, nu_c, terms, k2);
    for (int i = 0; i < SHOAL_NSTATE; i++) y[i] = x[i] + h2 * k2[i];
    shoal_vehicle_deriv(v, y, a, nu_c, terms, k3);
    for (int i = 0; i < SHOAL_NSTATE; i++) y[i] = x[i] + h * k3[i];
    shoal_vehicle_deriv(v, y, a, nu_c, terms, k4);
    for (int i = 0; i < SHOAL_NSTATE; i++)
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    /* A surface craft back onto its plane (MODEL.md §9): its constrained ν̇ keeps w, p, q, z and
     * the quaternion's x, y at zero already; the projection holds them there exactly. */
    shoal_vehicle_surface_project(v->surface, x);
    /* Back onto the unit sphere: RK4 keeps |q| only to O(h⁵) per step. */
    double *q = x + 3;
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.0)
        for (int i = 0; i < 4; i++) q[i] /= n;
}

/* ZYX Euler angles (φ, θ, ψ) of q: R(q) = R_z(ψ)R_y(θ)R_x(φ) (Fossen (3.12), (3.13)). The
 * pitch and the yaw alone (the control laws' need: one atan2 and an asin fewer than all three)
 * are the same expressions, so the same bits. atan2 and asin are shoal_arc.h's (plain
 * arithmetic, within 2 ulp of libm's), so the fleet can evaluate them over a block of lanes
 * with the bits the single-vehicle reference gets. */
double shoal_quat_pitch(const double q[4]) { return shoal_arc_pitch(q[0], q[1], q[2], q[3]); }

double shoal_quat_yaw(const double q[4]) { return shoal_arc_yaw(q[0], q[1], q[2], q[3]); }

void shoal_quat_to_euler(const double q[4], double euler[3]) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    euler[0] = shoal_atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    euler[1] = shoal_quat_pitch(q);
    euler[2] = shoal_quat_yaw(q);
}

void shoal_euler_to_quat(const double e[3], double q[4]) {
    const double cf = cos(0.5 * e[0]), sf = sin(0.5 * e[0]);
    const double ct = cos(0.5 * e[1]), st = sin(0.5 * e[1]);
    const double cp = cos(0.5 * e[2]), sp = sin(0.5 * e[2]);
    q[0] = cf * ct * cp + sf * st * sp;
    q[1] = sf * ct * cp - cf * st * sp;
    q[2] = cf * st * cp + sf * ct * sp;
    q[3] = cf * ct * sp - sf * st * cp;
}
