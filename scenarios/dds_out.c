/* dds_out.c — a run's states and events published over Cyclone DDS (fleet/dds/shoal_dds.h) when
 * the scenario's output.dds.enabled is on: the snapshot of every vehicle at output.dds.rate_hz of
 * simulated time (keyed states up to 1024 vehicles, batches above), and collision,
 * reconfiguration and containment events. The publisher copies and returns; the network is
 * its own thread's business, so the run never waits on it.
 *
 * Commands: a command reader on the same domain, for the lanes' ids 0 .. n−1. Between ticks
 * shoal_scn_dds_commands takes what arrived without waiting (at most CMD_TAKE a tick; the rest
 * wait for the next one). A valid command makes its vehicle leave its mission and hold the
 * command: depth (or altitude), speed and heading, each the commanded value or, when not set,
 * the setpoint it had (behave.c sends them through shoal_fleet_command every tick, by the same
 * depth ramp and carrot as a mission). Waypoints and abort are not applied (event
 * 'command_unsupported'). Invalid ones are refused by the reader's check, which counts them and
 * publishes COMMAND_REJECTED; they are also logged here as 'command_rejected'.
 */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../fleet/dds/shoal_dds.h"
#include "scn_internal.h"

typedef struct scn_dds {
    shoal_dds_ctx *ctx;
    shoal_dds_pub *pub;
    shoal_dds_state *buf;
    shoal_dds_cmdr *cmdr;
    uint32_t *ids;
    shoal_dds_command *cmd;     /* CMD_TAKE */
    uint64_t rejected_seen[SHOAL_DDS_REJECT_COUNT];
    uint64_t applied, unsupported, inactive;
} scn_dds;

enum { CMD_TAKE = 16 };

/* summary.json keys of the reader's reasons (shoal_dds_reject). */
static const char *const reject_key[SHOAL_DDS_REJECT_COUNT] = {
    "none", "unknown_id", "nonfinite", "depth", "altitude", "speed", "waypoint_count",
    "waypoint", "fields"}; /* commands taken per tick (each holds 128 waypoints: 3 kB) */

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
    D->ids = malloc(s->n * sizeof *D->ids);
    D->cmd = malloc(CMD_TAKE * sizeof *D->cmd);
    if (!D->buf || !D->ids || !D->cmd) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto fail;
    }
    for (size_t i = 0; i < s->n; i++) D->ids[i] = (uint32_t)i;
    shoal_dds_cmdr_def rd;
    shoal_dds_cmdr_def_default(&rd);
    rd.ids = D->ids;
    rd.nids = s->n;
    if ((st = shoal_dds_cmdr_create(D->ctx, &rd, D->pub, &D->cmdr, err))) goto fail;
    s->dds = D;
    return SHOAL_OK;
fail:
    shoal_dds_cmdr_destroy(D->cmdr);
    shoal_dds_pub_destroy(D->pub);
    shoal_dds_ctx_destroy(D->ctx);
    free(D->buf);
    free(D->ids);
    free(D->cmd);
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
    shoal_dds_cmdr_destroy(D->cmdr);
    shoal_dds_pub_destroy(D->pub);
    shoal_dds_ctx_destroy(D->ctx);
    free(D->buf);
    free(D->ids);
    free(D->cmd);
    free(D);
    s->dds = NULL;
}

