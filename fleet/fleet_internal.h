/* fleet_internal.h — the fleet's structure-of-arrays layout (CONTRIBUTING.md §3), shared by the
 * fleet sources.
 *
 * Every per-lane quantity is declared once, in one of the X-macro tables below, with its type,
 * width, unit and frame; allocation, reset, the CSV header and the state hash are generated from
 * the tables, so adding a column is one line. A quantity of width w is w arrays of `cap` values
 * (component k of lane i at base[k·cap + i]); every array starts on a 64-byte boundary and cap is
 * a multiple of the block size, so a block's slice of any array is aligned.
 *
 * World hooks (read by every step, written by the world between steps):
 *   nuc       (6 × cap) body-frame water current ν_c = [u v w p q r]_c, m/s and rad/s; every
 *             hydrodynamic term takes ν_r = ν − ν_c (vehicle/MODEL.md §9). Zero by default.
 *   altitude  (cap) altitude above the seabed, m; +INFINITY (the world's "nothing there") by
 *             default. Waypoint guidance reads it for altitude waypoints (a non-finite value is
 *             passed as −1, vehicle/control's "unknown", which holds the depth).
 */
#ifndef SHOAL_FLEET_INTERNAL_H
#define SHOAL_FLEET_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "shoal_fleet.h"

/* State, scalar columns: X(name, C type, width, unit, frame, reset value, CSV column names) */
#define SHOAL_FLEET_STATE_TABLE(X)                                                           \
    X(pos, double, 3, "m", "NED", 0.0, "x_m y_m z_m")                                        \
    X(quat, double, 4, "1", "body to NED", 0.0, "qw qx qy qz")                               \
    X(nu, double, 6, "m/s (u v w), rad/s (p q r)", "body", 0.0,                              \
      "u_m_s v_m_s w_m_s p_rad_s q_rad_s r_rad_s")                                           \
    X(fin, double, 2, "rad", "body", 0.0, "dr_rad ds_rad")                                   \
    X(prop, double, 1, "rev/s", "shaft", 0.0, "n_rps")                                       \
    X(cmd, double, 3, "rad, rad, rev/s", "body", 0.0, "dr_cmd_rad ds_cmd_rad n_cmd_rps")     \
    X(setpoint, double, 3, "m/s, m, rad", "NED", 0.0, "speed_d_m_s depth_d_m heading_d_rad") \
    X(status, uint8_t, 1, "-", "-", SHOAL_FLEET_ACTIVE, "status")                            \
    X(reason, uint8_t, 1, "-", "-", SHOAL_FLEET_REASON_NONE, "reason")                       \
    X(manual, uint8_t, 1, "-", "-", 0, "manual")                                             \
    X(t_frozen, double, 1, "s", "-", NAN, "t_frozen_s")

/* Energy state, integrated each step (fleet_step.c's block_energy): X(name, unit, what, CSV
 * column, reset value). Logged, checkpointed and hashed by shoal_fleet_energy_hash, but kept out
 * of shoal_fleet_hash: that hash is of the trajectory (position, attitude, velocity, actuators,
 * controllers), which energy bookkeeping does not change, and its committed values stay valid.
 *   e_prop   (cap) electrical energy drawn by the propellers, ∫ Σ P_shaft/η dt, J
 *   e_hotel  (cap) electrical energy drawn by the hotel load, ∫ P_hotel dt, J
 *   e_extra  (cap) energy charged from outside the step (the modem's messages), J
 *   p_prop   (cap) the propellers' electrical power at the end of the last step, W (NaN before
 *            the first step): the trapezoid's left end for the next one
 * Energy left = E_cap − (e_prop + e_hotel + e_extra). */
#define SHOAL_FLEET_ENERGY_TABLE(X)                                             \
    X(e_prop, "J", "propulsion energy used", "e_prop_J", 0.0)                   \
    X(e_hotel, "J", "hotel energy used", "e_hotel_J", 0.0)                      \
    X(e_extra, "J", "energy charged from outside (messages)", "e_extra_J", 0.0) \
    X(p_prop, "W", "propellers' electrical power", "p_prop_W", NAN)

