/* build.c — building a world: the seabed surface sampled per voxel column, filled into the
 * OctoMap down to a thickness, obstacles voxelised on top, then the derived top-of-seabed grid,
 * its flags and the hull-reject blocks (shoal_world.h describes what they answer). */
#define _POSIX_C_SOURCE 200809L /* sysconf, getrlimit */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "world_internal.h"
#include "shoal_math.h"

#define KEY_CELLS 32768.0
#define EMPTY_K INT32_MIN

void shoal_world_def_default(shoal_world_def *def) {
    memset(def, 0, sizeof *def);
    def->resolution_m = 1.0;
    def->thickness_m = 2.0;
    def->altitude_margin_m = 3.0;
    def->seabed = SHOAL_WORLD_SEABED_NONE;
    shoal_world_procedural *p = &def->procedural;
    p->extent_m[0] = -100;
    p->extent_m[1] = 100;
    p->extent_m[2] = -100;
    p->extent_m[3] = 100;
    p->depth_m = 50;
    p->bump_radius_m = 10;
    p->bump_seed = 1;
}

/* ---- small helpers ---- */

/* splitmix64 (Steele, Lea, Flood 2014): the bump generator's state lives in the builder. */
typedef struct rng {
    uint64_t s;
} rng;
static double rng_uniform(rng *r) { return shoal_splitmix64_unit(&r->s); }

/* The voxel index floor(c / res) of a coordinate in the tree frame, refused outside the key
 * range. what names the NED coordinate for the message. */
static shoal_status key_range_error(const shoal_world_def *def, const char *what, double c_ned,
                                    double res, shoal_error *err) {
    return shoal_error_set(err, SHOAL_ERR_RANGE, def->source[0] ? def->source : NULL, 0, 0,
                           "the world reaches %s = %g m, beyond OctoMap's key range of ±32768 "
                           "cells × %g m = ±%g m (use a coarser resolution)",
                           what, c_ned, res, KEY_CELLS * res);
}

static shoal_status voxel_index(const shoal_world_def *def, double c_tree, double inv_res,
                                double res, const char *what, double c_ned, int32_t *out,
                                shoal_error *err) {
    double f = floor(c_tree * inv_res);
    if (!(f >= -KEY_CELLS && f <= KEY_CELLS - 1))
        return key_range_error(def, what, c_ned, res, err);
    *out = (int32_t)f;
    return SHOAL_OK;
}

static const char *src_of(const shoal_world_def *def) {
    return def->source[0] ? def->source : NULL;
}

/* ---- seabed surface ---- */

/* Columns whose centres (c + 1/2)·res lie in [lo, hi]: c0 = ceil(lo/res − 1/2), c1 =
 * floor(hi/res − 1/2). */
static void column_span(double lo, double hi, double inv_res, double *c0, double *c1) {
    *c0 = ceil(lo * inv_res - 0.5);
    *c1 = floor(hi * inv_res - 0.5);
}

/* Add h·exp(−r²/(2σ²)) to the depth of every column within 5σ of (cx, cy) (exp(−12.5) ≈ 4e−6
 * of h is where the Gaussian is cut). */
static void add_gaussian(double *D, size_t nx, size_t ny, int32_t j0, int32_t i0, double res,
                         double cx, double cy, double h, double sigma) {
    double reach = 5.0 * sigma, inv = 1.0 / res;
    double a0 = floor((cx - reach) * inv) - j0, a1 = floor((cx + reach) * inv) - j0;
    double b0 = floor((cy - reach) * inv) - i0, b1 = floor((cy + reach) * inv) - i0;
    if (a0 < 0) a0 = 0;
    if (b0 < 0) b0 = 0;
    if (a1 > (double)nx - 1) a1 = (double)nx - 1;
    if (b1 > (double)ny - 1) b1 = (double)ny - 1;
    const double k = 1.0 / (2.0 * sigma * sigma);
    for (double a = a0; a <= a1; a++) {
        double x = (j0 + a + 0.5) * res, dx = x - cx;
        for (double b = b0; b <= b1; b++) {
            double y = (i0 + b + 0.5) * res, dy = y - cy;
            D[(size_t)a * ny + (size_t)b] += h * exp(-(dx * dx + dy * dy) * k);
        }
    }
}

/* Add D·exp(−d²/(2w²)), d = distance to the segment p → q, within 5w of it. */
static void add_trench(double *D, size_t nx, size_t ny, int32_t j0, int32_t i0, double res,
                       const shoal_world_trench *t) {
    const double px = t->from_m[0], py = t->from_m[1], qx = t->to_m[0], qy = t->to_m[1];
    const double reach = 5.0 * t->width_m, inv = 1.0 / res;
    double a0 = floor((fmin(px, qx) - reach) * inv) - j0,
           a1 = floor((fmax(px, qx) + reach) * inv) - j0;
    double b0 = floor((fmin(py, qy) - reach) * inv) - i0,
           b1 = floor((fmax(py, qy) + reach) * inv) - i0;
    if (a0 < 0) a0 = 0;
    if (b0 < 0) b0 = 0;
    if (a1 > (double)nx - 1) a1 = (double)nx - 1;
    if (b1 > (double)ny - 1) b1 = (double)ny - 1;
    const double ux = qx - px, uy = qy - py, uu = ux * ux + uy * uy;
    const double k = 1.0 / (2.0 * t->width_m * t->width_m);
    for (double a = a0; a <= a1; a++) {
        double x = (j0 + a + 0.5) * res;
        for (double b = b0; b <= b1; b++) {
            double y = (i0 + b + 0.5) * res;
            double s = uu > 0 ? ((x - px) * ux + (y - py) * uy) / uu : 0.0;
            s = s < 0 ? 0 : s > 1 ? 1 : s;
            double dx = x - (px + s * ux), dy = y - (py + s * uy);
            D[(size_t)a * ny + (size_t)b] += t->depth_m * exp(-(dx * dx + dy * dy) * k);
        }
    }
}

