/* runlog.c — the run's records, at the bottom of scenarios/: the result names, events.csv
 * (shoal_scn_event_log, which every stage calls), state.csv (its header and one tick's rows),
 * the state hash, and the output folder and its logs (made, checked and cut back on resume).
 * It calls nothing above it in this folder.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <xxhash.h>

#include "../fleet/shoal_csv.h"
#include "scn_internal.h"

static const char *const result_names[] = {"running",     "complete",     "timeout",   "arrived",
                                           "late",        "found_target", "reported",  "not_found",
                                           "lost_leader", "collision",    "contained", "idle",
                                           "aborted",     "reserve",      "battery"};

const char *shoal_scn_result_name(int r) {
    return (r >= 0 && r <= SCN_RES_LAST) ? result_names[r] : "?";
}

/* ---------------------------------------------------------------- events log */

/* The first write to a log that fails is kept (errno, which log); nothing more is written to
 * that log, and the run stops at the end of the tick with the file named. */
void shoal_scn_log_failed(shoal_scn_sim *s, const char *name) {
    if (s->log_errno) return;
    s->log_errno = errno ? errno : EIO;
    s->log_failed = name;
}

shoal_status shoal_scn_logs_flush(shoal_scn_sim *s, shoal_error *err) {
    if (!s->log_errno && s->state_log && fflush(s->state_log) != 0)
        shoal_scn_log_failed(s, "state.csv");
    if (!s->log_errno && s->events_log && fflush(s->events_log) != 0)
        shoal_scn_log_failed(s, "events.csv");
    if (!s->log_errno) return SHOAL_OK;
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/%s", s->out_dir, s->log_failed);
    return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s (run stopped)",
                           strerror(s->log_errno));
}

void shoal_scn_event_log(shoal_scn_sim *s, size_t lane, const char *kind, const char *fmt, ...) {
    if (!s->events_log) return;
    /* A shard's replica of another shard's vehicle (a searcher told of the target ends there as
     * in its owner): its owner logs it, so the shards' logs together hold each row once. */
    if (lane < s->n && !shoal_scn_shard_owns(s, lane)) return;
    char name[SHOAL_SCN_NAME_MAX + 16], detail[600];
    if (lane < s->n)
        shoal_scn_vehicle_name(s->def, lane, name, sizeof name);
    else
        snprintf(name, sizeof name, "-");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(detail, sizeof detail, fmt, ap);
    va_end(ap);
    for (char *p = detail; *p; p++)
        if (*p == '"') *p = '\'';
    if (!s->log_errno) {
        errno = 0;
        if (fprintf(s->events_log, "%.2f,%ld,%s,%s,\"%s\"\n", (double)s->step * s->def->dt_s,
                    lane < s->n ? (long)lane : -1L, name, kind, detail) < 0 ||
            fflush(s->events_log) != 0)
            shoal_scn_log_failed(s, "events.csv");
    }
    s->nevents_logged++;
    if (s->event_out) s->event_out(s, lane, kind, detail);
}

