/* surface.c — the continuous seabed surface the altitude is measured to: a grid seabed's own
 * nodes interpolated bilinearly, or a procedural seabed's closed form, its bumps and seamounts
 * tabulated once on a grid and interpolated bicubically within a proven bound (below, "the
 * grid"), its trenches and slope evaluated at the point (shoal_world.h, "altitude"). The OctoMap
 * holds the closed form sampled at column centres and rounded to voxel faces (build.c); this is
 * the surface before that rounding.
 *
 * The procedural closed form (shoal_world_procedural):
 *   depth(x, y) = depth_m + s_x·x + s_y·y + Σ_k a_k·exp(−d_k(x, y)²/(2σ_k²)),
 * with, per feature k in the builder's order (seeded bumps, seamounts, trenches), a_k = −h (a
 * bump or seamount rises) or +D (a trench deepens) and d_k the distance to the feature: to its
 * centre for a mound, to its segment for a trench. A mound is a trench whose ends coincide
 * (s = 0 below), so one formula serves both.
 * Each feature is summed whole where d_k ≤ 5σ_k and tapered to nothing over 5σ_k–5.5σ_k:
 *   term_k = a_k·e^(−d²/(2σ²))·w(t),  t = (d² − 25σ²)/(5.25σ²) clamped to [0, 1],
 *   w = 1 − t²(3 − 2t)  (smoothstep: w and dw/dt are continuous, 1 and 0 at t = 0, 0 and 0 at 1),
 * so the surface stays C¹ (no step or kink a sensor could see) and each feature moves it by at
 * most |a_k|·e^(−12.5) = 3.73·10⁻⁶·|a_k| (the whole term at d ≥ 5σ): 7.5 µm for a 2 m bump,
 * 93 µm for a 25 m seamount, where a vertical sensor's resolution is centimetres. Summing out to
 * √60·σ_k instead (the term below e^(−30), the closed form to ~10⁻¹³ m) meets ~2× the features:
 * a dense seabed's altitude costs about that much more (world/README.md, "Cost").
 * Features are binned on a square grid of bins over
 * the extent (each bin lists, in the builder's order, every feature whose cut-off box meets it)
 * so a point sums only the features near it. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "world_internal.h"
#include "shoal_math.h"

/* A feature is whole out to d² = 25σ² and tapered to 0 at d² = 30.25σ² (5.5σ): the file's head. */
#define TAPER_SIGMA2 25.0
#define CUT_SIGMA2 30.25
/* At most this many bins and bin entries; coarser bins beyond that. */
#define MAX_BINS (1u << 22)
/* The fields of a bin entry: segment start, direction u = q − p, 1/u·u (0 for a point), a, k,
 * cut², the taper's start d² and 1/(cut² − start). */
enum { E_PX, E_PY, E_UX, E_UY, E_UU, E_A, E_K, E_CUT2, E_T0, E_TI, E_FIELDS };
#define MAX_ENTRIES (1u << 20) /* × 80 bytes of copies: 80 MB at most */

void shoal_world_surface_free(shoal_world_surface *s) {
    if (!s) return;
    shoal_world_bathy_free(&s->bathy);
    free(s->f);
    free(s->bin_off);
    free(s->bin_idx);
    free(s->ent);
    free(s->bin_tr);
    free(s->node);
    memset(s, 0, sizeof *s);
}

/* splitmix64, as world/build.c places the bumps (same sequence, same feature list). */
static double sm_uniform(uint64_t *s) { return shoal_splitmix64_unit(s); }

static void feature_box(const shoal_world_feature *f, double lo[2], double hi[2]) {
    const double r = sqrt(f->cut2_m2);
    lo[0] = fmin(f->px, f->qx) - r, hi[0] = fmax(f->px, f->qx) + r;
    lo[1] = fmin(f->py, f->qy) - r, hi[1] = fmax(f->py, f->qy) + r;
}

/* Can feature f reach a point of the bin [x0, x1] × [y0, y1], i.e. is some point of it within
 * the cut of f? For a mound: d² from its centre to the rectangle below cut² (grown by 1e-9 of
 * itself and 1e-9 m², far above rounding, so a feature that reaches the bin is never left out;
 * one that does not adds exactly 0 to a sum, so leaving it out changes no bit). A trench is
 * kept wherever its box meets the bin. */
static int feature_meets_bin(const shoal_world_feature *f, double x0, double x1, double y0,
                             double y1) {
    if (f->px != f->qx || f->py != f->qy) return 1;
    const double dx = f->px < x0 ? x0 - f->px : f->px > x1 ? f->px - x1 : 0.0;
    const double dy = f->py < y0 ? y0 - f->py : f->py > y1 ? f->py - y1 : 0.0;
    return dx * dx + dy * dy <= f->cut2_m2 * (1.0 + 1e-9) + 1e-9;
}

