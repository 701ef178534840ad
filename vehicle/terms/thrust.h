/* thrust.h — propeller thrust and torque reaction (vehicle/MODEL.md §8, (5.61–5.65)).
 *
 * Open-water form, n in rev/s:
 *   T = ρ D⁴ K_T(J) n|n|,  Q = ρ D⁵ K_Q(J) n|n|,  J = V_a/(nD),  V_a = (1 − w_t) u_r,
 *   K_T(J) = Σ kt_i Jⁱ, K_Q(J) = Σ kq_i Jⁱ; the body feels X = T and the roll reaction
 *   K = −h·Q (h = +1 for a right-handed propeller). At n = 0 both are 0 (the limit of the
 *   J⁰, J¹ terms; a curve with J² or higher terms has no finite limit there).
 * Rated form (Prestero's): X = X_prop s, K = K_prop s, s = (n/n_r)|n/n_r|, n_r the rated rate.
 *   K_prop is the reaction on the body as printed (sign included); h is not applied again.
 * The disc sits on the hull axis at (x_t, 0, 0), so by the lever rule (vehicle/MODEL.md §0) the
  * thrust
 * has no pitch or yaw moment: τ = [T 0 0 K 0 0].
 */
#ifndef SHOAL_TERM_THRUST_H
#define SHOAL_TERM_THRUST_H

#include <math.h>

#include "../../modules/shoal_modules.h"

/* Thrust (N) and body roll reaction (N·m) of propeller p at relative surge u_r (m/s) and rate
 * n (rev/s) in water of density rho (kg/m³). */
static inline void shoal_term_propeller(const shoal_propeller *p, double rho, double u_r,
                                        double n_rps, double *thrust_N, double *torque_Nm) {
    if (p->rated) {
        const double nr = p->rated_rpm / 60.0; /* rev/s */
        const double x = nr > 0.0 ? n_rps / nr : 0.0;
        const double s = x * fabs(x);
        *thrust_N = p->x_prop_N * s;
        *torque_Nm = p->k_prop_Nm * s;
        return;
    }
    if (n_rps == 0.0) {
        *thrust_N = 0.0;
        *torque_Nm = 0.0;
        return;
    }
    const double D = p->diameter_m;
    const double J = (1.0 - p->wake_fraction) * u_r / (n_rps * D);
    double kt = 0.0, kq = 0.0;
    for (int i = p->nkt - 1; i >= 0; i--) kt = kt * J + p->kt[i]; /* Horner */
    for (int i = p->nkq - 1; i >= 0; i--) kq = kq * J + p->kq[i];
    const double nn = n_rps * fabs(n_rps);
    const double D4 = D * D * D * D;
    *thrust_N = rho * D4 * kt * nn;
    *torque_Nm = -(double)p->handedness * rho * D4 * D * kq * nn;
}

/* τ of one propeller from its thrust T (N) and roll reaction K (N·m). */
static inline void shoal_term_thrust(double thrust_N, double torque_Nm, double tau[6]) {
    tau[0] = thrust_N;
    tau[1] = 0.0;
    tau[2] = 0.0;
    tau[3] = torque_Nm;
    tau[4] = 0.0;
    tau[5] = 0.0;
}

#endif
