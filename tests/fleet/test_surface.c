/* test_surface.c — a surface craft: the planar constraint of vehicle/MODEL.md §9.
 *
 * A surface craft moves in the plane z = 0, level: its ν̇ is the 6-DOF model's surge, sway and
 * yaw rows with ẇ = ṗ = q̇ = 0 (the inverse of the (u, v, r) block of M_RB + M_A, the
 * constraint's reaction taking the heave, roll and pitch rows), and after each step the state is
 * projected onto the constraint (shoal_vehicle_surface_project). Checks:
 *   1. the mass inverse: zero rows and columns w, p, q; the (u, v, r) block the inverse of M's;
 *   2. straight at a constant propeller rate n, from 0.5 m/s: the surge settles on the speed U
 *      where thrust equals the axial drag, T(U, n) = −X_u|u| U|U| (n from U by
 *      shoal_ctrl_thrust_to_rate, the fleet's start trim), while z, w, p, q, roll and pitch stay
 *      exactly 0 and v, r exactly 0 (nothing in the plane turns it: the propeller's roll torque
 *      is the constraint's to take, not a sway and yaw through M⁻¹'s couplings);
 *   3. the projection: a lane put off its plane (z = 3 m, rolled, pitched, heaving) is on it after
 *      one step, heading kept, bit for bit as the reference projects it;
 *   4. a fleet lane of kind surface (shoal_fleet_make_surface) on its speed and heading loops:
 *      at z = 0 and level at every step, the elevator command exactly 0, the turn made;
 *   5. a snapshot carries the flag: restored into a fleet built without it, the lane goes on as
 *      the surface craft it was, bit for bit.
 */
#include "fleet_fixture.h"

static const char *const BOAT = "vehicle/starfish_modem.yaml";

static void load_surface(shoal_vehicle_def *d, int surface) {
    shoal_error err;
    REQUIRE(shoal_vehicle_def_load(BOAT, d, &err) == SHOAL_OK, "load the vehicle");
    d->surface = surface;
}

/* 1 if x is on the plane: z, qx, qy, w, p, q exactly 0, and roll and pitch exactly 0. */
static int on_plane(const double x[SHOAL_NSTATE]) {
    double e[3];
    shoal_quat_to_euler(x + 3, e);
    return x[2] == 0.0 && x[4] == 0.0 && x[5] == 0.0 && x[9] == 0.0 && x[10] == 0.0 &&
           x[11] == 0.0 && e[0] == 0.0 && e[1] == 0.0;
}

static void test_mass_inverse(void) {
    shoal_vehicle_def d;
    shoal_vehicle v;
    shoal_error err;
    load_surface(&d, 1);
    REQUIRE(shoal_vehicle_assemble(&d, &v, &err) == SHOAL_OK, "assemble the surface craft");
    CHECK(v.surface == 1, "the model is a surface craft");
    static const int plane[3] = {0, 1, 5};
    int zeros = 1;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            const int in = (i == 0 || i == 1 || i == 5) && (j == 0 || j == 1 || j == 5);
            if (!in && v.mass_inverse[6 * i + j] != 0.0) zeros = 0;
        }
    CHECK(zeros, "rows and columns w, p, q of the mass inverse are 0");
    /* H⁻¹ H = 1 on the (u, v, r) block; Cholesky's rounding on a 3×3 of entries ≤ 50 kg·m²: a
     * few ulps of 1 (1e-12 leaves three orders of margin) */
    double worst = 0.0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double s = 0.0;
            for (int k = 0; k < 3; k++)
                s += v.mass_inverse[6 * plane[a] + plane[k]] *
                     v.mass_matrix[6 * plane[k] + plane[b]];
            const double e = fabs(s - (a == b ? 1.0 : 0.0));
            if (e > worst) worst = e;
        }
    CHECK_ABS(worst, 0.0, 1e-12, "the (u, v, r) block inverts M's (u, v, r) block");
}

