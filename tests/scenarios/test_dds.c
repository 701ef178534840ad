/* test_dds.c — output.dds on: a run publishes its vehicles' states over DDS, and `shoal monitor
 * --once` on the same domain receives every vehicle (with its configuration name). The run is a
 * variant of formation_small.yaml with `output: {dds: {rate_hz: 2, domain: 87}}`, paced at 20x
 * real time so the monitor has time to discover it, then stopped with Ctrl-C. */
#include "scn_fixture.h"

int main(void) {
    char dir[256], path[1400], out[400], mon[1400];
    scn_tmpdir(dir, sizeof dir, "dds");
    snprintf(out, sizeof out, "%s/out", dir);
    REQUIRE(!scn_variant("tests/data/scenarios/formation_small.yaml", dir, "dds.yaml",
                         "comms: {period_s: 2, range_m: 1000, loss: 0.0}",
                         "comms: {period_s: 2, range_m: 1000, loss: 0.0}\n"
                         "output: {dds: {rate_hz: 2, domain: 87}}",
                         path, sizeof path),
            "write the DDS variant");
    const char *run_args[] = {"run", path, "-o", out, "--no-plots", "--rate", "20", NULL};
    pid_t run = scn_spawn(dir, "run", run_args);
    const char *mon_args[] = {"monitor", "--once", "--domain", "87", "--timeout", "12", NULL};
    const int mrc = scn_run(dir, "monitor", mon_args);
    kill(run, SIGINT);
    const int rrc = scn_wait(run);
    CHECK_ABS(mrc, 0, 0, "the monitor saw the full set of vehicles");
    CHECK(rrc == 130 || rrc == 0, "the run ended (stopped by Ctrl-C, or finished)");
    snprintf(mon, sizeof mon, "%s/monitor.out", dir);
    char *t = scn_slurp(mon);
    CHECK(t && strstr(t, "starfish_sonar") && strstr(t, "starfish_long"),
          "the monitor lists the vehicles' configurations");
    if (mrc != 0 || !t) {
        scn_show(dir, "monitor");
        scn_show(dir, "run");
    }
    free(t);
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_dds");
}
