/* shard.c — `shoal run SCENARIO --shard K/N` : shard K of N owns a contiguous
 * slice of the lanes, [K·n/N, (K+1)·n/N), and keeps every other vehicle as a replica. Every tick,
 * once sense has read what the world told its own lanes at t (a freeze then travels with the
 * state at t), before anything else of the tick, it
 *   1. publishes its own lanes' states at t over DDS (keyed VehicleState, or VehicleStateArrays
 *      chunks for more than 1 024 lanes; reliable, KEEP_ALL, on
 *      its own domain and the partition "shoal_shard.FLEET" of its fleet's name, so the shards of
 *      two fleets on one domain never match), each with its replica record when a vehicle
 *      navigates or the water moves (with_records: the navigation record of
 *      shoal_fleet_get_nav_record, the current along body x), and waits until the publisher
 *      thread wrote them;
 *   2. waits, bounded by the timeout, for the state at t of every remote lane it needs, and
 *      writes it into the replica (position, attitude, ν, actuators, altitude, the navigation
 *      record, the current; a remote mission that ended ends here too). It needs the senders
 *      its own lanes listen to (the comms' subscriptions: a follower's leader, a search team's
 *      mates, the surface vehicles a ranging EKF vehicle hears) and, through every needed lane
 *      whose broadcasts depend on what it hears (shard_needs), that lane's senders as well.
 * The acoustic comms model then broadcasts from the replica as from any lane, so behaviours are
 * unchanged: a follower still steers only by what comms delivers. Lockstep: a shard never runs
 * ahead of a remote state it needs (it takes exactly the state at t); a shard whose lanes nobody
 * needs runs freely and the reliable KEEP_ALL reader buffers its states, as far as it holds
 * them (64 chunks in batch mode): then the writes block, up to the timeout, until the slow shard
 * takes them (flow control), and a shard leaves only once its last states are acknowledged
 * (shoal_scn_shard_finish). A missing state, a failed write or unacknowledged last states past
 * the timeout end the run with an error (SHOAL_ERR_IO), never a hang or a silent loss. A remote vehicle whose
 * mission ended is no longer waited for (it is parked); a shard whose own vehicles are all done
 * goes on while a remote vehicle it needs is active (shoal_scn_shard_remote_active: it logs
 * its parked vehicles as one process would), then publishes their parked states once more, for
 * the next tick, and leaves. A replica's events are its owner's to log (runlog.c).
 * Replicas of remote lanes get no behaviour here (their setpoints stay as they were): a needed
 * one follows its owner only through the states that arrive; one nobody here needs drifts and is
 * not worth reading. The fleet steps only the shard's own lanes (shoal_fleet_set_range) and the
 * world answers only for them, so N shards split the stepping N ways; a replica keeps whatever
 * state last arrived for it.
 * Each shard's summary.json is authoritative for its own lanes only.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../fleet/dds/shoal_dds.h"
#include "scn_internal.h"

/* A received state with its replica record copied out of the sample (shoal_dds_state.replica
 * points into DDS's buffer only during the callback). */
typedef struct shard_entry {
    shoal_dds_state st; /* st.replica: NULL */
    int has_rec;
    double rec[SHOAL_DDS_REPLICA_N];
} shard_entry;

typedef struct shard_queue {
    shard_entry *q; /* received, in order, not yet used */
    size_t n, cap;
} shard_queue;

/* The DDS side of a shard. Which shard it is, its own lanes and what it received are the
 * sim's (s->sharding, s->lane_first/lane_end): every stage reads them there. */
typedef struct scn_shard {
    size_t n; /* vehicles */
    double timeout_s;
    int readers; /* other shards that need some of this shard's lanes */
    shoal_dds_ctx *ctx;
    shoal_dds_pub *pub;
    shoal_dds_sub *sub;
    uint32_t *need; /* remote lanes needed, ascending */
    size_t nneed;
    uint8_t *needed; /* n: 1 if lane is in need */
    shard_queue *qs; /* n (only needed lanes used) */
    double *rec;     /* own lanes × SHOAL_DDS_REPLICA_N: the records the last publish sent */
    uint64_t received;
} scn_shard;

static double mono_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

size_t shoal_scn_shard_first(size_t n, unsigned k, unsigned nshards) {
    return (size_t)(((uint64_t)n * k) / nshards);
}

