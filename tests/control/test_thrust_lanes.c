/* test_thrust_lanes.c — the thrust → propeller-rate inversion over lanes of one vehicle
 * (vehicle/control/thrust_lanes.h) gives every lane shoal_ctrl_thrust_to_rate's rate and return
 * value bit for bit: shoal_ctrl_thrust_to_rate_same (thrust.c's compiled copy) and this file's
 * own copies of the body, for the baseline and, on a CPU that has it, AVX2 (the fleet compiles
 * the body per instruction set). No tolerance: the lanes' arithmetic is the scalar function's,
 * operation for operation, and -ffp-contract=off forbids fused multiply-adds.
 *
 * Vehicles: the five StarFish configurations and REMUS 100 (modular and Prestero's rated form)
 * from vehicle/, and propellers built here: K_T of every length 0 … SHOAL_POLY_MAX (some with
 * wiggles that make Newton fall back to halving, so lanes of one call take very different numbers
 * of steps), a windmilling curve, two propellers (one rated, one open water), a rated form
 * without a rated rpm, no max rpm (the default n_max), and none at all. Demands: ≤ 0 and −0,
 * tiny, in range, at, just below and just above the thrust at n_max, far above, NaN and ±∞; at
 * surge speeds negative, ±0, small, the dive-and-turn's 1.5 m/s, large, NaN and ±∞. Counts 1, 3,
 * 4, 5, 63, 64 and, through the compiled wrapper, more than SHOAL_CTRL_LANES_MAX. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "shoal_test.h"

#include "ctrl_vehicles.h"
#include "vehicle/control/shoal_ctrl.h"
#include "vehicle/control/thrust_lanes.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define TEST_X86 1
#endif

typedef void (*same_fn)(const shoal_vehicle *v, size_t count, const double *u, const double *T,
                        double *n, int *ret);

static void same_baseline(const shoal_vehicle *v, size_t count, const double *u, const double *T,
                          double *n, int *ret) {
    shoal_ctrl_thrust_to_rate_same_body(v, count, u, T, n, ret);
}

#ifdef TEST_X86
__attribute__((target("avx2"), flatten)) static void same_avx2(const shoal_vehicle *v, size_t count,
                                                               const double *u, const double *T,
                                                               double *n, int *ret) {
    shoal_ctrl_thrust_to_rate_same_body(v, count, u, T, n, ret);
}
#endif

static uint64_t rng_s = 0x7e57;
static double uniform(double lo, double hi) { /* splitmix64 */
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (double)(z >> 11) * 0x1.0p-53;
}

/* The demands: M pairs (u, T) per vehicle. */
enum { M = 3000 };
static double us[M], Ts[M];

/* The thrust at n_max, summed as thrust.c does (from 0, in propeller order). */
static double thrust_at_max(const shoal_vehicle *v, double u) {
    double T = 0.0;
    for (int i = 0; i < v->nprop && i < 2; i++) {
        double t, q;
        shoal_propeller_force(&v->prop[i], v->rho_kg_m3, u, shoal_ctrl_rate_max(v), &t, &q);
        T += t;
    }
    return T;
}

static void demands(const shoal_vehicle *v) {
    static const double u_special[] = {-3.0, -1.5, -0.0, 0.0,      1e-300, 1e-3,     0.7,
                                       1.5,  1.5,  3.0,  50.0,     1e6,    HUGE_VAL, -HUGE_VAL,
                                       NAN,  1.5,  1.5,  1.499999, 1.5,    2.0};
    const size_t nu = sizeof u_special / sizeof u_special[0];
    for (size_t i = 0; i < M; i++) {
        /* every third surge from the list (the dive-and-turn's 1.5 m/s among them), the rest
         * random in [−1, 4] m/s */
        const double u = i % 3 == 0 ? u_special[(i / 3) % nu] : uniform(-1.0, 4.0);
        const double th = thrust_at_max(v, u);
        const double top = isfinite(th) && th > 0.0 ? th : 50.0;
        double T;
        switch (i % 23) {
        case 0: T = -1.0; break;
        case 1: T = -0.0; break;
        case 2: T = 0.0; break;
        case 3: T = 5e-324; break; /* the smallest subnormal */
        case 4: T = 1e-12 * top; break;
        case 5: T = th; break; /* exactly the thrust at n_max: ret 0, n = n_max */
        case 6: T = nextafter(th, HUGE_VAL); break;
        case 7: T = nextafter(th, -HUGE_VAL); break;
        case 8: T = th * (1.0 - 1e-9); break;
        case 9: T = 2.0 * top; break;
        case 10: T = NAN; break;
        case 11: T = HUGE_VAL; break;
        case 12: T = -HUGE_VAL; break;
        case 13: T = uniform(0.0, 1e-3) * top; break;
        default: T = uniform(0.0, 1.0) * top; break;
        }
        us[i] = u;
        Ts[i] = T;
    }
}

