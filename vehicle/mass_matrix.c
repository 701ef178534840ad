/* mass_matrix.c — the constant 6×6 mass matrix M = M_RB + M_A and its inverse (vehicle/MODEL.md §3,
 * §9).
 *
 *   M_RB = [ m 𝟙₃      −m S(r_G) ]      (Fossen (3.42), general r_G, I_o the full inertia
 *          [ m S(r_G)   I_o      ]       about the body origin; S(a)b = a × b)
 *
 *   M_A  = −[ X_u̇  0    0    0    0    0   ]
 *           [ 0    Y_v̇  0    0    0    Y_ṙ ]
 *           [ 0    0    Z_ẇ  0    Z_q̇  0   ]
 *           [ 0    0    0    K_ṗ  0    0   ]
 *           [ 0    0    M_ẇ  0    M_q̇  0   ]
 *           [ 0    N_v̇  0    0    0    N_ṙ ]
 *
 * For physical data M is symmetric positive definite (kinetic energy ½νᵀMν > 0), so it is
 * checked symmetric and inverted by Cholesky (LAPACK dpotrf + dpotri), which fails exactly when
 * it is not positive definite. Assembly time only; the step uses mass_inverse.
 *
 * A surface craft (v->surface, vehicle/MODEL.md §9) moves in the plane ν = P ν_h, ν_h = (u, v, r),
 * P the 6×3 selection of those components: its equations are the model's surge, sway and yaw
 * rows with ẇ = ṗ = q̇ = 0, Pᵀ M P ν̇_h = Pᵀ τ (the heave, roll and pitch rows are taken up by the
 * constraint's reaction: the water holding the hull at the surface and level). So its
 * mass_inverse is P (Pᵀ M P)⁻¹ Pᵀ: the inverse of the (u, v, r) block, also symmetric positive
 * definite (a principal block of M), by the same Cholesky, in rows and columns u, v, r, zeros
 * elsewhere; ν̇ = mass_inverse τ then gives ẇ = ṗ = q̇ = 0 exactly.
 */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "shoal_vehicle.h"

shoal_status shoal_vehicle_mass_matrix(shoal_vehicle *v, shoal_error *err) {
    const double m = v->mass_kg;
    const double xg = v->rg_m[0], yg = v->rg_m[1], zg = v->rg_m[2];
    const double *Io = v->inertia_kgm2; /* <lapacke.h> pulls in <complex.h>, which defines I */
    const shoal_coeffs *c = &v->c;
    double M[36];
    memset(M, 0, sizeof M);

    for (int i = 0; i < 3; i++) M[6 * i + i] = m;
    /* upper right −m S(r_G), lower left m S(r_G) */
    M[0 * 6 + 4] = m * zg;
    M[0 * 6 + 5] = -m * yg;
    M[1 * 6 + 3] = -m * zg;
    M[1 * 6 + 5] = m * xg;
    M[2 * 6 + 3] = m * yg;
    M[2 * 6 + 4] = -m * xg;
    M[3 * 6 + 1] = -m * zg;
    M[3 * 6 + 2] = m * yg;
    M[4 * 6 + 0] = m * zg;
    M[4 * 6 + 2] = -m * xg;
    M[5 * 6 + 0] = -m * yg;
    M[5 * 6 + 1] = m * xg;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[(3 + i) * 6 + 3 + j] = Io[3 * i + j];

    M[0 * 6 + 0] -= c->Xudot;
    M[1 * 6 + 1] -= c->Yvdot;
    M[2 * 6 + 2] -= c->Zwdot;
    M[3 * 6 + 3] -= c->Kpdot;
    M[4 * 6 + 4] -= c->Mqdot;
    M[5 * 6 + 5] -= c->Nrdot;
    M[1 * 6 + 5] -= c->Yrdot;
    M[5 * 6 + 1] -= c->Nvdot;
    M[2 * 6 + 4] -= c->Zqdot;
    M[4 * 6 + 2] -= c->Mwdot;

    static const char *const nu_names[6] = {"u", "v", "w", "p", "q", "r"};
    double scale = 0.0;
    for (int k = 0; k < 36; k++) {
        if (!isfinite(M[k]))
            return shoal_error_set(err, SHOAL_ERR_NUMERIC, NULL, 0, 0,
                                   "vehicle '%s': mass matrix entry (%s,%s) is not finite (got %g)",
                                   v->name, nu_names[k / 6], nu_names[k % 6], M[k]);
        if (fabs(M[k]) > scale) scale = fabs(M[k]);
    }
    for (int i = 0; i < 6; i++)
        for (int j = i + 1; j < 6; j++)
            if (fabs(M[6 * i + j] - M[6 * j + i]) > 1e-9 * scale)
                return shoal_error_set(
                    err, SHOAL_ERR_NUMERIC, NULL, 0, 0,
                    "vehicle '%s': mass matrix M_RB + M_A is not symmetric: (%s,%s) = %.6g but "
                    "(%s,%s) = %.6g (check Y_rdot = N_vdot, Z_qdot = M_wdot, inertia products)",
                    v->name, nu_names[i], nu_names[j], M[6 * i + j], nu_names[j], nu_names[i],
                    M[6 * j + i]);

    /* The components inverted: all six, or a surface craft's u, v, r. */
    static const int all[6] = {0, 1, 2, 3, 4, 5}, plane[3] = {0, 1, 5};
    const int *idx = v->surface ? plane : all;
    const int nk = v->surface ? 3 : 6;
    /* Symmetric: row- and column-major are the same matrix. Cholesky of the lower triangle. */
    double A[36];
    for (int i = 0; i < nk; i++)
        for (int j = 0; j < nk; j++) A[nk * i + j] = M[6 * idx[i] + idx[j]];
    lapack_int info = LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', nk, A, nk);
    if (info > 0)
        return shoal_error_set(err, SHOAL_ERR_NUMERIC, NULL, 0, 0,
                               "vehicle '%s': mass matrix M_RB + M_A is not positive definite "
                               "(leading minor %d, diagonal (%s,%s) = %.6g)",
                               v->name, (int)info, nu_names[idx[info - 1]], nu_names[idx[info - 1]],
                               M[7 * idx[info - 1]]);
    if (info == 0) info = LAPACKE_dpotri_work(LAPACK_COL_MAJOR, 'L', nk, A, nk);
    if (info != 0)
        return shoal_error_set(err, SHOAL_ERR_NUMERIC, NULL, 0, 0,
                               "vehicle '%s': inverting the mass matrix failed (LAPACK info %d)",
                               v->name, (int)info);
    /* dpotri leaves the inverse in the lower triangle (column-major): mirror it. */
    double Minv[36];
    memset(Minv, 0, sizeof Minv);
    for (int j = 0; j < nk; j++)
        for (int i = j; i < nk; i++) {
            const double a = A[j * nk + i]; /* column j, row i */
            Minv[6 * idx[i] + idx[j]] = a;
            Minv[6 * idx[j] + idx[i]] = a;
        }
    memcpy(v->mass_matrix, M, sizeof M);
    memcpy(v->mass_inverse, Minv, sizeof Minv);
    return SHOAL_OK;
}
