/* test_determinism.c — the fleet's state hash does not depend on the number of threads or on the
 * SIMD width.
 *
 * 1 000 vehicles of the five StarFish configurations (every control scheme, schedules and
 * waypoints), 1 000 steps of 0.01 s. Lanes are independent and every lane's arithmetic is fixed
 * (no reduction across lanes, -ffp-contract=off, no reassociation), so the FNV-1a hash of every
 * state array must be the same for 1, 2, 3 and 8 threads and for the SSE2, AVX2 and AVX-512
 * kernels, and equal to the committed value below.
 *
 * The committed hash changes only in a commit that says why (a change of the model, the
 * controllers, the state table or the initial-state rule). It was computed on the machine of
 * CONTRIBUTING.md §17.5 (Debian 12, gcc 12, glibc 2.36, x86-64 with FMA): the controllers call libm
 * (fmod, exp; sin, cos and hypot in guidance), so a libm that rounds one of them differently in
 * the last bit gives another hash; the thread and ISA comparisons hold everywhere.
 *
 * Guidance and control run every 20 steps (5 Hz) to keep the test short, under ASan too; the
 * hash property does not depend on the rate. The committed hashes were re-recorded when thrust →
 * propeller rate became a safeguarded Newton iteration (the rate moves by ~1 ulp, which the
 * chaotic closed loop carries into every bit of the hash); before that they were
 * 0x43b5caa0918786ee (300 steps) and 0xd3ef07eff54c6f0f (1 000). They were re-recorded again
 * when vehicle/control gained reference shaping, on by default (the 2 → 5 m dive now ramps at
 * 0.4 m/s and the 90° turn at 8°/s, and shoal_ctrl_state, hashed whole, holds the two shaped
 * references): before that 0x8a8c89ccc6ddf953 (300) and 0xc1e2ec9263bf385e (1 000). Again when
 * the Euler angles' and guidance's atan2 and asin became vehicle/shoal_arc.h's plain arithmetic
 * (within 2 ulp of libm's) and feedback linearisation took the angles' sines and cosines from the
 * rotation matrix: before that 0xcf90091d7bc567b0 (300) and 0xcb7e362921c1a9ae (1 000).
 */
#include "fleet_fixture.h"

/* After 300 and after 1 000 steps. */
#define COMMITTED_HASH_300 0x1393f04b3ef34fc0ULL
#define COMMITTED_HASH 0x249f6986c51ac8b8ULL

/* Under the sanitizers GCC does not vectorise the kernel and instruments every access (~10×
 * slower): there the comparison stops at 300 steps, checked against the 300-step hash, so the
 * test stays a few seconds; the normal build runs all 1 000. */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__)
#define STEPS 300
#else
#define STEPS 1000
#endif

static void build(shoal_fleet_def *def, shoal_fleet_entry *e) {
    shoal_fleet_def_default(def);
    def->control_every = 20;
    const shoal_ctrl_scheme schemes[5] = {SHOAL_CTRL_LQR, SHOAL_CTRL_PID, SHOAL_CTRL_FL,
                                          SHOAL_CTRL_LQR, SHOAL_CTRL_PID};
    for (int k = 0; k < 5; k++) {
        fx_entry(&e[k], fx_files[k], 200, schemes[k], 0.3 * k, 200.0 * k);
        if (k >= 3) fx_square_mission(&e[k]);
    }
    def->entries = e;
    def->nentries = 5;
}

/* The hash after 300 steps (*h300) and after `steps` (returned). */
static uint64_t run(unsigned threads, unsigned steps, uint64_t *h300, size_t *frozen) {
    static shoal_fleet_entry e[5];
    shoal_fleet_def def;
    build(&def, e);
    def.threads = threads;
    def.block = 32; /* 32 blocks: uneven shares for 3 and 8 threads */
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, 300); /* two calls or more: the step count carries over */
    *h300 = shoal_fleet_hash(f);
    if (steps > 300) shoal_fleet_step(f, steps - 300);
    const uint64_t h = shoal_fleet_hash(f);
    if (frozen) *frozen = shoal_fleet_count_status(f, SHOAL_FLEET_FROZEN);
    shoal_fleet_destroy(f);
    return h;
}

int main(void) {
    size_t frozen = 0;
    uint64_t h300_1, h300;
    const uint64_t h1 = run(1, STEPS, &h300_1, &frozen);
    printf("hash after 300 steps: 0x%016llxULL; after %d steps of 1000 vehicles: 0x%016llxULL "
           "(%zu frozen)\n",
           (unsigned long long)h300_1, STEPS, (unsigned long long)h1, frozen);
    CHECK(frozen == 0, "no vehicle frozen (the hash covers 1000 moving vehicles)");
    const unsigned threads[3] = {2, 3, 8};
    for (int k = 0; k < 3; k++) {
        const uint64_t h = run(threads[k], STEPS, &h300, NULL);
        char what[64];
        snprintf(what, sizeof what, "hash with %u threads == 1 thread", threads[k]);
        CHECK(h == h1 && h300 == h300_1, what);
    }
    CHECK(h300_1 == COMMITTED_HASH_300, "300-step hash == the committed hash");
#if STEPS == 1000
    CHECK(h1 == COMMITTED_HASH, "1000-step hash == the committed hash");
#endif
    return shoal_test_finish("fleet_test_determinism");
}
