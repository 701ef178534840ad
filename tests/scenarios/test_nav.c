/* test_nav.c — navigation in scenarios (sim.c, behave.c, report.c; fleet/fleet_nav.c):
 *   - scenarios/starfish_survey.yaml with `navigation: ekf` on its survey group: state.csv gains
 *     est_x_m, est_y_m, nav_sigma_m; summary.json gives each survey vehicle's navigation (mode,
 *     error at the end, largest and RMS, in m and as % of the distance over ground, GPS fixes)
 *     and no navigation for the groups on the truth; the vehicles steer by the estimate, so the
 *     run differs from the truth's (state hash), and the truth's own run is unchanged by the
 *     key `navigation: truth` (same state hash as without the key);
 *   - the same run checkpointed and resumed: state.csv byte for byte, the same state hash (the
 *     navigation table is checkpointed);
 *   - the plots: tracks.gp draws a navigating vehicle's estimated track dashed beside its true
 *     one (tracks.dat's estimate columns), a vehicle on the truth's once;
 *   - bad input: an unknown mode, ekf on a vehicle whose modules declare no AHRS, and ekf or
 *     dead_reckoning on one with an AHRS but no velocity source (no DVL, no speed sensor), each
 *     refused with file:line:column naming the field, exit 1, nothing written.
 */
#include "scn_fixture.h"
#include "catalogue_fixture.h"

static const char *const SURVEY = "scenarios/starfish_survey.yaml";
static const char *const AT = "    control: {scheme: lqr}\n    mission:\n      type: survey\n"
                              "      polygon_m: [[0, 0]";

/* The survey scenario with `line` inserted before the survey group's control key. */
static int survey_with(const char *dir, const char *name, const char *line, char *out, size_t n) {
    char to[512];
    snprintf(to, sizeof to, "%s%s", line, AT);
    char src[1300];
    snprintf(src, sizeof src, "%s", SURVEY);
    /* scn_variant rewrites ../../../ (tests/data) paths; the library's are ../: copy as is and
     * fix them to absolute */
    char *t = scn_slurp(src), cwd[1024];
    if (!t || !getcwd(cwd, sizeof cwd)) return -1;
    snprintf(out, n, "%s/%s", dir, name);
    FILE *f = fopen(out, "w");
    if (!f) return -1;
    int replaced = 0;
    for (const char *p = t; *p;) {
        if (!replaced && !strncmp(p, AT, strlen(AT))) {
            fputs(to, f);
            p += strlen(AT);
            replaced = 1;
        } else if (!strncmp(p, "../", 3)) {
            fprintf(f, "%s/", cwd);
            p += 3;
        } else {
            fputc(*p++, f);
        }
    }
    fclose(f);
    free(t);
    return replaced ? 0 : -1;
}

static const char *const SHORT[] = {"--duration", "500", NULL};

