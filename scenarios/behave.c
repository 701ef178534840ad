/* behave.c — what each vehicle does with what it knows, once per tick: its own state and
 * sensors (position, attitude, altitude from the world), and the messages it received. No
 * behaviour reads another vehicle's true state: a follower steers by its leader's last
 * broadcast, a searcher stops on a teammate's report. Each turns into setpoints (speed, depth,
 * heading) handed to the fleet's controllers by shoal_fleet_command.
 *
 *   waypoints, survey, search  line-of-sight guidance along the vehicle's route
 *                              (vehicle/control's shoal_ctrl_guidance_step, Fossen 2011 §10.3.2)
 *   follow     the leader's position extrapolated from its last message at its broadcast
 *              velocity, p̂_L = p_L + v_L (t − t_send); the desired point
 *              p_d = p̂_L + R(ψ_L)[f, s]ᵀ (offset forward f, starboard s in the leader's frame);
 *              along- and cross-track errors in the leader's frame
 *                e_a = (p_d − p)·[cos ψ_L, sin ψ_L],  e_c = (p_d − p)·[−sin ψ_L, cos ψ_L];
 *              heading ψ_d = ψ_L + atan2(e_c, Δ) (LOS on the line through p_d along ψ_L),
 *              speed U_d = |v_L| − u_c + k e_a, clamped to [U_min, U_max] (u_c the current
 *              along the follower's body x: U_d is through the water); depth the leader's plus the
 *              offset's down component (or the mission's own depth or altitude).
 *   rendezvous heading to the point, speed U_d = d / (T − t) − u_c clamped: arriving at the
 *              deadline (d / (T − t) over ground, U_d through the water).
 *   search     the route of a lawnmower; the target is found when within sensor range.
 * Altitude (bottom following): z_d = z + (a − a_d), a the measured altitude (as guidance does
 * for altitude waypoints). The controllers shape every depth and heading setpoint (command()).
 */
#include <math.h>
#include <string.h>

#include "scn_internal.h"
#include "shoal_limits.h"