static shoal_status check_procedural(const shoal_world_def *def, shoal_error *err) {
    const shoal_world_procedural *p = &def->procedural;
    const char *src = src_of(def);
    for (int i = 0; i < 4; i++)
        if (!isfinite(p->extent_m[i]))
            return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                   "procedural extent_m must be finite (got %g)", p->extent_m[i]);
    if (!(p->extent_m[1] > p->extent_m[0]) || !(p->extent_m[3] > p->extent_m[2]))
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "procedural extent_m must be [x_min, x_max, y_min, y_max] with "
                               "min < max (got [%g, %g, %g, %g])",
                               p->extent_m[0], p->extent_m[1], p->extent_m[2], p->extent_m[3]);
    if (!isfinite(p->depth_m) || !isfinite(p->slope[0]) || !isfinite(p->slope[1]))
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "procedural depth_m and slope must be finite");
    if (p->bump_count > 1000000)
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "bump count must be <= 1000000 (got %zu)", p->bump_count);
    if (p->bump_count &&
        (!(p->bump_radius_m > 0) || !isfinite(p->bump_radius_m) || !isfinite(p->bump_height_m)))
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "bumps need a finite height_m and radius_m > 0 (got %g, %g)",
                               p->bump_height_m, p->bump_radius_m);
    if (p->nmounds > SHOAL_WORLD_MAX_FEATURES || p->ntrenches > SHOAL_WORLD_MAX_FEATURES)
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "at most %d seamounts and %d trenches", SHOAL_WORLD_MAX_FEATURES,
                               SHOAL_WORLD_MAX_FEATURES);
    for (size_t i = 0; i < p->nmounds; i++) {
        const shoal_world_mound *m = &p->mounds[i];
        if (!isfinite(m->x_m) || !isfinite(m->y_m) || !isfinite(m->height_m) ||
            !(m->radius_m > 0) || !isfinite(m->radius_m))
            return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                   "seamount %zu needs finite x_m, y_m, height_m and radius_m > 0 "
                                   "(got radius_m = %g)",
                                   i + 1, m->radius_m);
    }
    for (size_t i = 0; i < p->ntrenches; i++) {
        const shoal_world_trench *t = &p->trenches[i];
        int ok = isfinite(t->depth_m) && t->width_m > 0 && isfinite(t->width_m);
        for (int k = 0; k < 2; k++) ok = ok && isfinite(t->from_m[k]) && isfinite(t->to_m[k]);
        if (!ok)
            return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                   "trench %zu needs finite ends and depth_m, width_m > 0 (got "
                                   "width_m = %g)",
                                   i + 1, t->width_m);
    }
    return SHOAL_OK;
}

/* The memory this process may use: physical memory, lowered by an address-space or data
 * limit (ulimit -v, -d) when one is set. 0 when nothing is known. */
static double machine_bytes(void) {
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    double m = pages > 0 && page > 0 ? (double)pages * (double)page : 0;
    const int which[2] = {RLIMIT_AS, RLIMIT_DATA};
    for (int k = 0; k < 2; k++) {
        struct rlimit rl;
        if (getrlimit(which[k], &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
            (m == 0 || (double)rl.rlim_cur < m))
            m = (double)rl.rlim_cur;
    }
    return m;
}

/* Sample the seabed surface depth D at every column centre, fill the columns, and keep the
 * surface (w->sb_*: the top face of each column's top voxel). */
/* The seabed's extent in x and y (lo..hi, m): the procedural one's, or the loaded grid's nodes
 * (into *bathy, which the caller frees). */
static shoal_status seabed_extent(const shoal_world_def *def, double res, shoal_world_bathy *bathy,
                                  double lo[2], double hi[2], shoal_error *err) {
    shoal_status st;
    if (def->seabed == SHOAL_WORLD_SEABED_PROCEDURAL) {
        st = check_procedural(def, err);
        if (st) return st;
        lo[0] = def->procedural.extent_m[0];
        hi[0] = def->procedural.extent_m[1];
        lo[1] = def->procedural.extent_m[2];
        hi[1] = def->procedural.extent_m[3];
    } else {
        if (shoal_world_is_raster_path(def->seabed_path))
            st = shoal_world_bathy_load_raster(def->seabed_path, def->values, &def->origin,
                                               def->grid_extent_m, res,
                                               def->grid_band ? def->grid_band : 1, bathy, err);
        else
            st = shoal_world_bathy_load(def->seabed_path, def->values, bathy, err);
        if (st) return st;
        lo[0] = bathy->x0_m;
        hi[0] = bathy->x0_m + (double)(bathy->nx - 1) * bathy->dx_m;
        lo[1] = bathy->y0_m;
        hi[1] = bathy->y0_m + (double)(bathy->ny - 1) * bathy->dy_m;
    }
    return SHOAL_OK;
}

/* Refuse up front a seabed that cannot fit, rather than fill memory until OctoMap's
 * allocation fails: at least nth voxels per column in the tree, the depth and top
 * arrays here, and the derived grids (top depth, flag, the collision's column map) afterwards. */
static shoal_status seabed_fits(const char *src, size_t nx, size_t ny, int nth, shoal_error *err) {
    const double cols = (double)nx * (double)ny;
    const double need = cols * (double)nth * (double)shoal_world_octree_voxel_bytes() +
                        cols * (double)(sizeof(double) + sizeof(int32_t) + sizeof(double) +
                                        sizeof(int16_t) + 1);
    const double have = machine_bytes();
    if (have > 0 && need > have)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, src, 0, 0,
                               "the seabed needs about %.1f GB (%zu x %zu columns, %d voxels "
                               "thick, about %zu bytes per voxel), more than the %.1f GB this "
                               "process may use; use a coarser resolution or a smaller extent",
                               need / 1e9, nx, ny, nth, shoal_world_octree_voxel_bytes(),
                               have / 1e9);
    return SHOAL_OK;
}

