/* sim_create.c — building a run from its scenario: the world, the start positions and
 * vehicle records, the start checks (no start inside solid ground; how much of each mission
 * leaves the seabed), the plan (plan.c), the fleet and its placements, the world's attachment,
 * comms' subscriptions and the logs' rates; and taking it down (shoal_scn_sim_destroy).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scn_internal.h"

double shoal_scn_wall_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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
                                   !isnan(D) && p[2] > D ? "inside the seabed"
                                                         : "inside an obstacle",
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

/* The run's record and its per-vehicle and per-group arrays (vehicle records zeroed). */
static shoal_status sim_alloc(const shoal_scn_def *d, const shoal_scn_run_opts *o,
                              shoal_scn_sim **out, shoal_error *err) {
    shoal_scn_sim *s = calloc(1, sizeof *s);
    if (!s) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    *out = s;
    s->def = d;
    s->n = d->nvehicles;
    s->lane_first = 0;
    s->lane_end = s->n;
    s->tick_dt = (double)d->tick_steps * d->dt_s;
    s->resumed_at_s = -1.0;
    s->duration_s = o->duration_s > 0 ? o->duration_s : d->duration_s;
    s->max_vehicles = o->max_vehicles;
    const size_t n = s->n;
    s->veh = calloc(n, sizeof *s->veh);
    s->grt = calloc(d->ngroups, sizeof *s->grt);
    s->rec = calloc(d->nevents ? d->nevents : 1, sizeof *s->rec);
    s->grid = calloc(d->ngroups, sizeof *s->grid);
    s->inside = calloc(d->ngroups, sizeof *s->inside);
    s->alt = malloc(n * sizeof *s->alt);
    s->thrust = calloc(n, sizeof *s->thrust);
    /* a follower's state only for the follow groups' vehicles */
    for (size_t g = 0; g < d->ngroups; g++)
        if (d->groups[g].mission.kind == SHOAL_SCN_FOLLOW) s->nfollow += d->groups[g].count;
    s->follow = calloc(s->nfollow ? s->nfollow : 1, sizeof *s->follow);
    if (!s->veh || !s->grt || !s->rec || !s->grid || !s->inside || !s->alt || !s->thrust ||
        !s->follow)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory (%zu vehicles)", n);
    return SHOAL_OK;
}

