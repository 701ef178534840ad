/* test_fleet_nav.c — the navigation of fleet/fleet_nav.c against closed forms.
 *
 * Every case flies starfish_ctd (modules/catalogue/starfish.yaml) on a schedule (heading 0,
 * 1.5 m/s, 5 m depth, LQR on every loop) in still water with the altitude hook held at 20 m
 * (inside the DVL's bottom-lock range), so the true track does not depend on the estimate and the
 * error is the sensors' alone. The suite is replaced by the one each case needs. Closed forms:
 *   - no noise, no bias: dead reckoning integrates the true velocity over ground, the rectangle
 *     rule on samples at the DVL's rate; its error must stay below 0.05 % of the distance.
 *   - a constant heading bias b, perfect DVL: every displacement d is rotated by b, so the
 *     error is (Rz(b) − I) Δp, whose component across the true track is L sin b:
 *     2000 sin 1° = 34.9 m for a 2 km leg (±1 %).
 *   - a scale-factor error s: the error is s Δp, along the track: 0.005 × 2000 = 10 m (±1 %).
 *   - white DVL noise σ_v per axis, sampled at f over T: the error is a sum of T f independent
 *     steps of σ_v / f, a random walk of standard deviation σ_v sqrt(T / f) per axis; over 200
 *     lanes (both horizontal axes pooled, 400 samples: the sample σ has a relative standard error
 *     1/sqrt(2·399) = 3.5 %) within 10 %.
 *   - a GPS fix after surfacing (EKF): a Kalman update of a prior P⁻ ≫ σ_g² leaves a per-axis
 *     error of σ_g sqrt(P⁻ / (P⁻ + σ_g²)) ≈ σ_g; over 100 lanes the RMS per-axis error just
 *     after the first fix within 50 % of σ_g, and that fix no sooner than the time to first fix.
 *   - consistency: with white noise only, the truth lies inside the filter's 95 % ellipse
 *     (Mahalanobis d² ≤ 5.991, χ² with 2 degrees of freedom) in 90-98 % of 200 lanes.
 *   - consistency with a constant heading bias: each lane's bias b ~ N(0, σ_b²), constant over
 *     the run, plus the white noise above: with the bias in the filter's state (prior σ_b²) the
 *     error e = (Rz(−b) − I) Δp + white is what P describes, so again d² ≤ 5.991 in 90-98 %
 *     of 200 lanes. A filter without the bias state (P knows the white noise only) gives
 *     d² ~ (σ_b L / σ_white)² ≫ 6 for most lanes.
 *   - dead reckoning and EKF lanes steering by waypoints (guidance reads the estimate) give the
 *     same fleet hash for 1, 2 and 3 threads, and a hash unlike the truth's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fleet_fixture.h"

static const double DEG = 3.14159265358979323846 / 180.0;

/* A DVL locked between 0.5 and 50 m at 5 Hz, an AHRS, both perfect; a GPS of 2.1 m. */
static shoal_sensor_suite perfect_suite(void) {
    shoal_sensor_suite s;
    memset(&s, 0, sizeof s);
    s.has = SHOAL_SENSOR_AHRS | SHOAL_SENSOR_DVL | SHOAL_SENSOR_GPS;
    s.dvl_range_min_m = 0.5;
    s.dvl_range_max_m = 50.0;
    s.dvl_rate_Hz = 5.0;
    s.dvl_beyond = SHOAL_DVL_BEYOND_WATER_TRACK;
    s.gps_sigma_m = 2.1;
    s.gps_ttff_s = 26.0;
    s.gps_rate_Hz = 1.0;
    return s;
}

/* Step lane 0 until it has travelled L metres over ground (its navigation's distance). */
static void run_distance(shoal_fleet *f, double L) {
    shoal_fleet_nav nv;
    do {
        shoal_fleet_step(f, 100);
        shoal_fleet_get_nav(f, 0, &nv);
    } while (nv.dist_m < L);
}

