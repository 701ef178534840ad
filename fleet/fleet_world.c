/* fleet_world.c — the fleet in the shared world (shoal_fleet.h, the block
 * "the world"): world/'s const queries inside the fleet step's block loop (each block's lanes
 * between their RK4 steps, shoal_fleet_step_with), their answers into the
 * fleet's hooks (altitude, body-frame current) and into per-lane sensors (forward range), and the
 * events they raise (collision → frozen, z < 0 → surfaced).
 *
 * Body-frame current (vehicle/MODEL.md §9: every hydrodynamic term uses ν_r = ν − ν_c). With R(q)
  * the
 * rotation body → NED of the unit quaternion (w, x, y, z),
 *   R = I + 2·[[−(y²+z²), xy−wz, xz+wy], [xy+wz, −(x²+z²), yz−wx], [xz−wy, yz+wx, −(x²+y²)]],
 * the earth-frame current v_c seen in the body frame is ν_c,1 = Rᵀ v_c:
 *   u_c = R00 vN + R10 vE + R20 vD,  v_c = R01 vN + R11 vE + R21 vD,  w_c = R02 vN + R12 vE + R22
  * vD.
 * (2/|q|² in place of 2, as world/query.c, so a quaternion a rounding error off unit length still
 * rotates exactly.)
 *
 * Hull (world/shoal_world.h, shoal_world_hull) from each lane's assembled vehicle (vehicle/MODEL.md
  * §0:
 * body origin at the CB, body x = s_B − s): nose tip x = s_B, tail tip x = s_B − l, radius d/2,
 * fin tips at x_fin, a_fin above the centreline; each grown by margin_m. Stations between nose and
 * tail: ns = ⌈l_max/res⌉ − 1, so their spacing l/(ns + 1) is at most one voxel.
 *
 * A lane whose hull went through the seabed's fill between two queries (its contact is below the
 * surface and in no occupied voxel) is lifted straight up onto the surface
 * (shoal_world_hull_below), so a collision leaves no vehicle under the ground; the lane's
 * position is the one state column this file writes, and only for a lane it freezes.
 *
 * A collision freezes its lane as shoal_fleet_freeze does, with reason COLLISION and the query's
 * time, written through fleet_internal.h (inside the block loop the fleet's step counter, which
 * shoal_fleet_freeze reads, still holds the call's start).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../world/shoal_world.h"
#include "fleet_internal.h"
#include "shoal_math.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FW_X86 1 /* current_body has an AVX2 build */
#endif

/* Lanes per parallel work item: the fleet's default block size is 64, a few blocks per item
 * keep the per-item overhead small and the work balanced at N = 10⁴. */
#define FW_CHUNK 256

struct shoal_fleet_world {
    shoal_fleet *f;
    const uint32_t *config; /* (n) each lane's configuration (the fleet's view) */
    const shoal_world *w;
    shoal_fleet_world_opts o;
    size_t n;
    double res_m;
    int stations;
    const shoal_world_current *current; /* what the water does; NULL: still water */
    double box_min[3], box_max[3];      /* the occupied voxels' bounds, NED, grown by 1 mm */
    uint64_t queried_step; /* step of the last query pass, UINT64_MAX before the first */
    uint64_t ranged_step;  /* step of the last range pass */
    uint64_t queries, range_queries;
    /* the call of shoal_fleet_world_step under way (read by the block hook, from the step's
     * threads): its first step, whether that step's queries / range were already run */
    uint64_t call_first;
    int skip_main, skip_range;
    shoal_fleet_view view;

    /* hull, (n) each, body x / radii in m; hull_cfg: the configuration they were taken from */
    double *nose_x, *tail_x, *radius, *fin_x, *fin_tip;
    uint32_t *hull_cfg;
    /* scratch of the current pass, (n) each, NED m/s */
    double *vn, *ve, *vd;
    /* sensors and events, (n) each */
    double *range;
    uint8_t *alt_path, *hit, *collided, *surfaced;
    double *contact[3], *t_contact, *t_surfaced;
    void *mem; /* every array above, one allocation */
    int avx2;  /* current_body's AVX2 build runs (the CPU has it) */
};

