/* ctrl.c — one controller for one vehicle: a scheme per loop (PID, LQR or feedback
 * linearisation; vehicle/MODEL.md §10), designed from the vehicle's own model, stepped without
 * allocation.
 *
 * Tracking laws (the loops' outputs are a thrust demand and two fin angles). u in the speed
 * laws is the surge through the water, u_r = u − u_c (u_c the current's body-x component): the
 * setpoint is a speed through the water, as an AUV's rpm/speed map gives it, and the drag the
 * trim balances and the propeller's advance speed are relative to the water (vehicle/MODEL.md §9).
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
 * commands beyond ±δ_max and thrust outside what the propeller gives are clamped, counted and
 * timed per loop. z_d and ψ_d are the shaped references when reference shaping is on (the
 * default; shoal_ctrl_shaping in shoal_ctrl.h), the raw setpoints otherwise.
 */
#include <math.h>
#include <string.h>

#include "shoal_ctrl.h"
#include "shoal_math.h"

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

void shoal_ctrl_shaping_default(shoal_ctrl_shaping *s) {
    s->enabled = 1;
    /* Not published. 0.4 m/s: a 15.5° dive at 1.5 m/s (the missions' ramp since they had one). */
    s->depth_rate_m_s = 0.4;
    /* 20°: above that steady dive, below the published FL dive's 27° and well inside the
     * model's range (80°). */
    s->pitch_max_rad = 20.0 * SHOAL_PI / 180.0;
    /* 8°/s: starfish_ctd's LQR holds a steady 8°/s turn at 1.5 m/s with ≈ 6° of rudder; at
     * 10°/s it needs 13° (the ±13.6° limit), so the published 180° in ≈ 15 s (12°/s on
     * average) is beyond it (scenarios/control/RESULTS.md). */
    s->turn_rate_rad_s = 8.0 * SHOAL_PI / 180.0;
}

void shoal_ctrl_config_default(shoal_ctrl_config *c) {
    memset(c, 0, sizeof *c);
    for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) c->scheme[i] = SHOAL_CTRL_LQR;
    c->U_op_m_s = 1.5; /* the published operating speed (vehicle/MODEL.md §10) */
    shoal_ctrl_pid_gains_default(&c->pid);
    shoal_ctrl_lqr_weights_default(&c->lqr);
    shoal_ctrl_fl_gains_default(&c->fl);
    shoal_ctrl_shaping_default(&c->shaping);
}

/* The shaping's e_max (shoal_ctrl.h): the depth error at which the depth law settles to the
 * pitch limit. */
