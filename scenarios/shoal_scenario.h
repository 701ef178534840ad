/* shoal_scenario.h — the face of scenarios/: cooperative missions of a team of modular AUVs, read
 * from one YAML file and run with `shoal run SCENARIO.yaml`.
 *
 *   scenario_load.c  the scenario file → shoal_scn_def (every key checked, file:line:column)
 *   plan.c           mission planning: lawnmower lanes over a polygon shared among a group,
 *                    point-in-polygon, placements
 *   plan_run.c       the run's plan: each vehicle's route in the waypoint pool, coverage grids
 *   comms.c          the acoustic broadcast model (period, range, delay d/c, loss, seeded RNG)
 *   behave.c         the behaviours, one per mission kind: waypoints, survey, search (routes,
 *                    LOS guidance), follow, rendezvous, idle (setpoints every tick), legs (the
 *                    fleet's schedule)
 *   sim.c            the run: options, the tick loop (the stages below in order), checkpoints
 *   sim_create.c     building the run: world, starts and their checks, fleet, attachment, comms
 *   measure.c        the sense and measure stages
 *   broadcast.c      the comms stage: delivery, then every due vehicle's broadcast
 *   reconfigure.c    the events stage: scheduled reconfigurations
 *   runlog.c         the run's records: events.csv, state.csv, the state hash, result names
 *   shard.c          --shard K/N: the run's lane range and the states exchanged over DDS
 *   report.c         summary.json, the readable summary, gnuplot scripts for the plots
 *   checkpoint.c     checkpoint and resume
 *   bytes.c          the checkpoint's byte buffer in memory (checkpoint.c, comms.c)
 *   dds_out.c        states and events over DDS (output.dds)
 *   scenarios/README.md  every key with its unit and default, and a commented example.
 *
 * Conventions (CONTRIBUTING.md §5): SI units and radians inside (degrees only in the file and in
  * the
 // clang-format off
 * printouts); earth frame NED, x north, y east, z down (depth, positive down); body x forward,
 // clang-format on
 * y starboard, z down. A vehicle is one lane of the fleet; lanes are numbered in group order.
 *
 * One tick of the run (every 1/guidance_rate_hz s, an integer number of dt steps):
 *   sense     altitude and water current at every vehicle (world queries) into the fleet's
 *             hooks; hull collisions freeze a vehicle (reason collision, contact point)
 *   shard     (--shard K/N only) this shard's states at t out, the remote ones its vehicles
 *             hear in, written into their replicas (shard.c)
 *   measure   distance, energy ∫T·u dt, coverage, formation and depth errors (from the truth)
 *   comms     deliver messages whose arrival time has come; vehicles due broadcast their state
 *   events    scheduled reconfigurations due now (the vehicle's model is re-derived)
 *   behave    each active vehicle's behaviour turns what it knows (its own state, sensors, and
 *             the messages it received — never another vehicle's true state) into setpoints
 *             speed, depth, heading for the fleet's controllers (routes through vehicle/control's
 *             LOS guidance); depth and heading steps are shaped by the controllers
 *             themselves (vehicle/control's reference shaping: depth rate, pitch limit, turn
 *             rate; the group's control.shaping, the mission's depth_rate_m_s)
 *   log       the state log at its rate
 *   step      the fleet advances every vehicle by the tick's dt steps (guidance → control →
 *             actuators → RK4 inside the fleet)
 * A vehicle whose mission has ended is parked: it keeps its last state and is no longer stepped.
 */
#ifndef SHOAL_SCENARIO_H
#define SHOAL_SCENARIO_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "../fleet/shoal_fleet.h"
#include "shoal_doc.h"
#include "shoal_status.h"
#include "../vehicle/control/shoal_ctrl.h"
#include "../vehicle/shoal_vehicle.h"
#include "../world/shoal_world.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SHOAL_SCN_NAME_MAX 64
#define SHOAL_SCN_PATH_MAX 1024
/* The longest run: 10^9 s (about 32 years), so that duration / dt stays an exact step count. */
#define SHOAL_SCN_DURATION_MAX_S 1e9
#define SHOAL_SCN_MAX_POLY 64      /* polygon vertices */
#define SHOAL_SCN_MAX_WAYPOINTS 64 /* route waypoints of one group */
#define SHOAL_SCN_MAX_CATALOGUES 4 /* catalogue files a vehicle names (for swap events) */
#define SHOAL_SCN_MAX_FOLLOWERS 32 /* followers of one group with their own offsets */

