/* fleet_snapshot.c — the fleet's whole state as bytes, and its restoration (shoal_fleet.h).
 *
 * A snapshot is generated from the tables of fleet_internal.h, so a column or a configuration
 * field added there is saved and restored by itself:
 *   header     "SHOALFS" and the format digit, the layout's sizes, the lanes, entries and
 *              configurations, the step counter, dt and the control period
 *   configs    every configuration, SHOAL_FLEET_CONFIG_TABLE field by field: the vehicle
 *              definition (without its unused module slots), the assembled model and controller
 *              design (with the LQR gains), the propeller lag's factor and the navigation
 *              period. A restore assembles nothing and designs nothing; it packs each
 *              configuration's model from its assembled vehicle.
 *   columns    for each lane 0 … n−1: every column of the state, energy, navigation, blob and
 *              lane tables (the lane table holds the world hooks, altitude and body-frame current:
 *              a parked or frozen lane, which the world no longer queries, keeps its last answer)
 *   end mark   the magic again
 * The bytes are this build's in-memory layout of those structs (a snapshot is restored by the
 * binary that took it; the sizes in the header are checked). The models are not in it: they
 * are a function of the configurations. A fleet made without navigation has no navigation
 * table; its snapshot holds the columns' reset values, and its restore refuses a lane that
 * navigates.
 *
 * Restore reads the whole snapshot before it changes anything: every count against the fleet
 * and the bytes left, every index (configuration, entry) in range, every enumeration (status,
 * reason, manual flag, navigation mode, controller scheme, module kind, a configuration's
 * surface flag, the same in its definition and its model) a known value, every
 * string of a configuration terminated, every array length (modules, propellers, polynomial
 * coefficients, overrides, the guidance leg) within its array, the position of every lane still
 * stepped finite. On failure the fleet is untouched.
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "fleet_internal.h"

/* "SHOALFS" and the format digit. */
static const char snap_magic[8] = {'S', 'H', 'O', 'A', 'L', 'F', 'S', '1'};
enum { SNAP_FORMAT = 1 };

typedef struct snap_header {
    char magic[8];
    uint32_t sizes[4]; /* header, one configuration, one lane, columns: the layout */
    uint64_t n, nentries, nconfigs, step;
    double dt_s;
    uint32_t control_every, pad;
} snap_header;

/* Bytes of one configuration, of one lane's columns, and the number of columns. */
static size_t config_bytes(void) {
    size_t b = 0;
#define SHOAL_X(name, type, what) b += sizeof(type);
    SHOAL_FLEET_CONFIG_TABLE(SHOAL_X)
#undef SHOAL_X
    return b;
}

static size_t lane_bytes(unsigned *ncols) {
    size_t b = 0;
    unsigned c = 0;
#define SHOAL_X(name, type, width, unit, frame, reset, cols) b += sizeof(type) * (width), c++;
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, col, reset) b += sizeof(double), c++;
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, width, unit, what, cols, reset) b += sizeof(double) * (width), c++;
    SHOAL_FLEET_NAV_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) b += sizeof(type), c++;
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, width, reset) b += sizeof(type) * (width), c++;
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
    if (ncols) *ncols = c;
    return b;
}

static void layout_sizes(uint32_t out[4]) {
    unsigned ncols = 0;
    out[0] = (uint32_t)sizeof(snap_header);
    out[1] = (uint32_t)config_bytes();
    out[2] = (uint32_t)lane_bytes(&ncols);
    out[3] = ncols;
}

/* ---------------------------------------------------------------- snapshot */

static unsigned char *put(unsigned char *p, const void *src, size_t n) {
    if (n) memcpy(p, src, n);
    return p + n;
}

/* A configuration's field: its bytes, except a vehicle definition's, which leaves out the
 * module slots past nmod (most of its size: they are zeros on restore, and nothing reads them). */
static const size_t def_head = offsetof(shoal_vehicle_def, mods);
static const size_t def_tail_at = offsetof(shoal_vehicle_def, mods) +
                                  sizeof(shoal_module) * SHOAL_MAX_MODULES;

