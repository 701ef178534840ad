/* shoal_fleet.h — the face of fleet/: one vectorised stepper for a heterogeneous fleet of AUVs.
 * Every vehicle has its own assembled model, controllers and state; all of them are
 * advanced together in structure-of-arrays form, OpenMP threads across blocks of vehicles and
 * SIMD lanes inside a block.
 *
 * Conventions (CONTRIBUTING.md §5, vehicle/MODEL.md §0)
 *   SI units, radians (degrees only in fleet files and printouts). Earth frame NED (x north,
 *   y east, z down); body x forward, y starboard, z down. Quaternion (w, x, y, z), body to NED.
 *   ν = [u v w p q r], τ = [X Y Z K M N]. δs > 0 trailing edge down, δr > 0 trailing edge to port.
 *   A lane is one vehicle; lanes are numbered 0 … n−1 in entry order.
 *
 * Model / state / scratch (CONTRIBUTING.md §2)
 *   Built once by shoal_fleet_create from (vehicle file, count, initial-state rule) entries: each
 *   lane's model (coefficients, the 6×6 inverse mass matrix, weight, buoyancy, CG, inertia) is
 *   packed into one array per coefficient; the state is one array per component (fleet_internal.h,
 *   the X-macro tables). Model data are read-only during a step; per-thread scratch is allocated
 *   at creation; shoal_fleet_step allocates nothing and cannot fail.
 *
 * One step, for every lane (dt_s fixed per fleet):
 *   guidance   every control_every steps: a setpoint schedule, or vehicle/control's line-of-sight
 *              waypoint guidance (shoal_ctrl_guidance_step) → setpoints (speed, depth, heading)
 *   control    on the same steps: shoal_ctrl_step (PID, LQR or feedback linearisation per loop,
 *              thrust → propeller rate) → commands (δr, δs, n), held in between
 *   actuators  shoal_actuators_step (saturation, slew rate, propeller lag)
 *   dynamics   RK4 of vehicle/MODEL.md §9 with the force terms of vehicle/shoal_terms.h, actuators
  * held,
 *              quaternion renormalised — the same functions as shoal_vehicle_rk4
 *   containment a lane whose state is non-finite, pitched beyond 80° or faster than 5× its design
 *              speed is frozen with a reason and the time; the other lanes are unaffected.
 *
 * Exactness: a lane gives bit for bit the trajectory of shoal_fleet_ref_step (the scalar
 * reference: the same guidance and control, then shoal_actuators_step and shoal_vehicle_rk4),
 * for any number of threads and any SIMD width (tests/fleet/).
 */
#ifndef SHOAL_FLEET_H
#define SHOAL_FLEET_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "../vehicle/control/shoal_ctrl.h"
#include "../vehicle/shoal_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- definition */

/* What tells a vehicle where to go. */
typedef enum shoal_fleet_guidance {
    SHOAL_FLEET_SCHEDULE = 0, /* setpoints by time: segment k holds from t_s[k] (s from t = 0) */
    SHOAL_FLEET_WAYPOINTS = 1 /* vehicle/control's line-of-sight waypoint guidance */
} shoal_fleet_guidance;

typedef struct shoal_fleet_mission {
    shoal_fleet_guidance kind;
    shoal_ctrl_schedule schedule; /* SCHEDULE; n = 0 holds the start setpoints */
    shoal_ctrl_mission waypoints; /* WAYPOINTS */
    int relative;                 /* waypoints x, y relative to each vehicle's start */
} shoal_fleet_mission;

/* Initial-state rule of an entry: vehicle k of the entry starts at
 *   x = origin_x + (k div columns)·spacing_north,  y = origin_y + (k mod columns)·spacing_east,
 *   z = origin_z
 * (rows of `columns` vehicles stacked north; columns = 0 means one row), level, heading
 * heading_rad, surge speed_m_s, the propeller at the rate whose thrust balances the axial drag
 * at that speed, the controllers reset (shoal_ctrl_reset), the guidance started there. */
typedef struct shoal_fleet_start {
    double origin_m[3];  /* NED, m */
    double spacing_m[2]; /* between columns (east), between rows (north), m */
    unsigned columns;
    double heading_rad;
    double speed_m_s;
} shoal_fleet_start;

/* How a vehicle knows where it is (fleet_nav.c). TRUTH: guidance reads the true position (and
 * nothing of the navigation runs). DEAD_RECKONING: the estimate integrates the velocity the
 * suite measures (DVL bottom lock, else water track, else the propeller's speed estimate through
 * the water; a lane with neither is refused, shoal_nav_suite_lacks), rotated by the AHRS heading. EKF: the same prediction with the
 * heading bias, current and scale-factor states and the covariance, plus the aiding of
 * SHOAL_NAV_AID_* (GPS at the surface, LBL, USBL, cooperative ranges). */
typedef enum shoal_nav_mode {
    SHOAL_NAV_TRUTH = 0,
    SHOAL_NAV_DEAD_RECKONING = 1,
    SHOAL_NAV_EKF = 2
} shoal_nav_mode;
const char *shoal_nav_mode_name(int mode); /* "truth", "dead_reckoning", "ekf" */
/* The aiding an EKF lane fuses (bits; dead reckoning fuses none): GPS at the surface, ranges to
 * the world's fixed LBL transponders, USBL fixes from a transceiver (shoal_fleet_nav_fix) and
 * cooperative one-way-travel-time ranges (shoal_fleet_nav_range). Default: all. */
enum {
    SHOAL_NAV_AID_GPS = 1,
    SHOAL_NAV_AID_LBL = 2,
    SHOAL_NAV_AID_USBL = 4,
    SHOAL_NAV_AID_RANGING = 8,
    SHOAL_NAV_AID_ALL = 15
};
/* "gps", "lbl", "usbl", "ranging" for one bit; NULL otherwise */
const char *shoal_nav_aid_name(unsigned bit);
/* The navigation: key of a fleet entry or a scenario group, one reader for both: a word
 * (truth | dead_reckoning | ekf; every aiding) or a map {mode: WORD, aiding: [gps, lbl, usbl,
 * ranging]} (aiding only with ekf). Refusals at the node's file:line:column. */
shoal_status shoal_nav_from_node(const shoal_doc *doc, const shoal_node *n, shoal_nav_mode *mode,
                                 unsigned *aiding, shoal_error *err);