static unsigned owner(size_t n, unsigned nshards, size_t lane) {
    unsigned k = 0;
    while (k + 1 < nshards && lane >= shoal_scn_shard_first(n, k + 1, nshards)) k++;
    return k;
}

/* Who listens to whom is the comms' subscriptions (sim_create.c: a follower its leader, a search
 * team its mates, a ranging EKF vehicle the surface vehicles), indexed by receiver. */
typedef struct listen_index {
    uint32_t *first; /* n + 1: receiver r hears senders[first[r] .. first[r + 1]) */
    uint32_t *senders;
} listen_index;

static void count_pair(void *user, uint32_t recv, uint32_t send) {
    (void)send;
    ((listen_index *)user)->first[recv + 1]++;
}

typedef struct put_ctx {
    listen_index *L;
    uint32_t *fill; /* n: senders put so far per receiver */
} put_ctx;

static void put_pair(void *user, uint32_t recv, uint32_t send) {
    put_ctx *p = user;
    p->L->senders[p->L->first[recv] + p->fill[recv]++] = send;
}

/* A lane whose broadcasts depend on what it hears: an EKF vehicle fusing ranges or USBL fixes
 * (its estimate and covariance move with each it receives) or a searcher (a teammate's report ends its
 * mission, and its broadcast then says so). A replica of it is exact only if the shard also
 * simulates what it hears: its senders are needed too. A follower's receptions change its own
 * steering only, never what it broadcasts. */
static int hears_into_broadcast(const shoal_scn_sim *s, size_t lane) {
    const shoal_scn_group *G = &s->def->groups[s->veh[lane].group];
    return shoal_scn_nav_hears(s->def, s->veh[lane].group) || /* ranges, USBL fixes */
           G->mission.kind == SHOAL_SCN_SEARCH;
}

typedef struct need_ctx {
    size_t n;
    unsigned nshards, me;
    uint8_t *needed;  /* lanes I need */
    uint8_t *has_sub; /* per shard: it needs some remote lane */
    uint8_t *writers; /* per shard: I need a lane it owns */
    uint8_t *readers; /* per shard: it needs a lane I own */
} need_ctx;

/* Shard q needs lane l (a remote one): the bookkeeping of who reads and writes whom. */
static void on_need(need_ctx *c, unsigned q, size_t l) {
    const unsigned so = owner(c->n, c->nshards, l);
    c->has_sub[q] = 1;
    if (q == c->me) {
        c->needed[l] = 1;
        c->writers[so] = 1;
    }
    if (so == c->me) c->readers[q] = 1;
}

/* The remote lanes every shard q needs: the senders its own lanes hear, and, through every
 * needed lane whose broadcasts depend on what it hears (hears_into_broadcast), that lane's
 * senders, and so on (a breadth-first closure over the subscriptions). seen and queue: n each. */
static void shard_needs(const shoal_scn_sim *s, const listen_index *L, need_ctx *c, uint8_t *seen,
                        uint32_t *queue) {
    for (unsigned q = 0; q < c->nshards; q++) {
        const size_t f0 = shoal_scn_shard_first(c->n, q, c->nshards),
                     f1 = shoal_scn_shard_first(c->n, q + 1, c->nshards);
        size_t head = 0, tail = 0;
        for (size_t r = f0; r < f1; r++)
            for (uint32_t k = L->first[r]; k < L->first[r + 1]; k++) {
                const uint32_t l = L->senders[k];
                if (l >= f0 && l < f1) continue; /* its own: it simulates it exactly */
                if (!seen[l]) seen[l] = 1, queue[tail++] = l;
            }
        while (head < tail) {
            const uint32_t l = queue[head++];
            on_need(c, q, l);
            if (!hears_into_broadcast(s, l)) continue;
            for (uint32_t k = L->first[l]; k < L->first[l + 1]; k++) {
                const uint32_t m = L->senders[k];
                if (m >= f0 && m < f1) continue;
                if (!seen[m]) seen[m] = 1, queue[tail++] = m;
            }
        }
        for (size_t k = 0; k < tail; k++) seen[queue[k]] = 0;
    }
}

