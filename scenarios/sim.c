/* sim.c — one scenario run: the fleet of fleet/shoal_fleet.h stepping every vehicle, the world
 * sensed every tick, the acoustic channel, the behaviours, scheduled reconfigurations, the
 * measures, the logs and checkpoints (the tick is described in shoal_scenario.h).
 *
 * Time is counted in dt steps (an integer), t = step·dt, so ticks, logs and checkpoints fall on
 * the same steps in a run and in its resumption. The fleet does guidance → control → actuators
 * → RK4 inside shoal_fleet_step; this file only writes its hooks (altitude, current), its
 * setpoints (shoal_fleet_command), and freezes or reconfigures lanes between steps.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <xxhash.h>

#include "../fleet/dds/shoal_dds.h"
#include "scn_internal.h"

static const char *const result_names[] = {
    "running",  "complete",  "timeout",     "arrived",   "late",      "found_target",
    "reported", "not_found", "lost_leader", "collision", "contained", "idle", "aborted",
    "reserve",  "battery"};

const char *shoal_scn_result_name(int r) {
    return (r >= 0 && r <= SCN_RES_LAST) ? result_names[r] : "?";
}

void shoal_scn_run_opts_default(shoal_scn_run_opts *o) {
    memset(o, 0, sizeof *o);
    o->plots = -1;
    o->progress_every_s = 0.5;
    o->dds_domain = -1;
}

static double wall_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A line "Key:  N kB" of /proc/self/status, in bytes; 0 where it cannot be read (not Linux). */
static size_t proc_status_bytes(const char *key) {
    FILE *f = fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    size_t kb = 0, len = strlen(key);
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, key, len) && line[len] == ':') {
            kb = (size_t)strtoull(line + len + 1, NULL, 10);
            break;
        }
    fclose(f);
    return kb * 1024;
}

/* ---------------------------------------------------------------- events log */

/* The first write to a log that fails is kept (errno, which log); nothing more is written to
 * that log, and the run stops at the end of the tick with the file named. */
static void log_failed(shoal_scn_sim *s, const char *name) {
    if (s->log_errno) return;
    s->log_errno = errno ? errno : EIO;
    s->log_failed = name;
}

shoal_status shoal_scn_logs_flush(shoal_scn_sim *s, shoal_error *err) {
    if (!s->log_errno && s->state_log && fflush(s->state_log) != 0) log_failed(s, "state.csv");
    if (!s->log_errno && s->events_log && fflush(s->events_log) != 0) log_failed(s, "events.csv");
    if (!s->log_errno) return SHOAL_OK;
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/%s", s->out_dir, s->log_failed);
    return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s (run stopped)",
                           strerror(s->log_errno));
}

void shoal_scn_event_log(shoal_scn_sim *s, size_t lane, const char *kind, const char *fmt, ...) {
    if (!s->events_log) return;
    char name[SHOAL_SCN_NAME_MAX + 16], detail[600];
    if (lane < s->n)
        shoal_scn_vehicle_name(s->def, lane, name, sizeof name);
    else
        snprintf(name, sizeof name, "-");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(detail, sizeof detail, fmt, ap);
    va_end(ap);
    for (char *p = detail; *p; p++)
        if (*p == '"') *p = '\'';
    if (!s->log_errno) {
        errno = 0;
        if (fprintf(s->events_log, "%.2f,%ld,%s,%s,\"%s\"\n", (double)s->step * s->def->dt_s,
                    lane < s->n ? (long)lane : -1L, name, kind, detail) < 0 ||
            fflush(s->events_log) != 0)
            log_failed(s, "events.csv");
    }
    s->nevents_logged++;
    if (s->dds) shoal_scn_dds_event(s, lane, kind, detail);
}

/* ---------------------------------------------------------------- build */

/* Route of vehicle k of a survey or search group: its block of lanes, boustrophedon, starting
 * with the block end whose lane end is nearest its start. */
static shoal_status plan_lanes(shoal_scn_sim *s, size_t g, const double (*start)[3],
                               shoal_error *err) {
    const shoal_scn_def *d = s->def;
    const shoal_scn_group *G = &d->groups[g];
    const shoal_scn_mission_def *m = &G->mission;
    const size_t first = shoal_scn_group_first(d, g);
    double spacing = m->lane_spacing_m > 0 ? m->lane_spacing_m : m->swath_m * (1.0 - m->overlap);
    enum { CAP = 4096 };
    double(*ends)[4] = malloc(CAP * sizeof *ends);
    double *len = malloc(CAP * sizeof *len);
    size_t *blk = malloc((G->count + 1) * sizeof *blk);
    size_t *order = malloc(G->count * sizeof *order);
    shoal_status st = SHOAL_OK;
    if (!ends || !len || !blk || !order) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto out;
    }
    const size_t nl = shoal_scn_lanes(m->npoly, (const double(*)[2])m->poly_m, m->lane_heading_rad,
                                      spacing, m->swath_m, m->run_in_m, G->count, ends, CAP);
    if (nl < G->count) {
        st = shoal_error_set(err, SHOAL_ERR_RANGE, d->source, m->line, m->column,
                             "group '%s': the polygon gives %zu lanes for %u vehicles (at most %d "
                             "lanes; check polygon_m and swath_m)",
                             G->name, nl, G->count, CAP);
        goto out;
    }
    for (size_t k = 0; k < nl; k++) len[k] = hypot(ends[k][2] - ends[k][0], ends[k][3] - ends[k][1]);
    shoal_scn_split_lanes(nl, len, G->count, blk);
    s->grt[g].nlanes = (uint32_t)nl;
    /* Vehicles in order of their start across the lanes, so blocks and vehicles do not cross. */
    const double ch = cos(m->lane_heading_rad), sh = sin(m->lane_heading_rad);
    for (size_t k = 0; k < G->count; k++) order[k] = k;
    for (size_t a = 1; a < G->count; a++) {
        const size_t o = order[a];
        const double ca = -start[o][0] * sh + start[o][1] * ch;
        size_t b = a;
        while (b > 0 && -start[order[b - 1]][0] * sh + start[order[b - 1]][1] * ch > ca) {
            order[b] = order[b - 1];
            b--;
        }
        order[b] = o;
    }
    const int alt = m->altitude_m > 0;
    for (size_t j = 0; j < G->count; j++) {
        const size_t k = order[j];
        scn_vehicle *V = &s->veh[first + k];
        const size_t b0 = blk[j], b1 = blk[j + 1];
        const size_t nlanes = b1 - b0;
        if (2 * nlanes > SHOAL_CTRL_MAX_WAYPOINTS) {
            st = shoal_error_set(err, SHOAL_ERR_RANGE, d->source, m->line, m->column,
                                 "group '%s': vehicle %zu gets %zu lanes (at most %d: add "
                                 "vehicles or widen the swath)",
                                 G->name, k, nlanes, SHOAL_CTRL_MAX_WAYPOINTS / 2);
            goto out;
        }
        const double *p = start[k];
        /* Nearest of the four candidate starts: block end lane, either end. */
        double best = INFINITY;
        int from_last = 0, reverse = 0;
        for (int e = 0; e < 2; e++) {
            const double *L = ends[e ? b1 - 1 : b0];
            for (int r = 0; r < 2; r++) {
                const double dd = hypot(L[2 * r] - p[0], L[2 * r + 1] - p[1]);
                if (dd < best) {
                    best = dd;
                    from_last = e;
                    reverse = r;
                }
            }
        }
        V->wp_first = (uint32_t)s->nwp;
        for (size_t q = 0; q < nlanes; q++) {
            const size_t li = from_last ? b1 - 1 - q : b0 + q;
            const int rev = (int)((reverse + q) & 1u);
            for (int e = 0; e < 2; e++) {
                scn_wp *w = &s->wp[s->nwp++];
                const int end = rev ? 1 - e : e;
                w->w.x_m = ends[li][2 * end];
                w->w.y_m = ends[li][2 * end + 1];
                w->w.altitude = alt;
                w->w.z_m = alt ? m->altitude_m : V->depth_m;
                w->w.u_m_s = 0.0;
                w->lane = (uint8_t)(e == 1);
            }
        }
        V->wp_count = (uint32_t)(2 * nlanes);
    }
    (void)ch;
out:
    free(ends);
    free(len);
    free(blk);
    free(order);
    return st;
}

/* Coverage cells over the polygon's bounding box: a cell of at most swath/10 (and 2 m), grown
 * if the grid would pass 4 million cells. */