void shoal_fleet_world_opts_default(shoal_fleet_world_opts *o) {
    memset(o, 0, sizeof *o);
    o->every = 1;
    o->range_every = 10;
    o->range_max_m = 50.0;
    o->margin_m = 0.0;
    o->current = NULL;
    o->still_water = 0;
    o->separate_pass = 0;
}

/* ---------------------------------------------------------------- hull */

/* a_fin of the first finned module (the fins the vehicle steers with, as assembly takes them),
 * m; 0 when the vehicle has none. */
static double fin_tip_of(const shoal_vehicle_def *def) {
    for (size_t k = 0; k < def->nmod; k++)
        if (def->mods[k].has_fins) return def->mods[k].fins.a_fin_m;
    return 0.0;
}

static void hull_take(shoal_fleet_world *fw, size_t i) {
    const shoal_fleet_vehicle *veh = shoal_fleet_lane_vehicle(fw->f, i);
    const shoal_vehicle *v = &veh->v;
    const double m = fw->o.margin_m;
    fw->nose_x[i] = v->cb_station_m + m;
    fw->tail_x[i] = v->cb_station_m - v->length_m - m;
    fw->radius[i] = 0.5 * v->diameter_m + m;
    const double tip = v->has_fins ? fin_tip_of(shoal_fleet_lane_def(fw->f, i)) : 0.0;
    fw->fin_x[i] = v->has_fins ? v->x_fin_m : 0.0;
    fw->fin_tip[i] = tip > 0.0 ? tip + m : 0.0;
    fw->hull_cfg[i] = fw->config[i];
}

/* Stations so that nose-to-tail spacing is at most one voxel for the longest hull. */
static int stations_for(const shoal_fleet_world *fw) {
    double L = 0.0;
    for (size_t i = 0; i < fw->n; i++) {
        double l = fw->nose_x[i] - fw->tail_x[i];
        if (l > L) L = l;
    }
    double s = ceil(L / fw->res_m) - 1.0;
    return s < 1.0 ? 1 : s > 4096.0 ? 4096 : (int)s;
}

/* A lane reconfigured since its hull was taken gets the new one (serial, before the parallel
 * pass: the station count is shared). */
static void hull_refresh(shoal_fleet_world *fw) {
    const uint32_t *cfg = fw->config;
    int changed = 0;
    for (size_t i = 0; i < fw->n; i++)
        if (cfg[i] != fw->hull_cfg[i]) {
            hull_take(fw, i);
            changed = 1;
        }
    if (changed) fw->stations = stations_for(fw);
}

/* ---------------------------------------------------------------- attach / detach */

static void hooks_still_water(shoal_fleet *f, size_t n) {
    for (int k = 0; k < 6; k++) {
        double *c = shoal_fleet_current_body(f, k);
        for (size_t i = 0; i < n; i++) c[i] = 0.0;
    }
    double *alt = shoal_fleet_altitude(f);
    for (size_t i = 0; i < n; i++) alt[i] = INFINITY;
}