static double depth_lead_max(const shoal_ctrl_design *d) {
    const shoal_ctrl_config *c = &d->cfg;
    const double th = c->shaping.pitch_max_rad;
    switch (c->scheme[SHOAL_CTRL_DEPTH]) {
    case SHOAL_CTRL_LQR: {
        const int aug = d->lqr.integrator[SHOAL_CTRL_DEPTH];
        const double Kz = aug ? d->lqr.K_depth_aug[1] : d->lqr.K_depth[1];
        const double Kth = aug ? d->lqr.K_depth_aug[2] : d->lqr.K_depth[2];
        return Kz != 0.0 ? fabs(Kth / Kz) * th : HUGE_VAL;
    }
    case SHOAL_CTRL_PID: return c->pid.depth_kp1 != 0.0 ? th / fabs(c->pid.depth_kp1) : HUGE_VAL;
    case SHOAL_CTRL_FL:
        return c->fl.lambda23 > 0.0 ? c->fl.lambda22 / c->fl.lambda23 * c->U_op_m_s * sin(th)
                                    : HUGE_VAL;
    default: return HUGE_VAL;
    }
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
    const int fins_needed = cfg->scheme[SHOAL_CTRL_DEPTH] != SHOAL_CTRL_OFF ||
                            cfg->scheme[SHOAL_CTRL_HEADING] != SHOAL_CTRL_OFF;
    if (fins_needed && (!v->has_fins || !(v->delta_max_rad > 0.0)))
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "control: vehicle '%s' has no fins (or delta_max %g rad) but a "
                               "depth or heading loop is on",
                               v->name, v->delta_max_rad);
    if (cfg->scheme[SHOAL_CTRL_SPEED] != SHOAL_CTRL_OFF && v->nprop < 1)
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "control: vehicle '%s' has no propeller but the speed loop is on",
                               v->name);
    const shoal_ctrl_shaping *sh = &cfg->shaping;
    if (sh->enabled &&
        (!(sh->depth_rate_m_s > 0.0 && sh->depth_rate_m_s <= SHOAL_CTRL_DEPTH_RATE_MAX_M_S) ||
         !(sh->pitch_max_rad >= SHOAL_CTRL_PITCH_MIN_DEG * SHOAL_PI / 180.0 &&
           sh->pitch_max_rad <= SHOAL_CTRL_PITCH_MAX_DEG * SHOAL_PI / 180.0) ||
         !(sh->turn_rate_rad_s >= SHOAL_CTRL_TURN_RATE_MIN_DEG_S * SHOAL_PI / 180.0 &&
           sh->turn_rate_rad_s <= SHOAL_CTRL_TURN_RATE_MAX_DEG_S * SHOAL_PI / 180.0)))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "control: shaping out of range (depth rate %g m/s in (0, %g], "
                               "pitch %g deg in [%g, %g], turn rate %g deg/s in [%g, %g])",
                               sh->depth_rate_m_s, SHOAL_CTRL_DEPTH_RATE_MAX_M_S,
                               sh->pitch_max_rad * 180.0 / SHOAL_PI, SHOAL_CTRL_PITCH_MIN_DEG,
                               SHOAL_CTRL_PITCH_MAX_DEG, sh->turn_rate_rad_s * 180.0 / SHOAL_PI,
                               SHOAL_CTRL_TURN_RATE_MIN_DEG_S, SHOAL_CTRL_TURN_RATE_MAX_DEG_S);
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
    d.depth_lead_max_m = sh->enabled ? depth_lead_max(&d) : HUGE_VAL;
    if (sh->enabled && d.cfg.pid.theta_max_rad > sh->pitch_max_rad)
        d.cfg.pid.theta_max_rad = sh->pitch_max_rad; /* the PID outer loop's own θ_d limit */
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

/* x moved toward target by at most step (step ≥ 0): exactly target once within reach. */
static double toward(double x, double target, double step) {
    const double e = target - x;
    return fabs(e) <= step ? target : (e > 0.0 ? x + step : x - step);
}

/* The shaped depth and heading references (shoal_ctrl_shaping); the raw setpoints when off. */
static void shape(const shoal_ctrl_design *d, shoal_ctrl_state *s, double z, double psi,
                  const shoal_ctrl_setpoint *sp, double dt_s, double *z_d, double *psi_d) {
    const shoal_ctrl_shaping *sh = &d->cfg.shaping;
    if (!sh->enabled) {
        *z_d = sp->z_m;
        *psi_d = sp->psi_rad;
        return;
    }
    if (!s->ref_started) {
        s->ref_z_m = z;
        s->ref_psi_rad = psi;
        s->ref_started = 1;
    }
    s->ref_z_m = toward(s->ref_z_m, sp->z_m, sh->depth_rate_m_s * dt_s);
    /* −wrap(ψ_ref − ψ_d): the way the heading laws turn for wrap(ψ − ψ_d), ties (exactly 180°)
     * included (wrap to [−π, π) gives −π, so both turn toward increasing ψ). */
    const double dpsi = -shoal_ctrl_wrap_pi(s->ref_psi_rad - sp->psi_rad);
    const double step = sh->turn_rate_rad_s * dt_s;
    s->ref_psi_rad = fabs(dpsi) <= step
                         ? sp->psi_rad
                         : shoal_ctrl_wrap_pi(s->ref_psi_rad + (dpsi > 0 ? step : -step));
    const double e = d->depth_lead_max_m;
    *z_d = s->ref_z_m < z - e ? z - e : (s->ref_z_m > z + e ? z + e : s->ref_z_m);
    *psi_d = s->ref_psi_rad;
}

static double clamp_fin(double d, double lim, int *sat) {
    *sat = fabs(d) > lim;
    return d > lim ? lim : (d < -lim ? -lim : d);
}

