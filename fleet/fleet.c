/* fleet.c — building a fleet: configurations, the structure-of-arrays layout of
 * fleet_internal.h (allocated, reset and hashed from its tables), packing each lane's model,
 * initial states, views, commands and in-flight reconfiguration. Nothing here runs in a step.
 */
#define _DEFAULT_SOURCE /* madvise, MADV_HUGEPAGE (Linux) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "fleet_internal.h"
#include "shoal_math.h"
#include "shoal_limits.h"

#define SHOAL_FLEET_ALIGN 64

/* ---------------------------------------------------------------- definitions */

void shoal_fleet_def_default(shoal_fleet_def *def) {
    memset(def, 0, sizeof *def);
    strcpy(def->name, "fleet");
    def->dt_s = 0.01;
    def->control_every = 1;
    def->threads = 0;
    def->block = 64;
    def->isa = SHOAL_FLEET_ISA_AUTO;
    def->duration_s = 60.0;
    def->log_every_s = 1.0;
    def->log_vehicles = 100;
}

void shoal_fleet_entry_default(shoal_fleet_entry *e) {
    e->count = 1;
    memset(&e->start, 0, sizeof e->start);
    e->start.spacing_m[0] = e->start.spacing_m[1] = 10.0;
    e->start.columns = 8;
    e->start.speed_m_s = 1.5;
    shoal_ctrl_config_default(&e->control);
    memset(&e->mission, 0, sizeof e->mission);
    e->mission.kind = SHOAL_FLEET_SCHEDULE;
    e->mission.schedule.n = 1;
    e->mission.schedule.t_s[0] = 0.0;
    e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.5, 0.0, 0.0};
    shoal_ctrl_mission_default(&e->mission.waypoints);
    e->navigation = SHOAL_NAV_TRUTH;
    e->nav_aiding = SHOAL_NAV_AID_ALL;
    e->nav_seed = 0;
}

shoal_status shoal_fleet_def_add(shoal_fleet_def *def, const shoal_fleet_entry *e,
                                 shoal_error *err) {
    shoal_fleet_entry *grown = realloc(def->entries, (def->nentries + 1) * sizeof *grown);
    if (!grown) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    def->entries = grown;
    def->entries[def->nentries++] = *e;
    return SHOAL_OK;
}

void shoal_fleet_def_free(shoal_fleet_def *def) {
    if (!def) return;
    free(def->entries);
    def->entries = NULL;
    def->nentries = 0;
}

/* ---------------------------------------------------------------- layout */

static size_t align_up(size_t x, size_t a) { return (x + a - 1) / a * a; }

/* Walk every table column: assign its pointer at `offset` into mem (or only count when mem is
 * NULL) and return the bytes needed. The navigation table only when some lane navigates. */
static size_t layout(struct shoal_fleet *f, char *mem) {
    size_t off = 0;
    const size_t cap = f->cap;
#define SHOAL_X(name, type, width, unit, frame, reset, cols) \
    if (mem) f->st.name = (type *)(mem + off);               \
    off += align_up(sizeof(type) * (size_t)(width)*cap, SHOAL_FLEET_ALIGN);
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, col, reset)    \
    if (mem) f->en.name = (double *)(mem + off); \
    off += align_up(sizeof(double) * cap, SHOAL_FLEET_ALIGN);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, width, unit, what, cols, reset) \
    if (mem) f->nv.name = (double *)(mem + off);      \
    off += align_up(sizeof(double) * (size_t)(width)*cap, SHOAL_FLEET_ALIGN);
    if (f->nav_on) {
        SHOAL_FLEET_NAV_TABLE(SHOAL_X)
    }
#undef SHOAL_X
#define SHOAL_X(name, type, what)              \
    if (mem) f->bl.name = (type *)(mem + off); \
    off += align_up(sizeof(type) * cap, SHOAL_FLEET_ALIGN);
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, width, reset)      \
    if (mem) f->ln.name = (type *)(mem + off); \
    off += align_up(sizeof(type) * (size_t)(width)*cap, SHOAL_FLEET_ALIGN);
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
    return off;
}

/* Lanes [i0, i1) of every state, energy, navigation (when allocated) and lane column to its
 * table reset value; the structs to zero. */
