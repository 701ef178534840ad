/* test_arc.c — shoal_arc.h's atan2 and asin against the C library's, and the feedback
 * linearisation's sines and cosines of the Euler angles (fl.c: from the rotation matrix, no
 * trigonometric call) against sin and cos of those angles.
 *
 * Bounds (shoal_arc.h): atan2 within 2 ulp of libm's result, asin within 1 ulp, both within
 * 4.5e-16 rad absolute (1 ulp of π; 2.3e-16 measured). libm stands in for the true value (glibc
 * lists its own maxima in its manual, "Errors in Math Functions"). The ulp counted is that of
 * libm's result, as the number of doubles between the two results (exact, no subtraction
 * error).
 * The sweeps: atan2 over 2·10⁶ directions (every octant, the octant boundaries and the tan(π/8)
 * switch densely, radii from 1e-300 to 1e300), asin over a uniform grid of [−1, 1], 1 − 10⁻ᵏ
 * up to |s| = 1, and tiny arguments down to the smallest normal, plus the edge cases: ±0, the
 * axes, |s| = 1.
 * The sines and cosines: a rounding of a few ulp in each factor (the angle's ≤ 4.5e-16, the
 * matrix entries' and the square root's and division's half ulps): within 2e-15 of libm's
 * sin/cos of the angles over random attitudes, pitch up to ±89.9°.
 */
#include <float.h>
#include <stdint.h>

#include "shoal_test.h"

#include "ctrl_vehicles.h"
#include "shoal_math.h"
#include "vehicle/control/shoal_ctrl.h"
#include "vehicle/shoal_arc.h"

/* Doubles between a and b (same sign or zero), as a count of ulps. */
static double ulps_between(double a, double b) {
    if (a == b) return 0.0;
    if (signbit(a) != signbit(b)) return fabs(a) / DBL_TRUE_MIN + fabs(b) / DBL_TRUE_MIN;
    int64_t ia, ib;
    double fa = fabs(a), fb = fabs(b);
    memcpy(&ia, &fa, sizeof ia);
    memcpy(&ib, &fb, sizeof ib);
    return (double)(ia > ib ? ia - ib : ib - ia);
}

