/* shoal_ctrl.h — the face of vehicle/control/: speed, depth and heading control of one assembled
 * vehicle (vehicle/MODEL.md §10, the published method's ch. 6).
 *
 *   linear.c    the simplified subsystems at an operating speed U (6.1–6.3, 6.8, 6.14b, 6.21,
 *               6.22) and their controllability / observability ranks (SVD rank, LAPACKE)
 *   jacobian.c  the numerical Jacobian of the full nonlinear model about the same trim, for
 *               checking the simplification
 *   lqr.c       the continuous algebraic Riccati equation (SLICOT SB02MD, Laub's Schur method)
 *               and the LQR gains of the three loops, optionally each with an extra integrator
 *   pid.c       PI(D) with anti-windup and derivative on measurement; the published loops
 *   thrust.c    thrust demand → propeller rate through the vehicle's propeller model
 *   fl.c        feedback linearisation of the three loops on the vehicle's own model
 *   ctrl.c      one controller for one vehicle: a scheme per loop, designed from the vehicle,
 *               with reference shaping (depth rate, pitch and turn-rate limits)
 *   shaping.c   the `shaping:` option of the front ends' files
 *   guidance.c  line-of-sight waypoint following, acceptance radius, mission status
 *   run.c       a closed-loop run on the full nonlinear model, and step-response metrics
 *   stability.c static stability: B − W, BG, the trim at rest, open-loop eigenvalues
 *
 * Conventions (CONTRIBUTING.md §5, vehicle/MODEL.md §0): SI units, radians, NED earth frame, body x
  * forward /
 * y starboard / z down, ν = [u v w p q r]. Matrices are row-major double arrays.
 * δs > 0 is trailing edge down (nose down), δr > 0 trailing edge to port (nose to port).
 * The speed loop's control is a thrust demand (N); thrust.c turns it into a propeller rate.
 *
 * Model / state (CONTRIBUTING.md §2): designs (linearisations, gains) are computed once per vehicle
  * and
 * operating speed and are const afterwards; controller states are small structs advanced by pure
 * update functions that neither allocate nor fail.
 */
#ifndef SHOAL_CTRL_H
#define SHOAL_CTRL_H

#include <math.h>

#include "../shoal_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest state dimension any routine here handles (the full 12-state Euler model). */
#define SHOAL_CTRL_NMAX 12

/* The three loops, indexing every per-loop array here. */
enum { SHOAL_CTRL_SPEED = 0, SHOAL_CTRL_DEPTH = 1, SHOAL_CTRL_HEADING = 2, SHOAL_CTRL_NLOOP = 3 };

/* ---- linearisation (linear.c) ---- */

/* The three simplified subsystems of vehicle/MODEL.md §10 at u = U, all other states zero.
 *   speed   (m − X_u̇) δu̇ = X_ul δu + X_d δT,  X_ul = 2 X_u|u| U, X_d = 1 (input = thrust, N)
 *   depth   x = [q z θ], A = [[M_q/J, 0, M_θ/J], [0, 0, −U], [1, 0, 0]], B = [M_δs/J, 0, 0]ᵀ,
 *           C = [0 1 0], J = I_yy − M_q̇, M_q = M_uq U, M_θ = −z_G W, M_δs = M_uuδs U²
 *   heading x = [r ψ], A = [[N_r/J, 0], [1, 0]], B = [N_δr/J, 0]ᵀ, C = [0 1],
 *           J = I_zz − N_ṙ, N_r = N_ur U, N_δr = N_uuδr U²
 * I_yy, I_zz are the diagonal of the vehicle's inertia about the body origin (the CB). */
typedef struct shoal_ctrl_linear {
    double U_m_s; /* operating speed */
    /* speed */
    double mass_surge_kg; /* m − X_u̇ */
    double X_ul_kg_s;     /* 2 X_u|u| U */
    double speed_A;       /* X_ul / (m − X_u̇), 1/s */
    double speed_B;       /* X_d / (m − X_u̇), 1/kg */
    double T_trim_N;      /* −X_u|u| U|U|: the thrust that holds U */
    /* depth */
    double J_pitch_kgm2;       /* I_yy − M_q̇ */
    double M_q, M_theta, M_ds; /* N·m·s, N·m/rad, N·m/rad */
    double depth_A[9], depth_B[3], depth_C[3];
    int depth_rank_ctrb, depth_rank_obsv;
    /* heading */
    double J_yaw_kgm2; /* I_zz − N_ṙ */
    double N_r, N_dr;  /* N·m·s, N·m/rad */
    double heading_A[4], heading_B[2], heading_C[2];
    int heading_rank_ctrb, heading_rank_obsv;
} shoal_ctrl_linear;

/* Build the subsystems from v's coefficients at U_m_s (> 0). out is untouched on failure. */
shoal_status shoal_ctrl_linearise(const shoal_vehicle *v, double U_m_s, shoal_ctrl_linear *out,
                                  shoal_error *err);

/* Numerical rank of the rows×cols matrix M (row-major): the number of singular values above
 * max(rows, cols)·σ_max·ε (LAPACKE_dgesvd). Returns −1 if the SVD fails. rows, cols ≤ 12·12. */
int shoal_ctrl_rank(int rows, int cols, const double *M);
/* Rank of [B AB … Aⁿ⁻¹B] (n states, m inputs) and of [C; CA; …; CAⁿ⁻¹] (p outputs). */
int shoal_ctrl_rank_ctrb(int n, int m, const double *A, const double *B);
int shoal_ctrl_rank_obsv(int n, int p, const double *A, const double *C);

/* Eigenvalues of the n×n matrix A − B K (B n×m, K m×n; K may be NULL for A alone), by
 * LAPACKE_dgeev, sorted by real part then imaginary part. */
shoal_status shoal_ctrl_closed_loop_poles(int n, int m, const double *A, const double *B,
                                          const double *K, double *re, double *im,
                                          shoal_error *err);

/* ---- static stability (stability.c) ---- */

/* An eigenvalue's class: real part < 0, > 0, or 0 (the z and ψ integrators), to 1e-9 relative. */
enum { SHOAL_EIG_STABLE = 0, SHOAL_EIG_NEUTRAL = 1, SHOAL_EIG_UNSTABLE = 2 };
int shoal_ctrl_eig_class(double re, double im);
const char *shoal_ctrl_eig_class_name(int c); /* "stable", "neutral", "unstable" */

/* |B − W| above this fraction of W is a warning. */
#define SHOAL_STAB_NET_MAX 0.02
enum {
    SHOAL_STAB_WARN_NET = 1u << 0,     /* |B − W| > SHOAL_STAB_NET_MAX · W */
    SHOAL_STAB_WARN_CG_HIGH = 1u << 1, /* BG ≤ 0: the CG is not below the CB */
    SHOAL_STAB_WARN_NO_PROP = 1u << 2  /* no propeller: no thrust to make way with */
};