static void reset_lanes(struct shoal_fleet *f, size_t i0, size_t i1) {
    const size_t cap = f->cap;
#define SHOAL_X(name, type, what) memset(f->bl.name + i0, 0, sizeof(type) * (i1 - i0));
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, width, unit, frame, reset, cols) \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++)          \
        for (size_t i_ = i0; i_ < i1; i_++) f->st.name[k_ * cap + i_] = (type)(reset);
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, col, reset) \
    for (size_t i_ = i0; i_ < i1; i_++) f->en.name[i_] = (reset);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, width, unit, what, cols, reset) \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++)   \
        for (size_t i_ = i0; i_ < i1; i_++) f->nv.name[k_ * cap + i_] = (reset);
    if (f->nav_on) {
        SHOAL_FLEET_NAV_TABLE(SHOAL_X)
    }
#undef SHOAL_X
#define SHOAL_X(name, type, width, reset)           \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++) \
        for (size_t i_ = i0; i_ < i1; i_++) f->ln.name[k_ * cap + i_] = (type)(reset);
    SHOAL_FLEET_LANE_TABLE(SHOAL_X)
#undef SHOAL_X
}

void shoal_fleet_config_pack(shoal_fleet_config *cf) {
    const shoal_vehicle *v = &cf->veh.v;
    const shoal_coeffs *c = &v->c;
    double *M = cf->model;
    M[SHOAL_FLEET_MD_W] = v->weight_N;
    M[SHOAL_FLEET_MD_B] = v->buoyancy_N;
    M[SHOAL_FLEET_MD_mass] = v->mass_kg;
    for (int k = 0; k < 3; k++) M[SHOAL_FLEET_MD_rg + k] = v->rg_m[k];
    for (int k = 0; k < 9; k++) M[SHOAL_FLEET_MD_inertia + k] = v->inertia_kgm2[k];
    for (int k = 0; k < 36; k++) M[SHOAL_FLEET_MD_minv + k] = v->mass_inverse[k];
    M[SHOAL_FLEET_MD_env_sin_pitch] = cf->veh.sin_pitch_max;
    M[SHOAL_FLEET_MD_env_speed] = cf->veh.speed_limit_m_s;
#define SHOAL_X(name, unit, what) M[SHOAL_FLEET_MD_##name] = c->name;
    SHOAL_FLEET_COEFF_TABLE(SHOAL_X)
#undef SHOAL_X
}

void shoal_fleet_lane_flags(struct shoal_fleet *f, size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; i++) {
        const shoal_vehicle *v = &f->configs[i < f->n ? f->ln.config[i] : 0]->veh.v;
        f->ln.surface[i] = (uint8_t)(v->surface != 0);
    }
}

void shoal_fleet_model_forget(struct shoal_fleet *f) {
    for (size_t t = 0; t < f->scratch_threads; t++)
        shoal_fleet_scratch_model_of(f->scratch + t * f->scratch_stride, f->block)[0] = 0.0;
}

/* ---------------------------------------------------------------- configurations */

static shoal_status config_add(struct shoal_fleet *f, const shoal_vehicle_def *def,
                               const shoal_ctrl_config *control, uint32_t entry, uint32_t *index,
                               shoal_error *err) {
    if (f->nconfigs == UINT32_MAX)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0, "too many configurations");
    if (f->nconfigs == f->capconfigs) {
        size_t cap = f->capconfigs ? 2 * f->capconfigs : 8;
        const shoal_fleet_config **grown = realloc(f->configs, cap * sizeof *grown);
        if (!grown) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        f->configs = grown;
        f->capconfigs = cap;
    }
    shoal_fleet_config *c = calloc(1, sizeof *c);
    if (!c) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    shoal_status st = shoal_fleet_vehicle_build(def, control, &c->veh, err);
    if (st) {
        free(c);
        return st;
    }
    c->def = *def;
    c->entry = entry;
    shoal_fleet_config_pack(c);
    c->prop_decay = shoal_actuators_decay(&c->veh.v, f->dt_s);
    /* the navigation's sample period: the DVL's rate, else the control rate */
    const shoal_sensor_suite *su = &c->veh.v.sensors;
    if ((su->has & SHOAL_SENSOR_DVL) && su->dvl_rate_Hz > 0.0) {
        const double k = round(1.0 / (su->dvl_rate_Hz * f->dt_s));
        c->nav_every = k < 1.0 ? 1u : k > 1e6 ? 1000000u : (unsigned)k;
    } else {
        c->nav_every = f->control_every ? f->control_every : 1u;
    }
    /* the LBL interrogation: the modem's period, in whole navigation samples */
    const double lbl_s = (su->has & SHOAL_SENSOR_MODEM) && su->modem_lbl_period_s > 0.0
                             ? su->modem_lbl_period_s
                             : 10.0;
    const double kl = round(lbl_s / (c->nav_every * f->dt_s));
    c->lbl_every = c->nav_every * (kl < 1.0 ? 1u : kl > 1e6 ? 1000000u : (unsigned)kl);
    *index = (uint32_t)f->nconfigs;
    f->configs[f->nconfigs++] = c;
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- threads and scratch */