static shoal_status plan_grid(shoal_scn_sim *s, size_t g, shoal_error *err) {
    const shoal_scn_mission_def *m = &s->def->groups[g].mission;
    scn_group_rt *R = &s->grt[g];
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t i = 0; i < m->npoly; i++) {
        x0 = fmin(x0, m->poly_m[i][0]);
        x1 = fmax(x1, m->poly_m[i][0]);
        y0 = fmin(y0, m->poly_m[i][1]);
        y1 = fmax(y1, m->poly_m[i][1]);
    }
    double cell = fmin(2.0, m->swath_m / 10.0);
    const double area = (x1 - x0) * (y1 - y0);
    if (area / (cell * cell) > 4e6) cell = sqrt(area / 4e6);
    R->cell_m = cell;
    R->gx0 = x0;
    R->gy0 = y0;
    R->gnx = (uint32_t)ceil((x1 - x0) / cell);
    R->gny = (uint32_t)ceil((y1 - y0) / cell);
    if (R->gnx < 1) R->gnx = 1;
    if (R->gny < 1) R->gny = 1;
    const size_t nc = (size_t)R->gnx * R->gny;
    s->grid[g] = calloc(nc, 1);
    s->inside[g] = calloc(nc, 1);
    if (!s->grid[g] || !s->inside[g])
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    R->cells_inside = 0;
    for (uint32_t a = 0; a < R->gnx; a++)
        for (uint32_t b = 0; b < R->gny; b++) {
            const double cx = x0 + ((double)a + 0.5) * cell, cy = y0 + ((double)b + 0.5) * cell;
            const int in = shoal_scn_point_in_polygon(m->npoly, (const double(*)[2])m->poly_m, cx, cy);
            double D = 0.0;
            if (s->seabed) shoal_world_seabed_depth(s->world, 1, &cx, &cy, &D);
            s->inside[g][(size_t)a * R->gny + b] =
                (uint8_t)((in ? SCN_CELL_IN : 0) | (isnan(D) ? SCN_CELL_NO_SEABED : 0));
            R->cells_inside += (uint64_t)in;
        }
    return SHOAL_OK;
}

static shoal_status plan(shoal_scn_sim *s, double (*start)[3], shoal_error *err) {
    const shoal_scn_def *d = s->def;
    shoal_status st;
    /* Waypoint pool: routes, and up to 32 lanes' worth per survey vehicle. */
    size_t cap = 0;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        if (G->mission.kind == SHOAL_SCN_WAYPOINTS) cap += (size_t)G->count * G->mission.nwp;
        if (G->mission.kind == SHOAL_SCN_SURVEY || G->mission.kind == SHOAL_SCN_SEARCH)
            cap += (size_t)G->count * SHOAL_CTRL_MAX_WAYPOINTS;
    }
    s->wp = calloc(cap ? cap : 1, sizeof *s->wp);
    s->capwp = cap ? cap : 1;
    if (!s->wp) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const shoal_scn_mission_def *m = &G->mission;
        const size_t first = shoal_scn_group_first(d, g);
        for (size_t k = 0; k < G->count; k++) {
            scn_vehicle *V = &s->veh[first + k];
            V->z_hold_m = start[first + k][2];
            V->depth_m = m->depth_m >= 0 ? m->depth_m : V->z_hold_m;
            if (m->kind == SHOAL_SCN_RENDEZVOUS) V->depth_m += (double)k * m->depth_step_m;
        }
        if (m->kind == SHOAL_SCN_WAYPOINTS) {
            const int alt = m->altitude_m > 0;
            for (size_t k = 0; k < G->count; k++) {
                scn_vehicle *V = &s->veh[first + k];
                V->wp_first = (uint32_t)s->nwp;
                V->wp_count = (uint32_t)m->nwp;
                for (size_t q = 0; q < m->nwp; q++) {
                    scn_wp *w = &s->wp[s->nwp++];
                    w->w.x_m = m->wp_m[q][0];
                    w->w.y_m = m->wp_m[q][1];
                    w->w.altitude = alt;
                    w->w.z_m = !isnan(m->wp_m[q][2]) ? m->wp_m[q][2]
                                                      : (alt ? m->altitude_m : V->depth_m);
                    w->lane = 0;
                }
            }
        }
        if (m->kind == SHOAL_SCN_SURVEY || m->kind == SHOAL_SCN_SEARCH) {
            if ((st = plan_lanes(s, g, (const double(*)[3])(start + first), err))) return st;
            if ((st = plan_grid(s, g, err))) return st;
        }
    }
    return SHOAL_OK;
}

static void sim_destroy(shoal_scn_sim *s);

/* A vehicle cannot start inside solid ground: below the seabed surface of its column (at any
 * depth, not only in the thickness_m of fill) or in an obstacle. (A start above the sea surface
 * is refused by the loader: start depths are in [0, 1000] m.) */
static shoal_status check_starts(const shoal_scn_sim *s, const double (*start)[3],
                                 shoal_error *err) {
    const shoal_scn_def *d = s->def;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const size_t first = shoal_scn_group_first(d, g);
        for (size_t k = 0; k < G->count; k++) {
            const double *p = start[first + k];
            unsigned char solid = 0;
            double D;
            shoal_world_solid(s->world, 1, &p[0], &p[1], &p[2], &solid);
            if (!solid) continue;
            shoal_world_seabed_depth(s->world, 1, &p[0], &p[1], &D);
            char name[SHOAL_SCN_NAME_MAX + 16], sea[64];
            shoal_scn_vehicle_name(d, first + k, name, sizeof name);
            if (isnan(D))
                snprintf(sea, sizeof sea, "there is no seabed there");
            else
                snprintf(sea, sizeof sea, "the seabed there is at %.2f m depth", D);
            return shoal_error_set(err, SHOAL_ERR_RANGE, d->source, G->placement.line,
                                   G->placement.column,
                                   "placement: vehicle '%s' starts at (%.2f, %.2f, %.2f) m %s "
                                   "(%s)",
                                   name, p[0], p[1], p[2],
                                   !isnan(D) && p[2] > D ? "inside the seabed" : "inside an obstacle",
                                   sea);
        }
    }
    return SHOAL_OK;
}

/* The fraction of the segment a → b over no seabed, sampled at the centres of 1 m pieces (at
 * least one); *len gets its length. */
static double leg_off_seabed(const shoal_scn_sim *s, const double a[2], const double b[2],
                             double *len) {
    *len = hypot(b[0] - a[0], b[1] - a[1]);
    const size_t n = *len > 1.0 ? (size_t)ceil(*len) : 1;
    /* Every sample lies in the segment's bounding box (grown by 1 µm, far above the rounding of
     * a + f (b − a)): when the seabed covers all of it, none is off the seabed, in O(1). */
    const double e = 1e-6;
    if (shoal_world_seabed_covers(s->world, fmin(a[0], b[0]) - e, fmin(a[1], b[1]) - e,
                                  fmax(a[0], b[0]) + e, fmax(a[1], b[1]) + e))
        return 0.0;
    size_t off = 0;
    for (size_t j = 0; j < n; j++) {
        const double f = ((double)j + 0.5) / (double)n;
        const double x = a[0] + f * (b[0] - a[0]), y = a[1] + f * (b[1] - a[1]);
        double D;
        shoal_world_seabed_depth(s->world, 1, &x, &y, &D);
        off += isnan(D);
    }
    return (double)off / (double)n;
}