void shoal_scn_log_tick(shoal_scn_sim *s, double t) {
    if (!s->state_log || !s->log_every_steps || s->step < s->next_log_step) return;
    if (s->log_errno) return;
    s->next_log_step += s->log_every_steps;
    shoal_fleet_view v;
    shoal_fleet_get_view(s->fleet, &v);
    /* Lanes 0, stride, 2·stride, … of those this process runs (a replica: its shard logs it). */
    const size_t stride = s->log_stride;
    for (size_t i = (s->lane_first + stride - 1) / stride * stride; i < s->lane_end; i += stride) {
        double e[3];
        const double q[4] = {v.quat[0][i], v.quat[1][i], v.quat[2][i], v.quat[3][i]};
        shoal_quat_to_euler(q, e);
        const scn_vehicle *V = &s->veh[i];
        errno = 0;
        if (fprintf(s->state_log,
                    "%.2f,%zu,%.3f,%.3f,%.3f,%.2f,%.2f,%.2f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.2f,%."
                    "2f,"
                    "%.1f,%.3f,%.3f,%.3f,%.2f,%.3f,%d,%d",
                    t, i, v.pos[0][i], v.pos[1][i], v.pos[2][i], e[0] / SHOAL_DEG_TO_RAD,
                    e[1] / SHOAL_DEG_TO_RAD, e[2] / SHOAL_DEG_TO_RAD, v.nu[0][i], v.nu[1][i],
                    v.nu[2][i], v.nu[3][i] / SHOAL_DEG_TO_RAD, v.nu[4][i] / SHOAL_DEG_TO_RAD,
                    v.nu[5][i] / SHOAL_DEG_TO_RAD, v.fin[0][i] / SHOAL_DEG_TO_RAD,
                    v.fin[1][i] / SHOAL_DEG_TO_RAD, v.prop[i] * 60.0,
                    isfinite(s->alt[i]) ? s->alt[i] : -1.0, V->sp[0], V->sp[1],
                    V->sp[2] / SHOAL_DEG_TO_RAD, s->thrust[i], V->state, V->result) < 0) {
            shoal_scn_log_failed(s, "state.csv");
            return;
        }
        if (s->geo) { /* WGS-84 of the NED position, 1e-8° ≈ 1 mm */
            const double ned[3] = {v.pos[0][i], v.pos[1][i], v.pos[2][i]};
            double lat = NAN, lon = NAN;
            shoal_geo_to_wgs84(s->geo, ned, &lat, &lon, NULL, NULL);
            if (fprintf(s->state_log, ",%.8f,%.8f", lat, lon) < 0) {
                shoal_scn_log_failed(s, "state.csv");
                return;
            }
        }
        if (shoal_fleet_nav_on(s->fleet)) {
            shoal_fleet_nav nv;
            shoal_fleet_get_nav(s->fleet, i, &nv);
            if (fprintf(s->state_log, ",%.3f,%.3f,%.3f", nv.est_m[0], nv.est_m[1], nv.sigma_m) <
                0) {
                shoal_scn_log_failed(s, "state.csv");
                return;
            }
        }
        if (fputc('\n', s->state_log) == EOF) {
            shoal_scn_log_failed(s, "state.csv");
            return;
        }
    }
    errno = 0;
    if (fflush(s->state_log) != 0) shoal_scn_log_failed(s, "state.csv");
}

uint64_t shoal_scn_state_hash(const shoal_scn_sim *s) {
    uint64_t h = shoal_fleet_hash(s->fleet);
    h = XXH64(&h, sizeof h, 0);
    for (size_t i = 0; i < s->n; i++) {
        const scn_vehicle *V = &s->veh[i];
        struct {
            double alt, sp[3], thrust;
            uint8_t state, result;
        } r;
        memset(&r, 0, sizeof r); /* the padding too */
        r.alt = s->alt[i];
        memcpy(r.sp, V->sp, sizeof r.sp);
        r.thrust = s->thrust[i];
        r.state = V->state;
        r.result = V->result;
        h = XXH64(&r, sizeof r, h);
    }
    return h;
}

/* state.csv's columns, in shoal_scn_log_state's order: the names of fleet/shoal_csv.h, the
 * convention of every log. */
#define C(id) SHOAL_CSV_LIT(id)
#define SCN_STATE_COLUMNS                                                                                                       \
    C(T)                                                                                                                        \
    "," C(ID) "," C(X) "," C(Y) "," C(Z) "," C(PHI) "," C(THETA) "," C(PSI) "," C(U) "," C(V) "," C(W) "," C(P) "," C(Q) "," C( \
        R) "," C(DELTA_R) "," C(DELTA_S) "," C(N) "," C(ALTITUDE) "," C(SPEED_D) "," C(DEPTH_D) "," C(HEADING_D) "," C(THRUST) "," C(STATE) "," C(RESULT)
