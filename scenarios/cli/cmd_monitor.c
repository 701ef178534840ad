/* cmd_monitor.c — `shoal monitor`: watch a running fleet over DDS.
 *
 *   shoal monitor [--once [--fleets N]] [--csv FILE] [--ids LIST] [--fleet NAME] [--domain N]
 *                 [--timeout S] [--reliable] [--rows N] [--partition NAME] [--dds-config FILE]
 *                 [--scenario FILE] [--web [ADDR:]PORT] [--stats]
 *
 * On a terminal, the operator's view of monitor_tui.c (counts, STALE rows, sort, filter, pages,
 * keys) until q, Ctrl-C or --timeout; otherwise a plain table every 2 s (id, configuration,
 * position, depth, altitude, speed, heading, mission status, health; fleet totals and message
 * rate). One section per fleet: two runs on one domain number their vehicles alike, so a
 * vehicle is (fleet, id). --scenario FILE names the vehicles as the run's summary.json does.
 * --fleet keeps to one fleet. --once waits for the first full set of every fleet on the domain
 * (every id of --ids, or as many vehicles as the fleet's publisher says it holds; the fleets are
 * those whose states arrived and those whose state writers discovery shows) or --timeout
 * (default 10 s), prints one table and exits: 0 with a full set, 1 without. Fleets are
 * discovered one by one, so it keeps watching ONCE_SETTLE_S after the first full set for fleets
 * not yet seen; --fleets N instead waits for N fleets' full sets and prints at once.
 * --csv logs every state sample received, at full precision, with its fleet.
 *
 * The domain is created with shoal's loopback configuration unless CYCLONEDDS_URI is set or
 * --dds-config names a file (fleet/dds/shoal_dds.h).
 *
 * --web [ADDR:]PORT also serves a live map of the fleet at http://ADDR:PORT/ (monitor_web.c;
 * 127.0.0.1 unless ADDR says otherwise; PORT 0 picks a free one, printed at start), fed from the
 * same subscription; --scenario FILE gives it the vehicles' names, the missions and the seabed.
 * --stats prints at the end the states received, their rate, CPU time (the process's, and its
 * main thread's: the take, the table and the drawing, without DDS's receive threads) and drawing
 * time (what bench/monitor_bench reads).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../../fleet/dds/shoal_dds.h"
#include "../../fleet/shoal_csv.h"
#include "shoal_doc.h"
#include "../shoal_scenario.h"
#include "monitor.h"
#include "shoal_cli.h"
#include "shoal_math.h"

#define MAX_IDS 1000000u
#define RECENT_EVENTS 8 /* events in the plain print */
#define MAX_FLEETS SHOAL_MON_MAX_FLEETS
#define ONCE_SETTLE_S 0.5 /* --once: loopback discovery of a domain's writers, well within this */

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static size_t hash_u32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* A vehicle's slot hash: its fleet's index and its id. */
static size_t hash_key(uint32_t fleet, uint32_t id) { return hash_u32(id ^ hash_u32(fleet + 1)); }

/* The index of fleet `name`, added if new and insert; -1 if absent or the table is full. */
static long mon_fleet_find(monitor *m, const char *name, int insert) {
    if (m->last_fleet < m->nfleets && !strcmp(m->fleets[m->last_fleet].name, name))
        return (long)m->last_fleet;
    for (size_t k = 0; k < m->nfleets; k++)
        if (!strcmp(m->fleets[k].name, name)) return (long)(m->last_fleet = k);
    if (!insert || m->nfleets == MAX_FLEETS) return -1;
    mon_fleet *f = &m->fleets[m->nfleets];
    memset(f, 0, sizeof *f);
    snprintf(f->name, sizeof f->name, "%s", name);
    return (long)(m->last_fleet = m->nfleets++);
}

static int mon_grow(monitor *m) {
    size_t cap = m->cap ? 2 * m->cap : 256;
    mon_entry *e = realloc(m->e, cap * sizeof *e);
    if (!e) return -1;
    m->e = e;
    m->cap = cap;
    size_t nslot = 2 * cap;
    uint32_t *slot = calloc(nslot, sizeof *slot);
    if (!slot) return -1;
    free(m->slot);
    m->slot = slot;
    m->nslot = nslot;
    for (size_t i = 0; i < m->n; i++) {
        size_t h = hash_key(m->e[i].fleet, m->e[i].s.id) & (nslot - 1);
        while (slot[h]) h = (h + 1) & (nslot - 1);
        slot[h] = (uint32_t)(i + 1);
    }
    return 0;
}

/* Remember entry i as (fleet, id)'s in the direct map, growing it (a failed growth only costs
 * the hint). */
static void mon_hint_set(monitor *m, uint32_t fleet, uint32_t id, size_t i) {
    if (fleet >= SHOAL_MON_HINT_FLEETS || id >= SHOAL_MON_HINT_IDS) return;
    if (id >= m->nhint[fleet]) {
        size_t n = m->nhint[fleet] ? m->nhint[fleet] : 1024;
        while (n <= id) n *= 2;
        if (n > SHOAL_MON_HINT_IDS) n = SHOAL_MON_HINT_IDS;
        uint32_t *h = realloc(m->hint[fleet], n * sizeof *h);
        if (!h) return;
        memset(h + m->nhint[fleet], 0, (n - m->nhint[fleet]) * sizeof *h);
        m->hint[fleet] = h;
        m->nhint[fleet] = n;
    }
    m->hint[fleet][id] = (uint32_t)(i + 1);
}

