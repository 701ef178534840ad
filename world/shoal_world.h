/* shoal_world.h — the face of world/: one shared seabed held in an OctoMap, bathymetry import,
 * obstacles, and the queries every vehicle makes every step (altitude, hull collision, forward
 * range) plus the water current.
 *
 * Conventions (CONTRIBUTING.md §5)
 *   SI units, radians; earth frame NED: x north, y east, z down, metres. z is depth (positive
 *   down); the sea surface is z = 0.
 *   Depth convention of bathymetry: shoal's depth is positive down. A grid file holds either
 *   depths (positive down) or elevations (positive up, negative below the surface); which one is
 *   stated by the file (`# values: depth` in an x y z file) or by the world file (`values:`), and
 *   an unstated convention is an error, never a guess.
 *   Quaternion (w, x, y, z) rotating body to earth; body x forward, y starboard, z down.
 *   Inside the OctoMap the frame is ENU (X = y east, Y = x north, Z = −z up) so .bt files open the
 *   right way up in OctoMap's own viewers (world/octomap_shim.h).
 *
 * Resolution and the key range: voxels are cubes of edge res. OctoMap keys span ±32768 cells,
 * so every part of a world must lie within ±32768·res of the origin (±32.8 km at 1 m); a larger
 * world is refused with SHOAL_ERR_RANGE (use a coarser resolution).
 *
 * Building fills each seabed column from its surface voxel down `thickness_m` (at least one
 * voxel), and further down to its lowest 4-neighbour's surface, so a steep step leaves no gap a
 * horizontal ray could pass through. A voxel is seabed when its centre is at or below the
 * surface: the top face of a column is the surface rounded to the nearest voxel face.
 *
 // clang-format off
 * Queries (const once built; safe from many OpenMP threads at once; they neither allocate nor
 // clang-format on
 * fail) take structure-of-arrays positions, n points, and write n outputs:
 *   altitude: to the continuous seabed surface where the world was built from one (a grid
 // clang-format off
 *     seabed's nodes, bilinear; a procedural seabed's closed form at the point; world/surface.c),
 // clang-format on
 *     with the OctoMap's vertical ray cast too in columns holding an obstacle or overhang (an
 *     obstacle's top answers when the ray stops on it) and where the point has no surface.
 *     A .bt world keeps the voxel answer: a 2-D top-of-seabed grid (depth of the top face of the
 *     topmost occupied voxel in every column, derived from the tree once at load) answers by
 *     bilinear interpolation between column centres, branch-free over the batch. The OctoMap's
 *     vertical castRay (unknown cells free) answers instead for a point whose grid altitude is
 *     below altitude_margin_m, whose
 *     column or a neighbour has an overhang (occupied cells, a gap, occupied again) or no seabed,
 *     or whose column differs from a neighbour by more than one voxel (the interpolation could
 *     then be off by more than a cell). Both paths measure to a top voxel face, so they agree to
 *     one cell wherever the grid is used.
 *   collision: hull points (nose tip, tail tip, stations along the axis at the hull radius, fin
 *     tips) against occupied voxels and against the seabed surface (everything below a column's
 *     surface is solid, filled or not, so a hull that crossed the thickness_m-deep fill between
 *     two queries is still found), after a cheap reject against the shallowest seabed around.
 *   seabed surface: per column, the top face of the seabed's own top voxel (obstacles do not
 // clang-format off
 *     count; a .bt world's seabed is each column's lowest occupied run); NaN where none.
 // clang-format on
 *   range: the distance along body x to the first occupied voxel, by castRay.
 * "Nothing there" is +INFINITY (no seabed below, no obstacle within range).
 */
#ifndef SHOAL_WORLD_H
#define SHOAL_WORLD_H

#include <stddef.h>

#include "shoal_doc.h"
#include "shoal_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- the globe */

/* A geographic origin: the WGS-84 point (lat_deg, lon_deg, ellipsoidal height alt_m) that is
 * NED (0, 0, 0). set = 0: the world has none (positions are local only). */
typedef struct shoal_geo_origin {
    int set;
    double lat_deg, lon_deg, alt_m;
} shoal_geo_origin;
void shoal_geo_origin_default(shoal_geo_origin *o); /* not set */
/* `origin: {lat_deg, lon_deg, alt_m}` (alt_m optional, 0); file:line:column on failure. */
shoal_status shoal_geo_origin_from_node(const shoal_doc *doc, const shoal_node *map,
                                        shoal_geo_origin *out, shoal_error *err);

