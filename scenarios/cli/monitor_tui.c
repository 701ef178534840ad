/* monitor_tui.c — `shoal monitor` on a terminal: the operator's view of a fleet.
 *
 * One screen redrawn in place: fleet-wide counts by mission state and health, fleets that
 * stopped publishing, the vehicles' rows (name, id, mission state and outcome, age of the last
 * state with STALE past 3 publishing periods, health, depth, speed over ground, heading, the
 * navigation error |estimate − truth| +- its 1-σ once some vehicle navigates by an estimate,
 * position, altitude, mission, configuration) in one section per fleet, the recent events with
 * the vehicles' names, and a help line. Columns that do not fit the terminal's width (TIOCGWINSZ)
 * are dropped, lowest priority first; a line is cut, never wrapped.
 *
 * Keys (raw terminal, read without blocking): s / S next / previous sort key, r reverse,
 * / filter prompt, PgUp PgDn (or b, space) page, Home End (g, G), p pause, q quit.
 *
 * Cost: the sorted, filtered index of the table is rebuilt at most once a second (at once after
 * a key changes the sort or the filter); a redraw reads only the rows on the screen, plus one
 * pass over the table for the counts.
 */
#define _DEFAULT_SOURCE
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "monitor.h"
#include "shoal_math.h"

#define PROMPT_MAX 120
#define INDEX_EVERY_S 1.0 /* the sorted index is at most this old */

/* ---------------------------------------------------------------- shared helpers */

const char *shoal_mon_mission_str(uint8_t k) {
    switch (k) {
    case SHOAL_DDS_MISSION_IDLE: return "idle";
    case SHOAL_DDS_MISSION_RUNNING: return "running";
    case SHOAL_DDS_MISSION_COMPLETE: return "complete";
    case SHOAL_DDS_MISSION_ABORTED: return "aborted";
    case SHOAL_DDS_MISSION_FAILED: return "failed";
    case SHOAL_DDS_MISSION_LOITERING: return "loitering";
    }
    return "?";
}

/* shoal.idl's mission_result, shoal run's result names: found_target, reported, collision, ... */
const char *shoal_mon_outcome_str(const shoal_dds_state *s) {
    const char *name = shoal_scn_result_name(s->result);
    return s->result == 0 || name[0] == '?' ? shoal_mon_mission_str(s->mission) : name;
}

const char *shoal_mon_health_str(uint32_t h, char *buf, size_t n) {
    if (h == 0) return "ok";
    snprintf(buf, n, "%s%s%s%s", (h & SHOAL_DDS_HEALTH_NONFINITE) ? "nonfinite " : "",
             (h & SHOAL_DDS_HEALTH_ENVELOPE) ? "envelope " : "",
             (h & SHOAL_DDS_HEALTH_COLLIDED) ? "collided " : "", (h & ~7u) ? "other " : "");
    size_t len = strlen(buf);
    if (len && buf[len - 1] == ' ') buf[len - 1] = '\0';
    return buf;
}

/* The scenario names fleet k's vehicles: the fleet carries its name, or it is the only one. */
static int scn_names_fleet(const monitor *m, uint32_t fleet) {
    return m->scn && fleet < m->nfleets &&
           (!strcmp(m->fleets[fleet].name, m->scn->name) || m->nfleets <= 1);
}

void shoal_mon_vehicle_name(const monitor *m, uint32_t fleet, uint32_t id, char *buf, size_t n) {
    if (scn_names_fleet(m, fleet) && id < m->scn->nvehicles)
        shoal_scn_vehicle_name(m->scn, id, buf, n);
    else
        snprintf(buf, n, "id %u", id);
}

double shoal_mon_stale_s(const monitor *m) {
    /* periods under 0.1 s count as 0.1 s, as the web map's do: a fast run's jitter between
     * polls is not staleness */
    return m->period_s > 0 ? 3.0 * (m->period_s > 0.1 ? m->period_s : 0.1) : 3.0;
}

/* ---------------------------------------------------------------- sort keys and filter */

enum { SORT_ID, SORT_STATE, SORT_HEALTH, SORT_DEPTH, SORT_SPEED, SORT_AGE, SORT_CONFIG, NSORT };
static const char *const sort_name[NSORT] = {"id",    "state", "health",       "depth",
                                             "speed", "age",   "configuration"};

enum {
    ST_ANY = -1,
    ST_STALE = 100,
    ST_RESULT = 200
}; /* state=: mission status 0..5, STALE,
                                                          or ST_RESULT + a result code */

typedef struct {
    int state;  /* ST_ANY, a mission status, ST_STALE, ST_RESULT + code */
    int health; /* -1 any, 0 ok, else a SHOAL_DDS_HEALTH_* bit */
    int has_ids;
    uint32_t id_lo, id_hi;
    int has_group;
    size_t group_lo, group_hi; /* lanes [lo, hi) of the scenario's group */
    char fleet[SHOAL_DDS_FLEET_MAX];
    char text[PROMPT_MAX]; /* free text: part of the name or the configuration */
} mon_filter;

