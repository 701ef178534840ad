/* test_nav_aiding.c — dead reckoning's drift with and without a DVL lock, and what LBL ranges and
 * cooperative ranging to a GPS-aided surface vehicle do to it (fleet/fleet_nav.c).
 *
 * Every case flies starfish_ctd (modules/catalogue/starfish.yaml) on a setpoint schedule at
 * 1.5 m/s, 5 m depth, LQR on every loop, so the true track does not depend on the estimate.
 * Closed forms and published figures:
 *   - DVL lost above its range (altitude 60 m, range 50 m, water track beyond) in a uniform
 *     current c across the track: water track measures the velocity through the water, so the
 *     estimate misses the drift c t exactly (the current estimate stays 0 without fixes):
 *     |e| = |c| T = 0.1 × 1000 = 100 m (±1 %: the heading loop's transient in the cross-flow).
 *     Locked at 20 m altitude in the same current: |e| < 0.05 % of the distance. The filter's
 *     current is a random walk from the prior σ_c = 0.05 m/s with q_c = 8.3e-4 m/s/√s, so its
 *     position variance across the track is σ_c² T² + q_c² T³ / 3 and the error's d² =
 *     (c T)² / (σ_c² T² + q_c² T³ / 3) = 3.664 (±2 %), inside the 95 % ellipse.
 *   - no DVL (compass and the propeller's speed estimate), still water, a straight leg: the
 *     estimate is the true displacement scaled by (1 + s) and turned by the heading bias b, so
 *     |e| = L |(1 + s) e^{ib} − 1| (±3 %: white heading and speed noise), and with the catalogue's
 *     s = 3 %, b = 0.5° that is 3.1 % of distance, inside Bahr, Leonard & Fallon (IJRR 28(6),
 *     2009): "up to 10 %" for compass and speed alone (we test 2-10 %).
 *   - a 5 km straight run with the catalogue's DVL (scale 0.3 %, heading bias 0.5°): the same
 *     closed form gives 0.92 % of distance (±3 %), inside Bahr et al.'s 0.5-2 % for a bottom-
 *     locked DVL. The EKF (no fixes) must then know its error: with priors σ_s = |s|, σ_b = |b|
 *     the along- and cross-track errors are each 1 σ, d² = 1 + 1 = 2 (±15 %: the white noise).
 *   - LBL: four transponders on the seabed around a 450 m leg, ranges every 10 s with σ_r =
 *     1.5 m. One epoch's least-squares fix has the horizontal variance σ_r² tr((HᵀH)⁻¹), which
 *     for four transponders at right angles seen at elevation ε is σ_r² / cos² ε; the filter
 *     averages epochs, so the RMS horizontal error over the leg's second half (100 lanes) must
 *     stay below σ_r, where dead reckoning alone (the same lanes with a poor DVL and a 1° bias
 *     spread) drifts to metres.
 *   - USBL: a support vessel keeping 50 m east of 200 lanes on a 300 s leg north, its
 *     transceiver of σ(ρ) = sqrt(σ₀² + (k ρ)²) (0.1 m, 1 % of slant range: 0.51 m at 50 m)
 *     fixing each lane every 10 s (the lanes are 40-50 m from it: σ(ρ_i) 0.42-0.51 m). The
 *     fixes' error has the per-axis standard deviation of the lanes' pooled σ(ρ_i) (±10 %: 400
 *     samples, a sample σ's relative standard error 3.5 %). Relayed to the vehicle 4 s later
 *     and carried forward by the estimated velocity, the filter's RMS error over the second half
 *     stays below σ(ρ) (the 6 m travelled in the 4 s, were it not carried forward, would pull
 *     the estimate metres back along the track), within 25 % of fusing each fix at once: the
 *     delay's inflation δ² (σ_v² + |v|² (σ_ψ² + P_bb)) ≈ 0.05 m² is ~20 % of σ(ρ)², ~10 % in RMS,
 *     and the carried velocity's own error (≈ 0.03 m/s × 4 s) adds about as much again.
 *   - cooperative ranging: 8 survey lanes at 5 m depth, 60 m above the seabed (beyond their DVL's
 *     50 m: water track) in a 0.1 m/s current across their lawnmower (legs north and south of
 *     400 s joined by 100 s legs east), and one surface vehicle at 0.3 m (GPS, the catalogue's
 *     2.1 m) flying the mirrored pattern 600 m north. Every 10 s it broadcasts its estimate and
 *     covariance; each survey lane fuses the one-way-travel-time range on arrival (the range over
 *     1500 m/s later, to the next 0.1 s). Dead reckoning alone misses the current: c T = 720 m
 *     after two hours, 6.7 % of the 10.8 km travelled. The bound with ranging: each range fixes
 *     the component along the line of sight to sqrt(σ_r² + σ_s²) (σ_r = 1.5 m the modem's, σ_s ≈
 *     2.1 m / sqrt(n) the surface vehicle's filtered GPS); the other component is fixed as the
 *     line of sight turns, by about 90° per 400 s leg. In between, the error across the line of
 *     sight grows by the current's residual after it is learnt (the current is observable once
 *     the geometry turns), so the error stays a few range σ: we test RMS < 5 σ_r = 7.5 m in
 *     each hour, and the second hour's no larger than the first's (no drift: the current state
 *     converged). Dead reckoning of the same lanes must pass 1 % of distance.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fleet_fixture.h"

static const double DEG = 3.14159265358979323846 / 180.0;

/* count lanes of starfish_ctd on heading 0 at 5 m; the navigation section's suite replaced by
 * su when su is given (every other module's sensors removed), else the catalogue's own. */
