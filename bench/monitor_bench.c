/* monitor_bench.c — does `shoal monitor` keep up with a large fleet? Its receive rate for N
 * vehicles published at 10 Hz (batch mode) over loopback, against a bare reader.
 *
 *   build/<dir>/bench/monitor_bench [--n N] [--seconds S] [--rate HZ] [--cli PATH] [--cli-b PATH]
 *   (defaults: N = 10 000 and 100 000, S = 5, HZ = 10, PATH = the shoal program next to bench/;
 *   the default run takes about a minute; --cli-b adds the rows plain-b and tty-b of a second
 *   shoal program, e.g. an older build, measured in the same run after each N's rows)
 *
 * This process publishes N states (VehicleStateArrays chunks of 4 096, the writer's default
 * reliable KEEP_LAST 1 per chunk) HZ (10) times a second of wall time for S seconds (a rate above
 * 10 offers more than a 10 Hz fleet would, to find what a reader can take), each snapshot a new simulated time,
 * on domain 227 with the embedded loopback configuration (CYCLONEDDS_URI is unset first). The
 * receiver, one at a time:
 *   bare   a child forked before any DDS entity here, with the subscription `shoal monitor`
 *          uses (best-effort, KEEP_LAST 1) and callbacks that only count (a batch chunk's
 *          states at once, unread): DDS's receive path;
 *   plain  `shoal monitor --stats` with its standard output not a terminal (the plain print
 *          every 2 s of the first 40 rows, into /dev/null);
 *   tty    the same on a pseudo-terminal of 120 x 40 (forkpty; this process reads the screen
 *          and throws it away): the operator's view, redrawn twice a second.
 * The monitors are started before the writer and stopped (SIGINT) 1 s after the last snapshot;
 * they report states received, their CPU time and their drawing time on standard error.
 *
 * Columns: states offered (N x snapshots); written (N x the snapshots the publisher's thread
 * wrote: on a loaded machine it replaces a snapshot it has not got to by the next); received,
 * and received per second of publishing; received / offered and received / written; the
 * receiver's CPU seconds over the row (discovery and the idle second included), as a share of
 * one core over the receiver's own wall time (CPU%), and per million states, and the monitor's
 * main thread's CPU per million states (its take, table and drawing; DDS's receive threads are
 * the rest; "-" for a program that does not print it); for tty the mean
 * time to draw one frame; the datagrams the kernel dropped over the row for a full socket
 * receive buffer (RcvbufErrors: in a private network namespace, this bench's own; a state lost
 * there is one the reader never saw). The machine is shared and has 2 cores: the publisher's own
 * threads compete with the receiver's.
 */
#define _GNU_SOURCE
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fleet/dds/shoal_dds.h"
#include "bench_common.h"

#define DOMAIN 227
#define CHUNK 4096

typedef struct {
    double seconds; /* 0 ends the child */
} bare_req;

typedef struct {
    uint64_t received;
    double cpu_s, wall_s;
} bare_rep;

static void count_state(void *user, const shoal_dds_state *s) {
    (void)s;
    ++*(uint64_t *)user;
}

static void count_chunk(void *user, const shoal_dds_chunk *c) {
    size_t kept = c->n;
    if (c->keep) {
        kept = 0;
        for (size_t k = 0; k < c->n; k++) kept += c->keep[k];
    }
    *(uint64_t *)user += kept;
}