/* Record a warning and hand it to opts.warn. */
static void warn(shoal_scn_sim *s, const shoal_scn_run_opts *o, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void warn(shoal_scn_sim *s, const shoal_scn_run_opts *o, const char *fmt, ...) {
    char buf[SCN_WARNING_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (s->nwarnings < SCN_MAX_WARNINGS) memcpy(s->warnings[s->nwarnings++], buf, sizeof buf);
    if (o->warn) o->warn(o->user, buf);
}

/* Missions that leave the world's seabed: altitude is unknown there (the vehicles hold their
 * depth, coverage does not count). The fraction of a survey's or search's polygon (its coverage
 * cells), a route's length (from each vehicle's start through its waypoints) or a meeting point
 * over no seabed: a warning naming the group and the fraction; refused for a bottom-following
 * mission, which cannot hold an altitude there. */
static shoal_status check_extent(shoal_scn_sim *s, const shoal_scn_run_opts *o,
                                 const double (*start)[3], shoal_error *err) {
    const shoal_scn_def *d = s->def;
    if (!s->seabed) return SHOAL_OK;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const shoal_scn_mission_def *m = &G->mission;
        const size_t first = shoal_scn_group_first(d, g);
        double frac = 0.0;
        const char *what = NULL;
        if (m->kind == SHOAL_SCN_SURVEY || m->kind == SHOAL_SCN_SEARCH) {
            const scn_group_rt *R = &s->grt[g];
            const size_t nc = (size_t)R->gnx * R->gny;
            uint64_t off = 0;
            for (size_t q = 0; q < nc; q++)
                off += (s->inside[g][q] & (SCN_CELL_IN | SCN_CELL_NO_SEABED)) ==
                       (SCN_CELL_IN | SCN_CELL_NO_SEABED);
            frac = R->cells_inside ? (double)off / (double)R->cells_inside : 0.0;
            what = m->kind == SHOAL_SCN_SURVEY ? "survey area" : "search area";
        } else if (m->kind == SHOAL_SCN_WAYPOINTS) {
            double off = 0.0, total = 0.0;
            for (size_t k = 0; k < G->count; k++) {
                const double *p0 = start[first + k];
                double a[2] = {p0[0], p0[1]};
                for (size_t q = 0; q < m->nwp; q++) {
                    const double b[2] = {m->wp_m[q][0] + (m->relative ? p0[0] : 0.0),
                                         m->wp_m[q][1] + (m->relative ? p0[1] : 0.0)};
                    double len;
                    const double f = leg_off_seabed(s, a, b, &len);
                    off += f * len;
                    total += len;
                    a[0] = b[0], a[1] = b[1];
                }
            }
            frac = total > 0 ? off / total : 0.0;
            what = "route";
        } else if (m->kind == SHOAL_SCN_RENDEZVOUS) {
            double D;
            shoal_world_seabed_depth(s->world, 1, &m->point_m[0], &m->point_m[1], &D);
            frac = isnan(D) ? 1.0 : 0.0;
            what = "meeting point";
        }
        if (!(frac > 0.0)) continue;
        if (m->altitude_m > 0)
            return shoal_error_set(err, SHOAL_ERR_RANGE, d->source, m->line, m->column,
                                   "group '%s': %.1f %% of its %s is outside the world's seabed, "
                                   "where a bottom-following mission (altitude_m %g) has no "
                                   "altitude to hold",
                                   G->name, 100.0 * frac, what, m->altitude_m);
        warn(s, o,
             "%s:%d:%d: group '%s': %.1f %% of its %s is outside the world's seabed: the altitude "
             "is unknown there and%s",
             d->source, m->line, m->column, G->name, 100.0 * frac, what,
             m->kind == SHOAL_SCN_SURVEY || m->kind == SHOAL_SCN_SEARCH
                 ? " coverage is not counted there"
                 : " the vehicles hold their depth");
    }
    return SHOAL_OK;
}

/* One fleet entry per group, or per vehicle when the group lists different vehicles. */
static int entry_per_vehicle(const shoal_scn_group *G) { return G->ndefs > 1; }

static shoal_status sim_create(const shoal_scn_def *d, const shoal_scn_run_opts *o,
                               shoal_scn_sim **out, shoal_error *err) {
    *out = NULL;
    shoal_status st = SHOAL_OK;
    shoal_scn_sim *s = calloc(1, sizeof *s);
    double(*start)[3] = NULL;
    shoal_fleet_entry *e = NULL;
    shoal_fleet_def fd;
    shoal_fleet_def_default(&fd);
    if (!s) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    s->def = d;
    s->n = d->nvehicles;
    s->tick_dt = (double)d->tick_steps * d->dt_s;
    s->resumed_at_s = -1.0;
    s->duration_s = o->duration_s > 0 ? o->duration_s : d->duration_s;
    s->max_vehicles = o->max_vehicles;
    const size_t n = s->n;

    /* Arrays. */
    s->veh = calloc(n, sizeof *s->veh);
    s->grt = calloc(d->ngroups, sizeof *s->grt);
    s->rec = calloc(d->nevents ? d->nevents : 1, sizeof *s->rec);
    s->grid = calloc(d->ngroups, sizeof *s->grid);
    s->inside = calloc(d->ngroups, sizeof *s->inside);
    s->alt = malloc(n * sizeof *s->alt);
    s->thrust = calloc(n, sizeof *s->thrust);
    start = malloc(n * sizeof *start);
    e = calloc(1, sizeof *e);
    if (!s->veh || !s->grt || !s->rec || !s->grid || !s->inside || !s->alt || !s->thrust ||
        !start || !e) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory (%zu vehicles)", n);
        goto fail;
    }
    if (d->origin.set && (st = shoal_geo_create(&d->origin, &s->geo, err))) goto fail;

    /* The world first: starts and plans are checked against it. */
    double t0 = wall_now();
    if (d->has_world) {
        if ((st = shoal_world_create(d->world, &s->world, err))) goto fail;
        s->seabed = d->world->seabed != SHOAL_WORLD_SEABED_NONE;
    }
    s->startup.world_s = wall_now() - t0;
    t0 = wall_now();

    /* Start positions and vehicle records, then the plan (routes, lanes, coverage grids). */
    for (size_t g = 0; g < d->ngroups; g++) {
        const size_t first = shoal_scn_group_first(d, g);
        const size_t crowded = shoal_scn_place(&d->groups[g], start + first);
        if (crowded) {
            const shoal_scn_placement *p = &d->groups[g].placement;
            st = shoal_error_set(err, SHOAL_ERR_INVALID, d->source, 0, 0,
                                 "group '%s': random placement cannot keep %u vehicles %g m apart "
                                 "in the %g m x %g m box (%zu found no spot that far from the "
                                 "others in 100 draws); enlarge box_m or lower min_separation_m",
                                 d->groups[g].name, d->groups[g].count, p->min_separation_m,
                                 p->box_m[1] - p->box_m[0], p->box_m[3] - p->box_m[2], crowded);
            goto fail;
        }
        for (size_t k = 0; k < d->groups[g].count; k++) {
            scn_vehicle *V = &s->veh[first + k];
            V->group = (uint32_t)g;
            V->k = (uint32_t)k;
            V->t_end_s = -1.0;
            V->t_arrive_s = -1.0;
            V->t_last_rx_s = -1.0;
            V->alt_min_m = INFINITY;
            for (int c = 0; c < 3; c++) V->contact_m[c] = NAN;
            memcpy(V->last_pos, start[first + k], sizeof V->last_pos);
            V->start_m[0] = start[first + k][0];
            V->start_m[1] = start[first + k][1];
            V->sp[0] = d->groups[g].speed_m_s;
            V->sp[1] = start[first + k][2];
            V->z_ref_m = start[first + k][2];
            V->sp[2] = d->groups[g].heading_rad;
        }
    }
    if (s->world && (st = check_starts(s, (const double(*)[3])start, err))) goto fail;
    if ((st = plan(s, start, err))) goto fail;
    if ((st = check_extent(s, o, (const double(*)[3])start, err))) goto fail;
    s->startup.plan_s = wall_now() - t0;
    t0 = wall_now();

    /* The fleet. */
    shoal_scn_copy(fd.name, sizeof fd.name, d->name);
    shoal_scn_copy(fd.source, sizeof fd.source, d->source);
    fd.dt_s = d->dt_s;
    fd.control_every = d->control_every;
    fd.threads = o->threads ? o->threads : d->threads;
    fd.block = n < 512 ? 8 : 64;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const shoal_scn_mission_def *m = &G->mission;
        const size_t first = shoal_scn_group_first(d, g);
        const int per = entry_per_vehicle(G);
        for (size_t k = 0; k < (per ? G->count : 1); k++) {
            memset(e, 0, sizeof *e);
            e->vehicle = shoal_scn_member(G, k)->def;
            shoal_fleet_entry_default(e);
            e->count = per ? 1 : G->count;
            memcpy(e->start.origin_m, start[first + k], sizeof e->start.origin_m);
            if (!per && G->placement.kind == SHOAL_SCN_PLACE_GRID) {
                memcpy(e->start.origin_m, G->placement.origin_m, sizeof e->start.origin_m);
                e->start.spacing_m[0] = G->placement.spacing_m[1]; /* between columns, east */
                e->start.spacing_m[1] = G->placement.spacing_m[0]; /* between rows, north */
                e->start.columns = G->placement.columns;
            }
            e->start.heading_rad = G->heading_rad;
            e->start.speed_m_s = G->speed_m_s;
            e->control = G->control;
            e->navigation = (shoal_nav_mode)G->navigation;
            e->nav_seed = G->nav_seed;
            memset(&e->mission, 0, sizeof e->mission);
            if (m->kind != SHOAL_SCN_LEGS) {
                /* Behaviours that steer every tick (shoal_fleet_command): an empty schedule
                 * holds the start setpoints until the first command. */
                e->mission.kind = SHOAL_FLEET_SCHEDULE;
                e->mission.schedule.n = 0;            } else {
                /* legs: the fleet's schedule, leg k holding from the sum of the durations
                 * before it. */
                shoal_ctrl_schedule *sc = &e->mission.schedule;
                double t0 = 0.0;
                sc->n = m->nlegs;
                for (size_t q = 0; q < m->nlegs; q++) {
                    sc->t_s[q] = t0;
                    sc->sp[q].u_m_s = m->leg_m[q][1];
                    sc->sp[q].z_m = m->leg_m[q][2] >= 0 ? m->leg_m[q][2] : start[first][2];
                    sc->sp[q].psi_rad = m->leg_m[q][3];
                    t0 += m->leg_m[q][0];
                }
            }
            st = shoal_fleet_def_add(&fd, e, err);
            if (st) goto fail;
        }
    }
    if ((st = shoal_fleet_create(&fd, &s->fleet, err))) {
        char buf[700];
        shoal_error_format(err, buf, sizeof buf);
        shoal_error_set(err, st, d->source, 0, 0, "building the fleet: %s", buf);
        goto fail;
    }
    /* Placements the fleet's rule does not give: moved there before anything ran. */
    for (size_t i = 0; i < n; i++) {
        double x[SHOAL_NSTATE];
        shoal_actuators act;
        shoal_fleet_get_lane(s->fleet, i, x, &act);
        if (x[0] != start[i][0] || x[1] != start[i][1] || x[2] != start[i][2]) {
            x[0] = start[i][0];
            x[1] = start[i][1];
            x[2] = start[i][2];
            shoal_fleet_set_lane(s->fleet, i, x, &act);
        }
    }
    for (size_t i = 0; i < n; i++) s->alt[i] = INFINITY;
    s->startup.fleet_s = wall_now() - t0;
    t0 = wall_now();

    /* The world, attached to the fleet (fleet/fleet_world.c): altitude and body-frame current
     * into the fleet's hooks, hull collisions freezing a lane, the surfaced flag, once per tick
     * (every tick_steps steps, at the end of each chunk of steps). */
    if (s->world) {
        shoal_fleet_world_opts wo;
        shoal_fleet_world_opts_default(&wo);
        wo.every = d->tick_steps;
        wo.range_every = 0;
        wo.current = d->current;
        if ((st = shoal_fleet_world_attach(s->fleet, s->world, &wo, &s->fw, err))) goto fail;
    }

    /* Comms: who listens to whom. */
    if ((st = shoal_scn_comms_create(&d->comms, n, &s->comms, err))) goto fail;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const size_t first = shoal_scn_group_first(d, g);
        if (G->mission.kind == SHOAL_SCN_FOLLOW) {
            const long leader = shoal_scn_find_vehicle(d, G->mission.leader);
            for (size_t k = 0; k < G->count; k++)
                if ((st = shoal_scn_comms_subscribe(s->comms, (uint32_t)(first + k),
                                                    (uint32_t)leader, err)))
                    goto fail;
        }
        if (G->mission.kind == SHOAL_SCN_SEARCH)
            for (size_t k = 0; k < G->count; k++)
                for (size_t j = 0; j < G->count; j++)
                    if (j != k && (st = shoal_scn_comms_subscribe(s->comms, (uint32_t)(first + k),
                                                                  (uint32_t)(first + j), err)))
                        goto fail;
    }

    s->startup.attach_s = wall_now() - t0;

    /* Logs. */
    if (d->output.log_rate_hz > 0) {
        double k = 1.0 / (d->output.log_rate_hz * d->dt_s);
        s->log_every_steps = (uint64_t)floor(k + 0.5);
        if (s->log_every_steps < 1) s->log_every_steps = 1;
    }
    s->log_stride = 1;
    if (d->output.log_vehicles == 0)
        s->log_every_steps = 0;
    else if (n > d->output.log_vehicles)
        s->log_stride = (n + d->output.log_vehicles - 1) / d->output.log_vehicles;
    free(start);
    free(e);
    shoal_fleet_def_free(&fd);
    *out = s;
    return SHOAL_OK;
