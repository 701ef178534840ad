/* checkpoint.c — a run's whole state in DIR/checkpoint.bin, and its restoration, so that
 * `shoal run --resume DIR` continues to the same final state (the same state hash) as a run
 * that never stopped.
 *
 * What is saved: the scenario file's path and hash (a resumed run must read the same file),
 * the overrides it ran with, the step counters, the fleet's snapshot (shoal_fleet_snapshot: its
 * step counter, every column of its state, energy, navigation and lane tables, the controller
 * and guidance states, the world hooks, and its configuration set: each configuration's vehicle
 * definition, model and controller design), the run's plain-data arrays (vehicles, groups,
 * reconfigurations, coverage grids; the follow groups' vehicles' follower states), the acoustic channel (schedule, messages in flight,
 * counters; its loss draws are a function of the seed), the routes DDS commands gave, and the
 * byte lengths of the two logs. What is rebuilt: the fleet, world, plan and subscriptions from
 * the scenario; then shoal_fleet_restore puts the snapshot back, configurations included, so
 * the reconfigurations that had happened are not replayed (no vehicle is re-assembled, no
 * controller re-designed). The bytes are this build's in-memory layout: a checkpoint is resumed
 * by the same shoal binary (the layout sizes are checked).
 *
 * The world hooks (altitude, body-frame current) are in the snapshot: the resumed run queries
 * the world again, but only for the lanes the fleet still steps; a parked or frozen lane keeps
 * the answer of its last query, which only the checkpoint still has.
 *
 * Integrity (format 4): the file is built in memory and ends with the XXH64 of every byte before
 * it (libxxhash, Debian's libxxhash-dev); a file whose checksum does not match is refused before
 * any of it is used. A file that matches is still read with every count and index checked against
 * the scenario's plan and the buffer's length (a hand-made file must not crash or hang the run):
 * the plan's own fields (groups, routes, grids) must equal the rebuilt plan's, states and results
 * must be known values, lanes must exist, the step must lie in the run; the fleet's snapshot is
 * checked by shoal_fleet_restore, which changes nothing unless all of it holds. A check that
 * fails after the restore puts the fleet's state before it back. Formats 1 (no checksum), 2
 * (the fleet's columns written here, its reconfigurations replayed) and 3 (a follower's state in
 * every vehicle's record, where format 4 holds it only for the follow groups' vehicles, after
 * the records) are refused with the version found and the one expected.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <xxhash.h>

#include "scn_internal.h"

/* "SHOALCK" and the format digit. */
static const char magic[8] = {'S', 'H', 'O', 'A', 'L', 'C', 'K', '4'};
enum { CK_FORMAT = 4, CK_SUM_BYTES = 8 };

typedef struct ck_header {
    char magic[8];
    uint32_t sizes[7]; /* layout check */
    uint64_t source_hash;
    double duration_s;
    uint64_t max_vehicles;
    uint64_t n, step, tick, next_log_step, next_event, nevents_logged, fleet_step;
    double wall_s;
    int64_t state_log_bytes, events_log_bytes;
    uint32_t path_len;
} ck_header;

static void layout_sizes(uint32_t out[7]) {
    out[0] = (uint32_t)sizeof(scn_vehicle);
    out[1] = (uint32_t)sizeof(scn_group_rt);
    out[2] = (uint32_t)sizeof(scn_reconfig);
    out[3] = (uint32_t)sizeof(shoal_scn_msg);
    out[4] = (uint32_t)sizeof(ck_header);
    out[5] = (uint32_t)sizeof(shoal_ctrl_mission);
    out[6] = (uint32_t)sizeof(scn_follow);
}

/* ---------------------------------------------------------------- bytes in memory */

/* n items of size bytes fit in what is left (a count read from the file is checked with this
 * before anything is allocated for it). */
static int fits(const shoal_scn_bytes *b, uint64_t n, size_t size) {
    return size == 0 || n <= (uint64_t)((b->len - b->off) / size);
}

/* ---------------------------------------------------------------- write */

/* Write the n bytes at p to path through path.tmp, renamed over path once written, flushed to
 * the disk and closed: a failure at any point leaves the previous file as it was. */
