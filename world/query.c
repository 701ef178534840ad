/* query.c — the per-step world queries over SoA arrays (shoal_world.h): altitude (grid with the
 * OctoMap ray behind it), point occupancy, hull collision and forward range. All const, no
 * allocation, no failure; safe from many threads at once (the OctoMap calls are const search()
 * and castRay()). NED in, the tree frame (X = y, Y = x, Z = −z) only at the shim's door. */
#include <float.h>
#include <math.h>
#include <stdint.h>

#include "world_internal.h"
#include "shoal_math.h"

/* Altitude by the vertical ray: the distance from (x, y, z) down to the top face of the first
 * occupied voxel, +INFINITY if there is none above the bottom of the deepest voxel. */
static double ray_altitude(const shoal_world *w, double x, double y, double z) {
    if (w->gnx == 0) return INFINITY;
    double reach = w->bottom_m - z;
    if (!(reach > 0)) return INFINITY;
    double d;
    if (shoal_world_octree_cast(w->tree, y, x, -z, 0.0, 0.0, -1.0, reach + 0.5 * w->res_m, &d))
        return d;
    return INFINITY;
}

/* Bilinear top-of-seabed depth from the grid, in one pass without branches. Column (a, b) has
 * its centre at x = (j0 + a + 1/2)·res, y = (i0 + b + 1/2)·res, so u = x/res − j0 − 1/2 is the
 * continuous column coordinate, and
 *   T(x, y) = (1−fu)(1−fv) T_a,b + (1−fu) fv T_a,b+1 + fu (1−fv) T_a+1,b + fu fv T_a+1,b+1,
 * with (a, fu), (b, fv) the integer and fractional parts of u, v clamped to the grid.
 * Writes alt = T − z; marks `ray` where the grid is not trusted (the column's ray flag, or
 * alt < margin), `out` where the point is off the grid (no seabed below it). */
#define GRID_PASS(BODY)                                                                        \
    const size_t nx = w->gnx, ny = w->gny;                                                     \
    const float *restrict top = w->top_m;                                                      \
    const unsigned char *restrict flag = w->flag;                                              \
    const double inv = w->inv_res, u0 = w->j0 + 0.5, v0 = w->i0 + 0.5;                         \
    const double umax = (double)(nx - 1), vmax = (double)(ny - 1);                             \
    const size_t amax = nx >= 2 ? nx - 2 : 0, bmax = ny >= 2 ? ny - 2 : 0;                     \
    const size_t a1max = nx - 1, b1max = ny - 1;                                               \
    const double margin = w->margin_m;                                                         \
    for (size_t i = 0; i < n; i++) {                                                           \
        const double u = x[i] * inv - u0, v = y[i] * inv - v0;                                 \
        const int out = !(u >= -0.5 && u <= umax + 0.5 && v >= -0.5 && v <= vmax + 0.5);       \
        const double uc = fmin(fmax(u, 0.0), umax), vc = fmin(fmax(v, 0.0), vmax);             \
        size_t a = (size_t)uc, b = (size_t)vc;                                                 \
        a = a < amax ? a : amax;                                                               \
        b = b < bmax ? b : bmax;                                                               \
        const size_t a1 = a + 1 < a1max ? a + 1 : a1max, b1 = b + 1 < b1max ? b + 1 : b1max;   \
        const double fu = uc - (double)a, fv = vc - (double)b;                                 \
        const double t = (1.0 - fu) * ((1.0 - fv) * top[a * ny + b] + fv * top[a * ny + b1]) + \
                         fu * ((1.0 - fv) * top[a1 * ny + b] + fv * top[a1 * ny + b1]);        \
        const size_t ac = (size_t)fmin(fmax(u + 0.5, 0.0), umax);                              \
        const size_t bc = (size_t)fmin(fmax(v + 0.5, 0.0), vmax);                              \
        const double alt = t - z[i];                                                           \
        const int ray = ((flag[ac * ny + bc] & SHOAL_WORLD_F_RAY) != 0) | (alt < margin);      \
        BODY                                                                                   \
    }

