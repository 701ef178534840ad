/* test_formation.c — leader–follower formation by acoustic broadcasts, asserted from the
 * summary.json of real runs of tests/data/scenarios/formation_small.yaml and two variants of its
 * comms line:
 *   - the formation RMS error after settling is under 2 m;
 *   - with loss probability 0.5 the formation still holds (bound below);
 *   - with a range below the team's spacing the followers lose the leader and report it. */
#include "scn_fixture.h"

static const char *const SRC = "tests/data/scenarios/formation_small.yaml";
static const char *const COMMS = "comms: {period_s: 2, range_m: 1000, loss: 0.0}";

int main(void) {
    char dir[256], path[1400];
    scn_tmpdir(dir, sizeof dir, "formation");

    /* 1. No loss. The acceptance bar: RMS error after settling (60 s) under 2 m. */
    json_t *j = scn_run_summary(dir, SRC, NULL);
    REQUIRE(j, "formation run");
    json_t *m = scn_find(j, "missions", "group", "wing");
    REQUIRE(m, "follow mission in the summary");
    const double rms0 = scn_num(m, "formation_rms_m");
    CHECK(rms0 < 2.0, "formation RMS after settling < 2 m");
    fprintf(stderr, "  formation RMS, no loss: %.3f m (max %.3f m)\n", rms0,
            scn_num(m, "formation_max_m"));
    CHECK_ABS(scn_num(m, "leader_lost_events"), 0, 0, "leader never lost");
    /* Broadcasts every 2 s from each of 3 vehicles over 300 s: the leader's reach both
     * followers: 2 × (300 / 2 + 1) = 302 attempts (t = 0, 2, ..., 300), all in range, none lost. */
    json_t *c = json_object_get(j, "comms");
    CHECK_ABS(scn_num(c, "attempts"), 302, 0, "attempts: leader's 151 broadcasts x 2 followers");
    CHECK_ABS(scn_num(c, "lost"), 0, 0, "no loss at probability 0");
    json_decref(j);

    /* 2. Loss 0.5. A follower extrapolates the leader from its last message at the broadcast
     * velocity; on a straight route at constant speed that estimate does not age, so losing half
     * the messages (a gap of k periods has probability 0.5^k) must not break the formation. The
     * bound: the same 2 m, and at most twice the lossless RMS + 0.5 m. */
    REQUIRE(!scn_variant(SRC, dir, "loss.yaml", COMMS,
                         "comms: {period_s: 2, range_m: 1000, loss: 0.5}", path, sizeof path),
            "write the loss variant");
    j = scn_run_summary(dir, path, NULL);
    REQUIRE(j, "formation run with loss 0.5");
    m = scn_find(j, "missions", "group", "wing");
    const double rms5 = scn_num(m, "formation_rms_m");
    fprintf(stderr, "  formation RMS, loss 0.5: %.3f m (max %.3f m)\n", rms5,
            scn_num(m, "formation_max_m"));
    CHECK(rms5 < 2.0, "loss 0.5: formation RMS < 2 m");
    CHECK(rms5 <= 2.0 * rms0 + 0.5, "loss 0.5: RMS within twice the lossless one + 0.5 m");
    c = json_object_get(j, "comms");
    /* 302 attempts at p = 0.5: σ = sqrt(302 · 0.25) = 8.7; 5σ = 43.4 around 151. */
    CHECK_ABS(scn_num(c, "lost"), 151, 43.4, "about half the deliveries lost");
    json_decref(j);

    /* 3. Range 20 m, less than the 28 m from the leader to a follower's slot
     * (sqrt(20² + 20²)) and the 25-30 m they start at: no message ever arrives. After
     * lost_after = 10 periods = 20 s without one the follower reports the leader lost (at the
     * first 0.1 s tick past 20 s) and its result is lost_leader. */
    REQUIRE(!scn_variant(SRC, dir, "range.yaml", COMMS,
                         "comms: {period_s: 2, range_m: 20, loss: 0.0}", path, sizeof path),
            "write the range variant");
    j = scn_run_summary(dir, path, NULL);
    REQUIRE(j, "formation run with a short range");
    c = json_object_get(j, "comms");
    CHECK_ABS(scn_num(c, "delivered"), 0, 0, "nothing delivered beyond 20 m");
    CHECK_ABS(scn_num(c, "out_of_range"), scn_num(c, "attempts"), 0, "every attempt out of range");
    for (int k = 0; k < 2; k++) {
        char name[16];
        snprintf(name, sizeof name, "wing.%d", k);
        json_t *v = scn_find(j, "vehicles", "name", name);
        REQUIRE(v, "follower in the summary");
        CHECK(!strcmp(scn_str(v, "result"), "lost_leader"), "follower reports the leader lost");
        CHECK(json_is_false(json_object_get(v, "leader_heard")), "never heard the leader");
    }
    /* The events log names the loss at 20.1 s. */
    char ev[1500];
    snprintf(ev, sizeof ev, "%s/out/events.csv", dir);
    char *log = scn_slurp(ev);
    REQUIRE(log, "events.csv");
    CHECK(strstr(log, "20.10,1,wing.0,leader_lost") != NULL, "wing.0 lost at 20.1 s in events.csv");
    CHECK(strstr(log, "20.10,2,wing.1,leader_lost") != NULL, "wing.1 lost at 20.1 s in events.csv");
    free(log);
    json_decref(j);

    /* 4. A follower that ranges (navigation ekf, aiding ranging) also hears the surface vehicle's
     * broadcasts, 400 m away (tests/data/scenarios/shard_nav_follow.yaml): only its leader's
     * may steer it. The leader runs north (ψ = 0, to [400, 0]); the boat's slot lies due east of
     * the follower's own (the boat 400 m east, moving north), so a follower taking the boat's
     * messages as the leader's turns towards 90°, one steering by its leader holds the
     * leader's course: after settling its heading setpoint stays within 45° (half way) of 0°
     * (taking the boat's messages: 88.9°). Its formation RMS measured on the truth is printed,
     * not bounded: it holds both vehicles' navigation errors, which the noise draws set (1.0 to
     * 4.6 m over seeds 1-10, the heading within 6.4-9.2° for seeds 1-10 and 15), so it cannot
     * tell this fault. */
    REQUIRE(!scn_variant("tests/data/scenarios/shard_nav_follow.yaml", dir, "ranging.yaml",
                         "starfish_long.yaml\n",
                         "starfish_modem.yaml\n    navigation: {mode: ekf, aiding: [ranging]}\n",
                         path, sizeof path),
            "write the ranging follower variant");
    j = scn_run_summary(dir, path, NULL);
    REQUIRE(j, "formation run with a ranging follower");
    m = scn_find(j, "missions", "group", "wing");
    REQUIRE(m, "follow mission in the summary");
    const double rmsr = scn_num(m, "formation_rms_m");
    char st[1500], line[1024];
    snprintf(st, sizeof st, "%s/out/state.csv", dir);
    FILE *sf = fopen(st, "r");
    REQUIRE(sf, "state.csv of the ranging follower run");
    double hd_max = 0.0;
    int rows = 0;
    if (!fgets(line, sizeof line, sf)) line[0] = 0; /* header */
    while (fgets(line, sizeof line, sf)) {
        double col[21];
        char *q = line;
        int k = 0;
        for (; k < 21 && q; k++) {
            col[k] = strtod(q, NULL);
            q = strchr(q, ',');
            if (q) q++;
        }
        /* t_s (0), id (1: the wing), heading_d_deg (20) */
        if (k < 21 || (int)col[1] != 1 || col[0] < 60.0) continue;
        const double hd = fabs(remainder(col[20], 360.0));
        if (hd > hd_max) hd_max = hd;
        rows++;
    }
    fclose(sf);
    CHECK(rows > 0, "the wing's rows after settling");
    CHECK(hd_max < 45.0, "ranging follower: heading setpoint within 45 deg of the leader's course");
    fprintf(stderr,
            "  formation RMS, ranging follower beside a surface vehicle: %.3f m; its heading "
            "setpoint at most %.1f deg off the leader's course\n",
            rmsr, hd_max);
    json_decref(j);
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_formation");
}