/* Static stability of v (stability.c gives the closed forms):
 // clang-format off
 *   B − W (N) and (B − W)/W; BG = z_G − z_B (m, > 0 CG below CB); the trim at rest
 // clang-format on
 *   φ = atan2(y_G, z_G), θ = atan2(−x_G, √(y_G² + z_G²)) (rad); the open-loop eigenvalues of
 *   the depth [q z θ] (3) and heading [r ψ] (2) subsystems at U_m_s (sorted by real part), each
 *   subsystem stable (1) unless an eigenvalue has a positive real part; warn: SHOAL_STAB_WARN_*.
 * out is untouched on failure (U_m_s ≤ 0, dgeev). */
typedef struct shoal_ctrl_stability {
    double U_m_s;
    double net_buoyancy_N, net_ratio;
    double bg_m;
    double trim_pitch_rad, trim_roll_rad;
    double depth_re[3], depth_im[3];
    double heading_re[2], heading_im[2];
    int depth_stable, heading_stable;
    unsigned warn;
} shoal_ctrl_stability;
shoal_status shoal_ctrl_stability_at(const shoal_vehicle *v, double U_m_s,
                                     shoal_ctrl_stability *out, shoal_error *err);
/* The warnings of s as one line for people ("; " between them) into buf; returns its length
 * (0: nothing to warn about). */
size_t shoal_ctrl_stability_warnings(const shoal_vehicle *v, const shoal_ctrl_stability *s,
                                     char *buf, size_t n);

/* ---- numerical Jacobian of the full model (jacobian.c) ---- */

/* The 12-state Euler form of the full model: x = [x y z φ θ ψ u v w p q r] (SHOAL_CTRL_J_*),
 * inputs u = [δr δs n] (rad, rad, rev/s). ẋ = [J₁ν, T(φ,θ)ν₂, ν̇] with ν̇ from
 * shoal_vehicle_deriv (every term on, no current). */
enum {
    SHOAL_CTRL_J_X = 0,
    SHOAL_CTRL_J_Y,
    SHOAL_CTRL_J_Z,
    SHOAL_CTRL_J_PHI,
    SHOAL_CTRL_J_THETA,
    SHOAL_CTRL_J_PSI,
    SHOAL_CTRL_J_U,
    SHOAL_CTRL_J_V,
    SHOAL_CTRL_J_W,
    SHOAL_CTRL_J_P,
    SHOAL_CTRL_J_Q,
    SHOAL_CTRL_J_R,
    SHOAL_CTRL_NJ
};
enum { SHOAL_CTRL_IN_DR = 0, SHOAL_CTRL_IN_DS, SHOAL_CTRL_IN_N, SHOAL_CTRL_NIN };

typedef struct shoal_ctrl_jacobian {
    double U_m_s;
    double n_trim_rps; /* propeller rate at which thrust balances drag at U (0 if no propeller) */
    /* ∂ẋ/∂x and ∂ẋ/∂u of the full model, mass matrix fully coupled (ν̇ = M⁻¹τ). */
    double A[SHOAL_CTRL_NJ * SHOAL_CTRL_NJ], B[SHOAL_CTRL_NJ * SHOAL_CTRL_NIN];
    /* The same with the mass-matrix couplings dropped: the ν rows are diag(M)⁻¹ ∂τ/∂x, i.e. each
     * acceleration divided by its own diagonal mass (I_yy − M_q̇ for q, as vehicle/MODEL.md §10).
      * */
    double A_diag[SHOAL_CTRL_NJ * SHOAL_CTRL_NJ], B_diag[SHOAL_CTRL_NJ * SHOAL_CTRL_NIN];
} shoal_ctrl_jacobian;

/* Central differences (step h and 2h, Richardson-combined; see jacobian.c) of the full model
 * about u = U, all else zero, fins at zero, propeller at the trim rate. */
shoal_status shoal_ctrl_jacobian_at(const shoal_vehicle *v, double U_m_s, shoal_ctrl_jacobian *out,
                                    shoal_error *err);

/* Restrict a Jacobian to the depth states [q z θ] / input δs, or the heading states [r ψ] /
 * input δr. mass_coupled = 0 takes A_diag/B_diag (what the simplified model should equal),
 * 1 takes A/B. */
void shoal_ctrl_jacobian_depth(const shoal_ctrl_jacobian *j, int mass_coupled, double A[9],
                               double B[3]);
void shoal_ctrl_jacobian_heading(const shoal_ctrl_jacobian *j, int mass_coupled, double A[4],
                                 double B[2]);

/* ---- LQR (lqr.c) ---- */

/* Solve AᵀP + PA + Q − P B R⁻¹ Bᵀ P = 0 for the stabilising P (SLICOT SB02MD, Schur method on
 * the Hamiltonian), then K = R⁻¹ Bᵀ P (m×n). n ≤ 12, m ≤ n; Q symmetric ≥ 0, R symmetric > 0.
 * poles_re/im (n, may be NULL): eigenvalues of A − BK. residual_rel (may be NULL):
 * ‖AᵀP + PA + Q − PGP‖_F / (2‖PA‖_F + ‖Q‖_F + ‖PGP‖_F), G = BR⁻¹Bᵀ. P may be NULL. */
shoal_status shoal_ctrl_care(int n, int m, const double *A, const double *B, const double *Q,
                             const double *R, double *P, double *K, double *poles_re,
                             double *poles_im, double *residual_rel, shoal_error *err);

/* Weights of the three loops. Defaults (shoal_ctrl_lqr_weights_default) are the published ones:
 // clang-format off
 * speed Q = 10, R = 1; depth Q = I₃, R = 1; heading Q = I₂, R = 1.
 // clang-format on
 * Integral action, off by default (not in the published scheme): loop i with integrator[i] = 1
 * is designed on its state augmented with ξ, the integral of the tracked output's error
 * (speed ∫(u − u_d) dt in m, depth ∫(z − z_d) dt in m·s, heading ∫wrap(ψ − ψ_d) dt in rad·s),
 * weighted Q_int[i] (> 0, per unit² of ξ as the other weights are; defaults, not published: a
 * tenth of the tracked output's published weight, speed 1, depth 0.1, heading 0.1). */
typedef struct shoal_ctrl_lqr_weights {
    double speed_Q, speed_R;
    double depth_Q[9], depth_R;
    double heading_Q[4], heading_R;
    int integrator[SHOAL_CTRL_NLOOP]; /* 1 = that loop gets the extra integrator; default 0 */
    double Q_int[SHOAL_CTRL_NLOOP];   /* weight on ξ: 1/m², 1/(m·s)², 1/(rad·s)² */
} shoal_ctrl_lqr_weights;
void shoal_ctrl_lqr_weights_default(shoal_ctrl_lqr_weights *w);

/* Gains of the three loops, for the tracking laws
 *   T  = T_trim(U_d) − K_speed (u − U_d)                      (thrust, N)
 *   δs = −K_depth · ([q z θ] − [0 z_d 0])
 *   δr = −K_heading · ([r ψ] − [0 ψ_d])   (ψ − ψ_d wrapped to ±π)
 * with the closed-loop poles of each simplified loop and the CARE residuals. */