static void entry(shoal_fleet_entry *e, unsigned count, const shoal_sensor_suite *su,
                  shoal_nav_mode mode, uint64_t seed) {
    fx_entry(e, "vehicle/starfish_ctd.yaml", count, SHOAL_CTRL_LQR, 0.0, 0.0);
    e->start.origin_m[2] = 5.0;
    e->start.spacing_m[0] = e->start.spacing_m[1] = 2.0;
    e->start.columns = 10;
    e->mission.schedule.n = 1;
    e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.5, 5.0, 0.0};
    if (su) {
        for (size_t m = 0; m < e->vehicle.nmod; m++)
            memset(&e->vehicle.mods[m].sensors, 0, sizeof *su);
        e->vehicle.mods[1].sensors = *su;
    }
    e->navigation = mode;
    e->nav_seed = seed;
}

static shoal_fleet *make(shoal_fleet_entry *es, size_t ne, double altitude_m) {
    shoal_fleet_def def;
    shoal_error err;
    shoal_fleet_def_default(&def);
    def.threads = 1;
    def.block = 8;
    for (size_t k = 0; k < ne; k++)
        REQUIRE(shoal_fleet_def_add(&def, &es[k], &err) == SHOAL_OK, "entry");
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_def_free(&def);
    double *alt = shoal_fleet_altitude(f);
    for (size_t i = 0; i < shoal_fleet_size(f); i++) alt[i] = altitude_m;
    return f;
}

/* The world's job between steps: a uniform NED current c as body-frame ν_c = R(q)ᵀ (c, 0). */
static void set_current(shoal_fleet *f, const double c[2]) {
    double *u = shoal_fleet_current_body(f, 0), *v = shoal_fleet_current_body(f, 1),
           *w = shoal_fleet_current_body(f, 2);
    for (size_t i = 0; i < shoal_fleet_size(f); i++) {
        double x[SHOAL_NSTATE];
        shoal_fleet_get_lane(f, i, x, NULL);
        const double qw = x[3], qx = x[4], qy = x[5], qz = x[6];
        /* columns 0 and 1 of R(q) (body to NED), i.e. rows of Rᵀ applied to (c_N, c_E, 0) */
        u[i] = (1 - 2 * (qy * qy + qz * qz)) * c[0] + 2 * (qx * qy + qw * qz) * c[1];
        v[i] = 2 * (qx * qy - qw * qz) * c[0] + (1 - 2 * (qx * qx + qz * qz)) * c[1];
        w[i] = 2 * (qx * qz + qw * qy) * c[0] + 2 * (qy * qz - qw * qx) * c[1];
    }
}