/* The bins [b0, b1] a coordinate interval [lo, hi] meets along one axis of nb bins. */
static void bin_span(double lo, double hi, double o, double inv, size_t nb, size_t *b0,
                     size_t *b1) {
    double a = floor((lo - o) * inv), b = floor((hi - o) * inv);
    a = a < 0 ? 0 : a > (double)nb - 1 ? (double)nb - 1 : a;
    b = b < 0 ? 0 : b > (double)nb - 1 ? (double)nb - 1 : b;
    *b0 = (size_t)a, *b1 = (size_t)b;
}

/* ---------------------------------------------------------------- the grid
 * The mounds' sum M (bumps and seamounts: smooth, radially symmetric terms) is tabulated once on
 * a grid of cells hx × hy over the extent: at each node M, hx·M_x, hy·M_y, hx·hy·M_xy from the
 * closed form's derivatives (below), and a point is the bicubic Hermite interpolant of its
 * cell's four nodes,
 *   P(u, v) = Σ_p,q [A_p(u) C_q(v) M + B_p(u) C_q(v) hx M_x + A_p(u) D_q(v) hy M_y
 *                    + B_p(u) D_q(v) hx hy M_xy]_pq,
 *   A_0 = (1 + 2u)(1 − u)², A_1 = u²(3 − 2u), B_0 = u(1 − u)², B_1 = −u²(1 − u),
 * (C, D the same in v), which matches value and gradient along every cell edge: the surface
 * stays C¹. Trenches (segments: their d² is C¹ only, where a cap meets the strip) stay summed in
 * closed form, as does the plane.
 * Derivatives, for a term T(s) = a·e^(−ks)·w(t(s)), s = d², t = (s − t0)·ti (the file's head):
 *   T' = a e^(−ks) (−k w + w'·ti),  T'' = a e^(−ks) (k² w − 2k w'·ti + w''·ti²),
 *   w' = −6t(1 − t), w'' = 12t − 6 inside (0, 1) (0 outside); M_x = 2dx·T', M_xy = 4dx·dy·T''.
 * The bound (per cell, each mound k reaching it; a mound whose cut misses the closed cell is 0
 * with all its derivatives there and adds no error). Write the term a·E·w = a·E − R, E the
 * whole Gaussian, R = a·E·(1 − w), non-zero only beyond 5σ.
 *  - a·E: P is the product P_x P_y of 1-D cubic Hermite operators, so
 *      f − P f = (f − P_x f) + P_x (f − P_y f),  |g − P_x g| ≤ hx⁴/384·max|g_xxxx|,
 *      |P_x g| ≤ max|g| + hx/4·max|g_x|  (A_0 + A_1 = 1, |B_0| + |B_1| = u(1 − u) ≤ 1/4),
 *    and ∂x commutes with P_y: |f − P f| ≤ (hx⁴ M_xxxx + hy⁴ M_yyyy + hx·hy⁴/4·M_xyyyy)/384.
 *    For E: ∂x⁴E = σ⁻⁴ He₄(x/σ) E, |He₄(u)| e^(−u²/2) ≤ 3, and with ρ = d/σ,
 *    |He₄| e^(−ρ²/2) ≤ (ρ⁴ + 6ρ² + 3) e^(−ρ²/2), decreasing beyond ρ = 1.47; ∂x∂y⁴E likewise
 *    with |He₁ He₄| e^(−ρ²/2) ≤ 0.6066·3 = 1.82 and ≤ ρ(ρ⁴ + 6ρ² + 3) e^(−ρ²/2), decreasing
 *    beyond ρ = 1.87. ρ at the cell's nearest point bounds both over the cell (E4, E5 below).
 *  - R, only on a cell that reaches past 5σ: |R − P R| ≤ |R| + |P R|, and
 *      |P R| ≤ max|R| + h/4·(max|R_x| + max|R_y|) + h²/16·max|R_xy|,
 *    with (d ≥ 5σ, |dx·dy| ≤ d²/2, |w'| ≤ 1.5, |w''| ≤ 6, |t_x| ≤ 2·5.5σ/(5.25σ²) = 2.095/σ)
 *      |R| ≤ |a|e^(−12.5),  |R_x| ≤ |a|e^(−12.5)(5 + 1.5·2.095)/σ = 8.15|a|e^(−12.5)/σ,
 *      |R_xy| ≤ |a|e^(−12.5)(12.5 + 2·5·3.143 + 6·2.195)/σ² = 57.1|a|e^(−12.5)/σ²,
 *    so |R − P R| ≤ |a|e^(−12.5)·(2 + 4.08·h/σ + 3.57·(h/σ)²), h = max(hx, hy).
 * The sum over a cell's mounds, its largest over the cells plus 1e-9 m for rounding (sums of
 * a few dozen terms ≤ 100 m, ~1e-13 m), is the surface's bound_m. The cells shrink until it is
 * at most GRID_BOUND_M; a world that would need more than GRID_MAX_NODES nodes keeps the closed
 * form everywhere. */