static mon_entry *mon_find(monitor *m, uint32_t fleet, uint32_t id, int insert) {
    if (fleet < SHOAL_MON_HINT_FLEETS && id < m->nhint[fleet] && m->hint[fleet][id]) {
        const size_t i = m->hint[fleet][id] - 1;
        if (i < m->n && m->e[i].s.id == id && m->e[i].fleet == fleet) return &m->e[i];
    }
    if (m->nslot) {
        size_t h = hash_key(fleet, id) & (m->nslot - 1);
        while (m->slot[h]) {
            mon_entry *e = &m->e[m->slot[h] - 1];
            if (e->s.id == id && e->fleet == fleet) {
                mon_hint_set(m, fleet, id, m->slot[h] - 1u);
                return e;
            }
            h = (h + 1) & (m->nslot - 1);
        }
    }
    if (!insert) return NULL;
    if (m->n == m->cap && mon_grow(m) != 0) return NULL;
    size_t h = hash_key(fleet, id) & (m->nslot - 1);
    while (m->slot[h]) h = (h + 1) & (m->nslot - 1);
    m->slot[h] = (uint32_t)(m->n + 1);
    mon_hint_set(m, fleet, id, m->n);
    mon_entry *e = &m->e[m->n++];
    memset(e, 0, sizeof *e);
    e->s.id = id;
    memcpy(e->s.fleet, m->fleets[fleet].name, sizeof e->s.fleet); /* the entry's for good */
    e->fleet = fleet;
    m->fleets[fleet].n++;
    return e;
}

/* The columns of the log (fleet/shoal_csv.h, the convention of every log), in csv_row's order. */
static const shoal_csv_col mon_cols[] =
    {SHOAL_CSV_T,      SHOAL_CSV_ID,         SHOAL_CSV_CONFIGURATION,
     SHOAL_CSV_X,      SHOAL_CSV_Y,          SHOAL_CSV_Z,
     SHOAL_CSV_QW,     SHOAL_CSV_QX,         SHOAL_CSV_QY,
     SHOAL_CSV_QZ,     SHOAL_CSV_PHI,        SHOAL_CSV_THETA,
     SHOAL_CSV_PSI,    SHOAL_CSV_U,          SHOAL_CSV_V,
     SHOAL_CSV_W,      SHOAL_CSV_P,          SHOAL_CSV_Q,
     SHOAL_CSV_R,      SHOAL_CSV_DELTA_R,    SHOAL_CSV_DELTA_S,
     SHOAL_CSV_N,      SHOAL_CSV_ALTITUDE,   SHOAL_CSV_MISSION,
     SHOAL_CSV_HEALTH, SHOAL_CSV_FLEET_SIZE, SHOAL_CSV_RESULT,
     SHOAL_CSV_FLEET};

static void csv_header(FILE *f) {
    shoal_csv_put_header(f, mon_cols, sizeof mon_cols / sizeof mon_cols[0]);
}

/* A peer's string in quotes with quotes doubled, so commas in it cannot shift columns. */
static void csv_quoted(FILE *f, const char *t) {
    fputc('"', f);
    for (const char *c = t; *c; c++) {
        if (*c == '"') fputc('"', f);
        fputc(*c == '\n' || *c == '\r' ? ' ' : *c, f);
    }
    fputc('"', f);
}

static void csv_row(FILE *f, const shoal_dds_state *s) {
    fprintf(f, "%.17g,%u,", s->time_s, s->id);
    csv_quoted(f, s->config);
    /* angles in degrees, rates in deg/s, the propeller in rpm (shoal_csv.h) */
    const double deg = SHOAL_RAD_TO_DEG;
    const double *v[] = {s->pos_m, s->quat, s->euler_rad, s->nu, s->fin_rad};
    const int w[] = {3, 4, 3, 6, 2};
    for (int k = 0; k < 5; k++)
        for (int i = 0; i < w[k]; i++)
            fprintf(f, ",%.17g",
                    (k == 2 || k == 4 || (k == 3 && i >= 3)) ? v[k][i] * deg : v[k][i]);
    fprintf(f, ",%.17g,%.17g,%u,%u,%u,%u,", s->prop_rps * 60.0, s->altitude_m, (unsigned)s->mission,
            s->health, s->fleet_size, (unsigned)s->result);
    csv_quoted(f, s->fleet);
    fputc('\n', f);
}