/* What a navigation mode needs of a vehicle's suite (has: its modules' SHOAL_SENSOR_* bits) and
 * the suite lacks, the one checker of every front end (the fleet and scenario files, the C API's
 * shoal_fleet_create, in-flight reconfiguration): anything but truth needs a heading (an ahrs)
 * and a velocity to integrate (a dvl, or a speed sensor: the propeller's speed estimate through
 * the water). 0 when nothing lacks, else SHOAL_NAV_LACKS_* bits. */
enum { SHOAL_NAV_LACKS_HEADING = 1, SHOAL_NAV_LACKS_VELOCITY = 2 };
unsigned shoal_nav_suite_lacks(shoal_nav_mode mode, unsigned has);
/* The first lack of a shoal_nav_suite_lacks answer in words: what is needed ("a heading", "a
 * velocity source") and the sensors that give it ("an ahrs sensor", "a dvl or a speed sensor"). */
const char *shoal_nav_lack_need(unsigned lack);
const char *shoal_nav_lack_sensors(unsigned lack);
/* shoal_nav_suite_lacks for a mode read by shoal_nav_from_node: refused at n's
 * file:line:column naming the field 'navigation' and the vehicle. (A reconfiguration in flight
 * may remove the AHRS, the heading then taken as exact, but never the last velocity source:
 * shoal_fleet_reconfigure.) */
shoal_status shoal_nav_check_suite(const shoal_doc *doc, const shoal_node *n, shoal_nav_mode mode,
                                   unsigned has, const char *vehicle, shoal_error *err);

/* One entry: `count` vehicles of one configuration, one control design, one mission. */
typedef struct shoal_fleet_entry {
    shoal_vehicle_def vehicle;
    unsigned count;
    shoal_fleet_start start;
    shoal_ctrl_config control; /* scheme per loop, operating speed, gains and weights */
    shoal_fleet_mission mission;
    shoal_nav_mode navigation; /* TRUTH by default; anything else needs an AHRS and a DVL or
                                  a speed sensor (shoal_nav_suite_lacks: the file readers and
                                  shoal_fleet_create refuse it otherwise) */
    unsigned nav_aiding;       /* SHOAL_NAV_AID_* bits, for EKF lanes; default all */
    uint64_t nav_seed;         /* the entry's sensor noise: lane i draws from (seed, i) */
} shoal_fleet_entry;

/* SIMD instruction set of the dynamics kernel: AUTO picks the widest this CPU has. All give
 * bit-identical results (IEEE double, no contraction, no reassociation). */
typedef enum shoal_fleet_isa {
    SHOAL_FLEET_ISA_AUTO = 0,
    SHOAL_FLEET_ISA_SSE2 = 1, /* x86-64 baseline (the compiler's default elsewhere) */
    SHOAL_FLEET_ISA_AVX2 = 2,
    SHOAL_FLEET_ISA_AVX512 = 3
} shoal_fleet_isa;
const char *shoal_fleet_isa_name(shoal_fleet_isa isa);
int shoal_fleet_isa_available(shoal_fleet_isa isa); /* 1 if this CPU and build have it */
shoal_fleet_isa shoal_fleet_isa_best(void);         /* the widest available */

typedef struct shoal_fleet_def {
    char name[SHOAL_NAME_MAX];
    char source[256];       /* the fleet file, for messages */
    double dt_s;            /* integration step, default 0.01 s */
    unsigned control_every; /* guidance and control every k steps (zero-order hold), 1 */
    unsigned threads;       /* 0: OMP_NUM_THREADS / omp_get_max_threads() */
    unsigned block;         /* lanes per block, multiple of 8, default 64 */
    shoal_fleet_isa isa;
    double duration_s;     /* for `shoal fleet`: how long to run, default 60 s */
    double log_every_s;    /* for `shoal fleet`: state log interval, default 1 s; 0 = off */
    unsigned log_vehicles; /* for `shoal fleet`: log at most this many lanes, evenly spaced */
    size_t nentries;
    shoal_fleet_entry *entries; /* owned by the def when added with shoal_fleet_def_add */
} shoal_fleet_def;

void shoal_fleet_def_default(shoal_fleet_def *def);
/* An entry's defaults: count 1, origin 0, spacing 10 m, 8 columns, heading 0, 1.5 m/s, LQR on
 * every loop at 1.5 m/s (shoal_ctrl_config_default), a schedule of one setpoint: 1.5 m/s, the
 * start depth and heading, navigation on the truth. The vehicle is left as it is. */
void shoal_fleet_entry_default(shoal_fleet_entry *e);
/* Append a copy of e (allocates; the def owns its entries). */
shoal_status shoal_fleet_def_add(shoal_fleet_def *def, const shoal_fleet_entry *e,
                                 shoal_error *err);
void shoal_fleet_def_free(shoal_fleet_def *def); /* frees the entries; NULL is a no-op */

/* The kind of a fleet entry's or a scenario group's vehicle v, one rule for both: its kind: key
 * n (NULL when not given; vehicle/'s shoal_vehicle_kind_from_node, the vehicle files' reader)
 * over the vehicle's own (a vehicle file's kind:, v->surface). A vehicle whose file says surface
 * is a surface craft in every entry; an entry's kind: surface makes any vehicle one; kind: auv
 * for a vehicle whose file says surface is a contradiction, refused at n's file:line:column. */
shoal_status shoal_fleet_kind_of(const shoal_doc *doc, const shoal_node *n,
                                 const shoal_vehicle_def *v, int *surface, shoal_error *err);
/* Make a vehicle a surface craft (vehicle/MODEL.md §9): held at z = 0 and level by its planar
 * constraint (vehicle->surface = 1, which every configuration assembled from it keeps), its
 * depth loop off (elevators held at 0: there is no depth to hold), its speed and heading loops
 * as they were. */
void shoal_fleet_make_surface(shoal_vehicle_def *vehicle, shoal_ctrl_config *control);
/* A surface vehicle's control: map may not name a depth law (control.depth or
 * control.scheme.depth other than off): it would be silently unused. Refused at its node. */
shoal_status shoal_fleet_surface_control_check(const shoal_doc *doc, const shoal_node *control,
                                               shoal_error *err);

/* A fleet file (YAML; fleet/mixed_fleet.yaml documents every key). Vehicle paths resolve
 * against the fleet file's folder. def is untouched on failure. */