/* The receiver index of s's comms subscriptions (NOMEM on failure). */
static shoal_status listen_index_build(const shoal_scn_sim *s, listen_index *L) {
    L->first = calloc(s->n + 1, sizeof *L->first);
    if (!L->first) return SHOAL_ERR_NOMEM;
    shoal_scn_listen_each_pair(s, count_pair, L); /* with the USBL relay's */
    for (size_t r = 0; r < s->n; r++) L->first[r + 1] += L->first[r];
    L->senders = malloc((L->first[s->n] ? L->first[s->n] : 1) * sizeof *L->senders);
    uint32_t *fill = calloc(s->n ? s->n : 1, sizeof *fill);
    if (!L->senders || !fill) {
        free(fill);
        return SHOAL_ERR_NOMEM;
    }
    /* second pass: each pair into its receiver's slot, in subscription order */
    put_ctx pc = {L, fill};
    shoal_scn_listen_each_pair(s, put_pair, &pc);
    free(fill);
    return SHOAL_OK;
}

/* Do this run's states carry replica records? When some vehicle navigates (its estimate and
 * covariance are in its broadcasts, and what it fuses moves them) or the water moves (a
 * broadcast's speed through the water subtracts the current along body x, which the world
 * computes for a shard's own lanes only). Otherwise a replica needs nothing beyond the state,
 * and a large truth fleet's shards do not send 31 numbers a vehicle for nothing. Every shard of
 * a run reads the same scenario, so all agree. */
static int with_records(const shoal_scn_sim *s) {
    return shoal_fleet_nav_on(s->fleet) || s->def->current ||
           (s->world && shoal_world_current_of(s->world));
}

static void on_state(void *user, const shoal_dds_state *st) {
    scn_shard *S = user;
    if (st->id >= S->n || !S->needed[st->id]) return;
    shard_queue *Q = &S->qs[st->id];
    if (Q->n == Q->cap) {
        size_t cap = Q->cap ? 2 * Q->cap : 16;
        shard_entry *q = realloc(Q->q, cap * sizeof *q);
        if (!q) return; /* counted as missing: the wait times out */
        Q->q = q;
        Q->cap = cap;
    }
    shard_entry *e = &Q->q[Q->n++];
    e->st = *st;
    e->st.replica = NULL;
    e->has_rec = st->replica != NULL;
    if (e->has_rec) memcpy(e->rec, st->replica, sizeof e->rec);
    S->received++;
}

