/* test_nav_suite.c — what a navigating lane needs of its suite, through the C API: the checks the
 * fleet and scenario files make (shoal_nav_suite_lacks, one checker for every front end).
 *   1. shoal_fleet_create refuses an entry on dead_reckoning or ekf whose modules declare an
 *      AHRS but neither a DVL nor a speed sensor (nothing to integrate), naming the entry, the
 *      vehicle and what is missing; nothing is built. A DVL alone or a speed sensor alone is a
 *      velocity source; on the truth nothing is needed.
 *   2. shoal_fleet_reconfigure refuses to leave a navigating lane without a velocity source (the
 *      lane untouched: same configuration, same bits), accepts losing the DVL when a speed
 *      estimate stays (the navigation then integrates the speed through the water: velocity
 *      source 0) and losing the AHRS (the heading then taken as exact), and lets a lane on the
 *      truth lose everything.
 */
#include "fleet_fixture.h"

/* The sensors `has` (SHOAL_SENSOR_* bits), perfect; a DVL locked 0.5-50 m at 5 Hz. */
static shoal_sensor_suite suite(unsigned has) {
    shoal_sensor_suite s;
    memset(&s, 0, sizeof s);
    s.has = has;
    s.dvl_range_min_m = 0.5;
    s.dvl_range_max_m = 50.0;
    s.dvl_rate_Hz = 5.0;
    s.dvl_beyond = SHOAL_DVL_BEYOND_WATER_TRACK;
    return s;
}

/* shoal_fleet_create of one entry of the suite su (in the navigation module, every other
 * module's sensors removed) and mode: its status, the message in msg. */
static shoal_status create_with(unsigned has, shoal_nav_mode mode, char *msg, size_t n) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = suite(has);
    fx_nav_entry(&e, 2, &su, mode, 0.0, 12345);
    shoal_fleet_def def;
    shoal_error err;
    shoal_fleet_def_default(&def);
    snprintf(def.name, sizeof def.name, "suites");
    REQUIRE(shoal_fleet_def_add(&def, &e, &err) == SHOAL_OK, "entry");
    shoal_fleet *f = (shoal_fleet *)&def; /* must be set to NULL on failure */
    memset(&err, 0, sizeof err);
    const shoal_status st = shoal_fleet_create(&def, &f, &err);
    snprintf(msg, n, "%s", err.msg);
    if (st) CHECK(f == NULL, "nothing built on failure");
    shoal_fleet_destroy(st ? NULL : f);
    shoal_fleet_def_free(&def);
    return st;
}

static void test_create(void) {
    char msg[512];
    const shoal_nav_mode modes[2] = {SHOAL_NAV_DEAD_RECKONING, SHOAL_NAV_EKF};
    for (int m = 0; m < 2; m++) {
        const char *name = shoal_nav_mode_name(modes[m]);
        printf("create, navigation %s:\n", name);
        CHECK(create_with(SHOAL_SENSOR_AHRS, modes[m], msg, sizeof msg) == SHOAL_ERR_MISSING,
              "an AHRS and no velocity source refused");
        char want[256];
        snprintf(want, sizeof want,
                 "fleet suites: entry 1 (starfish_ctd): navigation %s needs a velocity source: "
                 "none of its modules declares a dvl or a speed sensor",
                 name);
        CHECK(strstr(msg, want) != NULL, "the message names entry, vehicle and what is missing");
        if (!strstr(msg, want)) fprintf(stderr, "  got '%s'\n  want '%s'\n", msg, want);
        /* the heading first, as the file readers report it */
        CHECK(create_with(SHOAL_SENSOR_DVL, modes[m], msg, sizeof msg) == SHOAL_ERR_MISSING &&
                  strstr(msg, "needs a heading: none of its modules declares an ahrs sensor"),
              "no AHRS refused");
        CHECK(create_with(SHOAL_SENSOR_AHRS | SHOAL_SENSOR_DVL, modes[m], msg, sizeof msg) ==
                  SHOAL_OK,
              "an AHRS and a DVL builds");
        CHECK(create_with(SHOAL_SENSOR_AHRS | SHOAL_SENSOR_SPEED, modes[m], msg, sizeof msg) ==
                  SHOAL_OK,
              "an AHRS and a speed sensor builds");
    }
    CHECK(create_with(0, SHOAL_NAV_TRUTH, msg, sizeof msg) == SHOAL_OK,
          "on the truth no sensor is needed");
}

