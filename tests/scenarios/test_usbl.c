/* test_usbl.c — USBL fixes relayed by the scenario's comms (broadcast.c's usbl_relay, comms.c's
 * shoal_scn_comms_send, behave.c's receive; fleet/fleet_nav.c's shoal_fleet_nav_usbl and
 * shoal_fleet_nav_fix).
 *
 * An AUV holds its headings (legs: north, south, north, south, 300 s each at 1.5 m/s) at 10 m
 * depth over a 70 m deep seabed, 60 m above it: beyond its DVL's 50 m bottom lock, so it
 * dead-reckons on the water track while a 0.1 m/s current sets it east, which water track
 * cannot see. A surface vehicle (kind: surface, the modem section's USBL head, GPS) runs the
 * same legs 100 m east of it. Legs steer by heading, not position, so both runs fly the same
 * true tracks; only the estimate differs.
 *   - with `navigation: {mode: ekf, aiding: [usbl]}` the surface vehicle measures the AUV at
 *     each of its broadcast slots (every T = 5 s) and sends the fix over the acoustic channel;
 *     the AUV fuses it on arrival. Bound on the RMS horizontal error over the second half:
 *       a fix is the surface vehicle's estimate plus the measured relative position, so its
 *       horizontal error is the surface vehicle's own, RMS e_s (its summary.json error_rms_m;
 *       GPS-aided: at most its GPS's σ_g = 2.1 m per axis), plus the USBL's, independent, of
 *       σ_u(ρ) = sqrt(σ0² + (kρ)²) per axis (the catalogue's σ0 = 0.1 m, k = 0.01): RMS
 *       sqrt(e_s² + 2 σ_u(ρ_max)²). The filter's estimate after a fix is no worse than the fix
 *       alone (a Kalman update's posterior is no wider than the measurement); between fixes,
 *       and over a fix's delay (the round trip and the relay, 3ρ/c_s), it can drift by at most
 *       what the water track misses, the current c = 0.1 m/s, for T + 3ρ_max/c_s:
 *         RMS ≤ sqrt(e_s² + 2 σ_u(ρ_max)²) + c (T + 3 ρ_max / c_s),
 *       with ρ_max the largest slant range between the two in the run (from state.csv);
 *       at ρ ≈ 100 m, σ_u = 1.005 m: sqrt(e_s² + 2.02) + 0.1 (5 + 0.2) = 1.94 m + e_s's share.
 *       (A bound, not the filter's figure: it fuses many fixes, so it does better.)
 *     usbl_fixes (summary.json) > 0: one per slot in range, t_end / T of them less the first
 *     slots before the filter starts; at least 0.9 t_end / T;
 *   - with `aiding: [gps]` (the GPS never fixes at 10 m) there is no relay, and the error grows
 *     as c t: at the end above c t_end / 2, the second half's RMS above 10 × the bound;
 *   - the USBL run gives the same state hash with 1 and 2 threads.
 * The old code (no relay) fused no USBL fix: the first run drifted like the second.
 */
#include "scn_fixture.h"

#include <math.h>