static void on_state(void *user, const shoal_dds_state *s) {
    monitor *m = user;
    m->samples++;
    if (m->csv) csv_row(m->csv, s);
    const long fi = mon_fleet_find(m, s->fleet, 1);
    if (fi < 0) {
        m->untabled++;
        return;
    }
    mon_fleet *F = &m->fleets[fi];
    F->t_last = m->now;
    if (m->hold) { /* paused: the table keeps still */
        m->held++;
        return;
    }
    if (s->fleet_size > F->fleet_size) F->fleet_size = s->fleet_size;
    mon_entry *e = mon_find(m, (uint32_t)fi, s->id, 1);
    if (!e) {
        m->oom = 1;
        return;
    }
    if (e->samples > 0 && m->now > e->t_recv && s->time_s > e->s.time_s) {
        const double dt = m->now - e->t_recv; /* this vehicle's publishing period, smoothed */
        m->period_s = m->period_s > 0 ? 0.95 * m->period_s + 0.05 * dt : dt;
    }
    e->s = *s;
    e->s.replica = NULL; /* it points into the received sample: not kept */
    if (!isnan(s->est_m[0])) m->nav_seen = 1;
    e->samples++;
    e->t_recv = m->now;
}

/* A batch chunk straight into the table: each kept state's fields from the chunk's arrays into
 * its entry (found through the direct id map, in the chunk's id order), with no state in
 * between; the fleet is looked up once per chunk. What on_state does per state, the same. */
static void on_chunk(void *user, const shoal_dds_chunk *c) {
    monitor *m = user;
    const size_t n = c->n;
    if (m->csv) { /* the log's rows are whole states */
        shoal_dds_state s;
        for (size_t k = 0; k < n; k++) {
            if (c->keep && !c->keep[k]) continue;
            shoal_dds_chunk_state(c, k, &s);
            on_state(m, &s);
        }
        return;
    }
    size_t kept = n;
    if (c->keep) {
        kept = 0;
        for (size_t k = 0; k < n; k++) kept += c->keep[k];
    }
    m->samples += kept;
    char name[SHOAL_DDS_FLEET_MAX];
    memcpy(name, c->fleet, sizeof name); /* a peer's: cut at the bound */
    name[sizeof name - 1] = '\0';
    const long fi = mon_fleet_find(m, name, 1);
    if (fi < 0) {
        m->untabled += kept;
        return;
    }
    mon_fleet *F = &m->fleets[fi];
    F->t_last = m->now;
    if (m->hold) { /* paused: the table keeps still */
        m->held += kept;
        return;
    }
    if (c->fleet_size > F->fleet_size) F->fleet_size = c->fleet_size;
    const double *restrict p = c->pos_m, *restrict q = c->quat, *restrict eu = c->euler_rad,
                           *restrict nu = c->nu, *restrict fin = c->fin_rad,
                           *restrict est = c->est_m;
    for (size_t k = 0; k < n; k++) {
        if (c->keep && !c->keep[k]) continue;
        mon_entry *e = mon_find(m, (uint32_t)fi, c->id[k], 1);
        if (!e) {
            m->oom = 1;
            return;
        }
        shoal_dds_state *s = &e->s;
        if (e->samples > 0 && m->now > e->t_recv && c->time_s > s->time_s) {
            const double dt = m->now - e->t_recv; /* this vehicle's publishing period, smoothed */
            m->period_s = m->period_s > 0 ? 0.95 * m->period_s + 0.05 * dt : dt;
        }
        s->fleet_size = c->fleet_size;
        s->time_s = c->time_s;
        for (size_t j = 0; j < 3; j++) s->pos_m[j] = p[j * n + k];
        for (size_t j = 0; j < 4; j++) s->quat[j] = q[j * n + k];
        for (size_t j = 0; j < 3; j++) s->euler_rad[j] = eu[j * n + k];
        for (size_t j = 0; j < 6; j++) s->nu[j] = nu[j * n + k];
        s->fin_rad[0] = fin[k];
        s->fin_rad[1] = fin[n + k];
        s->prop_rps = c->prop_rps[k];
        s->altitude_m = c->altitude_m[k];
        s->est_m[0] = est[k];
        s->est_m[1] = est[n + k];
        s->nav_sigma_m = c->nav_sigma_m[k];
        s->mission = c->mission[k];
        s->result = c->result[k];
        s->health = c->health[k];
        shoal_dds_chunk_config(c, k, s->config);
        if (!isnan(s->est_m[0])) m->nav_seen = 1;
        e->samples++;
        e->t_recv = m->now;
    }
}

static void on_event(void *user, const shoal_dds_event *ev) {
    monitor *m = user;
    memmove(&m->recent[1], &m->recent[0], (SHOAL_MON_EVENTS - 1) * sizeof m->recent[0]);
    m->recent[0] = *ev;
    m->events++;
    if (m->web) {
        char name[SHOAL_SCN_NAME_MAX + 16] = "";
        if (m->scn && ev->id < m->scn->nvehicles &&
            (!strcmp(ev->fleet, m->scn->name) || m->nfleets <= 1))
            shoal_scn_vehicle_name(m->scn, ev->id, name, sizeof name);
        shoal_web_event(m->web, ev, name);
    }
}

