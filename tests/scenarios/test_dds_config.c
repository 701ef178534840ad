/* test_dds_config.c — `--dds-config FILE` on every DDS command, and commands on a user's
 * configuration. The file is the project's own loopback configuration (shoal_dds_config_default)
 * written out, so nothing leaves the machine; loopback domains 202 and 205 (used by no other
 * test).
 *   1. refusals, before anything runs (README's exit codes: 1 a bad input file, 2 a bad command
 *      line): a missing file for `run` (no output folder made), `monitor` and `command`; an
 *      empty file (Cyclone would take it for its own default: multicast on the external
 // clang-format off
 *      interface); a file Cyclone refuses; --fleet, --dds-config or --accept-commands on a run
 *      without DDS; a --fleet that is no fleet name;
 // clang-format on
 *   2. `shoal run --dds 202 --dds-config FILE`: it publishes (`shoal monitor --dds-config FILE`
 *      sees every vehicle), but a user configuration takes no commands: a valid depth command
 *      is refused, published as a COMMAND_REJECTED event (reason NOT_ACCEPTED, the fleet named),
 *      logged as command_rejected and counted in summary.json, and the vehicle keeps its mission;
 *   3. the same with --accept-commands (domain 205): `shoal command --dds-config FILE` is applied.
 * Each run lasts 60 s simulated at --rate 10 (6 s of wall time); both are killed after 60 s. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>

#include "fleet/dds/shoal_dds.h"
#include "scn_fixture.h"

typedef struct {
    int not_accepted; /* COMMAND_REJECTED events with reason NOT_ACCEPTED for fleet cfg */
    int other;        /* any other event */
} seen;

static void on_event(void *user, const shoal_dds_event *e) {
    seen *S = user;
    if (e->kind == SHOAL_DDS_EVENT_COMMAND_REJECTED && e->code == SHOAL_DDS_REJECT_NOT_ACCEPTED &&
        e->id == 0 && !strcmp(e->fleet, "cfg"))
        S->not_accepted++;
    else
        S->other++;
}

/* Run `shoal ARGS` to the end; its exit status, and whether DIR/NAME.err holds `what`. */
static int run_says(const char *dir, const char *name, const char *const *args, const char *what,
                    int *said) {
    const int rc = scn_run(dir, name, args);
    char p[1400];
    snprintf(p, sizeof p, "%s/%s.err", dir, name);
    char *t = scn_slurp(p);
    *said = t && strstr(t, what) != NULL;
    if (!*said) scn_show(dir, name);
    free(t);
    return rc;
}