static unsigned threads_wanted(unsigned t) {
    if (t > 0) return t;
#ifdef _OPENMP
    int m = omp_get_max_threads();
    return m > 0 ? (unsigned)m : 1u;
#else
    return 1u;
#endif
}

shoal_status shoal_fleet_set_threads(shoal_fleet *f, unsigned threads, shoal_error *err) {
    const unsigned t = threads_wanted(threads);
    if (t > 1024)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "threads must be at most 1024 (got %u)", t);
    if (t > f->scratch_threads) {
        double *s = aligned_alloc(SHOAL_FLEET_ALIGN, f->scratch_stride * t * sizeof(double));
        if (!s) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        memset(s, 0, f->scratch_stride * t * sizeof(double));
        free(f->scratch);
        f->scratch = s;
        f->scratch_threads = t;
    }
    f->nthreads = t;
    return SHOAL_OK;
}

shoal_status shoal_fleet_set_isa(shoal_fleet *f, shoal_fleet_isa isa, shoal_error *err) {
    if (isa == SHOAL_FLEET_ISA_AUTO) isa = shoal_fleet_isa_best();
    if (!shoal_fleet_isa_available(isa))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "this CPU has no %s (or this build has no %s kernel)",
                               shoal_fleet_isa_name(isa), shoal_fleet_isa_name(isa));
    f->isa = isa;
    f->rk4 = shoal_fleet_rk4_kernel(isa);
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- create / destroy */

/* What every lane of an entry starts with, derived once per entry: the attitude of its heading
 * and the propeller rate whose thrust balances the axial drag at the start speed. */
typedef struct entry_start {
    double q[4], n_rps;
} entry_start;

static void entry_start_of(const shoal_fleet_vehicle *veh, const shoal_fleet_entry *e,
                           entry_start *o) {
    const double e3[3] = {0.0, 0.0, e->start.heading_rad};
    shoal_euler_to_quat(e3, o->q);
    const double U = e->start.speed_m_s, T = -veh->v.c.Xuu * U * fabs(U);
    double n = 0.0;
    if (U != 0.0) shoal_ctrl_thrust_to_rate(&veh->v, U, T, &n);
    o->n_rps = n;
}

static void init_lane(struct shoal_fleet *f, size_t i, const shoal_fleet_entry *e,
                      const entry_start *es, unsigned k) {
    const size_t cap = f->cap;
    const shoal_fleet_vehicle *veh = &f->configs[f->ln.config[i]]->veh;
    const shoal_fleet_start *s = &e->start;
    const unsigned cols = s->columns ? s->columns : e->count;
    const double col = (double)(k % cols), row = (double)(k / cols);
    const double pos[3] = {s->origin_m[0] + row * s->spacing_m[1],
                           s->origin_m[1] + col * s->spacing_m[0], s->origin_m[2]};
    for (int j = 0; j < 3; j++) f->st.pos[j * cap + i] = pos[j];
    f->ln.origin[i] = pos[0];
    f->ln.origin[cap + i] = pos[1];
    for (int j = 0; j < 4; j++) f->st.quat[j * cap + i] = es->q[j];
    f->st.nu[i] = s->speed_m_s;
    const double U = s->speed_m_s, n = es->n_rps;
    f->st.prop[i] = n;
    f->st.cmd[2 * cap + i] = n;
    f->st.setpoint[i] = U;
    f->st.setpoint[cap + i] = s->origin_m[2];
    f->st.setpoint[2 * cap + i] = s->heading_rad;
    memcpy(&f->bl.ctrl[i], &veh->ctrl_reset, sizeof veh->ctrl_reset);
    if (e->mission.kind == SHOAL_FLEET_WAYPOINTS) {
        double rel[3] = {pos[0], pos[1], pos[2]};
        if (e->mission.relative) rel[0] = rel[1] = 0.0;
        shoal_ctrl_guidance_reset(&e->mission.waypoints, &f->bl.guid[i], rel, s->heading_rad);
    }
}