/* The procedural seabed's depth at each column centre: the sloped plane, the seeded bumps, the
 * mounds and the trenches. */
static void procedural_depths(const shoal_world_procedural *p, double *D, size_t nx, size_t ny,
                              int32_t j0, int32_t i0, double res) {
    for (size_t a = 0; a < nx; a++) {
        double x = (j0 + (double)a + 0.5) * res;
        for (size_t b = 0; b < ny; b++) {
            double y = (i0 + (double)b + 0.5) * res;
            D[a * ny + b] = p->depth_m + p->slope[0] * x + p->slope[1] * y;
        }
    }
    rng r = {p->bump_seed};
    for (size_t k = 0; k < p->bump_count; k++) {
        double cx = p->extent_m[0] + rng_uniform(&r) * (p->extent_m[1] - p->extent_m[0]);
        double cy = p->extent_m[2] + rng_uniform(&r) * (p->extent_m[3] - p->extent_m[2]);
        double h = (2.0 * rng_uniform(&r) - 1.0) * p->bump_height_m;
        double s = p->bump_radius_m * (0.5 + rng_uniform(&r));
        add_gaussian(D, nx, ny, j0, i0, res, cx, cy, -h, s);
    }
    for (size_t k = 0; k < p->nmounds; k++) {
        const shoal_world_mound *m = &p->mounds[k];
        add_gaussian(D, nx, ny, j0, i0, res, m->x_m, m->y_m, -m->height_m, m->radius_m);
    }
    for (size_t k = 0; k < p->ntrenches; k++) add_trench(D, nx, ny, j0, i0, res, &p->trenches[k]);
}

/* A voxel is seabed when its centre is at or below the surface: (k + 1/2)·res <= −D, so the
 * top voxel is k_top = floor(−D/res − 1/2), into kt (EMPTY_K where D is NaN). */
static shoal_status top_voxels(const shoal_world_def *def, const double *D, int32_t *kt,
                               size_t ncol, int nth, double res, shoal_error *err) {
    const double inv = 1.0 / res;
    for (size_t c = 0; c < ncol; c++) {
        if (isnan(D[c])) {
            kt[c] = EMPTY_K;
            continue;
        }
        double kf = floor(-D[c] * inv - 0.5);
        if (!(kf <= KEY_CELLS - 1 && kf - nth + 1 >= -KEY_CELLS))
            return key_range_error(def, "z", D[c], res, err);
        kt[c] = (int32_t)kf;
    }
    return SHOAL_OK;
}

/* Each column into the tree, nth voxels down from its top, and its side wall closed down to
 * each lower neighbour's top. */
static shoal_status fill_columns(shoal_world_octree *tree, const int32_t *kt, size_t nx, size_t ny,
                                 int32_t j0, int32_t i0, int nth, shoal_error *err) {
    shoal_status st;
    for (size_t a = 0; a < nx; a++)
        for (size_t b = 0; b < ny; b++) {
            int32_t top = kt[a * ny + b];
            if (top == EMPTY_K) continue;
            int32_t bot = top - nth + 1;
            /* Close the side wall down to each lower neighbour's top: no gap a horizontal ray
             * could slip through under a thin shell. */
            const int32_t nb[4] = {a > 0 ? kt[(a - 1) * ny + b] : EMPTY_K,
                                   a + 1 < nx ? kt[(a + 1) * ny + b] : EMPTY_K,
                                   b > 0 ? kt[a * ny + b - 1] : EMPTY_K,
                                   b + 1 < ny ? kt[a * ny + b + 1] : EMPTY_K};
            for (int q = 0; q < 4; q++)
                if (nb[q] != EMPTY_K && nb[q] + 1 < bot) bot = nb[q] + 1;
            if ((st = shoal_world_octree_set_column(tree, i0 + (int32_t)b, j0 + (int32_t)a, bot,
                                                    top, err)))
                return st;
        }
    return SHOAL_OK;
}

static shoal_status build_seabed(const shoal_world_def *def, shoal_world *w, double res,
                                 shoal_error *err) {
    shoal_world_octree *tree = w->tree;
    const double inv = 1.0 / res;
    const char *src = src_of(def);
    shoal_status st = SHOAL_OK;
    shoal_world_bathy bathy = {0};
    double *D = NULL;
    int32_t *kt = NULL;
    double lo[2], hi[2];

    if ((st = seabed_extent(def, res, &bathy, lo, hi, err))) return st;
    double c0[2], c1[2];
    column_span(lo[0], hi[0], inv, &c0[0], &c1[0]);
    column_span(lo[1], hi[1], inv, &c0[1], &c1[1]);
    static const char *const axis[2] = {"x", "y"};
    for (int a = 0; a < 2; a++) {
        if (!(c1[a] >= c0[a])) {
            st = shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                 "the seabed spans %g m along %s, less than one %g m column",
                                 hi[a] - lo[a], axis[a], res);
            goto done;
        }
        int32_t t;
        double edge[2] = {lo[a], hi[a]};
        for (int e = 0; e < 2; e++)
            if ((st = voxel_index(def, edge[e], inv, res, axis[a], edge[e], &t, err))) goto done;
    }
    const int32_t j0 = (int32_t)c0[0], i0 = (int32_t)c0[1];
    const size_t nx = (size_t)(c1[0] - c0[0] + 1), ny = (size_t)(c1[1] - c0[1] + 1);
    int nth = (int)llround(def->thickness_m * inv);
    if (nth < 1) nth = 1;
    if ((st = seabed_fits(src, nx, ny, nth, err))) goto done;
    D = malloc(nx * ny * sizeof *D);
    kt = malloc(nx * ny * sizeof *kt);
    if (!D || !kt) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, src, 0, 0,
                             "out of memory for %zu x %zu seabed columns", nx, ny);
        goto done;
    }
    if (def->seabed == SHOAL_WORLD_SEABED_PROCEDURAL) {
        procedural_depths(&def->procedural, D, nx, ny, j0, i0, res);
        if ((st = shoal_world_surface_procedural(&def->procedural, &w->surf, err))) goto done;
    } else {
        for (size_t a = 0; a < nx; a++)
            for (size_t b = 0; b < ny; b++)
                D[a * ny + b] = shoal_world_bathy_depth(&bathy, (j0 + (double)a + 0.5) * res,
                                                        (i0 + (double)b + 0.5) * res);
        shoal_world_surface_grid(&bathy, &w->surf); /* the nodes stay, for the altitude */
    }
    w->fill_m = (double)nth * res;
    if ((st = top_voxels(def, D, kt, nx * ny, nth, res, err))) goto done;
    w->sb_top_m = malloc(nx * ny * sizeof *w->sb_top_m);
    if (!w->sb_top_m) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, src, 0, 0,
                             "out of memory for %zu x %zu seabed columns", nx, ny);
        goto done;
    }
    w->sb_j0 = j0;
    w->sb_i0 = i0;
    w->sb_nx = nx;
    w->sb_ny = ny;
    /* Voxel k spans depths (−(k + 1)·res, −k·res]: the top voxel's top face is −(k_top + 1)·res. */
    for (size_t c = 0; c < nx * ny; c++)
        w->sb_top_m[c] = kt[c] == EMPTY_K ? NAN : (float)(-((double)kt[c] + 1.0) * res);
    st = fill_columns(tree, kt, nx, ny, j0, i0, nth, err);