/* The seabed column of (x, y) in the sb_* grid, or SIZE_MAX when there is none. */
static size_t seabed_column(const shoal_world *w, double x, double y) {
    const double a = floor(x * w->inv_res) - w->sb_j0, b = floor(y * w->inv_res) - w->sb_i0;
    if (!(a >= 0 && a < (double)w->sb_nx && b >= 0 && b < (double)w->sb_ny)) return SIZE_MAX;
    return (size_t)a * w->sb_ny + (size_t)b;
}

/* Which of points [0, n) the surface alone cannot answer: need[i] = 1 where alt_m[i] = S − z is
 * NaN (no surface there), or its seabed column is off the grid or has no seabed (sb_top_m NaN);
 * col[i] the column's index (for the caller's look at sb_obst, which in this loop would keep
 * GCC from vectorising it). Branch-free: the column is seabed_column's, floor(x/res) − sb_j0,
 * with x clamped first to ±2²⁰ voxels (beyond OctoMap's ±2¹⁵: off the grid either way, and the
 * int32 floor holds), clamped onto the grid and read unconditionally. */
static SHOAL_WORLD_KERNEL void surface_needs(const shoal_world *w, size_t n,
                                             const double *restrict x, const double *restrict y,
                                             const double *restrict alt_m, int64_t *restrict need,
                                             int32_t *restrict col, int64_t *restrict any_need) {
    const double inv = w->inv_res, L = 1048576.0 * w->res_m, j0 = w->sb_j0, i0 = w->sb_i0;
    const double nx = (double)w->sb_nx, ny = (double)w->sb_ny;
    const float *restrict top = w->sb_top_m;
    int64_t any = 0;
    for (size_t i = 0; i < n; i++) {
        double xc = x[i] > -L ? x[i] : -L, yc = y[i] > -L ? y[i] : -L;
        xc = xc < L ? xc : L;
        yc = yc < L ? yc : L;
        const double a = shoal_world_floor_small(xc * inv) - j0;
        const double b = shoal_world_floor_small(yc * inv) - i0;
        const int32_t in = (a >= 0) & (a < nx) & (b >= 0) & (b < ny);
        double ac = a > 0.0 ? a : 0.0, bc = b > 0.0 ? b : 0.0;
        ac = ac < nx - 1 ? ac : nx - 1;
        bc = bc < ny - 1 ? bc : ny - 1;
        const int32_t q = (int32_t)(ac * ny + bc);
        const float t = top[q];
        col[i] = q;
        const int64_t ni = (alt_m[i] != alt_m[i]) | (1 - in) | (t != t);
        need[i] = ni;
        any |= ni;
    }
    *any_need = any;
}

SHOAL_WORLD_DISPATCH(surface_needs,
                     (const shoal_world *w, size_t n, const double *restrict x,
                      const double *restrict y, const double *restrict alt_m,
                      int64_t *restrict need, int32_t *restrict col, int64_t *restrict any_need),
                     (w, n, x, y, alt_m, need, col, any_need), w->avx2)

/* Altitude over a world with a continuous surface S: S − z, except
 *  - where the point's column has no seabed or S none (off the extent, no data): the ray, as a
 *    .bt world answers;
 *  - where the column holds an obstacle or overhang: the ray too, and if it stops on an occupied
 *    voxel above the seabed's own top voxel (an obstacle's top, an arch's roof) that distance
 *    when shorter; under an arch the ray reaches the seabed and S answers.
 * Pass 1 writes S − z everywhere (NaN where the ray is needed), pass 2 finds the points S alone
 * cannot answer (surface_needs), pass 3 visits those few. */
static void surface_point(const shoal_world *w, size_t i, const double *restrict x,
                          const double *restrict y, const double *restrict z,
                          double *restrict alt_m, unsigned char *restrict path) {
    const size_t q = seabed_column(w, x[i], y[i]);
    const double top = q == SIZE_MAX ? NAN : (double)w->sb_top_m[q];
    unsigned char p = SHOAL_WORLD_PATH_SURFACE;
    if (isnan(alt_m[i]) || isnan(top)) {
        alt_m[i] = ray_altitude(w, x[i], y[i], z[i]);
        p = isinf(alt_m[i]) ? SHOAL_WORLD_PATH_OUTSIDE : SHOAL_WORLD_PATH_RAY;
    } else if (w->sb_obst[q]) {
        const double d = ray_altitude(w, x[i], y[i], z[i]);
        if (z[i] + d < top - 0.5 * w->res_m && d < alt_m[i]) {
            alt_m[i] = d;
            p = SHOAL_WORLD_PATH_RAY;
        }
    }
    if (path) path[i] = p;
}

