#define _DEFAULT_SOURCE /* mkdtemp */
/* test_fleet_io.c — fleet files: the documented example loads with the values it states, and each kind
 * of mistake is refused with file:line:column and the key or value named (CONTRIBUTING.md §6, §11).
 * The bad files are written to a temporary folder by this test; the vehicle they name is the
 * repository's vehicle/starfish_ctd.yaml (tests run from the repository root). */
#include <unistd.h>

#include "fleet_fixture.h"
#include "catalogue_fixture.h"

static char tmpdir[256];

static shoal_status load_text(const char *text, shoal_fleet_def *def, shoal_error *err) {
    char path[512];
    snprintf(path, sizeof path, "%s/fleet.yaml", tmpdir);
    FILE *fp = fopen(path, "w");
    REQUIRE(fp != NULL, "write the temporary fleet file");
    fputs(text, fp);
    fclose(fp);
    return shoal_fleet_def_load(path, def, err);
}

static void test_example(void) {
    shoal_fleet_def def;
    shoal_error err;
    char buf[1024];
    shoal_status st = shoal_fleet_def_load("fleet/mixed_fleet.yaml", &def, &err);
    if (st) fprintf(stderr, "%s\n", shoal_error_format(&err, buf, sizeof buf));
    REQUIRE(st == SHOAL_OK, "fleet/mixed_fleet.yaml loads");
    /* The values written in the file. */
    CHECK(def.nentries == 5, "5 entries");
    unsigned n = 0;
    for (size_t k = 0; k < def.nentries; k++) n += def.entries[k].count;
    CHECK(n == 40 + 30 + 20 + 20 + 18, "128 vehicles");
    CHECK_ABS(def.dt_s, 0.01, 0.0, "dt 0.01 s");
    CHECK_ABS(def.duration_s, 120.0, 0.0, "duration 120 s");
    CHECK_ABS(def.log_every_s, 1.0, 0.0, "log every 1 s");
    CHECK(def.log_vehicles == 50, "log 50 vehicles");
    const shoal_fleet_entry *e0 = &def.entries[0], *e1 = &def.entries[1];
    CHECK(e0->mission.kind == SHOAL_FLEET_SCHEDULE && e0->mission.schedule.n == 3, "schedule of 3");
    CHECK_ABS(e0->mission.schedule.sp[1].psi_rad, 0.5 * FX_PI, 1e-15, "90 deg -> pi/2 rad");
    CHECK_ABS(e0->mission.schedule.t_s[2], 60.0, 0.0, "third setpoint at 60 s");
    CHECK(e1->mission.kind == SHOAL_FLEET_WAYPOINTS && e1->mission.waypoints.n == 4 &&
              e1->mission.relative == 1,
          "four relative waypoints");
    CHECK_ABS(e1->mission.waypoints.wp[2].z_m, 8.0, 0.0, "waypoint 3 depth 8 m");
    CHECK_ABS(e1->mission.waypoints.wp[2].u_m_s, 1.2, 0.0, "waypoint 3 speed 1.2 m/s");
    CHECK(e1->control.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_PID &&
              e1->control.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_LQR,
          "a scheme per loop");
    CHECK_ABS(e1->start.heading_rad, 0.5 * FX_PI, 1e-15, "start heading 90 deg");
    CHECK(def.entries[2].control.scheme[0] == SHOAL_CTRL_FL, "fl");
    shoal_fleet *f = NULL;
    st = shoal_fleet_create(&def, &f, &err);
    if (st) fprintf(stderr, "%s\n", shoal_error_format(&err, buf, sizeof buf));
    CHECK(st == SHOAL_OK && shoal_fleet_size(f) == 128, "the example builds a fleet of 128");
    if (f) {
        /* Vehicle 9 of entry 0: row 1, column 1 of 8 columns spaced 10 m → (10, 10, 2) m. */
        double x[SHOAL_NSTATE];
        shoal_fleet_get_lane(f, 9, x, NULL);
        CHECK(x[0] == 10.0 && x[1] == 10.0 && x[2] == 2.0, "start rule: lane 9 at (10, 10, 2)");
    }
    shoal_fleet_destroy(f);
    shoal_fleet_def_free(&def);
}

