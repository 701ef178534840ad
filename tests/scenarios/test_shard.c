/* test_shard.c — `shoal run --shard K/N` : a leader and its follower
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
 *   6. with output.dds (domain 165, shards on 166) each shard publishes only its own vehicles:
 *      a monitor never sees shard 0's unstepped replica of the follower;
 *   7. a leader whose route ends early (domain 167): its shard leaves after publishing its parked
 *      state, the follower's shard stops waiting for it and its follower ends exactly as in one
 *      process;
 *   8. the same with a lossy channel (loss 0.4, domain 168): the same messages are lost;
 *   9. a search team over three shards (domain 169): the finder's and the reported searchers'
 *      outcomes reach the other shards with their states, so every searcher ends as in one
 *      process;
 *  10. shard 1 alone (no shard 0) ends with an error after its --shard-timeout of 1 s instead of
 *      hanging. */
#include "scn_fixture.h"

#include "fleet/dds/shoal_dds.h"

static const char *const SRC = "tests/data/scenarios/formation_shard.yaml";

typedef struct {
    int n0, n1, stale1; /* states of vehicle 0, 1; of 1 at its start position after 10 s */
} shard_seen;

static void on_shard_state(void *user, const shoal_dds_state *st) {
    shard_seen *S = user;
    if (st->id == 0) S->n0++;
    if (st->id != 1) return;
    S->n1++;
    if (st->time_s > 10.0 && fabs(st->pos_m[0] + 45.0) < 1e-9 && fabs(st->pos_m[1] + 35.0) < 1e-9)
        S->stale1++;
}

/* Run `scenario` as n shards (n <= 4) side by side on DDS domain `domain`: shard k writes into
 * DIR/<tag>k (its output in DIR/<tag>k.out and .err), each bounded to limit_s (killed past it).
 * out[k] gets the folders. 1 if every shard exited 0; the failing ones' output is shown. */
