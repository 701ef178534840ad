/* fleet_nav.c — what each vehicle measures and what it believes: the sensor models of its suite
 * (the union of its modules' sensors:, vehicle/assemble.c) and an extended Kalman filter per lane.
 *
 * State per lane (fleet_internal.h's navigation table): x = (x̂, ŷ, b̂_ψ, ĉ_N, ĉ_E, ŝ), the
 * estimated horizontal position NED, the AHRS's heading bias, the water current and the velocity
 * sensor's scale-factor error, and its covariance P.
 * The bias state is what keeps the filter honest: a constant heading error b turns every
 * displacement, so the error grows as b × the net displacement, which white heading noise in Q
 * cannot describe (the filter would report decimetres against metres of error). The current
 * state does the same for the unknown current without bottom lock (error c t, not c sqrt(t)),
 * the scale state for the along-track error s × distance. The scale belongs to the velocity
 * source in use (DVL, or the propeller's speed estimate): when the source changes, ŝ restarts
 * at 0 with the new source's prior, uncorrelated.
 * Every nav_every steps (the DVL's rate, else the control rate), after the step, from the state
 * at the step's end:
 *   velocity   shoal_nav_dvl: bottom lock, water track or the speed through the water
 *   heading    δψ = b_ψ + σ_ψ n: the AHRS's error (the lane's constant bias plus white noise)
 *   predict    shoal_nav_predict over Δt = nav_every·dt (a rectangle rule on the sample)
 *   GPS        EKF only, a GPS in the suite, within 0.5 m of the surface for at least the time to
 *              first fix, one fix per 1/rate: z = p + σ_g n, shoal_nav_fix_update
 *   LBL        EKF only, a modem, transponders set: every lbl_every steps one range to each,
 *              r = |p − a| + σ_r n, shoal_nav_range_update
 *   statistics |p̂ − p| (largest, ∫²), the true distance over ground ∫|v_NE| dt
 * Between steps the caller may fuse cooperative ranges (shoal_fleet_nav_range) and relayed USBL
 * fixes (shoal_fleet_nav_fix), each at its arrival. Delays: a one-way-travel-time range relates
 * the sender at its time stamp to the receiver at arrival, which is what the broadcast carries,
 * so it is fused at arrival without approximation of the geometry; what is approximated is the
 * sender's error, taken as independent of the receiver's (its covariance inflates R, the cross-
 * covariance of two vehicles that ranged before is ignored). A USBL fix measured at t_m and
 * relayed is carried forward by the estimated velocity over the delay, its variance inflated by
 * the dead-reckoning error of that interval (shoal_fleet_nav_fix); no past state is re-run.
 * The inner loops (block_control, at each control step) read the sensors, not the truth
 * (shoal_fleet_nav_sense): depth from the depth sensor, attitude from the AHRS (with the same
 * constant heading bias the filter estimates), body rates from the gyro if there is one,
 * altitude from the altimeter if there is one; each with its own draws (NAV_SENSE_*).
 * Noise: shoal_nav_normal(shoal_nav_key(seed, lane, step), sensor), counter-based, so a lane's
 * draws depend on nothing but its seed, its index, the sensor and the step: any thread count
 * gives the same bits. One key (three splitmix64 rounds) serves every draw of a lane's sample or
 * sense call, and each draw is a ziggurat (mostly one more round, a table look-up and a compare)
 * instead of a Box–Muller pair's log, sqrt and cos.
 */
#include <math.h>
#include <string.h>

#include "fleet_internal.h"
#include "nav_ziggurat.h"
#include "shoal_math.h"

/* sensor indices of the noise draws; ranges to transponder k draw NAV_LBL + k, cooperative
 * ranges NAV_RANGE + the sender's lane (mod 2^24) */
enum {
    NAV_DVL_U = 0,
    NAV_DVL_V = 1,
    NAV_DVL_W = 2,
    NAV_HEADING = 3,
    NAV_GPS_X = 4,
    NAV_GPS_Y = 5,
    NAV_BIAS = 6,
    NAV_DEPTH = 7,
    NAV_USBL_X = 8,
    NAV_USBL_Y = 9,
    NAV_SENSE_DEPTH = 10, /* what the inner loops read (shoal_fleet_nav_sense), per control step */
    NAV_SENSE_ROLL = 11,
    NAV_SENSE_PITCH = 12,
    NAV_SENSE_HEADING = 13,
    NAV_SENSE_GYRO = 14, /* 14, 15, 16: p, q, r */
    NAV_SENSE_ALT = 17,
    NAV_LBL = 64,
    NAV_RANGE = 1u << 24
};
#define NAV_NX SHOAL_NAV_NX
#define PI_(i, j) SHOAL_NAV_PIDX(i, j)

const char *shoal_nav_mode_name(int mode) {
    switch (mode) {
    case SHOAL_NAV_TRUTH: return "truth";
    case SHOAL_NAV_DEAD_RECKONING: return "dead_reckoning";
    case SHOAL_NAV_EKF: return "ekf";
    }
    return "?";
}

const char *shoal_nav_aid_name(unsigned bit) {
    switch (bit) {
    case SHOAL_NAV_AID_GPS: return "gps";
    case SHOAL_NAV_AID_LBL: return "lbl";
    case SHOAL_NAV_AID_USBL: return "usbl";
    case SHOAL_NAV_AID_RANGING: return "ranging";
    }
    return NULL;
}

