/* shoal_test.h — the few checks every test uses. Each failing check prints what it checked, the
 * value got, the value wanted and the tolerance, then the test exits non-zero at the end. */
#ifndef SHOAL_TEST_H
#define SHOAL_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int shoal_test_failures = 0;
static int shoal_test_checks = 0;

/* |got - want| <= tol (absolute). */
#define CHECK_ABS(got, want, tol, what)                                                          \
    do {                                                                                         \
        double g_ = (got), w_ = (want), t_ = (tol);                                              \
        shoal_test_checks++;                                                                     \
        if (!(fabs(g_ - w_) <= t_)) {                                                            \
            shoal_test_failures++;                                                               \
            fprintf(stderr, "%s:%d: FAIL %s: got %.10g, want %.10g, tol %.3g (abs)\n", __FILE__, \
                    __LINE__, (what), g_, w_, t_);                                               \
        }                                                                                        \
    } while (0)

/* |got - want| <= tol * |want| (relative). */
#define CHECK_REL(got, want, tol, what)                                                          \
    do {                                                                                         \
        double g_ = (got), w_ = (want), t_ = (tol);                                              \
        shoal_test_checks++;                                                                     \
        if (!(fabs(g_ - w_) <= t_ * fabs(w_))) {                                                 \
            shoal_test_failures++;                                                               \
            fprintf(stderr, "%s:%d: FAIL %s: got %.10g, want %.10g, tol %.3g (rel, off %.3g)\n", \
                    __FILE__, __LINE__, (what), g_, w_, t_,                                      \
                    w_ != 0 ? fabs(g_ - w_) / fabs(w_) : fabs(g_));                              \
        }                                                                                        \
    } while (0)

#define CHECK(cond, what)                                                                \
    do {                                                                                 \
        shoal_test_checks++;                                                             \
        if (!(cond)) {                                                                   \
            shoal_test_failures++;                                                       \
            fprintf(stderr, "%s:%d: FAIL %s (%s)\n", __FILE__, __LINE__, (what), #cond); \
        }                                                                                \
    } while (0)

/* Stop the test now when a precondition fails (later checks would only crash). */
#define REQUIRE(cond, what)                                                               \
    do {                                                                                  \
        shoal_test_checks++;                                                              \
        if (!(cond)) {                                                                    \
            fprintf(stderr, "%s:%d: FATAL %s (%s)\n", __FILE__, __LINE__, (what), #cond); \
            exit(1);                                                                      \
        }                                                                                 \
    } while (0)

/* The light run: the sanitizer build sets SHOAL_TEST_LIGHT=1 (tests/CMakeLists.txt), and a case
 * whose statistics need hundreds of lanes or hours of simulated time (minutes under ASan) asks
 * shoal_test_light first and is skipped there, with a line saying so. Its code paths run under
 * the sanitizers in the cheap cases of the same file; its bounds are asserted by the Release
 * build, which always runs every case. */
static inline int shoal_test_light_run(void) {
    const char *v = getenv("SHOAL_TEST_LIGHT");
    return v && *v && strcmp(v, "0");
}

static inline int shoal_test_light(const char *what) {
    if (!shoal_test_light_run()) return 0;
    printf("%s: skipped in the light run (SHOAL_TEST_LIGHT, the sanitizer build); the Release "
           "build runs it\n",
           what);
    return 1;
}

static inline int shoal_test_finish(const char *name) {
    if (shoal_test_failures) {
        fprintf(stderr, "%s: %d of %d checks failed\n", name, shoal_test_failures,
                shoal_test_checks);
        return 1;
    }
    printf("%s: %d checks passed\n", name, shoal_test_checks);
    return 0;
}

#endif