/* ---------------------------------------------------------------- definition */

typedef enum shoal_scn_mission_kind {
    SHOAL_SCN_IDLE = 0,       /* hold the start heading, speed and depth until the end */
    SHOAL_SCN_WAYPOINTS = 1,  /* a route of waypoints (LOS guidance, shoal_ctrl_guidance_step) */
    SHOAL_SCN_SURVEY = 2,     /* lawnmower over a polygon, lanes shared among the group */
    SHOAL_SCN_FOLLOW = 3,     /* hold an offset in a leader's frame, from its broadcasts */
    SHOAL_SCN_RENDEZVOUS = 4, /* meet at a point by a time, adjusting speed */
    SHOAL_SCN_SEARCH = 5,     /* lawnmower sweep until a target is within sensor range */
    SHOAL_SCN_LEGS = 6        /* setpoints by time, the fleet's schedule (no per-tick behaviour) */
} shoal_scn_mission_kind;
const char *shoal_scn_mission_name(shoal_scn_mission_kind k); /* "idle", "waypoints", ... */
/* A vehicle's outcome code (summary.json's "result", VehicleState.mission_result over DDS):
 * 0 "running", 1 "complete", ... 12 "aborted" (scenarios/README.md); "?" outside them. */
const char *shoal_scn_result_name(int r);

/* What a group of vehicles does. Depth or altitude: altitude_m > 0 follows the seabed at that
 * altitude, else depth_m (< 0 = hold the start depth). */
#define SHOAL_SCN_LOITER_RADIUS_M 20.0
typedef struct shoal_scn_mission_def {
    shoal_scn_mission_kind kind;
    double speed_m_s;           /* cruise speed; default the group's speed_m_s */
    double depth_m;             /* m, NED depth; < 0: the start depth */
    double altitude_m;          /* m above the seabed; ≤ 0: depth mode */
    double lookahead_m;         /* LOS lookahead Δ, default 10 m */
    double accept_m;            /* acceptance radius, default 5 m */
    double timeout_s;           /* the mission fails past this time; 0 = none */
    double loiter_radius_m;     /* past a DDS-commanded route's last waypoint the vehicle circles
                                  it at this radius, m; default SHOAL_SCN_LOITER_RADIUS_M */
    double energy_reserve_frac; /* with this fraction of its battery left a vehicle abandons the
                                  mission (result "reserve") and surfaces, or goes to recovery_m;
                                  0 = none */
    int has_recovery;           /* recovery_m given */
    double recovery_m[2];       /* x, y: where a vehicle at its reserve goes, at the surface */
    /* waypoints: x, y (m) and a per-waypoint depth or altitude (NaN = the mission's) */
    size_t nwp;
    double wp_m[SHOAL_SCN_MAX_WAYPOINTS][3];
    /* survey, search: the area, lanes across it */
    size_t npoly;
    double poly_m[SHOAL_SCN_MAX_POLY][2];
    // clang-format off
    double swath_m;            /* survey: width one pass covers (lanes are planned on it);
    // clang-format on
                                  search: 2 × sensor range (derived); follow: the follower's
                                  sensor swath (0: it does not count for coverage) */
    double sensor_swath_m;     /* survey: what the vehicle's own sensor covers, default swath_m
                                  (less when followers cover the rest of a formation's pass) */
    double overlap;            /* fraction of the swath neighbouring lanes share, default 0.1 */
    double lane_spacing_m;     /* explicit spacing (> 0 overrides swath × (1 − overlap)) */
    double lane_heading_rad;   /* direction of the lanes, default 0 (north–south lanes) */
    double run_in_m;           /* lanes extended this far outside the polygon, default 20 m */
    /* follow */
    char leader[SHOAL_SCN_NAME_MAX]; /* vehicle name: "group" (count 1) or "group.k" */
    uint32_t leader_lane;      /* the leader's lane, resolved by the loader */
    size_t noffsets;           /* 1 (every follower) or the group's count */
    double offsets_m[SHOAL_SCN_MAX_FOLLOWERS][3]; /* desired position of follower k in the
                                  leader's frame: forward, starboard, down (m) */
    double settle_s;           /* formation error counted from this mission time, default 60 s */
    double lost_after_s;       /* no message for this long = leader lost; default 10 periods */
    double speed_gain;         /* speed correction per metre of along-track error, 1/s; 0.1 */
    double speed_min_m_s, speed_max_m_s; /* follow and rendezvous speed limits, 0.5 / 2.5 */
    int follower_cover;        /* follow: stamp the leader's survey coverage with swath_m */
    /* rendezvous */
    double point_m[2];         /* meeting point x, y */
    double time_s;             /* deadline, s from the start */
    double depth_step_m;       /* vehicle k of the group meets at depth_m + k·step */
    /* search */
    double target_m[3];        /* the target's position, NED */
    double sensor_range_m;     /* detection when the 3-D distance ≤ this */
    /* waypoints: x, y relative to each vehicle's start */
    int relative;
    /* legs: setpoints held for a time each (the fleet's schedule) */
    size_t nlegs;
    double leg_m[SHOAL_CTRL_MAX_SEGMENTS][4]; /* duration s, speed m/s, depth m, heading rad */
    int line, column;          /* where the mission map is in the file */
} shoal_scn_mission_def;

