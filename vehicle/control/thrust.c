/* thrust.c — thrust demand → propeller rate (MODEL.md §8).
 *
 * The speed loops command a thrust T (N). The propeller gives T(u, n) = Σ ρD⁴K_T(J)n|n| with
 * J = (1 − w_t)u/(nD), or the rated form X_prop (n/n_r)|n/n_r|; whichever the vehicle has, the
 * rate is found by inverting shoal_propeller_force itself, so the thrust the controller asked
 * for is the thrust the dynamics applies. At u > 0, T(u, n) may dip below zero at small n (K_T < 0
 * at large J, the windmilling range) but crosses any positive level once, on its rising branch;
 * bisection keeps T(lo) < T ≤ T(hi), so it lands on that crossing, to 2⁻⁶⁰ n_max. It neither
 * allocates nor fails, which a control step needs.
 */
#include <math.h>

#include "shoal_ctrl.h"

/* n_max when a propeller gives no max rpm: 6000 rpm, far above any small AUV's motor. */
#define SHOAL_CTRL_NMAX_DEFAULT_RPS 100.0
#define SHOAL_CTRL_BISECT_STEPS 60

static double total_thrust(const shoal_vehicle *v, double u, double n) {
    double T = 0.0;
    for (int i = 0; i < v->nprop && i < 2; i++) {
        double t = 0.0, q = 0.0;
        shoal_propeller_force(&v->prop[i], v->rho_kg_m3, u, n, &t, &q);
        T += t;
    }
    return T;
}

int shoal_ctrl_thrust_to_rate(const shoal_vehicle *v, double u_m_s, double T_N, double *n_rps) {
    if (v->nprop <= 0) {
        *n_rps = 0.0;
        return -1;
    }
    double n_max = HUGE_VAL;
    for (int i = 0; i < v->nprop && i < 2; i++) {
        double m = v->prop[i].max_rpm > 0.0 ? v->prop[i].max_rpm / 60.0
                                            : SHOAL_CTRL_NMAX_DEFAULT_RPS;
        if (m < n_max) n_max = m;
    }
    double t_lo = total_thrust(v, u_m_s, 0.0), t_hi = total_thrust(v, u_m_s, n_max);
    if (!(T_N > t_lo)) {
        *n_rps = 0.0;
        return T_N < t_lo ? 1 : 0;
    }
    if (!(T_N < t_hi)) {
        *n_rps = n_max;
        return T_N > t_hi ? 1 : 0;
    }
    double lo = 0.0, hi = n_max;
    for (int k = 0; k < SHOAL_CTRL_BISECT_STEPS; k++) {
        double mid = 0.5 * (lo + hi);
        if (total_thrust(v, u_m_s, mid) < T_N)
            lo = mid;
        else
            hi = mid;
    }
    *n_rps = 0.5 * (lo + hi);
    return 0;
}
