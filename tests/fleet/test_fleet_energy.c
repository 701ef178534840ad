/* test_fleet_energy.c — the battery of every lane, integrated by the fleet (fleet_step.c's
 * block_energy), against sums formed here from the lanes' logged state:
 *   - a straight run at constant rpm: the propulsion energy equals the trapezoid ∫ P dt of
 *     P = 2π ρ D⁵ K_Q(J) |n|³ / η, J recovered from the logged thrust through K_T(J), within 0.1 %
 *     (the fleet's trapezoid and the one formed here take the same samples, the power from the
 *     torque curve there, from the thrust curve here);
 *   - the hotel load alone: a battery of E runs out after E / P_hotel, to the step, and the lane
 *     is frozen with reason battery;
 *   - reconfiguration changes capacity and hotel load at that instant, the energy used carries on;
 *   - the energy columns are the same for 1 and 2 threads and for every kernel;
 *   - every lane's energy, step by step, is the scalar sum formed here from its state after each
 *     step with shoal_vehicle_prop_power (the function the range curves use), bit for bit:
 *     the fleet evaluates it over the lanes of a configuration together.
 * Vehicle values: starfish_ctd from modules/catalogue/starfish.yaml, P_hotel = 18.5 W,
 * E = 800 Wh, η = 0.8 × 0.95, K_T = 0.4 − 0.3 J − 0.1 J², K_Q = 0.06 − 0.04 J − 0.01 J²,
 * D = 0.15 m, ρ = 1030 kg/m³. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fleet_fixture.h"

static void one_entry(shoal_fleet_def *def, shoal_fleet_entry *e) {
    shoal_fleet_def_default(def);
    fx_entry(e, "vehicle/starfish_ctd.yaml", 1, SHOAL_CTRL_OFF, 0.0, 0.0);
    e->start.origin_m[2] = 5.0;
    e->mission.schedule.n = 1;
    e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.5, 5.0, 0.0};
    def->threads = 1;
}

/* P_elec from the logged thrust T and rate n: K_T(J) = T / (ρ D⁴ n²) solved for J
 * (0.1 J² + 0.3 J + (c − 0.4) = 0, the root of the working range), then K_Q(J). */
static double power_from_log(double T, double n) {
    const double rho = 1030.0, D = 0.15, eta = 0.8 * 0.95;
    const double c = T / (rho * pow(D, 4) * n * n);
    const double J = (-0.3 + sqrt(0.09 - 0.4 * (c - 0.4))) / 0.2;
    const double kq = 0.06 - 0.04 * J - 0.01 * J * J;
    return 2.0 * FX_PI * rho * pow(D, 5) * kq * fabs(n) * n * n / eta;
}

/* Constant rpm: a speed setpoint beyond reach (5 m/s) saturates the propeller at max_rpm
 * = 1500 rpm (LQR loops: the depth and heading held by the fins, a straight run); from a start at 3 m/s (1226 rpm trim) the lag (tau 0.2 s) brings it there within
 * a second, and it holds there for the rest of the 60 s run. */
static void test_constant_rpm(void) {
    shoal_fleet_def def;
    shoal_fleet_entry e;
    one_entry(&def, &e);
    e.start.speed_m_s = 3.0;
    e.mission.schedule.sp[0].u_m_s = 5.0;
    for (int k = 0; k < SHOAL_CTRL_NLOOP; k++) e.control.scheme[k] = SHOAL_CTRL_LQR;
    shoal_error err;
    REQUIRE(shoal_fleet_def_add(&def, &e, &err) == SHOAL_OK, "entry");
    shoal_fleet *f = fx_create(&def);
    const shoal_vehicle *v = &shoal_fleet_lane_vehicle(f, 0)->v;
    double x[SHOAL_NSTATE];
    shoal_actuators a;
    shoal_fleet_get_lane(f, 0, x, &a);
    double T, Q;
    shoal_propeller_force(&v->prop[0], v->rho_kg_m3, x[7], a.n_rps, &T, &Q);
    double P_prev = power_from_log(T, a.n_rps), E_ref = 0.0, n_dev = 0.0;
    const double n_max = 1500.0 / 60.0;
    const int steps = 6000; /* 60 s at 0.01 s */
    for (int k = 0; k < steps; k++) {
        shoal_fleet_step(f, 1);
        shoal_fleet_get_lane(f, 0, x, &a);
        shoal_propeller_force(&v->prop[0], v->rho_kg_m3, x[7], a.n_rps, &T, &Q);
        const double P = power_from_log(T, a.n_rps);
        E_ref += 0.5 * 0.01 * (P_prev + P);
        P_prev = P;
        if (k >= 500) n_dev = fmax(n_dev, fabs(a.n_rps - n_max));
    }
    shoal_fleet_energy en;
    shoal_fleet_get_energy(f, 0, &en);
    printf("  at %.1f rpm from 5 s on (largest departure %.3g rev/s), u %.3f m/s at 60 s: fleet "
           "%.6f J, from the log %.6f J\n",
           n_max * 60.0, n_dev, x[7], en.prop_J, E_ref);
    CHECK(shoal_fleet_count_status(f, SHOAL_FLEET_FROZEN) == 0, "ran the whole minute");
    CHECK(n_dev < 1e-9, "the rate is constant at max_rpm from 5 s on");
    CHECK_REL(en.prop_J, E_ref, 1e-3, "propulsion energy = the integral of P from thrust and rpm");
    /* 6000 additions of 18.5 W x 0.01 s: rounding at most ~6000 ulp of 1110 J */
    CHECK_REL(en.hotel_J, 18.5 * 60.0, 1e-12, "hotel energy = P_hotel t");
    CHECK_REL(en.left_J, 2880000.0 - en.prop_J - en.hotel_J, 1e-15, "left = E - used");
    shoal_fleet_destroy(f);
    shoal_fleet_def_free(&def);
}

