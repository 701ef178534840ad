/* fleet_state.c — the fleet's layout (structure of arrays, shoal_fleet_view) to the published
 * state of one vehicle (shoal_dds_state): the one adapter the scenario layer's publisher
 * (scenarios/dds_out.c), the shard exchange and the benches share. */
#include <math.h>
#include <string.h>

#include "../shoal_fleet.h"
#include "shoal_dds.h"

static uint8_t mission_of(int guidance_status) {
    switch (guidance_status) {
    case SHOAL_MISSION_ACTIVE: return SHOAL_DDS_MISSION_RUNNING;
    case SHOAL_MISSION_REACHED: return SHOAL_DDS_MISSION_COMPLETE;
    default: return SHOAL_DDS_MISSION_FAILED;
    }
}

static uint32_t health_of(uint8_t status, uint8_t reason) {
    if (status != SHOAL_FLEET_FROZEN) return 0;
    switch (reason) {
    case SHOAL_FLEET_REASON_NONFINITE: return SHOAL_DDS_HEALTH_NONFINITE;
    case SHOAL_FLEET_REASON_PITCH:
    case SHOAL_FLEET_REASON_SPEED: return SHOAL_DDS_HEALTH_ENVELOPE;
    default: return SHOAL_DDS_HEALTH_COLLIDED; /* external: collisions, in a world */
    }
}

void shoal_dds_state_from_fleet(const struct shoal_fleet *f, const struct shoal_fleet_view *v,
                                size_t i, shoal_dds_state *o) {
    o->id = (uint32_t)i;
    o->fleet_size = 0; /* the publisher's */
    o->time_s = v->time_s;
    for (int k = 0; k < 3; k++) o->pos_m[k] = v->pos[k][i];
    for (int k = 0; k < 4; k++) o->quat[k] = v->quat[k][i];
    shoal_quat_to_euler(o->quat, o->euler_rad);
    for (int k = 0; k < 6; k++) o->nu[k] = v->nu[k][i];
    o->fin_rad[0] = v->fin[0][i];
    o->fin_rad[1] = v->fin[1][i];
    o->prop_rps = v->prop[i];
    o->altitude_m = -1.0;
    o->mission = mission_of(v->guid[i].status);
    o->result = 0;
    o->health = health_of(v->status[i], v->reason[i]);
    /* The name's array is SHOAL_NAME_MAX bytes: a fixed-size copy, cut at 31. */
    _Static_assert(SHOAL_NAME_MAX >= SHOAL_DDS_NAME_MAX, "the vehicle name outlasts the copy");
    memcpy(o->config, shoal_fleet_lane_def(f, i)->name, sizeof o->config - 1);
    o->config[sizeof o->config - 1] = '\0';
    /* The estimate where the lane has one (navigation other than the truth), else NaN: "not
     * known" to a monitor, which then shows no navigation error. */
    o->est_m[0] = o->est_m[1] = o->nav_sigma_m = NAN;
    o->replica = NULL; /* the shard exchange's to add (scenarios/shard.c) */
    if (shoal_fleet_nav_on(f)) {
        shoal_fleet_nav nav;
        shoal_fleet_get_nav(f, i, &nav);
        if (nav.mode != SHOAL_NAV_TRUTH) {
            o->est_m[0] = nav.est_m[0];
            o->est_m[1] = nav.est_m[1];
            o->nav_sigma_m = nav.sigma_m;
        }
    }
}