/* The error of lane i split along and across its true track from start s0. */
static void track_error(const shoal_fleet *f, size_t i, const double s0[2], double *along,
                        double *across, double *L) {
    double x[SHOAL_NSTATE];
    shoal_fleet_nav nv;
    shoal_fleet_get_lane(f, i, x, NULL);
    shoal_fleet_get_nav(f, i, &nv);
    const double dx = x[0] - s0[0], dy = x[1] - s0[1];
    *L = sqrt(dx * dx + dy * dy);
    const double ux = dx / *L, uy = dy / *L;
    const double ex = nv.est_m[0] - x[0], ey = nv.est_m[1] - x[1];
    *along = ex * ux + ey * uy;
    *across = -ex * uy + ey * ux;
}

static void test_no_noise(void) {
    shoal_fleet_entry e;
    const shoal_sensor_suite su = perfect_suite();
    fx_nav_entry(&e, 1, &su, SHOAL_NAV_DEAD_RECKONING, 0.0, 12345);
    shoal_fleet *f = fx_nav_fleet(&e, 1);
    run_distance(f, 2000.0);
    shoal_fleet_nav nv;
    shoal_fleet_get_nav(f, 0, &nv);
    CHECK(nv.vsrc == 2, "the DVL is bottom-locked at 20 m altitude");
    CHECK(nv.err_max_m < 5e-4 * nv.dist_m, "largest DR error below 0.05 % of distance");
    printf("no noise: %.1f m travelled, error now %.4f m, max %.4f m (%.5f %%)\n", nv.dist_m,
           nv.err_m, nv.err_max_m, 100.0 * nv.err_max_m / nv.dist_m);
    shoal_fleet_destroy(f);
}

static void test_heading_bias(void) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.heading_bias_rad = 1.0 * DEG;
    fx_nav_entry(&e, 1, &su, SHOAL_NAV_DEAD_RECKONING, 0.0, 12345);
    shoal_fleet *f = fx_nav_fleet(&e, 1);
    const double s0[2] = {0.0, 0.0};
    run_distance(f, 2000.0);
    double along, across, L;
    track_error(f, 0, s0, &along, &across, &L);
    /* (Rz(b) − I) Δp across the track: L sin b; 2000 sin 1° = 34.90 m */
    CHECK_REL(fabs(across), L * sin(1.0 * DEG), 0.01, "cross-track error L sin 1°");
    CHECK_REL(fabs(across), 2000.0 * sin(1.0 * DEG), 0.01, "cross-track error 34.9 m");
    printf("heading bias 1 deg: L %.1f m, across %.3f m (L sin b %.3f), along %.3f m\n", L, across,
           L * sin(1.0 * DEG), along);
    shoal_fleet_destroy(f);
}

static void test_scale_factor(void) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.dvl_scale = 0.005;
    fx_nav_entry(&e, 1, &su, SHOAL_NAV_DEAD_RECKONING, 0.0, 12345);
    shoal_fleet *f = fx_nav_fleet(&e, 1);
    const double s0[2] = {0.0, 0.0};
    run_distance(f, 2000.0);
    double along, across, L;
    track_error(f, 0, s0, &along, &across, &L);
    /* s Δp along the track: 0.005 × 2000 = 10 m */
    CHECK_REL(along, 0.005 * L, 0.01, "along-track error s L");
    CHECK_REL(along, 10.0, 0.01, "along-track error 10 m");
    printf("scale factor 0.5 %%: L %.1f m, along %.4f m (s L %.4f), across %.4f m\n", L, along,
           0.005 * L, across);
    shoal_fleet_destroy(f);
}

static void test_random_walk(void) {
    if (shoal_test_light("random_walk")) return;
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.dvl_sigma_m_s = 0.02;
    const unsigned n = 200;
    fx_nav_entry(&e, n, &su, SHOAL_NAV_DEAD_RECKONING, 0.0, 12345);
    shoal_fleet *f = fx_nav_fleet(&e, 2);
    const double T = 200.0, rate = 5.0;
    shoal_fleet_step(f, (unsigned)llround(T / shoal_fleet_dt(f)));
    /* the mean over lanes removes the (common) integration error; pool both axes */
    double mean[2] = {0, 0}, ss = 0.0;
    double(*err)[2] = malloc(n * sizeof *err);
    REQUIRE(err, "memory");
    for (size_t i = 0; i < n; i++) {
        double x[SHOAL_NSTATE];
        shoal_fleet_nav nv;
        shoal_fleet_get_lane(f, i, x, NULL);
        shoal_fleet_get_nav(f, i, &nv);
        for (int k = 0; k < 2; k++) {
            err[i][k] = nv.est_m[k] - x[k];
            mean[k] += err[i][k] / n;
        }
    }
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 2; k++) ss += (err[i][k] - mean[k]) * (err[i][k] - mean[k]);
    const double sd = sqrt(ss / (2.0 * (n - 1)));
    const double want = su.dvl_sigma_m_s * sqrt(T / rate); /* 0.02 sqrt(40) = 0.1265 m */
    CHECK_REL(sd, want, 0.10, "DR error std = sigma_v sqrt(T/f)");
    printf("random walk: sd %.4f m over %u lanes, closed form %.4f m\n", sd, n, want);
    free(err);
    shoal_fleet_destroy(f);
}

