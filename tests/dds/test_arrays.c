/* test_arrays.c — the primitive-array chunk (VehicleStateArrays_, fleet/dds/arrays.c):
 *   1. packing 50 states (three configurations, every other one navigating) and reading each
 *      back gives every field bit for bit, component-major arrays, three names on the wire;
 *   2. the check refuses a chunk whose lengths disagree (each of the 14 per-vehicle sequences
 *      in turn one element short), a configuration index past the names, and more states than
 *      the wire bound;
 *   3. a shard's replica records (replica_state, SHOAL_DDS_REPLICA_N numbers a state, vehicle-
 *      major): read back bit for bit, NaN included, by the chunk and by the keyed message; a
 *      state without one in a chunk that has them reads as NaN; a chunk without any reads as
 *      none (NULL); a record array one element short is refused;
 *   4. over loopback (domain 158) a malformed chunk written by a peer is refused by the
 *      subscriber (counted, none of its states delivered) and a good one after it arrives whole;
 *      a second subscriber keeping to ids 1003, 1010 and 1049 (the shard exchange's kind) gets
 *      exactly those three of the chunk.
 * Expected values: fx_state(i) (dds_fixture.h), compared bit for bit (the wire carries IEEE
 * doubles unchanged: tolerance 0). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>

#include "dds_fixture.h"
#include "fleet/dds/dds_internal.h"

#define NVEH 50
#define T_S 7.25

static const char *const cfg_names[3] = {"starfish_lqr", "starfish_pid", "remus100"};

static void make_states(shoal_dds_state *s) {
    for (uint32_t i = 0; i < NVEH; i++) {
        fx_state(i, T_S, &s[i]);
        snprintf(s[i].config, sizeof s[i].config, "%s", cfg_names[(i / 4) % 3]);
    }
}

static void pack_and_read(void) {
    shoal_dds_state in[NVEH];
    make_states(in);
    shoal_dds_arrays *a = shoal_dds_arrays_create(NVEH);
    REQUIRE(a != NULL, "arrays");
    shoal_msg_dds__VehicleStateArrays_ m;
    memset(&m, 0, sizeof m);
    shoal_dds_arrays_pack(a, in, NVEH, &m);
    m.fleet_size = NVEH;
    m.time_s = T_S;
    CHECK(shoal_dds_arrays_check(&m) == NVEH, "a packed chunk passes the check with 50 states");
    CHECK(m.configurations._length == 3, "three distinct names on the wire, not 50");
    /* component-major: the second component of vehicle 7's position is at n + 7 */
    CHECK(m.position_m._buffer[NVEH + 7] == in[7].pos_m[1], "position east of 7 at n + 7");
    CHECK(m.nu._buffer[5 * NVEH + 9] == in[9].nu[5], "r of 9 at 5n + 9");
    int bad = 0;
    for (size_t k = 0; k < NVEH; k++) {
        shoal_dds_state s;
        memset(&s, 0, sizeof s);
        shoal_dds_arrays_state(&m, NVEH, k, &s);
        if (!fx_state_equal(&s, &in[k]) || s.fleet_size != NVEH) {
            if (!bad)
                fprintf(stderr, "  state %zu differs (config got '%s' want '%s')\n", k, s.config,
                        in[k].config);
            bad++;
        }
    }
    CHECK(bad == 0, "every state read back bit for bit (estimate and NaNs included)");

    /* 2. each per-vehicle sequence one element short is refused */
    uint32_t *lens[] = {&m.position_m._length,
                        &m.quaternion._length,
                        &m.euler_rad._length,
                        &m.nu._length,
                        &m.fin_rad._length,
                        &m.propeller_rps._length,
                        &m.altitude_m._length,
                        &m.est_position_m._length,
                        &m.nav_sigma_m._length,
                        &m.mission_status._length,
                        &m.mission_result._length,
                        &m.health._length,
                        &m.configuration_index._length,
                        &m.id._length};
    int refused = 0;
    for (size_t j = 0; j < sizeof lens / sizeof lens[0]; j++) {
        (*lens[j])--;
        if (shoal_dds_arrays_check(&m) < 0) refused++;
        (*lens[j])++;
    }
    CHECK(refused == 14, "each of the 14 sequences one short: refused");
    CHECK(shoal_dds_arrays_check(&m) == NVEH, "restored: accepted again");
    m.configuration_index._buffer[33] = 3; /* names 0..2 */
    CHECK(shoal_dds_arrays_check(&m) < 0, "a configuration index past the names: refused");
    m.configuration_index._buffer[33] = 2;
    m.configurations._length = 2;
    CHECK(shoal_dds_arrays_check(&m) < 0, "names cut short under an index: refused");
    m.configurations._length = 3;
    shoal_dds_arrays_destroy(a);
}