/* Every group's start positions (start: n), and each vehicle's record as it starts there. */
static shoal_status place_vehicles(shoal_scn_sim *s, double (*start)[3], shoal_error *err) {
    const shoal_scn_def *d = s->def;
    size_t nfollow = 0; /* follower states handed out, in the vehicles' order */
    for (size_t g = 0; g < d->ngroups; g++) {
        const size_t first = shoal_scn_group_first(d, g);
        const size_t crowded = shoal_scn_place(&d->groups[g], start + first);
        if (crowded) {
            const shoal_scn_placement *p = &d->groups[g].placement;
            return shoal_error_set(err, SHOAL_ERR_INVALID, d->source, 0, 0,
                                   "group '%s': random placement cannot keep %u vehicles %g m "
                                   "apart in the %g m x %g m box (%zu found no spot that far "
                                   "from the others in 100 draws); enlarge box_m or lower "
                                   "min_separation_m",
                                   d->groups[g].name, d->groups[g].count, p->min_separation_m,
                                   p->box_m[1] - p->box_m[0], p->box_m[3] - p->box_m[2], crowded);
        }
        for (size_t k = 0; k < d->groups[g].count; k++) {
            scn_vehicle *V = &s->veh[first + k];
            V->group = (uint32_t)g;
            V->k = (uint32_t)k;
            V->t_end_s = -1.0;
            V->t_arrive_s = -1.0;
            if (d->groups[g].mission.kind == SHOAL_SCN_FOLLOW) {
                V->follow = (uint32_t)++nfollow;
                scn_follow_of(s, V)->t_last_rx_s = -1.0;
            }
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
    return SHOAL_OK;
}

/* A legs mission as the fleet's schedule: leg q holds from the sum of the durations before it
 * (a leg without a depth holds the group's first start depth, z0_m). */
static void legs_schedule(const shoal_scn_mission_def *m, double z0_m, shoal_ctrl_schedule *sc) {
    double t0 = 0.0;
    sc->n = m->nlegs;
    for (size_t q = 0; q < m->nlegs; q++) {
        sc->t_s[q] = t0;
        sc->sp[q].u_m_s = m->leg_m[q][1];
        sc->sp[q].z_m = m->leg_m[q][2] >= 0 ? m->leg_m[q][2] : z0_m;
        sc->sp[q].psi_rad = m->leg_m[q][3];
        t0 += m->leg_m[q][0];
    }
}

/* Group G's fleet entry k (start: the group's start positions): the whole group when it is one
 * vehicle definition, else its vehicle k alone. */
static void group_entry(const shoal_scn_group *G, size_t k, const double (*start)[3],
                        shoal_fleet_entry *e) {
    const shoal_scn_mission_def *m = &G->mission;
    const int per = entry_per_vehicle(G);
    memset(e, 0, sizeof *e);
    e->vehicle = shoal_scn_member(G, k)->def;
    shoal_fleet_entry_default(e);
    e->count = per ? 1 : G->count;
    memcpy(e->start.origin_m, start[k], sizeof e->start.origin_m);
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
    e->nav_aiding = G->nav_aiding;
    e->nav_seed = G->nav_seed;
    memset(&e->mission, 0, sizeof e->mission);
    if (m->kind != SHOAL_SCN_LEGS) {
        /* Behaviours that steer every tick (shoal_fleet_command): an empty schedule holds the
         * start setpoints until the first command. */
        e->mission.kind = SHOAL_FLEET_SCHEDULE;
        e->mission.schedule.n = 0;
    } else {
        legs_schedule(m, start[0][2], &e->mission.schedule);
    }
}

/* The fleet of every group's entries; then the placements the fleet's rule does not give,
 * moved there before anything ran, and no altitude measured yet. */
static shoal_status build_fleet(shoal_scn_sim *s, const shoal_scn_run_opts *o,
                                const double (*start)[3], shoal_error *err) {
    const shoal_scn_def *d = s->def;
    const size_t n = s->n;
    shoal_status st = SHOAL_OK;
    shoal_fleet_def fd;
    shoal_fleet_def_default(&fd);
    shoal_fleet_entry *e = calloc(1, sizeof *e);
    if (!e)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory (%zu vehicles)", n);
    shoal_scn_copy(fd.name, sizeof fd.name, d->name);
    shoal_scn_copy(fd.source, sizeof fd.source, d->source);
    fd.dt_s = d->dt_s;
    fd.control_every = d->control_every;
    fd.threads = o->threads ? o->threads : d->threads;
    fd.block = n < 512 ? 8 : 64;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const size_t first = shoal_scn_group_first(d, g);
        for (size_t k = 0; k < (entry_per_vehicle(G) ? G->count : 1); k++) {
            group_entry(G, k, start + first, e);
            if ((st = shoal_fleet_def_add(&fd, e, err))) goto out;
        }
    }
    if ((st = shoal_fleet_create(&fd, &s->fleet, err))) {
        char buf[700];
        shoal_error_format(err, buf, sizeof buf);
        shoal_error_set(err, st, d->source, 0, 0, "building the fleet: %s", buf);
        goto out;
    }
    /* The world's LBL transponders, for the lanes that range to them. */
    if (d->has_world && d->world->ntransponders &&
        (st = shoal_fleet_set_transponders(s->fleet, (const double(*)[3])d->world->transponders_m,
                                           d->world->ntransponders, err)))
        goto out;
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
out:
    free(e);
    shoal_fleet_def_free(&fd);
    return st;
}

/* The world, attached to the fleet (fleet/fleet_world.c): altitude and body-frame current into
 * the fleet's hooks, hull collisions freezing a lane, the surfaced flag, once per tick (every
 * tick_steps steps, at the end of each chunk of steps). */
static shoal_status attach_world(shoal_scn_sim *s, shoal_error *err) {
    if (!s->world) return SHOAL_OK;
    shoal_fleet_world_opts wo;
    shoal_fleet_world_opts_default(&wo);
    wo.every = s->def->tick_steps;
    wo.range_every = 0;
    wo.current = s->def->current;
    return shoal_fleet_world_attach(s->fleet, s->world, &wo, &s->fw, err);
}

/* Comms: who listens to whom (a follower to its leader, a searcher to its team, a vehicle that
 * ranges to the surface vehicles). */
static shoal_status open_comms(shoal_scn_sim *s, shoal_error *err) {
    const shoal_scn_def *d = s->def;
    shoal_status st = shoal_scn_comms_create(&d->comms, s->n, &s->comms, err);
    if (st) return st;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const size_t first = shoal_scn_group_first(d, g);
        if (G->mission.kind == SHOAL_SCN_FOLLOW) {
            const long leader = shoal_scn_find_vehicle(d, G->mission.leader);
            for (size_t k = 0; k < G->count; k++)
                if ((st = shoal_scn_comms_subscribe(s->comms, (uint32_t)(first + k),
                                                    (uint32_t)leader, err)))
                    return st;
        }
        if (G->mission.kind == SHOAL_SCN_SEARCH)
            for (size_t k = 0; k < G->count; k++)
                for (size_t j = 0; j < G->count; j++)
                    if (j != k && (st = shoal_scn_comms_subscribe(s->comms, (uint32_t)(first + k),
                                                                  (uint32_t)(first + j), err)))
                        return st;
    }
    /* Cooperative ranging: an EKF vehicle fusing ranges listens to every surface vehicle (the
     * team's GPS-aided comms nodes) of the scenario. */
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        if (G->navigation != SHOAL_NAV_EKF || !(G->nav_aiding & SHOAL_NAV_AID_RANGING)) continue;
        const size_t first = shoal_scn_group_first(d, g);
        for (size_t h = 0; h < d->ngroups; h++) {
            if (h == g || !d->groups[h].surface) continue;
            const size_t hf = shoal_scn_group_first(d, h);
            for (size_t k = 0; k < G->count; k++)
                for (size_t q = 0; q < d->groups[h].count; q++)
                    if ((st = shoal_scn_comms_subscribe(s->comms, (uint32_t)(first + k),
                                                        (uint32_t)(hf + q), err)))
                        return st;
        }
    }
    return SHOAL_OK;
}