void shoal_ctrl_step_begin(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_state *s,
                           const double x[SHOAL_NSTATE], const shoal_actuators *act,
                           const double nu_c[6], const shoal_ctrl_setpoint *sp, double dt_s,
                           shoal_actuators *cmd, shoal_ctrl_pending *pend) {
    /* θ, ψ of shoal_quat_to_euler (the laws use no roll): one atan2 fewer */
    shoal_ctrl_step_begin_at(d, v, s, x, shoal_quat_pitch(x + 3), shoal_quat_yaw(x + 3), act, nu_c,
                             sp, dt_s, cmd, pend);
}

void shoal_ctrl_step_begin_at(const shoal_ctrl_design *d, const shoal_vehicle *v,
                              shoal_ctrl_state *s, const double x[SHOAL_NSTATE], double th,
                              double psi, const shoal_actuators *act, const double nu_c[6],
                              const shoal_ctrl_setpoint *sp, double dt_s, shoal_actuators *cmd,
                              shoal_ctrl_pending *pend) {
    const double z = x[2];
    const double u = nu_c ? x[7] - nu_c[0] : x[7], q = x[11], r = x[12]; /* u: through water */
    const double dmax = d->delta_max_rad;
    const double Xuu = v->c.Xuu;
    int sat = 0, noauth = 0;
    double z_d, psi_d; /* the depth and heading the laws track: shaped, or the raw setpoints */
    shape(d, s, z, psi, sp, dt_s, &z_d, &psi_d);
    /* the feedback-linearisation laws' model terms, once for all their loops */
    shoal_ctrl_fl_eval fle;
    if (d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_FL ||
        d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_FL ||
        d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_FL)
        shoal_ctrl_fl_prepare(v, x, act, nu_c, &fle);

    /* speed → thrust → rate */
    double T = 0.0;
    switch (d->cfg.scheme[SHOAL_CTRL_SPEED]) {
    // clang-format off
    case SHOAL_CTRL_PID: T = shoal_ctrl_pid_speed(&s->pid, u, sp->u_m_s, dt_s); break;
    // clang-format on
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_SPEED])
            T = -Xuu * sp->u_m_s * fabs(sp->u_m_s) -
                (d->lqr.K_speed_aug[0] * (u - sp->u_m_s) +
                 d->lqr.K_speed_aug[1] * s->lqr_int[SHOAL_CTRL_SPEED]);
        else
            T = -Xuu * sp->u_m_s * fabs(sp->u_m_s) - d->lqr.K_speed * (u - sp->u_m_s);
        break;
    case SHOAL_CTRL_FL:
        T = shoal_ctrl_fl_speed_at(v, &fle, act, &d->cfg.fl, sp->u_m_s, &noauth);
        break;
    // clang-format off
    default: T = -Xuu * sp->u_m_s * fabs(sp->u_m_s); break;
        // clang-format on
    }
    /* The thrust → rate inversion and the speed loop's report are shoal_ctrl_step_end's: no
     * other loop reads what they write. */
    pend->T_N = T;
    pend->u_r_m_s = u;

    /* depth → δs */
    double ds = 0.0;
    switch (d->cfg.scheme[SHOAL_CTRL_DEPTH]) {
    case SHOAL_CTRL_PID:
        ds = shoal_ctrl_pid_depth(&s->pid, z, th, q, z_d, dt_s);
        sat = s->pid.s_depth.saturated;
        break;
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_DEPTH])
            ds = -(d->lqr.K_depth_aug[0] * q + d->lqr.K_depth_aug[1] * (z - z_d) +
                   d->lqr.K_depth_aug[2] * th +
                   d->lqr.K_depth_aug[3] * s->lqr_int[SHOAL_CTRL_DEPTH]);
        else
            ds = -(d->lqr.K_depth[0] * q + d->lqr.K_depth[1] * (z - z_d) + d->lqr.K_depth[2] * th);
        break;
    case SHOAL_CTRL_FL:
        ds = shoal_ctrl_fl_depth_at(v, &fle, x, act, &d->cfg.fl, z_d, &noauth);
        break;
    default: break;
    }
    double ds_c = clamp_fin(ds, dmax, &sat);
    note(s, SHOAL_CTRL_DEPTH, ds,
         sat || (d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_PID && s->pid.s_depth.saturated));
    cmd->delta_s_rad = ds_c;
    /* ξ integrates only once the shaped reference stands at the setpoint within the pitch
     * limit's reach: a ramp's lag is not a steady error, and ξ's term, outside e_max's bound,
     * would pitch the vehicle past the limit. */
    const int depth_moving = d->cfg.shaping.enabled && (s->ref_z_m != sp->z_m || z_d != s->ref_z_m);
    if (d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_LQR && d->lqr.integrator[SHOAL_CTRL_DEPTH] &&
        !depth_moving)
        integrate(s, SHOAL_CTRL_DEPTH, d->lqr.K_depth_aug[3], z - z_d, ds - ds_c, dt_s);

    /* heading → δr */
    double dr = 0.0;
    switch (d->cfg.scheme[SHOAL_CTRL_HEADING]) {
    // clang-format off
    case SHOAL_CTRL_PID: dr = shoal_ctrl_pid_heading(&s->pid, psi, r, psi_d, dt_s); break;
    // clang-format on
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_HEADING])
            dr = -(d->lqr.K_heading_aug[0] * r +
                   d->lqr.K_heading_aug[1] * shoal_ctrl_wrap_pi(psi - psi_d) +
                   d->lqr.K_heading_aug[2] * s->lqr_int[SHOAL_CTRL_HEADING]);
        else
            dr = -(d->lqr.K_heading[0] * r + d->lqr.K_heading[1] * shoal_ctrl_wrap_pi(psi - psi_d));
        break;
    case SHOAL_CTRL_FL:
        dr = shoal_ctrl_fl_heading_at(v, &fle, x, psi, act, &d->cfg.fl, psi_d, &noauth);
        break;
    default: break;
    }
    double dr_c = clamp_fin(dr, dmax, &sat);
    note(s, SHOAL_CTRL_HEADING, dr,
         sat ||
             (d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_PID && s->pid.s_heading.saturated));
    cmd->delta_r_rad = dr_c;
    if (d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_LQR &&
        d->lqr.integrator[SHOAL_CTRL_HEADING] &&
        !(d->cfg.shaping.enabled && s->ref_psi_rad != sp->psi_rad)) /* as depth: not mid-turn */
        integrate(s, SHOAL_CTRL_HEADING, d->lqr.K_heading_aug[2], shoal_ctrl_wrap_pi(psi - psi_d),
                  dr - dr_c, dt_s);
}

