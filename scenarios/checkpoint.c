/* checkpoint.c — a run's whole state in DIR/checkpoint.bin, and its restoration, so that
 * `shoal run --resume DIR` continues to the same final state (the same state hash) as a run
 * that never stopped.
 *
 * What is saved: the scenario file's path and hash (a resumed run must read the same file),
 * the overrides it ran with, the step counters, the fleet's state (every column of
 * fleet_internal.h's state table and every per-lane struct of its blob table — controller and
 * guidance states — and its energy table — so what is added there is saved too), the run's plain-data
 * arrays (vehicles, groups, reconfigurations, coverage grids), the acoustic channel (schedule,
 * messages in flight, counters; its loss draws are a function of the seed), the routes DDS
 * commands gave, and the byte lengths of the two logs. What is rebuilt: the
 * fleet, world, plan and subscriptions from the scenario, then the reconfigurations that had
 * happened are replayed in order (the fleet's configurations come out in the same order), then
 * the saved columns overwrite the state. The bytes are this build's in-memory layout: a
 * checkpoint is resumed by the same shoal binary (the layout sizes are checked).
 *
 * The world attachment's hooks (altitude, current) are not saved: the resumed run queries the
 * world on the restored state, as the uninterrupted run did at the end of its chunk.
 * The fleet's state is read through fleet/fleet_internal.h: shoal_fleet.h has no call that
 * restores controller integrators, commands and the step counter. This is the one place
 * scenarios/ reaches inside the fleet; a shoal_fleet_state_save/restore pair in fleet/ would
 * replace it.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../fleet/fleet_internal.h"
#include "scn_internal.h"

static const char magic[8] = {'S', 'H', 'O', 'A', 'L', 'C', 'K', '1'};

typedef struct ck_header {
    char magic[8];
    uint32_t sizes[6];          /* layout check */
    uint64_t source_hash;
    double duration_s;
    uint64_t max_vehicles;
    uint64_t n, step, tick, next_log_step, next_event, nevents_logged, fleet_step;
    double wall_s;
    int64_t state_log_bytes, events_log_bytes;
    uint32_t path_len;
} ck_header;

static void layout_sizes(uint32_t out[6]) {
    uint32_t cols = 0;
#define SHOAL_X(name, type, width, unit, frame, reset, c) cols += (uint32_t)(sizeof(type) * (width));
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) cols += (uint32_t)sizeof(type);
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, c, reset) cols += (uint32_t)sizeof(double);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
    out[0] = (uint32_t)sizeof(scn_vehicle);
    out[1] = (uint32_t)sizeof(scn_group_rt);
    out[2] = (uint32_t)sizeof(scn_reconfig);
    out[3] = cols;
    out[4] = (uint32_t)sizeof(shoal_scn_msg);
    out[5] = (uint32_t)sizeof(ck_header);
}

static int wr(FILE *f, const void *p, size_t n) { return n == 0 || fwrite(p, 1, n, f) == n; }
static int rd(FILE *f, void *p, size_t n) { return n == 0 || fread(p, 1, n, f) == n; }

