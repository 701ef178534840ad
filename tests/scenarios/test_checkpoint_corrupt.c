/* test_checkpoint_corrupt.c — a damaged checkpoint is refused, never resumed to another state,
 * and a refused resume leaves the logs as they were. In-process (shoal_scn_run with resume, the
 * library's reader), so thousands of resumes stay fast.
 *
 * The reference: tests/data/scenarios/checkpoint_mix.yaml with its seabed voxels 8 m instead of
 * 2 m (building the OctoMap is most of a resume's cost, and phase 2 below builds ~800 runs), run
 * for 50 s, checkpointing every 45 s (one checkpoint at 45 s, after the reconfiguration at 40 s,
 * with a coverage grid, messages in flight and LQR integrators in it). Then, on copies of that
 * folder:
 *   1. every byte of checkpoint.bin with one bit flipped (bit k mod 8 of byte k): each resume
 *      must refuse, leaving state.csv and events.csv byte for byte as they were, or end in the
 *      uninterrupted run's state.csv and events.csv;
 *   2. 8 bytes of 0xFF at every 8-byte offset, and the checksum recomputed (a file made by hand,
 *      not damaged): each resume must refuse or run to the end — no crash, no hang — and a
 *      refusal leaves the logs untouched;
 *   3. the reproducers: a step of 2^62 and a format-1 file (no checksum) are refused by name, and
 *      so are a format-2 file (no fleet snapshot) and a format-3 file (a follower's state in every
 *      vehicle's record), with the format this shoal reads.
 */
#include "scn_fixture.h"

#include <xxhash.h>

#include "scenarios/shoal_scenario.h"

static const char *const SRC = "tests/data/scenarios/checkpoint_mix.yaml";

static double cpu_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct blob {
    unsigned char *p;
    size_t n;
} blob;

static blob read_blob(const char *path) {
    blob b = {NULL, 0};
    FILE *f = fopen(path, "rb");
    if (!f) return b;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    b.p = malloc(n > 0 ? (size_t)n : 1);
    if (b.p && fread(b.p, 1, (size_t)n, f) == (size_t)n) b.n = (size_t)n;
    fclose(f);
    return b;
}

static int write_blob(const char *path, const unsigned char *p, size_t n) {
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    const int ok = fwrite(p, 1, n, f) == n;
    return fclose(f) == 0 && ok ? 0 : -1;
}

static int same_file(const char *path, const blob *want) {
    blob got = read_blob(path);
    const int same = got.p && got.n == want->n && !memcmp(got.p, want->p, want->n);
    free(got.p);
    return same;
}

/* The checkpoint format's tail: the XXH64 of every byte before it, little-endian. */
static void reseal(unsigned char *p, size_t n) {
    const uint64_t h = XXH64(p, n - 8, 0);
    for (int k = 0; k < 8; k++) p[n - 8 + (size_t)k] = (unsigned char)(h >> (8 * k));
}

typedef struct ref {
    char dir[1400];
    blob ck, state, events; /* the checkpoint; the logs of the whole run */
} ref;

/* Folder dir gets the uninterrupted run's logs and checkpoint bytes ck (n). */
static void stage(const ref *r, const char *dir, const unsigned char *ck, size_t n) {
    char p[1500];
    snprintf(p, sizeof p, "%s/checkpoint.bin", dir);
    REQUIRE(write_blob(p, ck, n) == 0, "write the checkpoint copy");
    snprintf(p, sizeof p, "%s/state.csv", dir);
    REQUIRE(write_blob(p, r->state.p, r->state.n) == 0, "write the state log copy");
    snprintf(p, sizeof p, "%s/events.csv", dir);
    REQUIRE(write_blob(p, r->events.p, r->events.n) == 0, "write the events log copy");
}

/* Resume dir in-process: 0 if it resumed, else the status; err gets the message. */
static shoal_status resume(const char *dir, shoal_error *err) {
    shoal_scn_run_opts o;
    shoal_scn_run_opts_default(&o);
    o.out_dir = dir;
    o.resume = 1;
    o.plots = 0;
    shoal_scn_result res;
    return shoal_scn_run(NULL, &o, &res, err);
}

/* Both logs of dir equal the uninterrupted run's (after a resume, or untouched after a refusal:
 * the copies staged were the whole run's). */
