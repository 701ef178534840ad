/* test_hostile_scenario.c — scenario values that used to be truncated, overflowed or silently
 * ignored are refused with a message: a vehicle path over 1 000 characters (was "No such
 * file"), an output folder over 1 023 characters (was written to a cut name), a duration of
 * 1e300 s or --duration 1e18 (duration/dt overflowed the step count: 0 steps, exit 0), a random
 * placement that cannot keep its separation (100 vehicles 10 m apart in a 1 m box started
 * centimetres apart), an 'at' start at −100 m or 10⁶ m depth or 1e300 m north, and a DDS
 * command waypoint 1e300 m north (only its depth was checked). */
#include "scn_fixture.h"

#include "fleet/dds/shoal_dds.h"
#include "scenarios/shoal_scenario.h"

static char dir[256];

/* Write a scenario with one group of `count` StarFish placed by `placement`; returns its path
 * in out. */
static void scenario(char *out, size_t n, const char *name, const char *duration,
                     const char *vehicle, unsigned count, const char *placement) {
    snprintf(out, n, "%s/%s.yaml", dir, name);
    FILE *f = fopen(out, "w");
    REQUIRE(f, out);
    fprintf(f,
            "scenario: %s\nduration_s: %s\ngroups:\n  - name: g\n    vehicle: %s\n"
            "    count: %u\n    placement: %s\n",
            name, duration, vehicle, count, placement);
    REQUIRE(fclose(f) == 0, "write the scenario");
}

static shoal_status load(const char *path, char *msg, size_t n) {
    shoal_scn_def d;
    shoal_error err;
    memset(&err, 0, sizeof err);
    shoal_status st = shoal_scn_load(path, &d, &err);
    shoal_error_format(&err, msg, n);
    if (!st) shoal_scn_free(&d);
    return st;
}

static shoal_status run(const char *path, const char *out_dir, double duration_s, char *msg,
                        size_t n) {
    shoal_scn_run_opts o;
    shoal_scn_run_opts_default(&o);
    o.out_dir = out_dir;
    o.duration_s = duration_s;
    o.plots = 0;
    shoal_scn_result r;
    shoal_error err;
    memset(&err, 0, sizeof err);
    fflush(NULL);
    shoal_status st = shoal_scn_run(path, &o, &r, &err);
    shoal_error_format(&err, msg, n);
    return st;
}

