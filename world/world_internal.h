/* world_internal.h — what the files of world/ share and nobody else sees: the world object, and
 * the reader of regular `x y v...` text grids (bathymetry and current fields). */
#ifndef SHOAL_WORLD_INTERNAL_H
#define SHOAL_WORLD_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "octomap_shim.h"
#include "shoal_world.h"

/* A regular grid read from a text file of `x y v1..vk` points (x east, y north, m), laid out as
 * GDAL's XYZ: rows of constant y, x increasing along a row. Stored south to north. */
typedef struct shoal_world_textgrid {
    size_t ne, nn;             /* nodes east (along a row), north (rows) */
    double e0_m, n0_m;         /* east, north of node (0, 0), the south-west corner */
    double de_m, dn_m;         /* spacing east, north, m (> 0) */
    size_t k;                  /* values per node */
    double *v;                 /* (nn·ne·k): node (r north, c east) at v[(r·ne + c)·k] */
    shoal_world_values values; /* stated by a `# values: depth|elevation` comment, or unstated */
} shoal_world_textgrid;

/* k = 1 for bathymetry (`x y z`), 2 for currents (`x y u v`). names labels the columns in
 * messages ("x y z"). */
shoal_status shoal_world_textgrid_load(const char *path, size_t k, const char *names,
                                       shoal_world_textgrid *out, shoal_error *err);
void shoal_world_textgrid_free(shoal_world_textgrid *g);

/* One feature of the procedural closed form (world/surface.c): a·exp(−d²·k), d the distance
 * to the segment p → q (p = q for a mound). */
typedef struct shoal_world_feature {
    double px, py, qx, qy; /* segment ends (x north, y east), m */
    double a_m;            /* added depth at d = 0, m (−h for a mound, +D for a trench) */
    double k_m2;           /* 1/(2σ²), 1/m² */
    double cut2_m2;        /* summed where d² < this (30.25·σ², tapered from 25·σ²), m² */
} shoal_world_feature;

enum { SHOAL_WORLD_SURF_NONE = 0, SHOAL_WORLD_SURF_GRID = 1, SHOAL_WORLD_SURF_PROCEDURAL = 2 };

/* The continuous seabed surface (world/surface.c). NONE: a .bt or open water, whose altitude
 * stays the voxel answer. GRID: the bathymetry nodes themselves, bilinear. PROCEDURAL: the
 * closed form, its features binned on bnx × bny square bins of bin_m over the extent. */
typedef struct shoal_world_surface {
    int kind;
    shoal_world_bathy bathy; /* GRID: owned */
    double ext_m[4];         /* PROCEDURAL: x_min, x_max, y_min, y_max, m */
    double depth_m, slope[2];
    size_t nf;
    shoal_world_feature *f; /* (nf) bumps, seamounts, trenches, the builder's order */
    double bin_m, inv_bin;
    size_t bnx, bny;
    uint32_t *bin_off; /* (bnx·bny + 1) bin q lists bin_idx[bin_off[q] .. bin_off[q+1]) */
    uint32_t *bin_idx; /* feature indices, ascending within a bin */
    uint32_t *fill;    /* scratch while binning; NULL after */
    size_t nent;       /* bin entries (bin_off[bnx·bny]) */
    double *ent;       /* (10·nent) the entries' features, field-major (surface.c E_*) */
    /* The mounds (bumps and seamounts, features [0, nmound)) tabulated once on a grid of
     * cnx × cny cells of ch[0] × ch[1] m over the extent and interpolated bicubically (C¹,
     * surface.c "The grid"); the trenches stay summed in closed form from each bin's entries
     * bin_off[q] + bin_tr[q] on. node == NULL: every feature in closed form. */
    size_t nmound;
    uint32_t *bin_tr;   /* (bnx·bny) per bin, its entries before the first trench */
    size_t cnx, cny;
    double ch[2], cinv[2];
    double *node;       /* ((cnx + 1)·(cny + 1)·4) per node (a, b) at 4·(a·(cny + 1) + b): the
                           mounds' sum M, h_x·∂M/∂x, h_y·∂M/∂y, h_x·h_y·∂²M/∂x∂y (m) */
    double bound_m;     /* proven bound on |grid − closed form| over the extent, m */
    int avx2;           /* the world's choice of query kernels (SHOAL_WORLD_DISPATCH) */
} shoal_world_surface;