/* Each bad file: the status and where the error points. */
static void bad(const char *text, shoal_status want, int line, const char *needle) {
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    shoal_error err;
    memset(&err, 0, sizeof err);
    char buf[1024];
    const shoal_status st = load_text(text, &def, &err);
    shoal_error_format(&err, buf, sizeof buf);
    char what[1400];
    snprintf(what, sizeof what, "refused with %s at line %d naming '%s' (got %s: %s)",
             shoal_status_str(want), line, needle, shoal_status_str(st), buf);
    CHECK(st == want && err.line == line && strstr(buf, needle) != NULL && err.column > 0, what);
    CHECK(def.entries == NULL, "def untouched on failure");
}

#define HEAD "fleet: bad\nentries:\n  - vehicle: %s/vehicle/starfish_ctd.yaml\n"

static void test_bad(void) {
    char cwd[512], t[2048];
    REQUIRE(getcwd(cwd, sizeof cwd) != NULL, "cwd");
    snprintf(t, sizeof t,
             "fleet: bad\ndtt: 0.01\nentries:\n  - vehicle: %s/vehicle/starfish_ctd.yaml\n", cwd);
    bad(t, SHOAL_ERR_UNKNOWN, 2, "dtt");
    snprintf(t, sizeof t, HEAD "    count: 0\n", cwd);
    bad(t, SHOAL_ERR_RANGE, 4, "count");
    snprintf(t, sizeof t, HEAD "    count: 2.5\n", cwd);
    bad(t, SHOAL_ERR_RANGE, 4, "whole");
    snprintf(t, sizeof t, HEAD "    control: lqg\n", cwd);
    bad(t, SHOAL_ERR_UNKNOWN, 4, "lqg");
    snprintf(t, sizeof t,
             HEAD "    schedule:\n      - {t_s: 0, speed_m_s: 1, depth_m: 5, heading_deg: 0}\n"
                  "      - {t_s: 0, speed_m_s: 1, depth_m: 5, heading_deg: 0}\n",
             cwd);
    bad(t, SHOAL_ERR_RANGE, 6, "increase");
    snprintf(t, sizeof t,
             HEAD "    schedule:\n      - {t_s: 0, speed_m_s: 9, depth_m: 5, heading_deg: 0}\n",
             cwd);
    bad(t, SHOAL_ERR_RANGE, 5, "speed_m_s");
    snprintf(t, sizeof t, HEAD "    start: {origin_m: [0, 0, .nan]}\n", cwd);
    bad(t, SHOAL_ERR_RANGE, 4, "origin_m");
    /* [north, east] keeps the previous point's depth; the first has none to keep */
    snprintf(t, sizeof t, HEAD "    waypoints: {points: [[1, 2]]}\n", cwd);
    bad(t, SHOAL_ERR_MISSING, 4, "depth_m");
    snprintf(t, sizeof t, HEAD "    waypoints: {points: [[1, 2, 3], [4, 5, 1001]]}\n", cwd);
    bad(t, SHOAL_ERR_RANGE, 4, "depth");
    snprintf(t, sizeof t,
             HEAD "    schedule: [{t_s: 0, speed_m_s: 1, depth_m: 5, heading_deg: 0}]\n"
                  "    waypoints: {points: [[1, 2, 3]]}\n",
             cwd);
    bad(t, SHOAL_ERR_INVALID, 5, "not both");
    snprintf(t, sizeof t,
             "fleet: bad\nblock: 12\nentries:\n  - vehicle: %s/vehicle/starfish_ctd.yaml\n", cwd);
    bad(t, SHOAL_ERR_RANGE, 2, "multiple of 8");
    bad("fleet: bad\nentries:\n  - count: 3\n", SHOAL_ERR_MISSING, 3, "vehicle");
    /* Reference shaping (vehicle/control's shoal_ctrl_shaping_parse): ranges and form. */
    snprintf(t, sizeof t,
             "fleet: bad\nentries:\n  - vehicle: %s/vehicle/starfish_ctd.yaml\n"
             "    control: {speed: lqr, shaping: {turn_rate_deg_s: 0}}\n",
             cwd);
    bad(t, SHOAL_ERR_RANGE, 4, "turn_rate_deg_s");
    snprintf(t, sizeof t,
             "fleet: bad\nentries:\n  - vehicle: %s/vehicle/starfish_ctd.yaml\n"
             "    control: {shaping: sometimes}\n",
             cwd);
    bad(t, SHOAL_ERR_INVALID, 4, "shaping");
    /* navigation: a word or {mode, aiding} (fleet/fleet_nav.c's shoal_nav_from_node) */
    snprintf(t, sizeof t, HEAD "    navigation: kalman\n", cwd);
    bad(t, SHOAL_ERR_UNKNOWN, 4, "kalman");
    snprintf(t, sizeof t, HEAD "    navigation: {mode: ekf, aiding: [gps, sonar]}\n", cwd);
    bad(t, SHOAL_ERR_UNKNOWN, 4, "sonar");
    snprintf(t, sizeof t, HEAD "    navigation: {mode: dead_reckoning, aiding: [gps]}\n", cwd);
    bad(t, SHOAL_ERR_INVALID, 4, "only an ekf");
    snprintf(t, sizeof t, HEAD "    navigation: {aiding: [gps]}\n", cwd);
    bad(t, SHOAL_ERR_MISSING, 4, "mode");
    /* the suite each mode needs (shoal_nav_check_suite), at the entry's navigation: a heading
     * (the CTD vehicle without its navigation section has no AHRS), and a velocity source (a
     * catalogue whose navigation section has no DVL and whose tail has no speed sensor) */
    {
        char veh[1024];
        snprintf(veh, sizeof veh, "%s/blind.yaml", tmpdir);
        REQUIRE(shoal_test_blind_vehicle(cwd, veh) == 0, "vehicle file");
        snprintf(t, sizeof t, "fleet: bad\nentries:\n  - vehicle: %s\n    navigation: ekf\n", veh);
        bad(t, SHOAL_ERR_MISSING, 4,
            "field 'navigation': ekf needs a heading, but vehicle 'blind'");
        REQUIRE(shoal_test_catalogue_without(cwd, tmpdir, 1, veh, sizeof veh) == 0,
                "catalogue without velocity");
        snprintf(t, sizeof t, "fleet: bad\nentries:\n  - vehicle: %s\n    navigation: ekf\n", veh);
        bad(t, SHOAL_ERR_MISSING, 4,
            "field 'navigation': ekf needs a velocity source, but vehicle 'novel' has no module "
            "declaring a dvl or a speed sensor");
        snprintf(t, sizeof t,
                 "fleet: bad\nentries:\n  - vehicle: %s\n    navigation: {mode: dead_reckoning}\n",
                 veh);
        bad(t, SHOAL_ERR_MISSING, 4, "dead_reckoning needs a velocity source");
        /* on the truth it loads: nothing is integrated */
        shoal_fleet_def def;
        shoal_fleet_def_default(&def);
        shoal_error err;
        snprintf(t, sizeof t, "fleet: ok\nentries:\n  - vehicle: %s\n    navigation: truth\n", veh);
        CHECK(load_text(t, &def, &err) == SHOAL_OK, "navigation: truth needs no sensor");
        shoal_fleet_def_free(&def);
    }
    /* and a good one: the entry's mode and aiding bits */
    {
        shoal_fleet_def def;
        shoal_fleet_def_default(&def);
        shoal_error err;
        snprintf(t, sizeof t, HEAD "    navigation: {mode: ekf, aiding: [ranging, gps]}\n", cwd);
        REQUIRE(load_text(t, &def, &err) == SHOAL_OK, "navigation map loads");
        CHECK(def.entries[0].navigation == SHOAL_NAV_EKF &&
                  def.entries[0].nav_aiding == (SHOAL_NAV_AID_GPS | SHOAL_NAV_AID_RANGING),
              "navigation: ekf with gps and ranging");
        shoal_fleet_def_free(&def);
    }
    /* kind: auv | surface (shoal_fleet_kind_of over the vehicle files' reader; the scenario
     * groups' rule too) */
    snprintf(t, sizeof t, HEAD "    kind: boat\n", cwd);
    bad(t, SHOAL_ERR_UNKNOWN, 4, "field 'kind': 'boat' (auv or surface)");
    snprintf(t, sizeof t, HEAD "    kind: [surface]\n", cwd);
    bad(t, SHOAL_ERR_INVALID, 4, "field 'kind'");
    /* a surface craft has no depth loop: a depth law named for it is refused, not ignored */
    snprintf(t, sizeof t, HEAD "    kind: surface\n    control: {scheme: {depth: pid}}\n", cwd);
    bad(t, SHOAL_ERR_INVALID, 5, "field 'depth': a surface vehicle (kind: surface) has no depth");
    snprintf(t, sizeof t, HEAD "    kind: surface\n    control: {depth: lqr}\n", cwd);
    bad(t, SHOAL_ERR_INVALID, 5, "field 'depth': a surface vehicle");
    {
        /* a surface entry: a planar craft (vehicle.surface), its depth loop off, its start on
         * the surface whatever start.origin_m says; its other loops as given */
        shoal_fleet_def def;
        shoal_fleet_def_default(&def);
        shoal_error err;
        snprintf(t, sizeof t,
                 HEAD "    kind: surface\n    start: {origin_m: [0, 0, 4]}\n"
                      "    control: {scheme: pid}\n",
                 cwd);
        REQUIRE(load_text(t, &def, &err) == SHOAL_OK, "kind: surface loads");
        const shoal_fleet_entry *e = &def.entries[0];
        CHECK(e->vehicle.surface == 1, "kind: surface: a surface craft");
        CHECK(e->control.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_OFF &&
                  e->control.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_PID &&
                  e->control.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_PID,
              "kind: surface: depth loop off, speed and heading as given");
        CHECK(e->start.origin_m[2] == 0.0, "kind: surface: starts at z = 0");
        shoal_fleet_def_free(&def);
        snprintf(t, sizeof t, HEAD "    kind: auv\n", cwd);
        REQUIRE(load_text(t, &def, &err) == SHOAL_OK, "kind: auv loads");
        CHECK(def.entries[0].vehicle.surface == 0 &&
                  def.entries[0].control.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_LQR,
              "kind: auv: a free vehicle, as without the key");
        shoal_fleet_def_free(&def);
    }
}