/* A 0.1 Wh x 0.8 = 288 J battery, the propeller drawing nothing (K_Q = 0): the hotel load
 * 18.5 W spends it after 288 / 18.5 = 15.5676 s, i.e. within step ceil(288 / 0.185) = 1557:
 * frozen at t = 15.57 s, reason battery. */
static void test_battery_runs_out(void) {
    shoal_fleet_def def;
    shoal_fleet_entry e;
    one_entry(&def, &e);
    for (size_t i = 0; i < e.vehicle.nmod; i++) {
        shoal_module *m = &e.vehicle.mods[i];
        if (m->elec.has_battery) m->elec.capacity_Wh = 0.1;
        if (m->has_prop)
            for (int k = 0; k < m->prop.nkq; k++) m->prop.kq[k] = 0.0;
    }
    shoal_error err;
    REQUIRE(shoal_fleet_def_add(&def, &e, &err) == SHOAL_OK, "entry");
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, 1556);
    shoal_fleet_view v;
    shoal_fleet_get_view(f, &v);
    CHECK(v.status[0] == SHOAL_FLEET_ACTIVE, "still running at step 1556 (287.86 J used)");
    shoal_fleet_step(f, 1);
    CHECK(v.status[0] == SHOAL_FLEET_FROZEN, "frozen at step 1557");
    CHECK(v.reason[0] == SHOAL_FLEET_REASON_BATTERY, "reason battery");
    CHECK_ABS(v.t_frozen[0], 15.57, 1e-9, "at ceil(E / (P_hotel dt)) dt = 15.57 s");
    CHECK(!strcmp(shoal_fleet_reason_name(v.reason[0]), "battery"), "named battery");
    shoal_fleet_energy en;
    shoal_fleet_get_energy(f, 0, &en);
    CHECK_ABS(en.prop_J, 0.0, 0.0, "no propulsion energy with K_Q = 0");
    CHECK_ABS(en.left_J, 0.0, 0.0, "nothing left");
    const double used = en.hotel_J;
    shoal_fleet_step(f, 100);
    shoal_fleet_get_energy(f, 0, &en);
    CHECK(en.hotel_J == used, "a frozen lane draws nothing more");
    shoal_fleet_destroy(f);
    shoal_fleet_def_free(&def);
}

/* Swapping the configuration for starfish_long (two batteries, 1600 Wh; hotel 37 W) in flight. */
static void test_reconfigure(void) {
    shoal_fleet_def def;
    shoal_fleet_entry e;
    one_entry(&def, &e);
    shoal_error err;
    REQUIRE(shoal_fleet_def_add(&def, &e, &err) == SHOAL_OK, "entry");
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, 100);
    shoal_fleet_energy before, after, later;
    shoal_fleet_get_energy(f, 0, &before);
    static shoal_vehicle_def longer;
    REQUIRE(shoal_vehicle_def_load("vehicle/starfish_long.yaml", &longer, &err) == SHOAL_OK,
            "long");
    REQUIRE(shoal_fleet_reconfigure(f, 0, &longer, &err) == SHOAL_OK, "reconfigure");
    shoal_fleet_get_energy(f, 0, &after);
    CHECK_ABS(before.capacity_J, 2880000.0, 1e-6, "800 Wh before");
    CHECK_ABS(after.capacity_J, 5760000.0, 1e-6, "1600 Wh at that instant");
    CHECK_ABS(after.hotel_W, 37.0, 1e-12, "37 W at that instant");
    CHECK(after.prop_J == before.prop_J && after.hotel_J == before.hotel_J,
          "the energy used carries on");
    shoal_fleet_step(f, 1);
    shoal_fleet_get_energy(f, 0, &later);
    CHECK_REL(later.hotel_J - after.hotel_J, 37.0 * 0.01, 1e-9,
              "the next step draws the new hotel load");
    shoal_fleet_destroy(f);
    shoal_fleet_def_free(&def);
}

/* The five configurations, 13 lanes each (65 lanes: two blocks of 64), LQR, 300 steps. */
static uint64_t energy_hash(unsigned threads, shoal_fleet_isa isa, uint64_t *traj) {
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.threads = threads;
    def.isa = isa;
    shoal_error err;
    for (int c = 0; c < 5; c++) {
        shoal_fleet_entry e;
        fx_entry(&e, fx_files[c], 13, SHOAL_CTRL_LQR, 0.3 * c, 50.0 * c);
        if (shoal_fleet_def_add(&def, &e, &err)) exit(1);
    }
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, 300);
    const uint64_t h = shoal_fleet_energy_hash(f);
    *traj = shoal_fleet_hash(f);
    shoal_fleet_destroy(f);
    shoal_fleet_def_free(&def);
    return h;
}