static void surface_altitude(const shoal_world *w, size_t n, const double *restrict x,
                             const double *restrict y, const double *restrict z,
                             double *restrict alt_m, unsigned char *restrict path) {
    if (!shoal_world_surface_alt(&w->surf, n, x, y, z, alt_m)) {
        shoal_world_surface_eval(&w->surf, n, x, y, alt_m);
        for (size_t i = 0; i < n; i++) alt_m[i] -= z[i];
    }
    /* the kernel's column indices are int32 and it reads a column of the grid for every point */
    if (!((double)w->sb_nx * (double)w->sb_ny < 2147483647.0) || w->sb_nx == 0 || w->sb_ny == 0) {
        for (size_t i = 0; i < n; i++) surface_point(w, i, x, y, z, alt_m, path);
        return;
    }
    enum { CHUNK = 64 };
    int64_t need[CHUNK];
    int32_t col[CHUNK];
    const unsigned char *obst = w->sb_obst;
    for (size_t i0 = 0; i0 < n; i0 += CHUNK) {
        const size_t m = n - i0 < CHUNK ? n - i0 : CHUNK;
        int64_t any = 0;
        surface_needs_any(w, m, x + i0, y + i0, alt_m + i0, need, col, &any);
        if (!any && !w->sb_any_obst) { /* (the usual case: the surface answers every point) */
            if (path)
                for (size_t k = 0; k < m; k++) path[i0 + k] = SHOAL_WORLD_PATH_SURFACE;
            continue;
        }
        for (size_t k = 0; k < m; k++)
            if (need[k] || obst[col[k]]) /* (a column on the grid where need is 0) */
                surface_point(w, i0 + k, x, y, z, alt_m, path);
            else if (path)
                path[i0 + k] = SHOAL_WORLD_PATH_SURFACE;
    }
}

void shoal_world_surface_depth(const shoal_world *w, size_t n, const double *restrict x,
                               const double *restrict y, double *restrict depth_m) {
    shoal_world_surface_eval(&w->surf, n, x, y, depth_m);
}

void shoal_world_surface_closed_form(const shoal_world *w, size_t n, const double *restrict x,
                                     const double *restrict y, double *restrict depth_m) {
    shoal_world_surface_exact(&w->surf, n, x, y, depth_m);
}

void shoal_world_altitude(const shoal_world *w, size_t n, const double *restrict x,
                          const double *restrict y, const double *restrict z,
                          double *restrict alt_m, unsigned char *restrict path) {
    if (w->surf.kind != SHOAL_WORLD_SURF_NONE && w->sb_obst) {
        surface_altitude(w, n, x, y, z, alt_m, path);
        return;
    }
    if (w->gnx == 0) {
        for (size_t i = 0; i < n; i++) alt_m[i] = INFINITY;
        if (path)
            for (size_t i = 0; i < n; i++) path[i] = SHOAL_WORLD_PATH_OUTSIDE;
        return;
    }
    /* Pass 1, branch-free: the grid answer, NaN where the ray must answer, +inf off the grid. */
    { GRID_PASS(alt_m[i] = out ? INFINITY : ray ? NAN : alt;) }
    /* Pass 2: the few marked points go to the OctoMap. */
    for (size_t i = 0; i < n; i++) {
        int r = isnan(alt_m[i]);
        if (path)
            path[i] = r                 ? SHOAL_WORLD_PATH_RAY
                      : isinf(alt_m[i]) ? SHOAL_WORLD_PATH_OUTSIDE
                                        : SHOAL_WORLD_PATH_GRID;
        if (r) alt_m[i] = ray_altitude(w, x[i], y[i], z[i]);
    }
}