static const char state_header[] = SCN_STATE_COLUMNS "\n";
/* With a geographic origin: the position's WGS-84 latitude and longitude too. */
static const char state_header_geo[] = SCN_STATE_COLUMNS "," C(LAT) "," C(LON) "\n";
/* With navigation on (some group's navigation: is not truth): the estimated position and the
 * filter's 1-σ horizontal error sqrt(P_xx + P_yy), after everything else (a lane on the truth
 * logs its true position and 0). */
#define SCN_NAV_COLUMNS "," C(EST_X) "," C(EST_Y) "," C(NAV_SIGMA)
static const char state_header_nav[] = SCN_STATE_COLUMNS SCN_NAV_COLUMNS "\n";
static const char state_header_geo_nav[] = SCN_STATE_COLUMNS "," C(LAT) "," C(LON) SCN_NAV_COLUMNS
    "\n";
const char *shoal_scn_state_header(const shoal_scn_sim *s) {
    if (shoal_fleet_nav_on(s->fleet)) return s->geo ? state_header_geo_nav : state_header_nav;
    return s->geo ? state_header_geo : state_header;
}
const char shoal_scn_events_header[] = C(T) "," C(ID) "," C(VEHICLE) "," C(EVENT) "," C(
    DETAIL) "\n";
#undef C

shoal_status shoal_scn_make_dir(const char *dir, shoal_error *err) {
    char tmp[SHOAL_SCN_PATH_MAX];
    snprintf(tmp, sizeof tmp, "%s", dir);
    for (char *p = tmp + 1; *p; p++) {
        if (*p != '/') continue;
        *p = 0;
        if (mkdir(tmp, 0755) && errno != EEXIST)
            return shoal_error_set(err, SHOAL_ERR_IO, dir, 0, 0, "cannot make the folder: %s",
                                   strerror(errno));
        *p = '/';
    }
    if (mkdir(tmp, 0755) && errno != EEXIST)
        return shoal_error_set(err, SHOAL_ERR_IO, dir, 0, 0, "cannot make the folder: %s",
                               strerror(errno));
    return SHOAL_OK;
}

/* Resuming: the log the checkpoint saw is still there, at least keep bytes long, and its first
 * keep bytes end a row (nothing is changed here: both logs are checked before either is cut). */
shoal_status shoal_scn_check_log(const char *dir, const char *name, const char *header, long keep,
                                 shoal_error *err) {
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot read: %s", strerror(errno));
    struct stat sb;
    memset(&sb, 0, sizeof sb);
    int c = EOF;
    const int ok = fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode) &&
                   keep >= (long)strlen(header) && sb.st_size >= (off_t)keep &&
                   fseek(f, keep - 1, SEEK_SET) == 0 && (c = fgetc(f)) == '\n';
    fclose(f);
    if (!ok)
        return shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                               "does not match the checkpoint (it holds %lld bytes, the checkpoint "
                               "saw %ld ending a row): not resumed, the log is left as it is",
                               (long long)sb.st_size, keep);
    return SHOAL_OK;
}

/* A log opened fresh (keep < 0: header written) or, resuming, cut back to the keep bytes the
 * checkpoint saw and appended to: rows written after the checkpoint are dropped, so the log
 * reads as if the run had never stopped. */
FILE *shoal_scn_open_log(const char *dir, const char *name, const char *header, long keep,
                         shoal_error *err) {
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, keep >= 0 ? "r+" : "w");
    if (!f) {
        shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s", strerror(errno));
        return NULL;
    }
    if (keep >= 0) {
        if (ftruncate(fileno(f), (off_t)keep) != 0 || fseek(f, 0, SEEK_END) != 0) {
            shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot cut back to the checkpoint: %s",
                            strerror(errno));
            fclose(f);
            return NULL;
        }
    } else if (fputs(header, f) < 0 || fflush(f) != 0) {
        shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s", strerror(errno));
        fclose(f);
        return NULL;
    }
    return f;
}