/* Navigation state (fleet_nav.c's shoal_fleet_nav_block, run only when some lane's navigation is
 * not truth): X(name, width, unit, what, CSV columns, reset value), all double. Logged (est and
 * the 1-σ error in the scenario's state.csv), checkpointed, and hashed into shoal_fleet_hash only
 * when navigation is on, so the committed hashes of runs on the truth stay valid. The filter's
 * state is x = (x̂, ŷ, b̂_ψ, ĉ_N, ĉ_E, ŝ): position, heading bias, water current, the velocity
 * sensor's scale-factor error.
 *   est     (2 × cap) estimated horizontal position, NED, m; NaN until the lane's first step,
 *           which starts it at the true position (a surveyed start)
 *   bias    (cap) estimated heading bias b̂_ψ, rad; NaN until the first navigation sample, which
 *           sets it to 0 with the prior variance b_ψ² + σ_b² (the AHRS's declared bias and spread)
 *   cur     (2 × cap) estimated water current over ground, NED, m/s (used without bottom lock)
 *   scale   (cap) estimated scale-factor error ŝ of the velocity source in use (1)
 *   vel     (2 × cap) estimated velocity over ground at the last sample, NED, m/s (to carry a
 *           delayed fix forward)
 *   P       (21 × cap) the covariance of x, upper triangle row by row (SHOAL_NAV_PIDX), SI
 *   t_surf  (cap) time the lane came within 0.5 m of the surface, s; NaN while deeper
 *   t_fix   (cap) time of the last GPS fix, s; −inf before the first
 *   fixes   (cap) GPS fixes fused
 *   rfixes  (cap) ranges fused (LBL transponders and cooperative one-way travel time)
 *   ufixes  (cap) USBL fixes fused
 *   dist    (cap) horizontal distance travelled over ground (true), m
 *   err_max (cap) largest horizontal error |est − p| at a navigation sample, m
 *   err_sq  (cap) Σ |est − p|² Δt over the samples, m² s (RMS = sqrt(err_sq / t_nav))
 *   t_nav   (cap) Σ Δt, s
 *   vsrc    (cap) velocity source of the last sample: 0 the speed through the water (the
 *           propeller's estimate), 1 DVL water track, 2 DVL bottom lock; −1 before the first */
#define SHOAL_FLEET_NAV_TABLE(X)                                                        \
    X(est, 2, "m", "estimated position, NED", "est_x_m est_y_m", NAN)                   \
    X(bias, 1, "rad", "estimated heading bias", "bias_rad", NAN)                        \
    X(cur, 2, "m/s", "estimated current, NED", "cur_n_m_s cur_e_m_s", 0.0)              \
    X(scale, 1, "1", "estimated velocity scale-factor error", "scale", 0.0)             \
    X(vel, 2, "m/s", "estimated velocity over ground, NED", "vel_n_m_s vel_e_m_s", 0.0) \
    X(P, SHOAL_NAV_NP, "SI", "covariance of x, upper triangle", "P00 .. P55", 0.0)      \
    X(t_surf, 1, "s", "time surfaced (within 0.5 m)", "t_surf_s", NAN)                  \
    X(t_fix, 1, "s", "time of the last GPS fix", "t_fix_s", -INFINITY)                  \
    X(fixes, 1, "1", "GPS fixes fused", "fixes", 0.0)                                   \
    X(rfixes, 1, "1", "ranges fused", "rfixes", 0.0)                                    \
    X(ufixes, 1, "1", "USBL fixes fused", "ufixes", 0.0)                                \
    X(dist, 1, "m", "distance travelled", "dist_m", 0.0)                                \
    X(err_max, 1, "m", "largest navigation error", "err_max_m", 0.0)                    \
    X(err_sq, 1, "m^2 s", "integrated squared error", "err_sq_m2s", 0.0)                \
    X(t_nav, 1, "s", "time navigated", "t_nav_s", 0.0)                                  \
    X(vsrc, 1, "-", "velocity source", "vsrc", 0.0)

