/* fleet_fixture.h — fleets the fleet tests share: the five StarFish-style configurations of
 * vehicle/ with a dive-and-turn mission, and the comparison of a lane with its reference. */
#ifndef FLEET_FIXTURE_H
#define FLEET_FIXTURE_H

#include <string.h>

#include "fleet/shoal_fleet.h"
#include "shoal_test.h"

static const double FX_PI = 3.14159265358979323846;

static const char *const fx_files[5] = {"vehicle/starfish_ctd.yaml",
                                        "vehicle/starfish_sidescan.yaml",
                                        "vehicle/starfish_sonar.yaml", "vehicle/starfish_long.yaml",
                                        "vehicle/starfish_modem.yaml"};

/* An entry of `count` vehicles from `path`, every loop in `scheme`: start at 2 m depth,
 * 1.5 m/s, heading h0; a schedule that dives to 5 m at t = 0 and turns to h0 + 90° at t = 20 s
 * (the published experiments' 5 m dive and 90° turn, vehicle/MODEL.md §10, back to back). */
static inline void fx_entry(shoal_fleet_entry *e, const char *path, unsigned count,
                            shoal_ctrl_scheme scheme, double h0_rad, double north_m) {
    shoal_error err;
    char buf[1024];
    memset(e, 0, sizeof *e);
    shoal_fleet_entry_default(e);
    if (shoal_vehicle_def_load(path, &e->vehicle, &err)) {
        fprintf(stderr, "%s\n", shoal_error_format(&err, buf, sizeof buf));
        exit(1);
    }
    e->count = count;
    for (int k = 0; k < SHOAL_CTRL_NLOOP; k++) e->control.scheme[k] = scheme;
    e->start.origin_m[0] = north_m;
    e->start.origin_m[2] = 2.0;
    e->start.spacing_m[0] = 5.0;
    e->start.spacing_m[1] = 5.0;
    e->start.columns = 8;
    e->start.heading_rad = h0_rad;
    e->start.speed_m_s = 1.5;
    e->mission.kind = SHOAL_FLEET_SCHEDULE;
    e->mission.schedule.n = 2;
    e->mission.schedule.t_s[0] = 0.0;
    e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.5, 5.0, h0_rad};
    e->mission.schedule.t_s[1] = 20.0;
    e->mission.schedule.sp[1] = (shoal_ctrl_setpoint){1.5, 5.0, h0_rad + 0.5 * FX_PI};
}

/* The entry's mission becomes a 30 m square of waypoints at 5 m depth, relative to each start
 * (as in tests/control/test_guidance.c). */
static inline void fx_square_mission(shoal_fleet_entry *e) {
    shoal_ctrl_mission *m = &e->mission.waypoints;
    e->mission.kind = SHOAL_FLEET_WAYPOINTS;
    e->mission.relative = 1;
    m->n = 4;
    const double sq[4][2] = {{30, 0}, {30, 30}, {0, 30}, {0, 0}};
    for (int w = 0; w < 4; w++) m->wp[w] = (shoal_ctrl_waypoint){sq[w][0], sq[w][1], 5.0, 0, 0.0};
}

static inline shoal_fleet *fx_create(shoal_fleet_def *def) {
    shoal_error err;
    char buf[1024];
    shoal_fleet *f = NULL;
    if (shoal_fleet_create(def, &f, &err)) {
        fprintf(stderr, "fleet: %s\n", shoal_error_format(&err, buf, sizeof buf));
        exit(1);
    }
    return f;
}

/* 1 if lane i of f and reference r hold the same bits: state, actuators, commands, setpoints,
 * the controller's and the guidance's whole structs, status. */
static inline int fx_lane_equals(const shoal_fleet *f, size_t i, const shoal_fleet_ref *r) {
    static shoal_fleet_ref q;
    shoal_fleet_ref_from_lane(f, i, &q);
    return memcmp(q.x, r->x, sizeof q.x) == 0 && memcmp(&q.act, &r->act, sizeof q.act) == 0 &&
           memcmp(&q.cmd, &r->cmd, sizeof q.cmd) == 0 && memcmp(&q.sp, &r->sp, sizeof q.sp) == 0 &&
           memcmp(&q.ctrl, &r->ctrl, sizeof q.ctrl) == 0 &&
           memcmp(&q.guid, &r->guid, sizeof q.guid) == 0 && q.status == r->status &&
           q.reason == r->reason;
}

/* Largest |difference| between lane i and r over the 13 states (for messages). */
static inline double fx_lane_diff(const shoal_fleet *f, size_t i, const shoal_fleet_ref *r) {
    double x[SHOAL_NSTATE], d = 0.0;
    shoal_fleet_get_lane(f, i, x, NULL);
    for (int k = 0; k < SHOAL_NSTATE; k++) {
        double e = fabs(x[k] - r->x[k]);
        if (!(e <= d)) d = e;
    }
    return d;
}

/* A navigation test's entry: count lanes of starfish_ctd 20 m apart at 5 m depth holding 1.5 m/s,
 * 5 m and heading psi_d, with the suite su in its navigation module (every other module's
 * sensors removed), navigation mode and seed. */
static inline void fx_nav_entry(shoal_fleet_entry *e, unsigned count, const shoal_sensor_suite *su,
                                shoal_nav_mode mode, double psi_d, uint64_t seed) {
    fx_entry(e, "vehicle/starfish_ctd.yaml", count, SHOAL_CTRL_LQR, 0.0, 0.0);
    e->start.origin_m[2] = 5.0;
    e->start.spacing_m[0] = e->start.spacing_m[1] = 20.0;
    e->start.columns = 20;
    e->mission.schedule.n = 1;
    e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.5, 5.0, psi_d};
    for (size_t m = 0; m < e->vehicle.nmod; m++) memset(&e->vehicle.mods[m].sensors, 0, sizeof *su);
    e->vehicle.mods[1].sensors = *su;
    e->navigation = mode;
    e->nav_seed = seed;
}

/* The fleet of that one entry, blocks of 8 on `threads` threads, every lane 20 m above the
 * seabed (inside the DVL's bottom lock). */
static inline shoal_fleet *fx_nav_fleet(shoal_fleet_entry *e, unsigned threads) {
    shoal_fleet_def def;
    shoal_error err;
    shoal_fleet_def_default(&def);
    def.threads = threads;
    def.block = 8;
    REQUIRE(shoal_fleet_def_add(&def, e, &err) == SHOAL_OK, "entry");
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_def_free(&def);
    double *alt = shoal_fleet_altitude(f);
    for (size_t i = 0; i < shoal_fleet_size(f); i++) alt[i] = 20.0;
    return f;
}

#endif
