/* shoal_dds.h — the face of fleet/dds/: fleet state, commands and events over Eclipse Cyclone DDS.
 *
 * Network safety. Cyclone's built-in default picks the external interface and multicasts off the
 * machine. shoal never opens a participant on it: every domain is created explicitly with
 * dds_create_domain() and the configuration chosen by shoal_dds_config_select():
 *   1. a --dds-config FILE the user names, else
 *   2. the user's CYCLONEDDS_URI, when set and not empty, else
 *   3. the embedded loopback configuration (shoal_dds_config_default(): interface `lo` only,
 *      AllowMulticast false, unicast discovery to 127.0.0.1, up to 32 participants per domain
 *      per machine, 4 MB receive buffer).
 * Cyclone itself reads CYCLONEDDS_URI only when a participant creates its domain implicitly,
 * which shoal never lets happen.
 *
 * Trust. Any process that can reach the domain can read every state and send any command: the
 * domain is the trust boundary. So a command reader accepts commands only while its context runs
 * on the embedded loopback configuration (the machine's own processes), unless its definition
 * says accept_any_config (`shoal run --accept-commands`); otherwise every command for its fleet
 * is refused, counted and reported (SHOAL_DDS_REJECT_NOT_ACCEPTED).
 *
 * Fleets. Every state, batch, command and event carries its fleet's name (the publishing run:
 * shoal_dds_fleet_check says what a name may be), and the keys include it, so two runs on one
 * domain, which both number their vehicles from 0, stay apart: a subscriber can keep to one
 * fleet, a command names its fleet and a command reader ignores the others'. Publishers and
 * command readers also put "shoal.fleet=NAME" in their endpoint's USER_DATA, so a peer can list
 * the fleets on a domain from discovery alone (shoal_dds_sub_fleets, shoal_dds_command_fleets).
 *
 * Topics and types (shoal's own, keyed: outside ROS 2's "rt/" prefix, so no ROS 2 topic can
 * share their names; the keyless ROS 2 topics are shoal_ros2.h's):
 *   "shoal/state"        shoal::msg::dds_::VehicleState_       keyed by (fleet, vehicle id)
 *   "shoal/state_arrays" shoal::msg::dds_::VehicleStateArrays_ keyed by (fleet, source, chunk):
 *                        a chunk of a snapshot as primitive arrays (large fleets)
 *   "shoal/command"      shoal::msg::dds_::VehicleCommand_     keyed by (fleet, vehicle id)
 *   "shoal/event"        shoal::msg::dds_::FleetEvent_
 * QoS:
 *   state, state_arrays writer reliable (default) or best-effort, KEEP_LAST 1 per instance,
 *                       volatile: "the latest state" (or KEEP_ALL, keep_all, for loggers
 *                       that must see every snapshot). Readers: best-effort KEEP_LAST 1 (a
 *                       live view, matches either writer) or reliable KEEP_ALL (a logger).
 *   command             reliable, transient-local, KEEP_LAST 1 per vehicle: a command sent while
 *                       the fleet is still discovering the sender is not lost.
 *   event               reliable, transient-local, KEEP_ALL for live readers; the writer keeps
 *                       the last event_history events for readers that join later.
 *
 * Threads. The stepper fills a buffer lent by shoal_dds_pub_begin() and hands it over with
 * shoal_dds_pub_commit(), a pointer swap under a mutex (or copies one in with
 * shoal_dds_pub_offer()): it never waits on the network. A background thread (pthreads,
 * SCHED_BATCH so waking it never preempts the stepper) takes the pending buffer and writes it; a
 * snapshot committed while the thread is still writing replaces the pending one (counted as
 * replaced). Events go through a bounded queue to the same thread.
 *
 * Conventions (CONTRIBUTING.md §5): SI, radians, NED earth frame, body x forward / y starboard / z
  * down,
 * quaternion (w, x, y, z) body to NED, ν = [u v w p q r].
 */
#ifndef SHOAL_DDS_H
#define SHOAL_DDS_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "shoal_limits.h"
#include "shoal_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SHOAL_DDS_TOPIC_STATE "shoal/state"
#define SHOAL_DDS_TOPIC_STATE_ARRAYS "shoal/state_arrays"
#define SHOAL_DDS_TOPIC_COMMAND "shoal/command"
#define SHOAL_DDS_TOPIC_EVENT "shoal/event"

