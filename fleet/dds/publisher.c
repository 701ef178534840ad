/* publisher.c — the state and event publisher: the stepper hands in snapshots, a background
 * thread writes them. Three snapshot buffers rotate by pointer swaps under a mutex:
 *   fill     the caller's, between shoal_dds_pub_begin() and shoal_dds_pub_commit();
 *   pending  the newest committed snapshot, not yet taken by the thread;
 *   working  the thread's, while it writes to DDS.
 * commit swaps fill <-> pending, the thread swaps pending <-> working. The mutex guards the
 * three pointers, the begin flag, the event queue and the counters, and is never held for more
 * than a swap or a counter update: the thread does not hold it while it writes, and no copy runs
 * under it (shoal_dds_pub_offer() copies into the fill buffer outside it). So the stepper waits
 * at most for a pointer swap, never for the network or for a copy.
 */
#define _GNU_SOURCE /* SCHED_BATCH */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds_internal.h"

#define EVENT_BATCH 64 /* events the thread takes from the queue per round */

struct shoal_dds_pub {
    shoal_dds_ctx *ctx;
    shoal_dds_pub_def def; /* def.fleet points to fleet below */
    char fleet[SHOAL_DDS_FLEET_MAX];
    dds_entity_t w_state; /* keyed mode */
    dds_entity_t w_batch; /* batch mode */
    dds_entity_t w_event;

    pthread_t thread;
    int thread_started;
    pthread_mutex_t mu;
    pthread_cond_t cv_work; /* pending snapshot, queued events or stop */
    pthread_cond_t cv_idle; /* the thread finished a round */

    /* guarded by mu */
    shoal_dds_state *fill; /* the caller's while filling; a spare otherwise */
    int filling;           /* begin returned fill and commit has not taken it */
    size_t nfill;          /* states the open begin allowed */
    shoal_dds_state *pending;
    size_t npending;
    double tpending;
    int has_pending;
    int busy;
    int stop;
    atomic_int give_up;     /* set by destroy: the thread abandons the snapshot it is writing */
    shoal_dds_event *queue; /* ring of def.event_queue */
    size_t qhead, qcount;
    uint64_t event_seq;
    shoal_dds_pub_stats stats;

    /* the caller's (stepper's) side */
    double next_due_s;
    int has_due;

    /* the thread's side */
    shoal_dds_state *working;
    shoal_msg_dds__VehicleState_ msg; /* keyed */
    shoal_dds_arrays *arrays;         /* batch: one chunk of def.chunk states */
    shoal_dds_event evbuf[EVENT_BATCH];
    uint64_t snapshot_seq;
};

void shoal_dds_pub_def_default(shoal_dds_pub_def *def) {
    memset(def, 0, sizeof *def);
    def->rate_hz = 10.0;
    def->mode = SHOAL_DDS_MODE_KEYED;
    def->chunk = 4096;
    def->capacity = 1024;
    def->reliable = 1;
    def->source = 0;
    def->fleet = SHOAL_DDS_FLEET_DEFAULT;
    def->event_queue = 1024;
    def->event_history = 1024;
}

static void deadline_after(struct timespec *ts, double s) {
    clock_gettime(CLOCK_MONOTONIC, ts);
    if (!(s > 0)) s = 0;
    if (s > 1e6) s = 1e6;
    double whole = floor(s);
    ts->tv_sec += (time_t)whole;
    ts->tv_nsec += (long)((s - whole) * 1e9);
    if (ts->tv_nsec >= 1000000000L) {
        ts->tv_sec++;
        ts->tv_nsec -= 1000000000L;
    }
}