static void test_survey_ekf(void) {
    char dir[256], scn[1300], scn_t[1300], out[400];
    scn_tmpdir(dir, sizeof dir, "nav");
    REQUIRE(survey_with(dir, "ekf.yaml", "    navigation: ekf\n", scn, sizeof scn) == 0, "variant");
    REQUIRE(survey_with(dir, "truth.yaml", "    navigation: truth\n", scn_t, sizeof scn_t) == 0,
            "variant");
    json_t *j = scn_run_summary(dir, scn, SHORT);
    REQUIRE(j, "the EKF survey ran");
    snprintf(out, sizeof out, "%s/out/state.csv", dir);
    char *csv = scn_slurp(out);
    REQUIRE(csv, "state.csv");
    const char *nl = strchr(csv, '\n');
    static const char tail[] = ",lat_deg,lon_deg,est_x_m,est_y_m,nav_sigma_m\n";
    const size_t nt = sizeof tail - 1;
    CHECK(nl && (size_t)(nl + 1 - csv) > nt && !strncmp(nl + 1 - nt, tail, nt),
          "state.csv's header ends with the geographic, then the navigation columns");
    free(csv);
    size_t i;
    json_t *v;
    int surveyed = 0, truth = 0;
    json_array_foreach(json_object_get(j, "vehicles"), i, v) {
        json_t *n = json_object_get(v, "navigation");
        if (strcmp(scn_str(v, "group"), "survey") != 0) {
            truth += n == NULL;
            continue;
        }
        REQUIRE(n, "a survey vehicle reports its navigation");
        surveyed++;
        const double emax = scn_num(n, "error_max_m"), erms = scn_num(n, "error_rms_m");
        const double d = scn_num(n, "distance_over_ground_m");
        CHECK(!strcmp(scn_str(n, "mode"), "ekf"), "mode ekf");
        CHECK(emax > 0.0 && erms > 0.0 && erms <= emax && scn_num(n, "error_end_m") <= emax,
              "0 < RMS <= max, end <= max");
        CHECK(d > 500.0 && d < 500.0 * 2.0, "distance over ground: 500 s at ~1.5 m/s");
        CHECK_ABS(scn_num(n, "error_max_pct"), 100.0 * emax / d, 1e-9,
                  "max error as % of distance");
        CHECK(scn_num(n, "sigma_end_m") > 0.0, "the filter's 1-sigma");
        fprintf(stderr,
                "  %s: ekf error end %.2f m, max %.2f m, RMS %.2f m (%.3f %% of %.0f m), "
                "sigma %.2f m, %d GPS fixes\n",
                scn_str(v, "name"), scn_num(n, "error_end_m"), emax, erms,
                scn_num(n, "error_rms_pct"), d, scn_num(n, "sigma_end_m"),
                (int)scn_num(n, "gps_fixes"));
    }
    CHECK(surveyed == 2, "both survey vehicles");
    CHECK(truth == 3, "the three vehicles on the truth report no navigation");

    /* the same scenario with navigation: truth, and as it is in the library */
    char dt[400], dl[400];
    snprintf(dt, sizeof dt, "%s/t", dir);
    snprintf(dl, sizeof dl, "%s/l", dir);
    REQUIRE(mkdir(dt, 0755) == 0 && mkdir(dl, 0755) == 0, "folders");
    json_t *jt = scn_run_summary(dt, scn_t, SHORT), *jl = scn_run_summary(dl, SURVEY, SHORT);
    REQUIRE(jt && jl, "truth runs");
    CHECK(!strcmp(scn_str(jt, "state_hash"), scn_str(jl, "state_hash")),
          "navigation: truth is the library's run, bit for bit");
    CHECK(strcmp(scn_str(j, "state_hash"), scn_str(jl, "state_hash")) != 0,
          "with ekf the survey vehicles steer by their estimate");
    json_decref(jt);
    json_decref(jl);
    json_decref(j);
    scn_rmtree(dir);
}

static int copy_file(const char *from, const char *to) {
    FILE *f = fopen(from, "rb"), *g = fopen(to, "wb");
    char buf[65536];
    size_t n;
    int ok = f && g;
    while (ok && (n = fread(buf, 1, sizeof buf, f)) > 0) ok = fwrite(buf, 1, n, g) == n;
    if (f) fclose(f);
    if (g && fclose(g) != 0) ok = 0;
    return ok ? 0 : -1;
}

static void test_resume(void) {
    char dir[256], scn[1300], a[400], b[400], pa[1400], pb[1400];
    scn_tmpdir(dir, sizeof dir, "navresume");
    REQUIRE(survey_with(dir, "ekf.yaml", "    navigation: ekf\n", scn, sizeof scn) == 0, "variant");
    snprintf(a, sizeof a, "%s/a", dir);
    snprintf(b, sizeof b, "%s/b", dir);
    const char *args[] = {"run",        scn,          "-o",  a,
                          "--no-plots", "--duration", "400", "--checkpoint-every",
                          "250",        NULL};
    REQUIRE(scn_run(dir, "a", args) == 0, "the uninterrupted run");
    REQUIRE(mkdir(b, 0755) == 0, "resume folder");
    const char *files[] = {"checkpoint.bin", "state.csv", "events.csv"};
    for (int k = 0; k < 3; k++) {
        snprintf(pa, sizeof pa, "%s/%s", a, files[k]);
        snprintf(pb, sizeof pb, "%s/%s", b, files[k]);
        REQUIRE(copy_file(pa, pb) == 0, "copy");
    }
    const char *rargs[] = {"run", "--resume", b, "--no-plots", NULL};
    if (scn_run(dir, "b", rargs) != 0) scn_show(dir, "b");
    snprintf(pa, sizeof pa, "%s/state.csv", a);
    snprintf(pb, sizeof pb, "%s/state.csv", b);
    char *ta = scn_slurp(pa), *tb = scn_slurp(pb);
    CHECK(ta && tb && !strcmp(ta, tb), "resumed state.csv (with the estimate) byte for byte");
    free(ta);
    free(tb);
    json_t *ja = scn_summary(a), *jb = scn_summary(b);
    REQUIRE(ja && jb, "both summaries");
    CHECK(!strcmp(scn_str(ja, "state_hash"), scn_str(jb, "state_hash")), "the same state hash");
    CHECK(scn_num(jb, "resumed_at_s") > 0, "it did resume");
    json_decref(ja);
    json_decref(jb);
    scn_rmtree(dir);
}

