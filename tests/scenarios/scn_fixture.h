/* scn_fixture.h — what the scenario tests share: run the `shoal` binary (env SHOAL_CLI) on a
 * scenario into a fresh temporary folder, and read the summary.json it leaves (jansson). Tests
 * run from the repository root, so scenario paths are tests/data/scenarios/... and scenarios/... */
#ifndef SCN_FIXTURE_H
#define SCN_FIXTURE_H

#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "shoal_test.h"

static inline const char *scn_cli(void) {
    const char *c = getenv("SHOAL_CLI");
    if (!c || !c[0]) {
        fprintf(stderr, "SHOAL_CLI is not set (run through ctest)\n");
        exit(1);
    }
    return c;
}

/* A fresh temporary folder; *dir gets its path. */
static inline void scn_tmpdir(char *dir, size_t n, const char *tag) {
    snprintf(dir, n, "/tmp/shoal-scn-%s-XXXXXX", tag);
    if (!mkdtemp(dir)) {
        fprintf(stderr, "mkdtemp: %s\n", strerror(errno));
        exit(1);
    }
}

/* Start `shoal ARGS...` (NULL-terminated) with stdout and stderr into DIR/NAME.out, .err; returns
 * the pid. CYCLONEDDS_URI is unset for it: a run on DDS uses the embedded loopback configuration
 * (or the --dds-config the test gives), as the tests' own monitors do. */
static inline pid_t scn_spawn(const char *dir, const char *name, const char *const *args) {
    char out[1200], errf[1200];
    snprintf(out, sizeof out, "%s/%s.out", dir, name);
    snprintf(errf, sizeof errf, "%s/%s.err", dir, name);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "fork: %s\n", strerror(errno));
        exit(1);
    }
    if (pid == 0) {
        int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(errf, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0) _exit(126);
        dup2(fo, 1);
        dup2(fe, 2);
        unsetenv("CYCLONEDDS_URI");
        const char *argv[40];
        size_t k = 0;
        argv[k++] = scn_cli();
        for (size_t i = 0; args[i] && k < 39; i++) argv[k++] = args[i];
        argv[k] = NULL;
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    return pid;
}

/* The exit status of pid (128 + signal if killed). */
static inline int scn_wait(pid_t pid) {
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/* Seconds of CLOCK_MONOTONIC. */
static inline double scn_now_s(void) {
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)now.tv_sec + 1e-9 * (double)now.tv_nsec;
}

/* Wait for pid until the deadline (s of CLOCK_MONOTONIC, scn_now_s: one deadline can bound several
 * processes); kill it past that. Exit status (128 + signal if killed by one), or -1 if it had to
 * be killed. */
static inline int scn_wait_until(pid_t pid, double deadline_s) {
    for (;;) {
        int st = 0;
        if (waitpid(pid, &st, WNOHANG) == pid)
            return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        if (scn_now_s() > deadline_s) break;
        struct timespec ts = {0, 50000000L};
        nanosleep(&ts, NULL);
    }
    kill(pid, SIGKILL);
    scn_wait(pid);
    return -1;
}

/* Wait for pid at most limit_s of wall time; kill it past that. */
static inline int scn_wait_bounded(pid_t pid, double limit_s) {
    return scn_wait_until(pid, scn_now_s() + limit_s);
}

static inline int scn_run(const char *dir, const char *name, const char *const *args) {
    return scn_wait(scn_spawn(dir, name, args));
}

/* The whole of a small text file (caller frees), or NULL. */
static inline char *scn_slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    if (b) b[n] = 0;
    fclose(f);
    return b;
}

/* Print what a failed run said, for the test log. */
static inline void scn_show(const char *dir, const char *name) {
    char p[1200];
    for (int k = 0; k < 2; k++) {
        snprintf(p, sizeof p, "%s/%s.%s", dir, name, k ? "err" : "out");
        char *t = scn_slurp(p);
        if (t) fprintf(stderr, "--- %s\n%s\n", p, t);
        free(t);
    }
}

static inline json_t *scn_summary(const char *out_dir) {
    char p[1400];
    snprintf(p, sizeof p, "%s/summary.json", out_dir);
    json_error_t e;
    json_t *j = json_load_file(p, 0, &e);
    if (!j) fprintf(stderr, "%s: %s (line %d)\n", p, e.text, e.line);
    return j;
}

/* The element of array key whose field `field` equals value, or NULL. */
static inline json_t *scn_find(json_t *root, const char *key, const char *field,
                               const char *value) {
    json_t *a = json_object_get(root, key);
    size_t i;
    json_t *it;
    json_array_foreach(a, i, it) {
        const char *v = json_string_value(json_object_get(it, field));
        if (v && !strcmp(v, value)) return it;
    }
    return NULL;
}

