/* thrust.c — thrust demand → propeller rate (vehicle/MODEL.md §8).
 *
 * The speed loops command a thrust T (N). The propeller gives T(u, n) = Σ ρD⁴K_T(J)n|n| with
 * J = (1 − w_t)u/(nD), or the rated form X_prop (n/n_r)|n/n_r|; whichever the vehicle has, the
 * rate is found by inverting shoal_propeller_force itself, so the thrust the controller asked
 * for is the thrust the dynamics applies. At u > 0, T(u, n) may dip below zero at small n (K_T < 0
 * at large J, the windmilling range) but crosses any positive level once, on its rising branch.
 * The root is kept in a bracket T(lo) < T ≤ T(hi) (from [0, n_max]) and found by Newton's method
 * on the analytic slope dT/dn, falling back to halving whenever a Newton step would leave the
 * bracket or the slope is not positive (the safeguarded Newton of Press et al., Numerical
 * Recipes §9.4, "rtsafe"), started at the root of the curve's quadratic part, which is the root
 * itself for the rated form and a K_T of degree ≤ 2. It takes 1–3 propeller evaluations there
 * (and a few more for higher-degree curves) where 60 halvings took 62, to within a few ulps. It
  * neither allocates nor fails, which a control step needs.
 */
#include <float.h>
#include <math.h>

#include "../terms/thrust.h"
#include "shoal_ctrl.h"
#include "thrust_lanes.h" /* SHOAL_CTRL_ROOT_STEPS, shoal_ctrl_rate_max, the lanes' body */

/* The propellers' thrust: shoal_propeller_force's own term (terms/thrust.h), inlined here so
 * the torque it also computes, unused, is dropped by the compiler: the same bits, without a
 * call and the K_Q polynomial per evaluation. */
static double total_thrust(const shoal_vehicle *v, double u, double n) {
    double T = 0.0;
    for (int i = 0; i < v->nprop && i < 2; i++) {
        double t = 0.0, q = 0.0;
        shoal_term_propeller(&v->prop[i], v->rho_kg_m3, u, n, &t, &q);
        T += t;
    }
    return T;
}

/* total_thrust and dT/dn at one (u, n) together, the thrust the same bits as total_thrust (the
 * same expressions: J, the Horner sequence of K_T, D⁴, the sum from 0 in propeller order), with
 * J and K_T(J) formed once for both: a Newton step needs both.
 * dT/dn at n > 0, N·s: rated 2 X_prop n / n_r²; open water, from T = ρD⁴ K_T(J) n² with
 * dJ/dn = −J/n, dT/dn = ρD⁴ n (2 K_T(J) − J K_T'(J)). Only the step direction: the root is the
 * one of total_thrust. The slope is only read at n > 0 (inside the bracket). */
static inline void thrust_and_slope(const shoal_vehicle *v, double u, double n, double *T_,
                                    double *d_) {
    double T = 0.0, d = 0.0;
    for (int i = 0; i < v->nprop && i < 2; i++) {
        const shoal_propeller *p = &v->prop[i];
        if (p->rated) {
            double t = 0.0, q = 0.0;
            shoal_term_propeller(p, v->rho_kg_m3, u, n, &t, &q);
            T += t;
            const double nr = p->rated_rpm / 60.0;
            if (nr > 0.0) d += 2.0 * p->x_prop_N * n / (nr * nr);
            continue;
        }
        /* terms/thrust.h's open-water branch and the slope, on one J */
        const double D = p->diameter_m, D4 = D * D * D * D;
        const double J = (1.0 - p->wake_fraction) * u / (n * D);
        double kt = 0.0, dkt = 0.0;
        for (int k = p->nkt - 1; k >= 0; k--) {
            dkt = dkt * J + kt;
            kt = kt * J + p->kt[k];
        }
        const double nn = n * fabs(n);
        T += n == 0.0 ? 0.0 : v->rho_kg_m3 * D4 * kt * nn;
        d += v->rho_kg_m3 * D4 * n * (2.0 * kt - J * dkt);
    }
    *T_ = T;
    *d_ = d;
}

/* The root of the thrust curve's quadratic part, as a start. For n > 0, K_T(J) n² with
 * J = c/n, c = (1 − w_t)u/D, is Σ_k kt[k] c^k n^(2−k): for K_T of degree ≤ 2 (the usual
 * open-water fit) and for the rated form, A n² + B n + C = T exactly, so Newton starts on the
 * root; higher terms are left out of the start only. NaN when the quadratic has no positive
 * root (the caller then starts mid-bracket). */