/* Cyclone's ports are 7400 + 250·domain + 10 + 2·index: ids above ~230 overflow 16 bits. */
#define SHOAL_DDS_DOMAIN_MAX 230u
#define SHOAL_DDS_NAME_MAX 32           /* configuration name with its NUL (IDL string<31>) */
#define SHOAL_DDS_FLEET_MAX 32          /* fleet name with its NUL (IDL string<31>) */
#define SHOAL_DDS_FLEET_DEFAULT "shoal" /* the fleet of a publisher or reader that names none */
#define SHOAL_DDS_TEXT_MAX 128          /* event text with its NUL (IDL string<127>) */
#define SHOAL_DDS_CHUNK_MAX 16384u      /* states per batch sample (IDL sequence bound) */
#define SHOAL_DDS_WAYPOINTS_MAX 64u     /* waypoints a command may carry and be accepted */
#define SHOAL_DDS_WAYPOINTS_WIRE 128u   /* waypoints a command can carry on the wire (IDL bound) */
#define SHOAL_DDS_DEPTH_MAX_M SHOAL_DEPTH_MAX_M     /* accepted depth / altitude / waypoint depth */
#define SHOAL_DDS_SPEED_MAX_M_S SHOAL_SPEED_MAX_M_S /* accepted speed */
#define SHOAL_DDS_NO_VEHICLE 0xFFFFFFFFu

/* ---- the snapshot: one plain state per vehicle, independent of the fleet's layout ---- */

typedef enum shoal_dds_mission {
    SHOAL_DDS_MISSION_IDLE = 0,
    SHOAL_DDS_MISSION_RUNNING = 1,
    SHOAL_DDS_MISSION_COMPLETE = 2,
    SHOAL_DDS_MISSION_ABORTED = 3,
    SHOAL_DDS_MISSION_FAILED = 4,
    SHOAL_DDS_MISSION_LOITERING = 5 /* past a commanded route's end, circling its last waypoint */
} shoal_dds_mission;

/* Health bit flags (0 = healthy). A flagged vehicle is frozen by the stepper (CONTRIBUTING.md §7).
 * */
enum {
    SHOAL_DDS_HEALTH_NONFINITE = 1u << 0,
    SHOAL_DDS_HEALTH_ENVELOPE = 1u << 1,
    SHOAL_DDS_HEALTH_COLLIDED = 1u << 2
};

typedef struct shoal_dds_state {
    uint32_t id;
    uint32_t fleet_size;             /* vehicles the publisher holds; filled by the publisher */
    double time_s;                   /* simulated time, s */
    double pos_m[3];                 /* NED position, m */
    double quat[4];                  /* (w, x, y, z) body to NED */
    double euler_rad[3];             /* φ θ ψ, rad */
    double nu[6];                    /* u v w m/s, p q r rad/s, body frame */
    double fin_rad[2];               /* δr, δs, rad */
    double prop_rps;                 /* propeller rate, rev/s */
    double altitude_m;               /* above the seabed, m; < 0 unknown */
    uint8_t mission;                 /* shoal_dds_mission */
    uint8_t result;                  /* the mission's outcome: shoal run's result code (shoal.idl,
                                  mission_result; 0 running) */
    uint32_t health;                 /* SHOAL_DDS_HEALTH_* bits */
    char config[SHOAL_DDS_NAME_MAX]; /* configuration name, NUL-terminated */
    char fleet[SHOAL_DDS_FLEET_MAX]; /* the fleet, NUL-terminated: a publisher writes its own
                                        (shoal_dds_pub_def.fleet) whatever is here */
                                     // clang-format off
    double est_m[2];           /* the vehicle's navigation estimate, north and east (NED), m;
    // clang-format on
                                  NaN when it navigates on the truth */
    // clang-format off
    double nav_sigma_m;        /* the estimate's 1-σ horizontal error sqrt(P_xx + P_yy), m; NaN
    // clang-format on
                                  with the estimate */
    /* NULL, or SHOAL_DDS_REPLICA_N numbers a shard's replica of the vehicle needs beyond the
     * fields above (shoal.idl replica_state): its navigation record (shoal_fleet_get_nav_record,
     * 30) and the current along its body x (m/s), by reference so that a state without them
     * costs a pointer. A publisher reads them when its thread writes the snapshot: they must
     * stay as they are until shoal_dds_pub_flush returns. From a subscriber they point into the
     * received sample: valid during the callback only (copy them). */
    const double *replica;
} shoal_dds_state;
#define SHOAL_DDS_REPLICA_N 31u /* numbers in a state's replica record (IDL bound of replica_state) */

