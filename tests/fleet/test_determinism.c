/* test_determinism.c — the fleet's state hash does not depend on the number of threads or on the
 * SIMD width (issue 5, test 3).
 *
 * 1 000 vehicles of the five StarFish configurations (every control scheme, schedules and
 * waypoints), 1 000 steps of 0.01 s. Lanes are independent and every lane's arithmetic is fixed
 * (no reduction across lanes, -ffp-contract=off, no reassociation), so the FNV-1a hash of every
 * state array must be the same for 1, 2, 3 and 8 threads and for the SSE2, AVX2 and AVX-512
 * kernels, and equal to the committed value below.
 *
 * The committed hash changes only in a commit that says why (a change of the model, the
 * controllers, the state table or the initial-state rule). It was computed on the machine of
 * NOTES.md (Debian 12, gcc 12, glibc 2.36, x86-64 with FMA): the controllers call libm (atan2,
 * asin, fmod, exp), so a libm that rounds one of them differently in the last bit gives another
 * hash; the thread and ISA comparisons hold everywhere.
 *
 * Control runs every 10 steps (10 Hz): at 100 Hz the controllers' thrust → rate bisection is
 * ~80 % of the step and this test would take ~6 s (tens under ASan).
 */
#include "fleet_fixture.h"

#define COMMITTED_HASH 0x9672fba153280f7eULL

static void build(shoal_fleet_def *def, shoal_fleet_entry *e) {
    shoal_fleet_def_default(def);
    def->control_every = 10;
    const shoal_ctrl_scheme schemes[5] = {SHOAL_CTRL_LQR, SHOAL_CTRL_PID, SHOAL_CTRL_FL,
                                          SHOAL_CTRL_LQR, SHOAL_CTRL_PID};
    for (int k = 0; k < 5; k++) {
        fx_entry(&e[k], fx_files[k], 200, schemes[k], 0.3 * k, 200.0 * k);
        if (k >= 3) {
            shoal_ctrl_mission *m = &e[k].mission.waypoints;
            e[k].mission.kind = SHOAL_FLEET_WAYPOINTS;
            e[k].mission.relative = 1;
            m->n = 4;
            const double sq[4][2] = {{30, 0}, {30, 30}, {0, 30}, {0, 0}};
            for (int w = 0; w < 4; w++)
                m->wp[w] = (shoal_ctrl_waypoint){sq[w][0], sq[w][1], 5.0, 0, 0.0};
        }
    }
    def->entries = e;
    def->nentries = 5;
}

static uint64_t run(unsigned threads, shoal_fleet_isa isa, unsigned steps, size_t *frozen) {
    static shoal_fleet_entry e[5];
    shoal_fleet_def def;
    build(&def, e);
    def.threads = threads;
    def.isa = isa;
    def.block = 32; /* 32 blocks: uneven shares for 3 and 8 threads */
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, steps / 2);
    shoal_fleet_step(f, steps - steps / 2); /* two calls: the step count carries over */
    const uint64_t h = shoal_fleet_hash(f);
    if (frozen) *frozen = shoal_fleet_count_status(f, SHOAL_FLEET_FROZEN);
    shoal_fleet_destroy(f);
    return h;
}

int main(void) {
    size_t frozen = 0;
    const uint64_t h1 = run(1, SHOAL_FLEET_ISA_AUTO, 1000, &frozen);
    printf("hash after 1000 steps of 1000 vehicles: 0x%016llxULL (%zu frozen)\n",
           (unsigned long long)h1, frozen);
    CHECK(frozen == 0, "no vehicle frozen (the hash covers 1000 moving vehicles)");
    const unsigned threads[3] = {2, 3, 8};
    for (int k = 0; k < 3; k++) {
        const uint64_t h = run(threads[k], SHOAL_FLEET_ISA_AUTO, 1000, NULL);
        char what[64];
        snprintf(what, sizeof what, "hash with %u threads == 1 thread", threads[k]);
        CHECK(h == h1, what);
    }
    /* The kernels against each other over 100 steps (the SSE2 one is the slowest). */
    const shoal_fleet_isa isas[3] = {SHOAL_FLEET_ISA_SSE2, SHOAL_FLEET_ISA_AVX2,
                                     SHOAL_FLEET_ISA_AVX512};
    const uint64_t h100 = run(2, SHOAL_FLEET_ISA_AUTO, 100, NULL);
    for (int k = 0; k < 3; k++) {
        if (!shoal_fleet_isa_available(isas[k])) {
            printf("(no %s on this CPU: not compared)\n", shoal_fleet_isa_name(isas[k]));
            continue;
        }
        const uint64_t h = run(2, isas[k], 100, NULL);
        char what[64];
        snprintf(what, sizeof what, "hash with the %s kernel == auto", shoal_fleet_isa_name(isas[k]));
        CHECK(h == h100, what);
    }
    CHECK(h1 == COMMITTED_HASH, "hash == the committed hash");
    return shoal_test_finish("fleet_test_determinism");
}
