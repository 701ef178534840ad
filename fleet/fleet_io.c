/* fleet_io.c — fleet files (YAML): the entries (vehicle file, count, initial-state rule, control
 * schemes, mission) and the run settings. Keys are checked (a typo is an error naming it), every
 * number is range-checked with its file:line:column, angles are degrees in the file and radians
 * inside; units are in the key names and positions NED, north first. The control design, the
 * schedule and the waypoints are read by vehicle/control's readers (the same in every file
 * type). fleet/mixed_fleet.yaml is the documented example.
 */
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fleet_internal.h"
#include "shoal_doc_keys.h"
#include "shoal_limits.h"
#include "shoal_math.h"

/* start: {origin_m: [north, east, depth], spacing_m: [north, east], columns, heading_deg,
 * speed_m_s}: vehicle k in row k / columns (north of origin) and column k % columns (east). */
static shoal_status parse_start(const shoal_doc *doc, const shoal_node *n, shoal_fleet_start *s,
                                shoal_error *err) {
    static const char *const keys[] = {"origin_m",    "spacing_m", "columns",
                                       "heading_deg", "speed_m_s", NULL};
    static const shoal_doc_renamed old[] =
        {{"origin", "origin_m ([north, east, depth] m)"},
         {"spacing", "spacing_m ([between rows (north), between columns (east)] m, north first)"},
         {"heading", "heading_deg (degrees)"},
         {"speed", "speed_m_s (m/s)"},
         {NULL, NULL}};
    shoal_status st = shoal_doc_expect(doc, n, SHOAL_NODE_MAP, "start", err);
    if (!st) st = shoal_doc_check_keys_renamed(doc, n, keys, old, err);
    if (!st && shoal_node_get(n, "origin_m"))
        st = shoal_doc_num_list(doc, n, "origin_m", 1, 3, 3, s->origin_m, NULL, err);
    if (!st && shoal_node_get(n, "origin_m") &&
        !(s->origin_m[2] >= 0.0 && s->origin_m[2] <= SHOAL_DEPTH_MAX_M))
        return shoal_doc_error(doc, shoal_node_get(n, "origin_m"), err, SHOAL_ERR_RANGE,
                               "start.origin_m: depth must be in [0, 1000] m (got %g)",
                               s->origin_m[2]);
    if (!st && shoal_node_get(n, "spacing_m")) {
        double ne[2]; /* the file's [north, east]; shoal_fleet_start keeps [east, north] */
        st = shoal_doc_num_list(doc, n, "spacing_m", 1, 2, 2, ne, NULL, err);
        if (!st && !(ne[0] >= 0.0 && ne[1] >= 0.0))
            return shoal_doc_error(doc, shoal_node_get(n, "spacing_m"), err, SHOAL_ERR_RANGE,
                                   "start.spacing_m must be >= 0 m (got [%g, %g])", ne[0], ne[1]);
        if (!st) {
            s->spacing_m[0] = ne[1];
            s->spacing_m[1] = ne[0];
        }
    }
    double v = s->columns, hd = s->heading_rad / SHOAL_DEG_TO_RAD;
    if (!st) st = shoal_doc_num(doc, n, "columns", 0, v, SHOAL_INTERVAL, 0, 1e6, &v, NULL, err);
    if (!st && v != floor(v))
        return shoal_doc_error(doc, shoal_node_get(n, "columns"), err, SHOAL_ERR_RANGE,
                               "start.columns must be a whole number (got %g)", v);
    s->columns = (unsigned)v;
    if (!st)
        st = shoal_doc_num(doc, n, "heading_deg", 0, hd, SHOAL_INTERVAL, -360, 360, &hd, NULL, err);
    s->heading_rad = hd * SHOAL_DEG_TO_RAD;
    if (!st)
        st = shoal_doc_num(doc, n, "speed_m_s", 0, s->speed_m_s, SHOAL_INTERVAL, 0,
                           SHOAL_SPEED_MAX_M_S, &s->speed_m_s, NULL, err);
    return st;
}