done:
    free(D);
    free(kt);
    shoal_world_bathy_free(&bathy);
    return st;
}

/* ---- obstacles ---- */

static const char *shape_name(shoal_world_shape s) {
    switch (s) {
    case SHOAL_WORLD_BOX: return "box";
    case SHOAL_WORLD_CYLINDER: return "cylinder";
    case SHOAL_WORLD_SPHERE: return "sphere";
    case SHOAL_WORLD_ARCH: return "arch";
    }
    return "obstacle";
}

static shoal_status obstacle_error(const shoal_world_def *def, const shoal_world_obstacle *o,
                                   size_t idx, shoal_error *err, shoal_status code,
                                   const char *what) {
    return shoal_error_set(err, code, src_of(def), o->line, o->column, "%s %zu: %s",
                           shape_name(o->shape), idx + 1, what);
}

static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

/* Inside test at a NED point. */
static int inside(const shoal_world_obstacle *o, double x, double y, double z) {
    switch (o->shape) {
    case SHOAL_WORLD_BOX:
    case SHOAL_WORLD_ARCH: {
        /* Local frame: its x along the heading yaw from north, z down. */
        double dx = x - o->center_m[0], dy = y - o->center_m[1], dz = z - o->center_m[2];
        double c = cos(o->yaw_rad), s = sin(o->yaw_rad);
        double lx = c * dx + s * dy, ly = -s * dx + c * dy;
        if (!(fabs(lx) <= 0.5 * o->size_m[0] && fabs(ly) <= 0.5 * o->size_m[1] &&
              fabs(dz) <= 0.5 * o->size_m[2]))
            return 0;
        if (o->shape == SHOAL_WORLD_BOX) return 1;
        /* The tunnel: |ly| < w/2 and within h of the base (the base is the deep face). */
        return !(fabs(ly) < 0.5 * o->hole_m[0] && dz > 0.5 * o->size_m[2] - o->hole_m[1]);
    }
    case SHOAL_WORLD_SPHERE: {
        double dx = x - o->center_m[0], dy = y - o->center_m[1], dz = z - o->center_m[2];
        return dx * dx + dy * dy + dz * dz <= o->radius_m * o->radius_m;
    }
    case SHOAL_WORLD_CYLINDER: {
        double ux = o->to_m[0] - o->from_m[0], uy = o->to_m[1] - o->from_m[1],
               uz = o->to_m[2] - o->from_m[2];
        double px = x - o->from_m[0], py = y - o->from_m[1], pz = z - o->from_m[2];
        double uu = ux * ux + uy * uy + uz * uz, s = (px * ux + py * uy + pz * uz) / uu;
        if (s < 0 || s > 1) return 0;
        double rx = px - s * ux, ry = py - s * uy, rz = pz - s * uz;
        return rx * rx + ry * ry + rz * rz <= o->radius_m * o->radius_m;
    }
    }
    return 0;
}

static shoal_status check_obstacle(const shoal_world_def *def, const shoal_world_obstacle *o,
                                   size_t idx, double lo[3], double hi[3], shoal_error *err) {
    switch (o->shape) {
    case SHOAL_WORLD_BOX:
    case SHOAL_WORLD_ARCH: {
        if (!finite3(o->center_m) || !isfinite(o->yaw_rad))
            return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE,
                                  "center_m and yaw must be finite");
        for (int k = 0; k < 3; k++)
            if (!(o->size_m[k] > 0) || !isfinite(o->size_m[k]))
                return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE,
                                      "every size_m must be > 0");
        if (o->shape == SHOAL_WORLD_ARCH && !(o->hole_m[0] > 0 && o->hole_m[0] < o->size_m[1] &&
                                              o->hole_m[1] > 0 && o->hole_m[1] < o->size_m[2]))
            return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE,
                                  "hole_m [width, height] must be > 0 and smaller than the "
                                  "arch's width and height");
        double c = fabs(cos(o->yaw_rad)), s = fabs(sin(o->yaw_rad));
        double h[3] = {0.5 * (c * o->size_m[0] + s * o->size_m[1]),
                       0.5 * (s * o->size_m[0] + c * o->size_m[1]), 0.5 * o->size_m[2]};
        for (int k = 0; k < 3; k++) lo[k] = o->center_m[k] - h[k], hi[k] = o->center_m[k] + h[k];
        return SHOAL_OK;
    }
    case SHOAL_WORLD_SPHERE:
        if (!finite3(o->center_m) || !(o->radius_m > 0) || !isfinite(o->radius_m))
            return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE,
                                  "center_m must be finite and radius_m > 0");
        for (int k = 0; k < 3; k++)
            lo[k] = o->center_m[k] - o->radius_m, hi[k] = o->center_m[k] + o->radius_m;
        return SHOAL_OK;
    case SHOAL_WORLD_CYLINDER: {
        if (!finite3(o->from_m) || !finite3(o->to_m) || !(o->radius_m > 0) ||
            !isfinite(o->radius_m))
            return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE,
                                  "from_m, to_m must be finite and radius_m > 0");
        double d2 = 0;
        for (int k = 0; k < 3; k++) d2 += (o->to_m[k] - o->from_m[k]) * (o->to_m[k] - o->from_m[k]);
        if (!(d2 > 0))
            return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE, "from_m and to_m must differ");
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(o->from_m[k], o->to_m[k]) - o->radius_m;
            hi[k] = fmax(o->from_m[k], o->to_m[k]) + o->radius_m;
        }
        return SHOAL_OK;
    }
    }
    return obstacle_error(def, o, idx, err, SHOAL_ERR_UNKNOWN, "unknown shape");
}