static shoal_status write_replace(const char *path, const unsigned char *p, size_t n,
                                  shoal_error *err) {
    char tmp[SHOAL_SCN_PATH_MAX + 40];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return shoal_error_set(err, SHOAL_ERR_IO, tmp, 0, 0, "cannot write: %s", strerror(errno));
    const char *what = "write";
    int e = 0;
    if (fwrite(p, 1, n, f) != n)
        what = "write", e = errno ? errno : EIO;
    else if (fflush(f) != 0)
        what = "write", e = errno;
    else if (fsync(fileno(f)) != 0)
        what = "flush", e = errno;
    if (fclose(f) != 0 && !e) what = "close", e = errno;
    if (!e && rename(tmp, path) != 0) what = "replace", e = errno;
    if (e) {
        remove(tmp);
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0,
                               "cannot %s the checkpoint: %s (the previous checkpoint, if any, is "
                               "kept)",
                               what, strerror(e));
    }
    return SHOAL_OK;
}

shoal_status shoal_scn_checkpoint_write(shoal_scn_sim *s, shoal_error *err) {
    const shoal_scn_def *d = s->def;
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/checkpoint.bin", s->out_dir);
    /* The logs' lengths are those of rows that reached the file. */
    shoal_status st = shoal_scn_logs_flush(s, err);
    if (st) return st;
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
    h.fleet_step = shoal_fleet_steps(s->fleet);
    h.wall_s = s->wall_s;
    h.state_log_bytes = s->state_log ? ftell(s->state_log) : -1;
    h.events_log_bytes = s->events_log ? ftell(s->events_log) : -1;
    h.path_len = (uint32_t)strlen(d->source);
    if (h.state_log_bytes < 0 || h.events_log_bytes < 0)
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0,
                               "cannot checkpoint: the logs' lengths are unknown (%s)",
                               strerror(errno));
    shoal_scn_bytes b;
    memset(&b, 0, sizeof b);
    shoal_scn_bytes_put(&b, &h, sizeof h);
    shoal_scn_bytes_put(&b, d->source, h.path_len);
    /* The fleet's snapshot, its length first. */
    void *snap = NULL;
    size_t snap_len = 0;
    if ((st = shoal_fleet_snapshot(s->fleet, &snap, &snap_len, err))) {
        free(b.p);
        return st;
    }
    const uint64_t snap_len64 = snap_len;
    shoal_scn_bytes_put(&b, &snap_len64, sizeof snap_len64);
    shoal_scn_bytes_put(&b, snap, snap_len);
    free(snap);
    shoal_scn_bytes_put(&b, s->veh, s->n * sizeof *s->veh);
    shoal_scn_bytes_put(&b, s->follow, s->nfollow * sizeof *s->follow);
    shoal_scn_bytes_put(&b, s->grt, d->ngroups * sizeof *s->grt);
    shoal_scn_bytes_put(&b, s->rec, d->nevents * sizeof *s->rec);
    for (size_t g = 0; g < d->ngroups; g++)
        if (s->grid[g]) shoal_scn_bytes_put(&b, s->grid[g], (size_t)s->grt[g].gnx * s->grt[g].gny);
    shoal_scn_comms_save(s->comms, &b);
    /* Routes DDS commands gave (dds_out.c): their count, then each lane and route. */
    uint64_t nroutes = 0;
    for (size_t i = 0; i < s->n && s->cmd_route; i++)
        nroutes += s->cmd_route[i] && s->veh[i].commanded == SCN_CMD_ROUTE;
    shoal_scn_bytes_put(&b, &nroutes, sizeof nroutes);
    for (size_t i = 0; i < s->n && s->cmd_route; i++) {
        if (!s->cmd_route[i] || s->veh[i].commanded != SCN_CMD_ROUTE) continue;
        const uint64_t lane = i;
        shoal_scn_bytes_put(&b, &lane, sizeof lane);
        shoal_scn_bytes_put(&b, s->cmd_route[i], sizeof *s->cmd_route[i]);
    }
    shoal_scn_bytes_put(&b, magic, sizeof magic);
    if (!b.failed) {
        /* The checksum of everything before it, little-endian. */
        const uint64_t sum = XXH64(b.p, b.len, 0);
        unsigned char le[CK_SUM_BYTES];
        for (int k = 0; k < CK_SUM_BYTES; k++) le[k] = (unsigned char)(sum >> (8 * k));
        shoal_scn_bytes_put(&b, le, sizeof le);
    }
    if (b.failed) {
        free(b.p);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, path, 0, 0,
                               "out of memory building the checkpoint");
    }
    st = write_replace(path, b.p, b.len, err);
    free(b.p);
    return st;
}

