/* command.c — commands from other processes: the check every command passes, the fleet's
 * command reader, and the sender behind `shoal command`.
 *
 * Nothing a peer sends may crash or stall the fleet: the reader's history is bounded (a flood
 * throttles the sender, not us), a take never waits and takes at most what the caller has room
 * for, sequences longer than the IDL bound never reach us (Cyclone refuses them while
 * deserialising), and every number is checked before it is handed on.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds_internal.h"

#define TAKE_COMMANDS 32

const char *shoal_dds_reject_str(shoal_dds_reject r) {
    switch (r) {
    case SHOAL_DDS_REJECT_NONE: return "accepted";
    case SHOAL_DDS_REJECT_UNKNOWN_ID: return "unknown vehicle id";
    case SHOAL_DDS_REJECT_NONFINITE: return "non-finite number";
    case SHOAL_DDS_REJECT_DEPTH: return "depth out of range";
    case SHOAL_DDS_REJECT_ALTITUDE: return "altitude out of range";
    case SHOAL_DDS_REJECT_SPEED: return "speed out of range";
    case SHOAL_DDS_REJECT_WAYPOINT_COUNT: return "too many waypoints";
    case SHOAL_DDS_REJECT_WAYPOINT: return "waypoint out of range";
    case SHOAL_DDS_REJECT_FIELDS: return "bad field set";
    case SHOAL_DDS_REJECT_COUNT: break;
    }
    return "unknown reason";
}

static int cmp_u32(const void *a, const void *b) {
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

static shoal_dds_reject reject(shoal_dds_reject r, double v, double *bad, char *why, size_t n,
                               const char *fmt, double shown) {
    if (bad) *bad = v;
    if (why && n) snprintf(why, n, fmt, shown);
    return r;
}

shoal_dds_reject shoal_dds_command_check(shoal_dds_command *c, const uint32_t *ids, size_t nids,
                                         double *bad, char *why, size_t whysize) {
    const double pi = 3.14159265358979323846;
    if (bad) *bad = 0;
    if (why && whysize) why[0] = '\0';
    if (ids && !bsearch(&c->id, ids, nids, sizeof c->id, cmp_u32))
        return reject(SHOAL_DDS_REJECT_UNKNOWN_ID, c->id, bad, why, whysize,
                      "id: no vehicle with this id in the fleet (got %.0f)", c->id);
    if (c->fields & ~(uint32_t)SHOAL_DDS_CMD_ALL)
        return reject(SHOAL_DDS_REJECT_FIELDS, c->fields, bad, why, whysize,
                      "fields: unknown field bits (got %.0f)", c->fields);
    if (c->fields == 0)
        return reject(SHOAL_DDS_REJECT_FIELDS, 0, bad, why, whysize,
                      "fields: no field set (got %.0f)", 0);
    if ((c->fields & SHOAL_DDS_CMD_DEPTH) && (c->fields & SHOAL_DDS_CMD_ALTITUDE))
        return reject(SHOAL_DDS_REJECT_FIELDS, c->fields, bad, why, whysize,
                      "fields: depth and altitude are exclusive (got both, fields %.0f)", c->fields);
    if ((c->fields & (SHOAL_DDS_CMD_ABORT | SHOAL_DDS_CMD_RESUME)) &&
        c->fields != SHOAL_DDS_CMD_ABORT && c->fields != SHOAL_DDS_CMD_RESUME)
        return reject(SHOAL_DDS_REJECT_FIELDS, c->fields, bad, why, whysize,
                      "fields: abort and resume go alone (got fields %.0f)", c->fields);
    /* Every number, set or not: a NaN anywhere means a broken sender. */
    const struct { const char *name; double v; } nums[] = {
        {"speed_m_s", c->speed_m_s}, {"depth_m", c->depth_m},
        {"altitude_m", c->altitude_m}, {"heading_rad", c->heading_rad}};
    for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++) {
        if (!isfinite(nums[k].v)) {
            char fmt[96];
            snprintf(fmt, sizeof fmt, "%s: must be finite (got %%g)", nums[k].name);
            return reject(SHOAL_DDS_REJECT_NONFINITE, nums[k].v, bad, why, whysize, fmt, nums[k].v);
        }
    }
    if (c->nwaypoints > SHOAL_DDS_WAYPOINTS_MAX) {
        char fmt[96];
        snprintf(fmt, sizeof fmt, "waypoints: at most %u accepted (got %%.0f)",
                 SHOAL_DDS_WAYPOINTS_MAX);
        return reject(SHOAL_DDS_REJECT_WAYPOINT_COUNT, (double)c->nwaypoints, bad, why, whysize,
                      fmt, (double)c->nwaypoints);
    }
    for (size_t i = 0; i < c->nwaypoints; i++) {
        for (int k = 0; k < 3; k++) {
            if (!isfinite(c->waypoints_m[i][k])) {
                char fmt[96];
                snprintf(fmt, sizeof fmt, "waypoints[%zu][%d]: must be finite (got %%g)", i, k);
                return reject(SHOAL_DDS_REJECT_NONFINITE, c->waypoints_m[i][k], bad, why, whysize,
                              fmt, c->waypoints_m[i][k]);
            }
        }
        double d = c->waypoints_m[i][2];
        if (!(d >= 0 && d <= SHOAL_DDS_DEPTH_MAX_M)) {
            char fmt[96];
            snprintf(fmt, sizeof fmt, "waypoints[%zu] depth: must be in [0, 1000] m (got %%g)", i);
            return reject(SHOAL_DDS_REJECT_WAYPOINT, d, bad, why, whysize, fmt, d);
        }
        /* North and east within 10 000 km (a quarter of the Earth's circumference), the
         * scenario files' bound: a flat local frame means nothing beyond. */
        for (int k = 0; k < 2; k++) {
            const double h = c->waypoints_m[i][k];
            if (!(fabs(h) <= 1e7)) {
                char fmt[96];
                snprintf(fmt, sizeof fmt, "waypoints[%zu] %s: must be within 1e7 m (got %%g)", i,
                         k ? "east" : "north");
                return reject(SHOAL_DDS_REJECT_WAYPOINT, h, bad, why, whysize, fmt, h);
            }
        }
    }
    if ((c->fields & SHOAL_DDS_CMD_SPEED) &&
        !(c->speed_m_s >= 0 && c->speed_m_s <= SHOAL_DDS_SPEED_MAX_M_S))
        return reject(SHOAL_DDS_REJECT_SPEED, c->speed_m_s, bad, why, whysize,
                      "speed_m_s: must be in [0, 5] m/s (got %g)", c->speed_m_s);
    if ((c->fields & SHOAL_DDS_CMD_DEPTH) &&
        !(c->depth_m >= 0 && c->depth_m <= SHOAL_DDS_DEPTH_MAX_M))
        return reject(SHOAL_DDS_REJECT_DEPTH, c->depth_m, bad, why, whysize,
                      "depth_m: must be in [0, 1000] m (got %g)", c->depth_m);
    if ((c->fields & SHOAL_DDS_CMD_ALTITUDE) &&
        !(c->altitude_m >= 0 && c->altitude_m <= SHOAL_DDS_DEPTH_MAX_M))
        return reject(SHOAL_DDS_REJECT_ALTITUDE, c->altitude_m, bad, why, whysize,
                      "altitude_m: must be in [0, 1000] m (got %g)", c->altitude_m);
    if (c->fields & SHOAL_DDS_CMD_HEADING) {
        /* ψ wrapped to (-π, π]. */
        double h = fmod(c->heading_rad, 2 * pi);
        if (h > pi) h -= 2 * pi;
        if (h <= -pi) h += 2 * pi;
        c->heading_rad = h;
    }
    c->abort = (c->fields & SHOAL_DDS_CMD_ABORT) != 0; /* the field bit decides */
    return SHOAL_DDS_REJECT_NONE;
}