static long lanes_checked, lanes_differ, lanes_iterated;

/* Every lane of fn's calls of `count` lanes over the demands (from several offsets, so each
 * demand meets every lane position and different neighbours) against the scalar function. */
static void compare(const char *vname, const char *fname, same_fn fn, const shoal_vehicle *v,
                    size_t count) {
    double n[M], n_ref;
    int ret[M];
    long differ = 0;
    for (size_t j0 = count > 1 && count < M / 2 ? count / 2 : 0; j0 + count <= M; j0 += count) {
        fn(v, count, us + j0, Ts + j0, n + j0, ret + j0);
        for (size_t j = j0; j < j0 + count; j++) {
            const int r = shoal_ctrl_thrust_to_rate(v, us[j], Ts[j], &n_ref);
            lanes_checked++;
            lanes_iterated += r == 0 && n_ref > 0.0 && n_ref < shoal_ctrl_rate_max(v);
            if (r != ret[j] || memcmp(&n_ref, &n[j], sizeof n_ref) != 0) {
                if (differ < 3)
                    fprintf(stderr,
                            "  %s, %s, count %zu, lane %zu (u %.17g, T %.17g): got n %.17g ret "
                            "%d, want n %.17g ret %d\n",
                            vname, fname, count, j - j0, us[j], Ts[j], n[j], ret[j], n_ref, r);
                differ++;
            }
        }
    }
    lanes_differ += differ;
    char what[200];
    snprintf(what, sizeof what, "%s, %s, %zu lanes a call: every lane's bits", vname, fname, count);
    CHECK_ABS((double)differ, 0.0, 0.0, what);
}

static void check_vehicle(const char *vname, const shoal_vehicle *v, int avx2) {
    demands(v);
    static const size_t counts[] = {1, 3, 4, 5, 63, 64};
    for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++) {
        compare(vname, "shoal_ctrl_thrust_to_rate_same", shoal_ctrl_thrust_to_rate_same, v,
                counts[c]);
        compare(vname, "baseline body", same_baseline, v, counts[c]);
#ifdef TEST_X86
        if (avx2) compare(vname, "AVX2 body", same_avx2, v, counts[c]);
#endif
    }
    (void)avx2;
    /* the compiled wrapper takes any count, in pieces of SHOAL_CTRL_LANES_MAX */
    compare(vname, "shoal_ctrl_thrust_to_rate_same", shoal_ctrl_thrust_to_rate_same, v, 200);
    compare(vname, "shoal_ctrl_thrust_to_rate_same", shoal_ctrl_thrust_to_rate_same, v, M);
}

static void load(const char *path, shoal_vehicle *v) {
    shoal_vehicle_def def;
    shoal_error err = {0};
    REQUIRE(shoal_vehicle_def_load(path, &def, &err) == SHOAL_OK &&
                shoal_vehicle_assemble(&def, v, &err) == SHOAL_OK,
            path);
}

/* An open-water propeller: D = 0.15 m, w_t = 0.2, 1500 rpm max, K_T's first nkt of kt. */
static void open_water(shoal_propeller *p, int nkt, const double *kt) {
    memset(p, 0, sizeof *p);
    p->diameter_m = 0.15;
    p->wake_fraction = 0.2;
    p->max_rpm = 1500.0;
    p->handedness = 1;
    p->nkt = nkt;
    for (int k = 0; k < nkt; k++) p->kt[k] = kt[k];
}