static void test_gps_fix(void) {
    if (shoal_test_light("gps_fix")) return;
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    /* a deliberately poor DVL (1 m/s per sample) so that the prior after 300 s is
     * 1 × sqrt(300 / 5) = 7.7 m per axis, well above σ_g = 2.1 m */
    su.dvl_sigma_m_s = 1.0;
    const unsigned n = 100;
    fx_nav_entry(&e, n, &su, SHOAL_NAV_EKF, 0.0, 12345);
    e.mission.schedule.n = 2;
    e.mission.schedule.t_s[1] = 300.0;
    e.mission.schedule.sp[1] = (shoal_ctrl_setpoint){1.5, 0.3, 0.0};
    shoal_fleet *f = fx_nav_fleet(&e, 1);
    shoal_fleet_step(f, 30000); /* 300 s submerged */
    double pre = 0.0;
    for (size_t i = 0; i < n; i++) {
        shoal_fleet_nav nv;
        shoal_fleet_get_nav(f, i, &nv);
        REQUIRE(nv.fixes == 0, "no fix while submerged");
        pre += nv.err_m * nv.err_m / (2.0 * n);
    }
    double *t_surf = calloc(n, sizeof *t_surf), post = 0.0, wait_max = 0.0, wait_min = 1e9;
    int *done = calloc(n, sizeof *done);
    REQUIRE(t_surf && done, "memory");
    for (size_t i = 0; i < n; i++) t_surf[i] = -1.0;
    unsigned left = n;
    for (int s = 0; s < 20000 && left; s++) {
        shoal_fleet_step(f, 1);
        for (size_t i = 0; i < n; i++) {
            double x[SHOAL_NSTATE];
            shoal_fleet_nav nv;
            shoal_fleet_get_lane(f, i, x, NULL);
            shoal_fleet_get_nav(f, i, &nv);
            if (t_surf[i] < 0 && x[2] < SHOAL_NAV_GPS_DEPTH_M) t_surf[i] = shoal_fleet_time(f);
            if (!done[i] && nv.fixes == 1) {
                done[i] = 1;
                left--;
                post += ((nv.est_m[0] - x[0]) * (nv.est_m[0] - x[0]) +
                         (nv.est_m[1] - x[1]) * (nv.est_m[1] - x[1])) /
                        (2.0 * n);
                const double w = shoal_fleet_time(f) - t_surf[i];
                if (w > wait_max) wait_max = w;
                if (w < wait_min) wait_min = w;
            }
        }
    }
    REQUIRE(left == 0, "every lane got a fix");
    pre = sqrt(pre);
    post = sqrt(post);
    CHECK(pre > 3.0 * su.gps_sigma_m, "the prior error is well above the GPS sigma");
    CHECK_REL(post, su.gps_sigma_m, 0.5, "RMS error per axis after the first fix = GPS sigma");
    /* the fix comes at the first navigation sample (0.2 s) after the time to first fix */
    CHECK(wait_min >= su.gps_ttff_s - 0.2 - 1e-9 && wait_max <= su.gps_ttff_s + 0.2 + 1e-9,
          "first fix within the time to first fix of surfacing");
    printf("GPS fix: per-axis RMS before %.2f m, after the first fix %.2f m (sigma_g %.2f), "
           "wait %.2f-%.2f s\n",
           pre, post, su.gps_sigma_m, wait_min, wait_max);
    free(t_surf);
    free(done);
    shoal_fleet_destroy(f);
}