void shoal_fleet_destroy(shoal_fleet *f) {
    if (!f) return;
    for (size_t c = 0; c < f->nconfigs; c++) free((void *)f->configs[c]);
    free(f->configs);
    free(f->missions);
    free(f->controls);
    free(f->scratch);
    free(f->soa_mem);
    free(f);
}

/* The definition checked before anything is allocated: time step, entries, block, each
 * entry's count, mission and navigation; *n_out the vehicles in all. */
static shoal_status check_def(const shoal_fleet_def *def, size_t *n_out, shoal_error *err) {
    const char *src = def->source[0] ? def->source : NULL;
    if (!(def->dt_s > 0.0) || !isfinite(def->dt_s) || def->dt_s > 1.0)
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "fleet %s: dt must be in (0, 1] s (got %g)", def->name, def->dt_s);
    if (def->nentries == 0 || !def->entries)
        return shoal_error_set(err, SHOAL_ERR_MISSING, src, 0, 0,
                               "fleet %s: no entries (vehicle, count)", def->name);
    const unsigned block = def->block ? def->block : 64;
    if (block % 8 || block > 4096)
        return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                               "fleet %s: block must be a multiple of 8 up to 4096 (got %u)",
                               def->name, block);
    size_t n = 0;
    for (size_t e = 0; e < def->nentries; e++) {
        if (def->entries[e].count == 0)
            return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                   "fleet %s: entry %zu (%s) has count 0", def->name, e + 1,
                                   def->entries[e].vehicle.name);
        const shoal_fleet_mission *m = &def->entries[e].mission;
        if (m->schedule.n > SHOAL_CTRL_MAX_SEGMENTS || m->waypoints.n > SHOAL_CTRL_MAX_WAYPOINTS)
            return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                   "fleet %s: entry %zu has %zu setpoints and %zu waypoints (at "
                                   "most %d and %d)",
                                   def->name, e + 1, m->schedule.n, m->waypoints.n,
                                   SHOAL_CTRL_MAX_SEGMENTS, SHOAL_CTRL_MAX_WAYPOINTS);
        if (m->kind == SHOAL_FLEET_WAYPOINTS && m->waypoints.n == 0)
            return shoal_error_set(err, SHOAL_ERR_MISSING, src, 0, 0,
                                   "fleet %s: entry %zu follows waypoints but has none", def->name,
                                   e + 1);
        const shoal_fleet_entry *en = &def->entries[e];
        if ((unsigned)en->navigation > SHOAL_NAV_EKF)
            return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                   "fleet %s: entry %zu: unknown navigation mode %d", def->name,
                                   e + 1, (int)en->navigation);
        /* the suite the mode needs, as the file readers check it (shoal_nav_suite_lacks) */
        unsigned has = 0;
        for (size_t m2 = 0; m2 < en->vehicle.nmod; m2++) has |= en->vehicle.mods[m2].sensors.has;
        const unsigned lack = shoal_nav_suite_lacks(en->navigation, has);
        if (lack)
            return shoal_error_set(err, SHOAL_ERR_MISSING, src, 0, 0,
                                   "fleet %s: entry %zu (%s): navigation %s needs %s: none of its "
                                   "modules declares %s",
                                   def->name, e + 1, en->vehicle.name,
                                   shoal_nav_mode_name(en->navigation), shoal_nav_lack_need(lack),
                                   shoal_nav_lack_sensors(lack));
        n += def->entries[e].count;
        if (n > (size_t)UINT32_MAX)
            return shoal_error_set(err, SHOAL_ERR_RANGE, src, 0, 0,
                                   "fleet %s: more than 2^32 vehicles", def->name);
    }
    *n_out = n;
    return SHOAL_OK;
}