void shoal_world_altitude_grid(const shoal_world *w, size_t n, const double *restrict x,
                               const double *restrict y, const double *restrict z,
                               double *restrict alt_m) {
    if (w->gnx == 0) {
        for (size_t i = 0; i < n; i++) alt_m[i] = INFINITY;
        return;
    }
    // clang-format off
    GRID_PASS((void)ray; alt_m[i] = out ? INFINITY : alt;)
    // clang-format on
}

void shoal_world_altitude_ray(const shoal_world *w, size_t n, const double *restrict x,
                              const double *restrict y, const double *restrict z,
                              double *restrict alt_m) {
    for (size_t i = 0; i < n; i++) alt_m[i] = ray_altitude(w, x[i], y[i], z[i]);
}

void shoal_world_occupied(const shoal_world *w, size_t n, const double *restrict x,
                          const double *restrict y, const double *restrict z,
                          unsigned char *restrict occ) {
    for (size_t i = 0; i < n; i++)
        occ[i] = (unsigned char)shoal_world_octree_occupied(w->tree, y[i], x[i], -z[i]);
}

/* The seabed surface in the column of (x, y): the depth of its top voxel's top face, m; NaN where
 * the column has no seabed. */
static double seabed_top(const shoal_world *w, double x, double y) {
    if (!w->sb_top_m) return NAN;
    const double a = floor(x * w->inv_res) - w->sb_j0, b = floor(y * w->inv_res) - w->sb_i0;
    if (!(a >= 0 && a < (double)w->sb_nx && b >= 0 && b < (double)w->sb_ny)) return NAN;
    return w->sb_top_m[(size_t)a * w->sb_ny + (size_t)b];
}

void shoal_world_seabed_depth(const shoal_world *w, size_t n, const double *restrict x,
                              const double *restrict y, double *restrict depth_m) {
    for (size_t i = 0; i < n; i++) depth_m[i] = seabed_top(w, x[i], y[i]);
}

int shoal_world_seabed_covers(const shoal_world *w, double x0, double y0, double x1, double y1) {
    if (!w->sb_holes || !(x0 <= x1) || !(y0 <= y1)) return 0;
    /* The columns seabed_top reads for any point of the rectangle (floor is increasing). */
    const double a0 = floor(x0 * w->inv_res) - w->sb_j0, a1 = floor(x1 * w->inv_res) - w->sb_j0;
    const double b0 = floor(y0 * w->inv_res) - w->sb_i0, b1 = floor(y1 * w->inv_res) - w->sb_i0;
    if (!(a0 >= 0 && a1 < (double)w->sb_nx && b0 >= 0 && b1 < (double)w->sb_ny)) return 0;
    const size_t sy = w->sb_ny + 1, A0 = (size_t)a0, A1 = (size_t)a1 + 1, B0 = (size_t)b0,
                 B1 = (size_t)b1 + 1;
    const uint32_t *S = w->sb_holes;
    return S[A1 * sy + B1] - S[A0 * sy + B1] - S[A1 * sy + B0] + S[A0 * sy + B0] == 0;
}

/* Below the top face of its column's seabed (z > top; NaN, no seabed, compares false). Voxel k
 * holds depths (−(k + 1)·res, −k·res], so this is every depth the top voxel and the column
 * under it hold, filled or not. */
static int below_seabed(const shoal_world *w, const double e[3]) {
    return e[2] > seabed_top(w, e[0], e[1]);
}

void shoal_world_solid(const shoal_world *w, size_t n, const double *restrict x,
                       const double *restrict y, const double *restrict z,
                       unsigned char *restrict solid) {
    for (size_t i = 0; i < n; i++) {
        const double e[3] = {x[i], y[i], z[i]};
        /* Outside the box of the occupied voxels (closed: a voxel's faces are in it) no voxel
         * is occupied, and the tree need not be searched. */
        const int in_box = e[0] >= w->min_m[0] && e[0] <= w->max_m[0] && e[1] >= w->min_m[1] &&
                           e[1] <= w->max_m[1] && e[2] >= w->min_m[2] && e[2] <= w->max_m[2];
        solid[i] = (unsigned char)(below_seabed(w, e) ||
                                   (in_box &&
                                    shoal_world_octree_occupied(w->tree, y[i], x[i], -z[i])));
    }
}

