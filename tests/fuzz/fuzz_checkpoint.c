/* fuzz_checkpoint.c — resuming from any checkpoint bytes: the input is written as
 * DIR/checkpoint.bin beside the logs of the run that made the seed, and shoal_scn_run resumes
 * from it (the public way a checkpoint is read: its header names the scenario, which must be
 * the seed run's, unchanged: tests/fuzz/checkpoint_seed.yaml, relative to the repository root,
 * which is the working folder here). SHOAL_FUZZ_CHECKPOINT_RUN names that run's folder (its
 * state.csv, events.csv); scripts/fuzz.sh makes it with `shoal run --checkpoint-every` and puts
 * its checkpoint.bin in the seed corpus. */
#include "fuzz_common.h"
#include "scenarios/shoal_scenario.h"

static char *logs[2];
static size_t log_len[2];
static const char *const log_name[2] = {"state.csv", "events.csv"};

static void put(const char *dir, const char *name, const void *data, size_t n) {
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "wb");
    if (!f || fwrite(data, 1, n, f) != n || fclose(f) != 0) abort();
}

static void setup(void) {
    const char *run = getenv("SHOAL_FUZZ_CHECKPOINT_RUN");
    if (!run) {
        fprintf(stderr, "fuzz_checkpoint: set SHOAL_FUZZ_CHECKPOINT_RUN (scripts/fuzz.sh)\n");
        abort();
    }
    /* The checkpoint names its scenario relative to the repository root. */
    if (chdir(SHOAL_DATA_DIR) != 0) abort();
    for (int k = 0; k < 2; k++) {
        char p[512];
        snprintf(p, sizeof p, "%s/%s", run, log_name[k]);
        FILE *f = fopen(p, "rb");
        if (!f) abort();
        fseek(f, 0, SEEK_END);
        log_len[k] = (size_t)ftell(f);
        fseek(f, 0, SEEK_SET);
        logs[k] = malloc(log_len[k] + 1);
        if (!logs[k] || fread(logs[k], 1, log_len[k], f) != log_len[k]) abort();
        fclose(f);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (!logs[0]) setup();
    char dir[256];
    snprintf(dir, sizeof dir, "%s/ck", fuzz_dir());
    mkdir(dir, 0700);
    for (int k = 0; k < 2; k++) put(dir, log_name[k], logs[k], log_len[k]);
    put(dir, "checkpoint.bin", data, size);
    shoal_scn_run_opts o;
    shoal_scn_run_opts_default(&o);
    o.out_dir = dir;
    o.resume = 1;
    o.plots = 0;
    shoal_scn_result r;
    shoal_error err;
    (void)shoal_scn_run(NULL, &o, &r, &err);
    return 0;
}