/* Lane 0 of a fleet of two on mode, its navigation module's suite `has`, reconfigured to the
 * same vehicle with that module's suite `to`: the status, and whether lane 0 was left as it was
 * (on failure) or carries the new suite (on success). */
static shoal_status reconfigure_to(shoal_nav_mode mode, unsigned has, unsigned to, char *msg,
                                   size_t n, int *vsrc_after) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = suite(has);
    fx_nav_entry(&e, 2, &su, mode, 0.0, 777);
    shoal_fleet *f = fx_nav_fleet(&e, 1);
    shoal_fleet_step(f, 200); /* 2 s: the filter has started */
    shoal_vehicle_def *nd = malloc(sizeof *nd);
    REQUIRE(nd, "def");
    *nd = *shoal_fleet_lane_def(f, 0);
    nd->mods[1].sensors = suite(to);
    const uint64_t h0 = shoal_fleet_hash(f);
    const unsigned had = shoal_fleet_lane_vehicle(f, 0)->v.sensors.has;
    shoal_error err;
    memset(&err, 0, sizeof err);
    const shoal_status st = shoal_fleet_reconfigure(f, 0, nd, &err);
    snprintf(msg, n, "%s", err.msg);
    const unsigned now = shoal_fleet_lane_vehicle(f, 0)->v.sensors.has;
    if (st) {
        CHECK(shoal_fleet_hash(f) == h0 && now == had, "refused: the lane is untouched");
    } else {
        CHECK(now == to, "accepted: the lane's suite is the new one");
    }
    shoal_fleet_step(f, 200);
    shoal_fleet_nav nv;
    shoal_fleet_get_nav(f, 0, &nv);
    *vsrc_after = nv.vsrc;
    free(nd);
    shoal_fleet_destroy(f);
    return st;
}

static void test_reconfigure(void) {
    char msg[512];
    int vsrc = -9;
    const unsigned A = SHOAL_SENSOR_AHRS, D = SHOAL_SENSOR_DVL, S = SHOAL_SENSOR_SPEED;
    const shoal_nav_mode modes[2] = {SHOAL_NAV_DEAD_RECKONING, SHOAL_NAV_EKF};
    for (int m = 0; m < 2; m++) {
        const char *name = shoal_nav_mode_name(modes[m]);
        printf("reconfigure, navigation %s:\n", name);
        CHECK(reconfigure_to(modes[m], A | D, A, msg, sizeof msg, &vsrc) == SHOAL_ERR_MISSING,
              "dropping the only velocity source refused");
        char want[256];
        snprintf(want, sizeof want,
                 "reconfigure: vehicle 0 navigates (%s) and would be left without a velocity "
                 "source: none of the modules of starfish_ctd declares a dvl or a speed sensor; "
                 "vehicle unchanged",
                 name);
        CHECK(strstr(msg, want) != NULL, "the reason");
        if (!strstr(msg, want)) fprintf(stderr, "  got '%s'\n  want '%s'\n", msg, want);
        /* still on its DVL, locked at 20 m (velocity source 2, fleet_internal.h) */
        CHECK(vsrc == 2, "still navigating on its DVL (vsrc 2)");
        CHECK(reconfigure_to(modes[m], A | D | S, A | S, msg, sizeof msg, &vsrc) == SHOAL_OK,
              "the DVL dropped with a speed sensor kept");
        CHECK(vsrc == 0, "then on the speed through the water (vsrc 0)");
        CHECK(reconfigure_to(modes[m], A | D, D, msg, sizeof msg, &vsrc) == SHOAL_OK,
              "the AHRS may go");
    }
    CHECK(reconfigure_to(SHOAL_NAV_TRUTH, A | D, 0, msg, sizeof msg, &vsrc) == SHOAL_OK,
          "on the truth a lane may lose every sensor");
}

int main(void) {
    test_create();
    test_reconfigure();
    return shoal_test_finish("fleet_test_nav_suite");
}
