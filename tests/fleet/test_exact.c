/* test_exact.c — the fleet stepper against the single-vehicle reference.
 *
 * The reference is shoal_fleet_ref_step: the same guidance and control glue, then
 * shoal_actuators_step and shoal_vehicle_rk4 (vehicle/dynamics.c) on one vehicle assembled on its
 * own. The fleet evaluates the same force terms in structure-of-arrays form, vectorised; the
 * arithmetic is the same operation for operation (fleet_step.c), so the expected difference is
 * exactly zero: every check below is bit equality (memcmp), and the largest difference is printed
 * when one fails.
 */
#include "fleet_fixture.h"

/* Step a fleet and, beside it, one reference per lane built from an independently assembled
 * vehicle; compare every lane after every chunk of `chunk` steps. prep (NULL: none) acts on the
 * new fleet before the references are taken from it and freezes `frozen` lanes; post (NULL:
 * none) checks the fleet at the end. */
static void compare_prep(shoal_fleet_def *def, unsigned steps, unsigned chunk, const char *what,
                         void (*prep)(shoal_fleet *f), size_t frozen,
                         void (*post)(const shoal_fleet *f)) {
    shoal_fleet *f = fx_create(def);
    if (prep) prep(f);
    printf("%s: %s kernel\n", what, shoal_fleet_isa_name(shoal_fleet_isa_used(f)));
    const size_t n = shoal_fleet_size(f);
    shoal_fleet_vehicle *own = calloc(def->nentries, sizeof *own);
    shoal_fleet_ref *ref = calloc(n, sizeof *ref);
    REQUIRE(own && ref, "alloc");
    shoal_error err;
    for (size_t e = 0; e < def->nentries; e++)
        REQUIRE(shoal_fleet_vehicle_build(&def->entries[e].vehicle, &def->entries[e].control,
                                          &own[e], &err) == SHOAL_OK,
                "build reference vehicle");
    shoal_fleet_view view;
    shoal_fleet_get_view(f, &view);
    for (size_t i = 0; i < n; i++) {
        shoal_fleet_ref_from_lane(f, i, &ref[i]);
        ref[i].veh = &own[view.entry[i]]; /* the vehicle assembled alone, not the fleet's copy */
    }
    size_t bad = 0, first_bad = n;
    double worst = 0.0;
    unsigned bad_step = 0;
    for (unsigned s = 0; s < steps; s += chunk) {
        shoal_fleet_step(f, chunk);
        for (size_t i = 0; i < n; i++) {
            for (unsigned k = 0; k < chunk; k++) shoal_fleet_ref_step(&ref[i]);
            if (!fx_lane_equals(f, i, &ref[i])) {
                if (first_bad == n) {
                    first_bad = i;
                    bad_step = s + chunk;
                }
                double d = fx_lane_diff(f, i, &ref[i]);
                if (!(d <= worst)) worst = d;
                bad++;
            }
        }
        if (bad) break;
    }
    if (bad)
        fprintf(stderr,
                "%s: %zu lanes differ from the reference, first lane %zu after %u steps, "
                "largest state difference %.3g\n",
                what, bad, first_bad, bad_step, worst);
    CHECK(bad == 0, what);
    /* Not trivially equal: every lane moved and nobody was frozen but prep's. */
    CHECK(shoal_fleet_count_status(f, SHOAL_FLEET_FROZEN) == frozen, "no lane frozen");
    if (post) post(f);
    free(ref);
    free(own);
    shoal_fleet_destroy(f);
}

static void compare(shoal_fleet_def *def, unsigned steps, unsigned chunk, const char *what) {
    compare_prep(def, steps, chunk, what, NULL, 0, NULL);
}

/* Test 1: one vehicle, 60 s dive-and-turn with controllers on, step by step. */
static void test_one_vehicle(const char *path, shoal_ctrl_scheme scheme) {
    static shoal_fleet_entry e;
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.threads = 1;
    fx_entry(&e, path, 1, scheme, 0.0, 0.0);
    def.entries = &e;
    def.nentries = 1;
    char what[256];
    snprintf(what, sizeof what, "one-vehicle fleet == reference, 60 s, %s, %s", path,
             shoal_ctrl_scheme_name(scheme));
    compare(&def, 6000, 1, what);

    /* And the manoeuvre happened: the same 6000 steps in one call end at 5 m, heading 90°.
     * Tolerances: 0.3 m and 3°, settled responses of the published LQR experiments
      * (vehicle/MODEL.md
     * §10: the 5 m dive settles in ~18 s, the 180° turn in ~15 s; 20 s and 40 s are left here).
     * Only for LQR: the published PID gains were tuned for the published vehicle and are not
     * expected to settle a StarFish variant in this time (that is tests/control/'s concern). */
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, 6000);
    double x[SHOAL_NSTATE], eul[3];
    shoal_fleet_get_lane(f, 0, x, NULL);
    shoal_quat_to_euler(x + 3, eul);
    if (scheme == SHOAL_CTRL_LQR) {
        CHECK_ABS(x[2], 5.0, 0.3, "depth after the dive, m");
        CHECK_ABS(eul[2], 0.5 * FX_PI, 3.0 * FX_PI / 180.0, "heading after the turn, rad");
    }
    /* One call of 6000 steps equals 6000 calls of one (temporal blocking changes nothing). */
    shoal_fleet *g = fx_create(&def);
    for (int s = 0; s < 6000; s++) shoal_fleet_step(g, 1);
    CHECK(shoal_fleet_hash(f) == shoal_fleet_hash(g), "6000 steps in one call == 6000 calls");
    shoal_fleet_destroy(g);
    shoal_fleet_destroy(f);
}