static size_t plain_size(const void *field, size_t size) {
    (void)field;
    return size;
}
static size_t def_size(const void *field, size_t size) {
    const shoal_vehicle_def *d = field;
    return size - sizeof(shoal_module) * (SHOAL_MAX_MODULES - d->nmod);
}
static unsigned char *plain_put(unsigned char *p, const void *field, size_t size) {
    return put(p, field, size);
}
static unsigned char *def_put(unsigned char *p, const void *field, size_t size) {
    const shoal_vehicle_def *d = field;
    const unsigned char *b = field;
    p = put(p, b, def_head);
    p = put(p, d->mods, sizeof(shoal_module) * d->nmod);
    return put(p, b + def_tail_at, size - def_tail_at);
}
#define SNAP_FIELD_SIZE(field, size) \
    _Generic((field), const shoal_vehicle_def * : def_size, default : plain_size)((field), (size))
#define SNAP_FIELD_PUT(p, field, size) \
    _Generic((field), const shoal_vehicle_def *: def_put, default: plain_put)((p), (field), (size))

static size_t config_size(const shoal_fleet_config *cf) {
    size_t b = 0;
#define SHOAL_X(name, type, what) b += SNAP_FIELD_SIZE(&cf->name, sizeof(type));
    SHOAL_FLEET_CONFIG_TABLE(SHOAL_X)
#undef SHOAL_X
    return b;
}

shoal_status shoal_fleet_snapshot(const shoal_fleet *f, void **out, size_t *len, shoal_error *err) {
    *out = NULL;
    *len = 0;
    const size_t n = f->n, cap = f->cap;
    size_t total = sizeof(snap_header) + n * lane_bytes(NULL) + sizeof snap_magic;
    for (size_t c = 0; c < f->nconfigs; c++) total += config_size(f->configs[c]);
    unsigned char *mem = malloc(total);
    if (!mem)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                               "fleet snapshot: out of memory (%zu bytes)", total);
    snap_header h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, snap_magic, sizeof snap_magic);
    layout_sizes(h.sizes);
    h.n = n;
    h.nentries = f->nentries;
    h.nconfigs = f->nconfigs;
    h.step = f->step;
    h.dt_s = f->dt_s;
    h.control_every = f->control_every;
    unsigned char *p = put(mem, &h, sizeof h);
    for (size_t c = 0; c < f->nconfigs; c++) {
        const shoal_fleet_config *cf = f->configs[c];
#define SHOAL_X(name, type, what) p = SNAP_FIELD_PUT(p, &cf->name, sizeof(type));
        SHOAL_FLEET_CONFIG_TABLE(SHOAL_X)
#undef SHOAL_X
    }
#define SHOAL_X(name, type, width, unit, frame, reset, cols) \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++)          \
        p = put(p, f->st.name + k_ * cap, sizeof(type) * n);
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, col, reset) p = put(p, f->en.name, sizeof(double) * n);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
    /* a fleet without navigation has no navigation table: its columns' reset values, the same
     * bytes as a table that was never written */
#define SHOAL_X(name, width, unit, what, cols, reset)                     \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++) {                     \
        if (f->nav_on) {                                                  \
            p = put(p, f->nv.name + k_ * cap, sizeof(double) * n);        \
        } else {                                                          \
            const double r_ = (reset);                                    \
            for (size_t i_ = 0; i_ < n; i_++) p = put(p, &r_, sizeof r_); \
        }                                                                 \
    }
    SHOAL_FLEET_NAV_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) p = put(p, f->bl.name, sizeof(type) * n);
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, width, reset)           \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++) \
        p = put(p, f->ln.name + k_ * cap, sizeof(type) * n);
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
    p = put(p, snap_magic, sizeof snap_magic);
    *out = mem;
    *len = (size_t)(p - mem);
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- restore */

