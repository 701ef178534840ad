/* test_nav_sense.c — the inner loops of a navigating lane read the sensors (fleet_nav.c's
 * shoal_fleet_nav_sense), not the truth.
 *
 * Every case flies starfish_ctd (modules/catalogue/starfish.yaml) on a schedule (1.5 m/s, 5 m
 * depth, LQR on every loop) in still water with the altitude hook at 20 m; its suite is replaced
 * by the one each case needs. Closed forms:
 *   - an AHRS heading bias b, nothing else: the heading loop drives the heading it reads,
 *     ψ + b, to ψ_d, so the true heading settles at ψ_d − b. The loop's own steady offset (the
 *     LQR has no integrator) is the same on any
 *     heading in still water, so the closed form is ψ_DR = ψ_truth − b (within 0.01°), ψ_truth
 *     the heading a truth lane holds on the same setpoint (within 0.5° of ψ_d).
 *   - a depth sensor of white noise σ_z alone: the depth loop sees z + σ_z n and answers with the
 *     closed loop's transfer T from its setpoint to z, whose gain |T(f)| ≤ 1 at every frequency
 *     (a well-damped LQR loop, no resonant peak above 1) and ≪ 1 past its bandwidth, far below
 *     the control rate. The true depth error's variance is σ_z² × the mean of |T|² over the band
 *     up to half the control rate, so its RMS is at most σ_z; the lane stays active (not
 *     contained). That the noise reaches the loop at all: the true depth differs from a noise-free
 *     lane's (before the inner loops read the sensor, the two were the same bits).
 *   - a lane with every inner-loop sensor noisy (depth, roll, pitch, heading, gyro noise and
 *     bias, altimeter) gives the same fleet hash for 1 and 2 threads (counter-based draws), and a
 *     hash unlike the same lane with the sensors that only the inner loops read made perfect.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fleet_fixture.h"

static const double DEG = 3.14159265358979323846 / 180.0;

/* A perfect depth sensor, AHRS and DVL (locked 0.5-50 m, 5 Hz). */
static shoal_sensor_suite perfect_suite(void) {
    shoal_sensor_suite s;
    memset(&s, 0, sizeof s);
    s.has = SHOAL_SENSOR_DEPTH | SHOAL_SENSOR_AHRS | SHOAL_SENSOR_DVL;
    s.dvl_range_min_m = 0.5;
    s.dvl_range_max_m = 50.0;
    s.dvl_rate_Hz = 5.0;
    s.dvl_beyond = SHOAL_DVL_BEYOND_WATER_TRACK;
    return s;
}

static double wrap(double a) { return atan2(sin(a), cos(a)); }

/* The true heading of lane 0 after 300 s holding ψ_d. */
static double held_heading(shoal_nav_mode mode, double bias_rad, double psi_d) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.heading_bias_rad = bias_rad;
    fx_nav_entry(&e, 1, &su, mode, psi_d, 4242);
    shoal_fleet *f = fx_nav_fleet(&e, 1);
    shoal_fleet_step(f, 30000); /* 300 s at 0.01 s */
    double x[SHOAL_NSTATE], eul[3];
    shoal_fleet_get_lane(f, 0, x, NULL);
    shoal_quat_to_euler(x + 3, eul);
    shoal_fleet_destroy(f);
    return eul[2];
}

static void test_heading_bias(void) {
    const double psi_d = 30.0 * DEG, b = 2.0 * DEG;
    const double truth = held_heading(SHOAL_NAV_TRUTH, b, psi_d);
    const double dr = held_heading(SHOAL_NAV_DEAD_RECKONING, b, psi_d);
    /* the loop zeroes its reading's error, (ψ + b) − ψ_d: ψ = ψ_d − b. The loop's own steady
     * offset (0.23° here: the LQR has no integrator) is the
     * same for either lane: still water makes the dynamics invariant under a turn about the
     * vertical, so the DR lane's heading is the truth lane's minus b. */
    CHECK_ABS(wrap(truth - psi_d) / DEG, 0.0, 0.5, "truth lane holds psi_d (premise)");
    CHECK_ABS(wrap(dr - (truth - b)) / DEG, 0.0, 0.01, "DR lane's true heading: the truth's - b");
    printf("heading bias 2 deg, psi_d 30 deg: truth lane %.5f deg, DR lane %.5f deg (closed form "
           "truth - b %.5f)\n",
           truth / DEG, dr / DEG, (truth - b) / DEG);
}