/* The bare reader: per request, a subscription for `seconds`, then its count and CPU. */
static int bare_child(int rfd, int wfd) {
    shoal_dds_ctx *ctx = bench_dds_ctx(DOMAIN, "monitor_bench");
    if (!ctx) return 1;
    int ready = 1;
    if (write(wfd, &ready, sizeof ready) != sizeof ready) return 1;
    for (;;) {
        bare_req q;
        if (bench_read_full(rfd, &q, sizeof q, 600000) != 0 || q.seconds <= 0) break;
        shoal_dds_sub_def sd;
        shoal_dds_sub_def_default(&sd);
        shoal_dds_sub *sub = NULL;
        if (shoal_dds_sub_create(ctx, &sd, &sub, NULL) != SHOAL_OK) return 1;
        if (write(wfd, &ready, sizeof ready) != sizeof ready) return 1;
        uint64_t n = 0;
        const double c0 = bench_cpu_s(), t0 = bench_now_s();
        while (bench_now_s() - t0 < q.seconds)
            shoal_dds_sub_poll_chunks(sub, 0.05, count_state, count_chunk, NULL, &n, NULL, NULL,
                                      NULL);
        bare_rep p = {n, bench_cpu_s() - c0, bench_now_s() - t0};
        shoal_dds_sub_destroy(sub);
        if (write(wfd, &p, sizeof p) != sizeof p) break;
    }
    shoal_dds_ctx_destroy(ctx);
    return 0;
}

typedef struct {
    uint64_t states, frames;
    double cpu_s, draw_s, wall_s, main_s;
} mon_stats;

/* The --stats line of a monitor's standard error. */
static int read_stats(const char *path, mon_stats *st) {
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[1024];
    int ok = -1;
    while (fgets(line, sizeof line, f)) {
        const char *p = strstr(line, "stats: states ");
        unsigned long long n, fr;
        double wall, rate, cpu, draw;
        if (p && sscanf(p,
                        "stats: states %llu wall %lf s rate %lf states/s cpu %lf s drawing %lf "
                        "s in %llu frames",
                        &n, &wall, &rate, &cpu, &draw, &fr) == 6) {
            st->states = n, st->cpu_s = cpu, st->draw_s = draw, st->frames = fr;
            st->wall_s = wall;
            /* the main thread's CPU, where the program prints it (not an older build) */
            const char *mt = strstr(p, "main thread ");
            st->main_s = -1;
            if (mt && sscanf(mt, "main thread %lf s", &st->main_s) != 1) st->main_s = -1;
            ok = 0;
        }
    }
    fclose(f);
    return ok;
}

/* Offer `snaps` snapshots of n states at 10 Hz; while waiting, read and drop what fd (a pty
 * master, or -1) has. */
static double rate_hz = 10.0;

static uint32_t publish(shoal_dds_pub *pub, shoal_dds_state *states, uint32_t n, uint32_t snaps,
                        double *sim_t, int fd) {
    const double t0 = bench_now_s();
    char junk[65536];
    for (uint32_t k = 0; k < snaps; k++) {
        *sim_t += 0.1;
        for (uint32_t i = 0; i < n; i++) states[i].time_s = *sim_t;
        shoal_dds_pub_offer(pub, states, n, *sim_t, NULL);
        const double next = t0 + (k + 1) / rate_hz;
        for (double now = bench_now_s(); now < next; now = bench_now_s()) {
            int ms = (int)((next - now) * 1e3) + 1;
            if (fd >= 0) {
                struct pollfd pf = {fd, POLLIN, 0};
                if (poll(&pf, 1, ms) == 1 && read(fd, junk, sizeof junk) <= 0) fd = -1;
            } else {
                struct timespec ts = {0, (long)ms * 1000000L};
                nanosleep(&ts, NULL);
            }
        }
    }
    return snaps;
}

static int wait_matched(shoal_dds_pub *pub, int fd) {
    const double t0 = bench_now_s();
    char junk[65536];
    while (shoal_dds_pub_matched(pub) < 1 && bench_now_s() - t0 < 10.0) {
        struct pollfd pf = {fd, POLLIN, 0};
        if (fd >= 0 && poll(&pf, 1, 10) == 1)
            (void)!read(fd, junk, sizeof junk);
        else if (fd < 0) {
            struct timespec ts = {0, 10000000};
            nanosleep(&ts, NULL);
        }
    }
    /* a second more: the reader discovers the writer too, and the monitor sets up */
    for (double t1 = bench_now_s(); bench_now_s() - t1 < 1.0;) {
        struct pollfd pf = {fd, POLLIN, 0};
        if (fd >= 0 && poll(&pf, 1, 10) == 1)
            (void)!read(fd, junk, sizeof junk);
        else if (fd < 0) {
            struct timespec ts = {0, 10000000};
            nanosleep(&ts, NULL);
        }
    }
    return shoal_dds_pub_matched(pub) >= 1 ? 0 : -1;
}