/* State kept whole per lane, one struct per lane: X(name, C type, what). The controller's and the
 * guidance's states are vehicle/control's own structs (integrators, saturation counters, the
 * waypoint leg, cross-track statistics), so they stay exactly what shoal_ctrl_step and
 * shoal_ctrl_guidance_step expect whatever fields control adds; only scalar code touches them. */
#define SHOAL_FLEET_BLOB_TABLE(X)                                                   \
    X(ctrl, shoal_ctrl_state, "controller: PID/LQR integrators, saturation report") \
    X(guid, shoal_ctrl_guidance, "guidance: leg, mission status, cross-track")

/* Model, read-only in a step, one per configuration (shoal_fleet_config.model): X(name, width,
 * unit, what), all double. The mass properties: */
#define SHOAL_FLEET_MASS_TABLE(X)                                              \
    X(W, 1, "N", "weight W = m g")                                             \
    X(B, 1, "N", "buoyancy B = rho g V")                                       \
    X(mass, 1, "kg", "mass")                                                   \
    X(rg, 3, "m", "CG, body frame")                                            \
    X(inertia, 9, "kg m^2", "inertia about the origin (CB), row-major")        \
    X(minv, 36, "SI", "(M_RB + M_A)^-1, row-major, nu order")                  \
    X(env_sin_pitch, 1, "1", "envelope: sin of the largest pitch, sin 80 deg") \
    X(env_speed, 1, "m/s", "envelope: largest speed, 5 U_op")
/* and the coefficients, each the shoal_coeffs field of the same name: the rows of vehicle/'s
 * SHOAL_COEFF_TABLE (field, unit, what), declared there once. The kernel reads every one but the
 * five added masses that enter only through (M_RB + M_A)^-1 (minv above: K_pdot, M_qdot, N_rdot,
 * Y_rdot, Z_qdot); those have their slots too (five doubles per configuration and block). */
#define SHOAL_FLEET_COEFF_TABLE(X) SHOAL_COEFF_TABLE(X)

/* The model's slots, one double each: component k of mass column `name` is slot
 * SHOAL_FLEET_MD_name + k, coefficient `name` slot SHOAL_FLEET_MD_name; SHOAL_FLEET_MODEL_SLOTS
 * in all. A configuration holds them packed (shoal_fleet_config.model); the step gathers them
 * into a block's scratch, B lanes each (shoal_fleet_scratch_model). */
enum {
#define SHOAL_X(name, width, unit, what) \
    SHOAL_FLEET_MD_##name, SHOAL_FLEET_MD_##name##_last = SHOAL_FLEET_MD_##name + (width)-1,
    SHOAL_FLEET_MASS_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what) SHOAL_FLEET_MD_##name,
        SHOAL_FLEET_COEFF_TABLE(SHOAL_X)
#undef SHOAL_X
            SHOAL_FLEET_MODEL_SLOTS
};

/* Per-lane bookkeeping and the world hooks: X(name, C type, width, reset value).
 *   surface  (cap) 1: the lane's configuration is a surface craft (shoal_vehicle.surface), which
 *            the kernel projects onto its plane after each step (shoal_vehicle_surface_project);
 *            0 a free vehicle. Set from the lane's configuration (fleet.c's
 *            shoal_fleet_lane_flags) at creation, at a reconfiguration and at a restore. */
#define SHOAL_FLEET_LANE_TABLE(X)            \
    X(config, uint32_t, 1, 0)                \
    X(entry, uint32_t, 1, 0)                 \
    X(origin, double, 2, 0.0)                \
    X(nuc, double, 6, 0.0)                   \
    X(altitude, double, 1, INFINITY)         \
    X(nav_mode, uint8_t, 1, SHOAL_NAV_TRUTH) \
    X(nav_aid, uint8_t, 1, 0)                \
    X(nav_seed, uint64_t, 1, 0)              \
    X(surface, uint8_t, 1, 0)

