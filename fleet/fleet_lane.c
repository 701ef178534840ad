/* fleet_lane.c — what each lane does in scalar code, shared by the fleet and by the reference:
 * the vehicle's build (assembly + control design), guidance and control through vehicle/control,
 * containment, and the single-vehicle reference stepper.
 *
 * No controller or guidance equations live here: the setpoints come from a schedule (a table
 * lookup, as vehicle/control's run.c does for its runs) or from shoal_ctrl_guidance_step, and the
 * commands from shoal_ctrl_step (PID, LQR or feedback linearisation per loop, thrust → propeller
 * rate). This file only decides when they run and what they are given.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fleet_internal.h"
#include "shoal_math.h"

const char *shoal_fleet_reason_name(int reason) {
    switch (reason) {
    case SHOAL_FLEET_REASON_NONE: return "none";
    case SHOAL_FLEET_REASON_NONFINITE: return "non-finite state";
    case SHOAL_FLEET_REASON_PITCH: return "pitch beyond 80 deg";
    case SHOAL_FLEET_REASON_SPEED: return "speed above 5x operating speed";
    case SHOAL_FLEET_REASON_EXTERNAL: return "frozen from outside";
    case SHOAL_FLEET_REASON_COLLISION: return "collision";
    case SHOAL_FLEET_REASON_BATTERY: return "battery";
    }
    return "?";
}

shoal_status shoal_fleet_vehicle_build(const shoal_vehicle_def *def,
                                       const shoal_ctrl_config *control, shoal_fleet_vehicle *out,
                                       shoal_error *err) {
    if (!(control->U_op_m_s > 0.0) || !isfinite(control->U_op_m_s))
        return shoal_error_set(err, SHOAL_ERR_RANGE, def->source, 0, 0,
                               "%s: the operating speed must be > 0 m/s (got %g)", def->name,
                               control->U_op_m_s);
    shoal_fleet_vehicle *w = calloc(1, sizeof *w); /* ~10 kB: not on the stack */
    if (!w) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    shoal_status st = shoal_vehicle_assemble(def, &w->v, err);
    if (!st) st = shoal_ctrl_design_make(&w->v, control, &w->design, err);
    if (st) {
        free(w);
        return st;
    }
    shoal_ctrl_reset(&w->design, &w->ctrl_reset);
    w->speed_limit_m_s = SHOAL_FLEET_SPEED_FACTOR * control->U_op_m_s;
    w->sin_pitch_max = sin(SHOAL_FLEET_PITCH_MAX_DEG * SHOAL_PI / 180.0);
    memcpy(out, w, sizeof *w); /* with its (zeroed) padding: lanes hash these bytes */
    free(w);
    return SHOAL_OK;
}

/* The schedule's setpoint at t: the last segment that has started (run.c's rule, the same
 * 1e-12 s allowance for a segment starting exactly at a step). */
static void schedule_at(const shoal_ctrl_schedule *s, double t, shoal_ctrl_setpoint *sp) {
    if (s->n == 0) return;
    size_t k = 0;
    for (size_t i = 0; i < s->n && i < SHOAL_CTRL_MAX_SEGMENTS; i++)
        if (s->t_s[i] <= t + 1e-12) k = i;
    *sp = s->sp[k];
}

void shoal_fleet_lane_guidance(const shoal_fleet_mission *mission, uint64_t step, double dt_s,
                               unsigned control_every, const double pos_m[3], double altitude_m,
                               const double origin_m[2], shoal_ctrl_setpoint *sp,
                               shoal_ctrl_guidance *guid) {
    const unsigned every = control_every ? control_every : 1;
    if (mission->kind == SHOAL_FLEET_WAYPOINTS) {
        double pos[3] = {pos_m[0], pos_m[1], pos_m[2]};
        if (mission->relative) {
            pos[0] -= origin_m[0];
            pos[1] -= origin_m[1];
        }
        const double alt = isfinite(altitude_m) ? altitude_m : -1.0;
        /* As run.c: the guidance clock starts at the first step. */
        shoal_ctrl_guidance_step(&mission->waypoints, guid, pos, alt, 1,
                                 step ? (double)every * dt_s : 0.0, sp);
    } else {
        schedule_at(&mission->schedule, (double)step * dt_s, sp);
    }
}