shoal_status shoal_world_surface_procedural(const shoal_world_procedural *p, shoal_world_surface *s,
                                            shoal_error *err);
/* Takes the nodes of b (b is left empty). */
void shoal_world_surface_grid(shoal_world_bathy *b, shoal_world_surface *s);
void shoal_world_surface_free(shoal_world_surface *s);
/* Depth of the surface at n points, m; NaN where it has none. */
void shoal_world_surface_eval(const shoal_world_surface *s, size_t n, const double *x,
                              const double *y, double *depth_m);
/* The procedural closed form itself at n points (no grid), m; NaN off the extent or for
 * another kind of surface. */
/* S − z at n points where S is the grid of mounds and the plane alone (a procedural seabed
 * tabulated, without trenches), in one pass: the bits of surface_eval's depth minus z. Returns 0
 * (nothing written) for any other surface. */
int shoal_world_surface_alt(const shoal_world_surface *s, size_t n, const double *x,
                            const double *y, const double *z, double *alt_m);
void shoal_world_surface_exact(const shoal_world_surface *s, size_t n, const double *x,
                               const double *y, double *depth_m);

/* The hot query loops are written branch-free over SoA arrays and compiled twice, for the
 * baseline and for AVX2 (target("avx2"): 4 doubles a vector, floor as one rounding
 * instruction, gathers), the world choosing at creation (shoal_world.avx2). Nothing is
 * contracted (-ffp-contract=off; AVX2 alone brings no FMA) or reassociated, so both give the
 * same bits, as the fleet's RK4 kernels do (tests/world/test_collide_reject.c compares them).
 * SHOAL_WORLD_DISPATCH(name, (params), (args), avx2) makes name_any(params), which calls the
 * kernel `static SHOAL_WORLD_KERNEL void name(params)` compiled for AVX2 where the expression
 * avx2 (of the parameters: the world's choice) holds, else for the baseline. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SHOAL_WORLD_X86 1
#endif
#if defined(__GNUC__)
#define SHOAL_WORLD_KERNEL inline __attribute__((always_inline))
#else
#define SHOAL_WORLD_KERNEL inline
#endif
#ifdef SHOAL_WORLD_X86
#define SHOAL_WORLD_DISPATCH(name, params, args, avx2)                            \
    static void name##_base params { name args; }                                 \
    __attribute__((target("avx2"))) static void name##_avx2 params { name args; } \
    static void name##_any params {                                               \
        if (avx2)                                                                 \
            name##_avx2 args;                                                     \
        else                                                                      \
            name##_base args;                                                     \
    }
#else
#define SHOAL_WORLD_DISPATCH(name, params, args, avx2) \
    static void name##_any params { name args; }
#endif

/* floor(a) for |a| ≤ 2³⁰ (callers clamp to that first), in operations that vectorise without
 * SSE4.1's rounding instruction and under trapping math: the truncation to int32, one down
 * where it rounded up. Exact for every such a (floor's value; −0 becomes +0, which only ever
 * serves as an index here). */
static inline double shoal_world_floor_small(double a) {
    const int32_t i = (int32_t)a;
    const int32_t up = ((double)i > a) & 1; /* (an integer step: GCC vectorises it) */
    return (double)(i - up);
}
/* a clamped to [−2³⁰, 2³⁰] (NaN to −2³⁰): an index that far out is off every grid, as the
 * unclamped one was. */
static inline double shoal_world_clamp_index(double a) {
    a = a > -1073741824.0 ? a : -1073741824.0;
    return a < 1073741824.0 ? a : 1073741824.0;
}