/* By fleet name, then id: each fleet's vehicles together, in id order. */
static int cmp_entry(const void *a, const void *b) {
    const mon_entry *p = a, *q = b;
    if (p->fleet != q->fleet) { /* one fleet, one name: compared only across fleets */
        int c = strcmp(p->s.fleet, q->s.fleet);
        if (c) return c;
    }
    return (p->s.id > q->s.id) - (p->s.id < q->s.id);
}

/* The vehicles fleet k should have: every --ids id, else its publisher's fleet_size. */
static size_t fleet_expected(const monitor *m, size_t k, size_t nids) {
    return nids ? nids : m->fleets[k].fleet_size;
}

/* Every fleet known has its full set (and there is one). */
static int all_full(const monitor *m, size_t nids) {
    if (m->nfleets == 0) return 0;
    for (size_t k = 0; k < m->nfleets; k++) {
        const size_t want = fleet_expected(m, k, nids);
        if (m->fleets[k].n == 0 || m->fleets[k].n < want) return 0;
    }
    return 1;
}

static void print_table(monitor *m, FILE *f, uint32_t domain, size_t nids, double rate,
                        size_t rows) {
    /* Sorting moves entries: rebuild the index after. */
    qsort(m->e, m->n, sizeof *m->e, cmp_entry);
    memset(m->slot, 0, m->nslot * sizeof *m->slot);
    for (size_t i = 0; i < m->n; i++) {
        size_t h = hash_key(m->e[i].fleet, m->e[i].s.id) & (m->nslot - 1);
        while (m->slot[h]) h = (h + 1) & (m->nslot - 1);
        m->slot[h] = (uint32_t)(i + 1);
    }
    /* The fleets in name order (the entries' order), those with no vehicle yet among them. */
    size_t order[MAX_FLEETS], expected = 0;
    for (size_t k = 0; k < m->nfleets; k++) {
        size_t j = k;
        while (j > 0 && strcmp(m->fleets[order[j - 1]].name, m->fleets[k].name) > 0) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = k;
        expected += fleet_expected(m, k, nids);
    }
    fprintf(f, "shoal monitor  domain %u  fleets %zu  vehicles %zu", domain, m->nfleets, m->n);
    if (expected) fprintf(f, "/%zu", expected);
    fprintf(f, "  samples %llu  rate %.1f states/s  events %llu\n", (unsigned long long)m->samples,
            rate, (unsigned long long)m->events);
    if (m->untabled)
        fprintf(f, "  %llu states of fleets past the first %d not tabled\n",
                (unsigned long long)m->untabled, MAX_FLEETS);
    if (m->scn) fprintf(f, "%-16s ", "vehicle"); /* --scenario: the vehicles' names */
    fprintf(f, "%8s  %-20s %10s %10s %8s %7s %7s %7s  %-12s  %s\n", "id", "configuration",
            "north m", "east m", "depth m", "alt m", "sog m/s", "hdg deg", "mission", "health");
    size_t shown = rows && rows < m->n ? rows : m->n, i = 0;
    for (size_t o = 0; o < m->nfleets; o++) {
        const size_t k = order[o];
        if (i >= shown && m->fleets[k].n) continue; /* past --rows: only the count below */
        fprintf(f, "fleet %s  vehicles %zu", m->fleets[k].name[0] ? m->fleets[k].name : "(unnamed)",
                m->fleets[k].n);
        if (fleet_expected(m, k, nids)) fprintf(f, "/%zu", fleet_expected(m, k, nids));
        fputc('\n', f);
        for (; i < shown && m->e[i].fleet == k; i++) {
            const shoal_dds_state *s = &m->e[i].s;
            /* |ν₁|: speed over ground (VehicleState carries ν, not the current, so the speed
         * through the water, which the speed loops hold, is not known here). */
            double speed = sqrt(s->nu[0] * s->nu[0] + s->nu[1] * s->nu[1] + s->nu[2] * s->nu[2]);
            double hdg = fmod(s->euler_rad[2] * 180.0 / SHOAL_PI, 360.0);
            if (hdg < 0) hdg += 360.0;
            char alt[16], hb[48];
            if (s->altitude_m >= 0)
                snprintf(alt, sizeof alt, "%7.2f", s->altitude_m);
            else
                snprintf(alt, sizeof alt, "%7s", "-");
            if (m->scn) {
                char name[SHOAL_SCN_NAME_MAX + 16];
                shoal_mon_vehicle_name(m, m->e[i].fleet, s->id, name, sizeof name);
                fprintf(f, "%-16s ", name);
            }
            fprintf(f, "%8u  %-20.20s %10.2f %10.2f %8.2f %s %7.2f %7.1f  %-12s  %s\n", s->id,
                    s->config, s->pos_m[0], s->pos_m[1], s->pos_m[2], alt, speed, hdg,
                    shoal_mon_outcome_str(s), shoal_mon_health_str(s->health, hb, sizeof hb));
        }
        while (i < m->n && m->e[i].fleet == k) i++; /* this fleet's rows past --rows */
    }
    if (shown < m->n) fprintf(f, "  ... %zu more (--rows)\n", m->n - shown);
    size_t nev = m->events < RECENT_EVENTS ? (size_t)m->events : RECENT_EVENTS;
    if (nev) fprintf(f, "recent events (newest first):\n");
    for (size_t i = 0; i < nev; i++) {
        const shoal_dds_event *e = &m->recent[i];
        fprintf(f, "  t=%.2f s  %-12s fleet %s id %u", e->time_s, shoal_dds_event_kind_str(e->kind),
                e->fleet[0] ? e->fleet : "(unnamed)", e->id);
        const long fi = mon_fleet_find(m, e->fleet, 0);
        char name[SHOAL_SCN_NAME_MAX + 16];
        if (m->scn && fi >= 0) {
            shoal_mon_vehicle_name(m, (uint32_t)fi, e->id, name, sizeof name);
            fprintf(f, " (%s)", name);
        }
        if (e->other_id != SHOAL_DDS_NO_VEHICLE) fprintf(f, " other %u", e->other_id);
        if (e->other_id != SHOAL_DDS_NO_VEHICLE && m->scn && fi >= 0) {
            shoal_mon_vehicle_name(m, (uint32_t)fi, e->other_id, name, sizeof name);
            fprintf(f, " (%s)", name);
        }
        fprintf(f, "  code %d  %s\n", (int)e->code, e->text);
    }
    fflush(f);
}

