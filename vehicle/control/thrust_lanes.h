/* thrust_lanes.h — thrust.c's thrust → propeller-rate inversion for many lanes of ONE vehicle,
 * written so that the compiler vectorises it over the lanes (vehicle/MODEL.md §8).
 *
 * shoal_ctrl_thrust_to_rate (thrust.c) finds, per demand, the rate n ∈ [0, n_max] with
 * T(u, n) = T_N by a safeguarded Newton iteration in a bracket lo < n < hi. With the vehicle fixed,
 * everything that branches on the configuration (the number of propellers, rated or open-water
 * form, the K_T polynomial's length) is the same for every lane, so here those loops are outside
 * and the loop over the lanes is inside, one straight loop per phase over arrays of
 * SHOAL_CTRL_LANES_MAX doubles:
 *   the thrust at n_max, per propeller      t_hi
 *   the checks and the start                T ≤ 0 → 0, T ≥ t_hi → n_max (ret 1 outside), else
 *                                           the quadratic part's root or mid-bracket
 *   per Newton step: the thrust and slope   per propeller, summed from 0 in propeller order
 *                    the update            f = 0 or converged: stop; the bracket; Newton or
 *                                           halving; adjacent doubles: stop
 * A lane that has stopped keeps its n (a select, not a branch) and the steps run while any lane
 * is live, at most SHOAL_CTRL_ROOT_STEPS. Each lane's expressions, their order and their tests
 * are thrust.c's (its own thrust_and_slope, guess_coeffs, guess_root, root_start, root_step), so
 * every lane's n and return value are shoal_ctrl_thrust_to_rate's bit for bit; the build has
 * -ffp-contract=off (no fused multiply-add), so every vector width gives the same bits. Lanes
 * that have stopped compute values nobody reads (possibly NaN or ∞): a caller that wants the
 * loops vectorised compiles with -fno-math-errno -fno-trapping-math (neither changes a value).
 *
 * Header-only, so that a caller can compile the body once per instruction set
 * (__attribute__((target("avx2"))) copies, as fleet/fleet_step.c does); thrust.c compiles the
 * baseline copy behind shoal_ctrl_thrust_to_rate_same (shoal_ctrl.h).
 */
#ifndef SHOAL_CTRL_THRUST_LANES_H
#define SHOAL_CTRL_THRUST_LANES_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "shoal_ctrl.h"
#include "shoal_math.h" /* SHOAL_ALWAYS_INLINE */

/* n_max when a propeller gives no max rpm: 6000 rpm, far above any small AUV's motor. */
#define SHOAL_CTRL_NMAX_DEFAULT_RPS 100.0
#define SHOAL_CTRL_ROOT_STEPS 80 /* bound; 60 halvings alone reach 2⁻⁶⁰ n_max */

/* The lanes' loops are independent (GCC: ivdep, as fleet/fleet_step.c; clang warns when a loop it
 * was told to vectorise does not, so it is left to its own analysis of the restrict pointers). */
#if defined(__GNUC__) && !defined(__clang__)
#define SHOAL_CTRL_LANES_SIMD _Pragma("GCC ivdep")
#else
#define SHOAL_CTRL_LANES_SIMD
#endif

/* n_max (rev/s): the smallest of the (first two) propellers' max_rpm/60. */
static inline double shoal_ctrl_rate_max(const shoal_vehicle *v) {
    double n_max = HUGE_VAL;
    for (int i = 0; i < v->nprop && i < 2; i++) {
        double m = v->prop[i].max_rpm > 0.0 ? v->prop[i].max_rpm / 60.0
                                            : SHOAL_CTRL_NMAX_DEFAULT_RPS;
        if (m < n_max) n_max = m;
    }
    return n_max;
}

