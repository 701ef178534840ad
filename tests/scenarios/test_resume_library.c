/* test_resume_library.c — a resumed run's state.csv and events.csv are byte for byte those of
 * the run that never stopped, for every scenario of the library (every .yaml in scenarios/),
 * and so is its state hash.
 *
 * For each scenario: run A, checkpointing, to its end; copy A's last checkpoint and both logs
 * into B (a run stopped anywhere after that checkpoint leaves the same: the logs are cut back to
 // clang-format off
 * the checkpoint's lengths); `shoal run --resume B`; compare B's logs and state hash with A's.
 // clang-format on
 * Scaled down (--max-vehicles, --duration) to seconds of wall time; the checkpoint times are
 * chosen so each resumes with what the scenario is about in flight:
 *   starfish_search      335 s: the finder parked at 334.1 s, its report in flight (the
 *                        others stop at 336.1-337.1 s)
 *   starfish_survey      400 s: three vehicles parked at 372-373 s, two still surveying
 *   starfish_rendezvous  600 s: one vehicle parked at 563 s over the seabed, four on their way
 *   reconfigure          250 s: one reconfiguration done (200 s), one to come (300 s)
 *   large_fleet           15 s: eight vehicles in mid-route over the bumps
 *   starfish_coop_nav  599.4 s: the six AUVs mid-survey on their EKFs (estimate, bias, current,
 *                        covariance in the checkpoint; the first ends at 627.8 s), 0.1 s after
 *                        the surface vehicle's slot at 599.3 s: its USBL fixes (3 travel times
 *                        of 100-300 m, 0.2-0.6 s) in flight
 * (times from `shoal run` of each at these settings: the mission_end rows of events.csv). A
 * parked vehicle over a seabed is the case that lost data: the world no longer answers for it,
 * so its altitude lived only in the uninterrupted run (altitude_m −1 after the resume).
 */
#include "scn_fixture.h"

typedef struct lib_case {
    const char *file, *duration_s, *every_s;
} lib_case;

static const lib_case cases[] = {
    {"scenarios/starfish_search.yaml", "1800", "335"},
    {"scenarios/starfish_survey.yaml", "500", "400"},
    {"scenarios/starfish_rendezvous.yaml", "700", "600"},
    {"scenarios/reconfigure.yaml", "400", "250"},
    {"scenarios/large_fleet.yaml", "20", "15"},
    {"scenarios/starfish_endurance.yaml", "600", "400"},
    {"scenarios/starfish_coop_nav.yaml", "1100", "599.4"},
};

static int copy_file(const char *from, const char *to) {
    char *t = NULL;
    FILE *f = fopen(from, "rb");
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    t = malloc(n > 0 ? (size_t)n : 1);
    int ok = t && fread(t, 1, (size_t)n, f) == (size_t)n;
    fclose(f);
    FILE *g = ok ? fopen(to, "wb") : NULL;
    ok = g && fwrite(t, 1, (size_t)n, g) == (size_t)n;
    if (g && fclose(g) != 0) ok = 0;
    free(t);
    return ok ? 0 : -1;
}

/* The first line where a and b differ (1-based), 0 if equal. */
static long first_diff_line(const char *a, const char *b) {
    long line = 1;
    for (; *a && *a == *b; a++, b++)
        if (*a == '\n') line++;
    return *a == *b ? 0 : line;
}

int main(void) {
    /* Every scenario of the library is a case above: a new one must be added there. */
    {
        FILE *ls = popen("ls scenarios/*.yaml", "r");
        REQUIRE(ls, "list scenarios/");
        char line[512];
        size_t listed = 0;
        while (fgets(line, sizeof line, ls)) {
            line[strcspn(line, "\n")] = 0;
            int known = 0;
            for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
                known |= !strcmp(line, cases[c].file);
            CHECK(known, "every library scenario is resumed here");
            if (!known) fprintf(stderr, "  not covered: %s\n", line);
            listed++;
        }
        pclose(ls);
        CHECK(listed == sizeof cases / sizeof cases[0], "as many library scenarios as cases");
    }
    char dir[256];
    scn_tmpdir(dir, sizeof dir, "resumelib");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const lib_case *L = &cases[c];
        char a[400], b[400], name[64], pa[1400], pb[1400];
        snprintf(a, sizeof a, "%s/a%zu", dir, c);
        snprintf(b, sizeof b, "%s/b%zu", dir, c);
        const char *args[] = {"run",         L->file,
                              "-o",          a,
                              "--no-plots",  "--max-vehicles",
                              "8",           "--duration",
                              L->duration_s, "--checkpoint-every",
                              L->every_s,    NULL};
        snprintf(name, sizeof name, "a%zu", c);
        if (scn_run(dir, name, args) != 0) {
            scn_show(dir, name);
            CHECK(0, "the uninterrupted run");
            continue;
        }
        REQUIRE(mkdir(b, 0755) == 0, "make the resume folder");
        int copied = 0;
        const char *files[] = {"checkpoint.bin", "state.csv", "events.csv"};
        for (int k = 0; k < 3; k++) {
            snprintf(pa, sizeof pa, "%s/%s", a, files[k]);
            snprintf(pb, sizeof pb, "%s/%s", b, files[k]);
            copied += copy_file(pa, pb) == 0;
        }
        REQUIRE(copied == 3, "copy the checkpoint and the logs");
        const char *rargs[] = {"run", "--resume", b, "--no-plots", NULL};
        snprintf(name, sizeof name, "b%zu", c);
        if (scn_run(dir, name, rargs) != 0) {
            scn_show(dir, name);
            CHECK(0, "the resumed run");
            continue;
        }
        for (int k = 1; k < 3; k++) {
            snprintf(pa, sizeof pa, "%s/%s", a, files[k]);
            snprintf(pb, sizeof pb, "%s/%s", b, files[k]);
            char *ta = scn_slurp(pa), *tb = scn_slurp(pb);
            const long dl = ta && tb ? first_diff_line(ta, tb) : -1;
            if (dl)
                fprintf(stderr, "  %s %s: first difference at line %ld\n", L->file, files[k], dl);
            CHECK(dl == 0, "the resumed log equals the uninterrupted run's, byte for byte");
            free(ta);
            free(tb);
        }
        json_t *ja = scn_summary(a), *jb = scn_summary(b);
        REQUIRE(ja && jb, "both summaries");
        CHECK(!strcmp(scn_str(ja, "state_hash"), scn_str(jb, "state_hash")), "the same state hash");
        CHECK(scn_num(jb, "resumed_at_s") > 0 &&
                  scn_num(jb, "resumed_at_s") < scn_num(jb, "t_end_s"),
              "resumed inside the run");
        fprintf(stderr, "  %s: resumed at %.1f s, ended %.1f s, state hash %s / %s\n", L->file,
                scn_num(jb, "resumed_at_s"), scn_num(jb, "t_end_s"), scn_str(ja, "state_hash"),
                scn_str(jb, "state_hash"));
        json_decref(ja);
        json_decref(jb);
    }
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_resume_library");
}