fail:
    free(start);
    free(e);
    shoal_fleet_def_free(&fd);
    sim_destroy(s);
    return st;
}

static void sim_destroy(shoal_scn_sim *s) {
    if (!s) return;
    shoal_fleet_world_detach(s->fw);
    shoal_fleet_destroy(s->fleet);
    shoal_world_destroy(s->world);
    shoal_geo_destroy(s->geo);
    shoal_scn_comms_destroy(s->comms);
    if (s->grid)
        for (size_t g = 0; g < s->def->ngroups; g++) free(s->grid[g]);
    if (s->inside)
        for (size_t g = 0; g < s->def->ngroups; g++) free(s->inside[g]);
    free(s->grid);
    free(s->inside);
    free(s->wp);
    if (s->cmd_route)
        for (size_t i = 0; i < s->n; i++) free(s->cmd_route[i]);
    free(s->cmd_route);
    free(s->veh);
    free(s->grt);
    free(s->rec);
    free(s->alt);
    free(s->thrust);
    if (s->state_log) fclose(s->state_log);
    if (s->events_log) fclose(s->events_log);
    free(s);
}

/* ---------------------------------------------------------------- sensing */

/* What the world told the fleet at this step (the attachment queried the current state at the
 * end of the last chunk): the altitude each vehicle measures, collisions (the attachment froze
 * those lanes, reason collision), surfacing; and lanes the fleet's containment froze. */
static void sense(shoal_scn_sim *s, double t) {
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    const size_t n = s->n;
    if (s->fw) {
        shoal_fleet_world_view w;
        shoal_fleet_world_get_view(s->fw, &w);
        for (size_t i = 0; i < n; i++) {
            /* A replica of another shard's vehicle: the world answers only for the lanes this
             * shard steps; its altitude came with its state (shard.c). */
            if (!shoal_scn_shard_owns(s, i)) continue;
            scn_vehicle *V = &s->veh[i];
            s->alt[i] = w.altitude_m[i];
            if (V->state != SCN_ACTIVE) continue;
            if (w.collided[i]) {
                V->state = SCN_FROZEN;
                V->collided = 1;
                V->result = SCN_RES_COLLISION;
                V->t_end_s = w.t_contact[i];
                for (int c = 0; c < 3; c++) V->contact_m[c] = w.contact[c][i];
                shoal_scn_event_log(s, i, "collision",
                                    "hull contact at x %.2f y %.2f z %.2f m at %.2f s; frozen",
                                    V->contact_m[0], V->contact_m[1], V->contact_m[2],
                                    w.t_contact[i]);
            } else if (w.surfaced[i] && !V->surfaced) {
                V->surfaced = 1;
                shoal_scn_event_log(s, i, "surfaced", "z %.2f m (above the sea surface)",
                                    v.pos[2][i]);
            }
        }
    }
    for (size_t i = 0; i < n; i++) {
        scn_vehicle *V = &s->veh[i];
        if (V->state == SCN_ACTIVE && v.status[i] == SHOAL_FLEET_FROZEN) {
            V->state = SCN_FROZEN;
            V->result = v.reason[i] == SHOAL_FLEET_REASON_BATTERY ? SCN_RES_BATTERY
                                                                  : SCN_RES_CONTAINED;
            V->frozen_reason = v.reason[i];
            V->t_end_s = t;
            shoal_scn_event_log(s, i, "frozen", "%s at %.2f s", shoal_fleet_reason_name(v.reason[i]),
                                v.t_frozen[i]);
        }
    }
}

/* ---------------------------------------------------------------- measures */

static void stamp(shoal_scn_sim *s, size_t g, double x, double y, double r) {
    const scn_group_rt *R = &s->grt[g];
    uint8_t *grid = s->grid[g];
    if (!grid) return;
    const double c = R->cell_m;
    long a0 = (long)floor((x - r - R->gx0) / c), a1 = (long)floor((x + r - R->gx0) / c);
    long b0 = (long)floor((y - r - R->gy0) / c), b1 = (long)floor((y + r - R->gy0) / c);
    if (a0 < 0) a0 = 0;
    if (b0 < 0) b0 = 0;
    if (a1 >= (long)R->gnx) a1 = (long)R->gnx - 1;
    if (b1 >= (long)R->gny) b1 = (long)R->gny - 1;
    const double r2 = r * r;
    for (long a = a0; a <= a1; a++) {
        const double dx = R->gx0 + ((double)a + 0.5) * c - x;
        for (long b = b0; b <= b1; b++) {
            const double dy = R->gy0 + ((double)b + 0.5) * c - y;
            const size_t q = (size_t)a * R->gny + (size_t)b;
            if (dx * dx + dy * dy <= r2 && !(s->inside[g][q] & SCN_CELL_NO_SEABED)) grid[q] = 1;
        }
    }
}

/* Does vehicle i's swath count for coverage now, on a mission commanding altitude_m (≤ 0: a
 * depth mission)? In open water (no seabed in the scenario) the swath is counted as flown. Over
 * a seabed only where the seabed below is known, and on a bottom-following mission only within
 * ±25 % of the commanded altitude (a swath sensor's footprint scales with its altitude: flown
 * higher or lower it is not the swath planned). */
static int swath_counts(const shoal_scn_sim *s, size_t i, double altitude_m) {
    if (!s->seabed) return 1;
    const double a = s->alt[i];
    if (!isfinite(a)) return 0;
    return !(altitude_m > 0) || fabs(a - altitude_m) <= 0.25 * altitude_m;
}

/* On a lane of its route: the leg it steers along ends at a lane waypoint. */
static int on_lane(const shoal_scn_sim *s, const shoal_fleet_view *v, size_t i) {
    const scn_vehicle *V = &s->veh[i];
    const size_t leg = V->guid.leg;
    (void)v;
    return V->state == SCN_ACTIVE && V->wp_count && leg < V->wp_count &&
           s->wp[V->wp_first + leg].lane;
}

/* The spread of a rendezvous group (largest horizontal distance between two of its vehicles)
 * and its farthest vehicle from the point, at the first tick at or after the deadline; or, with
 * at_end, when the run ends before the deadline with every vehicle of the group parked or
 * frozen (their positions can no longer change, so they are the positions at the deadline). */
static void rendezvous_measure(shoal_scn_sim *s, size_t g, double t, const shoal_fleet_view *v,
                               int at_end) {
    const shoal_scn_group *G = &s->def->groups[g];
    scn_group_rt *R = &s->grt[g];
    const size_t first = shoal_scn_group_first(s->def, g);
    if (R->measured) return;
    if (at_end) {
        for (size_t a = first; a < first + G->count; a++)
            if (s->veh[a].state == SCN_ACTIVE) return;
    } else if (t < G->mission.time_s) {
        return;
    }
    double spread = 0, far = 0;
    for (size_t a = first; a < first + G->count; a++) {
        far = fmax(far, hypot(v->pos[0][a] - G->mission.point_m[0],
                              v->pos[1][a] - G->mission.point_m[1]));
        for (size_t b = a + 1; b < first + G->count; b++)
            spread = fmax(spread, hypot(v->pos[0][a] - v->pos[0][b], v->pos[1][a] - v->pos[1][b]));
    }
    R->measured = 1;
    R->spread_m = spread;
    R->max_dist_m = far;
    R->t_measured_s = t;
    shoal_scn_event_log(s, (size_t)-1, "rendezvous_deadline",
                        "group %s%s: spread %.2f m, farthest %.2f m from the point", G->name,
                        at_end ? " (all parked before the deadline)" : "", spread, far);
}