shoal_status shoal_fleet_world_attach(shoal_fleet *f, const shoal_world *w,
                                      const shoal_fleet_world_opts *o, shoal_fleet_world **out,
                                      shoal_error *err) {
    *out = NULL;
    shoal_fleet_world_opts d;
    if (!o) {
        shoal_fleet_world_opts_default(&d);
        o = &d;
    }
    if (!f || !w)
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "fleet world: needs a fleet and a world (got %s)",
                               !f ? "no fleet" : "no world");
    if (o->every < 1)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "fleet world: every must be at least 1 step (got %u)", o->every);
    if (o->range_every > 0 && !(o->range_max_m > 0.0 && isfinite(o->range_max_m)))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "fleet world: range_max_m must be finite and > 0 (got %g)",
                               o->range_max_m);
    if (!(o->margin_m >= 0.0 && isfinite(o->margin_m)))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "fleet world: margin_m must be finite and >= 0 (got %g)",
                               o->margin_m);

    shoal_fleet_world *fw = calloc(1, sizeof *fw);
    if (!fw) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "fleet world: out of memory");
    const size_t n = shoal_fleet_size(f);
    fw->f = f;
    shoal_fleet_view fv;
    shoal_fleet_get_view(f, &fv);
    fw->config = fv.config;
    fw->w = w;
    fw->o = *o;
    fw->n = n;
    shoal_world_info info;
    shoal_world_get_info(w, &info);
    fw->res_m = info.resolution_m;
    for (int k = 0; k < 3; k++) {
        fw->box_min[k] = info.min_m[k] - 1e-3;
        fw->box_max[k] = info.max_m[k] + 1e-3;
    }
    fw->current = o->still_water ? NULL : o->current ? o->current : shoal_world_current_of(w);
    fw->queried_step = fw->ranged_step = UINT64_MAX;
#ifdef FW_X86
    __builtin_cpu_init();
    fw->avx2 = __builtin_cpu_supports("avx2") != 0;
#endif

    /* One block: 14 double arrays, 1 uint32 array, 4 byte arrays, each padded to 64 bytes. */
    const size_t m = n ? n : 1;
    if (m > (SIZE_MAX / 32) / sizeof(double)) {
        free(fw);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                               "fleet world: %zu lanes is too many", n);
    }
    const size_t nd = 64 * ((m * sizeof(double) + 63) / 64);
    const size_t nu = 64 * ((m * sizeof(uint32_t) + 63) / 64);
    const size_t nb = 64 * ((m + 63) / 64);
    fw->mem = aligned_alloc(64, 14 * nd + nu + 4 * nb);
    if (!fw->mem) {
        free(fw);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                               "fleet world: out of memory for %zu lanes", n);
    }
    char *p = fw->mem;
    double **dbl[14] = {&fw->nose_x,    &fw->tail_x,     &fw->radius,     &fw->fin_x,
                        &fw->fin_tip,   &fw->vn,         &fw->ve,         &fw->vd,
                        &fw->range,     &fw->contact[0], &fw->contact[1], &fw->contact[2],
                        &fw->t_contact, &fw->t_surfaced};
    for (int k = 0; k < 14; k++, p += nd) *dbl[k] = (double *)(void *)p;
    fw->hull_cfg = (uint32_t *)(void *)p;
    p += nu;
    uint8_t **byt[4] = {&fw->alt_path, &fw->hit, &fw->collided, &fw->surfaced};
    for (int k = 0; k < 4; k++, p += nb) *byt[k] = (uint8_t *)p;
    for (size_t i = 0; i < n; i++) {
        hull_take(fw, i);
        fw->range[i] = INFINITY;
        fw->contact[0][i] = fw->contact[1][i] = fw->contact[2][i] = NAN;
        fw->t_contact[i] = fw->t_surfaced[i] = NAN;
        fw->alt_path[i] = SHOAL_WORLD_PATH_OUTSIDE;
        fw->hit[i] = fw->collided[i] = fw->surfaced[i] = 0;
    }
    fw->stations = stations_for(fw);
    hooks_still_water(f, n);
    *out = fw;
    return SHOAL_OK;
}

size_t shoal_fleet_world_bytes(const shoal_fleet_world *fw) {
    if (!fw) return 0;
    const size_t m = fw->n ? fw->n : 1;
    return sizeof *fw + 14 * 64 * ((m * sizeof(double) + 63) / 64) +
           64 * ((m * sizeof(uint32_t) + 63) / 64) + 4 * 64 * ((m + 63) / 64);
}

void shoal_fleet_world_detach(shoal_fleet_world *fw) {
    if (!fw) return;
    hooks_still_water(fw->f, fw->n);
    free(fw->mem);
    free(fw);
}

/* ---------------------------------------------------------------- the queries */