shoal_status shoal_scn_shard_open(shoal_scn_sim *s, unsigned k, unsigned nshards, unsigned domain,
                                  double timeout_s, shoal_error *err) {
    if (nshards < 1 || k >= nshards || nshards > s->n)
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "opts.shard_n K/N needs 0 <= K < N <= the %zu vehicles (got %u/%u)",
                               s->n, k, nshards);
    if (domain > SHOAL_DDS_DOMAIN_MAX)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "shard domain must be at most %u (got %u)", SHOAL_DDS_DOMAIN_MAX,
                               domain);
    if (s->def->output.dds && s->def->output.dds_domain == domain)
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "the shards' DDS domain %u is the scenario's output.dds domain: "
                               "give opts.shard_domain another one (got %u)",
                               domain, domain);
    scn_shard *S = calloc(1, sizeof *S);
    if (!S) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    S->n = s->n;
    S->timeout_s = timeout_s > 0 ? timeout_s : 30.0;
    shoal_status st = SHOAL_OK;
    need_ctx c = {s->n,
                  nshards,
                  k,
                  calloc(s->n, 1),
                  calloc(nshards, 1),
                  calloc(nshards, 1),
                  calloc(nshards, 1)};
    S->needed = c.needed;
    S->need = malloc(s->n * sizeof *S->need);
    S->qs = calloc(s->n, sizeof *S->qs);
    listen_index L = {NULL, NULL};
    uint8_t *seen = calloc(s->n, 1);
    uint32_t *bfs = malloc(s->n * sizeof *bfs);
    if (!c.needed || !c.has_sub || !c.writers || !c.readers || !S->need || !S->qs || !seen ||
        !bfs || listen_index_build(s, &L)) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto done;
    }
    /* The sim runs (the fleet steps, the world queries) only this shard's lanes: the others
     * are replicas whose state comes from their shards (the needed ones) or is never read. */
    if ((st = shoal_scn_sim_set_range(s, shoal_scn_shard_first(s->n, k, nshards),
                                      shoal_scn_shard_first(s->n, k + 1, nshards), err)))
        goto done;
    s->sharding.k = k;
    s->sharding.n = nshards;
    shard_needs(s, &L, &c, seen, bfs);
    S->rec = malloc((s->lane_end - s->lane_first) * SHOAL_DDS_REPLICA_N * sizeof *S->rec);
    if (!S->rec) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < s->n; i++)
        if (S->needed[i]) S->need[S->nneed++] = (uint32_t)i;
    shoal_dds_ctx_def cd;
    shoal_dds_ctx_def_default(&cd);
    char partition[sizeof "shoal_shard." + sizeof s->dds_fleet];
    snprintf(partition, sizeof partition, "shoal_shard.%s", s->dds_fleet);
    cd.domain_id = domain;
    cd.config_file = s->dds_config;
    cd.env_uri = getenv("CYCLONEDDS_URI");
    cd.partition = partition;
    if ((st = shoal_dds_ctx_create(&cd, &S->ctx, err))) goto done;
    shoal_dds_pub_def pd;
    shoal_dds_pub_def_default(&pd);
    pd.rate_hz = 0; /* every offer: one per tick */
    pd.capacity = s->lane_end - s->lane_first;
    /* A large shard sends its lanes as primitive-array chunks (bulk copies on the wire), a
     * small one keyed states; the subscriber reads either. */
    pd.mode = pd.capacity <= 1024 ? SHOAL_DDS_MODE_KEYED : SHOAL_DDS_MODE_BATCH;
    pd.reliable = 1;
    pd.keep_all = 1;
    /* Flow control: a write waits (up to the timeout) for a reader that is behind, so a shard
     * far ahead is held back instead of losing a state the slow one needs (a batch reader holds
     * at most 64 chunks, shoal_dds_qos_state_reader). */
    pd.block_s = S->timeout_s;
    pd.source = k;
    pd.fleet = s->dds_fleet;
    if ((st = shoal_dds_pub_create(S->ctx, &pd, &S->pub, err))) goto done;
    int want_readers = 0, want_writers = 0;
    if (S->nneed) {
        shoal_dds_sub_def sd;
        shoal_dds_sub_def_default(&sd);
        sd.ids = S->need;
        sd.nids = S->nneed;
        sd.fleet = s->dds_fleet;
        sd.reliable = 1;
        sd.events = 0;
        if ((st = shoal_dds_sub_create(S->ctx, &sd, &S->sub, err))) goto done;
        want_writers = 1; /* our own writer matches our reader */
    }
    for (unsigned j = 0; j < nshards; j++) {
        if (j != k && c.readers[j]) want_readers++;
        if (j != k && c.writers[j]) want_writers++;
    }
    S->readers = want_readers;
    if (S->sub) want_readers++;
    /* Discovery: every peer matched before the first state (the writer is volatile). */
    const double t0 = mono_now();
    while (shoal_dds_pub_matched(S->pub) < want_readers ||
           (S->sub && shoal_dds_sub_matched(S->sub) < want_writers)) {
        if (mono_now() - t0 > S->timeout_s) {
            st = shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                                 "shard %u/%u: the other shards did not appear on DDS domain %u "
                                 "within %g s (got %d of %d readers, %d of %d writers)",
                                 k, nshards, domain, S->timeout_s, shoal_dds_pub_matched(S->pub),
                                 want_readers, S->sub ? shoal_dds_sub_matched(S->sub) : 0,
                                 want_writers);
            goto done;
        }
        struct timespec ts = {0, 10000000L};
        nanosleep(&ts, NULL);
    }
done:
    free(L.first);
    free(L.senders);
    free(seen);
    free(bfs);
    free(c.has_sub);
    free(c.writers);
    free(c.readers);
    s->shard = S;
    if (st) {
        shoal_scn_shard_close(s);
        return st;
    }
    return SHOAL_OK;
}

/* A remote vehicle's mission ended in its shard: its replica here ends the same way, so the
 * messages comms sends from it are the ones the owner's vehicle sends (a parked one's `done`, a
 * finder's or a reported searcher's `found`; none from a frozen one). Its events are its owner's
 * to log. */