/* The published state of lane i of a fleet, from its view v (shoal_fleet_get_view, between
 * steps): id i, the view's time, position, quaternion and its Euler angles, ν, fins, propeller,
 * the configuration's name (cut at 31 characters), the lane's navigation estimate and its 1-σ
 * (NaN for a lane on the truth), the mission status from its guidance (active: running, reached:
 * complete, else failed), health from its status (frozen: non-finite, out of envelope or
 * collided), altitude unknown (-1). fleet_size and fleet are the publisher's to fill. A caller
 * that knows more (a scenario's mission, outcome, altitude) overwrites those fields. Pure; the
 * one adapter from the fleet's layout to the published state (scenarios/dds_out.c and the
 * benches use it). */
struct shoal_fleet;
struct shoal_fleet_view;
void shoal_dds_state_from_fleet(const struct shoal_fleet *f, const struct shoal_fleet_view *v,
                                size_t i, shoal_dds_state *out);

/* 0 if name can be a fleet's: 1..31 characters, letters, digits, '_' and '-' (what a scenario's
 * name may hold, and nothing DDS partitions or a table would read as special). Otherwise
 * SHOAL_ERR_RANGE with a message naming `what` (e.g. "--fleet") and the name. */
shoal_status shoal_dds_fleet_check(const char *name, const char *what, shoal_error *err);

/* ---- events ---- */

typedef enum shoal_dds_event_kind {
    SHOAL_DDS_EVENT_COLLISION = 0,
    SHOAL_DDS_EVENT_DIVERGED = 1,
    SHOAL_DDS_EVENT_WAYPOINT_REACHED = 2,
    SHOAL_DDS_EVENT_RECONFIGURED = 3,
    SHOAL_DDS_EVENT_COMMAND_REJECTED = 4, /* refused by the reader's check; code = shoal_dds_reject */
    SHOAL_DDS_EVENT_COMMAND_APPLIED = 5,  /* the fleet applied it */
    SHOAL_DDS_EVENT_COMMAND_IGNORED = 6,  /* valid, but nothing to apply it to (text says why) */
    SHOAL_DDS_EVENT_WAYPOINT_MISSED = 7,  /* passed outside its acceptance radius; code = number */
    SHOAL_DDS_EVENT_MISSION_END = 8       /* the mission ended; code = shoal run's result code */
} shoal_dds_event_kind;

typedef struct shoal_dds_event {
    char fleet[SHOAL_DDS_FLEET_MAX]; /* the publisher's fleet (filled by the publisher) */
    uint32_t source;           /* publisher id (filled by the publisher) */
    uint64_t seq;              /* event counter of that publisher, from 1 (filled by it) */
    double time_s;             /* simulated time, s */
    shoal_dds_event_kind kind;
    uint32_t id;               /* vehicle concerned */
    uint32_t other_id;         /* other vehicle, or SHOAL_DDS_NO_VEHICLE */
    int32_t code;              /* waypoint number, or shoal_dds_reject */
    double value;              /* offending value of a rejected command, or 0 */
    uint32_t command_seq;      /* the command's seq for the COMMAND_* kinds, else 0 */
    char text[SHOAL_DDS_TEXT_MAX];
} shoal_dds_event;

const char *shoal_dds_event_kind_str(shoal_dds_event_kind k);

/* ---- commands ---- */

enum {
    SHOAL_DDS_CMD_SPEED = 1u << 0,
    SHOAL_DDS_CMD_DEPTH = 1u << 1,     /* exclusive with SHOAL_DDS_CMD_ALTITUDE */
    SHOAL_DDS_CMD_ALTITUDE = 1u << 2,
    SHOAL_DDS_CMD_HEADING = 1u << 3,
    SHOAL_DDS_CMD_WAYPOINTS = 1u << 4,
    SHOAL_DDS_CMD_ABORT = 1u << 5,     /* alone: leave the mission and surface */
    SHOAL_DDS_CMD_RESUME = 1u << 6,    /* alone: back to the mission the commands replaced */
    SHOAL_DDS_CMD_ALL = 0x7Fu
};

typedef struct shoal_dds_command {
    char fleet[SHOAL_DDS_FLEET_MAX]; /* the fleet the command is for (the sender must name it) */
    uint32_t id;
    uint32_t seq;
    uint32_t fields;           /* SHOAL_DDS_CMD_* bits: what to apply */
    double speed_m_s;
    double depth_m;
    double altitude_m;
    double heading_rad;        /* wrapped to (-π, π] by the check */
    size_t nwaypoints;
    double waypoints_m[SHOAL_DDS_WAYPOINTS_WIRE][3]; /* NED, m */
    int abort;
} shoal_dds_command;