static const char *const SCN =
    "scenario: usbl_relay\n"
    "seed: 21\n"
    "duration_s: 1200\n"
    "dt_s: 0.01\n"
    "guidance_rate_hz: 10\n"
    "world:\n"
    "  resolution_m: 2.0\n"
    "  seabed:\n"
    "    procedural:\n"
    "      extent_m: [-500, 1000, -300, 800]\n"
    "      depth_m: 70\n"
    "  current:\n"
    "    uniform_m_s: [0.0, 0.1, 0.0]\n"
    "comms:\n"
    "  period_s: 5\n"
    "  range_m: 2000\n"
    "  loss: 0\n"
    "output:\n"
    "  log_rate_hz: 1\n"
    "groups:\n"
    "  - name: auv\n"
    "    vehicle: %s/vehicle/starfish_modem.yaml\n"
    "    placement: {at: [0, 0, 10]}\n"
    "    speed_m_s: 1.5\n"
    "    navigation: {mode: ekf, aiding: [%s]}\n"
    "    mission:\n"
    "      type: legs\n"
    "      legs:\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 10, heading_deg: 0}\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 10, heading_deg: 180}\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 10, heading_deg: 0}\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 10, heading_deg: 180}\n"
    "  - name: boat\n"
    "    kind: surface\n"
    "    vehicle: %s/vehicle/starfish_modem.yaml\n"
    "    placement: {at: [0, 100, 0]}\n"
    "    speed_m_s: 1.5\n"
    "    mission:\n"
    "      type: legs\n"
    "      legs:\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 0, heading_deg: 0}\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 0, heading_deg: 180}\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 0, heading_deg: 0}\n"
    "        - {duration_s: 300, speed_m_s: 1.5, depth_m: 0, heading_deg: 180}\n";

static int write_scn(const char *dir, const char *name, const char *aiding, char *out, size_t n) {
    char cwd[1024];
    if (!getcwd(cwd, sizeof cwd)) return -1;
    snprintf(out, n, "%s/%s", dir, name);
    FILE *f = fopen(out, "w");
    if (!f) return -1;
    fprintf(f, SCN, cwd, aiding, cwd);
    return fclose(f);
}

/* The column of `name` in state.csv's header, -1 if none. */
static int column(const char *header, const char *name) {
    int col = 0;
    for (const char *p = header;; col++) {
        const size_t len = strcspn(p, ",\r\n");
        if (len == strlen(name) && !strncmp(p, name, len)) return col;
        if (p[len] != ',') return -1;
        p += len + 1;
    }
}

typedef struct {
    double rms2, err_end, rho_max, t_end; /* AUV (id 0): RMS over t > t_end / 2, error at the
                                             end; largest slant range to the boat (id 1) */
    int rows;
} track_stats;

/* From OUT/state.csv: vehicle 0's |est - true| over the second half, and the slant range
 * between vehicles 0 and 1 at each logged time. */
static int read_state(const char *out, double t_end, track_stats *r) {
    char p[1400], line[2048];
    snprintf(p, sizeof p, "%s/state.csv", out);
    FILE *f = fopen(p, "r");
    if (!f) return -1;
    memset(r, 0, sizeof *r);
    if (!fgets(line, sizeof line, f)) line[0] = 0;
    const int ct = column(line, "t_s"), ci = column(line, "id"), cx = column(line, "x_m"),
              cy = column(line, "y_m"), cz = column(line, "z_m"), cex = column(line, "est_x_m"),
              cey = column(line, "est_y_m");
    if (ct < 0 || ci < 0 || cx < 0 || cy < 0 || cz < 0 || cex < 0 || cey < 0) {
        fclose(f);
        return -1;
    }
    double sum = 0, last_t[2] = {-1, -1}, pos[2][3] = {{0}};
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        double v[64];
        int k = 0;
        for (char *q = line; q && k < 64; k++) {
            v[k] = strtod(q, NULL);
            q = strchr(q, ',');
            if (q) q++;
        }
        if (k <= cey) continue;
        const int id = (int)v[ci];
        if (id < 0 || id > 1) continue;
        pos[id][0] = v[cx], pos[id][1] = v[cy], pos[id][2] = v[cz];
        last_t[id] = v[ct];
        if (last_t[0] == last_t[1]) {
            const double dx = pos[0][0] - pos[1][0], dy = pos[0][1] - pos[1][1],
                         dz = pos[0][2] - pos[1][2];
            r->rho_max = fmax(r->rho_max, sqrt(dx * dx + dy * dy + dz * dz));
        }
        if (id != 0) continue;
        const double e = hypot(v[cex] - v[cx], v[cey] - v[cy]);
        r->err_end = e;
        r->t_end = v[ct];
        if (v[ct] > 0.5 * t_end) {
            sum += e * e;
            n++;
        }
    }
    fclose(f);
    r->rows = n;
    r->rms2 = n ? sqrt(sum / n) : NAN;
    return 0;
}

