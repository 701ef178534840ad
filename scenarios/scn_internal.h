/* scn_internal.h — the run's state, shared by the files of scenarios/ (which calls which:
 * scenarios/README.md, "The code").
 *
 * Everything a run carries from tick to tick is plain data (no pointers) in the arrays of
 * shoal_scn_sim, so a checkpoint is those arrays' bytes plus the fleet's state columns
 * (checkpoint.c); the plan (waypoints, lanes, polygons) is rebuilt from the scenario on resume.
 */
#ifndef SHOAL_SCN_INTERNAL_H
#define SHOAL_SCN_INTERNAL_H

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "shoal_scenario.h"
#include "shoal_math.h"

/* Where a vehicle stands. */
enum { SCN_ACTIVE = 0, SCN_DONE = 1, SCN_FROZEN = 2 };

/* How its mission ended (or stands at the end of the run). */
enum {
    SCN_RES_RUNNING = 0,     /* still going when the run ended */
    SCN_RES_COMPLETE = 1,    /* route / survey / legs done; follow: the leader finished */
    SCN_RES_TIMEOUT = 2,     /* the mission's timeout passed */
    SCN_RES_ARRIVED = 3,     /* rendezvous: at the point by the deadline */
    SCN_RES_LATE = 4,        /* rendezvous: at the point after the deadline */
    SCN_RES_FOUND = 5,       /* search: this vehicle found the target */
    SCN_RES_REPORTED = 6,    /* search: learnt from a teammate's broadcast */
    SCN_RES_NOT_FOUND = 7,   /* search: its lanes done, nothing found or heard */
    SCN_RES_LOST_LEADER = 8, /* follow: the leader was lost and not regained */
    SCN_RES_COLLISION = 9,   /* frozen by a hull collision */
    SCN_RES_CONTAINED = 10,  /* frozen by the fleet (non-finite state, pitch, speed) */
    SCN_RES_IDLE = 11,       /* idle mission: held its course */
    SCN_RES_ABORTED = 12,    /* a DDS abort command: it surfaced and stopped */
    SCN_RES_RESERVE = 13,    /* its battery reached the group's energy reserve: it left the
                                mission incomplete and surfaced (or reached the recovery point) */
    SCN_RES_BATTERY = 14     /* frozen by the fleet: its battery's usable energy is spent */
};
#define SCN_RES_LAST SCN_RES_BATTERY

/* One waypoint of a vehicle's planned route; lane = 1 when the leg ending here is a survey or
 * search lane (coverage counts there). */
typedef struct scn_wp {
    shoal_ctrl_waypoint w;
    uint8_t lane;
} scn_wp;

/* A follower's state, held only for the vehicles of follow groups (sim's follow pool, in the
 * vehicles' order; checkpointed as bytes): the last message from the leader and its arrival,
 * the formation error after settling, m, and how often the leader was lost. */
typedef struct scn_follow {
    shoal_scn_msg leader_msg;
    double t_last_rx_s;
    double form_sum2, form_n, form_max, form_last;
    uint32_t lost_count;
} scn_follow;

/* A vehicle's run state (checkpointed as bytes). Its small fields come first, together, so no
 * padding falls between them and the doubles (flags and counts are declared here, not beside
 * what they qualify; n records of it are most of what this layer holds per vehicle). */