void shoal_ctrl_step_end(const shoal_ctrl_design *d, shoal_ctrl_state *s,
                         const shoal_ctrl_setpoint *sp, const shoal_ctrl_pending *pend, int tsat,
                         double n, double dt_s, shoal_actuators *cmd) {
    const double T = pend->T_N, u = pend->u_r_m_s;
    note(s, SHOAL_CTRL_SPEED, T,
         tsat == 1 ||
             (d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_PID && s->pid.s_speed.saturated));
    cmd->n_rps = n;
    if (d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_LQR && d->lqr.integrator[SHOAL_CTRL_SPEED])
        /* Saturated thrust: below what n = 0 gives (excess < 0) or above n_max's (> 0). */
        integrate(s, SHOAL_CTRL_SPEED, d->lqr.K_speed_aug[1], u - sp->u_m_s,
                  tsat == 1 ? (n > 0.0 ? 1.0 : -1.0) : 0.0, dt_s);
    s->t_s += dt_s;
    s->steps++;
}

void shoal_ctrl_step(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_state *s,
                     const double x[SHOAL_NSTATE], const shoal_actuators *act, const double nu_c[6],
                     const shoal_ctrl_setpoint *sp, double dt_s, shoal_actuators *cmd) {
    shoal_ctrl_pending p;
    shoal_ctrl_step_begin(d, v, s, x, act, nu_c, sp, dt_s, cmd, &p);
    double n = 0.0;
    const int tsat = shoal_ctrl_thrust_to_rate(v, p.u_r_m_s, p.T_N, &n);
    shoal_ctrl_step_end(d, s, sp, &p, tsat, n, dt_s, cmd);
}

/* ---- many vehicles of one design: shoal_ctrl_step_begin_at / _end in phases over lanes ---- */