static int logs_equal(const ref *r, const char *dir) {
    char p[1500], q[1500];
    snprintf(p, sizeof p, "%s/state.csv", dir);
    snprintf(q, sizeof q, "%s/events.csv", dir);
    return same_file(p, &r->state) && same_file(q, &r->events);
}

int main(void) {
    /* Accepted resumes print their summaries; the test's own report goes to stderr. */
    if (!freopen("/dev/null", "w", stdout)) return 1;
    /* On a memory file system where there is one: each accepted resume writes its summary with
     * fsync (shoal_write_file_atomic), which a disk makes slow a thousand times over. */
    char tmp[256];
    snprintf(tmp, sizeof tmp, "/dev/shm/shoal-scn-ckcorrupt-XXXXXX");
    if (!mkdtemp(tmp)) scn_tmpdir(tmp, sizeof tmp, "ckcorrupt");
    char src[1400];
    REQUIRE(!scn_variant(SRC, tmp, "mix8.yaml", "resolution_m: 2.0", "resolution_m: 8.0", src,
                         sizeof src),
            "the coarse-seabed copy of the scenario");
    ref r;
    snprintf(r.dir, sizeof r.dir, "%s/a", tmp);
    shoal_error err;
    shoal_scn_run_opts o;
    shoal_scn_run_opts_default(&o);
    o.out_dir = r.dir;
    o.duration_s = 50.0;
    o.checkpoint_every_s = 45.0;
    o.plots = 0;
    shoal_scn_result res;
    REQUIRE(shoal_scn_run(src, &o, &res, &err) == SHOAL_OK, "the uninterrupted run");
    char p[1500];
    snprintf(p, sizeof p, "%s/checkpoint.bin", r.dir);
    r.ck = read_blob(p);
    snprintf(p, sizeof p, "%s/state.csv", r.dir);
    r.state = read_blob(p);
    snprintf(p, sizeof p, "%s/events.csv", r.dir);
    r.events = read_blob(p);
    REQUIRE(r.ck.n > 64 && r.state.n > 0 && r.events.n > 0, "a checkpoint and two logs");
    fprintf(stderr, "  checkpoint: %zu bytes\n", r.ck.n);

    char b[1500];
    snprintf(b, sizeof b, "%s/b", tmp);
    REQUIRE(mkdir(b, 0755) == 0, "make the resume folder");
    /* The untouched copy resumes to the uninterrupted run's logs (else nothing below means much). */
    stage(&r, b, r.ck.p, r.ck.n);
    CHECK(resume(b, &err) == SHOAL_OK && logs_equal(&r, b),
          "the intact checkpoint resumes to the uninterrupted logs");

    unsigned char *m = malloc(r.ck.n);
    REQUIRE(m, "memory");

    /* 1. One bit flipped in every byte. */
    double c0 = cpu_s();
    size_t refused = 0, resumed = 0, wrong = 0, touched = 0;
    for (size_t k = 0; k < r.ck.n; k++) {
        memcpy(m, r.ck.p, r.ck.n);
        m[k] ^= (unsigned char)(1u << (k % 8));
        stage(&r, b, m, r.ck.n);
        if (resume(b, &err) != SHOAL_OK) {
            refused++;
            if (!logs_equal(&r, b)) touched++;
        } else {
            resumed++;
            if (!logs_equal(&r, b)) wrong++;
        }
    }
    fprintf(stderr,
            "  one bit flipped in each of %zu bytes: %zu refused, %zu resumed (%zu to other "
            "logs), %zu refusals touched the logs (%.1f s of CPU)\n",
            r.ck.n, refused, resumed, wrong, touched, cpu_s() - c0);
    CHECK_ABS((double)wrong, 0, 0,
              "no flipped bit resumes to logs other than the uninterrupted run's");
    CHECK_ABS((double)touched, 0, 0, "a refused resume leaves both logs as they were");

    /* 2. 0xFF words written by hand, the checksum made to match. */
    c0 = cpu_s();
    refused = resumed = touched = 0;
    for (size_t k = 0; k + 8 <= r.ck.n - 8; k += 8) {
        memcpy(m, r.ck.p, r.ck.n);
        memset(m + k, 0xFF, 8);
        reseal(m, r.ck.n);
        stage(&r, b, m, r.ck.n);
        if (resume(b, &err) != SHOAL_OK) {
            refused++;
            if (!logs_equal(&r, b)) touched++;
        } else {
            resumed++;
        }
    }
    fprintf(stderr,
            "  8 bytes of 0xFF at each of %zu offsets, checksum matching: %zu refused, %zu "
            "ran to the end, %zu refusals touched the logs (%.1f s of CPU)\n",
            refused + resumed, refused, resumed, touched, cpu_s() - c0);
    CHECK_ABS((double)touched, 0, 0,
              "a refused hand-made checkpoint leaves both logs as they were");
    CHECK(refused > 0, "hand-made indices and counts are refused");

    /* 3a. step = 2^62 (with a matching checksum): refused by name, not a hang. The step is the
     * header's one 64-bit word equal to 45 s / dt. */
    shoal_scn_def def;
    REQUIRE(shoal_scn_load(src, &def, &err) == SHOAL_OK, "load the scenario");
    const uint64_t step = (uint64_t)floor(45.0 / def.dt_s + 0.5);
    shoal_scn_free(&def);
    size_t at = 0;
    for (size_t k = 8; k + 8 <= 128 && !at; k += 8) {
        uint64_t w;
        memcpy(&w, r.ck.p + k, sizeof w);
        if (w == step) at = k;
    }
    REQUIRE(at, "the step in the header");
    memcpy(m, r.ck.p, r.ck.n);
    const uint64_t huge = (uint64_t)1 << 62;
    memcpy(m + at, &huge, sizeof huge);
    reseal(m, r.ck.n);
    stage(&r, b, m, r.ck.n);
    char msg[1024];
    CHECK(resume(b, &err) != SHOAL_OK, "step 2^62 is refused");
    shoal_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "  step 2^62: %s\n", msg);
    CHECK(strstr(msg, "corrupt checkpoint") && strstr(msg, "step"),
          "and the message names the step");
    CHECK(logs_equal(&r, b), "and the logs are untouched");

    /* 3b. A format-1 checkpoint (no checksum): refused, naming the version. */
    memcpy(m, r.ck.p, r.ck.n);
    m[7] = '1';
    stage(&r, b, m, r.ck.n);
    CHECK(resume(b, &err) != SHOAL_OK, "a format-1 checkpoint is refused");
    shoal_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "  format 1: %s\n", msg);
    CHECK(strstr(msg, "format 1"), "and the message names format 1");

    /* 3b'. A format-2 checkpoint (the fleet's columns without its configurations, whose resume
     * replayed the reconfigurations): refused, naming the file, the version found and the one
     * expected. */
    memcpy(m, r.ck.p, r.ck.n);
    m[7] = '2';
    stage(&r, b, m, r.ck.n);
    CHECK(resume(b, &err) != SHOAL_OK, "a format-2 checkpoint is refused");
    shoal_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "  format 2: %s\n", msg);
    CHECK(strstr(msg, "checkpoint.bin") && strstr(msg, "format 2 found, format 4 expected"),
          "and the message names the file, the format found and the one expected");
    CHECK(logs_equal(&r, b), "and the logs are untouched");

    /* 3b''. A format-3 checkpoint (a follower's state in every vehicle's record): refused the
     * same way. */
    memcpy(m, r.ck.p, r.ck.n);
    m[7] = '3';
    stage(&r, b, m, r.ck.n);
    CHECK(resume(b, &err) != SHOAL_OK, "a format-3 checkpoint is refused");
    shoal_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "  format 3: %s\n", msg);
    CHECK(strstr(msg, "checkpoint.bin") && strstr(msg, "format 3 found, format 4 expected"),
          "and the message names the file, the format found and the one expected");
    CHECK(logs_equal(&r, b), "and the logs are untouched");

    /* 3c. A checkpoint cut short by one byte: the checksum no longer matches. */
    stage(&r, b, r.ck.p, r.ck.n - 1);
    CHECK(resume(b, &err) != SHOAL_OK, "a checkpoint cut short is refused");
    shoal_error_format(&err, msg, sizeof msg);
    CHECK(strstr(msg, "checksum") != NULL, "by its checksum");
    CHECK(logs_equal(&r, b), "and the logs are untouched");

    free(m);
    free(r.ck.p);
    free(r.state.p);
    free(r.events.p);
    scn_rmtree(tmp);
    return shoal_test_finish("scenarios_test_checkpoint_corrupt");
}