/* Is the body point b (body frame) of a vehicle at p with rotation R solid: below the seabed
 * surface of its column (tested when ground is set), or in an occupied voxel (an obstacle, the
 * seabed's fill)? The tree is searched only where the column map cannot say the point is free
 * (shoal_world_clear_at: above its column's highest occupied voxel, exactly). Fills e with its
 * earth position. */
static int hull_point(const shoal_world *w, const double p[3], const double R[9], double bx,
                      double by, double bz, int ground, double e[3]) {
    e[0] = p[0] + R[0] * bx + R[1] * by + R[2] * bz;
    e[1] = p[1] + R[3] * bx + R[4] * by + R[5] * bz;
    e[2] = p[2] + R[6] * bx + R[7] * by + R[8] * bz;
    return (ground && below_seabed(w, e)) ||
           (!shoal_world_clear_at(w, e[0], e[1], e[2]) &&
            shoal_world_octree_occupied(w->tree, e[1], e[0], -e[2]));
}

/* How far the body point b is below its column's seabed surface, m (0 when above it or there is
 * no seabed). */
static double point_below(const shoal_world *w, const double p[3], const double R[9], double bx,
                          double by, double bz) {
    const double e[3] = {p[0] + R[0] * bx + R[1] * by + R[2] * bz,
                         p[1] + R[3] * bx + R[4] * by + R[5] * bz,
                         p[2] + R[6] * bx + R[7] * by + R[8] * bz};
    const double d = e[2] - seabed_top(w, e[0], e[1]);
    return d > 0 ? d : 0.0;
}

/* The shallowest seabed top within the 3×3 hull blocks around (x, y), m; FLT_MAX when none. */
static double block_top(const shoal_world *w, double x, double y) {
    double B = (double)w->block;
    double pa = floor((x * w->inv_res - w->j0) / B) + 1,
           pb = floor((y * w->inv_res - w->i0) / B) + 1;
    if (!(pa >= 0 && pa < (double)w->bnx && pb >= 0 && pb < (double)w->bny)) return FLT_MAX;
    return w->block_top_m[(size_t)pa * w->bny + (size_t)pb];
}

double shoal_world_hull_bound(double xn, double xt, double r, double xf, double ft) {
    const int fins = ft > 0;
    if (!fins) xf = 0.0, ft = 0.0;
    /* (finite hull lengths: a comparison serves for fmax, without its call) */
    double L = fabs(xn) > fabs(xt) ? fabs(xn) : fabs(xt), rr = r > ft ? r : ft;
    if (fins && fabs(xf) > L) L = fabs(xf);
    return sqrt(L * L + rr * rr);
}

/* The cheap reject of lanes [0, m): top[k] the shallowest seabed top within the 3×3 hull blocks
 * around lane k (m; FLT_MAX when none), need[k] = 0 where the lane's bounding sphere (radius
 * rb[k] ≤ the blocks' reach) is shallower than it: in open water. Branch-free, so it vectorises
 * (a gather of the blocks' tops by an int32 index: worlds of fewer than 2³¹ − 1 blocks, the
 * caller checks). The block is block_top's, floor((x/res − j0)/B) + 1, its argument clamped first
 * (shoal_world_clamp_index: beyond 2³⁰ it is off the blocks either way). */
