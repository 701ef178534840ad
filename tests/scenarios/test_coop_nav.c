/* test_coop_nav.c — scenarios/starfish_coop_nav.yaml: three teams of two AUVs dead-reckoning on
 * their DVL's water track (60 m above a 70 m seabed, the DVL locks to 50 m) in a 0.1 m/s cross
 * current, side by side in one run (so its tracks.png shows them all): with cooperative ranging
 * to a GPS surface vehicle (kind: surface) through the comms model (broadcast.c carries the
 * sender's estimate and covariance, behave.c's receive fuses the one-way-travel-time range,
 * fleet/fleet_nav.c), with the surface vehicle's USBL fixes relayed the same way, and with
 * neither.
 *   - with ranging (survey, aiding: [gps, ranging]): each AUV fuses ranges, and its RMS navigation
 *     error stays below 5 range σ = 7.5 m (the modem's σ_r = 1.5 m; the bound of the fleet's
 *     two-hour test, tests/fleet/test_nav_aiding.c, whose derivation holds here: ranges every
 *     5 s along a line of sight that turns as the lanes pass the surface vehicle);
 *   - with USBL (survey_usbl, aiding: [gps, usbl]): each AUV fuses the fixes (one per 5 s
 *     slot of the surface vehicle) and no range; the closed-form bound on its error is
 *     tests/scenarios/test_usbl.c's;
 *   - with neither (survey_dr, aiding: [gps]): water track misses the current, so the error
 *     grows as c t: at the end at least c × half the run's time (0.1 × 550 = 55 m), more than
 *     1 % of distance;
 *   - the true tracks' coverage is higher with ranging, and with USBL, than with neither, while
 *     the estimated tracks' coverage (what the vehicles believe) is nearly complete in all three
 *     (above 99 %);
 *   - the surface vehicle is a planar craft (vehicle/MODEL.md §9): in every row of state.csv
 *     its z, roll, pitch, w, p and q are 0 and its elevators at 0 (its depth loop is off), so it
 *     is within the GPS's 0.5 m and fixes; an unknown kind and an unknown aiding are refused at
 *     file:line:column, nothing written.
 */
#include "scn_fixture.h"

static const char *const COOP = "scenarios/starfish_coop_nav.yaml";