shoal_status shoal_fleet_def_load(const char *path, shoal_fleet_def *def, shoal_error *err);

/* ---------------------------------------------------------------- one vehicle's model */

/* What every lane of one configuration shares: the assembled model and its control design.
 * Built once per entry and per reconfiguration; const afterwards. */
typedef struct shoal_fleet_vehicle {
    shoal_vehicle v;
    shoal_ctrl_design design;    /* shoal_ctrl_design_make(v, control) */
    shoal_ctrl_state ctrl_reset; /* shoal_ctrl_reset(design): a lane's controller at start */
    double speed_limit_m_s;      /* envelope: 5 × the operating speed U_op, m/s */
    double sin_pitch_max;        /* envelope: sin 80°; |θ| > 80° ⇔ |sin θ| > this */
} shoal_fleet_vehicle;

/* Assemble def and design its controllers. out is untouched on failure. */
shoal_status shoal_fleet_vehicle_build(const shoal_vehicle_def *def,
                                       const shoal_ctrl_config *control, shoal_fleet_vehicle *out,
                                       shoal_error *err);

/* ---------------------------------------------------------------- lane status */

enum {
    SHOAL_FLEET_ACTIVE = 0, /* stepped */
    SHOAL_FLEET_FROZEN = 1  /* contained: no longer stepped (its mission is DIVERGED) */
};
enum {
    SHOAL_FLEET_REASON_NONE = 0,
    SHOAL_FLEET_REASON_NONFINITE = 1, /* a state, fin or propeller value is NaN or ±inf */
    SHOAL_FLEET_REASON_PITCH = 2,     /* |θ| > 80°: outside the model's valid range */
    SHOAL_FLEET_REASON_SPEED = 3,     /* |ν₁| > 5 × the operating speed */
    SHOAL_FLEET_REASON_EXTERNAL = 4,  /* frozen by shoal_fleet_freeze (collision, abort, …) */
    /* 5 is SHOAL_FLEET_REASON_COLLISION (the world's, below) */
    SHOAL_FLEET_REASON_BATTERY = 6 /* its battery's usable energy is spent */
};
const char *shoal_fleet_reason_name(int reason);

/* The envelope of the model's valid range (vehicle/MODEL.md §9) used by containment. */
#define SHOAL_FLEET_PITCH_MAX_DEG 80.0
#define SHOAL_FLEET_SPEED_FACTOR 5.0

/* ---------------------------------------------------------------- the fleet */

typedef struct shoal_fleet shoal_fleet;

/* Build a fleet from def: assemble each entry's vehicle, design its controllers, pack every lane
 * and set the initial states. *out is NULL on failure. */
shoal_status shoal_fleet_create(const shoal_fleet_def *def, shoal_fleet **out, shoal_error *err);
void shoal_fleet_destroy(shoal_fleet *f); /* NULL is a no-op */

/* Advance every lane by nsteps steps of dt_s. Lanes are independent, so each block of lanes is
 * taken through all nsteps before the next (its model stays in cache); the hooks below are read
 * every step but are held over the call. Allocates nothing, cannot fail. */
void shoal_fleet_step(shoal_fleet *f, unsigned nsteps);

/* Step only lanes [first, end) from the next step on (default: every lane). The others keep
 * their state, actuators and controller state untouched: a shard's replicas of vehicles another
 * process steps, written between steps with shoal_fleet_set_lane. The world's queries cover
 * the same lanes. SHOAL_ERR_RANGE unless first < end <= n. */
shoal_status shoal_fleet_set_range(shoal_fleet *f, size_t first, size_t end, shoal_error *err);
void shoal_fleet_range(const shoal_fleet *f, size_t *first, size_t *end);

/* The fleet's whole state as bytes (fleet_snapshot.c), for a checkpoint: the step counter and
 * control period, every column of its state, energy, navigation and lane tables (the world hooks
 * included), every lane's controller and guidance state, and its configuration set — each
 * configuration's vehicle definition, assembled model and controller design — so a restore
 * assembles no vehicle and designs no controller. Generated from the fleet's tables: what is
 * added there is saved by itself. The bytes are this build's in-memory layout: a snapshot is
 * restored by the shoal binary that took it. *out is malloc'd (the caller frees it). */
shoal_status shoal_fleet_snapshot(const shoal_fleet *f, void **out, size_t *len, shoal_error *err);
/* Put a snapshot back into f, a fleet created from the same definition (the same lanes, entries
 * and dt; its threads, instruction set and block size may differ): its configurations replace
 * f's, every lane's model is packed from its configuration, the columns and the step counter are
 * the snapshot's. Every count, index, enumeration and length is checked first (a hand-made
 * snapshot must not crash a step); on failure f is untouched and err says what is wrong
 * ("fleet snapshot: ..."). A snapshot of another format or build is refused by name. Stepping a
 * restored fleet gives the same bits as stepping the one the snapshot was taken of. */
shoal_status shoal_fleet_restore(shoal_fleet *f, const void *data, size_t len, shoal_error *err);

size_t shoal_fleet_size(const shoal_fleet *f);
double shoal_fleet_time(const shoal_fleet *f);    /* steps taken × dt, s */
uint64_t shoal_fleet_steps(const shoal_fleet *f); /* steps taken */
double shoal_fleet_dt(const shoal_fleet *f);
unsigned shoal_fleet_threads(const shoal_fleet *f);
/* Threads for the following steps (0: omp_get_max_threads()); may reallocate the scratch. */
shoal_status shoal_fleet_set_threads(shoal_fleet *f, unsigned threads, shoal_error *err);
/* Guidance and control every k ≥ 1 steps from the next step on (benchmarks, scenarios). */
void shoal_fleet_set_control_every(shoal_fleet *f, unsigned k);
shoal_fleet_isa shoal_fleet_isa_used(const shoal_fleet *f);
/* Pick the kernel (tests compare them). Refused if the CPU lacks it. */
shoal_status shoal_fleet_set_isa(shoal_fleet *f, shoal_fleet_isa isa, shoal_error *err);
size_t shoal_fleet_bytes(const shoal_fleet *f); /* memory held, bytes */
size_t shoal_fleet_count_status(const shoal_fleet *f, int status);