uint64_t shoal_nav_key(uint64_t seed, uint64_t lane, uint64_t step) {
    uint64_t k = seed;
    uint64_t h = shoal_splitmix64(&k);
    k = h ^ lane;
    h = shoal_splitmix64(&k);
    k = h ^ step;
    return shoal_splitmix64(&k);
}

/* The ziggurat (Marsaglia & Tsang, J. Stat. Software 5(8), 2000; nav_ziggurat.h's layers) on the
 * splitmix64 stream that starts at key ^ sensor. Each try takes one 64-bit word b: its low 8 bits
 * pick layer i, its top 53 an independent u ∈ [−1, 1) (Doornik, "An improved ziggurat method to
 * generate normal random samples", 2005: layer and value from disjoint bits), x = u x_i.
 *   |x| < x_{i+1}     inside the layer's box under the curve: x (≈ 98.5 % of tries)
 *   i = 0, |x| ≥ r    the tail beyond r (Marsaglia 1964): ξ = −ln U₁ / r, η = −ln U₂ until
 *                     2η ≥ ξ², then ±(r + ξ)
 *   1 ≤ i             the wedge: x if f_i + U (f_{i+1} − f_i) < exp(−x²/2), else a new try.
 * Exact up to rounding; the draws a try takes depend only on the key and sensor, so the result
 * is as counter-based as the key. */
double shoal_nav_normal(uint64_t key, unsigned sensor) {
    uint64_t k = key ^ (uint64_t)sensor;
    for (;;) {
        const uint64_t b = shoal_splitmix64(&k);
        const unsigned i = (unsigned)(b & 0xFFu);
        const double u = (double)(b >> 11) * 0x1.0p-52 - 1.0;
        const double x = u * shoal_zig_x[i];
        if (fabs(x) < shoal_zig_x[i + 1]) return x;
        if (i == 0) {
            double xi, eta;
            do {
                /* 1 − U ∈ (0, 1]: the logarithm is defined */
                xi = -log(1.0 - shoal_splitmix64_unit(&k)) / SHOAL_ZIG_R;
                eta = -log(1.0 - shoal_splitmix64_unit(&k));
            } while (eta + eta < xi * xi);
            return u < 0.0 ? -(SHOAL_ZIG_R + xi) : SHOAL_ZIG_R + xi;
        }
        const double y = shoal_zig_f[i] +
                         shoal_splitmix64_unit(&k) * (shoal_zig_f[i + 1] - shoal_zig_f[i]);
        if (y < exp(-0.5 * x * x)) return x;
    }
}

double shoal_nav_gauss(uint64_t seed, uint64_t lane, unsigned sensor, uint64_t step) {
    return shoal_nav_normal(shoal_nav_key(seed, lane, step), sensor);
}

int shoal_nav_dvl(const shoal_sensor_suite *s, const double nu[3], const double nuc[3],
                  double altitude_m, const double n[3], double v_out[3]) {
    if (s->has & SHOAL_SENSOR_DVL) {
        const int lock = altitude_m >= s->dvl_range_min_m && altitude_m <= s->dvl_range_max_m;
        if (lock || s->dvl_beyond == SHOAL_DVL_BEYOND_WATER_TRACK) {
            for (int k = 0; k < 3; k++) {
                const double v = lock ? nu[k] : nu[k] - nuc[k];
                v_out[k] = (1.0 + s->dvl_scale) * v + s->dvl_sigma_m_s * n[k];
            }
            return lock ? 2 : 1;
        }
    }
    const int sp = (s->has & SHOAL_SENSOR_SPEED) != 0;
    v_out[0] = sp ? (1.0 + s->speed_scale) * (nu[0] - nuc[0]) + s->speed_sigma_m_s * n[0]
                  : nu[0] - nuc[0];
    v_out[1] = 0.0;
    v_out[2] = 0.0;
    return 0;
}

static void unpack(const double P[SHOAL_NAV_NP], double M[NAV_NX][NAV_NX]) {
    for (int i = 0; i < NAV_NX; i++)
        for (int j = i; j < NAV_NX; j++) M[i][j] = M[j][i] = P[PI_(i, j)];
}