/* Voxelise one obstacle: every voxel whose centre is inside, written as vertical runs. */
static shoal_status build_obstacle(const shoal_world_def *def, const shoal_world_obstacle *o,
                                   size_t idx, shoal_world_octree *tree, double res,
                                   shoal_error *err) {
    const double inv = 1.0 / res;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    shoal_status st = check_obstacle(def, o, idx, lo, hi, err);
    if (st) return st;
    /* Tree frame: i east (from y), j north (from x), k up (from −z). */
    int32_t j0 = 0, j1 = 0, i0 = 0, i1 = 0, k0 = 0, k1 = 0;
    if ((st = voxel_index(def, lo[0], inv, res, "x", lo[0], &j0, err)) ||
        (st = voxel_index(def, hi[0], inv, res, "x", hi[0], &j1, err)) ||
        (st = voxel_index(def, lo[1], inv, res, "y", lo[1], &i0, err)) ||
        (st = voxel_index(def, hi[1], inv, res, "y", hi[1], &i1, err)) ||
        (st = voxel_index(def, -hi[2], inv, res, "z", hi[2], &k0, err)) ||
        (st = voxel_index(def, -lo[2], inv, res, "z", lo[2], &k1, err)))
        return st;
    double cells = ((double)j1 - j0 + 1) * ((double)i1 - i0 + 1) * ((double)k1 - k0 + 1);
    if (cells > 2e8)
        return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE,
                              "spans more than 2e8 voxels at this resolution (use a coarser one)");
    size_t filled = 0;
    for (int32_t j = j0; j <= j1; j++) {
        double x = (j + 0.5) * res;
        for (int32_t i = i0; i <= i1; i++) {
            double y = (i + 0.5) * res;
            int32_t run = EMPTY_K;
            for (int32_t k = k0; k <= k1 + 1; k++) {
                int in = k <= k1 && inside(o, x, y, -(k + 0.5) * res);
                if (in && run == EMPTY_K) run = k;
                if (!in && run != EMPTY_K) {
                    if ((st = shoal_world_octree_set_column(tree, i, j, run, k - 1, err)))
                        return st;
                    filled += (size_t)(k - run);
                    run = EMPTY_K;
                }
            }
        }
    }
    if (filled == 0)
        return obstacle_error(def, o, idx, err, SHOAL_ERR_RANGE,
                              "fills no voxel at this resolution (smaller than a voxel?)");
    return SHOAL_OK;
}

/* ---- derived grids ---- */

typedef struct leaf_ctx {
    int32_t imin, imax, jmin, jmax, kmin, kmax;
    size_t nleaves;
    /* pass 2 */
    int32_t j0, i0;
    size_t ny;
    int32_t *topk, *botk, *cnt;
} leaf_ctx;

static void leaf_bounds(void *vctx, int32_t i, int32_t j, int32_t k, int32_t span) {
    leaf_ctx *c = vctx;
    if (c->nleaves == 0) {
        c->imin = i, c->imax = i + span - 1;
        c->jmin = j, c->jmax = j + span - 1;
        c->kmin = k, c->kmax = k + span - 1;
    } else {
        if (i < c->imin) c->imin = i;
        if (i + span - 1 > c->imax) c->imax = i + span - 1;
        if (j < c->jmin) c->jmin = j;
        if (j + span - 1 > c->jmax) c->jmax = j + span - 1;
        if (k < c->kmin) c->kmin = k;
        if (k + span - 1 > c->kmax) c->kmax = k + span - 1;
    }
    c->nleaves++;
}

static void leaf_columns(void *vctx, int32_t i, int32_t j, int32_t k, int32_t span) {
    leaf_ctx *c = vctx;
    for (int32_t jj = j; jj < j + span; jj++)
        for (int32_t ii = i; ii < i + span; ii++) {
            size_t col = (size_t)(jj - c->j0) * c->ny + (size_t)(ii - c->i0);
            if (c->cnt[col] == 0) {
                c->topk[col] = k + span - 1;
                c->botk[col] = k;
            } else {
                if (k + span - 1 > c->topk[col]) c->topk[col] = k + span - 1;
                if (k < c->botk[col]) c->botk[col] = k;
            }
            c->cnt[col] += span;
        }
}

/* The grid's bytes against the machine's: a few large leaves (a crafted .bt: one depth-1 leaf
 * spans 32768² columns) can ask for a grid far beyond memory: refuse it up front with the
 * estimate. */
static shoal_status grid_fits(const leaf_ctx *c, const shoal_world *w, size_t nx, size_t ny,
                              shoal_error *err) {
    const double need = (double)nx * (double)ny *
                        (double)(sizeof *c->topk + sizeof *c->botk + sizeof *c->cnt +
                                 sizeof *w->top_m + sizeof *w->occ_top_k + 1);
    const double have = machine_bytes();
    if (have > 0 && need > have)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                               "the top-of-seabed grid of %zu x %zu columns needs about %.1f "
                               "GB, more than the %.1f GB this process may use (a .bt with "
                               "very large leaves?)",
                               nx, ny, need / 1e9, have / 1e9);
    return SHOAL_OK;
}