typedef struct shoal_ctrl_lqr_gains {
    double U_m_s;
    double K_speed, K_depth[3], K_heading[2];
    double poles_speed;
    double poles_depth_re[3], poles_depth_im[3];
    double poles_heading_re[2], poles_heading_im[2];
    double residual_speed, residual_depth, residual_heading;
    /* Loops with an integrator (weights.integrator, copied here): the same CARE on the augmented
     * loop (shoal_ctrl_lqr_augment), Q_aug = diag(Q, Q_int), gains on [x, ξ] with ξ's last, and
     * the laws become
     *   T  = T_trim(U_d) − K_speed_aug · [u − U_d, ξ_u]
     *   δs = −K_depth_aug · [q, z − z_d, θ, ξ_z]
     *   δr = −K_heading_aug · [r, wrap(ψ − ψ_d), ξ_ψ]
     * ξ frozen while that loop's actuator saturates (ctrl.c). The plain gains above are still
     * designed and reported; the *_aug fields are zero for a loop without an integrator. */
    int integrator[SHOAL_CTRL_NLOOP];
    double K_speed_aug[2], K_depth_aug[4], K_heading_aug[3];
    double poles_speed_aug_re[2], poles_speed_aug_im[2];
    double poles_depth_aug_re[4], poles_depth_aug_im[4];
    double poles_heading_aug_re[3], poles_heading_aug_im[3];
    double residual_speed_aug, residual_depth_aug, residual_heading_aug;
} shoal_ctrl_lqr_gains;

/* Design all three loops on lin (and the augmented loops w asks for). out is untouched on
 * failure. */
shoal_status shoal_ctrl_lqr_design(const shoal_ctrl_linear *lin, const shoal_ctrl_lqr_weights *w,
                                   shoal_ctrl_lqr_gains *out, shoal_error *err);

/* The loop's simplified model (A n×n, B n×1, from lin) augmented with ξ̇ = C x, C picking the
 * tracked output (speed δu, depth z, heading ψ):
 *   A_aug = [[A, 0], [C, 0]],  B_aug = [B; 0],  n_aug = n + 1 (speed 2, depth 4, heading 3).
 * A_aug (n_aug², row-major) and B_aug (n_aug) need room for 16 and 4 entries. Returns n_aug, or
 * −1 for an unknown loop. */
int shoal_ctrl_lqr_augment(const shoal_ctrl_linear *lin, int loop, double *A_aug, double *B_aug);

/* ---- PID (pid.c) ---- */

enum {
    SHOAL_CTRL_AW_NONE = 0,        /* integrate always */
    SHOAL_CTRL_AW_CONDITIONAL = 1, /* freeze the integral while saturated and the error pushes
                                      further into the limit (default) */
    SHOAL_CTRL_AW_BACKCALC = 2     /* feed (u_sat − u) / (k_i T_t) back into the integral */
};

/* One PI(D) term: u = k_p e + k_i ∫e dt + k_d ė, clamped to [u_min, u_max]. ė is passed in by the
 * caller from the measured rate (derivative on measurement: ė = −ẏ for a held setpoint), so a
 * setpoint step never kicks the output. */
typedef struct shoal_ctrl_pid {
    double kp, ki, kd;
    double u_min, u_max; /* output limits (unit of the output) */
    int antiwindup;      /* SHOAL_CTRL_AW_* */
    double t_track_s;    /* back-calculation tracking time T_t (> 0), s */
} shoal_ctrl_pid;

typedef struct shoal_ctrl_pid_state {
    double integ;              /* ∫e dt (unit of e × s) */
    int saturated;             /* 1 if the last output was clamped */
    unsigned long n_saturated; /* steps with a clamped output */
} shoal_ctrl_pid_state;

/* The output for error e and error rate de_dt over a step dt_s; advances the integral. */
double shoal_ctrl_pid_update(const shoal_ctrl_pid *p, shoal_ctrl_pid_state *s, double e,
                             double de_dt, double dt_s);

/* The published loops' gains (defaults, shoal_ctrl_pid_gains_default): speed P K_p = 50 (N per
 // clang-format off
 * m/s, K_i = 0); depth outer P K_p1 = −0.1 (rad/m), inner PI K_p2 = 1, K_i2 = 2 (rad/rad, 1/s);
 // clang-format on
 * heading PI K_p = 1, K_i = 20. */
typedef struct shoal_ctrl_pid_gains {
    double speed_kp, speed_ki;              /* N·s/m, N/m */
    double depth_kp1;                       /* θ_d = K_p1 (z_d − z), rad/m */
    double depth_kp2, depth_ki2, depth_kd2; /* on θ, rad/rad, 1/s, s */
    double theta_max_rad;                   /* |θ_d| limit of the outer loop */
    double heading_kp, heading_ki, heading_kd;
} shoal_ctrl_pid_gains;
void shoal_ctrl_pid_gains_default(shoal_ctrl_pid_gains *g);

/* State of the three PID loops. */
typedef struct shoal_ctrl_pid_loops {
    shoal_ctrl_pid speed, depth_inner, heading; /* configured by shoal_ctrl_pid_loops_init */
    double depth_kp1, theta_max_rad;
    shoal_ctrl_pid_state s_speed, s_depth, s_heading;
} shoal_ctrl_pid_loops;

/* Configure the loops from gains and the vehicle's actuator limits (δ_max; thrust limit
 * thrust_max_N ≥ 0, 0 = unlimited) and zero their states. */
void shoal_ctrl_pid_loops_init(shoal_ctrl_pid_loops *L, const shoal_ctrl_pid_gains *g,
                               double delta_max_rad, double thrust_max_N);

/* The loops' laws (sign conventions of this file's header; with δs > 0 nose down and
 * M_uuδs < 0, N_uuδr < 0, positive published gains are stabilising):
 *   speed    T  = K_p (U_d − u) + K_i ∫(U_d − u)
 *   depth    θ_d = clamp(K_p1 (z_d − z), ±θ_max);  δs = K_p2 e + K_i2 ∫e + K_d2 ė, e = θ − θ_d
 *   heading  δr = K_p e + K_i ∫e + K_d ė,  e = wrap(ψ − ψ_d) to ±π, ė = r
 * Each returns the (clamped) command. */
double shoal_ctrl_pid_speed(shoal_ctrl_pid_loops *L, double u_m_s, double u_d_m_s, double dt_s);
double shoal_ctrl_pid_depth(shoal_ctrl_pid_loops *L, double z_m, double theta_rad, double q_rad_s,
                            double z_d_m, double dt_s);
double shoal_ctrl_pid_heading(shoal_ctrl_pid_loops *L, double psi_rad, double r_rad_s,
                              double psi_d_rad, double dt_s);

/* An angle wrapped to [−π, π): fmod keeps it exact for small multiples and bounded for large
 * ones. fmod is exact, and for |y| < 2π it is y itself (C11 7.12.10.1: the result has y's sign
 * and a magnitude below 2π, and y − 0·2π is y), so the call is skipped there: the same bits for
 * the common case, a control step's differences of two wrapped angles. NaN takes fmod. Inline:
 * a control step wraps three or four times. */