/* ---------------------------------------------------------------- read */

/* The whole of DIR/checkpoint.bin in b, its format and checksum verified, its header in h and
 * the scenario path in scenario (n bytes). b->off is past the path. */
static shoal_status load_file(const char *dir, shoal_scn_bytes *b, ck_header *h, char *scenario,
                              size_t n, shoal_error *err) {
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/checkpoint.bin", dir);
    memset(b, 0, sizeof *b);
    FILE *f = fopen(path, "rb");
    if (!f)
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0,
                               "cannot read: %s (was the run started with "
                               "opts.checkpoint_every_s?)",
                               strerror(errno));
    struct stat sb;
    if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        fclose(f);
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "not a regular file");
    }
    const size_t len = (size_t)sb.st_size;
    if ((off_t)len != sb.st_size || len < sizeof *h + CK_SUM_BYTES) {
        fclose(f);
        return shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0,
                               "%lld bytes: too short for a shoal checkpoint (a header is %zu)",
                               (long long)sb.st_size, sizeof *h + CK_SUM_BYTES);
    }
    b->p = malloc(len);
    if (!b->p) {
        fclose(f);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, path, 0, 0, "out of memory (%zu bytes)", len);
    }
    b->len = b->cap = len;
    const int got = fread(b->p, 1, len, f) == len;
    fclose(f);
    shoal_status st = SHOAL_OK;
    if (!got) {
        st = shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot read: %s", strerror(errno));
        goto fail;
    }
    if (memcmp(b->p, magic, 7) != 0) {
        st = shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0, "not a shoal checkpoint");
        goto fail;
    }
    if (b->p[7] != '0' + CK_FORMAT) {
        st = b->p[7] == '1' || b->p[7] == '2' || b->p[7] == '3'
                 ? shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                                   "checkpoint format %c found, format %d expected: written by an "
                                   "older shoal (%s); run the scenario again to checkpoint it",
                                   b->p[7], CK_FORMAT,
                                   b->p[7] == '1'   ? "without a checksum"
                                   : b->p[7] == '2' ? "without the fleet's configurations"
                                                    : "with a follower's state in every vehicle")
                 : shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                                   "checkpoint format '%c' found, format %d expected (unknown "
                                   "format)",
                                   b->p[7], CK_FORMAT);
        goto fail;
    }
    uint64_t stored = 0;
    for (int k = 0; k < CK_SUM_BYTES; k++)
        stored |= (uint64_t)b->p[len - CK_SUM_BYTES + (size_t)k] << (8 * k);
    const uint64_t sum = XXH64(b->p, len - CK_SUM_BYTES, 0);
    if (sum != stored) {
        st = shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0,
                             "corrupt checkpoint: checksum %016llx, the file says %016llx (the "
                             "file was damaged or cut short)",
                             (unsigned long long)sum, (unsigned long long)stored);
        goto fail;
    }
    b->len = len - CK_SUM_BYTES; /* the reads below stop before the checksum */
    shoal_scn_bytes_get(b, h, sizeof *h);
    uint32_t sizes[7];
    layout_sizes(sizes);
    if (memcmp(h->sizes, sizes, sizeof sizes) != 0) {
        st = shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                             "written by a different build of shoal (layout differs): resume "
                             "with the binary that wrote it");
        goto fail;
    }
    if (h->path_len == 0 || h->path_len >= n || !shoal_scn_bytes_get(b, scenario, h->path_len) ||
        memchr(scenario, 0, h->path_len)) {
        st = shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0,
                             "corrupt checkpoint: scenario path of %u bytes (1 to %zu)",
                             h->path_len, n - 1);
        goto fail;
    }
    scenario[h->path_len] = 0;
    if (!(isfinite(h->duration_s) && h->duration_s > 0) ||
        !(isfinite(h->wall_s) && h->wall_s >= 0)) {
        st = shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0,
                             "corrupt checkpoint: duration %g s, wall time %g s", h->duration_s,
                             h->wall_s);
        goto fail;
    }
    return SHOAL_OK;
