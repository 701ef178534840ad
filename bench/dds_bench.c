/* dds_bench.c — DDS throughput and latency on loopback:
 * states per second delivered to a monitor in another process for N = 1 000, 10 000, 100 000
 * vehicles, keyed (one sample per vehicle) and batched (chunks of 4 096 states), with
 * offer-to-take latency percentiles and the stepper's cost of one shoal_dds_pub_offer().
 *
 *   dds_bench [NMAX]     (default 100000; the default run takes ~15 s)
 *
 * The subscriber is a child forked before any DDS entity exists; both use the embedded loopback
 * configuration on domain 170. Its reader is reliable KEEP_ALL (a logger). The writer is
 * reliable KEEP_ALL ("logger" rows: every state must arrive, the reader's pace throttles the
 * publisher thread) or KEEP_LAST 1 per instance ("latest" rows: a writer that outruns the
 * reader replaces unsent states, so "delivered" can be below "sent": the figure is what arrives).
 * One snapshot is written at a time (offer, then flush), so the rows measure delivery.
 * Latency: CLOCK_MONOTONIC (system-wide on Linux) at offer, stamped in time_s, against the
 * child's clock when it takes the sample.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fleet/dds/shoal_dds.h"
#include "bench_common.h"

#define DOMAIN 170
#define CHUNK 4096
#define LAT_MAX 4000000

typedef struct {
    uint32_t n, nsnap, tag;
    int mode; /* shoal_dds_mode; n == 0 ends the child */
} bench_req;

typedef struct {
    uint64_t received;
    double t_first, t_last;
    double p50, p90, p99, pmax; /* s */
} bench_rep;

/* ---- the child: a monitor that counts and times what arrives ---- */

typedef struct {
    uint32_t tag; /* the case number, carried in each state's health field */
    double *lat;
    size_t nlat;
    uint64_t received;
    double t_first, t_last;
} rx;