/* Why a command was refused. Codes are stable: they travel in FleetEvent.code. */
typedef enum shoal_dds_reject {
    SHOAL_DDS_REJECT_NONE = 0,
    SHOAL_DDS_REJECT_UNKNOWN_ID = 1,
    SHOAL_DDS_REJECT_NONFINITE = 2,     /* NaN or ±inf in any number, set or not */
    SHOAL_DDS_REJECT_DEPTH = 3,         /* depth outside [0, 1000] m */
    SHOAL_DDS_REJECT_ALTITUDE = 4,      /* altitude outside [0, 1000] m */
    SHOAL_DDS_REJECT_SPEED = 5,         /* speed outside [0, 5] m/s */
    SHOAL_DDS_REJECT_WAYPOINT_COUNT = 6,/* more than SHOAL_DDS_WAYPOINTS_MAX (none = clear the list) */
    SHOAL_DDS_REJECT_WAYPOINT = 7,      /* a waypoint's depth outside [0, 1000] m, or its north
                                           or east beyond 1e7 m */
    SHOAL_DDS_REJECT_FIELDS = 8,        /* no field, unknown bits, depth and altitude together, or
                                           abort / resume with anything else */
    SHOAL_DDS_REJECT_NOT_ACCEPTED = 9,  /* the reader takes no commands: its domain runs on a user
                                           configuration and accept_any_config is off */
    SHOAL_DDS_REJECT_COUNT = 10
} shoal_dds_reject;

const char *shoal_dds_reject_str(shoal_dds_reject r);

/* Check every field of c but its fleet (the reader's business). ids (sorted ascending, nids of
 * them) are the vehicles the fleet has;
 * ids == NULL skips that check (a sender checking before it sends). On acceptance c's heading is
 * wrapped to (-π, π]. why (may be NULL) gets one line naming the field and the value. Pure. */
shoal_dds_reject shoal_dds_command_check(shoal_dds_command *c, const uint32_t *ids, size_t nids,
                                         double *bad_value, char *why, size_t whysize);

/* ---- configuration ---- */

typedef enum shoal_dds_config_source {
    SHOAL_DDS_CONFIG_EMBEDDED = 0, /* the loopback default shipped in shoal */
    SHOAL_DDS_CONFIG_FILE = 1,     /* --dds-config FILE */
    SHOAL_DDS_CONFIG_ENV = 2       /* the user's CYCLONEDDS_URI */
} shoal_dds_config_source;

/* The embedded loopback configuration (XML). Static storage. */
const char *shoal_dds_config_default(void);

/* What can be told about a --dds-config FILE before Cyclone reads it: a regular file (not a
 * folder, FIFO or device), readable, at most SHOAL_DDS_CONFIG_MAX_BYTES, not blank (Cyclone
 * would take an empty file for its own default: the external interface, multicast), and its
 * first character after spaces is '<' (XML). SHOAL_ERR_IO or SHOAL_ERR_INVALID with the file
 * named. The XML itself is Cyclone's to judge, when the domain is created. */
#define SHOAL_DDS_CONFIG_MAX_BYTES (1u << 20)
shoal_status shoal_dds_config_check(const char *config_file, shoal_error *err);

/* The configuration string shoal hands to dds_create_domain(). config_file: --dds-config FILE or
 // clang-format off
 * NULL; env_uri: the caller's getenv("CYCLONEDDS_URI") (NULL or "" = unset; passed in so the
 // clang-format on
 * choice is testable without touching the environment). Writes the string into buf; src (may be
 * NULL) says which source was used. config_file must pass shoal_dds_config_check; SHOAL_ERR_RANGE
 * if buf is too small. Opens no participant. */
shoal_status shoal_dds_config_select(const char *config_file, const char *env_uri, char *buf,
                                     size_t bufsize, shoal_dds_config_source *src,
                                     shoal_error *err);

/* ---- context: one domain, one participant, the four topics ---- */

typedef struct shoal_dds_ctx shoal_dds_ctx;

typedef struct shoal_dds_ctx_def {
    uint32_t domain_id;        /* 0 .. SHOAL_DDS_DOMAIN_MAX; default 0 */
    const char *config_file;   /* --dds-config FILE, or NULL */
    const char *env_uri;       /* the caller's CYCLONEDDS_URI, or NULL to ignore it */
    const char *partition;     /* DDS partition for every endpoint, or NULL for the default */
} shoal_dds_ctx_def;

void shoal_dds_ctx_def_default(shoal_dds_ctx_def *def);

/* Create the domain with the selected configuration, a participant and the topics. Fails with
 * SHOAL_ERR_INVALID if this process already has that domain (its configuration could not be
 * vouched for); share one context between the endpoints of a process instead. A config_file
 * Cyclone refuses fails with SHOAL_ERR_INVALID naming the file (Cyclone prints why on stderr). */
