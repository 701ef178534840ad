/* bench_common.h — what the benchmarks share: clocks, a bounded read from a pipe, a reader
 * process forked with its pipes, and the fleets
 * of the fleet tests (the five StarFish configurations of vehicle/, flying the dive-and-turn
 * schedule), and with fleet/dds/shoal_dds.h included first, a loopback DDS context.
 * Header-only: each benchmark is one program. */
#ifndef SHOAL_BENCH_COMMON_H
#define SHOAL_BENCH_COMMON_H

#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fleet/shoal_fleet.h"

static inline double bench_now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double bench_cpu_s(void) { /* this process, every thread */
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The 1-minute load average (/proc/loadavg), or −1: how shared the machine was. */
static inline double bench_loadavg(void) {
    double l = -1;
    FILE *fp = fopen("/proc/loadavg", "r");
    if (fp) {
        if (fscanf(fp, "%lf", &l) != 1) l = -1;
        fclose(fp);
    }
    return l;
}

/* Read exactly n bytes from fd, waiting at most timeout_ms for each chunk. 0 ok, −1 otherwise. */
static inline int bench_read_full(int fd, void *buf, size_t n, int timeout_ms) {
    char *p = buf;
    while (n) {
        struct pollfd pf = {fd, POLLIN, 0};
        if (poll(&pf, 1, timeout_ms) != 1) return -1;
        ssize_t k = read(fd, p, n);
        if (k <= 0) return -1;
        p += k, n -= (size_t)k;
    }
    return 0;
}

/* The five configurations (run from the repository root) and their control schemes in a mixed
 * fleet: LQR / PID / feedback linearisation / LQR / PID. */
typedef struct bench_vehicles {
    shoal_vehicle_def def[5];
    shoal_ctrl_scheme scheme[5];
} bench_vehicles;

/* Load them; on failure print the error under prog's name and return −1. */
static inline int bench_vehicles_load(bench_vehicles *bv, const char *prog) {
    static const char *const files[5] = {"vehicle/starfish_ctd.yaml",
                                         "vehicle/starfish_sidescan.yaml",
                                         "vehicle/starfish_sonar.yaml",
                                         "vehicle/starfish_long.yaml",
                                         "vehicle/starfish_modem.yaml"};
    const shoal_ctrl_scheme schemes[5] = {SHOAL_CTRL_LQR, SHOAL_CTRL_PID, SHOAL_CTRL_FL,
                                          SHOAL_CTRL_LQR, SHOAL_CTRL_PID};
    shoal_error err;
    char buf[1024];
    for (int k = 0; k < 5; k++) {
        bv->scheme[k] = schemes[k];
        if (shoal_vehicle_def_load(files[k], &bv->def[k], &err)) {
            fprintf(stderr, "%s: %s (run from the repository root)\n", prog,
                    shoal_error_format(&err, buf, sizeof buf));
            return -1;
        }
    }
    return 0;
}

/* The dive-and-turn of the tests: start at 2 m, 1.5 m/s; 5 m; +90° at 20 s. 32 columns. */
static inline void bench_entry(shoal_fleet_entry *e, const bench_vehicles *bv, int k,
                               unsigned count, shoal_ctrl_scheme scheme) {
    memset(e, 0, sizeof *e);
    shoal_fleet_entry_default(e);
    e->vehicle = bv->def[k];
    e->count = count;
    for (int l = 0; l < SHOAL_CTRL_NLOOP; l++) e->control.scheme[l] = scheme;
    e->start.origin_m[0] = 1000.0 * k;
    e->start.origin_m[2] = 2.0;
    e->start.columns = 32;
    e->start.heading_rad = 0.3 * k;
    e->mission.schedule.n = 2;
    e->mission.schedule.sp[0] = (shoal_ctrl_setpoint){1.5, 5.0, 0.3 * k};
    e->mission.schedule.t_s[1] = 20.0;
    e->mission.schedule.sp[1] = (shoal_ctrl_setpoint){1.5, 5.0, 0.3 * k + 1.5707963267948966};
}

/* n vehicles: uniform (n × starfish_ctd, LQR) or mixed (the five, as evenly as n allows, each
 * with its scheme), control every `every` steps, on `threads` threads. Exits on failure. */
static inline shoal_fleet *bench_fleet(const bench_vehicles *bv, int mixed, size_t n,
                                       unsigned every, unsigned threads, const char *prog) {
    static shoal_fleet_entry e[5];
    shoal_fleet_def def;
    shoal_fleet_def_default(&def);
    def.control_every = every;
    def.threads = threads;
    if (!mixed) {
        bench_entry(&e[0], bv, 0, (unsigned)n, SHOAL_CTRL_LQR);
        def.nentries = 1;
    } else {
        size_t left = n;
        const size_t k = n < 5 ? n : 5;
        for (size_t i = 0; i < k; i++) {
            const size_t c = left / (k - i);
            bench_entry(&e[i], bv, (int)i, (unsigned)c, bv->scheme[i]);
            left -= c;
        }
        def.nentries = k;
    }
    def.entries = e;
    shoal_fleet *f = NULL;
    shoal_error err;
    char buf[1024];
    if (shoal_fleet_create(&def, &f, &err)) {
        fprintf(stderr, "%s: %s\n", prog, shoal_error_format(&err, buf, sizeof buf));
        exit(1);
    }
    return f;
}

/* A reader in a process of its own, talking to this one over two pipes. */
typedef struct bench_reader {
    pid_t pid;
    int to_child;   /* requests: the parent writes, child_fn's rfd reads */
    int from_child; /* replies: child_fn's wfd writes, the parent reads */
} bench_reader;

/* Fork a reader before any DDS entity exists in this process (Cyclone's threads would not be in
 * the child): the child runs child_fn(rfd, wfd), which writes one int on wfd once it is ready,
 * and exits with its return value. The parent waits at most 10 s for that int. 0, or -1 with
 * "<name> did not start" on standard error (the child is then reaped). */
static inline int bench_fork_reader(int (*child_fn)(int rfd, int wfd), const char *name,
                                    bench_reader *r) {
    int down[2], up[2];
    if (pipe(down)) return -1;
    if (pipe(up)) {
        close(down[0]);
        close(down[1]);
        return -1;
    }
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        close(down[1]);
        close(up[0]);
        _exit(child_fn(down[0], up[1]));
    }
    close(down[0]);
    close(up[1]);
    r->pid = pid;
    r->to_child = down[1];
    r->from_child = up[0];
    int ready = 0;
    if (bench_read_full(r->from_child, &ready, sizeof ready, 10000) != 0) {
        fprintf(stderr, "%s did not start\n", name);
        close(r->to_child);
        close(r->from_child);
        waitpid(pid, NULL, 0);
        return -1;
    }
    return 0;
}

/* Send the reader its last request (`end`, n bytes, which child_fn takes as the end) and reap
 * it. */
static inline void bench_reader_end(bench_reader *r, const void *end, size_t n) {
    (void)!write(r->to_child, end, n);
    waitpid(r->pid, NULL, 0);
    close(r->to_child);
    close(r->from_child);
}

#ifdef SHOAL_DDS_H
/* A DDS context on `domain` with shoal's embedded loopback configuration, whatever the
 * environment says (env_uri NULL); NULL with the error printed under prog's name. */
static inline shoal_dds_ctx *bench_dds_ctx(unsigned domain, const char *prog) {
    shoal_dds_ctx_def def;
    shoal_dds_ctx_def_default(&def);
    def.domain_id = domain;
    shoal_dds_ctx *ctx = NULL;
    shoal_error err;
    if (shoal_dds_ctx_create(&def, &ctx, &err) != SHOAL_OK) {
        char buf[1024];
        fprintf(stderr, "%s: %s\n", prog, shoal_error_format(&err, buf, sizeof buf));
        return NULL;
    }
    return ctx;
}
#endif

#endif