shoal_status shoal_scn_checkpoint_write(shoal_scn_sim *s, shoal_error *err) {
    const shoal_scn_def *d = s->def;
    char path[SHOAL_SCN_PATH_MAX + 32], tmp[SHOAL_SCN_PATH_MAX + 40];
    snprintf(path, sizeof path, "%s/checkpoint.bin", s->out_dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if (s->state_log) fflush(s->state_log);
    if (s->events_log) fflush(s->events_log);
    ck_header h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, magic, sizeof magic);
    layout_sizes(h.sizes);
    h.source_hash = d->source_hash;
    h.duration_s = s->duration_s;
    h.max_vehicles = s->max_vehicles;
    h.n = s->n;
    h.step = s->step;
    h.tick = s->tick;
    h.next_log_step = s->next_log_step;
    h.next_event = s->next_event;
    h.nevents_logged = s->nevents_logged;
    h.fleet_step = s->fleet->step;
    h.wall_s = s->wall_s;
    h.state_log_bytes = s->state_log ? ftell(s->state_log) : -1;
    h.events_log_bytes = s->events_log ? ftell(s->events_log) : -1;
    h.path_len = (uint32_t)strlen(d->source);
    FILE *f = fopen(tmp, "wb");
    if (!f) return shoal_error_set(err, SHOAL_ERR_IO, tmp, 0, 0, "cannot write: %s", strerror(errno));
    int ok = wr(f, &h, sizeof h) && wr(f, d->source, h.path_len);
    const struct shoal_fleet *fl = s->fleet;
#define SHOAL_X(name, type, width, unit, frame, reset, c)                                      \
    for (size_t k_ = 0; k_ < (size_t)(width) && ok; k_++)                                     \
        ok = wr(f, fl->st.name + k_ * fl->cap, sizeof(type) * s->n);
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) ok = ok && wr(f, fl->bl.name, sizeof(type) * s->n);
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, c, reset) ok = ok && wr(f, fl->en.name, sizeof(double) * s->n);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
    ok = ok && wr(f, s->veh, s->n * sizeof *s->veh) &&
         wr(f, s->grt, d->ngroups * sizeof *s->grt) && wr(f, s->rec, d->nevents * sizeof *s->rec);
    for (size_t g = 0; g < d->ngroups && ok; g++)
        if (s->grid[g]) ok = wr(f, s->grid[g], (size_t)s->grt[g].gnx * s->grt[g].gny);
    shoal_status st = SHOAL_OK;
    if (ok) st = shoal_scn_comms_save(s->comms, f, err);
    /* Routes DDS commands gave (dds_out.c): their count, then each lane and route. */
    uint64_t nroutes = 0;
    for (size_t i = 0; i < s->n && s->cmd_route; i++)
        nroutes += s->cmd_route[i] && s->veh[i].commanded == SCN_CMD_ROUTE;
    ok = ok && !st && wr(f, &nroutes, sizeof nroutes);
    for (size_t i = 0; i < s->n && s->cmd_route && ok; i++) {
        if (!s->cmd_route[i] || s->veh[i].commanded != SCN_CMD_ROUTE) continue;
        const uint64_t lane = i;
        ok = wr(f, &lane, sizeof lane) && wr(f, s->cmd_route[i], sizeof *s->cmd_route[i]);
    }
    ok = ok && !st && wr(f, magic, sizeof magic);
    if (fclose(f) != 0) ok = 0;
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        return st ? st : shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write the checkpoint");
    }
    shoal_scn_event_log(s, (size_t)-1, "checkpoint", "state at %.2f s in %s",
                        (double)s->step * d->dt_s, path);
    return SHOAL_OK;
}

static shoal_status read_header(const char *dir, FILE **fo, ck_header *h, char *scenario, size_t n,
                                shoal_error *err) {
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/checkpoint.bin", dir);
    FILE *f = fopen(path, "rb");
    if (!f)
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0,
                               "cannot read: %s (was the run started with --checkpoint-every?)",
                               strerror(errno));
    uint32_t sizes[6];
    layout_sizes(sizes);
    if (!rd(f, h, sizeof *h) || memcmp(h->magic, magic, sizeof magic) != 0) {
        fclose(f);
        return shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0, "not a shoal checkpoint");
    }
    if (memcmp(h->sizes, sizes, sizeof sizes) != 0) {
        fclose(f);
        return shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                               "written by a different build of shoal (layout differs): resume "
                               "with the binary that wrote it");
    }
    if (h->path_len == 0 || h->path_len >= n || !rd(f, scenario, h->path_len)) {
        fclose(f);
        return shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0, "truncated checkpoint");
    }
    scenario[h->path_len] = 0;
    *fo = f;
    return SHOAL_OK;
}

shoal_status shoal_scn_checkpoint_peek(const char *dir, char *scenario, size_t n,
                                       uint64_t *source_hash, double *duration_s,
                                       uint64_t *max_vehicles, shoal_error *err) {
    FILE *f = NULL;
    ck_header h;
    shoal_status st = read_header(dir, &f, &h, scenario, n, err);
    if (st) return st;
    fclose(f);
    *source_hash = h.source_hash;
    *duration_s = h.duration_s;
    *max_vehicles = h.max_vehicles;
    return SHOAL_OK;
}

shoal_status shoal_scn_checkpoint_read(shoal_scn_sim *s, shoal_error *err) {
    const shoal_scn_def *d = s->def;
    char scenario[SHOAL_SCN_PATH_MAX];
    FILE *f = NULL;
    ck_header h;
    shoal_status st = read_header(s->out_dir, &f, &h, scenario, sizeof scenario, err);
    if (st) return st;
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/checkpoint.bin", s->out_dir);
    struct shoal_fleet *fl = s->fleet;
    scn_vehicle *veh = NULL;
    scn_group_rt *grt = NULL;
    scn_reconfig *rec = NULL;
    if (h.n != s->n) {
        st = shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                             "the checkpoint has %llu vehicles, the scenario %zu",
                             (unsigned long long)h.n, s->n);
        goto out;
    }
    /* The fleet's columns go straight in; the reconfigurations are replayed before them. */
    int ok = 1;
    double *saved = NULL;
    size_t bytes = 0;