typedef struct scn_vehicle {
    uint32_t group, k;           /* group index, index in the group */
    uint32_t wp_first, wp_count; /* its route in the plan's waypoint pool (a waypoints route
                                    every vehicle of a group flies alike is one copy, shared) */
    uint8_t state;               /* SCN_ACTIVE / _DONE / _FROZEN */
    uint8_t result;              /* SCN_RES_* */
    uint8_t collided, lost, have_leader, found, reported, frozen_reason, surfaced;
    uint8_t started;                 /* its route's guidance has been reset */
    uint8_t has_last;                /* last_pos, last_power_W hold the previous measure */
    uint8_t commanded, cmd_altitude; /* see the DDS command below */
    uint32_t reported_by;            /* lane that reported the target */
    uint32_t follow;                 /* follow missions: its follower state in sim's pool,
                                        scn_follow_of; 0 for every other vehicle */
    uint32_t nreconfig;              /* reconfigurations applied to it */
    double t_end_s;                  /* when the mission ended or the vehicle was frozen, −1 */
    double contact_m[3];             /* first hull contact, NED */
    double z_hold_m;                 /* depth of an idle / depth-less mission (the start depth) */
    double depth_m;                  /* commanded depth of its mission (rendezvous: its level) */
    double sp[3];                    /* setpoints sent: speed m/s (through the water), depth m,
                                    heading rad */
    double z_ref_m;                  /* depth target last sent (command()); the controller ramps */
    double start_m[2];               /* where it started (relative waypoints), NED x, y */
    shoal_ctrl_guidance guid;        /* route following (vehicle/control's LOS guidance state) */
    /* rendezvous */
    double t_arrive_s;
    /* measures (truth) */
    double distance_m, energy_J; /* energy_J: the thrust work ∫T·u_r dt (a proxy, not the
                                    battery's; the fleet's energy table holds that) */
    double last_pos[3], last_power_W;
    double depth_err_max_m; /* largest |z − z_d| after the first 60 s on a depth mission */
    double depth_err_sum2, depth_err_n;
    double alt_min_m;     /* lowest altitude seen (+inf: never above a seabed) */
    double alt_unknown_s; /* time active with no seabed below it (altitude unknown), s */
    /* a DDS command (dds_out.c): the vehicle left its mission (commanded = SCN_CMD_*) and holds
     * these setpoints, follows the commanded route (sim's cmd_route[lane], guidance cmd_guid),
     * or surfaces (abort); cmd_altitude (above): cmd_z_m is an altitude above the seabed */
    double cmd_u_m_s, cmd_z_m, cmd_psi_rad;
    double cmd_loiter_m[3]; /* SCN_CMD_LOITER: centre (NED x, y) and radius, m */
    double cmd_loiter_int;  /* and the integral of its radial error, m·s (behave.c) */
    shoal_ctrl_guidance cmd_guid;
} scn_vehicle;

/* What a commanded vehicle does (scn_vehicle.commanded; 0 = its mission). */
enum {
    SCN_CMD_NONE = 0,
    SCN_CMD_HOLD = 1,
    SCN_CMD_ROUTE = 2,
    SCN_CMD_ABORT = 3,
    SCN_CMD_LOITER = 4,
    SCN_CMD_RESERVE = 5 /* not a DDS command: the energy reserve (behave.c) */
};
/* An aborting vehicle's mission ends (result aborted) above this depth, m. */
#define SCN_ABORT_SURFACE_M 0.5
/* A loitering vehicle's radial-error integral acts over this time, s (behave.c). */
#define SCN_LOITER_T_S 30.0

/* One reconfiguration as it happened (checkpointed). */
typedef struct scn_reconfig {
    uint8_t applied, failed;
    double t_s;
    double mass_before_kg, mass_after_kg, wb_before_N, wb_after_N; /* mass, W − B */
    double length_before_m, length_after_m;
    double rg_before_m[3], rg_after_m[3];
    double energy_before_J, energy_after_J, hotel_before_W, hotel_after_W; /* usable, hotel */
    double exc_before_m; /* max |z − z_d| over the window before the event */
    double exc_after_m;  /* max |z − z_d| over the window after it */
    double window_s;
} scn_reconfig;

/* A coverage cell (shoal_scn_sim.inside): inside the polygon; no seabed under its centre (a
 * world with a seabed only: such a cell is never covered). */
enum { SCN_CELL_IN = 1, SCN_CELL_NO_SEABED = 2 };
/* A coverage grid's cell (shoal_scn_sim.grid): covered by a true track, by an estimated one. */
enum { SCN_COVER_TRUE = 1, SCN_COVER_EST = 2 };

/* Warnings the run found at the start (shoal_scn_run hands each to opts.warn; summary.json). */
#define SCN_MAX_WARNINGS 32
#define SCN_WARNING_MAX 320