shoal_status shoal_dds_ctx_create(const shoal_dds_ctx_def *def, shoal_dds_ctx **out,
                                  shoal_error *err);
void shoal_dds_ctx_destroy(shoal_dds_ctx *ctx); /* endpoints made from ctx must be gone first */
shoal_dds_config_source shoal_dds_ctx_config_source(const shoal_dds_ctx *ctx);
uint32_t shoal_dds_ctx_domain(const shoal_dds_ctx *ctx);

/* ---- publisher: states and events, from a background thread ---- */

typedef enum shoal_dds_mode {
    SHOAL_DDS_MODE_KEYED = 0,  /* one VehicleState sample per vehicle (small fleets) */
    SHOAL_DDS_MODE_BATCH = 1   /* VehicleStateArrays samples of `chunk` states (large fleets) */
} shoal_dds_mode;

typedef struct shoal_dds_pub_def {
    double rate_hz;            /* snapshots per second of simulated time; 0 = every offer. 10 */
    shoal_dds_mode mode;       /* KEYED */
    size_t chunk;              /* states per batch sample, 1 .. SHOAL_DDS_CHUNK_MAX. 4096 */
    size_t capacity;           /* most vehicles in one snapshot (three buffers of it, sized
                                  once: ~820 B per vehicle). 1024 */
    int reliable;              /* state writers reliable (1) or best-effort (0). 1 */
    int keep_all;              /* state writers KEEP_ALL instead of KEEP_LAST 1 per instance:
                                  every snapshot reaches reliable readers (loggers); a slow
                                  reader then throttles the publisher thread, never the
                                  stepper (it only sees snapshots replaced). 0 */
    double block_s;            /* a reliable KEEP_ALL state write blocks at most this long
                                  while a reader catches up, then fails (counted in
                                  write_errors); 0: 1 s. The shards block for their timeout:
                                  a shard far ahead waits for the slow one instead of losing a
                                  state it needs. 0 */
    int only_when_read;        /* 1: shoal_dds_pub_due says no while no state reader is
                                  matched. The state writers are volatile, so a reader that
                                  joins later gets nothing older than its match anyway: with
                                  nobody listening the stepper skips the build and the thread
                                  the write. 0 */
    uint32_t source;           /* publisher (shard) id, in batch keys and events. 0 */
    const char *fleet;         /* the fleet in every state, batch and event, and in the state
                                  writer's USER_DATA (shoal_dds_fleet_check). SHOAL_DDS_FLEET_DEFAULT */
    size_t event_queue;        /* events buffered for the thread; more are dropped. 1024 */
    size_t event_history;      /* events kept for late-joining readers. 1024 */
} shoal_dds_pub_def;

void shoal_dds_pub_def_default(shoal_dds_pub_def *def);

typedef struct shoal_dds_pub_stats {
    uint64_t offered;          /* snapshots handed in */
    uint64_t published;        /* snapshots the thread wrote */
    uint64_t replaced;         /* snapshots replaced by a newer one before the thread took them */
    uint64_t samples;          /* DDS samples written (states or batches) */
    uint64_t write_errors;     /* dds_write failures */
    uint64_t events;           /* events written */
    uint64_t events_dropped;   /* events refused because the queue was full, or failed to write */
    double write_cpu_s;        /* CPU time of the publisher thread converting and writing, s
                                  (Cyclone's own threads not included) */
} shoal_dds_pub_stats;

typedef struct shoal_dds_pub shoal_dds_pub;

/* The writer thread runs SCHED_BATCH (Linux): waking it never preempts the stepper. */
shoal_status shoal_dds_pub_create(shoal_dds_ctx *ctx, const shoal_dds_pub_def *def,
                                  shoal_dds_pub **out, shoal_error *err);
/* Writes what is pending and queued (bounded: at most ~2 s), stops the thread, frees. */
void shoal_dds_pub_destroy(shoal_dds_pub *pub);

/* 1 if a snapshot at time_s is due at rate_hz (the stepper can skip building one otherwise);
 * with only_when_read, 0 while no state reader is matched. */
int shoal_dds_pub_due(const shoal_dds_pub *pub, double time_s);
/* Zero-copy hand-over: begin() lends the caller a buffer for n states (n <= capacity), which it
 * fills (every field of states 0..n-1: the buffer holds an older snapshot) and commit()s as the
 * snapshot at time_s. Commit publishes the first n' <= n states by swapping pointers under the
 * mutex (O(1), no copy) and wakes the thread; a pending snapshot not yet taken is replaced and
 * counted, as with offer. Three buffers of `capacity` states rotate (fill / pending / working),
 * so the caller never waits for the thread. fleet_size is set to n' in every published state.
 * The buffer is the caller's until commit (or destroy); one begin at a time, from one thread.
 * begin: NULL and SHOAL_ERR_RANGE if n > capacity, SHOAL_ERR_USAGE if a begin is still open.
 * commit: SHOAL_ERR_USAGE without an open begin, SHOAL_ERR_RANGE if n' > n (the begin stays
 * open). Refused calls change nothing. */