int main(void) {
    int avx2 = 0;
#ifdef TEST_X86
    __builtin_cpu_init();
    avx2 = __builtin_cpu_supports("avx2");
#endif
    if (!avx2)
        printf("test_thrust_lanes: no AVX2 on this CPU (or not x86-64 with GCC): the baseline "
               "copies only\n");

    const char *const *files = ctrl_vehicle_files;
    static shoal_vehicle v;
    for (size_t f = 0; f < sizeof ctrl_vehicle_files / sizeof ctrl_vehicle_files[0]; f++) {
        load(files[f], &v);
        REQUIRE(v.nprop >= 1, "the vehicle files have a propeller");
        check_vehicle(files[f], &v, avx2);
    }

    /* K_T of every length: 0 (no thrust at all: every positive demand saturates), a constant,
     * the catalogue's quadratic 0.4 − 0.3 J − 0.1 J², then higher terms of alternating sign
     * (the quadratic start is no longer the root: Newton steps, some halvings). Invented for
     * the test. */
    static const double kt[SHOAL_POLY_MAX] = {0.4, -0.3, -0.1, 0.08, -0.05, 0.03, -0.02, 0.01};
    char name[80];
    ctrl_remus(&v);
    for (int nkt = 0; nkt <= SHOAL_POLY_MAX; nkt++) {
        open_water(&v.prop[0], nkt, kt);
        snprintf(name, sizeof name, "K_T of %d coefficients", nkt);
        check_vehicle(name, &v, avx2);
    }
    /* A curve with strong wiggles in J (a made-up degree-7 polynomial): the thrust is not
     * monotone in n at low n, so the lanes' step counts differ widely. */
    static const double wiggle[SHOAL_POLY_MAX] = {0.5, -1.2, 2.0, -2.5, 1.8, -0.9, 0.3, -0.04};
    open_water(&v.prop[0], SHOAL_POLY_MAX, wiggle);
    check_vehicle("a wiggly K_T", &v, avx2);
    /* Windmilling: K_T < 0 at large J (the StarFish shape, steeper), at a slower motor. */
    static const double wind[3] = {0.3, -0.5, -0.4};
    open_water(&v.prop[0], 3, wind);
    v.prop[0].max_rpm = 900.0;
    check_vehicle("windmilling K_T", &v, avx2);
    /* No max rpm: n_max is the default 100 rev/s. */
    v.prop[0].max_rpm = 0.0;
    check_vehicle("no max rpm", &v, avx2);

    /* Two propellers, the first rated (REMUS's, 3000 rpm) and the second open water (1500 rpm:
     * n_max is the smaller), and the other way round. */
    ctrl_remus(&v);
    v.nprop = 2;
    open_water(&v.prop[1], 3, kt);
    check_vehicle("rated + open water", &v, avx2);
    const shoal_propeller rated = v.prop[0];
    v.prop[0] = v.prop[1];
    v.prop[1] = rated;
    check_vehicle("open water + rated", &v, avx2);
    /* Two open-water propellers, of different lengths. */
    open_water(&v.prop[1], 5, kt);
    v.prop[1].diameter_m = 0.1;
    check_vehicle("two open water", &v, avx2);

    /* A rated form without a rated rpm: no thrust (x = 0), no slope; and a negative X_prop. */
    ctrl_remus(&v);
    v.prop[0].rated_rpm = 0.0;
    check_vehicle("rated, no rated rpm", &v, avx2);
    ctrl_remus(&v);
    v.prop[0].x_prop_N = -3.86;
    check_vehicle("rated, negative X_prop", &v, avx2);

    /* No propeller: ret −1 and n = 0 in every lane. */
    ctrl_remus(&v);
    v.nprop = 0;
    check_vehicle("no propeller", &v, avx2);

    /* The demands did reach the iteration: most lanes with a rate strictly inside (0, n_max). */
    printf("test_thrust_lanes: %ld lanes checked (%ld iterated), %ld differ\n", lanes_checked,
           lanes_iterated, lanes_differ);
    CHECK(lanes_iterated > lanes_checked / 3, "most lanes iterate");
    return shoal_test_finish("control_test_thrust_lanes");
}
