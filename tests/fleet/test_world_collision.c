/* test_world_collision.c — a vehicle driven into a seamount is frozen at the contact with reason
 * `collision`; the others in the fleet are unaffected.
 *
 * World: a flat seabed at 60 m, x in [−50, 200], y in [−100, 100], 1 m voxels, and a Gaussian
 * seamount at (100, 0), 40 m high, σ = 15 m: S(x, y) = 60 − 40·exp(−((x − 100)² + y²)/450).
 * Three REMUS (vehicle/remus100.yaml) at x = 0, y = −40, 0, +40, 30 m deep, heading north at
 * 1.5 m/s, LQR holding 1.5 m/s, 30 m, north; 80 s. Lane 1 runs into the seamount's flank.
 *
 * Where it hits (hand): a voxel is seabed when its centre is at or below the surface
 * (world/README.md), so a point at depth z in the voxel (k, k + 1] m is in the seabed once its
 * column's centre x_c has S(x_c) ≤ k + 0.5. With the nose held in (29, 31] m:
 *   (30, 31]: 40·exp(−(x_c − 100)²/450) ≥ 29.5 ⇔ x_c ≥ 100 − √(450·ln(40/29.5)) = 88.29,
 *             first column centre 88.5, column [88, 89): the nose enters it at x = 88.0;
 *   (29, 30]: x_c ≥ 100 − √(450·ln(40/30.5)) = 88.95 → column [89, 90), x = 89.0
 * (in the two columns either side of y = 0, centres at y = ±0.5 m, the y² term moves these by
 * 0.01 m; the vehicle holds heading, not track, and its propeller's roll torque walks it about
 * 1 m west over the run, so the contact is in the column centred at y = −0.5 m). Queries every
  * step, 1.5 m/s × 0.01 s: the
 * nose is found within 0.015 m past the face. So the contact is the nose tip, x in [88.0, 89.02].
 * The two lanes at |y| = 40 see the seamount's skirt at most 40·exp(−1600/450) = 1.1 m high:
 * they pass 28 m above the seabed.
 *
 * What is truly independent: a lane's trajectory depends on its own state, model and mission and
 * on the world's answers at its own position. The outer lanes hold depth (their guidance never
 * reads altitude) and meet no current, so (a) in a world without the seamount they are bit for
 * bit the same, and (b) in a fleet without lane 1, with the seamount, they are bit for bit the
 * same — lane 1's freeze leaks into nobody's block, chunk or thread.
 */
#include "test_world_fixture.h"

static const char *REMUS = "vehicle/remus100.yaml";

static void entries3(shoal_fleet_entry *e) {
    const double y[3] = {-40.0, 0.0, 40.0};
    for (int k = 0; k < 3; k++)
        wx_entry(&e[k], REMUS, 0.0, y[k], 30.0, 0.0, 1.5, 1.5, 30.0, SHOAL_CTRL_LQR);
}

