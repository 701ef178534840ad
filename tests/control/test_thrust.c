/* test_thrust.c — thrust demand → propeller rate through the vehicle's propeller model. */
#include "shoal_test.h"

#include "ctrl_vehicles.h"
#include "vehicle/control/shoal_ctrl.h"

int main(void) {
    shoal_vehicle v;
    ctrl_remus(&v);
    double n;
    /* Rated form (Prestero sec. 4.6): T = X_prop (n/n_r)², X_prop = 3.86 N, n_r = 25 rev/s, so
     * T = 3.645 N (the drag 1.62·1.5² at 1.5 m/s) needs n = 25·√(3.645/3.86) = 24.29370 rev/s.
     * Bisection over [0, 50] for 60 halvings: |n error| ≤ 50·2⁻⁶⁰ ≈ 4e-17 + rounding. */
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, 3.645, &n) == 0, "in range");
    CHECK_REL(n, 25.0 * sqrt(3.645 / 3.86), 1e-13, "rated-form inverse");
    /* At the rated rate exactly: 3.86 N ↔ 1500 rpm. */
    shoal_ctrl_thrust_to_rate(&v, 1.5, 3.86, &n);
    CHECK_REL(n, 25.0, 1e-13, "3.86 N at 1500 rpm");
    /* Above what 3000 rpm gives (4 × 3.86 N): saturates at 50 rev/s. */
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, 100.0, &n) == 1 && n == 50.0, "saturates high");
    /* Negative demand: the propeller turns forward only, n = 0, saturated. */
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, -1.0, &n) == 1 && n == 0.0, "saturates low");
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, 0.0, &n) == 0 && n == 0.0, "zero thrust, n = 0");

    /* Open-water form with K_T(J) = 0.5 − 0.4 J (a made-up linear curve) and w_t = 0.2, at
     * u = 1.5 m/s, D = 0.1 m: V_a = 1.2 m/s, V_a/D = 12, ρD⁴ = 0.103 kg/m, so
     * T = 0.103 (0.5 n² − 0.4·12 n); T = 10 N ⇔ 0.5 n² − 4.8 n − 10/0.103 = 0,
     * n = 4.8 + √(4.8² + 2·10/0.103) = 19.538207 rev/s. */
    shoal_propeller *p = &v.prop[0];
    memset(p, 0, sizeof *p);
    p->diameter_m = 0.1;
    p->wake_fraction = 0.2;
    p->nkt = 2;
    p->kt[0] = 0.5;
    p->kt[1] = -0.4;
    p->max_rpm = 3000.0;
    p->handedness = 1;
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, 10.0, &n) == 0, "open water in range");
    CHECK_REL(n, 4.8 + sqrt(4.8 * 4.8 + 2.0 * 10.0 / 0.103), 1e-12, "open-water inverse");

    v.nprop = 0;
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, 3.0, &n) == -1 && n == 0.0, "no propeller");
    return shoal_test_finish("control_test_thrust");
}
