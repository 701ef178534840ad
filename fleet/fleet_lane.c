/* fleet_lane.c — what each lane does in scalar code, shared by the fleet and by the reference:
 * the vehicle's control design, guidance, the autopilot glue between setpoints and the
 * controllers of vehicle/control/, containment, and the single-vehicle reference stepper.
 *
 * The autopilot glue is here because vehicle/control/ provides the controllers (linearisation,
 * LQR gains, PID loops, thrust → rate) but not yet a per-vehicle "setpoints → actuator commands"
 * function; this file only wires their functions together and applies the LQR tracking laws
 * exactly as shoal_ctrl.h states them:
 *   T  = T_trim(U_d) − K_speed (u − U_d),  T_trim(U_d) = −X_u|u| U_d|U_d| (MODEL.md §10: the
 *        thrust that balances axial drag at U_d)
 *   δs = −K_depth · ([q z θ] − [0 z_d 0])
 *   δr = −K_heading · ([r ψ] − [0 ψ_d]),  ψ − ψ_d wrapped to ±π (shoal_ctrl_wrap_pi)
 * then n = shoal_ctrl_thrust_to_rate(T). The PID scheme calls shoal_ctrl_pid_speed/_depth/
 * _heading on loops configured by shoal_ctrl_pid_loops_init. Fins and propeller saturate in
 * shoal_actuators_step. Feedback linearisation and waypoint guidance are not in vehicle/control/
 * yet; guidance here is a schedule of legs.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fleet_internal.h"

#define SHOAL_PI 3.14159265358979323846

const char *shoal_fleet_scheme_name(shoal_fleet_scheme s) {
    switch (s) {
    case SHOAL_FLEET_CTRL_NONE: return "none";
    case SHOAL_FLEET_CTRL_PID: return "pid";
    case SHOAL_FLEET_CTRL_LQR: return "lqr";
    }
    return "?";
}

const char *shoal_fleet_reason_name(int reason) {
    switch (reason) {
    case SHOAL_FLEET_REASON_NONE: return "none";
    case SHOAL_FLEET_REASON_NONFINITE: return "non-finite state";
    case SHOAL_FLEET_REASON_PITCH: return "pitch beyond 80 deg";
    case SHOAL_FLEET_REASON_SPEED: return "speed above 5x design";
    case SHOAL_FLEET_REASON_EXTERNAL: return "frozen from outside";
    }
    return "?";
}

const char *shoal_fleet_status_name(int status) {
    switch (status) {
    case SHOAL_FLEET_RUNNING: return "running";
    case SHOAL_FLEET_COMPLETE: return "complete";
    case SHOAL_FLEET_FROZEN: return "frozen";
    }
    return "?";
}

void shoal_fleet_control_default(shoal_fleet_control_def *c) {
    memset(c, 0, sizeof *c);
    c->scheme = SHOAL_FLEET_CTRL_LQR;
    c->design_speed_m_s = 1.5; /* the published operating speed (MODEL.md §10) */
    shoal_ctrl_pid_gains_default(&c->pid);
    shoal_ctrl_lqr_weights_default(&c->lqr);
}

void shoal_fleet_mission_finish(shoal_fleet_mission *m) {
    double t = 0.0;
    for (size_t k = 0; k < m->nlegs && k < SHOAL_FLEET_MAX_LEGS; k++) {
        t += m->legs[k].duration_s;
        m->end_s[k] = t;
    }
}

shoal_status shoal_fleet_vehicle_build(const shoal_vehicle_def *def,
                                       const shoal_fleet_control_def *control,
                                       shoal_fleet_vehicle *out, shoal_error *err) {
    if (!(control->design_speed_m_s > 0.0) || !isfinite(control->design_speed_m_s))
        return shoal_error_set(err, SHOAL_ERR_RANGE, def->source, 0, 0,
                               "%s: design speed must be > 0 m/s (got %g)", def->name,
                               control->design_speed_m_s);
    shoal_fleet_vehicle *w = calloc(1, sizeof *w); /* ~10 kB: not on the stack */
    if (!w) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    shoal_status st = shoal_vehicle_assemble(def, &w->v, err);
    if (st) goto fail;
    w->control = *control;
    st = shoal_ctrl_linearise(&w->v, control->design_speed_m_s, &w->lin, err);
    if (st) goto fail;
    if (control->scheme == SHOAL_FLEET_CTRL_LQR) {
        st = shoal_ctrl_lqr_design(&w->lin, &control->lqr, &w->lqr, err);
        if (st) goto fail;
    }
    /* Thrust limit 0 = unlimited: the propeller's rate limit saturates instead (thrust.c). */
    shoal_ctrl_pid_loops_init(&w->pid, &control->pid, w->v.delta_max_rad, 0.0);
    w->speed_limit_m_s = SHOAL_FLEET_SPEED_FACTOR * control->design_speed_m_s;
    w->sin_pitch_max = sin(SHOAL_FLEET_PITCH_MAX_DEG * SHOAL_PI / 180.0);
    *out = *w;
    free(w);
    return SHOAL_OK;
fail:
    free(w);
    return st;
}