fail:
    free(b->p);
    memset(b, 0, sizeof *b);
    return st;
}

shoal_status shoal_scn_checkpoint_peek(const char *dir, char *scenario, size_t n,
                                       uint64_t *source_hash, double *duration_s,
                                       uint64_t *max_vehicles, shoal_error *err) {
    shoal_scn_bytes b;
    ck_header h;
    shoal_status st = load_file(dir, &b, &h, scenario, n, err);
    if (st) return st;
    free(b.p);
    *source_hash = h.source_hash;
    *duration_s = h.duration_s;
    *max_vehicles = h.max_vehicles;
    return SHOAL_OK;
}

#define BAD(...)                                                  \
    do {                                                          \
        st = shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0,    \
                             "corrupt checkpoint: " __VA_ARGS__); \
        goto out;                                                 \
    } while (0)

/* A vehicle record read from the file against the one the plan built (fresh): the plan's fields
 * equal, every index and enumeration in range. NULL if it holds, else what is wrong. */
static const char *vehicle_bad(const scn_vehicle *V, const scn_vehicle *fresh, size_t n,
                               size_t nevents, const shoal_ctrl_mission *route,
                               const scn_follow *follow) {
    if (V->group != fresh->group || V->k != fresh->k) return "group or index in the group";
    if (V->follow != fresh->follow) return "follower state";
    if (V->wp_first != fresh->wp_first || V->wp_count != fresh->wp_count) return "route";
    if (memcmp(&V->z_hold_m, &fresh->z_hold_m, sizeof V->z_hold_m) ||
        memcmp(&V->depth_m, &fresh->depth_m, sizeof V->depth_m) ||
        memcmp(V->start_m, fresh->start_m, sizeof V->start_m))
        return "start or mission depth";
    if (V->state > SCN_FROZEN || V->result > SCN_RES_LAST) return "state or result";
    if (V->collided > 1 || V->lost > 1 || V->have_leader > 1 || V->found > 1 || V->reported > 1 ||
        V->surfaced > 1 || V->started > 1 || V->has_last > 1 || V->cmd_altitude > 1)
        return "a flag";
    if (V->frozen_reason > SHOAL_FLEET_REASON_BATTERY) return "frozen reason";
    if (V->reported && V->reported_by >= n) return "reporting vehicle";
    if (V->have_leader && (!V->follow || follow[V->follow - 1].leader_msg.sender >= n))
        return "leader message";
    if (V->guid.leg > V->wp_count || V->guid.status < SHOAL_MISSION_ACTIVE ||
        V->guid.status > SHOAL_MISSION_DIVERGED)
        return "guidance leg or status";
    if (V->nreconfig > nevents) return "reconfiguration count";
    if (V->commanded > SCN_CMD_ABORT) return "command";
    if (V->commanded == SCN_CMD_ROUTE &&
        (!route || V->cmd_guid.leg > route->n || V->cmd_guid.status < SHOAL_MISSION_ACTIVE ||
         V->cmd_guid.status > SHOAL_MISSION_DIVERGED))
        return "commanded route";
    return NULL;
}

/* A stage's refusal: the same message as BAD, returned. */
#define BAD_RET(...) \
    return shoal_error_set(err, SHOAL_ERR_PARSE, path, 0, 0, "corrupt checkpoint: " __VA_ARGS__)

