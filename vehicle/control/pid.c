/* pid.c — PI(D) control with anti-windup, and the published PID loops (vehicle/MODEL.md §10; the
 * published method's 6.4–6.16).
 *
 *   u = k_p e + k_i ∫e dt + k_d ė,  clamped to [u_min, u_max]
 *
 * ė comes from the measured rate (derivative on measurement), never from differencing e, so a
 * setpoint step does not kick the output. Anti-windup (the fins saturate at ±δ_max):
 *   conditional   ∫e is frozen while the output is clamped and e would push it further in;
 *   back-calc     d(∫e)/dt = e + (u_sat − u)/(k_i T_t)   (Åström & Hägglund's tracking form).
 */
#include <math.h>
#include <string.h>

#include "shoal_ctrl.h"
#include "shoal_math.h"

double shoal_ctrl_pid_update(const shoal_ctrl_pid *p, shoal_ctrl_pid_state *s, double e,
                             double de_dt, double dt_s) {
    double u_raw = p->kp * e + p->ki * s->integ + p->kd * de_dt;
    double u = u_raw;
    if (u > p->u_max) u = p->u_max;
    if (u < p->u_min) u = p->u_min;
    s->saturated = (u != u_raw);
    if (s->saturated) s->n_saturated++;
    switch (p->antiwindup) {
    case SHOAL_CTRL_AW_CONDITIONAL:
        /* Integrate unless clamped and k_i e points the same way as the excess (u_raw − u). */
        if (!s->saturated || (p->ki * e) * (u_raw - u) < 0.0) s->integ += e * dt_s;
        break;
    case SHOAL_CTRL_AW_BACKCALC:
        if (p->ki != 0.0 && p->t_track_s > 0.0)
            s->integ += (e + (u - u_raw) / (p->ki * p->t_track_s)) * dt_s;
        else
            s->integ += e * dt_s;
        break;
    default: s->integ += e * dt_s; break;
    }
    return u;
}

void shoal_ctrl_pid_gains_default(shoal_ctrl_pid_gains *g) {
    /* Published gains for the published vehicle (vehicle/MODEL.md §10, Chen Yang 2007). */
    memset(g, 0, sizeof *g);
    g->speed_kp = 50.0;
    g->speed_ki = 0.0;
    g->depth_kp1 = -0.1;
    g->depth_kp2 = 1.0;
    g->depth_ki2 = 2.0;
    g->depth_kd2 = 0.0;
    /* Not published: a pitch-command limit keeps the outer loop from asking for a dive steeper
     * than the hull should fly; 30° is above the published runs' largest pitch (27°). */
    g->theta_max_rad = 30.0 * SHOAL_PI / 180.0;
    g->heading_kp = 1.0;
    g->heading_ki = 20.0;
    g->heading_kd = 0.0;
}

void shoal_ctrl_pid_loops_init(shoal_ctrl_pid_loops *L, const shoal_ctrl_pid_gains *g,
                               double delta_max_rad, double thrust_max_N) {
    memset(L, 0, sizeof *L);
    L->speed.kp = g->speed_kp;
    L->speed.ki = g->speed_ki;
    L->speed.u_min = 0.0; /* the propeller turns forward only (thrust.c) */
    L->speed.u_max = thrust_max_N > 0.0 ? thrust_max_N : HUGE_VAL;
    L->speed.antiwindup = SHOAL_CTRL_AW_CONDITIONAL;

    L->depth_kp1 = g->depth_kp1;
    L->theta_max_rad = g->theta_max_rad > 0.0 ? g->theta_max_rad : HUGE_VAL;
    L->depth_inner.kp = g->depth_kp2;
    L->depth_inner.ki = g->depth_ki2;
    L->depth_inner.kd = g->depth_kd2;
    L->depth_inner.u_min = -delta_max_rad;
    L->depth_inner.u_max = delta_max_rad;
    L->depth_inner.antiwindup = SHOAL_CTRL_AW_CONDITIONAL;

    L->heading.kp = g->heading_kp;
    L->heading.ki = g->heading_ki;
    L->heading.kd = g->heading_kd;
    L->heading.u_min = -delta_max_rad;
    L->heading.u_max = delta_max_rad;
    L->heading.antiwindup = SHOAL_CTRL_AW_CONDITIONAL;
}

double shoal_ctrl_pid_speed(shoal_ctrl_pid_loops *L, double u_m_s, double u_d_m_s, double dt_s) {
    /* T = K_p (U_d − u) + K_i ∫(U_d − u): no D term (the published loop is P). */
    return shoal_ctrl_pid_update(&L->speed, &L->s_speed, u_d_m_s - u_m_s, 0.0, dt_s);
}

double shoal_ctrl_pid_depth(shoal_ctrl_pid_loops *L, double z_m, double theta_rad, double q_rad_s,
                            double z_d_m, double dt_s) {
    /* Outer P: θ_d = K_p1 (z_d − z). With K_p1 < 0 a deeper setpoint asks for nose down. */
    double theta_d = L->depth_kp1 * (z_d_m - z_m);
    if (theta_d > L->theta_max_rad) theta_d = L->theta_max_rad;
    if (theta_d < -L->theta_max_rad) theta_d = -L->theta_max_rad;
    /* Inner PI(D) on e = θ − θ_d: nose above its command → δs > 0 (trailing edge down) → nose
     * down. ė = θ̇ ≈ q at small roll (derivative on measurement). */
    return shoal_ctrl_pid_update(&L->depth_inner, &L->s_depth, theta_rad - theta_d, q_rad_s, dt_s);
}

double shoal_ctrl_pid_heading(shoal_ctrl_pid_loops *L, double psi_rad, double r_rad_s,
                              double psi_d_rad, double dt_s) {
    /* e = wrap(ψ − ψ_d): heading right of its command → δr > 0 (nose to port). ė = ψ̇ ≈ r. */
    double e = shoal_ctrl_wrap_pi(psi_rad - psi_d_rad);
    return shoal_ctrl_pid_update(&L->heading, &L->s_heading, e, r_rad_s, dt_s);
}