typedef struct {
    uint32_t frank; /* the fleet's place in name order */
    uint32_t idx;   /* entry */
    uint32_t id;
    double key;
    const char *str;
} sort_rec;

struct shoal_mon_tui {
    int keys; /* stdin is a terminal in raw mode */
    struct termios saved;
    int rows, cols;
    int sort, reverse, paused;
    size_t top; /* first row on the screen, in the index */
    int prompting;
    char prompt[PROMPT_MAX];
    size_t plen;
    char filter_text[PROMPT_MAX];
    char message[160]; /* a refused filter's reason, until the next key */
    mon_filter filter;
    int dirty, index_dirty;
    double index_t;  /* when the index was built */
    uint32_t *index; /* entries shown, sorted */
    size_t nindex, cap_index;
    sort_rec *recs;
    size_t cap_recs;
    char *screen; /* the frame, written at once */
    size_t len, cap;
    double pause_t; /* the moment ages are read at while paused */
};

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_rec(const void *a, const void *b) {
    const sort_rec *p = a, *q = b;
    if (p->frank != q->frank) return p->frank < q->frank ? -1 : 1;
    if (p->str && q->str) {
        int c = strcmp(p->str, q->str);
        if (c) return c;
    } else if (p->key != q->key) {
        return p->key < q->key ? -1 : 1;
    }
    return (p->id > q->id) - (p->id < q->id);
}

static int cmp_rec_rev(const void *a, const void *b) {
    const sort_rec *p = a, *q = b;
    if (p->frank != q->frank) return p->frank < q->frank ? -1 : 1; /* fleets stay in order */
    return cmp_rec(b, a);
}

/* The group of lane range [lo, hi) named `name` in the scenario; 0 if found. */
static int find_group(const shoal_scn_def *scn, const char *name, size_t *lo, size_t *hi) {
    for (size_t g = 0; scn && g < scn->ngroups; g++)
        if (!strcmp(scn->groups[g].name, name)) {
            *lo = shoal_scn_group_first(scn, g);
            *hi = *lo + scn->groups[g].count;
            return 0;
        }
    return -1;
}

static int parse_uint(const char *s, uint32_t *out) {
    char *end;
    if (!*s || *s < '0' || *s > '9') return -1;
    unsigned long v = strtoul(s, &end, 10);
    if (*end || v > UINT32_MAX) return -1;
    *out = (uint32_t)v;
    return 0;
}

/* Parse "state=running group=survey id=10-19 text" (terms joined by AND) into f; on a bad term,
 * -1 with msg saying which. */
static int parse_filter(const monitor *m, const char *text, mon_filter *f, char *msg, size_t nmsg) {
    memset(f, 0, sizeof *f);
    f->state = ST_ANY;
    f->health = -1;
    char copy[PROMPT_MAX];
    snprintf(copy, sizeof copy, "%s", text);
    char *save = NULL;
    for (char *tok = strtok_r(copy, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq) {
            if (f->text[0]) {
                snprintf(msg, nmsg, "one free-text term only (got '%s' and '%s')", f->text, tok);
                return -1;
            }
            snprintf(f->text, sizeof f->text, "%s", tok);
            continue;
        }
        *eq = '\0';
        const char *k = tok, *v = eq + 1;
        if (!strcmp(k, "state")) {
            f->state = -2;
            for (int s = 0; s <= SHOAL_DDS_MISSION_LOITERING; s++)
                if (!strcmp(v, shoal_mon_mission_str((uint8_t)s))) f->state = s;
            if (!strcmp(v, "stale") || !strcmp(v, "STALE")) f->state = ST_STALE;
            for (int r = 1; f->state == -2 && shoal_scn_result_name(r)[0] != '?'; r++)
                if (!strcmp(v, shoal_scn_result_name(r))) f->state = ST_RESULT + r;
            if (f->state == -2) {
                snprintf(msg, nmsg,
                         "state=%s: not a mission state (idle, running, loitering, "
                         "complete, aborted, failed, stale, or an outcome)",
                         v);
                return -1;
            }
        } else if (!strcmp(k, "health")) {
            if (!strcmp(v, "ok"))
                f->health = 0;
            else if (!strcmp(v, "nonfinite"))
                f->health = SHOAL_DDS_HEALTH_NONFINITE;
            else if (!strcmp(v, "envelope"))
                f->health = SHOAL_DDS_HEALTH_ENVELOPE;
            else if (!strcmp(v, "collided"))
                f->health = SHOAL_DDS_HEALTH_COLLIDED;
            else {
                snprintf(msg, nmsg, "health=%s: not ok, nonfinite, envelope or collided", v);
                return -1;
            }
        } else if (!strcmp(k, "group")) {
            if (!m->scn) {
                snprintf(msg, nmsg, "group=%s: groups are known with --scenario FILE", v);
                return -1;
            }
            if (find_group(m->scn, v, &f->group_lo, &f->group_hi)) {
                snprintf(msg, nmsg, "group=%s: no such group in scenario %s", v, m->scn->name);
                return -1;
            }
            f->has_group = 1;
        } else if (!strcmp(k, "id")) {
            char *dash = strchr(v, '-');
            if (dash) *dash = '\0';
            if (parse_uint(v, &f->id_lo) ||
                (dash ? parse_uint(dash + 1, &f->id_hi) : (f->id_hi = f->id_lo, 0)) ||
                f->id_hi < f->id_lo) {
                snprintf(msg, nmsg, "id=: an id or a range like 10-19");
                return -1;
            }
            f->has_ids = 1;
        } else if (!strcmp(k, "fleet")) {
            snprintf(f->fleet, sizeof f->fleet, "%s", v);
        } else {
            snprintf(msg, nmsg,
                     "unknown filter '%s=' (state=, group=, id=, health=, fleet=, or "
                     "free text)",
                     k);
            return -1;
        }
    }
    return 0;
}