/* The world. Built once, then const. */
struct shoal_world {
    shoal_world_octree *tree;
    double res_m, inv_res;
    /* Top-of-seabed grid over the occupied columns. Column (a, b): a along north, b along east;
     * it is the voxel column j = j0 + a (north), i = i0 + b (east). */
    int32_t j0, i0;
    size_t gnx, gny;
    // clang-format off
    float *top_m;          /* (gnx·gny) depth of the top face of the topmost occupied voxel, m;
    // clang-format on
                              an empty column holds bottom_m (never read on the grid path) */
    unsigned char *flag;   /* (gnx·gny) SHOAL_WORLD_F_* */
    /* (gnx·gny) the tree's Z index k of the column's highest occupied voxel (voxel k holds
     * Z in [k·res, (k+1)·res), Z = −z), INT16_MIN where the column has none: the collision's
     * exact reject (shoal_world_clear_at). From the occupied leaves themselves (build.c,
     * leaf_columns), so it holds for whatever the tree holds: seabed, obstacles, overhangs, a
     * .bt's content. */
    int16_t *occ_top_k;
    /* Hull reject: blocks of `block`×`block` columns, one padding block on every side. */
    int block;
    size_t bnx, bny;
    // clang-format off
    float *block_top_m;    /* (bnx·bny) shallowest top over the block and its 8 neighbours, m;
    // clang-format on
                              FLT_MAX where there is no seabed; one more, FLT_MAX, after
                              the last (query.c, collide_reject) */
    double bottom_m;       /* depth of the bottom face of the deepest occupied voxel, m */
    double min_m[3], max_m[3];
    double margin_m;
    size_t columns_ray, columns_overhang;
    /* The seabed surface alone (no obstacles): column (a, b) is the voxel column j = sb_j0 + a
     * (north), i = sb_i0 + b (east). sb_top_m holds the depth of the top face of the seabed's
     * top voxel, NaN where the column has no seabed. Procedural and grid seabeds: the surface
     * the columns were filled from; a .bt: the top of each column's lowest occupied run. NULL
     * when the world has no seabed (open water). Everything below a column's surface is solid,
     * whether or not it was filled (the fill is only thickness_m deep). */
    int32_t sb_j0, sb_i0;
    size_t sb_nx, sb_ny;
    float *sb_top_m;
    uint32_t *sb_holes;    /* ((sb_nx + 1)·(sb_ny + 1)) summed-area table of the NaN columns of
                              sb_top_m (build.c, seabed_holes_index); NULL with sb_top_m */
    double fill_m;         /* every seabed column is occupied at least this far below its
                              surface, m (thickness_m rounded to voxels; 0 for a .bt) */
    /* The continuous surface altitude is measured to, and per seabed column (the sb_* grid)
     * 1 where the column holds an obstacle or an overhang: an occupied voxel above the seabed's
     * top voxel, so the ray is cast there too (NULL when surf.kind is NONE). */
    shoal_world_surface surf;
    unsigned char *sb_obst;
    int sb_any_obst; /* some column of sb_obst is 1 */
    shoal_world_current *current;
    int avx2; /* the query kernels' AVX2 build runs (the CPU has it; SHOAL_WORLD_DISPATCH) */
};

enum {
    SHOAL_WORLD_F_RAY = 1,      /* the grid is not trusted here: always cast the ray */
    SHOAL_WORLD_F_OVERHANG = 2, /* occupied, a gap, occupied again in this column */
    SHOAL_WORLD_F_EMPTY = 4     /* no occupied voxel in this column */
};

/* 1 when the column map proves that the point (x, y, z), NED m, is in no occupied voxel; 0
 * when the tree must be asked. The indices are the ones OctoMap's search() takes from the same
 * doubles the shim passes it (X = y, Y = x, Z = −z; OcTreeBaseImpl::coordToKey:
 * floor(resolution_factor · coordinate), resolution_factor = 1/res, here w->inv_res, the same
 * division), so the map speaks of exactly the voxel the search would find: a point above its
 * column's highest occupied voxel, or in a column with none (off the grid, NaN), is free there,
 * bit for bit what shoal_world_octree_occupied answers. */
static inline int shoal_world_clear_at(const shoal_world *w, double x, double y, double z) {
    const double a = floor(w->inv_res * x) - w->j0, b = floor(w->inv_res * y) - w->i0;
    if (!(a >= 0 && a < (double)w->gnx && b >= 0 && b < (double)w->gny)) return 1;
    return floor(w->inv_res * -z) > (double)w->occ_top_k[(size_t)a * w->gny + (size_t)b];
}

/* Build the derived grids of w from w->tree (finished). */
shoal_status shoal_world_derive_grids(shoal_world *w, shoal_error *err);

#endif
