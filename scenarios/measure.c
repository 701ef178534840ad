/* measure.c — the first stages of a tick: what the world told the fleet (sense: altitudes,
 * collisions, surfacing, containment) and the measures of each mission (distance, thrust work,
 * depth and formation errors, coverage, reconfiguration windows, the rendezvous spread).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "scn_internal.h"

/* ---------------------------------------------------------------- sensing */

/* What the world told the fleet at this step (the attachment queried the current state at the
 * end of the last chunk): the altitude each vehicle measures, collisions (the attachment froze
 * those lanes, reason collision), surfacing; and lanes the fleet's containment froze. */
void shoal_scn_sense(shoal_scn_sim *s, double t) {
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    /* The lanes this process runs: the world answers only for them; a shard's replica of
     * another shard's vehicle got its altitude with its state (shard.c), and its events are its
     * owner's to log. */
    const size_t first = s->lane_first, end = s->lane_end;
    if (s->fw) {
        shoal_fleet_world_view w;
        shoal_fleet_world_get_view(s->fw, &w);
        for (size_t i = first; i < end; i++) {
            scn_vehicle *V = &s->veh[i];
            s->alt[i] = w.altitude_m[i];
            if (V->state != SCN_ACTIVE) continue;
            if (w.collided[i]) {
                V->state = SCN_FROZEN;
                V->collided = 1;
                V->result = SCN_RES_COLLISION;
                V->t_end_s = w.t_contact[i];
                for (int c = 0; c < 3; c++) V->contact_m[c] = w.contact[c][i];
                shoal_scn_event_log(s, i, "collision",
                                    "hull contact at x %.2f y %.2f z %.2f m at %.2f s; frozen",
                                    V->contact_m[0], V->contact_m[1], V->contact_m[2],
                                    w.t_contact[i]);
            } else if (w.surfaced[i] && !V->surfaced) {
                V->surfaced = 1;
                shoal_scn_event_log(s, i, "surfaced", "z %.2f m (above the sea surface)",
                                    v.pos[2][i]);
            }
        }
    }
    for (size_t i = first; i < end; i++) {
        scn_vehicle *V = &s->veh[i];
        if (V->state == SCN_ACTIVE && v.status[i] == SHOAL_FLEET_FROZEN) {
            V->state = SCN_FROZEN;
            V->result = v.reason[i] == SHOAL_FLEET_REASON_BATTERY ? SCN_RES_BATTERY
                                                                  : SCN_RES_CONTAINED;
            V->frozen_reason = v.reason[i];
            V->t_end_s = t;
            shoal_scn_event_log(s, i, "frozen", "%s at %.2f s",
                                shoal_fleet_reason_name(v.reason[i]), v.t_frozen[i]);
        }
    }
}

/* ---------------------------------------------------------------- measures */

/* Mark the cells within r of (x, y) with `bit`: SCN_COVER_TRUE where the vehicle truly was,
 * SCN_COVER_EST where it believed it was. */
static void stamp(shoal_scn_sim *s, size_t g, double x, double y, double r, uint8_t bit) {
    const scn_group_rt *R = &s->grt[g];
    uint8_t *grid = s->grid[g];
    if (!grid) return;
    const double c = R->cell_m;
    long a0 = (long)floor((x - r - R->gx0) / c), a1 = (long)floor((x + r - R->gx0) / c);
    long b0 = (long)floor((y - r - R->gy0) / c), b1 = (long)floor((y + r - R->gy0) / c);
    if (a0 < 0) a0 = 0;
    if (b0 < 0) b0 = 0;
    if (a1 >= (long)R->gnx) a1 = (long)R->gnx - 1;
    if (b1 >= (long)R->gny) b1 = (long)R->gny - 1;
    const double r2 = r * r;
    for (long a = a0; a <= a1; a++) {
        const double dx = R->gx0 + ((double)a + 0.5) * c - x;
        for (long b = b0; b <= b1; b++) {
            const double dy = R->gy0 + ((double)b + 0.5) * c - y;
            const size_t q = (size_t)a * R->gny + (size_t)b;
            if (dx * dx + dy * dy <= r2 && !(s->inside[g][q] & SCN_CELL_NO_SEABED)) grid[q] |= bit;
        }
    }
}

/* Vehicle i's swath into group g's grid: the true track's, and the estimated track's (the same
 * cells on the truth). */