/* Own flags: empty, overhang (the occupied voxels are not one run); each column's top, as a
 * depth and as the tree's index (indices lie in [−32768, 32767], octomap_shim.h). */
static void column_flags(const leaf_ctx *c, shoal_world *w, size_t ncol) {
    const double res = w->res_m;
    for (size_t q = 0; q < ncol; q++) {
        if (c->cnt[q] == 0) {
            w->flag[q] = SHOAL_WORLD_F_EMPTY;
            w->top_m[q] = (float)w->bottom_m;
            w->occ_top_k[q] = INT16_MIN;
        } else {
            w->top_m[q] = (float)(-(c->topk[q] + 1) * res);
            w->occ_top_k[q] = (int16_t)c->topk[q];
            if (c->cnt[q] != c->topk[q] - c->botk[q] + 1) {
                w->flag[q] = SHOAL_WORLD_F_OVERHANG;
                w->columns_overhang++;
            }
        }
    }
}

/* Ray flag: an empty or overhung column among the 3×3 around (also off the grid), or a
 * neighbour whose top differs by more than one voxel. The bilinear stencil of a point in
 * column (a, b) uses (a, b) and three of its 8 neighbours, so with neither it lies within
 * one voxel of (a, b)'s own top: of the ray's answer. */
static void ray_flags(const leaf_ctx *c, shoal_world *w, size_t nx, size_t ny) {
    for (size_t a = 0; a < nx; a++)
        for (size_t b = 0; b < ny; b++) {
            size_t q = a * ny + b;
            int ray = 0;
            for (int da = -1; da <= 1 && !ray; da++)
                for (int db = -1; db <= 1 && !ray; db++) {
                    long aa = (long)a + da, bb = (long)b + db;
                    if (aa < 0 || bb < 0 || aa >= (long)nx || bb >= (long)ny) {
                        ray = 1;
                        break;
                    }
                    size_t r = (size_t)aa * ny + (size_t)bb;
                    if (w->flag[r] & (SHOAL_WORLD_F_EMPTY | SHOAL_WORLD_F_OVERHANG))
                        ray = 1;
                    else if (!(w->flag[q] & SHOAL_WORLD_F_EMPTY) &&
                             abs(c->topk[r] - c->topk[q]) > 1)
                        ray = 1;
                }
            if (ray) {
                w->flag[q] |= SHOAL_WORLD_F_RAY;
                w->columns_ray++;
            }
        }
}

/* Hull-reject blocks: B columns ≥ 8 m a side, so a hull of bounding radius <= B·res around
 * its centre's block touches only the 3×3 blocks around it. */
static shoal_status hull_blocks(shoal_world *w, size_t nx, size_t ny, shoal_error *err) {
    int B = (int)ceil(8.0 / w->res_m);
    if (B < 1) B = 1;
    if (B > 4096) B = 4096;
    w->block = B;
    w->bnx = (nx + (size_t)B - 1) / (size_t)B + 2;
    w->bny = (ny + (size_t)B - 1) / (size_t)B + 2;
    float *raw = malloc(w->bnx * w->bny * sizeof *raw);
    /* one more: FLT_MAX after the last block, what the vectorised reject reads off them */
    w->block_top_m = malloc((w->bnx * w->bny + 1) * sizeof *w->block_top_m);
    if (!raw || !w->block_top_m) {
        free(raw);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory for hull blocks");
    }
    for (size_t q = 0; q < w->bnx * w->bny; q++) raw[q] = FLT_MAX;
    for (size_t a = 0; a < nx; a++)
        for (size_t b = 0; b < ny; b++) {
            size_t q = a * ny + b;
            if (w->flag[q] & SHOAL_WORLD_F_EMPTY) continue;
            size_t p = (a / (size_t)B + 1) * w->bny + (b / (size_t)B + 1);
            if (w->top_m[q] < raw[p]) raw[p] = w->top_m[q];
        }
    for (size_t p = 0; p < w->bnx; p++)
        for (size_t r = 0; r < w->bny; r++) {
            float m = FLT_MAX;
            for (int dp = -1; dp <= 1; dp++)
                for (int dr = -1; dr <= 1; dr++) {
                    long pp = (long)p + dp, rr = (long)r + dr;
                    if (pp < 0 || rr < 0 || pp >= (long)w->bnx || rr >= (long)w->bny) continue;
                    float v = raw[(size_t)pp * w->bny + (size_t)rr];
                    if (v < m) m = v;
                }
            w->block_top_m[p * w->bny + r] = m;
        }
    w->block_top_m[w->bnx * w->bny] = FLT_MAX;
    free(raw);
    return SHOAL_OK;
}

