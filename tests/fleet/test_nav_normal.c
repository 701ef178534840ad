/* test_nav_normal.c — the navigation noise (fleet_nav.c): the ziggurat normal generator on its
 * counter-based stream, and the AHRS's attitude error without the Euler round trip.
 *
 * Closed forms:
 *   - the layer table (fleet/nav_ziggurat.h; Marsaglia & Tsang, J. Stat. Software 5(8), 2000):
 *     every layer i = 1..255 has the area x_i (f_{i+1} − f_i) = v, the base layer's part under
 *     the curve plus the tail r f(r) + sqrt(π/2) erfc(r/√2) = v, with f(x) = exp(−x²/2),
 *     r = 3.6541528853610088, v = 0.00492867323399 (the paper's). v is given to 12 significant
 *     digits; the recursion x_{i+1} = f⁻¹(f(x_i) + v/x_i) carries its rounding up the layers,
 *     most at the top, where the slope of f⁻¹ is largest: 1e-8 relative bounds that (the table
 *     holds ~1e-9; a table built from a v off by 1e-7, its 8th digit, misses it).
 *   - n = 10⁶ draws over 1000 lanes × 1000 steps against N(0, 1), each bound 5 standard errors
 *     of its statistic (a correct generator fails one with probability below 1e-5):
 *       mean 0 ± 5/√n; variance 1 ± 5 √(2/n); E x⁴ = 3 ± 5 √(96/n) (Var x⁴ = E x⁸ − 9 = 96);
 *       P(|x| > 3) = erfc(3/√2) = 0.0026998 and P(|x| > r) = erfc(r/√2) (the tail's own code),
 *       each ± 5 √(p(1 − p)/n);
 *       χ² of Φ(x) = erfc(−x/√2)/2 over 1000 equal bins: 999 degrees of freedom, below
 *       999 + 5 √(2·999);
 *       correlation of draws of adjacent sensors under one key, of adjacent steps and of
 *       adjacent lanes: 0 ± 5/√n.
 *   - counter-based: shoal_nav_gauss(seed, lane, sensor, step) is
 *     shoal_nav_normal(shoal_nav_key(seed, lane, step), sensor), bit for bit, in any order.
 *   - shoal_nav_sense_attitude is the rotation of the Euler round trip (shoal_quat_to_euler, add
 *     the errors, shoal_euler_to_quat) up to the quaternion's sign, within 1e-14 per component
 *     (rounding of ~30 operations on numbers ≤ 1).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fleet/nav_ziggurat.h"
#include "fleet/shoal_fleet.h"
#include "modules/base/shoal_math.h"
#include "shoal_test.h"
#include "vehicle/shoal_vehicle.h"

static double fz(double x) { return exp(-0.5 * x * x); }

static void test_table(void) {
    const double r = SHOAL_ZIG_R, v = SHOAL_ZIG_V;
    CHECK(shoal_zig_x[1] == r, "layer 1's edge is r");
    CHECK(shoal_zig_x[SHOAL_ZIG_LAYERS] == 0.0 && shoal_zig_f[SHOAL_ZIG_LAYERS] == 1.0,
          "the top layer ends at x = 0, f = 1");
    CHECK_REL(shoal_zig_x[0] * fz(r), v, 1e-12, "base layer x_0 f(r) = v");
    CHECK_REL(r * fz(r) + sqrt(0.5 * 3.14159265358979323846) * erfc(r / sqrt(2.0)), v, 1e-9,
              "base layer under the curve plus the tail = v");
    double worst = 0.0;
    int decreasing = 1, f_ok = 1;
    for (int i = 1; i < SHOAL_ZIG_LAYERS; i++) {
        const double a = shoal_zig_x[i] * (shoal_zig_f[i + 1] - shoal_zig_f[i]);
        const double off = fabs(a - v) / v;
        if (off > worst) worst = off;
        decreasing &= shoal_zig_x[i + 1] < shoal_zig_x[i];
        f_ok &= fabs(shoal_zig_f[i] - fz(shoal_zig_x[i])) <= 1e-15;
    }
    CHECK_ABS(worst, 0.0, 1e-8, "every layer's area x_i (f_{i+1} - f_i) = v (largest rel. off)");
    CHECK(decreasing, "x_i decrease");
    CHECK(f_ok, "f_i = exp(-x_i^2/2)");
    printf("table: layers' areas within %.2g of v (relative)\n", worst);
}

static void test_distribution(void) {
    enum { NL = 1000, NS = 1000, NBIN = 1000 };
    const double n = (double)NL * NS;
    const uint64_t seed = 12345;
    double s1 = 0, s2 = 0, s4 = 0, c_sensor = 0, c_step = 0, c_lane = 0;
    double sa = 0, sb = 0, saa = 0, sbb = 0; /* for the sensor pair, in case of a mean */
    long k3 = 0, kr = 0;
    long *bins = calloc(NBIN, sizeof *bins);
    double *prev_lane = malloc(sizeof(double) * NS);
    REQUIRE(bins && prev_lane, "memory");
    for (unsigned lane = 0; lane < NL; lane++) {
        double prev_step = 0.0;
        for (unsigned step = 0; step < NS; step++) {
            const uint64_t key = shoal_nav_key(seed, lane, step);
            const double x = shoal_nav_normal(key, 3), y = shoal_nav_normal(key, 4);
            s1 += x;
            s2 += x * x;
            s4 += x * x * x * x;
            k3 += fabs(x) > 3.0;
            kr += fabs(x) > SHOAL_ZIG_R;
            const double u = 0.5 * erfc(-x / sqrt(2.0));
            long b = (long)(u * NBIN);
            if (b >= NBIN) b = NBIN - 1;
            if (b < 0) b = 0;
            bins[b]++;
            c_sensor += x * y;
            sa += x;
            sb += y;
            saa += x * x;
            sbb += y * y;
            if (step) c_step += x * prev_step;
            prev_step = x;
            if (lane) c_lane += x * prev_lane[step];
            prev_lane[step] = x;
        }
    }
    const double mean = s1 / n, var = s2 / n - mean * mean, m4 = s4 / n;
    CHECK_ABS(mean, 0.0, 5.0 / sqrt(n), "mean");
    CHECK_ABS(var, 1.0, 5.0 * sqrt(2.0 / n), "variance");
    CHECK_ABS(m4, 3.0, 5.0 * sqrt(96.0 / n), "fourth moment");
    const double p3 = erfc(3.0 / sqrt(2.0)), pr = erfc(SHOAL_ZIG_R / sqrt(2.0));
    CHECK_ABS((double)k3, n * p3, 5.0 * sqrt(n * p3 * (1.0 - p3)), "count of |x| > 3");
    CHECK_ABS((double)kr, n * pr, 5.0 * sqrt(n * pr * (1.0 - pr)), "count of |x| > r (the tail)");
    double chi2 = 0.0;
    const double e = n / NBIN;
    for (int b = 0; b < NBIN; b++) chi2 += (bins[b] - e) * (bins[b] - e) / e;
    CHECK(chi2 < (NBIN - 1) + 5.0 * sqrt(2.0 * (NBIN - 1)), "chi-square of Phi(x), 1000 bins");
    const double rho_sensor = (c_sensor / n - sa / n * sb / n) /
                              sqrt((saa / n - sa / n * sa / n) * (sbb / n - sb / n * sb / n));
    const double rho_step = c_step / ((double)NL * (NS - 1)) / var;
    const double rho_lane = c_lane / ((double)(NL - 1) * NS) / var;
    CHECK_ABS(rho_sensor, 0.0, 5.0 / sqrt(n), "correlation of adjacent sensors under one key");
    CHECK_ABS(rho_step, 0.0, 5.0 / sqrt(n), "correlation of adjacent steps");
    CHECK_ABS(rho_lane, 0.0, 5.0 / sqrt(n), "correlation of adjacent lanes");
    printf("normal: mean %.5f, variance %.5f, E x^4 %.4f; |x| > 3: %ld (%.0f), > r: %ld (%.0f); "
           "chi2 %.1f (999 dof); rho sensor %.5f step %.5f lane %.5f\n",
           mean, var, m4, k3, n * p3, kr, n * pr, chi2, rho_sensor, rho_step, rho_lane);
    free(bins);
    free(prev_lane);
}