shoal_status shoal_fleet_create(const shoal_fleet_def *def, shoal_fleet **out, shoal_error *err) {
    *out = NULL;
    size_t n = 0;
    shoal_status st = check_def(def, &n, err);
    if (st) return st;
    const unsigned block = def->block ? def->block : 64;
    struct shoal_fleet *f = calloc(1, sizeof *f);
    if (!f) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    f->n = n;
    f->block = block;
    f->nblocks = (n + block - 1) / block;
    f->range_first = 0;
    f->range_end = n;
    f->cap = f->nblocks * block;
    f->dt_s = def->dt_s;
    f->control_every = def->control_every ? def->control_every : 1;
    f->nentries = def->nentries;
    f->missions = calloc(def->nentries, sizeof *f->missions);
    f->controls = calloc(def->nentries, sizeof *f->controls);
    if (!f->missions || !f->controls) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto fail;
    }
    for (size_t e = 0; e < def->nentries; e++) {
        uint32_t idx = 0;
        f->missions[e] = def->entries[e].mission;
        f->controls[e] = def->entries[e].control;
        st = config_add(f, &def->entries[e].vehicle, &def->entries[e].control, (uint32_t)e, &idx,
                        err);
        if (st) goto fail;
    }

    for (size_t e = 0; e < def->nentries; e++)
        if (def->entries[e].navigation != SHOAL_NAV_TRUTH) f->nav_on = 1;
    f->soa_bytes = layout(f, NULL);
    /* A large fleet's tables in 2 MB pages where the kernel offers them (transparent huge pages
     * on request): 512 times fewer page faults when they are first written, below, and fewer
     * TLB misses in every step. */
    const size_t huge = (size_t)2 << 20;
    const int big = f->soa_bytes >= 8 * huge;
    f->soa_mem = big ? aligned_alloc(huge, align_up(f->soa_bytes, huge))
                     : aligned_alloc(SHOAL_FLEET_ALIGN, f->soa_bytes);
    if (!f->soa_mem) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0,
                             "out of memory (%zu vehicles need %zu MB)", n, f->soa_bytes >> 20);
        goto fail;
    }
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (big) (void)madvise(f->soa_mem, align_up(f->soa_bytes, huge), MADV_HUGEPAGE);
#endif
    (void)layout(f, f->soa_mem);
    entry_start *es = malloc(def->nentries * sizeof *es);
    size_t *first = malloc((def->nentries + 1) * sizeof *first);
    if (!es || !first) {
        free(es);
        free(first);
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto fail;
    }
    first[0] = 0;
    for (size_t e = 0; e < def->nentries; e++) {
        entry_start_of(&f->configs[e]->veh, &def->entries[e], &es[e]);
        first[e + 1] = first[e] + def->entries[e].count;
    }
    /* Block by block, in parallel (each lane's values depend on its entry and index only, so
     * this writes the same bytes for any thread count), the blocks falling to the threads that
     * step them: the tables' first touch is shared out. Padding lanes (n … cap−1) are frozen
     * lanes of configuration 0: never stepped, finite. */
    const unsigned nt = threads_wanted(def->threads) <= 1024 ? threads_wanted(def->threads) : 1;
    const long nblocks = (long)f->nblocks;
    (void)nt;
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && nblocks > 1)
    for (long b = 0; b < nblocks; b++) {
        const size_t i0 = (size_t)b * block, i1 = i0 + block;
        reset_lanes(f, i0, i1);
        size_t e = 0;
        while (e < def->nentries && first[e + 1] <= i0) e++;
        for (size_t lane = i0; lane < i1; lane++) {
            while (e < def->nentries && first[e + 1] <= lane) e++;
            if (e < def->nentries) {
                f->ln.config[lane] = (uint32_t)e;
                f->ln.entry[lane] = (uint32_t)e;
                f->ln.nav_mode[lane] = (uint8_t)def->entries[e].navigation;
                f->ln.nav_aid[lane] = (uint8_t)(def->entries[e].nav_aiding & SHOAL_NAV_AID_ALL);
                f->ln.nav_seed[lane] = def->entries[e].nav_seed;
                init_lane(f, lane, &def->entries[e], &es[e], (unsigned)(lane - first[e]));
            } else {
                f->st.status[lane] = SHOAL_FLEET_FROZEN;
                for (int k = 0; k < 4; k++)
                    f->st.quat[(size_t)k * f->cap + lane] = k == 0 ? 1.0 : 0.0;
                memcpy(&f->bl.ctrl[lane], &f->configs[0]->veh.ctrl_reset, sizeof f->bl.ctrl[lane]);
            }
            shoal_fleet_lane_flags(f, lane, lane + 1);
        }
    }
    free(es);
    free(first);

    f->scratch_stride = align_up(shoal_fleet_scratch_doubles(block), 8);
    st = shoal_fleet_set_threads(f, def->threads, err);
    if (st) goto fail;
    st = shoal_fleet_set_isa(f, def->isa, err);
    if (st) goto fail;
    *out = f;
    return SHOAL_OK;
fail:
    shoal_fleet_destroy(f);
    return st;
}

/* ---------------------------------------------------------------- queries */