static int is_stale(const monitor *m, const mon_entry *e, double now) {
    return now - e->t_recv > shoal_mon_stale_s(m);
}

static int matches(const monitor *m, const mon_filter *f, const mon_entry *e, double now) {
    const shoal_dds_state *s = &e->s;
    if (f->has_ids && (s->id < f->id_lo || s->id > f->id_hi)) return 0;
    if (f->fleet[0] && strcmp(m->fleets[e->fleet].name, f->fleet)) return 0;
    if (f->has_group &&
        (!scn_names_fleet(m, e->fleet) || s->id < f->group_lo || s->id >= f->group_hi))
        return 0;
    if (f->state != ST_ANY) {
        if (f->state == ST_STALE) {
            if (!is_stale(m, e, now)) return 0;
        } else if (f->state >= ST_RESULT) {
            if (s->result != f->state - ST_RESULT) return 0;
        } else if (s->mission != f->state) {
            return 0;
        }
    }
    if (f->health == 0 && s->health) return 0;
    if (f->health > 0 && !(s->health & (uint32_t)f->health)) return 0;
    if (f->text[0]) {
        char name[SHOAL_SCN_NAME_MAX + 16];
        shoal_mon_vehicle_name(m, e->fleet, s->id, name, sizeof name);
        if (!strstr(name, f->text) && !strstr(s->config, f->text)) return 0;
    }
    return 1;
}

static double sort_key(const mon_entry *e, int k) {
    const shoal_dds_state *s = &e->s;
    switch (k) {
    case SORT_STATE: return (double)s->mission * 256.0 + s->result;
    case SORT_HEALTH: return -(double)s->health; /* troubled first */
    case SORT_DEPTH: return s->pos_m[2];
    case SORT_SPEED: return sqrt(s->nu[0] * s->nu[0] + s->nu[1] * s->nu[1] + s->nu[2] * s->nu[2]);
    case SORT_AGE: return e->t_recv; /* oldest state first */
    }
    return 0;
}

/* The entries shown, filtered and sorted: one pass and a sort of those kept. */
static int build_index(shoal_mon_tui *t, const monitor *m, double now) {
    if (m->n > t->cap_recs) {
        size_t cap = m->n + m->n / 2 + 64;
        sort_rec *r = realloc(t->recs, cap * sizeof *r);
        uint32_t *ix = realloc(t->index, cap * sizeof *ix);
        if (r) t->recs = r;
        if (ix) t->index = ix;
        if (!r || !ix) return -1;
        t->cap_recs = t->cap_index = cap;
    }
    uint32_t frank[SHOAL_MON_MAX_FLEETS];
    for (size_t k = 0; k < m->nfleets; k++) {
        uint32_t r = 0;
        for (size_t j = 0; j < m->nfleets; j++)
            if (strcmp(m->fleets[j].name, m->fleets[k].name) < 0 ||
                (!strcmp(m->fleets[j].name, m->fleets[k].name) && j < k))
                r++;
        frank[k] = r;
    }
    size_t n = 0;
    for (size_t i = 0; i < m->n; i++) {
        const mon_entry *e = &m->e[i];
        if (!matches(m, &t->filter, e, now)) continue;
        sort_rec *r = &t->recs[n++];
        r->frank = frank[e->fleet];
        r->idx = (uint32_t)i;
        r->id = e->s.id;
        r->str = t->sort == SORT_CONFIG ? e->s.config : NULL;
        r->key = sort_key(e, t->sort);
    }
    if (n > 1) qsort(t->recs, n, sizeof *t->recs, t->reverse ? cmp_rec_rev : cmp_rec);
    for (size_t i = 0; i < n; i++) t->index[i] = t->recs[i].idx;
    t->nindex = n;
    t->index_t = now;
    t->index_dirty = 0;
    return 0;
}

/* ---------------------------------------------------------------- the terminal */

static void query_size(shoal_mon_tui *t) {
    struct winsize ws;
    int rows = 24, cols = 80;
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0) {
        rows = ws.ws_row;
        cols = ws.ws_col;
    }
    if (rows != t->rows || cols != t->cols) t->dirty = 1;
    t->rows = rows;
    t->cols = cols;
}