/* 64 lanes of the five StarFish configurations (13, 13, 13, 13, 12; LQR, PID, feedback
 * linearisation, LQR, PID, on the dive-and-turn schedule) in e, their fleet in def: 2 threads,
 * blocks of 16 so several blocks and both threads are used, kernel isa. */
static void sixty_four(shoal_fleet_entry e[5], shoal_fleet_def *def, shoal_fleet_isa isa) {
    shoal_fleet_def_default(def);
    def->threads = 2;
    def->block = 16;
    def->isa = isa;
    const unsigned counts[5] = {13, 13, 13, 13, 12};
    const shoal_ctrl_scheme schemes[5] = {SHOAL_CTRL_LQR, SHOAL_CTRL_PID, SHOAL_CTRL_FL,
                                          SHOAL_CTRL_LQR, SHOAL_CTRL_PID};
    for (int k = 0; k < 5; k++)
        fx_entry(&e[k], fx_files[k], counts[k], schemes[k], 0.3 * k, 100.0 * k);
    def->entries = e;
    def->nentries = 5;
}

/* Test 2: 64 vehicles of the five StarFish configurations, every control scheme (LQR, PID,
 * feedback linearisation) and both kinds of guidance (the dive-and-turn schedule; a 30 m square
 * of waypoints relative to each start, as in tests/control/test_guidance.c); every lane equals its
 * vehicle stepped alone. 1 000 steps (10 s) with the control every step, then every 10 steps with
 * each SIMD kernel, on 2 threads and blocks of 16 so several blocks and both threads are used. */
static void test_mixed(unsigned control_every, shoal_fleet_isa isa) {
    static shoal_fleet_entry e[5];
    shoal_fleet_def def;
    sixty_four(e, &def, isa);
    def.control_every = control_every;
    for (int k = 3; k < 5; k++) fx_square_mission(&e[k]); /* waypoints: a 30 m square */
    char what[128];
    snprintf(what, sizeof what, "mixed fleet of 64 == each vehicle alone (control every %u, %s)",
             control_every, shoal_fleet_isa_name(isa));
    compare(&def, 1000, 50, what);
}

/* Test 3: surface craft among AUVs (vehicle/MODEL.md §9's planar constraint, the kernel's
 * select per lane): 64 lanes of the five configurations, entries 1 and 3 surface craft
 * (shoal_fleet_make_surface: the constrained (M_RB + M_A)⁻¹, the projection after each step, the
 * depth loop off), so blocks of 16 hold surface and free lanes side by side; each lane equals
 * its vehicle stepped alone, bit for bit, on the kernel `isa`. They start at the fixture's 2 m:
 * the first step projects them onto z = 0 in the fleet and in the reference alike. The free
 * lanes dive to 5 m; the surface lanes stay at z = 0 exactly, level, and turn. */
static void test_surface(shoal_fleet_isa isa) {
    static shoal_fleet_entry e[5];
    shoal_fleet_def def;
    sixty_four(e, &def, isa);
    shoal_fleet_make_surface(&e[1].vehicle, &e[1].control);
    shoal_fleet_make_surface(&e[3].vehicle, &e[3].control);
    char what[128];
    snprintf(what, sizeof what, "surface and free lanes, 64 == each vehicle alone (%s)",
             shoal_fleet_isa_name(isa));
    compare(&def, 3000, 100, what);
    /* and the surface lanes are on their plane after those 30 s: z, w, p, q and the
     * quaternion's x, y exactly 0; the free lanes dived (the fixture's 5 m, 0.3 m: LQR's
     * settled response as in test 1) */
    shoal_fleet *f = fx_create(&def);
    shoal_fleet_step(f, 3000);
    size_t off_plane = 0, deep = 0;
    for (size_t i = 0; i < 64; i++) {
        double x[SHOAL_NSTATE];
        shoal_fleet_get_lane(f, i, x, NULL);
        const int surf = (i >= 13 && i < 26) || (i >= 39 && i < 52);
        if (surf)
            off_plane += x[2] != 0.0 || x[4] != 0.0 || x[5] != 0.0 || x[9] != 0.0 || x[10] != 0.0 ||
                         x[11] != 0.0;
        else if (i < 13)
            deep += fabs(x[2] - 5.0) < 0.3;
    }
    CHECK(off_plane == 0, "every surface lane exactly on z = 0, level, w = p = q = 0");
    CHECK(deep == 13, "the free LQR lanes at 5 m within 0.3 m");
    shoal_fleet_destroy(f);
}

