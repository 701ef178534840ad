/* subscriber.c — what a monitor reads: states (keyed and batched, filtered by fleet and id) and
 * events (filtered by fleet). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "dds_internal.h"

#define TAKE_STATES 256 /* keyed samples per dds_take */
#define TAKE_BATCHES 4
#define TAKE_EVENTS 64
#define MAX_ROUNDS 64 /* dds_take rounds per topic per poll: a flood cannot hold a poll forever */

struct shoal_dds_sub {
    shoal_dds_ctx *ctx;
    uint32_t *ids; /* sorted */
    size_t nids;
    int by_fleet; /* keep only fleet's states and events */
    char fleet[SHOAL_DDS_FLEET_MAX];
    dds_entity_t r_state, r_batch, r_event;
    dds_entity_t ws;
    uint64_t refused; /* batch chunks whose array lengths disagree (shoal_dds_arrays_check) */
    uint8_t *keep;    /* with ids: a chunk's states the ids keep (SHOAL_DDS_CHUNK_MAX) */
};

void shoal_dds_sub_def_default(shoal_dds_sub_def *def) {
    memset(def, 0, sizeof *def);
    def->events = 1;
}

static int cmp_u32(const void *a, const void *b) {
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

shoal_status shoal_dds_sub_create(shoal_dds_ctx *ctx, const shoal_dds_sub_def *def,
                                  shoal_dds_sub **out, shoal_error *err) {
    shoal_status st;
    if (!ctx || !def || !out)
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL argument");
    shoal_dds_sub *s = calloc(1, sizeof *s);
    if (!s) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS subscriber");
    s->ctx = ctx;
    if (def->fleet) {
        if ((st = shoal_dds_fleet_check(def->fleet, "subscriber fleet", err))) goto fail_alloc;
        shoal_dds_copy_str(s->fleet, sizeof s->fleet, def->fleet);
        s->by_fleet = 1;
    }
    if (def->ids && def->nids) {
        s->ids = malloc(def->nids * sizeof *s->ids);
        if (!s->ids) {
            st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS subscriber ids");
            goto fail_alloc;
        }
        s->keep = malloc(SHOAL_DDS_CHUNK_MAX);
        if (!s->keep) {
            st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS subscriber ids");
            goto fail_alloc;
        }
        memcpy(s->ids, def->ids, def->nids * sizeof *s->ids);
        qsort(s->ids, def->nids, sizeof *s->ids, cmp_u32);
        s->nids = def->nids;
    }
    s->ws = dds_create_waitset(ctx->participant);
    if (s->ws < 0) {
        st = shoal_dds_fail(err, "dds_create_waitset", s->ws);
        goto fail_alloc;
    }
    dds_qos_t *q = shoal_dds_qos_state_reader(def->reliable, 0);
    s->r_state = dds_create_reader(ctx->subscriber, ctx->t_state, q, NULL);
    dds_delete_qos(q);
    q = shoal_dds_qos_state_reader(def->reliable, 1);
    s->r_batch = dds_create_reader(ctx->subscriber, ctx->t_batch, q, NULL);
    dds_delete_qos(q);
    if (s->r_state < 0 || s->r_batch < 0) {
        st = shoal_dds_fail(err, "dds_create_reader (state)",
                            s->r_state < 0 ? s->r_state : s->r_batch);
        goto fail_readers;
    }
    if (def->events) {
        dds_qos_t *qe = shoal_dds_qos_event_reader();
        s->r_event = dds_create_reader(ctx->subscriber, ctx->t_event, qe, NULL);
        dds_delete_qos(qe);
        if (s->r_event < 0) {
            st = shoal_dds_fail(err, "dds_create_reader (event)", s->r_event);
            goto fail_readers;
        }
    }
    dds_entity_t rs[3] = {s->r_state, s->r_batch, s->r_event};
    for (int k = 0; k < 3; k++) {
        if (rs[k] <= 0) continue;
        /* A read condition triggers while samples are there, not only when new ones arrive:
         * what a capped poll leaves behind wakes the next poll at once. */
        dds_entity_t cond = dds_create_readcondition(rs[k], DDS_ANY_STATE);
        dds_return_t rc = cond < 0 ? cond : dds_waitset_attach(s->ws, cond, rs[k]);
        if (rc < 0) {
            st = shoal_dds_fail(err, "dds_waitset_attach", rc);
            goto fail_readers;
        }
    }
    *out = s;
    return SHOAL_OK;

fail_readers:
    if (s->r_event > 0) dds_delete(s->r_event);
    if (s->r_batch > 0) dds_delete(s->r_batch);
    if (s->r_state > 0) dds_delete(s->r_state);
    dds_delete(s->ws);
fail_alloc:
    free(s->keep);
    free(s->ids);
    free(s);
    return st;
}

void shoal_dds_sub_destroy(shoal_dds_sub *sub) {
    if (!sub) return;
    dds_delete(sub->ws);
    if (sub->r_event > 0) dds_delete(sub->r_event);
    dds_delete(sub->r_batch);
    dds_delete(sub->r_state);
    free(sub->keep);
    free(sub->ids);
    free(sub);
}

static int wanted_fleet(const shoal_dds_sub *s, const char *fleet) {
    return !s->by_fleet || !strncmp(fleet, s->fleet, SHOAL_DDS_FLEET_MAX);
}

static int wanted(const shoal_dds_sub *s, const char *fleet, uint32_t id) {
    return wanted_fleet(s, fleet) &&
           (!s->ids || bsearch(&id, s->ids, s->nids, sizeof id, cmp_u32) != NULL);
}

shoal_status shoal_dds_sub_poll(shoal_dds_sub *sub, double timeout_s, shoal_dds_state_fn on_state,
                                shoal_dds_event_fn on_event, void *user, size_t *nstates,
                                size_t *nevents, shoal_error *err) {
    return shoal_dds_sub_poll_chunks(sub, timeout_s, on_state, NULL, on_event, user, nstates,
                                     nevents, err);
}

shoal_status shoal_dds_sub_poll_chunks(shoal_dds_sub *sub, double timeout_s,
                                       shoal_dds_state_fn on_state, shoal_dds_chunk_fn on_chunk,
                                       shoal_dds_event_fn on_event, void *user, size_t *nstates,
                                       size_t *nevents, shoal_error *err) {
    size_t ns = 0, ne = 0;
    if (nstates) *nstates = 0;
    if (nevents) *nevents = 0;
    dds_duration_t to = timeout_s > 0 ? (dds_duration_t)(timeout_s * 1e9) : 0;
    dds_return_t rc = dds_waitset_wait(sub->ws, NULL, 0, to);
    if (rc < 0) return shoal_dds_fail(err, "dds_waitset_wait", rc);

    void *ptrs[TAKE_STATES];
    dds_sample_info_t info[TAKE_STATES];
    shoal_dds_state st;
    for (int round = 0; round < MAX_ROUNDS; round++) {
        ptrs[0] = NULL; /* loan */
        dds_return_t n = dds_take(sub->r_state, ptrs, info, TAKE_STATES, TAKE_STATES);
        if (n < 0) return shoal_dds_fail(err, "dds_take (state)", n);
        if (n == 0) break;
        for (dds_return_t i = 0; i < n; i++) {
            if (!info[i].valid_data) continue;
            const shoal_msg_dds__VehicleState_ *m = ptrs[i];
            if (!wanted(sub, m->fleet, m->id)) continue;
            shoal_dds_state_from_msg(m, &st);
            ns++;
            if (on_state) on_state(user, &st);
        }
        dds_return_loan(sub->r_state, ptrs, n);
        if (n < TAKE_STATES) break;
    }
    for (int round = 0; round < MAX_ROUNDS; round++) {
        ptrs[0] = NULL;
        dds_return_t n = dds_take(sub->r_batch, ptrs, info, TAKE_BATCHES, TAKE_BATCHES);
        if (n < 0) return shoal_dds_fail(err, "dds_take (state_arrays)", n);
        if (n == 0) break;
        for (dds_return_t i = 0; i < n; i++) {
            if (!info[i].valid_data) continue;
            const shoal_msg_dds__VehicleStateArrays_ *b = ptrs[i];
            if (!wanted_fleet(sub, b->fleet)) continue;
            const long len = shoal_dds_arrays_check(b);
            if (len < 0) { /* a peer's malformed chunk: none of its states is read */
                sub->refused++;
                continue;
            }
            const size_t m = (size_t)len;
            shoal_dds_chunk c;
            shoal_dds_arrays_chunk(b, m, &c);
            size_t kept = m;
            if (sub->ids) {
                kept = 0;
                for (size_t k = 0; k < m; k++) {
                    sub->keep[k] = (uint8_t)(bsearch(&c.id[k], sub->ids, sub->nids,
                                                     sizeof *sub->ids, cmp_u32) != NULL);
                    kept += sub->keep[k];
                }
                c.keep = sub->keep;
            }
            ns += kept;
            if (on_chunk) { /* the chunk whole, read in place */
                if (kept) on_chunk(user, &c);
                continue;
            }
            for (size_t k = 0; k < m; k++) {
                if (c.keep && !c.keep[k]) continue;
                shoal_dds_chunk_state(&c, k, &st);
                if (on_state) on_state(user, &st);
            }
        }
        dds_return_loan(sub->r_batch, ptrs, n);
        if (n < TAKE_BATCHES) break;
    }
    if (sub->r_event > 0) {
        shoal_dds_event ev;
        for (int round = 0; round < MAX_ROUNDS; round++) {
            ptrs[0] = NULL;
            dds_return_t n = dds_take(sub->r_event, ptrs, info, TAKE_EVENTS, TAKE_EVENTS);
            if (n < 0) return shoal_dds_fail(err, "dds_take (event)", n);
            if (n == 0) break;
            for (dds_return_t i = 0; i < n; i++) {
                if (!info[i].valid_data) continue;
                if (!wanted_fleet(sub, ((const shoal_msg_dds__FleetEvent_ *)ptrs[i])->fleet))
                    continue;
                shoal_dds_event_from_msg(ptrs[i], &ev);
                ne++;
                if (on_event) on_event(user, &ev);
            }
            dds_return_loan(sub->r_event, ptrs, n);
            if (n < TAKE_EVENTS) break;
        }
    }
    if (nstates) *nstates = ns;
    if (nevents) *nevents = ne;
    return SHOAL_OK;
}

uint64_t shoal_dds_sub_refused(const shoal_dds_sub *sub) { return sub->refused; }

int shoal_dds_sub_matched(shoal_dds_sub *sub) {
    dds_subscription_matched_status_t a, b;
    int n = 0;
    if (dds_get_subscription_matched_status(sub->r_state, &a) >= 0) n += (int)a.current_count;
    if (dds_get_subscription_matched_status(sub->r_batch, &b) >= 0) n += (int)b.current_count;
    return n;
}

shoal_status shoal_dds_sub_fleets(shoal_dds_sub *sub, char (*names)[SHOAL_DDS_FLEET_MAX],
                                  size_t max, size_t *n, shoal_error *err) {
    *n = 0;
    shoal_status st = shoal_dds_matched_fleets(sub->r_state, 1, names, max, n, err);
    if (!st) st = shoal_dds_matched_fleets(sub->r_batch, 1, names, max, n, err);
    return st;
}
