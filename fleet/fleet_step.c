/* fleet_step.c — one step of every lane: guidance → control → actuators → RK4 → containment →
 * energy.
 *
 * The RK4 of a block of B lanes runs stage by stage, as shoal_vehicle_rk4 does per vehicle:
 *   k1 = f(x), k2 = f(x + h/2 k1), k3 = f(x + h/2 k2), k4 = f(x + h k3),
 *   x ← x + h/6 (k1 + 2k2 + 2k3 + k4), q ← q/|q|
 // clang-format off
 * with the sums formed in the same order (acc = k1; acc += 2k2; acc += 2k3; x + h/6 (acc + k4)),
 // clang-format on
 * so each lane's arithmetic is the reference's, operation for operation. f is vehicle/MODEL.md §9:
 *   ν̇ = (M_RB + M_A)⁻¹ (τ_res + τ_drag + τ_lift + τ_am + τ_thr + τ_rb),  η̇ from kinematics,
 * each τ the static-inline term of vehicle/shoal_terms.h, summed in that order (dynamics.c).
 *
 * Each stage is two loops over the block:
 *   propeller  scalar: shoal_term_propeller of the lane's configuration (its branches on the
 *              rated form and n = 0, and its Horner loop of run-time length, do not vectorise)
 *   derivative vectorised: every other term, the 6×6 product written out, the stage update.
 * The vectorised loop reads only local `const double *restrict` pointers, one per coefficient
 * (CONTRIBUTING.md §17.1: an array of coefficient pointers does not vectorise). It carries
 * `#pragma GCC ivdep` rather than `#pragma omp simd`: GCC 12 lowers `omp simd` before inlining
 * and turns the term functions' local arrays (nu_r[6], tau[6]) into per-lane "simd arrays" laid
 * out [lane][6], whose strided stores it then refuses ("not suitable for scatter store"); ivdep
 * asserts the same independence after inlining, where those arrays are plain registers.
 * The quaternion renormalisation (sqrt with errno semantics) and containment are a scalar pass.
 *
 * Instruction sets: the RK4 body is compiled three times (baseline, target("avx2"),
 * target("avx512f")) and picked at run time; -ffp-contract=off forbids FMA contraction and
 * nothing reassociates, so every width gives the same bits (tests/fleet/test_determinism.c).
 */
#include <math.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "../vehicle/control/fl_lanes.h"
#include "../vehicle/control/thrust_lanes.h"
#include "../vehicle/shoal_arc.h"
#include "../vehicle/shoal_terms.h"
#include "fleet_internal.h"

#if defined(__GNUC__) && !defined(__clang__)
#define SHOAL_FLEET_SIMD _Pragma("GCC ivdep")
#elif defined(__clang__)
#define SHOAL_FLEET_SIMD _Pragma("clang loop vectorize(assume_safety)")
#else
#define SHOAL_FLEET_SIMD _Pragma("omp simd")
#endif

#if defined(__GNUC__)
#define SHOAL_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define SHOAL_ALWAYS_INLINE inline
#endif

/* ---------------------------------------------------------------- propeller (scalar) */

/* τ_thr of every lane at stage input surge y_u: X and K of Σ_k shoal_term_thrust, summed from
 * 0 as dynamics.c does (Y, Z, M, N of the thrust are 0). */
static SHOAL_ALWAYS_INLINE void stage_propeller(const struct shoal_fleet *f, size_t b0, size_t nb,
                                                const double *restrict yu, double *restrict thr_X,
                                                double *restrict thr_K) {
    const uint32_t *restrict cfg = f->ln.config + b0;
    const uint8_t *restrict status = f->st.status + b0;
    const double *restrict nuc0 = f->ln.nuc + b0;
    const double *restrict n_rps = f->st.prop + b0;
    for (size_t i = 0; i < nb; i++) {
        double tx = 0.0, tk = 0.0;
        if (status[i] != SHOAL_FLEET_FROZEN) {
            const shoal_vehicle *v = &f->configs[cfg[i]]->veh.v;
            const double u_r = yu[i] - nuc0[i];
            for (int k = 0; k < v->nprop && k < 2; k++) {
                double T, Q, t6[6];
                shoal_term_propeller(&v->prop[k], v->rho_kg_m3, u_r, n_rps[i], &T, &Q);
                shoal_term_thrust(T, Q, t6);
                tx += t6[0];
                tk += t6[3];
            }
        }
        thr_X[i] = tx;
        thr_K[i] = tk;
    }
}

/* ---------------------------------------------------------------- derivative (vector) */

/* The lift term with the combined u-products (shoal_uprod_split with lift and added mass both
 * on gives lift the combined values and added mass zeros: dynamics.c with SHOAL_TERM_ALL). A
 * function of its own so the shoal_uprod temporaries are not locals of the vector loop. */
static SHOAL_ALWAYS_INLINE void lane_lift(double Yuv, double Yur, double Zuw, double Zuq,
                                          double Muw, double Muq, double Nuv, double Nur,
                                          double Yuudr, double Zuuds, double Muuds, double Nuudr,
                                          const double nu_r[6], double dr, double ds,
                                          double tau[6]) {
    const shoal_uprod comb = {Yuv, Yur, Zuw, Zuq, Muw, Muq, Nuv, Nur};
    const shoal_uprod am = {0, 0, 0, 0, 0, 0, 0, 0}; /* unused when both terms are on */
    shoal_uprod k_lift, k_am;
    shoal_uprod_split(&comb, &am, 1, 1, &k_lift, &k_am);
    shoal_term_lift(&k_lift, Yuudr, Zuuds, Muuds, Nuudr, nu_r, dr, ds, tau);
}

static SHOAL_ALWAYS_INLINE void lane_added_mass(double Xwq, double Xqq, double Xvr, double Xrr,
                                                double Ywp, double Ypq, double Zvp, double Zrp,
                                                double Mvp, double Mrp, double Nwp, double Npq,
                                                const double nu_r[6], double tau[6]) {
    const shoal_uprod comb = {0, 0, 0, 0, 0, 0, 0, 0}, am = {0, 0, 0, 0, 0, 0, 0, 0};
    shoal_uprod k_lift, k_am; /* k_am = zeros, as dynamics.c passes with every term on */
    shoal_uprod_split(&comb, &am, 1, 1, &k_lift, &k_am);
    shoal_term_added_mass(Xwq, Xqq, Xvr, Xrr, Ywp, Ypq, Zvp, Zrp, Mvp, Mrp, Nwp, Npq, &k_am, nu_r,
                          tau);
}

/* Local restrict pointers to component k of a model or state array, at the block's start. */
#define SHOAL_P(name, base, k) const double *restrict name = (base) + (size_t)(k)*cap + b0
#define SHOAL_PW(name, base, k) double *restrict name = (base) + (size_t)(k)*cap + b0
/* Slot k of scratch name (fleet_internal.h's SHOAL_FLEET_SCRATCH_TABLE). */
#define SHOAL_SCR(slot, k) (scr + (size_t)(SHOAL_FLEET_SCR_##slot + (k)) * B)
#define SHOAL_S(name, slot, k) double *restrict name = SHOAL_SCR(slot, k)
/* Component k of model column `col` in the block's model (the scratch's model slots, gathered by
 * run_block: lane i of the block at [i]). */