void shoal_nav_predict(double x[NAV_NX], double P[SHOAL_NAV_NP], const double q[4],
                       const double v_b[3], double dpsi_rad, double dt_s, double sigma_v_m_s,
                       double sigma_psi_rad, int water, double d_out[2]) {
    /* R(q) v_b, body to NED (vehicle/MODEL.md §0); its north and east parts */
    double R[9], v_n[3];
    shoal_quat_rot(q, R);
    shoal_rot_apply(R, v_b, v_n);
    const double vn = v_n[0], ve = v_n[1];
    /* measured: turned by the heading error; corrected: turned back by the estimated bias and
     * divided by the estimated scale */
    const double c = cos(dpsi_rad - x[2]), s = sin(dpsi_rad - x[2]), k = 1.0 / (1.0 + x[5]);
    const double dn = k * dt_s * (c * vn - s * ve), de = k * dt_s * (s * vn + c * ve);
    const double wt = water ? dt_s : 0.0;
    x[0] += dn + wt * x[3];
    x[1] += de + wt * x[4];
    /* F P Fᵀ with F = I + G: rows 0 and 1 gain G's entries, the rest stay */
    double M[NAV_NX][NAV_NX], A[NAV_NX][NAV_NX];
    unpack(P, M);
    double g[2][NAV_NX] = {{0, 0, de, wt, 0, -k * dn}, {0, 0, -dn, 0, wt, -k * de}};
    for (int j = 0; j < NAV_NX; j++) {
        for (int r = 0; r < NAV_NX; r++) A[r][j] = M[r][j];
        for (int r = 0; r < 2; r++)
            for (int k = 0; k < NAV_NX; k++) A[r][j] += g[r][k] * M[k][j];
    }
    /* (F M) Fᵀ: columns 0 and 1 gain G's entries likewise */
    for (int r = 0; r < NAV_NX; r++) {
        for (int j = 0; j < NAV_NX; j++) M[r][j] = A[r][j];
        for (int j = 0; j < 2; j++)
            for (int k = 0; k < NAV_NX; k++) M[r][j] += A[r][k] * g[j][k];
    }
    const double qv = sigma_v_m_s * dt_s, sp2 = sigma_psi_rad * sigma_psi_rad;
    const double qc = SHOAL_NAV_CURRENT_WALK_M_S_RTS * SHOAL_NAV_CURRENT_WALK_M_S_RTS * dt_s;
    M[0][0] += qv * qv + sp2 * de * de;
    M[0][1] += -sp2 * dn * de;
    M[1][1] += qv * qv + sp2 * dn * dn;
    M[3][3] += qc;
    M[4][4] += qc;
    for (int i = 0; i < NAV_NX; i++)
        for (int j = i; j < NAV_NX; j++)
            P[PI_(i, j)] = i == j ? M[i][i] : 0.5 * (M[i][j] + M[j][i]);
    if (d_out) {
        d_out[0] = dn + wt * x[3];
        d_out[1] = de + wt * x[4];
    }
}

int shoal_nav_update(double x[NAV_NX], double P[SHOAL_NAV_NP], const double h[NAV_NX], double innov,
                     double r) {
    double M[NAV_NX][NAV_NX], ph[NAV_NX];
    unpack(P, M);
    double s = r;
    for (int i = 0; i < NAV_NX; i++) {
        ph[i] = 0.0;
        for (int k = 0; k < NAV_NX; k++) ph[i] += M[i][k] * h[k];
        s += h[i] * ph[i];
    }
    if (!(s > 0.0) || !isfinite(s)) return 0;
    for (int i = 0; i < NAV_NX; i++) x[i] += ph[i] / s * innov;
    for (int i = 0; i < NAV_NX; i++)
        for (int j = i; j < NAV_NX; j++) P[PI_(i, j)] = M[i][j] - ph[i] * ph[j] / s;
    return 1;
}

void shoal_nav_fix_update(double x[NAV_NX], double P[SHOAL_NAV_NP], const double z[2],
                          double var_m2) {
    const double hx[NAV_NX] = {1, 0, 0, 0, 0, 0}, hy[NAV_NX] = {0, 1, 0, 0, 0, 0};
    shoal_nav_update(x, P, hx, z[0] - x[0], var_m2);
    shoal_nav_update(x, P, hy, z[1] - x[1], var_m2);
}

int shoal_nav_range_update(double x[NAV_NX], double P[SHOAL_NAV_NP], const double a[3], double z_m,
                           double r_m, double var_m2) {
    const double dx = x[0] - a[0], dy = x[1] - a[1], dz = z_m - a[2];
    const double rho = sqrt(dx * dx + dy * dy + dz * dz);
    if (!(rho > 0.0)) return 0;
    const double h[NAV_NX] = {dx / rho, dy / rho, 0, 0, 0, 0};
    return shoal_nav_update(x, P, h, r_m - rho, var_m2);
}

double shoal_nav_range_var(double sigma_r_m, const double Pa[3], const double u[2]) {
    return sigma_r_m * sigma_r_m + u[0] * u[0] * Pa[0] + 2.0 * u[0] * u[1] * Pa[1] +
           u[1] * u[1] * Pa[2];
}

double shoal_nav_usbl_sigma(const shoal_sensor_suite *s, double slant_m) {
    const double k = s->usbl_sigma_per_m * slant_m;
    return sqrt(s->usbl_sigma_m * s->usbl_sigma_m + k * k);
}

double shoal_nav_altimeter(const shoal_sensor_suite *s, double altitude_m, double n) {
    if (!(altitude_m <= s->alt_range_max_m)) return INFINITY;
    return altitude_m + s->alt_sigma_m * n;
}

double shoal_nav_gyro(const shoal_sensor_suite *s, double rate_rad_s, double n) {
    return rate_rad_s + s->gyro_bias_rad_s + s->gyro_sigma_rad_s * n;
}

double shoal_nav_sense_depth(const shoal_sensor_suite *s, double z_m, double n) {
    return z_m + s->depth_sigma_m * n;
}

/* Euler angles plus errors, rebuilt, without the round trip's atan2, asin and three sin/cos
 * pairs of whole angles. With q = q_z(ψ) q_y(θ) q_x(φ) (shoal_euler_to_quat's order) and the
 * errors (δφ, δθ, δψ), each added angle splits off its axis's factor:
 *   q' = q_z(ψ + δψ) q_y(θ + δθ) q_x(φ + δφ) = q_z(δψ) q q_x(−φ) q_y(δθ) q_x(φ) q_x(δφ),
 * and q_x(−φ) q_y(δθ) q_x(φ) is the turn by δθ about R_x(−φ) ŷ = (0, cos φ, −sin φ), so
 *   q' = q_z(δψ) ⊗ q ⊗ p,  p = (c_θ c_φ, c_θ s_φ, s_θ (cos φ c_φ − sin φ s_φ),
 *                                −s_θ (sin φ c_φ + cos φ s_φ))
 * with c_•, s_• the cosine and sine of half of δ•, and cos φ, sin φ from q as
 * shoal_quat_to_euler's φ = atan2(2(wx + yz), 1 − 2(x² + y²)) (both over |cos θ|; φ = 0 when
 * that is 0, as atan2(0, 0)). The same rotation as the round trip to rounding (q' may be its
 * negative: the same attitude). */