/* Consistency: with white noise only (DVL σ_v = 0.05 m/s at 5 Hz, heading σ_ψ = 2°, no bias, no
 * scale factor) the filter's P is the error's covariance, so d² = eᵀ P⁻¹ e is χ² with 2
 * degrees of freedom: d² ≤ 5.991 (d ≤ 2.45) in 95 % of lanes. Over 200 lanes after 300 s the
 * fraction within 90-98 % (the binomial σ is sqrt(0.95·0.05/200) = 1.5 %). */
static void test_consistency(void) {
    if (shoal_test_light("consistency")) return;
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.dvl_sigma_m_s = 0.05;
    su.heading_sigma_rad = 2.0 * DEG;
    const unsigned n = 200;
    fx_nav_entry(&e, n, &su, SHOAL_NAV_EKF, 0.0, 12345);
    shoal_fleet *f = fx_nav_fleet(&e, 2);
    shoal_fleet_step(f, 30000);
    unsigned inside = 0;
    for (size_t i = 0; i < n; i++) {
        double x[SHOAL_NSTATE];
        shoal_fleet_nav nv;
        shoal_fleet_get_lane(f, i, x, NULL);
        shoal_fleet_get_nav(f, i, &nv);
        const double ex = nv.est_m[0] - x[0], ey = nv.est_m[1] - x[1];
        const double a = nv.P_m2[0], b = nv.P_m2[1], c = nv.P_m2[2], det = a * c - b * b;
        const double d2 = (c * ex * ex - 2.0 * b * ex * ey + a * ey * ey) / det;
        inside += d2 <= 5.991;
    }
    const double frac = (double)inside / n;
    CHECK(frac >= 0.90 && frac <= 0.98, "95 % ellipse holds the truth in 90-98 % of lanes");
    printf("consistency: %.1f %% of %u lanes inside the 95 %% ellipse\n", 100.0 * frac, n);
    shoal_fleet_destroy(f);
}

/* The fraction of lanes whose truth lies inside the filter's 95 % ellipse (d² ≤ 5.991, χ²₂). */
static double inside_95(const shoal_fleet *f, size_t n) {
    unsigned inside = 0;
    for (size_t i = 0; i < n; i++) {
        double x[SHOAL_NSTATE];
        shoal_fleet_nav nv;
        shoal_fleet_get_lane(f, i, x, NULL);
        shoal_fleet_get_nav(f, i, &nv);
        const double ex = nv.est_m[0] - x[0], ey = nv.est_m[1] - x[1];
        const double a = nv.P_m2[0], b = nv.P_m2[1], c = nv.P_m2[2], det = a * c - b * b;
        const double d2 = (c * ex * ex - 2.0 * b * ex * ey + a * ey * ey) / det;
        inside += d2 <= 5.991;
    }
    return (double)inside / (double)n;
}

/* Consistency with a constant heading bias per lane, σ_b = 1° (the spread of a MEMS compass's
 * residual after calibration), over 300 s (450 m: σ_b L = 7.9 m of cross-track error against
 * ~0.6 m of white-noise error), the white noise of test_consistency on top. */
static void test_consistency_bias(void) {
    if (shoal_test_light("consistency_bias")) return;
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.dvl_sigma_m_s = 0.05;
    su.heading_sigma_rad = 2.0 * DEG;
    su.heading_bias_sigma_rad = 1.0 * DEG;
    const unsigned n = 200;
    fx_nav_entry(&e, n, &su, SHOAL_NAV_EKF, 0.0, 12345);
    shoal_fleet *f = fx_nav_fleet(&e, 2);
    shoal_fleet_step(f, 30000);
    const double frac = inside_95(f, n);
    double rms = 0.0, sig = 0.0;
    for (size_t i = 0; i < n; i++) {
        shoal_fleet_nav nv;
        shoal_fleet_get_nav(f, i, &nv);
        rms += nv.err_m * nv.err_m / n;
        sig += nv.sigma_m * nv.sigma_m / n;
    }
    CHECK(frac >= 0.90 && frac <= 0.98,
          "constant heading bias: 95 % ellipse holds the truth in 90-98 % of lanes");
    printf("consistency with a 1 deg bias spread: %.1f %% of %u lanes inside the 95 %% ellipse; "
           "RMS error %.2f m, RMS 1-sigma %.2f m\n",
           100.0 * frac, n, sqrt(rms), sqrt(sig));
    shoal_fleet_destroy(f);
}

