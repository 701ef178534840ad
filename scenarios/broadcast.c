/* broadcast.c — the comms stage of a tick: messages due are delivered (shoal_scn_receive),
 * then every vehicle whose turn it is broadcasts what it knows of itself over the acoustic
 * channel of comms.c; a surface vehicle with a USBL transceiver then measures the vehicles that
 * fuse USBL fixes and sends each its own (usbl_relay).
 */
#include <math.h>
#include <string.h>

#include "scn_internal.h"

/* USBL relay, in the surface vehicle i's broadcast slot at t: its transceiver measures every
 * vehicle of a group on `ekf` with the `usbl` aiding, in the transceiver's range
 * (shoal_fleet_nav_usbl: the relative position, truth, plus σ(ρ) = sqrt(σ0² + (kρ)²) per axis,
 * added to the surface vehicle's own estimate, whose covariance adds to the variance), and sends
 * each its fix as an addressed message over the acoustic channel (shoal_scn_comms_send: the
 * same range, loss and travel time as a broadcast). The fix is the vehicle's position at t and is
 * stamped t; it is sent once the interrogation's round trip is over (2ρ/c, ρ the slant range at
 * t) and arrives one more travel time later; the receiver fuses it on arrival carried forward
 * over the delay (shoal_fleet_nav_fix, behave.c's shoal_scn_receive). What this leaves out:
 * the vehicle's motion during the interrogation (the real fix is of its position when it
 * replied, ρ/c after t), and two USBL surface vehicles measuring one vehicle in the same step
 * share its noise draw (the fleet draws per vehicle and step). */
static void usbl_relay(shoal_scn_sim *s, size_t i, const shoal_scn_msg *b, const double *pos[3]) {
    const shoal_scn_def *d = s->def;
    if (!d->groups[s->veh[i].group].surface) return;
    const shoal_sensor_suite *su = &shoal_fleet_lane_vehicle(s->fleet, i)->v.sensors;
    if (!(su->has & SHOAL_SENSOR_USBL)) return;
    shoal_nav_ping ship;
    memset(&ship, 0, sizeof ship);
    ship.sender = (uint32_t)i;
    ship.t_sent_s = b->t_send_s;
    memcpy(ship.true_m, b->true_m, sizeof ship.true_m);
    memcpy(ship.est_m, b->pos_m, sizeof ship.est_m);
    memcpy(ship.P_m2, b->nav_P_m2, sizeof ship.P_m2);
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        if (G->navigation != SHOAL_NAV_EKF || !(G->nav_aiding & SHOAL_NAV_AID_USBL)) continue;
        const size_t first = shoal_scn_group_first(d, g);
        for (size_t k = 0; k < G->count; k++) {
            const size_t r = first + k;
            if (r == i || s->veh[r].state != SCN_ACTIVE) continue;
            shoal_scn_msg m = *b;
            if (!shoal_fleet_nav_usbl(s->fleet, r, &ship, su, m.usbl_m, &m.usbl_var_m2)) continue;
            m.usbl = 1;
            const double dx = pos[0][r] - pos[0][i], dy = pos[1][r] - pos[1][i],
                         dz = pos[2][r] - pos[2][i];
            const double rho = sqrt(dx * dx + dy * dy + dz * dz);
            shoal_scn_comms_send(s->comms, &m, (uint32_t)r, 2.0 * rho / d->comms.sound_speed_m_s,
                                 pos);
        }
    }
}

int shoal_scn_nav_hears(const shoal_scn_def *d, size_t g) {
    const shoal_scn_group *G = &d->groups[g];
    return G->navigation == SHOAL_NAV_EKF &&
           (G->nav_aiding & (SHOAL_NAV_AID_RANGING | SHOAL_NAV_AID_USBL));
}

void shoal_scn_listen_each_pair(const shoal_scn_sim *s,
                                void (*fn)(void *user, uint32_t receiver, uint32_t sender),
                                void *user) {
    const shoal_scn_def *d = s->def;
    shoal_scn_comms_each_pair(s->comms, fn, user);
    for (size_t h = 0; h < d->ngroups; h++) {
        if (!d->groups[h].surface) continue;
        const size_t hf = shoal_scn_group_first(d, h);
        for (size_t g = 0; g < d->ngroups; g++) {
            const shoal_scn_group *G = &d->groups[g];
            if (G->navigation != SHOAL_NAV_EKF || !(G->nav_aiding & SHOAL_NAV_AID_USBL)) continue;
            const size_t first = shoal_scn_group_first(d, g);
            for (size_t q = 0; q < d->groups[h].count; q++)
                for (size_t k = 0; k < G->count; k++)
                    if (first + k != hf + q) fn(user, (uint32_t)(first + k), (uint32_t)(hf + q));
        }
    }
}

void shoal_scn_comms_tick(shoal_scn_sim *s, double t) {
    shoal_scn_comms_deliver(s->comms, t, shoal_scn_receive, s);
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    const double *pos[3] = {v.pos[0], v.pos[1], v.pos[2]};
    for (size_t i = 0; i < s->n; i++) {
        const scn_vehicle *V = &s->veh[i];
        if (V->state == SCN_FROZEN || !shoal_scn_comms_due(s->comms, (uint32_t)i, t)) continue;
        shoal_scn_msg m;
        memset(&m, 0, sizeof m);
        m.sender = (uint32_t)i;
        m.t_send_s = t;
        double x[SHOAL_NSTATE], e[3];
        shoal_fleet_get_lane(s->fleet, i, x, NULL);
        shoal_quat_to_euler(x + 3, e);
        memcpy(m.pos_m, x, 3 * sizeof(double));
        memcpy(m.true_m, x, 3 * sizeof(double));
        shoal_fleet_nav_position(s->fleet, i, m.pos_m); /* the estimate when it navigates */
        if (shoal_fleet_nav_on(s->fleet)) {             /* and its covariance */
            shoal_fleet_nav nv;
            shoal_fleet_get_nav(s->fleet, i, &nv);
            memcpy(m.nav_P_m2, nv.P_m2, sizeof m.nav_P_m2);
        }
        /* Velocity over ground: R(q) ν₁ (zero for a parked vehicle). */
        if (V->state == SCN_ACTIVE) {
            double R[9];
            shoal_quat_rot(x + 3, R);
            shoal_rot_apply(R, x + 7, m.vel_m_s);
            const double u = x[7];
            /* Surge through the water, u − u_c (the fleet's current hook; 0 in still water). */
            m.speed_m_s = u - shoal_fleet_current_body(s->fleet, 0)[i];
        }
        m.heading_rad = e[2];
        m.done = V->state == SCN_DONE;
        m.found = V->found || V->reported;
        if (m.found)
            memcpy(m.target_m, s->def->groups[V->group].mission.target_m, sizeof m.target_m);
        shoal_scn_comms_broadcast(s->comms, &m, pos);
        usbl_relay(s, i, &m, pos);
        /* the modem's transmit energy (vehicle/shoal_vehicle.h tx_J), from the battery while the
         * mission runs (a parked vehicle's broadcasts, like its hotel load, are not counted) */
        if (V->state == SCN_ACTIVE)
            shoal_fleet_charge_energy(s->fleet, i, shoal_fleet_lane_vehicle(s->fleet, i)->v.tx_J);
    }
}