/* Guidance: the leg at time t and its setpoints. */
static void guidance(const shoal_fleet_mission *m, double t, const double x[SHOAL_NSTATE],
                     double altitude_m, shoal_fleet_lane_ctrl *c) {
    if (c->manual || m->nlegs == 0) return;
    while (c->leg < m->nlegs && t >= m->end_s[c->leg]) c->leg++;
    size_t k = c->leg;
    if (k >= m->nlegs) {
        c->status = SHOAL_FLEET_COMPLETE;
        k = m->nlegs - 1;
    }
    const shoal_fleet_leg *L = &m->legs[k];
    c->setpoint[0] = L->speed_m_s;
    c->setpoint[2] = L->heading_rad;
    /* Altitude hold: the depth at which the altitude would be the one asked for. */
    if (L->altitude_m > 0.0 && isfinite(altitude_m))
        c->setpoint[1] = x[2] + (altitude_m - L->altitude_m);
    else
        c->setpoint[1] = L->depth_m;
}

void shoal_fleet_lane_control(const shoal_fleet_vehicle *veh, const shoal_fleet_mission *mission,
                              uint64_t step, double dt_s, unsigned control_every,
                              const double x[SHOAL_NSTATE], double altitude_m,
                              shoal_fleet_lane_ctrl *c, shoal_actuators *cmd) {
    if (c->status == SHOAL_FLEET_FROZEN) return;
    guidance(mission, (double)step * dt_s, x, altitude_m, c);
    if (control_every == 0 || step % control_every != 0) return;
    const double dtc = (double)control_every * dt_s;
    const double U_d = c->setpoint[0], z_d = c->setpoint[1], psi_d = c->setpoint[2];
    const double u = x[7], q = x[11], r = x[12], z = x[2];
    double e[3];
    shoal_quat_to_euler(x + 3, e);
    const double theta = e[1], psi = e[2];
    double T, ds, dr;
    switch (veh->control.scheme) {
    case SHOAL_FLEET_CTRL_PID: {
        shoal_ctrl_pid_loops L = veh->pid;
        L.s_speed.integ = c->integ[0];
        L.s_depth.integ = c->integ[1];
        L.s_heading.integ = c->integ[2];
        T = shoal_ctrl_pid_speed(&L, u, U_d, dtc);
        ds = shoal_ctrl_pid_depth(&L, z, theta, q, z_d, dtc);
        dr = shoal_ctrl_pid_heading(&L, psi, r, psi_d, dtc);
        c->integ[0] = L.s_speed.integ;
        c->integ[1] = L.s_depth.integ;
        c->integ[2] = L.s_heading.integ;
        c->sat[0] += (uint32_t)L.s_speed.n_saturated;
        c->sat[1] += (uint32_t)L.s_depth.n_saturated;
        c->sat[2] += (uint32_t)L.s_heading.n_saturated;
        break;
    }
    case SHOAL_FLEET_CTRL_LQR: {
        const shoal_ctrl_lqr_gains *g = &veh->lqr;
        const double T_trim = -veh->v.c.Xuu * U_d * fabs(U_d);
        T = T_trim - g->K_speed * (u - U_d);
        ds = -(g->K_depth[0] * (q - 0.0) + g->K_depth[1] * (z - z_d) + g->K_depth[2] * (theta - 0.0));
        dr = -(g->K_heading[0] * (r - 0.0) + g->K_heading[1] * shoal_ctrl_wrap_pi(psi - psi_d));
        break;
    }
    default:
        return; /* open loop: commands stay as they are */
    }
    double n = 0.0;
    shoal_ctrl_thrust_to_rate(&veh->v, u, T, &n);
    c->thrust_cmd_N = T;
    cmd->delta_r_rad = dr;
    cmd->delta_s_rad = ds;
    cmd->n_rps = n;
}

int shoal_fleet_check(const shoal_fleet_vehicle *veh, const double x[SHOAL_NSTATE],
                      const shoal_actuators *act) {
    int finite = isfinite(act->delta_r_rad) && isfinite(act->delta_s_rad) && isfinite(act->n_rps);
    for (int i = 0; i < SHOAL_NSTATE; i++) finite = finite && isfinite(x[i]);
    if (!finite) return SHOAL_FLEET_REASON_NONFINITE;
    /* θ = asin(2(wy − xz)) (shoal_quat_to_euler); asin is increasing, so compare the sine. */
    const double s = 2.0 * (x[3] * x[5] - x[4] * x[6]);
    if (fabs(s) > veh->sin_pitch_max) return SHOAL_FLEET_REASON_PITCH;
    const double v2 = x[7] * x[7] + x[8] * x[8] + x[9] * x[9];
    if (v2 > veh->speed_limit_m_s * veh->speed_limit_m_s) return SHOAL_FLEET_REASON_SPEED;
    return SHOAL_FLEET_REASON_NONE;
}

void shoal_fleet_ref_step(shoal_fleet_ref *r) {
    if (r->ctrl.status != SHOAL_FLEET_FROZEN) {
        shoal_fleet_lane_control(r->veh, r->mission, r->step, r->dt_s, r->control_every, r->x,
                                 r->altitude_m, &r->ctrl, &r->cmd);
        shoal_actuators_step(&r->veh->v, &r->act, &r->cmd, r->dt_s);
        shoal_vehicle_rk4(&r->veh->v, r->x, &r->act, r->nu_c, SHOAL_TERM_ALL, r->dt_s);
        const int why = shoal_fleet_check(r->veh, r->x, &r->act);
        if (why) {
            r->ctrl.status = SHOAL_FLEET_FROZEN;
            r->ctrl.reason = (uint8_t)why;
            r->ctrl.t_frozen_s = (double)(r->step + 1) * r->dt_s;
        }
    }
    r->step++;
}