shoal_status shoal_world_derive_grids(shoal_world *w, shoal_error *err) {
    leaf_ctx c;
    memset(&c, 0, sizeof c);
    shoal_status st = shoal_world_octree_leaves(w->tree, leaf_bounds, &c, err);
    if (st) return st;
    const double res = w->res_m;
    if (c.nleaves == 0) { /* open water: nothing to stand on */
        w->gnx = w->gny = 0;
        w->bottom_m = 0;
        for (int k = 0; k < 3; k++) w->min_m[k] = w->max_m[k] = 0;
        return SHOAL_OK;
    }
    w->j0 = c.jmin;
    w->i0 = c.imin;
    w->gnx = (size_t)(c.jmax - c.jmin + 1);
    w->gny = (size_t)(c.imax - c.imin + 1);
    w->min_m[0] = c.jmin * res, w->max_m[0] = (c.jmax + 1) * res;
    w->min_m[1] = c.imin * res, w->max_m[1] = (c.imax + 1) * res;
    w->min_m[2] = -(c.kmax + 1) * res, w->max_m[2] = -c.kmin * res;
    w->bottom_m = -c.kmin * res;
    const size_t nx = w->gnx, ny = w->gny, ncol = nx * ny;
    if ((st = grid_fits(&c, w, nx, ny, err))) return st;
    c.j0 = w->j0;
    c.i0 = w->i0;
    c.ny = ny;
    c.topk = malloc(ncol * sizeof *c.topk);
    c.botk = malloc(ncol * sizeof *c.botk);
    c.cnt = calloc(ncol, sizeof *c.cnt);
    w->top_m = malloc(ncol * sizeof *w->top_m);
    w->occ_top_k = malloc(ncol * sizeof *w->occ_top_k);
    w->flag = calloc(ncol, 1);
    if (!c.topk || !c.botk || !c.cnt || !w->top_m || !w->occ_top_k || !w->flag) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                             "out of memory for the %zu x %zu top-of-seabed grid", nx, ny);
        goto done;
    }
    c.nleaves = 0;
    if ((st = shoal_world_octree_leaves(w->tree, leaf_columns, &c, err))) goto done;

    column_flags(&c, w, ncol);
    ray_flags(&c, w, nx, ny);
    st = hull_blocks(w, nx, ny, err);
done:
    free(c.topk);
    free(c.botk);
    free(c.cnt);
    return st;
}

/* The seabed surface of a world read from a .bt, which says nothing of what is seabed and what
 * an obstacle: each column's lowest occupied run is its seabed (an arch's roof, a box on the
 * bottom are above it), its top face the surface; an empty column has none. Columns without an
 * overhang hold one run, whose top is the grid's; the others are walked up from their lowest
 * voxel. */
static shoal_status seabed_from_tree(shoal_world *w, shoal_error *err) {
    const size_t nx = w->gnx, ny = w->gny;
    if (nx == 0) return SHOAL_OK;
    w->sb_top_m = malloc(nx * ny * sizeof *w->sb_top_m);
    if (!w->sb_top_m)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                               "out of memory for the %zu x %zu seabed surface", nx, ny);
    w->sb_j0 = w->j0;
    w->sb_i0 = w->i0;
    w->sb_nx = nx;
    w->sb_ny = ny;
    const double res = w->res_m;
    const int32_t kbot = (int32_t)llround(-w->bottom_m / res); /* the deepest voxel's k */
    for (size_t a = 0; a < nx; a++)
        for (size_t b = 0; b < ny; b++) {
            const size_t q = a * ny + b;
            if (w->flag[q] & SHOAL_WORLD_F_EMPTY) {
                w->sb_top_m[q] = NAN;
                continue;
            }
            if (!(w->flag[q] & SHOAL_WORLD_F_OVERHANG)) {
                w->sb_top_m[q] = w->top_m[q];
                continue;
            }
            const double X = (w->i0 + (double)b + 0.5) * res, Y = (w->j0 + (double)a + 0.5) * res;
            const double ktop = -(double)w->top_m[q] / res - 1.0;
            double k = kbot;
            while (k <= ktop && !shoal_world_octree_occupied(w->tree, X, Y, (k + 0.5) * res)) k++;
            while (k <= ktop && shoal_world_octree_occupied(w->tree, X, Y, (k + 0.5) * res)) k++;
            w->sb_top_m[q] = (float)(-k * res);
        }
    return SHOAL_OK;
}

/* Per seabed column: does it hold an obstacle or an overhang, i.e. is its topmost occupied voxel
 * above the seabed's own top voxel (top faces on the same voxel lattice, so "above" is by at
 * least one voxel; half a voxel decides), or is it occupied, free, occupied again? */
static shoal_status obstacle_columns(shoal_world *w, shoal_error *err) {
    const size_t nx = w->sb_nx, ny = w->sb_ny;
    w->sb_obst = calloc(nx * ny > 0 ? nx * ny : 1, 1);
    if (!w->sb_obst)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                               "out of memory for the %zu x %zu seabed columns", nx, ny);
    for (size_t a = 0; a < nx; a++)
        for (size_t b = 0; b < ny; b++) {
            const size_t q = a * ny + b;
            const double top = w->sb_top_m[q];
            const long ga = (long)w->sb_j0 + (long)a - w->j0, gb = (long)w->sb_i0 + (long)b - w->i0;
            if (isnan(top) || ga < 0 || gb < 0 || ga >= (long)w->gnx || gb >= (long)w->gny)
                continue;
            const size_t g = (size_t)ga * w->gny + (size_t)gb;
            w->sb_obst[q] = (unsigned char)((w->flag[g] & SHOAL_WORLD_F_OVERHANG) ||
                                            (double)w->top_m[g] < top - 0.5 * w->res_m);
            w->sb_any_obst |= w->sb_obst[q];
        }
    return SHOAL_OK;
}

/* The summed-area table of the seabed surface's holes (shoal_world_seabed_covers):
 *   S[a][b] = #{(a', b') : a' < a, b' < b, sb_top_m[a'][b'] is NaN},
 * (sb_nx + 1) × (sb_ny + 1), so the holes in columns [a0, a1] × [b0, b1] are
 * S[a1+1][b1+1] − S[a0][b1+1] − S[a1+1][b0] + S[a0][b0]. */
static shoal_status seabed_holes_index(shoal_world *w, shoal_error *err) {
    if (!w->sb_top_m) return SHOAL_OK;
    const size_t nx = w->sb_nx, ny = w->sb_ny, sy = ny + 1;
    if ((uint64_t)nx * ny > UINT32_MAX)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "the seabed has %zu x %zu columns (at most 2^32)", nx, ny);
    w->sb_holes = calloc((nx + 1) * sy, sizeof *w->sb_holes);
    if (!w->sb_holes)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                               "out of memory for the %zu x %zu seabed index", nx, ny);
    for (size_t a = 0; a < nx; a++) {
        uint32_t row = 0;
        for (size_t b = 0; b < ny; b++) {
            row += isnan(w->sb_top_m[a * ny + b]) ? 1u : 0u;
            w->sb_holes[(a + 1) * sy + b + 1] = w->sb_holes[a * sy + b + 1] + row;
        }
    }
    return SHOAL_OK;
}

