/* current.c — the water current ν_c in the earth frame (vehicle/MODEL.md §9: the hydrodynamic terms
 * use
 * ν_r = ν − ν_c; the fleet rotates v_c into the body frame).
 *   uniform:  v_c(p) = v
 *   layered:  v_c(z) = v_i + (z − z_i)/(z_{i+1} − z_i) · (v_{i+1} − v_i) for z_i <= z <= z_{i+1},
 *             v_0 above z_0, v_{n−1} below z_{n−1}
 *   grid:     v_c(x, y) bilinear between the nodes of a regular horizontal grid, clamped to the
 *             edge nodes outside it; no vertical part. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "world_internal.h"

typedef enum { CUR_UNIFORM = 1, CUR_LAYERED = 2, CUR_GRID = 3 } cur_kind;

struct shoal_world_current {
    cur_kind kind;
    double v[3];     /* uniform, NED m/s */
    size_t n;        /* layers */
    double *depth_m; /* (n) strictly increasing */
    double *lv;      /* (3n) NED m/s */
    size_t nx, ny;   /* grid nodes north, east */
    double x0, y0, dx, dy;
    double *gn, *ge; /* (nx·ny) northward, eastward, m/s; node (a, b) at a·ny + b */
    int avx2;        /* layered_small's AVX2 build runs (the CPU has it) */
};

static shoal_status alloc_current(shoal_world_current **out, shoal_error *err) {
    *out = calloc(1, sizeof **out);
    if (!*out) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    return SHOAL_OK;
}

shoal_status shoal_world_current_uniform(const double v_m_s[3], shoal_world_current **out,
                                         shoal_error *err) {
    for (int i = 0; i < 3; i++)
        if (!isfinite(v_m_s[i]))
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "current component %d must be finite (got %g)", i + 1, v_m_s[i]);
    shoal_world_current *c;
    shoal_status st = alloc_current(&c, err);
    if (st) return st;
    c->kind = CUR_UNIFORM;
    memcpy(c->v, v_m_s, sizeof c->v);
    *out = c;
    return SHOAL_OK;
}

shoal_status shoal_world_current_layered(size_t n, const double *depth_m, const double *v_m_s,
                                         shoal_world_current **out, shoal_error *err) {
    if (n < 1)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "a layered current needs at least one layer (got 0)");
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(depth_m[i]))
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "layer %zu depth must be finite (got %g)", i + 1, depth_m[i]);
        if (i > 0 && !(depth_m[i] > depth_m[i - 1]))
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "layer depths must increase (layer %zu at %g m after %g m)",
                                   i + 1, depth_m[i], depth_m[i - 1]);
        for (int k = 0; k < 3; k++)
            if (!isfinite(v_m_s[3 * i + k]))
                return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                       "layer %zu velocity must be finite (got %g)", i + 1,
                                       v_m_s[3 * i + k]);
    }
    shoal_world_current *c;
    shoal_status st = alloc_current(&c, err);
    if (st) return st;
    c->kind = CUR_LAYERED;
    c->n = n;
#ifdef SHOAL_WORLD_X86
    __builtin_cpu_init();
    c->avx2 = __builtin_cpu_supports("avx2") != 0;
#endif
    c->depth_m = malloc(n * sizeof *c->depth_m);
    c->lv = malloc(3 * n * sizeof *c->lv);
    if (!c->depth_m || !c->lv) {
        shoal_world_current_free(c);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    memcpy(c->depth_m, depth_m, n * sizeof *depth_m);
    memcpy(c->lv, v_m_s, 3 * n * sizeof *v_m_s);
    *out = c;
    return SHOAL_OK;
}

shoal_status shoal_world_current_load_grid(const char *path, shoal_world_current **out,
                                           shoal_error *err) {
    shoal_world_textgrid g;
    shoal_status st = shoal_world_textgrid_load(path, 2, "x y u v", &g, err);
    if (st) return st;
    shoal_world_current *c;
    st = alloc_current(&c, err);
    if (st) {
        shoal_world_textgrid_free(&g);
        return st;
    }
    c->kind = CUR_GRID;
    c->nx = g.nn;
    c->ny = g.ne;
    c->x0 = g.n0_m;
    c->y0 = g.e0_m;
    c->dx = g.dn_m;
    c->dy = g.de_m;
    c->gn = malloc(g.nn * g.ne * sizeof *c->gn);
    c->ge = malloc(g.nn * g.ne * sizeof *c->ge);
    if (!c->gn || !c->ge) {
        shoal_world_textgrid_free(&g);
        shoal_world_current_free(c);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, path, 0, 0, "out of memory");
    }
    /* File columns u (eastward), v (northward); node (r north, c east). */
    for (size_t i = 0; i < g.nn * g.ne; i++) {
        c->ge[i] = g.v[2 * i + 0];
        c->gn[i] = g.v[2 * i + 1];
    }
    shoal_world_textgrid_free(&g);
    *out = c;
    return SHOAL_OK;
}

void shoal_world_current_free(shoal_world_current *c) {
    if (!c) return;
    free(c->depth_m);
    free(c->lv);
    free(c->gn);
    free(c->ge);
    free(c);
}

static inline double clampd(double v, double lo, double hi) {
    return v < lo ? lo : v > hi ? hi : v;
}

/* The layered current of two to four layers, branch-free (so it vectorises): the interval k is
 * the number of inner layers i (1 ≤ i ≤ nl − 2) with z > z_i, which is the scan's k below (the
 * depths increase; NaN compares false in both), and its constants are selected, not loaded by
 * index. The differences z_{k+1} − z_k and v_{k+1} − v_k are the scan's own operations, made
 * before the loop, so the bits are the scan's. Compiled for the baseline and AVX2 (nothing
 * contracted or reassociated: the same bits). */
