/* test_shard_nav.c — `shoal run --shard K/N` with navigating groups gives the one-process run
 * (scenarios/shard.c, the exchange's replica record: fleet/dds/shoal.idl replica_state):
 *   1. scenarios/starfish_coop_nav.yaml cut to 300 s (three teams of two EKF AUVs on water
 *      track in a 0.1 m/s current: fusing one-way-travel-time ranges to a GPS surface vehicle,
 *      fusing its relayed USBL fixes, neither; the boat is lane 6) as 2 shards (domain 172:
 *      lanes 0-2 | 3-6) and as 3 (domain 173: 0-1 | 2-3 | 4-6; the USBL AUVs' shard needs the
 *      boat for their fixes, shoal_scn_listen_each_pair): the
 *      shards' state.csv rows together are the one-process rows, byte for byte (the estimate
 *      and its 1-σ columns included); their events.csv rows of vehicles (id ≥ 0) likewise; and
 *      each vehicle's summary.json entry in the shard that owns it equals the one-process entry,
 *      every figure (navigation error, range fixes, distance, energy, coverage swath...) equal
 *      as printed. Expected difference 0: a shard takes each remote state stamped t before the
 *      tick at t, the doubles travel bit-exact (CDR), and a replica's broadcast reads only what
 *      the record carries (the estimate and covariance, the current along body x);
 *   2. tests/data/scenarios/shard_nav_follow.yaml as 3 shards (domain 174): a follower on the
 *      truth (shard 1) behind an EKF leader (shard 0) that ranges to a surface vehicle
 *      (shard 2). The leader's broadcasts carry an estimate that moves with each range it
 *      fuses, and it often broadcasts at the tick a range arrives, so shard 1 must simulate
 *      what its replica of the leader hears: it needs the boat too. Shard 1 applies two remote
 *      states at each of the 200 s / 0.1 s + 1 = 2001 ticks, 4002, and its follower ends with
 *      the one-process figures (formation RMS, distance, energy) and rows;
 *   3. tests/data/scenarios/search_small.yaml (on the truth) as 3 shards (domain 175): the
 *      merged state.csv and events.csv rows are the one-process rows (a replica's events are
 *      its owner's to log; a shard whose vehicles are done logs them parked while a remote
 *      vehicle it needs is active), and every searcher's summary entry is the one-process one.
 * Before this exchange `--shard` was refused when a group navigates: every run of 1 and 2 failed;
 * 3 failed on its events.csv (15 rows in one process, 19 in the shards: the replicas' reports and
 * mission ends) and its state.csv (the finder's parked row at 362 s, after its shard had left).
 * Each shard is bounded to 40 s of wall time (killed past it); loopback DDS only. */
#include "scn_fixture.h"

/* `scenario` for `dur` s as n shards (n <= 3) side by side on DDS domain `domain`: shard k into
 * DIR/<tag>k. 1 if every shard exited 0; the failing ones' output is shown. */
static int run_shards(const char *dir, const char *scenario, const char *dur, unsigned n,
                      const char *domain, const char *tag, char out[][400]) {
    pid_t ps[3];
    char name[3][64], part[3][16];
    for (unsigned k = 0; k < n && k < 3; k++) {
        snprintf(name[k], sizeof name[k], "%s%u", tag, k);
        snprintf(part[k], sizeof part[k], "%u/%u", k, n);
        snprintf(out[k], 400, "%s/%s", dir, name[k]);
        const char *a[] = {"run",     scenario,          "-o",         out[k], "--no-plots",
                           "--shard", part[k],           "--duration", dur,    "--shard-domain",
                           domain,    "--shard-timeout", "20",         NULL};
        ps[k] = scn_spawn(dir, name[k], a);
    }
    int ok = 1;
    for (unsigned k = 0; k < n && k < 3; k++) {
        const int rc = scn_wait_bounded(ps[k], 40.0);
        if (rc) scn_show(dir, name[k]);
        ok &= rc == 0;
    }
    return ok;
}

/* ---- the logs: rows after the header, ordered by (t, id) */

typedef struct rows {
    char **r;
    size_t n, cap;
} rows;

static int row_cmp(const void *a, const void *b) {
    const char *x = *(char *const *)a, *y = *(char *const *)b;
    char *ex, *ey;
    const double tx = strtod(x, &ex), ty = strtod(y, &ey);
    if (tx != ty) return tx < ty ? -1 : 1;
    const long ix = strtol(ex + 1, NULL, 10), iy = strtol(ey + 1, NULL, 10);
    if (ix != iy) return ix < iy ? -1 : 1;
    return strcmp(x, y);
}