/* tracks.png (report.c's plot stages): the survey group on dead reckoning, the others on the
 * truth. plot/tracks.dat gives each vehicle's rows "east north depth altitude time est_east
 * est_north": the estimate for the survey vehicles (finite, and not their true position: dead
 * reckoning has drifted by the end), NaN for the vehicles on the truth; plot/tracks.gp draws
 * each survey vehicle's columns 6:7 dashed (dt 2) in its true track's line type, the key
 * naming "<vehicle> true" and "<vehicle> estimated", and draws no estimate for the others. */
static void test_plot_estimate(void) {
    char dir[256], scn[1300], out[400], p[1400];
    scn_tmpdir(dir, sizeof dir, "navplot");
    REQUIRE(survey_with(dir, "dr.yaml", "    navigation: dead_reckoning\n", scn, sizeof scn) == 0,
            "variant");
    snprintf(out, sizeof out, "%s/out", dir);
    const char *args[] = {"run", scn, "-o", out, "--duration", "300", NULL};
    REQUIRE(scn_run(dir, "plot", args) == 0, "the dead-reckoning survey ran with its plots");
    snprintf(p, sizeof p, "%s/plot/tracks.dat", out);
    char *dat = scn_slurp(p);
    snprintf(p, sizeof p, "%s/plot/tracks.gp", out);
    char *gp = scn_slurp(p);
    REQUIRE(dat && gp, "tracks.dat and tracks.gp written");
    int blocks = 0, nav_blocks = 0;
    for (const char *b = strstr(dat, "# "); b; b = strstr(b + 1, "\n# ")) {
        if (*b == '\n') b++;
        char name[64] = "";
        sscanf(b + 2, "%63s", name);
        const int nav = !strncmp(name, "survey.", 7);
        const char *end = strstr(b, "\n\n");
        int rows = 0, cols_ok = 1, est_ok = 1;
        double last[7] = {0};
        for (const char *l = strchr(b, '\n') + 1; l && l < end; l = strchr(l, '\n') + 1) {
            double v[7];
            const int nc = sscanf(l, "%lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3],
                                  &v[4], &v[5], &v[6]);
            cols_ok &= nc == 7;
            if (nc != 7) break;
            est_ok &= nav ? isfinite(v[5]) && isfinite(v[6]) : isnan(v[5]) && isnan(v[6]);
            memcpy(last, v, sizeof v);
            rows++;
        }
        CHECK(rows > 100 && cols_ok,
              "every row: true east north depth altitude time, est east north");
        CHECK(est_ok, nav ? "a survey vehicle's rows carry its estimate"
                          : "a vehicle on the truth has no estimate (NaN)");
        if (nav) {
            const double d = hypot(last[5] - last[0], last[6] - last[1]);
            CHECK(d > 0.01, "dead reckoning's estimate is not the true position at the end");
            if (!(d > 0.01)) fprintf(stderr, "  %s: |est - true| %.4f m at the end\n", name, d);
            nav_blocks++;
            char want[200];
            snprintf(want, sizeof want,
                     "'tracks.dat' index %d using 1:2 with lines lw 2 lt %d title \"%s true\", \\\n"
                     "     'tracks.dat' index %d using 6:7 with lines lw 1.5 lt %d dt 2 title "
                     "\"%s estimated\"",
                     blocks, blocks + 1, name, blocks, blocks + 1, name);
            CHECK(strstr(gp, want) != NULL, "the estimate drawn dashed in the track's colour");
            if (!strstr(gp, want)) fprintf(stderr, "  want in tracks.gp:\n%s\n", want);
        } else {
            char want[120];
            snprintf(want, sizeof want, "index %d using 6:7", blocks);
            CHECK(strstr(gp, want) == NULL, "no estimate drawn for a vehicle on the truth");
        }
        blocks++;
    }
    CHECK_ABS(blocks, 5, 0, "five vehicles plotted");
    CHECK_ABS(nav_blocks, 2, 0, "the two survey vehicles navigate");
    free(dat);
    free(gp);
    scn_rmtree(dir);
}

