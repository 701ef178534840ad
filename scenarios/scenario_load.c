/* scenario_load.c — a scenario file into a shoal_scn_def, through the shoal_doc getters (only
 * modules/base/doc.c includes <yaml.h>). Every key is checked against the list its map allows, every
 * number against its physical range; each error names file:line:column, the field and the value
 * (CONTRIBUTING.md §6, §11). Angles are degrees in the file, radians inside. scenarios/README.md
  * lists
 * every key with its unit and default.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shoal_doc_keys.h"
#include "shoal_scenario.h"
#include "shoal_math.h"
#include "shoal_limits.h"

/* FNV-1a 64 of a file's bytes (0 if it cannot be read). */
static uint64_t file_hash(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    uint64_t h = SHOAL_FNV1A64_INIT;
    int c;
    while ((c = fgetc(f)) != EOF) h = shoal_fnv1a64_byte(h, (unsigned char)c);
    fclose(f);
    return h;
}

/* ---------------------------------------------------------------- small getters */

typedef struct ld {
    const shoal_doc *doc;
    const char *dir; /* the scenario's folder */
    shoal_error *err;
    shoal_geo *geo; /* the scenario's origin, once read (positions given in degrees) */
} ld;

static shoal_status num(ld *L, const shoal_node *m, const char *key, int req, double def,
                        shoal_range r, double lo, double hi, double *out) {
    return shoal_doc_num(L->doc, m, key, req, def, r, lo, hi, out, NULL, L->err);
}

/* A whole number in [lo, hi]. */
static shoal_status whole(ld *L, const shoal_node *m, const char *key, int req, double def,
                          double lo, double hi, double *out) {
    shoal_status st = num(L, m, key, req, def, SHOAL_INTERVAL, lo, hi, out);
    if (st) return st;
    if (*out != floor(*out))
        return shoal_doc_error(L->doc, shoal_node_get(m, key), L->err, SHOAL_ERR_RANGE,
                               "field '%s': must be a whole number (got %g)", key, *out);
    return SHOAL_OK;
}

static shoal_status expect(ld *L, const shoal_node *n, shoal_node_type k, const char *what) {
    return shoal_doc_expect(L->doc, n, k, what, L->err);
}

static shoal_status keys(ld *L, const shoal_node *m, const char *const *allowed) {
    return shoal_doc_check_keys(L->doc, m, allowed, L->err);
}

static shoal_status err_at(ld *L, const shoal_node *n, shoal_status code, const char *fmt,
                           const char *a, const char *b) {
    return shoal_doc_error(L->doc, n, L->err, code, fmt, a, b);
}

/* A point [x, y] or [x, y, z] (z NaN when absent). */
/* How far north or east of the origin a scenario may place anything: 10 000 km, a quarter of
 * the Earth's circumference; a flat local NED frame means nothing beyond. */

/* Horizontal coordinates list[from..from+n) within ±SHOAL_COORD_MAX_M. */
static shoal_status horizontal(ld *L, const shoal_node *list, const char *what, const double *v,
                               size_t n) {
    for (size_t i = 0; i < n; i++)
        if (!(fabs(v[i]) <= SHOAL_COORD_MAX_M))
            return shoal_doc_error(L->doc, shoal_node_at(list, i), L->err, SHOAL_ERR_RANGE,
                                   "field '%s': must be within ±%g m of the origin (got %g)", what,
                                   SHOAL_COORD_MAX_M, v[i]);
    return SHOAL_OK;
}

static shoal_status point(ld *L, const shoal_node *n, const char *what, int allow2, double out[3]) {
    shoal_status st = expect(L, n, SHOAL_NODE_SEQ, what);
    if (st) return st;
    const size_t k = shoal_node_size(n);
    if (!((allow2 && k == 2) || k == 3))
        return shoal_doc_error(L->doc, n, L->err, SHOAL_ERR_RANGE,
                               "field '%s': must be %s (got %zu numbers)", what,
                               allow2 ? "[x, y] or [x, y, z]" : "[x, y, z]", k);
    out[2] = NAN;
    for (size_t i = 0; i < k; i++) {
        st = shoal_doc_number(L->doc, shoal_node_at(n, i), what, &out[i], L->err);
        if (st) return st;
        if (i < 2 && !(fabs(out[i]) <= SHOAL_COORD_MAX_M))
            return shoal_doc_error(L->doc, shoal_node_at(n, i), L->err, SHOAL_ERR_RANGE,
                                   "field '%s': %s must be within ±%g m of the origin (got %g)",
                                   what, i ? "y (east)" : "x (north)", SHOAL_COORD_MAX_M, out[i]);
    }
    return SHOAL_OK;
}

/* Exactly one of the listed keys present in m; *which = its index. */
static shoal_status one_of(ld *L, const shoal_node *m, const char *const *names, const char *what,
                           int *which) {
    *which = -1;
    for (int i = 0; names[i]; i++) {
        if (!shoal_node_get(m, names[i])) continue;
        if (*which >= 0)
            return shoal_doc_error(L->doc, shoal_node_get(m, names[i]), L->err, SHOAL_ERR_INVALID,
                                   "%s: give one of '%s' and '%s', not both", what, names[*which],
                                   names[i]);
        *which = i;
    }
    return SHOAL_OK;
}

