/* comms.c — the acoustic broadcast model.
 *
 * Every vehicle broadcasts its own navigation state every T s (vehicle i first at i·T/n, so the
 * team shares the channel in turn, then every T). A message sent at t from p_s reaches a
 * receiver at p_r (positions at the send time) when
 *   |p_r − p_s| ≤ R,   arriving at  t + |p_r − p_s| / c   (c: the speed of sound, 1500 m/s),
 * unless the draw u ~ U[0, 1) of that (message, receiver) pair is below the loss probability.
 * The draw is counter-based: splitmix64 over (seed, sender, receiver, send time), so a run is
 * reproducible from its seed, and each delivery's fate is its own — it does not depend on which
 * other deliveries were simulated or in what order. A shard (scenarios/shard.c) simulates the
 * deliveries to its own vehicles from replicas that may be stale for everyone else, and must
 * still lose exactly the messages the one-process run loses. (A shared stream drawn in
 * broadcast order, as before 2026-12-18, let a replica's stale range check shift every later
 * draw.) Only receivers that listen to the sender (shoal_scn_comms_subscribe)
 * are simulated: a broadcast to vehicles that would ignore it changes nothing they do.
 * Messages are handed over at the first tick at or after their arrival time.
 * An addressed message (shoal_scn_comms_send: a surface vehicle's USBL fix to one vehicle) takes
 * the same path, range and loss probability, with a draw of its own (channel tag 1) so its fate
 * is independent of the sender's broadcast to the same receiver in the same slot.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scn_internal.h"
#include "shoal_math.h"

typedef struct pending {
    double t_arrive;
    uint32_t receiver;
    shoal_scn_msg msg;
} pending;

struct shoal_scn_comms {
    shoal_scn_comms_def def;
    size_t n;
    double *next_s;      /* (n) next broadcast time of each vehicle */
    uint32_t *sub_first; /* (n + 1) receivers of sender s: subs[sub_first[s] .. [s+1]) */
    uint32_t *subs;
    size_t nsubs, capsubs;
    /* subscriptions are collected as (sender, receiver) pairs and indexed on first use */
    uint32_t *pair_s, *pair_r;
    size_t npairs, cappairs;
    int indexed;
    pending *q;
    size_t nq, capq;
    shoal_scn_comms_stats stats;
};

shoal_status shoal_scn_comms_create(const shoal_scn_comms_def *def, size_t n, shoal_scn_comms **out,
                                    shoal_error *err) {
    *out = NULL;
    if (!(def->period_s > 0) || !(def->sound_speed_m_s > 0) ||
        !(def->loss >= 0 && def->loss <= 1) || !(def->range_m >= 0))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "comms: period and sound speed must be > 0, range >= 0, loss in "
                               "[0, 1] (got %g s, %g m/s, %g m, %g)",
                               def->period_s, def->sound_speed_m_s, def->range_m, def->loss);
    shoal_scn_comms *c = calloc(1, sizeof *c);
    if (!c) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    c->def = *def;
    c->n = n;
    c->next_s = malloc((n ? n : 1) * sizeof *c->next_s);
    c->sub_first = calloc(n + 1, sizeof *c->sub_first);
    if (!c->next_s || !c->sub_first) {
        shoal_scn_comms_destroy(c);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    for (size_t i = 0; i < n; i++) c->next_s[i] = def->period_s * (double)i / (double)n;
    *out = c;
    return SHOAL_OK;
}

size_t shoal_scn_comms_bytes(const shoal_scn_comms *c) {
    if (!c) return 0;
    return sizeof *c + c->n * sizeof *c->next_s + (c->n + 1) * sizeof *c->sub_first +
           c->capsubs * sizeof *c->subs + 2 * c->cappairs * sizeof *c->pair_s +
           c->capq * sizeof *c->q;
}

void shoal_scn_comms_destroy(shoal_scn_comms *c) {
    if (!c) return;
    free(c->next_s);
    free(c->sub_first);
    free(c->subs);
    free(c->pair_s);
    free(c->pair_r);
    free(c->q);
    free(c);
}

shoal_status shoal_scn_comms_subscribe(shoal_scn_comms *c, uint32_t receiver, uint32_t sender,
                                       shoal_error *err) {
    if (receiver >= c->n || sender >= c->n || receiver == sender || c->indexed)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "comms: cannot subscribe %u to %u (of %zu vehicles)", receiver,
                               sender, c->n);
    if (c->npairs == c->cappairs) {
        size_t cap = c->cappairs ? 2 * c->cappairs : 16;
        uint32_t *s = realloc(c->pair_s, cap * sizeof *s);
        if (!s) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        c->pair_s = s;
        uint32_t *r = realloc(c->pair_r, cap * sizeof *r);
        if (!r) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        c->pair_r = r;
        c->cappairs = cap;
    }
    c->pair_s[c->npairs] = sender;
    c->pair_r[c->npairs] = receiver;
    c->npairs++;
    return SHOAL_OK;
}