/* The column `name` of lane table `tab` in the snapshot: width arrays of n values from `at`. */
typedef struct snap_cols {
#define SHOAL_X(name, type, width, unit, frame, reset, cols) const unsigned char *st_##name;
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, col, reset) const unsigned char *en_##name;
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, width, unit, what, cols, reset) const unsigned char *nv_##name;
    SHOAL_FLEET_NAV_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) const unsigned char *bl_##name;
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, width, reset) const unsigned char *ln_##name;
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
} snap_cols;

static int terminated(const char *s, size_t cap) { return memchr(s, 0, cap) != NULL; }

static int poly_ok(const shoal_propeller *p) {
    return p->nkt >= 0 && p->nkt <= SHOAL_POLY_MAX && p->nkq >= 0 && p->nkq <= SHOAL_POLY_MAX;
}

/* NULL if configuration c (read from a snapshot) can be used, else what is wrong with it. */
static const char *config_bad(const shoal_fleet_config *c, size_t nentries) {
    const shoal_vehicle_def *d = &c->def;
    const shoal_vehicle *v = &c->veh.v;
    if (c->entry >= nentries) return "its entry";
    if (c->nav_every < 1) return "its navigation period";
    if (!terminated(d->name, sizeof d->name) || !terminated(d->source, sizeof d->source) ||
        !terminated(v->name, sizeof v->name) || !terminated(v->warnings, sizeof v->warnings))
        return "a name not terminated";
    if (d->nmod > SHOAL_MAX_MODULES || v->nmod > SHOAL_MAX_MODULES) return "its module count";
    if ((unsigned)d->surface > 1 || v->surface != d->surface) return "its surface flag";
    for (size_t k = 0; k < d->nmod; k++) {
        const shoal_module *m = &d->mods[k];
        if (!terminated(m->name, sizeof m->name) ||
            !terminated(m->description, sizeof m->description) ||
            !terminated(m->fins.name, sizeof m->fins.name))
            return "a module's name not terminated";
        if (m->kind < SHOAL_MODULE_NOSE || m->kind > SHOAL_MODULE_PROPELLER)
            return "a module's kind";
        if (!poly_ok(&m->prop)) return "a module's propeller polynomial";
    }
    if (d->n_override < 0 || d->n_override > SHOAL_NCOEFF) return "its override count";
    for (int k = 0; k < d->n_override; k++)
        if (d->override_idx[k] < 0 || d->override_idx[k] >= SHOAL_NCOEFF) return "an override";
    if (v->nprop < 0 || v->nprop > 2) return "its propeller count";
    for (int k = 0; k < v->nprop; k++)
        if (!poly_ok(&v->prop[k])) return "a propeller polynomial";
    for (int l = 0; l < SHOAL_CTRL_NLOOP; l++)
        if ((unsigned)c->veh.design.cfg.scheme[l] > SHOAL_CTRL_FL) return "a controller scheme";
    return NULL;
}

/* NULL if lane i's columns (read from a snapshot of n lanes) can be used, else what is wrong. */
static const char *lane_bad(const snap_cols *S, size_t n, size_t i, uint64_t nconfigs,
                            uint64_t nentries, int nav_on) {
    uint8_t status, reason, manual, nav_mode;
    uint32_t config, entry;
    memcpy(&status, S->st_status + i, 1);
    memcpy(&reason, S->st_reason + i, 1);
    memcpy(&manual, S->st_manual + i, 1);
    memcpy(&nav_mode, S->ln_nav_mode + i, 1);
    memcpy(&config, S->ln_config + i * sizeof config, sizeof config);
    memcpy(&entry, S->ln_entry + i * sizeof entry, sizeof entry);
    if (status > SHOAL_FLEET_FROZEN || reason > SHOAL_FLEET_REASON_BATTERY || manual > 1)
        return "status, reason or manual flag";
    if (nav_mode > SHOAL_NAV_EKF) return "navigation mode";
    if (nav_mode != SHOAL_NAV_TRUTH && !nav_on)
        return "navigation mode (this fleet was made without navigation)";
    if (config >= nconfigs) return "configuration";
    if (entry >= nentries) return "entry";
    shoal_ctrl_guidance g;
    memcpy(&g, S->bl_guid + i * sizeof g, sizeof g);
    if (g.leg > SHOAL_CTRL_MAX_WAYPOINTS || g.status < SHOAL_MISSION_ACTIVE ||
        g.status > SHOAL_MISSION_DIVERGED)
        return "guidance leg or status";
    if (status == SHOAL_FLEET_ACTIVE) {
        for (size_t k = 0; k < 3; k++) {
            double x;
            memcpy(&x, S->st_pos + (k * n + i) * sizeof x, sizeof x);
            if (!isfinite(x)) return "a stepped lane with a non-finite position";
        }
    }
    return NULL;
}