/* A group's run state: the measures of its mission (checkpointed; the coverage grid too). */
typedef struct scn_group_rt {
    /* coverage (survey, search) */
    double cell_m, gx0, gy0; /* grid cell and origin */
    uint32_t gnx, gny;
    uint64_t cells_inside, cells_covered;
    uint32_t nlanes;
    /* rendezvous, at the deadline */
    uint8_t measured;
    double spread_m, max_dist_m, t_measured_s;
    /* search */
    uint8_t found;
    uint32_t found_by;
    double t_found_s, t_all_know_s;
    uint32_t first_lane;
} scn_group_rt;

/* The run. */
typedef struct shoal_scn_sim {
    const shoal_scn_def *def;
    shoal_fleet *fleet;
    shoal_world *world; /* NULL: open water */
    shoal_geo *geo;     /* NED ↔ WGS-84 about def->origin; NULL without an origin */
    shoal_scn_comms *comms;
    size_t n;
    size_t lane_first, lane_end; /* the lanes this process runs, [first, end): every one, or a
                                    shard's own (shoal_scn_sim_set_range); the fleet steps only
                                    these, and sensing, measures, behaviours and logs loop over
                                    them (the others are a shard's replicas) */
    uint64_t step, tick;         /* dt steps and ticks done */
    double tick_dt;              /* s */
    /* plan */
    scn_wp *wp;        /* pool */
    size_t nwp, capwp; /* used, allocated */
    uint8_t **grid;    /* per group: coverage cells (SCN_COVER_* bits), NULL if none */
    uint8_t **inside;  /* per group: SCN_CELL_* of each cell (its centre inside the
                                    polygon, no seabed under it) */
    int seabed;        /* the world has a seabed: altitudes and coverage need it */
    size_t nwarnings;
    char warnings[SCN_MAX_WARNINGS][SCN_WARNING_MAX];
    /* state */
    scn_vehicle *veh;   /* n */
    scn_follow *follow; /* nfollow: the follow groups' vehicles' (scn_vehicle.follow) */
    size_t nfollow;
    scn_group_rt *grt; /* ngroups */
    scn_reconfig *rec; /* nevents */
    size_t next_event;
    uint64_t next_log_step;
    uint64_t log_every_steps; /* 0: no log */
    size_t log_stride;        /* log lanes 0, s, 2s, … */
    uint64_t nevents_logged;
    shoal_fleet_world *fw; /* the world attached to the fleet (NULL: open water) */
    /* sensing (n each) */
    double *alt;    /* altitude the vehicle measures, m (+inf: no seabed) */
    double *thrust; /* propeller thrust at the last measure, N */
    /* output */
    FILE *state_log, *events_log;
    long state_log_bytes, events_log_bytes; /* resuming: the logs' lengths at the checkpoint */
                                            // clang-format off
    int log_errno;               /* the first failed write to a log (its errno), 0: none; the
    // clang-format on
                                    run stops at the end of the tick (shoal_scn_logs_flush) */
    const char *log_failed;      /* "state.csv" or "events.csv" */
    char out_dir[SHOAL_SCN_PATH_MAX];
    double wall_s;               /* wall time of this and earlier (resumed) parts */
    /* Start-up, measured by this run (CLOCK_MONOTONIC from shoal_scn_run's entry): loading and
     * limiting the scenario, the world, the start checks and the plan, the fleet, the world's
     * attachment and comms, and everything after (logs, DDS, the first world query) up to the
     * first step; s. Memory: the fleet's bytes (shoal_fleet_bytes), this layer's per-vehicle
     * and plan arrays (scn_bytes), resident set at the first step and its peak at the end
     * (/proc/self/status VmRSS, VmHWM; 0 where unreadable), bytes. */
    struct {
        double load_s, world_s, plan_s, fleet_s, attach_s, total_s, cpu_s; /* cpu_s: process CPU time (all threads) to the first step */
        size_t fleet_bytes, scn_bytes, rss_first, rss_peak;
    } startup;
    double resumed_at_s;         /* −1: not resumed */
    int interrupted;
    size_t max_vehicles;
    double duration_s;
    void *dds;                   /* shoal_dds state when output.dds (dds_out.c) */
    char dds_fleet[32];          /* the fleet's name on DDS (SHOAL_DDS_FLEET_MAX): --fleet, else
                                    the scenario's name (checked by shoal_scn_run) */
    const char *dds_config;      /* --dds-config FILE (opts'), or NULL */
    int dds_accept_commands;     /* --accept-commands */
    shoal_ctrl_mission **cmd_route; /* n, NULL until a DDS command sent routes: each lane's
                                       commanded route, or NULL (dds_out.c; checkpointed) */
    void *shard;                 /* --shard K/N state (shard.c), NULL when unsharded */
    struct {
        unsigned k, n;           /* K and N of --shard K/N; 0, 0 unsharded */
        uint64_t applied;        /* remote states written into replicas */
        double waited_s;         /* wall time spent waiting for them, s */
    } sharding;
    /* Where each event goes besides events.csv (shoal_scn_event_log): the DDS event topic once
     * output.dds is open (sim.c sets it), else NULL. The run log thus calls nothing above it. */
    void (*event_out)(struct shoal_scn_sim *s, size_t lane, const char *kind, const char *text);
    shoal_status (*draw)(const char *script, shoal_error *err); /* opts.draw */
} shoal_scn_sim;