/* ν_c,1 = Rᵀ v_c for lanes [0, m) (the file's head): shoal_quat_rot_normalised and
 * shoal_rot_apply_t written out, operation for operation, with 2/|q|² formed before the select
 * on |q|² > 0 (a select GCC can vectorise; the quotient is unused where |q|² = 0), so the bits
 * are theirs. Compiled for the baseline and AVX2 (picked at attachment): nothing is contracted
 * or reassociated, so both give the same bits, as world/'s query kernels do. */
static inline __attribute__((always_inline)) void
current_body(size_t m, const double *restrict qw, const double *restrict qx,
             const double *restrict qy, const double *restrict qz, const double *restrict vn,
             const double *restrict ve, const double *restrict vd, double *restrict uc,
             double *restrict vc, double *restrict wc) {
    for (size_t k = 0; k < m; k++) {
        const double w = qw[k], x = qx[k], y = qy[k], z = qz[k];
        const double nn = w * w + x * x + y * y + z * z;
        const double q2 = 2.0 / nn;
        /* s = nn > 0 ? q2 : +0.0, as a mask on the bits (a select GCC will vectorise) */
        uint64_t sb;
        memcpy(&sb, &q2, sizeof sb);
        sb &= (uint64_t)0 - (uint64_t)(nn > 0.0);
        double s;
        memcpy(&s, &sb, sizeof s);
        const double R0 = 1.0 - s * (y * y + z * z), R1 = s * (x * y - w * z),
                     R2 = s * (x * z + w * y);
        const double R3 = s * (x * y + w * z), R4 = 1.0 - s * (x * x + z * z),
                     R5 = s * (y * z - w * x);
        const double R6 = s * (x * z - w * y), R7 = s * (y * z + w * x),
                     R8 = 1.0 - s * (x * x + y * y);
        const double a = vn[k], b = ve[k], c = vd[k];
        uc[k] = R0 * a + R3 * b + R6 * c;
        vc[k] = R1 * a + R4 * b + R7 * c;
        wc[k] = R2 * a + R5 * b + R8 * c;
    }
}

/* surf[k] = z[k] < 0 for lanes [0, m); nonzero when some lane surfaced or hit. */
static inline __attribute__((always_inline)) unsigned
surfaced_of(size_t m, const double *restrict z, const uint8_t *restrict hit,
            uint8_t *restrict surf) {
    unsigned any = 0;
    for (size_t k = 0; k < m; k++) {
        const uint8_t up = z[k] < 0.0;
        surf[k] = up;
        any |= (unsigned)up | hit[k];
    }
    return any;
}

static unsigned surfaced_base(size_t m, const double *restrict z, const uint8_t *restrict hit,
                              uint8_t *restrict surf) {
    return surfaced_of(m, z, hit, surf);
}
#ifdef FW_X86
__attribute__((target("avx2"))) static unsigned
surfaced_avx2(size_t m, const double *restrict z, const uint8_t *restrict hit,
              uint8_t *restrict surf) {
    return surfaced_of(m, z, hit, surf);
}
#endif

#define FW_CURRENT_PARAMS                                                                       \
    (size_t m, const double *restrict qw, const double *restrict qx, const double *restrict qy, \
     const double *restrict qz, const double *restrict vn, const double *restrict ve,           \
     const double *restrict vd, double *restrict uc, double *restrict vc, double *restrict wc)
#define FW_CURRENT_ARGS (m, qw, qx, qy, qz, vn, ve, vd, uc, vc, wc)
static void current_body_base FW_CURRENT_PARAMS { current_body FW_CURRENT_ARGS; }
#ifdef FW_X86
__attribute__((target("avx2"))) static void current_body_avx2 FW_CURRENT_PARAMS {
    current_body FW_CURRENT_ARGS;
}
#endif