static void measure(shoal_scn_sim *s, double t) {
    const shoal_scn_def *d = s->def;
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    const double *hu = shoal_fleet_current_body(s->fleet, 0);
    for (size_t i = 0; i < s->n; i++) {
        if (!shoal_scn_shard_owns(s, i)) continue; /* its own shard measures it */
        scn_vehicle *V = &s->veh[i];
        const shoal_scn_group *G = &d->groups[V->group];
        const double p[3] = {v.pos[0][i], v.pos[1][i], v.pos[2][i]};
        if (V->has_last) {
            const double dx = p[0] - V->last_pos[0], dy = p[1] - V->last_pos[1],
                         dz = p[2] - V->last_pos[2];
            V->distance_m += sqrt(dx * dx + dy * dy + dz * dz);
        }
        /* Power T·u_r of the propellers (u_r surge through the water), trapezoid in time. */
        double P = 0.0;
        if (V->state == SCN_ACTIVE) {
            const shoal_vehicle *veh = &shoal_fleet_lane_vehicle(s->fleet, i)->v;
            const double ur = v.nu[0][i] - hu[i];
            double Tsum = 0.0;
            for (int k = 0; k < veh->nprop; k++) {
                double T, Q;
                shoal_propeller_force(&veh->prop[k], veh->rho_kg_m3, ur, v.prop[i], &T, &Q);
                Tsum += T;
            }
            P = Tsum * ur;
            s->thrust[i] = Tsum;
            if (V->has_last) V->energy_J += 0.5 * (V->last_power_W + P) * s->tick_dt;
        } else {
            s->thrust[i] = 0.0;
        }
        memcpy(V->last_pos, p, sizeof p);
        V->last_power_W = P;
        V->has_last = 1;
        if (V->state != SCN_ACTIVE) continue;
        if (isfinite(s->alt[i]) && s->alt[i] < V->alt_min_m) V->alt_min_m = s->alt[i];
        if (s->seabed && !isfinite(s->alt[i])) V->alt_unknown_s += s->tick_dt;
        /* Depth tracking after the first minute (the dive from the start is not an error). */
        if (t >= 60.0 && G->mission.kind != SHOAL_SCN_LEGS) {
            const double e = fabs(p[2] - V->sp[1]);
            if (e > V->depth_err_max_m) V->depth_err_max_m = e;
            V->depth_err_sum2 += e * e;
            V->depth_err_n += 1.0;
        }
        /* Coverage: a disc of the swath's half-width, stamped while on a lane. */
        if ((G->mission.kind == SHOAL_SCN_SURVEY || G->mission.kind == SHOAL_SCN_SEARCH) &&
            on_lane(s, &v, i) && swath_counts(s, i, G->mission.altitude_m))
            stamp(s, V->group, p[0], p[1], 0.5 * G->mission.sensor_swath_m);
        if (G->mission.kind == SHOAL_SCN_FOLLOW) {
            const long L = shoal_scn_find_vehicle(d, G->mission.leader);
            const scn_vehicle *LV = &s->veh[L];
            const double *off = G->mission.offsets_m[G->mission.noffsets > 1 ? V->k : 0];
            double e3[3];
            const double q[4] = {v.quat[0][L], v.quat[1][L], v.quat[2][L], v.quat[3][L]};
            shoal_quat_to_euler(q, e3);
            const double psi = e3[2];
            /* Where the follower should be, from the leader's true state (the measure, not
             * what the follower knows). */
            const double xd = v.pos[0][L] + off[0] * cos(psi) - off[1] * sin(psi);
            const double yd = v.pos[1][L] + off[0] * sin(psi) + off[1] * cos(psi);
            const double err = hypot(p[0] - xd, p[1] - yd);
            V->form_last = err;
            if (t >= G->mission.settle_s && LV->state == SCN_ACTIVE) {
                V->form_sum2 += err * err;
                V->form_n += 1.0;
                if (err > V->form_max) V->form_max = err;
            }
            if (G->mission.follower_cover && on_lane(s, &v, (size_t)L) &&
                swath_counts(s, i, d->groups[LV->group].mission.altitude_m))
                stamp(s, LV->group, p[0], p[1], 0.5 * G->mission.swath_m);
        }
    }
    /* Reconfiguration windows: |z − z_d| before and after each event. */
    for (size_t e = 0; e < d->nevents; e++) {
        scn_reconfig *R = &s->rec[e];
        const shoal_scn_event *E = &d->events[e];
        const size_t i = E->lane;
        if (s->veh[i].state != SCN_ACTIVE) continue;
        const double ez = fabs(v.pos[2][i] - s->veh[i].sp[1]);
        R->window_s = 60.0;
        if (t < E->time_s && t >= E->time_s - R->window_s && ez > R->exc_before_m)
            R->exc_before_m = ez;
        if (R->applied && t >= E->time_s && t <= E->time_s + R->window_s && ez > R->exc_after_m)
            R->exc_after_m = ez;
    }
    /* Rendezvous: the spread at the deadline. */
    for (size_t g = 0; g < d->ngroups; g++)
        if (d->groups[g].mission.kind == SHOAL_SCN_RENDEZVOUS) rendezvous_measure(s, g, t, &v, 0);
}

/* ---------------------------------------------------------------- comms, events, log */

static void comms_tick(shoal_scn_sim *s, double t) {
    shoal_scn_comms_deliver(s->comms, t, shoal_scn_receive, s);
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    const double *pos[3] = {v.pos[0], v.pos[1], v.pos[2]};
    for (size_t i = 0; i < s->n; i++) {
        const scn_vehicle *V = &s->veh[i];
        if (V->state == SCN_FROZEN || !shoal_scn_comms_due(s->comms, (uint32_t)i, t)) continue;
        shoal_scn_msg m;
        memset(&m, 0, sizeof m);
        m.sender = (uint32_t)i;
        m.t_send_s = t;
        double x[SHOAL_NSTATE], e[3];
        shoal_fleet_get_lane(s->fleet, i, x, NULL);
        shoal_quat_to_euler(x + 3, e);
        memcpy(m.pos_m, x, 3 * sizeof(double));
        shoal_fleet_nav_position(s->fleet, i, m.pos_m); /* the estimate when it navigates */
        /* Velocity over ground: R(q) ν₁ (zero for a parked vehicle). */
        if (V->state == SCN_ACTIVE) {
            const double w = x[3], a = x[4], b = x[5], c = x[6], u = x[7], vv = x[8], ww = x[9];
            m.vel_m_s[0] = (1 - 2 * (b * b + c * c)) * u + 2 * (a * b - w * c) * vv + 2 * (a * c + w * b) * ww;
            m.vel_m_s[1] = 2 * (a * b + w * c) * u + (1 - 2 * (a * a + c * c)) * vv + 2 * (b * c - w * a) * ww;
            m.vel_m_s[2] = 2 * (a * c - w * b) * u + 2 * (b * c + w * a) * vv + (1 - 2 * (a * a + b * b)) * ww;
            /* Surge through the water, u − u_c (the fleet's current hook; 0 in still water). */
            m.speed_m_s = u - shoal_fleet_current_body(s->fleet, 0)[i];
        }
        m.heading_rad = e[2];
        m.done = V->state == SCN_DONE;
        m.found = V->found || V->reported;
        if (m.found) memcpy(m.target_m, s->def->groups[V->group].mission.target_m, sizeof m.target_m);
        shoal_scn_comms_broadcast(s->comms, &m, pos);
        /* the modem's transmit energy (vehicle/shoal_vehicle.h tx_J), from the battery while the
         * mission runs (a parked vehicle's broadcasts, like its hotel load, are not counted) */
        if (V->state == SCN_ACTIVE)
            shoal_fleet_charge_energy(s->fleet, i, shoal_fleet_lane_vehicle(s->fleet, i)->v.tx_J);
    }
}

/* "depth ahrs dvl gps modem" of a suite's kinds, "none" for none. */
static void sensor_kinds(unsigned has, char *buf, size_t n) {
    static const char *const names[5] = {"depth", "ahrs", "dvl", "gps", "modem"};
    size_t k = 0;
    buf[0] = 0;
    for (int q = 0; q < 5; q++)
        if (has & (1u << q)) k += (size_t)snprintf(buf + k, k < n ? n - k : 0, "%s%s", k ? " " : "", names[q]);
    if (!has) snprintf(buf, n, "none");
}