/* Write one snapshot; returns the samples written and counts failures in *errors. */
static uint64_t write_snapshot(shoal_dds_pub *p, size_t n, double t_s, uint64_t *errors) {
    uint64_t written = 0;
    uint32_t fleet = (uint32_t)n;
    if (p->def.mode == SHOAL_DDS_MODE_KEYED) {
        for (size_t i = 0; i < n && !atomic_load_explicit(&p->give_up, memory_order_relaxed); i++) {
            shoal_dds_state_to_msg(&p->working[i], fleet, p->fleet, &p->msg);
            if (dds_write(p->w_state, &p->msg) < 0)
                (*errors)++;
            else
                written++;
        }
        return written;
    }
    size_t chunk = p->def.chunk, nchunks = (n + chunk - 1) / chunk;
    p->snapshot_seq++;
    for (size_t c = 0; c < nchunks && !atomic_load_explicit(&p->give_up, memory_order_relaxed);
         c++) {
        size_t lo = c * chunk, m = n - lo < chunk ? n - lo : chunk;
        shoal_msg_dds__VehicleStateArrays_ b;
        memset(&b, 0, sizeof b);
        memcpy(b.fleet, p->fleet, sizeof b.fleet);
        b.source = p->def.source;
        b.chunk = (uint32_t)c;
        b.chunks = (uint32_t)nchunks;
        b.snapshot = p->snapshot_seq;
        b.fleet_size = fleet;
        b.time_s = t_s;
        shoal_dds_arrays_pack(p->arrays, &p->working[lo], m, &b);
        if (dds_write(p->w_batch, &b) < 0)
            (*errors)++;
        else
            written++;
    }
    return written;
}

static void *pub_thread(void *arg) {
    shoal_dds_pub *p = arg;
#ifdef SCHED_BATCH
    /* A batch thread never preempts the thread that wakes it: a commit returns at once instead
     * of after the writer's time slice when the stepper's threads hold every core (measured in
     * bench/dds_fleet_bench.c: 1.6 ms -> 0.04-0.4 ms per commit at 2 threads on 2 cores). */
    struct sched_param sp = {0};
    (void)pthread_setschedparam(pthread_self(), SCHED_BATCH, &sp);
#endif
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->stop && !p->has_pending && p->qcount == 0)
            pthread_cond_wait(&p->cv_work, &p->mu);
        if (p->stop && !p->has_pending && p->qcount == 0) break;
        size_t ne = p->qcount < EVENT_BATCH ? p->qcount : EVENT_BATCH;
        for (size_t k = 0; k < ne; k++) p->evbuf[k] = p->queue[(p->qhead + k) % p->def.event_queue];
        p->qhead = (p->qhead + ne) % p->def.event_queue;
        p->qcount -= ne;
        int have = p->has_pending;
        size_t n = p->npending;
        double t = p->tpending;
        if (have) {
            shoal_dds_state *swap = p->working;
            p->working = p->pending;
            p->pending = swap;
            p->has_pending = 0;
        }
        p->busy = 1;
        pthread_mutex_unlock(&p->mu);

        uint64_t ev_ok = 0, ev_bad = 0, samples = 0, errors = 0;
        struct timespec c0, c1;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
        for (size_t k = 0; k < ne; k++) {
            shoal_msg_dds__FleetEvent_ m;
            shoal_dds_event_to_msg(&p->evbuf[k], &m);
            if (dds_write(p->w_event, &m) < 0)
                ev_bad++;
            else
                ev_ok++;
        }
        if (have) samples = write_snapshot(p, n, t, &errors);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);

        pthread_mutex_lock(&p->mu);
        p->stats.write_cpu_s += (double)(c1.tv_sec - c0.tv_sec) +
                                1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
        p->stats.events += ev_ok;
        p->stats.events_dropped += ev_bad;
        p->stats.samples += samples;
        p->stats.write_errors += errors;
        if (have) p->stats.published++;
        p->busy = 0;
        pthread_cond_broadcast(&p->cv_idle);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