int main(void) {
    shoal_world_def *d = malloc(sizeof *d);
    shoal_fleet_entry *e = malloc(3 * sizeof *e), *e2 = malloc(2 * sizeof *e2);
    REQUIRE(d && e && e2, "memory");
    wx_flat(d, -50, 200, -100, 100, 60);
    shoal_world *flat = wx_world(d);
    d->procedural.nmounds = 1;
    d->procedural.mounds[0] = (shoal_world_mound){100.0, 0.0, 40.0, 15.0};
    shoal_world *mount = wx_world(d);
    entries3(e);
    e2[0] = e[0];
    e2[1] = e[2];

    shoal_fleet *A = wx_fleet(e, 3, 1), *B = wx_fleet(e, 3, 1), *C = wx_fleet(e2, 2, 1);
    shoal_fleet_world *fa = wx_attach(A, mount, NULL), *fb = wx_attach(B, flat, NULL),
                      *fc = wx_attach(C, mount, NULL);
    const double s_B = shoal_fleet_lane_vehicle(A, 1)->v.cb_station_m; /* nose tip body x */

    /* Step A one step at a time, keeping lane 1's nose before each step. */
    const unsigned steps = 8000; /* 80 s */
    double nose_prev[3] = {NAN, NAN, NAN}, nose_now[3];
    unsigned frozen_at = 0;
    shoal_fleet_view va;
    shoal_fleet_get_view(A, &va);
    for (unsigned s = 0; s < steps; s++) {
        wx_body_point(A, 1, s_B, nose_now);
        shoal_fleet_world_step(fa, 1);
        if (!frozen_at && va.status[1] == SHOAL_FLEET_FROZEN) {
            frozen_at = s + 1;
            memcpy(nose_prev, nose_now, sizeof nose_prev); /* nose one step before the contact */
        }
    }
    shoal_fleet_world_step(fb, steps);
    shoal_fleet_world_step(fc, steps);

    shoal_fleet_world_view wa;
    shoal_fleet_world_get_view(fa, &wa);
    REQUIRE(frozen_at > 0, "lane 1 was frozen");
    CHECK(va.reason[1] == SHOAL_FLEET_REASON_COLLISION, "lane 1 frozen with reason collision");
    CHECK(strcmp(shoal_fleet_reason_name(va.reason[1]), "collision") == 0,
          "reason name is \"collision\"");
    CHECK(wa.collided[1] == 1, "lane 1 flagged collided");
    /* Frozen at the query that found it: the step after which the freeze was seen. */
    CHECK_ABS(wa.t_contact[1], frozen_at * 0.01, 1e-9, "contact time = freeze step × dt, s");
    CHECK_ABS(va.t_frozen[1], wa.t_contact[1], 0.0, "t_frozen = t_contact");
    /* Hand: ≈ (88.0 − s_B)/1.5 s from x = 0 at 1.5 m/s, s_B ≈ 0.6 m: 58 s; within [50, 65] s
     * allows the speed loop's transient and the 1 m of the two voxel cases. */
    CHECK(wa.t_contact[1] > 50.0 && wa.t_contact[1] < 65.0, "contact after about 58 s");

    /* The contact is the nose tip of the frozen state, in an occupied voxel; one step earlier
     * the nose was in water. */
    double nose[3];
    wx_body_point(A, 1, s_B, nose);
    for (int k = 0; k < 3; k++) CHECK_ABS(wa.contact[k][1], nose[k], 1e-9, "contact = nose tip");
    unsigned char occ_now = 0, occ_prev = 1;
    shoal_world_occupied(mount, 1, &wa.contact[0][1], &wa.contact[1][1], &wa.contact[2][1],
                         &occ_now);
    shoal_world_occupied(mount, 1, &nose_prev[0], &nose_prev[1], &nose_prev[2], &occ_prev);
    CHECK(occ_now == 1, "contact point is in an occupied voxel");
    CHECK(occ_prev == 0, "one step before, the nose was in water");
    CHECK(wa.contact[2][1] > 29.0 && wa.contact[2][1] <= 31.0, "nose held in (29, 31] m");
    CHECK(wa.contact[0][1] >= 88.0 && wa.contact[0][1] <= 89.02,
          "contact x in [88.0, 89.02] m (hand, header)");
    CHECK(fabs(wa.contact[1][1]) < 1.0, "contact in a column next to the axis, |y| < 1 m");
    fprintf(stderr, "contact at t = %.2f s, (%.3f, %.3f, %.3f) m\n", wa.t_contact[1],
            wa.contact[0][1], wa.contact[1][1], wa.contact[2][1]);

    /* Frozen stays frozen: its state does not change over more steps. */
    const uint64_t h1 = shoal_fleet_hash_lanes(A, 1, 1);
    shoal_fleet_world_step(fa, 100);
    CHECK(shoal_fleet_hash_lanes(A, 1, 1) == h1, "frozen lane does not move");

    /* The others. */
    CHECK(va.status[0] != SHOAL_FLEET_FROZEN && va.status[2] != SHOAL_FLEET_FROZEN,
          "lanes 0 and 2 still running");
    CHECK(wa.collided[0] == 0 && wa.collided[2] == 0, "lanes 0 and 2 did not collide");
    CHECK(isnan(wa.t_contact[0]) && isnan(wa.contact[0][0]), "no contact recorded for lane 0");
    shoal_fleet_view vb;
    shoal_fleet_get_view(B, &vb);
    CHECK(vb.status[1] != SHOAL_FLEET_FROZEN && vb.pos[0][1] > 110.0,
          "without the seamount lane 1 runs on past x = 110 m");
    CHECK(va.pos[0][0] > 110.0 && va.pos[0][2] > 110.0, "lanes 0 and 2 passed the seamount");
    /* A was stepped 100 more; compare at the same time. */
    shoal_fleet_world_step(fb, 100);
    shoal_fleet_world_step(fc, 100);
    CHECK(shoal_fleet_hash_lanes(A, 0, 1) == shoal_fleet_hash_lanes(B, 0, 1),
          "lane 0 == the same lane in a world without the seamount (bit for bit)");
    CHECK(shoal_fleet_hash_lanes(A, 2, 1) == shoal_fleet_hash_lanes(B, 2, 1),
          "lane 2 == the same lane in a world without the seamount");
    CHECK(shoal_fleet_hash_lanes(A, 0, 1) == shoal_fleet_hash_lanes(C, 0, 1),
          "lane 0 == the same vehicle in a fleet without lane 1");
    CHECK(shoal_fleet_hash_lanes(A, 2, 1) == shoal_fleet_hash_lanes(C, 1, 1),
          "lane 2 == the same vehicle in a fleet without lane 1");

    shoal_fleet_world_detach(fa);
    shoal_fleet_world_detach(fb);
    shoal_fleet_world_detach(fc);
    shoal_fleet_destroy(A);
    shoal_fleet_destroy(B);
    shoal_fleet_destroy(C);
    shoal_world_destroy(flat);
    shoal_world_destroy(mount);
    free(d);
    free(e);
    free(e2);
    return shoal_test_finish("fleet world collision");
}
