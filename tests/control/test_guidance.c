/* test_guidance.c — line-of-sight guidance, acceptance, mission status, and the square of four
 * waypoints at 30 m flown by the StarFish-style default vehicle under each scheme. */
#include "shoal_test.h"

#include "vehicle/control/shoal_ctrl.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static void test_los(void) {
    shoal_ctrl_mission m;
    shoal_ctrl_mission_default(&m);
    m.n = 2;
    m.wp[0] = (shoal_ctrl_waypoint){30, 0, 5, 0, 0};
    m.wp[1] = (shoal_ctrl_waypoint){30, 30, 8, 0, 1.2};
    shoal_ctrl_guidance g;
    const double p0[3] = {0, 0, 0};
    shoal_ctrl_guidance_reset(&m, &g, p0, 0.0);
    shoal_ctrl_setpoint sp;
    /* On leg (0,0) → (30,0) at (10, 5): α = 0, e = +5 (right of track), ψ_d = atan2(−5, 10). */
    const double p1[3] = {10, 5, 2};
    shoal_ctrl_guidance_step(&m, &g, p1, -1, 1, 0.01, &sp);
    CHECK_ABS(sp.psi_rad, atan2(-5.0, 10.0), 1e-15, "LOS heading -26.57 deg");
    CHECK_ABS(g.xtrack_m, 5.0, 1e-15, "cross-track +5 m");
    CHECK_ABS(sp.z_m, 5.0, 0, "depth of the waypoint");
    CHECK_ABS(sp.u_m_s, 1.5, 0, "mission speed");
    /* 2 m from the first waypoint (inside 3 m): reached, next leg (30,0) → (30,30): α = 90°;
     * at (28, 1): e = −(28 − 30)·1 + (1 − 0)·0 = 2, ψ_d = 90° + atan2(−2, 10). */
    const double p2[3] = {28, 1, 5};
    shoal_ctrl_guidance_step(&m, &g, p2, -1, 1, 0.01, &sp);
    CHECK(g.leg == 1, "advanced to the second waypoint");
    CHECK_ABS(sp.psi_rad, 90 * DEG + atan2(-2.0, 10.0), 1e-14, "LOS on the second leg");
    CHECK_ABS(sp.u_m_s, 1.2, 0, "leg speed");
    CHECK_ABS(sp.z_m, 8.0, 0, "second depth");
    /* Overrun the last waypoint 5 m to its side: missed → failed. */
    const double p3[3] = {35, 31, 8};
    shoal_ctrl_guidance_step(&m, &g, p3, -1, 1, 0.01, &sp);
    CHECK(g.status == SHOAL_MISSION_FAILED && g.missed == 1, "missed waypoint: failed");
    CHECK(!strcmp(shoal_ctrl_mission_status_name(g.status), "failed"), "status name");

    /* Altitude: waypoint asks 5 m above the seabed; at z = 20 with 8 m measured, z_d = 23. */
    m.n = 1;
    m.wp[0] = (shoal_ctrl_waypoint){100, 0, 5, 1, 0};
    shoal_ctrl_guidance_reset(&m, &g, p0, 0.0);
    const double p4[3] = {0, 0, 20};
    shoal_ctrl_guidance_step(&m, &g, p4, 8.0, 1, 0.01, &sp);
    CHECK_ABS(sp.z_m, 23.0, 1e-15, "altitude setpoint");
    /* A bad state: diverged. */
    shoal_ctrl_guidance_step(&m, &g, p4, 8.0, 0, 0.01, &sp);
    CHECK(g.status == SHOAL_MISSION_DIVERGED, "bad state: diverged");
    /* Timeout. */
    m.timeout_s = 0.015;
    shoal_ctrl_guidance_reset(&m, &g, p0, 0.0);
    shoal_ctrl_guidance_step(&m, &g, p4, -1, 1, 0.01, &sp);
    CHECK(g.status == SHOAL_MISSION_ACTIVE, "active before the timeout");
    shoal_ctrl_guidance_step(&m, &g, p4, -1, 1, 0.01, &sp);
    CHECK(g.status == SHOAL_MISSION_FAILED, "timed out: failed");
    /* Cross-track beyond the limit: diverged. */
    m.timeout_s = 0;
    shoal_ctrl_guidance_reset(&m, &g, p0, 0.0);
    const double p5[3] = {10, 60, 0};
    shoal_ctrl_guidance_step(&m, &g, p5, -1, 1, 0.01, &sp);
    CHECK(g.status == SHOAL_MISSION_DIVERGED, "60 m off track: diverged");
}

#define CAP 40000
static shoal_ctrl_sample samples[CAP];

static void test_square(void) {
    static shoal_vehicle_def def;
    static shoal_vehicle v;
    shoal_error err = {0};
    REQUIRE(shoal_vehicle_def_load("vehicle/starfish_ctd.yaml", &def, &err) == SHOAL_OK &&
                shoal_vehicle_assemble(&def, &v, &err) == SHOAL_OK,
            "load starfish_ctd");
    shoal_ctrl_mission m;
    shoal_ctrl_mission_default(&m);
    m.n = 4;
    m.wp[0] = (shoal_ctrl_waypoint){30, 0, 5, 0, 0};
    m.wp[1] = (shoal_ctrl_waypoint){30, 30, 5, 0, 0};
    m.wp[2] = (shoal_ctrl_waypoint){0, 30, 5, 0, 0};
    m.wp[3] = (shoal_ctrl_waypoint){0, 0, 5, 0, 0};
    m.timeout_s = 300;
    for (int sc = SHOAL_CTRL_PID; sc <= SHOAL_CTRL_FL; sc++) {
        shoal_ctrl_config cfg;
        shoal_ctrl_config_default(&cfg);
        for (int i = 0; i < SHOAL_CTRL_NLOOP; i++) cfg.scheme[i] = sc;
        /* Retuned PID (the published integral gains are unstable here: test_closed_loop.c). */
        cfg.pid.depth_ki2 = 0.1;
        cfg.pid.depth_kd2 = 0.5;
        cfg.pid.heading_ki = 0.05;
        cfg.pid.heading_kd = 1.0;
        shoal_ctrl_design d;
        REQUIRE(shoal_ctrl_design_make(&v, &cfg, &d, &err) == SHOAL_OK, "design");
        shoal_ctrl_run_def r;
        shoal_ctrl_run_def_default(&r);
        r.duration_s = 400;
        r.x0[7] = 1.5;
        shoal_ctrl_thrust_to_rate(&v, 1.5, d.lin.T_trim_N, &r.act0.n_rps);
        shoal_ctrl_run_result res;
        shoal_ctrl_guidance g;
        REQUIRE(shoal_ctrl_run_mission(&v, &d, &r, &m, samples, CAP, &res, &g, &err) == SHOAL_OK,
                "run mission");
        printf("square 4 x 30 m, %-3s: %s in %.1f s, cross-track max %.2f m, rms %.2f m, "
               "missed %zu\n",
               shoal_ctrl_scheme_name(sc), shoal_ctrl_mission_status_name(g.status), res.t_end_s,
               g.max_xtrack_m, sqrt(g.sum_xtrack2 / (g.n_xtrack > 0 ? g.n_xtrack : 1)), g.missed);
        CHECK(g.status == SHOAL_MISSION_REACHED, "square completed");
        CHECK(!res.diverged, "no divergence");
    }
}

int main(void) {
    test_los();
    test_square();
    return shoal_test_finish("control_test_guidance");
}