shoal_status shoal_dds_pub_create(shoal_dds_ctx *ctx, const shoal_dds_pub_def *def,
                                  shoal_dds_pub **out, shoal_error *err) {
    shoal_status st;
    if (!ctx || !def || !out)
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL argument");
    if (!(def->rate_hz >= 0) || !isfinite(def->rate_hz))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "publisher rate_hz must be finite and >= 0 (got %g)", def->rate_hz);
    if (def->mode != SHOAL_DDS_MODE_KEYED && def->mode != SHOAL_DDS_MODE_BATCH)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "publisher mode must be keyed or batch (got %d)", (int)def->mode);
    if (def->mode == SHOAL_DDS_MODE_BATCH && (def->chunk < 1 || def->chunk > SHOAL_DDS_CHUNK_MAX))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "publisher chunk must be in [1, %u] states (got %zu)",
                               SHOAL_DDS_CHUNK_MAX, def->chunk);
    if (def->capacity < 1 || def->capacity > UINT32_MAX)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "publisher capacity must be in [1, 2^32-1] vehicles (got %zu)",
                               def->capacity);
    if (!(def->block_s >= 0) || def->block_s > 1e6)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "publisher block_s must be in [0, 1e6] s (got %g)", def->block_s);
    if (def->event_queue < 1 || def->event_history < 1 || def->event_history > INT32_MAX)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "publisher event_queue and event_history must be >= 1 (got %zu, "
                               "%zu)",
                               def->event_queue, def->event_history);
    shoal_status fst = shoal_dds_fleet_check(def->fleet, "publisher fleet", err);
    if (fst) return fst;

    shoal_dds_pub *p = calloc(1, sizeof *p);
    if (!p) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS publisher");
    p->ctx = ctx;
    p->def = *def;
    shoal_dds_copy_str(p->fleet, sizeof p->fleet, def->fleet); /* checked: it fits */
    p->def.fleet = p->fleet;
    atomic_init(&p->give_up, 0);
    p->fill = calloc(def->capacity, sizeof *p->fill);
    p->pending = calloc(def->capacity, sizeof *p->pending);
    p->working = calloc(def->capacity, sizeof *p->working);
    if (def->mode == SHOAL_DDS_MODE_BATCH) p->arrays = shoal_dds_arrays_create(def->chunk);
    p->queue = calloc(def->event_queue, sizeof *p->queue);
    if (!p->fill || !p->pending || !p->working ||
        (def->mode == SHOAL_DDS_MODE_BATCH && !p->arrays) || !p->queue) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                             "DDS publisher buffers for %zu vehicles", def->capacity);
        goto fail_alloc;
    }

    dds_qos_t *qs = shoal_dds_qos_state_writer(def->reliable, def->keep_all, def->block_s);
    shoal_dds_qos_fleet(qs, p->fleet); /* a monitor lists the fleets from discovery */
    if (def->mode == SHOAL_DDS_MODE_KEYED)
        p->w_state = dds_create_writer(ctx->publisher, ctx->t_state, qs, NULL);
    else
        p->w_batch = dds_create_writer(ctx->publisher, ctx->t_batch, qs, NULL);
    dds_delete_qos(qs);
    dds_entity_t w = def->mode == SHOAL_DDS_MODE_KEYED ? p->w_state : p->w_batch;
    if (w < 0) {
        st = shoal_dds_fail(err, "dds_create_writer (state)", w);
        goto fail_alloc;
    }
    dds_qos_t *qe = shoal_dds_qos_event_writer(def->event_history);
    p->w_event = dds_create_writer(ctx->publisher, ctx->t_event, qe, NULL);
    dds_delete_qos(qe);
    if (p->w_event < 0) {
        st = shoal_dds_fail(err, "dds_create_writer (event)", p->w_event);
        goto fail_state_writer;
    }

    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    if (pthread_mutex_init(&p->mu, NULL) != 0) {
        pthread_condattr_destroy(&ca);
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS publisher mutex");
        goto fail_event_writer;
    }
    if (pthread_cond_init(&p->cv_work, &ca) != 0) {
        pthread_condattr_destroy(&ca);
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS publisher condition");
        goto fail_mutex;
    }
    if (pthread_cond_init(&p->cv_idle, &ca) != 0) {
        pthread_condattr_destroy(&ca);
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS publisher condition");
        goto fail_cv_work;
    }
    pthread_condattr_destroy(&ca);
    if (pthread_create(&p->thread, NULL, pub_thread, p) != 0) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS publisher thread");
        goto fail_cv_idle;
    }
    p->thread_started = 1;
    *out = p;
    return SHOAL_OK;

fail_cv_idle:
    pthread_cond_destroy(&p->cv_idle);
fail_cv_work:
    pthread_cond_destroy(&p->cv_work);
