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
 * Measured against glibc over dense sweeps (tests/control/test_arc.c): at most 1 ulp of the
 * result, and at most 4.5e-16 rad absolute.
 * Edge cases as C's atan2: atan2(±0, +0) = ±0, atan2(±0, −0) = ±π, atan2(±y, 0) = ±π/2; NaN in,
 * NaN out. Infinite arguments are outside the domain (a finite state never gives them).
 *
 * asin(s), |s| ≤ 1: atan2(s, √((1 − s)(1 + s))), √(1 − s²) formed so that it keeps its relative
 * accuracy near |s| = 1 (1 − s is exact there); asin(±1) = ±π/2, asin(±0) = ±0. The same
 * bounds (tests/control/test_arc.c). */
#ifndef SHOAL_ARC_H
#define SHOAL_ARC_H

#include <math.h>

#ifndef SHOAL_ALWAYS_INLINE
#if defined(__GNUC__)
#define SHOAL_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define SHOAL_ALWAYS_INLINE inline
#endif
#endif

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
    /* both zero: t = 0 (mn / 1) */
    const double t = mn / (mx == 0.0 ? 1.0 : mx);
    const int big = t > SHOAL_ARC_TAN_PI8;
    const double u = big ? (mn - mx) / (mn + mx) : t;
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
    /* octant: k π/4 + s r */
    int k = big ? 1 : 0;
    double s = 1.0;
    if (swap) k = 2 - k, s = -s;
    if (signbit(x)) k = 4 - k, s = -s;
    const double hi = (double)k * SHOAL_ARC_PIO4_HI;
    const double lo = (double)k * SHOAL_ARC_PIO4_LO;
    const double a = hi + (s * r + lo);
    return copysign(a, y);
}

static SHOAL_ALWAYS_INLINE double shoal_asin(double s) {
    return shoal_atan2(s, sqrt((1.0 - s) * (1.0 + s)));
}

#endif