static SHOAL_WORLD_KERNEL void reject_loop(const shoal_world *w, size_t m, const double *restrict x,
                                           const double *restrict y, const double *restrict z,
                                           const double *restrict rb, double *restrict top,
                                           int64_t *restrict need, int64_t *restrict any_need,
                                           const int pow2) {
    const double B = (double)w->block, invB = 1.0 / B, inv = w->inv_res, j0 = w->j0, i0 = w->i0;
    const double reach_max = (double)w->block * w->res_m;
    const double bnx = (double)w->bnx, bny = (double)w->bny;
    const float *restrict bt = w->block_top_m;
    const int32_t sentinel = (int32_t)(w->bnx * w->bny);
    int64_t any = 0;
    for (size_t k = 0; k < m; k++) {
        const double ca = shoal_world_clamp_index(x[k] * inv - j0);
        const double cb = shoal_world_clamp_index(y[k] * inv - i0);
        /* c/B is c·(1/B) exactly when B is a power of two */
        const double ua = pow2 ? ca * invB : ca / B, ub = pow2 ? cb * invB : cb / B;
        const double pa = shoal_world_floor_small(ua) + 1, pb = shoal_world_floor_small(ub) + 1;
        const int32_t in = (pa >= 0) & (pa < bnx) & (pb >= 0) & (pb < bny);
        /* the block, clamped onto the blocks; off them the sentinel after the last block,
         * FLT_MAX (build.c): selects on integers, so GCC vectorises it */
        double pac = pa > 0.0 ? pa : 0.0, pbc = pb > 0.0 ? pb : 0.0;
        pac = pac < bnx - 1 ? pac : bnx - 1;
        pbc = pbc < bny - 1 ? pbc : bny - 1;
        const int32_t qi = (int32_t)(pac * bny + pbc);
        const int32_t q = qi + (sentinel - qi) * (1 - in);
        const double t = (double)bt[q];
        top[k] = t;
        const double zr = z[k] + rb[k];
        const int64_t nk = !((rb[k] <= reach_max) & (zr < t));
        need[k] = nk;
        any |= nk;
    }
    *any_need = any;
}

static SHOAL_WORLD_KERNEL void collide_reject(const shoal_world *w, size_t m,
                                              const double *restrict x, const double *restrict y,
                                              const double *restrict z, const double *restrict rb,
                                              double *restrict top, int64_t *restrict need,
                                              int64_t *restrict any_need) {
    if ((w->block & (w->block - 1)) == 0)
        reject_loop(w, m, x, y, z, rb, top, need, any_need, 1);
    else
        reject_loop(w, m, x, y, z, rb, top, need, any_need, 0);
}

/* Lane i's hull points, nose to fins, against solid ground; its bounding sphere (radius Rb)
 * reaches the shallowest seabed top nearby, top. */
static void collide_lane(const shoal_world *w, const shoal_world_hull *hull, size_t i, double Rb,
                         double top, const double *restrict x, const double *restrict y,
                         const double *restrict z, const double *restrict qw,
                         const double *restrict qx, const double *restrict qy,
                         const double *restrict qz, unsigned char *restrict hit,
                         double *restrict cx, double *restrict cy, double *restrict cz) {
    const int ns = hull->stations > 0 ? hull->stations : 0;
    const double reach_max = (double)w->block * w->res_m;
    const double xn = hull->nose_x_m[i], xt = hull->tail_x_m[i], r = hull->radius_m[i];
    const int fins = hull->fin_x_m && hull->fin_tip_m && hull->fin_tip_m[i] > 0;
    const double xf = fins ? hull->fin_x_m[i] : 0.0, ft = fins ? hull->fin_tip_m[i] : 0.0;
    /* Every seabed column is occupied from its surface (at or below top) down fill_m: a hull
     * point no deeper than top + fill_m is below its column's surface only inside the fill,
     * where the voxel test finds it. Deeper, the surface is tested too (1 mm covers the
     * single-precision top). */
    const int ground = !(Rb <= reach_max && z[i] + Rb + 1e-3 < top + w->fill_m);
    double R[9], e[3];
    shoal_quat_rot_normalised(qw[i], qx[i], qy[i], qz[i], R);
    const double p[3] = {x[i], y[i], z[i]};
    int found = hull_point(w, p, R, xn, 0, 0, ground, e);
    for (int k = 1; k <= ns && !found; k++) {
        double xs = xn + (xt - xn) * (double)k / (double)(ns + 1);
        found = hull_point(w, p, R, xs, r, 0, ground, e) ||
                hull_point(w, p, R, xs, -r, 0, ground, e) ||
                hull_point(w, p, R, xs, 0, r, ground, e) ||
                hull_point(w, p, R, xs, 0, -r, ground, e);
    }
    if (!found) found = hull_point(w, p, R, xt, 0, 0, ground, e);
    if (!found && fins)
        found = hull_point(w, p, R, xf, ft, 0, ground, e) ||
                hull_point(w, p, R, xf, -ft, 0, ground, e) ||
                hull_point(w, p, R, xf, 0, ft, ground, e) ||
                hull_point(w, p, R, xf, 0, -ft, ground, e);
    if (found) {
        hit[i] = 1;
        if (cx) cx[i] = e[0];
        if (cy) cy[i] = e[1];
        if (cz) cz[i] = e[2];
    }
}