/* Does the sonar segment p + t·d, 0 ≤ t ≤ L, miss the box that holds every occupied voxel?
 * Slab test: on each axis the segment is inside for t in [(lo − p)/d, (hi − p)/d] (ordered);
 * it meets the box iff the latest entry is at most the earliest exit, within [0, L]; on an axis
 * with d = 0 it misses when p is outside the slab. A miss means nothing is within range (+inf)
 * without casting the ray; a hit means cast it. The box is grown by 1 mm, far above the
 * single-precision rounding of OctoMap's cast (4e-6 m at 60 m). d is body x in NED, R's first
 * column (the file's head). miss[k] for lanes [0, m), in one branch-free loop (an axis with
 * d = 0 leaves t0, t1 as they are and only its slab test counts), compiled for the baseline and
 * AVX2 as current_body is. */
static inline __attribute__((always_inline)) void
sonar_reject(size_t m, const double *restrict x, const double *restrict y, const double *restrict z,
             const double *restrict qw, const double *restrict qx, const double *restrict qy,
             const double *restrict qz, const double *restrict lo, const double *restrict hi,
             double L, uint8_t *restrict miss) {
    const double lo0 = lo[0], lo1 = lo[1], lo2 = lo[2], hi0 = hi[0], hi1 = hi[1], hi2 = hi[2];
    for (size_t k = 0; k < m; k++) {
        const double a = qw[k], b = qx[k], c = qy[k], d = qz[k];
        const double nn = a * a + b * b + c * c + d * d;
        const double s = nn > 0.0 ? 2.0 / nn : 0.0;
        const double dir[3] = {1.0 - s * (c * c + d * d), s * (b * c + a * d), s * (b * d - a * c)};
        const double p[3] = {x[k], y[k], z[k]}, bl[3] = {lo0, lo1, lo2}, bh[3] = {hi0, hi1, hi2};
        double t0 = 0.0, t1 = L;
        int out = 0;
        for (int j = 0; j < 3; j++) {
            const int zero = dir[j] == 0.0;
            out |= zero & ((p[j] < bl[j]) | (p[j] > bh[j]));
            const double e0 = (bl[j] - p[j]) / dir[j], e1 = (bh[j] - p[j]) / dir[j];
            const double en = e0 > e1 ? e1 : e0, ex = e0 > e1 ? e0 : e1;
            t0 = zero ? t0 : (en > t0 ? en : t0);
            t1 = zero ? t1 : (ex < t1 ? ex : t1);
        }
        miss[k] = (uint8_t)(out | !(t0 <= t1));
    }
}

#define FW_SONAR_PARAMS                                                                         \
    (size_t m, const double *restrict x, const double *restrict y, const double *restrict z,    \
     const double *restrict qw, const double *restrict qx, const double *restrict qy,           \
     const double *restrict qz, const double *restrict lo, const double *restrict hi, double L, \
     uint8_t *restrict miss)
#define FW_SONAR_ARGS (m, x, y, z, qw, qx, qy, qz, lo, hi, L, miss)
static void sonar_reject_base FW_SONAR_PARAMS { sonar_reject FW_SONAR_ARGS; }
#ifdef FW_X86
__attribute__((target("avx2"))) static void sonar_reject_avx2 FW_SONAR_PARAMS {
    sonar_reject FW_SONAR_ARGS;
}
#endif