shoal_dds_state *shoal_dds_pub_begin(shoal_dds_pub *pub, size_t n, shoal_error *err);
shoal_status shoal_dds_pub_commit(shoal_dds_pub *pub, size_t n, double time_s, shoal_error *err);
/* Copy n states (n <= capacity) as the snapshot at time_s and wake the thread: begin, one memcpy
 * (outside the mutex), commit. Never waits on the network. fleet_size is set to n in every
 * published state. SHOAL_ERR_RANGE if n > capacity, SHOAL_ERR_USAGE while a begin is open. */
shoal_status shoal_dds_pub_offer(shoal_dds_pub *pub, const shoal_dds_state *states, size_t n,
                                 double time_s, shoal_error *err);
/* Queue an event (source and seq are filled in). SHOAL_ERR_NOMEM if the queue is full (the event
 * is dropped and counted). */
shoal_status shoal_dds_pub_event(shoal_dds_pub *pub, const shoal_dds_event *ev, shoal_error *err);
/* Wait until the pending snapshot and queued events are written, at most timeout_s.
 * SHOAL_ERR_IO on timeout. For tests and shutdown, not the step loop. */
shoal_status shoal_dds_pub_flush(shoal_dds_pub *pub, double timeout_s, shoal_error *err);
void shoal_dds_pub_stats_get(shoal_dds_pub *pub, shoal_dds_pub_stats *out);
/* Readers currently matched on the state (or batch) writer. */
int shoal_dds_pub_matched(shoal_dds_pub *pub);
/* Wait, at most timeout_s, until every matched reliable state reader has acknowledged every
 * state written (a reader that goes away is no longer waited for). SHOAL_ERR_IO on timeout. For
 * the end of a run whose readers must get its last states (the shards). */
shoal_status shoal_dds_pub_wait_acks(shoal_dds_pub *pub, double timeout_s, shoal_error *err);

/* ---- subscriber: what a monitor reads ---- */

typedef struct shoal_dds_sub_def {
    const uint32_t *ids;       /* only these vehicles (copied), or NULL for all */
    size_t nids;
    const char *fleet;         /* only this fleet's states and events (copied), or NULL for all */
    // clang-format off
    int reliable;              /* reliable KEEP_ALL (a logger; needs a reliable publisher) or
    // clang-format on
                                  best-effort KEEP_LAST 1 (a live view). 0 */
    int events;                /* also read events (transient-local: recent ones arrive too). 1 */
} shoal_dds_sub_def;

void shoal_dds_sub_def_default(shoal_dds_sub_def *def);

typedef struct shoal_dds_sub shoal_dds_sub;
typedef void (*shoal_dds_state_fn)(void *user, const shoal_dds_state *s);
typedef void (*shoal_dds_event_fn)(void *user, const shoal_dds_event *e);

shoal_status shoal_dds_sub_create(shoal_dds_ctx *ctx, const shoal_dds_sub_def *def,
                                  shoal_dds_sub **out, shoal_error *err);
void shoal_dds_sub_destroy(shoal_dds_sub *sub);
/* Wait up to timeout_s for data, then take what is there: each state (keyed or from a batch,
 * filtered by ids) goes to on_state, each event to on_event (either may be NULL). Counts in
 * nstates/nevents (may be NULL). At most max_samples DDS samples per call per topic. */
shoal_status shoal_dds_sub_poll(shoal_dds_sub *sub, double timeout_s, shoal_dds_state_fn on_state,
                                shoal_dds_event_fn on_event, void *user, size_t *nstates,
                                size_t *nevents, shoal_error *err);
/* One chunk of a batch snapshot as it arrived, read in place: valid only inside the callback
 * that is given it. n states; each per-vehicle quantity is component-major (component c of
 * state k at [c * n + k]), in the units of shoal_dds_state. Every length and configuration
 * index has been checked (a malformed chunk is refused, never delivered). */