/* Take the terminal: raw keys (when stdin is a terminal), the alternate screen, the cursor
 * hidden. The terminal's settings are read afresh each time, so what the shell set while the
 * view was suspended is what leaving restores. */
static void tui_enter(shoal_mon_tui *t) {
    t->keys = 0;
    if (isatty(STDIN_FILENO) && tcgetattr(STDIN_FILENO, &t->saved) == 0) {
        /* No line buffering, no echo; read() returns at once with what is there (VMIN 0,
         * VTIME 0), so stdin needs no O_NONBLOCK (which it would share with stdout's file
         * description on a terminal). ISIG stays: Ctrl-C is the blocked SIGINT the loop polls,
         * Ctrl-Z the blocked SIGTSTP. */
        struct termios raw = t->saved;
        raw.c_lflag &= (tcflag_t) ~(ICANON | ECHO);
        raw.c_cc[VMIN] = 0;
        raw.c_cc[VTIME] = 0;
        if (tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0) t->keys = 1;
    }
    fputs("\033[?1049h\033[?25l", stdout); /* the alternate screen, cursor hidden */
    fflush(stdout);
    t->dirty = 1;
    query_size(t);
}

/* Give the terminal back as it was: the cursor shown, the shell's screen, its settings. */
static void tui_leave(shoal_mon_tui *t) {
    fputs("\033[?25h\033[?1049l", stdout);
    fflush(stdout);
    if (t->keys) tcsetattr(STDIN_FILENO, TCSANOW, &t->saved);
    t->keys = 0;
}

shoal_mon_tui *shoal_mon_tui_open(void) {
    shoal_mon_tui *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    t->filter.state = ST_ANY;
    t->filter.health = -1;
    t->index_dirty = 1;
    tui_enter(t);
    return t;
}

void shoal_mon_tui_close(shoal_mon_tui *t) {
    if (!t) return;
    tui_leave(t);
    free(t->index);
    free(t->recs);
    free(t->screen);
    free(t);
}

void shoal_mon_tui_signal(shoal_mon_tui *t, int sig) {
    if (sig == SIGTSTP) {
        /* Ctrl-Z: restore the terminal, then stop as SIGTSTP's default action would have.
         * SIGTSTP is blocked in every thread (the caller's loop takes it with sigtimedwait):
         * raised here it stays pending on this thread until unblocked, and its default action
         * stops the process there; SIGCONT resumes it after the unblock. (In an orphaned
         * process group the kernel discards it, and the view simply comes back.) */
        tui_leave(t);
        sigset_t tstp;
        sigemptyset(&tstp);
        sigaddset(&tstp, SIGTSTP);
        struct sigaction dfl, old;
        memset(&dfl, 0, sizeof dfl);
        dfl.sa_handler = SIG_DFL;
        sigemptyset(&dfl.sa_mask);
        sigaction(SIGTSTP, &dfl, &old);
        raise(SIGTSTP);
        pthread_sigmask(SIG_UNBLOCK, &tstp, NULL);
        pthread_sigmask(SIG_BLOCK, &tstp, NULL);
        sigaction(SIGTSTP, &old, NULL);
        /* the SIGCONT that resumed us, pending if the caller blocks it: this redraw is its */
        sigset_t cont;
        sigemptyset(&cont);
        sigaddset(&cont, SIGCONT);
        const struct timespec zero = {0, 0};
        (void)sigtimedwait(&cont, NULL, &zero);
        tui_enter(t);
    } else if (sig == SIGCONT) {
        /* continued after a stop that was not ours (SIGSTOP, SIGTTOU): take the terminal
         * again, whatever was done to it meanwhile, and redraw */
        tui_leave(t);
        tui_enter(t);
    }
}

int shoal_mon_tui_dirty(shoal_mon_tui *t) {
    query_size(t);
    return t->dirty;
}

static void apply_filter(shoal_mon_tui *t, const monitor *m) {
    mon_filter f;
    char msg[160] = "";
    if (parse_filter(m, t->prompt, &f, msg, sizeof msg) != 0) {
        snprintf(t->message, sizeof t->message, "filter refused: %.120s", msg);
        return;
    }
    t->filter = f;
    snprintf(t->filter_text, sizeof t->filter_text, "%s", t->prompt);
    t->top = 0;
    t->index_dirty = 1;
}

static size_t body_rows(const shoal_mon_tui *t);

