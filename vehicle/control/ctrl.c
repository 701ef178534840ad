/* ctrl.c — one controller for one vehicle: a scheme per loop (PID, LQR or feedback
 * linearisation; MODEL.md §10), designed from the vehicle's own model, stepped without
 * allocation.
 *
 * Tracking laws (the loops' outputs are a thrust demand and two fin angles). u in the speed
 * laws is the surge through the water, u_r = u − u_c (u_c the current's body-x component): the
 * setpoint is a speed through the water, as an AUV's rpm/speed map gives it, and the drag the
 * trim balances and the propeller's advance speed are relative to the water (MODEL.md §9).
 *   LQR speed    T  = T_trim(u_d) − K_u (u_r − u_d),  T_trim(u_d) = −X_u|u| u_d|u_d|: the
 *                linearised model's input is the thrust deviation about the trim that holds u_d
 *   LQR depth    δs = −K_d [q, z − z_d, θ]ᵀ       (Fig. 6.5: plain state feedback, z integrates)
 *   LQR heading  δr = −K_h [r, wrap(ψ − ψ_d)]ᵀ
 *   with an integrator (off by default; lqr.c), the loop's augmented gain also multiplies ξ,
 *                ξ̇ = u − u_d, z − z_d or wrap(ψ − ψ_d) (forward Euler over the control step),
 *                frozen (anti-windup) while the actuator saturates and the step of ξ would push
 *                the command further past its limit: the sign of −K_ξ e equals that of the excess
 *   PID, FL      pid.c, fl.c
 * The thrust becomes a propeller rate at u_r through the propeller model (thrust.c). Fin
 * commands beyond
 * ±δ_max and thrust outside what the propeller gives are clamped, counted and timed per loop.
 */
#include <math.h>
#include <string.h>

#include "shoal_ctrl.h"

static const char *const scheme_names[] = {"off", "pid", "lqr", "fl"};
static const char *const loop_names[] = {"speed", "depth", "heading"};

const char *shoal_ctrl_scheme_name(shoal_ctrl_scheme s) {
    return (s >= SHOAL_CTRL_OFF && s <= SHOAL_CTRL_FL) ? scheme_names[s] : "?";
}

int shoal_ctrl_scheme_parse(const char *name) {
    for (int i = 0; i <= SHOAL_CTRL_FL; i++)
        if (!strcmp(name, scheme_names[i])) return i;
    if (!strcmp(name, "feedback_linearisation") || !strcmp(name, "feedback_linearization"))
        return SHOAL_CTRL_FL;
    return -1;
}

const char *shoal_ctrl_loop_name(int loop) {
    return (loop >= 0 && loop < SHOAL_CTRL_NLOOP) ? loop_names[loop] : "?";
}

void shoal_ctrl_config_default(shoal_ctrl_config *c) {
    memset(c, 0, sizeof *c);
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) c->scheme[i] = SHOAL_CTRL_LQR;
    c->U_op_m_s = 1.5; /* the published operating speed (MODEL.md §10) */
    shoal_ctrl_pid_gains_default(&c->pid);
    shoal_ctrl_lqr_weights_default(&c->lqr);
    shoal_ctrl_fl_gains_default(&c->fl);
}