/* The header against the scenario: vehicles, step counters, the reconfiguration due, the log. */
static shoal_status check_header(const shoal_scn_sim *s, const ck_header *hp, const char *path,
                                 shoal_error *err) {
    const shoal_scn_def *d = s->def;
    const ck_header h = *hp;
    shoal_status st;
    if (h.n != s->n) {
        st = shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                             "the checkpoint has %llu vehicles, the scenario %zu",
                             (unsigned long long)h.n, s->n);
        return st;
    }
    /* The step counters: a checkpoint is taken at the top of a tick inside the run. */
    const double dt = d->dt_s;
    const uint64_t ts = d->tick_steps ? d->tick_steps : 1;
    if (!(h.duration_s / dt < 9.0e15))
        BAD_RET("duration %g s is beyond the step counter", h.duration_s);
    const uint64_t end_step = (uint64_t)floor(h.duration_s / dt + 0.5);
    if (h.step > end_step + ts || h.step % ts != 0 || h.tick != h.step / ts ||
        h.fleet_step != h.step)
        BAD_RET("step %llu, tick %llu, fleet step %llu (the run has %llu steps of %llu per tick)",
                (unsigned long long)h.step, (unsigned long long)h.tick,
                (unsigned long long)h.fleet_step, (unsigned long long)end_step,
                (unsigned long long)ts);
    {
        /* The reconfigurations due by the last tick before the checkpoint are the ones taken
         * (events_tick's rule, at that tick's time). */
        size_t due = 0;
        const double t_prev = (double)(h.step - ts) * dt;
        while (h.step >= ts && due < d->nevents && d->events[due].time_s <= t_prev + 1e-9) due++;
        if (h.next_event != due)
            BAD_RET("next reconfiguration %llu of %zu, the schedule says %zu at %g s",
                    (unsigned long long)h.next_event, d->nevents, due, (double)h.step * dt);
    }
    if (s->log_every_steps ? (h.next_log_step % s->log_every_steps != 0 ||
                              h.next_log_step > h.step + s->log_every_steps)
                           : h.next_log_step != 0)
        BAD_RET("next log step %llu at step %llu", (unsigned long long)h.next_log_step,
                (unsigned long long)h.step);
    if (h.state_log_bytes < 0 || h.events_log_bytes < 0 || h.state_log_bytes > LONG_MAX ||
        h.events_log_bytes > LONG_MAX)
        BAD_RET("log lengths %lld, %lld bytes", (long long)h.state_log_bytes,
                (long long)h.events_log_bytes);
    return SHOAL_OK;
}

/* The groups' records against the scenario's, and their coverage grids (left in b). */
static shoal_status read_groups(const shoal_scn_sim *s, shoal_scn_bytes *b, const scn_group_rt *grt,
                                uint8_t **grid, const char *path, shoal_error *err) {
    const shoal_scn_def *d = s->def;
    for (size_t g = 0; g < d->ngroups; g++) {
        const scn_group_rt *R = &grt[g], *F = &s->grt[g];
        if (memcmp(&R->cell_m, &F->cell_m, sizeof R->cell_m) ||
            memcmp(&R->gx0, &F->gx0, sizeof R->gx0) || memcmp(&R->gy0, &F->gy0, sizeof R->gy0) ||
            R->gnx != F->gnx || R->gny != F->gny || R->cells_inside != F->cells_inside ||
            R->nlanes != F->nlanes)
            BAD_RET("group %zu: its coverage grid or lanes differ from the scenario's", g);
        if (R->measured > 1 || R->found > 1 || (R->found && R->found_by >= s->n))
            BAD_RET("group %zu: found by vehicle %u of %zu", g, R->found_by, s->n);
        if (!s->grid[g]) continue;
        const size_t nc = (size_t)F->gnx * F->gny;
        if (!fits(b, nc, 1)) BAD_RET("cut short in the coverage grid of group %zu", g);
        grid[g] = b->p + b->off;
        b->off += nc;
        for (size_t c = 0; c < nc; c++)
            if (grid[g][c] > (SCN_COVER_TRUE | SCN_COVER_EST))
                BAD_RET("group %zu: coverage cell %zu is %u", g, c, grid[g][c]);
    }
    return SHOAL_OK;
}