static void run_current(shoal_fleet *f, double T_s, const double c[2]) {
    const unsigned chunk = 10; /* ν_c follows the attitude every 0.1 s */
    const unsigned n = (unsigned)llround(T_s / shoal_fleet_dt(f));
    for (unsigned s = 0; s < n; s += chunk) {
        set_current(f, c);
        shoal_fleet_step(f, chunk);
    }
}

/* d² = eᵀ P⁻¹ e of lane i's horizontal error in its filter's own covariance */
static double mahal2(const shoal_fleet *f, size_t i) {
    double x[SHOAL_NSTATE];
    shoal_fleet_nav nv;
    shoal_fleet_get_lane(f, i, x, NULL);
    shoal_fleet_get_nav(f, i, &nv);
    const double ex = nv.est_m[0] - x[0], ey = nv.est_m[1] - x[1];
    const double a = nv.P_m2[0], b = nv.P_m2[1], c = nv.P_m2[2], det = a * c - b * b;
    return (c * ex * ex - 2.0 * b * ex * ey + a * ey * ey) / det;
}

/* A DVL (0.5-50 m, water track beyond, perfect), an AHRS (perfect), a GPS of 2.1 m */
static shoal_sensor_suite dvl_suite(void) {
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

static void test_dvl_lost(void) {
    const double c[2] = {0.0, 0.1}, T = 1000.0; /* 0.1 m/s east, across the northward track */
    const shoal_sensor_suite su = dvl_suite();
    double err[2], d2 = 0.0, dist = 0.0;
    int src[2];
    for (int k = 0; k < 2; k++) {
        shoal_fleet_entry e;
        entry(&e, 1, &su, SHOAL_NAV_EKF, 99);
        shoal_fleet *f = make(&e, 1, k == 0 ? 60.0 : 20.0);
        run_current(f, T, c);
        shoal_fleet_nav nv;
        shoal_fleet_get_nav(f, 0, &nv);
        err[k] = nv.err_m;
        src[k] = nv.vsrc;
        if (k == 0)
            d2 = mahal2(f, 0);
        else
            dist = nv.dist_m;
        shoal_fleet_destroy(f);
    }
    CHECK(src[0] == 1 && src[1] == 2, "water track at 60 m, bottom lock at 20 m");
    CHECK_REL(err[0], 0.1 * T, 0.01, "DVL lost: the drift misses c T = 100 m");
    CHECK(err[1] < 5e-4 * dist, "DVL locked in the same current: below 0.05 % of distance");
    const double sc = SHOAL_NAV_CURRENT_SIGMA_M_S, qc = SHOAL_NAV_CURRENT_WALK_M_S_RTS;
    const double d2_want = (0.1 * T) * (0.1 * T) / (sc * sc * T * T + qc * qc * T * T * T / 3.0);
    CHECK_REL(d2, d2_want, 0.02, "the filter's current: d^2 = (cT)^2 / (sc^2 T^2 + qc^2 T^3/3)");
    printf("DVL lost at 60 m: error %.2f m after %.0f s (c T %.1f m), d^2 %.3f; locked at 20 m: "
           "%.4f m over %.0f m\n",
           err[0], T, 0.1 * T, d2, err[1], dist);
    printf("DVL lost: d^2 closed form %.3f\n", d2_want);
}

/* The closed form of a constant scale s and heading bias b: |(1 + s) e^{ib} − 1| per metre. */
static double drift_per_m(double s, double b) {
    return sqrt((1 + s) * (1 + s) - 2 * (1 + s) * cos(b) + 1);
}

/* The catalogue's own suite (the navigation section's and the tail's), without its DVL if asked */
static void straight(double L, int no_dvl, double *frac, double *want, double *d2) {
    shoal_fleet_entry e;
    entry(&e, 1, NULL, SHOAL_NAV_EKF, 7);
    shoal_sensor_suite su;
    memset(&su, 0, sizeof su);
    for (size_t m = 0; m < e.vehicle.nmod; m++)
        shoal_sensor_suite_merge(&su, &e.vehicle.mods[m].sensors);
    if (no_dvl)
        for (size_t m = 0; m < e.vehicle.nmod; m++)
            e.vehicle.mods[m].sensors.has &= ~(unsigned)SHOAL_SENSOR_DVL;
    shoal_fleet *f = make(&e, 1, 20.0);
    shoal_fleet_nav nv;
    double x0[SHOAL_NSTATE];
    shoal_fleet_get_lane(f, 0, x0, NULL);
    do {
        shoal_fleet_step(f, 1000);
        shoal_fleet_get_nav(f, 0, &nv);
    } while (nv.dist_m < L);
    *frac = nv.err_m / nv.dist_m;
    *want = drift_per_m(no_dvl ? su.speed_scale : su.dvl_scale, su.heading_bias_rad);
    *d2 = mahal2(f, 0);
    printf("straight %.0f m %s: error %.2f m = %.3f %% of distance (closed form %.3f %%), d^2 "
           "%.3f, vsrc %d\n",
           nv.dist_m, no_dvl ? "without DVL" : "with the DVL", nv.err_m, 100 * *frac, 100 * *want,
           *d2, nv.vsrc);
    shoal_fleet_destroy(f);
}

static void test_no_dvl(void) {
    double frac, want, d2;
    straight(2000.0, 1, &frac, &want, &d2);
    CHECK_REL(frac, want, 0.03, "no DVL: L |(1 + s) e^{ib} - 1|");
    CHECK(frac >= 0.02 && frac <= 0.10, "no DVL: 2-10 % of distance (Bahr et al. 2009)");
    CHECK(d2 <= 5.991, "no DVL: the truth inside the filter's 95 % ellipse");
}

static void test_dvl_5km(void) {
    if (shoal_test_light("dvl_5km")) return;
    double frac, want, d2;
    straight(5000.0, 0, &frac, &want, &d2);
    CHECK_REL(frac, want, 0.03, "DVL: L |(1 + s) e^{ib} - 1|");
    CHECK(frac >= 0.005 && frac <= 0.02, "DVL, 5 km: 0.5-2 % of distance (Bahr et al. 2009)");
    CHECK_REL(d2, 2.0, 0.15, "the filter knows its bias and scale: d^2 = 1 + 1");
}

/* LBL: 100 lanes north along x from (0, 0) for 300 s (450 m) at 5 m, transponders on a 50 m deep
 * seabed at the corners of a 600 × 400 m box around the leg. */
static void test_lbl(void) {
    if (shoal_test_light("lbl")) return;
    shoal_sensor_suite su = dvl_suite();
    su.has |= SHOAL_SENSOR_MODEM;
    su.modem_range_sigma_m = 1.5;
    su.modem_lbl_period_s = 10.0;
    su.dvl_sigma_m_s = 0.05;
    su.heading_sigma_rad = 1.0 * DEG;
    su.heading_bias_sigma_rad = 1.0 * DEG;
    const double tp[4][3] = {{-75, -200, 50}, {-75, 200, 50}, {525, -200, 50}, {525, 200, 50}};
    const unsigned n = 100;
    double rms[2] = {0, 0}, cnt = 0;
    for (int k = 0; k < 2; k++) {
        shoal_fleet_entry e;
        entry(&e, n, &su, k == 0 ? SHOAL_NAV_EKF : SHOAL_NAV_DEAD_RECKONING, 4242);
        shoal_fleet *f = make(&e, 1, 20.0);
        shoal_error err;
        REQUIRE(shoal_fleet_set_transponders(f, tp, 4, &err) == SHOAL_OK, "transponders");
        shoal_fleet_step(f, 15000); /* the first 150 s */
        cnt = 0;
        for (int t = 0; t < 15; t++) {
            shoal_fleet_step(f, 1000);
            for (size_t i = 0; i < n; i++) {
                shoal_fleet_nav nv;
                shoal_fleet_get_nav(f, i, &nv);
                rms[k] += nv.err_m * nv.err_m;
                cnt += 1;
            }
        }
        rms[k] = sqrt(rms[k] / cnt);
        shoal_fleet_nav nv;
        shoal_fleet_get_nav(f, 0, &nv);
        if (k == 0) {
            CHECK(nv.rfixes == 4 * 30, "four ranges every 10 s for 300 s");
            printf("LBL: %lu ranges fused by lane 0\n", nv.rfixes);
        }
        shoal_fleet_destroy(f);
    }
    CHECK(rms[0] < su.modem_range_sigma_m, "LBL: RMS horizontal error below the range sigma");
    CHECK(rms[1] > 3.0 * su.modem_range_sigma_m, "dead reckoning alone drifts well past it");
    printf("LBL: RMS error over the second half %.3f m (range sigma %.1f m); dead reckoning %.2f "
           "m\n",
           rms[0], su.modem_range_sigma_m, rms[1]);
}

/* The USBL leg: fixes every 10 s relayed after delay_s; the RMS error over the second half,
 * and the per-axis spread of the first fixes' errors. */
static void usbl_run(double delay_s, double *rms, double *fix_sd, double *sigma_rho) {
    shoal_sensor_suite su = dvl_suite();
    su.dvl_sigma_m_s = 0.05;
    su.heading_sigma_rad = 1.0 * DEG;
    su.heading_bias_sigma_rad = 1.0 * DEG;
    shoal_sensor_suite head;
    memset(&head, 0, sizeof head);
    head.has = SHOAL_SENSOR_USBL;
    head.usbl_sigma_m = 0.1;
    head.usbl_sigma_per_m = 0.01;
    head.usbl_range_max_m = 1000.0;
    const unsigned n = 200;
    shoal_fleet_entry e;
    entry(&e, n, &su, SHOAL_NAV_EKF, 555);
    e.start.spacing_m[0] = e.start.spacing_m[1] = 0.5; /* all within 10 m: ρ ≈ 500 m for each */
    e.start.columns = 20;
    shoal_fleet *f = make(&e, 1, 20.0);
    shoal_nav_ping ship;
    memset(&ship, 0, sizeof ship);
    ship.true_m[1] = ship.est_m[1] = 50.0; /* its own position exact, abeam lane 0 */
    double(*z)[2] = malloc(n * sizeof *z), *var = malloc(n * sizeof *var);
    REQUIRE(z && var, "memory");
    double sum = 0, cnt = 0, ss = 0, ns = 0, tm = 0;
    int pending = 0, missed = 0;
    *sigma_rho = 0.0;
    const unsigned nsteps = 30000;
    for (unsigned s = 0; s < nsteps; s += 10) {
        shoal_fleet_step(f, 10);
        const double t = shoal_fleet_time(f);
        if (pending && t >= tm + delay_s - 1e-9) {
            for (size_t i = 0; i < n; i++) shoal_fleet_nav_fix(f, i, z[i], var[i], tm);
            pending = 0;
        }
        if (fmod(t + 1e-9, 10.0) < 0.05) {
            double x0[SHOAL_NSTATE];
            shoal_fleet_get_lane(f, 0, x0, NULL);
            ship.true_m[0] = ship.est_m[0] = x0[0];
            for (size_t i = 0; i < n; i++) {
                missed += !shoal_fleet_nav_usbl(f, i, &ship, &head, z[i], &var[i]);
                if (t < 15.0) { /* the first fixes: their error against the truth */
                    double x[SHOAL_NSTATE];
                    shoal_fleet_get_lane(f, i, x, NULL);
                    ss += (z[i][0] - x[0]) * (z[i][0] - x[0]) + (z[i][1] - x[1]) * (z[i][1] - x[1]);
                    ns += 2;
                    const double sg = shoal_nav_usbl_sigma(&head, sqrt((50 - x[1]) * (50 - x[1]) +
                                                                       x[2] * x[2]));
                    *sigma_rho += 2.0 * sg * sg; /* the lanes' own σ(ρ_i)², pooled */
                }
            }
            tm = t;
            pending = 1;
            if (delay_s == 0.0) {
                for (size_t i = 0; i < n; i++) shoal_fleet_nav_fix(f, i, z[i], var[i], tm);
                pending = 0;
            }
            if (t > 150.0)
                for (size_t i = 0; i < n; i++) {
                    shoal_fleet_nav nv;
                    shoal_fleet_get_nav(f, i, &nv);
                    sum += nv.err_m * nv.err_m;
                    cnt += 1;
                }
        }
    }
    CHECK(missed == 0, "every lane within the transceiver's range");
    *rms = sqrt(sum / cnt);
    *fix_sd = sqrt(ss / ns);
    *sigma_rho = sqrt(*sigma_rho / ns);
    shoal_fleet_nav nv;
    shoal_fleet_get_nav(f, 0, &nv);
    printf("USBL, relayed after %.0f s: RMS error over the second half %.3f m, %lu fixes by lane "
           "0\n",
           delay_s, *rms, nv.ufixes);
    free(z);
    free(var);
    shoal_fleet_destroy(f);
}

static void test_usbl(void) {
    double rms0, rms2, sd, sd2, sig, sig2;
    usbl_run(0.0, &rms0, &sd, &sig);
    usbl_run(4.0, &rms2, &sd2, &sig2);
    CHECK_REL(sd, sig, 0.10, "USBL fixes: per-axis error spread sigma(rho)");
    CHECK(sig > 0.41 && sig < sqrt(0.01 + 0.25), "sigma(40-50 m) within 0.41-0.51 m");
    CHECK(rms2 < sig, "USBL: RMS error below sigma(rho)");
    CHECK_REL(rms2, rms0, 0.25,
              "a fix relayed 4 s late, carried forward: about as good as at once");
    printf("USBL: fix error spread %.3f m per axis (sigma(rho) %.3f m); RMS at once %.3f m, "
           "4 s late %.3f m\n",
           sd, sig, rms0, rms2);
}

/* The lawnmower: legs of 400 s along ±north (first sign s0) joined by 100 s legs east, for T. */
static void lawnmower(shoal_fleet_entry *e, double depth_m, double s0, double T) {
    shoal_ctrl_schedule *sc = &e->mission.schedule;
    sc->n = 0;
    for (double t = 0.0; t < T && sc->n < SHOAL_CTRL_MAX_SEGMENTS;) {
        const unsigned k = sc->n;
        const int leg = (int)(k % 4);
        const double hd = leg == 1 || leg == 3 ? 0.5 * FX_PI
                                               : ((leg == 0) == (s0 > 0) ? 0.0 : FX_PI);
        sc->t_s[k] = t;
        sc->sp[k] = (shoal_ctrl_setpoint){1.5, depth_m, hd};
        sc->n++;
        t += leg == 1 || leg == 3 ? 100.0 : 400.0;
    }
    e->start.heading_rad = s0 > 0 ? 0.0 : FX_PI;
    e->start.origin_m[2] = depth_m;
}

// clang-format off
typedef struct { double t_arrive, t_sent; shoal_nav_ping ping; int live; } coop_msg;
// clang-format on

static void coop_run(int ranging, double rms_hour[2], double *frac_dr, double *inside) {
    const double T = 7200.0, c[2] = {0.0, 0.1};
    const unsigned n = 8;
    shoal_fleet_entry e[2];
    entry(&e[0], n, NULL, SHOAL_NAV_EKF, 2024);
    shoal_sensor_suite modem;
    memset(&modem, 0, sizeof modem);
    modem.has = SHOAL_SENSOR_MODEM;
    modem.modem_range_sigma_m = 1.5;
    modem.modem_lbl_period_s = 10.0;
    e[0].vehicle.mods[3].sensors = modem; /* the payload section carries the modem */
    lawnmower(&e[0], 5.0, +1.0, T);
    e[0].nav_aiding = ranging ? SHOAL_NAV_AID_ALL : SHOAL_NAV_AID_GPS;
    entry(&e[1], 1, NULL, SHOAL_NAV_EKF, 77);
    lawnmower(&e[1], 0.3, -1.0, T);
    e[1].start.origin_m[0] = 600.0;
    e[1].start.origin_m[1] = 75.0;
    shoal_fleet *f = make(e, 2, 60.0);
    const size_t sv = n; /* the surface vehicle's lane */
    coop_msg msg = {0};
    double sum[2] = {0, 0}, cnt[2] = {0, 0}, in = 0, all = 0;
    const double dt = shoal_fleet_dt(f);
    const unsigned nsteps = (unsigned)llround(T / dt);
    for (unsigned s = 0; s < nsteps; s += 10) {
        set_current(f, c);
        shoal_fleet_step(f, 10);
        const double t = shoal_fleet_time(f);
        if (msg.live && t >= msg.t_arrive - 1e-9) {
            for (size_t i = 0; i < n; i++) shoal_fleet_nav_range(f, i, &msg.ping);
            msg.live = 0;
        }
        if (fmod(t + 1e-9, 10.0) < 0.05) {
            /* the surface vehicle's broadcast: its estimate, its depth, its covariance */
            double x[SHOAL_NSTATE], xi[SHOAL_NSTATE];
            shoal_fleet_nav nv;
            shoal_fleet_get_lane(f, sv, x, NULL);
            shoal_fleet_get_nav(f, sv, &nv);
            msg.ping.sender = (uint32_t)sv;
            msg.ping.t_sent_s = t;
            for (int k = 0; k < 3; k++) msg.ping.true_m[k] = x[k];
            msg.ping.est_m[0] = nv.est_m[0];
            msg.ping.est_m[1] = nv.est_m[1];
            msg.ping.est_m[2] = x[2];
            for (int k = 0; k < 3; k++) msg.ping.P_m2[k] = nv.P_m2[k];
            shoal_fleet_get_lane(f, 0, xi, NULL);
            const double r = sqrt((x[0] - xi[0]) * (x[0] - xi[0]) +
                                  (x[1] - xi[1]) * (x[1] - xi[1]));
            msg.t_arrive = t + ceil(r / 1500.0 / 0.1) * 0.1;
            msg.live = 1;
            /* the statistics, every 10 s */
            for (size_t i = 0; i < n; i++) {
                shoal_fleet_nav ni;
                shoal_fleet_get_nav(f, i, &ni);
                const int hr = t < 3600.0 ? 0 : 1;
                sum[hr] += ni.err_m * ni.err_m;
                cnt[hr] += 1;
                in += mahal2(f, i) <= 5.991;
                all += 1;
            }
        }
    }
    for (int k = 0; k < 2; k++) rms_hour[k] = sqrt(sum[k] / cnt[k]);
    shoal_fleet_nav nv;
    shoal_fleet_get_nav(f, 0, &nv);
    *frac_dr = nv.err_m / nv.dist_m;
    *inside = in / all;
    shoal_fleet_nav ns;
    shoal_fleet_get_nav(f, sv, &ns);
    printf("coop %s: RMS error hour 1 %.2f m, hour 2 %.2f m; lane 0 %.1f m of %.0f m (%.2f %%), "
           "%lu ranges, current (%.3f, %.3f) m/s; inside the 95 %% ellipse %.1f %%; surface "
           "vehicle %lu GPS fixes, error %.2f m, sigma %.2f m\n",
           ranging ? "ranging" : "DR only", rms_hour[0], rms_hour[1], nv.err_m, nv.dist_m,
           100 * *frac_dr, nv.rfixes, nv.cur_m_s[0], nv.cur_m_s[1], 100 * *inside, ns.fixes,
           ns.err_m, ns.sigma_m);
    shoal_fleet_destroy(f);
}

static void test_coop(void) {
    if (shoal_test_light("coop")) return;
    double rms[2], frac, inside, rms0[2], frac0, inside0;
    coop_run(1, rms, &frac, &inside);
    coop_run(0, rms0, &frac0, &inside0);
    CHECK(frac0 > 0.01, "dead reckoning alone drifts past 1 % of distance");
    CHECK(rms[0] < 5.0 * 1.5 && rms[1] < 5.0 * 1.5,
          "ranging: RMS error below 5 range sigma each hour");
    CHECK(rms[1] <= rms[0], "ranging: the second hour's RMS no larger than the first's");
}

int main(void) {
    test_dvl_lost();
    test_no_dvl();
    test_dvl_5km();
    test_lbl();
    test_usbl();
    test_coop();
    return shoal_test_finish("fleet_test_nav_aiding");
}