#define GRID_BOUND_M 0.5e-3
#define GRID_MAX_NODES (1u << 22) /* × 32 bytes: 128 MB at most */
#define E125 3.7266531720786709e-06 /* e^(−12.5), rounded up */

/* The largest bound over the cells of a cnx × cny grid of hx × hy (the block above); -1 when
 * out of memory. */
static double grid_bound(const shoal_world_surface *s, size_t cnx, size_t cny, double hx,
                         double hy) {
    double *acc = calloc(cnx * cny, sizeof *acc);
    if (!acc) return -1.0;
    const double h = fmax(hx, hy), x0 = s->ext_m[0], y0 = s->ext_m[2];
    for (size_t k = 0; k < s->nmound; k++) {
        const shoal_world_feature *g = &s->f[k];
        const double sg = sqrt(1.0 / (2.0 * g->k_m2)), r = sqrt(g->cut2_m2), aa = fabs(g->a_m);
        const double q = h / sg;
        const double gauss_c = aa * q * q * q * q / 384.0;
        const double rtail = aa * E125 * (2.0 + 4.08 * q + 3.57 * q * q);
        double fa0 = floor((g->px - r - x0) / hx), fa1 = floor((g->px + r - x0) / hx);
        double fb0 = floor((g->py - r - y0) / hy), fb1 = floor((g->py + r - y0) / hy);
        fa0 = fmax(fa0, 0.0), fb0 = fmax(fb0, 0.0);
        fa1 = fmin(fa1, (double)cnx - 1), fb1 = fmin(fb1, (double)cny - 1);
        for (double fa = fa0; fa <= fa1; fa++)
            for (double fb = fb0; fb <= fb1; fb++) {
                const double cx0 = x0 + fa * hx, cx1 = cx0 + hx, cy0 = y0 + fb * hy,
                             cy1 = cy0 + hy;
                const double ex = g->px < cx0 ? cx0 - g->px : g->px > cx1 ? g->px - cx1 : 0.0;
                const double ey = g->py < cy0 ? cy0 - g->py : g->py > cy1 ? g->py - cy1 : 0.0;
                const double dmin2 = ex * ex + ey * ey;
                if (dmin2 > g->cut2_m2 * (1.0 + 1e-9) + 1e-9) continue;
                const double fx = fmax(fabs(g->px - cx0), fabs(g->px - cx1));
                const double fy = fmax(fabs(g->py - cy0), fabs(g->py - cy1));
                const double dmax2 = fx * fx + fy * fy;
                const double r2 = dmin2 / (sg * sg), rho = sqrt(r2);
                const double env = (r2 * r2 + 6.0 * r2 + 3.0) * exp(-0.5 * r2);
                const double e4 = rho < 1.47 ? 3.0 : fmin(3.0, env);
                const double e5 = rho < 1.87 ? 1.82 : fmin(1.82, rho * env);
                double b = gauss_c * (2.0 * e4 + 0.25 * q * e5);
                if (dmax2 > 25.0 * sg * sg * (1.0 - 1e-9)) b += rtail;
                acc[(size_t)fa * cny + (size_t)fb] += b;
            }
    }
    double worst = 0.0;
    for (size_t c = 0; c < cnx * cny; c++) worst = fmax(worst, acc[c]);
    free(acc);
    return worst + 1e-9;
}

/* The mounds' sum and its derivatives at (x, y), from the bin's entries (the block above). */
static void mounds_at(const shoal_world_surface *s, double x, double y, double o[4]) {
    double a = floor((x - s->ext_m[0]) * s->inv_bin), b = floor((y - s->ext_m[2]) * s->inv_bin);
    a = a < 0 ? 0 : a > (double)s->bnx - 1 ? (double)s->bnx - 1 : a;
    b = b < 0 ? 0 : b > (double)s->bny - 1 ? (double)s->bny - 1 : b;
    const size_t q = (size_t)a * s->bny + (size_t)b, ne = s->nent;
    double m = 0, mx = 0, my = 0, mxy = 0;
    for (size_t e = s->bin_off[q]; e < s->bin_off[q] + s->bin_tr[q]; e++) {
        const double dx = x - s->ent[E_PX * ne + e], dy = y - s->ent[E_PY * ne + e];
        const double d2 = dx * dx + dy * dy;
        if (!(d2 < s->ent[E_CUT2 * ne + e])) continue;
        const double k = s->ent[E_K * ne + e], ti = s->ent[E_TI * ne + e];
        const double ae = s->ent[E_A * ne + e] * exp(-k * d2);
        double t = (d2 - s->ent[E_T0 * ne + e]) * ti;
        t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
        const double w = 1.0 - t * t * (3.0 - 2.0 * t);
        const double w1 = -6.0 * t * (1.0 - t), w2 = t > 0.0 && t < 1.0 ? 12.0 * t - 6.0 : 0.0;
        const double t1 = ae * (-k * w + w1 * ti);
        const double t2 = ae * (k * k * w - 2.0 * k * w1 * ti + w2 * ti * ti);
        m += ae * w;
        mx += 2.0 * dx * t1;
        my += 2.0 * dy * t1;
        mxy += 4.0 * dx * dy * t2;
    }
    o[0] = m, o[1] = mx, o[2] = my, o[3] = mxy;
}