/* The commanded routes, one per lane at most, each a lane's whose command is a route. */
static shoal_status read_routes(const shoal_scn_sim *s, shoal_scn_bytes *b, const scn_vehicle *veh,
                                shoal_ctrl_mission **route, uint64_t *nroutes_out, const char *path,
                                shoal_error *err) {
    shoal_status st;
    uint64_t nroutes = 0;
    if (!shoal_scn_bytes_get(b, &nroutes, sizeof nroutes)) BAD_RET("cut short before the routes");
    if (nroutes > s->n || !fits(b, nroutes, sizeof(uint64_t) + sizeof(shoal_ctrl_mission)))
        BAD_RET("%llu commanded routes for %zu vehicles", (unsigned long long)nroutes, s->n);
    for (uint64_t r = 0; r < nroutes; r++) {
        uint64_t lane = 0;
        shoal_scn_bytes_get(b, &lane, sizeof lane);
        if (lane >= s->n || route[lane] || veh[lane].commanded != SCN_CMD_ROUTE)
            BAD_RET("commanded route %llu: lane %llu", (unsigned long long)r,
                    (unsigned long long)lane);
        if (!(route[lane] = malloc(sizeof *route[lane]))) {
            st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
            return st;
        }
        shoal_scn_bytes_get(b, route[lane], sizeof *route[lane]);
        if (route[lane]->n < 1 || route[lane]->n > SHOAL_CTRL_MAX_WAYPOINTS)
            BAD_RET("commanded route of vehicle %llu: %zu waypoints (1 to %d)",
                    (unsigned long long)lane, route[lane]->n, SHOAL_CTRL_MAX_WAYPOINTS);
    }
    *nroutes_out = nroutes;
    return SHOAL_OK;
}

/* Everything checked: the run's own state goes in (the routes taken from route). */
static shoal_status install(shoal_scn_sim *s, const ck_header *h, const scn_vehicle *veh,
                            const scn_follow *fol, const scn_group_rt *grt, const scn_reconfig *rec,
                            uint8_t *const *grid, shoal_ctrl_mission **route, uint64_t nroutes,
                            shoal_error *err) {
    const shoal_scn_def *d = s->def;
    shoal_status st;
    memcpy(s->veh, veh, s->n * sizeof *veh);
    memcpy(s->follow, fol, s->nfollow * sizeof *fol);
    memcpy(s->grt, grt, d->ngroups * sizeof *grt);
    memcpy(s->rec, rec, d->nevents * sizeof *rec);
    for (size_t g = 0; g < d->ngroups; g++)
        if (s->grid[g]) memcpy(s->grid[g], grid[g], (size_t)s->grt[g].gnx * s->grt[g].gny);
    if (nroutes) {
        if (!s->cmd_route && !(s->cmd_route = calloc(s->n, sizeof *s->cmd_route))) {
            st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
            return st;
        }
        for (size_t i = 0; i < s->n; i++) {
            free(s->cmd_route[i]);
            s->cmd_route[i] = route[i];
            route[i] = NULL;
        }
    }
    s->step = h->step;
    s->tick = h->tick;
    s->next_log_step = h->next_log_step;
    s->next_event = (size_t)h->next_event;
    s->nevents_logged = h->nevents_logged;
    s->wall_s = h->wall_s;
    s->state_log_bytes = (long)h->state_log_bytes;
    s->events_log_bytes = (long)h->events_log_bytes;
    s->resumed_at_s = (double)h->step * d->dt_s;
    return SHOAL_OK;
}