shoal_status shoal_ctrl_design_make(const shoal_vehicle *v, const shoal_ctrl_config *cfg,
                                    shoal_ctrl_design *out, shoal_error *err) {
    shoal_ctrl_design d;
    memset(&d, 0, sizeof d);
    d.cfg = *cfg;
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++)
        if (cfg->scheme[i] < SHOAL_CTRL_OFF || cfg->scheme[i] > SHOAL_CTRL_FL)
            return shoal_error_set(err, SHOAL_ERR_UNKNOWN, NULL, 0, 0,
                                   "control: unknown scheme %d for the %s loop", cfg->scheme[i],
                                   loop_names[i]);
    const int fins_needed =
        cfg->scheme[SHOAL_CTRL_DEPTH] != SHOAL_CTRL_OFF || cfg->scheme[SHOAL_CTRL_HEADING] != SHOAL_CTRL_OFF;
    if (fins_needed && (!v->has_fins || !(v->delta_max_rad > 0.0)))
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "control: vehicle '%s' has no fins (or delta_max %g rad) but a "
                               "depth or heading loop is on",
                               v->name, v->delta_max_rad);
    if (cfg->scheme[SHOAL_CTRL_SPEED] != SHOAL_CTRL_OFF && v->nprop < 1)
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "control: vehicle '%s' has no propeller but the speed loop is on",
                               v->name);
    shoal_status st = shoal_ctrl_linearise(v, cfg->U_op_m_s, &d.lin, err);
    if (st != SHOAL_OK) return st;
    int any_lqr = 0;
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) any_lqr |= cfg->scheme[i] == SHOAL_CTRL_LQR;
    if (any_lqr) {
        st = shoal_ctrl_lqr_design(&d.lin, &cfg->lqr, &d.lqr, err);
        if (st != SHOAL_OK) return st;
    } else if (shoal_ctrl_lqr_design(&d.lin, &cfg->lqr, &d.lqr, NULL) != SHOAL_OK) {
        memset(&d.lqr, 0, sizeof d.lqr); /* only reported, not used */
    }
    d.delta_max_rad = v->delta_max_rad > 0.0 ? v->delta_max_rad : 0.0;
    double tmax = 0.0;
    for (int k = 0; k < v->nprop && k < 2; k++) {
        const double nmax = v->prop[k].max_rpm > 0.0 ? v->prop[k].max_rpm / 60.0 : 100.0;
        double T, Q;
        shoal_propeller_force(&v->prop[k], v->rho_kg_m3, cfg->U_op_m_s, nmax, &T, &Q);
        tmax += T;
    }
    d.thrust_max_N = tmax;
    *out = d;
    return SHOAL_OK;
}

void shoal_ctrl_reset(const shoal_ctrl_design *d, shoal_ctrl_state *s) {
    memset(s, 0, sizeof *s);
    shoal_ctrl_pid_loops_init(&s->pid, &d->cfg.pid, d->delta_max_rad, d->thrust_max_N);
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) s->sat_first_s[i] = s->sat_last_s[i] = -1.0;
}

static void note(shoal_ctrl_state *s, int loop, double demand, int sat) {
    if (fabs(demand) > s->demand_max[loop]) s->demand_max[loop] = fabs(demand);
    s->saturated[loop] = sat;
    if (sat) {
        s->sat_steps[loop]++;
        if (s->sat_first_s[loop] < 0.0) s->sat_first_s[loop] = s->t_s;
        s->sat_last_s[loop] = s->t_s;
    }
}

/* Advance a loop's LQR integral ξ by e dt, unless the command was clamped (excess = asked −
 * given ≠ 0) and this step's change of the command, −k_xi e dt, points the same way as the
 * excess: integrating then would only wind ξ up. */
static void integrate(shoal_ctrl_state *s, int loop, double k_xi, double e, double excess,
                      double dt_s) {
    if (excess != 0.0 && (-k_xi * e) * excess > 0.0) {
        s->int_frozen[loop]++;
        return;
    }
    s->lqr_int[loop] += e * dt_s;
}

static double clamp_fin(double d, double lim, int *sat) {
    *sat = fabs(d) > lim;
    return d > lim ? lim : (d < -lim ? -lim : d);
}

