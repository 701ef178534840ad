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
     * Safeguarded Newton on [0, 50] stops when its step is below one ulp of n: a few ulps. */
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

    /* A windmilling curve (the StarFish catalogue's shape) K_T(J) = 0.4 − 0.3 J − 0.1 J²: at
     * u = 1.5 m/s, T/ρD⁴ = 0.4 n² − 0.3·12 n − 0.1·144 is negative for n < 11.6 rev/s (the
     * propeller brakes), so the root must be the rising branch's crossing:
     * 0.4 n² − 3.6 n − (14.4 + 10/0.103) = 0, n = (3.6 + √(3.6² + 1.6 (14.4 + 10/0.103)))/0.8. */
    p->nkt = 3;
    p->kt[0] = 0.4;
    p->kt[1] = -0.3;
    p->kt[2] = -0.1;
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, 10.0, &n) == 0, "windmilling curve in range");
    CHECK_REL(n, (3.6 + sqrt(3.6 * 3.6 + 1.6 * (14.4 + 10.0 / 0.103))) / 0.8, 1e-12,
              "windmilling curve: the rising branch's root");
    /* A demand just above what n_max gives saturates; just below it does not. */
    double Tmax, Q;
    shoal_propeller_force(p, v.rho_kg_m3, 1.5, 50.0, &Tmax, &Q);
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, Tmax * (1.0 + 1e-12), &n) == 1 && n == 50.0,
          "a hair above n_max's thrust saturates");
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, Tmax * (1.0 - 1e-12), &n) == 0 && n < 50.0 &&
              n > 49.99,
          "a hair below it does not");

    v.nprop = 0;
    CHECK(shoal_ctrl_thrust_to_rate(&v, 1.5, 3.0, &n) == -1 && n == 0.0, "no propeller");
    return shoal_test_finish("control_test_thrust");
}