typedef struct {
    double usbl_fixes, t_end, boat_rms;
    char hash[128];
} run_result;

static int run(const char *dir, const char *scn, const char *threads, run_result *r,
               track_stats *ts) {
    const char *extra[] = {"--threads", threads, NULL};
    json_t *j = scn_run_summary(dir, scn, extra);
    if (!j) return -1;
    r->t_end = scn_num(j, "t_end_s");
    snprintf(r->hash, sizeof r->hash, "%s", scn_str(j, "state_hash"));
    json_t *v = scn_find(j, "vehicles", "name", "auv");
    json_t *n = v ? json_object_get(v, "navigation") : NULL;
    r->usbl_fixes = n ? scn_num(n, "usbl_fixes") : NAN;
    json_t *bv = scn_find(j, "vehicles", "name", "boat");
    json_t *bn = bv ? json_object_get(bv, "navigation") : NULL;
    r->boat_rms = bn ? scn_num(bn, "error_rms_m") : NAN;
    json_decref(j);
    char out[400];
    snprintf(out, sizeof out, "%s/out", dir);
    return ts ? read_state(out, r->t_end, ts) : 0;
}

int main(void) {
    char dir[256], usbl[1300], gps[1300];
    scn_tmpdir(dir, sizeof dir, "usbl");
    REQUIRE(write_scn(dir, "usbl.yaml", "usbl", usbl, sizeof usbl) == 0, "scenario");
    REQUIRE(write_scn(dir, "gps.yaml", "gps", gps, sizeof gps) == 0, "scenario");
    run_result a, a2, b;
    track_stats sa, sb;
    REQUIRE(run(dir, usbl, "1", &a, &sa) == 0, "the USBL run");
    REQUIRE(run(dir, usbl, "2", &a2, NULL) == 0, "the USBL run on 2 threads");
    REQUIRE(run(dir, gps, "1", &b, &sb) == 0, "the run without USBL");

    /* the bound above, at the run's largest slant range */
    const double s0 = 0.1, k = 0.01, sg = 2.1, c = 0.1, T = 5.0, cs = 1500.0;
    const double su = sqrt(s0 * s0 + k * sa.rho_max * k * sa.rho_max), es = a.boat_rms;
    const double bound = sqrt(es * es + 2.0 * su * su) + c * (T + 3.0 * sa.rho_max / cs);
    printf("usbl: slant range up to %.1f m, sigma_u %.3f m, boat's RMS error %.2f m, bound "
           "%.2f m; with USBL RMS %.2f m "
           "over the second half (%d rows), end %.2f m, %.0f fixes; without RMS %.1f m, end "
           "%.1f m; hash %s (1 thread) %s (2)\n",
           sa.rho_max, su, es, bound, sa.rms2, sa.rows, sa.err_end, a.usbl_fixes, sb.rms2, sb.err_end,
           a.hash, a2.hash);
    CHECK(sa.rows > 500 && sa.rho_max > 50 && sa.rho_max < 300, "the run's geometry");
    CHECK(es >= 0 && es < sqrt(2.0) * sg, "the surface vehicle's error within its GPS's");
    CHECK(sa.rms2 < bound, "with USBL: the second half's RMS error below the bound");
    CHECK(a.usbl_fixes >= 0.9 * a.t_end / T, "with USBL: a fix per slot fused");
    CHECK(b.usbl_fixes == 0, "without: none");
    CHECK(sb.err_end > 0.5 * c * b.t_end, "without: the current's drift c t");
    CHECK(sb.rms2 > 10.0 * bound, "without: the second half's RMS error far above the bound");
    CHECK(a.hash[0] && !strcmp(a.hash, a2.hash), "the same state hash on 1 and 2 threads");
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_usbl");
}