/* Read-only view of the state, for DDS publishing, the world's queries, logs. The pointers stay
 * valid for the fleet's life; read between steps only. Component k of a multi-wide quantity is
 * its own array: pos[0][i] is lane i's north position. */
typedef struct shoal_fleet_view {
    size_t n;
    double time_s;
    const double *pos[3];            /* NED, m */
    const double *quat[4];           /* (w, x, y, z), body to NED */
    const double *nu[6];             /* u v w m/s, p q r rad/s, body */
    const double *fin[2];            /* δr, δs, rad */
    const double *prop;              /* propeller rate, rev/s */
    const double *cmd[3];            /* commanded δr, δs (rad), n (rev/s) */
    const double *setpoint[3];       /* U_d m/s, z_d m (NED depth), ψ_d rad */
    const uint8_t *status;           /* SHOAL_FLEET_ACTIVE / FROZEN */
    const uint8_t *reason;           /* SHOAL_FLEET_REASON_* */
    const double *t_frozen;          /* s, NaN while not frozen */
    const shoal_ctrl_state *ctrl;    /* controller state (integrators, saturation report) */
    const shoal_ctrl_guidance *guid; /* guidance state: leg, mission status, cross-track */
    const uint32_t *config;          /* index of the lane's configuration */
    const uint32_t *entry;           /* index of the entry the lane came from */
} shoal_fleet_view;
void shoal_fleet_get_view(const shoal_fleet *f, shoal_fleet_view *out);

/* A lane's energy (fleet_internal.h's energy table and its model's battery and hotel load).
 * The fleet integrates it every step: the propellers' electrical power Σ P_shaft/η by the
 * trapezoid between the ends of consecutive steps, the hotel load exactly. A lane whose used
 * energy reaches its capacity is frozen, reason SHOAL_FLEET_REASON_BATTERY. A lane without a
 * battery (capacity 0) keeps count but has no limit (left = +inf). Reconfiguration changes
 * capacity and hotel load at that instant; the energy used carries on. */
typedef struct shoal_fleet_energy {
    double capacity_J, hotel_W;      /* the lane's configuration's */
    double prop_J, hotel_J, extra_J; /* used: propulsion, hotel, charged (messages) */
    double left_J;                   /* capacity − used, ≥ 0; +inf without a battery */
} shoal_fleet_energy;
void shoal_fleet_get_energy(const shoal_fleet *f, size_t lane, shoal_fleet_energy *out);
/* Charge J joules spent outside the step (a modem's message) to a lane, between steps. */
void shoal_fleet_charge_energy(shoal_fleet *f, size_t lane, double J);
/* FNV-1a of every lane's energy columns: the same for any thread count and ISA, like
 * shoal_fleet_hash, which does not include them. */
uint64_t shoal_fleet_energy_hash(const shoal_fleet *f);

/* A lane's navigation (fleet_internal.h's navigation table). sigma_m = sqrt(P_xx + P_yy), the
 * 1-σ horizontal error the filter believes; err_m the true error |est − p| now. A lane on the
 * truth reports its true position, zero covariance and zero error. */
typedef struct shoal_fleet_nav {
    int mode;                           /* shoal_nav_mode */
    double est_m[2], P_m2[3], sigma_m;  /* estimate (NED), covariance xx xy yy, 1-σ */
    double bias_rad, bias_sigma_rad;    /* estimated heading bias and its 1-σ */
    double cur_m_s[2];                  /* estimated water current, NED */
    double err_m, err_max_m, err_rms_m; /* now, largest and RMS over the samples */
    double dist_m;                      /* horizontal distance travelled (true) */
    unsigned long fixes;                /* GPS fixes fused */
    unsigned long rfixes, ufixes;       /* ranges (LBL and cooperative), USBL fixes fused */
    int vsrc;                           /* last velocity source: 0 model, 1 water, 2 bottom */
} shoal_fleet_nav;
void shoal_fleet_get_nav(const shoal_fleet *f, size_t lane, shoal_fleet_nav *out);
/* The position guidance should read: the estimate when the lane navigates, else the truth. */
void shoal_fleet_nav_position(const shoal_fleet *f, size_t lane, double out_m[2]);
int shoal_fleet_nav_on(const shoal_fleet *f); /* 1 if some lane's navigation is not truth */

/* Fixed LBL transponders (the world's transponders:), NED, m; at most
 * SHOAL_NAV_MAX_TRANSPONDERS. Every SHOAL_NAV_AID_LBL lane with a modem ranges to each of them
 * every lbl_period_s (its modem's) and fuses the ranges (shoal_nav_range_update, R = σ_r²). */
#define SHOAL_NAV_MAX_TRANSPONDERS 32
shoal_status shoal_fleet_set_transponders(shoal_fleet *f, const double (*ned_m)[3], size_t n,
                                          shoal_error *err);

/* An acoustic broadcast as a receiver hears it: who sent it, when, where the sender truly was
 * then (the simulator's truth, for the measured range only) and what it said: its estimate
 * and the estimate's covariance. */
typedef struct shoal_nav_ping {
    uint32_t sender;  /* the sender's lane: its index enters the noise counter */
    double t_sent_s;  /* time stamp of the broadcast, s */
    double true_m[3]; /* the sender's true position at t_sent, NED, m */
    double est_m[3];  /* its estimate (x̂, ŷ) and its sensed depth, NED, m */
    double P_m2[3];   /* its horizontal covariance xx xy yy, m² */
} shoal_nav_ping;
/* Cooperative ranging, called when the broadcast arrives (between steps): the one-way travel
 * time gives the range between the sender at t_sent and the receiver now, measured with the
 * receiver's modem σ_r (noise draw (seed, lane, sender, step)); the receiver fuses it with
 * R = σ_r² + uᵀ P_s u (the sender's covariance on the line of sight u). Returns 1 if fused
 * (an EKF lane with SHOAL_NAV_AID_RANGING and a modem), else 0. */
int shoal_fleet_nav_range(shoal_fleet *f, size_t lane, const shoal_nav_ping *ping);
/* A USBL transceiver (spec: its suite's usbl) at `ship` measures lane's position now: the
 * relative position (truth) plus noise of σ(ρ) per axis, added to the ship's estimate; the fix
 * z and its per-axis variance σ(ρ)² + the ship's own (P_xx + P_yy)/2. Returns 0 beyond the
 * transceiver's range. The caller relays z to the vehicle (a message) and fuses it on arrival
 * with shoal_fleet_nav_fix. */