static double clamp(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

/* Setpoints to the fleet. A large depth or heading change must become a dive at a bounded pitch
 * and a turn at a bounded rate: the fleet's controllers do that themselves (vehicle/control's
 * reference shaping, the group's control.shaping: the depth reference ramps at depth_rate_m_s
 * and stays within the pitch limit's reach of the vehicle, the heading reference turns at
 * turn_rate), the same in shoal control, shoal fleet and here; this sends the targets. x is the
 * vehicle's state (unused: the shaping reads it inside the controller). */
static void command(shoal_scn_sim *s, size_t i, const double *x, double u, double z, double psi) {
    (void)x;
    scn_vehicle *V = &s->veh[i];
    V->z_ref_m = clamp(z, 0.0, SHOAL_DEPTH_MAX_M);
    V->sp[0] = clamp(u, 0.0, 5.0);
    V->sp[1] = V->z_ref_m;
    V->sp[2] = shoal_ctrl_wrap_pi(psi);
    shoal_error err;
    shoal_fleet_command(s->fleet, i,
                        SHOAL_FLEET_SET_SPEED | SHOAL_FLEET_SET_DEPTH | SHOAL_FLEET_SET_HEADING,
                        V->sp[0], V->sp[1], V->sp[2], &err);
}

/* The depth that keeps the mission's depth or altitude. */
static double depth_for(const shoal_scn_sim *s, size_t i, const double *x) {
    const scn_vehicle *V = &s->veh[i];
    const shoal_scn_mission_def *m = &s->def->groups[V->group].mission;
    if (m->altitude_m > 0) {
        const double a = s->alt[i];
        return isfinite(a) ? x[2] + (a - m->altitude_m) : V->sp[1];
    }
    return V->depth_m;
}

void shoal_scn_finish(shoal_scn_sim *s, size_t lane, int result, double t) {
    scn_vehicle *V = &s->veh[lane];
    if (V->state != SCN_ACTIVE) return;
    V->state = SCN_DONE;
    V->result = (uint8_t)result;
    V->t_end_s = t;
    shoal_fleet_freeze(s->fleet, lane); /* parked: its last state is kept, no longer stepped */
    shoal_scn_event_log(s, lane, "mission_end", "%s (%s) after %.1f s, %.1f m",
                        shoal_scn_result_name(result),
                        shoal_scn_mission_name(s->def->groups[V->group].mission.kind), t,
                        V->distance_m);
}

/* Every vehicle of a search group knows of the target: note when. */
static void search_all_know(shoal_scn_sim *s, uint32_t g, double t) {
    scn_group_rt *R = &s->grt[g];
    if (R->t_all_know_s > 0) return;
    const size_t first = shoal_scn_group_first(s->def, g);
    for (size_t k = 0; k < s->def->groups[g].count; k++) {
        const scn_vehicle *V = &s->veh[first + k];
        if (!V->found && !V->reported) return;
    }
    R->t_all_know_s = t;
}

void shoal_scn_receive(void *user, uint32_t r, const shoal_scn_msg *m, double t_arrive) {
    shoal_scn_sim *s = user;
    scn_vehicle *V = &s->veh[r];
    const shoal_scn_mission_def *md = &s->def->groups[V->group].mission;
    const double t = (double)s->step * s->def->dt_s;
    if (V->state != SCN_ACTIVE) return;
    if (m->usbl) { /* a USBL fix addressed to it (broadcast.c): fused at arrival, nothing else */
        shoal_fleet_nav_fix(s->fleet, r, m->usbl_m, m->usbl_var_m2, m->t_send_s);
        return;
    }
    {
        /* Cooperative ranging (fleet/fleet_nav.c): the one-way travel time from the sender at
         * its time stamp to this vehicle now; fused by an EKF lane with the ranging aid (else
         * ignored by the fleet). The receiver's range noise is its own (its seed, the sender). */
        shoal_nav_ping p;
        p.sender = m->sender;
        p.t_sent_s = m->t_send_s;
        memcpy(p.true_m, m->true_m, sizeof p.true_m);
        memcpy(p.est_m, m->pos_m, sizeof p.est_m);
        memcpy(p.P_m2, m->nav_P_m2, sizeof p.P_m2);
        shoal_fleet_nav_range(s->fleet, r, &p);
    }
    if (md->kind == SHOAL_SCN_FOLLOW) {
        /* a follower that also ranges hears the surface vehicles: only its leader steers it */
        if (m->sender != md->leader_lane) return;
        scn_follow *F = scn_follow_of(s, V);
        if (V->have_leader && m->t_send_s <= F->leader_msg.t_send_s) return; /* older news */
        F->leader_msg = *m;
        V->have_leader = 1;
        F->t_last_rx_s = t_arrive;
        if (V->lost) {
            V->lost = 0;
            shoal_scn_event_log(s, r, "leader_regained",
                                "message sent %.2f s, %.2f s after "
                                "the leader was lost",
                                m->t_send_s, t);
        }
    } else if (md->kind == SHOAL_SCN_SEARCH && m->found && !V->found && !V->reported) {
        V->reported = 1;
        V->reported_by = m->sender;
        char who[SHOAL_SCN_NAME_MAX + 16];
        shoal_scn_vehicle_name(s->def, m->sender, who, sizeof who);
        shoal_scn_event_log(s, r, "target_report",
                            "from %s (sent %.2f s): target at x %.1f y "
                            "%.1f z %.1f m",
                            who, m->t_send_s, m->target_m[0], m->target_m[1], m->target_m[2]);
        search_all_know(s, V->group, t);
        shoal_scn_finish(s, r, SCN_RES_REPORTED, t);
    }
}

/* The route as vehicle/control's mission (only what guidance reads). */
static void route_mission(const shoal_scn_sim *s, const scn_vehicle *V, shoal_ctrl_mission *m) {
    const shoal_scn_mission_def *md = &s->def->groups[V->group].mission;
    m->n = V->wp_count;
    for (uint32_t q = 0; q < V->wp_count; q++) m->wp[q] = s->wp[V->wp_first + q].w;
    m->speed_m_s = md->speed_m_s;
    m->lookahead_m = md->lookahead_m;
    m->accept_m = md->accept_m;
    m->timeout_s = 0.0; /* the scenario's own timeout applies (shoal_scn_behave) */
    m->diverge_m = 0.0; /* containment is the fleet's */
}

/* Line-of-sight guidance along the route (shoal_ctrl_guidance_step, on positions relative to
 * the start for a relative route); the mission ends past the last waypoint (reached, or passed
 * outside its acceptance radius: counted as missed). */
static void route(shoal_scn_sim *s, size_t i, double t, const double *x) {
    scn_vehicle *V = &s->veh[i];
    const shoal_scn_mission_def *md = &s->def->groups[V->group].mission;
    shoal_ctrl_mission m; /* filled up to m.n */
    route_mission(s, V, &m);
    double pos[3] = {x[0], x[1], x[2]};
    if (md->kind == SHOAL_SCN_WAYPOINTS && md->relative) {
        pos[0] -= V->start_m[0];
        pos[1] -= V->start_m[1];
    }
    if (!V->started) {
        double e[3];
        shoal_quat_to_euler(x + 3, e);
        shoal_ctrl_guidance_reset(&m, &V->guid, pos, e[2]);
        V->started = 1;
    }
    shoal_ctrl_setpoint sp;
    const double a = isfinite(s->alt[i]) ? s->alt[i] : -1.0;
    const size_t leg = V->guid.leg, missed = V->guid.missed;
    shoal_ctrl_guidance_step(&m, &V->guid, pos, a, 1, s->tick_dt, &sp);
    /* The waypoints left behind this tick, as for a commanded route (those passed outside the
     * acceptance radius are the last of them): the operator's log of a mission's progress. */
    const size_t passed = V->guid.leg - leg + (V->guid.status != SHOAL_MISSION_ACTIVE);
    const size_t wide = V->guid.missed - missed;
    for (size_t q = leg; q < leg + passed && q < m.n; q++)
        shoal_scn_event_log(s, i, q - leg < passed - wide ? "waypoint_reached" : "waypoint_missed",
                            "waypoint %zu of %zu (x %.1f y %.1f z %.1f m)", q + 1, m.n, m.wp[q].x_m,
                            m.wp[q].y_m, m.wp[q].z_m);
    if (V->guid.status != SHOAL_MISSION_ACTIVE) {
        shoal_scn_finish(s, i, md->kind == SHOAL_SCN_SEARCH ? SCN_RES_NOT_FOUND : SCN_RES_COMPLETE,
                         t);
        return;
    }
    command(s, i, x, sp.u_m_s, sp.z_m, sp.psi_rad);
}

static void follow(shoal_scn_sim *s, size_t i, double t, const double *x) {
    scn_vehicle *V = &s->veh[i];
    const shoal_scn_group *G = &s->def->groups[V->group];
    const shoal_scn_mission_def *m = &G->mission;
    const double lost_after = m->lost_after_s > 0 ? m->lost_after_s : 10.0 * s->def->comms.period_s;
    scn_follow *F = scn_follow_of(s, V);
    const double heard = V->have_leader ? F->t_last_rx_s : 0.0;
    if (!V->lost && t - heard > lost_after) {
        V->lost = 1;
        F->lost_count++;
        shoal_scn_event_log(s, i, "leader_lost", "no message from %s for %.1f s%s", m->leader,
                            t - heard, V->have_leader ? "" : " (never heard)");
    }
    if (!V->have_leader) {
        command(s, i, x, G->speed_m_s, depth_for(s, i, x), G->heading_rad);
        return;
    }
    const shoal_scn_msg *L = &F->leader_msg;
    if (L->done) {
        shoal_scn_finish(s, i, SCN_RES_COMPLETE, t);
        return;
    }
    const double tau = t - L->t_send_s;
    const double xl = L->pos_m[0] + L->vel_m_s[0] * tau, yl = L->pos_m[1] + L->vel_m_s[1] * tau;
    const double c = cos(L->heading_rad), sn = sin(L->heading_rad);
    const double *off = m->offsets_m[m->noffsets > 1 ? V->k : 0];
    const double xd = xl + off[0] * c - off[1] * sn, yd = yl + off[0] * sn + off[1] * c;
    const double ex = xd - x[0], ey = yd - x[1];
    const double along = ex * c + ey * sn, cross = -ex * sn + ey * c;
    const double psi = L->heading_rad + atan2(cross, m->lookahead_m);
    /* |v_L| is over ground and the setpoint is through the water: less the current along the
     * follower's own axis, u_c (its body-frame current; 0 in still water), the surge through the
     * water that makes good the leader's ground speed when both steer alike. */
    const double UL = hypot(L->vel_m_s[0], L->vel_m_s[1]);
    const double uc = shoal_fleet_current_body(s->fleet, 0)[i];
    const double u = clamp(UL - uc + m->speed_gain * along, m->speed_min_m_s, m->speed_max_m_s);
    double z;
    if (m->altitude_m > 0 || m->depth_m >= 0)
        z = depth_for(s, i, x);
    else
        z = L->pos_m[2] + off[2];
    command(s, i, x, u, z, psi);
}

static void rendezvous(shoal_scn_sim *s, size_t i, double t, const double *x) {
    scn_vehicle *V = &s->veh[i];
    const shoal_scn_mission_def *m = &s->def->groups[V->group].mission;
    const double dx = m->point_m[0] - x[0], dy = m->point_m[1] - x[1];
    const double d = hypot(dx, dy);
    if (d <= m->accept_m) {
        V->t_arrive_s = t;
        shoal_scn_finish(s, i, t <= m->time_s ? SCN_RES_ARRIVED : SCN_RES_LATE, t);
        return;
    }
    /* d / (T − t) is the speed over ground that arrives on time; the setpoint is through the
     * water: less u_c, the current along the vehicle's axis (0 in still water). */
    const double left = m->time_s - t;
    const double uc = shoal_fleet_current_body(s->fleet, 0)[i];
    const double u = clamp(left > 0 ? d / left - uc : m->speed_max_m_s, m->speed_min_m_s,
                           m->speed_max_m_s);
    command(s, i, x, u, depth_for(s, i, x), atan2(dy, dx));
}

/* A vehicle under a DDS command (dds_out.c's command_apply): it holds the commanded setpoints,
 // clang-format off
 * follows the commanded route (LOS guidance; each waypoint entered is an event; past the last it
 // clang-format on
 * loiters around it), or surfaces on an abort and ends its mission there. */
static void commanded(shoal_scn_sim *s, size_t i, double t, const double *x) {
    scn_vehicle *V = &s->veh[i];
    if (V->commanded == SCN_CMD_ABORT && x[2] <= SCN_ABORT_SURFACE_M) {
        shoal_scn_finish(s, i, SCN_RES_ABORTED, t);
        return;
    }
    if (V->commanded == SCN_CMD_RESERVE) {
        const shoal_scn_mission_def *m = &s->def->groups[V->group].mission;
        if (!m->has_recovery) { /* surface where it is, holding speed and heading */
            if (x[2] <= SCN_ABORT_SURFACE_M) {
                shoal_scn_finish(s, i, SCN_RES_RESERVE, t);
                return;
            }
        } else { /* to the recovery point at the surface */
            const double dx = m->recovery_m[0] - x[0], dy = m->recovery_m[1] - x[1];
            if (hypot(dx, dy) <= m->accept_m) {
                shoal_scn_event_log(s, i, "recovery_reached", "at x %.1f y %.1f m",
                                    m->recovery_m[0], m->recovery_m[1]);
                shoal_scn_finish(s, i, SCN_RES_RESERVE, t);
                return;
            }
            V->cmd_psi_rad = atan2(dy, dx);
        }
    }
    if (V->commanded == SCN_CMD_ROUTE) {
        const shoal_ctrl_mission *m = s->cmd_route[i];
        const size_t leg = V->cmd_guid.leg, missed = V->cmd_guid.missed;
        shoal_ctrl_setpoint sp;
        const double a = isfinite(s->alt[i]) ? s->alt[i] : -1.0;
        shoal_ctrl_guidance_step(m, &V->cmd_guid, x, a, 1, s->tick_dt, &sp);
        /* The waypoints left behind this tick (the last one ends the route without a new leg);
         * those passed outside the acceptance radius are the last of them. */
        const size_t passed = V->cmd_guid.leg - leg + (V->cmd_guid.status != SHOAL_MISSION_ACTIVE);
        const size_t wide = V->cmd_guid.missed - missed;
        for (size_t q = leg; q < leg + passed && q < m->n; q++)
            shoal_scn_event_log(s, i,
                                q - leg < passed - wide ? "waypoint_reached" : "waypoint_missed",
                                "commanded waypoint %zu of %zu (x %.1f y %.1f z %.1f m)", q + 1,
                                m->n, m->wp[q].x_m, m->wp[q].y_m, m->wp[q].z_m);
        if (V->cmd_guid.status == SHOAL_MISSION_ACTIVE) {
            command(s, i, x, sp.u_m_s, sp.z_m, sp.psi_rad);
            return;
        }
        /* Past the last waypoint: loiter around it at the group's radius, the route's speed
         * and the last waypoint's depth (it does not drive off holding the last heading). */
        const shoal_scn_mission_def *md = &s->def->groups[V->group].mission;
        V->commanded = SCN_CMD_LOITER;
        V->cmd_altitude = 0;
        V->cmd_u_m_s = m->speed_m_s;
        V->cmd_z_m = m->wp[m->n - 1].z_m;
        V->cmd_loiter_m[0] = m->wp[m->n - 1].x_m;
        V->cmd_loiter_m[1] = m->wp[m->n - 1].y_m;
        V->cmd_loiter_m[2] = md->loiter_radius_m > 0 ? md->loiter_radius_m
                                                     : SHOAL_SCN_LOITER_RADIUS_M;
        V->cmd_loiter_int = 0.0;
        shoal_scn_event_log(s, i, "command_route_done",
                            "%s; loitering %.1f m around x %.1f y %.1f at %.1f m depth",
                            V->cmd_guid.status == SHOAL_MISSION_REACHED
                                ? "every commanded waypoint reached"
                                : "the commanded route ended with waypoints missed",
                            V->cmd_loiter_m[2], V->cmd_loiter_m[0], V->cmd_loiter_m[1], V->cmd_z_m);
    }
    if (V->commanded == SCN_CMD_LOITER) {
        /* A circle of radius R about c, clockwise seen from above (NED: the bearing from the
         * centre β = atan2(y − y_c, x − x_c) grows):
         *   ψ_d = β + π/2 + atan((e + I/T)/Δ),  e = d − R,  İ = e (near the circle, |e| < R/2)
         * d the distance to c, Δ the lookahead. On the circle ψ_d is the tangent; far outside it
         * tends to β + π (straight at the centre); at the centre, outward and round. The heading
         * loop lags a turning setpoint (starfish_long's LQR loop by ~12° at 1.5 m/s on a 20 m
         * circle), which alone would settle the vehicle Δ·tan(lag) ≈ 2.5 m outside R: the
         * integral of e removes that offset over T = SCN_LOITER_T_S, several times the radial
         * time constant Δ/U (≈ 7 s), so it does not overshoot; |I/T| ≤ Δ caps it at ±45°. */
        const shoal_scn_mission_def *md = &s->def->groups[V->group].mission;
        const double dx = x[0] - V->cmd_loiter_m[0], dy = x[1] - V->cmd_loiter_m[1];
        const double d = hypot(dx, dy), beta = atan2(dy, dx), R = V->cmd_loiter_m[2];
        const double look = md->lookahead_m > 0 ? md->lookahead_m : 10.0, e = d - R;
        if (fabs(e) < 0.5 * R) V->cmd_loiter_int += e * s->tick_dt;
        const double imax = look * SCN_LOITER_T_S;
        if (V->cmd_loiter_int > imax) V->cmd_loiter_int = imax;
        if (V->cmd_loiter_int < -imax) V->cmd_loiter_int = -imax;
        V->cmd_psi_rad = shoal_ctrl_wrap_pi(beta + 0.5 * SHOAL_PI +
                                            atan((e + V->cmd_loiter_int / SCN_LOITER_T_S) / look));
    }
    const double a = s->alt[i];
    const double z = !V->cmd_altitude ? V->cmd_z_m
                     : isfinite(a)    ? x[2] + (a - V->cmd_z_m)
                                      : V->sp[1];
    command(s, i, x, V->cmd_u_m_s, z, V->cmd_psi_rad);
}

/* The energy reserve: once the battery's usable energy left falls to energy_reserve_frac of
 * its capacity, the vehicle leaves its mission (whatever it was doing, a DDS command included)
 * and surfaces where it is, or heads for the recovery point at the surface. */
static void reserve_check(shoal_scn_sim *s, size_t i, const double *x) {
    scn_vehicle *V = &s->veh[i];
    const shoal_scn_mission_def *m = &s->def->groups[V->group].mission;
    shoal_fleet_energy e;
    shoal_fleet_get_energy(s->fleet, i, &e);
    if (!(e.capacity_J > 0.0) || e.left_J > m->energy_reserve_frac * e.capacity_J) return;
    V->commanded = SCN_CMD_RESERVE;
    V->cmd_altitude = 0;
    V->cmd_u_m_s = m->speed_m_s;
    V->cmd_z_m = 0.0;
    double eul[3];
    shoal_quat_to_euler(x + 3, eul);
    V->cmd_psi_rad = m->has_recovery ? atan2(m->recovery_m[1] - x[1], m->recovery_m[0] - x[0])
                                     : eul[2];
    shoal_scn_event_log(s, i, "energy_reserve",
                        "%.1f of %.1f Wh left (reserve %.0f %%): mission abandoned, %s",
                        e.left_J / 3600.0, e.capacity_J / 3600.0, 100.0 * m->energy_reserve_frac,
                        m->has_recovery ? "to the recovery point at the surface" : "surfacing");
}

void shoal_scn_behave(shoal_scn_sim *s, double t) {
    const shoal_scn_def *d = s->def;
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    /* The lanes this process runs (a replica of another shard's vehicle: its shard decides). */
    for (size_t i = s->lane_first; i < s->lane_end; i++) {
        scn_vehicle *V = &s->veh[i];
        if (V->state != SCN_ACTIVE) continue;
        const shoal_scn_group *G = &d->groups[V->group];
        const shoal_scn_mission_def *m = &G->mission;
        double x[SHOAL_NSTATE];
        shoal_fleet_get_lane(s->fleet, i, x, NULL);
        /* Behaviours steer by what the vehicle believes: its estimated horizontal position when
         * it navigates (fleet_nav.c), else the truth; depth, attitude and speeds stay the truth.
         * A target is found where the vehicle truly is (its sensor's range is physics). */
        const double xt[2] = {x[0], x[1]};
        shoal_fleet_nav_position(s->fleet, i, x);
        if (V->commanded != SCN_CMD_RESERVE && m->energy_reserve_frac > 0) reserve_check(s, i, x);
        if (V->commanded) { /* a DDS command or the reserve replaced its mission */
            commanded(s, i, t, x);
            continue;
        }
        if (m->timeout_s > 0 && t > m->timeout_s) {
            shoal_scn_finish(s, i, SCN_RES_TIMEOUT, t);
            continue;
        }
        switch (m->kind) {
        case SHOAL_SCN_IDLE:
            command(s, i, x, G->speed_m_s, depth_for(s, i, x), G->heading_rad);
            break;
        case SHOAL_SCN_WAYPOINTS:
        case SHOAL_SCN_SURVEY: route(s, i, t, x); break;
        case SHOAL_SCN_SEARCH: {
            const double dx = xt[0] - m->target_m[0], dy = xt[1] - m->target_m[1],
                         dz = x[2] - m->target_m[2];
            if (sqrt(dx * dx + dy * dy + dz * dz) <= m->sensor_range_m) {
                scn_group_rt *R = &s->grt[V->group];
                V->found = 1;
                if (!R->found) {
                    R->found = 1;
                    R->found_by = (uint32_t)i;
                    R->t_found_s = t;
                }
                shoal_scn_event_log(s, i, "target_found",
                                    "target at x %.1f y %.1f z %.1f m, %.1f m away", m->target_m[0],
                                    m->target_m[1], m->target_m[2],
                                    sqrt(dx * dx + dy * dy + dz * dz));
                search_all_know(s, V->group, t);
                shoal_scn_finish(s, i, SCN_RES_FOUND, t);
                break;
            }
            route(s, i, t, x);
            break;
        }
        case SHOAL_SCN_FOLLOW: follow(s, i, t, x); break;
        case SHOAL_SCN_RENDEZVOUS: rendezvous(s, i, t, x); break;
        case SHOAL_SCN_LEGS: {
            /* The fleet steers through its schedule; the mission ends with its last leg. */
            double end = 0.0;
            for (size_t q = 0; q < m->nlegs; q++) end += m->leg_m[q][0];
            for (int k = 0; k < 3; k++) V->sp[k] = v.setpoint[k][i];
            if (t >= end - 1e-9) shoal_scn_finish(s, i, SCN_RES_COMPLETE, t);
            break;
        }
        }
    }
}