void shoal_nav_sense_attitude(const shoal_sensor_suite *s, const double q[4], double bias_rad,
                              const double n[3], double q_out[4]) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double sa = 2.0 * (w * x + y * z), ca = 1.0 - 2.0 * (x * x + y * y);
    const double hyp = sqrt(sa * sa + ca * ca);
    const double cphi = hyp > 0.0 ? ca / hyp : 1.0, sphi = hyp > 0.0 ? sa / hyp : 0.0;
    const double hr = 0.5 * (s->roll_sigma_rad * n[0]), hp = 0.5 * (s->pitch_sigma_rad * n[1]),
                 hy = 0.5 * (bias_rad + s->heading_sigma_rad * n[2]);
    const double cr = cos(hr), sr = sin(hr), cp = cos(hp), sp = sin(hp), cy = cos(hy), sy = sin(hy);
    const double p0 = cp * cr, p1 = cp * sr, p2 = sp * (cphi * cr - sphi * sr),
                 p3 = -sp * (sphi * cr + cphi * sr);
    /* r = q ⊗ p */
    const double r0 = w * p0 - x * p1 - y * p2 - z * p3, r1 = w * p1 + x * p0 + y * p3 - z * p2,
                 r2 = w * p2 - x * p3 + y * p0 + z * p1, r3 = w * p3 + x * p2 - y * p1 + z * p0;
    /* q' = (c_ψ, 0, 0, s_ψ) ⊗ r */
    q_out[0] = cy * r0 - sy * r3;
    q_out[1] = cy * r1 - sy * r2;
    q_out[2] = cy * r2 + sy * r1;
    q_out[3] = cy * r3 + sy * r0;
}

/* The lane's own constant heading bias: the declared one plus its spread times one draw. */
static double lane_bias(const shoal_sensor_suite *su, uint64_t seed, size_t lane) {
    return su->heading_bias_rad +
           (su->heading_bias_sigma_rad > 0.0
                ? su->heading_bias_sigma_rad * shoal_nav_gauss(seed, lane, NAV_BIAS, 0)
                : 0.0);
}

/* The filter's state of lane i in and out of the table. */
static void nav_load(const shoal_fleet_nav_soa *N, size_t cap, size_t i, double x[NAV_NX],
                     double P[SHOAL_NAV_NP]) {
    x[0] = N->est[i];
    x[1] = N->est[cap + i];
    x[2] = N->bias[i];
    x[3] = N->cur[i];
    x[4] = N->cur[cap + i];
    x[5] = N->scale[i];
    for (int k = 0; k < SHOAL_NAV_NP; k++) P[k] = N->P[(size_t)k * cap + i];
}

static void nav_store(shoal_fleet_nav_soa *N, size_t cap, size_t i, const double x[NAV_NX],
                      const double P[SHOAL_NAV_NP]) {
    N->est[i] = x[0];
    N->est[cap + i] = x[1];
    N->bias[i] = x[2];
    N->cur[i] = x[3];
    N->cur[cap + i] = x[4];
    N->scale[i] = x[5];
    for (int k = 0; k < SHOAL_NAV_NP; k++) N->P[(size_t)k * cap + i] = P[k];
}

/* The sensed depth of lane i: the truth plus the depth sensor's noise, drawn under `key` (the
 * lane's key of that step). */
static double sensed_depth(const struct shoal_fleet *f, const shoal_sensor_suite *su, size_t i,
                           uint64_t key) {
    const double z = f->st.pos[2 * f->cap + i];
    if (!(su->depth_sigma_m > 0.0)) return z;
    return z + su->depth_sigma_m * shoal_nav_normal(key, NAV_DEPTH);
}

/* One draw of `sensor` under `key` when σ > 0, else 0 (no draw). */
static double sense_draw(double sigma, uint64_t key, unsigned sensor) {
    return sigma > 0.0 ? shoal_nav_normal(key, sensor) : 0.0;
}

void shoal_fleet_nav_sense(const struct shoal_fleet *f, size_t i, uint64_t step,
                           double x[SHOAL_NSTATE], double *altitude_m) {
    const shoal_sensor_suite *su = &f->configs[f->ln.config[i]]->veh.v.sensors;
    const uint64_t seed = f->ln.nav_seed[i];
    /* one key for every sensor of this lane and step */
    const uint64_t key = shoal_nav_key(seed, i, step);
    if ((su->has & SHOAL_SENSOR_DEPTH) && su->depth_sigma_m > 0.0)
        x[2] = shoal_nav_sense_depth(su, x[2], shoal_nav_normal(key, NAV_SENSE_DEPTH));
    if (su->has & SHOAL_SENSOR_AHRS) {
        const double b = lane_bias(su, seed, i);
        if (b != 0.0 || su->roll_sigma_rad > 0.0 || su->pitch_sigma_rad > 0.0 ||
            su->heading_sigma_rad > 0.0) {
            const double n[3] = {sense_draw(su->roll_sigma_rad, key, NAV_SENSE_ROLL),
                                 sense_draw(su->pitch_sigma_rad, key, NAV_SENSE_PITCH),
                                 sense_draw(su->heading_sigma_rad, key, NAV_SENSE_HEADING)};
            const double q[4] = {x[3], x[4], x[5], x[6]};
            shoal_nav_sense_attitude(su, q, b, n, x + 3);
        }
    }
    if ((su->has & SHOAL_SENSOR_GYRO) && (su->gyro_sigma_rad_s > 0.0 || su->gyro_bias_rad_s != 0.0))
        for (unsigned k = 0; k < 3; k++)
            x[10 + k] = shoal_nav_gyro(su, x[10 + k],
                                       sense_draw(su->gyro_sigma_rad_s, key, NAV_SENSE_GYRO + k));
    if ((su->has & SHOAL_SENSOR_ALTIMETER) && isfinite(*altitude_m))
        *altitude_m = shoal_nav_altimeter(su, *altitude_m,
                                          sense_draw(su->alt_sigma_m, key, NAV_SENSE_ALT));
}