SHOAL_WORLD_DISPATCH(collide_reject,
                     (const shoal_world *w, size_t m, const double *restrict x,
                      const double *restrict y, const double *restrict z, const double *restrict rb,
                      double *restrict top, int64_t *restrict need, int64_t *restrict any_need),
                     (w, m, x, y, z, rb, top, need, any_need), w->avx2)

/* same[k] = 1 where lane i0 + k's hull numbers equal lane i0 + k − 1's (k ≥ 1; same[0] is not
 * written). Equal numbers give the same bound: it is a function of them (−0 and +0 alike). */
static SHOAL_WORLD_KERNEL void same_hull(const shoal_world *w, const shoal_world_hull *hull,
                                         size_t i0, size_t m, int64_t *restrict same) {
    (void)w;
    const double *restrict xn = hull->nose_x_m + i0, *restrict xt = hull->tail_x_m + i0,
                           *restrict r = hull->radius_m + i0;
    if (hull->fin_x_m && hull->fin_tip_m) {
        const double *restrict xf = hull->fin_x_m + i0, *restrict ft = hull->fin_tip_m + i0;
        for (size_t k = 1; k < m; k++)
            same[k] = (xn[k] == xn[k - 1]) & (xt[k] == xt[k - 1]) & (r[k] == r[k - 1]) &
                      (xf[k] == xf[k - 1]) & (ft[k] == ft[k - 1]);
    } else
        for (size_t k = 1; k < m; k++)
            same[k] = (xn[k] == xn[k - 1]) & (xt[k] == xt[k - 1]) & (r[k] == r[k - 1]);
}

SHOAL_WORLD_DISPATCH(same_hull,
                     (const shoal_world *w, const shoal_world_hull *hull, size_t i0, size_t m,
                      int64_t *restrict same),
                     (w, hull, i0, m, same), w->avx2)

void shoal_world_collide(const shoal_world *w, const shoal_world_hull *hull, size_t n,
                         const double *restrict x, const double *restrict y,
                         const double *restrict z, const double *restrict qw,
                         const double *restrict qx, const double *restrict qy,
                         const double *restrict qz, unsigned char *restrict hit,
                         double *restrict cx, double *restrict cy, double *restrict cz) {
    for (size_t i = 0; i < n; i++) hit[i] = 0;
    if (cx)
        for (size_t i = 0; i < n; i++) cx[i] = NAN;
    if (cy)
        for (size_t i = 0; i < n; i++) cy[i] = NAN;
    if (cz)
        for (size_t i = 0; i < n; i++) cz[i] = NAN;
    if (w->gnx == 0) return;
    /* In chunks: the reject over the chunk (vectorised), then the full test of the few lanes
     * it leaves. */
    enum { CHUNK = 64 };
    double rb[CHUNK], top[CHUNK];
    int64_t need[CHUNK], same[CHUNK];
    const int small = (double)w->bnx * (double)w->bny < 2147483647.0;
    for (size_t i0 = 0; i0 < n; i0 += CHUNK) {
        const size_t m = n - i0 < CHUNK ? n - i0 : CHUNK;
        /* The lanes of a chunk mostly share one hull: its bound is computed once per run of
         * equal numbers (same_hull, vectorised, marks a lane whose hull is the previous one's) */
        same_hull_any(w, hull, i0, m, same);
        int64_t all = 1;
        for (size_t k = 1; k < m; k++) all &= same[k];
        double hb = 0.0;
        if (all) { /* one hull over the chunk (the usual case): one bound */
            const int fins = hull->fin_x_m && hull->fin_tip_m;
            hb = shoal_world_hull_bound(hull->nose_x_m[i0], hull->tail_x_m[i0], hull->radius_m[i0],
                                        fins ? hull->fin_x_m[i0] : 0.0,
                                        fins ? hull->fin_tip_m[i0] : 0.0);
            for (size_t k = 0; k < m; k++) rb[k] = hb;
        } else
        for (size_t k = 0; k < m; k++) {
            const size_t i = i0 + k;
            if (k == 0 || !same[k]) {
                const int fins = hull->fin_x_m && hull->fin_tip_m;
                hb = shoal_world_hull_bound(hull->nose_x_m[i], hull->tail_x_m[i], hull->radius_m[i],
                                            fins ? hull->fin_x_m[i] : 0.0,
                                            fins ? hull->fin_tip_m[i] : 0.0);
            }
            rb[k] = hb;
        }
        int64_t any = 1;
        if (small)
            collide_reject_any(w, m, x + i0, y + i0, z + i0, rb, top, need, &any);
        else
            for (size_t k = 0; k < m; k++) {
                top[k] = block_top(w, x[i0 + k], y[i0 + k]);
                need[k] = !(rb[k] <= (double)w->block * w->res_m && z[i0 + k] + rb[k] < top[k]);
            }
        for (size_t k = 0; any && k < m; k++) /* (none: every lane in open water) */
            if (need[k])
                collide_lane(w, hull, i0 + k, rb[k], top[k], x, y, z, qw, qx, qy, qz, hit, cx, cy,
                             cz);
    }
}