typedef enum shoal_scn_placement_kind {
    SHOAL_SCN_PLACE_AT = 0,     /* every vehicle at one point (count 1) */
    SHOAL_SCN_PLACE_LINE = 1,   /* origin + k·spacing along a bearing */
    SHOAL_SCN_PLACE_GRID = 2,   /* rows north, columns east */
    SHOAL_SCN_PLACE_RANDOM = 3  /* uniform in a box, seeded */
} shoal_scn_placement_kind;

typedef struct shoal_scn_placement {
    shoal_scn_placement_kind kind;
    double origin_m[3];        /* at, line, grid: NED, m (z = depth) */
    // clang-format off
    double spacing_m[2];       /* line: [spacing, -]; grid: [between rows (north), columns
    // clang-format on
                                  (east)] */
    double bearing_rad;        /* line: direction from the origin, from north */
    unsigned columns;          /* grid: vehicles per row */
    double box_m[4];           /* random: x_min, x_max, y_min, y_max */
    double depth_m;            /* random: depth */
    double min_separation_m;   /* random: redraw a vehicle closer than this to another */
    uint64_t seed;             /* random: default derived from the scenario seed */
    int line, column;          /* where the placement is in the file (the group's when absent) */
} shoal_scn_placement;

/* One vehicle configuration of a group, as its file (or inline map) gave it. */
typedef struct shoal_scn_vdef {
    shoal_vehicle_def def;
    char source[SHOAL_SCN_PATH_MAX]; /* the vehicle file, or "inline" */
    size_t ncatalogues;        /* the vehicle's catalogue files (swap events look modules up) */
    char catalogues[SHOAL_SCN_MAX_CATALOGUES][SHOAL_SCN_PATH_MAX];
} shoal_scn_vdef;

typedef struct shoal_scn_group {
    char name[SHOAL_SCN_NAME_MAX];
    size_t ndefs;              /* 1 (`vehicle:`, every member alike) or count (`vehicles:`) */
    shoal_scn_vdef *defs;      /* owned; member k is defs[ndefs == 1 ? 0 : k] */
    unsigned count;
    shoal_scn_placement placement;
    double heading_rad;        /* start heading */
    double speed_m_s;          /* start surge speed, default 1.5 */
    shoal_ctrl_config control; /* scheme per loop, operating speed, gains (vehicle/control) */
    shoal_scn_mission_def mission;
    int navigation;            /* shoal_nav_mode: truth (default), dead_reckoning, ekf */
    unsigned nav_aiding;       /* SHOAL_NAV_AID_* an ekf fuses (default all; surface: gps) */
    uint64_t nav_seed;         /* its sensors' noise: derived from the scenario seed per group */
    int surface;               /* kind: surface: a planar craft held at z = 0 (its members'
                                  definitions say so: shoal_fleet_make_surface) */
    int line, column;
} shoal_scn_group;