/* Tabulate the mounds (the block above); nonzero only when out of memory. No grid (the closed
 * form) when there are no mounds or it would need too many nodes. */
static int grid_build(shoal_world_surface *s) {
    if (s->nmound == 0) return 0;
    const double wx = s->ext_m[1] - s->ext_m[0], wy = s->ext_m[3] - s->ext_m[2];
    double sg_min = INFINITY;
    for (size_t k = 0; k < s->nmound; k++) sg_min = fmin(sg_min, sqrt(0.5 / s->f[k].k_m2));
    double h = 0.5 * sg_min, bound = INFINITY;
    size_t cnx = 0, cny = 0;
    for (int it = 0; it < 16; it++) {
        const double ax = fmax(ceil(wx / h), 1.0), ay = fmax(ceil(wy / h), 1.0);
        if ((ax + 1) * (ay + 1) > (double)GRID_MAX_NODES) return 0;
        cnx = (size_t)ax, cny = (size_t)ay;
        bound = grid_bound(s, cnx, cny, wx / ax, wy / ay);
        if (bound < 0) return 1;
        if (bound <= GRID_BOUND_M) break;
        /* the Gaussian part goes as h⁴ */
        h = fmax(wx / ax, wy / ay) * fmin(0.9, fmax(0.5, pow(0.8 * GRID_BOUND_M / bound, 0.25)));
    }
    if (!(bound <= GRID_BOUND_M)) return 0;
    const size_t nny = cny + 1, nn = (cnx + 1) * nny;
    s->node = malloc(nn * 4 * sizeof *s->node);
    if (!s->node) return 1;
    s->cnx = cnx, s->cny = cny;
    s->ch[0] = wx / (double)cnx, s->ch[1] = wy / (double)cny;
    s->cinv[0] = 1.0 / s->ch[0], s->cinv[1] = 1.0 / s->ch[1];
    s->bound_m = bound;
    for (size_t a = 0; a <= cnx; a++)
        for (size_t b = 0; b <= cny; b++) {
            const double x = a == cnx ? s->ext_m[1] : s->ext_m[0] + (double)a * s->ch[0];
            const double y = b == cny ? s->ext_m[3] : s->ext_m[2] + (double)b * s->ch[1];
            double o[4];
            mounds_at(s, x, y, o);
            double *nd = s->node + 4 * (a * nny + b);
            nd[0] = o[0], nd[1] = s->ch[0] * o[1], nd[2] = s->ch[1] * o[2];
            nd[3] = s->ch[0] * s->ch[1] * o[3];
        }
    return 0;
}