static uint64_t rng = 0x2545f4914f6cdd1dULL;
static double uni(double lo, double hi) { /* xorshift64*, 53 bits */
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return lo + (hi - lo) * (double)((rng * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

typedef struct worst {
    double ulp, abs_rad, at0, at1;
    long n;
} worst;

static void note(worst *w, double got, double want, double a0, double a1) {
    const double u = ulps_between(got, want), e = fabs(got - want);
    if (u > w->ulp) w->ulp = u, w->at0 = a0, w->at1 = a1;
    if (e > w->abs_rad) w->abs_rad = e;
    w->n++;
}

static void check_atan2(void) {
    worst w = {0};
    /* directions: uniform in angle, plus dense near the octant boundaries k π/4 and the
     * tan(π/8) switch (±π/8 + k π/4) */
    for (long i = 0; i < 2000000; i++) {
        double th;
        if (i % 2)
            th = uni(-SHOAL_PI, SHOAL_PI);
        else {
            const double k = (double)((i / 2) % 16) * (SHOAL_PI / 8.0) - SHOAL_PI;
            th = k + uni(-1e-6, 1e-6);
        }
        const double r = pow(10.0, uni(-300.0, 300.0));
        const double y = r * sin(th), x = r * cos(th);
        note(&w, shoal_atan2(y, x), atan2(y, x), y, x);
    }
    /* tiny ratios: atan2(y, 1) with y down to the smallest normal, and the mirror */
    for (double y = 1.0; y > DBL_MIN; y *= 0.37) {
        note(&w, shoal_atan2(y, 1.0), atan2(y, 1.0), y, 1.0);
        note(&w, shoal_atan2(-1.0, -y), atan2(-1.0, -y), -1.0, -y);
    }
    char what[200];
    snprintf(what, sizeof what,
             "atan2 within 2 ulp of libm over %ld arguments (worst %.0f ulp at (%.17g, %.17g))",
             w.n, w.ulp, w.at0, w.at1);
    CHECK(w.ulp <= 2.0, what);
    CHECK_ABS(w.abs_rad, 0.0, 4.5e-16, "atan2's largest absolute error against libm, rad");

    /* the edges, exactly as C's atan2 (C11 F.10.1.4) */
    static const double e[][2] = {{0.0, 0.0},    {-0.0, 0.0},   {0.0, -0.0}, {-0.0, -0.0},
                                  {1.0, 0.0},    {-1.0, 0.0},   {1.0, -0.0}, {-1.0, -0.0},
                                  {0.0, 1.0},    {-0.0, 1.0},   {0.0, -1.0}, {-0.0, -1.0},
                                  {1.0, 1.0},    {1.0, -1.0},   {-1.0, 1.0}, {-1.0, -1.0},
                                  {3.0, 1e-300}, {1e-300, -3.0}};
    int bad = 0;
    for (size_t i = 0; i < sizeof e / sizeof e[0]; i++) {
        const double got = shoal_atan2(e[i][0], e[i][1]), want = atan2(e[i][0], e[i][1]);
        const int ok = ulps_between(got, want) <= 1.0 && signbit(got) == signbit(want);
        if (!ok) printf("  atan2(%g, %g) = %.17g, libm %.17g\n", e[i][0], e[i][1], got, want);
        bad += !ok;
    }
    CHECK(bad == 0, "atan2 at the zeros, axes and diagonals: libm's value and sign");
    CHECK(isnan(shoal_atan2(NAN, 1.0)) && isnan(shoal_atan2(1.0, NAN)), "atan2: NaN in, NaN out");
}

static void check_asin(void) {
    worst w = {0};
    for (long i = 0; i <= 2000000; i++) {
        const double s = -1.0 + 2.0 * (double)i / 2000000.0;
        note(&w, shoal_asin(s), asin(s), s, 0);
    }
    for (int k = 0; k < 200000; k++) { /* 1 − 10^−e, e up to 16: toward |s| = 1 */
        const double s = 1.0 - pow(10.0, -16.0 * k / 200000.0);
        note(&w, shoal_asin(s), asin(s), s, 0);
        note(&w, shoal_asin(-s), asin(-s), -s, 0);
    }
    for (double s = 0.5; s > DBL_MIN; s *= 0.29) { /* tiny: asin(s) = s to the last bit */
        note(&w, shoal_asin(s), asin(s), s, 0);
        note(&w, shoal_asin(-s), asin(-s), -s, 0);
    }
    char what[200];
    snprintf(what, sizeof what,
             "asin within 1 ulp of libm over %ld arguments (worst %.0f ulp at %.17g)", w.n, w.ulp,
             w.at0);
    CHECK(w.ulp <= 1.0, what);
    CHECK_ABS(w.abs_rad, 0.0, 4.5e-16, "asin's largest absolute error against libm, rad");
    CHECK(shoal_asin(1.0) == asin(1.0) && shoal_asin(-1.0) == asin(-1.0), "asin(±1) = ±π/2");
    CHECK(shoal_asin(0.0) == 0.0 && !signbit(shoal_asin(0.0)) && signbit(shoal_asin(-0.0)),
          "asin(±0) = ±0");
    CHECK(shoal_asin(1e-200) == 1e-200, "asin of a tiny argument is the argument");
}

/* fl.c's sθ, cθ, sφ, cφ against libm's of shoal_quat_pitch and shoal_quat_to_euler's angles, and
 * the pitch and yaw against libm's asin and atan2 of the same expressions. */
static void check_fl_trig(const shoal_vehicle *v) {
    double worst = 0.0, worst_ang = 0.0;
    for (int k = 0; k < 200000; k++) {
        double x[SHOAL_NSTATE] = {0};
        const double e[3] = {uni(-SHOAL_PI, SHOAL_PI), uni(-1.5690, 1.5690),
                             uni(-SHOAL_PI, SHOAL_PI)};
        shoal_euler_to_quat(e, x + 3);
        x[7] = 1.0;
        const shoal_actuators act = {0.0, 0.0, 10.0};
        shoal_ctrl_fl_eval ev;
        shoal_ctrl_fl_prepare(v, x, &act, NULL, &ev);
        double eul[3];
        shoal_quat_to_euler(x + 3, eul);
        const double d[4] = {ev.sin_th - sin(eul[1]), ev.cos_th - cos(eul[1]),
                             ev.sin_ph - sin(eul[0]), ev.cos_ph - cos(eul[0])};
        for (int i = 0; i < 4; i++)
            if (fabs(d[i]) > worst) worst = fabs(d[i]);
        const double *q = x + 3;
        double s = 2.0 * (q[0] * q[2] - q[1] * q[3]);
        s = s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s);
        const double lib[3] = {atan2(2.0 * (q[0] * q[1] + q[2] * q[3]),
                                     1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2])),
                               asin(s),
                               atan2(2.0 * (q[0] * q[3] + q[1] * q[2]),
                                     1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]))};
        for (int i = 0; i < 3; i++)
            if (fabs(eul[i] - lib[i]) > worst_ang) worst_ang = fabs(eul[i] - lib[i]);
    }
    CHECK_ABS(worst, 0.0, 2e-15, "FL's sin/cos of pitch and roll from R(q) against libm's");
    CHECK_ABS(worst_ang, 0.0, 4.5e-16, "shoal_quat_to_euler against libm's atan2/asin, rad");
}

int main(void) {
    check_atan2();
    check_asin();
    shoal_vehicle v; /* the angles do not depend on the model: REMUS by hand */
    ctrl_remus(&v);
    check_fl_trig(&v);
    return shoal_test_finish("control_test_arc");
}
