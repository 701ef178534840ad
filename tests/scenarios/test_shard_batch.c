/* test_shard_batch.c — flow control between shards in batch mode (more than 1 024 lanes each):
 * tests/data/scenarios/shard_batch.yaml as two shards of 1 100 vehicles over loopback DDS,
 * domains 183 and 184 (unused by the other tests). Shard 0 (the leader and 1 099 idle vehicles)
 * needs nothing of shard 1 (a follower of that leader and 1 099 more), so nothing but the
 * exchange holds it back: while shard 1 is stopped (SIGSTOP, as a shard on a busy machine
 * stalls), shard 0 runs ahead until shard 1's reader (at most 64 batches) and its writer's
 * buffer are full.
 *   1. stalled 4 s with a --shard-timeout of 10 s: shard 0's writes wait for shard 1 (they
 *      block up to the timeout), so no state is lost: both shards end well and shard 1 applied
 *      the leader's state at every tick, 40 s / 0.1 s + 1 = 401 (t = 0, 0.1, ..., 40). Before,
 *      a write blocked 1 s and then failed unnoticed, and shard 1 ended with "vehicle 0's state
 *      at ... never arrived";
 *   2. stalled 6 s with a timeout of 2 s: shard 0's write fails after its 2 s and shard 0 says
 *      so (exit 1, "writing its states at ... failed"), where before it ended well having lost
 *      the states. Each shard is bounded to 120 s of wall time (killed past it).
 */
#include "scn_fixture.h"

static const char *const SRC = "tests/data/scenarios/shard_batch.yaml";

/* 1 once DIR/<name>/state.csv holds a row at t = 1 s: that shard has matched its peers and is
 * stepping. Waits at most limit_s. */
static int stepping(const char *out, double limit_s) {
    char p[600];
    snprintf(p, sizeof p, "%s/state.csv", out);
    for (double t = 0; t < limit_s; t += 0.05) {
        char *s = scn_slurp(p);
        const int yes = s && strstr(s, "\n1.00,") != NULL;
        free(s);
        if (yes) return 1;
        struct timespec ts = {0, 50000000L};
        nanosleep(&ts, NULL);
    }
    return 0;
}

/* The two shards on `domain` with `timeout` (s), shard 1 stopped for stall_s once it steps.
 * rc[k]: each shard's exit status; out[k] its folder. */
static void run_stalled(const char *dir, const char *tag, const char *domain, const char *timeout,
                        double stall_s, int rc[2], char out[2][400]) {
    pid_t ps[2];
    char name[2][64];
    for (int k = 0; k < 2; k++) {
        snprintf(name[k], sizeof name[k], "%s%d", tag, k);
        snprintf(out[k], 400, "%s/%s", dir, name[k]);
        const char *a[] = {"run",
                           SRC,
                           "-o",
                           out[k],
                           "--no-plots",
                           "--shard",
                           k ? "1/2" : "0/2",
                           "--shard-domain",
                           domain,
                           "--shard-timeout",
                           timeout,
                           NULL};
        ps[k] = scn_spawn(dir, name[k], a);
    }
    const int on = stepping(out[1], 60.0);
    CHECK(on, "shard 1 steps (its state.csv has t = 1 s)");
    if (on) {
        kill(ps[1], SIGSTOP);
        struct timespec ts = {(time_t)stall_s, (long)((stall_s - (time_t)stall_s) * 1e9)};
        nanosleep(&ts, NULL);
        kill(ps[1], SIGCONT);
    }
    for (int k = 0; k < 2; k++) rc[k] = scn_wait_bounded(ps[k], 120.0);
}

int main(void) {
    char dir[256], out[2][400];
    int rc[2];
    scn_tmpdir(dir, sizeof dir, "shardbatch");
    /* 1. a stall within the timeout: shard 0 waits for shard 1, nothing is lost */
    run_stalled(dir, "a", "183", "10", 4.0, rc, out);
    for (int k = 0; k < 2; k++) {
        if (rc[k]) scn_show(dir, k ? "a1" : "a0");
        CHECK(rc[k] == 0, k ? "shard 1 ends well after its stall" : "shard 0 ends well");
    }
    json_t *j = scn_summary(out[1]);
    CHECK(j != NULL, "shard 1's summary.json");
    if (j)
        CHECK_ABS(scn_num(json_object_get(j, "shard"), "remote_states_applied"), 401, 0,
                  "every one of the leader's 401 states applied (40 s / 0.1 s + 1)");
    json_decref(j);
    /* 2. a stall past the timeout: shard 0's write fails, and it says so */
    run_stalled(dir, "b", "184", "2", 6.0, rc, out);
    char p[600];
    snprintf(p, sizeof p, "%s/b0.err", dir);
    char *e = scn_slurp(p);
    CHECK(rc[0] == 1 && e && strstr(e, "shard 0/2: writing its states at ") &&
              strstr(e, "another shard did not take them within 2 s"),
          "shard 0 reports the write that failed");
    if (rc[0] != 1 || !e || !strstr(e, "writing its states")) scn_show(dir, "b0");
    free(e);
    CHECK(rc[1] == 1, "shard 1 ends with an error too (its leader's state is missing)");
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_shard_batch");
}