typedef enum shoal_scn_event_kind {
    SHOAL_SCN_EVENT_DROP = 1,  /* remove a module (the first of that name, nose to tail) */
    SHOAL_SCN_EVENT_SWAP = 2   /* replace a module with another from the catalogue */
} shoal_scn_event_kind;

typedef struct shoal_scn_event {
    double time_s;
    char vehicle[SHOAL_SCN_NAME_MAX];
    size_t lane;               /* resolved vehicle */
    shoal_scn_event_kind kind;
    char module[SHOAL_NAME_MAX];
    shoal_module with;         /* swap: the new module */
    int line, column;
} shoal_scn_event;

typedef struct shoal_scn_comms_def {
    double period_s;           /* broadcast period T, default 2 s */
    double range_m;            /* delivery range R, default 2000 m */
    double sound_speed_m_s;    /* delay = distance / this, default 1500 m/s */
    double loss;               /* probability a delivery is lost, [0, 1], default 0 */
    uint64_t seed;             /* default derived from the scenario seed */
} shoal_scn_comms_def;

typedef struct shoal_scn_output_def {
    double log_rate_hz;        /* state log rows per second of simulated time, default 1 */
    unsigned log_vehicles;     /* log at most this many vehicles (evenly picked), default 1000 */
    int plots;                 /* draw the PNG plots, default 1 */
    unsigned plot_vehicles;    /* plot at most this many tracks, default 50 */
    int dds;                   /* publish states and events over DDS, default 0 */
    double dds_rate_hz;        /* default 2 */
    unsigned dds_domain;       /* default 0 */
    int dds_ros2;              /* with dds: the ROS 2 topics too (fleet/dds/shoal_ros2.h), default 1 */
    unsigned dds_ros2_max_vehicles; /* vehicles with their own odom / fix / tf, default 64 */
} shoal_scn_output_def;

typedef struct shoal_scn_def {
    char name[SHOAL_SCN_NAME_MAX];
    char description[256];
    char source[SHOAL_SCN_PATH_MAX]; /* the scenario file as given */
    uint64_t source_hash;      /* FNV-1a 64 of its bytes (resume refuses a changed file) */
    uint64_t seed;
    double duration_s;
    double dt_s;               /* RK4 step, default 0.01 s */
    double control_rate_hz;    /* controller updates per second, default 1/dt */
    double guidance_rate_hz;   /* ticks per second (behaviours, world queries, comms), 10 */
    unsigned control_every;    /* derived: dt steps per control update */
    unsigned tick_steps;       /* derived: dt steps per tick */
    int has_water_density;
    double water_density_kg_m3;/* overrides every vehicle's when given */
    unsigned threads;          /* fleet threads, 0 = OpenMP's default */
    int has_world;
    shoal_world_def *world;    /* owned; NULL = open water */
    shoal_world_current *current; /* owned; NULL = still water */
    shoal_geo_origin origin;   /* the scenario's (or its world's) place on the globe; else unset */
    shoal_scn_comms_def comms;
    shoal_scn_output_def output;
    size_t ngroups;
    shoal_scn_group *groups;   /* owned */
    size_t nevents;
    shoal_scn_event *events;   /* owned, sorted by time (stable) */
    size_t nvehicles;          /* Σ counts */
} shoal_scn_def;

/* Load a scenario file. Relative paths (vehicle, world, catalogue files) resolve against the
 * scenario's folder. Every malformed or unknown key is an error "file:line:column: what (got
 * ...)"; def is untouched on failure. */
shoal_status shoal_scn_load(const char *path, shoal_scn_def *def, shoal_error *err);
void shoal_scn_free(shoal_scn_def *def); /* NULL is a no-op */

/* Keep at most max vehicles (0 = no limit): each group's count is scaled down in proportion
 * (at least 1 each while room remains); refused (SHOAL_ERR_RANGE) if a follower's leader or an
 * event's vehicle would disappear. */
shoal_status shoal_scn_limit_vehicles(shoal_scn_def *def, size_t max, shoal_error *err);

/* The configuration member k of group g starts as. */
const shoal_scn_vdef *shoal_scn_member(const shoal_scn_group *g, size_t k);

