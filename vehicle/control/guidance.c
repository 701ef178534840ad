/* guidance.c — line-of-sight waypoint following (Fossen, Handbook of Marine Craft Hydrodynamics
 * and Motion Control, 2011, §10.3.2, lookahead-based steering), acceptance radius, and mission
 * status per vehicle.
 *
 * Leg from p₀ = (x₀, y₀) to the waypoint p₁:
 *   α = atan2(y₁ − y₀, x₁ − x₀)                        path angle
 *   s = (x − x₀) cos α + (y − y₀) sin α                 along-track distance
 *   e = −(x − x₀) sin α + (y − y₀) cos α                cross-track error (+ right of track)
 *   ψ_d = α + atan2(−e, Δ)                              steer toward the point Δ ahead on the line
 * atan2 is shoal_arc.h's (plain arithmetic, within 2 ulp of libm's).
 */
#include <math.h>
#include <string.h>

#include "../shoal_arc.h"
#include "shoal_ctrl.h"

static const char *const status_names[] = {"active", "reached", "failed", "diverged"};

const char *shoal_ctrl_mission_status_name(int s) {
    return (s >= 0 && s <= SHOAL_MISSION_DIVERGED) ? status_names[s] : "?";
}

void shoal_ctrl_mission_default(shoal_ctrl_mission *m) {
    memset(m, 0, sizeof *m);
    m->speed_m_s = 1.5;    /* the published operating speed */
    m->lookahead_m = 10.0; /* a few hull lengths, Fossen's usual choice */
    m->accept_m = 3.0;
    m->diverge_m = 50.0;
}

void shoal_ctrl_guidance_reset(const shoal_ctrl_mission *m, shoal_ctrl_guidance *g,
                               const double pos[3], double psi_rad) {
    memset(g, 0, sizeof *g);
    g->from_m[0] = pos[0];
    g->from_m[1] = pos[1];
    g->psi_hold_rad = psi_rad;
    g->status = m->n > 0 ? SHOAL_MISSION_ACTIVE : SHOAL_MISSION_REACHED;
}

static void depth_setpoint(const shoal_ctrl_waypoint *w, const double pos[3], double alt,
                           shoal_ctrl_setpoint *sp) {
    if (!w->altitude)
        sp->z_m = w->z_m;
    else
        sp->z_m = alt >= 0.0 ? pos[2] + (alt - w->z_m) : pos[2];
}

void shoal_ctrl_guidance_step(const shoal_ctrl_mission *m, shoal_ctrl_guidance *g,
                              const double pos[3], double altitude_m, int state_ok, double dt_s,
                              shoal_ctrl_setpoint *sp) {
    g->t_s += dt_s;
    if (g->status == SHOAL_MISSION_ACTIVE && !state_ok) g->status = SHOAL_MISSION_DIVERGED;
    if (g->status == SHOAL_MISSION_ACTIVE && m->timeout_s > 0.0 && g->t_s > m->timeout_s)
        g->status = SHOAL_MISSION_FAILED;
    const size_t last = m->n ? m->n - 1 : 0;
    if (g->status != SHOAL_MISSION_ACTIVE) {
        /* Ended: hold the last heading and depth at the mission speed. */
        sp->psi_rad = g->psi_hold_rad;
        sp->u_m_s = m->speed_m_s;
        if (m->n) depth_setpoint(&m->wp[last], pos, altitude_m, sp);
        return;
    }
    for (;;) {
        const shoal_ctrl_waypoint *w = &m->wp[g->leg];
        const double dx = w->x_m - g->from_m[0], dy = w->y_m - g->from_m[1];
        const double L = hypot(dx, dy);
        const double rx = pos[0] - w->x_m, ry = pos[1] - w->y_m;
        const double alpha = shoal_atan2(dy, dx);
        const double s = (pos[0] - g->from_m[0]) * cos(alpha) +
                         (pos[1] - g->from_m[1]) * sin(alpha);
        const int reached = hypot(rx, ry) <= m->accept_m;
        const int overrun = !reached && s > L;
        if (reached || overrun) {
            if (overrun) g->missed++;
            g->from_m[0] = w->x_m;
            g->from_m[1] = w->y_m;
            if (g->leg == last) {
                g->status = g->missed ? SHOAL_MISSION_FAILED : SHOAL_MISSION_REACHED;
                g->psi_hold_rad = alpha;
                sp->psi_rad = alpha;
                sp->u_m_s = m->speed_m_s;
                depth_setpoint(w, pos, altitude_m, sp);
                return;
            }
            g->leg++;
            continue;
        }
        const double e = -(pos[0] - g->from_m[0]) * sin(alpha) +
                         (pos[1] - g->from_m[1]) * cos(alpha);
        g->xtrack_m = e;
        if (fabs(e) > g->max_xtrack_m) g->max_xtrack_m = fabs(e);
        g->sum_xtrack2 += e * e;
        g->n_xtrack += 1.0;
        if (m->diverge_m > 0.0 && fabs(e) > m->diverge_m) g->status = SHOAL_MISSION_DIVERGED;
        sp->psi_rad = shoal_ctrl_wrap_pi(alpha + shoal_atan2(-e, m->lookahead_m));
        g->psi_hold_rad = sp->psi_rad;
        sp->u_m_s = w->u_m_s > 0.0 ? w->u_m_s : m->speed_m_s;
        depth_setpoint(w, pos, altitude_m, sp);
        return;
    }
}