/* z of lane 0 every 0.1 s over [100 s, 700 s) into z (6000 samples); 1 if still active. */
static int depth_hold(double sigma_z, double *z) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.depth_sigma_m = sigma_z;
    fx_nav_entry(&e, 1, &su, SHOAL_NAV_DEAD_RECKONING, 0.0, 4242);
    shoal_fleet *f = fx_nav_fleet(&e, 1);
    shoal_fleet_step(f, 10000);
    double x[SHOAL_NSTATE];
    for (int k = 0; k < 6000; k++) {
        shoal_fleet_step(f, 10);
        shoal_fleet_get_lane(f, 0, x, NULL);
        z[k] = x[2];
    }
    const int active = shoal_fleet_count_status(f, SHOAL_FLEET_ACTIVE) == 1;
    shoal_fleet_destroy(f);
    return active;
}

static void test_depth_noise(void) {
    /* the catalogue's depth sensor: 0.05 % of a 100 m range, 0.05 m */
    const double sz = 0.05;
    static double zn[6000], z0[6000];
    const int st = depth_hold(sz, zn);
    depth_hold(0.0, z0);
    double e2 = 0.0, d2 = 0.0;
    for (int k = 0; k < 6000; k++) {
        e2 += (zn[k] - 5.0) * (zn[k] - 5.0);
        d2 += (zn[k] - z0[k]) * (zn[k] - z0[k]);
    }
    const double rms = sqrt(e2 / 6000.0), rmsd = sqrt(d2 / 6000.0);
    CHECK(st, "the lane stays active under depth noise");
    CHECK(rms <= sz, "true depth error RMS <= sigma_z (the loop filters white noise)");
    CHECK(rmsd > 1e-4 * sz, "the depth noise reaches the loop");
    printf("depth sigma %.3f m: true depth error RMS %.5f m (bound %.3f), against the noise-free "
           "lane %.5f m\n",
           sz, rms, sz, rmsd);
}

/* A lane with every inner-loop sensor noisy (or, inner = 0, those sensors perfect). */
static uint64_t sense_hash(unsigned threads, int inner) {
    shoal_fleet_entry e;
    shoal_sensor_suite su = perfect_suite();
    su.has |= SHOAL_SENSOR_GYRO | SHOAL_SENSOR_ALTIMETER;
    su.heading_sigma_rad = 1.0 * DEG; /* read by the filter too */
    su.heading_bias_rad = 0.5 * DEG;
    su.alt_range_max_m = 50.0;
    if (inner) {
        su.depth_sigma_m = 0.05;
        su.roll_sigma_rad = su.pitch_sigma_rad = 0.2 * DEG;
        su.gyro_sigma_rad_s = 0.1 * DEG;
        su.gyro_bias_rad_s = 10.0 * DEG / 3600.0;
        su.alt_sigma_m = 0.05;
    }
    fx_nav_entry(&e, 12, &su, SHOAL_NAV_DEAD_RECKONING, 0.5, 4242);
    shoal_fleet *f = fx_nav_fleet(&e, threads);
    shoal_fleet_step(f, 6000);
    const uint64_t h = shoal_fleet_hash(f);
    shoal_fleet_destroy(f);
    return h;
}

static void test_threads(void) {
    const uint64_t h1 = sense_hash(1, 1), h2 = sense_hash(2, 1), p1 = sense_hash(1, 0);
    CHECK(h1 == h2, "sensed inner loops: same hash for 1 and 2 threads");
    CHECK(h1 != p1, "the inner loops read the depth, roll, pitch, gyro and altimeter noise");
    printf("threads: %016llx %016llx (inner-loop sensors perfect %016llx)\n",
           (unsigned long long)h1, (unsigned long long)h2, (unsigned long long)p1);
}

int main(void) {
    test_heading_bias();
    test_depth_noise();
    test_threads();
    return shoal_test_finish("fleet_test_nav_sense");
}