shoal_status shoal_scn_apply_event(shoal_scn_sim *s, size_t ei, double t, int log,
                                   shoal_error *err) {
    const shoal_scn_event *E = &s->def->events[ei];
    scn_reconfig *R = &s->rec[ei];
    const size_t lane = E->lane;
    shoal_vehicle_def *work = malloc(sizeof *work);
    if (!work) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    *work = *shoal_fleet_lane_def(s->fleet, lane);
    const shoal_vehicle *before = &shoal_fleet_lane_vehicle(s->fleet, lane)->v;
    R->t_s = t;
    R->mass_before_kg = before->mass_kg;
    R->wb_before_N = before->weight_N - before->buoyancy_N;
    R->length_before_m = before->length_m;
    memcpy(R->rg_before_m, before->rg_m, sizeof R->rg_before_m);
    R->energy_before_J = before->energy_J;
    R->hotel_before_W = before->hotel_W;
    const unsigned sensors_before = before->sensors.has;
    int mi = -1;
    for (size_t k = 0; k < work->nmod && mi < 0; k++)
        if (!strcmp(work->mods[k].name, E->module)) mi = (int)k;
    shoal_status st = mi < 0 ? shoal_error_set(err, SHOAL_ERR_UNKNOWN, s->def->source, E->line,
                                               E->column, "no module '%s' on %s", E->module,
                                               E->vehicle)
                             : E->kind == SHOAL_SCN_EVENT_DROP
                                   ? shoal_vehicle_def_remove(work, (size_t)mi, err)
                                   : shoal_vehicle_def_replace(work, (size_t)mi, &E->with, err);
    if (!st) st = shoal_fleet_reconfigure(s->fleet, lane, work, err);
    free(work);
    if (st) {
        R->failed = 1;
        char buf[700];
        if (log) shoal_scn_event_log(s, lane, "reconfigure_failed", "%s", shoal_error_format(err, buf, sizeof buf));
        return st;
    }
    const shoal_vehicle *after = &shoal_fleet_lane_vehicle(s->fleet, lane)->v;
    R->applied = 1;
    R->mass_after_kg = after->mass_kg;
    R->wb_after_N = after->weight_N - after->buoyancy_N;
    R->length_after_m = after->length_m;
    memcpy(R->rg_after_m, after->rg_m, sizeof R->rg_after_m);
    R->energy_after_J = after->energy_J;
    R->hotel_after_W = after->hotel_W;
    s->veh[lane].nreconfig++; /* the world attachment takes the new hull at its next query */
    if (log)
        shoal_scn_event_log(s, lane, "reconfigured",
                            "%s %s%s%s: mass %.3f -> %.3f kg, W-B %+.3f -> %+.3f N, length %.3f "
                            "-> %.3f m, battery %.1f -> %.1f Wh, hotel %.2f -> %.2f W; "
                            "controllers re-designed",
                            E->kind == SHOAL_SCN_EVENT_DROP ? "dropped" : "swapped", E->module,
                            E->kind == SHOAL_SCN_EVENT_SWAP ? " for " : "",
                            E->kind == SHOAL_SCN_EVENT_SWAP ? E->with.name : "", R->mass_before_kg,
                            R->mass_after_kg, R->wb_before_N, R->wb_after_N, R->length_before_m,
                            R->length_after_m, R->energy_before_J / 3600.0,
                            R->energy_after_J / 3600.0, R->hotel_before_W, R->hotel_after_W);
    /* The suite is the modules': what the vehicle can measure changes at that instant. */
    if (log && after->sensors.has != sensors_before) {
        char was[64], now[64];
        sensor_kinds(sensors_before, was, sizeof was);
        sensor_kinds(after->sensors.has, now, sizeof now);
        const int nav = s->def->groups[s->veh[lane].group].navigation != SHOAL_NAV_TRUTH;
        const unsigned has = after->sensors.has;
        shoal_scn_event_log(s, lane, "sensors_changed", "sensors %s -> %s%s%s", was, now,
                            nav && !(has & SHOAL_SENSOR_DVL)
                                ? "; dead reckoning on the model's speed through the water"
                                : "",
                            nav && !(has & SHOAL_SENSOR_AHRS)
                                ? "; no AHRS left: the heading is then taken as exact"
                                : "");
    }
    return SHOAL_OK;
}

static void events_tick(shoal_scn_sim *s, double t) {
    const shoal_scn_def *d = s->def;
    while (s->next_event < d->nevents && d->events[s->next_event].time_s <= t + 1e-9) {
        const size_t e = s->next_event++;
        if (s->veh[d->events[e].lane].state == SCN_FROZEN) {
            shoal_scn_event_log(s, d->events[e].lane, "reconfigure_skipped",
                                "the vehicle is frozen");
            continue;
        }
        shoal_error err;
        shoal_scn_apply_event(s, e, t, 1, &err);
    }
}

static void log_tick(shoal_scn_sim *s, double t) {
    if (!s->state_log || !s->log_every_steps || s->step < s->next_log_step) return;
    if (s->log_errno) return;
    s->next_log_step += s->log_every_steps;
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    for (size_t i = 0; i < s->n; i += s->log_stride) {
        if (!shoal_scn_shard_owns(s, i)) continue; /* its own shard logs it */
        double e[3];
        const double q[4] = {v.quat[0][i], v.quat[1][i], v.quat[2][i], v.quat[3][i]};
        shoal_quat_to_euler(q, e);
        const scn_vehicle *V = &s->veh[i];
        errno = 0;
        if (fprintf(s->state_log,
                "%.2f,%zu,%.3f,%.3f,%.3f,%.2f,%.2f,%.2f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.2f,%.2f,"
                "%.1f,%.3f,%.3f,%.3f,%.2f,%.3f,%d,%d",
                t, i, v.pos[0][i], v.pos[1][i], v.pos[2][i], e[0] / SCN_DEG, e[1] / SCN_DEG,
                e[2] / SCN_DEG, v.nu[0][i], v.nu[1][i], v.nu[2][i], v.nu[3][i] / SCN_DEG,
                v.nu[4][i] / SCN_DEG, v.nu[5][i] / SCN_DEG, v.fin[0][i] / SCN_DEG,
                v.fin[1][i] / SCN_DEG, v.prop[i] * 60.0, isfinite(s->alt[i]) ? s->alt[i] : -1.0,
                V->sp[0], V->sp[1], V->sp[2] / SCN_DEG, s->thrust[i], V->state, V->result) < 0) {
            log_failed(s, "state.csv");
            return;
        }
        if (s->geo) { /* WGS-84 of the NED position, 1e-8° ≈ 1 mm */
            const double ned[3] = {v.pos[0][i], v.pos[1][i], v.pos[2][i]};
            double lat = NAN, lon = NAN;
            shoal_geo_to_wgs84(s->geo, ned, &lat, &lon, NULL, NULL);
            if (fprintf(s->state_log, ",%.8f,%.8f", lat, lon) < 0) {
                log_failed(s, "state.csv");
                return;
            }
        }
        if (shoal_fleet_nav_on(s->fleet)) {
            shoal_fleet_nav nv;
            shoal_fleet_get_nav(s->fleet, i, &nv);
            if (fprintf(s->state_log, ",%.3f,%.3f,%.3f", nv.est_m[0], nv.est_m[1], nv.sigma_m) < 0) {
                log_failed(s, "state.csv");
                return;
            }
        }
        if (fputc('\n', s->state_log) == EOF) {
            log_failed(s, "state.csv");
            return;
        }
    }
    errno = 0;
    if (fflush(s->state_log) != 0) log_failed(s, "state.csv");
}

uint64_t shoal_scn_state_hash(const shoal_scn_sim *s) {
    uint64_t h = shoal_fleet_hash(s->fleet);
    h = XXH64(&h, sizeof h, 0);
    for (size_t i = 0; i < s->n; i++) {
        const scn_vehicle *V = &s->veh[i];
        struct {
            double alt, sp[3], thrust;
            uint8_t state, result;
        } r;
        memset(&r, 0, sizeof r); /* the padding too */
        r.alt = s->alt[i];
        memcpy(r.sp, V->sp, sizeof r.sp);
        r.thrust = s->thrust[i];
        r.state = V->state;
        r.result = V->result;
        h = XXH64(&r, sizeof r, h);
    }
    return h;
}

#define SCN_STATE_COLUMNS                                                                         \
    "t_s,id,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,u_m_s,v_m_s,w_m_s,p_deg_s,q_deg_s,r_deg_s,"  \
    "dr_deg,ds_deg,n_rpm,altitude_m,speed_d_m_s,depth_d_m,heading_d_deg,thrust_N,state,result"
static const char state_header[] = SCN_STATE_COLUMNS "\n";
/* With a geographic origin: the position's WGS-84 latitude and longitude too. */
static const char state_header_geo[] = SCN_STATE_COLUMNS ",lat_deg,lon_deg\n";
/* With navigation on (some group's navigation: is not truth): the estimated position and the
 * filter's 1-σ horizontal error sqrt(P_xx + P_yy), after everything else (a lane on the truth
 * logs its true position and 0). */
#define SCN_NAV_COLUMNS ",est_x_m,est_y_m,nav_sigma_m"
static const char state_header_nav[] = SCN_STATE_COLUMNS SCN_NAV_COLUMNS "\n";
static const char state_header_geo_nav[] = SCN_STATE_COLUMNS ",lat_deg,lon_deg" SCN_NAV_COLUMNS "\n";
static const char *state_header_of(const shoal_scn_sim *s) {
    if (shoal_fleet_nav_on(s->fleet)) return s->geo ? state_header_geo_nav : state_header_nav;
    return s->geo ? state_header_geo : state_header;
}
static const char events_header[] = "t_s,id,vehicle,event,detail\n";

