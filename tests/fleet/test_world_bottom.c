/* test_world_bottom.c — bottom-following : a vehicle told to
 * hold 5 m altitude over a sloping, bumpy seabed keeps it within ±1.5 m after settling.
 *
 * How the loop closes: the world writes each lane's altitude above the seabed into the fleet's
 * altitude hook every step (shoal_fleet_world_step); the lane's mission is a waypoint with
 * altitude = 1, for which vehicle/control's LOS guidance sets the depth setpoint
 *   z_d = z + (altitude_measured − altitude_d)
 * (shoal_ctrl_guidance_step); the LQR depth loop follows z_d.
 *
 * Seabed (1 m voxels): 40 m deep at the origin, sloping down northward at 4 % (2.3°, 16 m over
 * the 400 m track), with 60 seeded Gaussian bumps of up to ±1.5 m (σ 7.5–22.5 m) over the
 * 500 m × 120 m extent (one per 1000 m², so the track crosses a bump every ~30 m), plus two
 * 2.5 m mounds and a 2 m hollow on the track itself. REMUS (vehicle/remus100.yaml), LQR on
 * every loop, 1.5 m/s, starting at 35 m depth (≈ 5 m up) at the south end, one altitude
 * waypoint 400 m north. 250 s (375 m of track, before the waypoint).
 *
 * The band ±1.5 m is the acceptance bar; "after settling" is taken as t ≥ 30 s (the published LQR 5
  * m
 * dive settles in ≈ 18 s, vehicle/MODEL.md §10). The altitude checked is the vehicle's own sensor
  * value
 * (the hook), and the sensor is checked against the OctoMap's vertical ray to one voxel along the
 * way (the grid and the ray agree to one cell by construction, world/README.md).
 */
#include "test_world_fixture.h"

int main(void) {
    shoal_world_def *d = malloc(sizeof *d);
    shoal_fleet_entry *e = malloc(sizeof *e);
    REQUIRE(d && e, "memory");
    wx_flat(d, -50, 450, -60, 60, 40);
    shoal_world_procedural *p = &d->procedural;
    p->slope[0] = 0.04;
    p->bump_count = 60;
    p->bump_height_m = 1.5;
    p->bump_radius_m = 15.0;
    p->bump_seed = 7;
    p->nmounds = 3;
    p->mounds[0] = (shoal_world_mound){110.0, 0.0, 2.5, 12.0};
    p->mounds[1] = (shoal_world_mound){230.0, 2.0, 2.5, 10.0};
    p->mounds[2] = (shoal_world_mound){310.0, -1.0, -2.0, 12.0};
    shoal_world *w = wx_world(d);

    wx_entry(e, "vehicle/remus100.yaml", 0.0, 0.0, 35.0, 0.0, 1.5, 1.5, 35.0, SHOAL_CTRL_LQR);
    e->mission.kind = SHOAL_FLEET_WAYPOINTS;
    shoal_ctrl_mission_default(&e->mission.waypoints);
    e->mission.waypoints.n = 1;
    e->mission.waypoints.wp[0] = (shoal_ctrl_waypoint){400.0, 0.0, 5.0, 1, 1.5};
    shoal_fleet *f = wx_fleet(e, 1, 1);
    shoal_fleet_world *fw = wx_attach(f, w, NULL);
    shoal_fleet_view v;
    shoal_fleet_get_view(f, &v);
    const double *alt = shoal_fleet_altitude(f);

    const double settle_s = 30.0, dt = shoal_fleet_dt(f);
    const unsigned steps = 25000;
    double worst = 0.0, worst_t = 0.0, sum2 = 0.0, ray_worst = 0.0, zmin = 1e9, zmax = -1e9;
    size_t nsum = 0, nray = 0;
    for (unsigned s = 1; s <= steps; s++) {
        shoal_fleet_world_step(fw, 1);
        const double t = s * dt;
        if (t < settle_s) continue;
        const double err_m = alt[0] - 5.0;
        if (!(fabs(err_m) <= worst)) {
            worst = fabs(err_m);
            worst_t = t;
        }
        sum2 += err_m * err_m;
        nsum++;
        if (v.pos[2][0] < zmin) zmin = v.pos[2][0];
        if (v.pos[2][0] > zmax) zmax = v.pos[2][0];
        if (s % 100 == 0) { /* the sensor against the ray, once a second */
            double r;
            shoal_world_altitude_ray(w, 1, &v.pos[0][0], &v.pos[1][0], &v.pos[2][0], &r);
            if (!(fabs(r - alt[0]) <= ray_worst)) ray_worst = fabs(r - alt[0]);
            nray++;
        }
    }
    shoal_fleet_world_stats st;
    shoal_fleet_world_get_stats(fw, &st);
    fprintf(stderr,
            "bottom-following over %.0f m of track: |altitude − 5 m| max %.3f m (at t = %.1f s), "
            "rms %.3f m; depth %.2f–%.2f m; sensor vs ray max %.3f m over %zu samples\n",
            v.pos[0][0], worst, worst_t, sqrt(sum2 / (double)nsum), zmin, zmax, ray_worst, nray);
    REQUIRE(v.status[0] != SHOAL_FLEET_FROZEN, "the vehicle is still running (no collision)");
    /* A sanity bound, not a physics number: most (80 %) of the 375 m 1.5 m/s would cover. */
    CHECK(v.pos[0][0] > 300.0, "it covered most of the track (> 300 m north in 250 s)");
    CHECK(zmax - zmin > 10.0, "it followed the slope down (depth range > 10 m of the 16 m)");
    CHECK_ABS(worst, 0.0, 1.5, "|altitude − 5 m| <= 1.5 m after settling");
    CHECK(ray_worst <= 1.0, "sensor within one voxel of the OctoMap ray");
    CHECK(st.collided == 0, "no collision");

    shoal_fleet_world_detach(fw);
    shoal_fleet_destroy(f);
    shoal_world_destroy(w);
    free(d);
    free(e);
    return shoal_test_finish("fleet world bottom-following");
}