shoal_status shoal_fleet_kind_of(const shoal_doc *doc, const shoal_node *n,
                                 const shoal_vehicle_def *v, int *surface, shoal_error *err) {
    int k = v->surface;
    if (n) {
        shoal_status st = shoal_vehicle_kind_from_node(doc, n, &k, err);
        if (st) return st;
        if (!k && v->surface)
            return shoal_doc_error(doc, n, err, SHOAL_ERR_INVALID,
                                   "field 'kind': auv, but vehicle '%s' is a surface craft (%s "
                                   "says kind: surface); leave the key out or say surface",
                                   v->name, v->source[0] ? v->source : "its definition");
    }
    *surface = k;
    return SHOAL_OK;
}

/* The depth law a control: map names explicitly (control.depth or control.scheme.depth). */
static const shoal_node *depth_law_node(const shoal_node *control) {
    if (!control || shoal_node_kind(control) != SHOAL_NODE_MAP) return NULL;
    const shoal_node *d = shoal_node_get(control, "depth");
    const shoal_node *sn = shoal_node_get(control, "scheme");
    if (!d && sn && shoal_node_kind(sn) == SHOAL_NODE_MAP) d = shoal_node_get(sn, "depth");
    return d;
}

shoal_status shoal_fleet_surface_control_check(const shoal_doc *doc, const shoal_node *control,
                                               shoal_error *err) {
    const shoal_node *d = depth_law_node(control);
    const char *t = d ? shoal_node_text(d) : NULL;
    if (d && !(t && !strcmp(t, "off")))
        return shoal_doc_error(doc, d, err, SHOAL_ERR_INVALID,
                               "field 'depth': a surface vehicle (kind: surface) has no depth "
                               "loop to run (it is held at z = 0); leave the key out or say off");
    return SHOAL_OK;
}

void shoal_fleet_make_surface(shoal_vehicle_def *vehicle, shoal_ctrl_config *control) {
    vehicle->surface = 1;
    control->scheme[SHOAL_CTRL_DEPTH] = SHOAL_CTRL_OFF;
}

