/* energy.c — the range-speed curve of a configuration (shoal_energy.h). */
#include <math.h>
#include <string.h>

#include "control/shoal_ctrl.h"
#include "shoal_energy.h"

int shoal_energy_trim_point(const shoal_vehicle *v, double U_m_s, shoal_range_point *out) {
    memset(out, 0, sizeof *out);
    out->U_m_s = U_m_s;
    /* steady straight-and-level: the thrust balances the axial drag, T = −X_u|u| U|U| */
    out->thrust_N = -v->c.Xuu * U_m_s * fabs(U_m_s);
    double n = 0.0;
    const int r = shoal_ctrl_thrust_to_rate(v, U_m_s, out->thrust_N, &n);
    out->n_rps = n;
    out->P_prop_W = shoal_vehicle_prop_power(v, U_m_s, n);
    const double P = v->hotel_W + out->P_prop_W;
    out->endurance_s = P > 0.0 ? v->energy_J / P : INFINITY;
    out->range_m = U_m_s * out->endurance_s;
    return r;
}

/* The fastest U whose trim the propeller reaches: bisection on "reached" (monotone: the drag
 * grows with U, the thrust at max_rpm does not). */
static double reach(const shoal_vehicle *v, double U_hi) {
    shoal_range_point p;
    if (shoal_energy_trim_point(v, U_hi, &p) == 0) return U_hi;
    double lo = 0.0, hi = U_hi;
    for (int it = 0; it < 200 && hi - lo > 1e-12 * U_hi; it++) {
        const double mid = 0.5 * (lo + hi);
        if (shoal_energy_trim_point(v, mid, &p) == 0)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

shoal_status shoal_energy_range_curve(const shoal_vehicle *v, double U_hi_m_s, size_t npts,
                                      double U_design_m_s, shoal_range_curve *out,
                                      shoal_error *err) {
    if (!(v->energy_J > 0.0))
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "%s: no battery module (usable energy 0 Wh): no range to report",
                               v->name);
    if (v->nprop < 1)
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0, "%s: no propeller", v->name);
    if (!(v->c.Xuu < 0.0))
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "%s: X_u|u| must be < 0 for a trim (got %g)", v->name, v->c.Xuu);
    if (npts < 2 || npts > SHOAL_RANGE_POINTS_MAX || !(U_hi_m_s > 0.0) || !(U_design_m_s > 0.0))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "range curve: 2..%d points, speeds > 0 (got %zu, %g, %g)",
                               SHOAL_RANGE_POINTS_MAX, npts, U_hi_m_s, U_design_m_s);
    shoal_range_curve c;
    memset(&c, 0, sizeof c);
    c.energy_J = v->energy_J;
    c.hotel_W = v->hotel_W;
    c.U_reach_m_s = reach(v, U_hi_m_s);
    c.n = npts;
    for (size_t i = 0; i < npts; i++)
        (void)shoal_energy_trim_point(v, c.U_reach_m_s * (double)(i + 1) / (double)npts, &c.pt[i]);
    /* R's maximum: bracket around the best grid point, then golden section. R = E U/(a + P(U))
     * with P convex and growing faster than U is unimodal on (0, U_reach]. */
    size_t ib = 0;
    for (size_t i = 1; i < npts; i++)
        if (c.pt[i].range_m > c.pt[ib].range_m) ib = i;
    double a = ib > 0 ? c.pt[ib - 1].U_m_s : 0.0;
    double b = ib + 1 < npts ? c.pt[ib + 1].U_m_s : c.U_reach_m_s;
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    shoal_range_point p1, p2;
    (void)shoal_energy_trim_point(v, x1, &p1);
    (void)shoal_energy_trim_point(v, x2, &p2);
    for (int it = 0; it < 200 && b - a > 1e-9; it++) {
        if (p1.range_m < p2.range_m) {
            a = x1;
            x1 = x2;
            p1 = p2;
            x2 = a + gr * (b - a);
            (void)shoal_energy_trim_point(v, x2, &p2);
        } else {
            b = x2;
            x2 = x1;
            p2 = p1;
            x1 = b - gr * (b - a);
            (void)shoal_energy_trim_point(v, x1, &p1);
        }
    }
    (void)shoal_energy_trim_point(v, 0.5 * (a + b), &c.best);
    c.U_design_m_s = U_design_m_s;
    c.design_reached = U_design_m_s <= c.U_reach_m_s;
    (void)shoal_energy_trim_point(v, c.design_reached ? U_design_m_s : c.U_reach_m_s, &c.design);
    *out = c;
    return SHOAL_OK;
}
