/* test_dds_fleets.c — two fleets on one DDS domain stay apart. Two `shoal run` processes of the
 * same scenario (three vehicles, ids 0..2 in both) publish on loopback domain 201 (used by no
 * other test) as fleets "alpha" and "bravo" (--fleet):
 *   1. `shoal monitor --once --fleets 2` shows both, each in its own section with its three
 *      vehicles (--fleets: the monitor may discover one fleet's writer before the other's);
 *      `--fleet bravo` shows bravo's alone;
 *      a third run as "alpha" is refused: the name is taken on the domain;
 *   2. `shoal command --id 1 --abort` without --fleet refuses to guess between the two (exit 2,
 // clang-format off
 *      naming both); with --fleet alpha it is delivered; for a fleet nobody runs (charlie) it
 // clang-format on
 *      finds no reader and exits 1;
 *   3. the abort reached alpha only: alpha's vehicle 1 surfaced and ended 'aborted', while
 *      bravo accepted no command and its state.csv and events.csv
 *      are byte for byte those of the same scenario run without DDS (the simulation is
 *      deterministic: a run that no command touched logs the same bytes).
 * Hand-derived expectations: each run lasts 100 s simulated at --rate 10, 10 s of wall time; the
 * abort arrives within ~2 s of wall time (≤ 20 s simulated), and vehicle 1 at 5 m with the depth
 * ramp of 0.4 m/s (scenarios/README.md) is above 0.5 m some 12.5 s (plus its response) later,
 * well before 100 s. Bounded: both runs are killed after 60 s. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>

#include "fleet/dds/shoal_dds.h"
#include "scn_fixture.h"

#define DOMAIN 201u

/* `shoal command ARGS --domain 201 --timeout T` with the loopback configuration: its exit status,
 * its output in out (n bytes). */