/* Lanes [i0, i0 + len), none of them frozen, at time t_s. */
static void run_lanes(shoal_fleet_world *fw, const shoal_fleet_view *v, size_t i0, size_t len,
                      int main_due, int range_due, double t_s) {
    const shoal_world *w = fw->w;
    const double *x = v->pos[0] + i0, *y = v->pos[1] + i0, *z = v->pos[2] + i0;
    const double *qw = v->quat[0] + i0, *qx = v->quat[1] + i0, *qy = v->quat[2] + i0,
                 *qz = v->quat[3] + i0;
    if (main_due) {
        shoal_world_altitude(w, len, x, y, z, shoal_fleet_altitude(fw->f) + i0, fw->alt_path + i0);
        if (fw->current) {
            double *restrict vn = fw->vn + i0, *restrict ve = fw->ve + i0,
                             *restrict vd = fw->vd + i0;
            shoal_world_current_at(fw->current, len, x, y, z, vn, ve, vd);
            double *restrict uc = shoal_fleet_current_body(fw->f, 0) + i0;
            double *restrict vc = shoal_fleet_current_body(fw->f, 1) + i0;
            double *restrict wc = shoal_fleet_current_body(fw->f, 2) + i0;
            /* ν_c,1 = Rᵀ v_c (the file's head) */
#ifdef FW_X86
            if (fw->avx2)
                current_body_avx2(len, qw, qx, qy, qz, vn, ve, vd, uc, vc, wc);
            else
#endif
                current_body_base(len, qw, qx, qy, qz, vn, ve, vd, uc, vc, wc);
        }
        const shoal_world_hull hull = {fw->nose_x + i0, fw->tail_x + i0,  fw->radius + i0,
                                       fw->fin_x + i0,  fw->fin_tip + i0, fw->stations};
        uint8_t *hit = fw->hit + i0;
        shoal_world_collide(w, &hull, len, x, y, z, qw, qx, qy, qz, hit, fw->contact[0] + i0,
                            fw->contact[1] + i0, fw->contact[2] + i0);
        /* surfaced for every lane (vectorised), then the lanes that surfaced or hit, if any
         * (a lane's lift below touches its own z only, after its surfaced was taken) */
        uint8_t *surf = fw->surfaced + i0;
        unsigned any;
#ifdef FW_X86
        if (fw->avx2)
            any = surfaced_avx2(len, z, hit, surf);
        else
#endif
            any = surfaced_base(len, z, hit, surf);
        for (size_t k = 0; any && k < len; k++) {
            const size_t i = i0 + k;
            if (surf[k] && isnan(fw->t_surfaced[i])) fw->t_surfaced[i] = t_s;
            if (hit[k]) {
                /* A contact under the seabed's fill (solid only because it is below the
                 * surface) means the hull went through the fill since the last query, up to
                 * every·dt of travel: it is frozen where it met the surface, the pose lifted
                 * straight up by the depth of its deepest point below it (x, y and attitude
                 * kept). A contact in an occupied voxel (the fill, an obstacle) was found in
                 * the act, and the lane is frozen where it is, as ever. */
                unsigned char in_voxel = 1;
                shoal_world_occupied(w, 1, fw->contact[0] + i, fw->contact[1] + i,
                                     fw->contact[2] + i, &in_voxel);
                if (!in_voxel) {
                    const shoal_world_hull one = {fw->nose_x + i, fw->tail_x + i,  fw->radius + i,
                                                  fw->fin_x + i,  fw->fin_tip + i, fw->stations};
                    double below = 0.0;
                    shoal_world_hull_below(w, &one, 1, x + k, y + k, z + k, qw + k, qx + k, qy + k,
                                           qz + k, &below);
                    fw->f->st.pos[2 * fw->f->cap + i] -= below;
                    fw->contact[2][i] -= below;
                }
                /* Lanes are disjoint across threads: these writes touch lane i only. Frozen
                 * as shoal_fleet_freeze does, at the query's time t_s (inside the block loop
                 * the fleet's step counter still holds the call's start). */
                shoal_fleet *f = fw->f;
                f->st.status[i] = SHOAL_FLEET_FROZEN;
                f->st.reason[i] = SHOAL_FLEET_REASON_COLLISION;
                f->st.t_frozen[i] = t_s;
                f->bl.guid[i].status = SHOAL_MISSION_DIVERGED;
                fw->collided[i] = 1;
                fw->t_contact[i] = t_s;
            }
        }
    }
    if (range_due) {
        /* the cheap reject for 64 lanes at a time, then a cast for each lane it cannot clear */
        const double L = fw->o.range_max_m;
        uint8_t miss[64];
        for (size_t k0 = 0; k0 < len; k0 += 64) {
            const size_t mk = len - k0 < 64 ? len - k0 : 64;
#ifdef FW_X86
            if (fw->avx2)
                sonar_reject_avx2(mk, x + k0, y + k0, z + k0, qw + k0, qx + k0, qy + k0, qz + k0,
                                  fw->box_min, fw->box_max, L, miss);
            else
#endif
                sonar_reject_base(mk, x + k0, y + k0, z + k0, qw + k0, qx + k0, qy + k0, qz + k0,
                                  fw->box_min, fw->box_max, L, miss);
            for (size_t j = 0; j < mk; j++) {
                const size_t k = k0 + j;
                if (miss[j])
                    fw->range[i0 + k] = INFINITY;
                else
                    shoal_world_range(w, 1, x + k, y + k, z + k, qw + k, qx + k, qy + k, qz + k, L,
                                      fw->range + i0 + k);
            }
        }
    }
}