/* Local NED about an origin ↔ WGS-84, through PROJ (world/geo.c: the origin's topocentric frame;
 * NED x north, y east, z down = −up). Not thread-safe: one per thread that converts. */
typedef struct shoal_geo shoal_geo;
shoal_status shoal_geo_create(const shoal_geo_origin *o, shoal_geo **out, shoal_error *err);
void shoal_geo_destroy(shoal_geo *g); /* NULL is a no-op */
const shoal_geo_origin *shoal_geo_origin_of(const shoal_geo *g);
/* NED (m) → latitude, longitude (degrees), ellipsoidal height (m; h_m may be NULL). */
shoal_status shoal_geo_to_wgs84(shoal_geo *g, const double ned_m[3], double *lat_deg,
                                double *lon_deg, double *h_m, shoal_error *err);
/* Latitude, longitude (degrees), ellipsoidal height (m) → NED (m). */
shoal_status shoal_geo_from_wgs84(shoal_geo *g, double lat_deg, double lon_deg, double h_m,
                                  double ned_m[3], shoal_error *err);

/* ---------------------------------------------------------------- bathymetry grids */

typedef enum shoal_world_values {
    SHOAL_WORLD_VALUES_UNSTATED = 0, /* take it from the file; an error if the file is silent */
    SHOAL_WORLD_DEPTH = 1,           /* positive down, m */
    SHOAL_WORLD_ELEVATION = 2        /* positive up, m (negative below the sea surface) */
} shoal_world_values;

/* A regular bathymetry grid, depth at nodes, NED. Node (a, b) is at x = x0 + a·dx (north),
 // clang-format off
 * y = y0 + b·dy (east); depth_m[a·ny + b], positive down; NaN marks "no data". */
// clang-format on
typedef struct shoal_world_bathy {
    size_t nx, ny;     /* nodes north, east (each >= 2) */
    double x0_m, y0_m; /* node (0, 0), m */
    double dx_m, dy_m; /* node spacing, m (> 0) */
    double *depth_m;   /* (nx·ny), m, positive down; NaN = no data */
    char source[256];  /* file it came from */
} shoal_world_bathy;

/* ESRI ASCII grid (.asc): header ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter,
 * cellsize, optional NODATA_value; then nrows rows of ncols values, the first row northmost.
 * ESRI x is east, y north. values says depth or elevation (the format cannot say). */
shoal_status shoal_world_bathy_load_asc(const char *path, shoal_world_values values,
                                        shoal_world_bathy *out, shoal_error *err);
/* Plain text `x y z` on a regular grid (GDAL's XYZ layout): x east, y north, m; one point per
 * line, '#' starts a comment; the points of a row share y, x increases along a row with constant
 // clang-format off
 * spacing; every row has the same x; y changes by a constant step from row to row. A comment
 // clang-format on
 * `# values: depth` or `# values: elevation` states the convention; it must agree with values
 * when both are given. */
shoal_status shoal_world_bathy_load_xyz(const char *path, shoal_world_values values,
                                        shoal_world_bathy *out, shoal_error *err);
/* By extension: .asc → ESRI, anything else → x y z. */
shoal_status shoal_world_bathy_load(const char *path, shoal_world_values values,
                                    shoal_world_bathy *out, shoal_error *err);
/* A geo-referenced raster (GeoTIFF, BAG, NetCDF, … whatever GDAL reads; world/raster.c): band
 * `band` (1-based) cropped to the NED window extent_m = [north_min, north_max, east_min,
 * east_max] about origin and resampled to nodes spacing_m apart (bilinear between pixel
 * centres, through the raster's own CRS). values says depth or elevation. */
shoal_status shoal_world_bathy_load_raster(const char *path, shoal_world_values values,
                                           const shoal_geo_origin *origin, const double extent_m[4],
                                           double spacing_m, int band, shoal_world_bathy *out,
                                           shoal_error *err);
/* 1 if path names a raster GDAL should read (.tif, .tiff, .bag, .nc, .grd, .img, .vrt). */
int shoal_world_is_raster_path(const char *path);
void shoal_world_bathy_free(shoal_world_bathy *b); /* frees depth_m; NULL is a no-op */
/* Bilinear depth at (x north, y east), m; NaN outside the nodes or next to a no-data node. */
double shoal_world_bathy_depth(const shoal_world_bathy *b, double x_m, double y_m);

/* ---------------------------------------------------------------- world definition */