/* A number field (NaN when absent or null). */
static inline double scn_num(json_t *o, const char *field) {
    json_t *v = json_object_get(o, field);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

static inline const char *scn_str(json_t *o, const char *field) {
    const char *s = json_string_value(json_object_get(o, field));
    return s ? s : "";
}

/* Run a scenario into DIR/out and return its summary (NULL on failure, with the run's output
 * shown). extra: more arguments (NULL-terminated, may be NULL). */
static inline json_t *scn_run_summary(const char *dir, const char *scenario,
                                      const char *const *extra) {
    char out[1200];
    snprintf(out, sizeof out, "%s/out", dir);
    const char *args[40] = {"run", scenario, "-o", out, "--no-plots"};
    size_t k = 5;
    for (size_t i = 0; extra && extra[i] && k < 39; i++) args[k++] = extra[i];
    args[k] = NULL;
    const int rc = scn_run(dir, "run", args);
    if (rc != 0) {
        fprintf(stderr, "shoal run %s: exit %d\n", scenario, rc);
        scn_show(dir, "run");
        return NULL;
    }
    return scn_summary(out);
}

/* A variant of a scenario in tests/data/scenarios: its text with `from` replaced by `to` (once;
 * from NULL: unchanged), written to DIR/NAME, the relative "../../../" paths to the repository
 * made absolute so it still finds its vehicles. Returns 0 on success. */
static inline int scn_variant(const char *src, const char *dir, const char *name, const char *from,
                              const char *to, char *out, size_t n) {
    char *t = scn_slurp(src), cwd[1024];
    if (!t || !getcwd(cwd, sizeof cwd)) {
        free(t);
        return -1;
    }
    snprintf(out, n, "%s/%s", dir, name);
    FILE *f = fopen(out, "w");
    if (!f) {
        free(t);
        return -1;
    }
    const char *p = t;
    int replaced = from == NULL;
    while (*p) {
        if (!replaced && !strncmp(p, from, strlen(from))) {
            fputs(to, f);
            p += strlen(from);
            replaced = 1;
        } else if (!strncmp(p, "../../../", 9)) {
            fprintf(f, "%s/", cwd);
            p += 9;
        } else {
            fputc(*p++, f);
        }
    }
    fclose(f);
    free(t);
    return replaced ? 0 : -1;
}

/* state.csv's columns (runlog.c): t_s, id, x_m, y_m, z_m, ..., depth_d_m (19), heading_d_deg (20),
 * thrust_N, state, result. Vehicle id's rows of OUT/state.csv: the last one into last[] and the
 * range of its depth setpoint over all of them into *zd_min, *zd_max. Returns the rows seen. */
#define SCN_STATE_COLS 24
static inline int scn_state_rows(const char *out, int id, double last[SCN_STATE_COLS],
                                 double *zd_min, double *zd_max) {
    char p[1400], line[1024];
    snprintf(p, sizeof p, "%s/state.csv", out);
    FILE *f = fopen(p, "r");
    if (!f) return 0;
    int rows = 0;
    *zd_min = INFINITY;
    *zd_max = -INFINITY;
    if (!fgets(line, sizeof line, f)) line[0] = 0; /* header */
    while (fgets(line, sizeof line, f)) {
        double col[SCN_STATE_COLS];
        char *q = line;
        int k = 0;
        for (; k < SCN_STATE_COLS && q; k++) {
            col[k] = strtod(q, NULL);
            q = strchr(q, ',');
            if (q) q++;
        }
        if (k < SCN_STATE_COLS || (int)col[1] != id) continue;
        rows++;
        memcpy(last, col, sizeof col);
        if (col[19] < *zd_min) *zd_min = col[19];
        if (col[19] > *zd_max) *zd_max = col[19];
    }
    fclose(f);
    return rows;
}

/* Lines of text holding `what` (and `prefix` too, unless NULL). */
static inline int scn_count_lines(const char *text, const char *what, const char *prefix) {
    int c = 0;
    for (const char *l = text; l && *l;) {
        const char *e = strchr(l, '\n');
        size_t n = e ? (size_t)(e - l) : strlen(l);
        char buf[1024];
        if (n >= sizeof buf) n = sizeof buf - 1;
        memcpy(buf, l, n);
        buf[n] = 0;
        if (strstr(buf, what) && (!prefix || strstr(buf, prefix))) c++;
        l = e ? e + 1 : NULL;
    }
    return c;
}

/* `shoal command ARGS --domain D` through the shell (popen), with the embedded loopback
 * configuration (CYCLONEDDS_URI unset); its output goes to stderr. Its exit status. */
static inline int scn_cli_command(const char *args, unsigned domain) {
    char cmd[600];
    snprintf(cmd, sizeof cmd,
             "unset CYCLONEDDS_URI; exec \"$SHOAL_CLI\" command %s --domain %u --timeout 8 2>&1",
             args, domain);
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    char line[512];
    while (fgets(line, sizeof line, p)) fprintf(stderr, "  shoal command %s: %s", args, line);
    const int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* rm -r of a test folder (only what the tests make: plain files and folders). */
static inline void scn_rmtree(const char *dir) {
    char cmd[1300];
    if (strncmp(dir, "/tmp/shoal-scn-", 15) != 0 && strncmp(dir, "/dev/shm/shoal-scn-", 19) != 0)
        return;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

#ifdef SHOAL_DDS_H
/* The DDS command tests' run: `count` starfish_long vehicles of group `group` in a line 30 m
 * apart at 5 m depth, each running 2 km north, for duration_s, publishing at 2 Hz on domain
 * (scenario DIR/NAME.yaml, output in out = DIR/out), run as `shoal run … --rate 8` (*run), and a
 * monitor's context and subscriber on that domain with the embedded loopback configuration
 * (*ctx, *sub). The run is given 0.3 s to start. */
static inline void scn_dds_line_run(const char *dir, const char *name, const char *group,
                                    unsigned count, double duration_s, unsigned domain, char *out,
                                    size_t nout, shoal_dds_ctx **ctx, shoal_dds_sub **sub,
                                    pid_t *run) {
    char path[1400], cwd[1024];
    REQUIRE(getcwd(cwd, sizeof cwd) != NULL, "the working directory (the repository root)");
    snprintf(out, nout, "%s/out", dir);
    snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
    FILE *f = fopen(path, "w");
    REQUIRE(f != NULL, "write the scenario");
    fprintf(f,
            "scenario: %s\nseed: 1\nduration_s: %g\nguidance_rate_hz: 5\n"
            "groups:\n  - name: %s\n    vehicle: %s/vehicle/starfish_long.yaml\n    count: %u\n"
            "    placement: {line: {origin_m: [0, 0, 5], spacing_m: 30, bearing_deg: 90}}\n"
            "    mission: {type: waypoints, relative: true, waypoints: [[2000, 0]], depth_m: 5}\n"
            "output: {dds: {rate_hz: 2, domain: %u}}\n",
            name, duration_s, group, cwd, count, domain);
    fclose(f);
    shoal_dds_ctx_def cd;
    shoal_dds_ctx_def_default(&cd);
    cd.domain_id = domain; /* env_uri NULL: the embedded loopback configuration */
    shoal_error err;
    REQUIRE(!shoal_dds_ctx_create(&cd, ctx, &err), "a loopback DDS context");
    shoal_dds_sub_def sd;
    shoal_dds_sub_def_default(&sd);
    REQUIRE(!shoal_dds_sub_create(*ctx, &sd, sub, &err), "a monitor on the domain");
    const char *run_args[] = {"run", path, "-o", out, "--no-plots", "--rate", "8", NULL};
    *run = scn_spawn(dir, "run", run_args);
    struct timespec moment = {0, 300000000};
    nanosleep(&moment, NULL);
}
#endif

/* The run of scn is refused with exit 1, its message starting `shoal: FILE:LINE:COLUMN: ` (file
 * = at, the scenario unless the error is in another file) and holding says; nothing written. */
static inline void scn_refused(const char *dir, const char *scn, const char *at, int line,
                               int column, const char *says) {
    char out[400], errf[1400], want[1600];
    snprintf(out, sizeof out, "%s/out_bad", dir);
    const char *args[] = {"run", scn, "-o", out, "--no-plots", NULL};
    CHECK_ABS(scn_run(dir, "bad", args), 1, 0, "refused with exit 1");
    snprintf(errf, sizeof errf, "%s/bad.err", dir);
    char *e = scn_slurp(errf);
    snprintf(want, sizeof want, "shoal: %s:%d:%d: ", at ? at : scn, line, column);
    const int where = e && strstr(e, want) == e, ok = e && strstr(e, says);
    CHECK(where, "error starts with file:line:column");
    CHECK(ok, "error names the field");
    if (!where || !ok) fprintf(stderr, "  want '%s...%s', got '%s'\n", want, says, e ? e : "");
    free(e);
    struct stat st;
    char sj[1400];
    snprintf(sj, sizeof sj, "%s/summary.json", out);
    CHECK(stat(sj, &st) != 0, "nothing written");
}

#endif