void shoal_fleet_nav_block(struct shoal_fleet *f, size_t b0, size_t nb, uint64_t step) {
    const size_t cap = f->cap;
    const uint64_t done = step + 1; /* the state is now at the end of step `step` */
    const double t = (double)done * f->dt_s;
    shoal_fleet_state_soa *S = &f->st;
    shoal_fleet_nav_soa *N = &f->nv;
    /* whether a configuration samples now, kept across consecutive lanes of one configuration
     * (a group's lanes are consecutive): this runs every step, the samples every nav_every, and
     * the division per lane was a quarter of this function's time */
    uint32_t last_cfg = UINT32_MAX;
    const shoal_fleet_config *cf = NULL;
    int due = 0;
    for (size_t i = b0; i < b0 + nb; i++) {
        const int mode = f->ln.nav_mode[i];
        if (mode == SHOAL_NAV_TRUTH || S->status[i] == SHOAL_FLEET_FROZEN) continue;
        const uint32_t ci = f->ln.config[i];
        if (ci != last_cfg) {
            last_cfg = ci;
            cf = f->configs[ci];
            due = done % cf->nav_every == 0;
        }
        if (!due || isnan(N->est[i])) continue;
        const unsigned every = cf->nav_every;
        const shoal_sensor_suite *su = &cf->veh.v.sensors;
        const uint64_t seed = f->ln.nav_seed[i];
        const unsigned aid = mode == SHOAL_NAV_EKF ? f->ln.nav_aid[i] : 0u;
        if (isnan(N->bias[i])) {
            /* the filter's prior: bias and current unknown, zero-mean */
            const double pb = su->heading_bias_rad * su->heading_bias_rad +
                              su->heading_bias_sigma_rad * su->heading_bias_sigma_rad;
            const double pc = SHOAL_NAV_CURRENT_SIGMA_M_S * SHOAL_NAV_CURRENT_SIGMA_M_S;
            N->bias[i] = 0.0;
            N->P[(size_t)PI_(2, 2) * cap + i] = pb;
            N->P[(size_t)PI_(3, 3) * cap + i] = pc;
            N->P[(size_t)PI_(4, 4) * cap + i] = pc;
            N->vsrc[i] = -1.0; /* no source yet: the scale's prior is set below */
        }
        const double h = (double)every * f->dt_s;
        const double nu[3] = {S->nu[i], S->nu[cap + i], S->nu[2 * cap + i]};
        const double nuc[3] = {f->ln.nuc[i], f->ln.nuc[cap + i], f->ln.nuc[2 * cap + i]};
        const double q[4] = {S->quat[i], S->quat[cap + i], S->quat[2 * cap + i],
                             S->quat[3 * cap + i]};
        /* one key for every draw of this lane and sample */
        const uint64_t key = shoal_nav_key(seed, i, done);
        double n3[3] = {0, 0, 0}, vb[3];
        /* the DVL's three components; the speed estimate, the only other source, reads n₀ */
        if (su->dvl_sigma_m_s > 0.0)
            for (int k = 0; k < 3; k++) n3[k] = shoal_nav_normal(key, NAV_DVL_U + (unsigned)k);
        else if (su->speed_sigma_m_s > 0.0)
            n3[0] = shoal_nav_normal(key, NAV_DVL_U);
        const int src = shoal_nav_dvl(su, nu, nuc, f->ln.altitude[i], n3, vb);
        const double dpsi = lane_bias(su, seed, i) +
                            (su->heading_sigma_rad > 0.0
                                 ? su->heading_sigma_rad * shoal_nav_normal(key, NAV_HEADING)
                                 : 0.0);
        const double sv = src ? su->dvl_sigma_m_s : su->speed_sigma_m_s;
        double x[NAV_NX], P[SHOAL_NAV_NP], d[2];
        nav_load(N, cap, i, x, P);
        if ((double)src != N->vsrc[i]) {
            /* a new velocity source: its own scale error, unknown, independent of the rest */
            const double s0 = src                              ? su->dvl_scale
                              : (su->has & SHOAL_SENSOR_SPEED) ? su->speed_scale
                                                               : 0.0;
            x[5] = 0.0;
            for (int k = 0; k < NAV_NX; k++) P[PI_(k, 5)] = 0.0;
            P[PI_(5, 5)] = s0 * s0;
        }
        shoal_nav_predict(x, P, q, vb, dpsi, h, sv, su->heading_sigma_rad, src != 2, d);
        N->vel[i] = d[0] / h;
        N->vel[cap + i] = d[1] / h;
        /* the true displacement over ground, for the distance travelled */
        {
            double R[9], v_n[3];
            shoal_quat_rot(q, R);
            shoal_rot_apply(R, nu, v_n);
            N->dist[i] += h * sqrt(v_n[0] * v_n[0] + v_n[1] * v_n[1]);
        }
        N->vsrc[i] = src;
        /* GPS: within 0.5 m of the surface for the time to first fix, one fix per period */
        const double z = S->pos[2 * cap + i];
        if (z < SHOAL_NAV_GPS_DEPTH_M) {
            if (isnan(N->t_surf[i])) N->t_surf[i] = t;
        } else {
            N->t_surf[i] = NAN;
        }
        if ((aid & SHOAL_NAV_AID_GPS) && (su->has & SHOAL_SENSOR_GPS) && !isnan(N->t_surf[i]) &&
            t - N->t_surf[i] >= su->gps_ttff_s - 1e-9 &&
            t - N->t_fix[i] >= 1.0 / su->gps_rate_Hz - 1e-9) {
            const double zf[2] = {S->pos[i] + su->gps_sigma_m * shoal_nav_normal(key, NAV_GPS_X),
                                  S->pos[cap + i] +
                                      su->gps_sigma_m * shoal_nav_normal(key, NAV_GPS_Y)};
            shoal_nav_fix_update(x, P, zf, su->gps_sigma_m * su->gps_sigma_m);
            N->t_fix[i] = t;
            N->fixes[i] += 1.0;
        }
        /* LBL: one range to each transponder per interrogation */
        if ((aid & SHOAL_NAV_AID_LBL) && (su->has & SHOAL_SENSOR_MODEM) && f->nlbl &&
            done % cf->lbl_every == 0) {
            const double zs = sensed_depth(f, su, i, key);
            const double sr = su->modem_range_sigma_m;
            for (size_t k = 0; k < f->nlbl; k++) {
                const double *a = f->lbl_m[k];
                const double dx = S->pos[i] - a[0], dy = S->pos[cap + i] - a[1], dz = z - a[2];
                const double r = sqrt(dx * dx + dy * dy + dz * dz) +
                                 (sr > 0.0 ? sr * shoal_nav_normal(key, NAV_LBL + (unsigned)k)
                                           : 0.0);
                N->rfixes[i] += shoal_nav_range_update(x, P, a, zs, r, sr * sr);
            }
        }
        nav_store(N, cap, i, x, P);
        const double ex = x[0] - S->pos[i], ey = x[1] - S->pos[cap + i];
        const double e2 = ex * ex + ey * ey;
        if (sqrt(e2) > N->err_max[i]) N->err_max[i] = sqrt(e2);
        N->err_sq[i] += e2 * h;
        N->t_nav[i] += h;
    }
}