typedef struct {
    int n, bad;
    uint64_t seen; /* bit id - 1000 */
} rx;

static void rx_state(void *user, const shoal_dds_state *s) {
    rx *r = user;
    shoal_dds_state want;
    fx_state(s->id - 1000, T_S, &want);
    snprintf(want.config, sizeof want.config, "%s", cfg_names[((s->id - 1000) / 4) % 3]);
    if (s->id < 1000 || s->id >= 1000 + NVEH || !fx_state_equal(s, &want) ||
        strcmp(s->fleet, "shoal"))
        r->bad++;
    else
        r->seen |= 1ull << (s->id - 1000);
    r->n++;
}

/* A chunk reader's callback: the chunk whole, its keep mask, each kept state as rx_state
 * checks it. */
typedef struct {
    rx r;
    int chunks, bad_chunk, per_state;
} rx_chunks;

static void rx_chunk(void *user, const shoal_dds_chunk *c) {
    rx_chunks *r = user;
    r->chunks++;
    size_t kept = 0;
    for (size_t k = 0; k < c->n; k++) kept += !c->keep || c->keep[k];
    /* the 50 states of the good chunk, 3 of them kept: ids 1003, 1010 and 1049 */
    if (c->n != NVEH || kept != 3 || !c->keep || c->time_s != T_S || c->fleet_size != NVEH ||
        strcmp(c->fleet, "shoal"))
        r->bad_chunk++;
    for (size_t k = 0; k < c->n; k++) {
        if (c->keep && !c->keep[k]) continue;
        shoal_dds_state s;
        memset(&s, 0, sizeof s);
        shoal_dds_chunk_state(c, k, &s);
        rx_state(&r->r, &s);
    }
}

static void never_state(void *user, const shoal_dds_state *s) {
    (void)s;
    ((rx_chunks *)user)->per_state++;
}