/* The state log's rate in steps (0: no log) and its lane stride (log_vehicles of them). */
static void log_rates(shoal_scn_sim *s) {
    const shoal_scn_def *d = s->def;
    if (d->output.log_rate_hz > 0) {
        double k = 1.0 / (d->output.log_rate_hz * d->dt_s);
        s->log_every_steps = (uint64_t)floor(k + 0.5);
        if (s->log_every_steps < 1) s->log_every_steps = 1;
    }
    s->log_stride = 1;
    if (d->output.log_vehicles == 0)
        s->log_every_steps = 0;
    else if (s->n > d->output.log_vehicles)
        s->log_stride = (s->n + d->output.log_vehicles - 1) / d->output.log_vehicles;
}

shoal_status shoal_scn_sim_create(const shoal_scn_def *d, const shoal_scn_run_opts *o,
                                  shoal_scn_sim **out, shoal_error *err) {
    *out = NULL;
    shoal_scn_sim *s = NULL;
    double(*start)[3] = NULL;
    shoal_status st = sim_alloc(d, o, &s, err);
    if (st) goto fail;
    if (!(start = malloc(s->n * sizeof *start))) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory (%zu vehicles)",
                             s->n);
        goto fail;
    }
    if (d->origin.set && (st = shoal_geo_create(&d->origin, &s->geo, err))) goto fail;

    /* The world first: starts and plans are checked against it. */
    double t0 = shoal_scn_wall_now();
    if (d->has_world) {
        if ((st = shoal_world_create(d->world, &s->world, err))) goto fail;
        if ((st = shoal_world_check_transponders(s->world, d->world, err))) goto fail;
        s->seabed = d->world->seabed != SHOAL_WORLD_SEABED_NONE;
    }
    s->startup.world_s = shoal_scn_wall_now() - t0;

    /* Start positions and vehicle records, then the plan (routes, lanes, coverage grids). */
    t0 = shoal_scn_wall_now();
    if ((st = place_vehicles(s, start, err))) goto fail;
    if (s->world && (st = check_starts(s, (const double(*)[3])start, err))) goto fail;
    if ((st = shoal_scn_plan(s, start, err))) goto fail;
    if ((st = check_extent(s, o, (const double(*)[3])start, err))) goto fail;
    s->startup.plan_s = shoal_scn_wall_now() - t0;

    t0 = shoal_scn_wall_now();
    if ((st = build_fleet(s, o, (const double(*)[3])start, err))) goto fail;
    s->startup.fleet_s = shoal_scn_wall_now() - t0;

    t0 = shoal_scn_wall_now();
    if ((st = attach_world(s, err)) || (st = open_comms(s, err))) goto fail;
    s->startup.attach_s = shoal_scn_wall_now() - t0;

    log_rates(s);
    free(start);
    *out = s;
    return SHOAL_OK;
fail:
    free(start);
    shoal_scn_sim_destroy(s);
    return st;
}

shoal_status shoal_scn_sim_set_range(shoal_scn_sim *s, size_t first, size_t end, shoal_error *err) {
    shoal_status st = shoal_fleet_set_range(s->fleet, first, end, err);
    if (st) return st;
    s->lane_first = first;
    s->lane_end = end;
    return SHOAL_OK;
}

void shoal_scn_sim_destroy(shoal_scn_sim *s) {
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
    free(s->follow);
    free(s->grt);
    free(s->rec);
    free(s->alt);
    free(s->thrust);
    if (s->state_log) fclose(s->state_log);
    if (s->events_log) fclose(s->events_log);
    free(s);
}