static inline double shoal_ctrl_wrap_pi(double a_rad) {
    const double pi = 3.14159265358979323846; /* SHOAL_PI */
    const double y = a_rad + pi;
    double w = fabs(y) < 2.0 * pi ? y : fmod(y, 2.0 * pi);
    if (w < 0.0) w += 2.0 * pi;
    return w - pi;
}

/* ---- thrust → propeller rate (thrust.c) ---- */

/* The propeller rate n ∈ [0, n_max] (rev/s, every propeller at the same rate, n_max the smallest
 * max_rpm/60) whose total thrust at surge u equals T_N (u the surge through the water,
 * u_r = u − u_c: the propeller's advance speed is relative to the water, vehicle/MODEL.md §9),
  * through shoal_propeller_force
 * (vehicle/MODEL.md §8) so it inverts exactly the thrust the dynamics applies. Safeguarded Newton
  * in a
 * shrinking bracket (4–6 propeller evaluations, n to ~1 ulp; no allocation, cannot fail: usable
 * in a step). Returns 1 if T_N was outside
 * what [0, n_max] delivers (n then saturates at the nearer end), 0 otherwise; −1 if the vehicle
 * has no propeller (n = 0). */
int shoal_ctrl_thrust_to_rate(const shoal_vehicle *v, double u_r_m_s, double T_N, double *n_rps);
/* The same for `count` vehicles at once, job[i] = (v, u_r_m_s, T_N) → (n_rps, ret): every
 * vehicle's iterations are shoal_ctrl_thrust_to_rate's, operation for operation, so each result
 * has its bits; the vehicles' iterations are interleaved so their divisions and square roots
 * overlap instead of waiting on one another. count ≤ SHOAL_CTRL_LANES_MAX. */
#define SHOAL_CTRL_LANES_MAX 64
typedef struct shoal_ctrl_thrust_job {
    const shoal_vehicle *v;
    double u_r_m_s, T_N; /* in: surge through the water, m/s; thrust demand, N */
    double n_rps;        /* out: the rate, rev/s */
    int ret;             /* out: shoal_ctrl_thrust_to_rate's return value */
} shoal_ctrl_thrust_job;
void shoal_ctrl_thrust_to_rate_lanes(shoal_ctrl_thrust_job *job, size_t count);
/* The same for `count` lanes of ONE vehicle v: ret[j] = shoal_ctrl_thrust_to_rate(v, u_r_m_s[j],
 * T_N[j], &n_rps[j]) for every j < count, bit for bit, in loops over the lanes that vectorise
 * (vehicle/control/thrust_lanes.h, whose body a caller may also compile per instruction set).
 * Any count; the arrays must not overlap. */
void shoal_ctrl_thrust_to_rate_same(const shoal_vehicle *v, size_t count, const double *u_r_m_s,
                                    const double *T_N, double *n_rps, int *ret);

/* ---- feedback linearisation (fl.c) ---- */

/* Published error dynamics (vehicle/MODEL.md §10): speed ė + λ₁e = 0 (λ₁ = 0.15 1/s); depth
 * e⃛ + λ₂₁ë + λ₂₂ė + λ₂₃e = 0 (8, 4, 0.6); heading ë + λ₃₁ė + λ₃₂e = 0 (1.2, 0.36). */
typedef struct shoal_ctrl_fl_gains {
    double lambda1;
    double lambda21, lambda22, lambda23;
    double lambda31, lambda32;
} shoal_ctrl_fl_gains;
void shoal_ctrl_fl_gains_default(shoal_ctrl_fl_gains *g);

/* Each law returns the command the linearisation asks for, unclamped (the caller saturates and
 * reports); ν̇'s dependence on the input is taken from shoal_vehicle_deriv at the state x
 * (13-state) with the actuators act and the body-frame current nu_c (6, NULL = still water), so
 * h, the mass terms and the relative velocity ν_r = ν − ν_c they see are the vehicle's own.
 *   speed    u̇ = a_u + b_u T (a_u: thrust off, b_u = (M⁻¹)₁₁):  T = (−λ₁(u_r − u_d) − a_u)/b_u,
 *            u_r = u − u_c the surge through the water (u̇_r = u̇ for a current steady in the
 *            body frame)
 *   depth    z chain ż ≈ −u sθ, z̈ ≈ −u cθ q, z⃛ ≈ −u cθ q̇ + u sθ q² (w and u̇ neglected),
 *            z⃛_d = −λ₂₁ z̈ − λ₂₂ ż − λ₂₃ (z − z_d) with ż measured;
 *            q̇_d = (u sθ q² − z⃛_d)/(u cθ);  q̇ = a_q + b_q δs  →  δs = (q̇_d − a_q)/b_q
 // clang-format off
 *   heading  ψ̈ ≈ ṙ cφ/cθ; ψ̈_d = −λ₃₁ ψ̇ − λ₃₂ wrap(ψ − ψ_d);  ṙ = a_r + b_r δr
 // clang-format on
 * A law whose input has no authority (|b| ≈ 0, e.g. at rest) returns 0 and sets *no_authority. */
double shoal_ctrl_fl_speed(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                           const shoal_actuators *act, const double nu_c[6],
                           const shoal_ctrl_fl_gains *g, double u_d, int *no_authority);
double shoal_ctrl_fl_depth(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                           const shoal_actuators *act, const double nu_c[6],
                           const shoal_ctrl_fl_gains *g, double z_d, int *no_authority);
double shoal_ctrl_fl_heading(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                             const shoal_actuators *act, const double nu_c[6],
                             const shoal_ctrl_fl_gains *g, double psi_d, int *no_authority);
/* What the five model evaluations of the laws share at one state (fl.c): ν_r, the sum
 * t_res + t_drag, the added-mass (with current inertia), thrust and rigid-body terms, the lift
 * without its fin terms and the fin terms' coefficients k_δ u², and ż. Filled by
 * shoal_ctrl_fl_prepare; the _at laws then give the same bits as the laws above, which prepare
 * it themselves. */
typedef struct shoal_ctrl_fl_eval {
    double nu_r[6], res_drag[6], t_am[6], t_thr[6], t_rb[6];
    double lift_nu[6], lift_fin[6];
    double zdot; /* ż, m/s, NED */
    /* sin θ, cos θ (θ of shoal_quat_pitch), sin φ, cos φ (φ of shoal_quat_to_euler), from the
     * quaternion's rotation matrix without a trigonometric call (fl.c) */
    double sin_th, cos_th, sin_ph, cos_ph;
} shoal_ctrl_fl_eval;
void shoal_ctrl_fl_prepare(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                           const shoal_actuators *act, const double nu_c[6], shoal_ctrl_fl_eval *e);
/* The laws on a prepared evaluation; psi_rad: shoal_quat_yaw of x. */
double shoal_ctrl_fl_speed_at(const shoal_vehicle *v, const shoal_ctrl_fl_eval *e,
                              const shoal_actuators *act, const shoal_ctrl_fl_gains *g, double u_d,
                              int *no_authority);