shoal_status shoal_fleet_set_transponders(shoal_fleet *f, const double (*ned_m)[3], size_t n,
                                          shoal_error *err) {
    if (n > SHOAL_NAV_MAX_TRANSPONDERS)
        return shoal_error_set(err, SHOAL_ERR_RANGE, "", 0, 0, "%zu LBL transponders: at most %d",
                               n, SHOAL_NAV_MAX_TRANSPONDERS);
    for (size_t k = 0; k < n; k++)
        for (int c = 0; c < 3; c++)
            if (!isfinite(ned_m[k][c]))
                return shoal_error_set(err, SHOAL_ERR_RANGE, "", 0, 0,
                                       "LBL transponder %zu: a coordinate is not finite", k + 1);
    for (size_t k = 0; k < n; k++) memcpy(f->lbl_m[k], ned_m[k], sizeof f->lbl_m[k]);
    f->nlbl = n;
    return SHOAL_OK;
}

/* A lane that may fuse an aiding measurement now: an EKF lane with the aid, started, not frozen. */
static int nav_can(const shoal_fleet *f, size_t lane, unsigned aid) {
    return lane < f->n && f->ln.nav_mode[lane] == SHOAL_NAV_EKF && (f->ln.nav_aid[lane] & aid) &&
           f->st.status[lane] != SHOAL_FLEET_FROZEN && !isnan(f->nv.est[lane]) &&
           !isnan(f->nv.bias[lane]);
}

int shoal_fleet_nav_range(shoal_fleet *f, size_t lane, const shoal_nav_ping *ping) {
    if (!nav_can(f, lane, SHOAL_NAV_AID_RANGING)) return 0;
    const shoal_sensor_suite *su = &f->configs[f->ln.config[lane]]->veh.v.sensors;
    if (!(su->has & SHOAL_SENSOR_MODEM)) return 0;
    const size_t cap = f->cap;
    const shoal_fleet_state_soa *S = &f->st;
    const double dx = S->pos[lane] - ping->true_m[0], dy = S->pos[cap + lane] - ping->true_m[1],
                 dz = S->pos[2 * cap + lane] - ping->true_m[2];
    const double sr = su->modem_range_sigma_m;
    const uint64_t key = shoal_nav_key(f->ln.nav_seed[lane], lane, f->step);
    const double r = sqrt(dx * dx + dy * dy + dz * dz) +
                     (sr > 0.0 ? sr * shoal_nav_normal(key, NAV_RANGE + (ping->sender & 0xFFFFFFu))
                               : 0.0);
    double x[NAV_NX], P[SHOAL_NAV_NP];
    nav_load(&f->nv, cap, lane, x, P);
    const double ux = x[0] - ping->est_m[0], uy = x[1] - ping->est_m[1];
    const double uh = sqrt(ux * ux + uy * uy);
    const double zs = sensed_depth(f, su, lane, key);
    const double dzs = zs - ping->est_m[2];
    const double rho = sqrt(uh * uh + dzs * dzs);
    const double u[2] = {rho > 0.0 ? ux / rho : 0.0, rho > 0.0 ? uy / rho : 0.0};
    const int ok = shoal_nav_range_update(x, P, ping->est_m, zs, r,
                                          shoal_nav_range_var(sr, ping->P_m2, u));
    if (ok) {
        nav_store(&f->nv, cap, lane, x, P);
        f->nv.rfixes[lane] += 1.0;
    }
    return ok;
}