int shoal_fleet_nav_usbl(const shoal_fleet *f, size_t lane, const shoal_nav_ping *ship,
                         const shoal_sensor_suite *usbl, double z_m[2], double *var_m2);
/* Fuse a position fix z measured at t_meas_s (≤ now) with per-axis variance var on arrival
 * (SHOAL_NAV_AID_USBL EKF lanes): the fix is carried forward by the estimated velocity over the
 * delay, z + v̂ (t − t_meas), and its variance inflated by the dead-reckoning error over the
 * delay, δ² (σ_v² + |v̂|² (σ_ψ² + P_bb)). Returns 1 if fused. */
int shoal_fleet_nav_fix(shoal_fleet *f, size_t lane, const double z_m[2], double var_m2,
                        double t_meas_s);

/* The navigation's pure functions (fleet_nav.c), one equation each. The filter's state is
 * x = (x̂, ŷ, b̂_ψ, ĉ_N, ĉ_E, ŝ): position NED, heading bias, water current NED, the velocity
 * sensor's scale-factor error; P its covariance as 21 numbers, the upper triangle row by row. */
#define SHOAL_NAV_NX 6
#define SHOAL_NAV_NP 21
#define SHOAL_NAV_PIDX(i, j) ((i)*SHOAL_NAV_NX - (i) * ((i)-1) / 2 + ((j) - (i)))
/* What another process needs to hold a replica of a navigating lane (scenarios/shard.c): the
 * state every between-steps use of the lane reads — its broadcast (estimate and covariance),
 * the ranges and fixes it fuses on arrival (x and P, shoal_fleet_nav_range; v̂ and the velocity
 * source, shoal_fleet_nav_fix) — as one record of SHOAL_FLEET_NAV_REC numbers:
 * x̂ ŷ b̂_ψ ĉ_N ĉ_E ŝ (x as stored: NaN before the filter starts), P (21), v̂_N v̂_E, the velocity
 * source. Not in it: the GPS timers, the fix counters and the error statistics, which only the
 * lane's own steps and its summary read. set writes exactly what get read, so a lane set from
 * another fleet's get answers those uses bit for bit as the original does. */
#define SHOAL_FLEET_NAV_REC (SHOAL_NAV_NX + SHOAL_NAV_NP + 3)
void shoal_fleet_get_nav_record(const shoal_fleet *f, size_t lane, double out[SHOAL_FLEET_NAV_REC]);
void shoal_fleet_set_nav_record(shoal_fleet *f, size_t lane, const double in[SHOAL_FLEET_NAV_REC]);
/* The noise draws, counter-based: a lane's draws depend on nothing but its seed, its index, the
 * sensor and the step, so they are the same for any thread count, block split or resume.
 * shoal_nav_key: the key of (seed, lane, step), splitmix64 chained over the three (as
 * scenarios/comms.c draws losses); one key serves every sensor of that lane and step.
 * shoal_nav_normal: the standard normal draw of `sensor` under that key (a ziggurat on the
 * splitmix64 stream from key ^ sensor, fleet_nav.c). shoal_nav_gauss: the two in one. */
uint64_t shoal_nav_key(uint64_t seed, uint64_t lane, uint64_t step);
double shoal_nav_normal(uint64_t key, unsigned sensor);
double shoal_nav_gauss(uint64_t seed, uint64_t lane, unsigned sensor, uint64_t step);
/* The DVL (or its fallback): body-frame velocity measured, given the true ν (u, v, w), the
 * body-frame current ν_c (u, v, w), the altitude and three standard normal draws.
 *   bottom lock (range_min ≤ altitude ≤ range_max): v = (1 + s) ν + σ n          → returns 2
 *   water track (beyond, declared so):             v = (1 + s)(ν − ν_c) + σ n   → returns 1
 *   otherwise (no DVL, or none beyond):            v = ((1 + s_u)(u − u_c) + σ_u n₀, 0, 0)
 *                                                                                → returns 0
 * the last the speed through the water from the propeller (the suite's speed: s_u, σ_u; exact
 * without one), its sideslip and heave unknown (0). */
int shoal_nav_dvl(const shoal_sensor_suite *s, const double nu[3], const double nuc[3],
                  double altitude_m, const double n[3], double v_out[3]);
/* Prediction over Δt. The measured displacement d_m = Δt Rz(δψ) (R(q) v_b)_NE (δψ = the AHRS's
 * heading error, bias + noise: the measured velocity turned by the AHRS's attitude, exact roll
 * and pitch) is corrected by the estimated bias and scale, d̂ = Rz(−b̂) d_m / (1 + ŝ), and
 * through the water (water ≠ 0) the estimated current is added:
 *   x̂ ← x̂ + d̂ + w Δt ĉ,   P ← F P Fᵀ + Q,
 // clang-format off
 *   F = I + [0 0  d̂_E  wΔt 0  −d̂_N/(1+ŝ); 0 0 −d̂_N 0 wΔt −d̂_E/(1+ŝ); 0 …]
 // clang-format on
 *   (∂d̂/∂b̂ = (d̂_E, −d̂_N), ∂d̂/∂ŝ = −d̂/(1 + ŝ))
 *   Q_pp = (σ_v Δt)² I + σ_ψ² J Jᵀ, J = (−d̂_E, d̂_N),   Q_cc = q_c² Δt I (the current's walk)
 * The bias and the scale are random constants (no process noise). Returns d̂ + w Δt ĉ in d_out
 * (may be NULL). */
void shoal_nav_predict(double x[SHOAL_NAV_NX], double P[SHOAL_NAV_NP], const double q[4],
                       const double v_b[3], double dpsi_rad, double dt_s, double sigma_v_m_s,
                       double sigma_psi_rad, int water, double d_out[2]);
/* One scalar measurement with Jacobian h, innovation ν = z − ẑ and variance r:
 *   s = h P hᵀ + r, K = P hᵀ / s, x ← x + K ν, P ← P − K s Kᵀ (symmetric by construction).
 * Returns 0 (nothing learnt) when s is not positive. */
int shoal_nav_update(double x[SHOAL_NAV_NX], double P[SHOAL_NAV_NP], const double h[SHOAL_NAV_NX],
                     double innov, double r);