#define SHOAL_WORLD_MAX_OBSTACLES 256
#define SHOAL_WORLD_MAX_TRANSPONDERS 32
#define SHOAL_WORLD_MAX_FEATURES 32

typedef enum shoal_world_seabed_kind {
    SHOAL_WORLD_SEABED_NONE = 0,       /* open water (obstacles only) */
    SHOAL_WORLD_SEABED_PROCEDURAL = 1, /* shoal_world_procedural */
    SHOAL_WORLD_SEABED_GRID = 2,       /* a bathymetry file (.asc or x y z) */
    SHOAL_WORLD_SEABED_OCTOMAP = 3     /* an existing .bt; its resolution is the world's */
} shoal_world_seabed_kind;

/* A Gaussian seamount (height_m > 0 rises) or hollow (height_m < 0), centred at (x, y). */
typedef struct shoal_world_mound {
    double x_m, y_m;
    double height_m; /* rise above the base seabed at the centre, m */
    double radius_m; /* Gaussian σ, m (> 0) */
} shoal_world_mound;

/* A trench along the segment from → to: depth added D·exp(−d²/(2w²)), d = distance to the
 * segment. */
typedef struct shoal_world_trench {
    double from_m[2], to_m[2]; /* (x north, y east), m */
    double depth_m;            /* D, m (> 0 deepens) */
    double width_m;            /* w, Gaussian σ across, m (> 0) */
} shoal_world_trench;

/* The procedural seabed: depth(x, y) = depth_m + slope·(x, y) − Σ mounds + Σ trenches, over
 * extent. Bumps are `bump_count` Gaussian mounds placed by a seeded generator (splitmix64 of
 * bump_seed, held in the builder, no globals): centre uniform in the extent, height uniform in
 * [−bump_height_m, bump_height_m], σ uniform in [bump_radius_m/2, 3·bump_radius_m/2]. */
typedef struct shoal_world_procedural {
    double extent_m[4]; /* x_min, x_max (north), y_min, y_max (east), m */
    double depth_m;     /* depth at the origin, m */
    double slope[2];    /* ∂depth/∂x, ∂depth/∂y, m/m */
    size_t bump_count;
    double bump_height_m, bump_radius_m;
    unsigned long long bump_seed;
    size_t nmounds;
    shoal_world_mound mounds[SHOAL_WORLD_MAX_FEATURES]; /* seamounts */
    size_t ntrenches;
    shoal_world_trench trenches[SHOAL_WORLD_MAX_FEATURES];
} shoal_world_procedural;

typedef enum shoal_world_shape {
    SHOAL_WORLD_BOX = 1,
    SHOAL_WORLD_CYLINDER = 2, /* a pipeline: the segment from → to, radius */
    SHOAL_WORLD_SPHERE = 3,
    SHOAL_WORLD_ARCH = 4 /* a box with a tunnel under it: a hole of width × height at its
                                 base running the whole length along its own x */
} shoal_world_shape;

typedef struct shoal_world_obstacle {
    shoal_world_shape shape;
    double center_m[3];        /* box, sphere, arch: centre, NED, m */
    double size_m[3];          /* box, arch: length along its own x, width (y), height (z), m */
    double yaw_rad;            /* box, arch: heading of its own x from north, rad */
    double from_m[3], to_m[3]; /* cylinder axis ends, NED, m */
    double radius_m;           /* sphere, cylinder, m */
    double hole_m[2];          /* arch: tunnel width (< size y), height from the base (< size z) */
    int line, column;          /* where it was defined (1-based, 0 = not from a file) */
} shoal_world_obstacle;

typedef struct shoal_world_def {
    double resolution_m;      /* voxel edge, m; default 1 */
    double thickness_m;       /* seabed filled below the surface, m; default 2 (≥ one voxel) */
    double altitude_margin_m; /* below this grid altitude the ray answers, m; default 3 */
    shoal_world_seabed_kind seabed;
    shoal_world_procedural procedural;
    char seabed_path[512];     /* GRID, OCTOMAP: the file */
    shoal_world_values values; /* GRID: depth or elevation */
    /* GRID from a geo-referenced raster (GeoTIFF, BAG, NetCDF, through GDAL): the NED window
     * [north_min, north_max, east_min, east_max] it is cropped to, m, about origin. */
    double grid_extent_m[4];
    int grid_band;           /* the raster's band, 1-based (default 1) */
    shoal_geo_origin origin; /* the world's place on the globe (origin:), or not set */
    size_t nobstacles;
    shoal_world_obstacle obstacles[SHOAL_WORLD_MAX_OBSTACLES];
    /* Fixed LBL transponders (transponders: a list of {north_m, east_m, depth_m}), NED about the
     * origin, m; and where each was written (line, column), for a later refusal (inside the
     * seabed, checked once the seabed is built). */
    size_t ntransponders;
    double transponders_m[SHOAL_WORLD_MAX_TRANSPONDERS][3];
    int transponder_at[SHOAL_WORLD_MAX_TRANSPONDERS][2];
    char source[256]; /* the world file, for messages */
} shoal_world_def;