/* ---- the fleet's reader ---- */

struct shoal_dds_cmdr {
    shoal_dds_ctx *ctx;
    shoal_dds_pub *events;
    uint32_t *ids; /* sorted */
    size_t nids;
    dds_entity_t reader;
    shoal_dds_cmdr_stats stats;
};

void shoal_dds_cmdr_def_default(shoal_dds_cmdr_def *def) {
    memset(def, 0, sizeof *def);
    def->history = 1024;
}

shoal_status shoal_dds_cmdr_create(shoal_dds_ctx *ctx, const shoal_dds_cmdr_def *def,
                                   shoal_dds_pub *events, shoal_dds_cmdr **out, shoal_error *err) {
    shoal_status st;
    if (!ctx || !def || !out) return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL argument");
    if (def->history < 1 || def->history > INT32_MAX)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "command history must be >= 1 (got %zu)", def->history);
    shoal_dds_cmdr *r = calloc(1, sizeof *r);
    if (!r) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS command reader");
    r->ctx = ctx;
    r->events = events;
    if (def->nids) {
        if (!def->ids) {
            st = shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL ids with nids %zu", def->nids);
            goto fail_alloc;
        }
        r->ids = malloc(def->nids * sizeof *r->ids);
        if (!r->ids) {
            st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS command reader ids");
            goto fail_alloc;
        }
        memcpy(r->ids, def->ids, def->nids * sizeof *r->ids);
        qsort(r->ids, def->nids, sizeof *r->ids, cmp_u32);
        r->nids = def->nids;
    }
    dds_qos_t *q = shoal_dds_qos_command_reader(def->history);
    r->reader = dds_create_reader(ctx->subscriber, ctx->t_command, q, NULL);
    dds_delete_qos(q);
    if (r->reader < 0) {
        st = shoal_dds_fail(err, "dds_create_reader (command)", r->reader);
        goto fail_alloc;
    }
    *out = r;
    return SHOAL_OK;