/* Datagrams the kernel dropped because a UDP socket's receive buffer was full (RcvbufErrors of
 * /proc/net/snmp), or 0 if unreadable: counted for the network namespace, so in a private one
 * (unshare -n) they are this bench's. */
static unsigned long long udp_rcvbuf_errors(void) {
    FILE *f = fopen("/proc/net/snmp", "r");
    if (!f) return 0;
    char head[512], vals[512];
    unsigned long long got = 0;
    while (fgets(head, sizeof head, f) && fgets(vals, sizeof vals, f)) {
        if (strncmp(head, "Udp:", 4) || strncmp(vals, "Udp:", 4)) continue;
        /* the header names the columns; RcvbufErrors is the one wanted */
        char *hs = NULL, *vs = NULL;
        char *h = strtok_r(head, " \n", &hs), *v = strtok_r(vals, " \n", &vs);
        while (h && v) {
            if (!strcmp(h, "RcvbufErrors")) got = strtoull(v, NULL, 10);
            h = strtok_r(NULL, " \n", &hs);
            v = strtok_r(NULL, " \n", &vs);
        }
        break;
    }
    fclose(f);
    return got;
}

static unsigned long long drops_at_start;
static uint64_t published_at_start; /* the publisher's snapshots written, at the row's start */
static shoal_dds_pub *row_pub;

static uint64_t pub_published(shoal_dds_pub *pub) {
    shoal_dds_pub_stats st;
    shoal_dds_pub_stats_get(pub, &st);
    return st.published;
}

static void row_start(shoal_dds_pub *pub) {
    row_pub = pub;
    drops_at_start = udp_rcvbuf_errors();
    published_at_start = pub_published(pub);
}

static void row(const char *mode, uint32_t n, uint64_t offered, uint64_t got, double seconds,
                double cpu, double wall, double main_s, double draw_ms) {
    char d[16] = "-", ms[16] = "-";
    if (draw_ms >= 0) snprintf(d, sizeof d, "%.1f", draw_ms);
    if (main_s >= 0 && got) snprintf(ms, sizeof ms, "%.2f", main_s / ((double)got / 1e6));
    const unsigned long long drops = udp_rcvbuf_errors() - drops_at_start;
    const uint64_t written = (pub_published(row_pub) - published_at_start) * n;
    printf("%-7s %7u %10llu %10llu %10llu %11.0f %7.1f%% %7.1f%% %8.2f %6.1f%% %10.2f %10s "
           "%9s %9llu\n",
           mode, n, (unsigned long long)offered, (unsigned long long)written,
           (unsigned long long)got, (double)got / seconds,
           offered ? 100.0 * (double)got / (double)offered : 0.0,
           written ? 100.0 * (double)got / (double)written : 0.0, cpu,
           wall > 0 ? 100.0 * cpu / wall : 0.0, got ? cpu / ((double)got / 1e6) : 0.0, ms, d,
           drops);
    fflush(stdout);
}