void shoal_world_def_default(shoal_world_def *def);
/* The world file's map (keys resolution_m, thickness_m, altitude_margin_m, seabed, obstacles,
 * current, origin, transponders) into def; relative paths resolve against base_dir. The current is read by
 * shoal_world_current_from_node. */
shoal_status shoal_world_def_from_node(const shoal_doc *doc, const shoal_node *map,
                                       const char *base_dir, shoal_world_def *def,
                                       shoal_error *err);
/* Refuse, at the transponder's file:line:column, an LBL transponder deeper than the seabed's
 * surface below it by more than SHOAL_WORLD_TRANSPONDER_TOL_M (a transponder stands on the
 * seabed or above it). shoal_world_load calls it; a caller that builds the world from a def
 * calls it after shoal_world_create. */
#define SHOAL_WORLD_TRANSPONDER_TOL_M 0.5
struct shoal_world;
shoal_status shoal_world_check_transponders(const struct shoal_world *w, const shoal_world_def *def,
                                            shoal_error *err);

/* ---------------------------------------------------------------- currents */

/* The water current, earth frame NED: uniform, a depth-layered profile (piecewise linear in
 * depth between layers, constant above the first and below the last), or a 2-D horizontal field
 * gridded from a file (bilinear, clamped at the edges, no vertical part). */
typedef struct shoal_world_current shoal_world_current;

shoal_status shoal_world_current_uniform(const double v_m_s[3], shoal_world_current **out,
                                         shoal_error *err);
/* n ≥ 1 layers at strictly increasing depth_m[i] with velocity v_m_s[3i..3i+2] (NED). */
shoal_status shoal_world_current_layered(size_t n, const double *depth_m, const double *v_m_s,
                                         shoal_world_current **out, shoal_error *err);
/* A text file `x y u v` on a regular grid laid out as the x y z bathymetry (x east, y north, m;
 * u eastward, v northward, m/s, the oceanographers' u, v). */
shoal_status shoal_world_current_load_grid(const char *path, shoal_world_current **out,
                                           shoal_error *err);
/* From a world file's `current:` map: uniform_m_s: [n, e, d] | layers: [{depth_m, velocity_m_s}]
 * | grid: FILE. */
shoal_status shoal_world_current_from_node(const shoal_doc *doc, const shoal_node *map,
                                           const char *base_dir, shoal_world_current **out,
                                           shoal_error *err);
void shoal_world_current_free(shoal_world_current *c); /* NULL is a no-op */
/* v_c at n points, NED m/s. c == NULL means still water (zeros). */
void shoal_world_current_at(const shoal_world_current *c, size_t n, const double *SHOAL_RESTRICT x,
                            const double *SHOAL_RESTRICT y, const double *SHOAL_RESTRICT z,
                            double *SHOAL_RESTRICT vn, double *SHOAL_RESTRICT ve,
                            double *SHOAL_RESTRICT vd);

/* ---------------------------------------------------------------- the world */

typedef struct shoal_world shoal_world;

/* Build the world of def: seabed, then obstacles, then the derived grids. */
shoal_status shoal_world_create(const shoal_world_def *def, shoal_world **out, shoal_error *err);
/* Read a world file (YAML, shoal_world_def_from_node) and build it, with its current. */
shoal_status shoal_world_load(const char *path, shoal_world **out, shoal_error *err);
void shoal_world_destroy(shoal_world *w); /* NULL is a no-op */

/* Write the OctoMap (.bt, OctoMap's binary format) atomically: PATH.tmp then rename. */
shoal_status shoal_world_save_bt(const shoal_world *w, const char *path, shoal_error *err);

/* The world's current (NULL = still water); the world keeps ownership. */
const shoal_world_current *shoal_world_current_of(const shoal_world *w);