static void over_dds(void) {
    shoal_error err;
    shoal_dds_ctx *ctx = fx_ctx(158);
    shoal_dds_sub_def sd;
    shoal_dds_sub_def_default(&sd);
    sd.reliable = 1;
    sd.events = 0;
    shoal_dds_sub *sub = NULL;
    REQUIRE(shoal_dds_sub_create(ctx, &sd, &sub, &err) == SHOAL_OK, "subscriber");
    static const uint32_t some[3] = {1049, 1003, 1010}; /* any order: the subscriber sorts */
    sd.ids = some;
    sd.nids = 3;
    shoal_dds_sub *few = NULL, *chunked = NULL;
    REQUIRE(shoal_dds_sub_create(ctx, &sd, &few, &err) == SHOAL_OK, "subscriber of 3 ids");
    REQUIRE(shoal_dds_sub_create(ctx, &sd, &chunked, &err) == SHOAL_OK,
            "chunk subscriber of 3 ids");
    /* a peer's writer on the arrays topic, as any DDS program could make one */
    dds_qos_t *q = shoal_dds_qos_state_writer(1, 1, 0.0);
    dds_entity_t w = dds_create_writer(ctx->publisher, ctx->t_batch, q, NULL);
    dds_delete_qos(q);
    REQUIRE(w > 0, "raw writer");
    double t0 = fx_now_s();
    while ((shoal_dds_sub_matched(sub) < 1 || shoal_dds_sub_matched(few) < 1 ||
            shoal_dds_sub_matched(chunked) < 1) &&
           fx_now_s() - t0 < 5.0)
        fx_sleep_s(0.01);
    REQUIRE(shoal_dds_sub_matched(sub) >= 1 && shoal_dds_sub_matched(few) >= 1 &&
                shoal_dds_sub_matched(chunked) >= 1,
            "matched within 5 s");

    shoal_dds_state in[NVEH];
    make_states(in);
    shoal_dds_arrays *a = shoal_dds_arrays_create(NVEH);
    REQUIRE(a != NULL, "arrays");
    shoal_msg_dds__VehicleStateArrays_ m;
    memset(&m, 0, sizeof m);
    snprintf(m.fleet, sizeof m.fleet, "shoal");
    m.chunks = 1;
    m.snapshot = 1;
    m.fleet_size = NVEH;
    m.time_s = T_S;
    shoal_dds_arrays_pack(a, in, NVEH, &m);
    m.nu._length = 6 * NVEH - 1; /* one short */
    CHECK(dds_write(w, &m) >= 0, "malformed chunk written");
    m.nu._length = 6 * NVEH;
    m.chunk = 1; /* another instance: KEEP_ALL either way */
    CHECK(dds_write(w, &m) >= 0, "good chunk written");

    rx r = {0, 0, 0};
    t0 = fx_now_s();
    while ((r.n < NVEH || shoal_dds_sub_refused(sub) < 1) && fx_now_s() - t0 < 5.0)
        CHECK(shoal_dds_sub_poll(sub, 0.1, rx_state, NULL, &r, NULL, NULL, &err) == SHOAL_OK,
              "poll");
    fprintf(stderr, "over DDS: %d states, %llu chunk(s) refused\n", r.n,
            (unsigned long long)shoal_dds_sub_refused(sub));
    CHECK(shoal_dds_sub_refused(sub) == 1, "the malformed chunk refused and counted");
    CHECK(r.n == NVEH, "exactly the good chunk's 50 states delivered");
    CHECK(r.bad == 0, "each as packed");
    rx r3 = {0, 0, 0};
    t0 = fx_now_s();
    while (r3.n < 3 && fx_now_s() - t0 < 5.0)
        CHECK(shoal_dds_sub_poll(few, 0.1, rx_state, NULL, &r3, NULL, NULL, &err) == SHOAL_OK,
              "poll (3 ids)");
    (void)shoal_dds_sub_poll(few, 0.2, rx_state, NULL, &r3, NULL, NULL, &err); /* no more */
    CHECK(r3.n == 3 && r3.bad == 0 && r3.seen == ((1ull << 3) | (1ull << 10) | (1ull << 49)),
          "the id filter: exactly ids 1003, 1010, 1049, as packed");
    /* the same through a chunk callback: one chunk (the malformed one refused), its keep mask
     * marking the 3 ids, the states read from it as packed; none goes state by state */
    rx_chunks rc = {{0, 0, 0}, 0, 0, 0};
    size_t counted = 0;
    t0 = fx_now_s();
    while (rc.r.n < 3 && fx_now_s() - t0 < 5.0) {
        size_t ns = 0;
        CHECK(shoal_dds_sub_poll_chunks(chunked, 0.1, never_state, rx_chunk, NULL, &rc, &ns, NULL,
                                        &err) == SHOAL_OK,
              "poll_chunks (3 ids)");
        counted += ns;
    }
    size_t ns = 0;
    (void)shoal_dds_sub_poll_chunks(chunked, 0.2, never_state, rx_chunk, NULL, &rc, &ns, NULL,
                                    &err); /* no more */
    counted += ns;
    CHECK(rc.chunks == 1 && rc.bad_chunk == 0,
          "one chunk to the chunk callback: 50 states, 3 kept, its time, size and fleet");
    CHECK(rc.r.n == 3 && rc.r.bad == 0 && rc.r.seen == ((1ull << 3) | (1ull << 10) | (1ull << 49)),
          "read from the chunk: exactly ids 1003, 1010, 1049, as packed");
    CHECK(counted == 3 && rc.per_state == 0,
          "the poll counts the 3 kept states, and none goes to the state callback");
    CHECK(shoal_dds_sub_refused(chunked) == 1, "the chunk reader refused the malformed chunk");
    shoal_dds_sub_destroy(chunked);
    shoal_dds_sub_destroy(few);
    shoal_dds_arrays_destroy(a);
    dds_delete(w);
    shoal_dds_sub_destroy(sub);
    shoal_dds_ctx_destroy(ctx);
}