/* The survey group's `navigation:` sits on the line after "  - name: survey" and two more. */
static int survey_line(const char *scn) {
    char *t = scn_slurp(scn);
    int line = 1;
    for (const char *p = t; p && *p && strncmp(p, "    navigation:", 15); p++) line += *p == '\n';
    free(t);
    return line;
}

static void test_refusals(void) {
    char dir[256], scn[1300], veh[1300], cwd[1024];
    scn_tmpdir(dir, sizeof dir, "navbad");
    REQUIRE(survey_with(dir, "gps.yaml", "    navigation: gps_only\n", scn, sizeof scn) == 0,
            "variant");
    scn_refused(dir, scn, NULL, survey_line(scn), 17, "field 'navigation': 'gps_only'");
    /* a CTD vehicle without its navigation section: no module declares an AHRS */
    REQUIRE(getcwd(cwd, sizeof cwd), "cwd");
    snprintf(veh, sizeof veh, "%s/blind_vehicle.yaml", dir);
    REQUIRE(shoal_test_blind_vehicle(cwd, veh) == 0, "vehicle file");
    char line[1500];
    snprintf(line, sizeof line, "    navigation: ekf\n    vehicle: %s\n", veh);
    REQUIRE(survey_with(dir, "blind.yaml", line, scn, sizeof scn) == 0, "variant");
    /* the survey group lists vehicles: too; swap it for the one vehicle */
    char *t = scn_slurp(scn);
    REQUIRE(t, "read");
    char *vs = strstr(t, "    vehicles: [");
    REQUIRE(vs, "the survey group's vehicles");
    char *end = strchr(vs, '\n');
    memset(vs, ' ', (size_t)(end - vs)); /* blank the line: the group keeps `vehicle:` */
    FILE *f = fopen(scn, "w");
    REQUIRE(f, "scenario file");
    fputs(t, f);
    REQUIRE(fclose(f) == 0, "scenario file written");
    free(t);
    scn_refused(dir, scn, NULL, survey_line(scn), 17, "ekf needs a heading, but vehicle 'blind'");
    /* an AHRS but no velocity source (no DVL, no speed sensor): dead reckoning has nothing to
     * integrate, so neither mode is accepted (the model's own speed is no sensor) */
    REQUIRE(shoal_test_catalogue_without(".", dir, 1, veh, sizeof veh) == 0,
            "catalogue and vehicle without velocity");
    for (int m = 0; m < 2; m++) {
        snprintf(line, sizeof line, "    navigation: %s\n    vehicle: %s\n",
                 m ? "dead_reckoning" : "ekf", veh);
        REQUIRE(survey_with(dir, "novel_scn.yaml", line, scn, sizeof scn) == 0, "variant");
        t = scn_slurp(scn);
        REQUIRE(t, "read");
        vs = strstr(t, "    vehicles: [");
        REQUIRE(vs, "the survey group's vehicles");
        end = strchr(vs, '\n');
        memset(vs, ' ', (size_t)(end - vs));
        f = fopen(scn, "w");
        fputs(t, f);
        fclose(f);
        free(t);
        char says[200];
        snprintf(says, sizeof says,
                 "field 'navigation': %s needs a velocity source, but vehicle 'novel' has no "
                 "module declaring a dvl or a speed sensor",
                 m ? "dead_reckoning" : "ekf");
        scn_refused(dir, scn, NULL, survey_line(scn), 17, says);
    }
    scn_rmtree(dir);
}

/* The scenario file scn: one vehicle `ctd` of vehicle file veh at 5 m, on navigation mode, for
 * duration_s, its navigation section dropped at 20 s (the event on line 10, its drop value at
 * column 38). */
static void write_drop_scenario(const char *scn, const char *name, int duration_s, const char *veh,
                                const char *mode) {
    FILE *f = fopen(scn, "w");
    REQUIRE(f, "scenario file");
    fprintf(f,
            "scenario: %s\nseed: 3\nduration_s: %d\ngroups:\n  - name: ctd\n"
            "    vehicle: %s\n    placement: {at: [0, 0, 5]}\n"
            "    navigation: %s\nevents:\n"
            "  - {time_s: 20, vehicle: ctd, drop: nav_dvl}\n",
            name, duration_s, veh, mode);
    REQUIRE(fclose(f) == 0, "scenario file written");
}

/* Dropping the navigation section in flight: the suite changes at that instant, and the event
 * log says so, with the velocity source the navigation falls back on (the tail's speed estimate:
 * through the water, plus the estimated current for the EKF). */