double shoal_ctrl_fl_depth_at(const shoal_vehicle *v, const shoal_ctrl_fl_eval *e,
                              const double x[SHOAL_NSTATE], const shoal_actuators *act,
                              const shoal_ctrl_fl_gains *g, double z_d, int *no_authority);
double shoal_ctrl_fl_heading_at(const shoal_vehicle *v, const shoal_ctrl_fl_eval *e,
                                const double x[SHOAL_NSTATE], double psi_rad,
                                const shoal_actuators *act, const shoal_ctrl_fl_gains *g,
                                double psi_d, int *no_authority);
/* The laws over `count` lanes of ONE vehicle (≤ SHOAL_CTRL_LANES_MAX), inputs as rows of the
 * lanes (shoal_ctrl_fl_lanes_in, vehicle/control/fl_lanes.h): for each loop that is on, lane j's
 * output is what prepare + the _at law give lane j, bit for bit (0.0 without authority); the
 * outputs of loops that are off are not written. The baseline build of fl_lanes.h's
 * shoal_ctrl_fl_lanes_body, which a caller may compile for its own instruction sets. */
typedef struct shoal_ctrl_fl_lanes_in shoal_ctrl_fl_lanes_in;
void shoal_ctrl_fl_lanes(const shoal_vehicle *v, const shoal_ctrl_fl_gains *g, int on_speed,
                         int on_depth, int on_heading, size_t count,
                         const shoal_ctrl_fl_lanes_in *in, double *T_N, double *ds_rad,
                         double *dr_rad);

/* ---- one controller (ctrl.c) ---- */

typedef enum shoal_ctrl_scheme {
    SHOAL_CTRL_OFF = 0, /* hold the actuator at zero (fins) or at the trim rate (propeller) */
    SHOAL_CTRL_PID = 1,
    SHOAL_CTRL_LQR = 2,
    SHOAL_CTRL_FL = 3
} shoal_ctrl_scheme;
const char *shoal_ctrl_scheme_name(shoal_ctrl_scheme s); /* "off", "pid", "lqr", "fl" */
int shoal_ctrl_scheme_parse(const char *name);           /* −1 if unknown */

/* The loop indices (SHOAL_CTRL_SPEED, _DEPTH, _HEADING, _NLOOP) are declared at the top. */
const char *shoal_ctrl_loop_name(int loop); /* "speed", "depth", "heading" */

/* Reference shaping (ctrl.c): what keeps a setpoint step inside the vehicle's envelope, in every
 * front end (shoal control, shoal fleet, scenarios), for every scheme. When enabled, each control
 * step the loops track shaped references instead of the raw setpoints:
 *   depth    z_ref moves toward z_d at most depth_rate·dt (a ramp; from the vehicle's depth at
 *            the first step), and the depth the law is given stays within e_max of the vehicle,
 *            z_cmd = clamp(z_ref, z ± e_max), e_max the depth error at which the scheme's law
 *            settles to the pitch limit (design.depth_lead_max_m):
 *              LQR  δs = 0, q = 0 in δs = −K·[q, z − z_d, θ]: θ = −K_z e/K_θ, so
 *                   e_max = |K_θ/K_z| θ_max (the augmented gains when the loop has ξ)
 *              PID  θ_d = K_p1 e: e_max = θ_max/|K_p1| (its own θ_d limit is also min'd with it)
 *              FL   steady descent, ë = e⃛ = 0: λ₂₂ ż + λ₂₃ e = 0, ż = −U sin θ:
 *                   e_max = (λ₂₂/λ₂₃) U_op sin θ_max
 *            A steady dive at the ramp's rate pitches asin(depth_rate/u) (15.5° at 0.4 m/s and
 *            1.5 m/s), inside the default pitch limit, which binds when the vehicle lags.
 *   heading  ψ_ref turns toward ψ_d (the short way, wrapped) at most turn_rate·dt, from the
 *            vehicle's heading at the first step.
 * The speed setpoint is not shaped. Disabled, the laws get the raw setpoints (a raw step). */
typedef struct shoal_ctrl_shaping {
    int enabled;            /* 1 (default) shapes; 0 = raw steps */
    double depth_rate_m_s;  /* default 0.4 m/s, in (0, 5] */
    double pitch_max_rad;   /* default 20°, in [1°, 80°] */
    double turn_rate_rad_s; /* default 8°/s, in [0.5°, 90°]/s */
} shoal_ctrl_shaping;
void shoal_ctrl_shaping_default(shoal_ctrl_shaping *s);

/* Bounds of the shaping values (the loaders' and shoal_ctrl_design_make's check). */
#define SHOAL_CTRL_DEPTH_RATE_MAX_M_S 5.0
#define SHOAL_CTRL_PITCH_MIN_DEG 1.0
#define SHOAL_CTRL_PITCH_MAX_DEG 80.0
#define SHOAL_CTRL_TURN_RATE_MIN_DEG_S 0.5
#define SHOAL_CTRL_TURN_RATE_MAX_DEG_S 90.0

typedef struct shoal_doc shoal_doc; /* modules/base/shoal_doc.h */
typedef struct shoal_node shoal_node;
/* A `shaping:` value of a front end's file (shaping.c): true / false (on with the defaults /
 * raw steps), or a map {enabled: bool, depth_rate_m_s, pitch_max_deg, turn_rate_deg_s} over
 * *out's current values. Every value range-checked; the error names file:line:column and the
 * field. *out is untouched on failure. */
shoal_status shoal_ctrl_shaping_parse(const shoal_doc *doc, const shoal_node *n,
                                      shoal_ctrl_shaping *out, shoal_error *err);

typedef struct shoal_ctrl_config {
    shoal_ctrl_scheme scheme[SHOAL_CTRL_NLOOP];
    double U_op_m_s; /* operating speed of the linearisation, default 1.5 */
    shoal_ctrl_pid_gains pid;
    shoal_ctrl_lqr_weights lqr;
    shoal_ctrl_fl_gains fl;
    shoal_ctrl_shaping shaping; /* reference shaping, on by default */
} shoal_ctrl_config;
/* LQR on every loop, published gains, reference shaping on with its defaults. */
void shoal_ctrl_config_default(shoal_ctrl_config *c);

/* What a controller is designed from one vehicle: const while it runs. Re-make it after a
 * reassembly or a change of operating speed (the LQR gains depend on both). */
typedef struct shoal_ctrl_design {
    shoal_ctrl_config cfg;
    shoal_ctrl_linear lin;
    shoal_ctrl_lqr_gains lqr;
    double delta_max_rad;    /* fin limit the loops saturate at */
    double thrust_max_N;     /* thrust at the propeller's max rate at U_op */
    double depth_lead_max_m; /* shaping's e_max for the depth scheme (HUGE_VAL: unbounded) */
} shoal_ctrl_design;
shoal_status shoal_ctrl_design_make(const shoal_vehicle *v, const shoal_ctrl_config *cfg,
                                    shoal_ctrl_design *out, shoal_error *err);