/* Take n bytes at the cursor, NULL if fewer are left. */
static const unsigned char *take(const unsigned char **p, const unsigned char *end, size_t n) {
    if (n > (size_t)(end - *p)) return NULL;
    const unsigned char *at = *p;
    *p += n;
    return at;
}

/* A configuration's field from the cursor (def_put's form for a definition): 0 if cut short or
 * its module count is out of range. */
static int plain_get(const unsigned char **p, const unsigned char *end, void *field, size_t size) {
    const unsigned char *at = take(p, end, size);
    if (at) memcpy(field, at, size);
    return at != NULL;
}
static int def_get(const unsigned char **p, const unsigned char *end, void *field, size_t size) {
    shoal_vehicle_def *d = field;
    unsigned char *b = field;
    if (!plain_get(p, end, b, def_head) || d->nmod > SHOAL_MAX_MODULES) return 0;
    return plain_get(p, end, d->mods, sizeof(shoal_module) * d->nmod) &&
           plain_get(p, end, b + def_tail_at, size - def_tail_at);
}
#define SNAP_FIELD_GET(p, end, field, size) \
    _Generic((field), shoal_vehicle_def *   \
             : def_get, default             \
             : plain_get)((p), (end), (field), (size))

#define SNAP_BAD(...)                                                                           \
    do {                                                                                        \
        st = shoal_error_set(err, SHOAL_ERR_PARSE, NULL, 0, 0, "fleet snapshot: " __VA_ARGS__); \
        goto out;                                                                               \
    } while (0)

shoal_status shoal_fleet_restore(shoal_fleet *f, const void *data, size_t len, shoal_error *err) {
    const unsigned char *p = data, *const end = p + len;
    shoal_status st = SHOAL_OK;
    const shoal_fleet_config **configs = NULL;
    uint64_t nmade = 0; /* configurations read */
    snap_header h;
    if (len < sizeof h || memcmp(p, snap_magic, 7) != 0)
        return shoal_error_set(err, SHOAL_ERR_PARSE, NULL, 0, 0,
                               "fleet snapshot: not a shoal fleet snapshot (%zu bytes)", len);
    memcpy(&h, take(&p, end, sizeof h), sizeof h);
    if (h.magic[7] != '0' + SNAP_FORMAT)
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "fleet snapshot: format '%c' found, format %d expected (taken by "
                               "another version of shoal)",
                               h.magic[7], SNAP_FORMAT);
    uint32_t sizes[4];
    layout_sizes(sizes);
    if (memcmp(h.sizes, sizes, sizeof sizes) != 0)
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "fleet snapshot: taken by a different build of shoal (layout "
                               "differs)");
    if (h.n != f->n || h.nentries != f->nentries || memcmp(&h.dt_s, &f->dt_s, sizeof h.dt_s))
        return shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                               "fleet snapshot: %llu lanes, %llu entries, dt %g s; the fleet has "
                               "%zu, %zu, %g s",
                               (unsigned long long)h.n, (unsigned long long)h.nentries, h.dt_s,
                               f->n, f->nentries, f->dt_s);
    /* the least a configuration takes: no modules */
    const size_t cb = config_bytes() - sizeof(shoal_module) * SHOAL_MAX_MODULES;
    const size_t lb = lane_bytes(NULL);
    if (h.nconfigs < 1 || h.nconfigs > UINT32_MAX || h.nconfigs > (uint64_t)(end - p) / cb)
        SNAP_BAD("%llu configurations in %zu bytes", (unsigned long long)h.nconfigs,
                 (size_t)(end - p));
    if (h.control_every < 1) SNAP_BAD("control period %u", h.control_every);
    if (!(configs = calloc((size_t)h.nconfigs, sizeof *configs)))
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    /* The configurations, each checked, into memory of their own. */
    for (; nmade < h.nconfigs; nmade++) {
        shoal_fleet_config *c = calloc(1, sizeof *c);
        if (!c) {
            st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
            goto out;
        }
        configs[nmade] = c;
        int got = 1;
#define SHOAL_X(name, type, what) got = got && SNAP_FIELD_GET(&p, end, &c->name, sizeof(type));
        SHOAL_FLEET_CONFIG_TABLE(SHOAL_X)
#undef SHOAL_X
        if (!got)
            SNAP_BAD("configuration %llu: cut short or its module count",
                     (unsigned long long)nmade);
        const char *what = config_bad(c, f->nentries);
        if (what) SNAP_BAD("configuration %llu: %s", (unsigned long long)nmade, what);
        shoal_fleet_config_pack(c);
    }
    /* The columns: where each starts (read in place, checked lane by lane). */
    if (f->n > (size_t)(end - p) / lb || (size_t)(end - p) - f->n * lb != sizeof snap_magic)
        SNAP_BAD("%zu bytes for the columns of %zu lanes (%zu expected)", (size_t)(end - p), f->n,
                 f->n * lb + sizeof snap_magic);
    snap_cols S;
    const size_t n = f->n;