int shoal_fleet_lane_control_begin(const shoal_fleet_vehicle *veh,
                                   const shoal_fleet_mission *mission, uint64_t step, double dt_s,
                                   unsigned control_every, const double x[SHOAL_NSTATE],
                                   const shoal_actuators *act, const double nu_c[6],
                                   double altitude_m, const double origin_m[2], int manual,
                                   shoal_ctrl_setpoint *sp, shoal_ctrl_state *ctrl,
                                   shoal_ctrl_guidance *guid, shoal_actuators *cmd,
                                   shoal_ctrl_pending *pend) {
    const unsigned every = control_every ? control_every : 1;
    if (step % every != 0) return 0;
    return shoal_fleet_lane_control_begin_at(veh, mission, step, dt_s, control_every, x,
                                             shoal_quat_pitch(x + 3), shoal_quat_yaw(x + 3), act,
                                             nu_c, altitude_m, origin_m, manual, sp, ctrl, guid,
                                             cmd, pend);
}

int shoal_fleet_lane_control_begin_at(
    const shoal_fleet_vehicle *veh, const shoal_fleet_mission *mission, uint64_t step, double dt_s,
    unsigned control_every, const double x[SHOAL_NSTATE], double th, double psi,
    const shoal_actuators *act, const double nu_c[6], double altitude_m, const double origin_m[2],
    int manual, shoal_ctrl_setpoint *sp, shoal_ctrl_state *ctrl, shoal_ctrl_guidance *guid,
    shoal_actuators *cmd, shoal_ctrl_pending *pend) {
    const unsigned every = control_every ? control_every : 1;
    if (step % every != 0) return 0;
    const double dtc = (double)every * dt_s;
    if (!manual)
        shoal_fleet_lane_guidance(mission, step, dt_s, every, x, altitude_m, origin_m, sp, guid);
    shoal_ctrl_step_begin_at(&veh->design, &veh->v, ctrl, x, th, psi, act, nu_c, sp, dtc, cmd,
                             pend);
    return 1;
}

void shoal_fleet_lane_control(const shoal_fleet_vehicle *veh, const shoal_fleet_mission *mission,
                              uint64_t step, double dt_s, unsigned control_every,
                              const double x[SHOAL_NSTATE], const shoal_actuators *act,
                              const double nu_c[6], double altitude_m, const double origin_m[2],
                              int manual, shoal_ctrl_setpoint *sp, shoal_ctrl_state *ctrl,
                              shoal_ctrl_guidance *guid, shoal_actuators *cmd) {
    shoal_ctrl_pending p;
    if (!shoal_fleet_lane_control_begin(veh, mission, step, dt_s, control_every, x, act, nu_c,
                                        altitude_m, origin_m, manual, sp, ctrl, guid, cmd, &p))
        return;
    double n = 0.0;
    const int tsat = shoal_ctrl_thrust_to_rate(&veh->v, p.u_r_m_s, p.T_N, &n);
    const unsigned every = control_every ? control_every : 1;
    shoal_ctrl_step_end(&veh->design, ctrl, sp, &p, tsat, n, (double)every * dt_s, cmd);
}

int shoal_fleet_check(const shoal_fleet_vehicle *veh, const double x[SHOAL_NSTATE],
                      const shoal_actuators *act) {
    return shoal_fleet_envelope(veh->sin_pitch_max, veh->speed_limit_m_s, x, act->delta_r_rad,
                                act->delta_s_rad, act->n_rps);
}

void shoal_fleet_ref_step(shoal_fleet_ref *r) {
    if (r->status != SHOAL_FLEET_FROZEN) {
        shoal_fleet_lane_control(r->veh, r->mission, r->step, r->dt_s, r->control_every, r->x,
                                 &r->act, r->nu_c, r->altitude_m, r->origin_m, r->manual, &r->sp,
                                 &r->ctrl, &r->guid, &r->cmd);
        shoal_actuators_step(&r->veh->v, &r->act, &r->cmd, r->dt_s);
        shoal_vehicle_rk4(&r->veh->v, r->x, &r->act, r->nu_c, SHOAL_TERM_ALL, r->dt_s);
        const int why = shoal_fleet_check(r->veh, r->x, &r->act);
        if (why) {
            r->status = SHOAL_FLEET_FROZEN;
            r->reason = why;
            r->t_frozen_s = (double)(r->step + 1) * r->dt_s;
            r->guid.status = SHOAL_MISSION_DIVERGED;
        }
    }
    r->step++;
}