/* A horizontal position fix z with per-axis variance var: two scalar updates, H = [I 0], which
 * with R = var I is the joint update exactly. */
void shoal_nav_fix_update(double x[SHOAL_NAV_NX], double P[SHOAL_NAV_NP], const double z[2],
                          double var_m2);
/* A slant range r to an anchor a (NED, m) from the receiver at sensed depth z_m:
 *   ρ̂ = |(x̂ − a_N, ŷ − a_E, z − a_D)|, h = ((x̂ − a_N)/ρ̂, (ŷ − a_E)/ρ̂, 0, 0, 0), ν = r − ρ̂.
 * Returns 0 when ρ̂ = 0. */
int shoal_nav_range_update(double x[SHOAL_NAV_NX], double P[SHOAL_NAV_NP], const double a[3],
                           double z_m, double r_m, double var_m2);
/* The range's variance when the anchor's position is itself an estimate of covariance Pa
 * (xx xy yy): σ_r² + uᵀ Pa u, u the horizontal part of the unit line of sight. */
double shoal_nav_range_var(double sigma_r_m, const double Pa[3], const double u[2]);
/* A USBL fix's per-axis 1-σ at slant range ρ: sqrt(σ₀² + (k ρ)²). */
double shoal_nav_usbl_sigma(const shoal_sensor_suite *s, double slant_m);
/* The altimeter: altitude + σ n, +INFINITY beyond its range (no echo). */
double shoal_nav_altimeter(const shoal_sensor_suite *s, double altitude_m, double n);
/* A rate gyro: ω + bias + σ n. */
double shoal_nav_gyro(const shoal_sensor_suite *s, double rate_rad_s, double n);
/* The depth (pressure) sensor: z + σ_z n, m. */
double shoal_nav_sense_depth(const shoal_sensor_suite *s, double z_m, double n);
/* The AHRS: the attitude q (w x y z, body → NED) as it reads it. Its Euler angles (φ, θ, ψ)
 * (shoal_quat_to_euler) plus (σ_φ n[0], σ_θ n[1], b_ψ + σ_ψ n[2]), rebuilt as a quaternion
 * (shoal_euler_to_quat's rotation, up to sign: computed as q_z(δψ) ⊗ q ⊗ p without the Euler
 * round trip, fleet_nav.c); b_ψ is the lane's constant heading bias. */
void shoal_nav_sense_attitude(const shoal_sensor_suite *s, const double q[4], double bias_rad,
                              const double n[3], double q_out[4]);
/* The prior of the unknown current, per axis, and its random walk, used without bottom lock. */
#define SHOAL_NAV_CURRENT_SIGMA_M_S 0.05
#define SHOAL_NAV_CURRENT_WALK_M_S_RTS 8.3e-4 /* 0.05 m/s per hour: 0.05 / sqrt(3600) */
/* Within this depth of the surface a GPS can fix, m. */
#define SHOAL_NAV_GPS_DEPTH_M 0.5

/* The configuration of a lane (what it was built from / reconfigured to). */
const shoal_fleet_vehicle *shoal_fleet_lane_vehicle(const shoal_fleet *f, size_t lane);
const shoal_vehicle_def *shoal_fleet_lane_def(const shoal_fleet *f, size_t lane);

/* World hooks, read by every step (documented in fleet_internal.h): the water current as body-
 // clang-format off
 * frame ν_c (6 arrays of n, m/s and rad/s; every hydrodynamic term uses ν − ν_c; zero by
 // clang-format on
 * default) and the altitude above the seabed (n, m; +INFINITY = no seabed known, the default —
 * the world's "nothing there"). Written by the world between steps. */
double *shoal_fleet_current_body(shoal_fleet *f, int component);
double *shoal_fleet_altitude(shoal_fleet *f);

/* Lane state, 13 values [x y z | qw qx qy qz | u v w p q r] plus actuators. */
void shoal_fleet_get_lane(const shoal_fleet *f, size_t lane, double x[SHOAL_NSTATE],
                          shoal_actuators *act);
/* Overwrite a lane's state between steps (tests, checkpoints, scenario resets). */
void shoal_fleet_set_lane(shoal_fleet *f, size_t lane, const double x[SHOAL_NSTATE],
                          const shoal_actuators *act);

/* Setpoint command (DDS, scenarios): fields SHOAL_FLEET_SET_* say which values apply; the lane
 * then leaves its mission's setpoints (manual mode) until shoal_fleet_resume_mission. Values are
 * checked: speed [0, 5] m/s, depth [0, 1000] m, heading finite. */
enum { SHOAL_FLEET_SET_SPEED = 1, SHOAL_FLEET_SET_DEPTH = 2, SHOAL_FLEET_SET_HEADING = 8 };
shoal_status shoal_fleet_command(shoal_fleet *f, size_t lane, unsigned fields, double speed_m_s,
                                 double depth_m, double heading_rad, shoal_error *err);
void shoal_fleet_resume_mission(shoal_fleet *f, size_t lane);

/* Freeze a lane from outside (collision, abort): status FROZEN, reason EXTERNAL, now. */
void shoal_fleet_freeze(shoal_fleet *f, size_t lane);

/* In-flight reconfiguration, between steps: the lane becomes a vehicle assembled from def
 * (its module list replaced), with its entry's control settings; its controllers are re-designed,
 * its model repacked; its state (position, attitude, velocities, actuators, integrators, mission)
 * carries on. Other lanes are not touched. Refused (SHOAL_ERR_MISSING) when the lane navigates
 * (dead reckoning or EKF) and def has no velocity source (shoal_nav_suite_lacks: no dvl, no speed
 * sensor); losing the AHRS is allowed (the heading is then taken as exact). The lane is
 * untouched on failure. */
shoal_status shoal_fleet_reconfigure(shoal_fleet *f, size_t lane, const shoal_vehicle_def *def,
                                     shoal_error *err);

/* The state log (fleet_log.c, CSV): the header, generated from the state table, and one row per
 * logged lane (lanes 0, stride, 2·stride, …, at most max_rows) at the current time. 0 ok, −1 on a
 * write error. */
int shoal_fleet_log_header(FILE *fp, const shoal_fleet *f);
int shoal_fleet_log_rows(FILE *fp, const shoal_fleet *f, size_t stride, size_t max_rows);