void shoal_ctrl_step(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_state *s,
                     const double x[SHOAL_NSTATE], const shoal_actuators *act,
                     const double nu_c[6], const shoal_ctrl_setpoint *sp, double dt_s,
                     shoal_actuators *cmd) {
    double eul[3];
    shoal_quat_to_euler(x + 3, eul);
    const double z = x[2], th = eul[1], psi = eul[2];
    const double u = nu_c ? x[7] - nu_c[0] : x[7], q = x[11], r = x[12]; /* u: through water */
    const double dmax = d->delta_max_rad;
    const double Xuu = v->c.Xuu;
    int sat = 0, noauth = 0;

    /* speed → thrust → rate */
    double T = 0.0;
    switch (d->cfg.scheme[SHOAL_CTRL_SPEED]) {
    case SHOAL_CTRL_PID: T = shoal_ctrl_pid_speed(&s->pid, u, sp->u_m_s, dt_s); break;
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_SPEED])
            T = -Xuu * sp->u_m_s * fabs(sp->u_m_s) -
                (d->lqr.K_speed_aug[0] * (u - sp->u_m_s) +
                 d->lqr.K_speed_aug[1] * s->lqr_int[SHOAL_CTRL_SPEED]);
        else
            T = -Xuu * sp->u_m_s * fabs(sp->u_m_s) - d->lqr.K_speed * (u - sp->u_m_s);
        break;
    case SHOAL_CTRL_FL:
        T = shoal_ctrl_fl_speed(v, x, act, nu_c, &d->cfg.fl, sp->u_m_s, &noauth);
        break;
    default: T = -Xuu * sp->u_m_s * fabs(sp->u_m_s); break;
    }
    double n = 0.0;
    int tsat = shoal_ctrl_thrust_to_rate(v, u, T, &n);
    note(s, SHOAL_CTRL_SPEED, T,
         tsat == 1 || (d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_PID && s->pid.s_speed.saturated));
    cmd->n_rps = n;
    if (d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_LQR && d->lqr.integrator[SHOAL_CTRL_SPEED])
        /* Saturated thrust: below what n = 0 gives (excess < 0) or above n_max's (> 0). */
        integrate(s, SHOAL_CTRL_SPEED, d->lqr.K_speed_aug[1], u - sp->u_m_s,
                  tsat == 1 ? (n > 0.0 ? 1.0 : -1.0) : 0.0, dt_s);

    /* depth → δs */
    double ds = 0.0;
    switch (d->cfg.scheme[SHOAL_CTRL_DEPTH]) {
    case SHOAL_CTRL_PID:
        ds = shoal_ctrl_pid_depth(&s->pid, z, th, q, sp->z_m, dt_s);
        sat = s->pid.s_depth.saturated;
        break;
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_DEPTH])
            ds = -(d->lqr.K_depth_aug[0] * q + d->lqr.K_depth_aug[1] * (z - sp->z_m) +
                   d->lqr.K_depth_aug[2] * th +
                   d->lqr.K_depth_aug[3] * s->lqr_int[SHOAL_CTRL_DEPTH]);
        else
            ds = -(d->lqr.K_depth[0] * q + d->lqr.K_depth[1] * (z - sp->z_m) +
                   d->lqr.K_depth[2] * th);
        break;
    case SHOAL_CTRL_FL:
        ds = shoal_ctrl_fl_depth(v, x, act, nu_c, &d->cfg.fl, sp->z_m, &noauth);
        break;
    default: break;
    }
    double ds_c = clamp_fin(ds, dmax, &sat);
    note(s, SHOAL_CTRL_DEPTH, ds, sat || (d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_PID &&
                                          s->pid.s_depth.saturated));
    cmd->delta_s_rad = ds_c;
    if (d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_LQR && d->lqr.integrator[SHOAL_CTRL_DEPTH])
        integrate(s, SHOAL_CTRL_DEPTH, d->lqr.K_depth_aug[3], z - sp->z_m, ds - ds_c, dt_s);

    /* heading → δr */
    double dr = 0.0;
    switch (d->cfg.scheme[SHOAL_CTRL_HEADING]) {
    case SHOAL_CTRL_PID: dr = shoal_ctrl_pid_heading(&s->pid, psi, r, sp->psi_rad, dt_s); break;
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_HEADING])
            dr = -(d->lqr.K_heading_aug[0] * r +
                   d->lqr.K_heading_aug[1] * shoal_ctrl_wrap_pi(psi - sp->psi_rad) +
                   d->lqr.K_heading_aug[2] * s->lqr_int[SHOAL_CTRL_HEADING]);
        else
            dr = -(d->lqr.K_heading[0] * r +
                   d->lqr.K_heading[1] * shoal_ctrl_wrap_pi(psi - sp->psi_rad));
        break;
    case SHOAL_CTRL_FL:
        dr = shoal_ctrl_fl_heading(v, x, act, nu_c, &d->cfg.fl, sp->psi_rad, &noauth);
        break;
    default: break;
    }
    double dr_c = clamp_fin(dr, dmax, &sat);
    note(s, SHOAL_CTRL_HEADING, dr, sat || (d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_PID &&
                                            s->pid.s_heading.saturated));
    cmd->delta_r_rad = dr_c;
    if (d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_LQR &&
        d->lqr.integrator[SHOAL_CTRL_HEADING])
        integrate(s, SHOAL_CTRL_HEADING, d->lqr.K_heading_aug[2],
                  shoal_ctrl_wrap_pi(psi - sp->psi_rad), dr - dr_c, dt_s);

    s->t_s += dt_s;
    s->steps++;
}