static void stamp_both(shoal_scn_sim *s, size_t i, size_t g, const double p[3], double r) {
    double e[2] = {p[0], p[1]};
    shoal_fleet_nav_position(s->fleet, i, e);
    if (e[0] == p[0] && e[1] == p[1]) {
        stamp(s, g, p[0], p[1], r, SCN_COVER_TRUE | SCN_COVER_EST);
    } else {
        stamp(s, g, p[0], p[1], r, SCN_COVER_TRUE);
        stamp(s, g, e[0], e[1], r, SCN_COVER_EST);
    }
}

/* Does vehicle i's swath count for coverage now, on a mission commanding altitude_m (≤ 0: a
 * depth mission)? In open water (no seabed in the scenario) the swath is counted as flown. Over
 * a seabed only where the seabed below is known, and on a bottom-following mission only within
 * ±25 % of the commanded altitude (a swath sensor's footprint scales with its altitude: flown
 * higher or lower it is not the swath planned). */
static int swath_counts(const shoal_scn_sim *s, size_t i, double altitude_m) {
    if (!s->seabed) return 1;
    const double a = s->alt[i];
    if (!isfinite(a)) return 0;
    return !(altitude_m > 0) || fabs(a - altitude_m) <= 0.25 * altitude_m;
}

/* On a lane of its route: the leg it steers along ends at a lane waypoint. */
static int on_lane(const shoal_scn_sim *s, const shoal_fleet_view *v, size_t i) {
    const scn_vehicle *V = &s->veh[i];
    const size_t leg = V->guid.leg;
    (void)v;
    return V->state == SCN_ACTIVE && V->wp_count && leg < V->wp_count &&
           s->wp[V->wp_first + leg].lane;
}

/* The spread of a rendezvous group (largest horizontal distance between two of its vehicles)
 * and its farthest vehicle from the point, at the first tick at or after the deadline; or, with
 * at_end, when the run ends before the deadline with every vehicle of the group parked or
 * frozen (their positions can no longer change, so they are the positions at the deadline). */
void shoal_scn_rendezvous_measure(shoal_scn_sim *s, size_t g, double t, const shoal_fleet_view *v,
                                  int at_end) {
    const shoal_scn_group *G = &s->def->groups[g];
    scn_group_rt *R = &s->grt[g];
    const size_t first = shoal_scn_group_first(s->def, g);
    if (R->measured) return;
    if (at_end) {
        for (size_t a = first; a < first + G->count; a++)
            if (s->veh[a].state == SCN_ACTIVE) return;
    } else if (t < G->mission.time_s) {
        return;
    }
    double spread = 0, far = 0;
    for (size_t a = first; a < first + G->count; a++) {
        far = fmax(far, hypot(v->pos[0][a] - G->mission.point_m[0],
                              v->pos[1][a] - G->mission.point_m[1]));
        for (size_t b = a + 1; b < first + G->count; b++)
            spread = fmax(spread, hypot(v->pos[0][a] - v->pos[0][b], v->pos[1][a] - v->pos[1][b]));
    }
    R->measured = 1;
    R->spread_m = spread;
    R->max_dist_m = far;
    R->t_measured_s = t;
    shoal_scn_event_log(s, (size_t)-1, "rendezvous_deadline",
                        "group %s%s: spread %.2f m, farthest %.2f m from the point", G->name,
                        at_end ? " (all parked before the deadline)" : "", spread, far);
}