typedef struct shoal_dds_chunk {
    const char *fleet;         /* the publisher's fleet, NUL-terminated */
    uint32_t fleet_size;       /* vehicles the publisher holds */
    double time_s;             /* simulated time of every state in it, s */
    size_t n;
    const uint32_t *id;        /* (n) */
    const double *pos_m;       /* (3 × n) NED, m */
    const double *quat;        /* (4 × n) w x y z, body to NED */
    const double *euler_rad;   /* (3 × n) φ θ ψ, rad */
    const double *nu;          /* (6 × n) u v w m/s, p q r rad/s, body */
    const double *fin_rad;     /* (2 × n) δr δs, rad */
    const double *prop_rps;    /* (n) rev/s */
    const double *altitude_m;  /* (n) m; < 0 unknown */
    const double *est_m;       /* (2 × n) navigation estimate north, east, m; NaN on the truth */
    const double *nav_sigma_m; /* (n) its 1-σ, m */
    const uint8_t *mission;    /* (n) shoal_dds_mission */
    const uint8_t *result;     /* (n) shoal run's result code */
    const uint32_t *health;    /* (n) SHOAL_DDS_HEALTH_* bits */
    // clang-format off
    const char (*configs)[SHOAL_DDS_NAME_MAX]; /* the chunk's distinct configuration names (a
    // clang-format on
                                  peer's: copy with shoal_dds_chunk_config) */
    const uint16_t *config_index; /* (n) each state's, into configs */
    // clang-format off
    const double *replica;     /* (SHOAL_DDS_REPLICA_N × n, state-major: state k's record at
    // clang-format on
                                  [SHOAL_DDS_REPLICA_N * k]) the shard replica records, or NULL */
    // clang-format off
    const uint8_t *keep;       /* (n) 1 for a state the subscriber's ids keep, 0 for one they
    // clang-format on
                                  drop; NULL: every state is kept */
} shoal_dds_chunk;
typedef void (*shoal_dds_chunk_fn)(void *user, const shoal_dds_chunk *c);

/* State k (< c->n) of chunk c as a shoal_dds_state, fleet included. */
void shoal_dds_chunk_state(const shoal_dds_chunk *c, size_t k, shoal_dds_state *s);
/* State k's configuration name into out[SHOAL_DDS_NAME_MAX], NUL-terminated whatever the peer
 * sent. */
static inline void shoal_dds_chunk_config(const shoal_dds_chunk *c, size_t k,
                                          char out[SHOAL_DDS_NAME_MAX]) {
    memcpy(out, c->configs[c->config_index[k]], SHOAL_DDS_NAME_MAX);
    out[SHOAL_DDS_NAME_MAX - 1] = '\0';
}
/* shoal_dds_sub_poll, with the batch chunks given whole to on_chunk (states counted in nstates
 * as the chunk's kept ones) instead of state by state to on_state; keyed states still go to
 * on_state. With on_chunk NULL it is shoal_dds_sub_poll. The reader that unpacks straight into
 * its own table (shoal monitor) needs no intermediate state per vehicle. */
shoal_status shoal_dds_sub_poll_chunks(shoal_dds_sub *sub, double timeout_s,
                                       shoal_dds_state_fn on_state, shoal_dds_chunk_fn on_chunk,
                                       shoal_dds_event_fn on_event, void *user, size_t *nstates,
                                       size_t *nevents, shoal_error *err);
/* Batch chunks refused so far because their arrays' lengths disagree or a configuration index
 * points past the chunk's names (a peer's malformed sample: none of its states is delivered). */
uint64_t shoal_dds_sub_refused(const shoal_dds_sub *sub);
/* Writers currently matched (state + batch). */
int shoal_dds_sub_matched(shoal_dds_sub *sub);
/* The distinct fleets of the state (and batch) writers currently matched, from their USER_DATA
 * (writers without one are not counted), in no particular order: at most max names into names
 * (further ones are not listed), their number in *n. */
shoal_status shoal_dds_sub_fleets(shoal_dds_sub *sub, char (*names)[SHOAL_DDS_FLEET_MAX],
                                  size_t max, size_t *n, shoal_error *err);

/* ---- command reader (the fleet side) and sender (shoal command) ---- */

typedef struct shoal_dds_cmdr_def {
    const uint32_t *ids;       /* the fleet's vehicle ids (copied, any order) */
    size_t nids;
    size_t history;            /* commands a peer can queue before the reader refuses more. 1024 */
    // clang-format off
    const char *fleet;         /* the fleet whose commands are taken (shoal_dds_fleet_check);
    // clang-format on
                                  commands for any other are ignored. SHOAL_DDS_FLEET_DEFAULT */
    int accept_any_config;     /* 0: accept commands only while the context runs on the embedded
                                  loopback configuration, refuse them (NOT_ACCEPTED) on a user's
                                  (--dds-config, CYCLONEDDS_URI); 1: on any. 0 */
} shoal_dds_cmdr_def;

