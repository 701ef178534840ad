/* restoring.h — hydrostatic restoring force and moment g(η) (vehicle/MODEL.md §4, (5.21)).
 *
 *   f = (W − B) ĝ,   m = r_G × (W ĝ) − r_B × (B ĝ)
 *
 * with ĝ = R(q)ᵀ e_z, the earth's down axis in body axes, ĝ = (−sθ, cθ sφ, cθ cφ). Written out
 * this is (5.21):
 *   X = −(W−B)sθ            Y = (W−B)cθsφ            Z = (W−B)cθcφ
 *   K = (y_G W − y_B B)cθcφ − (z_G W − z_B B)cθsφ
 *   M = −(z_G W − z_B B)sθ − (x_G W − x_B B)cθcφ
 *   N = (x_G W − x_B B)cθsφ + (y_G W − y_B B)sθ
 * Taking ĝ from the quaternion (shoal_quat_down) keeps trigonometry out of the step.
 */
#ifndef SHOAL_TERM_RESTORING_H
#define SHOAL_TERM_RESTORING_H

/* W, B: weight and buoyancy, N. (xG, yG, zG), (xB, yB, zB): CG and CB, body frame, m (shoal's
 * body origin is the CB, so r_B = 0 there). down: ĝ, unit, body frame. tau: [X Y Z K M N] out. */
static inline void shoal_term_restoring(double W, double B, double xG, double yG, double zG,
                                        double xB, double yB, double zB, const double down[3],
                                        double tau[6]) {
    const double gx = down[0], gy = down[1], gz = down[2];
    const double net = W - B;
    const double mx = xG * W - xB * B, my = yG * W - yB * B, mz = zG * W - zB * B;
    tau[0] = net * gx;
    tau[1] = net * gy;
    tau[2] = net * gz;
    tau[3] = my * gz - mz * gy;
    tau[4] = mz * gx - mx * gz;
    tau[5] = mx * gy - my * gx;
}

#endif
