/* test_snapshot.c — shoal_fleet_snapshot / shoal_fleet_restore: a fleet restored from a snapshot
 * steps on to the same bits as the fleet the snapshot was taken of, its reconfigured lanes
 * included, without a reconfiguration being replayed; a snapshot that does not fit is refused and
 * leaves the fleet as it was.
 *
 * The fleet: 10 × starfish_ctd on LQR and 6 × starfish_long on PID (the fixture's dive and turn),
 * blocks of 8. After 300 steps lane 3's CTD payload is dropped (shoal_fleet_reconfigure: a new
 * configuration, LQR re-designed); after 200 more the snapshot is taken, and the fleet steps 500
 * more. Then:
 *   1. a fresh fleet of the same definition (2 threads, blocks of 16) restores the snapshot: its
 *      state hash and configurations are the snapshot's at once (lane 3 without the payload,
 *      though nothing reconfigured it), and after the same 500 steps its state and energy hashes
 *      are the original's;
 *   2. refused, the fleet's own snapshot unchanged byte for byte: one byte short, another format
 *      digit, a fleet of another size;
 *   3. every 8-byte word of the snapshot set to 0xFF (a snapshot made by hand): each restore is
 *      refused with the fleet unchanged, or accepted and then stepped twice (no crash: the ASan
 *      build runs this too); the configuration and lane counts among the words must be refused;
 *   4. a fleet that has already stepped restores a snapshot whose configuration 0 is another
 *      vehicle than its own: the step reads each block's model from its thread's scratch, kept
 *      there while the thread's blocks have one configuration, so a restore (which replaces the
 *      configurations) must make the step gather it again. The fleet here is the definition with
 *      its two vehicles swapped (starfish_long first), on 2 threads and blocks of 8, so thread
 *      0 stepped block 0 (lanes 0-7, all configuration 0) with starfish_long's model; restored
 *      from a snapshot of the unreconfigured fleet, whose block 0 is all starfish_ctd, it must
 *      step on to that fleet's bits;
 *   5. a fleet made without navigation has no navigation table, so it refuses the snapshot of a
 *      fleet whose lanes navigate (dead reckoning), naming the lane and why, and is unchanged.
 */
#include "fleet_fixture.h"

#define N_CTD 10
#define N_LONG 6
#define LANE 3

typedef struct bytes {
    void *p;
    size_t n;
} bytes;

static bytes snap(const shoal_fleet *f) {
    bytes b = {NULL, 0};
    shoal_error err;
    REQUIRE(shoal_fleet_snapshot(f, &b.p, &b.n, &err) == SHOAL_OK, "take a snapshot");
    return b;
}

static int same(bytes a, bytes b) { return a.n == b.n && memcmp(a.p, b.p, a.n) == 0; }

static void fleet_def(shoal_fleet_def *def, shoal_fleet_entry e[2], unsigned n_ctd,
                      unsigned threads, unsigned block) {
    shoal_fleet_def_default(def);
    def->threads = threads;
    def->block = block;
    fx_entry(&e[0], "vehicle/starfish_ctd.yaml", n_ctd, SHOAL_CTRL_LQR, 0.0, 0.0);
    fx_entry(&e[1], "vehicle/starfish_long.yaml", N_LONG, SHOAL_CTRL_PID, 0.5, 100.0);
    def->entries = e;
    def->nentries = 2;
}