static int run_shards(const char *dir, const char *scenario, unsigned n, const char *domain,
                      const char *tag, double limit_s, char out[][400]) {
    pid_t ps[4];
    char name[4][64], part[4][16];
    for (unsigned k = 0; k < n && k < 4; k++) {
        snprintf(name[k], sizeof name[k], "%s%u", tag, k);
        snprintf(part[k], sizeof part[k], "%u/%u", k, n);
        snprintf(out[k], 400, "%s/%s", dir, name[k]);
        const char *a[] = {"run",        scenario,          "-o",    out[k],
                           "--no-plots", "--shard",         part[k], "--shard-domain",
                           domain,       "--shard-timeout", "10",    NULL};
        ps[k] = scn_spawn(dir, name[k], a);
    }
    int ok = 1;
    for (unsigned k = 0; k < n && k < 4; k++) {
        const int rc = scn_wait_bounded(ps[k], limit_s);
        if (rc) scn_show(dir, name[k]);
        ok &= rc == 0;
    }
    return ok;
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
    const char *a1[] = {"run",        SRC,
                        "-o",         o1,
                        "--no-plots", "--shard",
                        "1/2",        "--shard-domain",
                        "163",        "--shard-timeout",
                        "10",         NULL};
    const char *a0[] = {"run",        SRC,
                        "-o",         o0,
                        "--no-plots", "--shard",
                        "0/2",        "--shard-domain",
                        "163",        "--shard-timeout",
                        "10",         NULL};
    pid_t p1 = scn_spawn(dir, "s1", a1), p0 = scn_spawn(dir, "s0", a0);
    const int rc0 = scn_wait_bounded(p0, 20.0), rc1 = scn_wait_bounded(p1, 20.0);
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
    fprintf(stderr,
            "  follower formation RMS: one process %.10f m, shard 1/2 %.10f m, shard 0/2's "
            "unfed replica %.3f m\n",
            rms_one, rms_s1, rms_s0);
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

    /* With output.dds on (domain 165), each shard publishes its own vehicles only: a monitor
     * sees vehicle 1 moving (shard 1 owns it), never shard 0's unstepped replica of it, which
     * stays at its start (-45, -35). Shards on domain 166. */
    {
        char cwd[1024], yaml[700], od0[700], od1[700];
        REQUIRE(getcwd(cwd, sizeof cwd) != NULL, "the working directory");
        snprintf(yaml, sizeof yaml, "%s/formation_dds.yaml", dir);
        FILE *f = fopen(yaml, "w");
        REQUIRE(f != NULL, "write the DDS variant");
        fprintf(f,
                "scenario: formation_dds\nseed: 3\nduration_s: 60\n"
                "comms: {period_s: 2, range_m: 1000, loss: 0.0}\n"
                "output: {dds: {rate_hz: 2, domain: 165}}\ngroups:\n"
                "  - name: lead\n    vehicle: %s/vehicle/starfish_sonar.yaml\n"
                "    placement: {at: [0, 0, 10]}\n"
                "    mission: {type: waypoints, waypoints: [[700, 0]], depth_m: 10}\n"
                "  - name: wing\n    vehicle: %s/vehicle/starfish_long.yaml\n"
                "    placement: {at: [-45, -35, 10]}\n"
                "    mission: {type: follow, leader: lead, offset_m: [[-20, -20, 0]]}\n",
                cwd, cwd);
        fclose(f);
        shoal_dds_ctx_def cd;
        shoal_dds_ctx_def_default(&cd);
        cd.domain_id = 165; /* env_uri NULL: the embedded loopback configuration */
        shoal_dds_ctx *ctx = NULL;
        shoal_error e;
        REQUIRE(!shoal_dds_ctx_create(&cd, &ctx, &e), "a loopback monitor context, domain 165");
        shoal_dds_sub_def sd;
        shoal_dds_sub_def_default(&sd);
        sd.reliable = 1;
        shoal_dds_sub *sub = NULL;
        REQUIRE(!shoal_dds_sub_create(ctx, &sd, &sub, &e), "a monitor on domain 165");
        snprintf(od0, sizeof od0, "%s/d0", dir);
        snprintf(od1, sizeof od1, "%s/d1", dir);
        const char *b1[] = {"run",        yaml,
                            "-o",         od1,
                            "--no-plots", "--shard",
                            "1/2",        "--shard-domain",
                            "166",        "--shard-timeout",
                            "10",         "--rate",
                            "20",         NULL};
        const char *b0[] = {"run",        yaml,
                            "-o",         od0,
                            "--no-plots", "--shard",
                            "0/2",        "--shard-domain",
                            "166",        "--shard-timeout",
                            "10",         "--rate",
                            "20",         NULL};
        pid_t q1 = scn_spawn(dir, "d1", b1), q0 = scn_spawn(dir, "d0", b0);
        shard_seen seen = {0, 0, 0};
        struct timespec w0, wn;
        clock_gettime(CLOCK_MONOTONIC, &w0);
        int left = 2, rc[2] = {-1, -1};
        while (left > 0) {
            clock_gettime(CLOCK_MONOTONIC, &wn);
            if (wn.tv_sec - w0.tv_sec > 20) break;
            shoal_dds_sub_poll(sub, 0.05, on_shard_state, NULL, &seen, NULL, NULL, &e);
            pid_t ps[2] = {q0, q1};
            for (int k = 0; k < 2; k++) {
                int st = 0;
                if (rc[k] < 0 && waitpid(ps[k], &st, WNOHANG) == ps[k]) {
                    rc[k] = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
                    left--;
                }
            }
        }
        shoal_dds_sub_poll(sub, 0.2, on_shard_state, NULL, &seen, NULL, NULL, &e);
        if (rc[0] < 0) kill(q0, SIGKILL), scn_wait(q0);
        if (rc[1] < 0) kill(q1, SIGKILL), scn_wait(q1);
        shoal_dds_sub_destroy(sub);
        shoal_dds_ctx_destroy(ctx);
        if (rc[0] || rc[1]) scn_show(dir, "d0"), scn_show(dir, "d1");
        CHECK(rc[0] == 0 && rc[1] == 0, "both DDS-publishing shards end well within 20 s");
        fprintf(stderr,
                "  monitor: vehicle 0 %d states, vehicle 1 %d states, %d of them at the "
                "start after 10 s\n",
                seen.n0, seen.n1, seen.stale1);
        CHECK(seen.n0 > 20 && seen.n1 > 20, "the monitor got both vehicles' states");
        CHECK(seen.stale1 == 0, "no state of vehicle 1 came from shard 0's replica");
    }

    /* The leader's route ends early (150 m): in one process the follower ends on hearing it,
     * and so it must in two shards (domain 167): shard 0 leaves once its leader is done, after
     * publishing its parked state; shard 1 stops waiting for it and runs on until its follower
     * is done, at the same time as in one process. */
    {
        char v1[700], v2[700], eo[700];
        REQUIRE(scn_variant(SRC, dir, "formation_end1.yaml", "waypoints: [[700, 0]]",
                            "waypoints: [[150, 0]]", v1, sizeof v1) == 0 &&
                    scn_variant(v1, dir, "formation_end.yaml", "duration_s: 120", "duration_s: 400",
                                v2, sizeof v2) == 0,
                "the early-end variant");
        snprintf(eo, sizeof eo, "%s/eo", dir);
        const char *ao[] = {"run", v2, "-o", eo, "--no-plots", NULL};
        REQUIRE(scn_run(dir, "eo", ao) == 0, "one-process early-end run");
        json_t *jo = scn_summary(eo);
        REQUIRE(jo, "its summary");
        json_t *lo = json_array_get(json_object_get(jo, "vehicles"), 0),
               *wo = json_array_get(json_object_get(jo, "vehicles"), 1);
        const double lead_end = scn_num(lo, "t_end_s"), wing_end = scn_num(wo, "t_end_s");
        CHECK(!strcmp(scn_str(lo, "result"), "complete") &&
                  !strcmp(scn_str(wo, "result"), "complete") && lead_end < wing_end &&
                  wing_end < 400.0,
              "one process: the leader completes first, the follower then ends too");
        char e[2][400];
        CHECK(run_shards(dir, v2, 2, "167", "e", 30.0, e),
              "both early-end shards end well within 30 s");
        json_t *j0e = scn_summary(e[0]), *j1e = scn_summary(e[1]);
        REQUIRE(j0e && j1e, "both shards' summaries");
        const double s0_end = scn_num(j0e, "t_end_s"), s1_end = scn_num(j1e, "t_end_s");
        const double s0_lead = scn_num(json_array_get(json_object_get(j0e, "vehicles"), 0),
                                       "t_end_s");
        json_t *w1 = json_array_get(json_object_get(j1e, "vehicles"), 1);
        fprintf(stderr,
                "  early end: one process lead %.2f s, wing %.2f s; shard 0 ran to %.2f s, "
                "shard 1 to %.2f s, its wing ended %.2f s\n",
                lead_end, wing_end, s0_end, s1_end, scn_num(w1, "t_end_s"));
        CHECK_ABS(s0_lead, lead_end, 1e-9, "shard 0's leader ends when it does in one process");
        CHECK(s0_end < s1_end, "shard 0 left before shard 1");
        CHECK_ABS(scn_num(w1, "t_end_s"), wing_end, 1e-9,
                  "shard 1's follower ends as in one process");
        CHECK(!strcmp(scn_str(w1, "result"), "complete"), "and completes");
        CHECK_ABS(scn_num(w1, "formation_rms_m"), scn_num(wo, "formation_rms_m"), 1e-6,
                  "with the same formation RMS");
        json_decref(jo);
        json_decref(j0e);
        json_decref(j1e);
    }

    /* A lossy channel (loss 0.4, domain 168): each delivery's draw is its own (comms.c), so
     * shard 1 loses exactly the leader messages the one-process run loses. */
    {
        char vl[700], lo_[700];
        REQUIRE(scn_variant(SRC, dir, "formation_lossy.yaml", "loss: 0.0", "loss: 0.4", vl,
                            sizeof vl) == 0,
                "the lossy variant");
        snprintf(lo_, sizeof lo_, "%s/lo", dir);
        const char *ao[] = {"run", vl, "-o", lo_, "--no-plots", NULL};
        REQUIRE(scn_run(dir, "lo", ao) == 0, "one-process lossy run");
        char l[2][400];
        CHECK(run_shards(dir, vl, 2, "168", "l", 30.0, l),
              "both lossy shards end well within 30 s");
        json_t *jo = scn_summary(lo_), *j1 = scn_summary(l[1]);
        REQUIRE(jo && j1, "the lossy summaries");
        json_t *wo = json_array_get(json_object_get(jo, "vehicles"), 1),
               *w1 = json_array_get(json_object_get(j1, "vehicles"), 1);
        fprintf(stderr, "  loss 0.4: formation RMS one process %.10f m, shard 1/2 %.10f m\n",
                scn_num(wo, "formation_rms_m"), scn_num(w1, "formation_rms_m"));
        CHECK_ABS(scn_num(w1, "formation_rms_m"), scn_num(wo, "formation_rms_m"), 1e-6,
                  "lossy channel: the follower's RMS is the one-process one");
        CHECK(fabs(scn_num(wo, "formation_rms_m") - rms_one) > 1e-6,
              "(the losses do change the run: the lossless RMS differs)");
        json_decref(jo);
        json_decref(j1);
    }

    /* A search team split over three shards (domain 169; every searcher listens to the other
     * two): the finder's `found` and the others' `reported` travel with their states
     * (mission_result), so every searcher ends as in one process, at the same time. */
    {
        const char *SS = "tests/data/scenarios/search_small.yaml";
        char so[400], sk[3][400];
        snprintf(so, sizeof so, "%s/so", dir);
        const char *ao[] = {"run", SS, "-o", so, "--no-plots", NULL};
        REQUIRE(scn_run(dir, "so", ao) == 0, "one-process search run");
        const int all_ok = run_shards(dir, SS, 3, "169", "t", 40.0, sk);
        CHECK(all_ok, "three search shards end well within 40 s");
        json_t *jo = scn_summary(so);
        REQUIRE(jo, "the search summary");
        for (int i = 0; i < 3; i++) {
            json_t *js = scn_summary(sk[i]); /* searcher i lives in shard i */
            REQUIRE(js, "a shard's search summary");
            json_t *vo = json_array_get(json_object_get(jo, "vehicles"), (size_t)i),
                   *vs = json_array_get(json_object_get(js, "vehicles"), (size_t)i);
            char what[160];
            snprintf(what, sizeof what, "searcher %d in shard %d/3: result '%s' as in one process",
                     i, i, scn_str(vo, "result"));
            CHECK(json_object_get(vs, "replica") == NULL &&
                      !strcmp(scn_str(vs, "result"), scn_str(vo, "result")),
                  what);
            snprintf(what, sizeof what, "searcher %d: ends at %.1f s as in one process", i,
                     scn_num(vo, "t_end_s"));
            CHECK_ABS(scn_num(vs, "t_end_s"), scn_num(vo, "t_end_s"), 1e-9, what);
            json_decref(js);
        }
        json_decref(jo);
    }

    snprintf(oa, sizeof oa, "%s/alone", dir);
    const char *aa[] = {"run",        SRC,
                        "-o",         oa,
                        "--no-plots", "--shard",
                        "1/2",        "--shard-domain",
                        "164",        "--shard-timeout",
                        "1",          NULL};
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    const int rca = scn_wait_bounded(scn_spawn(dir, "alone", aa), 15.0);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    const double wall = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    CHECK(rca > 0 && rca < 128, "shard 1 without shard 0 exits with an error");
    CHECK(wall < 10.0, "and does so soon after its 1 s timeout, not after the 15 s kill");
    snprintf(p, sizeof p, "%s/alone.err", dir);
    char *err = scn_slurp(p);
    CHECK(err && strstr(err, "did not appear on DDS domain 164"),
          "the error names the missing peers");
    free(err);
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_shard");
}
