/* test_sleep.c — blocks whose lanes are all frozen sleep (fleet/fleet_step.c, block_asleep):
 * skipping them changes no bit of any lane.
 *
 * Two fleets of 3 blocks × 64 StarFish lanes (LQR, the fixture's dive and turn) step 100 steps;
 * then fleet A freezes all of block 1 (lanes 64..127, which then sleeps) and lane 0 (a frozen lane
 * in a block that keeps running), fleet B only lane 0. After 1 000 more steps:
 *   - every frozen lane of A holds exactly the state, actuators, controller and guidance it had
 *     when frozen (a sleeping block is not written);
 *   - every lane of A that was never frozen is bit-identical to the same lane of B (a lane's
 *     arithmetic does not depend on its neighbours, asleep or not);
 *   - the whole-fleet hash of A over the never-frozen lanes equals B's over the same lanes. */
#include <stdlib.h>

#include "fleet_fixture.h"

int main(void) {
    static shoal_fleet_entry e;
    fx_entry(&e, fx_files[0], 192, SHOAL_CTRL_LQR, 0.0, 0.0);
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.threads = 1;
    def.block = 64;
    def.entries = &e;
    def.nentries = 1;
    shoal_fleet *a = fx_create(&def), *b = fx_create(&def);
    shoal_fleet_step(a, 100);
    shoal_fleet_step(b, 100);
    shoal_fleet_freeze(a, 0);
    shoal_fleet_freeze(b, 0);
    for (size_t i = 64; i < 128; i++) shoal_fleet_freeze(a, i);

    static shoal_fleet_ref held[65];
    shoal_fleet_ref_from_lane(a, 0, &held[64]);
    for (size_t i = 64; i < 128; i++) shoal_fleet_ref_from_lane(a, i, &held[i - 64]);

    shoal_fleet_step(a, 1000);
    shoal_fleet_step(b, 1000);

    int held_ok = fx_lane_equals(a, 0, &held[64]);
    for (size_t i = 64; i < 128; i++) held_ok &= fx_lane_equals(a, i, &held[i - 64]);
    CHECK(held_ok, "frozen lanes (a sleeping block and a lone one) keep every bit");

    static shoal_fleet_ref rb;
    int same = 1;
    for (size_t i = 1; i < 192; i++) {
        if (i >= 64 && i < 128) continue;
        shoal_fleet_ref_from_lane(b, i, &rb);
        if (!fx_lane_equals(a, i, &rb)) {
            printf("  lane %zu differs by %.3g\n", i, fx_lane_diff(a, i, &rb));
            same = 0;
        }
    }
    CHECK(same, "running lanes are bit-identical whether block 1 sleeps or runs");
    CHECK(shoal_fleet_hash_lanes(a, 1, 63) == shoal_fleet_hash_lanes(b, 1, 63) &&
              shoal_fleet_hash_lanes(a, 128, 64) == shoal_fleet_hash_lanes(b, 128, 64),
          "hashes of the running lanes equal");
    CHECK(shoal_fleet_count_status(a, SHOAL_FLEET_FROZEN) == 65, "65 lanes frozen in A");

    shoal_fleet_destroy(a);
    shoal_fleet_destroy(b);
    return shoal_test_finish("fleet sleep");
}
