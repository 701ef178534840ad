/* ctrl_vehicles.h — vehicles built by hand from published coefficients, for the control tests
 * (no assembly, no files: the control code reads only the fields set here).
 *
 * REMUS 100 as printed by T. Prestero, "Verification of a six-degree of freedom simulation model
 * for the REMUS autonomous underwater vehicle", MIT/WHOI 2001, Tables 2.3–2.6 and Appendix B
 * (as printed there): W = 299 N, B = 306 N, m = W/g = 30.48 kg,
 * z_G = +0.0196 m, I_xx = 0.177, I_yy = I_zz = 3.45 kg·m², coefficients below.
 */
#ifndef CTRL_VEHICLES_H
#define CTRL_VEHICLES_H

#include <stdint.h>
#include <string.h>

#include "vehicle/shoal_vehicle.h"

/* A test's uniform draw in [lo, hi) from its own state *rng (xorshift64*, 53 bits). */
static inline double ctrl_uni(uint64_t *rng, double lo, double hi) {
    *rng ^= *rng >> 12;
    *rng ^= *rng << 25;
    *rng ^= *rng >> 27;
    const uint64_t r = *rng * 0x2545f4914f6cdd1dULL;
    return lo + (hi - lo) * (double)(r >> 11) * (1.0 / 9007199254740992.0);
}

/* The shipped vehicles the lane-wise control tests run over: the five StarFish configurations,
 * REMUS with its open-water curves and in Prestero's rated form (run from the repository root). */
static const char *const ctrl_vehicle_files[7] = {"vehicle/starfish_ctd.yaml",
                                                  "vehicle/starfish_sidescan.yaml",
                                                  "vehicle/starfish_sonar.yaml",
                                                  "vehicle/starfish_long.yaml",
                                                  "vehicle/starfish_modem.yaml",
                                                  "vehicle/remus100.yaml",
                                                  "vehicle/remus100_prestero.yaml"};

static inline void ctrl_remus(shoal_vehicle *v) {
    memset(v, 0, sizeof *v);
    strcpy(v->name, "remus-prestero");
    v->rho_kg_m3 = 1030.0;
    v->g_m_s2 = 9.81;
    v->weight_N = 299.0;
    v->buoyancy_N = 306.0;
    v->mass_kg = 299.0 / 9.81; /* 30.48 kg */
    v->rg_m[2] = 0.0196;
    v->inertia_kgm2[0] = 0.177;
    v->inertia_kgm2[4] = 3.45;
    v->inertia_kgm2[8] = 3.45;
    shoal_coeffs *c = &v->c;
    // clang-format off
    c->Xuu = -1.62;  c->Xudot = -0.930; c->Xwq = -35.5; c->Xqq = -1.93; c->Xvr = 35.5;
    // clang-format on
    c->Xrr = -1.93;
    // clang-format off
    c->Yvv = -1.31e3; c->Yrr = 0.632; c->Yuv = -28.6; c->Yvdot = -35.5; c->Yrdot = 1.93;
    c->Yur = 5.22; c->Ywp = 35.5; c->Ypq = 1.93; c->Yuudr = 9.64;
    c->Zww = -1.31e2; c->Zqq = -0.632; c->Zuw = -28.6; c->Zwdot = -35.5; c->Zqdot = -1.93;
    c->Zuq = -5.22; c->Zvp = -35.5; c->Zrp = 1.93; c->Zuuds = -9.64;
    c->Kpp = -0.130; c->Kpdot = -0.0704;
    c->Mww = 3.18; c->Mqq = -188.0; c->Muw = 24.0; c->Mwdot = -1.93; c->Mqdot = -4.88;
    c->Muq = -2.00; c->Mvp = -1.93; c->Mrp = 4.86; c->Muuds = -6.15;
    c->Nvv = -3.18; c->Nrr = -94.0; c->Nuv = -24.0; c->Nvdot = 1.93; c->Nrdot = -4.88;
    c->Nur = -2.00; c->Nwp = -1.93; c->Npq = -4.86; c->Nuudr = -6.15;
    // clang-format on
    v->has_fins = 1;
    v->x_fin_m = -0.638;
    v->delta_max_rad = 13.6 * 3.14159265358979323846 / 180.0;
    /* Propeller in Prestero's rated form (sec. 4.6): X_prop = 3.86 N, K_prop = −0.543 N·m at
     * 1500 rpm. max_rpm is not published; 3000 rpm (4× the rated thrust) is this test's choice. */
    v->nprop = 1;
    v->prop[0].rated = 1;
    v->prop[0].x_prop_N = 3.86;
    v->prop[0].k_prop_Nm = -0.543;
    v->prop[0].rated_rpm = 1500.0;
    v->prop[0].max_rpm = 3000.0;
    v->prop[0].handedness = 1;
    v->x_prop_m[0] = -0.721;
}

/* The mass matrix M_RB + M_A and its inverse, from the fields above (after any variant has
 * changed them): the dynamics needs them, the simplified subsystems do not. */
static inline int ctrl_finish(shoal_vehicle *v) {
    shoal_error err;
    return shoal_vehicle_mass_matrix(v, &err) == SHOAL_OK;
}

/* Variants that stress the LQR property |K| = 1 on z and ψ "for any vehicle": numbers invented
 * for the test (no published source), chosen to change every entry of A and B. */
static inline void ctrl_variant_unstable_pitch(shoal_vehicle *v) {
    ctrl_remus(v);
    strcpy(v->name, "cg-above-cb");
    v->rg_m[2] = -0.03; /* CG above CB: M_θ > 0, open-loop unstable in pitch */
    v->c.Muq = 1.5;     /* and negative pitch damping */
    v->c.Nur = 0.8;     /* and negative yaw damping */
}

static inline void ctrl_variant_long(shoal_vehicle *v) {
    ctrl_remus(v);
    strcpy(v->name, "long-heavy");
    v->mass_kg = 80.0;
    v->weight_N = 80.0 * 9.81;
    v->rg_m[2] = 0.012;
    v->inertia_kgm2[4] = 21.0;
    v->inertia_kgm2[8] = 20.5;
    v->c.Xuu = -3.1;
    v->c.Xudot = -2.4;
    v->c.Mqdot = -15.2;
    v->c.Nrdot = -14.9;
    v->c.Muq = -9.7;
    v->c.Nur = -8.8;
    v->c.Muuds = -17.3;
    v->c.Nuudr = -16.1;
}

#endif