static void replica_end(shoal_scn_sim *s, size_t lane, const shoal_dds_state *in, double t) {
    scn_vehicle *V = &s->veh[lane];
    V->state = in->result == SCN_RES_COLLISION || in->result == SCN_RES_CONTAINED ||
                       in->result == SCN_RES_BATTERY
                   ? SCN_FROZEN
                   : SCN_DONE;
    V->result = in->result;
    V->found = in->result == SCN_RES_FOUND;
    V->reported = in->result == SCN_RES_REPORTED;
    V->collided = (in->health & SHOAL_DDS_HEALTH_COLLIDED) != 0;
    V->t_end_s = t;
    shoal_fleet_freeze(s->fleet, lane);
}

shoal_status shoal_scn_shard_publish(shoal_scn_sim *s, double t, shoal_error *err) {
    scn_shard *S = s->shard;
    if (!S || !S->readers) return SHOAL_OK; /* nobody elsewhere listens to these vehicles */
    const size_t first = s->lane_first, m = s->lane_end - first;
    shoal_dds_state *buf = shoal_dds_pub_begin(S->pub, m, err);
    if (!buf) return SHOAL_ERR_USAGE; /* cannot happen: capacity m, one begin at a time */
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    const int nav = shoal_fleet_nav_on(s->fleet), rec = with_records(s);
    const double *uc = shoal_fleet_current_body(s->fleet, 0);
    for (size_t i = first; i < first + m; i++) {
        shoal_scn_dds_state(s, &v, i, t, &buf[i - first]);
        if (!rec) continue;
        /* What a replica needs beyond the state: the navigation record, the current along body
         * x (its broadcast's speed through the water); read by the publisher thread before the
         * flush below returns, so S->rec stays as it is until then. */
        double *r = S->rec + (i - first) * SHOAL_DDS_REPLICA_N;
        _Static_assert(SHOAL_DDS_REPLICA_N == SHOAL_FLEET_NAV_REC + 1, "the replica record");
        if (nav)
            shoal_fleet_get_nav_record(s->fleet, i, r);
        else
            for (size_t k = 0; k < SHOAL_FLEET_NAV_REC; k++) r[k] = NAN;
        r[SHOAL_FLEET_NAV_REC] = uc[i];
        buf[i - first].replica = r;
    }
    shoal_dds_pub_stats before, after;
    shoal_dds_pub_stats_get(S->pub, &before);
    shoal_status st;
    if ((st = shoal_dds_pub_commit(S->pub, m, t, err))) return st;
    /* the thread's writes block up to the timeout each: a little longer, so a failed write is
     * reported as such rather than as a flush that ran out of time */
    if ((st = shoal_dds_pub_flush(S->pub, S->timeout_s + 1.0, err))) return st;
    shoal_dds_pub_stats_get(S->pub, &after);
    if (after.write_errors != before.write_errors)
        return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                               "shard %u/%u: writing its states at %.2f s failed (%llu DDS write "
                               "errors: another shard did not take them within %g s)",
                               s->sharding.k, s->sharding.n, t,
                               (unsigned long long)(after.write_errors - before.write_errors),
                               S->timeout_s);
    return SHOAL_OK;
}

shoal_status shoal_scn_shard_finish(shoal_scn_sim *s, shoal_error *err) {
    scn_shard *S = s->shard;
    if (!S || !S->readers) return SHOAL_OK;
    shoal_status st = shoal_dds_pub_wait_acks(S->pub, S->timeout_s, err);
    if (st)
        return shoal_error_set(err, st, NULL, 0, 0,
                               "shard %u/%u: its last states were not taken by the other shards "
                               "within %g s",
                               s->sharding.k, s->sharding.n, S->timeout_s);
    return SHOAL_OK;
}