int main(void) {
    char dir[256], path[1400], cwd[1024], cfg[400], missing[400], empty[400], bogus[400];
    char o1[400], o2[400], ox[400], p[1500];
    int said = 0;
    REQUIRE(getcwd(cwd, sizeof cwd) != NULL, "the working directory (the repository root)");
    scn_tmpdir(dir, sizeof dir, "ddscfg");
    snprintf(cfg, sizeof cfg, "%s/loopback.xml", dir);
    snprintf(missing, sizeof missing, "%s/missing.xml", dir);
    snprintf(empty, sizeof empty, "%s/empty.xml", dir);
    snprintf(bogus, sizeof bogus, "%s/bogus.xml", dir);
    snprintf(o1, sizeof o1, "%s/user", dir);
    snprintf(o2, sizeof o2, "%s/accept", dir);
    snprintf(ox, sizeof ox, "%s/refused", dir);
    FILE *f = fopen(cfg, "w");
    REQUIRE(f && fputs(shoal_dds_config_default(), f) >= 0 && fclose(f) == 0,
            "the loopback configuration written to a file");
    f = fopen(empty, "w");
    REQUIRE(f && fclose(f) == 0, "an empty file");
    f = fopen(bogus, "w");
    REQUIRE(f && fputs("<CycloneDDS><Domain><Bogus/></Domain></CycloneDDS>\n", f) >= 0 &&
                fclose(f) == 0,
            "a configuration Cyclone refuses (an element it does not know)");
    snprintf(path, sizeof path, "%s/cfg.yaml", dir);
    f = fopen(path, "w");
    REQUIRE(f != NULL, "write the scenario");
    fprintf(f,
            "scenario: cfg\nseed: 1\nduration_s: 60\nguidance_rate_hz: 5\n"
            "groups:\n  - name: trio\n    vehicle: %s/vehicle/starfish_long.yaml\n    count: 3\n"
            "    placement: {line: {origin_m: [0, 0, 5], spacing_m: 30, bearing_deg: 90}}\n"
            "    mission: {type: waypoints, relative: true, waypoints: [[2000, 0]], depth_m: 5}\n",
            cwd);
    fclose(f);

    /* 1. Refusals. */
    const char *r1[] = {"run",   path,  "-o",           ox,      "--no-plots",
                        "--dds", "202", "--dds-config", missing, NULL};
    CHECK_ABS(run_says(dir, "r1", r1, "missing.xml", &said), 1, 0,
              "run: a missing --dds-config, exit 1");
    CHECK(said, "and the message names the file");
    CHECK(access(ox, F_OK) != 0, "and no output folder was made");
    const char *r2[] = {"monitor", "--once",       "--domain", "202", "--timeout",
                        "1",       "--dds-config", missing,    NULL};
    CHECK_ABS(run_says(dir, "r2", r2, "missing.xml", &said), 1, 0,
              "monitor: a missing --dds-config, exit 1");
    CHECK(said, "and the message names the file");
    const char *r3[] = {"command", "--id",         "0",        "--depth", "3",
                        "--fleet", "cfg",          "--domain", "202",     "--timeout",
                        "1",       "--dds-config", missing,    NULL};
    CHECK_ABS(run_says(dir, "r3", r3, "missing.xml", &said), 1, 0,
              "command: a missing --dds-config, exit 1");
    CHECK(said, "and the message names the file");
    const char *r4[] = {"run",   path,  "-o",           ox,    "--no-plots",
                        "--dds", "202", "--dds-config", empty, NULL};
    CHECK_ABS(run_says(dir, "r4", r4, "is empty", &said), 1, 0,
              "run: an empty --dds-config, exit 1");
    CHECK(said && access(ox, F_OK) != 0, "it says the file is empty, and wrote nothing");
    const char *r5[] = {"monitor", "--once",       "--domain", "202", "--timeout",
                        "1",       "--dds-config", bogus,      NULL};
    CHECK_ABS(run_says(dir, "r5", r5, "Cyclone DDS refused this configuration", &said), 1, 0,
              "monitor: a configuration Cyclone refuses, exit 1");
    CHECK(said, "and the message says Cyclone refused the file");
    const char *r6[] = {"run", path, "-o", ox, "--no-plots", "--fleet", "a", NULL};
    CHECK_ABS(run_says(dir, "r6", r6, "are for a run on DDS", &said), 1, 0,
              "--fleet without DDS, exit 1");
    CHECK(said && access(ox, F_OK) != 0, "it says why, and wrote nothing");
    const char *r7[] = {"run", path, "-o", ox, "--no-plots", "--accept-commands", NULL};
    CHECK_ABS(run_says(dir, "r7", r7, "are for a run on DDS", &said), 1, 0,
              "--accept-commands without DDS, exit 1");
    const char *r8[] = {"run",   path,  "-o",      ox,    "--no-plots",
                        "--dds", "202", "--fleet", "a b", NULL};
    CHECK_ABS(run_says(dir, "r8", r8, "letters, digits", &said), 2, 0, "--fleet 'a b', exit 2");
    CHECK(said && access(ox, F_OK) != 0, "it says what a fleet name may hold, and wrote nothing");

    /* 2 and 3: a run on the user's file, one without and one with --accept-commands. */
    shoal_dds_ctx_def cd;
    shoal_dds_ctx_def_default(&cd);
    cd.domain_id = 202;
    cd.config_file = cfg; /* this process on the file too */
    shoal_dds_ctx *ctx = NULL;
    shoal_error err;
    REQUIRE(!shoal_dds_ctx_create(&cd, &ctx, &err), "a context on domain 202 from the file");
    CHECK(shoal_dds_ctx_config_source(ctx) == SHOAL_DDS_CONFIG_FILE,
          "it says it came from the file");
    shoal_dds_sub_def sd;
    shoal_dds_sub_def_default(&sd);
    sd.fleet = "cfg";
    shoal_dds_sub *sub = NULL;
    REQUIRE(!shoal_dds_sub_create(ctx, &sd, &sub, &err), "an event reader on domain 202");

    const char *a1[] = {"run",   path,  "-o",           o1,  "--no-plots", "--rate", "10",
                        "--dds", "202", "--dds-config", cfg, NULL};
    const char *a2[] = {"run",   path,  "-o",           o2,  "--no-plots",        "--rate", "10",
                        "--dds", "205", "--dds-config", cfg, "--accept-commands", NULL};
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const pid_t q1 = scn_spawn(dir, "user", a1), q2 = scn_spawn(dir, "accept", a2);
    struct timespec moment = {0, 300000000};
    nanosleep(&moment, NULL);

    const char *mon[] = {"monitor", "--once",       "--domain", "202", "--timeout",
                         "12",      "--dds-config", cfg,        NULL};
    CHECK_ABS(scn_run(dir, "monitor", mon), 0, 0, "monitor --dds-config: the full set of the run");
    snprintf(p, sizeof p, "%s/monitor.out", dir);
    char *t = scn_slurp(p);
    CHECK(t && strstr(t, "fleet cfg  vehicles 3/3"),
          "the fleet, named after its scenario, with 3 vehicles");
    if (!t || !strstr(t, "fleet cfg  vehicles 3/3")) scn_show(dir, "monitor");
    free(t);

    /* A valid command from this process: delivered, and refused by the fleet. */
    shoal_dds_command c;
    memset(&c, 0, sizeof c);
    strcpy(c.fleet, "cfg");
    c.id = 0;
    c.seq = 41;
    c.fields = SHOAL_DDS_CMD_DEPTH;
    c.depth_m = 10.0;
    CHECK(shoal_dds_command_send(ctx, &c, 8.0, &err) == SHOAL_OK, "the command was delivered");
    seen S = {0, 0};
    for (int k = 0; k < 100 && !S.not_accepted; k++)
        shoal_dds_sub_poll(sub, 0.1, NULL, on_event, &S, NULL, NULL, &err);
    CHECK_ABS(S.not_accepted, 1, 0,
              "one COMMAND_REJECTED event: NOT_ACCEPTED, vehicle 0, fleet cfg");

    /* The same command through `shoal command --dds-config FILE` to the run that accepts. */
    char cmd[1600];
    snprintf(cmd, sizeof cmd,
             "unset CYCLONEDDS_URI; exec \"$SHOAL_CLI\" command --id 0 --depth 10 --domain 205 "
             "--timeout 8 --dds-config '%s' >&2",
             cfg);
    const int st = system(cmd);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0, "shoal command --dds-config FILE: delivered");

    const double deadline = (double)t0.tv_sec + 60.0;
    CHECK_ABS(scn_wait_until(q1, deadline), 0, 0, "the run on the user's file finished on its own");
    CHECK_ABS(scn_wait_until(q2, deadline), 0, 0,
              "the run with --accept-commands finished on its own");
    shoal_dds_sub_destroy(sub);
    shoal_dds_ctx_destroy(ctx);

    json_t *s1 = scn_summary(o1), *s2 = scn_summary(o2);
    REQUIRE(s1 && s2, "both summaries");
    json_t *d1 = json_object_get(s1, "dds"), *d2 = json_object_get(s2, "dds");
    CHECK(!strcmp(scn_str(d1, "config"), "file") && !strcmp(scn_str(d2, "config"), "file"),
          "both ran on the file");
    CHECK(json_is_false(json_object_get(d1, "accepts_commands")), "the first took no commands");
    CHECK(json_is_true(json_object_get(d2, "accepts_commands")), "the second took them");
    CHECK_ABS(scn_num(d1, "commands_applied"), 0, 0, "no command applied on the user's file");
    CHECK_ABS(scn_num(d1, "commands_rejected"), 1, 0, "one refused");
    CHECK_ABS(scn_num(json_object_get(d1, "rejected_by_reason"), "not_accepted"), 1, 0,
              "refused as not_accepted");
    CHECK_ABS(scn_num(d2, "commands_applied"), 1, 0, "with --accept-commands: applied");
    CHECK_ABS(scn_num(d2, "commands_rejected"), 0, 0, "and none refused");
    json_decref(s1);
    json_decref(s2);

    snprintf(p, sizeof p, "%s/events.csv", o1);
    char *e1 = scn_slurp(p);
    CHECK(e1 && scn_count_lines(e1, ",command_rejected,", "commands not accepted") == 1,
          "the refusal is logged once in events.csv");
    CHECK(e1 && scn_count_lines(e1, ",commanded,", NULL) == 0, "no vehicle was commanded");
    snprintf(p, sizeof p, "%s/events.csv", o2);
    char *e2 = scn_slurp(p);
    CHECK(e2 && scn_count_lines(e2, ",commanded,", ",0,") == 1,
          "with --accept-commands vehicle 0 was");
    double r[SCN_STATE_COLS], lo, hi;
    CHECK(scn_state_rows(o1, 0, r, &lo, &hi) > 20, "state.csv has vehicle 0's rows");
    CHECK_ABS(fmax(hi - 5.0, 5.0 - lo), 0.0, 1e-9,
              "on the user's file vehicle 0's depth setpoint never left its mission's 5 m");
    /* The command arrives within ~3 s of wall time (30 s simulated at --rate 10); the depth ramp
     * of 0.4 m/s (scenarios/README.md) takes the setpoint from 5 to 10 m in 12.5 s, before 60 s. */
    CHECK(scn_state_rows(o2, 0, r, &lo, &hi) > 20, "state.csv has vehicle 0's rows");
    CHECK_ABS(hi, 10.0, 1e-9, "with --accept-commands its setpoint reached the commanded 10 m");
    if (shoal_test_failures) {
        scn_show(dir, "user");
        scn_show(dir, "accept");
        if (e1) fprintf(stderr, "--- events.csv (user file)\n%s\n", e1);
    }
    free(e1);
    free(e2);
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_dds_config");
}