#define SHOAL_X(name, type, width, unit, frame, reset, cols) \
    S.st_##name = take(&p, end, sizeof(type) * (width)*n);
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, col, reset) S.en_##name = take(&p, end, sizeof(double) * n);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, width, unit, what, cols, reset) \
    S.nv_##name = take(&p, end, sizeof(double) * (width)*n);
    SHOAL_FLEET_NAV_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) S.bl_##name = take(&p, end, sizeof(type) * n);
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, width, reset) S.ln_##name = take(&p, end, sizeof(type) * (width)*n);
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
    if (memcmp(p, snap_magic, sizeof snap_magic) != 0)
        SNAP_BAD("the end mark is not where the columns end");
    for (size_t i = 0; i < n; i++) {
        const char *what = lane_bad(&S, n, i, h.nconfigs, h.nentries, f->nav_on);
        if (what) SNAP_BAD("lane %zu: %s", i, what);
    }

    /* Everything checked: the configuration set is replaced (each configuration's model packed
     * when it was read), the columns go in, and the step's block models are forgotten. */
    for (size_t c = 0; c < f->nconfigs; c++) free((void *)f->configs[c]);
    free(f->configs);
    f->configs = configs;
    f->nconfigs = f->capconfigs = (size_t)h.nconfigs;
    configs = NULL;
    const size_t cap = f->cap;
#define SHOAL_X(name, type, width, unit, frame, reset, cols) \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++)          \
        memcpy(f->st.name + k_ * cap, S.st_##name + k_ * n * sizeof(type), sizeof(type) * n);
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, col, reset) memcpy(f->en.name, S.en_##name, sizeof(double) * n);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, width, unit, what, cols, reset) \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++)   \
        memcpy(f->nv.name + k_ * cap, S.nv_##name + k_ * n * sizeof(double), sizeof(double) * n);
    if (f->nav_on) {
        SHOAL_FLEET_NAV_TABLE(SHOAL_X)
    }
#undef SHOAL_X
#define SHOAL_X(name, type, what) memcpy(f->bl.name, S.bl_##name, sizeof(type) * n);
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, width, reset)           \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++) \
        memcpy(f->ln.name + k_ * cap, S.ln_##name + k_ * n * sizeof(type), sizeof(type) * n);
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
    shoal_fleet_lane_flags(f, 0, cap);
    shoal_fleet_model_forget(f);
    f->step = h.step;
    f->control_every = h.control_every;
out:
    if (configs) {
        for (uint64_t c = 0; c < h.nconfigs && c <= nmade; c++) free((void *)configs[c]);
        free(configs);
    }
    return st;
}