static int command(const char *args, double timeout_s, char *out, size_t n) {
    char cmd[600];
    snprintf(cmd, sizeof cmd,
             "unset CYCLONEDDS_URI; exec \"$SHOAL_CLI\" command %s --domain %u --timeout %g 2>&1",
             args, DOMAIN, timeout_s);
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    size_t k = 0;
    char line[512];
    while (fgets(line, sizeof line, p)) {
        fprintf(stderr, "  shoal command %s: %s", args, line);
        size_t l = strlen(line);
        if (k + l < n) memcpy(out + k, line, l + 1), k += l;
    }
    const int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A monitor table's rows per fleet section: rows[0] alpha, rows[1] bravo, rows[2] others. */
static void table_rows(const char *t, int rows[3]) {
    int cur = 2;
    rows[0] = rows[1] = rows[2] = 0;
    for (const char *l = t; l && *l;) {
        unsigned id;
        char name[64];
        double north;
        if (!strncmp(l, "fleet ", 6))
            cur = !strncmp(l, "fleet alpha ", 12) ? 0 : !strncmp(l, "fleet bravo ", 12) ? 1 : 2;
        else if (sscanf(l, "%u %63s %lf", &id, name, &north) == 3 && id <= 2)
            rows[cur]++;
        l = strchr(l, '\n');
        if (l) l++;
    }
}

static int same_file(const char *a, const char *b) {
    char *x = scn_slurp(a), *y = scn_slurp(b);
    const int same = x && y && !strcmp(x, y);
    free(x);
    free(y);
    return same;
}

int main(void) {
    char dir[256], path[1400], cwd[1024], oa[400], ob[400], oref[400], p1[1500], p2[1500];
    REQUIRE(getcwd(cwd, sizeof cwd) != NULL, "the working directory (the repository root)");
    scn_tmpdir(dir, sizeof dir, "ddsfleets");
    snprintf(oa, sizeof oa, "%s/alpha", dir);
    snprintf(ob, sizeof ob, "%s/bravo", dir);
    snprintf(oref, sizeof oref, "%s/ref", dir);
    snprintf(path, sizeof path, "%s/fleets.yaml", dir);
    FILE *f = fopen(path, "w");
    REQUIRE(f != NULL, "write the scenario");
    fprintf(f,
            "scenario: fleets\nseed: 1\nduration_s: 100\nguidance_rate_hz: 5\n"
            "groups:\n  - name: trio\n    vehicle: %s/vehicle/starfish_long.yaml\n    count: 3\n"
            "    placement: {line: {origin_m: [0, 0, 5], spacing_m: 30, bearing_deg: 90}}\n"
            "    mission: {type: waypoints, relative: true, waypoints: [[2000, 0]], depth_m: 5}\n",
            cwd);
    fclose(f);

    /* The reference: the same scenario without DDS. */
    const char *ref_args[] = {"run", path, "-o", oref, "--no-plots", NULL};
    REQUIRE(scn_run(dir, "ref", ref_args) == 0, "the reference run");

    const char *a_args[] = {"run", path,    "-o",  oa,        "--no-plots", "--rate",
                            "10",  "--dds", "201", "--fleet", "alpha",      NULL};
    const char *b_args[] = {"run", path,    "-o",  ob,        "--no-plots", "--rate",
                            "10",  "--dds", "201", "--fleet", "bravo",      NULL};
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const pid_t ra = scn_spawn(dir, "alpha", a_args), rb = scn_spawn(dir, "bravo", b_args);
    struct timespec moment = {0, 300000000};
    nanosleep(&moment, NULL);

    /* 1. One monitor, both fleets, each in its own section. */
    const char *mon[] = {"monitor", "--once",    "--fleets", "2", "--domain",
                         "201",     "--timeout", "12",       NULL};
    CHECK_ABS(scn_run(dir, "monitor", mon), 0, 0, "the monitor saw a full set of both fleets");
    snprintf(p1, sizeof p1, "%s/monitor.out", dir);
    char *t = scn_slurp(p1);
    int rows[3] = {0, 0, 0};
    table_rows(t, rows);
    CHECK(t && strstr(t, "fleets 2  vehicles 6/6"), "the header: two fleets, six vehicles");
    CHECK(t && strstr(t, "fleet alpha  vehicles 3/3") && strstr(t, "fleet bravo  vehicles 3/3"),
          "a section per fleet, three vehicles each");
    CHECK(rows[0] == 3 && rows[1] == 3 && rows[2] == 0,
          "three rows under each fleet, none elsewhere");
    if (shoal_test_failures) scn_show(dir, "monitor");
    free(t);
    const char *monb[] = {"monitor", "--once",  "--domain", "201", "--timeout",
                          "12",      "--fleet", "bravo",    NULL};
    CHECK_ABS(scn_run(dir, "monitor_b", monb), 0, 0, "--fleet bravo: a full set");
    snprintf(p1, sizeof p1, "%s/monitor_b.out", dir);
    t = scn_slurp(p1);
    table_rows(t, rows);
    CHECK(t && strstr(t, "fleets 1  vehicles 3/3") && rows[0] == 0 && rows[1] == 3,
          "--fleet bravo: bravo's three vehicles only");
    free(t);

    /* A third run under a name already on the domain is refused (it would take alpha's
     * commands and merge with alpha in every monitor), before it publishes anything. */
    char oc[400];
    snprintf(oc, sizeof oc, "%s/alpha2", dir);
    const char *c_args[] = {"run", path,    "-o",  oc,        "--no-plots", "--rate",
                            "10",  "--dds", "201", "--fleet", "alpha",      NULL};
    CHECK_ABS(scn_run(dir, "alpha2", c_args), 1, 0, "a second run as fleet alpha: exit 1");
    snprintf(p1, sizeof p1, "%s/alpha2.err", dir);
    t = scn_slurp(p1);
    CHECK(t && strstr(t, "fleet 'alpha' is already on DDS domain 201") && strstr(t, "--fleet"),
          "and it says the name is taken and how to give another");
    if (!t || !strstr(t, "already on")) scn_show(dir, "alpha2");
    free(t);

    /* 2. A command names its fleet. */
    char said[2048];
    said[0] = '\0';
    CHECK_ABS(command("--id 1 --abort", 8, said, sizeof said), 2, 0,
              "without --fleet, two fleets on the domain: exit 2");
    CHECK(strstr(said, "alpha") && strstr(said, "bravo") && strstr(said, "--fleet"),
          "and the message names both fleets and --fleet");
    CHECK_ABS(command("--id 1 --abort --fleet alpha", 8, said, sizeof said), 0, 0,
              "the abort for alpha delivered");
    CHECK_ABS(command("--id 1 --depth 3 --fleet charlie", 1, said, sizeof said), 1, 0,
              "no fleet charlie: exit 1");

    const double deadline = (double)t0.tv_sec + 60.0;
    const int rca = scn_wait_until(ra, deadline), rcb = scn_wait_until(rb, deadline);
    CHECK_ABS(rca, 0, 0, "alpha's run finished on its own");
    CHECK_ABS(rcb, 0, 0, "bravo's run finished on its own");

    /* 3. The abort reached alpha only. */
    json_t *sa = scn_summary(oa), *sb = scn_summary(ob);
    REQUIRE(sa && sb, "both summaries");
    json_t *da = json_object_get(sa, "dds"), *db = json_object_get(sb, "dds");
    CHECK(!strcmp(scn_str(da, "fleet"), "alpha") && !strcmp(scn_str(db, "fleet"), "bravo"),
          "each summary names its fleet");
    CHECK(!strcmp(scn_str(json_array_get(json_object_get(sa, "vehicles"), 1), "result"), "aborted"),
          "alpha's vehicle 1 ended 'aborted'");
    CHECK_ABS(scn_num(da, "commands_applied"), 1, 0, "alpha applied one command");
    CHECK_ABS(scn_num(da, "commands_other_fleet"), 0, 0, "alpha saw no other fleet's command");
    CHECK_ABS(scn_num(db, "commands_accepted"), 0, 0, "bravo accepted no command");
    CHECK_ABS(scn_num(db, "commands_rejected"), 0, 0, "nor rejected one");
    /* Whether alpha's abort reached bravo's reader at all depends on whether `shoal command` had
     * discovered it when it wrote (it waits for alpha's reader only); if it did, bravo ignored
     * it. That a reader drops other fleets' commands is tested on its own in
     * tests/dds/test_commands.c. */
    CHECK(scn_num(db, "commands_other_fleet") <= 1, "it ignored alpha's abort, if it got it");
    CHECK(strcmp(scn_str(json_array_get(json_object_get(sb, "vehicles"), 1), "result"), "aborted"),
          "bravo's vehicle 1 did not abort");
    json_decref(sa);
    json_decref(sb);
    snprintf(p1, sizeof p1, "%s/events.csv", oa);
    char *ea = scn_slurp(p1);
    CHECK(ea && scn_count_lines(ea, ",commanded,", ",1,") == 1 &&
              scn_count_lines(ea, "abort", ",commanded,") == 1,
          "alpha's events.csv: vehicle 1 commanded to abort");
    free(ea);
    snprintf(p1, sizeof p1, "%s/events.csv", ob);
    snprintf(p2, sizeof p2, "%s/events.csv", oref);
    CHECK(same_file(p1, p2), "bravo's events.csv is the undisturbed run's, byte for byte");
    snprintf(p1, sizeof p1, "%s/state.csv", ob);
    snprintf(p2, sizeof p2, "%s/state.csv", oref);
    CHECK(same_file(p1, p2), "bravo's state.csv is the undisturbed run's, byte for byte");
    snprintf(p1, sizeof p1, "%s/state.csv", oa);
    CHECK(!same_file(p1, p2), "alpha's state.csv is not (the abort changed it)");
    if (shoal_test_failures) {
        scn_show(dir, "alpha");
        scn_show(dir, "bravo");
    }
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_dds_fleets");
}