/* A name made of letters, digits, '_' and '-' (vehicle names are "group.k"). */
static int good_name(const char *s) {
    if (!s[0]) return 0;
    for (; *s; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_' || *s == '-')) return 0;
    return 1;
}

/* A file the scenario names could not be read: say so at the scenario's key (an error inside a
 * file that was read keeps that file's own position). */
static shoal_status file_error(ld *L, const shoal_node *at, const char *key, shoal_status st) {
    if (st != SHOAL_ERR_IO) return st;
    char inner[700];
    shoal_error_format(L->err, inner, sizeof inner);
    return shoal_doc_error(L->doc, at, L->err, st, "field '%s': %s", key, inner);
}

/* ---------------------------------------------------------------- origin */

/* The scenario's place on the globe: its own `origin:` or its world's. Both may be given only
 * when they are the same point (two origins would place every position twice). */
static shoal_status load_origin(ld *L, const shoal_node *on, shoal_scn_def *d) {
    shoal_geo_origin mine;
    shoal_geo_origin_default(&mine);
    shoal_status st;
    if (on && (st = shoal_geo_origin_from_node(L->doc, on, &mine, L->err))) return st;
    const shoal_geo_origin *w = d->world ? &d->world->origin : NULL;
    if (on && w && w->set &&
        (mine.lat_deg != w->lat_deg || mine.lon_deg != w->lon_deg || mine.alt_m != w->alt_m))
        return shoal_doc_error(L->doc, on, L->err, SHOAL_ERR_INVALID,
                               "field 'origin': (%.9g°, %.9g°, %g m) differs from the world's "
                               "origin (%.9g°, %.9g°, %g m); give one",
                               mine.lat_deg, mine.lon_deg, mine.alt_m, w->lat_deg, w->lon_deg,
                               w->alt_m);
    d->origin = on ? mine : (w ? *w : mine);
    if (d->world && !d->world->origin.set) d->world->origin = d->origin; /* a raster needs it */
    if (d->origin.set) { /* PROJ must accept it now, not at the first log row */
        shoal_error pe;
        if ((st = shoal_geo_create(&d->origin, &L->geo, &pe))) {
            const shoal_node *at = on ? on : shoal_node_get(shoal_doc_root(L->doc), "world");
            return shoal_doc_error(L->doc, at, L->err, st, "field 'origin': %s", pe.msg);
        }
    }
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- world */

static shoal_status load_world(ld *L, const shoal_node *wn, shoal_scn_def *d) {
    shoal_status st;
    shoal_doc *wdoc = NULL;
    const shoal_doc *doc = L->doc;
    const shoal_node *map = wn;
    char wdir[SHOAL_SCN_PATH_MAX];
    snprintf(wdir, sizeof wdir, "%s", L->dir);
    if (shoal_node_kind(wn) == SHOAL_NODE_SCALAR) {
        char path[SHOAL_SCN_PATH_MAX];
        if (!shoal_node_text(wn)[0])
            return err_at(L, wn, SHOAL_ERR_RANGE, "field '%s': empty file name%s", "world", "");
        if ((st = shoal_path_join(L->doc, wn, L->dir, shoal_node_text(wn), path, sizeof path,
                                  L->err)))
            return st;
        if ((st = shoal_doc_load(path, &wdoc, L->err))) return file_error(L, wn, "world", st);
        doc = wdoc;
        map = shoal_doc_root(wdoc);
        if ((st = shoal_path_dir(path, wdir, sizeof wdir, L->err))) {
            shoal_doc_free(wdoc);
            return st;
        }
    } else if ((st = expect(L, wn, SHOAL_NODE_MAP, "world"))) {
        return st;
    }
    d->world = calloc(1, sizeof *d->world);
    if (!d->world) {
        st = shoal_error_set(L->err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto out;
    }
    if ((st = shoal_world_def_from_node(doc, map, wdir, d->world, L->err))) goto out;
    const shoal_node *cn = shoal_node_get(map, "current");
    if (cn && (st = shoal_world_current_from_node(doc, cn, wdir, &d->current, L->err))) goto out;
    d->has_world = 1;
out:
    shoal_doc_free(wdoc);
    return st;
}

/* ---------------------------------------------------------------- vehicle */

/* The catalogue files a vehicle map names (scalar or list), resolved against dir. */
static shoal_status vehicle_catalogues(const shoal_doc *doc, const shoal_node *vmap,
                                       const char *dir, shoal_scn_vdef *g, shoal_error *err) {
    const shoal_node *cn = shoal_node_get(vmap, "catalogue");
    g->ncatalogues = 0;
    if (!cn) return SHOAL_OK;
    if (shoal_node_kind(cn) == SHOAL_NODE_SCALAR) {
        g->ncatalogues = 1;
        return shoal_path_join(doc, cn, dir, shoal_node_text(cn), g->catalogues[0],
                               sizeof g->catalogues[0], err);
    }
    for (size_t i = 0; i < shoal_node_size(cn) && g->ncatalogues < SHOAL_SCN_MAX_CATALOGUES; i++) {
        const char *t = shoal_node_text(shoal_node_at(cn, i));
        if (!t) continue;
        shoal_status st = shoal_path_join(doc, shoal_node_at(cn, i), dir, t,
                                          g->catalogues[g->ncatalogues++], sizeof g->catalogues[0],
                                          err);
        if (st) return st;
    }
    return SHOAL_OK;
}

static shoal_status load_vehicle(ld *L, const shoal_node *vn, shoal_scn_vdef *g) {
    shoal_status st;
    if (shoal_node_kind(vn) == SHOAL_NODE_SCALAR) {
        char path[SHOAL_SCN_PATH_MAX], vdir[SHOAL_SCN_PATH_MAX];
        if (!shoal_node_text(vn)[0])
            return err_at(L, vn, SHOAL_ERR_RANGE, "field '%s': empty file name%s", "vehicle", "");
        if ((st = shoal_path_join(L->doc, vn, L->dir, shoal_node_text(vn), path, sizeof path,
                                  L->err)))
            return st;
        shoal_doc *vdoc = NULL;
        if ((st = shoal_doc_load(path, &vdoc, L->err))) return file_error(L, vn, "vehicle", st);
        st = shoal_path_dir(path, vdir, sizeof vdir, L->err);
        if (!st)
            st = shoal_vehicle_def_from_node(vdoc, shoal_doc_root(vdoc), vdir, &g->def, L->err);
        if (!st) st = vehicle_catalogues(vdoc, shoal_doc_root(vdoc), vdir, g, L->err);
        shoal_doc_free(vdoc);
        snprintf(g->source, sizeof g->source, "%s", path);
        return st;
    }
    if ((st = expect(L, vn, SHOAL_NODE_MAP, "vehicle"))) return st;
    if ((st = shoal_vehicle_def_from_node(L->doc, vn, L->dir, &g->def, L->err))) return st;
    if ((st = vehicle_catalogues(L->doc, vn, L->dir, g, L->err))) return st;
    snprintf(g->source, sizeof g->source, "inline");
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- placement, control */

static shoal_status load_placement(ld *L, const shoal_node *pn, uint64_t seed, const char *group,
                                   shoal_scn_placement *p) {
    static const char *const kinds[] = {"at", "line", "grid", "random", NULL};
    shoal_status st;
    memset(p, 0, sizeof *p);
    p->seed = seed;
    if ((st = keys(L, pn, kinds))) return st;
    int k;
    if ((st = one_of(L, pn, kinds, "placement", &k))) return st;
    if (k < 0)
        return err_at(L, pn, SHOAL_ERR_MISSING, "placement: give one of %s%s",
                      "'at', 'line', 'grid', 'random'", "");
    p->kind = (shoal_scn_placement_kind)k;
    const shoal_node *m = shoal_node_get(pn, kinds[k]);
    if (k == SHOAL_SCN_PLACE_AT) {
        double v[3];
        if ((st = point(L, m, "at", 0, v))) return st;
        memcpy(p->origin_m, v, sizeof v);
    } else if ((st = expect(L, m, SHOAL_NODE_MAP, kinds[k]))) {
        return st;
    } else if (k == SHOAL_SCN_PLACE_LINE) {
        static const char *const lk[] = {"origin_m", "spacing_m", "bearing_deg", NULL};
        double b = 90.0;
        if ((st = keys(L, m, lk)) ||
            (st = shoal_doc_num_list(L->doc, m, "origin_m", 1, 3, 3, p->origin_m, NULL, L->err)) ||
            (st = num(L, m, "spacing_m", 1, 0, SHOAL_POSITIVE, 0, 0, &p->spacing_m[0])) ||
            (st = num(L, m, "bearing_deg", 0, 90.0, SHOAL_ANY, 0, 0, &b)) ||
            (st = horizontal(L, shoal_node_get(m, "origin_m"), "origin_m", p->origin_m, 2)))
            return st;
        if (!(p->spacing_m[0] <= SHOAL_COORD_MAX_M))
            return shoal_doc_error(L->doc, shoal_node_get(m, "spacing_m"), L->err, SHOAL_ERR_RANGE,
                                   "field 'spacing_m': must be at most %g m (got %g)",
                                   SHOAL_COORD_MAX_M, p->spacing_m[0]);
        p->bearing_rad = b * SHOAL_DEG_TO_RAD;
    } else if (k == SHOAL_SCN_PLACE_GRID) {
        static const char *const gk[] = {"origin_m", "spacing_m", "columns", NULL};
        double c;
        if ((st = keys(L, m, gk)) ||
            (st = shoal_doc_num_list(L->doc, m, "origin_m", 1, 3, 3, p->origin_m, NULL, L->err)) ||
            (st = shoal_doc_num_list(L->doc, m, "spacing_m", 1, 2, 2, p->spacing_m, NULL,
                                     L->err)) ||
            (st = whole(L, m, "columns", 1, 0, 1, 1e7, &c)) ||
            (st = horizontal(L, shoal_node_get(m, "origin_m"), "origin_m", p->origin_m, 2)) ||
            (st = horizontal(L, shoal_node_get(m, "spacing_m"), "spacing_m", p->spacing_m, 2)))
            return st;
        if (!(p->spacing_m[0] != 0 && p->spacing_m[1] != 0))
            return shoal_doc_error(L->doc, shoal_node_get(m, "spacing_m"), L->err, SHOAL_ERR_RANGE,
                                   "field 'spacing_m': both spacings must be non-zero (negative "
                                   "goes south / west) (got [%g, %g])",
                                   p->spacing_m[0], p->spacing_m[1]);
        p->columns = (unsigned)c;
    } else {
        static const char *const rk[] = {"box_m", "depth_m", "min_separation_m", "seed", NULL};
        double s = (double)(seed & ((1ULL << 53) - 1));
        if ((st = keys(L, m, rk)) ||
            (st = shoal_doc_num_list(L->doc, m, "box_m", 1, 4, 4, p->box_m, NULL, L->err)) ||
            (st = num(L, m, "depth_m", 1, 0, SHOAL_INTERVAL, 0, SHOAL_DEPTH_MAX_M, &p->depth_m)) ||
            (st = num(L, m, "min_separation_m", 0, 0, SHOAL_NONNEG, 0, 0, &p->min_separation_m)) ||
            (st = whole(L, m, "seed", 0, s, 0, 9007199254740992.0, &s)) ||
            (st = horizontal(L, shoal_node_get(m, "box_m"), "box_m", p->box_m, 4)))
            return st;
        if (!(p->box_m[1] > p->box_m[0] && p->box_m[3] > p->box_m[2]))
            return shoal_doc_error(L->doc, shoal_node_get(m, "box_m"), L->err, SHOAL_ERR_RANGE,
                                   "field 'box_m': must be [x_min, x_max, y_min, y_max] with min "
                                   "< max (got [%g, %g, %g, %g])",
                                   p->box_m[0], p->box_m[1], p->box_m[2], p->box_m[3]);
        p->seed = (uint64_t)s;
        p->origin_m[2] = p->depth_m;
    }
    if (p->origin_m[2] < 0 || p->origin_m[2] > 1000)
        return shoal_doc_error(L->doc, m, L->err, SHOAL_ERR_RANGE,
                               "%s: the start depth must be in [0, 1000] m (got %g: group '%s' "
                               "would start %s)",
                               kinds[k], p->origin_m[2], group,
                               p->origin_m[2] < 0 ? "above the sea surface" : "too deep");
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- missions */

/* A point given on the globe, [lat_deg, lon_deg] or [lat_deg, lon_deg, z] (z as the metric
 * form's third number), into NED x, y (and z, NaN when absent) through the scenario's origin. */
static shoal_status latlon_point(ld *L, const shoal_node *n, const char *what, double out[3]) {
    shoal_status st = point(L, n, what, 1, out);
    if (st) return st;
    if (!L->geo)
        return shoal_doc_error(L->doc, n, L->err, SHOAL_ERR_MISSING,
                               "field '%s': a position in degrees needs the scenario's origin "
                               "(origin: {lat_deg, lon_deg})",
                               what);
    double ned[3];
    shoal_error ge;
    if (!(fabs(out[0]) <= 90.0) || !(fabs(out[1]) <= 180.0) ||
        shoal_geo_from_wgs84(L->geo, out[0], out[1], 0.0, ned, &ge) != SHOAL_OK)
        return shoal_doc_error(L->doc, n, L->err, SHOAL_ERR_RANGE,
                               "field '%s': [lat_deg, lon_deg] must be a latitude in [-90, 90] "
                               "and a longitude in [-180, 180] (got [%g, %g])",
                               what, out[0], out[1]);
    out[0] = ned[0];
    out[1] = ned[1];
    return SHOAL_OK;
}

static shoal_status load_polygon(ld *L, const shoal_node *m, shoal_scn_mission_def *md) {
    const shoal_node *pm = shoal_node_get(m, "polygon_m"), *pd = shoal_node_get(m, "polygon_deg");
    const shoal_node *pn = pm ? pm : pd;
    const int deg = !pm && pd;
    shoal_status st;
    if (pm && pd)
        return err_at(L, pd, SHOAL_ERR_INVALID,
                      "field 'polygon_deg': give the polygon once, polygon_m or polygon_deg%s%s",
                      "", "");
    if (!pn)
        return err_at(L, m, SHOAL_ERR_MISSING, "missing required field '%s'%s", "polygon_m",
                      " (or polygon_deg, in degrees)");
    if ((st = expect(L, pn, SHOAL_NODE_SEQ, deg ? "polygon_deg" : "polygon_m"))) return st;
    const size_t n = shoal_node_size(pn);
    if (n < 3 || n > SHOAL_SCN_MAX_POLY)
        return shoal_doc_error(L->doc, pn, L->err, SHOAL_ERR_RANGE,
                               "field 'polygon_m': needs 3 to %d vertices [x, y] (got %zu)",
                               SHOAL_SCN_MAX_POLY, n);
    for (size_t i = 0; i < n; i++) {
        double v[3];
        if ((st = deg ? latlon_point(L, shoal_node_at(pn, i), "polygon_deg", v)
                      : point(L, shoal_node_at(pn, i), "polygon_m vertex", 1, v)))
            return st;
        if (!isnan(v[2]))
            return err_at(L, shoal_node_at(pn, i), SHOAL_ERR_RANGE,
                          "field 'polygon_m': each vertex is [x, y] (got 3 numbers)%s%s", "", "");
        md->poly_m[i][0] = v[0];
        md->poly_m[i][1] = v[1];
    }
    md->npoly = n;
    if (!(shoal_scn_polygon_area(n, (const double(*)[2])md->poly_m) > 1.0))
        return err_at(L, pn, SHOAL_ERR_RANGE,
                      "field 'polygon_m': the polygon has no area (vertices on a line?)%s%s", "",
                      "");
    return SHOAL_OK;
}

static shoal_status load_lanes(ld *L, const shoal_node *m, shoal_scn_mission_def *md) {
    shoal_status st;
    double h = 0;
    if ((st = num(L, m, "overlap", 0, 0.1, SHOAL_INTERVAL, 0.0, 0.9, &md->overlap)) ||
        (st = num(L, m, "lane_spacing_m", 0, 0, SHOAL_NONNEG, 0, 0, &md->lane_spacing_m)) ||
        (st = num(L, m, "lane_heading_deg", 0, 0, SHOAL_ANY, 0, 0, &h)) ||
        (st = num(L, m, "run_in_m", 0, 20.0, SHOAL_INTERVAL, 0, 1000, &md->run_in_m)))
        return st;
    md->lane_heading_rad = h * SHOAL_DEG_TO_RAD;
    return load_polygon(L, m, md);
}

static shoal_status load_legs(ld *L, const shoal_node *m, shoal_scn_mission_def *md) {
    const shoal_node *ln = shoal_node_get(m, "legs");
    shoal_status st;
    if (!ln) return err_at(L, m, SHOAL_ERR_MISSING, "missing required field '%s'%s", "legs", "");
    if ((st = expect(L, ln, SHOAL_NODE_SEQ, "legs"))) return st;
    const size_t n = shoal_node_size(ln);
    if (n < 1 || n > SHOAL_CTRL_MAX_SEGMENTS)
        return shoal_doc_error(L->doc, ln, L->err, SHOAL_ERR_RANGE,
                               "field 'legs': needs 1 to %d legs (got %zu)",
                               SHOAL_CTRL_MAX_SEGMENTS, n);
    for (size_t i = 0; i < n; i++) {
        static const char *const lk[] = {"duration_s", "speed_m_s", "depth_m", "heading_deg", NULL};
        const shoal_node *it = shoal_node_at(ln, i);
        double *g = md->leg_m[i];
        double h = 0;
        if ((st = expect(L, it, SHOAL_NODE_MAP, "leg")) || (st = keys(L, it, lk)) ||
            (st = num(L, it, "duration_s", 1, 0, SHOAL_POSITIVE, 0, 0, &g[0])) ||
            (st = num(L, it, "speed_m_s", 0, md->speed_m_s, SHOAL_INTERVAL, 0, SHOAL_SPEED_MAX_M_S,
                      &g[1])) ||
            (st = num(L, it, "depth_m", 0, md->depth_m, SHOAL_INTERVAL, -1, SHOAL_DEPTH_MAX_M,
                      &g[2])) ||
            (st = num(L, it, "heading_deg", 0, 0, SHOAL_ANY, 0, 0, &h)))
            return st;
        if (shoal_node_get(it, "depth_m") && g[2] < 0)
            return shoal_doc_error(L->doc, shoal_node_get(it, "depth_m"), L->err, SHOAL_ERR_RANGE,
                                   "field 'depth_m': must be in [0, 1000] (got %g)", g[2]);
        g[3] = h * SHOAL_DEG_TO_RAD;
    }
    md->nlegs = n;
    return SHOAL_OK;
}

/* The keys and values every mission kind shares, read before the kind's own. */
static shoal_status read_mission_common(ld *L, const shoal_node *m, shoal_scn_group *g, int kind) {
    shoal_scn_mission_def *md = &g->mission;
    shoal_status st;
    md->kind = (shoal_scn_mission_kind)kind;
    md->line = shoal_node_line(m);
    md->column = shoal_node_column(m);
    if ((st = num(L, m, "speed_m_s", 0, g->speed_m_s, SHOAL_INTERVAL, 0.1, SHOAL_SPEED_MAX_M_S,
                  &md->speed_m_s)) ||
        (st = num(L, m, "depth_m", 0, -1.0, SHOAL_INTERVAL, 0, SHOAL_DEPTH_MAX_M, &md->depth_m)) ||
        (st = num(L, m, "altitude_m", 0, 0, SHOAL_INTERVAL, 0, SHOAL_DEPTH_MAX_M,
                  &md->altitude_m)) ||
        (st = num(L, m, "lookahead_m", 0, 10.0, SHOAL_INTERVAL, 0.5, 1000, &md->lookahead_m)) ||
        (st = num(L, m, "accept_m", 0, 5.0, SHOAL_INTERVAL, 0.1, 1000, &md->accept_m)) ||
        (st = num(L, m, "timeout_s", 0, 0, SHOAL_NONNEG, 0, 0, &md->timeout_s)) ||
        /* The depth ramp is the controller's reference shaping; the mission may set its rate. */
        (st = num(L, m, "depth_rate_m_s", 0, g->control.shaping.depth_rate_m_s, SHOAL_INTERVAL,
                  0.01, SHOAL_CTRL_DEPTH_RATE_MAX_M_S, &g->control.shaping.depth_rate_m_s)) ||
        (st = num(L, m, "loiter_radius_m", 0, SHOAL_SCN_LOITER_RADIUS_M, SHOAL_INTERVAL, 1, 10000,
                  &md->loiter_radius_m)) ||
        (st = num(L, m, "energy_reserve_frac", 0, 0, SHOAL_INTERVAL, 0, 0.99,
                  &md->energy_reserve_frac)))
        return st;
    const shoal_node *rn = shoal_node_get(m, "recovery_m");
    if (rn) {
        double p[3];
        if ((st = point(L, rn, "recovery_m", 1, p))) return st;
        if (!isnan(p[2]))
            return err_at(L, rn, SHOAL_ERR_RANGE,
                          "field 'recovery_m': the recovery point is [x, y] (reached at the "
                          "surface)%s%s",
                          "", "");
        if (!(md->energy_reserve_frac > 0))
            return err_at(L, rn, SHOAL_ERR_INVALID,
                          "field 'recovery_m': a recovery point needs energy_reserve_frac > 0%s%s",
                          "", "");
        md->has_recovery = 1;
        md->recovery_m[0] = p[0];
        md->recovery_m[1] = p[1];
    }
    if (!shoal_node_get(m, "depth_m")) md->depth_m = -1.0;
    if (shoal_node_get(m, "depth_m") && shoal_node_get(m, "altitude_m"))
        return err_at(L, shoal_node_get(m, "altitude_m"), SHOAL_ERR_INVALID,
                      "mission: give '%s' or '%s', not both", "depth_m", "altitude_m");
    if (kind == SHOAL_SCN_LEGS && shoal_node_get(m, "altitude_m"))
        return err_at(L, shoal_node_get(m, "altitude_m"), SHOAL_ERR_INVALID,
                      "field 'altitude_m': a legs mission holds depths (the fleet's schedule has "
                      "no altitude); use waypoints with altitude_m%s%s",
                      "", "");
    if (shoal_node_get(m, "altitude_m") && !(md->altitude_m > 0))
        return shoal_doc_error(L->doc, shoal_node_get(m, "altitude_m"), L->err, SHOAL_ERR_RANGE,
                               "field 'altitude_m': must be > 0 (got %g)", md->altitude_m);
    /* Shared by follow and rendezvous. */
    md->speed_min_m_s = 0.5;
    md->speed_max_m_s = 2.5;
    if (kind == SHOAL_SCN_FOLLOW || kind == SHOAL_SCN_RENDEZVOUS) {
        if ((st = num(L, m, "speed_min_m_s", 0, 0.5, SHOAL_INTERVAL, 0.1, SHOAL_SPEED_MAX_M_S,
                      &md->speed_min_m_s)) ||
            (st = num(L, m, "speed_max_m_s", 0, 2.5, SHOAL_INTERVAL, 0.1, SHOAL_SPEED_MAX_M_S,
                      &md->speed_max_m_s)))
            return st;
        if (md->speed_max_m_s < md->speed_min_m_s)
            return shoal_doc_error(L->doc, shoal_node_get(m, "speed_max_m_s"), L->err,
                                   SHOAL_ERR_RANGE,
                                   "field 'speed_max_m_s': must be >= speed_min_m_s (got %g < %g)",
                                   md->speed_max_m_s, md->speed_min_m_s);
    }
    return SHOAL_OK;
}

static shoal_status read_idle(ld *L, const shoal_node *m, shoal_scn_group *g) {
    (void)L;
    (void)m;
    (void)g;
    return SHOAL_OK;
}

static shoal_status read_waypoints(ld *L, const shoal_node *m, shoal_scn_group *g) {
    shoal_scn_mission_def *md = &g->mission;
    shoal_status st;
    const shoal_node *wm = shoal_node_get(m, "waypoints"), *wd = shoal_node_get(m, "waypoints_deg"),
                     *wn = wm ? wm : wd;
    const int deg = !wm && wd;
    if (wm && wd)
        return err_at(L, wd, SHOAL_ERR_INVALID,
                      "field 'waypoints_deg': give the route once, waypoints or "
                      "waypoints_deg%s%s",
                      "", "");
    if (!wn)
        return err_at(L, m, SHOAL_ERR_MISSING, "missing required field '%s'%s", "waypoints",
                      " (or waypoints_deg, in degrees)");
    if ((st = expect(L, wn, SHOAL_NODE_SEQ, deg ? "waypoints_deg" : "waypoints"))) return st;
    const size_t n = shoal_node_size(wn);
    if (n < 1 || n > SHOAL_SCN_MAX_WAYPOINTS)
        return shoal_doc_error(L->doc, wn, L->err, SHOAL_ERR_RANGE,
                               "field 'waypoints': needs 1 to %d waypoints (got %zu)",
                               SHOAL_SCN_MAX_WAYPOINTS, n);
    for (size_t i = 0; i < n; i++) {
        /* [north, east] (the mission's depth or altitude) or [north, east, z] */
        shoal_ctrl_waypoint w;
        if (deg) {
            if ((st = latlon_point(L, shoal_node_at(wn, i), "waypoints_deg", md->wp_m[i])))
                return st;
        } else if ((st = shoal_ctrl_waypoint_from_node(L->doc, shoal_node_at(wn, i), NAN, 0, &w,
                                                       L->err))) {
            return st;
        } else {
            md->wp_m[i][0] = w.x_m;
            md->wp_m[i][1] = w.y_m;
            md->wp_m[i][2] = w.z_m;
        }
        if (!isnan(md->wp_m[i][2]) && !(md->wp_m[i][2] >= 0 && md->wp_m[i][2] <= SHOAL_DEPTH_MAX_M))
            return shoal_doc_error(L->doc, shoal_node_at(wn, i), L->err, SHOAL_ERR_RANGE,
                                   "field 'waypoints': depth or altitude must be in "
                                   "[0, 1000] m (got %g)",
                                   md->wp_m[i][2]);
    }
    md->nwp = n;
    if ((st = shoal_doc_bool(L->doc, m, "relative", 0, 0, &md->relative, L->err))) return st;
    if (deg && md->relative)
        return err_at(L, shoal_node_get(m, "relative"), SHOAL_ERR_INVALID,
                      "field 'relative': waypoints_deg are places on the globe, not offsets "
                      "from each vehicle's start%s%s",
                      "", "");
    return SHOAL_OK;
}

static shoal_status read_survey(ld *L, const shoal_node *m, shoal_scn_group *g) {
    shoal_scn_mission_def *md = &g->mission;
    shoal_status st;
    if ((st = num(L, m, "swath_m", 1, 0, SHOAL_INTERVAL, 0.5, 5000, &md->swath_m)) ||
        (st = num(L, m, "sensor_swath_m", 0, md->swath_m, SHOAL_INTERVAL, 0, 5000,
                  &md->sensor_swath_m)) ||
        (st = load_lanes(L, m, md)))
        return st;
    return SHOAL_OK;
}

static shoal_status read_follow(ld *L, const shoal_node *m, shoal_scn_group *g) {
    shoal_scn_mission_def *md = &g->mission;
    shoal_status st;
    if ((st = shoal_doc_str(L->doc, m, "leader", 1, NULL, md->leader, sizeof md->leader, L->err)) ||
        (st = num(L, m, "settle_s", 0, 60.0, SHOAL_NONNEG, 0, 0, &md->settle_s)) ||
        (st = num(L, m, "lost_after_s", 0, 0, SHOAL_NONNEG, 0, 0, &md->lost_after_s)) ||
        (st = num(L, m, "speed_gain", 0, 0.1, SHOAL_INTERVAL, 0, 10, &md->speed_gain)) ||
        (st = num(L, m, "swath_m", 0, 0, SHOAL_INTERVAL, 0, 5000, &md->swath_m)))
        return st;
    md->follower_cover = md->swath_m > 0;
    const shoal_node *on = shoal_node_get(m, "offset_m");
    if (!on)
        return err_at(L, m, SHOAL_ERR_MISSING, "missing required field '%s'%s", "offset_m", "");
    if ((st = expect(L, on, SHOAL_NODE_SEQ, "offset_m"))) return st;
    const int list = shoal_node_size(on) > 0 &&
                     shoal_node_kind(shoal_node_at(on, 0)) == SHOAL_NODE_SEQ;
    if (!list) {
        if ((st = point(L, on, "offset_m", 0, md->offsets_m[0]))) return st;
        md->noffsets = 1;
        if (g->count > 1)
            return shoal_doc_error(L->doc, on, L->err, SHOAL_ERR_INVALID,
                                   "field 'offset_m': %u followers need a list of %u offsets "
                                   "[[forward, starboard, down], ...] (got one)",
                                   g->count, g->count);
    } else {
        if (shoal_node_size(on) != g->count || g->count > SHOAL_SCN_MAX_FOLLOWERS)
            return shoal_doc_error(L->doc, on, L->err, SHOAL_ERR_RANGE,
                                   "field 'offset_m': one offset per follower, at most %d "
                                   "(count %u, got %zu)",
                                   SHOAL_SCN_MAX_FOLLOWERS, g->count, shoal_node_size(on));
        for (size_t i = 0; i < g->count; i++)
            if ((st = point(L, shoal_node_at(on, i), "offset_m", 0, md->offsets_m[i]))) return st;
        md->noffsets = g->count;
    }
    return SHOAL_OK;
}

static shoal_status read_rendezvous(ld *L, const shoal_node *m, shoal_scn_group *g) {
    shoal_scn_mission_def *md = &g->mission;
    shoal_status st;
    double p[3];
    const shoal_node *pn = shoal_node_get(m, "point_m");
    if (!pn) return err_at(L, m, SHOAL_ERR_MISSING, "missing required field '%s'%s", "point_m", "");
    if ((st = point(L, pn, "point_m", 1, p)) ||
        (st = num(L, m, "time_s", 1, 0, SHOAL_POSITIVE, 0, 0, &md->time_s)) ||
        (st = num(L, m, "depth_step_m", 0, 0, SHOAL_INTERVAL, 0, 100, &md->depth_step_m)))
        return st;
    if (!isnan(p[2]))
        return err_at(L, pn, SHOAL_ERR_RANGE,
                      "field 'point_m': the meeting point is [x, y] (depth from depth_m)%s%s", "",
                      "");
    md->point_m[0] = p[0];
    md->point_m[1] = p[1];
    return SHOAL_OK;
}

static shoal_status read_search(ld *L, const shoal_node *m, shoal_scn_group *g) {
    shoal_scn_mission_def *md = &g->mission;
    shoal_status st;
    double t[3];
    const shoal_node *tn = shoal_node_get(m, "target_m");
    if (!tn)
        return err_at(L, m, SHOAL_ERR_MISSING, "missing required field '%s'%s", "target_m", "");
    if ((st = point(L, tn, "target_m", 0, t)) ||
        (st = num(L, m, "sensor_range_m", 1, 0, SHOAL_INTERVAL, 0.5, 5000, &md->sensor_range_m)) ||
        (st = load_lanes(L, m, md)))
        return st;
    memcpy(md->target_m, t, sizeof t);
    md->swath_m = 2.0 * md->sensor_range_m;
    md->sensor_swath_m = md->swath_m;
    return SHOAL_OK;
}

static shoal_status read_legs(ld *L, const shoal_node *m, shoal_scn_group *g) {
    return load_legs(L, m, &g->mission);
}

/* One entry per mission kind, indexed by kind: its name in the file, the keys it adds to
   the common ones, and its reader. */
static const struct mission_kind {
    const char *name;
    const char *const keys[12];
    shoal_status (*read)(ld *L, const shoal_node *m, shoal_scn_group *g);
} mission_kinds[] = {
    [SHOAL_SCN_IDLE] = {"idle", {NULL}, read_idle},
    [SHOAL_SCN_WAYPOINTS] = {"waypoints",
                             {"waypoints", "waypoints_deg", "relative", NULL},
                             read_waypoints},
    [SHOAL_SCN_SURVEY] = {"survey",
                          {"polygon_m", "polygon_deg", "swath_m", "sensor_swath_m", "overlap",
                           "lane_spacing_m", "lane_heading_deg", "run_in_m", NULL},
                          read_survey},
    [SHOAL_SCN_FOLLOW] = {"follow",
                          {"leader", "offset_m", "settle_s", "lost_after_s", "speed_gain",
                           "speed_min_m_s", "speed_max_m_s", "swath_m", NULL},
                          read_follow},
    [SHOAL_SCN_RENDEZVOUS] = {"rendezvous",
                              {"point_m", "time_s", "speed_min_m_s", "speed_max_m_s",
                               "depth_step_m", NULL},
                              read_rendezvous},
    [SHOAL_SCN_SEARCH] = {"search",
                          {"polygon_m", "polygon_deg", "target_m", "sensor_range_m", "overlap",
                           "lane_spacing_m", "lane_heading_deg", "run_in_m", NULL},
                          read_search},
    [SHOAL_SCN_LEGS] = {"legs", {"legs", NULL}, read_legs},
};

const char *shoal_scn_mission_name(shoal_scn_mission_kind k) {
    return (k >= SHOAL_SCN_IDLE && k <= SHOAL_SCN_LEGS) ? mission_kinds[k].name : "?";
}

static shoal_status load_mission(ld *L, const shoal_node *m, shoal_scn_group *g) {
    static const char *const common[] =
        {"type",      "speed_m_s", "depth_m",        "altitude_m",      "lookahead_m",
         "accept_m",  "timeout_s", "depth_rate_m_s", "loiter_radius_m", "energy_reserve_frac",
         "recovery_m"};
    shoal_status st;
    char type[32];
    if ((st = expect(L, m, SHOAL_NODE_MAP, "mission")) ||
        (st = shoal_doc_str(L->doc, m, "type", 1, NULL, type, sizeof type, L->err)))
        return st;
    int kind = -1;
    for (int i = 0; i <= SHOAL_SCN_LEGS; i++)
        if (!strcmp(type, mission_kinds[i].name)) kind = i;
    if (kind < 0)
        return err_at(L, shoal_node_get(m, "type"), SHOAL_ERR_UNKNOWN,
                      "field 'type': unknown mission '%s' (allowed: %s)", type,
                      "idle, waypoints, survey, follow, rendezvous, search, legs");
    const char *allowed[24];
    size_t na = 0;
    for (size_t i = 0; i < sizeof common / sizeof common[0]; i++) allowed[na++] = common[i];
    for (size_t i = 0; mission_kinds[kind].keys[i]; i++)
        allowed[na++] = mission_kinds[kind].keys[i];
    allowed[na] = NULL;
    if ((st = keys(L, m, allowed)) || (st = read_mission_common(L, m, g, kind))) return st;
    return mission_kinds[kind].read(L, m, g);
}

/* ---------------------------------------------------------------- groups */

static shoal_status load_group(ld *L, const shoal_node *gn, shoal_scn_def *d, size_t gi,
                               shoal_scn_group *g) {
    static const char *const gk[] = {"name",      "vehicle",     "vehicles",  "count",
                                     "placement", "heading_deg", "speed_m_s", "control",
                                     "mission",   "navigation",  "kind",      NULL};
    shoal_status st;
    double cnt, h;
    if ((st = expect(L, gn, SHOAL_NODE_MAP, "group")) || (st = keys(L, gn, gk)) ||
        (st = shoal_doc_str(L->doc, gn, "name", 1, NULL, g->name, sizeof g->name, L->err)))
        return st;
    g->line = shoal_node_line(gn);
    g->column = shoal_node_column(gn);
    if (!good_name(g->name))
        return err_at(L, shoal_node_get(gn, "name"), SHOAL_ERR_RANGE,
                      "field 'name': letters, digits, '_' and '-' only (got '%s')%s", g->name, "");
    for (size_t j = 0; j < gi; j++)
        if (!strcmp(d->groups[j].name, g->name))
            return err_at(L, shoal_node_get(gn, "name"), SHOAL_ERR_INVALID,
                          "field 'name': group '%s' is defined twice%s", g->name, "");
    if ((st = whole(L, gn, "count", 0, 1, 1, 1e7, &cnt)) ||
        (st = num(L, gn, "heading_deg", 0, 0, SHOAL_ANY, 0, 0, &h)) ||
        (st = num(L, gn, "speed_m_s", 0, 1.5, SHOAL_INTERVAL, 0, SHOAL_SPEED_MAX_M_S,
                  &g->speed_m_s)))
        return st;
    g->count = (unsigned)cnt;
    g->heading_rad = h * SHOAL_DEG_TO_RAD;
    /* vehicle: one configuration for every member, or vehicles: one per member. */
    const shoal_node *vn = shoal_node_get(gn, "vehicle"), *vs = shoal_node_get(gn, "vehicles");
    if (vn && vs)
        return err_at(L, vs, SHOAL_ERR_INVALID, "group: give '%s' or '%s', not both", "vehicle",
                      "vehicles");
    if (!vn && !vs)
        return err_at(L, gn, SHOAL_ERR_MISSING, "missing required field '%s' (or '%s')", "vehicle",
                      "vehicles");
    if (vs) {
        if ((st = expect(L, vs, SHOAL_NODE_SEQ, "vehicles"))) return st;
        const size_t nv = shoal_node_size(vs);
        if (nv < 1 || nv > SHOAL_SCN_MAX_FOLLOWERS)
            return shoal_doc_error(L->doc, vs, L->err, SHOAL_ERR_RANGE,
                                   "field 'vehicles': 1 to %d vehicles (got %zu)",
                                   SHOAL_SCN_MAX_FOLLOWERS, nv);
        if (shoal_node_get(gn, "count") && g->count != nv)
            return shoal_doc_error(L->doc, shoal_node_get(gn, "count"), L->err, SHOAL_ERR_INVALID,
                                   "field 'count': %u, but 'vehicles' lists %zu", g->count, nv);
        g->count = (unsigned)nv;
    }
    g->ndefs = vs ? shoal_node_size(vs) : 1;
    g->defs = calloc(g->ndefs, sizeof *g->defs);
    if (!g->defs) return shoal_error_set(L->err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    for (size_t k = 0; k < g->ndefs; k++) {
        if ((st = load_vehicle(L, vs ? shoal_node_at(vs, k) : vn, &g->defs[k]))) return st;
        if (d->has_water_density) g->defs[k].def.rho_kg_m3 = d->water_density_kg_m3;
    }

    /* Placement: default at the origin; a seed of its own per group. */
    const uint64_t seed = d->seed * 0x9E3779B97F4A7C15ULL + gi + 1;
    const shoal_node *pn = shoal_node_get(gn, "placement");
    if (pn) {
        if ((st = expect(L, pn, SHOAL_NODE_MAP, "placement")) ||
            (st = load_placement(L, pn, seed, g->name, &g->placement)))
            return st;
    } else {
        memset(&g->placement, 0, sizeof g->placement);
        g->placement.seed = seed;
    }
    g->placement.line = shoal_node_line(pn ? pn : gn);
    g->placement.column = shoal_node_column(pn ? pn : gn);
    if (g->placement.kind == SHOAL_SCN_PLACE_AT && g->count > 1)
        return shoal_doc_error(L->doc, pn ? pn : gn, L->err, SHOAL_ERR_INVALID,
                               "placement: %u vehicles cannot start at one point (use line, grid "
                               "or random)",
                               g->count);

    /* kind: auv (default) | surface (the fleet's rule, shoal_fleet_kind_of: the group's key over
     * its vehicle files' own kind:): a surface vehicle is a planar craft held at z = 0 and level
     * (vehicle/MODEL.md §9), so within the GPS's 0.5 m, whatever its placement and mission say,
     * its depth loop off, and it navigates on an EKF with its GPS unless navigation: says
     * otherwise. A group's vehicles are of one kind. */
    const shoal_node *kn = shoal_node_get(gn, "kind");
    g->surface = 0;
    for (size_t k = 0; k < g->ndefs; k++) {
        int sk = 0;
        if ((st = shoal_fleet_kind_of(L->doc, kn, &g->defs[k].def, &sk, L->err))) return st;
        if (k && sk != g->surface)
            return shoal_doc_error(L->doc, shoal_node_at(vs, k), L->err, SHOAL_ERR_INVALID,
                                   "field 'vehicles': '%s' is %s but '%s' is %s (their files' "
                                   "kind:): a group's vehicles are of one kind (kind: surface "
                                   "on the group makes them all surface craft)",
                                   g->defs[0].def.name, g->surface ? "a surface craft" : "an auv",
                                   g->defs[k].def.name, sk ? "a surface craft" : "an auv");
        g->surface = sk;
    }
    /* where a surface vehicle's needs are reported: its kind: key, else its vehicle's */
    const shoal_node *kat = kn ? kn : vs ? vs : vn;
    const char *kfield = kn ? "kind" : vs ? "vehicles" : "vehicle";
    const char *kwhy = kn ? "" : " (its file says kind: surface)";

    /* navigation: truth | dead_reckoning | ekf, or {mode, aiding: [gps, lbl, usbl, ranging]}
     * (fleet/fleet_nav.c's reader); anything but truth needs an AHRS (a heading) and a velocity
     * source (a DVL or a speed sensor) in every member's suite (shoal_nav_check_suite) */
    const shoal_node *nn = shoal_node_get(gn, "navigation");
    shoal_nav_mode nm = g->surface ? SHOAL_NAV_EKF : SHOAL_NAV_TRUTH;
    unsigned aid = g->surface ? SHOAL_NAV_AID_GPS : SHOAL_NAV_AID_ALL;
    if (nn && (st = shoal_nav_from_node(L->doc, nn, &nm, &aid, L->err))) return st;
    g->navigation = (int)nm;
    g->nav_aiding = aid;
    for (size_t k = 0; g->navigation != SHOAL_NAV_TRUTH && k < g->ndefs; k++) {
        unsigned has = 0;
        for (size_t m2 = 0; m2 < g->defs[k].def.nmod; m2++)
            has |= g->defs[k].def.mods[m2].sensors.has;
        if ((st = shoal_nav_check_suite(L->doc, nn ? nn : kat, nm, has, g->defs[k].def.name,
                                        L->err)))
            return st;
        if (g->surface && !(has & SHOAL_SENSOR_GPS))
            return shoal_doc_error(L->doc, kat, L->err, SHOAL_ERR_MISSING,
                                   "field '%s': a surface vehicle%s needs a GPS, but vehicle '%s' "
                                   "has no module declaring a gps sensor",
                                   kfield, kwhy, g->defs[k].def.name);
    }
    g->nav_seed = seed ^ 0x6E61765F73656564ULL; /* "nav_seed": apart from the placement's */

    shoal_ctrl_config_default(&g->control);
    const shoal_node *cn = shoal_node_get(gn, "control");
    if (cn && ((st = expect(L, cn, SHOAL_NODE_MAP, "control")) ||
               (st = shoal_ctrl_config_from_node(L->doc, cn, &g->control, L->err))))
        return st;

    const shoal_node *mn = shoal_node_get(gn, "mission");
    memset(&g->mission, 0, sizeof g->mission);
    g->mission.depth_m = -1;
    g->mission.speed_m_s = g->speed_m_s > 0 ? g->speed_m_s : 1.5;
    g->mission.lookahead_m = 10;
    g->mission.accept_m = 5;
    if (mn && (st = load_mission(L, mn, g))) return st;
    if (g->surface) {
        if (g->mission.altitude_m > 0)
            return shoal_doc_error(L->doc, kat, L->err, SHOAL_ERR_INVALID,
                                   "field '%s': a surface vehicle%s cannot follow the seabed "
                                   "(altitude_m)",
                                   kfield, kwhy);
        g->placement.origin_m[2] = g->placement.depth_m = 0.0;
        g->mission.depth_m = 0.0;
        for (size_t k = 0; k < g->mission.nwp; k++) g->mission.wp_m[k][2] = NAN;
        for (size_t k = 0; k < g->mission.nlegs; k++) g->mission.leg_m[k][2] = 0.0;
        if ((st = shoal_fleet_surface_control_check(L->doc, cn, L->err))) return st;
        for (size_t k = 0; k < g->ndefs; k++)
            shoal_fleet_make_surface(&g->defs[k].def, &g->control);
    }
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- vehicle names */

void shoal_scn_vehicle_name(const shoal_scn_def *def, size_t lane, char *buf, size_t n) {
    size_t first = 0;
    for (size_t g = 0; g < def->ngroups; g++) {
        const shoal_scn_group *G = &def->groups[g];
        if (lane < first + G->count) {
            if (G->count == 1)
                snprintf(buf, n, "%s", G->name);
            else
                snprintf(buf, n, "%s.%zu", G->name, lane - first);
            return;
        }
        first += G->count;
    }
    snprintf(buf, n, "?");
}

long shoal_scn_find_vehicle(const shoal_scn_def *def, const char *name) {
    size_t first = 0;
    const char *dot = strrchr(name, '.');
    const size_t glen = dot ? (size_t)(dot - name) : strlen(name);
    for (size_t g = 0; g < def->ngroups; g++) {
        const shoal_scn_group *G = &def->groups[g];
        if (strlen(G->name) == glen && !strncmp(G->name, name, glen)) {
            if (!dot) return G->count == 1 ? (long)first : -1;
            char *end;
            const unsigned long k = strtoul(dot + 1, &end, 10);
            if (!dot[1] || *end || k >= G->count) return -1;
            return (long)(first + k);
        }
        first += G->count;
    }
    return -1;
}

/* ---------------------------------------------------------------- events */

static int module_index(const shoal_vehicle_def *v, const char *name) {
    for (size_t i = 0; i < v->nmod; i++)
        if (!strcmp(v->mods[i].name, name)) return (int)i;
    return -1;
}

static size_t group_of_lane(const shoal_scn_def *d, size_t lane) {
    size_t first = 0;
    for (size_t g = 0; g < d->ngroups; g++) {
        if (lane < first + d->groups[g].count) return g;
        first += d->groups[g].count;
    }
    return d->ngroups;
}

static shoal_status find_module(ld *L, const shoal_node *at, const char *const *cats, size_t ncat,
                                const char *name, shoal_module *out) {
    shoal_status st = SHOAL_OK;
    for (size_t c = 0; c < ncat; c++) {
        shoal_catalogue cat;
        shoal_catalogue_init(&cat);
        st = shoal_catalogue_load(&cat, cats[c], L->err);
        const shoal_module *m = st ? NULL : shoal_catalogue_find(&cat, name);
        if (m) *out = *m;
        shoal_catalogue_free(&cat);
        if (st) return st;
        if (m) return SHOAL_OK;
    }
    return err_at(L, at, SHOAL_ERR_UNKNOWN, "field 'with': unknown module '%s'%s", name,
                  ncat ? " (not in the vehicle's catalogue)" : " (no catalogue: give 'catalogue')");
}

static shoal_status load_event(ld *L, const shoal_node *en, shoal_scn_def *d, shoal_scn_event *e) {
    static const char *const ek[] = {"time_s", "vehicle",   "drop", "swap",
                                     "with",   "catalogue", NULL};
    static const char *const kinds[] = {"drop", "swap", NULL};
    shoal_status st;
    memset(e, 0, sizeof *e);
    if ((st = expect(L, en, SHOAL_NODE_MAP, "event")) || (st = keys(L, en, ek)) ||
        (st = num(L, en, "time_s", 1, 0, SHOAL_NONNEG, 0, 0, &e->time_s)) ||
        (st = shoal_doc_str(L->doc, en, "vehicle", 1, NULL, e->vehicle, sizeof e->vehicle, L->err)))
        return st;
    e->line = shoal_node_line(en);
    e->column = shoal_node_column(en);
    const long lane = shoal_scn_find_vehicle(d, e->vehicle);
    if (lane < 0)
        return err_at(L, shoal_node_get(en, "vehicle"), SHOAL_ERR_UNKNOWN,
                      "field 'vehicle': no vehicle '%s' (a group name, or group.k for vehicle k "
                      "of a group)%s",
                      e->vehicle, "");
    e->lane = (size_t)lane;
    int k;
    if ((st = one_of(L, en, kinds, "event", &k))) return st;
    if (k < 0)
        return err_at(L, en, SHOAL_ERR_MISSING,
                      "event: give 'drop: MODULE' or 'swap: MODULE' "
                      "(with 'with: MODULE')%s%s",
                      "", "");
    e->kind = k == 0 ? SHOAL_SCN_EVENT_DROP : SHOAL_SCN_EVENT_SWAP;
    if ((st = shoal_doc_str(L->doc, en, kinds[k], 1, NULL, e->module, sizeof e->module, L->err)))
        return st;
    if (e->kind == SHOAL_SCN_EVENT_DROP && shoal_node_get(en, "with"))
        return err_at(L, shoal_node_get(en, "with"), SHOAL_ERR_INVALID,
                      "field 'with': only a swap takes a replacement module%s%s", "", "");
    if (e->kind == SHOAL_SCN_EVENT_SWAP) {
        char with[SHOAL_NAME_MAX];
        if ((st = shoal_doc_str(L->doc, en, "with", 1, NULL, with, sizeof with, L->err))) return st;
        const size_t gi = group_of_lane(d, e->lane);
        const shoal_scn_vdef *g = shoal_scn_member(&d->groups[gi],
                                                   e->lane - shoal_scn_group_first(d, gi));
        const char *cats[SHOAL_SCN_MAX_CATALOGUES];
        size_t ncat = 0;
        char own[SHOAL_SCN_PATH_MAX];
        const shoal_node *cn = shoal_node_get(en, "catalogue");
        if (cn) {
            char rel[SHOAL_SCN_PATH_MAX];
            if ((st = shoal_doc_str(L->doc, en, "catalogue", 1, NULL, rel, sizeof rel, L->err)))
                return st;
            if ((st = shoal_path_join(L->doc, shoal_node_get(en, "catalogue"), L->dir, rel, own,
                                      sizeof own, L->err)))
                return st;
            cats[ncat++] = own;
        } else {
            for (size_t c = 0; c < g->ncatalogues; c++) cats[ncat++] = g->catalogues[c];
        }
        if ((st = find_module(L, shoal_node_get(en, "with"), cats, ncat, with, &e->with)))
            return st;
    } else if (shoal_node_get(en, "catalogue")) {
        return err_at(L, shoal_node_get(en, "catalogue"), SHOAL_ERR_INVALID,
                      "field 'catalogue': only a swap looks a module up%s%s", "", "");
    }
    return SHOAL_OK;
}

/* Apply the events to copies of the vehicles they name, in time order, and assemble each
 * result: a module that is not there, or a vehicle that no longer assembles, is reported at the
 * event. */
static shoal_status check_events(ld *L, const shoal_node *evn, shoal_scn_def *d) {
    shoal_vehicle_def *work = malloc(sizeof *work);
    shoal_vehicle *probe = malloc(sizeof *probe);
    shoal_status st = SHOAL_OK;
    if (!work || !probe) {
        st = shoal_error_set(L->err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto out;
    }
    for (size_t i = 0; i < d->nevents; i++) {
        const shoal_scn_event *e = &d->events[i];
        /* The vehicle as the earlier events on it leave it. */
        const size_t gi = group_of_lane(d, e->lane);
        *work = shoal_scn_member(&d->groups[gi], e->lane - shoal_scn_group_first(d, gi))->def;
        for (size_t j = 0; j <= i; j++) {
            const shoal_scn_event *f = &d->events[j];
            if (f->lane != e->lane) continue;
            const shoal_node *at = NULL;
            for (size_t q = 0; q < shoal_node_size(evn); q++)
                if (shoal_node_line(shoal_node_at(evn, q)) == f->line &&
                    shoal_node_column(shoal_node_at(evn, q)) == f->column)
                    at = shoal_node_at(evn, q);
            const int mi = module_index(work, f->module);
            if (mi < 0) {
                st = shoal_doc_error(L->doc, at, L->err, SHOAL_ERR_UNKNOWN,
                                     "event at %g s: vehicle '%s' has no module '%s' then",
                                     f->time_s, f->vehicle, f->module);
                goto out;
            }
            shoal_error e2;
            st = f->kind == SHOAL_SCN_EVENT_DROP
                     ? shoal_vehicle_def_remove(work, (size_t)mi, &e2)
                     : shoal_vehicle_def_replace(work, (size_t)mi, &f->with, &e2);
            if (!st) st = shoal_vehicle_assemble(work, probe, &e2);
            if (st) {
                shoal_doc_error(L->doc, at, L->err, st, "event at %g s on '%s': %s", f->time_s,
                                f->vehicle, e2.msg);
                goto out;
            }
            /* A navigating vehicle keeps a velocity source (shoal_fleet_reconfigure refuses
             * it in flight): without one its estimate would integrate the model's own speed. */
            const shoal_nav_mode nm = (shoal_nav_mode)d->groups[gi].navigation;
            if (shoal_nav_suite_lacks(nm, probe->sensors.has) & SHOAL_NAV_LACKS_VELOCITY) {
                const char *key = f->kind == SHOAL_SCN_EVENT_DROP ? "drop" : "swap";
                st = shoal_doc_error(L->doc, at ? shoal_node_get(at, key) : NULL, L->err,
                                     SHOAL_ERR_MISSING,
                                     "field '%s': event at %g s on '%s' would leave it without a "
                                     "velocity source (navigation %s needs a dvl or a speed "
                                     "sensor, and no module left declares one)",
                                     key, f->time_s, f->vehicle, shoal_nav_mode_name(nm));
                goto out;
            }
        }
    }
out:
    free(work);
    free(probe);
    return st;
}

/* ---------------------------------------------------------------- top level */

static shoal_status rate_steps(ld *L, const shoal_node *root, const char *key, double rate,
                               double dt, unsigned *out) {
    const double k = 1.0 / (rate * dt);
    const double r = floor(k + 0.5);
    if (!(r >= 1) || fabs(k - r) > 1e-6 * r)
        return shoal_doc_error(L->doc, shoal_node_get(root, key), L->err, SHOAL_ERR_RANGE,
                               "field '%s': 1/(rate·dt_s) must be a whole number of steps >= 1 "
                               "(got %g Hz with dt %g s: %.6g steps)",
                               key, rate, dt, k);
    *out = (unsigned)r;
    return SHOAL_OK;
}

const shoal_scn_vdef *shoal_scn_member(const shoal_scn_group *g, size_t k) {
    return &g->defs[g->ndefs == 1 ? 0 : k];
}

size_t shoal_scn_group_first(const shoal_scn_def *d, size_t g) {
    size_t first = 0;
    for (size_t i = 0; i < g && i < d->ngroups; i++) first += d->groups[i].count;
    return first;
}

void shoal_scn_free(shoal_scn_def *def) {
    if (!def) return;
    for (size_t g = 0; g < def->ngroups; g++) free(def->groups[g].defs);
    free(def->world);
    shoal_world_current_free(def->current);
    free(def->groups);
    free(def->events);
    def->world = NULL;
    def->current = NULL;
    def->groups = NULL;
    def->events = NULL;
    def->ngroups = def->nevents = 0;
}

/* The top level's own keys: name, seed, duration, time step and rates, density. */
static shoal_status load_top(ld *L, const shoal_node *root, shoal_scn_def *d) {
    shoal_status st;
    static const char *const top[] = {"scenario",
                                      "description",
                                      "seed",
                                      "duration_s",
                                      "dt_s",
                                      "control_rate_hz",
                                      "guidance_rate_hz",
                                      "water_density_kg_m3",
                                      "threads",
                                      "world",
                                      "comms",
                                      "output",
                                      "groups",
                                      "events",
                                      "origin",
                                      NULL};
    double seed, thr;
    static const shoal_doc_renamed top_old[] = {{"dt", "dt_s (seconds)"},
                                                {"duration", "duration_s (seconds)"},
                                                {"water_density", "water_density_kg_m3 (kg/m^3)"},
                                                {NULL, NULL}};
    if ((st = expect(L, root, SHOAL_NODE_MAP, "scenario file")) ||
        (st = shoal_doc_check_keys_renamed(L->doc, root, top, top_old, L->err)) ||
        (st = shoal_doc_str(L->doc, root, "scenario", 1, NULL, d->name, sizeof d->name, L->err)) ||
        (st = shoal_doc_str(L->doc, root, "description", 0, "", d->description,
                            sizeof d->description, L->err)) ||
        (st = whole(L, root, "seed", 0, 1, 0, 9007199254740992.0, &seed)) ||
        (st = num(L, root, "duration_s", 1, 0, SHOAL_POSITIVE, 0, 0, &d->duration_s)) ||
        (st = num(L, root, "dt_s", 0, 0.01, SHOAL_INTERVAL, 1e-4, 0.1, &d->dt_s)) ||
        (st = num(L, root, "guidance_rate_hz", 0, 10.0, SHOAL_INTERVAL, 0.01, 1000,
                  &d->guidance_rate_hz)) ||
        (st = whole(L, root, "threads", 0, 0, 0, 1024, &thr)))
        return st;
    if (!good_name(d->name)) {
        st = err_at(L, shoal_node_get(root, "scenario"), SHOAL_ERR_RANGE,
                    "field 'scenario': letters, digits, '_' and '-' only (got '%s')%s", d->name,
                    "");
        return st;
    }
    d->seed = (uint64_t)seed;
    d->threads = (unsigned)thr;
    if ((st = num(L, root, "control_rate_hz", 0, 1.0 / d->dt_s, SHOAL_INTERVAL, 0.01, 10000,
                  &d->control_rate_hz)) ||
        (st = rate_steps(L, root, "control_rate_hz", d->control_rate_hz, d->dt_s,
                         &d->control_every)) ||
        (st = rate_steps(L, root, "guidance_rate_hz", d->guidance_rate_hz, d->dt_s,
                         &d->tick_steps)))
        return st;
    if (d->duration_s > SHOAL_SCN_DURATION_MAX_S) {
        st = shoal_doc_error(L->doc, shoal_node_get(root, "duration_s"), L->err, SHOAL_ERR_RANGE,
                             "field 'duration_s': must be at most %g s (got %g)",
                             SHOAL_SCN_DURATION_MAX_S, d->duration_s);
        return st;
    }
    if (shoal_node_get(root, "water_density_kg_m3")) {
        if ((st = num(L, root, "water_density_kg_m3", 1, 0, SHOAL_INTERVAL, 990, 1050,
                      &d->water_density_kg_m3)))
            return st;
        d->has_water_density = 1;
    }
    return SHOAL_OK;
}

/* comms: the acoustic modem's period, range, sound speed, loss and seed. */
static shoal_status load_comms(ld *L, const shoal_node *root, shoal_scn_def *d) {
    shoal_status st;
    /* comms */
    d->comms.period_s = 2.0;
    d->comms.range_m = 2000.0;
    d->comms.sound_speed_m_s = 1500.0;
    d->comms.loss = 0.0;
    d->comms.seed = d->seed ^ 0xC0FFEE0DDBA11ULL;
    const shoal_node *cn = shoal_node_get(root, "comms");
    if (cn) {
        static const char *const ck[] = {"period_s", "range_m", "sound_speed_m_s",
                                         "loss",     "seed",    NULL};
        double cs = (double)(d->comms.seed & ((1ULL << 53) - 1));
        if ((st = expect(L, cn, SHOAL_NODE_MAP, "comms")) || (st = keys(L, cn, ck)) ||
            (st = num(L, cn, "period_s", 0, 2.0, SHOAL_INTERVAL, 0.01, 3600, &d->comms.period_s)) ||
            (st = num(L, cn, "range_m", 0, 2000.0, SHOAL_NONNEG, 0, 0, &d->comms.range_m)) ||
            (st = num(L, cn, "sound_speed_m_s", 0, 1500.0, SHOAL_INTERVAL, 1400, 1600,
                      &d->comms.sound_speed_m_s)) ||
            (st = num(L, cn, "loss", 0, 0.0, SHOAL_INTERVAL, 0, 1, &d->comms.loss)) ||
            (st = whole(L, cn, "seed", 0, cs, 0, 9007199254740992.0, &cs)))
            return st;
        d->comms.seed = (uint64_t)cs;
    }
    return SHOAL_OK;
}

/* output: logs, plots and the DDS snapshots. */
static shoal_status load_output(ld *L, const shoal_node *root, shoal_scn_def *d) {
    shoal_status st;
    /* output */
    d->output.log_rate_hz = 1.0;
    d->output.log_vehicles = 1000;
    d->output.plots = 1;
    d->output.plot_vehicles = 50;
    d->output.dds_rate_hz = 2.0;
    d->output.dds_ros2 = 1;
    d->output.dds_ros2_max_vehicles = 64;
    const shoal_node *on = shoal_node_get(root, "output");
    if (on) {
        static const char *const okk[] = {"log_rate_hz",   "log_vehicles", "plots",
                                          "plot_vehicles", "dds",          NULL};
        double lv, pv;
        if ((st = expect(L, on, SHOAL_NODE_MAP, "output")) || (st = keys(L, on, okk)) ||
            (st = num(L, on, "log_rate_hz", 0, 1.0, SHOAL_INTERVAL, 0, 1000,
                      &d->output.log_rate_hz)) ||
            (st = whole(L, on, "log_vehicles", 0, 1000, 0, 1e7, &lv)) ||
            (st = shoal_doc_bool(L->doc, on, "plots", 0, 1, &d->output.plots, L->err)) ||
            (st = whole(L, on, "plot_vehicles", 0, 50, 1, 1000, &pv)))
            return st;
        d->output.log_vehicles = (unsigned)lv;
        d->output.plot_vehicles = (unsigned)pv;
        const shoal_node *dn = shoal_node_get(on, "dds");
        if (dn) {
            static const char *const dk[] = {"enabled", "rate_hz",           "domain",
                                             "ros2",    "ros2_max_vehicles", NULL};
            double dom, rmax;
            if ((st = expect(L, dn, SHOAL_NODE_MAP, "dds")) || (st = keys(L, dn, dk)) ||
                (st = shoal_doc_bool(L->doc, dn, "enabled", 0, 1, &d->output.dds, L->err)) ||
                (st = num(L, dn, "rate_hz", 0, 2.0, SHOAL_INTERVAL, 0.01, 1000,
                          &d->output.dds_rate_hz)) ||
                (st = whole(L, dn, "domain", 0, 0, 0, 230, &dom)) ||
                (st = shoal_doc_bool(L->doc, dn, "ros2", 0, 1, &d->output.dds_ros2, L->err)) ||
                (st = whole(L, dn, "ros2_max_vehicles", 0, 64, 0, 4096, &rmax)))
                return st;
            d->output.dds_domain = (unsigned)dom;
            d->output.dds_ros2_max_vehicles = (unsigned)rmax;
            /* Snapshots go out between ticks: more than one a tick cannot be. */
            if (d->output.dds_rate_hz > d->guidance_rate_hz * (1.0 + 1e-12)) {
                char msg[160];
                snprintf(msg, sizeof msg,
                         "field 'rate_hz': snapshots go out on ticks, at most guidance_rate_hz "
                         "= %g Hz (got %g)",
                         d->guidance_rate_hz, d->output.dds_rate_hz);
                st = err_at(L, shoal_node_get(dn, "rate_hz"), SHOAL_ERR_RANGE, "%s%s", msg, "");
                return st;
            }
        }
    }
    return SHOAL_OK;
}

/* groups, each with its vehicles and mission; then every leader checked. */
static shoal_status load_groups(ld *L, const shoal_node *root, shoal_scn_def *d) {
    shoal_status st;
    /* groups */
    const shoal_node *gs = shoal_node_get(root, "groups");
    if (!gs) {
        st = err_at(L, root, SHOAL_ERR_MISSING, "missing required field '%s'%s", "groups", "");
        return st;
    }
    if ((st = expect(L, gs, SHOAL_NODE_SEQ, "groups"))) return st;
    if (shoal_node_size(gs) == 0) {
        st = err_at(L, gs, SHOAL_ERR_MISSING, "field '%s': no groups%s", "groups", "");
        return st;
    }
    d->groups = calloc(shoal_node_size(gs), sizeof *d->groups);
    if (!d->groups) {
        st = shoal_error_set(L->err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        return st;
    }
    for (size_t i = 0; i < shoal_node_size(gs); i++) {
        st = load_group(L, shoal_node_at(gs, i), d, i, &d->groups[i]);
        d->ngroups++; /* counted even on failure, so shoal_scn_free frees its vehicles */
        if (st) return st;
        d->nvehicles += d->groups[i].count;
    }
    /* Leaders exist, are not the follower itself. */
    for (size_t i = 0; i < d->ngroups; i++) {
        const shoal_scn_group *g = &d->groups[i];
        if (g->mission.kind != SHOAL_SCN_FOLLOW) continue;
        const shoal_node *mn = shoal_node_get(shoal_node_at(gs, i), "mission");
        const long lane = shoal_scn_find_vehicle(d, g->mission.leader);
        if (lane < 0) {
            st = err_at(L, shoal_node_get(mn, "leader"), SHOAL_ERR_UNKNOWN,
                        "field 'leader': no vehicle '%s' (a group of one, or group.k)%s",
                        g->mission.leader, "");
            return st;
        }
        d->groups[i].mission.leader_lane = (uint32_t)lane;
        if (group_of_lane(d, (size_t)lane) == i) {
            st = err_at(L, shoal_node_get(mn, "leader"), SHOAL_ERR_INVALID,
                        "field 'leader': '%s' is in the follower's own group%s", g->mission.leader,
                        "");
            return st;
        }
    }
    return SHOAL_OK;
}

/* events, sorted by time and checked against the groups. */
static shoal_status load_events(ld *L, const shoal_node *root, shoal_scn_def *d) {
    shoal_status st;
    /* events */
    const shoal_node *evn = shoal_node_get(root, "events");
    if (evn) {
        if ((st = expect(L, evn, SHOAL_NODE_SEQ, "events"))) return st;
        const size_t n = shoal_node_size(evn);
        d->events = calloc(n ? n : 1, sizeof *d->events);
        if (!d->events) {
            st = shoal_error_set(L->err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
            return st;
        }
        for (size_t i = 0; i < n; i++) {
            if ((st = load_event(L, shoal_node_at(evn, i), d, &d->events[i]))) return st;
            d->nevents++;
        }
        /* Stable insertion sort by time: events at the same time keep the file's order. */
        for (size_t i = 1; i < n; i++) {
            shoal_scn_event e = d->events[i];
            size_t j = i;
            while (j > 0 && d->events[j - 1].time_s > e.time_s) {
                d->events[j] = d->events[j - 1];
                j--;
            }
            d->events[j] = e;
        }
        if ((st = check_events(L, evn, d))) return st;
    }
    return SHOAL_OK;
}

shoal_status shoal_scn_load(const char *path, shoal_scn_def *out, shoal_error *err) {
    shoal_doc *doc = NULL;
    shoal_status st = shoal_doc_load(path, &doc, err);
    if (st) return st;
    char dir[SHOAL_SCN_PATH_MAX];
    if ((st = shoal_path_dir(path, dir, sizeof dir, err))) {
        shoal_doc_free(doc);
        return st;
    }
    ld L = {doc, dir, err, NULL};
    const shoal_node *root = shoal_doc_root(doc);
    shoal_scn_def *d = calloc(1, sizeof *d);
    if (!d) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto fail;
    }
    snprintf(d->source, sizeof d->source, "%s", path);
    d->source_hash = file_hash(path);
    if ((st = load_top(&L, root, d))) goto fail;
    const shoal_node *wn = shoal_node_get(root, "world");
    if (wn && (st = load_world(&L, wn, d))) goto fail;
    if ((st = load_origin(&L, shoal_node_get(root, "origin"), d))) goto fail;
    if ((st = load_comms(&L, root, d)) || (st = load_output(&L, root, d)) ||
        (st = load_groups(&L, root, d)) || (st = load_events(&L, root, d)))
        goto fail;
    shoal_geo_destroy(L.geo);
    shoal_doc_free(doc);
    *out = *d;
    free(d);
    return SHOAL_OK;
fail:
    shoal_scn_free(d);
    free(d);
    shoal_geo_destroy(L.geo);
    shoal_doc_free(doc);
    return st;
}

shoal_status shoal_scn_limit_vehicles(shoal_scn_def *d, size_t max, shoal_error *err) {
    if (max == 0 || d->nvehicles <= max) return SHOAL_OK;
    /* Names of the vehicles that something refers to, checked after the cut. */
    char(*names)[SHOAL_SCN_NAME_MAX] = calloc(d->ngroups + d->nevents + 1, sizeof *names);
    if (!names) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    size_t nn = 0;
    for (size_t g = 0; g < d->ngroups; g++)
        if (d->groups[g].mission.kind == SHOAL_SCN_FOLLOW)
            snprintf(names[nn++], SHOAL_SCN_NAME_MAX, "%s", d->groups[g].mission.leader);
    for (size_t e = 0; e < d->nevents; e++)
        snprintf(names[nn++], SHOAL_SCN_NAME_MAX, "%s", d->events[e].vehicle);
    /* count_g ← max(1, floor(count_g · max / total)), then trim from the last group. */
    const size_t total = d->nvehicles;
    size_t sum = 0;
    unsigned *old = malloc(d->ngroups * sizeof *old);
    if (!old) {
        free(names);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    for (size_t g = 0; g < d->ngroups; g++) {
        old[g] = d->groups[g].count;
        size_t c = (size_t)((double)d->groups[g].count * (double)max / (double)total);
        if (c < 1) c = 1;
        d->groups[g].count = (unsigned)c;
        sum += c;
    }
    for (size_t g = d->ngroups; g-- > 0 && sum > max;) {
        while (d->groups[g].count > 1 && sum > max) {
            d->groups[g].count--;
            sum--;
        }
    }
    shoal_status st = SHOAL_OK;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_mission_def *m = &d->groups[g].mission;
        (void)m;
        /* A group of listed vehicles keeps all of them (its members differ). */
        if (d->groups[g].ndefs > 1) d->groups[g].count = old[g];
    }
    d->nvehicles = 0;
    for (size_t g = 0; g < d->ngroups; g++) d->nvehicles += d->groups[g].count;
    for (size_t i = 0; i < nn && !st; i++)
        if (shoal_scn_find_vehicle(d, names[i]) < 0)
            st = shoal_error_set(err, SHOAL_ERR_RANGE, d->source, 0, 0,
                                 "opts.max_vehicles %zu removes vehicle '%s', which a follower or "
                                 "an event needs",
                                 max, names[i]);
    for (size_t e = 0; e < d->nevents && !st; e++)
        d->events[e].lane = (size_t)shoal_scn_find_vehicle(d, d->events[e].vehicle);
    if (st) {
        for (size_t g = 0; g < d->ngroups; g++) d->groups[g].count = old[g];
        d->nvehicles = total;
    }
    free(old);
    free(names);
    return st;
}