int main(void) {
    scn_tmpdir(dir, sizeof dir, "hostile");
    char path[512], msg[2048];
    static char veh[1200];
    const char *starfish = SHOAL_DATA_DIR "/vehicle/starfish_ctd.yaml";
    struct stat sb;

    /* A vehicle path over 1 000 characters: "./././..." then the file. */
    {
        size_t k = 0;
        while (k < 1100) veh[k++] = '.', veh[k++] = '/';
        snprintf(veh + k, sizeof veh - k, "%s", starfish);
        scenario(path, sizeof path, "longveh", "10", veh, 1, "{at: [0, 0, 5]}");
        CHECK(load(path, msg, sizeof msg) == SHOAL_ERR_RANGE, "a 1 100-character vehicle path");
        CHECK(strstr(msg, "characters, over the limit of 1023") != NULL, msg);
    }
    scenario(path, sizeof path, "ok", "10", starfish, 1, "{at: [0, 0, 5]}");
    CHECK(load(path, msg, sizeof msg) == SHOAL_OK, msg);

    /* An output folder of 1 100 characters, d/d/d/...: refused, nothing made (not even its
     * name cut to 1 023 characters, where the run used to write). */
    {
        static char out[1200];
        size_t w = (size_t)snprintf(out, sizeof out, "%s", dir);
        while (w < 1100) out[w++] = '/', out[w++] = 'd';
        out[1100] = '\0';
        CHECK(run(path, out, 0, msg, sizeof msg) == SHOAL_ERR_USAGE, "a 1 100-character -o");
        CHECK(strstr(msg, "output folder name is 1100 characters, over the limit of 1023"), msg);
        out[1023] = '\0';
        CHECK(stat(out, &sb) != 0, "the cut name was not made");
    }

    /* Durations beyond 1e9 s. */
    {
        char out[400];
        snprintf(out, sizeof out, "%s/out", dir);
        scenario(path, sizeof path, "forever", "1e300", starfish, 1, "{at: [0, 0, 5]}");
        CHECK(load(path, msg, sizeof msg) == SHOAL_ERR_RANGE, "duration_s: 1e300");
        CHECK(strstr(msg, "forever.yaml:2:13: field 'duration_s': must be at most 1e+09 s"), msg);
        scenario(path, sizeof path, "ok", "10", starfish, 1, "{at: [0, 0, 5]}");
        CHECK(run(path, out, 1e18, msg, sizeof msg) == SHOAL_ERR_RANGE, "--duration 1e18");
        CHECK(strstr(msg, "duration must be in (0, 1e+09] s (got 1e+18)") != NULL, msg);
        CHECK(stat(out, &sb) != 0, "no output for a refused duration");
    }

    /* 100 vehicles 10 m apart in a 1 m x 1 m box: at most 4 fit (the corners), so the run is
     * refused; 4 vehicles 0.5 m apart in the same box fit and run. */
    {
        char out[400];
        snprintf(out, sizeof out, "%s/crowd", dir);
        scenario(path, sizeof path, "crowd", "1", starfish, 100,
                 "{random: {box_m: [0, 1, 0, 1], depth_m: 5, min_separation_m: 10}}");
        CHECK(load(path, msg, sizeof msg) == SHOAL_OK, msg);
        CHECK(run(path, out, 0, msg, sizeof msg) == SHOAL_ERR_INVALID, "an impossible separation");
        CHECK(strstr(msg, "random placement cannot keep 100 vehicles 10 m apart in the 1 m x 1 m "
                          "box") != NULL,
              msg);
        scenario(path, sizeof path, "few", "1", starfish, 4,
                 "{random: {box_m: [0, 10, 0, 10], depth_m: 5, min_separation_m: 0.5}}");
        snprintf(out, sizeof out, "%s/few", dir);
        CHECK(run(path, out, 0, msg, sizeof msg) == SHOAL_OK, msg);
    }

    /* 'at' starts out of range. */
    {
        static const struct {
            const char *at, *says;
        } bad[] = {
            {"{at: [0, 0, -100]}", "at: the start depth must be in [0, 1000] m (got -100"},
            {"{at: [0, 0, 1000000]}", "at: the start depth must be in [0, 1000] m (got 1e+06"},
            {"{at: [1e300, 0, 5]}", "x (north) must be within ±1e+07 m of the origin (got 1e+300)"},
            {"{line: {origin_m: [0, 1e300, 5], spacing_m: 5}}",
             "field 'origin_m': must be within ±1e+07 m of the origin (got 1e+300)"},
            {"{random: {box_m: [0, 1e300, 0, 1], depth_m: 5}}",
             "field 'box_m': must be within ±1e+07 m of the origin (got 1e+300)"},
        };
        for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            scenario(path, sizeof path, "start", "10", starfish, 1, bad[i].at);
            CHECK(load(path, msg, sizeof msg) == SHOAL_ERR_RANGE, bad[i].at);
            CHECK(strstr(msg, bad[i].says) != NULL, msg);
        }
    }

    /* A DDS command with a waypoint 1e300 m north (depth 10 m) is rejected; 1 km north is not. */
    {
        shoal_dds_command c;
        memset(&c, 0, sizeof c);
        c.fields = SHOAL_DDS_CMD_WAYPOINTS;
        c.nwaypoints = 1;
        c.waypoints_m[0][0] = 1e300;
        c.waypoints_m[0][2] = 10;
        double bad = 0;
        char why[256];
        CHECK(shoal_dds_command_check(&c, NULL, 0, &bad, why, sizeof why) ==
                  SHOAL_DDS_REJECT_WAYPOINT,
              "a waypoint 1e300 m north");
        CHECK(bad == 1e300 && strstr(why, "waypoints[0] north: must be within 1e7 m"), why);
        c.waypoints_m[0][0] = 1000;
        c.waypoints_m[0][1] = -1e301;
        CHECK(shoal_dds_command_check(&c, NULL, 0, &bad, why, sizeof why) ==
                  SHOAL_DDS_REJECT_WAYPOINT,
              "a waypoint 1e301 m west");
        c.waypoints_m[0][1] = 0;
        CHECK(shoal_dds_command_check(&c, NULL, 0, &bad, why, sizeof why) == SHOAL_DDS_REJECT_NONE,
              why);
    }
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0, "clean up");
    return shoal_test_finish("scenarios_hostile");
}