int shoal_fleet_nav_usbl(const shoal_fleet *f, size_t lane, const shoal_nav_ping *ship,
                         const shoal_sensor_suite *usbl, double z_m[2], double *var_m2) {
    if (lane >= f->n || !(usbl->has & SHOAL_SENSOR_USBL)) return 0;
    const size_t cap = f->cap;
    const double rel[3] = {f->st.pos[lane] - ship->true_m[0],
                           f->st.pos[cap + lane] - ship->true_m[1],
                           f->st.pos[2 * cap + lane] - ship->true_m[2]};
    const double rho = sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]);
    if (!(rho <= usbl->usbl_range_max_m)) return 0;
    const double sg = shoal_nav_usbl_sigma(usbl, rho);
    const uint64_t key = shoal_nav_key(f->ln.nav_seed[lane], lane, f->step);
    z_m[0] = ship->est_m[0] + rel[0] + sg * shoal_nav_normal(key, NAV_USBL_X);
    z_m[1] = ship->est_m[1] + rel[1] + sg * shoal_nav_normal(key, NAV_USBL_Y);
    *var_m2 = sg * sg + 0.5 * (ship->P_m2[0] + ship->P_m2[2]);
    return 1;
}

int shoal_fleet_nav_fix(shoal_fleet *f, size_t lane, const double z_m[2], double var_m2,
                        double t_meas_s) {
    if (!nav_can(f, lane, SHOAL_NAV_AID_USBL) || !(var_m2 >= 0.0)) return 0;
    const shoal_sensor_suite *su = &f->configs[f->ln.config[lane]]->veh.v.sensors;
    const size_t cap = f->cap;
    double x[NAV_NX], P[SHOAL_NAV_NP];
    nav_load(&f->nv, cap, lane, x, P);
    double delay = (double)f->step * f->dt_s - t_meas_s;
    if (delay < 0.0) delay = 0.0;
    const double vn = f->nv.vel[lane], ve = f->nv.vel[cap + lane];
    const double sv = f->nv.vsrc[lane] > 0.0 ? su->dvl_sigma_m_s : su->speed_sigma_m_s;
    const double var = var_m2 + delay * delay *
                                    (sv * sv + (vn * vn + ve * ve) *
                                                   (su->heading_sigma_rad * su->heading_sigma_rad +
                                                    P[PI_(2, 2)]));
    const double z[2] = {z_m[0] + vn * delay, z_m[1] + ve * delay};
    shoal_nav_fix_update(x, P, z, var);
    nav_store(&f->nv, cap, lane, x, P);
    f->nv.ufixes[lane] += 1.0;
    return 1;
}

shoal_status shoal_nav_from_node(const shoal_doc *doc, const shoal_node *n, shoal_nav_mode *mode,
                                 unsigned *aiding, shoal_error *err) {
    static const char *const keys[] = {"mode", "aiding", NULL};
    const shoal_node *mn = n;
    shoal_status st = SHOAL_OK;
    if (shoal_node_kind(n) == SHOAL_NODE_MAP) {
        if ((st = shoal_doc_check_keys(doc, n, keys, err))) return st;
        mn = shoal_node_get(n, "mode");
        if (!mn)
            return shoal_doc_error(doc, n, err, SHOAL_ERR_MISSING,
                                   "field 'navigation': missing 'mode' (truth, dead_reckoning or "
                                   "ekf)");
    }
    const char *text = shoal_node_text(mn);
    int m = -1;
    for (int k = SHOAL_NAV_TRUTH; text && k <= SHOAL_NAV_EKF; k++)
        if (!strcmp(text, shoal_nav_mode_name(k))) m = k;
    if (m < 0)
        return shoal_doc_error(doc, mn, err, SHOAL_ERR_UNKNOWN,
                               "field 'navigation': '%s' (truth, dead_reckoning or ekf)",
                               text ? text : "(not a word)");
    unsigned aid = SHOAL_NAV_AID_ALL;
    const shoal_node *an = n != mn ? shoal_node_get(n, "aiding") : NULL;
    if (an) {
        if ((st = shoal_doc_expect(doc, an, SHOAL_NODE_SEQ, "aiding", err))) return st;
        if (m != SHOAL_NAV_EKF)
            return shoal_doc_error(doc, an, err, SHOAL_ERR_INVALID,
                                   "field 'aiding': only an ekf fuses aiding (mode is %s)",
                                   shoal_nav_mode_name(m));
        aid = 0;
        for (size_t i = 0; i < shoal_node_size(an); i++) {
            const shoal_node *it = shoal_node_at(an, i);
            const char *w = shoal_node_text(it);
            unsigned bit = 0;
            for (unsigned b = 1; w && b <= SHOAL_NAV_AID_RANGING; b <<= 1)
                if (!strcmp(w, shoal_nav_aid_name(b))) bit = b;
            if (!bit)
                return shoal_doc_error(doc, it, err, SHOAL_ERR_UNKNOWN,
                                       "field 'aiding': '%s' (gps, lbl, usbl or ranging)",
                                       w ? w : "(not a word)");
            if (aid & bit)
                return shoal_doc_error(doc, it, err, SHOAL_ERR_INVALID,
                                       "field 'aiding': '%s' given twice", w);
            aid |= bit;
        }
    }
    *mode = (shoal_nav_mode)m;
    *aiding = aid;
    return SHOAL_OK;
}