/* Counting sort of the pairs by sender (stable: receivers keep their subscription order). */
static int build_index(shoal_scn_comms *c) {
    if (c->indexed) return 0;
    c->subs = malloc((c->npairs ? c->npairs : 1) * sizeof *c->subs);
    if (!c->subs) return -1;
    memset(c->sub_first, 0, (c->n + 1) * sizeof *c->sub_first);
    for (size_t i = 0; i < c->npairs; i++) c->sub_first[c->pair_s[i] + 1]++;
    for (size_t s = 0; s < c->n; s++) c->sub_first[s + 1] += c->sub_first[s];
    uint32_t *fill = calloc(c->n ? c->n : 1, sizeof *fill);
    if (!fill) return -1;
    for (size_t i = 0; i < c->npairs; i++) {
        const uint32_t s = c->pair_s[i];
        c->subs[c->sub_first[s] + fill[s]++] = c->pair_r[i];
    }
    free(fill);
    c->nsubs = c->npairs;
    c->indexed = 1;
    return 0;
}

int shoal_scn_comms_due(const shoal_scn_comms *c, uint32_t i, double t_s) {
    return i < c->n && t_s >= c->next_s[i];
}

/* The draw of (sender, receiver, send time) on channel tag: tag 0 is the broadcast's (the bits
 * of shoal_scn_comms_draw), tag 1 an addressed message's (shoal_scn_comms_send), one more
 * splitmix64 round keyed by the tag. */
static double comms_draw_tag(const shoal_scn_comms *c, uint32_t sender, uint32_t receiver,
                             double t_send_s, uint64_t tag) {
    uint64_t tb;
    memcpy(&tb, &t_send_s, sizeof tb);
    uint64_t k = c->def.seed;
    uint64_t h = shoal_splitmix64(&k);
    k = h ^ ((uint64_t)sender << 32 | receiver);
    h = shoal_splitmix64(&k);
    k = h ^ tb;
    if (tag) {
        h = shoal_splitmix64(&k);
        k = h ^ tag;
    }
    return shoal_scn_uniform(&k);
}

double shoal_scn_comms_draw(const shoal_scn_comms *c, uint32_t sender, uint32_t receiver,
                            double t_send_s) {
    return comms_draw_tag(c, sender, receiver, t_send_s, 0);
}

/* One (message, receiver) delivery: out of range at the send time, lost to its draw, or queued
 * to arrive at t + hold + d / c. */
static void comms_try(shoal_scn_comms *c, const shoal_scn_msg *m, uint32_t r, double hold_s,
                      uint64_t tag, const double *const pos[3]) {
    const uint32_t s = m->sender;
    c->stats.attempts++;
    /* the acoustic path is between the true positions (the message carries the sender's
     * estimate when it navigates) */
    const double dx = pos[0][r] - pos[0][s], dy = pos[1][r] - pos[1][s], dz = pos[2][r] - pos[2][s];
    const double d = sqrt(dx * dx + dy * dy + dz * dz);
    if (!(d <= c->def.range_m)) {
        c->stats.out_of_range++;
        return;
    }
    /* The pair's own draw, whatever the loss probability. */
    const double u = comms_draw_tag(c, s, r, m->t_send_s, tag);
    if (u < c->def.loss) {
        c->stats.lost++;
        return;
    }
    if (c->nq == c->capq) {
        size_t cap = c->capq ? 2 * c->capq : 64;
        pending *q = realloc(c->q, cap * sizeof *q);
        if (!q) {
            c->stats.lost++;
            return;
        }
        c->q = q;
        c->capq = cap;
    }
    c->q[c->nq].t_arrive = m->t_send_s + hold_s + d / c->def.sound_speed_m_s;
    c->q[c->nq].receiver = r;
    c->q[c->nq].msg = *m;
    c->nq++;
}

void shoal_scn_comms_broadcast(shoal_scn_comms *c, const shoal_scn_msg *m,
                               const double *const pos[3]) {
    const uint32_t s = m->sender;
    if (s >= c->n) return;
    /* The next slot: the schedule advances by whole periods past the send time. */
    while (c->next_s[s] <= m->t_send_s) c->next_s[s] += c->def.period_s;
    c->stats.broadcasts++;
    if (build_index(c)) return;
    for (uint32_t k = c->sub_first[s]; k < c->sub_first[s + 1]; k++)
        comms_try(c, m, c->subs[k], 0.0, 0, pos);
}

void shoal_scn_comms_send(shoal_scn_comms *c, const shoal_scn_msg *m, uint32_t receiver,
                          double hold_s, const double *const pos[3]) {
    if (m->sender >= c->n || receiver >= c->n || receiver == m->sender || !(hold_s >= 0.0))
        return;
    comms_try(c, m, receiver, hold_s, 1, pos);
}