/* The follower state of V, a vehicle of a follow group. */
static inline scn_follow *scn_follow_of(const shoal_scn_sim *s, const scn_vehicle *V) {
    return &s->follow[V->follow - 1];
}

/* Copy src into dst (n bytes), cut to fit, always terminated. */
static inline void shoal_scn_copy(char *dst, size_t n, const char *src) {
    size_t l = strlen(src);
    if (l >= n) l = n - 1;
    memcpy(dst, src, l);
    dst[l] = '\0';
}

/* plan.c */
double shoal_scn_uniform(uint64_t *s);
/* Returns how many vehicles of a random placement could not be put min_separation_m from every
 * earlier one in 100 draws (0 for the other placements). */
size_t shoal_scn_place(const shoal_scn_group *g, double (*pos)[3]);

/* plan_run.c: the run's plan, before the first tick: every vehicle's mission depth, its route in the
 * waypoint pool, a survey's or search's lanes and coverage grid (start: the start positions). */
shoal_status shoal_scn_plan(shoal_scn_sim *s, double (*start)[3], shoal_error *err);

/* sim_create.c: build the run of scenario d (world, starts and their checks, plan, fleet, world
 * attachment, comms, log rates), or take it down (NULL: nothing). */
shoal_status shoal_scn_sim_create(const shoal_scn_def *d, const shoal_scn_run_opts *o,
                                  shoal_scn_sim **out, shoal_error *err);
void shoal_scn_sim_destroy(shoal_scn_sim *s);
/* The lanes this process runs: [first, end) of the sim and of the fleet's step (and so of the
 * world's queries); SHOAL_ERR_RANGE unless first < end <= n, nothing changed then. */
shoal_status shoal_scn_sim_set_range(shoal_scn_sim *s, size_t first, size_t end, shoal_error *err);
/* CLOCK_MONOTONIC, s (start-up timing). */
double shoal_scn_wall_now(void);

/* measure.c: the tick's first stages at time t. sense: what the world told the fleet (altitude,
 * collisions, surfacing) and lanes the fleet froze; measure: each mission's measures. */
void shoal_scn_sense(shoal_scn_sim *s, double t);
void shoal_scn_measure(shoal_scn_sim *s, double t);
/* A rendezvous group's spread and farthest vehicle at the deadline (at_end: at the run's end,
 * every vehicle of the group parked before it). */
void shoal_scn_rendezvous_measure(shoal_scn_sim *s, size_t g, double t, const shoal_fleet_view *v,
                                  int at_end);

/* broadcast.c: the comms stage: deliver what arrived, then every due vehicle broadcasts. */
void shoal_scn_comms_tick(shoal_scn_sim *s, double t);
/* Who hears whom: every comms subscription (shoal_scn_comms_each_pair, as (receiver, sender)),
 * then every USBL relay pair (broadcast.c: each surface vehicle, a sender of fixes whatever its
 * suite now, to each vehicle of an ekf group with the usbl aiding). A shard needs the senders
 * its lanes hear this way (shard.c). */
void shoal_scn_listen_each_pair(const shoal_scn_sim *s,
                                void (*fn)(void *user, uint32_t receiver, uint32_t sender),
                                void *user);
