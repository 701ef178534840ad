/* test_comms.c — the acoustic broadcast model (scenarios/comms.c): delay = distance / c, range,
 * loss probability, the broadcast schedule and the seeded generator. */
#include <math.h>

#include "scenarios/shoal_scenario.h"
#include "shoal_test.h"

typedef struct got {
    int n;
    uint32_t receiver[64];
    double t_arrive[64];
} got;

static void on_msg(void *user, uint32_t r, const shoal_scn_msg *m, double t) {
    got *g = user;
    (void)m;
    if (g->n < 64) {
        g->receiver[g->n] = r;
        g->t_arrive[g->n] = t;
        g->n++;
    }
}

int main(void) {
    shoal_error err;
    shoal_scn_comms_def d = {.period_s = 2.0, .range_m = 2000.0, .sound_speed_m_s = 1500.0,
                             .loss = 0.0, .seed = 42};
    shoal_scn_comms *c = NULL;
    REQUIRE(shoal_scn_comms_create(&d, 3, &c, &err) == SHOAL_OK, "create");
    REQUIRE(shoal_scn_comms_subscribe(c, 1, 0, &err) == SHOAL_OK, "1 listens to 0");
    REQUIRE(shoal_scn_comms_subscribe(c, 2, 0, &err) == SHOAL_OK, "2 listens to 0");
    /* Vehicle 0 at the origin; 1 at 300 m (3-4-5: (180, 240, 0)); 2 at 3000 m, beyond R. */
    double px[3] = {0, 180, 3000}, py[3] = {0, 240, 0}, pz[3] = {0, 0, 0};
    const double *pos[3] = {px, py, pz};
    /* Schedule: vehicle i first at i·T/n = 0, 2/3, 4/3 s, then every T. */
    CHECK(shoal_scn_comms_due(c, 0, 0.0), "vehicle 0 due at 0");
    CHECK(!shoal_scn_comms_due(c, 1, 0.6), "vehicle 1 not due before 2/3 s");
    CHECK(shoal_scn_comms_due(c, 1, 0.67), "vehicle 1 due at 2/3 s");
    shoal_scn_msg m = {0};
    m.sender = 0;
    m.t_send_s = 0.0;
    shoal_scn_comms_broadcast(c, &m, pos);
    CHECK(!shoal_scn_comms_due(c, 0, 1.99), "next broadcast one period later");
    CHECK(shoal_scn_comms_due(c, 0, 2.0), "due again at T");
    got g = {0};
    /* 300 m at 1500 m/s arrives at 0.2 s: nothing before. */
    shoal_scn_comms_deliver(c, 0.19, on_msg, &g);
    CHECK_ABS(g.n, 0, 0, "nothing delivered before 0.2 s");
    shoal_scn_comms_deliver(c, 0.2, on_msg, &g);
    CHECK_ABS(g.n, 1, 0, "one delivery at 0.2 s");
    CHECK_ABS(g.receiver[0], 1, 0, "to vehicle 1");
    CHECK_ABS(g.t_arrive[0], 300.0 / 1500.0, 1e-15, "arrival time = 300 m / 1500 m/s");
    shoal_scn_comms_deliver(c, 100.0, on_msg, &g);
    CHECK_ABS(g.n, 1, 0, "vehicle 2 (3000 m > 2000 m) never gets it");
    shoal_scn_comms_stats st;
    shoal_scn_comms_get_stats(c, &st);
    CHECK(st.broadcasts == 1 && st.attempts == 2 && st.out_of_range == 1 && st.delivered == 1 &&
              st.lost == 0,
          "stats: 1 broadcast, 2 attempts, 1 out of range, 1 delivered");
    shoal_scn_comms_destroy(c);

    /* Loss p = 0.5 over N = 20000 in-range deliveries: the lost count is binomial, mean N p =
     * 10000, σ = sqrt(N p (1 − p)) = 70.7; 5σ = 354 bounds it (a false failure about once in
     * 1.7 million runs; the seed makes the run reproducible anyway). */
    d.loss = 0.5;
    REQUIRE(shoal_scn_comms_create(&d, 2, &c, &err) == SHOAL_OK, "create lossy");
    REQUIRE(shoal_scn_comms_subscribe(c, 1, 0, &err) == SHOAL_OK, "1 listens to 0");
    px[1] = 10;
    py[1] = 0;
    for (int k = 0; k < 20000; k++) {
        m.t_send_s = 2.0 * k;
        shoal_scn_comms_broadcast(c, &m, pos);
    }
    g.n = 0;
    shoal_scn_comms_deliver(c, 1e9, on_msg, &g);
    shoal_scn_comms_get_stats(c, &st);
    CHECK_ABS((double)st.lost, 10000.0, 354.0, "loss 0.5: lost count within 5 sigma of N p");
    CHECK_ABS((double)(st.lost + st.delivered), 20000.0, 0, "every attempt lost or delivered");
    shoal_scn_comms_destroy(c);

    /* The generator lives in the object: two channels with one seed draw the same numbers, and a
     * different seed different ones. */
    shoal_scn_comms *a = NULL, *b = NULL, *e = NULL;
    shoal_scn_comms_create(&d, 1, &a, &err);
    shoal_scn_comms_create(&d, 1, &b, &err);
    d.seed = 43;
    shoal_scn_comms_create(&d, 1, &e, &err);
    int same = 1, differ = 0;
    for (int k = 0; k < 100; k++) {
        const double u = shoal_scn_comms_uniform(a), v = shoal_scn_comms_uniform(b),
                     w = shoal_scn_comms_uniform(e);
        same = same && u == v && u >= 0.0 && u < 1.0;
        differ = differ || u != w;
    }
    CHECK(same, "same seed, same draws, all in [0, 1)");
    CHECK(differ, "another seed, other draws");
    shoal_scn_comms_destroy(a);
    shoal_scn_comms_destroy(b);
    shoal_scn_comms_destroy(e);
    return shoal_test_finish("scenarios_test_comms");
}