void shoal_ctrl_lanes_shape(const shoal_ctrl_design *d, shoal_ctrl_lanes *L, double dt_s) {
    for (size_t j = 0; j < L->count; j++) {
        const shoal_ctrl_setpoint sp = {L->sp_u_m_s[j], L->sp_z_m[j], L->sp_psi_rad[j]};
        shape(d, L->s[j], L->z_m[j], L->psi_rad[j], &sp, dt_s, &L->z_d_m[j], &L->psi_d_rad[j]);
    }
}

/* The speed law's thrust demand of every lane (shoal_ctrl_step_begin_at's speed switch). */
static void lanes_speed(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_lanes *L,
                        double dt_s) {
    const size_t n = L->count;
    const double Xuu = v->c.Xuu;
    const double *u = L->u_r_m_s, *ud = L->sp_u_m_s;
    double *T = L->T_N;
    switch (d->cfg.scheme[SHOAL_CTRL_SPEED]) {
    case SHOAL_CTRL_PID:
        for (size_t j = 0; j < n; j++)
            T[j] = shoal_ctrl_pid_speed(&L->s[j]->pid, u[j], ud[j], dt_s);
        break;
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_SPEED]) {
            const double k0 = d->lqr.K_speed_aug[0], k1 = d->lqr.K_speed_aug[1];
            for (size_t j = 0; j < n; j++)
                T[j] = -Xuu * ud[j] * fabs(ud[j]) -
                       (k0 * (u[j] - ud[j]) + k1 * L->s[j]->lqr_int[SHOAL_CTRL_SPEED]);
        } else {
            const double k = d->lqr.K_speed;
            for (size_t j = 0; j < n; j++) T[j] = -Xuu * ud[j] * fabs(ud[j]) - k * (u[j] - ud[j]);
        }
        break;
    case SHOAL_CTRL_FL: memcpy(T, L->fl_T_N, n * sizeof *T); break;
    default:
        for (size_t j = 0; j < n; j++) T[j] = -Xuu * ud[j] * fabs(ud[j]);
        break;
    }
}

/* The depth law's raw δs of every lane (shoal_ctrl_step_begin_at's depth switch). */
static void lanes_depth_law(const shoal_ctrl_design *d, shoal_ctrl_lanes *L, double dt_s,
                            double *ds) {
    const size_t n = L->count;
    const double *z = L->z_m, *zd = L->z_d_m, *th = L->th_rad, *q = L->q_rad_s;
    switch (d->cfg.scheme[SHOAL_CTRL_DEPTH]) {
    case SHOAL_CTRL_PID:
        for (size_t j = 0; j < n; j++)
            ds[j] = shoal_ctrl_pid_depth(&L->s[j]->pid, z[j], th[j], q[j], zd[j], dt_s);
        break;
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_DEPTH]) {
            const double *k = d->lqr.K_depth_aug;
            for (size_t j = 0; j < n; j++)
                ds[j] = -(k[0] * q[j] + k[1] * (z[j] - zd[j]) + k[2] * th[j] +
                          k[3] * L->s[j]->lqr_int[SHOAL_CTRL_DEPTH]);
        } else {
            const double *k = d->lqr.K_depth;
            for (size_t j = 0; j < n; j++)
                ds[j] = -(k[0] * q[j] + k[1] * (z[j] - zd[j]) + k[2] * th[j]);
        }
        break;
    case SHOAL_CTRL_FL: memcpy(ds, L->fl_ds_rad, n * sizeof *ds); break;
    default:
        for (size_t j = 0; j < n; j++) ds[j] = 0.0;
        break;
    }
}