/* 1 if group g's vehicles fuse what they hear into their estimate: ekf with ranging or usbl. */
int shoal_scn_nav_hears(const shoal_scn_def *d, size_t g);

/* reconfigure.c: the scheduled reconfigurations due at t. */
void shoal_scn_events_tick(shoal_scn_sim *s, double t);

/* runlog.c: the run's records (calls nothing above it in scenarios/). A row of events.csv at the
 * current step (lane (size_t)-1: the run's own), also handed to s->event_out when set. */
void shoal_scn_event_log(shoal_scn_sim *s, size_t lane, const char *kind, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Keep the first failed write to a log (errno, name); the run stops at the end of the tick. */
void shoal_scn_log_failed(shoal_scn_sim *s, const char *name);
/* state.csv's rows of this tick (every log_every_steps steps). */
void shoal_scn_log_tick(shoal_scn_sim *s, double t);
/* state.csv's header for this run (geographic and navigation columns when on). */
const char *shoal_scn_state_header(const shoal_scn_sim *s);
extern const char shoal_scn_events_header[];
/* mkdir -p dir. */
shoal_status shoal_scn_make_dir(const char *dir, shoal_error *err);
/* Resuming: DIR/NAME is there and its first keep bytes end a row (nothing changed). */
shoal_status shoal_scn_check_log(const char *dir, const char *name, const char *header, long keep,
                                 shoal_error *err);
/* DIR/NAME opened fresh (keep < 0: header written) or cut back to keep bytes and appended to. */
FILE *shoal_scn_open_log(const char *dir, const char *name, const char *header, long keep,
                         shoal_error *err);

/* behave.c: one tick of every vehicle's behaviour at time t (sensing done). */
void shoal_scn_behave(shoal_scn_sim *s, double t);
/* The comms handler: a message reaches a receiver. */
void shoal_scn_receive(void *user, uint32_t receiver, const shoal_scn_msg *m, double t_arrive);
/* End a vehicle's mission: result, park it (no longer stepped). */
void shoal_scn_finish(shoal_scn_sim *s, size_t lane, int result, double t);

/* report.c */
shoal_status shoal_scn_write_summary(shoal_scn_sim *s, shoal_error *err);
void shoal_scn_print_summary(shoal_scn_sim *s, FILE *out);
/* The plots; *write_failed = 1 when the error is a file that could not be written (not gnuplot). */
shoal_status shoal_scn_plot(shoal_scn_sim *s, int *write_failed, shoal_error *err);

/* dds_out.c: states and events over DDS (output.dds) */
shoal_status shoal_scn_dds_open(shoal_scn_sim *s, shoal_error *err);
void shoal_scn_dds_tick(shoal_scn_sim *s, double t);
/* The DDS mission status of a vehicle (shoal_dds_mission). */
uint8_t shoal_scn_dds_mission(const scn_vehicle *V);
/* Lane i's published state at t from the fleet's view v (what output.dds and the shards send):
 * every field but fleet_size, which the publisher fills. */
struct shoal_dds_state;
void shoal_scn_dds_state(const shoal_scn_sim *s, const shoal_fleet_view *v, size_t i, double t,
                         struct shoal_dds_state *o);
void shoal_scn_dds_event(shoal_scn_sim *s, size_t lane, const char *kind, const char *text);
void shoal_scn_dds_close(shoal_scn_sim *s);
/* Take the VehicleCommand samples that arrived (never waits): valid ones make their vehicle leave
 * its mission and hold the command from this tick on (event 'commanded'); rejections are counted
 * by the reader, published as COMMAND_REJECTED and logged as 'command_rejected'. */
void shoal_scn_dds_commands(shoal_scn_sim *s, double t);
/* summary.json's "dds" object: what was published, commands applied and rejected by reason. */
struct json_t;
void shoal_scn_dds_summary(shoal_scn_sim *s, struct json_t *root);

/* shard.c: --shard K/N. Shard k owns lanes [first(k), first(k + 1)), first(k) = k·n/N. */
size_t shoal_scn_shard_first(size_t n, unsigned k, unsigned nshards);
/* Set the sim's lane range to shard K's (shoal_scn_sim_set_range), its publisher, the reader of
 * the remote lanes its own lanes listen to, and discovery of the peers (bounded by timeout_s,
 * default 30 s). */
shoal_status shoal_scn_shard_open(shoal_scn_sim *s, unsigned k, unsigned nshards, unsigned domain,
                                  double timeout_s, shoal_error *err);
/* Top of the tick at t: publish own lanes' states, wait (bounded) for the needed remote ones at
 * t and write them into their replicas. SHOAL_ERR_IO on a timeout or a lost state. */
shoal_status shoal_scn_shard_sync(shoal_scn_sim *s, double t, shoal_error *err);
/* Publish the shard's own states stamped t and wait until written (sync's first half; also the
 * last word of a shard whose vehicles are all done). A write blocks while a reader is behind,
 * up to the timeout; SHOAL_ERR_IO if one failed. */
shoal_status shoal_scn_shard_publish(shoal_scn_sim *s, double t, shoal_error *err);
/* At the end of a run that ended well: wait (bounded by the timeout) until the shards that read
 * this one's states have taken every one (a shard far ahead must not leave with states the slow
 * one still needs in its writer). SHOAL_ERR_IO past the timeout. No-op unsharded. */
shoal_status shoal_scn_shard_finish(shoal_scn_sim *s, shoal_error *err);
/* 1 if a remote vehicle this shard needs is still active (its mission not ended here). */
int shoal_scn_shard_remote_active(const shoal_scn_sim *s);
void shoal_scn_shard_close(shoal_scn_sim *s);
/* What a shard is, read from the sim (the data of shoal_scn_sim; no call into shard.c): its
 * lanes and what it received, whether lane is one of its own (always 1 unsharded), K. */
static inline void shoal_scn_shard_stats(const shoal_scn_sim *s, size_t *first, size_t *end,
                                         uint64_t *applied, double *waited_s) {
    *first = s->lane_first;
    *end = s->lane_end;
    *applied = s->sharding.applied;
    *waited_s = s->sharding.waited_s;
}
static inline int shoal_scn_shard_owns(const shoal_scn_sim *s, size_t lane) {
    return lane >= s->lane_first && lane < s->lane_end;
}
static inline unsigned shoal_scn_shard_index(const shoal_scn_sim *s) { return s->sharding.k; }

/* The state hash of the run (summary.json's state_hash): shoal_fleet_hash of the fleet's state
 * chained with every column state.csv logs that is not a fleet state column (altitude, the
 * setpoints sent, thrust, state, result), XXH64. */
uint64_t shoal_scn_state_hash(const shoal_scn_sim *s);
/* Flush both logs: SHOAL_ERR_IO naming the log if a write to it failed (now or earlier). */
shoal_status shoal_scn_logs_flush(shoal_scn_sim *s, shoal_error *err);

/* bytes.c: a checkpoint's bytes in memory, appended to (put) or read in order (get) with every
 * read bounded by len; a failed allocation or a read past the end sets failed (and both then
 * return 0). */
typedef struct shoal_scn_bytes {
    unsigned char *p;
    size_t len, cap, off;
    int failed;
} shoal_scn_bytes;
int shoal_scn_bytes_put(shoal_scn_bytes *b, const void *p, size_t n);
int shoal_scn_bytes_get(shoal_scn_bytes *b, void *p, size_t n);

/* checkpoint.c */
shoal_status shoal_scn_checkpoint_write(shoal_scn_sim *s, shoal_error *err);
/* Read the header (scenario path, overrides) of DIR/checkpoint.bin. */
shoal_status shoal_scn_checkpoint_peek(const char *dir, char *scenario, size_t n,
                                       uint64_t *source_hash, double *duration_s,
                                       uint64_t *max_vehicles, shoal_error *err);
/* Restore the state of a freshly built sim from DIR/checkpoint.bin. */
shoal_status shoal_scn_checkpoint_read(shoal_scn_sim *s, shoal_error *err);
/* Replay reconfiguration event i on its lane (reconfigure.c; used by resume too). */
shoal_status shoal_scn_apply_event(shoal_scn_sim *s, size_t i, double t, int log,
                                   shoal_error *err);

#endif