static void on_state(void *user, const shoal_dds_state *s) {
    rx *r = user;
    if (s->health != r->tag) return; /* a late state of an earlier case */
    double t = bench_now_s();
    if (!r->received) r->t_first = t;
    r->t_last = t;
    r->received++;
    if (r->nlat < LAT_MAX) r->lat[r->nlat++] = t - s->time_s;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double pct(const double *v, size_t n, double p) {
    if (!n) return NAN;
    size_t k = (size_t)floor(p * (double)(n - 1) + 0.5);
    return v[k];
}

static int child(int rfd, int wfd) {
    shoal_dds_ctx *ctx = bench_dds_ctx(DOMAIN, "dds_bench");
    if (!ctx) return 1;
    shoal_dds_sub_def sd;
    shoal_dds_sub_def_default(&sd);
    sd.reliable = 1;
    sd.events = 0;
    shoal_dds_sub *sub = NULL;
    if (shoal_dds_sub_create(ctx, &sd, &sub, NULL) != SHOAL_OK) return 1;
    rx r;
    memset(&r, 0, sizeof r);
    r.lat = malloc(LAT_MAX * sizeof *r.lat);
    if (!r.lat) return 1;
    int ready = 1;
    if (write(wfd, &ready, sizeof ready) != sizeof ready) return 1;
    for (;;) {
        bench_req q;
        if (bench_read_full(rfd, &q, sizeof q, 120000) != 0 || q.n == 0) break;
        r.nlat = 0, r.received = 0, r.tag = q.tag;
        uint64_t want = (uint64_t)q.n * q.nsnap;
        double t0 = bench_now_s(), last = t0;
        /* until all arrived, 2 s without anything, or 60 s */
        while (r.received < want && bench_now_s() - last < 2.0 && bench_now_s() - t0 < 60.0) {
            uint64_t before = r.received;
            shoal_dds_sub_poll(sub, 0.05, on_state, NULL, &r, NULL, NULL, NULL);
            if (r.received != before) last = bench_now_s();
        }
        qsort(r.lat, r.nlat, sizeof *r.lat, cmp_double);
        bench_rep p = {r.received,
                       r.t_first,
                       r.t_last,
                       pct(r.lat, r.nlat, 0.5),
                       pct(r.lat, r.nlat, 0.9),
                       pct(r.lat, r.nlat, 0.99),
                       r.nlat ? r.lat[r.nlat - 1] : NAN};
        if (write(wfd, &p, sizeof p) != sizeof p) break;
    }
    free(r.lat);
    shoal_dds_sub_destroy(sub);
    shoal_dds_ctx_destroy(ctx);
    return 0;
}

/* ---- the parent: a publisher like the fleet's ---- */

static int run_case(shoal_dds_ctx *ctx, int to_child, int from_child, shoal_dds_state *states,
                    uint32_t n, shoal_dds_mode mode, uint32_t nsnap, int keep_all, uint32_t tag) {
    shoal_dds_pub_def pd;
    shoal_dds_pub_def_default(&pd);
    pd.mode = mode;
    pd.chunk = CHUNK;
    pd.capacity = n;
    pd.rate_hz = 0;
    pd.keep_all = keep_all;
    shoal_dds_pub *pub = NULL;
    shoal_error err;
    if (shoal_dds_pub_create(ctx, &pd, &pub, &err) != SHOAL_OK) return -1;
    double t0 = bench_now_s();
    while (shoal_dds_pub_matched(pub) < 1 && bench_now_s() - t0 < 5.0) {
        struct timespec ts = {0, 10000000};
        nanosleep(&ts, NULL);
    }
    if (shoal_dds_pub_matched(pub) < 1) {
        fprintf(stderr, "dds_bench: the monitor did not match within 5 s\n");
        shoal_dds_pub_destroy(pub);
        return -1;
    }
    struct timespec settle = {0, 300000000}; /* let the reader discover the writer too */
    nanosleep(&settle, NULL);
    bench_req q = {n, nsnap, tag, (int)mode};
    for (uint32_t i = 0; i < n; i++) states[i].health = tag;
    if (write(to_child, &q, sizeof q) != sizeof q) return -1;

    /* At most 20 s of writing per case, so a slow machine (or a sanitiser build) cannot make
     * the run unbounded: fewer snapshots are then sent and the row says so. */
    double offer_total = 0, t_start = bench_now_s();
    uint32_t sent_snaps = 0;
    for (uint32_t k = 0; k < nsnap && bench_now_s() - t_start < 20.0; k++, sent_snaps++) {
        double t = bench_now_s();
        for (uint32_t i = 0; i < n; i++) states[i].time_s = t;
        double a = bench_now_s();
        shoal_dds_pub_offer(pub, states, n, t, NULL);
        offer_total += bench_now_s() - a;
        /* one snapshot at a time: the figure is delivery, not replacement */
        shoal_dds_pub_flush(pub, 20.0, NULL);
    }
    double t_sent = bench_now_s();
    bench_rep p;
    int ok = bench_read_full(from_child, &p, sizeof p, 90000) == 0;
    shoal_dds_pub_stats st;
    shoal_dds_pub_stats_get(pub, &st);
    shoal_dds_pub_destroy(pub);
    if (!ok) return -1;
    double span = p.t_last - t_start;
    printf("%-6s %-6s %7u %6u %9llu %10llu %11.0f %11.0f %8.2f %8.2f %8.2f %8.2f %9.1f\n",
           mode == SHOAL_DDS_MODE_KEYED ? "keyed" : "batch", keep_all ? "logger" : "latest", n,
           sent_snaps, (unsigned long long)((uint64_t)n * sent_snaps),
           (unsigned long long)p.received, p.received && span > 0 ? (double)p.received / span : 0.0,
           (double)n * sent_snaps / (t_sent - t_start), 1e3 * p.p50, 1e3 * p.p90, 1e3 * p.p99,
           1e3 * p.pmax, sent_snaps ? 1e6 * offer_total / sent_snaps : 0.0);
    if (st.write_errors)
        printf("         (%llu write errors)\n", (unsigned long long)st.write_errors);
    fflush(stdout);
    return 0;
}

int main(int argc, char **argv) {
    uint32_t nmax = 100000;
    if (argc > 1) nmax = (uint32_t)strtoul(argv[1], NULL, 10);
    bench_reader rd; /* before any DDS entity exists in this process */
    if (bench_fork_reader(child, "dds_bench: the monitor process", &rd) != 0) return 1;
    shoal_dds_ctx *ctx = bench_dds_ctx(DOMAIN, "dds_bench");
    if (!ctx) return 1;
    shoal_dds_state *states = calloc(nmax, sizeof *states);
    if (!states) return 1;
    for (uint32_t i = 0; i < nmax; i++) {
        states[i].id = i;
        states[i].quat[0] = 1;
        states[i].pos_m[0] = i;
        states[i].nu[0] = 1.5;
        snprintf(states[i].config, sizeof states[i].config, "remus100");
    }
    printf("dds_bench: Cyclone DDS on loopback (domain %d), monitor in another process, "
           "reader reliable KEEP_ALL, batch chunk %d\n",
           DOMAIN, CHUNK);
    printf("%-6s %-6s %7s %6s %9s %10s %11s %11s %8s %8s %8s %8s %9s\n", "mode", "writer", "N",
           "snaps", "sent", "delivered", "deliv/s", "written/s", "p50 ms", "p90 ms", "p99 ms",
           "max ms", "offer us");
    (void)0;
    const uint32_t sizes[3] = {1000, 10000, 100000};
    int rc = 0;
    uint32_t tag = 0;
    for (int m = 0; m < 2 && !rc; m++) {
        for (int k = 0; k < 3 && !rc; k++) {
            uint32_t n = sizes[k];
            if (n > nmax) continue;
            /* ~2 s keyed (0.1 M states/s), well under 1 s batched (fleet/dds/README.md, measured
             * facts: 1.5-3.9 M/s) */
            uint32_t nsnap = m == 0 ? 200000 / n : 1000000 / n;
            if (nsnap < 2) nsnap = 2;
            if (nsnap > 50) nsnap = 50;
            rc = run_case(ctx, rd.to_child, rd.from_child, states, n,
                          m == 0 ? SHOAL_DDS_MODE_KEYED : SHOAL_DDS_MODE_BATCH, nsnap, 1, ++tag);
        }
    }
    /* The default "latest state" writer, for comparison. */
    for (int k = 0; k < 3 && !rc; k++)
        if (sizes[k] <= nmax)
            rc = run_case(ctx, rd.to_child, rd.from_child, states, sizes[k], SHOAL_DDS_MODE_BATCH,
                          1000000 / sizes[k] > 50 ? 50 : 1000000 / sizes[k], 0, ++tag);
    bench_req end = {0, 0, 0, 0};
    bench_reader_end(&rd, &end, sizeof end);
    free(states);
    shoal_dds_ctx_destroy(ctx);
    return rc ? 1 : 0;
}