typedef struct shoal_ctrl_setpoint {
    double u_m_s;   /* surge speed through the water, u_r = u − u_c (what an AUV's rpm/speed
                        map gives; over ground it is u_r plus the current's surge component) */
    double z_m;     /* depth (NED, positive down) */
    double psi_rad; /* heading */
} shoal_ctrl_setpoint;

/* What one controller keeps between steps, and its saturation report. */
typedef struct shoal_ctrl_state {
    shoal_ctrl_pid_loops pid;
    double t_s;                                /* time since reset */
    int saturated[SHOAL_CTRL_NLOOP];           /* the last command exceeded its limit */
    unsigned long sat_steps[SHOAL_CTRL_NLOOP]; /* steps with a command beyond its limit */
    double sat_first_s[SHOAL_CTRL_NLOOP], sat_last_s[SHOAL_CTRL_NLOOP]; /* −1 if never */
    double demand_max[SHOAL_CTRL_NLOOP]; /* largest |command| asked for (N or rad) */
    unsigned long steps;
    /* LQR integral states ξ (m, m·s, rad·s; see shoal_ctrl_lqr_gains), 0 for a loop without an
     * integrator, and the steps on which ξ was frozen because the actuator saturated. */
    double lqr_int[SHOAL_CTRL_NLOOP];
    unsigned long int_frozen[SHOAL_CTRL_NLOOP];
    /* Reference shaping (shoal_ctrl_shaping): the depth and heading references, set from the
     * vehicle at the first step after a reset (ref_started). */
    int ref_started;
    double ref_z_m, ref_psi_rad;
} shoal_ctrl_state;
void shoal_ctrl_reset(const shoal_ctrl_design *d, shoal_ctrl_state *s);

/* One control step: from the vehicle's state x (13, ν over ground), actuator state act and the
 * water current in the body frame nu_c (6, as the dynamics takes it; NULL = still water),
 * commands for the fins (rad, clamped to ±δ_max) and the propeller (rev/s, through
 * shoal_ctrl_thrust_to_rate). Every speed loop tracks the surge through the water
 * u_r = u − nu_c[0] and the thrust is inverted at u_r, the advance speed the propeller and the
 * drag see; in still water u_r = u exactly. Neither allocates nor fails. */
void shoal_ctrl_step(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_state *s,
                     const double x[SHOAL_NSTATE], const shoal_actuators *act, const double nu_c[6],
                     const shoal_ctrl_setpoint *sp, double dt_s, shoal_actuators *cmd);

/* shoal_ctrl_step in two halves around its thrust → rate inversion, so that a caller can invert
 * many vehicles' thrusts together (shoal_ctrl_thrust_to_rate_lanes): begin shapes the references
 * and runs the three laws (the fin commands and their reports), leaving in *pend the thrust
 * demand and the surge through the water to invert it at; end takes the inversion's result
 * (its return value tsat and rate n) and finishes the speed loop's report. begin,
 * shoal_ctrl_thrust_to_rate(v, pend.u_r_m_s, pend.T_N, &n), end is shoal_ctrl_step, bit for
 * bit (it is how shoal_ctrl_step runs). */
typedef struct shoal_ctrl_pending {
    double T_N;     /* thrust demand, N */
    double u_r_m_s; /* surge through the water it is inverted at, m/s */
} shoal_ctrl_pending;
void shoal_ctrl_step_begin(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_state *s,
                           const double x[SHOAL_NSTATE], const shoal_actuators *act,
                           const double nu_c[6], const shoal_ctrl_setpoint *sp, double dt_s,
                           shoal_actuators *cmd, shoal_ctrl_pending *pend);
/* shoal_ctrl_step_begin with x's pitch and yaw given, th = shoal_quat_pitch(x + 3) and
 * psi = shoal_quat_yaw(x + 3) (the same bits when they are): a caller stepping many vehicles
 * computes the angles of all of them in one loop, which vectorises (vehicle/shoal_arc.h). */
void shoal_ctrl_step_begin_at(const shoal_ctrl_design *d, const shoal_vehicle *v,
                              shoal_ctrl_state *s, const double x[SHOAL_NSTATE], double th,
                              double psi, const shoal_actuators *act, const double nu_c[6],
                              const shoal_ctrl_setpoint *sp, double dt_s, shoal_actuators *cmd,
                              shoal_ctrl_pending *pend);
void shoal_ctrl_step_end(const shoal_ctrl_design *d, shoal_ctrl_state *s,
                         const shoal_ctrl_setpoint *sp, const shoal_ctrl_pending *pend, int tsat,
                         double n, double dt_s, shoal_actuators *cmd);

/* shoal_ctrl_step_begin_at and shoal_ctrl_step_end for up to SHOAL_CTRL_LANES_MAX vehicles of
 * ONE design and vehicle, in phases over the lanes (ctrl.c), which a fleet runs for the lanes of
 * one configuration: the design's schemes are the same on every lane, so each phase is one loop
 * with no scheme dispatch inside it, and the feedback-linearisation laws and the thrust
 * inversion can be evaluated over all the lanes together in between. Per lane, every operation,
 * its order and its tests are the single-vehicle functions' (the same static helpers): lane j
 * ends with the bits shoal_ctrl_step_begin_at (with the same th, psi, and nu_c non-NULL) then
 * shoal_ctrl_step_end give its controller state s[j] and commands. The phases, in order:
 *   the caller fills count, s and the inputs;
 *   shoal_ctrl_lanes_shape    the shaped references z_d, psi_d (as shoal_ctrl_step_begin_at);
 *   the caller fills fl_T / fl_ds / fl_dr for the loops whose scheme is SHOAL_CTRL_FL, with
 *                             what shoal_ctrl_fl_{speed,depth,heading}_at give at z_d, psi_d;
 *   shoal_ctrl_lanes_begin    the laws, the fin commands (clamped) and their reports, the thrust
 *                             demand T (to invert at u_r);
 *   the caller inverts T at u_r (shoal_ctrl_thrust_to_rate's bits);
 *   shoal_ctrl_lanes_end      the speed loop's report and the clocks. */