void shoal_scn_measure(shoal_scn_sim *s, double t) {
    const shoal_scn_def *d = s->def;
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    const double *hu = shoal_fleet_current_body(s->fleet, 0);
    for (size_t i = s->lane_first; i < s->lane_end; i++) { /* a replica: its own shard's */
        scn_vehicle *V = &s->veh[i];
        const shoal_scn_group *G = &d->groups[V->group];
        const double p[3] = {v.pos[0][i], v.pos[1][i], v.pos[2][i]};
        if (V->has_last) {
            const double dx = p[0] - V->last_pos[0], dy = p[1] - V->last_pos[1],
                         dz = p[2] - V->last_pos[2];
            V->distance_m += sqrt(dx * dx + dy * dy + dz * dz);
        }
        /* Power T·u_r of the propellers (u_r surge through the water), trapezoid in time. */
        double P = 0.0;
        if (V->state == SCN_ACTIVE) {
            const shoal_vehicle *veh = &shoal_fleet_lane_vehicle(s->fleet, i)->v;
            const double ur = v.nu[0][i] - hu[i];
            double Tsum = 0.0;
            for (int k = 0; k < veh->nprop; k++) {
                double T, Q;
                shoal_propeller_force(&veh->prop[k], veh->rho_kg_m3, ur, v.prop[i], &T, &Q);
                Tsum += T;
            }
            P = Tsum * ur;
            s->thrust[i] = Tsum;
            if (V->has_last) V->energy_J += 0.5 * (V->last_power_W + P) * s->tick_dt;
        } else {
            s->thrust[i] = 0.0;
        }
        memcpy(V->last_pos, p, sizeof p);
        V->last_power_W = P;
        V->has_last = 1;
        if (V->state != SCN_ACTIVE) continue;
        if (isfinite(s->alt[i]) && s->alt[i] < V->alt_min_m) V->alt_min_m = s->alt[i];
        if (s->seabed && !isfinite(s->alt[i])) V->alt_unknown_s += s->tick_dt;
        /* Depth tracking after the first minute (the dive from the start is not an error). */
        if (t >= 60.0 && G->mission.kind != SHOAL_SCN_LEGS) {
            const double e = fabs(p[2] - V->sp[1]);
            if (e > V->depth_err_max_m) V->depth_err_max_m = e;
            V->depth_err_sum2 += e * e;
            V->depth_err_n += 1.0;
        }
        /* Coverage: a disc of the swath's half-width, stamped while on a lane. */
        if ((G->mission.kind == SHOAL_SCN_SURVEY || G->mission.kind == SHOAL_SCN_SEARCH) &&
            on_lane(s, &v, i) && swath_counts(s, i, G->mission.altitude_m))
            stamp_both(s, i, V->group, p, 0.5 * G->mission.sensor_swath_m);
        if (G->mission.kind == SHOAL_SCN_FOLLOW) {
            const long L = shoal_scn_find_vehicle(d, G->mission.leader);
            const scn_vehicle *LV = &s->veh[L];
            const double *off = G->mission.offsets_m[G->mission.noffsets > 1 ? V->k : 0];
            double e3[3];
            const double q[4] = {v.quat[0][L], v.quat[1][L], v.quat[2][L], v.quat[3][L]};
            shoal_quat_to_euler(q, e3);
            const double psi = e3[2];
            /* Where the follower should be, from the leader's true state (the measure, not
             * what the follower knows). */
            const double xd = v.pos[0][L] + off[0] * cos(psi) - off[1] * sin(psi);
            const double yd = v.pos[1][L] + off[0] * sin(psi) + off[1] * cos(psi);
            const double err = hypot(p[0] - xd, p[1] - yd);
            scn_follow *F = scn_follow_of(s, V);
            F->form_last = err;
            if (t >= G->mission.settle_s && LV->state == SCN_ACTIVE) {
                F->form_sum2 += err * err;
                F->form_n += 1.0;
                if (err > F->form_max) F->form_max = err;
            }
            if (G->mission.follower_cover && on_lane(s, &v, (size_t)L) &&
                swath_counts(s, i, d->groups[LV->group].mission.altitude_m))
                stamp_both(s, i, LV->group, p, 0.5 * G->mission.swath_m);
        }
    }
    /* Reconfiguration windows: |z − z_d| before and after each event. */
    for (size_t e = 0; e < d->nevents; e++) {
        scn_reconfig *R = &s->rec[e];
        const shoal_scn_event *E = &d->events[e];
        const size_t i = E->lane;
        if (s->veh[i].state != SCN_ACTIVE) continue;
        const double ez = fabs(v.pos[2][i] - s->veh[i].sp[1]);
        R->window_s = 60.0;
        if (t < E->time_s && t >= E->time_s - R->window_s && ez > R->exc_before_m)
            R->exc_before_m = ez;
        if (R->applied && t >= E->time_s && t <= E->time_s + R->window_s && ez > R->exc_after_m)
            R->exc_after_m = ez;
    }
    /* Rendezvous: the spread at the deadline. */
    for (size_t g = 0; g < d->ngroups; g++)
        if (d->groups[g].mission.kind == SHOAL_SCN_RENDEZVOUS)
            shoal_scn_rendezvous_measure(s, g, t, &v, 0);
}