static void test_counter_based(void) {
    enum { M = 64 };
    double fwd[M], back[M];
    for (int j = 0; j < M; j++)
        fwd[j] = shoal_nav_gauss(99, (uint64_t)j * 7, 10u + (unsigned)(j % 8), (uint64_t)j * 13);
    int same = 1;
    for (int j = M - 1; j >= 0; j--) {
        back[j] = shoal_nav_normal(shoal_nav_key(99, (uint64_t)j * 7, (uint64_t)j * 13),
                                   10u + (unsigned)(j % 8));
        same &= memcmp(&back[j], &fwd[j], sizeof(double)) == 0;
    }
    CHECK(same, "shoal_nav_gauss = shoal_nav_normal(shoal_nav_key(...)), bit for bit, any order");
}

static void test_attitude(void) {
    shoal_sensor_suite s;
    memset(&s, 0, sizeof s);
    s.roll_sigma_rad = 0.02;
    s.pitch_sigma_rad = 0.03;
    s.heading_sigma_rad = 0.05;
    uint64_t k = 777;
    double worst = 0.0;
    for (int t = 0; t < 20000; t++) {
        const double e[3] = {(shoal_splitmix64_unit(&k) - 0.5) * 6.0,
                             (shoal_splitmix64_unit(&k) - 0.5) * 2.8,
                             (shoal_splitmix64_unit(&k) - 0.5) * 6.2};
        double q[4];
        shoal_euler_to_quat(e, q);
        const double n[3] = {shoal_nav_gauss(1, (uint64_t)t, 0, 0),
                             shoal_nav_gauss(1, (uint64_t)t, 1, 0),
                             shoal_nav_gauss(1, (uint64_t)t, 2, 0)};
        const double b = 0.01 * (shoal_splitmix64_unit(&k) - 0.5);
        double got[4], want[4], ee[3];
        shoal_nav_sense_attitude(&s, q, b, n, got);
        shoal_quat_to_euler(q, ee);
        ee[0] += s.roll_sigma_rad * n[0];
        ee[1] += s.pitch_sigma_rad * n[1];
        ee[2] += b + s.heading_sigma_rad * n[2];
        shoal_euler_to_quat(ee, want);
        const double dot = got[0] * want[0] + got[1] * want[1] + got[2] * want[2] +
                           got[3] * want[3];
        const double sg = dot < 0.0 ? -1.0 : 1.0;
        for (int c = 0; c < 4; c++) {
            const double off = fabs(got[c] - sg * want[c]);
            if (off > worst) worst = off;
        }
    }
    CHECK_ABS(worst, 0.0, 1e-14, "AHRS attitude = the Euler round trip's rotation");
    printf("attitude: composition against the Euler round trip, largest component off %.2g\n",
           worst);
}

int main(void) {
    test_table();
    test_distribution();
    test_counter_based();
    test_attitude();
    return shoal_test_finish("fleet_test_nav_normal");
}