typedef struct shoal_ctrl_lanes {
    size_t count; /* ≤ SHOAL_CTRL_LANES_MAX */
    shoal_ctrl_state *s[SHOAL_CTRL_LANES_MAX];
    /* in: per lane, what shoal_ctrl_step_begin_at reads of x, th, psi, nu_c and the setpoint;
     * the caller's rows (count values each), read only */
    const double *z_m;               /* depth x[2] */
    const double *q_rad_s, *r_rad_s; /* x[11], x[12] */
    const double *sp_u_m_s, *sp_z_m, *sp_psi_rad;
    double u_r_m_s[SHOAL_CTRL_LANES_MAX]; /* surge through the water x[7] − nu_c[0] */
    double th_rad[SHOAL_CTRL_LANES_MAX], psi_rad[SHOAL_CTRL_LANES_MAX];
    /* shoal_ctrl_lanes_shape's out: the depth and heading the laws track */
    double z_d_m[SHOAL_CTRL_LANES_MAX], psi_d_rad[SHOAL_CTRL_LANES_MAX];
    /* the caller's, for the feedback-linearisation loops: the laws' values (N, rad, rad) */
    double fl_T_N[SHOAL_CTRL_LANES_MAX], fl_ds_rad[SHOAL_CTRL_LANES_MAX];
    double fl_dr_rad[SHOAL_CTRL_LANES_MAX];
    /* shoal_ctrl_lanes_begin's out: the thrust demand, and the clamped fin commands into the
     * caller's rows ds_rad and dr_rad */
    double T_N[SHOAL_CTRL_LANES_MAX];
    double *ds_rad, *dr_rad;
} shoal_ctrl_lanes;
void shoal_ctrl_lanes_shape(const shoal_ctrl_design *d, shoal_ctrl_lanes *L, double dt_s);
void shoal_ctrl_lanes_begin(const shoal_ctrl_design *d, const shoal_vehicle *v, shoal_ctrl_lanes *L,
                            double dt_s);
/* tsat[j], n_rps[j]: the inversion's return value and rate for lane j. */
void shoal_ctrl_lanes_end(const shoal_ctrl_design *d, shoal_ctrl_lanes *L, const int *tsat,
                          const double *n_rps, double dt_s);

/* ---- closed-loop runs and metrics (run.c) ---- */

#define SHOAL_CTRL_MAX_SEGMENTS 32

/* A setpoint schedule: segment k holds from t_s[k] until the next one. */
typedef struct shoal_ctrl_schedule {
    size_t n;
    double t_s[SHOAL_CTRL_MAX_SEGMENTS];
    shoal_ctrl_setpoint sp[SHOAL_CTRL_MAX_SEGMENTS];
} shoal_ctrl_schedule;

/* One logged sample of a run. */
typedef struct shoal_ctrl_sample {
    double t_s;
    double pos_m[3];     /* NED */
    double euler_rad[3]; /* φ θ ψ */
    double nu[6];        /* u v w p q r */
    shoal_actuators act; /* actuator state (rad, rad, rev/s) */
    shoal_actuators cmd; /* commands */
    shoal_ctrl_setpoint sp;
    double u_r_m_s;  /* surge through the water, u − u_c (= nu[0] in still water) */
    double thrust_N; /* total thrust at this sample (at u_r) */
} shoal_ctrl_sample;

typedef struct shoal_ctrl_run_def {
    double dt_s; /* RK4 and control step, default 0.01 */
    double duration_s;
    double x0[SHOAL_NSTATE]; /* initial state */
    shoal_actuators act0;    /* initial actuator state */
    int log_every;           /* log one sample every k steps (≥ 1) */
    double theta_limit_rad;  /* |θ| beyond this = diverged (default 80°) */
                             // clang-format off
    double current_ned_m_s[3]; /* uniform water current, NED (default 0: still water); the
    // clang-format on
                                  controller and the dynamics get ν_c = Rᵀ(q) v_c each step */
} shoal_ctrl_run_def;
void shoal_ctrl_run_def_default(shoal_ctrl_run_def *r); /* at rest at the surface, level */

typedef struct shoal_ctrl_run_result {
    size_t nlog;              /* samples written */
    int diverged;             /* state non-finite or |θ| past the limit: the run stopped */
    double t_end_s;
    shoal_ctrl_state ctrl;    /* the controller's final state: saturation report */
} shoal_ctrl_run_result;

/* Run the closed loop on the full nonlinear model: each step the controller reads the state,
 * the actuators move toward the commands (shoal_actuators_step), then one RK4 step. log has room
 * for cap samples (extra samples are dropped). Fails only on bad arguments. */
shoal_status shoal_ctrl_run(const shoal_vehicle *v, const shoal_ctrl_design *d,
                            const shoal_ctrl_run_def *r, const shoal_ctrl_schedule *sched,
                            shoal_ctrl_sample *log, size_t cap, shoal_ctrl_run_result *res,
                            shoal_error *err);

/* Step-response metrics of y(t) (n samples) for a step at t_step to y_sp, from y0 = y(t_step):
 *   rise     10 % → 90 % of the step, s (NaN if never reached)
 *   settle   2 % band: time after t_step of the last exit from |y − y_sp| ≤ 2 % |step| (NaN if
 *            still outside at the end)
 *   overshoot  max past y_sp in the step's direction, % of |step| (≥ 0)
 *   sse      |y_sp − y(end)|, the steady-state error at the end of the run */
typedef struct shoal_ctrl_metrics {
    double y0, y_sp, y_end;
    double rise_s, settle_s, overshoot_pct, sse;
} shoal_ctrl_metrics;
void shoal_ctrl_step_metrics(const double *t, const double *y, size_t n, double t_step,
                             double y_sp, shoal_ctrl_metrics *m);


/* ---- guidance (guidance.c) ---- */

#define SHOAL_CTRL_MAX_WAYPOINTS 64

typedef struct shoal_ctrl_waypoint {
    double x_m, y_m;    /* NED north, east */
    double z_m;         /* depth, or altitude above the seabed when altitude = 1 */
    int altitude;
    double u_m_s;       /* speed on the leg toward this waypoint; ≤ 0 = the mission's speed */
} shoal_ctrl_waypoint;

typedef struct shoal_ctrl_mission {
    size_t n;
    shoal_ctrl_waypoint wp[SHOAL_CTRL_MAX_WAYPOINTS];
    double speed_m_s;       /* default speed, 1.5 */
    double lookahead_m;     /* LOS lookahead Δ, default 10 m */
    double accept_m;        /* acceptance radius, default 3 m */
    double timeout_s;       /* mission time limit (failed past it); 0 = none */
    double diverge_m;       /* |cross-track| beyond this = diverged, default 50 m */
} shoal_ctrl_mission;
void shoal_ctrl_mission_default(shoal_ctrl_mission *m);

/* ---- readers from a shoal file (ctrl_io.c): one per concept, for every file type ---- */

/* A `control:` node over *out's current values (shoal_ctrl_config_default first): a scheme
 * name (every loop), or a map {scheme: name | {speed, depth, heading}, speed, depth, heading
 * (one loop's scheme), design_speed_m_s (0.1..5), pid: {...}, lqr: {...}, fl: {...}, shaping}.
 * The old names U_op, operating_speed and integrators are refused with their new ones. */
shoal_status shoal_ctrl_config_from_node(const shoal_doc *doc, const shoal_node *n,
                                         shoal_ctrl_config *out, shoal_error *err);
/* A `schedule:` list [{t_s, speed_m_s, depth_m, heading_deg}, ...]: t_s from 0, increasing, at
 * most t_max_s. With from given a missing field keeps the previous setpoint's value (the first
 * entry's from *from); with from NULL every field is required. */