#define SHOAL_PM(name, col, k) \
    const double *restrict name = shoal_fleet_scratch_model(scr, B, SHOAL_FLEET_MD_##col + (k))

/* One RK4 stage (1..4) over lanes [b0, b0 + nb): reads the stage input (x for stage 1, the
 * scratch y otherwise), writes k into acc and the next stage input into y; stage 4 writes the
 * un-normalised new state into y. */
static SHOAL_ALWAYS_INLINE void stage_derivative(const struct shoal_fleet *f, double *scr,
                                                 size_t b0, size_t nb, int stage) {
    const size_t cap = f->cap, B = f->block;
    const double h = f->dt_s, h2 = 0.5 * f->dt_s;
    // clang-format off
    SHOAL_PM(W, W, 0); SHOAL_PM(Bu, B, 0); SHOAL_PM(mass, mass, 0);
    SHOAL_PM(rg0, rg, 0); SHOAL_PM(rg1, rg, 1); SHOAL_PM(rg2, rg, 2);
    SHOAL_PM(I0, inertia, 0); SHOAL_PM(I1, inertia, 1); SHOAL_PM(I2, inertia, 2);
    SHOAL_PM(I3, inertia, 3); SHOAL_PM(I4, inertia, 4); SHOAL_PM(I5, inertia, 5);
    SHOAL_PM(I6, inertia, 6); SHOAL_PM(I7, inertia, 7); SHOAL_PM(I8, inertia, 8);
    SHOAL_PM(Mi0, minv, 0); SHOAL_PM(Mi1, minv, 1); SHOAL_PM(Mi2, minv, 2);
    SHOAL_PM(Mi3, minv, 3); SHOAL_PM(Mi4, minv, 4); SHOAL_PM(Mi5, minv, 5);
    SHOAL_PM(Mi6, minv, 6); SHOAL_PM(Mi7, minv, 7); SHOAL_PM(Mi8, minv, 8);
    SHOAL_PM(Mi9, minv, 9); SHOAL_PM(Mi10, minv, 10); SHOAL_PM(Mi11, minv, 11);
    SHOAL_PM(Mi12, minv, 12); SHOAL_PM(Mi13, minv, 13); SHOAL_PM(Mi14, minv, 14);
    SHOAL_PM(Mi15, minv, 15); SHOAL_PM(Mi16, minv, 16); SHOAL_PM(Mi17, minv, 17);
    SHOAL_PM(Mi18, minv, 18); SHOAL_PM(Mi19, minv, 19); SHOAL_PM(Mi20, minv, 20);
    SHOAL_PM(Mi21, minv, 21); SHOAL_PM(Mi22, minv, 22); SHOAL_PM(Mi23, minv, 23);
    SHOAL_PM(Mi24, minv, 24); SHOAL_PM(Mi25, minv, 25); SHOAL_PM(Mi26, minv, 26);
    SHOAL_PM(Mi27, minv, 27); SHOAL_PM(Mi28, minv, 28); SHOAL_PM(Mi29, minv, 29);
    SHOAL_PM(Mi30, minv, 30); SHOAL_PM(Mi31, minv, 31); SHOAL_PM(Mi32, minv, 32);
    SHOAL_PM(Mi33, minv, 33); SHOAL_PM(Mi34, minv, 34); SHOAL_PM(Mi35, minv, 35);
    SHOAL_PM(Xuu, Xuu, 0); SHOAL_PM(Yvv, Yvv, 0); SHOAL_PM(Yrr, Yrr, 0);
    SHOAL_PM(Zww, Zww, 0); SHOAL_PM(Zqq, Zqq, 0); SHOAL_PM(Kpp, Kpp, 0);
    SHOAL_PM(Mww, Mww, 0); SHOAL_PM(Mqq, Mqq, 0); SHOAL_PM(Nvv, Nvv, 0);
    // clang-format on
    SHOAL_PM(Nrr, Nrr, 0);
    // clang-format off
    SHOAL_PM(Yuv, Yuv, 0); SHOAL_PM(Yur, Yur, 0); SHOAL_PM(Zuw, Zuw, 0);
    SHOAL_PM(Zuq, Zuq, 0); SHOAL_PM(Muw, Muw, 0); SHOAL_PM(Muq, Muq, 0);
    SHOAL_PM(Nuv, Nuv, 0); SHOAL_PM(Nur, Nur, 0);
    SHOAL_PM(Yuudr, Yuudr, 0); SHOAL_PM(Zuuds, Zuuds, 0); SHOAL_PM(Muuds, Muuds, 0);
    // clang-format on
    SHOAL_PM(Nuudr, Nuudr, 0);
    // clang-format off
    SHOAL_PM(Xwq, Xwq, 0); SHOAL_PM(Xqq, Xqq, 0); SHOAL_PM(Xvr, Xvr, 0);
    SHOAL_PM(Xrr, Xrr, 0); SHOAL_PM(Ywp, Ywp, 0); SHOAL_PM(Ypq, Ypq, 0);
    SHOAL_PM(Zvp, Zvp, 0); SHOAL_PM(Zrp, Zrp, 0); SHOAL_PM(Mvp, Mvp, 0);
    SHOAL_PM(Mrp, Mrp, 0); SHOAL_PM(Nwp, Nwp, 0); SHOAL_PM(Npq, Npq, 0);
    SHOAL_PM(Xudot, Xudot, 0); SHOAL_PM(Yvdot, Yvdot, 0); SHOAL_PM(Zwdot, Zwdot, 0);
    SHOAL_PM(Mwdot, Mwdot, 0); SHOAL_PM(Nvdot, Nvdot, 0);
    // clang-format on
    /* state x (the step's start), actuators (held over the step), current */
    // clang-format off
    SHOAL_P(x0, f->st.pos, 0); SHOAL_P(x1, f->st.pos, 1); SHOAL_P(x2, f->st.pos, 2);
    SHOAL_P(x3, f->st.quat, 0); SHOAL_P(x4, f->st.quat, 1); SHOAL_P(x5, f->st.quat, 2);
    // clang-format on
    SHOAL_P(x6, f->st.quat, 3);
    // clang-format off
    SHOAL_P(x7, f->st.nu, 0); SHOAL_P(x8, f->st.nu, 1); SHOAL_P(x9, f->st.nu, 2);
    SHOAL_P(x10, f->st.nu, 3); SHOAL_P(x11, f->st.nu, 4); SHOAL_P(x12, f->st.nu, 5);
    SHOAL_P(dr, f->st.fin, 0); SHOAL_P(ds, f->st.fin, 1);
    SHOAL_P(c0, f->ln.nuc, 0); SHOAL_P(c1, f->ln.nuc, 1); SHOAL_P(c2, f->ln.nuc, 2);
    SHOAL_P(c3, f->ln.nuc, 3); SHOAL_P(c4, f->ln.nuc, 4); SHOAL_P(c5, f->ln.nuc, 5);
    // clang-format on
    /* scratch */
    // clang-format off
    SHOAL_S(y0, y, 0); SHOAL_S(y1, y, 1); SHOAL_S(y2, y, 2); SHOAL_S(y3, y, 3);
    SHOAL_S(y4, y, 4); SHOAL_S(y5, y, 5); SHOAL_S(y6, y, 6); SHOAL_S(y7, y, 7);
    SHOAL_S(y8, y, 8); SHOAL_S(y9, y, 9); SHOAL_S(y10, y, 10); SHOAL_S(y11, y, 11);
    // clang-format on
    SHOAL_S(y12, y, 12);
    // clang-format off
    SHOAL_S(a0, acc, 0); SHOAL_S(a1, acc, 1); SHOAL_S(a2, acc, 2); SHOAL_S(a3, acc, 3);
    SHOAL_S(a4, acc, 4); SHOAL_S(a5, acc, 5); SHOAL_S(a6, acc, 6); SHOAL_S(a7, acc, 7);
    SHOAL_S(a8, acc, 8); SHOAL_S(a9, acc, 9); SHOAL_S(a10, acc, 10); SHOAL_S(a11, acc, 11);
    // clang-format on
    SHOAL_S(a12, acc, 12);
    // clang-format off
    SHOAL_S(thr_X, thr_X, 0); SHOAL_S(thr_K, thr_K, 0);
    // clang-format on

    SHOAL_FLEET_SIMD
    for (size_t i = 0; i < nb; i++) {
        const double x[SHOAL_NSTATE] = {x0[i], x1[i], x2[i], x3[i],  x4[i],  x5[i], x6[i],
                                        x7[i], x8[i], x9[i], x10[i], x11[i], x12[i]};
        double yv[SHOAL_NSTATE];
        if (stage == 1) {
            for (int j = 0; j < SHOAL_NSTATE; j++) yv[j] = x[j];
        } else {
            // clang-format off
            yv[0] = y0[i]; yv[1] = y1[i]; yv[2] = y2[i]; yv[3] = y3[i]; yv[4] = y4[i];
            yv[5] = y5[i]; yv[6] = y6[i]; yv[7] = y7[i]; yv[8] = y8[i]; yv[9] = y9[i];
            yv[10] = y10[i]; yv[11] = y11[i]; yv[12] = y12[i];
            // clang-format on
        }
        const double *quat = yv + 3, *nu = yv + 7;
        const double nu_c[6] = {c0[i], c1[i], c2[i], c3[i], c4[i], c5[i]};
        double nu_r[6];
        for (int j = 0; j < 6; j++) nu_r[j] = nu[j] - nu_c[j];

        double t_res[6], t_drag[6], t_lift[6], t_am[6], t_rb[6], down[3];
        shoal_quat_down(quat, down);
        shoal_term_restoring(W[i], Bu[i], rg0[i], rg1[i], rg2[i], 0.0, 0.0, 0.0, down, t_res);
        shoal_term_drag(Xuu[i], Yvv[i], Yrr[i], Zww[i], Zqq[i], Kpp[i], Mww[i], Mqq[i], Nvv[i],
                        Nrr[i], nu_r, t_drag);
        lane_lift(Yuv[i], Yur[i], Zuw[i], Zuq[i], Muw[i], Muq[i], Nuv[i], Nur[i], Yuudr[i],
                  Zuuds[i], Muuds[i], Nuudr[i], nu_r, dr[i], ds[i], t_lift);
        lane_added_mass(Xwq[i], Xqq[i], Xvr[i], Xrr[i], Ywp[i], Ypq[i], Zvp[i], Zrp[i], Mvp[i],
                        Mrp[i], Nwp[i], Npq[i], nu_r, t_am);
        double t_cur[6];
        shoal_term_current_inertia(Xudot[i], Yvdot[i], Zwdot[i], Mwdot[i], Nvdot[i], nu, nu_c,
                                   t_cur);
        for (int j = 0; j < 6; j++) t_am[j] += t_cur[j];
        const double t_thr[6] = {thr_X[i], 0.0, 0.0, thr_K[i], 0.0, 0.0};
        const double rG[3] = {rg0[i], rg1[i], rg2[i]};
        const double In[9] = {I0[i], I1[i], I2[i], I3[i], I4[i], I5[i], I6[i], I7[i], I8[i]};
        shoal_term_rigid_body(mass[i], rG, In, nu, t_rb);

        /* The one sum, in dynamics.c's order. */
        double tau[6];
        for (int j = 0; j < 6; j++)
            tau[j] = t_res[j] + t_drag[j] + t_lift[j] + t_am[j] + t_thr[j] + t_rb[j];

        double k[SHOAL_NSTATE];
        k[7] = Mi0[i] * tau[0] + Mi1[i] * tau[1] + Mi2[i] * tau[2] + Mi3[i] * tau[3] +
               Mi4[i] * tau[4] + Mi5[i] * tau[5];
        k[8] = Mi6[i] * tau[0] + Mi7[i] * tau[1] + Mi8[i] * tau[2] + Mi9[i] * tau[3] +
               Mi10[i] * tau[4] + Mi11[i] * tau[5];
        k[9] = Mi12[i] * tau[0] + Mi13[i] * tau[1] + Mi14[i] * tau[2] + Mi15[i] * tau[3] +
               Mi16[i] * tau[4] + Mi17[i] * tau[5];
        k[10] = Mi18[i] * tau[0] + Mi19[i] * tau[1] + Mi20[i] * tau[2] + Mi21[i] * tau[3] +
                Mi22[i] * tau[4] + Mi23[i] * tau[5];
        k[11] = Mi24[i] * tau[0] + Mi25[i] * tau[1] + Mi26[i] * tau[2] + Mi27[i] * tau[3] +
                Mi28[i] * tau[4] + Mi29[i] * tau[5];
        k[12] = Mi30[i] * tau[0] + Mi31[i] * tau[1] + Mi32[i] * tau[2] + Mi33[i] * tau[3] +
                Mi34[i] * tau[4] + Mi35[i] * tau[5];
        shoal_term_kinematics(quat, nu, k, k + 3);

        double acc[SHOAL_NSTATE], yn[SHOAL_NSTATE];
        if (stage == 1) {
            for (int j = 0; j < SHOAL_NSTATE; j++) {
                acc[j] = k[j];
                yn[j] = x[j] + h2 * k[j];
            }
        } else {
            const double a[SHOAL_NSTATE] = {a0[i], a1[i], a2[i], a3[i],  a4[i],  a5[i], a6[i],
                                            a7[i], a8[i], a9[i], a10[i], a11[i], a12[i]};
            for (int j = 0; j < SHOAL_NSTATE; j++) {
                if (stage == 4) {
                    yn[j] = x[j] + h / 6.0 * (a[j] + k[j]);
                    acc[j] = a[j];
                } else {
                    acc[j] = a[j] + 2.0 * k[j];
                    yn[j] = x[j] + (stage == 2 ? h2 : h) * k[j];
                }
            }
        }
        if (stage != 4) {
            // clang-format off
            a0[i] = acc[0]; a1[i] = acc[1]; a2[i] = acc[2]; a3[i] = acc[3]; a4[i] = acc[4];
            a5[i] = acc[5]; a6[i] = acc[6]; a7[i] = acc[7]; a8[i] = acc[8]; a9[i] = acc[9];
            a10[i] = acc[10]; a11[i] = acc[11]; a12[i] = acc[12];
            // clang-format on
        }
        // clang-format off
        y0[i] = yn[0]; y1[i] = yn[1]; y2[i] = yn[2]; y3[i] = yn[3]; y4[i] = yn[4];
        y5[i] = yn[5]; y6[i] = yn[6]; y7[i] = yn[7]; y8[i] = yn[8]; y9[i] = yn[9];
        y10[i] = yn[10]; y11[i] = yn[11]; y12[i] = yn[12];
        // clang-format on
    }
}

/* The new state from scratch y: a surface lane projected onto its plane and the quaternion
 * renormalised (as shoal_vehicle_rk4: shoal_vehicle_surface_project, then q /= |q| when
 * |q| > 0), stored for the lanes that are not frozen, and those that left the envelope frozen
 * (shoal_fleet_envelope). |q| is a scalar pass (sqrt keeps its errno semantics and does not
 * vectorise without -fno-math-errno) over the projected quaternion (a surface lane's x and y
 * parts taken as 0, as the reference zeroes them before its norm); the rest is a vector pass,
 * where the projection is a select per lane, then a scalar pass over the few lanes to freeze.
 * Dividing by 1 where |q| is 0 or NaN leaves q as the reference does; the projection's zeros
 * are the same whether they are written before the division (the reference) or after (here). */
static SHOAL_ALWAYS_INLINE void finish_body(const struct shoal_fleet *f, double *scr, size_t b0,
                                            size_t nb, uint64_t step) {
    const size_t cap = f->cap, B = f->block;
    const shoal_fleet_state_soa *S = &f->st; /* the arrays are the state: writable */
    // clang-format off
    SHOAL_S(y0, y, 0); SHOAL_S(y1, y, 1); SHOAL_S(y2, y, 2); SHOAL_S(y3, y, 3);
    SHOAL_S(y4, y, 4); SHOAL_S(y5, y, 5); SHOAL_S(y6, y, 6); SHOAL_S(y7, y, 7);
    SHOAL_S(y8, y, 8); SHOAL_S(y9, y, 9); SHOAL_S(y10, y, 10); SHOAL_S(y11, y, 11);
    // clang-format on
    SHOAL_S(y12, y, 12);
    // clang-format off
    SHOAL_S(qn, qn, 0); SHOAL_S(why, why, 0);
    // clang-format on
    const uint8_t *restrict surface = f->ln.surface + b0;
    for (size_t i = 0; i < nb; i++) {
        const double qx = surface[i] ? 0.0 : y4[i], qy = surface[i] ? 0.0 : y5[i];
        qn[i] = sqrt(y3[i] * y3[i] + qx * qx + qy * qy + y6[i] * y6[i]);
    }
    // clang-format off
    SHOAL_PW(x0, S->pos, 0); SHOAL_PW(x1, S->pos, 1); SHOAL_PW(x2, S->pos, 2);
    SHOAL_PW(x3, S->quat, 0); SHOAL_PW(x4, S->quat, 1); SHOAL_PW(x5, S->quat, 2);
    // clang-format on
    SHOAL_PW(x6, S->quat, 3);
    // clang-format off
    SHOAL_PW(x7, S->nu, 0); SHOAL_PW(x8, S->nu, 1); SHOAL_PW(x9, S->nu, 2);
    SHOAL_PW(x10, S->nu, 3); SHOAL_PW(x11, S->nu, 4); SHOAL_PW(x12, S->nu, 5);
    SHOAL_P(dr, S->fin, 0); SHOAL_P(ds, S->fin, 1); SHOAL_P(np, S->prop, 0);
    SHOAL_PM(sin_max, env_sin_pitch, 0); SHOAL_PM(v_max, env_speed, 0);
    // clang-format on
    const uint8_t *restrict status = S->status + b0;
    SHOAL_FLEET_SIMD
    for (size_t i = 0; i < nb; i++) {
        const double s = qn[i] > 0.0 ? qn[i] : 1.0;
        double x[SHOAL_NSTATE] = {y0[i], y1[i], y2[i], y3[i] / s, y4[i] / s, y5[i] / s, y6[i] / s,
                                  y7[i], y8[i], y9[i], y10[i],    y11[i],    y12[i]};
        shoal_vehicle_surface_project(surface[i] != 0, x);
        const int live = status[i] != SHOAL_FLEET_FROZEN;
        const int r = shoal_fleet_envelope(sin_max[i], v_max[i], x, dr[i], ds[i], np[i]);
        why[i] = live ? (double)r : 0.0;
        // clang-format off
        x0[i] = live ? x[0] : x0[i]; x1[i] = live ? x[1] : x1[i]; x2[i] = live ? x[2] : x2[i];
        x3[i] = live ? x[3] : x3[i]; x4[i] = live ? x[4] : x4[i]; x5[i] = live ? x[5] : x5[i];
        x6[i] = live ? x[6] : x6[i]; x7[i] = live ? x[7] : x7[i]; x8[i] = live ? x[8] : x8[i];
        x9[i] = live ? x[9] : x9[i]; x10[i] = live ? x[10] : x10[i];
        x11[i] = live ? x[11] : x11[i]; x12[i] = live ? x[12] : x12[i];
        // clang-format on
    }
    for (size_t j = 0; j < nb; j++) {
        if (why[j] == 0.0) continue;
        const size_t i = b0 + j;
        S->status[i] = SHOAL_FLEET_FROZEN;
        S->reason[i] = (uint8_t)why[j];
        S->t_frozen[i] = (double)(step + 1) * f->dt_s;
        f->bl.guid[i].status = SHOAL_MISSION_DIVERGED;
    }
}

/* The four stages of one block (stage 1's propeller reads x's surge, the others y's), then the
 * new state. */
static SHOAL_ALWAYS_INLINE void rk4_body(const struct shoal_fleet *f, double *scr, size_t b0,
                                         size_t nb, uint64_t step) {
    const size_t B = f->block;
    /* the stage input's surge u, and the propeller's force */
    double *y7 = SHOAL_SCR(y, 7), *thr_X = SHOAL_SCR(thr_X, 0), *thr_K = SHOAL_SCR(thr_K, 0);
    stage_propeller(f, b0, nb, f->st.nu + b0, thr_X, thr_K);
    stage_derivative(f, scr, b0, nb, 1);
    stage_propeller(f, b0, nb, y7, thr_X, thr_K);
    stage_derivative(f, scr, b0, nb, 2);
    stage_propeller(f, b0, nb, y7, thr_X, thr_K);
    stage_derivative(f, scr, b0, nb, 3);
    stage_propeller(f, b0, nb, y7, thr_X, thr_K);
    stage_derivative(f, scr, b0, nb, 4);
    finish_body(f, scr, b0, nb, step);
}

static void rk4_baseline(const struct shoal_fleet *f, double *scr, size_t b0, size_t nb,
                         uint64_t step) {
    rk4_body(f, scr, b0, nb, step);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SHOAL_FLEET_X86 1
__attribute__((target("avx2"), flatten)) static void
rk4_avx2(const struct shoal_fleet *f, double *scr, size_t b0, size_t nb, uint64_t step) {
    rk4_body(f, scr, b0, nb, step);
}
__attribute__((target("avx512f"), flatten)) static void
rk4_avx512(const struct shoal_fleet *f, double *scr, size_t b0, size_t nb, uint64_t step) {
    rk4_body(f, scr, b0, nb, step);
}
#endif

int shoal_fleet_isa_available(shoal_fleet_isa isa) {
    switch (isa) {
    case SHOAL_FLEET_ISA_AUTO:
    case SHOAL_FLEET_ISA_SSE2: return 1;
#ifdef SHOAL_FLEET_X86
    // clang-format off
    case SHOAL_FLEET_ISA_AVX2: __builtin_cpu_init(); return __builtin_cpu_supports("avx2");
    case SHOAL_FLEET_ISA_AVX512: __builtin_cpu_init(); return __builtin_cpu_supports("avx512f");
        // clang-format on
#endif
    default: return 0;
    }
}

shoal_fleet_isa shoal_fleet_isa_best(void) {
    if (shoal_fleet_isa_available(SHOAL_FLEET_ISA_AVX512)) return SHOAL_FLEET_ISA_AVX512;
    if (shoal_fleet_isa_available(SHOAL_FLEET_ISA_AVX2)) return SHOAL_FLEET_ISA_AVX2;
    return SHOAL_FLEET_ISA_SSE2;
}

const char *shoal_fleet_isa_name(shoal_fleet_isa isa) {
    switch (isa) {
    case SHOAL_FLEET_ISA_AUTO: return "auto";
    case SHOAL_FLEET_ISA_SSE2: return "sse2";
    case SHOAL_FLEET_ISA_AVX2: return "avx2";
    case SHOAL_FLEET_ISA_AVX512: return "avx512";
    }
    return "?";
}

shoal_fleet_rk4_fn shoal_fleet_rk4_kernel(shoal_fleet_isa isa) {
#ifdef SHOAL_FLEET_X86
    if (isa == SHOAL_FLEET_ISA_AVX512) return rk4_avx512;
    if (isa == SHOAL_FLEET_ISA_AVX2) return rk4_avx2;
#endif
    (void)isa;
    return rk4_baseline;
}

/* ---------------------------------------------------------------- the scalar parts */

/* The pitch and yaw of nc lanes from their quaternions' rows: shoal_quat_pitch's and
 * shoal_quat_yaw's expressions (vehicle/shoal_arc.h, plain arithmetic), so the same bits, in one
 * loop over the lanes that vectorises. Compiled for each instruction set as the RK4 is, and
 * picked by the fleet's (-ffp-contract=off: every width gives the same bits). */
static SHOAL_ALWAYS_INLINE void angles_body(const double *restrict qw, const double *restrict qx,
                                            const double *restrict qy, const double *restrict qz,
                                            size_t nc, double *restrict th, double *restrict psi) {
    SHOAL_FLEET_SIMD
    for (size_t j = 0; j < nc; j++) {
        th[j] = shoal_arc_pitch(qw[j], qx[j], qy[j], qz[j]);
        psi[j] = shoal_arc_yaw(qw[j], qx[j], qy[j], qz[j]);
    }
}

#define ANGLES_ARGS                                                                  \
    const double *restrict qw, const double *restrict qx, const double *restrict qy, \
        const double *restrict qz, size_t nc, double *restrict th, double *restrict psi
static void angles_baseline(ANGLES_ARGS) { angles_body(qw, qx, qy, qz, nc, th, psi); }
#ifdef SHOAL_FLEET_X86
__attribute__((target("avx2"), flatten)) static void angles_avx2(ANGLES_ARGS) {
    angles_body(qw, qx, qy, qz, nc, th, psi);
}
__attribute__((target("avx512f"), flatten)) static void angles_avx512(ANGLES_ARGS) {
    angles_body(qw, qx, qy, qz, nc, th, psi);
}
#endif

/* The angles of nc lanes from their quaternions' rows. */
static void chunk_angles(const struct shoal_fleet *f, const double *qw, const double *qx,
                         const double *qy, const double *qz, size_t nc, double *th, double *psi) {
    (void)f; /* its kernel choice, on x86 with GCC */
#ifdef SHOAL_FLEET_X86
    if (f->isa == SHOAL_FLEET_ISA_AVX512) {
        angles_avx512(qw, qx, qy, qz, nc, th, psi);
        return;
    }
    if (f->isa == SHOAL_FLEET_ISA_AVX2) {
        angles_avx2(qw, qx, qy, qz, nc, th, psi);
        return;
    }
#endif
    angles_baseline(qw, qx, qy, qz, nc, th, psi);
}

/* The thrust → rate inversions of a chunk of one vehicle's lanes (vehicle/control/thrust_lanes.h:
 * each lane shoal_ctrl_thrust_to_rate's bits), compiled for each instruction set as the RK4 is.
 * n is also the body's scratch: it must not overlap u or T. */
#define THRUST_ARGS                                                                        \
    const shoal_vehicle *v, size_t nc, const double *restrict u, const double *restrict T, \
        double *restrict n, int *restrict ret
static void thrust_baseline(THRUST_ARGS) {
    shoal_ctrl_thrust_to_rate_same_body(v, nc, u, T, n, ret);
}
#ifdef SHOAL_FLEET_X86
__attribute__((target("avx2"), flatten)) static void thrust_avx2(THRUST_ARGS) {
    shoal_ctrl_thrust_to_rate_same_body(v, nc, u, T, n, ret);
}
__attribute__((target("avx512f"), flatten)) static void thrust_avx512(THRUST_ARGS) {
    shoal_ctrl_thrust_to_rate_same_body(v, nc, u, T, n, ret);
}
#endif

static void chunk_thrust(const struct shoal_fleet *f, THRUST_ARGS) {
    (void)f; /* its kernel choice, on x86 with GCC */
#ifdef SHOAL_FLEET_X86
    if (f->isa == SHOAL_FLEET_ISA_AVX512) {
        thrust_avx512(v, nc, u, T, n, ret);
        return;
    }
    if (f->isa == SHOAL_FLEET_ISA_AVX2) {
        thrust_avx2(v, nc, u, T, n, ret);
        return;
    }
#endif
    thrust_baseline(v, nc, u, T, n, ret);
}

/* The feedback-linearisation laws of a chunk of one vehicle's lanes (vehicle/control/fl_lanes.h:
 * each lane shoal_ctrl_fl_prepare's and the _at laws' bits), compiled for each instruction set. */
#define FL_ARGS                                                                               \
    const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, int on_u, int on_z, int on_psi,     \
        size_t nc, const shoal_ctrl_fl_lanes_in *in, double *restrict T, double *restrict ds, \
        double *restrict dr
static void fl_baseline(FL_ARGS) {
    shoal_ctrl_fl_lanes_body(v, g, on_u, on_z, on_psi, nc, in, T, ds, dr);
}
#ifdef SHOAL_FLEET_X86
__attribute__((target("avx2"), flatten)) static void fl_avx2(FL_ARGS) {
    shoal_ctrl_fl_lanes_body(v, g, on_u, on_z, on_psi, nc, in, T, ds, dr);
}
__attribute__((target("avx512f"), flatten)) static void fl_avx512(FL_ARGS) {
    shoal_ctrl_fl_lanes_body(v, g, on_u, on_z, on_psi, nc, in, T, ds, dr);
}
#endif

static void chunk_fl(const struct shoal_fleet *f, FL_ARGS) {
    (void)f; /* its kernel choice, on x86 with GCC */
#ifdef SHOAL_FLEET_X86
    if (f->isa == SHOAL_FLEET_ISA_AVX512) {
        fl_avx512(v, g, on_u, on_z, on_psi, nc, in, T, ds, dr);
        return;
    }
    if (f->isa == SHOAL_FLEET_ISA_AVX2) {
        fl_avx2(v, g, on_u, on_z, on_psi, nc, in, T, ds, dr);
        return;
    }
#endif
    fl_baseline(v, g, on_u, on_z, on_psi, nc, in, T, ds, dr);
}

/* dst[j] = row[lane[j]] for the m active lanes of a chunk starting at lane c0 (dense: they
 * are c0, c0 + 1, …, a copy); returns dst. */
static inline double *row_gather(double *restrict dst, const double *restrict row,
                                 const size_t *lane, size_t c0, size_t m, int dense) {
    if (dense) {
        memcpy(dst, row + c0, m * sizeof *dst);
        return dst;
    }
    for (size_t j = 0; j < m; j++) dst[j] = row[lane[j]];
    return dst;
}

static inline void row_scatter(double *restrict row, const double *restrict src, const size_t *lane,
                               size_t m) {
    for (size_t j = 0; j < m; j++) row[lane[j]] = src[j];
}

/* Guidance and control of lanes [c0, c0 + nc) on a control step, nc ≤ SHOAL_CTRL_LANES_MAX, all
 * of one configuration (so of one vehicle and one controller design). The lanes' inputs are
 * gathered into rows, then each phase runs over all of them: the navigation's sensed values
 * (per lane), the angles (one vectorised loop), guidance (per lane; a schedule's setpoint once
 * per mission), then vehicle/control's phases for lanes of one design (shoal_ctrl_lanes_shape,
 * the feedback-linearisation laws, shoal_ctrl_lanes_begin, the thrust inversions vectorised over
 * the lanes, shoal_ctrl_lanes_end). Per lane, the calls' arithmetic and arguments are
 * shoal_fleet_lane_control's: the reference's bits. */
static void chunk_control(struct shoal_fleet *f, size_t c0, size_t nc, uint64_t step,
                          unsigned every) {
    enum { LM = SHOAL_CTRL_LANES_MAX };
    const size_t cap = f->cap;
    shoal_fleet_state_soa *S = &f->st;
    size_t lane[LM];
    size_t m = 0;
    for (size_t i = c0; i < c0 + nc; i++)
        if (S->status[i] != SHOAL_FLEET_FROZEN) lane[m++] = i;
    if (!m) return;
    const int dense = m == nc;
    const shoal_fleet_config *cf = f->configs[f->ln.config[c0]];
    const shoal_vehicle *v = &cf->veh.v;
    const shoal_ctrl_design *d = &cf->veh.design;
    const double dtc = (double)every * f->dt_s;

    /* the lanes' state (x's order: pos, quat, ν), actuators, current, altitude and setpoints:
     * rows of the m lanes, the fleet's own when the chunk has no frozen lane and nothing is
     * sensed, else copies */
    int nav = 0;
    if (f->nav_on)
        for (size_t j = 0; j < m; j++) nav |= f->ln.nav_mode[lane[j]] != SHOAL_NAV_TRUTH;
    double xb[SHOAL_NSTATE][LM], ab[3][LM], cb[6][LM], altb[LM], spb[3][LM], cmdb[3][LM];
    const double *x[SHOAL_NSTATE], *act[3], *nuc[6];
    double *alt, *sp[3], *cmd[3];
    for (int k = 0; k < SHOAL_NSTATE; k++) {
        const double *row = k < 3   ? S->pos + k * cap
                            : k < 7 ? S->quat + (k - 3) * cap
                                    : S->nu + (k - 7) * cap;
        x[k] = dense && !nav ? row + c0 : row_gather(xb[k], row, lane, c0, m, dense);
    }
    const double *arow[3] = {S->fin, S->fin + cap, S->prop};
    for (int k = 0; k < 3; k++)
        act[k] = dense ? arow[k] + c0 : row_gather(ab[k], arow[k], lane, c0, m, dense);
    for (int k = 0; k < 6; k++)
        nuc[k] = dense ? f->ln.nuc + k * cap + c0
                       : row_gather(cb[k], f->ln.nuc + k * cap, lane, c0, m, dense);
    alt = dense && !nav ? f->ln.altitude + c0
                        : row_gather(altb, f->ln.altitude, lane, c0, m, dense);
    for (int k = 0; k < 3; k++) {
        sp[k] = dense ? S->setpoint + k * cap + c0
                      : row_gather(spb[k], S->setpoint + k * cap, lane, c0, m, dense);
        cmd[k] = dense ? S->cmd + k * cap + c0 : cmdb[k];
    }

    /* guidance reads the estimated position; the inner loops the sensed depth, attitude, rates
     * and altitude (shoal_fleet_nav_sense); velocities stay the truth */
    if (nav)
        for (size_t j = 0; j < m; j++) {
            const size_t i = lane[j];
            if (f->ln.nav_mode[i] == SHOAL_NAV_TRUTH) continue;
            if (isnan(f->nv.est[i])) {
                /* the estimate starts at the true position at the lane's first step */
                f->nv.est[i] = S->pos[i];
                f->nv.est[cap + i] = S->pos[cap + i];
            }
            double xi[SHOAL_NSTATE];
            for (int k = 0; k < SHOAL_NSTATE; k++) xi[k] = xb[k][j];
            xi[0] = f->nv.est[i];
            xi[1] = f->nv.est[cap + i];
            shoal_fleet_nav_sense(f, i, step, xi, &alt[j]);
            for (int k = 0; k < SHOAL_NSTATE; k++) xb[k][j] = xi[k];
        }

    shoal_ctrl_lanes L;
    L.count = m;
    chunk_angles(f, x[3], x[4], x[5], x[6], m, L.th_rad, L.psi_rad); /* of the sensed attitude */

    /* the setpoints: a schedule's depends on its mission and the step only */
    const shoal_fleet_mission *sched = NULL;
    shoal_ctrl_setpoint sched_sp = {0, 0, 0};
    for (size_t j = 0; j < m; j++) {
        const size_t i = lane[j];
        if (S->manual[i]) continue;
        const shoal_fleet_mission *ms = &f->missions[f->ln.entry[i]];
        shoal_ctrl_setpoint s = {sp[0][j], sp[1][j], sp[2][j]};
        if (ms == sched) {
            s = sched_sp;
        } else {
            const double pos[3] = {x[0][j], x[1][j], x[2][j]};
            const double origin[2] = {f->ln.origin[i], f->ln.origin[cap + i]};
            shoal_fleet_lane_guidance(ms, step, f->dt_s, every, pos, alt[j], origin, &s,
                                      &f->bl.guid[i]);
            if (ms->kind != SHOAL_FLEET_WAYPOINTS && ms->schedule.n > 0) {
                sched = ms;
                sched_sp = s;
            }
        }
        sp[0][j] = s.u_m_s;
        sp[1][j] = s.z_m;
        sp[2][j] = s.psi_rad;
    }

    for (size_t j = 0; j < m; j++) L.s[j] = &f->bl.ctrl[lane[j]];
    L.z_m = x[2];
    for (size_t j = 0; j < m; j++) L.u_r_m_s[j] = x[7][j] - nuc[0][j];
    L.q_rad_s = x[11];
    L.r_rad_s = x[12];
    L.sp_u_m_s = sp[0];
    L.sp_z_m = sp[1];
    L.sp_psi_rad = sp[2];
    L.dr_rad = cmd[0];
    L.ds_rad = cmd[1];
    shoal_ctrl_lanes_shape(d, &L, dtc);
    const int fl_u = d->cfg.scheme[SHOAL_CTRL_SPEED] == SHOAL_CTRL_FL;
    const int fl_z = d->cfg.scheme[SHOAL_CTRL_DEPTH] == SHOAL_CTRL_FL;
    const int fl_psi = d->cfg.scheme[SHOAL_CTRL_HEADING] == SHOAL_CTRL_FL;
    if (fl_u || fl_z || fl_psi) {
        shoal_ctrl_fl_lanes_in in;
        for (int k = 0; k < SHOAL_NSTATE; k++) in.x[k] = x[k];
        for (int k = 0; k < 3; k++) in.act[k] = act[k];
        for (int k = 0; k < 6; k++) in.nu_c[k] = nuc[k];
        in.psi = L.psi_rad;
        in.u_d = sp[0];
        in.z_d = L.z_d_m;
        in.psi_d = L.psi_d_rad;
        chunk_fl(f, v, &d->cfg.fl, fl_u, fl_z, fl_psi, m, &in, L.fl_T_N, L.fl_ds_rad, L.fl_dr_rad);
    }
    shoal_ctrl_lanes_begin(d, v, &L, dtc);
    int tsat[LM];
    chunk_thrust(f, v, m, L.u_r_m_s, L.T_N, cmd[2], tsat);
    shoal_ctrl_lanes_end(d, &L, tsat, cmd[2], dtc);
    if (!dense)
        for (int k = 0; k < 3; k++) {
            row_scatter(S->setpoint + k * cap, sp[k], lane, m);
            row_scatter(S->cmd + k * cap, cmd[k], lane, m);
        }
}

/* The end of the run of lanes of lane i's configuration, at most `end`. */
static inline size_t config_run_end(const struct shoal_fleet *f, size_t i, size_t end) {
    const uint32_t c = f->ln.config[i];
    size_t k = i + 1;
    while (k < end && f->ln.config[k] == c) k++;
    return k;
}

/* x clamped to [−lim, lim], NaN kept: vehicle/actuators.c's clampd (a minimum then a maximum). */
static SHOAL_ALWAYS_INLINE double act_clamp(double x, double lim) {
    const double hi = lim < x ? lim : x;
    return -lim > hi ? -lim : hi;
}

/* shoal_actuators_step_with(v, …, dt, decay) on lanes [c0, c0 + nc), all of vehicle v, in one
 * loop over the lanes: its expressions, with its tests on v's limits (the same for every lane)
 * taken out of the loop; a frozen lane's values are written back unchanged. */
static SHOAL_ALWAYS_INLINE void actuators_body(struct shoal_fleet *f, const shoal_vehicle *v,
                                               double decay, size_t c0, size_t nc) {
    const size_t cap = f->cap;
    const uint8_t *restrict status = f->st.status + c0;
    double *restrict dr = f->st.fin + c0, *restrict ds = f->st.fin + cap + c0;
    double *restrict n = f->st.prop + c0;
    const double *restrict cr = f->st.cmd + c0, *restrict cs = f->st.cmd + cap + c0;
    const double *restrict cn = f->st.cmd + 2 * cap + c0;
    const double dmax = v->delta_max_rad, step = v->rate_max_rad_s * f->dt_s;
    const int fin_sat = dmax > 0.0, fin_rate = !(v->rate_max_rad_s <= 0.0);
    const int prop = v->nprop >= 1;
    const double nmax = prop ? v->prop[0].max_rpm / 60.0 : 0.0;
    const int prop_sat = prop && nmax > 0.0, prop_lag = prop && v->prop[0].tau_s > 0.0;
    SHOAL_FLEET_SIMD
    for (size_t j = 0; j < nc; j++) {
        const int live = status[j] != SHOAL_FLEET_FROZEN;
        const double tr = fin_sat ? act_clamp(cr[j], dmax) : cr[j];
        const double ts = fin_sat ? act_clamp(cs[j], dmax) : cs[j];
        const double r1 = fin_rate ? dr[j] + act_clamp(tr - dr[j], step) : tr;
        const double s1 = fin_rate ? ds[j] + act_clamp(ts - ds[j], step) : ts;
        const double tn = prop_sat ? act_clamp(cn[j], nmax) : cn[j];
        const double n1 = prop_lag ? tn + (n[j] - tn) * decay : tn;
        dr[j] = live ? r1 : dr[j];
        ds[j] = live ? s1 : ds[j];
        n[j] = live ? n1 : n[j];
    }
}

/* The battery's integration over the step just taken for lanes [c0, c0 + nc), all of vehicle
 * v: shoal_vehicle_prop_power (vehicle/terms/power.h: each propeller's shaft power over its
 * drive efficiency, summed from 0 in propeller order) at u_r = u − u_c and the shaft rate, by
 * its expressions with its per-propeller tests out of the loop, then the trapezoid from the
 * last step's power; a frozen lane's values are written back unchanged. */
static SHOAL_ALWAYS_INLINE void energy_body(struct shoal_fleet *f, const shoal_vehicle *v,
                                            size_t c0, size_t nc) {
    const double h = f->dt_s, hotel = v->hotel_W * h;
    const uint8_t *restrict status = f->st.status + c0;
    const double *restrict u = f->st.nu + c0, *restrict uc = f->ln.nuc + c0;
    const double *restrict n = f->st.prop + c0;
    double *restrict p_prop = f->en.p_prop + c0, *restrict e_prop = f->en.e_prop + c0;
    double *restrict e_hotel = f->en.e_hotel + c0;
    double P[SHOAL_CTRL_LANES_MAX];
    for (size_t j0 = 0; j0 < nc; j0 += SHOAL_CTRL_LANES_MAX) {
        const size_t m = nc - j0 < SHOAL_CTRL_LANES_MAX ? nc - j0 : SHOAL_CTRL_LANES_MAX;
        for (size_t j = 0; j < m; j++) P[j] = 0.0;
        for (int k = 0; k < v->nprop && k < 2; k++) {
            const shoal_propeller *p = &v->prop[k];
            const double eta = shoal_term_drive_efficiency(p);
            if (p->rated) {
                const double nr = p->rated_rpm / 60.0, c = SHOAL_TWO_PI * fabs(p->k_prop_Nm);
                SHOAL_FLEET_SIMD
                for (size_t j = 0; j < m; j++) {
                    const double nj = n[j0 + j], x = nr > 0.0 ? nj / nr : 0.0;
                    double Ps = c * nj * (x * fabs(x));
                    Ps = Ps > 0.0 ? Ps : 0.0;
                    P[j] += (nj == 0.0 ? 0.0 : Ps) / eta;
                }
            } else {
                const double D = p->diameter_m, w1 = 1.0 - p->wake_fraction;
                const double c = SHOAL_TWO_PI * v->rho_kg_m3 * D * D * D * D * D;
                const int nkq = p->nkq;
                SHOAL_FLEET_SIMD
                for (size_t j = 0; j < m; j++) {
                    const double nj = n[j0 + j];
                    const double J = w1 * (u[j0 + j] - uc[j0 + j]) / (nj * D);
                    double kq = 0.0;
                    for (int i = nkq - 1; i >= 0; i--) kq = kq * J + p->kq[i];
                    const double an = fabs(nj);
                    double Ps = c * kq * an * an * an;
                    Ps = Ps > 0.0 ? Ps : 0.0;
                    P[j] += (nj == 0.0 ? 0.0 : Ps) / eta;
                }
            }
        }
        SHOAL_FLEET_SIMD
        for (size_t j = 0; j < m; j++) {
            const size_t i = j0 + j;
            const int live = status[i] != SHOAL_FLEET_FROZEN;
            const double p1 = P[j], p0 = isnan(p_prop[i]) ? p1 : p_prop[i];
            const double e1 = e_prop[i] + 0.5 * h * (p0 + p1), eh = e_hotel[i] + hotel;
            e_prop[i] = live ? e1 : e_prop[i];
            p_prop[i] = live ? p1 : p_prop[i];
            e_hotel[i] = live ? eh : e_hotel[i];
        }
    }
}

#define RUN_ACT_ARGS \
    struct shoal_fleet *f, const shoal_vehicle *v, double decay, size_t c0, size_t nc
#define RUN_EN_ARGS struct shoal_fleet *f, const shoal_vehicle *v, size_t c0, size_t nc
static void actuators_baseline(RUN_ACT_ARGS) { actuators_body(f, v, decay, c0, nc); }
static void energy_baseline(RUN_EN_ARGS) { energy_body(f, v, c0, nc); }
#ifdef SHOAL_FLEET_X86
__attribute__((target("avx2"), flatten)) static void actuators_avx2(RUN_ACT_ARGS) {
    actuators_body(f, v, decay, c0, nc);
}
__attribute__((target("avx512f"), flatten)) static void actuators_avx512(RUN_ACT_ARGS) {
    actuators_body(f, v, decay, c0, nc);
}
__attribute__((target("avx2"), flatten)) static void energy_avx2(RUN_EN_ARGS) {
    energy_body(f, v, c0, nc);
}
__attribute__((target("avx512f"), flatten)) static void energy_avx512(RUN_EN_ARGS) {
    energy_body(f, v, c0, nc);
}
#endif

static void run_actuators(RUN_ACT_ARGS) {
#ifdef SHOAL_FLEET_X86
    if (f->isa == SHOAL_FLEET_ISA_AVX512) {
        actuators_avx512(f, v, decay, c0, nc);
        return;
    }
    if (f->isa == SHOAL_FLEET_ISA_AVX2) {
        actuators_avx2(f, v, decay, c0, nc);
        return;
    }
#endif
    actuators_baseline(f, v, decay, c0, nc);
}

static void run_energy(RUN_EN_ARGS) {
#ifdef SHOAL_FLEET_X86
    if (f->isa == SHOAL_FLEET_ISA_AVX512) {
        energy_avx512(f, v, c0, nc);
        return;
    }
    if (f->isa == SHOAL_FLEET_ISA_AVX2) {
        energy_avx2(f, v, c0, nc);
        return;
    }
#endif
    energy_baseline(f, v, c0, nc);
}

/* Guidance, control and actuators of lanes [b0, b0 + nb) at step `step`. */
static void block_control(struct shoal_fleet *f, size_t b0, size_t nb, uint64_t step) {
    const size_t cap = f->cap;
    const unsigned every = f->control_every ? f->control_every : 1;
    shoal_fleet_state_soa *S = &f->st;
    if (step % every == 0) {
        /* chunks of at most SHOAL_CTRL_LANES_MAX lanes of one configuration */
        for (size_t c0 = b0; c0 < b0 + nb;) {
            const size_t end = b0 + nb - c0 < SHOAL_CTRL_LANES_MAX ? b0 + nb
                                                                   : c0 + SHOAL_CTRL_LANES_MAX;
            const size_t c1 = config_run_end(f, c0, end);
            chunk_control(f, c0, c1 - c0, step, every);
            c0 = c1;
        }
    } else if (f->nav_on) {
        for (size_t i = b0; i < b0 + nb; i++)
            if (S->status[i] != SHOAL_FLEET_FROZEN && f->ln.nav_mode[i] != SHOAL_NAV_TRUTH &&
                isnan(f->nv.est[i])) {
                /* the estimate starts at the true position at the lane's first step */
                f->nv.est[i] = S->pos[i];
                f->nv.est[cap + i] = S->pos[cap + i];
            }
    }
    for (size_t c0 = b0; c0 < b0 + nb;) {
        const size_t c1 = config_run_end(f, c0, b0 + nb);
        const shoal_fleet_config *cf = f->configs[f->ln.config[c0]];
        run_actuators(f, &cf->veh.v, cf->prop_decay, c0, c1 - c0);
        c0 = c1;
    }
}

/* 1 if every lane of [b0, b0 + nb) is frozen (contained, or parked when its mission ended).
 * Such a block is asleep, as Box2D's sleeping bodies leave its solver: nothing in it changes
 * (frozen lanes keep their state, actuators and id; the stepper writes nothing to them and no
 * step can wake one), so it is skipped whole, with the same bits as stepping it. */
static int block_asleep(const struct shoal_fleet *f, size_t b0, size_t nb) {
    const uint8_t *status = f->st.status + b0;
    for (size_t i = 0; i < nb; i++)
        if (status[i] != SHOAL_FLEET_FROZEN) return 0;
    return 1;
}

/* The battery over the step just taken (scalar; compiled once, so the same bits for every
 * kernel): E_prop += h/2 (P_0 + P_1), the trapezoid between the power at the end of the last
 * step (p_prop: u_r = u − u_c and n then) and now, P_1 = P(u_r, n) (one propeller evaluation a
 // clang-format off
 * step; the first step takes P_0 = P_1); E_hotel += P_hotel h. Against the rate held over the
 // clang-format on
 * step, as the RK4 holds it, the left end lags the actuator by one step: O(h Δn), nothing at
 * a constant rate. A lane with a battery whose used energy reaches the capacity is frozen
 * (reason battery) at the end of this step. Lanes frozen before or during this step draw
 * nothing. */
static void block_energy(struct shoal_fleet *f, size_t b0, size_t nb, uint64_t step) {
    shoal_fleet_state_soa *S = &f->st;
    shoal_fleet_energy_soa *E = &f->en;
    for (size_t c0 = b0; c0 < b0 + nb;) {
        const size_t c1 = config_run_end(f, c0, b0 + nb);
        const shoal_vehicle *v = &f->configs[f->ln.config[c0]]->veh.v;
        run_energy(f, v, c0, c1 - c0);
        /* the lanes whose battery this step emptied (those frozen before are not counted) */
        const double cap_J = v->energy_J;
        if (cap_J > 0.0)
            for (size_t i = c0; i < c1; i++)
                if (S->status[i] != SHOAL_FLEET_FROZEN &&
                    E->e_prop[i] + E->e_hotel[i] + E->e_extra[i] >= cap_J) {
                    S->status[i] = SHOAL_FLEET_FROZEN;
                    S->reason[i] = SHOAL_FLEET_REASON_BATTERY;
                    S->t_frozen[i] = (double)(step + 1) * f->dt_s;
                    f->bl.guid[i].status = SHOAL_MISSION_FAILED;
                }
        c0 = c1;
    }
}

/* The block's model, lanes [b0, b0 + nb), into the scratch's model slots
 * (shoal_fleet_scratch_model, lane i − b0 at [i − b0]) from each lane's configuration, once per
 * call: the
 * RK4 of every step of the call reads it there. A block of one configuration c gets c's values
 * in all B lanes, and the slots are tagged c + 1 (model_of): a thread's next block of the same
 * configuration, the usual case (lanes of a group are consecutive), finds them already there
 * (a configuration never changes once added; a restore, which replaces the set, clears the tags:
 * shoal_fleet_model_forget). A block of several is gathered lane by lane, untagged. */
static void block_model(const struct shoal_fleet *f, double *scr, size_t b0, size_t nb) {
    const size_t B = f->block;
    const uint32_t *restrict cfg = f->ln.config + b0;
    double *tag = shoal_fleet_scratch_model_of(scr, B);
    const uint32_t c0 = cfg[0];
    int one = 1;
    for (size_t i = 1; i < nb; i++) one &= cfg[i] == c0;
    if (one) {
        if (tag[0] == (double)c0 + 1.0) return;
        const double *v = f->configs[c0]->model;
        for (size_t s = 0; s < SHOAL_FLEET_MODEL_SLOTS; s++) {
            const double x = v[s];
            double *restrict d = shoal_fleet_scratch_model(scr, B, s);
            for (size_t i = 0; i < B; i++) d[i] = x;
        }
        tag[0] = (double)c0 + 1.0;
        return;
    }
    for (size_t i = 0; i < nb; i++) {
        const double *v = f->configs[cfg[i]]->model;
        for (size_t s = 0; s < SHOAL_FLEET_MODEL_SLOTS; s++)
            shoal_fleet_scratch_model(scr, B, s)[i] = v[s];
    }
    tag[0] = 0.0;
}

/* Block b, clipped to the step range: lanes [max(b·B, first), min((b+1)·B, end)). A lane's
 * arithmetic does not depend on where in a block it sits, so a clipped block gives its lanes
 * the same bits as the whole one. `hook` (NULL: none) runs on the block's lanes with the state
 * at each step index of the call, before that step's control, and once more after the last
 * step (fleet_internal.h, shoal_fleet_step_with): the world's queries, on lanes already in
 * cache. */
static void run_block(struct shoal_fleet *f, double *scr, size_t b, unsigned nsteps,
                      shoal_fleet_block_hook hook, void *ctx) {
    size_t b0 = b * f->block, b1 = b0 + f->block;
    if (b0 < f->range_first) b0 = f->range_first;
    if (b1 > f->range_end) b1 = f->range_end;
    if (b1 <= b0) return;
    const size_t nb = b1 - b0;
    if (block_asleep(f, b0, nb)) return;
    block_model(f, scr, b0, nb);
    for (unsigned s = 0; s < nsteps; s++) {
        const uint64_t step = f->step + s;
        if (hook) hook(ctx, f, b0, nb, step);
        block_control(f, b0, nb, step);
        f->rk4(f, scr, b0, nb, step);
        block_energy(f, b0, nb, step);
        if (f->nav_on) shoal_fleet_nav_block(f, b0, nb, step);
    }
    if (hook) hook(ctx, f, b0, nb, f->step + nsteps);
}

void shoal_fleet_step_with(struct shoal_fleet *f, unsigned nsteps, shoal_fleet_block_hook hook,
                           void *ctx) {
    if (nsteps == 0) return;
    const long bfirst = (long)(f->range_first / f->block);
    const long bend = (long)((f->range_end + f->block - 1) / f->block);
    if (f->nthreads <= 1 || bend - bfirst <= 1) {
        for (long b = bfirst; b < bend; b++) run_block(f, f->scratch, (size_t)b, nsteps, hook, ctx);
    } else {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(f->nthreads)
        for (long b = bfirst; b < bend; b++)
            run_block(f, shoal_fleet_scratch_of(f, omp_get_thread_num()), (size_t)b, nsteps, hook,
                      ctx);
#else
        for (long b = bfirst; b < bend; b++) run_block(f, f->scratch, (size_t)b, nsteps, hook, ctx);
#endif
    }
    f->step += nsteps;
}

void shoal_fleet_step(shoal_fleet *f, unsigned nsteps) {
    shoal_fleet_step_with(f, nsteps, NULL, NULL);
}