/* The rows of DIR/NAME after its header into R (vehicle rows only: id ≥ 0); *header gets the
 * header (caller frees) when not NULL. 0 if the file cannot be read. */
static int add_rows(rows *R, const char *dir, const char *name, char **header) {
    char p[700];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    char *t = scn_slurp(p);
    if (!t) return 0;
    char *save = NULL, *line = strtok_r(t, "\n", &save);
    if (header) *header = line ? strdup(line) : NULL;
    while ((line = strtok_r(NULL, "\n", &save))) {
        const char *c = strchr(line, ',');
        if (!c || c[1] == '-') continue; /* a run's own row (start, end): each shard logs one */
        if (R->n == R->cap) {
            R->cap = R->cap ? 2 * R->cap : 1024;
            R->r = realloc(R->r, R->cap * sizeof *R->r);
        }
        R->r[R->n++] = strdup(line);
    }
    free(t);
    return 1;
}

static void rows_free(rows *R) {
    for (size_t i = 0; i < R->n; i++) free(R->r[i]);
    free(R->r);
    memset(R, 0, sizeof *R);
}

/* The one-process log `name` in `one` against the n shards' together: the same rows. */
static void same_rows(const char *one, char out[][400], unsigned n, const char *name,
                      const char *what) {
    rows A = {0}, B = {0};
    char *h1 = NULL, *hk = NULL;
    int ok = add_rows(&A, one, name, &h1);
    int headers = 1;
    for (unsigned k = 0; k < n; k++) {
        ok &= add_rows(&B, out[k], name, &hk);
        headers &= h1 && hk && !strcmp(h1, hk);
        free(hk);
        hk = NULL;
    }
    free(h1);
    qsort(A.r, A.n, sizeof *A.r, row_cmp);
    qsort(B.r, B.n, sizeof *B.r, row_cmp);
    size_t diff = A.n == B.n ? 0 : 1;
    for (size_t i = 0; i < A.n && i < B.n; i++)
        if (strcmp(A.r[i], B.r[i])) {
            if (!diff)
                fprintf(stderr, "  first difference:\n    one: %s\n    sh:  %s\n", A.r[i], B.r[i]);
            diff++;
        }
    char msg[300];
    snprintf(msg, sizeof msg,
             "%s: %s, %zu vehicle rows in one process, %zu in the shards, "
             "%zu differ",
             what, name, A.n, B.n, diff);
    fprintf(stderr, "  %s\n", msg);
    CHECK(ok && headers && A.n > 0 && diff == 0, msg);
    rows_free(&A);
    rows_free(&B);
}

/* Every vehicle's summary.json entry in its owner shard equals the one-process entry (as
 * printed). Returns the one-process summary (caller decrefs). */
static json_t *same_vehicles(const char *one, char out[][400], unsigned n, const char *what) {
    json_t *jo = scn_summary(one);
    REQUIRE(jo, "the one-process summary");
    json_t *vo = json_object_get(jo, "vehicles");
    const size_t nv = json_array_size(vo);
    size_t owned = 0, equal = 0;
    for (unsigned k = 0; k < n; k++) {
        json_t *js = scn_summary(out[k]);
        REQUIRE(js, "a shard's summary");
        json_t *vs = json_object_get(js, "vehicles");
        REQUIRE(json_array_size(vs) == nv, "every shard's summary lists every vehicle");
        for (size_t i = 0; i < nv; i++) {
            json_t *a = json_array_get(vo, i), *b = json_array_get(vs, i);
            if (json_is_true(json_object_get(b, "replica"))) continue;
            owned++;
            if (json_equal(a, b)) {
                equal++;
            } else {
                const char *key;
                json_t *val;
                json_object_foreach(a, key, val) {
                    if (json_equal(val, json_object_get(b, key))) continue;
                    char *x = json_dumps(val, JSON_COMPACT | JSON_ENCODE_ANY),
                         *y = json_dumps(json_object_get(b, key), JSON_COMPACT | JSON_ENCODE_ANY);
                    fprintf(stderr, "  vehicle %zu, %s: one %.200s, shard %u %.200s\n", i, key, x,
                            k, y ? y : "(none)");
                    free(x);
                    free(y);
                }
            }
        }
        json_decref(js);
    }
    char msg[200];
    snprintf(msg, sizeof msg, "%s: %zu vehicles, each owned once, %zu summaries as in one process",
             what, nv, equal);
    CHECK(owned == nv && equal == nv, msg);
    return jo;
}