typedef struct shoal_world_info {
    double resolution_m;
    double min_m[3], max_m[3]; /* bounds of the occupied voxels, NED (min depth = shallowest) */
    size_t grid_nx, grid_ny;   /* columns of the top-of-seabed grid, north × east */
    size_t columns_ray;        /* columns whose altitude always goes to the ray */
    size_t columns_overhang;   /* columns with an overhang */
    size_t leaves;             /* occupied and free leaves of the tree */
    size_t tree_bytes;         /* OctoMap's memory estimate, bytes */
    size_t grid_bytes;         /* the derived grids, bytes (the surface's grid included) */
    size_t reject_bytes;       /* of them, the collision's column map (highest occupied voxel
                                  per column, 2 bytes each), bytes */
    /* A procedural seabed's mounds tabulated for the altitude (shoal_world_surface_depth):
     * cell size north, east (0, 0 when the closed form is evaluated at every point), the
     * proven bound on |surface − closed form|, m, and the grid's bytes. */
    double surface_cell_m[2];
    double surface_bound_m;
    size_t surface_bytes;
} shoal_world_info;
void shoal_world_get_info(const shoal_world *w, shoal_world_info *info);

/* ---- queries (const, thread-safe, no allocation, no failure) ---- */

/* Path taken per point, for tests and benchmarks. */
enum {
    SHOAL_WORLD_PATH_GRID = 0,    /* the top-of-seabed voxel grid (a .bt world) */
    SHOAL_WORLD_PATH_RAY = 1,     /* the OctoMap ray */
    SHOAL_WORLD_PATH_OUTSIDE = 2, /* nothing below */
    SHOAL_WORLD_PATH_SURFACE = 3  /* the continuous seabed surface */
};

/* Altitude above the seabed directly below each point, m (+INFINITY: no seabed below): to the
 * continuous surface (shoal_world_surface_depth) where the world has one, the obstacles' tops
 // clang-format off
 * from the ray; else (a .bt) the voxel grid with the ray fallback. Described above; path (may
 // clang-format on
 * be NULL) gets SHOAL_WORLD_PATH_*. */
void shoal_world_altitude(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                          const double *SHOAL_RESTRICT y, const double *SHOAL_RESTRICT z,
                          double *SHOAL_RESTRICT alt_m, unsigned char *SHOAL_RESTRICT path);
/* The grid path alone (no fallback; bilinear even where it is not trusted). */
void shoal_world_altitude_grid(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                               const double *SHOAL_RESTRICT y, const double *SHOAL_RESTRICT z,
                               double *SHOAL_RESTRICT alt_m);
/* The ray path alone: vertical castRay down to below the deepest occupied voxel. */
void shoal_world_altitude_ray(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                              const double *SHOAL_RESTRICT y, const double *SHOAL_RESTRICT z,
                              double *SHOAL_RESTRICT alt_m);

/* 1 where the point is in an occupied voxel. */
void shoal_world_occupied(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                          const double *SHOAL_RESTRICT y, const double *SHOAL_RESTRICT z,
                          unsigned char *SHOAL_RESTRICT occ);

/* Depth of the seabed surface in the column of each (x north, y east), m: the top face of the
 * seabed's top voxel there (obstacles do not count); NaN where the column has no seabed (outside
 * the seabed's extent, next to a no-data node, an open-water world). */
void shoal_world_seabed_depth(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                              const double *SHOAL_RESTRICT y, double *SHOAL_RESTRICT depth_m);
/* 1 when every point of the rectangle [x0, x1] × [y0, y1] (x north, y east, m) has a seabed in
 * its column (shoal_world_seabed_depth would give a number for each), 0 otherwise: in O(1), from
 * a summed-area table of the columns without one. */
int shoal_world_seabed_covers(const shoal_world *w, double x0, double y0, double x1, double y1);

/* Depth of the continuous seabed surface at each (x north, y east), m: a grid seabed's nodes
 * interpolated bilinearly (shoal_world_bathy_depth); a procedural seabed's closed form
 * (shoal_world_procedural, each Gaussian whole to 5σ and tapered smoothly to nothing at
 * 5.5σ: within |a|·e^(−12.5) = 3.7·10⁻⁶·|a| of the untapered form per feature, world/surface.c)
 * with its bumps and seamounts tabulated at world creation on a grid and interpolated
 * bicubically (C¹, within shoal_world_info.surface_bound_m ≤ 0.5 mm of the closed form; a
 * seabed that would need more than 2²² nodes for that keeps the closed form), its trenches and
 * slope in closed form. Obstacles do not count. NaN off the seabed's extent, next to a
 * no-data node, and in a world without a source surface (a .bt, open water). */
