/* shoal_arc.h — atan2 and asin in plain arithmetic: selects, + − × ÷ and one square root, no
 * libm call and no branch, so a loop over lanes vectorises and every instruction set gives the
 * same bits as the scalar code (the build has -ffp-contract=off: no fused multiply-add).
 * The control laws' Euler angles (dynamics.c's shoal_quat_*), the feedback-linearisation's roll
 * and line-of-sight guidance use these, in the fleet and in the single-vehicle reference alike.
 *
 * atan2(y, x): with t = min(|x|, |y|) / max(|x|, |y|) ∈ [0, 1] the result is
 *   k π/4 + s atan(u),  u = t (t ≤ tan(π/8)) or u = (mn − mx)/(mn + mx) = tan(atan t − π/4),
 * k ∈ {0 … 4} and s = ±1 from the octant (|y| > |x| reflects about π/4, x < 0 about π/2), then
 * the sign of y. |u| ≤ tan(π/8) = 0.4142, where atan(u) = u + u z P(z)/Q(z), z = u², is
 * Moshier's Cephes rational of degree 4/5 (peak relative error 2.6e-18 on [0, 0.66]).
 * k π/4 is taken in two parts (the double nearest and the rest), so the sum rounds once.
 * Measured against glibc over dense sweeps (tests/control/test_arc.c): atan2 within 2 ulp of
 * glibc's result and asin within 1 ulp; absolute difference at most 2.3e-16 rad measured, held
 * to 4.5e-16 rad (1 ulp of π) by the test.
 * Edge cases as C's atan2: atan2(±0, +0) = ±0, atan2(±0, −0) = ±π, atan2(±y, 0) = ±π/2; NaN in,
 * NaN out. Infinite arguments are outside the domain (a finite state never gives them).
 *
 * asin(s), |s| ≤ 1: for |s| ≤ 0.625, s + s³ P(s²)/Q(s²), Cephes' rational of degree 5/5
 * (Moshier); beyond, atan2(s, √((1 − s)(1 + s))), √(1 − s²) formed so that it keeps its
 * relative accuracy near |s| = 1 (1 − s is exact there). asin(±1) = ±π/2, asin(±0) = ±0. The
 * same bounds (tests/control/test_arc.c). */
#ifndef SHOAL_ARC_H
#define SHOAL_ARC_H

#include <math.h>

#include "shoal_math.h" /* SHOAL_ALWAYS_INLINE */

/* π/4 as the nearest double and the rest (π/4 − PIO4_HI, to double precision). */
#define SHOAL_ARC_PIO4_HI 7.85398163397448278999e-01
#define SHOAL_ARC_PIO4_LO 3.06161699786838301793e-17
/* tan(π/8) = √2 − 1. k × PIO4_HI is exact for k = 0 … 4 (PIO4_HI's significand ends in two
 * zero bits, so 3 × it fits in 53). */
#define SHOAL_ARC_TAN_PI8 0.41421356237309504880

static SHOAL_ALWAYS_INLINE double shoal_atan2(double y, double x) {
    const double ax = fabs(x), ay = fabs(y);
    const int swap = ay > ax;
    const double mx = swap ? ay : ax, mn = swap ? ax : ay;
    /* u = t = mn/mx, or above tan(π/8) (mn − mx)/(mn + mx); both zero: u = 0 (0 / 1). One
     * division whatever the branch, so a vectorised loop need not divide twice. */
    const int big = mn > SHOAL_ARC_TAN_PI8 * mx;
    const double num = big ? mn - mx : mn, den = big ? mn + mx : (mx == 0.0 ? 1.0 : mx);
    const double u = num / den;
    const double z = u * u;
    const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
                       7.500855792314704667340e1) *
                          z -
                      1.228866684490136173410e2) *
                         z -
                     6.485021904942025371773e1;
    const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
                       4.328810604912902668951e2) *
                          z +
                      4.853903996359136964868e2) *
                         z +
                     1.945506571482613964425e2;
    const double r = u + u * z * (p / q); /* atan(u) */
    /* octant: k π/4 + s r, k and s small whole doubles (exact), selected without branches;
     * x's sign by copysign, so x = −0 counts as negative (C's atan2(±0, −0) = ±π) */
    double k = big ? 1.0 : 0.0, s = 1.0;
    k = swap ? 2.0 - k : k;
    s = swap ? -s : s;
    const int neg = copysign(1.0, x) < 0.0;
    k = neg ? 4.0 - k : k;
    s = neg ? -s : s;
    const double hi = k * SHOAL_ARC_PIO4_HI;
    const double lo = k * SHOAL_ARC_PIO4_LO;
    const double a = hi + (s * r + lo);
    return copysign(a, y);
}

static SHOAL_ALWAYS_INLINE double shoal_asin(double s) {
    /* |s| ≤ 0.625: s + s³ P(s²)/Q(s²) directly (one division, no square root: the attitudes
     * a vehicle flies); beyond, atan2 of s and √(1 − s²). */
    const double z = s * s;
    const double p = ((((4.253011369004428248960e-3 * z - 6.019598008014123785661e-1) * z +
                        5.444622390564711410273e0) *
                           z -
                       1.626247967210700244449e1) *
                          z +
                      1.956261983317594739197e1) *
                         z -
                     8.198089802484824371615e0;
    const double q = ((((z - 1.474091372988853791896e1) * z + 7.049610280856842141659e1) * z -
                       1.471791292232726029859e2) *
                          z +
                      1.395105614657485689735e2) *
                         z -
                     4.918853881490881290097e1;
    const double small = s + s * z * (p / q);
    const double large = shoal_atan2(s, sqrt((1.0 - s) * (1.0 + s)));
    return fabs(s) <= 0.625 ? small : large;
}

/* θ = asin(2(wy − xz)) (clamped to ±1) and ψ = atan2(2(wz + xy), 1 − 2(y² + z²)) of the
 * quaternion (w, x, y, z): shoal_quat_pitch and shoal_quat_yaw (dynamics.c) are these. */
static SHOAL_ALWAYS_INLINE double shoal_arc_pitch(double w, double x, double y, double z) {
    double s = 2.0 * (w * y - x * z);
    s = s > 1.0 ? 1.0 : s;
    s = s < -1.0 ? -1.0 : s;
    return shoal_asin(s);
}

static SHOAL_ALWAYS_INLINE double shoal_arc_yaw(double w, double x, double y, double z) {
    return shoal_atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

#endif