fail_mutex:
    pthread_mutex_destroy(&p->mu);
fail_event_writer:
    dds_delete(p->w_event);
fail_state_writer:
    dds_delete(w);
fail_alloc:
    free(p->queue);
    shoal_dds_arrays_destroy(p->arrays);
    free(p->working);
    free(p->pending);
    free(p->fill);
    free(p);
    return st;
}

void shoal_dds_pub_destroy(shoal_dds_pub *pub) {
    if (!pub) return;
    (void)shoal_dds_pub_flush(pub, 2.0, NULL);
    atomic_store(&pub->give_up, 1);
    pthread_mutex_lock(&pub->mu);
    pub->stop = 1;
    pub->has_pending = 0; /* what the flush could not write in time is given up */
    pub->qcount = 0;
    pthread_cond_broadcast(&pub->cv_work);
    pthread_mutex_unlock(&pub->mu);
    if (pub->thread_started) pthread_join(pub->thread, NULL);
    /* Let reliable readers receive the last events before the writers go. */
    dds_wait_for_acks(pub->w_event, DDS_MSECS(500));
    dds_delete(pub->w_event);
    dds_delete(pub->def.mode == SHOAL_DDS_MODE_KEYED ? pub->w_state : pub->w_batch);
    pthread_cond_destroy(&pub->cv_idle);
    pthread_cond_destroy(&pub->cv_work);
    pthread_mutex_destroy(&pub->mu);
    free(pub->queue);
    shoal_dds_arrays_destroy(pub->arrays);
    free(pub->working);
    free(pub->pending);
    free(pub->fill);
    free(pub);
}

static int matched_readers(const shoal_dds_pub *pub) {
    dds_publication_matched_status_t s;
    dds_entity_t w = pub->def.mode == SHOAL_DDS_MODE_KEYED ? pub->w_state : pub->w_batch;
    if (dds_get_publication_matched_status(w, &s) < 0) return 0;
    return (int)s.current_count;
}

int shoal_dds_pub_due(const shoal_dds_pub *pub, double time_s) {
    const int on_time = !pub->has_due || pub->def.rate_hz == 0 || time_s >= pub->next_due_s;
    return on_time && (!pub->def.only_when_read || matched_readers(pub) > 0);
}

/* Hand the fill buffer to the caller for n states; on failure nothing changes. */
static shoal_status begin_fill(shoal_dds_pub *pub, size_t n, shoal_dds_state **out,
                               shoal_error *err) {
    *out = NULL;
    if (n > pub->def.capacity)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "snapshot of %zu vehicles exceeds the publisher's capacity %zu", n,
                               pub->def.capacity);
    pthread_mutex_lock(&pub->mu);
    int open = pub->filling;
    size_t begun = pub->nfill;
    if (!open) {
        pub->filling = 1;
        pub->nfill = n;
        *out = pub->fill;
    }
    pthread_mutex_unlock(&pub->mu);
    if (open)
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "snapshot of %zu vehicles begun while one begun for %zu is not "
                               "committed",
                               n, begun);
    return SHOAL_OK;
}

shoal_dds_state *shoal_dds_pub_begin(shoal_dds_pub *pub, size_t n, shoal_error *err) {
    if (!pub) {
        shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL publisher");
        return NULL;
    }
    shoal_dds_state *buf;
    (void)begin_fill(pub, n, &buf, err);
    return buf;
}