fail_alloc:
    free(r->ids);
    free(r);
    return st;
}

void shoal_dds_cmdr_destroy(shoal_dds_cmdr *cmdr) {
    if (!cmdr) return;
    dds_delete(cmdr->reader);
    free(cmdr->ids);
    free(cmdr);
}

static void command_from_msg(const shoal_msg_dds__VehicleCommand_ *m, shoal_dds_command *c) {
    c->id = m->id;
    c->seq = m->seq;
    c->fields = m->fields;
    c->speed_m_s = m->speed_m_s;
    c->depth_m = m->depth_m;
    c->altitude_m = m->altitude_m;
    c->heading_rad = m->heading_rad;
    /* The IDL bound is enforced by Cyclone; clamp anyway so a bad length cannot overrun. */
    size_t n = m->waypoints._length;
    c->nwaypoints = n;
    if (n > SHOAL_DDS_WAYPOINTS_WIRE) n = SHOAL_DDS_WAYPOINTS_WIRE;
    for (size_t i = 0; i < n; i++) {
        c->waypoints_m[i][0] = m->waypoints._buffer[i].north_m;
        c->waypoints_m[i][1] = m->waypoints._buffer[i].east_m;
        c->waypoints_m[i][2] = m->waypoints._buffer[i].down_m;
    }
    c->abort = m->abort ? 1 : 0;
}

shoal_status shoal_dds_cmdr_take(shoal_dds_cmdr *cmdr, shoal_dds_command *out, size_t max,
                                 size_t *nout, double time_s, shoal_error *err) {
    size_t got = 0;
    void *ptrs[TAKE_COMMANDS];
    dds_sample_info_t info[TAKE_COMMANDS];
    shoal_dds_command c;
    if (nout) *nout = 0;
    /* Take at most what `out` still has room for: each sample may be accepted. Rejected ones
     * free their room, so loop; the history bound caps the rounds. */
    while (got < max) {
        size_t room = max - got;
        size_t k = room < TAKE_COMMANDS ? room : TAKE_COMMANDS;
        ptrs[0] = NULL;
        dds_return_t n = dds_take(cmdr->reader, ptrs, info, k, (uint32_t)k);
        if (n < 0) return shoal_dds_fail(err, "dds_take (command)", n);
        if (n == 0) break;
        for (dds_return_t i = 0; i < n; i++) {
            if (!info[i].valid_data) continue; /* a dispose or unregister: nothing to apply */
            command_from_msg(ptrs[i], &c);
            double bad = 0;
            char why[80]; /* fits the event text after the prefix below */
            shoal_dds_reject r;
            if (c.nwaypoints > SHOAL_DDS_WAYPOINTS_WIRE) {
                r = SHOAL_DDS_REJECT_WAYPOINT_COUNT;
                bad = (double)c.nwaypoints;
                snprintf(why, sizeof why, "waypoints: at most %u accepted (got %zu)",
                         SHOAL_DDS_WAYPOINTS_MAX, c.nwaypoints);
            } else {
                r = shoal_dds_command_check(&c, cmdr->ids, cmdr->nids, &bad, why, sizeof why);
            }
            if (r == SHOAL_DDS_REJECT_NONE) {
                out[got++] = c;
                cmdr->stats.accepted++;
                continue;
            }
            cmdr->stats.rejected++;
            cmdr->stats.by_reason[r]++;
            if (cmdr->events) {
                shoal_dds_event ev;
                memset(&ev, 0, sizeof ev);
                ev.time_s = time_s;
                ev.kind = SHOAL_DDS_EVENT_COMMAND_REJECTED;
                ev.id = c.id;
                ev.other_id = SHOAL_DDS_NO_VEHICLE;
                ev.code = (int32_t)r;
                ev.value = bad;
                snprintf(ev.text, sizeof ev.text, "command %u for %u rejected: %s", c.seq, c.id, why);
                (void)shoal_dds_pub_event(cmdr->events, &ev, NULL); /* a full queue counts a drop */
            }
        }
        dds_return_loan(cmdr->reader, ptrs, n);
        if ((size_t)n < k) break;
    }
    if (nout) *nout = got;
    return SHOAL_OK;
}