/* ---------------------------------------------------------------- the run */

static shoal_status make_dir(const char *dir, shoal_error *err) {
    char tmp[SHOAL_SCN_PATH_MAX];
    snprintf(tmp, sizeof tmp, "%s", dir);
    for (char *p = tmp + 1; *p; p++) {
        if (*p != '/') continue;
        *p = 0;
        if (mkdir(tmp, 0755) && errno != EEXIST)
            return shoal_error_set(err, SHOAL_ERR_IO, dir, 0, 0, "cannot make the folder: %s",
                                   strerror(errno));
        *p = '/';
    }
    if (mkdir(tmp, 0755) && errno != EEXIST)
        return shoal_error_set(err, SHOAL_ERR_IO, dir, 0, 0, "cannot make the folder: %s",
                               strerror(errno));
    return SHOAL_OK;
}

/* Resuming: the log the checkpoint saw is still there, at least keep bytes long, and its first
 * keep bytes end a row (nothing is changed here: both logs are checked before either is cut). */
static shoal_status check_log(const char *dir, const char *name, const char *header, long keep,
                              shoal_error *err) {
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot read: %s", strerror(errno));
    struct stat sb;
    memset(&sb, 0, sizeof sb);
    int c = EOF;
    const int ok = fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode) && keep >= (long)strlen(header) &&
                   sb.st_size >= (off_t)keep && fseek(f, keep - 1, SEEK_SET) == 0 &&
                   (c = fgetc(f)) == '\n';
    fclose(f);
    if (!ok)
        return shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                               "does not match the checkpoint (it holds %lld bytes, the checkpoint "
                               "saw %ld ending a row): not resumed, the log is left as it is",
                               (long long)sb.st_size, keep);
    return SHOAL_OK;
}

/* A log opened fresh (keep < 0: header written) or, resuming, cut back to the keep bytes the
 * checkpoint saw and appended to: rows written after the checkpoint are dropped, so the log
 * reads as if the run had never stopped. */
static FILE *open_log(const char *dir, const char *name, const char *header, long keep,
                      shoal_error *err) {
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, keep >= 0 ? "r+" : "w");
    if (!f) {
        shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s", strerror(errno));
        return NULL;
    }
    if (keep >= 0) {
        if (ftruncate(fileno(f), (off_t)keep) != 0 || fseek(f, 0, SEEK_END) != 0) {
            shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot cut back to the checkpoint: %s",
                            strerror(errno));
            fclose(f);
            return NULL;
        }
    } else if (fputs(header, f) < 0 || fflush(f) != 0) {
        shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s", strerror(errno));
        fclose(f);
        return NULL;
    }
    return f;
}

/* What this layer holds besides the fleet and the world: per-vehicle records and sensing
 * arrays, the plan's waypoint pool and coverage grids, the world's attachment to the fleet,
 * comms, commanded routes. */
static size_t scn_bytes(const shoal_scn_sim *s) {
    const shoal_scn_def *d = s->def;
    size_t b = sizeof *s + s->n * (sizeof *s->veh + sizeof *s->alt + sizeof *s->thrust) +
               s->capwp * sizeof *s->wp + d->ngroups * sizeof *s->grt +
               (d->nevents ? d->nevents : 1) * sizeof *s->rec;
    for (size_t g = 0; g < d->ngroups; g++)
        if (s->grid && s->grid[g])
            b += 2 * (size_t)s->grt[g].gnx * s->grt[g].gny; /* grid and inside, a byte a cell */
    if (s->cmd_route) b += s->n * sizeof *s->cmd_route;
    return b + shoal_fleet_world_bytes(s->fw) + shoal_scn_comms_bytes(s->comms);
}

/* Vehicles in a state, of those this process runs (a shard's own; every one unsharded). */
static size_t count_state(const shoal_scn_sim *s, int state) {
    size_t c = 0;
    for (size_t i = 0; i < s->n; i++) c += s->veh[i].state == state && shoal_scn_shard_owns(s, i);
    return c;
}