/* The first lane of group g (lanes are numbered group after group). */
size_t shoal_scn_group_first(const shoal_scn_def *def, size_t g);

/* Vehicle name of lane i: "group" when the group has one vehicle, else "group.k". */
void shoal_scn_vehicle_name(const shoal_scn_def *def, size_t lane, char *buf, size_t n);
/* The lane of a vehicle name, or −1. */
long shoal_scn_find_vehicle(const shoal_scn_def *def, const char *name);

/* ---------------------------------------------------------------- planning (plan.c) */

/* 1 if (x, y) is inside the polygon (even-odd rule). */
int shoal_scn_point_in_polygon(size_t n, const double (*poly)[2], double x, double y);
double shoal_scn_polygon_area(size_t n, const double (*poly)[2]); /* m², ≥ 0 */

/* Lanes of a lawnmower over the polygon: parallel lines at heading h, spacing s across, each
 * lane the along-extent of the polygon inside its strip [c − swath/2, c + swath/2], extended by
 * run_in at both ends. The first lane's centre is swath/2 inside the polygon's edge, the last
 * reaches the far edge, the spacing is evened out (≤ s). At least min_lanes lanes. Lane k goes
 * from ends[k][0..1] to ends[k][2..3] (x, y). Returns the number of lanes (≤ cap; 0 if the
 * polygon is degenerate). */
size_t shoal_scn_lanes(size_t n, const double (*poly)[2], double heading_rad, double spacing_m,
                       double swath_m, double run_in_m, size_t min_lanes, double (*ends)[4],
                       size_t cap);

/* Split nl lanes (lengths len[k]) into nv contiguous blocks of about equal length: block j is
 * lanes [first[j], first[j + 1]). nv ≤ nl. */
void shoal_scn_split_lanes(size_t nl, const double *len, size_t nv, size_t *first);

/* ---------------------------------------------------------------- comms (comms.c) */

/* What one broadcast carries: the sender's own navigation state at the send time. */
typedef struct shoal_scn_msg {
    uint32_t sender;
    double t_send_s;
    double pos_m[3];           /* NED */
    double vel_m_s[3];         /* NED velocity over ground */
    double heading_rad;
    double speed_m_s;          /* surge through the water */
    uint8_t done;              /* the sender's mission has ended */
    uint8_t found;             /* the sender found the search target */
    double target_m[3];        /* where (when found) */
    double nav_P_m2[3];        /* the covariance (xx xy yy) of pos_m's x, y: 0 on the truth */
    double true_m[3];          /* where the sender truly was (for the receiver's measured
                                  one-way-travel-time range only; no behaviour reads it) */
    /* A USBL fix addressed to one receiver (shoal_scn_comms_send), not a broadcast: usbl 1, the
     * receiver's position measured by the sender's transceiver at t_send_s, NED, m, and its
     * per-axis variance, m² (fleet/shoal_fleet.h shoal_fleet_nav_usbl) */
    uint8_t usbl;
    double usbl_m[2];
    double usbl_var_m2;
} shoal_scn_msg;

typedef struct shoal_scn_comms_stats {
    uint64_t broadcasts;       /* messages sent */
    uint64_t attempts;         /* (message, subscribed receiver) pairs */
    uint64_t out_of_range;     /* of those, receiver beyond the range at the send time */
    uint64_t lost;             /* in range, dropped by the loss draw */
    uint64_t delivered;
} shoal_scn_comms_stats;

typedef struct shoal_scn_comms shoal_scn_comms;

/* n vehicles; each receiver listens to the senders it subscribes to (shoal_scn_comms_subscribe):
 * deliveries to vehicles that would ignore a message are not simulated. */
shoal_status shoal_scn_comms_create(const shoal_scn_comms_def *def, size_t n,
                                    shoal_scn_comms **out, shoal_error *err);
void shoal_scn_comms_destroy(shoal_scn_comms *c);
/* Bytes the comms state holds (per-vehicle schedule, subscriptions, messages in flight). */
size_t shoal_scn_comms_bytes(const shoal_scn_comms *c);
shoal_status shoal_scn_comms_subscribe(shoal_scn_comms *c, uint32_t receiver, uint32_t sender,
                                       shoal_error *err);