typedef struct shoal_fleet_state_soa {
#define SHOAL_X(name, type, width, unit, frame, reset, cols) type *name;
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
} shoal_fleet_state_soa;

typedef struct shoal_fleet_energy_soa {
#define SHOAL_X(name, unit, what, col, reset) double *name;
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
} shoal_fleet_energy_soa;

typedef struct shoal_fleet_nav_soa {
#define SHOAL_X(name, width, unit, what, cols, reset) double *name;
    SHOAL_FLEET_NAV_TABLE(SHOAL_X)
#undef SHOAL_X
} shoal_fleet_nav_soa;

typedef struct shoal_fleet_blob_soa {
#define SHOAL_X(name, type, what) type *name;
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
} shoal_fleet_blob_soa;

typedef struct shoal_fleet_lane_soa {
#define SHOAL_X(name, type, width, reset) type *name;
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
} shoal_fleet_lane_soa;

/* A configuration: one vehicle definition, its model and control design, X(name, C type,
 * what). Lanes point at it by index; the address is stable (references keep pointers), and it is
 * const once added. A snapshot holds every field (fleet_snapshot.c), so a restore designs
 * nothing. */
#define SHOAL_FLEET_CONFIG_TABLE(X)                                                           \
    X(def, shoal_vehicle_def, "the vehicle definition (what a reconfiguration edits)")        \
    X(veh, shoal_fleet_vehicle, "its assembled model and controller design")                  \
    X(entry, uint32_t, "the entry whose control configuration and mission it serves")         \
    X(prop_decay, double, "shoal_actuators_decay(&veh.v, dt): once, not every step")          \
    X(nav_every, unsigned, "navigation sample every k steps: the DVL's rate, else control's") \
    X(lbl_every, unsigned, "LBL interrogation every k steps (a multiple of nav_every)")

typedef struct shoal_fleet_config {
#define SHOAL_X(name, type, what) type name;
    SHOAL_FLEET_CONFIG_TABLE(SHOAL_X)
#undef SHOAL_X
    /* The model (CONTRIBUTING.md §2; MuJoCo's const mjModel *), SHOAL_FLEET_MODEL_SLOTS
     * doubles packed from veh by shoal_fleet_config_pack (fleet.c) when the configuration is
     * added or restored; a function of the fields above, so not in a snapshot. Every lane of
     * the configuration reads this one copy. */
    double model[SHOAL_FLEET_MODEL_SLOTS];
} shoal_fleet_config;

/* Scratch of one thread for one block of B lanes, slot by slot: X(name, width, what). Slot k of
 * a name is the B doubles at scratch + (SHOAL_FLEET_SCR_name + k)·B (fleet_step.c's SHOAL_S). */
#define SHOAL_FLEET_SCRATCH_TABLE(X)                                                  \
    X(y, SHOAL_NSTATE, "RK4 stage input y, state order; after stage 4 the new state") \
    X(acc, SHOAL_NSTATE, "RK4 running sum k1 + 2k2 + 2k3, state order")               \
    X(thr_X, 1, "propeller surge force at the stage input, N")                        \
    X(thr_K, 1, "propeller roll moment at the stage input, N m")                      \
    X(qn, 1, "|q| of the new state's quaternion")                                     \
    X(why, 1, "containment verdict: 0, or the reason to freeze the lane")

/* The first slot of each name (SHOAL_FLEET_SCR_y, ...), and SHOAL_FLEET_SCRATCH_ARRAYS slots in
 * all. */
enum {
#define SHOAL_X(name, width, what) \
    SHOAL_FLEET_SCR_##name, SHOAL_FLEET_SCR_##name##_last = SHOAL_FLEET_SCR_##name + (width)-1,
    SHOAL_FLEET_SCRATCH_TABLE(SHOAL_X)
#undef SHOAL_X
        SHOAL_FLEET_SCRATCH_ARRAYS
};