/* A mixed fleet steering by waypoints: truth, dead reckoning and EKF lanes, realistic noise; for
 * 3000 s, or 300 s in the light run (the sanitizer build), where the same checks hold: the
 * estimate differs from the truth from the first navigation sample. */
static uint64_t waypoint_hash(unsigned threads, shoal_nav_mode mode2) {
    shoal_fleet_def def;
    shoal_error err;
    shoal_fleet_def_default(&def);
    def.threads = threads;
    def.block = 8;
    shoal_sensor_suite su = perfect_suite();
    su.dvl_sigma_m_s = 0.003;
    su.dvl_scale = 0.003;
    su.heading_sigma_rad = 1.0 * DEG;
    su.heading_bias_rad = 0.5 * DEG;
    const shoal_nav_mode modes[3] = {SHOAL_NAV_TRUTH, SHOAL_NAV_DEAD_RECKONING, mode2};
    for (int g = 0; g < 3; g++) {
        shoal_fleet_entry e;
        fx_nav_entry(&e, 12, &su, modes[g], 0.0, 12345);
        e.start.origin_m[1] = 500.0 * g;
        e.mission.kind = SHOAL_FLEET_WAYPOINTS;
        e.mission.relative = 1;
        shoal_ctrl_mission_default(&e.mission.waypoints);
        e.mission.waypoints.n = 2;
        e.mission.waypoints.wp[0] = (shoal_ctrl_waypoint){300.0, 0.0, 5.0, 0, 1.5};
        e.mission.waypoints.wp[1] = (shoal_ctrl_waypoint){300.0, 300.0, 0.3, 0, 1.5};
        REQUIRE(shoal_fleet_def_add(&def, &e, &err) == SHOAL_OK, "entry");
    }
    shoal_fleet *f = fx_create(&def);
    double *alt = shoal_fleet_altitude(f);
    for (size_t i = 0; i < shoal_fleet_size(f); i++) alt[i] = 20.0;
    shoal_fleet_step(f, shoal_test_light_run() ? 3000 : 30000);
    const uint64_t h = shoal_fleet_hash(f);
    shoal_fleet_def_free(&def);
    shoal_fleet_destroy(f);
    return h;
}

static void test_threads(void) {
    const uint64_t h1 = waypoint_hash(1, SHOAL_NAV_EKF);
    const uint64_t h2 = waypoint_hash(2, SHOAL_NAV_EKF);
    const uint64_t h3 = waypoint_hash(3, SHOAL_NAV_EKF);
    CHECK(h1 == h2 && h1 == h3, "DR/EKF fleet: same hash for 1, 2, 3 threads");
    const uint64_t t1 = waypoint_hash(1, SHOAL_NAV_TRUTH);
    CHECK(h1 != t1, "guidance reads the estimate: the EKF lanes fly otherwise than on truth");
    printf("threads: %016llx %016llx %016llx (truth-only third group %016llx)\n",
           (unsigned long long)h1, (unsigned long long)h2, (unsigned long long)h3,
           (unsigned long long)t1);
}

/* No AHRS, no navigation: refused when the fleet is built. */
static void test_needs_ahrs(void) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.has &= ~(unsigned)SHOAL_SENSOR_AHRS;
    fx_nav_entry(&e, 1, &su, SHOAL_NAV_EKF, 0.0, 12345);
    shoal_fleet_def def;
    shoal_error err;
    shoal_fleet_def_default(&def);
    REQUIRE(shoal_fleet_def_add(&def, &e, &err) == SHOAL_OK, "entry");
    shoal_fleet *f = NULL;
    CHECK(shoal_fleet_create(&def, &f, &err) == SHOAL_ERR_MISSING && !f,
          "EKF without an AHRS refused");
    CHECK(strstr(err.msg, "ahrs") != NULL, "the message names the missing sensor");
    shoal_fleet_def_free(&def);
}

int main(void) {
    test_no_noise();
    test_heading_bias();
    test_scale_factor();
    test_random_walk();
    test_gps_fix();
    test_consistency();
    test_consistency_bias();
    test_threads();
    test_needs_ahrs();
    return shoal_test_finish("fleet_test_fleet_nav");
}