unsigned shoal_nav_suite_lacks(shoal_nav_mode mode, unsigned has) {
    if (mode == SHOAL_NAV_TRUTH) return 0;
    unsigned lack = 0;
    if (!(has & SHOAL_SENSOR_AHRS)) lack |= SHOAL_NAV_LACKS_HEADING;
    if (!(has & (SHOAL_SENSOR_DVL | SHOAL_SENSOR_SPEED))) lack |= SHOAL_NAV_LACKS_VELOCITY;
    return lack;
}

const char *shoal_nav_lack_need(unsigned lack) {
    return lack & SHOAL_NAV_LACKS_HEADING ? "a heading" : "a velocity source";
}

const char *shoal_nav_lack_sensors(unsigned lack) {
    return lack & SHOAL_NAV_LACKS_HEADING ? "an ahrs sensor" : "a dvl or a speed sensor";
}

shoal_status shoal_nav_check_suite(const shoal_doc *doc, const shoal_node *n, shoal_nav_mode mode,
                                   unsigned has, const char *vehicle, shoal_error *err) {
    const unsigned lack = shoal_nav_suite_lacks(mode, has);
    if (!lack) return SHOAL_OK;
    return shoal_doc_error(doc, n, err, SHOAL_ERR_MISSING,
                           "field 'navigation': %s needs %s, but vehicle '%s' has no module "
                           "declaring %s",
                           shoal_nav_mode_name(mode), shoal_nav_lack_need(lack), vehicle,
                           shoal_nav_lack_sensors(lack));
}

int shoal_fleet_nav_on(const shoal_fleet *f) { return f->nav_on; }

void shoal_fleet_nav_position(const shoal_fleet *f, size_t lane, double out_m[2]) {
    const size_t cap = f->cap;
    if (lane >= f->n) return;
    const int nav = f->ln.nav_mode[lane] != SHOAL_NAV_TRUTH && !isnan(f->nv.est[lane]);
    out_m[0] = nav ? f->nv.est[lane] : f->st.pos[lane];
    out_m[1] = nav ? f->nv.est[cap + lane] : f->st.pos[cap + lane];
}

void shoal_fleet_get_nav(const shoal_fleet *f, size_t lane, shoal_fleet_nav *out) {
    memset(out, 0, sizeof *out);
    if (lane >= f->n) return;
    const size_t cap = f->cap;
    const shoal_fleet_nav_soa *N = &f->nv;
    out->mode = f->ln.nav_mode[lane];
    shoal_fleet_nav_position(f, lane, out->est_m);
    if (out->mode == SHOAL_NAV_TRUTH) return;
    out->P_m2[0] = N->P[(size_t)PI_(0, 0) * cap + lane];
    out->P_m2[1] = N->P[(size_t)PI_(0, 1) * cap + lane];
    out->P_m2[2] = N->P[(size_t)PI_(1, 1) * cap + lane];
    out->sigma_m = sqrt(out->P_m2[0] + out->P_m2[2]);
    out->bias_rad = isnan(N->bias[lane]) ? 0.0 : N->bias[lane];
    out->bias_sigma_rad = sqrt(N->P[(size_t)PI_(2, 2) * cap + lane]);
    out->cur_m_s[0] = N->cur[lane];
    out->cur_m_s[1] = N->cur[cap + lane];
    const double ex = out->est_m[0] - f->st.pos[lane], ey = out->est_m[1] - f->st.pos[cap + lane];
    out->err_m = sqrt(ex * ex + ey * ey);
    out->err_max_m = N->err_max[lane];
    out->err_rms_m = N->t_nav[lane] > 0.0 ? sqrt(N->err_sq[lane] / N->t_nav[lane]) : 0.0;
    out->dist_m = N->dist[lane];
    out->fixes = (unsigned long)N->fixes[lane];
    out->rfixes = (unsigned long)N->rfixes[lane];
    out->ufixes = (unsigned long)N->ufixes[lane];
    out->vsrc = (int)N->vsrc[lane];
}

void shoal_fleet_get_nav_record(const shoal_fleet *f, size_t lane,
                                double out[SHOAL_FLEET_NAV_REC]) {
    if (lane >= f->n) return;
    const size_t cap = f->cap;
    nav_load(&f->nv, cap, lane, out, out + NAV_NX);
    double *r = out + NAV_NX + SHOAL_NAV_NP;
    r[0] = f->nv.vel[lane];
    r[1] = f->nv.vel[cap + lane];
    r[2] = f->nv.vsrc[lane];
}

void shoal_fleet_set_nav_record(shoal_fleet *f, size_t lane, const double in[SHOAL_FLEET_NAV_REC]) {
    if (lane >= f->n) return;
    const size_t cap = f->cap;
    nav_store(&f->nv, cap, lane, in, in + NAV_NX);
    const double *r = in + NAV_NX + SHOAL_NAV_NP;
    f->nv.vel[lane] = r[0];
    f->nv.vel[cap + lane] = r[1];
    f->nv.vsrc[lane] = r[2];
}