shoal_status shoal_world_surface_procedural(const shoal_world_procedural *p, shoal_world_surface *s,
                                            shoal_error *err) {
    memset(s, 0, sizeof *s);
    s->kind = SHOAL_WORLD_SURF_PROCEDURAL;
    memcpy(s->ext_m, p->extent_m, sizeof s->ext_m);
    s->depth_m = p->depth_m;
    s->slope[0] = p->slope[0];
    s->slope[1] = p->slope[1];
    const size_t nf = p->bump_count + p->nmounds + p->ntrenches;
    s->nf = nf;
    if (nf) {
        s->f = malloc(nf * sizeof *s->f);
        if (!s->f) goto nomem;
    }
    size_t k = 0;
    uint64_t r = p->bump_seed;
    for (size_t i = 0; i < p->bump_count; i++, k++) {
        const double cx = p->extent_m[0] + sm_uniform(&r) * (p->extent_m[1] - p->extent_m[0]);
        const double cy = p->extent_m[2] + sm_uniform(&r) * (p->extent_m[3] - p->extent_m[2]);
        const double h = (2.0 * sm_uniform(&r) - 1.0) * p->bump_height_m;
        const double sg = p->bump_radius_m * (0.5 + sm_uniform(&r));
        s->f[k] =
            (shoal_world_feature){cx, cy, cx, cy, -h, 1.0 / (2.0 * sg * sg), CUT_SIGMA2 * sg * sg};
    }
    for (size_t i = 0; i < p->nmounds; i++, k++) {
        const shoal_world_mound *m = &p->mounds[i];
        s->f[k] = (shoal_world_feature){m->x_m,
                                        m->y_m,
                                        m->x_m,
                                        m->y_m,
                                        -m->height_m,
                                        1.0 / (2.0 * m->radius_m * m->radius_m),
                                        CUT_SIGMA2 * m->radius_m * m->radius_m};
    }
    for (size_t i = 0; i < p->ntrenches; i++, k++) {
        const shoal_world_trench *t = &p->trenches[i];
        s->f[k] = (shoal_world_feature){t->from_m[0],
                                        t->from_m[1],
                                        t->to_m[0],
                                        t->to_m[1],
                                        t->depth_m,
                                        1.0 / (2.0 * t->width_m * t->width_m),
                                        CUT_SIGMA2 * t->width_m * t->width_m};
    }
    /* Bins: half the smallest cut-off radius a side (at least 1 m), doubled until the bins and
     * their entries fit the caps (counted over each feature's box: an upper bound). A mound is
     * listed only in the bins its cut circle reaches (not every bin its box meets): ~30 % fewer
     * candidates per point, the same sums. Finer bins would cut candidates further but copy
     * each feature into more bins, and the larger entry arrays cost more in cache misses than
     * they save (measured: a quarter radius was 1.6× slower at random points). */
    const double wx = p->extent_m[1] - p->extent_m[0], wy = p->extent_m[3] - p->extent_m[2];
    double side = INFINITY;
    for (size_t i = 0; i < nf; i++) side = fmin(side, 0.5 * sqrt(s->f[i].cut2_m2));
    if (!isfinite(side)) side = fmax(wx, wy);
    side = fmax(side, 1.0);
    for (;;) {
        const double bx = ceil(wx / side), by = ceil(wy / side);
        double entries = 0;
        for (size_t i = 0; i < nf; i++) {
            double lo[2], hi[2];
            feature_box(&s->f[i], lo, hi);
            entries += (fmin(floor((hi[0] - lo[0]) / side) + 2, bx)) *
                       (fmin(floor((hi[1] - lo[1]) / side) + 2, by));
        }
        if (bx * by <= MAX_BINS && entries <= MAX_ENTRIES) break;
        side *= 2.0;
    }
    s->bin_m = side;
    s->inv_bin = 1.0 / side;
    s->bnx = (size_t)fmax(ceil(wx / side), 1.0);
    s->bny = (size_t)fmax(ceil(wy / side), 1.0);
    const size_t nb = s->bnx * s->bny;
    s->bin_off = calloc(nb + 1, sizeof *s->bin_off);
    if (!s->bin_off) goto nomem;
    for (int pass = 0; pass < 2; pass++) {
        for (size_t i = 0; i < nf; i++) {
            double lo[2], hi[2];
            size_t a0, a1, b0, b1;
            feature_box(&s->f[i], lo, hi);
            bin_span(lo[0], hi[0], s->ext_m[0], s->inv_bin, s->bnx, &a0, &a1);
            bin_span(lo[1], hi[1], s->ext_m[2], s->inv_bin, s->bny, &b0, &b1);
            if (lo[0] > s->ext_m[1] || hi[0] < s->ext_m[0] || lo[1] > s->ext_m[3] ||
                hi[1] < s->ext_m[2])
                continue; /* reaches no point of the extent */
            for (size_t a = a0; a <= a1; a++)
                for (size_t b = b0; b <= b1; b++) {
                    const double bx0 = s->ext_m[0] + (double)a * s->bin_m;
                    const double by0 = s->ext_m[2] + (double)b * s->bin_m;
                    if (!feature_meets_bin(&s->f[i], bx0, bx0 + s->bin_m, by0, by0 + s->bin_m))
                        continue;
                    const size_t q = a * s->bny + b;
                    if (pass == 0)
                        s->bin_off[q + 1]++;
                    else
                        s->bin_idx[s->bin_off[q] + s->fill[q]++] = (uint32_t)i;
                }
        }
        if (pass == 0) {
            for (size_t q = 0; q < nb; q++) s->bin_off[q + 1] += s->bin_off[q];
            s->bin_idx = malloc((s->bin_off[nb] ? s->bin_off[nb] : 1) * sizeof *s->bin_idx);
            s->fill = calloc(nb, sizeof *s->fill);
            if (!s->bin_idx || !s->fill) goto nomem;
        }
    }
    free(s->fill);
    s->fill = NULL;
    /* Each bin's features copied out in its order, one array per field (E_* below), so the sum
     * over a bin reads them contiguously and the distance and exponential vectorise. */
    const size_t ne = s->bin_off[nb];
    s->ent = malloc((ne ? ne : 1) * E_FIELDS * sizeof *s->ent);
    if (!s->ent) goto nomem;
    s->nent = ne;
    for (size_t e = 0; e < ne; e++) {
        const shoal_world_feature *g = &s->f[s->bin_idx[e]];
        const double ux = g->qx - g->px, uy = g->qy - g->py;
        const double uu = ux * ux + uy * uy;
        const double t0 = g->cut2_m2 * (TAPER_SIGMA2 / CUT_SIGMA2);
        const double v[E_FIELDS] = {g->px,  g->py,   ux,         uy, uu > 0 ? 1.0 / uu : 0.0,
                                    g->a_m, g->k_m2, g->cut2_m2, t0, 1.0 / (g->cut2_m2 - t0)};
        for (int k = 0; k < E_FIELDS; k++) s->ent[(size_t)k * ne + e] = v[k];
    }
    /* Entries are in the builder's order within a bin, so its mounds come before its trenches. */
    s->nmound = p->bump_count + p->nmounds;
    s->bin_tr = malloc(nb * sizeof *s->bin_tr);
    if (!s->bin_tr) goto nomem;
    for (size_t q = 0; q < nb; q++) {
        uint32_t e = s->bin_off[q];
        while (e < s->bin_off[q + 1] && s->bin_idx[e] < s->nmound) e++;
        s->bin_tr[q] = e - s->bin_off[q];
    }
    if (grid_build(s)) goto nomem;
    return SHOAL_OK;
nomem:
    free(s->fill);
    shoal_world_surface_free(s);
    return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                           "out of memory for the seabed surface's %zu features", nf);
}