void shoal_dds_cmdr_def_default(shoal_dds_cmdr_def *def);

typedef struct shoal_dds_cmdr_stats {
    uint64_t accepted;
    uint64_t rejected;
    uint64_t other_fleet;      /* commands for another fleet, ignored (no event) */
    uint64_t by_reason[SHOAL_DDS_REJECT_COUNT];
} shoal_dds_cmdr_stats;

typedef struct shoal_dds_cmdr shoal_dds_cmdr;

/* events (may be NULL): where rejections are reported as COMMAND_REJECTED events. */
shoal_status shoal_dds_cmdr_create(shoal_dds_ctx *ctx, const shoal_dds_cmdr_def *def,
                                   shoal_dds_pub *events, shoal_dds_cmdr **out, shoal_error *err);
void shoal_dds_cmdr_destroy(shoal_dds_cmdr *cmdr);
/* Take the commands that arrived, without waiting: valid ones for this fleet into out (at most
 * max, the rest stay for the next call), rejected ones counted and reported (time_s stamps their
 * events), other fleets' counted and dropped. */
shoal_status shoal_dds_cmdr_take(shoal_dds_cmdr *cmdr, shoal_dds_command *out, size_t max,
                                 size_t *nout, double time_s, shoal_error *err);
void shoal_dds_cmdr_stats_get(const shoal_dds_cmdr *cmdr, shoal_dds_cmdr_stats *out);

/* Publish one command as is (no check: the receiver checks) once a command reader of c->fleet
 * is matched (by its USER_DATA), waiting at most timeout_s for the match and then for the
 * acknowledgement. SHOAL_ERR_RANGE if c->fleet is not a fleet name, SHOAL_ERR_IO if no reader of
 * that fleet matched or acknowledged in time. */
shoal_status shoal_dds_command_send(shoal_dds_ctx *ctx, const shoal_dds_command *c,
                                    double timeout_s, shoal_error *err);
/* The fleets reading commands on the domain: waits at most timeout_s for a first command reader
 * to match, then settle_s more for the others to be discovered (readers of a domain appear
 * within some hundred ms of each other on loopback), and lists the distinct fleets of the
 * matched readers' USER_DATA as shoal_dds_sub_fleets does. *n = 0 after the timeout. */
shoal_status shoal_dds_command_fleets(shoal_dds_ctx *ctx, double timeout_s, double settle_s,
                                      char (*names)[SHOAL_DDS_FLEET_MAX], size_t max, size_t *n,
                                      shoal_error *err);
/* Whether another participant on the domain already reads commands as `fleet` (a second run
 * under the same name would take its commands and merge with it in every monitor): watches
 * discovery for settle_s, then *in_use = 1 if a matched command reader of another participant
 * has that fleet in its USER_DATA. Readers not yet discovered by then are missed. */
shoal_status shoal_dds_fleet_in_use(shoal_dds_ctx *ctx, const char *fleet, double settle_s,
                                    int *in_use, shoal_error *err);

/* The fleet's answer to one command (a FleetEvent about its id carrying its seq). */
typedef struct shoal_dds_answer {
    shoal_dds_event_kind kind; /* COMMAND_APPLIED, COMMAND_IGNORED or COMMAND_REJECTED */
    int32_t code;              /* COMMAND_REJECTED: the shoal_dds_reject reason */
    uint32_t source;           /* the publisher (shard) that answered */
    char text[SHOAL_DDS_TEXT_MAX]; /* the fleet's reason, one line */
} shoal_dds_answer;

/* Send c as shoal_dds_command_send does, then wait (all within timeout_s) for the fleet's
 * answer: *out filled and SHOAL_OK when one arrived, whichever it says (applied, ignored,
 * rejected); SHOAL_ERR_IO when no fleet was matched, the command was not acknowledged, or no
 * answer came. An unknown-id rejection (from a shard that does not own the id) stands only if no
 * other answer arrives in time. Answers come from the scenario layer (scenarios/dds_out.c) and
 * the reader's check; a bare command reader answers only what it rejects. */
shoal_status shoal_dds_command_request(shoal_dds_ctx *ctx, const shoal_dds_command *c,
                                       double timeout_s, shoal_dds_answer *out,
                                       shoal_error *err);
/* The answer a fleet publishes for a valid command it applied (applied = 1) or had nothing to
 * apply to (0, why: the reason), as a COMMAND_APPLIED / COMMAND_IGNORED event on events. */
shoal_status shoal_dds_command_answer(shoal_dds_pub *events, const shoal_dds_command *c,
                                      int applied, const char *why, double time_s,
                                      shoal_error *err);

#ifdef __cplusplus
}
#endif
#endif