/* The heading law's raw δr of every lane (shoal_ctrl_step_begin_at's heading switch). */
static void lanes_heading_law(const shoal_ctrl_design *d, shoal_ctrl_lanes *L, double dt_s,
                              double *dr) {
    const size_t n = L->count;
    const double *psi = L->psi_rad, *psid = L->psi_d_rad, *r = L->r_rad_s;
    switch (d->cfg.scheme[SHOAL_CTRL_HEADING]) {
    case SHOAL_CTRL_PID:
        for (size_t j = 0; j < n; j++)
            dr[j] = shoal_ctrl_pid_heading(&L->s[j]->pid, psi[j], r[j], psid[j], dt_s);
        break;
    case SHOAL_CTRL_LQR:
        if (d->lqr.integrator[SHOAL_CTRL_HEADING]) {
            const double *k = d->lqr.K_heading_aug;
            for (size_t j = 0; j < n; j++)
                dr[j] = -(k[0] * r[j] + k[1] * shoal_ctrl_wrap_pi(psi[j] - psid[j]) +
                          k[2] * L->s[j]->lqr_int[SHOAL_CTRL_HEADING]);
        } else {
            const double *k = d->lqr.K_heading;
            for (size_t j = 0; j < n; j++)
                dr[j] = -(k[0] * r[j] + k[1] * shoal_ctrl_wrap_pi(psi[j] - psid[j]));
        }
        break;
    case SHOAL_CTRL_FL: memcpy(dr, L->fl_dr_rad, n * sizeof *dr); break;
    default:
        for (size_t j = 0; j < n; j++) dr[j] = 0.0;
        break;
    }
}

void shoal_ctrl_lanes_begin(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_lanes *L,
                            double dt_s) {
    const size_t n = L->count;
    const double dmax = d->delta_max_rad;
    double raw[SHOAL_CTRL_LANES_MAX];
    lanes_speed(d, v, L, dt_s);

    /* depth: the report, the clamp and ξ as shoal_ctrl_step_begin_at */
    lanes_depth_law(d, L, dt_s, raw);
    const int depth_pid = d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_PID;
    const int depth_xi = d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_LQR &&
                         d->lqr.integrator[SHOAL_CTRL_DEPTH];
    for (size_t j = 0; j < n; j++) {
        shoal_ctrl_state *s = L->s[j];
        int sat = 0;
        const double ds = raw[j], ds_c = clamp_fin(ds, dmax, &sat);
        note(s, SHOAL_CTRL_DEPTH, ds, sat || (depth_pid && s->pid.s_depth.saturated));
        L->ds_rad[j] = ds_c;
        const double z = L->z_m[j], z_d = L->z_d_m[j];
        const int depth_moving = d->cfg.shaping.enabled &&
                                 (s->ref_z_m != L->sp_z_m[j] || z_d != s->ref_z_m);
        if (depth_xi && !depth_moving)
            integrate(s, SHOAL_CTRL_DEPTH, d->lqr.K_depth_aug[3], z - z_d, ds - ds_c, dt_s);
    }

    /* heading */
    lanes_heading_law(d, L, dt_s, raw);
    const int heading_pid = d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_PID;
    const int heading_xi = d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_LQR &&
                           d->lqr.integrator[SHOAL_CTRL_HEADING];
    for (size_t j = 0; j < n; j++) {
        shoal_ctrl_state *s = L->s[j];
        int sat = 0;
        const double dr = raw[j], dr_c = clamp_fin(dr, dmax, &sat);
        note(s, SHOAL_CTRL_HEADING, dr, sat || (heading_pid && s->pid.s_heading.saturated));
        L->dr_rad[j] = dr_c;
        if (heading_xi && !(d->cfg.shaping.enabled && s->ref_psi_rad != L->sp_psi_rad[j]))
            integrate(s, SHOAL_CTRL_HEADING, d->lqr.K_heading_aug[2],
                      shoal_ctrl_wrap_pi(L->psi_rad[j] - L->psi_d_rad[j]), dr - dr_c, dt_s);
    }
}

void shoal_ctrl_lanes_end(const shoal_ctrl_design *d, shoal_ctrl_lanes *L, const int *tsat,
                          const double *n_rps, double dt_s) {
    const int pid = d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_PID;
    const int xi = d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_LQR &&
                   d->lqr.integrator[SHOAL_CTRL_SPEED];
    for (size_t j = 0; j < L->count; j++) {
        shoal_ctrl_state *s = L->s[j];
        note(s, SHOAL_CTRL_SPEED, L->T_N[j], tsat[j] == 1 || (pid && s->pid.s_speed.saturated));
        if (xi)
            integrate(s, SHOAL_CTRL_SPEED, d->lqr.K_speed_aug[1], L->u_r_m_s[j] - L->sp_u_m_s[j],
                      tsat[j] == 1 ? (n_rps[j] > 0.0 ? 1.0 : -1.0) : 0.0, dt_s);
        s->t_s += dt_s;
        s->steps++;
    }
}