/* After those slots a thread's scratch holds the block's model (run_block): model slot s
 * (SHOAL_FLEET_MD_*), lane i − b0 of the block at [i − b0], is the B doubles at
 * shoal_fleet_scratch_model(scratch, B, s), slots B + SHOAL_FLEET_MODEL_PAD doubles apart: the
 * kernel reads some 90 model slots together, lane by lane, and at exactly B apart (512 B for
 * B = 64) every eighth slot would fall in the same set of a 4 kB-way L1 cache. Then one double,
 * shoal_fleet_scratch_model_of: c + 1 when the slots hold configuration c's values in every
 * lane, else 0. */
#define SHOAL_FLEET_MODEL_PAD 8
static inline double *shoal_fleet_scratch_model(double *scr, size_t B, size_t s) {
    return scr + (size_t)SHOAL_FLEET_SCRATCH_ARRAYS * B + s * (B + SHOAL_FLEET_MODEL_PAD);
}
static inline double *shoal_fleet_scratch_model_of(double *scr, size_t B) {
    return shoal_fleet_scratch_model(scr, B, SHOAL_FLEET_MODEL_SLOTS);
}
/* The doubles of one thread's scratch for blocks of B lanes. */
static inline size_t shoal_fleet_scratch_doubles(size_t B) {
    return (size_t)SHOAL_FLEET_SCRATCH_ARRAYS * B +
           (size_t)SHOAL_FLEET_MODEL_SLOTS * (B + SHOAL_FLEET_MODEL_PAD) + SHOAL_FLEET_MODEL_PAD;
}

/* The containment rule of shoal_fleet_check on plain doubles, written without short-circuits so
 * the fleet's vector pass and the scalar reference evaluate one function:
 *   non-finite state or actuator → NONFINITE; |sin θ| = |2(wy − xz)| > sin 80° → PITCH
 // clang-format off
 *   (θ = asin(2(wy − xz)), shoal_quat_to_euler; asin is increasing); u² + v² + w² > v_max² →
 // clang-format on
 *   SPEED. */
static inline int shoal_fleet_envelope(double sin_pitch_max, double speed_max,
                                       const double x[SHOAL_NSTATE], double dr, double ds,
                                       double n) {
    const int finite = isfinite(dr) & isfinite(ds) & isfinite(n) & isfinite(x[0]) & isfinite(x[1]) &
                       isfinite(x[2]) & isfinite(x[3]) & isfinite(x[4]) & isfinite(x[5]) &
                       isfinite(x[6]) & isfinite(x[7]) & isfinite(x[8]) & isfinite(x[9]) &
                       isfinite(x[10]) & isfinite(x[11]) & isfinite(x[12]);
    const double s = 2.0 * (x[3] * x[5] - x[4] * x[6]);
    const double v2 = x[7] * x[7] + x[8] * x[8] + x[9] * x[9];
    const int pitch = fabs(s) > sin_pitch_max, speed = v2 > speed_max * speed_max;
    /* The first rule that fails, as arithmetic (no branch the vectoriser would have to undo). */
    const int nf = !finite, p = finite & pitch, sp = finite & !pitch & speed;
    return nf * SHOAL_FLEET_REASON_NONFINITE + p * SHOAL_FLEET_REASON_PITCH +
           sp * SHOAL_FLEET_REASON_SPEED;
}

struct shoal_fleet;
/* The dynamics of one block for one step: RK4, renormalisation, containment (fleet_step.c). */
/* The kernel takes the fleet const: it cannot change the fleet's sizes, counters or table
 * pointers or its configurations (const, their models included); it writes the state arrays of
 * the block and its scratch, and reads the block's model from the scratch's model slots, which
 * run_block has filled before it (its pointers to them are const double). */