int shoal_mon_tui_keys(shoal_mon_tui *t, monitor *m) {
    if (!t->keys) return 0;
    unsigned char buf[64];
    ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
    for (ssize_t i = 0; i < n; i++) {
        const unsigned char c = buf[i];
        t->dirty = 1;
        t->message[0] = '\0';
        if (t->prompting) {
            if (c == '\r' || c == '\n') {
                t->prompting = 0;
                apply_filter(t, m);
            } else if (c == 0x1b) { /* Esc cancels; an escape sequence's tail is skipped */
                t->prompting = 0;
                if (i + 1 < n && buf[i + 1] == '[')
                    for (i += 2; i < n && !(buf[i] >= 0x40 && buf[i] <= 0x7e); i++) {
                    }
            } else if (c == 0x7f || c == 0x08) {
                if (t->plen) t->prompt[--t->plen] = '\0';
            } else if (c == 0x15) { /* Ctrl-U */
                t->plen = 0;
                t->prompt[0] = '\0';
            } else if (c >= 0x20 && c < 0x7f && t->plen + 1 < sizeof t->prompt) {
                t->prompt[t->plen++] = (char)c;
                t->prompt[t->plen] = '\0';
            }
            continue;
        }
        const size_t page = body_rows(t) > 1 ? body_rows(t) - 1 : 1;
        if (c == 0x1b && i + 2 < n && buf[i + 1] == '[') {
            /* CSI: ESC [ 5 ~ PgUp, ESC [ 6 ~ PgDn, ESC [ H / 1~ Home, ESC [ F / 4~ End */
            size_t j = (size_t)i + 2;
            char final = 0, num = 0;
            for (; j < (size_t)n; j++) {
                if (buf[j] >= '0' && buf[j] <= '9')
                    num = (char)buf[j];
                else if (buf[j] >= 0x40 && buf[j] <= 0x7e) {
                    final = (char)buf[j];
                    break;
                }
            }
            i = (ssize_t)j;
            if (final == '~' && num == '5')
                t->top = t->top > page ? t->top - page : 0;
            else if (final == '~' && num == '6')
                t->top += page;
            else if (final == 'H' || (final == '~' && (num == '1' || num == '7')))
                t->top = 0;
            else if (final == 'F' || (final == '~' && (num == '4' || num == '8')))
                t->top = (size_t)-1;
            continue;
        }
        switch (c) {
        case 'q':
        case 'Q': return 1;
        case 'p':
        case 'P':
            t->paused = !t->paused;
            m->hold = t->paused;
            t->pause_t = now_s();
            break;
        // clang-format off
        case 's': t->sort = (t->sort + 1) % NSORT, t->index_dirty = 1; break;
        case 'S': t->sort = (t->sort + NSORT - 1) % NSORT, t->index_dirty = 1; break;
        case 'r': t->reverse = !t->reverse, t->index_dirty = 1; break;
        // clang-format on
        case '/':
            t->prompting = 1;
            snprintf(t->prompt, sizeof t->prompt, "%s", t->filter_text);
            t->plen = strlen(t->prompt);
            break;
        // clang-format off
        case ' ': case 'f': t->top += page; break;
        case 'b': t->top = t->top > page ? t->top - page : 0; break;
        case 'g': t->top = 0; break;
        case 'G': t->top = (size_t)-1; break;
        // clang-format on
        default: break;
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- drawing */

static int put(shoal_mon_tui *t, const char *s, size_t n) {
    if (t->len + n + 1 > t->cap) {
        size_t cap = 2 * (t->len + n + 1) + 4096;
        char *b = realloc(t->screen, cap);
        if (!b) return -1;
        t->screen = b;
        t->cap = cap;
    }
    memcpy(t->screen + t->len, s, n);
    t->len += n;
    return 0;
}

/* One screen line: cut at the terminal's width, the rest of the line cleared. */
static int line(shoal_mon_tui *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int line(shoal_mon_tui *t, const char *fmt, ...) {
    char b[1024];
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b, sizeof b, fmt, ap);
    va_end(ap);
    size_t n = k < 0 ? 0 : (size_t)k >= sizeof b ? sizeof b - 1 : (size_t)k;
    if (n > (size_t)t->cols) n = (size_t)t->cols;
    return put(t, b, n) || put(t, "\033[K\r\n", 5);
}

/* Lines above the rows: title, 2 count lines, the stopped fleets (at most 3 lines), sort and
 * filter, column titles; below: the events and the help line. */
enum { EVENT_LINES_MAX = 8 };

static size_t event_lines(const shoal_mon_tui *t) {
    return t->rows >= 36 ? EVENT_LINES_MAX : t->rows >= 24 ? 4 : t->rows >= 16 ? 2 : 0;
}

/* Screen lines for the rows (fleet lines among them) when no fleet has stopped: the terminal's
 * less 3 count lines, the sort line, the column titles, the events and the help line. */
static size_t body_rows(const shoal_mon_tui *t) {
    const size_t fixed = 6 + (event_lines(t) ? event_lines(t) + 1 : 0);
    return (size_t)t->rows > fixed + 1 ? (size_t)t->rows - fixed : 1;
}

/* The columns, in screen order; prio 0 is never dropped, higher numbers go first. */
enum {
    C_NAME,
    C_ID,
    C_STATE,
    C_OUTCOME,
    C_AGE,
    C_HEALTH,
    C_DEPTH,
    C_ALT,
    C_SOG,
    C_HDG,
    C_NAV,
    C_NORTH,
    C_EAST,
    C_MISSION,
    C_CONFIG,
    NCOL
};
static const struct {
    const char *title;
    int width, prio, right;
} col[NCOL] = {
    [C_NAME] = {"vehicle", 15, 0, 0},
    [C_ID] = {"id", 6, 3, 1},
    [C_STATE] = {"state", 9, 0, 0},
    [C_OUTCOME] = {"outcome", 12, 8, 0},
    [C_AGE] = {"age s", 11, 1, 1},
    [C_HEALTH] = {"health", 9, 2, 0},
    [C_DEPTH] = {"depth m", 8, 4, 1},
    [C_ALT] = {"alt m", 7, 9, 1},
    [C_SOG] = {"sog m/s", 7, 5, 1},
    [C_HDG] = {"hdg deg", 7, 6, 1},
    [C_NAV] = {"nav err m", 11, 7, 1},
    [C_NORTH] = {"north m", 9, 7, 1},
    [C_EAST] = {"east m", 9, 7, 1},
    [C_MISSION] = {"mission", 10, 10, 0},
    [C_CONFIG] = {"configuration", 20, 11, 0},
};

/* Which columns of widths w fit `cols` characters (one space between columns); the navigation
 * error only once some vehicle has an estimate (nav). */
static void pick_columns(int cols, const int width[NCOL], int nav, int on[NCOL]) {
    for (int c = 0; c < NCOL; c++) on[c] = 1;
    on[C_NAV] = nav;
    for (int drop = 11; drop >= 1; drop--) {
        int w = 0;
        for (int c = 0; c < NCOL; c++)
            if (on[c]) w += width[c] + 1;
        if (w - 1 <= cols) return;
        for (int c = 0; c < NCOL; c++)
            if (col[c].prio == drop) on[c] = 0;
    }
}

static void cell(char *row, size_t *len, size_t cap, const int width[NCOL], int c,
                 const char *text) {
    if (*len) row[(*len)++] = ' ';
    int k = snprintf(row + *len, cap - *len, col[c].right ? "%*.*s" : "%-*.*s", width[c], width[c],
                     text);
    if (k > 0) *len += (size_t)k < cap - *len ? (size_t)k : cap - *len - 1;
}

static const char *mission_of(const monitor *m, const mon_entry *e) {
    if (!scn_names_fleet(m, e->fleet) || e->s.id >= m->scn->nvehicles) return "-";
    for (size_t g = m->scn->ngroups; g-- > 0;)
        if (e->s.id >= shoal_scn_group_first(m->scn, g))
            return shoal_scn_mission_name(m->scn->groups[g].mission.kind);
    return "-";
}

static void format_row(const monitor *m, const mon_entry *e, const int width[NCOL],
                       const int on[NCOL], double now, char *row, size_t cap) {
    const shoal_dds_state *s = &e->s;
    size_t len = 0;
    row[0] = '\0';
    char b[64], name[SHOAL_SCN_NAME_MAX + 16];
    for (int c = 0; c < NCOL; c++) {
        if (!on[c]) continue;
        const char *txt = b;
        switch (c) {
        case C_NAME:
            shoal_mon_vehicle_name(m, e->fleet, s->id, name, sizeof name);
            txt = name;
            break;
        // clang-format off
        case C_ID: snprintf(b, sizeof b, "%u", s->id); break;
        case C_STATE: txt = shoal_mon_mission_str(s->mission); break;
        case C_OUTCOME: txt = s->result ? shoal_scn_result_name(s->result) : "-"; break;
        // clang-format on
        case C_AGE:
            snprintf(b, sizeof b, "%s%5.1f", is_stale(m, e, now) ? "STALE " : "",
                     now - e->t_recv < 0 ? 0.0 : now - e->t_recv);
            break;
        // clang-format off
        case C_HEALTH: txt = shoal_mon_health_str(s->health, b, sizeof b); break;
        case C_DEPTH: snprintf(b, sizeof b, "%.2f", s->pos_m[2]); break;
        // clang-format on
        case C_ALT:
            if (s->altitude_m >= 0)
                snprintf(b, sizeof b, "%.2f", s->altitude_m);
            else
                txt = "-";
            break;
        case C_SOG:
            /* |ν₁|, speed over ground: the state carries ν, not the current, so the speed
             * through the water is not known here */
            snprintf(b, sizeof b, "%.2f",
                     sqrt(s->nu[0] * s->nu[0] + s->nu[1] * s->nu[1] + s->nu[2] * s->nu[2]));
            break;
        case C_HDG: {
            double hdg = fmod(s->euler_rad[2] * 180.0 / SHOAL_PI, 360.0);
            snprintf(b, sizeof b, "%.1f", hdg < 0 ? hdg + 360.0 : hdg);
            break;
        }
        case C_NAV:
            /* |estimate − truth| over north and east, +- the estimate's 1-σ; "-" for a vehicle
             * on the truth (no estimate: NaN) */
            if (isnan(s->est_m[0]) || isnan(s->est_m[1]))
                txt = "-";
            else { /* 2 decimals, fewer when that would not fit the column */
                const double err = hypot(s->est_m[0] - s->pos_m[0], s->est_m[1] - s->pos_m[1]);
                for (int d = 2; d >= 0; d--)
                    if (snprintf(b, sizeof b, "%.*f+-%.*f", d, err, d, s->nav_sigma_m) <=
                        col[C_NAV].width)
                        break;
            }
            break;
        // clang-format off
        case C_NORTH: snprintf(b, sizeof b, "%.2f", s->pos_m[0]); break;
        case C_EAST: snprintf(b, sizeof b, "%.2f", s->pos_m[1]); break;
        case C_MISSION: txt = mission_of(m, e); break;
        case C_CONFIG: txt = s->config; break;
            // clang-format on
        }
        cell(row, &len, cap, width, c, txt);
    }
}

static void event_line(shoal_mon_tui *t, const monitor *m, const shoal_dds_event *ev) {
    /* the vehicle's fleet index, for its name (the event names its fleet) */
    uint32_t fi = UINT32_MAX;
    for (size_t k = 0; k < m->nfleets; k++)
        if (!strcmp(m->fleets[k].name, ev->fleet)) fi = (uint32_t)k;
    char name[SHOAL_SCN_NAME_MAX + 16], other[SHOAL_SCN_NAME_MAX + 32] = "";
    shoal_mon_vehicle_name(m, fi, ev->id, name, sizeof name);
    if (ev->other_id != SHOAL_DDS_NO_VEHICLE) {
        char o[SHOAL_SCN_NAME_MAX + 16];
        shoal_mon_vehicle_name(m, fi, ev->other_id, o, sizeof o);
        snprintf(other, sizeof other, " with %s", o);
    }
    char fl[SHOAL_DDS_FLEET_MAX + 16] = "";
    if (m->nfleets > 1) snprintf(fl, sizeof fl, " (fleet %s)", ev->fleet);
    line(t, "  t=%9.2f s  %-16s %s%s%s  code %d  %s", ev->time_s,
         shoal_dds_event_kind_str(ev->kind), name, other, fl, (int)ev->code, ev->text);
}

int shoal_mon_tui_draw(shoal_mon_tui *t, monitor *m, const shoal_mon_tui_info *info) {
    query_size(t);
    const double now = t->paused ? t->pause_t : now_s();
    if ((t->index_dirty || now - t->index_t >= INDEX_EVERY_S) && !t->paused &&
        build_index(t, m, now) != 0)
        return -1;
    if (t->index_dirty && t->paused && build_index(t, m, now) != 0) return -1;
    t->len = 0;
    if (put(t, "\033[H", 3)) return -1;

    /* counts over every vehicle tabled */
    size_t nstate[SHOAL_DDS_MISSION_LOITERING + 2] = {0}, nok = 0, nnonf = 0, nenv = 0, ncol = 0,
                                                nstale = 0, expected = 0;
    for (size_t i = 0; i < m->n; i++) {
        const mon_entry *e = &m->e[i];
        nstate[e->s.mission <= SHOAL_DDS_MISSION_LOITERING ? e->s.mission
                                                           : SHOAL_DDS_MISSION_LOITERING + 1]++;
        if (!e->s.health) nok++;
        if (e->s.health & SHOAL_DDS_HEALTH_NONFINITE) nnonf++;
        if (e->s.health & SHOAL_DDS_HEALTH_ENVELOPE) nenv++;
        if (e->s.health & SHOAL_DDS_HEALTH_COLLIDED) ncol++;
        if (is_stale(m, e, now)) nstale++;
    }
    for (size_t k = 0; k < m->nfleets; k++)
        expected += info->nids ? info->nids : m->fleets[k].fleet_size;
    char exp[32] = "";
    if (expected) snprintf(exp, sizeof exp, "/%zu", expected);
    char paused[64] = "";
    if (t->paused)
        snprintf(paused, sizeof paused, "  PAUSED (p resumes; %llu states held back)",
                 (unsigned long long)m->held);
    line(t,
         "shoal monitor  domain %u  fleets %zu  vehicles %zu%s  rate %.0f states/s  "
         "events %llu%s",
         info->domain, m->nfleets, m->n, exp, info->rate, (unsigned long long)m->events, paused);
    line(t, "states: running %zu  loitering %zu  idle %zu  complete %zu  aborted %zu  failed %zu",
         nstate[SHOAL_DDS_MISSION_RUNNING], nstate[SHOAL_DDS_MISSION_LOITERING],
         nstate[SHOAL_DDS_MISSION_IDLE], nstate[SHOAL_DDS_MISSION_COMPLETE],
         nstate[SHOAL_DDS_MISSION_ABORTED], nstate[SHOAL_DDS_MISSION_FAILED]);
    line(t,
         "health: ok %zu  collided %zu  envelope %zu  nonfinite %zu  |  STALE %zu (no state "
         "for %.1f s)",
         nok, ncol, nenv, nnonf, nstale, shoal_mon_stale_s(m));

    /* fleets that stopped publishing, at most 3 lines */
    size_t used = 3, nstopped = 0;
    char stopped[256] = "";
    for (size_t k = 0; k < m->nfleets; k++) {
        const mon_fleet *F = &m->fleets[k];
        if (F->t_last > 0 && now - F->t_last > shoal_mon_stale_s(m)) {
            if (nstopped < 3) {
                line(t, "fleet %s STOPPED PUBLISHING: no state for %.1f s",
                     F->name[0] ? F->name : "(unnamed)", now - F->t_last);
                used++;
            }
            nstopped++;
        }
    }
    if (nstopped > 3)
        snprintf(stopped, sizeof stopped, "  (%zu fleets stopped publishing)", nstopped);
    if (m->n == 0) line(t, "waiting for states on domain %u ...", info->domain), used++;
    if (m->untabled)
        line(t, "%llu states of fleets past the first %d not tabled",
             (unsigned long long)m->untabled, SHOAL_MON_MAX_FLEETS),
            used++;

    /* the page */
    const size_t extra = used - 3, rows_avail = body_rows(t) > extra + 1 ? body_rows(t) - extra : 1;
    const size_t nrows = rows_avail > 1 ? rows_avail - 1 : 1; /* a fleet line at the top */
    if (t->top == (size_t)-1 || t->top >= t->nindex)
        t->top = t->nindex > nrows ? t->nindex - nrows : 0;
    const size_t pages = t->nindex ? (t->nindex + nrows - 1) / nrows : 1;
    line(t, "sort: %s%s  filter: %s  shown %zu of %zu  page %zu/%zu%s", sort_name[t->sort],
         t->reverse ? " (reversed)" : "", t->filter_text[0] ? t->filter_text : "(none)", t->nindex,
         m->n, t->top / nrows + 1, pages, stopped);
    /* the name column as wide as the scenario's longest name (group + ".k"), 8..24 */
    int width[NCOL], on[NCOL];
    for (int c = 0; c < NCOL; c++) width[c] = col[c].width;
    if (m->scn) {
        size_t longest = 8;
        for (size_t g = 0; g < m->scn->ngroups; g++) {
            const shoal_scn_group *G = &m->scn->groups[g];
            size_t l = strlen(G->name), digits = 1;
            for (unsigned k = G->count > 1 ? G->count - 1 : 0; k >= 10; k /= 10) digits++;
            if (G->count > 1) l += 1 + digits;
            if (l > longest) longest = l;
        }
        width[C_NAME] = longest > 24 ? 24 : (int)longest;
    }
    pick_columns(t->cols, width, m->nav_seen, on);
    char row[512];
    size_t len = 0;
    for (int c = 0; c < NCOL; c++)
        if (on[c]) cell(row, &len, sizeof row, width, c, col[c].title);
    line(t, "%s", row);
    size_t drawn = 0;
    uint32_t fleet_shown = UINT32_MAX;
    for (size_t r = t->top; r < t->nindex && drawn < rows_avail; r++) {
        const mon_entry *e = &m->e[t->index[r]];
        if (e->fleet != fleet_shown) {
            if (drawn + 1 >= rows_avail) break;
            const mon_fleet *F = &m->fleets[e->fleet];
            char fx[32] = "";
            const size_t want = info->nids ? info->nids : F->fleet_size;
            if (want) snprintf(fx, sizeof fx, "/%zu", want);
            line(t, "-- fleet %s  vehicles %zu%s", F->name[0] ? F->name : "(unnamed)", F->n, fx);
            fleet_shown = e->fleet;
            drawn++;
        }
        format_row(m, e, width, on, now, row, sizeof row);
        line(t, "%s", row);
        drawn++;
    }
    for (; drawn < rows_avail; drawn++) line(t, "%s", "");

    const size_t nev = event_lines(t);
    if (nev) {
        const size_t have = m->events < SHOAL_MON_EVENTS ? (size_t)m->events : SHOAL_MON_EVENTS;
        line(t, "events (newest first): %llu", (unsigned long long)m->events);
        for (size_t i = 0; i < nev; i++) {
            if (i < have)
                event_line(t, m, &m->recent[i]);
            else
                line(t, "%s", "");
        }
    }
    if (put(t, "\033[J", 3)) return -1;
    /* the last line without a newline, so the screen does not scroll */
    char last[PROMPT_MAX + 200];
    if (t->prompting)
        snprintf(last, sizeof last,
                 "filter (state= group= id=A-B health= fleet= text; Enter "
                 "applies, Esc cancels): %s_",
                 t->prompt);
    else if (t->message[0])
        snprintf(last, sizeof last, "%s", t->message);
    else
        snprintf(last, sizeof last,
                 "keys: s sort  r reverse  / filter  PgUp/PgDn page  "
                 "p pause  q quit%s",
                 t->keys ? "" : "  (stdin is not a terminal)");
    char pos[32];
    snprintf(pos, sizeof pos, "\033[%d;1H", t->rows);
    size_t ln = strlen(last);
    if (ln > (size_t)t->cols) ln = (size_t)t->cols;
    if (put(t, pos, strlen(pos)) || put(t, last, ln) || put(t, "\033[K", 3)) return -1;
    fwrite(t->screen, 1, t->len, stdout);
    fflush(stdout);
    t->dirty = 0;
    return 0;
}