/* One lane's open-water thrust and (slope != 0) dT/dn from a propeller with nkt coefficients
 * kt, w1 = 1 − w_t, D, rD4 = ρD⁴: thrust.c's thrust_and_slope per propeller (J, the Horner
 * sequence, t = n = 0 ? 0 : ρD⁴ K_T n|n|, dt = ρD⁴ n (2K_T − J K_T')); its thrust is
 * terms/thrust.h's shoal_term_propeller's. nkt is a constant at each use, so the Horner loop
 * unrolls and the loop over the lanes around it vectorises. */
static SHOAL_ALWAYS_INLINE void shoal_ctrl_tl_open(const double *kt, int nkt, double w1, double D,
                                                   double rD4, double u, double n, double *t,
                                                   double *dt, int slope) {
    const double J = w1 * u / (n * D);
    double k = 0.0, dk = 0.0;
    for (int i = nkt - 1; i >= 0; i--) {
        if (slope) dk = dk * J + k;
        k = k * J + kt[i];
    }
    const double nn = n * fabs(n);
    *t = n == 0.0 ? 0.0 : rD4 * k * nn;
    if (slope) *dt = rD4 * n * (2.0 * k - J * dk);
}

/* Propeller p's thrust (and slope) at n[j·ns] (ns = 0: one rate for every lane), j < count,
 * added to T[j] (and d[j]) as thrust.c's sums do, T += t; first: the sum's first term, T = 0 + t
 * (and d = 0 + dt). slope, first and ns are constants at each use. */
static SHOAL_ALWAYS_INLINE void shoal_ctrl_tl_prop(const shoal_propeller *p, double rho,
                                                   size_t count, const double *restrict u,
                                                   const double *restrict n, size_t ns,
                                                   double *restrict T, double *restrict d,
                                                   int slope, int first) {
    if (p->rated) {
        /* shoal_term_propeller's rated form: x = n/n_r (0 if n_r ≤ 0), T = X_prop x|x|; the
         * slope 2 X_prop n / n_r² when n_r > 0 (else the slope's sum is left as it is) */
        const double nr = p->rated_rpm / 60.0, X = p->x_prop_N;
        if (nr > 0.0) {
            const double X2 = 2.0 * X, nr2 = nr * nr;
            SHOAL_CTRL_LANES_SIMD
            for (size_t j = 0; j < count; j++) {
                const double x = n[j * ns] / nr, t = X * (x * fabs(x));
                T[j] = (first ? 0.0 : T[j]) + t;
                if (slope) d[j] = (first ? 0.0 : d[j]) + X2 * n[j * ns] / nr2;
            }
        } else {
            const double x = 0.0, t = X * (x * fabs(x));
            SHOAL_CTRL_LANES_SIMD
            for (size_t j = 0; j < count; j++) {
                T[j] = (first ? 0.0 : T[j]) + t;
                if (slope && first) d[j] = 0.0;
            }
        }
        return;
    }
    const double D = p->diameter_m, D4 = D * D * D * D, rD4 = rho * D4;
    const double w1 = 1.0 - p->wake_fraction;
    double kt[SHOAL_POLY_MAX];
    for (int i = 0; i < SHOAL_POLY_MAX; i++) kt[i] = p->kt[i];
#define SHOAL_CTRL_TL_LOOP(K)                                                   \
    SHOAL_CTRL_LANES_SIMD                                                       \
    for (size_t j = 0; j < count; j++) {                                        \
        double t, dt = 0.0;                                                     \
        shoal_ctrl_tl_open(kt, K, w1, D, rD4, u[j], n[j * ns], &t, &dt, slope); \
        T[j] = (first ? 0.0 : T[j]) + t;                                        \
        if (slope) d[j] = (first ? 0.0 : d[j]) + dt;                            \
    }
#define SHOAL_CTRL_TL_CASE(K) \
    case K: {                 \
        SHOAL_CTRL_TL_LOOP(K) \
        break;                \
    }
    switch (p->nkt) {
        SHOAL_CTRL_TL_CASE(0)
        SHOAL_CTRL_TL_CASE(1)
        SHOAL_CTRL_TL_CASE(2)
        SHOAL_CTRL_TL_CASE(3)
        SHOAL_CTRL_TL_CASE(4)
        SHOAL_CTRL_TL_CASE(5)
        SHOAL_CTRL_TL_CASE(6)
        SHOAL_CTRL_TL_CASE(7)
        SHOAL_CTRL_TL_CASE(8)
    default: { /* (SHOAL_POLY_MAX > 8) the same sums, the Horner loop of run-time length */
        const int nkt = p->nkt < SHOAL_POLY_MAX ? p->nkt : SHOAL_POLY_MAX;
        SHOAL_CTRL_TL_LOOP(nkt)
    }
    }
#undef SHOAL_CTRL_TL_CASE
#undef SHOAL_CTRL_TL_LOOP
}