#define SHOAL_X(name, type, width, unit, frame, reset, c) bytes += sizeof(type) * (width) * s->n;
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what) bytes += sizeof(type) * s->n;
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, c, reset) bytes += sizeof(double) * s->n;
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
    saved = malloc(bytes ? bytes : 1);
    veh = malloc(s->n * sizeof *veh);
    grt = malloc((d->ngroups ? d->ngroups : 1) * sizeof *grt);
    rec = malloc((d->nevents ? d->nevents : 1) * sizeof *rec);
    if (!saved || !veh || !grt || !rec) {
        free(saved);
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto out;
    }
    ok = rd(f, saved, bytes) && rd(f, veh, s->n * sizeof *veh) &&
         rd(f, grt, d->ngroups * sizeof *grt) && rd(f, rec, d->nevents * sizeof *rec);
    for (size_t g = 0; g < d->ngroups && ok; g++)
        if (s->grid[g]) {
            if (grt[g].gnx != s->grt[g].gnx || grt[g].gny != s->grt[g].gny)
                ok = 0;
            else
                ok = rd(f, s->grid[g], (size_t)grt[g].gnx * grt[g].gny);
        }
    if (ok && (st = shoal_scn_comms_restore(s->comms, f, err))) {
        free(saved);
        goto out;
    }
    uint64_t nroutes = 0;
    ok = ok && rd(f, &nroutes, sizeof nroutes) && nroutes <= s->n;
    if (ok && nroutes && !s->cmd_route && !(s->cmd_route = calloc(s->n, sizeof *s->cmd_route)))
        ok = 0;
    for (uint64_t r = 0; r < nroutes && ok; r++) {
        uint64_t lane = 0;
        ok = rd(f, &lane, sizeof lane) && lane < s->n && !s->cmd_route[lane] &&
             (s->cmd_route[lane] = malloc(sizeof *s->cmd_route[lane])) != NULL &&
             rd(f, s->cmd_route[lane], sizeof *s->cmd_route[lane]) &&
             s->cmd_route[lane]->n >= 1 && s->cmd_route[lane]->n <= SHOAL_CTRL_MAX_WAYPOINTS;
    }
    char end[8];
    if (!ok || !rd(f, end, sizeof end) || memcmp(end, magic, sizeof magic) != 0) {
        free(saved);
        st = shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0, "truncated checkpoint");
        goto out;
    }
    for (size_t e = 0; e < h.next_event && e < d->nevents; e++) {
        if (!rec[e].applied) continue;
        if ((st = shoal_scn_apply_event(s, e, rec[e].t_s, 0, err))) {
            free(saved);
            goto out;
        }
    }
    const char *p = (const char *)saved;
#define SHOAL_X(name, type, width, unit, frame, reset, c)                                      \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++) {                                         \
        memcpy(fl->st.name + k_ * fl->cap, p, sizeof(type) * s->n);                           \
        p += sizeof(type) * s->n;                                                             \
    }
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, type, what)                                                              \
    memcpy(fl->bl.name, p, sizeof(type) * s->n);                                              \
    p += sizeof(type) * s->n;
    SHOAL_FLEET_BLOB_TABLE(SHOAL_X)
#undef SHOAL_X
#define SHOAL_X(name, unit, what, c, reset)                                                           \
    memcpy(fl->en.name, p, sizeof(double) * s->n);                                            \
    p += sizeof(double) * s->n;
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
    free(saved);
    fl->step = h.fleet_step;
    memcpy(s->veh, veh, s->n * sizeof *veh);
    memcpy(s->grt, grt, d->ngroups * sizeof *grt);
    memcpy(s->rec, rec, d->nevents * sizeof *rec);
    s->step = h.step;
    s->tick = h.tick;
    s->next_log_step = h.next_log_step;
    s->next_event = (size_t)h.next_event;
    s->nevents_logged = h.nevents_logged;
    s->wall_s = h.wall_s;
    s->state_log_bytes = (long)h.state_log_bytes;
    s->events_log_bytes = (long)h.events_log_bytes;
    s->resumed_at_s = (double)h.step * d->dt_s;
out:
    free(veh);
    free(grt);
    free(rec);
    fclose(f);
    return st;
}