void shoal_world_hull_below(const shoal_world *w, const shoal_world_hull *hull, size_t n,
                            const double *restrict x, const double *restrict y,
                            const double *restrict z, const double *restrict qw,
                            const double *restrict qx, const double *restrict qy,
                            const double *restrict qz, double *restrict below_m) {
    const int ns = hull->stations > 0 ? hull->stations : 0;
    for (size_t i = 0; i < n; i++) {
        const double xn = hull->nose_x_m[i], xt = hull->tail_x_m[i], r = hull->radius_m[i];
        const int fins = hull->fin_x_m && hull->fin_tip_m && hull->fin_tip_m[i] > 0;
        const double xf = fins ? hull->fin_x_m[i] : 0.0, ft = fins ? hull->fin_tip_m[i] : 0.0;
        double R[9];
        shoal_quat_rot_normalised(qw[i], qx[i], qy[i], qz[i], R);
        const double p[3] = {x[i], y[i], z[i]};
        double d = fmax(point_below(w, p, R, xn, 0, 0), point_below(w, p, R, xt, 0, 0));
        for (int k = 1; k <= ns; k++) {
            const double xs = xn + (xt - xn) * (double)k / (double)(ns + 1);
            d = fmax(d,
                     fmax(fmax(point_below(w, p, R, xs, r, 0), point_below(w, p, R, xs, -r, 0)),
                          fmax(point_below(w, p, R, xs, 0, r), point_below(w, p, R, xs, 0, -r))));
        }
        if (fins)
            d = fmax(d,
                     fmax(fmax(point_below(w, p, R, xf, ft, 0), point_below(w, p, R, xf, -ft, 0)),
                          fmax(point_below(w, p, R, xf, 0, ft), point_below(w, p, R, xf, 0, -ft))));
        below_m[i] = d;
    }
}

void shoal_world_range(const shoal_world *w, size_t n, const double *restrict x,
                       const double *restrict y, const double *restrict z,
                       const double *restrict qw, const double *restrict qx,
                       const double *restrict qy, const double *restrict qz, double max_range_m,
                       double *restrict range_m) {
    for (size_t i = 0; i < n; i++) {
        range_m[i] = INFINITY;
        if (w->gnx == 0 || !(max_range_m > 0)) continue;
        double R[9];
        shoal_quat_rot_normalised(qw[i], qx[i], qy[i], qz[i], R);
        /* Body x in the earth frame is R's first column. */
        double d;
        if (shoal_world_octree_cast(w->tree, y[i], x[i], -z[i], R[3], R[0], -R[6], max_range_m, &d))
            range_m[i] = d;
    }
}