typedef void (*shoal_fleet_rk4_fn)(const struct shoal_fleet *f, double *scratch, size_t b0,
                                   size_t nb, uint64_t step);

struct shoal_fleet {
    size_t n, cap, block, nblocks;
    size_t range_first, range_end; /* lanes the step advances (shoal_fleet_set_range) */
    double dt_s;
    unsigned control_every, nthreads;
    uint64_t step;
    shoal_fleet_isa isa;
    shoal_fleet_rk4_fn rk4;

    shoal_fleet_state_soa st;
    shoal_fleet_energy_soa en;
    shoal_fleet_nav_soa nv; /* allocated only when nav_on (NULL pointers otherwise) */
    int nav_on;  /* some lane's navigation is not truth (then only is any lane's nav_mode not) */
    size_t nlbl; /* fixed LBL transponders (shoal_fleet_set_transponders) */
    double lbl_m[SHOAL_NAV_MAX_TRANSPONDERS][3]; /* their positions, NED, m */
    shoal_fleet_blob_soa bl;
    shoal_fleet_lane_soa ln;
    void *soa_mem; /* every array above, one allocation */
    size_t soa_bytes;

    size_t nconfigs, capconfigs;
    const shoal_fleet_config **configs; /* the configuration set: each const once added */
    size_t nentries;
    shoal_fleet_mission *missions; /* per entry */
    shoal_ctrl_config *controls;   /* per entry */

    double *scratch; /* nthreads × scratch_stride doubles, 64-byte aligned slices */
    size_t scratch_stride;
    size_t scratch_threads;
};

/* fleet.c: configuration c's model slots from its assembled vehicle (c->veh). */
void shoal_fleet_config_pack(shoal_fleet_config *c);
/* fleet.c: lanes [i0, i1)'s flags from their configurations (lanes past n, the padding, from
 * configuration 0): the surface flag. */
void shoal_fleet_lane_flags(struct shoal_fleet *f, size_t i0, size_t i1);
/* fleet.c: every thread's block model forgotten (shoal_fleet_scratch_model_of to 0), so the next
 * step gathers it again: after the configuration set is replaced (a restore). */
void shoal_fleet_model_forget(struct shoal_fleet *f);
static inline double *shoal_fleet_scratch_of(struct shoal_fleet *f, int thread) {
    return f->scratch + (size_t)thread * f->scratch_stride;
}
/* fleet_nav.c: the navigation samples of lanes [b0, b0 + nb) after step `step` (scalar). */
void shoal_fleet_nav_block(struct shoal_fleet *f, size_t b0, size_t nb, uint64_t step);
/* What lane i's inner loops read at `step` (a lane whose navigation is not truth): in the state
 * x (lane_gather's layout) depth from the depth sensor, attitude from the AHRS, body rates from
 * the gyro if the suite has one; *altitude_m from the altimeter if it has one. Anything the suite
 * does not measure stays the truth; a sensor without noise or bias leaves its entries' bits. */
void shoal_fleet_nav_sense(const struct shoal_fleet *f, size_t i, uint64_t step,
                           double x[SHOAL_NSTATE], double *altitude_m);
/* fleet_step.c */
shoal_fleet_rk4_fn shoal_fleet_rk4_kernel(shoal_fleet_isa isa);
/* A pass over one block's lanes [b0, b0 + nb) with the state at step index `step`, run inside
 * the step's block loop (fleet_world.c's queries): for each step of a call before that step's
 * control, and once after the call's last step (step = the call's end). It may touch only those
 * lanes (it runs from the step's threads, a block at a time); it sees f->step still at the
 * call's start. */
typedef void (*shoal_fleet_block_hook)(void *ctx, struct shoal_fleet *f, size_t b0, size_t nb,
                                       uint64_t step);
/* shoal_fleet_step with `hook` (NULL: none) in the block loop. */
void shoal_fleet_step_with(struct shoal_fleet *f, unsigned nsteps, shoal_fleet_block_hook hook,
                           void *ctx);

#endif