static void test_determinism(void) {
    uint64_t t1, t2, tk;
    const uint64_t h1 = energy_hash(1, SHOAL_FLEET_ISA_SSE2, &t1);
    const uint64_t h2 = energy_hash(2, SHOAL_FLEET_ISA_SSE2, &t2);
    printf("  energy hash %016llx (1 thread), %016llx (2 threads)\n", (unsigned long long)h1,
           (unsigned long long)h2);
    CHECK(h1 == h2 && t1 == t2, "energy and trajectory the same for 1 and 2 threads");
    const shoal_fleet_isa isas[2] = {SHOAL_FLEET_ISA_AVX2, SHOAL_FLEET_ISA_AVX512};
    for (int k = 0; k < 2; k++) {
        if (!shoal_fleet_isa_available(isas[k])) continue;
        const uint64_t hk = energy_hash(1, isas[k], &tk);
        CHECK(hk == h1 && tk == t1, shoal_fleet_isa_name(isas[k]));
    }
}

/* The five StarFish configurations and REMUS in Prestero's rated form (a propeller of the other
 * form), 11 lanes each in blocks of 16 (so blocks hold two configurations), LQR, 400 steps on 2
 * threads; lane 20 is frozen at step 150 and draws nothing after. After every step each lane's
 * propulsion and hotel energy equal the trapezoid and sum formed here with
 * shoal_vehicle_prop_power at u − u_c (still water: u) and the shaft rate, bit for bit. */
static void test_scalar_sum(void) {
    static const char *const files[6] = {"vehicle/starfish_ctd.yaml",
                                         "vehicle/starfish_sidescan.yaml",
                                         "vehicle/starfish_sonar.yaml",
                                         "vehicle/starfish_long.yaml",
                                         "vehicle/starfish_modem.yaml",
                                         "vehicle/remus100_prestero.yaml"};
    enum { PER = 11, N = 6 * PER };
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.threads = 2;
    def.block = 16;
    shoal_error err;
    static shoal_vehicle veh[6];
    for (int c = 0; c < 6; c++) {
        shoal_fleet_entry e;
        fx_entry(&e, files[c], PER, SHOAL_CTRL_LQR, 0.3 * c, 50.0 * c);
        REQUIRE(shoal_vehicle_assemble(&e.vehicle, &veh[c], &err) == SHOAL_OK, "assemble");
        REQUIRE(shoal_fleet_def_add(&def, &e, &err) == SHOAL_OK, "entry");
    }
    shoal_fleet *f = fx_create(&def);
    const double h = 0.01; /* the fleet's dt */
    double e_prop[N] = {0}, e_hotel[N] = {0}, p_last[N];
    size_t bad = 0, frozen_moved = 0;
    for (unsigned s = 0; s < 400; s++) {
        if (s == 150) shoal_fleet_freeze(f, 20);
        shoal_fleet_step(f, 1);
        for (size_t i = 0; i < N; i++) {
            shoal_fleet_energy en;
            shoal_fleet_get_energy(f, i, &en);
            if (!(i == 20 && s >= 150)) {
                const shoal_vehicle *v = &veh[i / PER];
                double x[SHOAL_NSTATE];
                shoal_actuators act;
                shoal_fleet_get_lane(f, i, x, &act);
                const double p1 = shoal_vehicle_prop_power(v, x[7] - 0.0, act.n_rps);
                const double p0 = s == 0 ? p1 : p_last[i];
                e_prop[i] += 0.5 * h * (p0 + p1);
                e_hotel[i] += v->hotel_W * h;
                p_last[i] = p1;
            } else if (en.prop_J != e_prop[i] || en.hotel_J != e_hotel[i]) {
                frozen_moved++;
            }
            if (memcmp(&en.prop_J, &e_prop[i], sizeof(double)) ||
                memcmp(&en.hotel_J, &e_hotel[i], sizeof(double))) {
                if (!bad)
                    fprintf(stderr, "lane %zu step %u: prop %.17g J, scalar %.17g J\n", i, s,
                            en.prop_J, e_prop[i]);
                bad++;
            }
        }
    }
    CHECK(bad == 0, "every lane's energy is the scalar sum of shoal_vehicle_prop_power, bit for "
                    "bit, after every step");
    CHECK(frozen_moved == 0, "the frozen lane draws nothing more");
    CHECK(e_prop[0] > 0.0 && e_prop[5 * PER] > 0.0, "both propeller forms drew power");
    shoal_fleet_destroy(f);
    shoal_fleet_def_free(&def);
}

int main(void) {
    test_constant_rpm();
    test_scalar_sum();
    test_battery_runs_out();
    test_reconfigure();
    test_determinism();
    return shoal_test_finish("fleet_test_fleet_energy");
}