static shoal_status parse_entry(const shoal_doc *doc, const shoal_node *n, const char *base_dir,
                                shoal_fleet_entry *e, shoal_error *err) {
    static const char *const keys[] = {"vehicle",   "count",      "start", "control", "schedule",
                                       "waypoints", "navigation", "kind",  NULL};
    shoal_status st = shoal_doc_expect(doc, n, SHOAL_NODE_MAP, "entry", err);
    if (!st) st = shoal_doc_check_keys(doc, n, keys, err);
    if (st) return st;
    shoal_fleet_entry_default(e);
    const shoal_node *vn = shoal_node_get(n, "vehicle");
    if (!vn) return shoal_doc_error(doc, n, err, SHOAL_ERR_MISSING, "entry: missing 'vehicle'");
    if (shoal_node_kind(vn) == SHOAL_NODE_SCALAR) {
        char path[1024];
        st = shoal_path_join(doc, vn, base_dir, shoal_node_text(vn), path, sizeof path, err);
        if (!st) st = shoal_vehicle_def_load(path, &e->vehicle, err);
    } else {
        st = shoal_vehicle_def_from_node(doc, vn, base_dir, &e->vehicle, err);
    }
    if (st) return st;
    double c = 1;
    st = shoal_doc_num(doc, n, "count", 0, 1, SHOAL_INTERVAL, 1, 1e8, &c, NULL, err);
    if (!st && c != floor(c))
        return shoal_doc_error(doc, shoal_node_get(n, "count"), err, SHOAL_ERR_RANGE,
                               "count must be a whole number (got %g)", c);
    e->count = (unsigned)c;
    if (!st && shoal_node_get(n, "start"))
        st = parse_start(doc, shoal_node_get(n, "start"), &e->start, err);
    if (!st && shoal_node_get(n, "control"))
        st = shoal_ctrl_config_from_node(doc, shoal_node_get(n, "control"), &e->control, err);
    if (!st && shoal_node_get(n, "navigation")) {
        const shoal_node *nn = shoal_node_get(n, "navigation");
        unsigned has = 0;
        for (size_t m = 0; m < e->vehicle.nmod; m++) has |= e->vehicle.mods[m].sensors.has;
        st = shoal_nav_from_node(doc, nn, &e->navigation, &e->nav_aiding, err);
        if (!st)
            st = shoal_nav_check_suite(doc, nn, e->navigation, has, e->vehicle.name, err);
    }
    int surface = 0;
    if (!st) st = shoal_fleet_kind_of(doc, shoal_node_get(n, "kind"), &e->vehicle, &surface, err);
    if (st) return st;
    if (surface) { /* on the surface whatever start.origin_m says; its depth loop off */
        if ((st = shoal_fleet_surface_control_check(doc, shoal_node_get(n, "control"), err)))
            return st;
        shoal_fleet_make_surface(&e->vehicle, &e->control);
        e->start.origin_m[2] = 0.0;
    }
    const shoal_node *sn = shoal_node_get(n, "schedule"), *wn = shoal_node_get(n, "waypoints");
    if (sn && wn)
        return shoal_doc_error(doc, wn, err, SHOAL_ERR_INVALID,
                               "entry: give a schedule or waypoints, not both");
    if (sn) {
        e->mission.kind = SHOAL_FLEET_SCHEDULE;
        st = shoal_ctrl_schedule_from_node(doc, sn, NULL, SHOAL_DURATION_MAX_S,
                                           &e->mission.schedule, err);
    } else if (wn) {
        e->mission.kind = SHOAL_FLEET_WAYPOINTS;
        st = shoal_ctrl_mission_from_node(doc, wn, NAN, &e->mission.waypoints, &e->mission.relative,
                                          err);
    } else {
        /* Hold the start: its speed, depth and heading. */
        e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){e->start.speed_m_s, e->start.origin_m[2],
                                                          e->start.heading_rad};
    }
    return st;
}

