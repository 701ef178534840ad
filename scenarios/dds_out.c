/* dds_out.c — a run's states and events published over Cyclone DDS (fleet/dds/shoal_dds.h) when
 * the scenario's output.dds.enabled is on: the snapshot of every vehicle at output.dds.rate_hz of
 * simulated time (keyed states up to 1024 vehicles, batches above), and collision,
 * reconfiguration and containment events. The publisher copies and returns; the network is
 * its own thread's business, so the run never waits on it.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../fleet/dds/shoal_dds.h"
#include "scn_internal.h"

typedef struct scn_dds {
    shoal_dds_ctx *ctx;
    shoal_dds_pub *pub;
    shoal_dds_state *buf;
} scn_dds;

shoal_status shoal_scn_dds_open(shoal_scn_sim *s, shoal_error *err) {
    scn_dds *D = calloc(1, sizeof *D);
    if (!D) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    shoal_dds_ctx_def cd;
    shoal_dds_ctx_def_default(&cd);
    cd.domain_id = s->def->output.dds_domain;
    cd.env_uri = getenv("CYCLONEDDS_URI");
    shoal_status st = shoal_dds_ctx_create(&cd, &D->ctx, err);
    if (st) goto fail;
    shoal_dds_pub_def pd;
    shoal_dds_pub_def_default(&pd);
    pd.rate_hz = s->def->output.dds_rate_hz;
    pd.capacity = s->n;
    pd.mode = s->n <= 1024 ? SHOAL_DDS_MODE_KEYED : SHOAL_DDS_MODE_BATCH;
    if ((st = shoal_dds_pub_create(D->ctx, &pd, &D->pub, err))) goto fail;
    D->buf = calloc(s->n, sizeof *D->buf);
    if (!D->buf) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto fail;
    }
    s->dds = D;
    return SHOAL_OK;
fail:
    shoal_dds_pub_destroy(D->pub);
    shoal_dds_ctx_destroy(D->ctx);
    free(D);
    return st;
}

void shoal_scn_dds_tick(shoal_scn_sim *s, double t) {
    scn_dds *D = s->dds;
    if (!D || !shoal_dds_pub_due(D->pub, t)) return;
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    for (size_t i = 0; i < s->n; i++) {
        shoal_dds_state *o = &D->buf[i];
        const scn_vehicle *V = &s->veh[i];
        o->id = (uint32_t)i;
        o->time_s = t;
        for (int k = 0; k < 3; k++) o->pos_m[k] = v.pos[k][i];
        for (int k = 0; k < 4; k++) o->quat[k] = v.quat[k][i];
        shoal_quat_to_euler(o->quat, o->euler_rad);
        for (int k = 0; k < 6; k++) o->nu[k] = v.nu[k][i];
        o->fin_rad[0] = v.fin[0][i];
        o->fin_rad[1] = v.fin[1][i];
        o->prop_rps = v.prop[i];
        o->altitude_m = s->alt[i] < 1e300 ? s->alt[i] : -1.0;
        o->mission = V->state == SCN_ACTIVE ? SHOAL_DDS_MISSION_RUNNING
                     : V->state == SCN_DONE ? SHOAL_DDS_MISSION_COMPLETE
                                            : SHOAL_DDS_MISSION_FAILED;
        o->health = V->collided ? SHOAL_DDS_HEALTH_COLLIDED
                    : V->result == SCN_RES_CONTAINED ? SHOAL_DDS_HEALTH_ENVELOPE
                                                     : 0u;
        shoal_scn_copy(o->config, sizeof o->config, shoal_fleet_lane_def(s->fleet, i)->name);
    }
    shoal_error err;
    shoal_dds_pub_offer(D->pub, D->buf, s->n, t, &err);
}

void shoal_scn_dds_event(shoal_scn_sim *s, size_t lane, const char *kind, const char *text) {
    scn_dds *D = s->dds;
    if (!D || lane >= s->n) return;
    shoal_dds_event e;
    memset(&e, 0, sizeof e);
    if (!strcmp(kind, "collision"))
        e.kind = SHOAL_DDS_EVENT_COLLISION;
    else if (!strcmp(kind, "reconfigured"))
        e.kind = SHOAL_DDS_EVENT_RECONFIGURED;
    else if (!strcmp(kind, "frozen"))
        e.kind = SHOAL_DDS_EVENT_DIVERGED;
    else
        return;
    e.time_s = (double)s->step * s->def->dt_s;
    e.id = (uint32_t)lane;
    e.other_id = SHOAL_DDS_NO_VEHICLE;
    shoal_scn_copy(e.text, sizeof e.text, text);
    shoal_error err;
    shoal_dds_pub_event(D->pub, &e, &err);
}

void shoal_scn_dds_close(shoal_scn_sim *s) {
    scn_dds *D = s->dds;
    if (!D) return;
    shoal_error err;
    shoal_dds_pub_flush(D->pub, 1.0, &err);
    shoal_dds_pub_destroy(D->pub);
    shoal_dds_ctx_destroy(D->ctx);
    free(D->buf);
    free(D);
    s->dds = NULL;
}
