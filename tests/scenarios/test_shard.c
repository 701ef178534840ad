/* test_shard.c — `shoal run --shard K/N` (issue 7, "DDS" item 5): a leader and its follower
 * (tests/data/scenarios/formation_shard.yaml, 120 s) run as one process and as two shards over
 * loopback DDS, domains 163 and 164 (unused by the other tests: 87, 88, 150-159).
 *   1. the two-shard run ends well in both processes, each bounded to 20 s of wall time (killed
 *      past it);
 *   2. shard 1 (the follower) applied the leader's state at every tick: 120 s / 0.1 s + 1 =
 *      1201 states (t = 0, 0.1, ..., 120);
 *   3. the follower's formation RMS error matches the one-process run. Tolerance: shard 1 takes
 *      the leader's state stamped exactly t before the tick at t (lockstep), so the DDS delay
 *      costs wall time only and delays no simulated message; the doubles travel bit-exact (CDR).
 *      The expected difference is 0; 1e-6 m allows for summary.json's decimal printing
 *      (scenarios/README.md, "Shards");
 *   4. shard 0's replica of the follower gets no behaviour and no states (nobody there needs
 *      it), so its RMS there is not the follower's: the agreement in 3 comes over DDS;
 *   5. each shard steps only its own vehicles: shard 0's replica of the follower stays where it
 *      started, is marked a replica in summary.json and is not in shard 0's state.csv;
 *   6. shard 1 alone (no shard 0) ends with an error after its --shard-timeout of 1 s instead of
 *      hanging. */
#include "scn_fixture.h"

static const char *const SRC = "tests/data/scenarios/formation_shard.yaml";

/* Wait for pid at most limit_s; kill it past that. Exit status, or -1 if it had to be killed. */
static int wait_bounded(pid_t pid, double limit_s) {
    for (double t = 0; t < limit_s; t += 0.05) {
        int st = 0;
        pid_t r = waitpid(pid, &st, WNOHANG);
        if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        struct timespec ts = {0, 50000000L};
        nanosleep(&ts, NULL);
    }
    kill(pid, SIGKILL);
    scn_wait(pid);
    return -1;
}

static double wing_rms(const char *out) {
    json_t *j = scn_summary(out);
    if (!j) return NAN;
    const double r = scn_num(scn_find(j, "missions", "group", "wing"), "formation_rms_m");
    json_decref(j);
    return r;
}

int main(void) {
    char dir[256], o0[400], o1[400], oa[400];
    scn_tmpdir(dir, sizeof dir, "shard");

    json_t *j = scn_run_summary(dir, SRC, NULL);
    REQUIRE(j, "one-process run");
    const double rms_one = scn_num(scn_find(j, "missions", "group", "wing"), "formation_rms_m");
    json_decref(j);
    CHECK(rms_one < 2.0, "one process: formation RMS < 2 m (test_formation's bar)");

    snprintf(o0, sizeof o0, "%s/s0", dir);
    snprintf(o1, sizeof o1, "%s/s1", dir);
    const char *a1[] = {"run", SRC, "-o", o1, "--no-plots", "--shard", "1/2", "--shard-domain", "163",
                        "--shard-timeout", "10", NULL};
    const char *a0[] = {"run", SRC, "-o", o0, "--no-plots", "--shard", "0/2", "--shard-domain", "163",
                        "--shard-timeout", "10", NULL};
    pid_t p1 = scn_spawn(dir, "s1", a1), p0 = scn_spawn(dir, "s0", a0);
    const int rc0 = wait_bounded(p0, 20.0), rc1 = wait_bounded(p1, 20.0);
    if (rc0 || rc1) {
        scn_show(dir, "s0");
        scn_show(dir, "s1");
    }
    REQUIRE(rc0 == 0, "shard 0/2 ends well within 20 s");
    REQUIRE(rc1 == 0, "shard 1/2 ends well within 20 s");

    char p[700];
    snprintf(p, sizeof p, "%s/s1.out", dir);
    char *out1 = scn_slurp(p);
    REQUIRE(out1, "shard 1's output");
    CHECK(strstr(out1, "shard 1/2: vehicles 1..1, 1201 remote states applied") != NULL,
          "shard 1 applied the leader's state at all 1201 ticks");
    free(out1);

    const double rms_s1 = wing_rms(o1), rms_s0 = wing_rms(o0);
    fprintf(stderr, "  follower formation RMS: one process %.10f m, shard 1/2 %.10f m, shard 0/2's "
                    "unfed replica %.3f m\n", rms_one, rms_s1, rms_s0);
    CHECK_ABS(rms_s1, rms_one, 1e-6, "two shards: the follower's RMS is the one-process one");
    CHECK(!(fabs(rms_s0 - rms_one) < 1e-3), "shard 0's replica of the follower is not fed");

    /* Each shard steps only its own vehicles (shoal_fleet_set_range): shard 0's replica of the
     * follower never moves (0 m travelled), it is marked a replica, and shard 0's state log has
     * no row of it. */
    json_t *j0 = scn_summary(o0);
    REQUIRE(j0, "shard 0's summary");
    json_t *sh = json_object_get(j0, "shard");
    CHECK(scn_num(sh, "first_id") == 0 && scn_num(sh, "last_id") == 0,
          "shard 0's summary says it owns vehicle 0 only");
    json_t *veh = json_object_get(j0, "vehicles");
    json_t *lead = json_array_get(veh, 0), *rep = json_array_get(veh, 1);
    CHECK(json_object_get(lead, "replica") == NULL && scn_num(lead, "distance_m") > 100.0,
          "shard 0 stepped its leader (> 100 m travelled)");
    CHECK(json_is_true(json_object_get(rep, "replica")) && scn_num(rep, "distance_m") == 0.0,
          "shard 0 did not step its replica of the follower (marked replica, 0 m travelled)");
    json_decref(j0);
    snprintf(p, sizeof p, "%s/state.csv", o0);
    char *log0 = scn_slurp(p);
    REQUIRE(log0, "shard 0's state.csv");
    int rows0 = 0, rows1 = 0;
    for (const char *l = strchr(log0, '\n'); l && l[1]; l = strchr(l + 1, '\n')) {
        const char *c = strchr(l + 1, ',');
        if (c && c[1] == '0' && c[2] == ',') rows0++;
        if (c && c[1] == '1' && c[2] == ',') rows1++;
    }
    CHECK(rows0 > 10 && rows1 == 0, "shard 0's state.csv logs its leader only");
    free(log0);

    snprintf(oa, sizeof oa, "%s/alone", dir);
    const char *aa[] = {"run", SRC, "-o", oa, "--no-plots", "--shard", "1/2", "--shard-domain", "164",
                        "--shard-timeout", "1", NULL};
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    const int rca = wait_bounded(scn_spawn(dir, "alone", aa), 15.0);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    const double wall = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    CHECK(rca > 0 && rca < 128, "shard 1 without shard 0 exits with an error");
    CHECK(wall < 10.0, "and does so soon after its 1 s timeout, not after the 15 s kill");
    snprintf(p, sizeof p, "%s/alone.err", dir);
    char *err = scn_slurp(p);
    CHECK(err && strstr(err, "did not appear on DDS domain 164"), "the error names the missing peers");
    free(err);
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_shard");
}