/* The library scenario with the first `from` replaced by `to`, its ../ paths made absolute. */
static int coop_with(const char *dir, const char *name, const char *from, const char *to, char *out,
                     size_t n) {
    char *t = scn_slurp(COOP), cwd[1024];
    if (!t || !getcwd(cwd, sizeof cwd)) return -1;
    snprintf(out, n, "%s/%s", dir, name);
    FILE *f = fopen(out, "w");
    if (!f) return -1;
    int replaced = from == NULL;
    for (const char *p = t; *p;) {
        if (!replaced && !strncmp(p, from, strlen(from))) {
            fputs(to, f);
            p += strlen(from);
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

/* One team's figures from the run's summary. */
typedef struct {
    double cov_true, cov_est, rms[2], end[2], pct[2];
    double ranges[2], usbl[2];
} coop_team;

static int team(json_t *j, const char *group, coop_team *r) {
    memset(r, 0, sizeof *r);
    json_t *g = scn_find(j, "missions", "group", group);
    r->cov_true = g ? scn_num(g, "coverage_pct") : NAN;
    r->cov_est = g ? scn_num(g, "coverage_estimated_pct") : NAN;
    for (int k = 0; k < 2; k++) {
        char name[64];
        snprintf(name, sizeof name, "%s.%d", group, k);
        json_t *v = scn_find(j, "vehicles", "name", name);
        json_t *n = v ? json_object_get(v, "navigation") : NULL;
        if (!n) return -1;
        r->rms[k] = scn_num(n, "error_rms_m");
        r->end[k] = scn_num(n, "error_end_m");
        r->pct[k] = scn_num(n, "error_rms_pct");
        r->ranges[k] = scn_num(n, "range_fixes");
        r->usbl[k] = scn_num(n, "usbl_fixes");
    }
    return 0;
}

/* Rows of vehicle `id` in OUT/state.csv off the plane: z_m, phi_deg, theta_deg, w_m_s, p_deg_s,
 * q_deg_s or delta_s_deg not 0 as written (columns 4, 5, 6, 10, 11, 12, 15, runlog.c); *rows
 * the rows seen. */
static int off_plane_rows(const char *out, int id, int *rows) {
    char p[1400], line[1024];
    snprintf(p, sizeof p, "%s/state.csv", out);
    FILE *f = fopen(p, "r");
    *rows = 0;
    if (!f) return -1;
    int off = 0;
    if (!fgets(line, sizeof line, f)) line[0] = 0; /* header */
    while (fgets(line, sizeof line, f)) {
        double col[16];
        char *q = line;
        int k = 0;
        for (; k < 16 && q; k++) {
            col[k] = strtod(q, NULL);
            q = strchr(q, ',');
            if (q) q++;
        }
        if (k < 16 || (int)col[1] != id) continue;
        (*rows)++;
        off += col[4] != 0.0 || col[5] != 0.0 || col[6] != 0.0 || col[10] != 0.0 ||
               col[11] != 0.0 || col[12] != 0.0 || col[15] != 0.0;
    }
    fclose(f);
    return off;
}

static void test_coop(void) {
    char dir[256], scn[1300];
    scn_tmpdir(dir, sizeof dir, "coop");
    REQUIRE(coop_with(dir, "coop.yaml", NULL, NULL, scn, sizeof scn) == 0, "copy");
    json_t *j = scn_run_summary(dir, scn, NULL);
    REQUIRE(j, "the library run");
    {
        char out[400];
        snprintf(out, sizeof out, "%s/out", dir);
        int rows = 0;
        const int off = off_plane_rows(out, 6, &rows); /* boat: the seventh vehicle */
        CHECK(rows > 1000, "the surface vehicle's rows in state.csv");
        CHECK(off == 0, "the surface vehicle at z = 0, level, w = p = q = 0, elevators 0 in every "
                        "row");
        if (off) fprintf(stderr, "  %d of %d rows off the plane\n", off, rows);
    }
    const double t_end = scn_num(j, "t_end_s");
    coop_team a, u, b;
    REQUIRE(team(j, "survey", &a) == 0, "the ranging team");
    REQUIRE(team(j, "survey_usbl", &u) == 0, "the USBL team");
    REQUIRE(team(j, "survey_dr", &b) == 0, "the team with neither");
    json_t *bt = scn_find(j, "vehicles", "name", "boat");
    json_t *bn = bt ? json_object_get(bt, "navigation") : NULL;
    const double boat_fixes = bn ? scn_num(bn, "gps_fixes") : 0;
    json_decref(j);
    const double sr = 1.5, c = 0.1;
    for (int k = 0; k < 2; k++) {
        CHECK(a.ranges[k] > 50 && a.usbl[k] == 0, "with ranging: ranges fused (no USBL)");
        CHECK(a.rms[k] < 5.0 * sr, "with ranging: RMS error below 5 range sigma");
        CHECK(u.usbl[k] > 50 && u.ranges[k] == 0, "with USBL: fixes fused (no range)");
        CHECK(b.ranges[k] == 0 && b.usbl[k] == 0, "with neither: none");
        CHECK(b.end[k] > c * 0.5 * t_end, "with neither: the current's drift c t");
        CHECK(b.pct[k] > 1.0, "with neither: more than 1 % of distance");
    }
    CHECK(boat_fixes > 100, "the surface vehicle is on the surface: GPS fixes");
    CHECK(a.cov_true > b.cov_true, "true coverage: higher with ranging");
    CHECK(u.cov_true > b.cov_true, "true coverage: higher with USBL");
    CHECK(a.cov_est > 99.0 && u.cov_est > 99.0 && b.cov_est > 99.0,
          "estimated coverage: nearly complete in all three");
    printf("coop: with ranging RMS %.2f / %.2f m, %.0f / %.0f ranges, true coverage %.1f %% "
           "(estimated %.1f %%); with USBL RMS %.2f / %.2f m, %.0f / %.0f fixes, true coverage "
           "%.1f %% (estimated %.1f %%); with neither RMS %.2f / %.2f m (%.2f / %.2f %% of "
           "distance), end %.1f / %.1f m, true coverage %.1f %% (estimated %.1f %%); boat %.0f GPS "
           "fixes\n",
           a.rms[0], a.rms[1], a.ranges[0], a.ranges[1], a.cov_true, a.cov_est, u.rms[0], u.rms[1],
           u.usbl[0], u.usbl[1], u.cov_true, u.cov_est, b.rms[0], b.rms[1], b.pct[0], b.pct[1],
           b.end[0], b.end[1], b.cov_true, b.cov_est, boat_fixes);
    scn_rmtree(dir);
}

/* A bad variant: exit 1, the error at file:line:column naming the field, nothing written. */
static void refused(const char *dir, const char *scn, const char *says) {
    char out[400], errf[1400];
    snprintf(out, sizeof out, "%s/out", dir);
    const char *args[] = {"run", scn, "-o", out, "--no-plots", NULL};
    CHECK_ABS(scn_run(dir, "bad", args), 1, 0, "refused with exit 1");
    snprintf(errf, sizeof errf, "%s/bad.err", dir);
    char *e = scn_slurp(errf), want[1400];
    snprintf(want, sizeof want, "shoal: %s:", scn);
    const int at = e && strstr(e, want) == e, ok = e && strstr(e, says);
    CHECK(at && ok, "refused at file:line:column naming the field");
    if (!at || !ok) fprintf(stderr, "  want '%s...%s', got '%s'\n", want, says, e ? e : "");
    free(e);
    struct stat st;
    char sj[1400];
    snprintf(sj, sizeof sj, "%s/summary.json", out);
    CHECK(stat(sj, &st) != 0, "nothing written");
}

static void test_refusals(void) {
    char dir[256], scn[1300];
    scn_tmpdir(dir, sizeof dir, "coopbad");
    REQUIRE(coop_with(dir, "kind.yaml", "    kind: surface\n", "    kind: boat\n", scn,
                      sizeof scn) == 0,
            "v");
    refused(dir, scn, "field 'kind': 'boat' (auv or surface)");
    REQUIRE(coop_with(dir, "aid.yaml", "{mode: ekf, aiding: [gps, ranging]}",
                      "{mode: ekf, aiding: [gps, sonar]}", scn, sizeof scn) == 0,
            "v");
    refused(dir, scn, "field 'aiding': 'sonar'");
    REQUIRE(coop_with(dir, "depth.yaml", "    kind: surface\n",
                      "    kind: surface\n    control: {depth: pid}\n", scn, sizeof scn) == 0,
            "v");
    refused(dir, scn, "field 'depth': a surface vehicle (kind: surface) has no depth loop");
    scn_rmtree(dir);
}

int main(void) {
    test_coop();
    test_refusals();
    return shoal_test_finish("scenarios_test_coop_nav");
}