/* FNV-1a 64 of every state array over lanes [first, first + count), in table order. */
uint64_t shoal_fleet_hash_lanes(const shoal_fleet *f, size_t first, size_t count);
uint64_t shoal_fleet_hash(const shoal_fleet *f);

/* ---------------------------------------------------------------- the scalar reference */

/* Guidance and control of one lane at step `step` (t = step·dt). When step is a multiple of
 * control_every: unless manual, new setpoints *sp (the schedule at t, or shoal_ctrl_guidance_step
 * on the position relative to origin_m for relative waypoints, with altitude_m as the world writes
 * it: +INFINITY or NaN = unknown, passed to guidance as −1, its "unknown"); then
 * shoal_ctrl_step(x, act, nu_c, sp) over control_every·dt → *cmd, nu_c the lane's current hook
 * (the speed setpoint is through the water). Otherwise nothing changes (commands held). The
 * reference calls this per lane. */
void shoal_fleet_lane_control(const shoal_fleet_vehicle *veh, const shoal_fleet_mission *mission,
                              uint64_t step, double dt_s, unsigned control_every,
                              const double x[SHOAL_NSTATE], const shoal_actuators *act,
                              const double nu_c[6], double altitude_m, const double origin_m[2],
                              int manual, shoal_ctrl_setpoint *sp, shoal_ctrl_state *ctrl,
                              shoal_ctrl_guidance *guid, shoal_actuators *cmd);
/* shoal_fleet_lane_control up to its thrust → rate inversion (shoal_ctrl_step_begin): 1 on a
 * control step, with the inversion's input in *pend, to finish with shoal_ctrl_thrust_to_rate(_lanes)
 * and shoal_ctrl_step_end over control_every·dt; 0 (nothing changed) otherwise. The fleet calls
 * this per lane and inverts a block's thrusts together: the same bits as the reference. */
int shoal_fleet_lane_control_begin(const shoal_fleet_vehicle *veh,
                                   const shoal_fleet_mission *mission, uint64_t step, double dt_s,
                                   unsigned control_every, const double x[SHOAL_NSTATE],
                                   const shoal_actuators *act, const double nu_c[6],
                                   double altitude_m, const double origin_m[2], int manual,
                                   shoal_ctrl_setpoint *sp, shoal_ctrl_state *ctrl,
                                   shoal_ctrl_guidance *guid, shoal_actuators *cmd,
                                   shoal_ctrl_pending *pend);
/* The same with x's pitch and yaw given (th = shoal_quat_pitch(x + 3), psi =
 * shoal_quat_yaw(x + 3)): the fleet computes a block's angles in one vectorised loop. */
int shoal_fleet_lane_control_begin_at(
    const shoal_fleet_vehicle *veh, const shoal_fleet_mission *mission, uint64_t step, double dt_s,
    unsigned control_every, const double x[SHOAL_NSTATE], double th, double psi,
    const shoal_actuators *act, const double nu_c[6], double altitude_m, const double origin_m[2],
    int manual, shoal_ctrl_setpoint *sp, shoal_ctrl_state *ctrl, shoal_ctrl_guidance *guid,
    shoal_actuators *cmd, shoal_ctrl_pending *pend);
/* The guidance part of a control step (what shoal_fleet_lane_control_begin_at does first unless
 * the lane is under manual command): the mission's setpoint into *sp, from the waypoint
 * guidance at position pos_m (NED; relative to origin_m for a relative mission) and altitude
 * (NaN: none), or from the schedule at step·dt. A schedule's setpoint depends on the mission
 * and the step alone. */
void shoal_fleet_lane_guidance(const shoal_fleet_mission *mission, uint64_t step, double dt_s,
                               unsigned control_every, const double pos_m[3], double altitude_m,
                               const double origin_m[2], shoal_ctrl_setpoint *sp,
                               shoal_ctrl_guidance *guid);

/* Containment test of one state after a step (the fleet runs it per lane, so does the
 * reference): SHOAL_FLEET_REASON_NONE or the reason it must be frozen. */
int shoal_fleet_check(const shoal_fleet_vehicle *veh, const double x[SHOAL_NSTATE],
                      const shoal_actuators *act);

/* One vehicle stepped alone: the reference the fleet must equal. */
typedef struct shoal_fleet_ref {
    const shoal_fleet_vehicle *veh;
    const shoal_fleet_mission *mission;
    double x[SHOAL_NSTATE];
    shoal_actuators act, cmd;
    shoal_ctrl_setpoint sp;
    shoal_ctrl_state ctrl;
    shoal_ctrl_guidance guid;
    double origin_m[2];
    int manual;
    int status, reason; /* SHOAL_FLEET_ACTIVE / FROZEN, SHOAL_FLEET_REASON_* */
    double t_frozen_s;
    double nu_c[6]; /* body-frame current, as the fleet hook */
    double altitude_m;
    uint64_t step;
    double dt_s;
    unsigned control_every;
} shoal_fleet_ref;

/* A reference starting from lane `lane` of f as it is now (same model pointer, same state). */
void shoal_fleet_ref_from_lane(const shoal_fleet *f, size_t lane, shoal_fleet_ref *out);
/* guidance → control → shoal_actuators_step → shoal_vehicle_rk4 → containment, as the fleet
 * does per lane; a frozen reference does not move. */
void shoal_fleet_ref_step(shoal_fleet_ref *r);