static int parse_u32(const char *s, uint32_t max, uint32_t *out) {
    double v;
    if (shoal_parse_double(s, &v) != 0 || v < 0 || v > max || v != floor(v)) return -1;
    *out = (uint32_t)v;
    return 0;
}

/* "1,2,5-9" into a newly allocated array. */
static int parse_ids(const char *s, uint32_t **out, size_t *n) {
    size_t cap = 16, k = 0;
    uint32_t *ids = malloc(cap * sizeof *ids);
    char *copy = strdup(s);
    if (!ids || !copy) goto fail;
    char *save = NULL;
    for (char *tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        uint32_t lo, hi;
        char *dash = strchr(tok, '-');
        if (dash) {
            *dash = '\0';
            if (parse_u32(tok, UINT32_MAX - 1, &lo) || parse_u32(dash + 1, UINT32_MAX - 1, &hi) ||
                hi < lo)
                goto fail;
        } else {
            if (parse_u32(tok, UINT32_MAX - 1, &lo)) goto fail;
            hi = lo;
        }
        for (uint64_t id = lo; id <= hi; id++) {
            if (k == MAX_IDS) goto fail;
            if (k == cap) {
                uint32_t *g = realloc(ids, 2 * cap * sizeof *ids);
                if (!g) goto fail;
                ids = g;
                cap *= 2;
            }
            ids[k++] = (uint32_t)id;
        }
    }
    if (k == 0) goto fail;
    free(copy);
    *out = ids;
    *n = k;
    return 0;
fail:
    free(copy);
    free(ids);
    return -1;
}

static void monitor_usage(FILE *f) {
    fprintf(f,
            "usage: shoal monitor [--once [--fleets N]] [--csv FILE] [--ids LIST] [--fleet NAME]\n"
            "                     [--domain N] [--timeout S] [--reliable] [--rows N]\n"
            "                     [--partition NAME] [--dds-config FILE] [--scenario FILE]\n"
            "                     [--web [ADDR:]PORT] [--stats]\n"
            "  --once         print one table after the first full set of every fleet (and %g s\n"
            "                 more for fleets still being discovered), or --timeout, and exit:\n"
            "                 0 with a full set, 1 without\n"
            "  --fleets N     --once: wait for the full sets of N fleets, then print at once\n"
            "  --csv FILE     log every state sample received\n"
            "  --ids LIST     only these vehicles, e.g. 1,2,10-19 (a full set is all of them)\n"
            "  --fleet NAME   only this fleet (shoal run's --fleet, else its scenario's name)\n"
            "  --domain N     DDS domain id, 0..%u (default 0)\n"
            "  --timeout S    --once: wait at most S seconds (default 10); live: stop after S\n"
            "  --reliable     reliable KEEP_ALL reader (logging; needs a reliable publisher)\n"
            "  --rows N       rows of the plain print (default 40; --once prints all)\n"
            "  --web [ADDR:]PORT  also serve a live map at http://ADDR:PORT/ (ADDR 127.0.0.1\n"
            "                 unless given; PORT 0 = any free port; off loopback, steering\n"
            "                 needs the token printed at start)\n"
            "  --scenario FILE  the run's scenario: the vehicles' names (group.k) and missions;\n"
            "                 with --web also the seabed\n"
            "  --stats        at the end, print the states received, their rate and the CPU\n"
            "                 time spent, to standard error\n"
            "On a terminal: s sort, r reverse, / filter (state=running group=NAME id=10-19\n"
            "health=ok fleet=NAME, or text in the name), PgUp/PgDn page, p pause, q quit.\n"
            "Uses shoal's loopback-only DDS configuration unless CYCLONEDDS_URI or --dds-config is "
            "given.\n",
            ONCE_SETTLE_S, SHOAL_DDS_DOMAIN_MAX);
}

