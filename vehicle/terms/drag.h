/* drag.h — quadratic drag: axial (5.22–5.25), crossflow (5.26, with the absolute-value strip
 * forms and the k_cf calibration already in the coefficients) and roll (5.27, 5.28);
  * vehicle/MODEL.md §5.
 *
 *   X = X_u|u| u|u|
 *   Y = Y_v|v| v|v| + Y_r|r| r|r|        Z = Z_w|w| w|w| + Z_q|q| q|q|
 *   K = K_p|p| p|p|
 *   M = M_w|w| w|w| + M_q|q| q|q|        N = N_v|v| v|v| + N_r|r| r|r|
 *
 * ν is the velocity relative to the water, ν_r = ν − ν_c (vehicle/MODEL.md §9).
 */
#ifndef SHOAL_TERM_DRAG_H
#define SHOAL_TERM_DRAG_H

#include <math.h>

/* Coefficients SI as in shoal_coeffs; nu_r = [u v w p q r] relative to the water. */
static inline void shoal_term_drag(double Xuu, double Yvv, double Yrr, double Zww, double Zqq,
                                   double Kpp, double Mww, double Mqq, double Nvv, double Nrr,
                                   const double nu_r[6], double tau[6]) {
    const double u = nu_r[0], v = nu_r[1], w = nu_r[2], p = nu_r[3], q = nu_r[4], r = nu_r[5];
    const double uu = u * fabs(u), vv = v * fabs(v), ww = w * fabs(w);
    const double pp = p * fabs(p), qq = q * fabs(q), rr = r * fabs(r);
    tau[0] = Xuu * uu;
    tau[1] = Yvv * vv + Yrr * rr;
    tau[2] = Zww * ww + Zqq * qq;
    tau[3] = Kpp * pp;
    tau[4] = Mww * ww + Mqq * qq;
    tau[5] = Nvv * vv + Nrr * rr;
}

#endif