/* One valid command on its lane: the vehicle holds it from this tick on. */
static void command_apply(shoal_scn_sim *s, scn_dds *D, const shoal_dds_command *c) {
    const size_t lane = c->id; /* the reader accepted it: an id of ours, < n */
    scn_vehicle *V = &s->veh[lane];
    const unsigned held = SHOAL_DDS_CMD_SPEED | SHOAL_DDS_CMD_DEPTH | SHOAL_DDS_CMD_ALTITUDE |
                          SHOAL_DDS_CMD_HEADING;
    if (c->fields & ~held) {
        D->unsupported++;
        shoal_scn_event_log(s, lane, "command_unsupported",
                            "command %u: %s%s not applied by shoal run", c->seq,
                            (c->fields & SHOAL_DDS_CMD_WAYPOINTS) ? "waypoints " : "",
                            (c->fields & SHOAL_DDS_CMD_ABORT) ? "abort " : "");
        if (!(c->fields & held)) return;
    }
    if (V->state != SCN_ACTIVE) {
        D->inactive++;
        shoal_scn_event_log(s, lane, "command_ignored", "command %u: the vehicle is no longer "
                            "active (%s)", c->seq, shoal_scn_result_name(V->result));
        return;
    }
    if (!V->commanded) { /* what it holds of what the command leaves out: its last setpoints */
        V->commanded = 1;
        V->cmd_altitude = 0;
        V->cmd_u_m_s = V->sp[0];
        V->cmd_z_m = V->z_ref_m;
        V->cmd_psi_rad = V->sp[2];
    }
    if (c->fields & SHOAL_DDS_CMD_SPEED) V->cmd_u_m_s = c->speed_m_s;
    if (c->fields & SHOAL_DDS_CMD_HEADING) V->cmd_psi_rad = c->heading_rad;
    if (c->fields & SHOAL_DDS_CMD_DEPTH) {
        V->cmd_altitude = 0;
        V->cmd_z_m = c->depth_m;
    } else if (c->fields & SHOAL_DDS_CMD_ALTITUDE) {
        V->cmd_altitude = 1;
        V->cmd_z_m = c->altitude_m;
    }
    D->applied++;
    shoal_scn_event_log(s, lane, "commanded",
                        "command %u: %s %.2f m, speed %.2f m/s, heading %.1f deg; the mission is "
                        "left",
                        c->seq, V->cmd_altitude ? "altitude" : "depth", V->cmd_z_m, V->cmd_u_m_s,
                        V->cmd_psi_rad / SCN_DEG);
}

void shoal_scn_dds_commands(shoal_scn_sim *s, double t) {
    scn_dds *D = s->dds;
    if (!D || !D->cmdr) return;
    size_t n = 0;
    shoal_error err;
    if (shoal_dds_cmdr_take(D->cmdr, D->cmd, CMD_TAKE, &n, t, &err) == SHOAL_OK)
        for (size_t k = 0; k < n; k++) command_apply(s, D, &D->cmd[k]);
    shoal_dds_cmdr_stats cs;
    shoal_dds_cmdr_stats_get(D->cmdr, &cs);
    for (int r = 1; r < SHOAL_DDS_REJECT_COUNT; r++) {
        if (cs.by_reason[r] == D->rejected_seen[r]) continue;
        shoal_scn_event_log(s, (size_t)-1, "command_rejected", "%llu command(s): %s",
                            (unsigned long long)(cs.by_reason[r] - D->rejected_seen[r]),
                            shoal_dds_reject_str((shoal_dds_reject)r));
        D->rejected_seen[r] = cs.by_reason[r];
    }
}

void shoal_scn_dds_summary(shoal_scn_sim *s, struct json_t *root) {
    scn_dds *D = s->dds;
    if (!D) return;
    shoal_dds_pub_stats ps;
    shoal_dds_pub_stats_get(D->pub, &ps);
    shoal_dds_cmdr_stats cs;
    memset(&cs, 0, sizeof cs);
    if (D->cmdr) shoal_dds_cmdr_stats_get(D->cmdr, &cs);
    json_t *o = json_object(), *by = json_object();
    json_object_set_new(o, "domain", json_integer((json_int_t)shoal_dds_ctx_domain(D->ctx)));
    json_object_set_new(o, "snapshots_offered", json_integer((json_int_t)ps.offered));
    json_object_set_new(o, "snapshots_published", json_integer((json_int_t)ps.published));
    json_object_set_new(o, "events_published", json_integer((json_int_t)ps.events));
    json_object_set_new(o, "events_dropped", json_integer((json_int_t)ps.events_dropped));
    json_object_set_new(o, "commands_accepted", json_integer((json_int_t)cs.accepted));
    json_object_set_new(o, "commands_applied", json_integer((json_int_t)D->applied));
    json_object_set_new(o, "commands_unsupported", json_integer((json_int_t)D->unsupported));
    json_object_set_new(o, "commands_inactive", json_integer((json_int_t)D->inactive));
    json_object_set_new(o, "commands_rejected", json_integer((json_int_t)cs.rejected));
    for (int r = 1; r < SHOAL_DDS_REJECT_COUNT; r++)
        if (cs.by_reason[r])
            json_object_set_new(by, reject_key[r],
                                json_integer((json_int_t)cs.by_reason[r]));
    json_object_set_new(o, "rejected_by_reason", by);
    json_object_set_new(root, "dds", o);
}
