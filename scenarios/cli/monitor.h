/* monitor.h — `shoal monitor`'s vehicle table (cmd_monitor.c fills it from the DDS subscription)
 * and the operator's terminal view of it (monitor_tui.c). Internal to the CLI. */
#ifndef SHOAL_CLI_MONITOR_H
#define SHOAL_CLI_MONITOR_H

#include <stdint.h>
#include <stdio.h>

#include "../../fleet/dds/shoal_dds.h"
#include "../shoal_scenario.h"
#include "monitor_web.h"

#define SHOAL_MON_EVENTS 64      /* recent events kept (the plain print shows the first 8) */
#define SHOAL_MON_MAX_FLEETS 256 /* fleets tabled; states of further ones are counted, not tabled */
#define SHOAL_MON_HINT_FLEETS 16 /* fleets with a direct id -> entry map (at most 4 MB each) */
#define SHOAL_MON_HINT_IDS (1u << 20)

typedef struct {
    shoal_dds_state s;
    uint32_t fleet; /* index into monitor.fleets */
    uint64_t samples;
    double t_recv; /* wall time of its last state, s (monotonic) */
} mon_entry;

typedef struct {
    char name[SHOAL_DDS_FLEET_MAX];
    uint32_t fleet_size; /* largest fleet_size seen in its states */
    size_t n;            /* its vehicles seen */
    double t_last;       /* wall time of its last state, s (0 = none yet) */
} mon_fleet;

typedef struct {
    // clang-format off
    mon_entry *e;          /* one per vehicle seen; entries never move between polls except
    // clang-format on
                              in the plain print's sort (the terminal view keeps an index) */
    size_t n, cap;
    uint32_t *slot;        /* open-addressing (fleet, id) -> index + 1 (0 = empty), size nslot */
    size_t nslot;
    mon_fleet fleets[SHOAL_MON_MAX_FLEETS];
    size_t nfleets;
    size_t last_fleet;     /* the fleet of the last state: states come in runs of one fleet */
    uint64_t untabled;     /* states of fleets past SHOAL_MON_MAX_FLEETS */
    uint64_t samples;      /* state samples received */
    uint64_t held;         /* of them, received while the terminal view was paused (not tabled) */
    uint64_t events;
    shoal_dds_event recent[SHOAL_MON_EVENTS]; /* newest first */
    FILE *csv;
    int oom;
    int hold;              /* paused: states are counted (and logged) but the table keeps still */
    double now;            /* wall time of the poll being read, s */
    double period_s;       /* a vehicle's publishing period, smoothed (0 = unknown yet) */
    /* (fleet, id) -> entry index + 1 for the first fleets and ids below SHOAL_MON_HINT_IDS: a
     * hint tried before the hash, checked against the entry (so sorting the entries only costs
     * a miss), read in id order as a batch's states come: sequential where the hash's slots are
     * scattered (the slot probe was 80 % of on_state at 10^5 vehicles). */
    uint32_t *hint[SHOAL_MON_HINT_FLEETS];
    size_t nhint[SHOAL_MON_HINT_FLEETS];
    int nav_seen;          /* some state carried a navigation estimate (the views then show the
                              navigation error) */
    shoal_web *web;        /* --web: the browser map, fed alongside the table */
    const shoal_scn_def *scn; /* --scenario: names */
} monitor;

/* The mission status's name ("idle", "running", ..., "loitering"). */
const char *shoal_mon_mission_str(uint8_t k);
/* The status while the mission runs, then its outcome (shoal run's result names). */
const char *shoal_mon_outcome_str(const shoal_dds_state *s);
/* "ok", or the health bits' names. */
const char *shoal_mon_health_str(uint32_t h, char *buf, size_t n);
/* Vehicle `id` of fleet `fleet` by the scenario's name ("group" or "group.k") when the scenario
 * names that fleet (its name is the fleet's, or there is one fleet), else "id N". */
void shoal_mon_vehicle_name(const monitor *m, uint32_t fleet, uint32_t id, char *buf, size_t n);
/* Seconds without a state after which a vehicle is STALE: 3 publishing periods, a period
 * counting at least 0.1 s (3 s while the period is not known yet). */
double shoal_mon_stale_s(const monitor *m);

/* The operator's terminal view: a screen redrawn in place, keys from a raw terminal. */
typedef struct shoal_mon_tui shoal_mon_tui;
typedef struct {
    uint32_t domain;
    size_t nids;           /* --ids given: a fleet's full set is nids vehicles */
    double rate;           /* states/s over the last refresh */
} shoal_mon_tui_info;

/* Set up the view on stdout; keys are read from stdin when it is a terminal (raw mode, restored
 * by shoal_mon_tui_close). NULL when out of memory. */
shoal_mon_tui *shoal_mon_tui_open(void);
/* Read the keys waiting (never blocks). 1 when the operator asked to quit. */
int shoal_mon_tui_keys(shoal_mon_tui *t, monitor *m);
/* The screen needs a redraw now (a key changed it, or the terminal was resized). */
int shoal_mon_tui_dirty(shoal_mon_tui *t);
/* Draw the screen: only the rows on it are built. 0, or -1 when out of memory. */
int shoal_mon_tui_draw(shoal_mon_tui *t, monitor *m, const shoal_mon_tui_info *info);
/* A job-control signal the caller took (it keeps SIGTSTP and SIGCONT blocked in every thread and
 * polls them): SIGTSTP restores the terminal (keys, screen, cursor), stops the process and, once
 * continued, takes the terminal again; SIGCONT (a stop that was not Ctrl-Z's) takes the terminal
 * again. Either way the next shoal_mon_tui_dirty says to redraw. */
void shoal_mon_tui_signal(shoal_mon_tui *t, int sig);
/* Restore the terminal and free; NULL is a no-op. */
void shoal_mon_tui_close(shoal_mon_tui *t);

#endif
