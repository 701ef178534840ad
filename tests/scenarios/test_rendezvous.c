/* test_rendezvous.c — vehicles meet at a point by a time, each adjusting its speed, asserted from
 * the summary.json of a real run of tests/data/scenarios/rendezvous_small.yaml (the
 * rendezvous spread at the deadline is under 10 m). */
#include "scn_fixture.h"

int main(void) {
    char dir[256];
    scn_tmpdir(dir, sizeof dir, "rendezvous");
    json_t *j = scn_run_summary(dir, "tests/data/scenarios/rendezvous_small.yaml", NULL);
    REQUIRE(j, "rendezvous run");
    json_t *m = scn_find(j, "missions", "group", "team");
    REQUIRE(m, "rendezvous mission in the summary");
    CHECK(json_is_true(json_object_get(m, "measured")), "spread measured at the deadline");
    const double spread = scn_num(m, "spread_m");
    fprintf(stderr, "  spread %.3f m, farthest %.3f m from the point\n", spread,
            scn_num(m, "max_distance_m"));
    /* The acceptance bar. */
    CHECK(spread < 10.0, "spread at the deadline < 10 m");
    /* Each vehicle stops inside its 3 m acceptance radius, so none is farther than 3 m from the
     * point and no two are more than 6 m apart. */
    CHECK(scn_num(m, "max_distance_m") <= 3.0, "every vehicle within the 3 m acceptance radius");
    CHECK(spread <= 6.0, "spread within two acceptance radii");
    const char *names[3] = {"team.0", "team.1", "team.2"};
    for (int k = 0; k < 3; k++) {
        json_t *v = scn_find(j, "vehicles", "name", names[k]);
        REQUIRE(v, "vehicle in the summary");
        CHECK(!strcmp(scn_str(v, "result"), "arrived"), "arrived by the deadline");
        CHECK(scn_num(v, "t_arrive_s") <= 240.0, "arrival no later than 240 s");
    }
    json_decref(j);
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_rendezvous");
}