/* ---- create / destroy ---- */

void shoal_world_destroy(shoal_world *w) {
    if (!w) return;
    shoal_world_octree_destroy(w->tree);
    free(w->top_m);
    free(w->occ_top_k);
    free(w->flag);
    free(w->block_top_m);
    free(w->sb_top_m);
    free(w->sb_obst);
    shoal_world_surface_free(&w->surf);
    free(w->sb_holes);
    shoal_world_current_free(w->current);
    free(w);
}

shoal_status shoal_world_create(const shoal_world_def *def, shoal_world **out, shoal_error *err) {
    const char *src = src_of(def);
    shoal_status st;
    if (!(def->thickness_m >= 0) || !isfinite(def->thickness_m))
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0, "thickness_m must be >= 0 (got %g)",
                               def->thickness_m);
    if (!(def->altitude_margin_m >= 0) || !isfinite(def->altitude_margin_m))
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "altitude_margin_m must be >= 0 (got %g)", def->altitude_margin_m);
    if (def->nobstacles > SHOAL_WORLD_MAX_OBSTACLES)
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0, "at most %d obstacles (got %zu)",
                               SHOAL_WORLD_MAX_OBSTACLES, def->nobstacles);
    int from_file = def->seabed == SHOAL_WORLD_SEABED_OCTOMAP;
    if (!from_file && (!(def->resolution_m > 0) || !isfinite(def->resolution_m)))
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0, "resolution_m must be > 0 (got %g)",
                               def->resolution_m);
    shoal_world *w = calloc(1, sizeof *w);
    if (!w) return shoal_error_set(err, SHOAL_ERR_NOMEM, src, 0, 0, "out of memory");
    w->margin_m = def->altitude_margin_m;
#ifdef SHOAL_WORLD_X86
    __builtin_cpu_init();
    w->avx2 = __builtin_cpu_supports("avx2") != 0;
#endif
    if (from_file) {
        if ((st = shoal_world_octree_read_bt(def->seabed_path, &w->tree, err))) goto fail;
        double r = shoal_world_octree_resolution(w->tree);
        if (def->resolution_m > 0 && fabs(def->resolution_m - r) > 1e-9 * r) {
            st = shoal_error_set(err, SHOAL_ERR_INVALID, src, 0, 0,
                                 "resolution_m = %g m differs from the .bt file's %g m (%s)",
                                 def->resolution_m, r, def->seabed_path);
            goto fail;
        }
    } else {
        if ((st = shoal_world_octree_create(def->resolution_m, &w->tree, err))) goto fail;
    }
    w->res_m = shoal_world_octree_resolution(w->tree);
    w->inv_res = 1.0 / w->res_m;
    if (def->seabed == SHOAL_WORLD_SEABED_PROCEDURAL || def->seabed == SHOAL_WORLD_SEABED_GRID) {
        if ((st = build_seabed(def, w, w->res_m, err))) goto fail;
        w->surf.avx2 = w->avx2;
    } else if (def->seabed != SHOAL_WORLD_SEABED_NONE && !from_file) {
        st = shoal_error_set(err, SHOAL_ERR_UNKNOWN, src, 0, 0, "unknown seabed kind %d",
                             (int)def->seabed);
        goto fail;
    }
    for (size_t k = 0; k < def->nobstacles; k++)
        if ((st = build_obstacle(def, &def->obstacles[k], k, w->tree, w->res_m, err))) goto fail;
    if ((st = shoal_world_octree_finish(w->tree, err))) goto fail;
    if ((st = shoal_world_derive_grids(w, err))) goto fail;
    if (from_file && (st = seabed_from_tree(w, err))) goto fail;
    if (w->surf.kind != SHOAL_WORLD_SURF_NONE && w->sb_top_m && (st = obstacle_columns(w, err)))
        goto fail;
    if ((st = seabed_holes_index(w, err))) goto fail;
    *out = w;
    return SHOAL_OK;
fail:
    shoal_world_destroy(w);
    return st;
}

shoal_status shoal_world_save_bt(const shoal_world *w, const char *path, shoal_error *err) {
    char *data = NULL;
    size_t len = 0;
    shoal_status st = shoal_world_octree_bt_bytes(w->tree, &data, &len, err);
    if (st) return st;
    st = shoal_write_file_atomic(path, data, len, err);
    free(data);
    return st;
}

const shoal_world_current *shoal_world_current_of(const shoal_world *w) { return w->current; }

void shoal_world_get_info(const shoal_world *w, shoal_world_info *info) {
    memset(info, 0, sizeof *info);
    info->resolution_m = w->res_m;
    memcpy(info->min_m, w->min_m, sizeof info->min_m);
    memcpy(info->max_m, w->max_m, sizeof info->max_m);
    info->grid_nx = w->gnx;
    info->grid_ny = w->gny;
    info->columns_ray = w->columns_ray;
    info->columns_overhang = w->columns_overhang;
    info->leaves = shoal_world_octree_leaf_count(w->tree);
    info->tree_bytes = shoal_world_octree_memory(w->tree);
    const shoal_world_surface *s = &w->surf;
    info->surface_bytes = s->node ? (s->cnx + 1) * (s->cny + 1) * 4 * sizeof *s->node : 0;
    info->surface_cell_m[0] = s->node ? s->ch[0] : 0.0;
    info->surface_cell_m[1] = s->node ? s->ch[1] : 0.0;
    info->surface_bound_m = s->node ? s->bound_m : 0.0;
    info->reject_bytes = w->gnx * w->gny * sizeof *w->occ_top_k;
    info->grid_bytes = w->gnx * w->gny * (sizeof *w->top_m + sizeof *w->flag) +
                       w->bnx * w->bny * sizeof *w->block_top_m + info->surface_bytes +
                       info->reject_bytes;
}