shoal_status shoal_fleet_def_load(const char *path, shoal_fleet_def *out, shoal_error *err) {
    static const char *const keys[] = {"fleet",         "description", "dt_s",  "duration_s",
                                       "control_every", "threads",     "block", "isa",
                                       "log",           "entries",     NULL};
    static const shoal_doc_renamed old[] = {{"dt", "dt_s (seconds)"},
                                            {"duration", "duration_s (seconds)"},
                                            {NULL, NULL}};
    shoal_doc *doc = NULL;
    shoal_status st = shoal_doc_load(path, &doc, err);
    if (st) return st;
    char dir[1024];
    if ((st = shoal_path_dir(path, dir, sizeof dir, err))) {
        shoal_doc_free(doc);
        return st;
    }
    const char *base_dir = dir;
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    snprintf(def.source, sizeof def.source, "%s", path);
    shoal_fleet_entry *e = NULL;
    const shoal_node *root = shoal_doc_root(doc);
    st = shoal_doc_expect(doc, root, SHOAL_NODE_MAP, "fleet file", err);
    if (!st) st = shoal_doc_check_keys_renamed(doc, root, keys, old, err);
    if (!st) st = shoal_doc_str(doc, root, "fleet", 1, NULL, def.name, sizeof def.name, err);
    if (!st)
        st = shoal_doc_num(doc, root, "dt_s", 0, def.dt_s, SHOAL_INTERVAL, 1e-4, 1.0, &def.dt_s,
                           NULL, err);
    if (!st)
        st = shoal_doc_num(doc, root, "duration_s", 0, def.duration_s, SHOAL_INTERVAL, 0,
                           SHOAL_DURATION_MAX_S, &def.duration_s, NULL, err);
    double v;
    if (!st) {
        v = def.control_every;
        st = shoal_doc_num(doc, root, "control_every", 0, v, SHOAL_INTERVAL, 1, 1e6, &v, NULL, err);
        def.control_every = (unsigned)v;
    }
    if (!st) {
        v = def.threads;
        st = shoal_doc_num(doc, root, "threads", 0, v, SHOAL_INTERVAL, 0, 1024, &v, NULL, err);
        def.threads = (unsigned)v;
    }
    if (!st) {
        v = def.block;
        st = shoal_doc_num(doc, root, "block", 0, v, SHOAL_INTERVAL, 8, 4096, &v, NULL, err);
        if (!st && (v != floor(v) || (unsigned)v % 8))
            st = shoal_doc_error(doc, shoal_node_get(root, "block"), err, SHOAL_ERR_RANGE,
                                 "block must be a multiple of 8 (got %g)", v);
        def.block = (unsigned)v;
    }
    if (!st && shoal_node_get(root, "isa")) {
        const shoal_node *in = shoal_node_get(root, "isa");
        const char *t = shoal_node_text(in);
        int found = -1;
        for (int k = SHOAL_FLEET_ISA_AUTO; t && k <= SHOAL_FLEET_ISA_AVX512; k++)
            if (!strcmp(t, shoal_fleet_isa_name((shoal_fleet_isa)k))) found = k;
        if (found < 0)
            st = shoal_doc_error(doc, in, err, SHOAL_ERR_UNKNOWN,
                                 "isa: unknown '%s' (auto, sse2, avx2, avx512)", t ? t : "");
        else
            def.isa = (shoal_fleet_isa)found;
    }
    if (!st && shoal_node_get(root, "log")) {
        static const char *const lkeys[] = {"every_s", "vehicles", NULL};
        static const shoal_doc_renamed lold[] = {{"every", "every_s (seconds)"}, {NULL, NULL}};
        const shoal_node *ln = shoal_node_get(root, "log");
        st = shoal_doc_expect(doc, ln, SHOAL_NODE_MAP, "log", err);
        if (!st) st = shoal_doc_check_keys_renamed(doc, ln, lkeys, lold, err);
        if (!st)
            st = shoal_doc_num(doc, ln, "every_s", 0, def.log_every_s, SHOAL_NONNEG, 0, 0,
                               &def.log_every_s, NULL, err);
        if (!st) {
            v = def.log_vehicles;
            st = shoal_doc_num(doc, ln, "vehicles", 0, v, SHOAL_INTERVAL, 0, 1e9, &v, NULL, err);
            def.log_vehicles = (unsigned)v;
        }
    }
    const shoal_node *en = st ? NULL : shoal_node_get(root, "entries");
    if (!st && !en) st = shoal_doc_error(doc, root, err, SHOAL_ERR_MISSING, "missing 'entries'");
    if (!st) st = shoal_doc_expect(doc, en, SHOAL_NODE_SEQ, "entries", err);
    if (!st && shoal_node_size(en) == 0)
        st = shoal_doc_error(doc, en, err, SHOAL_ERR_MISSING, "entries: none given");
    if (!st) {
        e = calloc(shoal_node_size(en), sizeof *e);
        if (!e) st = shoal_error_set(err, SHOAL_ERR_NOMEM, path, 0, 0, "out of memory");
    }
    size_t total = 0;
    for (size_t k = 0; !st && k < shoal_node_size(en); k++) {
        st = parse_entry(doc, shoal_node_at(en, k), base_dir, &e[k], err);
        total += st ? 0 : e[k].count;
        if (!st && total > (size_t)UINT32_MAX)
            st = shoal_doc_error(doc, shoal_node_at(en, k), err, SHOAL_ERR_RANGE,
                                 "more than 2^32 vehicles in all");
    }
    if (!st) {
        def.entries = e;
        def.nentries = shoal_node_size(en);
        *out = def;
    } else {
        free(e);
    }
    shoal_doc_free(doc);
    return st;
}