shoal_status shoal_scn_shard_sync(shoal_scn_sim *s, double t, shoal_error *err) {
    scn_shard *S = s->shard;
    if (!S) return SHOAL_OK;
    shoal_status st;
    if ((st = shoal_scn_shard_publish(s, t, err))) return st;
    if (!S->sub) return SHOAL_OK;
    const double half = 0.5 * s->def->dt_s, w0 = mono_now();
    for (size_t r = 0; r < S->nneed; r++) {
        const uint32_t lane = S->need[r];
        shard_queue *Q = &S->qs[lane];
        /* Its mission ended (its owner said so): it is parked, its shard may be gone. */
        if (s->veh[lane].state != SCN_ACTIVE) {
            S->needed[lane] = 0;
            Q->n = 0;
            continue;
        }
        for (;;) {
            size_t drop = 0;
            while (drop < Q->n && Q->q[drop].st.time_s < t - half) drop++;
            if (drop) {
                memmove(Q->q, Q->q + drop, (Q->n - drop) * sizeof *Q->q);
                Q->n -= drop;
            }
            if (Q->n && Q->q[0].st.time_s <= t + half) break;
            if (Q->n) /* the owner is past t: a state was lost */
                return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                                       "shard %u/%u: vehicle %u's state at %.2f s never arrived "
                                       "(got %.2f s)",
                                       s->sharding.k, s->sharding.n, lane, t, Q->q[0].st.time_s);
            if (mono_now() - w0 > S->timeout_s)
                return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                                       "shard %u/%u: no state of vehicle %u at %.2f s within %g s "
                                       "(its shard stopped or is too slow)",
                                       s->sharding.k, s->sharding.n, lane, t, S->timeout_s);
            if ((st = shoal_dds_sub_poll(S->sub, 0.05, on_state, NULL, S, NULL, NULL, err)))
                return st;
        }
        const shard_entry *E = &Q->q[0];
        const shoal_dds_state *in = &E->st;
        if (!E->has_rec && with_records(s)) /* every shard of this build sends it */
            return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                                   "shard %u/%u: vehicle %u's state at %.2f s came without the "
                                   "replica record (navigation, current) its shard must send: "
                                   "is that shard an older shoal?",
                                   s->sharding.k, s->sharding.n, lane, t);
        double x[SHOAL_NSTATE];
        shoal_actuators act;
        shoal_fleet_get_lane(s->fleet, lane, x, &act);
        memcpy(x, in->pos_m, 3 * sizeof(double));
        memcpy(x + 3, in->quat, 4 * sizeof(double));
        memcpy(x + 7, in->nu, 6 * sizeof(double));
        act.delta_r_rad = in->fin_rad[0];
        act.delta_s_rad = in->fin_rad[1];
        act.n_rps = in->prop_rps;
        shoal_fleet_set_lane(s->fleet, lane, x, &act);
        s->alt[lane] = in->altitude_m >= 0 ? in->altitude_m : INFINITY;
        if (E->has_rec) {
            if (shoal_fleet_nav_on(s->fleet)) shoal_fleet_set_nav_record(s->fleet, lane, E->rec);
            shoal_fleet_current_body(s->fleet, 0)[lane] = E->rec[SHOAL_FLEET_NAV_REC];
        }
        s->sharding.applied++;
        /* Ended: it has a result (an aborting vehicle is published ABORTED while it still
         * surfaces, so the mission status alone would end it early). */
        if (in->result != SCN_RES_RUNNING && s->veh[lane].state == SCN_ACTIVE)
            replica_end(s, lane, in, t);
        memmove(Q->q, Q->q + 1, (Q->n - 1) * sizeof *Q->q);
        Q->n--;
    }
    s->sharding.waited_s += mono_now() - w0;
    /* Drain what else arrived so the reader's history stays short. */
    return shoal_dds_sub_poll(S->sub, 0.0, on_state, NULL, S, NULL, NULL, err);
}

int shoal_scn_shard_remote_active(const shoal_scn_sim *s) {
    const scn_shard *S = s->shard;
    if (!S) return 0;
    for (size_t r = 0; r < S->nneed; r++)
        if (s->veh[S->need[r]].state == SCN_ACTIVE) return 1;
    return 0;
}

void shoal_scn_shard_close(shoal_scn_sim *s) {
    scn_shard *S = s->shard;
    if (!S) return;
    shoal_dds_sub_destroy(S->sub);
    shoal_dds_pub_destroy(S->pub);
    shoal_dds_ctx_destroy(S->ctx);
    if (S->qs)
        for (size_t i = 0; i < s->n; i++) free(S->qs[i].q);
    free(S->qs);
    free(S->rec);
    free(S->need);
    free(S->needed);
    free(S);
    s->shard = NULL;
}