size_t shoal_fleet_size(const shoal_fleet *f) { return f->n; }
double shoal_fleet_time(const shoal_fleet *f) { return (double)f->step * f->dt_s; }
uint64_t shoal_fleet_steps(const shoal_fleet *f) { return f->step; }
double shoal_fleet_dt(const shoal_fleet *f) { return f->dt_s; }
unsigned shoal_fleet_threads(const shoal_fleet *f) { return f->nthreads; }
shoal_fleet_isa shoal_fleet_isa_used(const shoal_fleet *f) { return f->isa; }
void shoal_fleet_set_control_every(shoal_fleet *f, unsigned k) { f->control_every = k ? k : 1; }

size_t shoal_fleet_bytes(const shoal_fleet *f) {
    return sizeof *f + f->soa_bytes + f->scratch_threads * f->scratch_stride * sizeof(double) +
           f->nconfigs * (sizeof(shoal_fleet_config) + sizeof(void *)) +
           f->nentries * (sizeof(shoal_fleet_mission) + sizeof(shoal_ctrl_config));
}

size_t shoal_fleet_count_status(const shoal_fleet *f, int status) {
    size_t c = 0;
    for (size_t i = 0; i < f->n; i++) c += f->st.status[i] == status;
    return c;
}

void shoal_fleet_get_view(const shoal_fleet *f, shoal_fleet_view *o) {
    const size_t cap = f->cap;
    o->n = f->n;
    o->time_s = shoal_fleet_time(f);
    for (int k = 0; k < 3; k++) o->pos[k] = f->st.pos + k * cap;
    for (int k = 0; k < 4; k++) o->quat[k] = f->st.quat + k * cap;
    for (int k = 0; k < 6; k++) o->nu[k] = f->st.nu + k * cap;
    for (int k = 0; k < 2; k++) o->fin[k] = f->st.fin + k * cap;
    o->prop = f->st.prop;
    for (int k = 0; k < 3; k++) o->cmd[k] = f->st.cmd + k * cap;
    for (int k = 0; k < 3; k++) o->setpoint[k] = f->st.setpoint + k * cap;
    o->status = f->st.status;
    o->reason = f->st.reason;
    o->t_frozen = f->st.t_frozen;
    o->ctrl = f->bl.ctrl;
    o->guid = f->bl.guid;
    o->config = f->ln.config;
    o->entry = f->ln.entry;
}

const shoal_fleet_vehicle *shoal_fleet_lane_vehicle(const shoal_fleet *f, size_t lane) {
    return lane < f->n ? &f->configs[f->ln.config[lane]]->veh : NULL;
}
const shoal_vehicle_def *shoal_fleet_lane_def(const shoal_fleet *f, size_t lane) {
    return lane < f->n ? &f->configs[f->ln.config[lane]]->def : NULL;
}

double *shoal_fleet_current_body(shoal_fleet *f, int k) {
    return k >= 0 && k < 6 ? f->ln.nuc + (size_t)k * f->cap : NULL;
}
double *shoal_fleet_altitude(shoal_fleet *f) { return f->ln.altitude; }

void shoal_fleet_get_lane(const shoal_fleet *f, size_t i, double x[SHOAL_NSTATE],
                          shoal_actuators *act) {
    const size_t cap = f->cap;
    for (int k = 0; k < 3; k++) x[k] = f->st.pos[k * cap + i];
    for (int k = 0; k < 4; k++) x[3 + k] = f->st.quat[k * cap + i];
    for (int k = 0; k < 6; k++) x[7 + k] = f->st.nu[k * cap + i];
    if (act) {
        act->delta_r_rad = f->st.fin[i];
        act->delta_s_rad = f->st.fin[cap + i];
        act->n_rps = f->st.prop[i];
    }
}

void shoal_fleet_set_lane(shoal_fleet *f, size_t i, const double x[SHOAL_NSTATE],
                          const shoal_actuators *act) {
    if (i >= f->n) return;
    const size_t cap = f->cap;
    for (int k = 0; k < 3; k++) f->st.pos[k * cap + i] = x[k];
    for (int k = 0; k < 4; k++) f->st.quat[k * cap + i] = x[3 + k];
    for (int k = 0; k < 6; k++) f->st.nu[k * cap + i] = x[7 + k];
    if (act) {
        f->st.fin[i] = act->delta_r_rad;
        f->st.fin[cap + i] = act->delta_s_rad;
        f->st.prop[i] = act->n_rps;
    }
}