void shoal_dds_cmdr_stats_get(const shoal_dds_cmdr *cmdr, shoal_dds_cmdr_stats *out) {
    *out = cmdr->stats;
}

/* ---- the sender ---- */

shoal_status shoal_dds_command_send(shoal_dds_ctx *ctx, const shoal_dds_command *c,
                                    double timeout_s, shoal_error *err) {
    shoal_status st = SHOAL_OK;
    dds_return_t rc;
    if (c->nwaypoints > SHOAL_DDS_WAYPOINTS_WIRE)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "waypoints: at most %u fit in a command (got %zu)",
                               SHOAL_DDS_WAYPOINTS_WIRE, c->nwaypoints);
    dds_qos_t *q = shoal_dds_qos_command_writer();
    dds_entity_t w = dds_create_writer(ctx->publisher, ctx->t_command, q, NULL);
    dds_delete_qos(q);
    if (w < 0) return shoal_dds_fail(err, "dds_create_writer (command)", w);
    dds_entity_t ws = dds_create_waitset(ctx->participant);
    if (ws < 0) {
        st = shoal_dds_fail(err, "dds_create_waitset", ws);
        goto fail_writer;
    }
    rc = dds_set_status_mask(w, DDS_PUBLICATION_MATCHED_STATUS);
    if (rc >= 0) rc = dds_waitset_attach(ws, w, w);
    if (rc < 0) {
        st = shoal_dds_fail(err, "dds_waitset_attach", rc);
        goto fail_waitset;
    }
    dds_time_t deadline = dds_time() + (dds_duration_t)(timeout_s > 0 ? timeout_s * 1e9 : 0);
    for (;;) {
        dds_publication_matched_status_t s;
        rc = dds_get_publication_matched_status(w, &s);
        if (rc < 0) {
            st = shoal_dds_fail(err, "dds_get_publication_matched_status", rc);
            goto fail_waitset;
        }
        if (s.current_count > 0) break;
        if (dds_time() >= deadline) {
            st = shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                                 "no fleet is reading commands on DDS domain %u (waited %g s)",
                                 ctx->domain_id, timeout_s);
            goto fail_waitset;
        }
        (void)dds_waitset_wait_until(ws, NULL, 0, deadline);
    }

    shoal_msg_dds__VehicleCommand_ m;
    shoal_msg_dds__Waypoint_ wp[SHOAL_DDS_WAYPOINTS_WIRE];
    memset(&m, 0, sizeof m);
    m.id = c->id;
    m.seq = c->seq;
    m.fields = c->fields;
    m.speed_m_s = c->speed_m_s;
    m.depth_m = c->depth_m;
    m.altitude_m = c->altitude_m;
    m.heading_rad = c->heading_rad;
    for (size_t i = 0; i < c->nwaypoints; i++) {
        wp[i].north_m = c->waypoints_m[i][0];
        wp[i].east_m = c->waypoints_m[i][1];
        wp[i].down_m = c->waypoints_m[i][2];
    }
    m.waypoints._maximum = (uint32_t)c->nwaypoints;
    m.waypoints._length = (uint32_t)c->nwaypoints;
    m.waypoints._buffer = c->nwaypoints ? wp : NULL;
    m.waypoints._release = false;
    m.abort = c->abort != 0;
    rc = dds_write(w, &m);
    if (rc < 0) {
        st = shoal_dds_fail(err, "dds_write (command)", rc);
        goto fail_waitset;
    }
    dds_duration_t left = deadline - dds_time();
    if (left < DDS_MSECS(100)) left = DDS_MSECS(100);
    rc = dds_wait_for_acks(w, left);
    if (rc < 0)
        st = shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                             "command to vehicle %u was not acknowledged in time (%s)", c->id,
                             dds_strretcode(rc));

fail_waitset:
    dds_delete(ws);
fail_writer:
    dds_delete(w);
    return st;
}