/* The thrust (and slope) of the vehicle's first two propellers summed from 0 in propeller order
 * (thrust.c's total_thrust and thrust_and_slope). */
static SHOAL_ALWAYS_INLINE void shoal_ctrl_tl_total(const shoal_vehicle *v, int np, size_t count,
                                                    const double *restrict u,
                                                    const double *restrict n, size_t ns,
                                                    double *restrict T, double *restrict d,
                                                    int slope) {
    shoal_ctrl_tl_prop(&v->prop[0], v->rho_kg_m3, count, u, n, ns, T, d, slope, 1);
    if (np > 1) shoal_ctrl_tl_prop(&v->prop[1], v->rho_kg_m3, count, u, n, ns, T, d, slope, 0);
}

/* root_step's update of every lane from f = t − T and d: the bracket, the stop (f = 0 or
 * converged), the Newton step or halving, the stop on adjacent doubles; a lane's n is kept once
 * it has stopped (live[j] = 0). first: the bracket is the start's [0, n_max] (lo, hi are only
 * written). Returns whether any lane is still live. */
static SHOAL_ALWAYS_INLINE int64_t shoal_ctrl_tl_update(size_t count, const double *restrict T_N,
                                                        const double *restrict t,
                                                        const double *restrict d,
                                                        double *restrict n, double *restrict lo,
                                                        double *restrict hi, int64_t *restrict live,
                                                        int first, double n_max) {
    int64_t any = 0;
    SHOAL_CTRL_LANES_SIMD
    for (size_t j = 0; j < count; j++) {
        const double nj = n[j], f = t[j] - T_N[j], dj = d[j];
        const double l0 = first ? 0.0 : lo[j], h0 = first ? n_max : hi[j];
        const double l = f < 0.0 ? nj : l0, h = f < 0.0 ? h0 : nj;
        /* converged: the Newton step is within a few ulps of n (the thrust's own rounding) */
        const int64_t up = dj > 0.0;
        const int64_t stop = (f == 0.0) | (up & (fabs(f) <= 4.0 * DBL_EPSILON * nj * dj));
        const double newton = nj - f / dj;
        const int64_t inside = (newton > l) & (newton < h);
        const double next = up & inside ? newton : 0.5 * (l + h);
        const int64_t go = live[j] & (stop ^ 1);
        n[j] = go ? next : nj;
        lo[j] = l;
        hi[j] = h;
        live[j] = go & (((next == l) | (next == h)) ^ 1);
        any |= live[j];
    }
    return any;
}

/* ret[j] = shoal_ctrl_thrust_to_rate(v, u_r_m_s[j], T_N[j], &n_rps[j]) for j < count, bit for bit
 * (count ≤ SHOAL_CTRL_LANES_MAX; more are not touched). n_rps holds the iteration's rates. */