/* 1 if vehicle i is due to broadcast at t (its phase is i·T/n, then every T). */
int shoal_scn_comms_due(const shoal_scn_comms *c, uint32_t i, double t_s);
/* Broadcast m (m->sender, sent now, at m->t_send_s): one loss draw per subscribed receiver in
 * range R of pos at the send time, in subscription order; arrival = t + distance / c.
 * pos: NED positions of every vehicle (3 arrays of n). Cannot fail (the queue grows; on
 * allocation failure the message is counted lost). */
void shoal_scn_comms_broadcast(shoal_scn_comms *c, const shoal_scn_msg *m,
                               const double *const pos[3]);
/* Send m to one receiver (not a subscription: an addressed message, such as a USBL fix): the
 * broadcast's range R and loss probability, its own draw (keyed apart from the sender's broadcast
 * to the same receiver at the same time, so the two fates are independent), arriving at
 * t + hold_s + distance / c (hold_s ≥ 0: what the sender spent before sending, e.g. the USBL's
 * interrogation round trip). Counted in attempts, out_of_range, lost, delivered, not in
 * broadcasts. Cannot fail (allocation failure counts it lost). */
void shoal_scn_comms_send(shoal_scn_comms *c, const shoal_scn_msg *m, uint32_t receiver,
                          double hold_s, const double *const pos[3]);
/* Hand every message whose arrival time is ≤ t to fn, in send order. */
typedef void (*shoal_scn_deliver_fn)(void *user, uint32_t receiver, const shoal_scn_msg *m,
                                     double t_arrive_s);
void shoal_scn_comms_deliver(shoal_scn_comms *c, double t_s, shoal_scn_deliver_fn fn,
                             void *user);
void shoal_scn_comms_get_stats(const shoal_scn_comms *c, shoal_scn_comms_stats *out);
/* Every subscription (receiver, sender), in the order they were made: who hears whom, e.g. for
 * a shard to know which remote vehicles its own ones (and their replicas) listen to. */
void shoal_scn_comms_each_pair(const shoal_scn_comms *c,
                               void (*fn)(void *user, uint32_t receiver, uint32_t sender),
                               void *user);
/* The loss draw in [0, 1) of the message sender sent at t_send_s, for receiver: a pure function
 * of the seed and those three (tests). */
double shoal_scn_comms_draw(const shoal_scn_comms *c, uint32_t sender, uint32_t receiver,
                           double t_send_s);
/* Checkpoint: the whole state (schedule, messages in flight, stats) appended to b as bytes
 * (the checkpoint's buffer, bytes.c; a failed allocation marks b failed), and read back from b at the run
 * time t_s with every count, lane and time checked (SHOAL_ERR_PARSE naming what is wrong). */
struct shoal_scn_bytes;
void shoal_scn_comms_save(const shoal_scn_comms *c, struct shoal_scn_bytes *b);
shoal_status shoal_scn_comms_restore(shoal_scn_comms *c, struct shoal_scn_bytes *b, double t_s,
                                     shoal_error *err);

/* ---------------------------------------------------------------- the run (sim.c) */

typedef struct shoal_scn_progress {
    double t_s, duration_s;
    double wall_s;
    double rtf;                /* simulated s per wall s so far */
    double eta_s;              /* wall s to the end at the current rate */
    size_t active, done, frozen;
} shoal_scn_progress;

typedef void (*shoal_scn_progress_fn)(void *user, const shoal_scn_progress *p);