shoal_status shoal_dds_pub_commit(shoal_dds_pub *pub, size_t n, double time_s, shoal_error *err) {
    if (!pub) return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL publisher");
    pthread_mutex_lock(&pub->mu);
    if (!pub->filling || n > pub->nfill) {
        int open = pub->filling;
        size_t begun = pub->nfill;
        pthread_mutex_unlock(&pub->mu);
        if (!open)
            return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                                   "commit of %zu vehicles without shoal_dds_pub_begin", n);
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "commit of %zu vehicles into a snapshot begun for %zu", n, begun);
    }
    /* O(1): the filled buffer becomes the pending snapshot, the old pending one (never taken by
     * the thread, hence replaced) the next fill buffer. */
    shoal_dds_state *swap = pub->pending;
    pub->pending = pub->fill;
    pub->fill = swap;
    pub->filling = 0;
    if (pub->has_pending) pub->stats.replaced++;
    pub->npending = n;
    pub->tpending = time_s;
    pub->has_pending = 1;
    pub->stats.offered++;
    pthread_mutex_unlock(&pub->mu);
    /* after the unlock: the woken thread does not then wait for the mutex the caller holds */
    pthread_cond_signal(&pub->cv_work);
    /* Next due time on the grid k / rate, so the output rate does not drift with the step. */
    if (pub->def.rate_hz > 0 && isfinite(time_s)) {
        double k = floor(time_s * pub->def.rate_hz + 1e-9) + 1.0;
        pub->next_due_s = k / pub->def.rate_hz;
        pub->has_due = 1;
    }
    return SHOAL_OK;
}

shoal_status shoal_dds_pub_offer(shoal_dds_pub *pub, const shoal_dds_state *states, size_t n,
                                 double time_s, shoal_error *err) {
    if (!pub) return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL publisher");
    if (n > 0 && !states) return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL states");
    shoal_dds_state *buf;
    shoal_status st = begin_fill(pub, n, &buf, err);
    if (st) return st;
    if (n > 0) memcpy(buf, states, n * sizeof *states);
    return shoal_dds_pub_commit(pub, n, time_s, err);
}

shoal_status shoal_dds_pub_event(shoal_dds_pub *pub, const shoal_dds_event *ev, shoal_error *err) {
    shoal_status st = SHOAL_OK;
    pthread_mutex_lock(&pub->mu);
    if (pub->qcount == pub->def.event_queue) {
        pub->stats.events_dropped++;
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                             "event queue full (%zu events): event dropped", pub->def.event_queue);
    } else {
        shoal_dds_event *slot = &pub->queue[(pub->qhead + pub->qcount) % pub->def.event_queue];
        *slot = *ev;
        slot->text[SHOAL_DDS_TEXT_MAX - 1] = '\0';
        memcpy(slot->fleet, pub->fleet, sizeof slot->fleet);
        slot->source = pub->def.source;
        slot->seq = ++pub->event_seq;
        pub->qcount++;
        pthread_cond_signal(&pub->cv_work);
    }
    pthread_mutex_unlock(&pub->mu);
    return st;
}

shoal_status shoal_dds_pub_flush(shoal_dds_pub *pub, double timeout_s, shoal_error *err) {
    struct timespec dl;
    deadline_after(&dl, timeout_s);
    int rc = 0;
    pthread_mutex_lock(&pub->mu);
    while ((pub->has_pending || pub->qcount || pub->busy) && rc != ETIMEDOUT)
        rc = pthread_cond_timedwait(&pub->cv_idle, &pub->mu, &dl);
    int left = pub->has_pending || pub->qcount || pub->busy;
    pthread_mutex_unlock(&pub->mu);
    if (left)
        return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                               "DDS publisher did not finish writing within %g s", timeout_s);
    return SHOAL_OK;
}

void shoal_dds_pub_stats_get(shoal_dds_pub *pub, shoal_dds_pub_stats *out) {
    pthread_mutex_lock(&pub->mu);
    *out = pub->stats;
    pthread_mutex_unlock(&pub->mu);
}

int shoal_dds_pub_matched(shoal_dds_pub *pub) { return matched_readers(pub); }

shoal_status shoal_dds_pub_wait_acks(shoal_dds_pub *pub, double timeout_s, shoal_error *err) {
    dds_entity_t w = pub->def.mode == SHOAL_DDS_MODE_KEYED ? pub->w_state : pub->w_batch;
    const double s = timeout_s > 0 ? (timeout_s < 1e6 ? timeout_s : 1e6) : 0.0;
    const dds_return_t rc = dds_wait_for_acks(w, (dds_duration_t)(s * 1e9));
    if (rc == DDS_RETCODE_TIMEOUT)
        return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                               "DDS: the state readers did not acknowledge the states written "
                               "within %g s",
                               timeout_s);
    return rc < 0 ? shoal_dds_fail(err, "dds_wait_for_acks (state)", rc) : SHOAL_OK;
}