void shoal_world_surface_grid(shoal_world_bathy *b, shoal_world_surface *s) {
    memset(s, 0, sizeof *s);
    s->kind = SHOAL_WORLD_SURF_GRID;
    s->bathy = *b;
    memset(b, 0, sizeof *b);
}

/* e^x for −31 ≤ x ≤ 0 in plain arithmetic, so it vectorises and gives the same bits at any
 * vector width: e^x = (e^(x/64))^64, e^(x/64) by its Taylor series to the 13th power
 * (|x/64| ≤ 0.49: truncation below 0.49¹⁴/14! = 6·10⁻¹⁶), then six squarings, which multiply
 * the relative error by 64: below 10⁻¹³ of the term (3·10⁻¹² m for a 25 m seamount). */
static inline double exp_neg(double x) {
    const double r = x * (1.0 / 64.0);
    double p = 1.0 / 6227020800.0; /* 1/13! */
    p = p * r + 1.0 / 479001600.0; /* 1/12! */
    p = p * r + 1.0 / 39916800.0;  /* 1/11! */
    p = p * r + 1.0 / 3628800.0;   /* 1/10! */
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    p *= p, p *= p, p *= p, p *= p, p *= p, p *= p;
    return p;
}

/* The terms of bin entries [e_begin, end) at (x, y), summed in their order. They are made
 * CHUNK at a time (vectorised: d² to the segment, then a·e^(−d²k)·w, 0 beyond the cut), then
 * summed in the bin's order, so the sum is the same for any vector width. */
static double bin_sum(const shoal_world_surface *s, size_t e_begin, size_t end, double x,
                      double y) {
    enum { CHUNK = 64 };
    const size_t ne = s->nent;
    const double *restrict px = s->ent + E_PX * ne, *restrict py = s->ent + E_PY * ne;
    const double *restrict ux = s->ent + E_UX * ne, *restrict uy = s->ent + E_UY * ne;
    const double *restrict iuu = s->ent + E_UU * ne, *restrict am = s->ent + E_A * ne;
    const double *restrict km = s->ent + E_K * ne, *restrict cut = s->ent + E_CUT2 * ne;
    const double *restrict tz = s->ent + E_T0 * ne, *restrict ti = s->ent + E_TI * ne;
    double term[CHUNK], sum = 0.0;
    for (size_t e0 = e_begin; e0 < end; e0 += CHUNK) {
        const size_t m = end - e0 < CHUNK ? end - e0 : CHUNK;
        for (size_t j = 0; j < m; j++) {
            const size_t e = e0 + j;
            /* d² to the segment p → p + u: t = clamp(((x, y) − p)·u / u·u, 0, 1) (0 for a point). */
            double t = ((x - px[e]) * ux[e] + (y - py[e]) * uy[e]) * iuu[e];
            t = t < 0.0 ? 0.0 : t;
            t = t > 1.0 ? 1.0 : t;
            const double dx = x - (px[e] + t * ux[e]), dy = y - (py[e] + t * uy[e]);
            const double d2 = dx * dx + dy * dy;
            const double g = -d2 * km[e];
            /* the taper (the file's head): w = 1 exactly while d² ≤ 25σ² */
            double tw = (d2 - tz[e]) * ti[e];
            tw = tw < 0.0 ? 0.0 : tw;
            tw = tw > 1.0 ? 1.0 : tw;
            const double w = 1.0 - tw * tw * (3.0 - 2.0 * tw);
            const double v = am[e] * exp_neg(g < -31.0 ? -31.0 : g) * w;
            term[j] = d2 < cut[e] ? v : 0.0;
        }
        for (size_t j = 0; j < m; j++) sum += term[j];
    }
    return sum;
}