shoal_status shoal_scn_checkpoint_read(shoal_scn_sim *s, shoal_error *err) {
    const shoal_scn_def *d = s->def;
    char scenario[SHOAL_SCN_PATH_MAX];
    shoal_scn_bytes b;
    ck_header h;
    shoal_status st = load_file(s->out_dir, &b, &h, scenario, sizeof scenario, err);
    if (st) return st;
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/checkpoint.bin", s->out_dir);
    shoal_fleet *fl = s->fleet;
    scn_vehicle *veh = NULL;
    scn_follow *fol = NULL;
    scn_group_rt *grt = NULL;
    scn_reconfig *rec = NULL;
    shoal_ctrl_mission **route = NULL;
    const unsigned char *snap = NULL; /* the fleet's snapshot, in b */
    uint64_t snap_len = 0;
    void *before = NULL; /* the fleet's own state, put back if a late check fails */
    size_t before_len = 0;
    int restored = 0;
    uint8_t **grid = NULL;
    if ((st = check_header(s, &h, path, err))) goto out;
    const double dt = d->dt_s;

    /* The fleet's snapshot: checked and put in by shoal_fleet_restore, after everything else. */
    if (!shoal_scn_bytes_get(&b, &snap_len, sizeof snap_len) || !fits(&b, snap_len, 1))
        BAD("cut short in the fleet's snapshot");
    snap = b.p + b.off;
    b.off += (size_t)snap_len;
    veh = malloc((s->n ? s->n : 1) * sizeof *veh);
    fol = malloc((s->nfollow ? s->nfollow : 1) * sizeof *fol);
    grt = malloc((d->ngroups ? d->ngroups : 1) * sizeof *grt);
    rec = malloc((d->nevents ? d->nevents : 1) * sizeof *rec);
    grid = calloc(d->ngroups ? d->ngroups : 1, sizeof *grid);
    route = calloc(s->n ? s->n : 1, sizeof *route);
    if (!veh || !fol || !grt || !rec || !grid || !route) {
        st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto out;
    }
    if (!fits(&b, s->n, sizeof *veh)) BAD("cut short in the vehicles");
    shoal_scn_bytes_get(&b, veh, s->n * sizeof *veh);
    if (!fits(&b, s->nfollow, sizeof *fol)) BAD("cut short in the followers' states");
    shoal_scn_bytes_get(&b, fol, s->nfollow * sizeof *fol);
    if (!fits(&b, d->ngroups, sizeof *grt)) BAD("cut short in the groups");
    shoal_scn_bytes_get(&b, grt, d->ngroups * sizeof *grt);
    if (!fits(&b, d->nevents, sizeof *rec)) BAD("cut short in the reconfigurations");
    shoal_scn_bytes_get(&b, rec, d->nevents * sizeof *rec);
    if ((st = read_groups(s, &b, grt, grid, path, err))) goto out;
    for (size_t e = 0; e < d->nevents; e++)
        if (rec[e].applied > 1 || rec[e].failed > 1 ||
            (e >= h.next_event && (rec[e].applied || rec[e].failed)))
            BAD("reconfiguration %zu: applied %u, failed %u (next is %llu)", e, rec[e].applied,
                rec[e].failed, (unsigned long long)h.next_event);
    if ((st = shoal_scn_comms_restore(s->comms, &b, (double)h.step * dt, err))) {
        char buf[600];
        shoal_error_format(err, buf, sizeof buf);
        BAD("%s", buf);
    }
    uint64_t nroutes = 0;
    if ((st = read_routes(s, &b, veh, route, &nroutes, path, err))) goto out;
    for (size_t i = 0; i < s->n; i++) {
        const char *what = vehicle_bad(&veh[i], &s->veh[i], s->n, d->nevents, route[i], fol);
        if (what) BAD("vehicle %zu: %s", i, what);
    }
    char end[8];
    if (!shoal_scn_bytes_get(&b, end, sizeof end) || memcmp(end, magic, sizeof magic) != 0 ||
        b.off != b.len)
        BAD("the end mark is not where the contents end");

    /* The fleet: its snapshot checked whole and put in (its configurations with it: nothing is
     * replayed), its own state kept to be put back should a check below fail. */
    if ((st = shoal_fleet_snapshot(fl, &before, &before_len, err))) goto out;
    if ((st = shoal_fleet_restore(fl, snap, (size_t)snap_len, err))) {
        char buf[600];
        shoal_error_format(err, buf, sizeof buf);
        BAD("%s", buf);
    }
    restored = 1;
    if (shoal_fleet_steps(fl) != h.fleet_step)
        BAD("the fleet's step %llu, the header's %llu", (unsigned long long)shoal_fleet_steps(fl),
            (unsigned long long)h.fleet_step);
    {
        shoal_fleet_view v;
        shoal_fleet_get_view(fl, &v);
        for (size_t i = 0; i < s->n; i++)
            if (veh[i].state != SCN_ACTIVE && v.status[i] != SHOAL_FLEET_FROZEN)
                BAD("vehicle %zu: parked or frozen, but its lane is stepped", i);
    }

    if ((st = install(s, &h, veh, fol, grt, rec, grid, route, nroutes, err))) goto out;
    restored = 0; /* kept */
out:
    if (restored) {
        /* a check after the restore failed: the fleet as it was (its own snapshot: it fits) */
        shoal_error keep;
        (void)shoal_fleet_restore(fl, before, before_len, &keep);
    }
    free(before);
    if (route)
        for (size_t i = 0; i < s->n; i++) free(route[i]);
    free(route);
    free(grid);
    free(veh);
    free(fol);
    free(grt);
    free(rec);
    free(b.p);
    return st;
}
