/* test_actuators.c — fin saturation and slew, propeller lag and saturation (vehicle/actuators.c).
 * Expected values hand-derived in the comments; the vehicle is Prestero's REMUS (Prestero 2001:
 * δ_max = 13.6°), with a rate limit and a propeller lag chosen here. */
#include "shoal_test.h"

#include "prestero_fixture.h"
#include "vehicle/shoal_vehicle.h"

#define DEG PRESTERO_DEG

static void test_fin_saturation(void) {
    shoal_vehicle v;
    prestero_vehicle(&v, 299.0, 299.0);
    v.rate_max_rad_s = 0.0; /* unlimited rate: the saturation alone */
    shoal_actuators st = {0, 0, 0}, cmd = {30.0 * DEG, -30.0 * DEG, 0};
    shoal_actuators_step(&v, &st, &cmd, 0.01);
    CHECK_ABS(st.delta_r_rad, 13.6 * DEG, 1e-15, "30 deg rudder command gives delta_max");
    CHECK_ABS(st.delta_s_rad, -13.6 * DEG, 1e-15, "-30 deg stern command gives -delta_max");
    cmd.delta_r_rad = 5.0 * DEG;
    shoal_actuators_step(&v, &st, &cmd, 0.01);
    CHECK_ABS(st.delta_r_rad, 5.0 * DEG, 1e-15, "inside the limit the command is followed");
}

static void test_fin_slew(void) {
    /* Rate 0.5 rad/s, dt 0.01 s: 0.005 rad per step. From 0 toward 30° (saturated at 13.6° =
     * 0.237365 rad): 47 steps reach 0.235 rad, the 48th reaches the limit and it stays there. */
    shoal_vehicle v;
    prestero_vehicle(&v, 299.0, 299.0);
    v.rate_max_rad_s = 0.5;
    shoal_actuators st = {0, 0, 0}, cmd = {30.0 * DEG, 0, 0};
    double worst_rate = 0.0, worst_abs = 0.0;
    int reached = -1;
    for (int k = 1; k <= 100; k++) {
        const double before = st.delta_r_rad;
        shoal_actuators_step(&v, &st, &cmd, 0.01);
        worst_rate = fmax(worst_rate, fabs(st.delta_r_rad - before) / 0.01);
        worst_abs = fmax(worst_abs, fabs(st.delta_r_rad));
        if (reached < 0 && st.delta_r_rad >= 13.6 * DEG) reached = k;
        if (k == 10) CHECK_ABS(st.delta_r_rad, 0.05, 1e-15, "after 10 steps: 10 * 0.005 rad");
    }
    CHECK(worst_rate <= 0.5 * (1.0 + 1e-12), "slew never exceeds 0.5 rad/s");
    CHECK(worst_abs <= 13.6 * DEG * (1.0 + 1e-15), "never beyond delta_max while slewing");
    CHECK(reached == 48, "limit reached on step 48 (0.2374 rad / 0.005 rad per step)");
    /* Reversal: from +13.6° to −13.6° takes 2·0.237365/0.5 = 0.949 s, i.e. 95 steps. */
    cmd.delta_r_rad = -30.0 * DEG;
    int back = -1;
    for (int k = 1; k <= 200 && back < 0; k++) {
        shoal_actuators_step(&v, &st, &cmd, 0.01);
        if (st.delta_r_rad <= -13.6 * DEG) back = k;
    }
    CHECK(back == 95, "full reversal takes 95 steps at 0.5 rad/s");
}

static void test_propeller(void) {
    /* First-order lag τ = 0.5 s, exact over each step: after t = τ from rest toward 1500 rpm,
     * n = 1500(1 − e⁻¹) = 948.1808 rpm. With max 1200 rpm the command saturates: n → 1200. */
    shoal_vehicle v;
    prestero_vehicle(&v, 299.0, 299.0);
    v.prop[0].tau_s = 0.5;
    v.prop[0].max_rpm = 0.0;
    shoal_actuators st = {0, 0, 0}, cmd = {0, 0, 1500.0 / 60.0};
    for (int k = 0; k < 50; k++) shoal_actuators_step(&v, &st, &cmd, 0.01);
    CHECK_ABS(st.n_rps * 60.0, 1500.0 * (1.0 - exp(-1.0)), 1e-9, "propeller lag after tau");
    v.prop[0].max_rpm = 1200.0;
    for (int k = 0; k < 3000; k++) shoal_actuators_step(&v, &st, &cmd, 0.01);
    CHECK_ABS(st.n_rps * 60.0, 1200.0, 1e-9, "propeller saturates at max rpm");
    cmd.n_rps = -2000.0 / 60.0;
    for (int k = 0; k < 3000; k++) shoal_actuators_step(&v, &st, &cmd, 0.01);
    CHECK_ABS(st.n_rps * 60.0, -1200.0, 1e-9, "reverse saturates at -max rpm");
    v.prop[0].tau_s = 0.0;
    cmd.n_rps = 10.0;
    shoal_actuators_step(&v, &st, &cmd, 0.01);
    CHECK_ABS(st.n_rps, 10.0, 0.0, "no lag: the command at once");
    /* Large step relative to τ stays stable (exact discretisation): dt = 10 τ. */
    v.prop[0].tau_s = 0.05;
    cmd.n_rps = 5.0;
    shoal_actuators_step(&v, &st, &cmd, 0.5);
    CHECK_ABS(st.n_rps, 5.0 + (10.0 - 5.0) * exp(-10.0), 1e-12, "lag exact at dt = 10 tau");
}

int main(void) {
    test_fin_saturation();
    test_fin_slew();
    test_propeller();
    return shoal_test_finish("test_actuators");
}