/* Record k of vehicle i: distinct, exact in binary, NaN where the filter has not started. */
static double rec_value(size_t i, size_t k) {
    return k == 2 && i % 3 == 0 ? NAN : (double)i * 64.0 + (double)k + 0.125;
}

static void replica_records(void) {
    static shoal_dds_state in[NVEH];
    static double rec[NVEH][SHOAL_DDS_REPLICA_N];
    make_states(in);
    for (size_t i = 0; i < NVEH; i++) {
        for (size_t k = 0; k < SHOAL_DDS_REPLICA_N; k++) rec[i][k] = rec_value(i, k);
        in[i].replica = i == 17 ? NULL : rec[i];
    }
    shoal_dds_arrays *a = shoal_dds_arrays_create(NVEH);
    REQUIRE(a != NULL, "arrays");
    shoal_msg_dds__VehicleStateArrays_ m;
    memset(&m, 0, sizeof m);
    shoal_dds_arrays_pack(a, in, NVEH, &m);
    CHECK(m.replica_state._length == SHOAL_DDS_REPLICA_N * NVEH, "31 numbers a vehicle");
    CHECK(shoal_dds_arrays_check(&m) == NVEH, "a chunk with records passes the check");
    int bad = 0, nan17 = 1;
    for (size_t i = 0; i < NVEH; i++) {
        shoal_dds_state s;
        shoal_dds_arrays_state(&m, NVEH, i, &s);
        if (!s.replica) {
            bad++;
            continue;
        }
        if (i == 17) {
            for (size_t k = 0; k < SHOAL_DDS_REPLICA_N; k++) nan17 &= isnan(s.replica[k]);
            continue;
        }
        bad += memcmp(s.replica, rec[i], sizeof rec[i]) != 0; /* NaN's bits too */
    }
    CHECK(bad == 0, "every record read back bit for bit (NaN included), vehicle-major");
    CHECK(nan17, "the state without a record reads NaN in a chunk that has them");
    m.replica_state._length--;
    CHECK(shoal_dds_arrays_check(&m) < 0, "a record array one element short: refused");
    m.replica_state._length = 0;
    CHECK(shoal_dds_arrays_check(&m) == NVEH, "none at all: accepted");
    shoal_dds_state s;
    shoal_dds_arrays_state(&m, NVEH, 3, &s);
    CHECK(s.replica == NULL, "and read as none");
    for (size_t i = 0; i < NVEH; i++) in[i].replica = NULL;
    shoal_dds_arrays_pack(a, in, NVEH, &m);
    CHECK(m.replica_state._length == 0, "a chunk of states without records sends none");
    /* the keyed message */
    shoal_msg_dds__VehicleState_ k;
    memset(&k, 0, sizeof k);
    static const char fleet[SHOAL_DDS_FLEET_MAX] = "shoal"; /* the publisher's, full size */
    in[5].replica = rec[5];
    shoal_dds_state_to_msg(&in[5], NVEH, fleet, &k);
    shoal_dds_state back;
    shoal_dds_state_from_msg(&k, &back);
    CHECK(back.replica && !memcmp(back.replica, rec[5], sizeof rec[5]) &&
              fx_state_equal(&back, &in[5]),
          "keyed: the record and the state read back bit for bit");
    in[5].replica = NULL;
    shoal_dds_state_to_msg(&in[5], NVEH, fleet, &k);
    shoal_dds_state_from_msg(&k, &back);
    CHECK(k.replica_state._length == 0 && back.replica == NULL, "keyed: none sent, none read");
    shoal_dds_arrays_destroy(a);
}

int main(void) {
    pack_and_read();
    replica_records();
    over_dds();
    return shoal_test_finish("dds_arrays");
}