void shoal_scn_comms_deliver(shoal_scn_comms *c, double t_s, shoal_scn_deliver_fn fn, void *user) {
    size_t keep = 0;
    for (size_t i = 0; i < c->nq; i++) {
        if (c->q[i].t_arrive <= t_s) {
            c->stats.delivered++;
            fn(user, c->q[i].receiver, &c->q[i].msg, c->q[i].t_arrive);
        } else {
            c->q[keep++] = c->q[i];
        }
    }
    c->nq = keep;
}

void shoal_scn_comms_get_stats(const shoal_scn_comms *c, shoal_scn_comms_stats *out) {
    *out = c->stats;
}

void shoal_scn_comms_each_pair(const shoal_scn_comms *c,
                               void (*fn)(void *user, uint32_t receiver, uint32_t sender),
                               void *user) {
    for (size_t i = 0; i < c->npairs; i++) fn(user, c->pair_r[i], c->pair_s[i]);
}

/* ---------------------------------------------------------------- checkpoint */

void shoal_scn_comms_save(const shoal_scn_comms *c, shoal_scn_bytes *b) {
    const uint64_t nq = c->nq;
    shoal_scn_bytes_put(b, &c->stats, sizeof c->stats);
    shoal_scn_bytes_put(b, c->next_s, c->n * sizeof *c->next_s);
    shoal_scn_bytes_put(b, &nq, sizeof nq);
    shoal_scn_bytes_put(b, c->q, c->nq * sizeof *c->q);
}

shoal_status shoal_scn_comms_restore(shoal_scn_comms *c, shoal_scn_bytes *b, double t_s,
                                     shoal_error *err) {
    shoal_scn_comms_stats stats;
    uint64_t nq = 0;
    double *next = malloc((c->n ? c->n : 1) * sizeof *next);
    if (!next) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    shoal_status st = SHOAL_OK;
    if (!shoal_scn_bytes_get(b, &stats, sizeof stats) ||
        !shoal_scn_bytes_get(b, next, c->n * sizeof *next) ||
        !shoal_scn_bytes_get(b, &nq, sizeof nq)) {
        st = shoal_error_set(err, SHOAL_ERR_PARSE, NULL, 0, 0, "comms: cut short");
        goto out;
    }
    /* Each vehicle's next broadcast is after its last one (at most t) by at most a period. */
    for (size_t i = 0; i < c->n; i++)
        if (!(next[i] >= 0.0 && next[i] <= t_s + c->def.period_s)) {
            st = shoal_error_set(err, SHOAL_ERR_PARSE, NULL, 0, 0,
                                 "comms: vehicle %zu's next broadcast at %g s (the run is at %g s, "
                                 "the period %g s)",
                                 i, next[i], t_s, c->def.period_s);
            goto out;
        }
    if (nq > (b->len - b->off) / sizeof *c->q) {
        st = shoal_error_set(err, SHOAL_ERR_PARSE, NULL, 0, 0,
                             "comms: %llu messages in flight, more than the file holds",
                             (unsigned long long)nq);
        goto out;
    }
    pending *q = malloc((nq ? nq : 1) * sizeof *q);
    if (!q) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto out;
    }
    shoal_scn_bytes_get(b, q, nq * sizeof *q);
    for (uint64_t k = 0; k < nq; k++)
        if (q[k].receiver >= c->n || q[k].msg.sender >= c->n ||
            !(q[k].msg.t_send_s >= 0.0 && q[k].msg.t_send_s <= t_s) ||
            !(q[k].t_arrive >= q[k].msg.t_send_s && isfinite(q[k].t_arrive)) ||
            q[k].msg.usbl > 1 ||
            (q[k].msg.usbl && !(isfinite(q[k].msg.usbl_m[0]) && isfinite(q[k].msg.usbl_m[1]) &&
                                q[k].msg.usbl_var_m2 >= 0.0 && isfinite(q[k].msg.usbl_var_m2)))) {
            st = shoal_error_set(err, SHOAL_ERR_PARSE, NULL, 0, 0,
                                 "comms: message %llu in flight: from %u to %u, sent %g s, "
                                 "arriving %g s (%zu vehicles, the run at %g s), or a bad USBL "
                                 "fix",
                                 (unsigned long long)k, q[k].msg.sender, q[k].receiver,
                                 q[k].msg.t_send_s, q[k].t_arrive, c->n, t_s);
            free(q);
            goto out;
        }
    free(c->q);
    c->q = q;
    c->nq = c->capq = nq;
    memcpy(c->next_s, next, c->n * sizeof *next);
    c->stats = stats;
out:
    free(next);
    return st;
}