/* The bin of a point of the extent. */
static size_t bin_of(const shoal_world_surface *s, double x, double y) {
    double a = floor((x - s->ext_m[0]) * s->inv_bin), b = floor((y - s->ext_m[2]) * s->inv_bin);
    a = a > (double)s->bnx - 1 ? (double)s->bnx - 1 : a;
    b = b > (double)s->bny - 1 ? (double)s->bny - 1 : b;
    return (size_t)a * s->bny + (size_t)b;
}

static int in_extent(const shoal_world_surface *s, double x, double y) {
    return x >= s->ext_m[0] && x <= s->ext_m[1] && y >= s->ext_m[2] && y <= s->ext_m[3];
}

/* The procedural closed form at one point; NaN outside the extent. */
static double procedural_at(const shoal_world_surface *s, double x, double y) {
    if (!in_extent(s, x, y)) return NAN;
    const size_t q = bin_of(s, x, y);
    return s->depth_m + s->slope[0] * x + s->slope[1] * y +
           bin_sum(s, s->bin_off[q], s->bin_off[q + 1], x, y);
}

/* The grid's surface over a batch (the block "the grid"): the plane, the mounds' bicubic
 * Hermite interpolant in each point's cell, NaN off the extent; the caller adds the trenches in
 * closed form. Branch-free, so it vectorises (SHOAL_WORLD_DISPATCH):
 *   d = depth + slope·(x, y) + M(x, y) + 0.0   (+ NaN off the extent instead of + 0.0),
 * then d + T(x, y) where the seabed has trenches (T summed from 0.0 is never −0, so adding the
 * 0.0 first changes no bit). The cell (a, b): the integer part of u = (x − x_min)/h_x ≥ 0,
 * capped at cnx − 1, here the truncation of min(u, cnx − 1) with u clamped at 0 first (nothing
 * changes inside the extent; a point off it reads a cell of the grid); the node index
 * 4·(a·(cny + 1) + b) < 2²⁴ is an int32 (at most 2²² nodes). */
static SHOAL_WORLD_KERNEL void grid_mounds_z(const shoal_world_surface *s, size_t n,
                                             const double *restrict x, const double *restrict y,
                                             const double *restrict z, double *restrict d) {
    const double e0 = s->ext_m[0], e1 = s->ext_m[1], e2 = s->ext_m[2], e3 = s->ext_m[3];
    const double ci0 = s->cinv[0], ci1 = s->cinv[1];
    const double amax = (double)(s->cnx - 1), bmax = (double)(s->cny - 1);
    const int32_t nny = (int32_t)(s->cny + 1);
    const double depth = s->depth_m, s0 = s->slope[0], s1 = s->slope[1];
    const double *restrict node = s->node;
    for (size_t i = 0; i < n; i++) {
        const double xi = x[i], yi = y[i];
        const int32_t in = (xi >= e0) & (xi <= e1) & (yi >= e2) & (yi <= e3);
        const double u = (xi - e0) * ci0, v = (yi - e2) * ci1;
        double uc = u > 0.0 ? u : 0.0, vc = v > 0.0 ? v : 0.0;
        uc = uc < amax ? uc : amax;
        vc = vc < bmax ? vc : bmax;
        const int32_t ia = (int32_t)uc, ib = (int32_t)vc;
        const double a = (double)ia, b = (double)ib;
        const double fu = u - a, fv = v - b;
        const double gu = 1.0 - fu, gv = 1.0 - fv;
        const double A0 = (1.0 + 2.0 * fu) * gu * gu, A1 = fu * fu * (3.0 - 2.0 * fu);
        const double B0 = fu * gu * gu, B1 = -fu * fu * gu;
        const double C0 = (1.0 + 2.0 * fv) * gv * gv, C1 = fv * fv * (3.0 - 2.0 * fv);
        const double D0 = fv * gv * gv, D1 = -fv * fv * gv;
        const int32_t q00 = 4 * (ia * nny + ib), q01 = q00 + 4, q10 = q00 + 4 * nny, q11 = q10 + 4;
        const double g0 = C0 * node[q00] + D0 * node[q00 + 2] + C1 * node[q01] + D1 * node[q01 + 2];
        const double gx0 = C0 * node[q00 + 1] + D0 * node[q00 + 3] + C1 * node[q01 + 1] +
                           D1 * node[q01 + 3];
        const double g1 = C0 * node[q10] + D0 * node[q10 + 2] + C1 * node[q11] + D1 * node[q11 + 2];
        const double gx1 = C0 * node[q10 + 1] + D0 * node[q10 + 3] + C1 * node[q11 + 1] +
                           D1 * node[q11 + 3];
        const double m = A0 * g0 + B0 * gx0 + A1 * g1 + B1 * gx1;
        const double base = depth + s0 * xi + s1 * yi + m;
        const double di = base + (in ? 0.0 : NAN);
        d[i] = z ? di - z[i] : di;
    }
}