int main(void) {
    char dir[256], one[400], sh[3][400];
    scn_tmpdir(dir, sizeof dir, "shardnav");

    /* 1. cooperative navigation, 300 s: one process, 2 and 3 shards */
    {
        const char *SRC = "scenarios/starfish_coop_nav.yaml";
        snprintf(one, sizeof one, "%s/one", dir);
        const char *a[] = {"run", SRC, "-o", one, "--no-plots", "--duration", "300", NULL};
        REQUIRE(scn_run(dir, "one", a) == 0, "one-process starfish_coop_nav, 300 s");
        json_t *jo = scn_summary(one);
        REQUIRE(jo, "its summary");
        int ranging = 0;
        for (size_t i = 0; i < 2; i++) {
            json_t *nv = json_object_get(json_array_get(json_object_get(jo, "vehicles"), i),
                                         "navigation");
            fprintf(stderr, "  one process: AUV %zu navigation RMS %.6f m, %g ranges fused\n", i,
                    scn_num(nv, "error_rms_m"), scn_num(nv, "range_fixes"));
            ranging += scn_num(nv, "range_fixes") > 0;
        }
        CHECK(ranging == 2, "both AUVs fuse ranges in these 300 s (what the shards must carry)");
        json_decref(jo);
        for (unsigned n = 2; n <= 3; n++) {
            char what[64];
            snprintf(what, sizeof what, "coop_nav as %u shards", n);
            CHECK(run_shards(dir, SRC, "300", n, n == 2 ? "172" : "173", n == 2 ? "b" : "c", sh),
                  "every shard ends well within 40 s");
            same_rows(one, sh, n, "state.csv", what);
            same_rows(one, sh, n, "events.csv", what);
            json_decref(same_vehicles(one, sh, n, what));
        }
    }

    /* 2. a follower behind a ranging EKF leader, 3 shards: the leader's own senders needed */
    {
        const char *SRC = "tests/data/scenarios/shard_nav_follow.yaml";
        snprintf(one, sizeof one, "%s/fone", dir);
        const char *a[] = {"run", SRC, "-o", one, "--no-plots", "--duration", "200", NULL};
        REQUIRE(scn_run(dir, "fone", a) == 0, "one-process shard_nav_follow");
        CHECK(run_shards(dir, SRC, "200", 3, "174", "f", sh), "every shard ends well within 40 s");
        char p[700];
        snprintf(p, sizeof p, "%s/f1.out", dir);
        char *o1 = scn_slurp(p);
        CHECK(o1 && strstr(o1, "shard 1/3: vehicles 1..1, 4002 remote states applied"),
              "shard 1 applied the leader's and the boat's states at all 2001 ticks");
        free(o1);
        same_rows(one, sh, 3, "state.csv", "follow as 3 shards");
        json_t *jo = same_vehicles(one, sh, 3, "follow as 3 shards");
        json_t *lead = json_array_get(json_object_get(jo, "vehicles"), 0);
        json_t *wing = json_array_get(json_object_get(jo, "vehicles"), 1);
        fprintf(stderr, "  leader: %g ranges fused; follower: formation RMS %.10f m\n",
                scn_num(json_object_get(lead, "navigation"), "range_fixes"),
                scn_num(wing, "formation_rms_m"));
        CHECK(scn_num(json_object_get(lead, "navigation"), "range_fixes") > 0,
              "the leader fuses ranges");
        json_decref(jo);
    }
    /* 3. the logs of a search team over three shards (domain 175, on the truth): a replica
     * told of the target ends as its owner does but logs nothing (its owner does), and the
     * finder's shard, done first, goes on logging its parked finder while its teammates are
     * active, as one process does, so the merged rows are the one-process rows */
    {
        const char *SRC = "tests/data/scenarios/search_small.yaml";
        snprintf(one, sizeof one, "%s/sone", dir);
        const char *a[] = {"run", SRC, "-o", one, "--no-plots", "--duration", "900", NULL};
        REQUIRE(scn_run(dir, "sone", a) == 0, "one-process search_small");
        CHECK(run_shards(dir, SRC, "900", 3, "175", "s", sh), "every shard ends well within 40 s");
        same_rows(one, sh, 3, "state.csv", "search as 3 shards");
        same_rows(one, sh, 3, "events.csv", "search as 3 shards");
        json_decref(same_vehicles(one, sh, 3, "search as 3 shards"));
    }
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_shard_nav");
}