/* One chunk of lanes: the runs of lanes not frozen (a frozen lane may hold non-finite values,
 * and it is no longer anywhere: its hooks and sensors keep their last values). */
static void run_chunk(shoal_fleet_world *fw, const shoal_fleet_view *v, size_t c0, size_t c1,
                      int main_due, int range_due, double t_s) {
    const uint8_t *status = v->status;
    size_t i = c0;
    while (i < c1) {
        while (i < c1 && status[i] == SHOAL_FLEET_FROZEN) i++;
        size_t j = i;
        while (j < c1 && status[j] != SHOAL_FLEET_FROZEN) j++;
        if (j > i) run_lanes(fw, v, i, j - i, main_due, range_due, t_s);
        i = j;
    }
}

static void run_pass(shoal_fleet_world *fw, int main_due, int range_due) {
    shoal_fleet *f = fw->f;
    if (main_due) hull_refresh(fw);
    shoal_fleet_view v;
    shoal_fleet_get_view(f, &v);
    const double t_s = v.time_s;
    size_t first, end; /* the lanes the fleet steps (shoal_fleet_set_range) */
    shoal_fleet_range(f, &first, &end);
    const long nchunks = (long)((end - first + FW_CHUNK - 1) / FW_CHUNK);
    const unsigned nt = shoal_fleet_threads(f) ? shoal_fleet_threads(f) : 1;
    (void)nt;
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && nchunks > 1)
    for (long c = 0; c < nchunks; c++) {
        const size_t c0 = first + (size_t)c * FW_CHUNK;
        const size_t c1 = c0 + FW_CHUNK < end ? c0 + FW_CHUNK : end;
        run_chunk(fw, &v, c0, c1, main_due, range_due, t_s);
    }
    const uint64_t s = shoal_fleet_steps(f);
    if (main_due) {
        fw->queried_step = s;
        fw->queries++;
    }
    if (range_due) {
        fw->ranged_step = s;
        fw->range_queries++;
    }
}

void shoal_fleet_world_query(shoal_fleet_world *fw) { run_pass(fw, 1, fw->o.range_every > 0); }

/* The former way, kept for the equality test and the bench's before/after
 * (shoal_fleet_world_opts.separate_pass): a query pass of its own (an OpenMP region, a sweep over
 * the lanes) at every query step, the fleet stepped in the chunks between. */
static void step_separate(shoal_fleet_world *fw, unsigned nsteps) {
    shoal_fleet *f = fw->f;
    const uint64_t E = fw->o.every, RE = fw->o.range_every;
    uint64_t s = shoal_fleet_steps(f);
    const uint64_t end = s + nsteps;
    for (;;) {
        const int md = s % E == 0 && fw->queried_step != s;
        const int rd = RE > 0 && s % RE == 0 && fw->ranged_step != s;
        if (md || rd) run_pass(fw, md, rd);
        if (s >= end) break;
        uint64_t next = (s / E + 1) * E;
        if (RE > 0) {
            const uint64_t nr = (s / RE + 1) * RE;
            if (nr < next) next = nr;
        }
        if (next > end) next = end;
        shoal_fleet_step(f, (unsigned)(next - s));
        s = next;
    }
}