static void guess_coeffs(const shoal_vehicle *v, double u, double T, double *A_, double *B_,
                         double *C_) {
    double A = 0.0, B = 0.0, C = 0.0;
    for (int i = 0; i < v->nprop && i < 2; i++) {
        const shoal_propeller *p = &v->prop[i];
        if (p->rated) {
            const double nr = p->rated_rpm / 60.0;
            if (nr > 0.0) A += p->x_prop_N / (nr * nr);
            continue;
        }
        const double D = p->diameter_m, k = v->rho_kg_m3 * D * D * D * D;
        const double c = (1.0 - p->wake_fraction) * u / D;
        if (p->nkt > 0) A += k * p->kt[0];
        if (p->nkt > 1) B += k * p->kt[1] * c;
        if (p->nkt > 2) C += k * p->kt[2] * c * c;
    }
    C -= T;
    *A_ = A, *B_ = B, *C_ = C;
}

static double guess_root(double A, double B, double C) {
    const double disc = B * B - 4.0 * A * C;
    if (!(A > 0.0) || !(disc >= 0.0)) return NAN;
    /* The larger root, without cancellation: q = −(B + sign(B)√disc)/2, roots q/A and C/q. */
    const double q = -0.5 * (B + copysign(sqrt(disc), B));
    const double r1 = q / A, r2 = q != 0.0 ? C / q : -HUGE_VAL;
    return r1 > r2 ? r1 : r2;
}

static double quadratic_guess(const shoal_vehicle *v, double u, double T) {
    double A, B, C;
    guess_coeffs(v, u, T, &A, &B, &C);
    return guess_root(A, B, C);
}

/* One inversion in progress: the bracket lo < n < hi and the demand. */
typedef struct root_state {
    double lo, hi, n;
} root_state;

/* The checks and the start: returns the result (−1, 0, 1) with *n_rps set when no iteration is
 * needed, else 2 with the iteration's start in *r. */
static int root_start(const shoal_vehicle *v, double u_m_s, double T_N, double *n_rps,
                      root_state *r) {
    if (v->nprop <= 0) {
        *n_rps = 0.0;
        return -1;
    }
    const double n_max = shoal_ctrl_rate_max(v);
    /* T(u, 0) is ±0 for either form (terms/thrust.h: n = 0 gives 0 in the open-water form, and
     * s = 0 in the rated one), whatever u: no evaluation needed. */
    const double t_lo = 0.0, t_hi = total_thrust(v, u_m_s, n_max);
    if (!(T_N > t_lo)) {
        *n_rps = 0.0;
        return T_N < t_lo ? 1 : 0;
    }
    if (!(T_N < t_hi)) {
        *n_rps = n_max;
        return T_N > t_hi ? 1 : 0;
    }
    r->lo = 0.0;
    r->hi = n_max;
    double n = quadratic_guess(v, u_m_s, T_N);
    if (!(n > r->lo && n < r->hi)) n = 0.5 * (r->lo + r->hi);
    r->n = n;
    return 2;
}

/* One safeguarded Newton step; 1 when r->n is the root. */
static int root_step(const shoal_vehicle *v, double u_m_s, double T_N, root_state *r) {
    const double n = r->n;
    double t, d;
    thrust_and_slope(v, u_m_s, n, &t, &d);
    const double f = t - T_N;
    if (f == 0.0) return 1;
    if (f < 0.0)
        r->lo = n;
    else
        r->hi = n;
    /* Converged: the Newton step is within a few ulps of n (the thrust's own rounding). */
    if (d > 0.0 && fabs(f) <= 4.0 * DBL_EPSILON * n * d) return 1;
    double next = n - f / d;
    if (!(d > 0.0) || !(next > r->lo && next < r->hi)) next = 0.5 * (r->lo + r->hi);
    r->n = next;
    return next == r->lo || next == r->hi; /* the bracket is down to adjacent doubles */
}

int shoal_ctrl_thrust_to_rate(const shoal_vehicle *v, double u_m_s, double T_N, double *n_rps) {
    root_state r;
    const int ret = root_start(v, u_m_s, T_N, n_rps, &r);
    if (ret != 2) return ret;
    for (int k = 0; k < SHOAL_CTRL_ROOT_STEPS; k++)
        if (root_step(v, u_m_s, T_N, &r)) break;
    *n_rps = r.n;
    return 0;
}

/* The lanes' version runs root_start and root_step in phases, each a loop over the vehicles with
 * independent iterations (the thrust at n_max; the checks; the guess's coefficients; its square
 * root and division; per Newton step the thrust, then the slope, then the update), so that the
 * processor overlaps the vehicles' long-latency divisions and square roots. Each vehicle's
 * operations, their order and their tests are root_start's and root_step's. */