static void test_steady_surge(void) {
    shoal_vehicle_def d;
    shoal_vehicle v;
    shoal_error err;
    load_surface(&d, 1);
    REQUIRE(shoal_vehicle_assemble(&d, &v, &err) == SHOAL_OK, "assemble the surface craft");
    /* The trim of the fleet's start (fleet.c): the rate whose thrust balances the axial drag at
     * U, found by shoal_ctrl_thrust_to_rate to a few ulps (vehicle/control/thrust.c). */
    const double U = 1.2, T = -v.c.Xuu * U * fabs(U);
    double n = 0.0;
    shoal_ctrl_thrust_to_rate(&v, U, T, &n);
    const shoal_actuators a = {0.0, 0.0, n};
    /* From u0 = 0.5 the surge obeys u̇ = (H⁻¹)_uu (T(u, n) + X_u|u| u|u|) (v = r = 0 and the
     * constrained inverse's other entries meet zero forces); linearised about U its time
     * constant is at most τ = 1/((H⁻¹)_uu · 2|X_u|u|| U) (the thrust falling with u only
     * shortens it). After 30 τ the gap is below 0.7 e⁻³⁰ ≈ 7e-14 m/s; the tolerance 1e-9 m/s
     * covers the rate's few-ulp residual ((H⁻¹)_uu ΔT over the drag's slope: ~1e-15 m/s) with
     * margin. */
    const double tau = 1.0 / (v.mass_inverse[0] * 2.0 * fabs(v.c.Xuu) * U);
    const double dt = 0.01, t_end = 30.0 * tau;
    double x[SHOAL_NSTATE] = {0, 0, 0, 1, 0, 0, 0, 0.5, 0, 0, 0, 0, 0};
    int off = 0, turned = 0;
    for (double t = 0.0; t < t_end; t += dt) {
        shoal_vehicle_rk4(&v, x, &a, NULL, SHOAL_TERM_ALL, dt);
        off += !on_plane(x);
        turned += x[8] != 0.0 || x[12] != 0.0 || x[1] != 0.0;
    }
    printf("steady surge: n = %.6f rev/s, tau = %.2f s, after %.0f s u = %.15f m/s (U = %.1f)\n", n,
           tau, t_end, x[7], U);
    CHECK_ABS(x[7], U, 1e-9, "steady surge where thrust = axial drag, m/s");
    CHECK(off == 0, "z, w, p, q, roll, pitch exactly 0 at every step");
    CHECK(turned == 0, "v, r and the track's east exactly 0: straight");
    /* The same vehicle free (not a surface craft) at the same rate: it does not stay level (the
     * propeller's torque rolls it): the plane is the constraint's, not the trim's. */
    shoal_vehicle w;
    load_surface(&d, 0);
    REQUIRE(shoal_vehicle_assemble(&d, &w, &err) == SHOAL_OK, "assemble the free vehicle");
    double y[SHOAL_NSTATE] = {0, 0, 0, 1, 0, 0, 0, 0.5, 0, 0, 0, 0, 0};
    for (int s = 0; s < 100; s++) shoal_vehicle_rk4(&w, y, &a, NULL, SHOAL_TERM_ALL, dt);
    CHECK(!on_plane(y), "the free vehicle leaves the plane (the check can fail)");
}

static void surface_entry(shoal_fleet_entry *e, shoal_ctrl_scheme scheme) {
    fx_entry(e, BOAT, 1, scheme, 0.0, 0.0);
    shoal_fleet_make_surface(&e->vehicle, &e->control);
    e->start.origin_m[2] = 0.0;
    e->start.speed_m_s = 1.0;
    /* 1.2 m/s north for 60 s, then east; its depth setpoint (5 m) means nothing to it */
    e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.2, 5.0, 0.0};
    e->mission.schedule.t_s[1] = 60.0;
    e->mission.schedule.sp[1] = (shoal_ctrl_setpoint){1.2, 5.0, 0.5 * FX_PI};
}

/* The fleet of the one entry e, on one thread. */
static shoal_fleet *fleet_of(shoal_fleet_entry *e) {
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.threads = 1;
    def.entries = e;
    def.nentries = 1;
    return fx_create(&def);
}

static void test_projection(void) {
    static shoal_fleet_entry e;
    surface_entry(&e, SHOAL_CTRL_LQR);
    shoal_fleet *f = fleet_of(&e);
    /* roll 10°, pitch 5°, heading 30°, 3 m deep, heaving and rolling */
    const double eul[3] = {10.0 * FX_PI / 180.0, 5.0 * FX_PI / 180.0, 30.0 * FX_PI / 180.0};
    double x[SHOAL_NSTATE] = {0, 0, 3.0, 0, 0, 0, 0, 1.0, 0.0, 0.2, 0.1, 0.05, 0.0};
    shoal_euler_to_quat(eul, x + 3);
    shoal_actuators act = {0.0, 0.0, 10.0};
    shoal_fleet_set_lane(f, 0, x, &act);
    shoal_fleet_ref r; /* the reference from the same off-plane state */
    shoal_fleet_ref_from_lane(f, 0, &r);
    shoal_fleet_step(f, 1);
    shoal_fleet_ref_step(&r);
    CHECK(fx_lane_equals(f, 0, &r), "the projection of an off-plane lane: fleet == reference");
    shoal_fleet_get_lane(f, 0, x, NULL);
    double got[3];
    shoal_quat_to_euler(x + 3, got);
    CHECK(on_plane(x), "one step puts an off-plane lane on z = 0, level, w = p = q = 0");
    /* The nearest yaw-only quaternion of q (its w, z parts renormalised) has the yaw
     * 2 atan2(q_z, q_w), which differs from the ZYX yaw of q by the second order of roll and
     * pitch: φθ/2 ≈ 0.0076 rad here; one step's r moves it ~1e-4 rad. 0.01 rad. */
    CHECK_ABS(got[2], eul[2], 0.01, "the heading kept, rad");
    shoal_fleet_destroy(f);
}