int main(void) {
    static shoal_fleet_entry e[2], e2[2], e3[2];
    shoal_fleet_def def, def2, def3;
    shoal_error err;
    char msg[1024];
    fleet_def(&def, e, N_CTD, 1, 8);
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, 300);
    static shoal_vehicle_def nd;
    nd = *shoal_fleet_lane_def(f, LANE);
    REQUIRE(!strcmp(nd.mods[3].name, "ctd_payload"), "module 3 of starfish_ctd is the CTD payload");
    REQUIRE(shoal_vehicle_def_remove(&nd, 3, &err) == SHOAL_OK, "drop the payload");
    REQUIRE(shoal_fleet_reconfigure(f, LANE, &nd, &err) == SHOAL_OK, "reconfigure lane 3");
    shoal_fleet_step(f, 200);
    bytes s = snap(f);
    const uint64_t h_at = shoal_fleet_hash(f);
    fprintf(stderr, "  snapshot of %zu lanes, 3 configurations: %zu bytes\n", shoal_fleet_size(f),
            s.n);
    shoal_fleet_step(f, 500);
    const uint64_t h_end = shoal_fleet_hash(f), e_end = shoal_fleet_energy_hash(f);

    /* 1. Restored into a fresh fleet: the same bits on. */
    fleet_def(&def2, e2, N_CTD, 2, 16);
    shoal_fleet *g = fx_create(&def2);
    const double mass_fresh = shoal_fleet_lane_vehicle(g, LANE)->v.mass_kg;
    CHECK(shoal_fleet_restore(g, s.p, s.n, &err) == SHOAL_OK, "the snapshot restores");
    CHECK(shoal_fleet_steps(g) == 500, "at the snapshot's step, 500");
    CHECK(shoal_fleet_hash(g) == h_at, "with the snapshot's state hash at once");
    CHECK(shoal_fleet_lane_def(g, LANE)->nmod == nd.nmod,
          "lane 3 has the reconfigured module list (no reconfiguration replayed)");
    CHECK(memcmp(shoal_fleet_lane_vehicle(g, LANE), shoal_fleet_lane_vehicle(f, LANE),
                 sizeof(shoal_fleet_vehicle)) == 0,
          "and the reconfigured model and controller design, byte for byte");
    /* starfish_ctd's CTD payload is 8.02 kg (modules/catalogue/starfish.yaml); the vehicle file
     * imposes no mass, so the mass is the modules' sum (vehicle/MODEL.md §3). */
    CHECK_ABS(shoal_fleet_lane_vehicle(g, LANE)->v.mass_kg - mass_fresh, -8.02, 1e-12,
              "lane 3 is 8.02 kg lighter than a fresh lane, kg");
    shoal_fleet_step(g, 500);
    CHECK(shoal_fleet_hash(g) == h_end, "500 steps on: the uninterrupted fleet's state hash");
    CHECK(shoal_fleet_energy_hash(g) == e_end, "and its energy hash");

    /* 2. Refusals leave the fleet as it was. */
    shoal_fleet *r = fx_create(&def2);
    bytes r0 = snap(r);
    CHECK(shoal_fleet_restore(r, s.p, s.n - 1, &err) != SHOAL_OK, "one byte short: refused");
    bytes r1 = snap(r);
    CHECK(same(r0, r1), "and the fleet is unchanged");
    free(r1.p);
    unsigned char *m = malloc(s.n);
    REQUIRE(m, "memory");
    memcpy(m, s.p, s.n);
    m[7] = '9';
    CHECK(shoal_fleet_restore(r, m, s.n, &err) != SHOAL_OK, "another format: refused");
    shoal_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "  format 9: %s\n", msg);
    CHECK(strstr(msg, "format '9' found, format 1 expected") != NULL,
          "naming the format found and the one expected");
    fleet_def(&def3, e3, N_CTD + 1, 1, 8);
    shoal_fleet *q = fx_create(&def3);
    bytes q0 = snap(q);
    CHECK(shoal_fleet_restore(q, s.p, s.n, &err) != SHOAL_OK, "a fleet of 17 lanes: refused");
    shoal_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "  17 lanes: %s\n", msg);
    CHECK(strstr(msg, "16 lanes") != NULL, "naming the snapshot's lane count");
    bytes q1 = snap(q);
    CHECK(same(q0, q1), "and the fleet is unchanged");
    free(q0.p);
    free(q1.p);

    /* 3. 0xFF words by hand. */
    size_t refused = 0, accepted = 0, touched = 0;
    for (size_t k = 0; k + 8 <= s.n; k += 8) {
        memcpy(m, s.p, s.n);
        memset(m + k, 0xFF, 8);
        if (shoal_fleet_restore(r, m, s.n, &err) != SHOAL_OK) {
            refused++;
            bytes now = snap(r);
            if (!same(r0, now)) touched++;
            free(now.p);
        } else {
            accepted++;
            shoal_fleet_step(r, 2); /* guidance, control, RK4, energy on what was accepted */
            REQUIRE(shoal_fleet_restore(r, r0.p, r0.n, &err) == SHOAL_OK,
                    "back to the fleet's own");
        }
    }
    fprintf(stderr,
            "  0xFF at each of %zu words: %zu refused, %zu accepted and stepped twice, %zu "
            "refusals changed the fleet\n",
            refused + accepted, refused, accepted, touched);
    CHECK(refused > 0, "hand-made counts and indices are refused");
    CHECK_ABS((double)touched, 0, 0, "a refused snapshot leaves the fleet as it was");

    /* 4. A fleet that has stepped (its threads' block models gathered), restored. */
    static shoal_fleet_entry e0[2], e4[2];
    shoal_fleet_def def0, def4;
    fleet_def(&def0, e0, N_CTD, 1, 8);
    shoal_fleet *f0 = fx_create(&def0);
    shoal_fleet_step(f0, 100);
    bytes s0 = snap(f0);
    const uint64_t h0_at = shoal_fleet_hash(f0);
    shoal_fleet_step(f0, 300);
    const uint64_t h0_end = shoal_fleet_hash(f0), e0_end = shoal_fleet_energy_hash(f0);
    shoal_fleet_def_default(&def4);
    def4.threads = 2;
    def4.block = 8;
    fx_entry(&e4[0], "vehicle/starfish_long.yaml", N_CTD, SHOAL_CTRL_LQR, 0.0, 0.0);
    fx_entry(&e4[1], "vehicle/starfish_ctd.yaml", N_LONG, SHOAL_CTRL_PID, 0.5, 100.0);
    def4.entries = e4;
    def4.nentries = 2;
    shoal_fleet *w = fx_create(&def4);
    shoal_fleet_step(w, 10);
    CHECK(shoal_fleet_hash(w) != h0_at, "the swapped fleet is another fleet before the restore");
    CHECK(shoal_fleet_restore(w, s0.p, s0.n, &err) == SHOAL_OK, "it restores the snapshot");
    CHECK(shoal_fleet_hash(w) == h0_at, "with the snapshot's state hash at once");
    shoal_fleet_step(w, 300);
    CHECK(shoal_fleet_hash(w) == h0_end,
          "300 steps on: the uninterrupted fleet's state hash (block models gathered anew)");
    CHECK(shoal_fleet_energy_hash(w) == e0_end, "and its energy hash");

    /* 5. No navigation table: a navigating fleet's snapshot is refused. */
    static shoal_fleet_entry e5[2];
    shoal_fleet_def def5;
    fleet_def(&def5, e5, N_CTD, 1, 8);
    e5[0].navigation = SHOAL_NAV_DEAD_RECKONING;
    shoal_fleet *nf = fx_create(&def5);
    shoal_fleet_step(nf, 10);
    bytes sn = snap(nf);
    CHECK(shoal_fleet_restore(r, sn.p, sn.n, &err) != SHOAL_OK,
          "a fleet without navigation refuses a navigating fleet's snapshot");
    shoal_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "  navigating lanes: %s\n", msg);
    CHECK(strstr(msg, "lane 0: navigation mode (this fleet was made without navigation)") != NULL,
          "naming the lane and why");
    bytes r2 = snap(r);
    CHECK(same(r0, r2), "and the fleet is unchanged");
    free(r2.p);

    free(sn.p);
    free(s0.p);
    shoal_fleet_destroy(nf);
    shoal_fleet_destroy(w);
    shoal_fleet_destroy(f0);
    free(m);
    free(r0.p);
    free(s.p);
    shoal_fleet_destroy(q);
    shoal_fleet_destroy(r);
    shoal_fleet_destroy(g);
    shoal_fleet_destroy(f);
    shoal_fleet_def_default(&def);
    return shoal_test_finish("fleet_test_snapshot");
}