void shoal_ctrl_thrust_to_rate_lanes(shoal_ctrl_thrust_job *job, size_t count) {
    root_state r[SHOAL_CTRL_LANES_MAX];
    double a[SHOAL_CTRL_LANES_MAX], b[SHOAL_CTRL_LANES_MAX], c[SHOAL_CTRL_LANES_MAX];
    unsigned char live[SHOAL_CTRL_LANES_MAX], iter[SHOAL_CTRL_LANES_MAX];
    if (count > SHOAL_CTRL_LANES_MAX) count = SHOAL_CTRL_LANES_MAX;
    /* root_start: the rate limit and its thrust (a: n_max, b: t_hi) */
    for (size_t i = 0; i < count; i++) {
        const shoal_vehicle *v = job[i].v;
        live[i] = v->nprop > 0;
        iter[i] = 0;
        if (!live[i]) {
            job[i].n_rps = 0.0;
            job[i].ret = -1;
            continue;
        }
        a[i] = shoal_ctrl_rate_max(v);
        b[i] = total_thrust(v, job[i].u_r_m_s, a[i]);
    }
    for (size_t i = 0; i < count; i++) {
        if (!live[i]) continue;
        const double T_N = job[i].T_N, t_lo = 0.0, t_hi = b[i];
        live[i] = 0;
        if (!(T_N > t_lo)) {
            job[i].n_rps = 0.0;
            job[i].ret = T_N < t_lo ? 1 : 0;
        } else if (!(T_N < t_hi)) {
            job[i].n_rps = a[i];
            job[i].ret = T_N > t_hi ? 1 : 0;
        } else {
            r[i].lo = 0.0;
            r[i].hi = a[i];
            job[i].ret = 0;
            live[i] = 1;
        }
        iter[i] = live[i];
    }
    size_t nlive = 0;
    for (size_t i = 0; i < count; i++)
        if (live[i]) guess_coeffs(job[i].v, job[i].u_r_m_s, job[i].T_N, &a[i], &b[i], &c[i]);
    for (size_t i = 0; i < count; i++) {
        if (!live[i]) continue;
        double n = guess_root(a[i], b[i], c[i]);
        if (!(n > r[i].lo && n < r[i].hi)) n = 0.5 * (r[i].lo + r[i].hi);
        r[i].n = n;
        nlive++;
    }
    /* root_step k of every vehicle still iterating (at most SHOAL_CTRL_ROOT_STEPS, stopping at
     * the same tests), in three phases: a = f, b = d. */
    for (int k = 0; k < SHOAL_CTRL_ROOT_STEPS && nlive; k++) {
        for (size_t i = 0; i < count; i++)
            if (live[i]) {
                thrust_and_slope(job[i].v, job[i].u_r_m_s, r[i].n, &a[i], &b[i]);
                a[i] -= job[i].T_N;
            }
        for (size_t i = 0; i < count; i++) {
            if (!live[i]) continue;
            if (a[i] == 0.0) {
                live[i] = 0;
                nlive--;
                continue;
            }
            if (a[i] < 0.0)
                r[i].lo = r[i].n;
            else
                r[i].hi = r[i].n;
        }
        for (size_t i = 0; i < count; i++) {
            if (!live[i]) continue;
            const double f = a[i], d = b[i], n = r[i].n;
            if (d > 0.0 && fabs(f) <= 4.0 * DBL_EPSILON * n * d) {
                live[i] = 0;
                nlive--;
                continue;
            }
            double next = n - f / d;
            if (!(d > 0.0) || !(next > r[i].lo && next < r[i].hi)) next = 0.5 * (r[i].lo + r[i].hi);
            r[i].n = next;
            if (next == r[i].lo || next == r[i].hi) {
                live[i] = 0;
                nlive--;
            }
        }
    }
    for (size_t i = 0; i < count; i++)
        if (iter[i]) job[i].n_rps = r[i].n;
}

/* thrust_lanes.h's body, compiled for the baseline instruction set, SHOAL_CTRL_LANES_MAX lanes at
 * a time. */
void shoal_ctrl_thrust_to_rate_same(const shoal_vehicle *v, size_t count, const double *u_r_m_s,
                                    const double *T_N, double *n_rps, int *ret) {
    for (size_t j0 = 0; j0 < count; j0 += SHOAL_CTRL_LANES_MAX) {
        const size_t m = count - j0 < SHOAL_CTRL_LANES_MAX ? count - j0 : SHOAL_CTRL_LANES_MAX;
        shoal_ctrl_thrust_to_rate_same_body(v, m, u_r_m_s + j0, T_N + j0, n_rps + j0, ret + j0);
    }
}