shoal_status shoal_fleet_command(shoal_fleet *f, size_t lane, unsigned fields, double speed_m_s,
                                 double depth_m, double heading_rad, shoal_error *err) {
    if (lane >= f->n)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "command: no vehicle %zu (the fleet has %zu)", lane, f->n);
    if (fields &
        ~(unsigned)(SHOAL_FLEET_SET_SPEED | SHOAL_FLEET_SET_DEPTH | SHOAL_FLEET_SET_HEADING))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0, "command: unknown fields 0x%x",
                               fields);
    if ((fields & SHOAL_FLEET_SET_SPEED) && !(speed_m_s >= 0.0 && speed_m_s <= SHOAL_SPEED_MAX_M_S))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "command: speed must be in [0, 5] m/s (got %g)", speed_m_s);
    if ((fields & SHOAL_FLEET_SET_DEPTH) && !(depth_m >= 0.0 && depth_m <= SHOAL_DEPTH_MAX_M))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "command: depth must be in [0, 1000] m (got %g)", depth_m);
    if ((fields & SHOAL_FLEET_SET_HEADING) && !isfinite(heading_rad))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "command: heading must be finite (got %g)", heading_rad);
    const size_t cap = f->cap;
    if (fields & SHOAL_FLEET_SET_SPEED) f->st.setpoint[lane] = speed_m_s;
    if (fields & SHOAL_FLEET_SET_DEPTH) f->st.setpoint[cap + lane] = depth_m;
    if (fields & SHOAL_FLEET_SET_HEADING) f->st.setpoint[2 * cap + lane] = heading_rad;
    f->st.manual[lane] = 1;
    return SHOAL_OK;
}

void shoal_fleet_resume_mission(shoal_fleet *f, size_t lane) {
    if (lane < f->n) f->st.manual[lane] = 0;
}

void shoal_fleet_freeze(shoal_fleet *f, size_t lane) {
    if (lane >= f->n || f->st.status[lane] == SHOAL_FLEET_FROZEN) return;
    f->st.status[lane] = SHOAL_FLEET_FROZEN;
    f->st.reason[lane] = SHOAL_FLEET_REASON_EXTERNAL;
    f->st.t_frozen[lane] = shoal_fleet_time(f);
    f->bl.guid[lane].status = SHOAL_MISSION_DIVERGED;
}

shoal_status shoal_fleet_reconfigure(shoal_fleet *f, size_t lane, const shoal_vehicle_def *def,
                                     shoal_error *err) {
    if (lane >= f->n)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "reconfigure: no vehicle %zu (the fleet has %zu)", lane, f->n);
    /* A navigating lane keeps a velocity source: without one its estimate would integrate the
     * model's own speed, the truth. (Its AHRS may go: the heading is then taken as exact.) */
    unsigned has = 0;
    for (size_t m = 0; m < def->nmod; m++) has |= def->mods[m].sensors.has;
    const int mode = f->ln.nav_mode[lane];
    if (shoal_nav_suite_lacks((shoal_nav_mode)mode, has) & SHOAL_NAV_LACKS_VELOCITY)
        return shoal_error_set(err, SHOAL_ERR_MISSING, NULL, 0, 0,
                               "reconfigure: vehicle %zu navigates (%s) and would be left without "
                               "a velocity source: none of the modules of %s declares a dvl or a "
                               "speed sensor; vehicle unchanged",
                               lane, shoal_nav_mode_name(mode), def->name);
    const uint32_t entry = f->ln.entry[lane];
    uint32_t idx = 0;
    shoal_status st = config_add(f, def, &f->controls[entry], entry, &idx, err);
    if (st) return st;
    f->ln.config[lane] = idx; /* its model: the step gathers the block's anew */
    shoal_fleet_lane_flags(f, lane, lane + 1);
    /* The PID loops' gains and limits come from the new design; their states, the LQR
     * integrators and the saturation report carry on. */
    shoal_ctrl_pid_loops *P = &f->bl.ctrl[lane].pid;
    shoal_ctrl_pid_state keep[3];
    memcpy(&keep[0], &P->s_speed, sizeof keep[0]);
    memcpy(&keep[1], &P->s_depth, sizeof keep[1]);
    memcpy(&keep[2], &P->s_heading, sizeof keep[2]);
    memcpy(P, &f->configs[idx]->veh.ctrl_reset.pid, sizeof *P);
    memcpy(&P->s_speed, &keep[0], sizeof keep[0]);
    memcpy(&P->s_depth, &keep[1], sizeof keep[1]);
    memcpy(&P->s_heading, &keep[2], sizeof keep[2]);
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- hash */

