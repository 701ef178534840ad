/* rigid_body.h — rigid-body Coriolis and centripetal terms −C_RB(ν)ν (Fossen (3.40), (3.44);
 * vehicle/MODEL.md §3, §9), for a general CG r_G and the full inertia tensor I_o about the body
  * origin.
 *
 * Newton–Euler about the origin O with ν₁ = (u, v, w), ω = (p, q, r):
 *   m[ν̇₁ + ω×ν₁ + ω̇×r_G + ω×(ω×r_G)] = f
 *   I_o ω̇ + ω×(I_o ω) + m r_G×(ν̇₁ + ω×ν₁) = m_o
 * The acceleration terms are M_RB ν̇ (3.42); the rest, moved to the right-hand side, is
 *   f_c = −m[ω×ν₁ + ω×(ω×r_G)]
 *   m_c = −[ω×(I_o ω) + m r_G×(ω×ν₁)]
 * which expands to every term of (3.40), e.g. X: m[vr − wq + x_G(q²+r²) − y_G pq − z_G pr].
 * These forces do no work: ν₁·f_c + ω·m_c = 0. They use the absolute ν, not ν_r.
 */
#ifndef SHOAL_TERM_RIGID_BODY_H
#define SHOAL_TERM_RIGID_BODY_H

/* m: mass, kg; rG: CG, body frame, m; I: inertia about the origin, row-major, kg·m². */
static inline void shoal_term_rigid_body(double m, const double rG[3], const double I[9],
                                         const double nu[6], double tau[6]) {
    const double u = nu[0], v = nu[1], w = nu[2], p = nu[3], q = nu[4], r = nu[5];
    const double xg = rG[0], yg = rG[1], zg = rG[2];
    /* a = ω×ν₁ */
    const double ax = q * w - r * v, ay = r * u - p * w, az = p * v - q * u;
    /* b = ω×r_G, c = ω×b */
    const double bx = q * zg - r * yg, by = r * xg - p * zg, bz = p * yg - q * xg;
    const double cx = q * bz - r * by, cy = r * bx - p * bz, cz = p * by - q * bx;
    /* h = I_o ω, e = ω×h */
    const double hx = I[0] * p + I[1] * q + I[2] * r;
    const double hy = I[3] * p + I[4] * q + I[5] * r;
    const double hz = I[6] * p + I[7] * q + I[8] * r;
    const double ex = q * hz - r * hy, ey = r * hx - p * hz, ez = p * hy - q * hx;
    /* g = r_G×a */
    const double gx = yg * az - zg * ay, gy = zg * ax - xg * az, gz = xg * ay - yg * ax;
    tau[0] = -m * (ax + cx);
    tau[1] = -m * (ay + cy);
    tau[2] = -m * (az + cz);
    tau[3] = -(ex + m * gx);
    tau[4] = -(ey + m * gy);
    tau[5] = -(ez + m * gz);
}

#endif