/* The block hook (fleet_internal.h): the queries due at step g on the block's lanes, from the
 * state at g, exactly what run_pass would do for them at that step. */
static void block_queries(void *ctx, shoal_fleet *f, size_t b0, size_t nb, uint64_t g) {
    shoal_fleet_world *fw = ctx;
    const uint64_t E = fw->o.every, RE = fw->o.range_every;
    const int first = g == fw->call_first;
    const int md = g % E == 0 && !(first && fw->skip_main);
    const int rd = RE > 0 && g % RE == 0 && !(first && fw->skip_range);
    if (md || rd) run_chunk(fw, &fw->view, b0, b0 + nb, md, rd, (double)g * f->dt_s);
}

/* Multiples of k in [a, b] (k ≥ 1) and the largest of them (UINT64_MAX: none). */
static uint64_t multiples_in(uint64_t a, uint64_t b, uint64_t k, uint64_t *last) {
    const uint64_t lo = (a + k - 1) / k, hi = b / k;
    *last = hi >= lo ? hi * k : UINT64_MAX;
    return hi >= lo ? hi - lo + 1 : 0;
}

/* Inside the block loop: each block runs its lanes' queries between its RK4 steps
 * (shoal_fleet_step_with), so the lanes are in cache and no pass of its own is opened. Each
 * lane sees the same queries at the same steps on the same state as in step_separate: the
 * step's lanes are independent, and a query touches its own lane only. */
void shoal_fleet_world_step(shoal_fleet_world *fw, unsigned nsteps) {
    if (fw->o.separate_pass || nsteps == 0) {
        step_separate(fw, nsteps);
        return;
    }
    shoal_fleet *f = fw->f;
    const uint64_t E = fw->o.every, RE = fw->o.range_every;
    const uint64_t s = shoal_fleet_steps(f), end = s + nsteps;
    uint64_t last_main, last_range = UINT64_MAX;
    uint64_t nmain = multiples_in(s, end, E, &last_main), nrange = 0;
    fw->skip_main = fw->queried_step == s;
    fw->skip_range = fw->ranged_step == s;
    if (fw->skip_main && s % E == 0) nmain--;
    if (RE > 0) {
        nrange = multiples_in(s, end, RE, &last_range);
        if (fw->skip_range && s % RE == 0) nrange--;
    }
    /* hull_refresh as run_pass makes it: lanes are reconfigured only between calls */
    if (nmain) hull_refresh(fw);
    fw->call_first = s;
    shoal_fleet_get_view(f, &fw->view);
    shoal_fleet_step_with(f, nsteps, block_queries, fw);
    if (nmain) {
        fw->queried_step = last_main;
        fw->queries += nmain;
    }
    if (nrange) {
        fw->ranged_step = last_range;
        fw->range_queries += nrange;
    }
}

/* ---------------------------------------------------------------- views */

void shoal_fleet_world_get_view(const shoal_fleet_world *fw, shoal_fleet_world_view *o) {
    o->n = fw->n;
    o->altitude_m = shoal_fleet_altitude(fw->f);
    o->alt_path = fw->alt_path;
    o->range_m = fw->range;
    o->collided = fw->collided;
    for (int k = 0; k < 3; k++) o->contact[k] = fw->contact[k];
    o->t_contact = fw->t_contact;
    o->surfaced = fw->surfaced;
    o->t_surfaced = fw->t_surfaced;
}

void shoal_fleet_world_get_stats(const shoal_fleet_world *fw, shoal_fleet_world_stats *o) {
    memset(o, 0, sizeof *o);
    o->queries = fw->queries;
    o->range_queries = fw->range_queries;
    o->stations = fw->stations;
    for (size_t i = 0; i < fw->n; i++) {
        o->collided += fw->collided[i];
        o->surfaced += fw->surfaced[i];
        o->alt_ray += fw->alt_path[i] == SHOAL_WORLD_PATH_RAY;
    }
}