static void test_drop_sensors(void) {
    char dir[256], scn[600], cwd[1024], out[400], p[1400];
    scn_tmpdir(dir, sizeof dir, "navdrop");
    REQUIRE(getcwd(cwd, sizeof cwd), "cwd");
    static const char *const modes[2] = {"dead_reckoning", "ekf"};
    static const char *const says[2] =
        {"; velocity source dvl -> speed: dead reckoning on the propeller's speed estimate "
         "through the water (no current estimate)",
         "; velocity source dvl -> speed: the ekf on the propeller's speed estimate through the "
         "water plus its estimated current"};
    for (int m = 0; m < 2; m++) {
        char veh[1200];
        snprintf(scn, sizeof scn, "%s/drop_%s.yaml", dir, modes[m]);
        snprintf(veh, sizeof veh, "%s/vehicle/starfish_ctd.yaml", cwd);
        write_drop_scenario(scn, "navdrop", 40, veh, modes[m]);
        snprintf(out, sizeof out, "%s/out_%s", dir, modes[m]);
        const char *args[] = {"run", scn, "-o", out, "--no-plots", NULL};
        const int rc = scn_run(dir, "run", args);
        if (rc) scn_show(dir, "run");
        REQUIRE(rc == 0, "the run");
        snprintf(p, sizeof p, "%s/events.csv", out);
        char *ev = scn_slurp(p);
        REQUIRE(ev, "events.csv");
        const char *hit = strstr(ev, "sensors_changed");
        const char *start = hit;
        while (start && start > ev && start[-1] != '\n') start--;
        char row[600] = {0};
        if (start) snprintf(row, sizeof row, "%.*s", (int)strcspn(start, "\n"), start);
        CHECK(!strncmp(row, "20.00,0,", 8), "at the event's time, vehicle 0");
        /* the navigation section's kinds go; the tail's speed estimate stays */
        CHECK(strstr(row, "sensors depth ahrs dvl gps gyro altimeter speed -> speed") != NULL,
              "the suite before and after");
        CHECK(strstr(row, says[m]) && strstr(row, "no AHRS left"),
              "the velocity source before and after and what the navigation falls back on");
        if (!strstr(row, says[m]))
            fprintf(stderr, "  %s: row '%s'\n  want '%s'\nevents.csv:\n%s\n", modes[m], row,
                    says[m], ev);
        CHECK(scn_count_lines(ev, "sensors_changed", NULL) == 1, "logged once");
        free(ev);
    }
    scn_rmtree(dir);
}

/* A scheduled reconfiguration that would leave a navigating vehicle with no velocity source (a
 * vehicle whose only one is the navigation section's DVL, that section dropped) is refused when
 * the scenario loads, at the event's `drop` (file:line:column), nothing written; on the truth
 * the same event runs (nothing is integrated). */
static void test_drop_velocity(void) {
    char dir[256], scn[600], veh[1300];
    scn_tmpdir(dir, sizeof dir, "navdropv");
    REQUIRE(shoal_test_catalogue_without(".", dir, 0, veh, sizeof veh) == 0,
            "vehicle with a DVL only");
    static const char *const modes[3] = {"dead_reckoning", "ekf", "truth"};
    for (int m = 0; m < 3; m++) {
        snprintf(scn, sizeof scn, "%s/dropv_%s.yaml", dir, modes[m]);
        write_drop_scenario(scn, "navdropv", 30, veh, modes[m]);
        if (m < 2) {
            char says[300];
            snprintf(says, sizeof says,
                     "field 'drop': event at 20 s on 'ctd' would leave it without a velocity "
                     "source (navigation %s needs a dvl or a speed sensor, and no module left "
                     "declares one)",
                     modes[m]);
            scn_refused(dir, scn, NULL, 10, 38, says);
        } else {
            char out[400];
            snprintf(out, sizeof out, "%s/out_truth", dir);
            const char *args[] = {"run", scn, "-o", out, "--no-plots", NULL};
            const int rc = scn_run(dir, "truth", args);
            if (rc) scn_show(dir, "truth");
            CHECK(rc == 0, "on the truth the event runs");
        }
    }
    scn_rmtree(dir);
}

int main(void) {
    test_plot_estimate();
    test_drop_sensors();
    test_drop_velocity();
    test_refusals();
    test_survey_ekf();
    test_resume();
    return shoal_test_finish("scenarios_test_nav");
}