/* ================================================================ the world (fleet_world.c)
 *
 * The fleet in one shared world: world/'s queries run on the fleet's SoA positions and
 * quaternions inside the step's block loop, and their answers go into the world
 * hooks above and into per-lane sensor arrays held by a shoal_fleet_world attachment.
 *
 * shoal_fleet_world_step(fw, nsteps) advances the fleet by nsteps, stopping at every step index
 * that is a multiple of `every` (and of `range_every` for the sonar) to run, on every lane not
 * frozen, from the state at that step:
 *   altitude   shoal_world_altitude → the fleet's altitude hook (guidance reads it for altitude
 *              waypoints: bottom-following)
 *   current    v_c (NED) = shoal_world_current_at(position), rotated into the body frame,
 *              ν_c = Rᵀ(q) v_c → the current hook components u, v, w (p, q, r stay 0: the
 *              current's shear vorticity is neglected), so every hydrodynamic term uses
 *              ν_r = ν − ν_c (vehicle/MODEL.md §9). Held until the next query.
 *   collision  shoal_world_collide on the lane's hull (nose tip, tail tip, stations at most one
 *              voxel apart, fin tips; each inflated by margin_m) → a lane that touches an
 *              occupied voxel is frozen (shoal_fleet_freeze, then reason COLLISION) with the
 *              first occupied hull point and the time recorded
 *   surfaced   z < 0 (the CB above the sea surface) → the lane's surfaced flag (not frozen)
 *   range      every range_every steps: shoal_world_range along body x up to range_max_m → the
 *              lane's forward-range sensor (+INFINITY: nothing within reach); a ray that misses
 *              the box holding every occupied voxel is answered +INFINITY without a cast
 * The queries run inside the fleet step's block loop: each block of lanes is queried between
 * its own RK4 steps (so its lanes are in cache and no extra OpenMP region or sweep over the
 * fleet is made), with the same answers as a pass over every lane at that step.
 * The queries are const and run from the fleet's OpenMP threads over blocks of lanes; nothing
 * allocates after attach; each lane's answers depend on that lane alone, so results are the same
 * for any thread count. Between query steps the hooks are held (a zero-order hold at the query
 * rate); a collision is therefore seen up to every − 1 steps late.
 * Cost (bench/fleet_world_bench.c, 10⁵ vehicles 10 m above a 1 km² procedural seabed of one
 * ±2 m bump per 2500 m², control at 10 Hz): the altitude to the continuous surface sums the
 * Gaussians within 5.5σ of each vehicle there (~0.3 µs), so queries every step add ~1.4–1.6 ×
 * the fleet step, every 5th step ~25–35 %, every 10th ~10–20 % (process CPU, 1 and 2 threads, a
 // clang-format off
 * loaded machine; a sparser seabed sums fewer Gaussians); a cast sonar ray costs ~2 µs, so give
 // clang-format on
 * it a low rate.
 */

typedef struct shoal_world shoal_world;                 /* world/shoal_world.h */
typedef struct shoal_world_current shoal_world_current; /* world/shoal_world.h */

/* A lane the world froze: its hull touched the seabed or an obstacle (fleet_world.c sets it
 * after shoal_fleet_freeze; shoal_fleet_reason_name names it "collision"). */
enum { SHOAL_FLEET_REASON_COLLISION = 5 };

typedef struct shoal_fleet_world_opts {
    unsigned every;       /* altitude, current, collision, surfaced every k steps (≥ 1); 1 */
    unsigned range_every; /* forward range every k steps; 0 = off; 10 */
    double range_max_m;   /* forward-range reach, m (> 0); 50 */
    double margin_m;      /* hull inflated by this for collision, m (≥ 0); 0 */
    const shoal_world_current *current; /* the water's current (kept by the caller, outliving
                                           the attachment); NULL: the world's own */
    int still_water;                    /* 1: no current at all, ν_c = 0; 0 */
    int separate_pass; /* 1: the queries in a pass of their own between chunks of steps
                              (the former way: same bits, an extra sweep and OpenMP region per
                              // clang-format off
                              query step; for tests and benches); 0: inside the step's block
                              // clang-format on
                              loop; 0 */
} shoal_fleet_world_opts;
void shoal_fleet_world_opts_default(shoal_fleet_world_opts *o);

typedef struct shoal_fleet_world shoal_fleet_world;

/* Attach world w to fleet f (both must outlive the attachment): checks o (NULL = defaults),
 * takes each lane's hull from its vehicle, allocates every per-lane array. The first queries run
 * at the next shoal_fleet_world_step (or shoal_fleet_world_query). *out is NULL on failure. */
shoal_status shoal_fleet_world_attach(shoal_fleet *f, const shoal_world *w,
                                      const shoal_fleet_world_opts *o, shoal_fleet_world **out,
                                      shoal_error *err);
/* Free the attachment and put the fleet's hooks back to still water, altitude unknown. NULL is
 * a no-op. */
void shoal_fleet_world_detach(shoal_fleet_world *fw);
/* Bytes the attachment holds (its per-lane hull, sensor and event arrays), for memory reports. */
size_t shoal_fleet_world_bytes(const shoal_fleet_world *fw);

/* Step the fleet by nsteps with the world queries at their rates (above). Allocates nothing,
 * cannot fail. After it returns, the flags describe the current state whenever the current step
 * is a query step. */
void shoal_fleet_world_step(shoal_fleet_world *fw, unsigned nsteps);
/* Run the queries now, on the current state, whatever the step (range included); e.g. after
 * shoal_fleet_set_lane. */
void shoal_fleet_world_query(shoal_fleet_world *fw);

/* Per-lane world sensors and events, read-only, valid for the attachment's life; read between
 * steps. */
typedef struct shoal_fleet_world_view {
    size_t n;
    const double *altitude_m; /* (n) the fleet's altitude hook, m; +INFINITY = no seabed */
    const uint8_t *alt_path;  /* (n) SHOAL_WORLD_PATH_* of the last altitude answer */
    const double *range_m;    /* (n) forward range along body x, m; +INFINITY = clear */
    const uint8_t *collided;  /* (n) 1: frozen by a collision */
    const double *contact[3]; /* (n each) first occupied hull point, NED, m; NaN if none */
    const double *t_contact;  /* (n) time of the collision, s; NaN if none */
    const uint8_t *surfaced;  /* (n) 1: z < 0 at the last query */
    const double *t_surfaced; /* (n) first query time it was seen surfaced, s; NaN if never */
} shoal_fleet_world_view;
void shoal_fleet_world_get_view(const shoal_fleet_world *fw, shoal_fleet_world_view *out);

typedef struct shoal_fleet_world_stats {
    uint64_t queries;       /* query passes run (altitude, current, collision, surfaced) */
    uint64_t range_queries; /* forward-range passes run */
    size_t collided;        /* lanes frozen by a collision */
    size_t surfaced;        /* lanes with z < 0 at the last query */
    size_t alt_ray;         /* lanes whose last altitude came from the OctoMap ray */
    int stations;           /* hull stations used between nose and tail */
} shoal_fleet_world_stats;
void shoal_fleet_world_get_stats(const shoal_fleet_world *fw, shoal_fleet_world_stats *out);

#ifdef __cplusplus
}
#endif
#endif