/* A vehicle file's own kind: (vehicle/vehicle_io.c, the same reader as an entry's): TMPDIR/boat.yaml
 * is the modem StarFish declaring kind: surface on its line 4 (column 7 its value). */
static void write_boat(const char *cwd, const char *kind, char *path, size_t n) {
    snprintf(path, n, "%s/boat.yaml", tmpdir);
    FILE *f = fopen(path, "w");
    REQUIRE(f, "vehicle file");
    fprintf(f,
            "vehicle: boat\ncatalogue: %s/modules/catalogue/starfish.yaml\n"
            "modules: [nose_plain, nav_dvl, acoustic_modem, battery, tail_finned, prop_starfish]\n"
            "kind: %s\nwater_density: 1030\nk_cf: 10\n",
            cwd, kind);
    fclose(f);
}

static void test_vehicle_kind(void) {
    char cwd[512], veh[600], t[2048];
    REQUIRE(getcwd(cwd, sizeof cwd) != NULL, "cwd");
    shoal_fleet_def def;
    shoal_error err;
    shoal_vehicle_def *vd = malloc(sizeof *vd);
    REQUIRE(vd, "def");
    /* the file's kind: surface is a surface craft, with no kind: in the entry */
    write_boat(cwd, "surface", veh, sizeof veh);
    REQUIRE(shoal_vehicle_def_load(veh, vd, &err) == SHOAL_OK, "kind: surface in a vehicle file");
    CHECK(vd->surface == 1, "the vehicle file's kind: surface: a surface craft");
    for (int k = 0; k < 2; k++) {
        shoal_fleet_def_default(&def);
        snprintf(t, sizeof t,
                 "fleet: f\nentries:\n  - vehicle: %s\n    start: {origin_m: [0, 0, 4]}\n%s", veh,
                 k ? "    kind: surface\n" : "");
        REQUIRE(load_text(t, &def, &err) == SHOAL_OK, "a surface vehicle file in an entry");
        const shoal_fleet_entry *e = &def.entries[0];
        CHECK(e->vehicle.surface == 1 && e->control.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_OFF &&
                  e->start.origin_m[2] == 0.0,
              k ? "the entry's kind: surface agrees with the file's"
                : "no kind: in the entry: the file's, depth loop off, on the surface");
        shoal_fleet_def_free(&def);
    }
    /* the entry's kind: auv contradicts the file: refused at the entry's key (line 4) */
    snprintf(t, sizeof t, "fleet: bad\nentries:\n  - vehicle: %s\n    kind: auv\n", veh);
    char says[900];
    snprintf(says, sizeof says,
             "field 'kind': auv, but vehicle 'boat' is a surface craft (%s says kind: surface); "
             "leave the key out or say surface",
             veh);
    bad(t, SHOAL_ERR_INVALID, 4, says);
    /* an AUV's file (kind: auv, as without the key) made a surface craft by its entry */
    write_boat(cwd, "auv", veh, sizeof veh);
    REQUIRE(shoal_vehicle_def_load(veh, vd, &err) == SHOAL_OK && vd->surface == 0,
            "kind: auv in a vehicle file: a free vehicle");
    shoal_fleet_def_default(&def);
    snprintf(t, sizeof t, "fleet: f\nentries:\n  - vehicle: %s\n    kind: surface\n", veh);
    REQUIRE(load_text(t, &def, &err) == SHOAL_OK, "kind: surface over a kind: auv file");
    CHECK(def.entries[0].vehicle.surface == 1, "the entry's kind: surface makes it one");
    shoal_fleet_def_free(&def);
    /* an unknown kind in the vehicle file: at the vehicle file's line 4, column 7 */
    write_boat(cwd, "boat", veh, sizeof veh);
    memset(&err, 0, sizeof err);
    CHECK(shoal_vehicle_def_load(veh, vd, &err) == SHOAL_ERR_UNKNOWN && !strcmp(err.file, veh) &&
              err.line == 4 && err.column == 7 &&
              strstr(err.msg, "field 'kind': 'boat' (auv or surface)"),
          "kind: boat in a vehicle file refused at its file:line:column");
    if (err.line != 4 || err.column != 7)
        fprintf(stderr, "  got %s:%d:%d: %s\n", err.file, err.line, err.column, err.msg);
    write_boat(cwd, "[surface]", veh, sizeof veh);
    CHECK(shoal_vehicle_def_load(veh, vd, &err) == SHOAL_ERR_INVALID && err.line == 4 &&
              strstr(err.msg, "field 'kind': expected a word"),
          "a list for kind: refused");
    free(vd);
    unlink(veh);
}

int main(void) {
    snprintf(tmpdir, sizeof tmpdir, "/tmp/shoal_fleet_io_XXXXXX");
    REQUIRE(mkdtemp(tmpdir) != NULL, "temporary folder");
    test_example();
    test_bad();
    test_vehicle_kind();
    char path[512];
    snprintf(path, sizeof path, "%s/fleet.yaml", tmpdir);
    unlink(path);
    rmdir(tmpdir);
    return shoal_test_finish("fleet_test_fleet_io");
}