typedef struct shoal_scn_run_opts {
    const char *out_dir;       /* output folder (made if absent) */
    double checkpoint_every_s; /* > 0: write DIR/checkpoint.bin every this many simulated s */
    int resume;                /* continue the run checkpointed in out_dir */
    double duration_s;         /* > 0 overrides the scenario's duration */
    size_t max_vehicles;       /* > 0: shoal_scn_limit_vehicles */
    unsigned threads;          /* > 0 overrides the scenario's */
    int plots;                 /* 1 draw, 0 skip, −1 as the scenario says */
    double max_rtf;            /* > 0: sleep so the run goes at most this many times real time */
    const volatile sig_atomic_t *stop; /* set (by a signal handler) to stop after this tick */
    shoal_scn_progress_fn progress;    /* called about every progress_every_s of wall time */
    void *user;
    /* Called with each warning about the scenario found at the start (a mission leaving the
     * seabed's extent, ...), before the run; NULL: they go only into summary.json. The library
     * prints nothing of them itself (the command line prints them on stderr). */
    void (*warn)(void *user, const char *message);
    double progress_every_s;
    /* Draws one gnuplot script into its PNG (the command line's shoal_cli_gnuplot); NULL: the
     * scripts and their data are written to DIR/plot/ but not drawn. */
    shoal_status (*draw)(const char *script, shoal_error *err);
    /* --shard K/N (shard_n > 0): run lanes [K·n/N, (K+1)·n/N) and exchange states with the other
     * shards over DDS on shard_domain (scenarios/shard.c); shard_timeout_s bounds every wait
     * (0: 30 s). Not with resume or checkpoints. */
    unsigned shard_k, shard_n, shard_domain;
    double shard_timeout_s;
    /* --dds D: publish states and events and take commands on DDS domain D (0..230) whatever
     * the scenario's output.dds says; −1 (the default): as the scenario says. --dds-rate HZ
     * (> 0) overrides output.dds.rate_hz (at most guidance_rate_hz). */
    int dds_domain;
    double dds_rate_hz;
    /* --fleet NAME: the fleet's name in every state, event and command on DDS (output.dds and
     // clang-format off
     * the shards; letters, digits, '_', '-', at most 31); NULL: the scenario's name.
     // clang-format on
     * --dds-config FILE: the Cyclone configuration of both (NULL: CYCLONEDDS_URI when set, else
     * the embedded loopback one). --accept-commands: apply commands even when the configuration
     * is not the embedded loopback one (otherwise each is refused, counted and reported). Each
     * needs DDS on (output.dds, --dds or --shard). */
    const char *fleet;
    const char *dds_config;
    int accept_commands;
    /* The readable summary (shoal_scn_print_summary) and a shard's line go here at the end of
     // clang-format off
     * the run; NULL: nowhere (the library prints nothing of its own; `shoal run` gives stdout). */
    // clang-format on
    FILE *summary;
} shoal_scn_run_opts;
void shoal_scn_run_opts_default(shoal_scn_run_opts *o);

/* Run a scenario (or continue one: opts->resume), writing into opts->out_dir
 *   state.csv     the state log (t, vehicle, position, attitude, speeds, actuators, altitude,
 *                 setpoints, status), one row per logged vehicle per log period
 *   events.csv    t, vehicle, event, detail
 *   summary.json  the result (shoal_scn_summary_json's layout, scenarios/README.md)
 *   tracks.png, profiles.png  plan view over the seabed depth map; depth and altitude vs time
 *   checkpoint.bin  with checkpoint_every_s
 * and print the readable summary to opts->summary (when not NULL). A stop request ends the run
 * after the current tick with every file flushed (and a checkpoint written when checkpointing).
 * With opts->resume, scenario_path is ignored: the checkpoint names the scenario file, which must
 * be unchanged; a corrupt checkpoint (checksum, or a field out of range) or logs that do not match
 * it are refused with the folder left as it was, and the resumed logs continue byte for byte as
 * the uninterrupted run's. A write that fails (any log, checkpoint, summary or plot file) stops
 * the run with SHOAL_ERR_IO naming the file; the last checkpoint stays valid. res (may be NULL)
 * gets the outcome. */
typedef struct shoal_scn_result {
    int interrupted;     /* stopped by opts->stop */
    double t_end_s;      /* simulated time reached */
    uint64_t state_hash; /* of the final state: the fleet's state (shoal_fleet_hash) and
                                  every other column state.csv logs (shoal_scn_state_hash) */
    size_t active, done, frozen;
    int plotted;          /* the PNGs were drawn */
    char plot_error[512]; /* why not, when plots were asked for */
} shoal_scn_result;

shoal_status shoal_scn_run(const char *scenario_path, const shoal_scn_run_opts *opts,
                           shoal_scn_result *res, shoal_error *err);

#ifdef __cplusplus
}
#endif
#endif