shoal_status shoal_scn_run(const char *scenario_path, const shoal_scn_run_opts *o,
                           shoal_scn_result *res, shoal_error *err) {
    shoal_status st;
    shoal_scn_def def;
    shoal_scn_run_opts opts = *o;
    char path[SHOAL_SCN_PATH_MAX];
    uint64_t want_hash = 0;
    const double t_entry = wall_now();
    if (!opts.out_dir || !opts.out_dir[0])
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "no output folder");
    if (opts.duration_s < 0 || opts.duration_s > SHOAL_SCN_DURATION_MAX_S || isnan(opts.duration_s))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "duration must be in (0, %g] s (got %g)", SHOAL_SCN_DURATION_MAX_S,
                               opts.duration_s);
    if (strlen(opts.out_dir) >= SHOAL_SCN_PATH_MAX)
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "the output folder name is %zu characters, over the limit of %d",
                               strlen(opts.out_dir), SHOAL_SCN_PATH_MAX - 1);
    if (opts.resume) {
        double dur = 0;
        uint64_t maxv = 0;
        if ((st = shoal_scn_checkpoint_peek(opts.out_dir, path, sizeof path, &want_hash, &dur,
                                            &maxv, err)))
            return st;
        opts.duration_s = dur;
        opts.max_vehicles = (size_t)maxv;
    } else {
        snprintf(path, sizeof path, "%s", scenario_path);
    }
    if ((st = shoal_scn_load(path, &def, err))) return st;
    if (opts.resume && def.source_hash != want_hash) {
        shoal_scn_free(&def);
        return shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                               "the scenario file changed since the checkpoint in %s was written "
                               "(a resumed run must read the same file)",
                               opts.out_dir);
    }
    if ((st = shoal_scn_limit_vehicles(&def, opts.max_vehicles, err))) {
        shoal_scn_free(&def);
        return st;
    }
    if (opts.dds_domain >= 0) { /* --dds D */
        if (opts.dds_domain > (int)SHOAL_DDS_DOMAIN_MAX) {
            shoal_scn_free(&def);
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "--dds: the domain must be in [0, %d] (got %d)",
                                   (int)SHOAL_DDS_DOMAIN_MAX, opts.dds_domain);
        }
        def.output.dds = 1;
        def.output.dds_domain = (unsigned)opts.dds_domain;
        if (def.output.dds_rate_hz > def.guidance_rate_hz) def.output.dds_rate_hz = def.guidance_rate_hz;
    }
    if (opts.dds_rate_hz > 0) { /* --dds-rate HZ */
        if (opts.dds_rate_hz > def.guidance_rate_hz * (1.0 + 1e-12)) {
            const double g = def.guidance_rate_hz;
            shoal_scn_free(&def);
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "--dds-rate: snapshots go out on ticks, at most the scenario's "
                                   "guidance_rate_hz = %g Hz (got %g)",
                                   g, opts.dds_rate_hz);
        }
        def.output.dds_rate_hz = opts.dds_rate_hz;
    }
    /* The fleet's name and the DDS configuration, checked before anything is written. */
    const int uses_dds = def.output.dds || opts.shard_n > 0;
    if (!uses_dds && (opts.fleet || opts.dds_config || opts.accept_commands)) {
        shoal_scn_free(&def);
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "--fleet, --dds-config and --accept-commands are for a run on DDS: "
                               "give --dds D (or output.dds in the scenario, or --shard K/N)");
    }
    const char *fleet = opts.fleet ? opts.fleet : def.name;
    if (uses_dds &&
        ((st = shoal_dds_fleet_check(fleet, opts.fleet ? "--fleet"
                                                       : "the scenario's name, the fleet's on "
                                                         "DDS unless --fleet NAME",
                                     err)) ||
         (opts.dds_config && (st = shoal_dds_config_check(opts.dds_config, err))))) {
        shoal_scn_free(&def);
        return st;
    }
    if ((st = make_dir(opts.out_dir, err))) {
        shoal_scn_free(&def);
        return st;
    }
    const double load_s = wall_now() - t_entry;
    shoal_scn_sim *s = NULL;
    if ((st = sim_create(&def, &opts, &s, err))) {
        shoal_scn_free(&def);
        return st;
    }
    s->startup.load_s = load_s;
    snprintf(s->out_dir, sizeof s->out_dir, "%s", opts.out_dir);
    s->draw = opts.draw;
    shoal_scn_copy(s->dds_fleet, sizeof s->dds_fleet, fleet); /* checked: at most 31 */
    s->dds_config = opts.dds_config;
    s->dds_accept_commands = opts.accept_commands;
    if (res) memset(res, 0, sizeof *res);
    s->state_log_bytes = s->events_log_bytes = -1;
    if (opts.shard_n > 0 && (opts.resume || opts.checkpoint_every_s > 0)) {
        st = shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                             "--shard cannot be combined with checkpoints or --resume");
        goto out;
    }
    /* Resuming, the logs are cut back only once everything that can refuse the resume has
     * (checkpoint, logs, shard, DDS): a failed resume leaves the folder as it was. */
    if (opts.resume &&
        ((st = shoal_scn_checkpoint_read(s, err)) ||
         (st = check_log(s->out_dir, "state.csv", state_header_of(s),
                         s->state_log_bytes, err)) ||
         (st = check_log(s->out_dir, "events.csv", events_header, s->events_log_bytes, err))))
        goto out;
    if (opts.shard_n > 0 && shoal_fleet_nav_on(s->fleet)) {
        /* a shard's replicas carry the truth only: their estimates (and the broadcasts of
         * them) would not be the one-process run's */
        st = shoal_error_set(err, SHOAL_ERR_USAGE, s->def->source, 0, 0,
                             "--shard: a group's navigation is not truth, and shards do not yet "
                             "exchange the navigation estimate; run it in one process");
        goto out;
    }
    if (opts.shard_n > 0 &&
        (st = shoal_scn_shard_open(s, opts.shard_k, opts.shard_n, opts.shard_domain,
                                   opts.shard_timeout_s, err)))
        goto out;
    /* After the shard: a shard publishes and takes commands for its own vehicles only. */
    if (def.output.dds && (st = shoal_scn_dds_open(s, err))) goto out;
    if (!(s->state_log = open_log(s->out_dir, "state.csv", state_header_of(s), s->state_log_bytes,
                                   err)) ||
        !(s->events_log = open_log(s->out_dir, "events.csv", events_header, s->events_log_bytes,
                                   err))) {
        st = SHOAL_ERR_IO;
        goto out;
    }
    /* A resumed run adds no row of its own: its logs read as the uninterrupted run's. */
    if (!opts.resume)
        shoal_scn_event_log(s, (size_t)-1, "start", "%s: %zu vehicles, %zu groups, %g s", def.name,
                            s->n, def.ngroups, s->duration_s);
    /* The world's answers for the state the first tick starts from (a resumed run's too: the
     * uninterrupted run had them from the query that ended its previous chunk). */
    if (s->fw) shoal_fleet_world_query(s->fw);

    const double dt = def.dt_s;
    const uint64_t end_step = (uint64_t)floor(s->duration_s / dt + 0.5);
    const uint64_t ck_every = opts.checkpoint_every_s > 0
                                  ? (uint64_t)floor(opts.checkpoint_every_s / dt + 0.5)
                                  : 0;
    const uint64_t first_step = s->step;
    uint64_t next_ck = ck_every ? (s->step / ck_every + 1) * ck_every : UINT64_MAX;
    /* Start-up ends here, where the first tick begins; what the run holds is allocated. */
    s->startup.fleet_bytes = shoal_fleet_bytes(s->fleet);
    s->startup.scn_bytes = scn_bytes(s);
    s->startup.rss_first = proc_status_bytes("VmRSS");
    s->startup.total_s = wall_now() - t_entry;
    {
        struct timespec ts;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        s->startup.cpu_s = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    }
    const double wall0 = wall_now(), wall_before = s->wall_s;
    double wall_last = wall0;
    for (;;) {
        const double t = (double)s->step * dt;
        const int stop = opts.stop && *opts.stop;
        /* A checkpoint holds the state at the top of a tick, before anything of it ran. */
        if (ck_every && s->step != first_step && (s->step >= next_ck || stop)) {
            s->wall_s = wall_before + (wall_now() - wall0);
            if ((st = shoal_scn_checkpoint_write(s, err))) goto out;
            if (s->dds) { /* not a row of events.csv: a resumed run's log must not differ */
                char text[SHOAL_SCN_PATH_MAX + 64];
                snprintf(text, sizeof text, "state at %.2f s in %s/checkpoint.bin", t, s->out_dir);
                shoal_scn_dds_event(s, (size_t)-1, "checkpoint", text);
            }
            next_ck = (s->step / ck_every + 1) * ck_every;
        }
        if (stop) {
            s->interrupted = 1;
            shoal_scn_event_log(s, (size_t)-1, "interrupted", "stopped at %.2f s", t);
            break;
        }
        if (s->shard && (st = shoal_scn_shard_sync(s, t, err))) goto out;
        sense(s, t);
        measure(s, t);
        comms_tick(s, t);
        events_tick(s, t);
        if (s->dds) shoal_scn_dds_commands(s, t); /* between steps, before the behaviours */
        shoal_scn_behave(s, t);
        log_tick(s, t);
        if (s->log_errno && (st = shoal_scn_logs_flush(s, err))) goto out;
        if (s->dds) shoal_scn_dds_tick(s, t);
        const size_t active = count_state(s, SCN_ACTIVE);
        const double wnow = wall_now();
        if (opts.progress && (wnow - wall_last >= opts.progress_every_s || s->step >= end_step ||
                              active == 0)) {
            wall_last = wnow;
            shoal_scn_progress p;
            p.t_s = t;
            p.duration_s = s->duration_s;
            p.wall_s = wall_before + (wnow - wall0);
            const double sim_done = (double)(s->step - first_step) * dt;
            p.rtf = wnow > wall0 ? sim_done / (wnow - wall0) : 0.0;
            p.eta_s = p.rtf > 0 ? (s->duration_s - t) / p.rtf : 0.0;
            p.active = active;
            p.done = count_state(s, SCN_DONE);
            p.frozen = count_state(s, SCN_FROZEN);
            opts.progress(opts.user, &p);
        }
        if (s->step >= end_step) break;
        if (active == 0) {
            /* A shard's vehicles are all done: its peers get their final (parked) states for
             * the next tick and stop waiting for them (shard.c), so it may leave now. */
            if (s->shard &&
                (st = shoal_scn_shard_publish(s, (double)(s->step + def.tick_steps) * dt, err)))
                goto out;
            break;
        }
        if (opts.max_rtf > 0) {
            /* Hold the pace: simulated time so far / max_rtf of wall time. A signal wakes the
             * sleep early; the stop flag is read at the top of the next tick. */
            const double ahead = (double)(s->step - first_step) * dt / opts.max_rtf - (wall_now() - wall0);
            if (ahead > 0) {
                struct timespec ts = {(time_t)ahead, (long)((ahead - floor(ahead)) * 1e9)};
                nanosleep(&ts, NULL);
            }
        }
        if (s->fw)
            shoal_fleet_world_step(s->fw, def.tick_steps);
        else
            shoal_fleet_step(s->fleet, def.tick_steps);
        s->step += def.tick_steps;
        s->tick++;
    }
    s->wall_s = wall_before + (wall_now() - wall0);
    s->startup.rss_peak = proc_status_bytes("VmHWM");
    if (!s->interrupted) {
        shoal_fleet_view v;
        shoal_fleet_get_view(s->fleet, &v);
        for (size_t g = 0; g < def.ngroups; g++)
            if (def.groups[g].mission.kind == SHOAL_SCN_RENDEZVOUS)
                rendezvous_measure(s, g, (double)s->step * dt, &v, 1);
    }
    shoal_scn_event_log(s, (size_t)-1, "end", "at %.2f s: %zu active, %zu done, %zu frozen",
                        (double)s->step * dt, count_state(s, SCN_ACTIVE),
                        count_state(s, SCN_DONE), count_state(s, SCN_FROZEN));
    if ((st = shoal_scn_logs_flush(s, err))) goto out;
    {
        /* Closed (and checked) before the summary says the run is complete. */
        FILE *logs[2] = {s->state_log, s->events_log};
        const char *names[2] = {"state.csv", "events.csv"};
        s->state_log = s->events_log = NULL;
        for (int k = 0; k < 2; k++) {
            errno = 0;
            if (fclose(logs[k]) != 0 && !s->log_errno) log_failed(s, names[k]);
        }
        if ((st = shoal_scn_logs_flush(s, err))) goto out;
    }
    if ((st = shoal_scn_write_summary(s, err))) goto out;
    shoal_scn_print_summary(s, stdout);
    if (s->shard) {
        size_t f0, f1;
        uint64_t applied;
        double waited;
        shoal_scn_shard_stats(s, &f0, &f1, &applied, &waited);
        printf("shard %u/%u: vehicles %zu..%zu, %llu remote states applied, %.2f s waiting\n",
               opts.shard_k, opts.shard_n, f0, f1 - 1, (unsigned long long)applied, waited);
    }
    if (res) {
        res->interrupted = s->interrupted;
        res->t_end_s = (double)s->step * dt;
        res->state_hash = shoal_scn_state_hash(s);
        res->active = count_state(s, SCN_ACTIVE);
        res->done = count_state(s, SCN_DONE);
        res->frozen = count_state(s, SCN_FROZEN);
    }
    const int plots = opts.plots >= 0 ? opts.plots : def.output.plots;
    if (plots && s->log_every_steps) {
        shoal_error perr;
        int write_failed = 0;
        if (shoal_scn_plot(s, &write_failed, &perr)) {
            if (write_failed) {
                if (err) *err = perr;
                st = SHOAL_ERR_IO;
                goto out;
            }
            if (res) shoal_error_format(&perr, res->plot_error, sizeof res->plot_error);
        } else if (res) {
            res->plotted = s->draw != NULL;
        }
    }
out:
    if (s && s->shard) shoal_scn_shard_close(s);
    if (s && s->dds) shoal_scn_dds_close(s);
    sim_destroy(s);
    shoal_scn_free(&def);
    return st;
}