static SHOAL_ALWAYS_INLINE void
shoal_ctrl_thrust_to_rate_same_body(const shoal_vehicle *v, size_t count,
                                    const double *restrict u_r_m_s, const double *restrict T_N,
                                    double *restrict n_rps, int *restrict ret) {
    enum { L = SHOAL_CTRL_LANES_MAX };
    if (count > L) count = L;
    if (v->nprop <= 0) {
        for (size_t j = 0; j < count; j++) {
            n_rps[j] = 0.0;
            ret[j] = -1;
        }
        return;
    }
    const int np = v->nprop < 2 ? v->nprop : 2;
    const double rho = v->rho_kg_m3, n_max = shoal_ctrl_rate_max(v);
    double *restrict n = n_rps;
    double lo[L], hi[L], t[L], d[L], B[L], C[L];
    int64_t live[L];

    /* root_start: t_hi = total_thrust(v, u, n_max) in t */
    shoal_ctrl_tl_total(v, np, count, u_r_m_s, &n_max, 0, t, d, 0);

    /* guess_coeffs: A is the same for every lane; B and C, sums from 0 in propeller order, of
     * c = (1 − w_t)u/D's terms (nb, nc: how many propellers have added to B[j], C[j] so far) */
    double A = 0.0;
    int nb = 0, nc = 0;
    for (int i = 0; i < np; i++) {
        const shoal_propeller *p = &v->prop[i];
        if (p->rated) {
            const double nr = p->rated_rpm / 60.0;
            if (nr > 0.0) A += p->x_prop_N / (nr * nr);
            continue;
        }
        const double D = p->diameter_m, k = rho * D * D * D * D, w1 = 1.0 - p->wake_fraction;
        if (p->nkt > 0) A += k * p->kt[0];
        if (p->nkt > 1) {
            const double k1 = k * p->kt[1], k2 = p->nkt > 2 ? k * p->kt[2] : 0.0;
            const int b0 = nb == 0, c0 = nc == 0, has_c = p->nkt > 2;
            SHOAL_CTRL_LANES_SIMD
            for (size_t j = 0; j < count; j++) {
                const double c = w1 * u_r_m_s[j] / D;
                B[j] = (b0 ? 0.0 : B[j]) + k1 * c;
                if (has_c) C[j] = (c0 ? 0.0 : C[j]) + k2 * c * c;
            }
            nb++;
            nc += has_c;
        }
    }
    static const double zero[L] = {0};
    const double *restrict Bs = nb ? B : zero, *restrict Cs = nc ? C : zero;

    /* the checks, the quadratic part's root (guess_root: the larger root without cancellation,
     * NaN when A ≤ 0 or the discriminant is negative) and the mid-bracket fallback */
    int64_t any = 0;
    SHOAL_CTRL_LANES_SIMD
    for (size_t j = 0; j < count; j++) {
        const double T = T_N[j], t_hi = t[j];
        const int64_t low = !(T > 0.0), high = !(T < t_hi);
        const double Cj = Cs[j] - T, Bj = Bs[j];
        const double disc = Bj * Bj - 4.0 * A * Cj;
        const double q = -0.5 * (Bj + copysign(sqrt(disc), Bj));
        const double r1 = q / A, r2 = q != 0.0 ? Cj / q : -HUGE_VAL;
        double g = r1 > r2 ? r1 : r2;
        if (!(A > 0.0) || !(disc >= 0.0)) g = NAN;
        if (!(g > 0.0 && g < n_max)) g = 0.5 * (0.0 + n_max);
        ret[j] = low ? (T < 0.0 ? 1 : 0) : high ? (T > t_hi ? 1 : 0) : 0;
        n[j] = low ? 0.0 : high ? n_max : g;
        live[j] = (low | high) ^ 1;
        any |= live[j];
    }

    /* root_step on every lane while any is live: t, d at n; then the update (the first step's
     * on the bracket [0, n_max] every lane starts from) */
    for (int k = 0; k < SHOAL_CTRL_ROOT_STEPS && any; k++) {
        shoal_ctrl_tl_total(v, np, count, u_r_m_s, n, 1, t, d, 1);
        if (k == 0)
            any = shoal_ctrl_tl_update(count, T_N, t, d, n, lo, hi, live, 1, n_max);
        else
            any = shoal_ctrl_tl_update(count, T_N, t, d, n, lo, hi, live, 0, n_max);
    }
}

#endif