static SHOAL_WORLD_KERNEL void layered_small(const shoal_world_current *c, size_t n,
                                             const double *restrict z, double *restrict vn,
                                             double *restrict ve, double *restrict vd) {
    const size_t nl = c->n;
    const double *zd = c->depth_m, *lv = c->lv;
    double zk[3], dz[3], b0[3], b1[3], b2[3], d0[3], d1[3], d2[3];
    for (size_t k = 0; k < 3; k++) {
        const size_t j = k + 2 < nl ? k : nl - 2; /* (unused beyond nl − 2) */
        zk[k] = zd[j];
        dz[k] = zd[j + 1] - zd[j];
        b0[k] = lv[3 * j], b1[k] = lv[3 * j + 1], b2[k] = lv[3 * j + 2];
        d0[k] = lv[3 * j + 3] - lv[3 * j];
        d1[k] = lv[3 * j + 4] - lv[3 * j + 1];
        d2[k] = lv[3 * j + 5] - lv[3 * j + 2];
    }
    const double z1 = nl > 2 ? zd[1] : INFINITY, z2 = nl > 3 ? zd[2] : INFINITY;
    for (size_t i = 0; i < n; i++) {
        const double zi = z[i];
        const int64_t u1 = zi > z1, u2 = zi > z2; /* u2 implies u1 */
        const double zz = u2 ? zk[2] : u1 ? zk[1] : zk[0];
        const double den = u2 ? dz[2] : u1 ? dz[1] : dz[0];
        double f = (zi - zz) / den;
        f = f < 0.0 ? 0.0 : f;
        f = f > 1.0 ? 1.0 : f;
        const double c0 = u2 ? b0[2] : u1 ? b0[1] : b0[0], e0 = u2 ? d0[2] : u1 ? d0[1] : d0[0];
        const double c1 = u2 ? b1[2] : u1 ? b1[1] : b1[0], e1 = u2 ? d1[2] : u1 ? d1[1] : d1[0];
        const double c2 = u2 ? b2[2] : u1 ? b2[1] : b2[0], e2 = u2 ? d2[2] : u1 ? d2[1] : d2[0];
        vn[i] = c0 + f * e0;
        ve[i] = c1 + f * e1;
        vd[i] = c2 + f * e2;
    }
}

SHOAL_WORLD_DISPATCH(layered_small,
                     (const shoal_world_current *c, size_t n, const double *restrict z,
                      double *restrict vn, double *restrict ve, double *restrict vd),
                     (c, n, z, vn, ve, vd), c->avx2)

void shoal_world_current_at(const shoal_world_current *c, size_t n, const double *restrict x,
                            const double *restrict y, const double *restrict z, double *restrict vn,
                            double *restrict ve, double *restrict vd) {
    if (!c) {
        for (size_t i = 0; i < n; i++) vn[i] = ve[i] = vd[i] = 0.0;
        return;
    }
    switch (c->kind) {
    case CUR_UNIFORM: {
        const double a = c->v[0], b = c->v[1], d = c->v[2];
        for (size_t i = 0; i < n; i++) {
            vn[i] = a;
            ve[i] = b;
            vd[i] = d;
        }
        return;
    }
    case CUR_LAYERED: {
        const size_t nl = c->n;
        if (nl >= 2 && nl <= 4) {
            layered_small_any(c, n, z, vn, ve, vd);
            return;
        }
        const double *restrict zd = c->depth_m, *restrict lv = c->lv;
        for (size_t i = 0; i < n; i++) {
            /* Layers are few: a linear scan for the interval, then the interpolation. */
            size_t k = 0;
            while (k + 2 < nl && z[i] > zd[k + 1]) k++;
            double f = 0.0;
            size_t k1 = k;
            if (nl > 1) {
                k1 = k + 1;
                f = clampd((z[i] - zd[k]) / (zd[k1] - zd[k]), 0.0, 1.0);
            }
            vn[i] = lv[3 * k] + f * (lv[3 * k1] - lv[3 * k]);
            ve[i] = lv[3 * k + 1] + f * (lv[3 * k1 + 1] - lv[3 * k + 1]);
            vd[i] = lv[3 * k + 2] + f * (lv[3 * k1 + 2] - lv[3 * k + 2]);
        }
        return;
    }
    case CUR_GRID: {
        const size_t ny = c->ny;
        const double umax = (double)(c->nx - 1), vmax = (double)(c->ny - 1);
        const double *restrict gn = c->gn, *restrict ge = c->ge;
        for (size_t i = 0; i < n; i++) {
            (void)z;
            double u = clampd((x[i] - c->x0) / c->dx, 0.0, umax);
            double v = clampd((y[i] - c->y0) / c->dy, 0.0, vmax);
            size_t a = (size_t)u, b = (size_t)v;
            if (a > c->nx - 2) a = c->nx - 2;
            if (b > c->ny - 2) b = c->ny - 2;
            double fu = u - (double)a, fv = v - (double)b;
            size_t i00 = a * ny + b, i01 = i00 + 1, i10 = i00 + ny, i11 = i10 + 1;
            vn[i] = (1 - fu) * ((1 - fv) * gn[i00] + fv * gn[i01]) +
                    fu * ((1 - fv) * gn[i10] + fv * gn[i11]);
            ve[i] = (1 - fu) * ((1 - fv) * ge[i00] + fv * ge[i01]) +
                    fu * ((1 - fv) * ge[i10] + fv * ge[i11]);
            vd[i] = 0.0;
        }
        return;
    }
    }
}