int shoal_cmd_monitor(int argc, char **argv) {
    int once = 0, reliable = 0, stats = 0;
    const char *csv_path = NULL, *ids_arg = NULL, *config_file = NULL, *partition = NULL,
               *fleet = NULL;
    const char *web_arg = NULL, *scn_path = NULL;
    uint32_t domain = 0, rows = 40, want_fleets = 0;
    double timeout = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            monitor_usage(stdout);
            return 0;
        } else if (!strcmp(a, "--once")) {
            once = 1;
        } else if (!strcmp(a, "--reliable")) {
            reliable = 1;
        } else if (!strcmp(a, "--stats")) {
            stats = 1;
        } else if (v && !strcmp(a, "--csv")) {
            csv_path = v, i++;
        } else if (v && !strcmp(a, "--ids")) {
            ids_arg = v, i++;
        } else if (v && !strcmp(a, "--fleet")) {
            shoal_error fe;
            if (shoal_dds_fleet_check(v, "--fleet", &fe)) {
                fprintf(stderr, "shoal monitor: %s\n", fe.msg);
                return 2;
            }
            fleet = v, i++;
        } else if (v && !strcmp(a, "--dds-config")) {
            config_file = v, i++;
        } else if (v && !strcmp(a, "--partition")) {
            partition = v, i++;
        } else if (v && !strcmp(a, "--web")) {
            web_arg = v, i++;
        } else if (v && !strcmp(a, "--scenario")) {
            scn_path = v, i++;
        } else if (v && !strcmp(a, "--domain")) {
            if (parse_u32(v, SHOAL_DDS_DOMAIN_MAX, &domain)) {
                fprintf(stderr,
                        "shoal monitor: --domain must be an integer in [0, %u] (got '%s')\n",
                        SHOAL_DDS_DOMAIN_MAX, v);
                return 2;
            }
            i++;
        } else if (v && !strcmp(a, "--fleets")) {
            if (parse_u32(v, MAX_FLEETS, &want_fleets) || want_fleets < 1) {
                fprintf(stderr,
                        "shoal monitor: --fleets must be an integer in [1, %d] (got '%s')\n",
                        MAX_FLEETS, v);
                return 2;
            }
            i++;
        } else if (v && !strcmp(a, "--rows")) {
            if (parse_u32(v, 1000000, &rows)) {
                fprintf(stderr,
                        "shoal monitor: --rows must be an integer in [0, 1000000] (got '%s')\n", v);
                return 2;
            }
            i++;
        } else if (v && !strcmp(a, "--timeout")) {
            if (shoal_parse_double(v, &timeout) != 0 || timeout < 0 || timeout > 1e7) {
                fprintf(stderr, "shoal monitor: --timeout must be seconds in [0, 1e7] (got '%s')\n",
                        v);
                return 2;
            }
            i++;
        } else {
            fprintf(stderr, "shoal monitor: unknown or incomplete option '%s'\n", a);
            monitor_usage(stderr);
            return 2;
        }
    }
    if (once && timeout < 0) timeout = 10;
    char web_addr[128];
    int web_port = 0;
    if (web_arg && shoal_web_parse_listen(web_arg, web_addr, sizeof web_addr, &web_port)) {
        fprintf(stderr, "shoal monitor: --web takes [ADDR:]PORT, PORT in [0, 65535] (got '%s')\n",
                web_arg);
        return 2;
    }
    if (web_arg && once) {
        fprintf(stderr, "shoal monitor: --web serves a live map; it does not go with --once\n");
        return 2;
    }

    uint32_t *ids = NULL;
    size_t nids = 0;
    if (ids_arg && parse_ids(ids_arg, &ids, &nids) != 0) {
        fprintf(stderr,
                "shoal monitor: --ids must be a list like 1,2,10-19 of at most %u ids (got '%s')\n",
                MAX_IDS, ids_arg);
        return 2;
    }

    /* On a terminal the operator's view (monitor_tui.c); otherwise the plain print. */
    const int tty = isatty(STDOUT_FILENO) && !web_arg && !once;
    /* Ctrl-C and TERM become pending signals polled in the loop (no handler, no global flag);
     * blocked before DDS starts its threads so they inherit the mask. So do the view's Ctrl-Z
     * (SIGTSTP) and SIGCONT, which it answers by giving the terminal back and taking it again
     * (shoal_mon_tui_signal). */
    sigset_t stop_sigs, job_sigs;
    sigemptyset(&stop_sigs);
    sigaddset(&stop_sigs, SIGINT);
    sigaddset(&stop_sigs, SIGTERM);
    sigprocmask(SIG_BLOCK, &stop_sigs, NULL);
    sigemptyset(&job_sigs);
    if (tty) {
        sigaddset(&job_sigs, SIGTSTP);
        sigaddset(&job_sigs, SIGCONT);
        sigprocmask(SIG_BLOCK, &job_sigs, NULL);
    }

    int rc = 1;
    shoal_error err;
    monitor m;
    memset(&m, 0, sizeof m);
    shoal_scn_def *scn = NULL;
    shoal_world *scn_world = NULL;
    const shoal_dds_state **wv = NULL; /* --web: the snapshot's states and ages */
    double *wage = NULL;
    shoal_mon_tui *tui = NULL; /* the terminal view, when stdout is a terminal */
    if (scn_path) {            /* before DDS: a bad file is refused with nothing started */
        scn = calloc(1, sizeof *scn);
        if (!scn || shoal_scn_load(scn_path, scn, &err) != SHOAL_OK) {
            if (scn) shoal_cli_error(&err);
            free(scn);
            free(ids);
            return 1;
        }
        if (web_arg && scn->world && /* the seabed is for the map only */
            shoal_world_create(scn->world, &scn_world, &err) != SHOAL_OK) {
            shoal_cli_error(&err);
            shoal_scn_free(scn);
            free(scn);
            free(ids);
            return 1;
        }
        m.scn = scn;
    }
    if (csv_path) {
        m.csv = fopen(csv_path, "w");
        if (!m.csv) {
            shoal_error_set(&err, SHOAL_ERR_IO, csv_path, 0, 0, "cannot write the CSV log");
            shoal_cli_error(&err);
            goto out_ids;
        }
        csv_header(m.csv);
    }
    errno = 0;
    if (mon_grow(&m) != 0) goto out_csv;

    shoal_dds_ctx_def cdef;
    shoal_dds_ctx_def_default(&cdef);
    cdef.domain_id = domain;
    cdef.config_file = config_file;
    cdef.env_uri = getenv("CYCLONEDDS_URI");
    cdef.partition = partition;
    shoal_dds_ctx *ctx = NULL;
    if (shoal_dds_ctx_create(&cdef, &ctx, &err) != SHOAL_OK) {
        shoal_cli_error(&err);
        goto out_table;
    }
    shoal_dds_sub_def sdef;
    shoal_dds_sub_def_default(&sdef);
    sdef.ids = ids;
    sdef.nids = nids;
    sdef.fleet = fleet;
    sdef.reliable = reliable;
    shoal_dds_sub *sub = NULL;
    if (shoal_dds_sub_create(ctx, &sdef, &sub, &err) != SHOAL_OK) {
        shoal_cli_error(&err);
        goto out_ctx;
    }

    if (web_arg) {
        shoal_web_def wdef = {web_addr, web_port, ctx};
        if (shoal_web_start(&wdef, &m.web, &err) != SHOAL_OK) {
            shoal_cli_error(&err);
            goto out_sub;
        }
        shoal_web_set_scene(m.web,
                            shoal_web_scene_json(scn, scn_world, shoal_web_token(m.web) != NULL));
        printf("shoal monitor: live map at http://%s:%d/ (domain %u)\n",
               strchr(web_addr, ':') ? "[::1]" : web_addr, shoal_web_port(m.web), domain);
        if (shoal_web_token(m.web))
            printf("shoal monitor: not on loopback: steering from the page needs the token %s\n",
                   shoal_web_token(m.web));
        fflush(stdout);
    }
    double last_web = 0;

    if (tty && !(tui = shoal_mon_tui_open())) {
        fprintf(stderr, "shoal monitor: out of memory for the terminal view\n");
        goto out_sub;
    }
    double t0 = now_s(), last_print = t0, refresh = tty ? 0.5 : 2.0, full_since = -1;
    double render_s = 0;
    uint64_t renders = 0;
    uint64_t last_samples = 0;
    const struct timespec zero = {0, 0};
    for (;;) {
        m.now = now_s();
        if (shoal_dds_sub_poll_chunks(sub,
                                      m.web ? 0.02
                                      : tui ? 0.05
                                            : 0.1,
                                      on_state, on_chunk, on_event, &m, NULL, NULL,
                                      &err) != SHOAL_OK) {
            shoal_cli_error(&err);
            goto out_sub;
        }
        if (m.oom) {
            fprintf(stderr, "shoal monitor: out of memory for the vehicle table\n");
            goto out_sub;
        }
        /* The fleets discovery shows (their state writers' USER_DATA), data or not yet. */
        char names[64][SHOAL_DDS_FLEET_MAX];
        size_t nnames = 0;
        if (shoal_dds_sub_fleets(sub, names, 64, &nnames, &err) != SHOAL_OK) {
            shoal_cli_error(&err);
            goto out_sub;
        }
        for (size_t k = 0; k < nnames; k++)
            if (!fleet || !strcmp(names[k], fleet)) (void)mon_fleet_find(&m, names[k], 1);
        /* A write that failed ends the watch (a full disk would otherwise lose rows for good). */
        if ((m.csv && ferror(m.csv)) || ferror(stdout)) {
            fprintf(stderr, "shoal monitor: %s: cannot write: %s\n",
                    m.csv && ferror(m.csv) ? csv_path : "the standard output",
                    strerror(errno ? errno : EIO));
            goto out_sub;
        }
        double t = now_s();
        int full = all_full(&m, nids) && m.nfleets >= want_fleets;
        /* Without --fleets, full once every fleet known has been full for ONCE_SETTLE_S: a
         * fleet discovered meanwhile empties it until its own set is in. */
        if (!full)
            full_since = -1;
        else if (full_since < 0)
            full_since = t;
        const int settled = full && (want_fleets || t - full_since >= ONCE_SETTLE_S);
        int timed_out = timeout >= 0 && t - t0 >= timeout;
        int stop = sigtimedwait(&stop_sigs, NULL, &zero) > 0;
        if (once) {
            if (settled || timed_out || stop) {
                double rate = t > t0 ? (double)m.samples / (t - t0) : 0;
                print_table(&m, stdout, domain, nids, rate, 0);
                if (!full) {
                    size_t expected = 0;
                    for (size_t k = 0; k < m.nfleets; k++) expected += fleet_expected(&m, k, nids);
                    fprintf(stderr,
                            "shoal monitor: %zu of %zu vehicles (%zu fleets) after %.1f s on "
                            "domain %u\n",
                            m.n, expected, m.nfleets, t - t0, domain);
                }
                rc = full ? 0 : 1;
                break;
            }
            continue;
        }
        if (m.web && t - last_web >= 0.1) { /* the map: 10 snapshots a second */
            last_web = t;
            if (m.n > 0) {
                const shoal_dds_state **nv = realloc(wv, m.n * sizeof *nv);
                double *na = realloc(wage, m.n * sizeof *na);
                if (nv) wv = nv;
                if (na) wage = na;
                if (!nv || !na) {
                    fprintf(stderr, "shoal monitor: out of memory for the map\n");
                    goto out_sub;
                }
                double newest = 0;
                for (size_t i = 0; i < m.n; i++) {
                    wv[i] = &m.e[i].s;
                    wage[i] = t - m.e[i].t_recv;
                    if (m.e[i].s.time_s > newest) newest = m.e[i].s.time_s;
                }
                const double stale = 3.0 * (m.period_s > 0.1 ? m.period_s : 0.1);
                shoal_web_snapshot(m.web, wv, wage, m.n, stale, newest);
            }
        }
        if (tui) {
            const int sig = sigtimedwait(&job_sigs, NULL, &zero);
            if (sig > 0) shoal_mon_tui_signal(tui, sig);
        }
        int quit = tui && shoal_mon_tui_keys(tui, &m);
        if (tui && (t - last_print >= refresh || shoal_mon_tui_dirty(tui))) {
            const double a = now_s();
            const double rate = t > last_print
                                    ? (double)(m.samples - last_samples) / (t - last_print)
                                    : 0;
            shoal_mon_tui_info info = {domain, nids, rate};
            if (shoal_mon_tui_draw(tui, &m, &info) != 0) {
                shoal_mon_tui_close(tui);
                tui = NULL;
                fprintf(stderr, "shoal monitor: out of memory for the terminal view\n");
                goto out_sub;
            }
            render_s += now_s() - a;
            renders++;
            if (t - last_print >= refresh) {
                last_print = t;
                last_samples = m.samples;
            }
        } else if (!m.web && !tui && (t - last_print >= refresh || timed_out || stop)) {
            double rate = (double)(m.samples - last_samples) / (t - last_print);
            if (tty) fputs("\033[H\033[J", stdout);
            print_table(&m, stdout, domain, nids, rate, rows);
            if (!tty) fputc('\n', stdout);
            last_print = t;
            last_samples = m.samples;
        }
        if (timed_out || stop || quit) {
            rc = 0;
            break;
        }
    }
    if (stats) {
        /* what the receive path took: this process's CPU over the watch, and the drawing's */
        struct timespec cpu, main_cpu; /* main: the take, the table and the drawing, without
                                          DDS's receive threads */
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &main_cpu);
        const double wall = now_s() - t0;
        fprintf(stderr,
                "shoal monitor: stats: states %llu  wall %.3f s  rate %.0f states/s  "
                "cpu %.3f s  drawing %.3f s in %llu frames  vehicles %zu  main thread %.3f s\n",
                (unsigned long long)m.samples, wall, wall > 0 ? (double)m.samples / wall : 0,
                (double)cpu.tv_sec + 1e-9 * (double)cpu.tv_nsec, render_s,
                (unsigned long long)renders, m.n,
                (double)main_cpu.tv_sec + 1e-9 * (double)main_cpu.tv_nsec);
    }

out_sub:
    shoal_mon_tui_close(tui);
    shoal_web_stop(m.web);
    free(wv);
    free(wage);
    shoal_dds_sub_destroy(sub);
out_ctx:
    shoal_dds_ctx_destroy(ctx);
out_table:
    free(m.slot);
    free(m.e);
    for (size_t k = 0; k < SHOAL_MON_HINT_FLEETS; k++) free(m.hint[k]);
out_csv:
    if (m.csv) {
        const int failed = fflush(m.csv) != 0 || ferror(m.csv);
        if (fclose(m.csv) != 0 || failed) {
            fprintf(stderr, "shoal monitor: %s: cannot write: %s\n", csv_path,
                    strerror(errno ? errno : EIO));
            rc = 1;
        }
    }
out_ids:
    free(ids);
    shoal_world_destroy(scn_world);
    if (scn) shoal_scn_free(scn);
    free(scn);
    return rc;
}