/* The grid's depth (z NULL), or the depth minus z in the same pass. */
static SHOAL_WORLD_KERNEL void grid_mounds(const shoal_world_surface *s, size_t n,
                                           const double *restrict x, const double *restrict y,
                                           const double *restrict z, double *restrict d) {
    if (z)
        grid_mounds_z(s, n, x, y, z, d);
    else
        grid_mounds_z(s, n, x, y, NULL, d);
}

SHOAL_WORLD_DISPATCH(grid_mounds,
                     (const shoal_world_surface *s, size_t n, const double *restrict x,
                      const double *restrict y, const double *restrict z, double *restrict d),
                     (s, n, x, y, z, d), s->avx2)

int shoal_world_surface_alt(const shoal_world_surface *s, size_t n, const double *restrict x,
                            const double *restrict y, const double *restrict z,
                            double *restrict alt_m) {
    if (s->kind != SHOAL_WORLD_SURF_PROCEDURAL || !s->node || s->nmound < s->nf) return 0;
    grid_mounds_any(s, n, x, y, z, alt_m);
    return 1;
}

/* Bilinear in the nodes (shoal_world_bathy_depth), branch-free over the batch: with every node
 * of the cell finite its sum is, term for term, the one bathy_depth makes (a zero weight adds
 * +0 exactly), so both give the same bits; NaN where a node is missing or the point is off the
 * nodes, which the caller sends to bathy_depth (it skips zero-weight missing nodes). */
static void grid_surface(const shoal_world_bathy *restrict g, size_t n, const double *restrict x,
                         const double *restrict y, double *restrict d) {
    const size_t ny = g->ny;
    const double *restrict node = g->depth_m;
    const double umax = (double)(g->nx - 1), vmax = (double)(g->ny - 1);
    const size_t amax = g->nx - 2, bmax = g->ny - 2;
    const double x0 = g->x0_m, y0 = g->y0_m, dx = g->dx_m, dy = g->dy_m;
    for (size_t i = 0; i < n; i++) {
        const double u = (x[i] - x0) / dx, v = (y[i] - y0) / dy;
        const int in = u >= 0 && u <= umax && v >= 0 && v <= vmax;
        const double uc = fmin(fmax(u, 0.0), umax), vc = fmin(fmax(v, 0.0), vmax);
        size_t a = (size_t)uc, c = (size_t)vc;
        a = a < amax ? a : amax;
        c = c < bmax ? c : bmax;
        const double fu = u - (double)a, fv = v - (double)c;
        const double s = (1 - fu) * (1 - fv) * node[a * ny + c] +
                         (1 - fu) * fv * node[a * ny + c + 1] +
                         fu * (1 - fv) * node[(a + 1) * ny + c] +
                         fu * fv * node[(a + 1) * ny + c + 1];
        d[i] = in ? s : NAN;
    }
}

void shoal_world_surface_eval(const shoal_world_surface *s, size_t n, const double *restrict x,
                              const double *restrict y, double *restrict depth_m) {
    switch (s->kind) {
    case SHOAL_WORLD_SURF_GRID:
        grid_surface(&s->bathy, n, x, y, depth_m);
        for (size_t i = 0; i < n; i++)
            if (isnan(depth_m[i])) depth_m[i] = shoal_world_bathy_depth(&s->bathy, x[i], y[i]);
        return;
    case SHOAL_WORLD_SURF_PROCEDURAL:
        if (s->node) {
            grid_mounds_any(s, n, x, y, NULL, depth_m);
            if (s->nmound < s->nf) /* the trenches, in closed form */
                for (size_t i = 0; i < n; i++) {
                    if (isnan(depth_m[i])) continue;
                    const size_t q = bin_of(s, x[i], y[i]);
                    double tr = 0.0;
                    if (s->bin_tr[q] != s->bin_off[q + 1] - s->bin_off[q])
                        tr = bin_sum(s, s->bin_off[q] + s->bin_tr[q], s->bin_off[q + 1], x[i],
                                     y[i]);
                    depth_m[i] += tr;
                }
        } else
            for (size_t i = 0; i < n; i++) depth_m[i] = procedural_at(s, x[i], y[i]);
        return;
    default:
        for (size_t i = 0; i < n; i++) depth_m[i] = NAN;
    }
}

void shoal_world_surface_exact(const shoal_world_surface *s, size_t n, const double *restrict x,
                               const double *restrict y, double *restrict depth_m) {
    for (size_t i = 0; i < n; i++)
        depth_m[i] = s->kind == SHOAL_WORLD_SURF_PROCEDURAL ? procedural_at(s, x[i], y[i]) : NAN;
}