uint64_t shoal_fleet_hash_lanes(const shoal_fleet *f, size_t first, size_t count) {
    uint64_t h = SHOAL_FNV1A64_INIT;
    if (first > f->n) return h;
    if (count > f->n - first) count = f->n - first;
    const size_t cap = f->cap;
#define SHOAL_X(name, type, width, unit, frame, reset, cols) \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++)          \
        h = shoal_fnv1a64(h, f->st.name + k_ * cap + first, count * sizeof(type));
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) h = shoal_fnv1a64(h, f->bl.name + first, count * sizeof(type));
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
    /* the navigation table only when navigation is on: runs on the truth keep their hashes */
    if (f->nav_on) {
#define SHOAL_X(name, width, unit, what, cols, reset) \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++)   \
        h = shoal_fnv1a64(h, f->nv.name + k_ * cap + first, count * sizeof(double));
        SHOAL_FLEET_NAV_TABLE(SHOAL_X)
#undef SHOAL_X
    }
    return h;
}

uint64_t shoal_fleet_hash(const shoal_fleet *f) { return shoal_fleet_hash_lanes(f, 0, f->n); }

uint64_t shoal_fleet_energy_hash(const shoal_fleet *f) {
    uint64_t h = SHOAL_FNV1A64_INIT;
#define SHOAL_X(name, unit, what, col, reset) \
    h = shoal_fnv1a64(h, f->en.name, f->n * sizeof(double));
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
    return h;
}

void shoal_fleet_get_energy(const shoal_fleet *f, size_t lane, shoal_fleet_energy *out) {
    memset(out, 0, sizeof *out);
    if (lane >= f->n) return;
    const shoal_vehicle *v = &f->configs[f->ln.config[lane]]->veh.v;
    out->capacity_J = v->energy_J;
    out->hotel_W = v->hotel_W;
    out->prop_J = f->en.e_prop[lane];
    out->hotel_J = f->en.e_hotel[lane];
    out->extra_J = f->en.e_extra[lane];
    const double used = out->prop_J + out->hotel_J + out->extra_J;
    out->left_J = out->capacity_J > 0.0 ? fmax(0.0, out->capacity_J - used) : INFINITY;
}

void shoal_fleet_charge_energy(shoal_fleet *f, size_t lane, double J) {
    if (lane < f->n && J > 0.0 && isfinite(J)) f->en.e_extra[lane] += J;
}

/* ---------------------------------------------------------------- the reference */

void shoal_fleet_ref_from_lane(const shoal_fleet *f, size_t i, shoal_fleet_ref *r) {
    memset(r, 0, sizeof *r);
    const size_t cap = f->cap;
    r->veh = &f->configs[f->ln.config[i]]->veh;
    r->mission = &f->missions[f->ln.entry[i]];
    shoal_fleet_get_lane(f, i, r->x, &r->act);
    r->cmd.delta_r_rad = f->st.cmd[i];
    r->cmd.delta_s_rad = f->st.cmd[cap + i];
    r->cmd.n_rps = f->st.cmd[2 * cap + i];
    r->sp.u_m_s = f->st.setpoint[i];
    r->sp.z_m = f->st.setpoint[cap + i];
    r->sp.psi_rad = f->st.setpoint[2 * cap + i];
    memcpy(&r->ctrl, &f->bl.ctrl[i], sizeof r->ctrl);
    memcpy(&r->guid, &f->bl.guid[i], sizeof r->guid);
    r->origin_m[0] = f->ln.origin[i];
    r->origin_m[1] = f->ln.origin[cap + i];
    r->manual = f->st.manual[i];
    r->status = f->st.status[i];
    r->reason = f->st.reason[i];
    r->t_frozen_s = f->st.t_frozen[i];
    for (int k = 0; k < 6; k++) r->nu_c[k] = f->ln.nuc[k * cap + i];
    r->altitude_m = f->ln.altitude[i];
    r->step = f->step;
    r->dt_s = f->dt_s;
    r->control_every = f->control_every;
}

shoal_status shoal_fleet_set_range(shoal_fleet *f, size_t first, size_t end, shoal_error *err) {
    if (first >= end || end > f->n)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "fleet: step range [%zu, %zu) is not a non-empty part of the %zu "
                               "lanes",
                               first, end, f->n);
    f->range_first = first;
    f->range_end = end;
    return SHOAL_OK;
}

void shoal_fleet_range(const shoal_fleet *f, size_t *first, size_t *end) {
    *first = f->range_first;
    *end = f->range_end;
}