int main(int argc, char **argv) {
    uint32_t sizes[2] = {10000, 100000}, nsizes = 2;
    double seconds = 5;
    char cli[PATH_MAX] = "", cli_b[PATH_MAX] = "";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--n") && i + 1 < argc) {
            sizes[0] = (uint32_t)strtoul(argv[++i], NULL, 10), nsizes = 1;
        } else if (!strcmp(argv[i], "--seconds") && i + 1 < argc) {
            seconds = strtod(argv[++i], NULL);
        } else if (!strcmp(argv[i], "--rate") && i + 1 < argc) {
            rate_hz = strtod(argv[++i], NULL);
        } else if (!strcmp(argv[i], "--cli") && i + 1 < argc) {
            snprintf(cli, sizeof cli, "%s", argv[++i]);
        } else if (!strcmp(argv[i], "--cli-b") && i + 1 < argc) {
            snprintf(cli_b, sizeof cli_b, "%s", argv[++i]);
        } else {
            fprintf(stderr, "usage: monitor_bench [--n N] [--seconds S] [--rate HZ] [--cli PATH] "
                            "[--cli-b PATH]\n");
            return 2;
        }
    }
    if (!cli[0]) { /* build/<dir>/bench/monitor_bench -> build/<dir>/shoal */
        char self[PATH_MAX - 16];
        ssize_t k = readlink("/proc/self/exe", self, sizeof self - 1);
        if (k <= 0) return 1;
        self[k] = '\0';
        char *slash = strrchr(self, '/');
        if (slash) *slash = '\0';
        snprintf(cli, sizeof cli, "%s/../shoal", self);
    }
    if (access(cli, X_OK) != 0) {
        fprintf(stderr, "monitor_bench: no shoal program at %s (--cli PATH)\n", cli);
        return 1;
    }
    if (cli_b[0] && access(cli_b, X_OK) != 0) {
        fprintf(stderr, "monitor_bench: no shoal program at %s (--cli-b PATH)\n", cli_b);
        return 1;
    }
    if (seconds < 1 || seconds > 600) seconds = 5;
    if (!(rate_hz >= 1 && rate_hz <= 1000)) rate_hz = 10;
    unsetenv("CYCLONEDDS_URI");
    bench_reader bare; /* before any DDS entity exists here */
    if (bench_fork_reader(bare_child, "monitor_bench: the bare reader", &bare) != 0) return 1;
    int ready = 0;
    shoal_dds_ctx *ctx = bench_dds_ctx(DOMAIN, "monitor_bench");
    if (!ctx) return 1;
    uint32_t nmax = sizes[nsizes - 1] > sizes[0] ? sizes[nsizes - 1] : sizes[0];
    shoal_dds_state *states = calloc(nmax, sizeof *states);
    if (!states) return 1;
    for (uint32_t i = 0; i < nmax; i++) {
        states[i].id = i;
        states[i].quat[0] = 1;
        states[i].pos_m[0] = i;
        states[i].pos_m[2] = 10;
        states[i].nu[0] = 1.5;
        states[i].altitude_m = -1;
        states[i].mission = SHOAL_DDS_MISSION_RUNNING;
        snprintf(states[i].config, sizeof states[i].config, "starfish_ctd");
    }
    char errpath[] = "/tmp/shoal-monitor-bench-XXXXXX";
    int efd = mkstemp(errpath);
    if (efd < 0) return 1;
    close(efd);
    printf("monitor_bench: %g s at %g Hz per row, arrays chunks of %d, loopback domain %d; load "
           "average at start %.2f\n",
           seconds, rate_hz, CHUNK, DOMAIN, bench_loadavg());
    printf("%-7s %7s %10s %10s %10s %11s %8s %8s %8s %7s %10s %10s %9s %9s\n", "reader", "N",
           "offered", "written", "received", "states/s", "share", "of wrtn", "cpu s", "CPU%",
           "cpu s/1e6", "main s/1e6", "frame ms", "udp drops");
    const uint32_t snaps = (uint32_t)(seconds * rate_hz + 0.5);
    double sim_t = 0;
    int rc = 0;
    for (uint32_t z = 0; z < nsizes && !rc; z++) {
        const uint32_t n = sizes[z];
        shoal_dds_pub_def pd;
        shoal_dds_pub_def_default(&pd);
        pd.mode = SHOAL_DDS_MODE_BATCH;
        pd.chunk = CHUNK;
        pd.capacity = n;
        pd.rate_hz = 0;
        pd.fleet = "bench";
        shoal_dds_pub *pub = NULL;
        shoal_error err;
        if (shoal_dds_pub_create(ctx, &pd, &pub, &err) != SHOAL_OK) {
            fprintf(stderr, "monitor_bench: %s\n", err.msg);
            rc = 1;
            break;
        }
        const uint64_t offered = (uint64_t)n * snaps;
        /* bare */
        bare_req q = {seconds + 2.0};
        if (write(bare.to_child, &q, sizeof q) != sizeof q ||
            bench_read_full(bare.from_child, &ready, sizeof ready, 10000) != 0 ||
            wait_matched(pub, -1)) {
            fprintf(stderr, "monitor_bench: the bare reader did not match\n");
            rc = 1;
        }
        if (!rc) {
            row_start(pub);
            publish(pub, states, n, snaps, &sim_t, -1);
            bare_rep p;
            if (bench_read_full(bare.from_child, &p, sizeof p, 60000) != 0)
                rc = 1;
            else
                row("bare", n, offered, p.received, seconds, p.cpu_s, p.wall_s, -1, -1);
        }
        /* the monitor, plain and on a terminal */
        for (int run = 0; run < (cli_b[0] ? 4 : 2) && !rc; run++) {
            const int tty = run & 1;
            const char *prog = run < 2 ? cli : cli_b;
            fflush(stdout);
            int master = -1;
            pid_t pid;
            struct winsize ws = {40, 120, 0, 0};
            pid = tty ? forkpty(&master, NULL, NULL, &ws) : fork();
            if (pid < 0) {
                rc = 1;
                break;
            }
            if (pid == 0) {
                int fe = open(errpath, O_WRONLY | O_TRUNC);
                int fo = tty ? -1 : open("/dev/null", O_WRONLY);
                if (fe < 0) _exit(126);
                dup2(fe, 2);
                if (fo >= 0) dup2(fo, 1);
                char dom[16];
                snprintf(dom, sizeof dom, "%d", DOMAIN);
                execl(prog, prog, "monitor", "--domain", dom, "--stats", (char *)NULL);
                _exit(127);
            }
            if (wait_matched(pub, master)) {
                fprintf(stderr, "monitor_bench: the monitor did not match\n");
                kill(pid, SIGKILL);
                waitpid(pid, NULL, 0);
                rc = 1;
                break;
            }
            row_start(pub);
            publish(pub, states, n, snaps, &sim_t, master);
            /* a second for the last snapshot to arrive, then Ctrl-C */
            const double t1 = bench_now_s();
            char junk[65536];
            while (bench_now_s() - t1 < 1.0) {
                struct pollfd pf = {master, POLLIN, 0};
                if (master >= 0 && poll(&pf, 1, 10) == 1)
                    (void)!read(master, junk, sizeof junk);
                else if (master < 0) {
                    struct timespec ts = {0, 10000000};
                    nanosleep(&ts, NULL);
                }
            }
            kill(pid, SIGINT);
            int st = 0;
            for (;;) { /* drain the pty while it exits */
                if (waitpid(pid, &st, WNOHANG) == pid) break;
                struct pollfd pf = {master, POLLIN, 0};
                if (master >= 0 && poll(&pf, 1, 10) == 1) {
                    if (read(master, junk, sizeof junk) <= 0) master = (close(master), -1);
                } else if (master < 0) {
                    struct timespec ts = {0, 10000000};
                    nanosleep(&ts, NULL);
                }
            }
            if (master >= 0) close(master);
            mon_stats ms;
            memset(&ms, 0, sizeof ms);
            if (read_stats(errpath, &ms) != 0) {
                fprintf(stderr, "monitor_bench: no stats from the monitor (%s)\n", errpath);
                rc = 1;
                break;
            }
            static const char *const label[4] = {"plain", "tty", "plain-b", "tty-b"};
            row(label[run], n, offered, ms.states, seconds, ms.cpu_s, ms.wall_s, ms.main_s,
                tty && ms.frames ? 1e3 * ms.draw_s / (double)ms.frames : -1);
        }
        shoal_dds_pub_destroy(pub);
    }
    bare_req end = {0};
    bench_reader_end(&bare, &end, sizeof end);
    unlink(errpath);
    free(states);
    shoal_dds_ctx_destroy(ctx);
    return rc;
}