void shoal_world_surface_depth(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                               const double *SHOAL_RESTRICT y, double *SHOAL_RESTRICT depth_m);
/* A procedural seabed's closed form itself at each point, without the grid (what the grid is
 * checked against), m; NaN off the extent and for any other seabed. */
void shoal_world_surface_closed_form(const shoal_world *w, size_t n,
                                     const double *SHOAL_RESTRICT x,
                                     const double *SHOAL_RESTRICT y,
                                     double *SHOAL_RESTRICT depth_m);

/* 1 where the point is solid: below its column's seabed surface, or in an occupied voxel. */
void shoal_world_solid(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                       const double *SHOAL_RESTRICT y, const double *SHOAL_RESTRICT z,
                       unsigned char *SHOAL_RESTRICT solid);

/* Hull geometry per vehicle (arrays of n, body frame, m). Points tested: the nose tip (nose_x,
 * 0, 0), the tail tip (tail_x, 0, 0), `stations` evenly spaced stations strictly between them,
 * each with four points at the hull radius (±y, ±z), and, where fin_tip_m[i] > 0, four fin
 * tips (fin_x, ±fin_tip, 0), (fin_x, 0, ±fin_tip). Choose stations so their spacing is at most
 * the resolution. */
typedef struct shoal_world_hull {
    const double *nose_x_m;  /* (n) body x of the nose tip, m */
    const double *tail_x_m;  /* (n) body x of the tail tip, m (< nose) */
    const double *radius_m;  /* (n) hull radius, m */
    const double *fin_x_m;   /* (n) body x of the fin tips, m; NULL: no fins */
    const double *fin_tip_m; /* (n) fin tip height above the centreline, m; NULL: no fins */
    int stations;
} shoal_world_hull;

/* The radius about the body origin within which every point shoal_world_collide tests lies:
 * sqrt(L² + ρ²), L the largest |body x| of nose, tail and (with fin_tip_m > 0) fins, ρ the
 * larger of radius_m and fin_tip_m; m. */
double shoal_world_hull_bound(double nose_x_m, double tail_x_m, double radius_m, double fin_x_m,
                              double fin_tip_m);

/* Collision of each hull with solid ground (shoal_world_solid: below the seabed surface, or an
 * occupied voxel): hit[i] = 1 and the first solid hull point
 * (nose tip first, then stations nose to tail, tail tip, fins) in (cx, cy, cz), NED; else hit 0
 * and NaN contact. The contact arrays may be NULL. */
void shoal_world_collide(const shoal_world *w, const shoal_world_hull *hull, size_t n,
                         const double *SHOAL_RESTRICT x, const double *SHOAL_RESTRICT y,
                         const double *SHOAL_RESTRICT z, const double *SHOAL_RESTRICT qw,
                         const double *SHOAL_RESTRICT qx, const double *SHOAL_RESTRICT qy,
                         const double *SHOAL_RESTRICT qz, unsigned char *SHOAL_RESTRICT hit,
                         double *SHOAL_RESTRICT cx, double *SHOAL_RESTRICT cy,
                         double *SHOAL_RESTRICT cz);

/* How deep the deepest hull point (the points shoal_world_collide tests) is below its column's
 * seabed surface, m; 0 when every point is at or above it. */
void shoal_world_hull_below(const shoal_world *w, const shoal_world_hull *hull, size_t n,
                            const double *SHOAL_RESTRICT x, const double *SHOAL_RESTRICT y,
                            const double *SHOAL_RESTRICT z, const double *SHOAL_RESTRICT qw,
                            const double *SHOAL_RESTRICT qx, const double *SHOAL_RESTRICT qy,
                            const double *SHOAL_RESTRICT qz, double *SHOAL_RESTRICT below_m);

/* Distance from each point along its body x axis to the first occupied voxel, m, up to
 * max_range_m (> 0); +INFINITY when nothing is within range. */
void shoal_world_range(const shoal_world *w, size_t n, const double *SHOAL_RESTRICT x,
                       const double *SHOAL_RESTRICT y, const double *SHOAL_RESTRICT z,
                       const double *SHOAL_RESTRICT qw, const double *SHOAL_RESTRICT qx,
                       const double *SHOAL_RESTRICT qy, const double *SHOAL_RESTRICT qz,
                       double max_range_m, double *SHOAL_RESTRICT range_m);

#ifdef __cplusplus
}
#endif
#endif