/* After 137 steps (mid-manoeuvre: commands and actuators apart), lanes 5 and 40 frozen, lanes
 * 9 and 47 under a setpoint command (manual). */
static void freeze_and_command(shoal_fleet *f) {
    shoal_fleet_step(f, 137);
    shoal_fleet_freeze(f, 5);
    shoal_fleet_freeze(f, 40);
    shoal_error err;
    REQUIRE(shoal_fleet_command(f, 9, SHOAL_FLEET_SET_DEPTH | SHOAL_FLEET_SET_HEADING, 0.0, 8.0,
                                -2.5, &err) == SHOAL_OK,
            "command lane 9");
    REQUIRE(shoal_fleet_command(f, 47, SHOAL_FLEET_SET_SPEED, 1.0, 0.0, 0.0, &err) == SHOAL_OK,
            "command lane 47");
}

/* The last entry's lanes (52–63) saturated their speed loop and froze its ξ, so the test went
 * through those branches. */
static void speed_saturated(const shoal_fleet *f) {
    shoal_fleet_view view;
    shoal_fleet_get_view(f, &view);
    size_t sat = 0;
    for (size_t i = 52; i < 64; i++)
        sat += view.ctrl[i].sat_steps[SHOAL_CTRL_SPEED] > 0 &&
               view.ctrl[i].int_frozen[SHOAL_CTRL_SPEED] > 0;
    CHECK(sat == 12, "every lane of the 4 m/s entry saturated its speed loop and froze its xi");
}

/* Test 4: a scheme per loop. The fleet runs control over the lanes of one configuration at a
 * time, a phase per loop for all of them (shoal_ctrl_lanes_*); these entries give every scheme
 * on every loop, next to every other, with LQR integrators, reference shaping off on one entry,
 * frozen lanes inside a control chunk (so the chunk's active lanes are not contiguous) and
 * lanes under manual command: each lane equals its vehicle stepped alone, bit for bit. The
 * entries (speed, depth, heading): (LQR+ξ, PID, FL), (FL, LQR+ξ, PID), (PID, FL, LQR+ξ),
 * (off, off, off), (LQR+ξ, LQR+ξ, LQR+ξ, shaping off, 4 m/s from 20 s: beyond its propeller). */
static void test_schemes(unsigned control_every) {
    static shoal_fleet_entry e[5];
    shoal_fleet_def def;
    sixty_four(e, &def, SHOAL_FLEET_ISA_AUTO);
    def.control_every = control_every;
    def.block = 32;
    const shoal_ctrl_scheme P = SHOAL_CTRL_PID, Q = SHOAL_CTRL_LQR, F = SHOAL_CTRL_FL,
                            O = SHOAL_CTRL_OFF;
    const shoal_ctrl_scheme loops[5][3] = {{Q, P, F}, {F, Q, P}, {P, F, Q}, {O, O, O}, {Q, Q, Q}};
    for (int k = 0; k < 5; k++)
        for (int l = 0; l < SHOAL_CTRL_NLOOP; l++) {
            e[k].control.scheme[l] = loops[k][l];
            e[k].control.lqr.integrator[l] = loops[k][l] == Q;
        }
    e[4].control.shaping.enabled = 0;
    /* and past what its propeller gives from 20 s on, so the speed loop saturates (ξ frozen) */
    e[4].mission.schedule.sp[1].u_m_s = 4.0;
    char what[128];
    snprintf(what, sizeof what, "a scheme per loop, 64 == each vehicle alone (control every %u)",
             control_every);
    compare_prep(&def, 3000, 100, what, freeze_and_command, 2, speed_saturated);
}

int main(void) {
    test_one_vehicle("vehicle/starfish_ctd.yaml", SHOAL_CTRL_LQR);
    test_one_vehicle("vehicle/starfish_sonar.yaml", SHOAL_CTRL_PID);
    test_one_vehicle("vehicle/remus100.yaml", SHOAL_CTRL_LQR); /* rated-form propeller */
    test_mixed(1, SHOAL_FLEET_ISA_AUTO);
    test_schemes(1);
    test_schemes(3);
    /* Every kernel this CPU has: the same bits as the scalar reference, lane by lane. */
    const shoal_fleet_isa isas[3] = {SHOAL_FLEET_ISA_SSE2, SHOAL_FLEET_ISA_AVX2,
                                     SHOAL_FLEET_ISA_AVX512};
    for (int k = 0; k < 3; k++) {
        if (shoal_fleet_isa_available(isas[k]))
            test_mixed(10, isas[k]);
        else
            printf("(no %s kernel on this CPU: not compared)\n", shoal_fleet_isa_name(isas[k]));
    }
    for (int k = 0; k < 3; k++)
        if (shoal_fleet_isa_available(isas[k])) test_surface(isas[k]);
    return shoal_test_finish("fleet_test_exact");
}