static void test_fleet_lane(shoal_ctrl_scheme scheme) {
    static shoal_fleet_entry e;
    surface_entry(&e, scheme);
    shoal_fleet *f = fleet_of(&e);
    int off = 0, fins = 0;
    for (int s = 0; s < 12000; s++) {
        shoal_fleet_step(f, 1);
        double x[SHOAL_NSTATE];
        shoal_fleet_ref r;
        shoal_fleet_get_lane(f, 0, x, NULL);
        shoal_fleet_ref_from_lane(f, 0, &r);
        off += !on_plane(x);
        fins += r.cmd.delta_s_rad != 0.0 || r.act.delta_s_rad != 0.0;
    }
    double x[SHOAL_NSTATE], eul[3];
    shoal_fleet_get_lane(f, 0, x, NULL);
    shoal_quat_to_euler(x + 3, eul);
    char what[160];
    snprintf(what, sizeof what, "%s: z, w, p, q, roll, pitch exactly 0 at every step",
             shoal_ctrl_scheme_name(scheme));
    CHECK(off == 0, what);
    snprintf(what, sizeof what, "%s: elevators held at 0 (depth loop off)",
             shoal_ctrl_scheme_name(scheme));
    CHECK(fins == 0, what);
    /* the heading loop made the 90° turn: 3°, the settled tolerance of tests/fleet/test_exact.c's
     * published turn, with 60 s for a turn that settles in ~15 s (vehicle/MODEL.md §10). Not for
     * PID: its published gains were tuned for the published vehicle, not to settle a StarFish
     * (test_exact.c's reason). */
    snprintf(what, sizeof what, "%s: heading after the turn, rad", shoal_ctrl_scheme_name(scheme));
    if (scheme != SHOAL_CTRL_PID) CHECK_ABS(eul[2], 0.5 * FX_PI, 3.0 * FX_PI / 180.0, what);
    CHECK(shoal_fleet_count_status(f, SHOAL_FLEET_FROZEN) == 0, "not frozen");
    shoal_fleet_destroy(f);
}

static void test_snapshot(void) {
    static shoal_fleet_entry e, plain;
    surface_entry(&e, SHOAL_CTRL_LQR);
    plain = e; /* the same lanes, mission and control, but not a surface craft */
    plain.vehicle.surface = 0;
    plain.start.origin_m[2] = 2.0;
    shoal_fleet *a = fleet_of(&e), *b = fleet_of(&plain);
    shoal_fleet_step(a, 500);
    void *snap = NULL;
    size_t len = 0;
    shoal_error err;
    REQUIRE(shoal_fleet_snapshot(a, &snap, &len, &err) == SHOAL_OK, "snapshot");
    REQUIRE(shoal_fleet_restore(b, snap, len, &err) == SHOAL_OK, "restore");
    free(snap);
    shoal_fleet_step(a, 3000);
    shoal_fleet_step(b, 3000);
    double x[SHOAL_NSTATE];
    shoal_fleet_get_lane(b, 0, x, NULL);
    CHECK(shoal_fleet_hash(a) == shoal_fleet_hash(b),
          "restored without the flag in its definition: the same bits as the surface craft");
    CHECK(on_plane(x), "and on its plane");
    shoal_fleet_destroy(a);
    shoal_fleet_destroy(b);
}

int main(void) {
    test_mass_inverse();
    test_steady_surge();
    test_projection();
    test_fleet_lane(SHOAL_CTRL_LQR);
    test_fleet_lane(SHOAL_CTRL_PID);
    test_fleet_lane(SHOAL_CTRL_FL);
    test_snapshot();
    return shoal_test_finish("fleet_test_surface");
}