shoal_status shoal_ctrl_schedule_from_node(const shoal_doc *doc, const shoal_node *seq,
                                           const shoal_ctrl_setpoint *from, double t_max_s,
                                           shoal_ctrl_schedule *out, shoal_error *err);
/* One waypoint: [north, east] (z = z_prev_m, which may be NaN), [north, east, depth] m or, when
 * allow_map, {x_m, y_m, depth_m | altitude_m, speed_m_s} (a map without a depth keeps
 * z_prev_m). North and east within ±10^7 m, depth and altitude in [0, 1000] m. */
shoal_status shoal_ctrl_waypoint_from_node(const shoal_doc *doc, const shoal_node *p,
                                           double z_prev_m, int allow_map, shoal_ctrl_waypoint *out,
                                           shoal_error *err);
/* A `waypoints:` map {speed_m_s, lookahead_m, accept_m, timeout_s, diverge_m, relative (only
 * when relative is non-NULL), points: [waypoint, ...]} over *out's current values
 * (shoal_ctrl_mission_default first). A point without a depth keeps the previous point's (the
 * first: depth0_m; NaN = the first must give one). */
shoal_status shoal_ctrl_mission_from_node(const shoal_doc *doc, const shoal_node *n,
                                          double depth0_m, shoal_ctrl_mission *out, int *relative,
                                          shoal_error *err);

typedef enum shoal_ctrl_mission_status {
    SHOAL_MISSION_ACTIVE = 0,
    SHOAL_MISSION_REACHED = 1,  /* every waypoint entered within the acceptance radius */
    SHOAL_MISSION_FAILED = 2,   /* timed out, or a waypoint was passed outside its radius */
    SHOAL_MISSION_DIVERGED = 3  /* cross-track past the limit, or the vehicle state went bad */
} shoal_ctrl_mission_status;
const char *shoal_ctrl_mission_status_name(int s); /* "active", "reached", "failed", "diverged" */

typedef struct shoal_ctrl_guidance {
    size_t leg;                /* index of the waypoint being steered to */
    int status;                /* shoal_ctrl_mission_status */
    double from_m[2];          /* start of the current leg (the previous waypoint or start) */
    double xtrack_m;           /* signed cross-track error (positive: right of the track) */
    double max_xtrack_m;       /* largest |cross-track| so far */
    double sum_xtrack2, n_xtrack; /* for the RMS */
    size_t missed;             /* waypoints passed outside the acceptance radius */
    double t_s;
    double psi_hold_rad;       /* heading held once the mission ended */
} shoal_ctrl_guidance;

/* Start a mission at NED position pos (3). */
void shoal_ctrl_guidance_reset(const shoal_ctrl_mission *m, shoal_ctrl_guidance *g,
                               const double pos[3], double psi_rad);

/* One guidance step: line-of-sight heading along the leg from g->from_m to waypoint g->leg,
 *   α = atan2(Δy, Δx), e = −(x − x₀) sin α + (y − y₀) cos α,  ψ_d = α + atan2(−e, Δ);
 * the waypoint counts as reached inside the acceptance radius; a waypoint whose leg is overrun
 * (along-track past the leg's end) without entering it is missed. Depth setpoint: the waypoint's
 * depth, or for altitude, z_d = z + (altitude_meas − altitude_d) (altitude_meas < 0 = unknown:
 * hold z). state_ok = 0 marks the mission diverged. Fills sp. */
void shoal_ctrl_guidance_step(const shoal_ctrl_mission *m, shoal_ctrl_guidance *g,
                              const double pos[3], double altitude_m, int state_ok, double dt_s,
                              shoal_ctrl_setpoint *sp);

/* A closed-loop run steered by guidance instead of a schedule (run.c): stops when the mission
 * is no longer active or at r->duration_s. */
shoal_status shoal_ctrl_run_mission(const shoal_vehicle *v, const shoal_ctrl_design *d,
                                    const shoal_ctrl_run_def *r, const shoal_ctrl_mission *m,
                                    shoal_ctrl_sample *log, size_t cap, shoal_ctrl_run_result *res,
                                    shoal_ctrl_guidance *g, shoal_error *err);

/* ---- control experiments (experiment.c) ----
 * A control file (the YAML files under scenarios/control/) loaded and checked, and one trial of
 * it: the vehicle assembled, the controllers designed, the closed loop run on the full nonlinear
 * model, and the step-response metrics of the loops whose setpoint steps. Nothing here prints;
 * `shoal control` (scenarios/cli/cmd_control.c) is the adapter of argv, printing and plots. */
#define SHOAL_CTRL_MAX_COMPARE 32

/* One control file, parsed. */
typedef struct shoal_ctrl_experiment {
    char path[1024];
    char name[SHOAL_NAME_MAX];
    char experiment[SHOAL_NAME_MAX];
    char vehicle_path[1024];
    shoal_ctrl_config cfg;
    shoal_ctrl_run_def run;
    int rpm_trim;
    int has_mission;
    shoal_ctrl_schedule sched;
    shoal_ctrl_mission mission;
    int step_loop; /* loop the metrics describe: −1 = every loop whose setpoint changes */
} shoal_ctrl_experiment;

/* One finished run. */
typedef struct shoal_ctrl_trial {
    shoal_ctrl_experiment f;
    shoal_vehicle v;
    shoal_ctrl_design d;
    shoal_ctrl_sample *log;
    size_t cap;
    shoal_ctrl_run_result res;
    shoal_ctrl_guidance g;
    shoal_ctrl_metrics m[SHOAL_CTRL_NLOOP];
    int has_m[SHOAL_CTRL_NLOOP];
    double max_ds_deg, max_dr_deg, max_pitch_deg;
} shoal_ctrl_trial;

/* Load and check a control file into f (the vehicle path resolved against its directory). */
shoal_status shoal_ctrl_experiment_load(const char *path, shoal_ctrl_experiment *f,
                                        shoal_error *err);

/* A compare file: `compare: [a.yaml, b.yaml, ...]`, paths relative to it, written to out (at most
 * SHOAL_CTRL_MAX_COMPARE). Returns the count, or 0 if the file is a plain control file, -1 on
 * error. */
int shoal_ctrl_compare_list(const char *path, char (*out)[1024], shoal_error *err);

/* The trial's vehicle, loaded and assembled from r->f (r->f loaded first). */
shoal_status shoal_ctrl_trial_vehicle(shoal_ctrl_trial *r, shoal_error *err);

/* Design the controllers, run the trial into r->log (allocated here; the caller frees it, also
 * after a failure) and compute its metrics. */
shoal_status shoal_ctrl_trial_run(shoal_ctrl_trial *r, shoal_error *err);

/* A loop's measured value in a sample: speed through the water (m/s), depth (m), or heading
 * (rad) unwrapped about ref_rad so a 180-degree turn reads 0 to 180. */
double shoal_ctrl_loop_value(const shoal_ctrl_sample *s, int loop, double ref_rad);

#ifdef __cplusplus
}
#endif
#endif
