/* report.c — what a run leaves behind: summary.json (jansson), the readable summary on stdout,
 * and two PNG plots from the state log, as gnuplot (pngcairo) scripts and data in DIR/plot/
 * that the caller's draw function runs (the command line's shoal_cli_gnuplot, a subprocess):
 *   tracks.png    plan view (east across, north up) of every plotted vehicle's track over the
 *                 seabed's depth map (the world sampled straight down from the surface), with
 *                 survey and search polygons, the search target and rendezvous points
 *   profiles.png  depth and altitude against time
 * The gnuplot scripts and their data stay in DIR/plot/ so a plot can be redrawn or edited.
 * Plots read state.csv, so a resumed or interrupted run plots everything it logged.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <jansson.h>

#include "scn_internal.h"
#include "../fleet/shoal_csv.h"

static const char *state_name(int s) {
    return s == SCN_ACTIVE ? "active" : s == SCN_DONE ? "done" : s == SCN_FROZEN ? "frozen" : "?";
}

/* Percentage of the polygon's coverage cells with no seabed under them (never covered). */
static double no_seabed_pct(const shoal_scn_sim *s, size_t g) {
    const scn_group_rt *R = &s->grt[g];
    if (!s->grid[g] || !R->cells_inside) return NAN;
    uint64_t c = 0;
    const size_t nc = (size_t)R->gnx * R->gny;
    for (size_t k = 0; k < nc; k++)
        c += (s->inside[g][k] & (SCN_CELL_IN | SCN_CELL_NO_SEABED)) ==
             (SCN_CELL_IN | SCN_CELL_NO_SEABED);
    return 100.0 * (double)c / (double)R->cells_inside;
}

/* Percentage of the polygon's cells covered by the true tracks (bit SCN_COVER_TRUE) or by the
 * estimated ones (SCN_COVER_EST: what the vehicles believe they covered). */
static double coverage_bit_pct(const shoal_scn_sim *s, size_t g, uint8_t bit) {
    const scn_group_rt *R = &s->grt[g];
    if (!s->grid[g] || !R->cells_inside) return NAN;
    uint64_t c = 0;
    const size_t nc = (size_t)R->gnx * R->gny;
    for (size_t k = 0; k < nc; k++) c += (s->grid[g][k] & bit) && (s->inside[g][k] & SCN_CELL_IN);
    return 100.0 * (double)c / (double)R->cells_inside;
}

static double coverage_pct(const shoal_scn_sim *s, size_t g) {
    return coverage_bit_pct(s, g, SCN_COVER_TRUE);
}

/* Pooled formation error of a follow group: RMS over every follower's samples. */
static void formation(const shoal_scn_sim *s, size_t g, double *rms, double *mx, uint32_t *lost) {
    const size_t first = shoal_scn_group_first(s->def, g);
    double s2 = 0, n = 0;
    *mx = 0;
    *lost = 0;
    for (size_t k = 0; k < s->def->groups[g].count; k++) {
        const scn_follow *F = scn_follow_of(s, &s->veh[first + k]);
        s2 += F->form_sum2;
        n += F->form_n;
        *mx = fmax(*mx, F->form_max);
        *lost += F->lost_count;
    }
    *rms = n > 0 ? sqrt(s2 / n) : NAN;
}

/* The result a vehicle reports at the end: a follower still following but without its leader
 * reports lost_leader. */
static int final_result(const scn_vehicle *V, const shoal_scn_group *G) {
    if (V->state == SCN_ACTIVE) {
        if (G->mission.kind == SHOAL_SCN_FOLLOW && V->lost) return SCN_RES_LOST_LEADER;
        if (G->mission.kind == SHOAL_SCN_IDLE) return SCN_RES_IDLE;
    }
    return V->result;
}

static json_t *jnum(double x) { return isfinite(x) ? json_real(x) : json_null(); }

/* A vehicle's battery (the fleet's energy table): capacity, used by propulsion, hotel load and
 * messages, and left, in Wh; capacity and left are null for a configuration without a battery. */
static json_t *energy_json(const shoal_scn_sim *s, size_t lane) {
    shoal_fleet_energy e;
    shoal_fleet_get_energy(s->fleet, lane, &e);
    const int has = e.capacity_J > 0.0;
    json_t *o = json_object();
    json_object_set_new(o, "capacity_Wh", has ? json_real(e.capacity_J / 3600.0) : json_null());
    json_object_set_new(o, "hotel_W", json_real(e.hotel_W));
    json_object_set_new(o, "propulsion_Wh", json_real(e.prop_J / 3600.0));
    json_object_set_new(o, "hotel_Wh", json_real(e.hotel_J / 3600.0));
    json_object_set_new(o, "messages_Wh", json_real(e.extra_J / 3600.0));
    json_object_set_new(o, "used_Wh", json_real((e.prop_J + e.hotel_J + e.extra_J) / 3600.0));
    json_object_set_new(o, "left_Wh", has ? json_real(e.left_J / 3600.0) : json_null());
    json_object_set_new(o, "left_frac", has ? json_real(e.left_J / e.capacity_J) : json_null());
    return o;
}

static json_t *modules_json(const shoal_vehicle_def *d) {
    json_t *a = json_array();
    for (size_t k = 0; k < d->nmod; k++) json_array_append_new(a, json_string(d->mods[k].name));
    return a;
}

/* summary.json, the run: what was run, how long it took (start-up and memory as measured),
 * whether it was interrupted or resumed, the hashes, the state counts, warnings and origin. */
static void summary_run_json(const shoal_scn_sim *s, json_t *root) {
    const shoal_scn_def *d = s->def;
    const double t_end = (double)s->step * d->dt_s;
    char hash[24];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)shoal_scn_state_hash(s));
    json_object_set_new(root, "scenario", json_string(d->name));
    json_object_set_new(root, "description", json_string(d->description));
    json_object_set_new(root, "source", json_string(d->source));
    json_object_set_new(root, "seed", json_integer((json_int_t)d->seed));
    json_object_set_new(root, "vehicles_count", json_integer((json_int_t)s->n));
    json_object_set_new(root, "duration_s", json_real(s->duration_s));
    json_object_set_new(root, "dt_s", json_real(d->dt_s));
    json_object_set_new(root, "t_end_s", json_real(t_end));
    json_object_set_new(root, "steps", json_integer((json_int_t)s->step));
    json_object_set_new(root, "wall_s", json_real(s->wall_s));
    json_object_set_new(root, "real_time_factor", jnum(s->wall_s > 0 ? t_end / s->wall_s : NAN));
    {
        /* Start-up and memory, as this run measured them (scn_internal.h, sim.startup). */
        const double nv = s->n ? (double)s->n : 1.0;
        json_t *su = json_object();
        json_object_set_new(su, "to_first_step_s", json_real(s->startup.total_s));
        json_object_set_new(su, "cpu_s", json_real(s->startup.cpu_s));
        json_object_set_new(su, "load_s", json_real(s->startup.load_s));
        json_object_set_new(su, "world_s", json_real(s->startup.world_s));
        json_object_set_new(su, "plan_s", json_real(s->startup.plan_s));
        json_object_set_new(su, "fleet_s", json_real(s->startup.fleet_s));
        json_object_set_new(su, "attach_s", json_real(s->startup.attach_s));
        json_object_set_new(root, "startup", su);
        json_t *mem = json_object();
        json_object_set_new(mem, "fleet_bytes", json_integer((json_int_t)s->startup.fleet_bytes));
        json_object_set_new(mem, "scenario_bytes", json_integer((json_int_t)s->startup.scn_bytes));
        json_object_set_new(mem, "fleet_bytes_per_vehicle",
                            json_real((double)s->startup.fleet_bytes / nv));
        json_object_set_new(mem, "scenario_bytes_per_vehicle",
                            json_real((double)s->startup.scn_bytes / nv));
        json_object_set_new(mem, "rss_first_step_bytes",
                            json_integer((json_int_t)s->startup.rss_first));
        json_object_set_new(mem, "rss_peak_bytes", json_integer((json_int_t)s->startup.rss_peak));
        json_object_set_new(mem, "rss_first_step_bytes_per_vehicle",
                            json_real((double)s->startup.rss_first / nv));
        json_object_set_new(root, "memory", mem);
    }
    json_object_set_new(root, "interrupted", json_boolean(s->interrupted));
    json_object_set_new(root, "resumed_at_s", jnum(s->resumed_at_s >= 0 ? s->resumed_at_s : NAN));
    json_object_set_new(root, "state_hash", json_string(hash));
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)shoal_fleet_energy_hash(s->fleet));
    json_object_set_new(root, "energy_hash", json_string(hash));
    json_object_set_new(root, "active", json_integer(0));
    size_t cnt[3] = {0, 0, 0};
    for (size_t i = 0; i < s->n; i++) /* a shard counts its own vehicles */
        if (shoal_scn_shard_owns(s, i)) cnt[s->veh[i].state]++;
    json_object_set_new(root, "active", json_integer((json_int_t)cnt[SCN_ACTIVE]));
    json_object_set_new(root, "done", json_integer((json_int_t)cnt[SCN_DONE]));
    json_object_set_new(root, "frozen", json_integer((json_int_t)cnt[SCN_FROZEN]));
    json_t *wa = json_array();
    for (size_t k = 0; k < s->nwarnings; k++)
        json_array_append_new(wa, json_string(s->warnings[k]));
    json_object_set_new(root, "warnings", wa);

    if (d->origin.set) {
        json_t *og = json_object();
        json_object_set_new(og, "lat_deg", json_real(d->origin.lat_deg));
        json_object_set_new(og, "lon_deg", json_real(d->origin.lon_deg));
        json_object_set_new(og, "alt_m", json_real(d->origin.alt_m));
        json_object_set_new(root, "origin", og);
    }
}

/* summary.json, a vehicle's "navigation" (fleet_nav.c): the error |estimate − truth| at the end,
 * the largest and the RMS over the navigation samples, as m and as % of the distance travelled
 // clang-format off
 * over ground; the filter's 1-σ at the end; GPS fixes, ranges (LBL and cooperative) and USBL
 // clang-format on
 * fixes fused. */
static json_t *vehicle_nav_json(const shoal_scn_sim *s, size_t i) {
    shoal_fleet_nav nv;
    shoal_fleet_get_nav(s->fleet, i, &nv);
    json_t *n = json_object();
    const double pc = nv.dist_m > 0.0 ? 100.0 / nv.dist_m : NAN;
    json_object_set_new(n, "mode", json_string(shoal_nav_mode_name(nv.mode)));
    json_object_set_new(n, "error_end_m", jnum(nv.err_m));
    json_object_set_new(n, "error_max_m", jnum(nv.err_max_m));
    json_object_set_new(n, "error_rms_m", jnum(nv.err_rms_m));
    json_object_set_new(n, "error_end_pct", jnum(nv.err_m * pc));
    json_object_set_new(n, "error_max_pct", jnum(nv.err_max_m * pc));
    json_object_set_new(n, "error_rms_pct", jnum(nv.err_rms_m * pc));
    json_object_set_new(n, "distance_over_ground_m", jnum(nv.dist_m));
    json_object_set_new(n, "sigma_end_m", jnum(nv.sigma_m));
    json_object_set_new(n, "gps_fixes", json_integer((json_int_t)nv.fixes));
    json_object_set_new(n, "range_fixes", json_integer((json_int_t)nv.rfixes));
    json_object_set_new(n, "usbl_fixes", json_integer((json_int_t)nv.ufixes));
    return n;
}

/* summary.json, a vehicle's figures of its mission: route, formation, rendezvous, search. */
static void vehicle_mission_json(const shoal_scn_sim *s, size_t i, json_t *o) {
    const shoal_scn_def *d = s->def;
    const scn_vehicle *V = &s->veh[i];
    const shoal_scn_group *G = &d->groups[V->group];
    if (V->wp_count) {
        const shoal_ctrl_guidance *gd = &V->guid;
        json_object_set_new(o, "waypoints", json_integer(V->wp_count));
        json_object_set_new(o, "waypoints_missed", json_integer((json_int_t)gd->missed));
        json_object_set_new(o, "cross_track_max_m", json_real(gd->max_xtrack_m));
        json_object_set_new(o, "cross_track_rms_m",
                            jnum(gd->n_xtrack > 0 ? sqrt(gd->sum_xtrack2 / gd->n_xtrack) : NAN));
    }
    if (G->mission.kind == SHOAL_SCN_FOLLOW) {
        const scn_follow *F = scn_follow_of(s, V);
        json_object_set_new(o, "formation_rms_m",
                            jnum(F->form_n > 0 ? sqrt(F->form_sum2 / F->form_n) : NAN));
        json_object_set_new(o, "formation_max_m", json_real(F->form_max));
        json_object_set_new(o, "formation_last_m", json_real(F->form_last));
        json_object_set_new(o, "leader_lost_count", json_integer(F->lost_count));
        json_object_set_new(o, "leader_lost", json_boolean(V->lost));
        json_object_set_new(o, "leader_heard", json_boolean(V->have_leader));
    }
    if (G->mission.kind == SHOAL_SCN_RENDEZVOUS)
        json_object_set_new(o, "t_arrive_s", jnum(V->t_arrive_s >= 0 ? V->t_arrive_s : NAN));
    if (G->mission.kind == SHOAL_SCN_SEARCH) {
        json_object_set_new(o, "found", json_boolean(V->found));
        json_object_set_new(o, "reported", json_boolean(V->reported));
        if (V->reported) {
            char who[SHOAL_SCN_NAME_MAX + 16];
            shoal_scn_vehicle_name(d, V->reported_by, who, sizeof who);
            json_object_set_new(o, "reported_by", json_string(who));
        }
    }
}

/* summary.json, a vehicle's "configurations": the one it started in, then every
 * reconfiguration applied to it (or tried and failed), with the model before and after. */
static json_t *vehicle_configs_json(const shoal_scn_sim *s, size_t i,
                                    const shoal_scn_vdef *member) {
    const shoal_scn_def *d = s->def;
    json_t *h = json_array();
    json_t *c0 = json_object();
    json_object_set_new(c0, "t_s", json_real(0.0));
    json_object_set_new(c0, "configuration", json_string(member->def.name));
    json_object_set_new(c0, "modules", modules_json(&member->def));
    json_array_append_new(h, c0);
    for (size_t e = 0; e < d->nevents; e++) {
        const scn_reconfig *R = &s->rec[e];
        const shoal_scn_event *E = &d->events[e];
        if (E->lane != i || (!R->applied && !R->failed)) continue;
        json_t *c = json_object();
        json_object_set_new(c, "t_s", json_real(R->t_s));
        json_object_set_new(c, "change",
                            json_string(E->kind == SHOAL_SCN_EVENT_DROP ? "drop" : "swap"));
        json_object_set_new(c, "module", json_string(E->module));
        if (E->kind == SHOAL_SCN_EVENT_SWAP)
            json_object_set_new(c, "with", json_string(E->with.name));
        json_object_set_new(c, "applied", json_boolean(R->applied));
        json_object_set_new(c, "mass_before_kg", json_real(R->mass_before_kg));
        json_object_set_new(c, "mass_after_kg", json_real(R->mass_after_kg));
        json_object_set_new(c, "weight_minus_buoyancy_before_N", json_real(R->wb_before_N));
        json_object_set_new(c, "weight_minus_buoyancy_after_N", json_real(R->wb_after_N));
        json_object_set_new(c, "length_before_m", json_real(R->length_before_m));
        json_object_set_new(c, "length_after_m", json_real(R->length_after_m));
        json_object_set_new(c, "battery_before_Wh", json_real(R->energy_before_J / 3600.0));
        json_object_set_new(c, "battery_after_Wh", json_real(R->energy_after_J / 3600.0));
        json_object_set_new(c, "hotel_before_W", json_real(R->hotel_before_W));
        json_object_set_new(c, "hotel_after_W", json_real(R->hotel_after_W));
        json_t *rb = json_array(), *ra = json_array();
        for (int k = 0; k < 3; k++) {
            json_array_append_new(rb, json_real(R->rg_before_m[k]));
            json_array_append_new(ra, json_real(R->rg_after_m[k]));
        }
        json_object_set_new(c, "cg_before_m", rb);
        json_object_set_new(c, "cg_after_m", ra);
        json_object_set_new(c, "window_s", json_real(R->window_s));
        json_object_set_new(c, "depth_excursion_before_m", json_real(R->exc_before_m));
        json_object_set_new(c, "depth_excursion_after_m", json_real(R->exc_after_m));
        json_array_append_new(h, c);
    }
    return h;
}

/* summary.json, one vehicle: who it is, how it ended, its energy, navigation, mission figures
 * and configuration history. */
static json_t *vehicle_json(const shoal_scn_sim *s, size_t i, const shoal_fleet_view *fv) {
    const shoal_scn_def *d = s->def;
    const scn_vehicle *V = &s->veh[i];
    const shoal_scn_group *G = &d->groups[V->group];
    const shoal_vehicle_def *vd = shoal_fleet_lane_def(s->fleet, i);
    const shoal_vehicle *vv = &shoal_fleet_lane_vehicle(s->fleet, i)->v;
    char name[SHOAL_SCN_NAME_MAX + 16];
    shoal_scn_vehicle_name(d, i, name, sizeof name);
    json_t *o = json_object();
    json_object_set_new(o, "id", json_integer((json_int_t)i));
    if (!shoal_scn_shard_owns(s, i)) /* another shard steps it: its figures are not ours */
        json_object_set_new(o, "replica", json_true());
    json_object_set_new(o, "name", json_string(name));
    json_object_set_new(o, "group", json_string(G->name));
    json_object_set_new(o, "configuration", json_string(vd->name));
    const shoal_scn_vdef *member = shoal_scn_member(G, V->k);
    json_object_set_new(o, "vehicle_file", json_string(member->source));
    json_object_set_new(o, "modules", modules_json(vd));
    json_object_set_new(o, "mass_kg", json_real(vv->mass_kg));
    json_object_set_new(o, "weight_minus_buoyancy_N", json_real(vv->weight_N - vv->buoyancy_N));
    json_object_set_new(o, "length_m", json_real(vv->length_m));
    {
        char sch[64];
        snprintf(sch, sizeof sch, "%s/%s/%s", shoal_ctrl_scheme_name(G->control.scheme[0]),
                 shoal_ctrl_scheme_name(G->control.scheme[1]),
                 shoal_ctrl_scheme_name(G->control.scheme[2]));
        json_object_set_new(o, "control", json_string(sch));
    }
    json_object_set_new(o, "mission", json_string(shoal_scn_mission_name(G->mission.kind)));
    json_object_set_new(o, "result", json_string(shoal_scn_result_name(final_result(V, G))));
    json_object_set_new(o, "state", json_string(state_name(V->state)));
    json_object_set_new(o, "t_end_s", jnum(V->t_end_s >= 0 ? V->t_end_s : NAN));
    json_object_set_new(o, "distance_m", json_real(V->distance_m));
    /* Where it ended: NED, and on the globe when the scenario has an origin. */
    const double end[3] = {fv->pos[0][i], fv->pos[1][i], fv->pos[2][i]};
    json_t *ea = json_array();
    for (int k = 0; k < 3; k++) json_array_append_new(ea, jnum(end[k]));
    json_object_set_new(o, "end_m", ea);
    double lat, lon;
    if (s->geo && shoal_geo_to_wgs84(s->geo, end, &lat, &lon, NULL, NULL) == SHOAL_OK) {
        json_object_set_new(o, "end_lat_deg", json_real(lat));
        json_object_set_new(o, "end_lon_deg", json_real(lon));
    }
    json_object_set_new(o, "thrust_work_J", json_real(V->energy_J));
    json_object_set_new(o, "energy", energy_json(s, i));
    if (G->navigation != SHOAL_NAV_TRUTH)
        json_object_set_new(o, "navigation", vehicle_nav_json(s, i));
    json_object_set_new(o, "collisions", json_integer(V->collided));
    if (V->collided) {
        json_t *c = json_array();
        for (int k = 0; k < 3; k++) json_array_append_new(c, jnum(V->contact_m[k]));
        json_object_set_new(o, "contact_m", c);
    }
    if (V->result == SCN_RES_CONTAINED)
        json_object_set_new(o, "frozen_reason",
                            json_string(shoal_fleet_reason_name(V->frozen_reason)));
    json_object_set_new(o, "depth_error_max_m", json_real(V->depth_err_max_m));
    json_object_set_new(o, "depth_error_rms_m",
                        jnum(V->depth_err_n > 0 ? sqrt(V->depth_err_sum2 / V->depth_err_n) : NAN));
    json_object_set_new(o, "altitude_min_m", jnum(V->alt_min_m));
    json_object_set_new(o, "altitude_unknown_s",
                        s->seabed ? json_real(V->alt_unknown_s) : json_null());
    vehicle_mission_json(s, i, o);
    json_object_set_new(o, "configurations", vehicle_configs_json(s, i, member));
    return o;
}

/* summary.json, a shard's "shard": its lane range and what it received from the others. */
static json_t *summary_shard_json(const shoal_scn_sim *s) {
    size_t f0, f1;
    uint64_t applied;
    double waited;
    shoal_scn_shard_stats(s, &f0, &f1, &applied, &waited);
    json_t *sh = json_object();
    json_object_set_new(sh, "first_id", json_integer((json_int_t)f0));
    json_object_set_new(sh, "last_id", json_integer((json_int_t)f1 - 1));
    json_object_set_new(sh, "remote_states_applied", json_integer((json_int_t)applied));
    json_object_set_new(sh, "waited_s", json_real(waited));
    return sh;
}

/* summary.json, one group's mission: its results, and its kind's own figures (coverage,
 * formation, rendezvous). */
static json_t *mission_json(const shoal_scn_sim *s, size_t g) {
    const shoal_scn_def *d = s->def;
    const shoal_scn_group *G = &d->groups[g];
    const scn_group_rt *R = &s->grt[g];
    const size_t first = shoal_scn_group_first(d, g);
    json_t *o = json_object();
    json_object_set_new(o, "group", json_string(G->name));
    json_object_set_new(o, "type", json_string(shoal_scn_mission_name(G->mission.kind)));
    json_object_set_new(o, "vehicles", json_integer(G->count));
    size_t res[SCN_RES_LAST + 1] = {0};
    for (size_t k = 0; k < G->count; k++) res[final_result(&s->veh[first + k], G)]++;
    json_t *ro = json_object();
    for (int r = 0; r <= SCN_RES_LAST; r++)
        if (res[r])
            json_object_set_new(ro, shoal_scn_result_name(r), json_integer((json_int_t)res[r]));
    json_object_set_new(o, "results", ro);
    switch (G->mission.kind) {
    case SHOAL_SCN_SURVEY:
    case SHOAL_SCN_SEARCH:
        json_object_set_new(o, "coverage_pct", jnum(coverage_pct(s, g)));
        json_object_set_new(o, "coverage_estimated_pct",
                            jnum(coverage_bit_pct(s, g, SCN_COVER_EST)));
        json_object_set_new(o, "area_no_seabed_pct", jnum(no_seabed_pct(s, g)));
        json_object_set_new(o, "lanes", json_integer(R->nlanes));
        json_object_set_new(o, "swath_m", json_real(G->mission.swath_m));
        json_object_set_new(o, "area_m2",
                            json_real(
                                shoal_scn_polygon_area(G->mission.npoly,
                                                       (const double(*)[2])G->mission.poly_m)));
        json_object_set_new(o, "coverage_cell_m", json_real(R->cell_m));
        if (G->mission.kind == SHOAL_SCN_SEARCH) {
            json_object_set_new(o, "found", json_boolean(R->found));
            if (R->found) {
                char who[SHOAL_SCN_NAME_MAX + 16];
                shoal_scn_vehicle_name(d, R->found_by, who, sizeof who);
                json_object_set_new(o, "found_by", json_string(who));
                json_object_set_new(o, "t_found_s", json_real(R->t_found_s));
                json_object_set_new(o, "t_all_know_s",
                                    jnum(R->t_all_know_s > 0 ? R->t_all_know_s : NAN));
            }
        }
        break;
    case SHOAL_SCN_FOLLOW: {
        double rms, mx;
        uint32_t lost;
        formation(s, g, &rms, &mx, &lost);
        json_object_set_new(o, "leader", json_string(G->mission.leader));
        json_object_set_new(o, "formation_rms_m", jnum(rms));
        json_object_set_new(o, "formation_max_m", json_real(mx));
        json_object_set_new(o, "settle_s", json_real(G->mission.settle_s));
        json_object_set_new(o, "leader_lost_events", json_integer(lost));
        break;
    }
    case SHOAL_SCN_RENDEZVOUS: {
        json_t *p = json_array();
        json_array_append_new(p, json_real(G->mission.point_m[0]));
        json_array_append_new(p, json_real(G->mission.point_m[1]));
        json_object_set_new(o, "point_m", p);
        json_object_set_new(o, "time_s", json_real(G->mission.time_s));
        json_object_set_new(o, "measured", json_boolean(R->measured));
        json_object_set_new(o, "spread_m", jnum(R->measured ? R->spread_m : NAN));
        json_object_set_new(o, "max_distance_m", jnum(R->measured ? R->max_dist_m : NAN));
        break;
    }
    default: break;
    }
    return o;
}

/* summary.json, "comms": the acoustic link's settings and what it carried. */
static json_t *comms_json(const shoal_scn_sim *s) {
    const shoal_scn_def *d = s->def;
    shoal_scn_comms_stats cs;
    shoal_scn_comms_get_stats(s->comms, &cs);
    json_t *co = json_object();
    json_object_set_new(co, "period_s", json_real(d->comms.period_s));
    json_object_set_new(co, "range_m", json_real(d->comms.range_m));
    json_object_set_new(co, "loss", json_real(d->comms.loss));
    json_object_set_new(co, "broadcasts", json_integer((json_int_t)cs.broadcasts));
    json_object_set_new(co, "attempts", json_integer((json_int_t)cs.attempts));
    json_object_set_new(co, "out_of_range", json_integer((json_int_t)cs.out_of_range));
    json_object_set_new(co, "lost", json_integer((json_int_t)cs.lost));
    json_object_set_new(co, "delivered", json_integer((json_int_t)cs.delivered));
    return co;
}

/* root as DIR/summary.json (2-space indent, 10 significant digits, a final newline), atomically. */
static shoal_status summary_write(const shoal_scn_sim *s, json_t *root, shoal_error *err) {
    char *text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    json_decref(root);
    if (!text) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    char path[SHOAL_SCN_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/summary.json", s->out_dir);
    const size_t len = strlen(text);
    text[len] = '\0';
    char *withnl = malloc(len + 2);
    if (!withnl) {
        free(text);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    memcpy(withnl, text, len);
    withnl[len] = '\n';
    free(text);
    shoal_status st = shoal_write_file_atomic(path, withnl, len + 1, err);
    free(withnl);
    return st;
}

shoal_status shoal_scn_write_summary(shoal_scn_sim *s, shoal_error *err) {
    const shoal_scn_def *d = s->def;
    json_t *root = json_object();
    summary_run_json(s, root);
    shoal_fleet_view fv;
    shoal_fleet_get_view(s->fleet, &fv);
    json_t *va = json_array();
    const size_t shown = s->n <= 10000 ? s->n : 10000;
    for (size_t i = 0; i < shown; i++) json_array_append_new(va, vehicle_json(s, i, &fv));
    json_object_set_new(root, "vehicles", va);
    if (s->shard) json_object_set_new(root, "shard", summary_shard_json(s));
    if (shown < s->n) json_object_set_new(root, "vehicles_listed", json_integer((json_int_t)shown));
    json_t *ma = json_array();
    for (size_t g = 0; g < d->ngroups; g++) json_array_append_new(ma, mission_json(s, g));
    json_object_set_new(root, "missions", ma);
    json_object_set_new(root, "comms", comms_json(s));
    json_object_set_new(root, "events_logged", json_integer((json_int_t)s->nevents_logged));
    if (s->dds) shoal_scn_dds_summary(s, root);
    return summary_write(s, root, err);
}

/* ---------------------------------------------------------------- stdout */

/* The table of the first vehicles: configuration, mission, result, distance, energy, notes. */
static void print_vehicles(shoal_scn_sim *s, FILE *out, size_t show) {
    const shoal_scn_def *d = s->def;
    fprintf(out, "\n  %-14s %-18s %6s %-10s %-12s %9s %8s %6s %5s  %s\n", "vehicle",
            "configuration", "mass", "mission", "result", "dist m", "used Wh", "left", "coll",
            "notes");
    for (size_t i = 0; i < show; i++) {
        const scn_vehicle *V = &s->veh[i];
        const shoal_scn_group *G = &d->groups[V->group];
        const shoal_vehicle *vv = &shoal_fleet_lane_vehicle(s->fleet, i)->v;
        char name[SHOAL_SCN_NAME_MAX + 16], notes[200] = "";
        shoal_scn_vehicle_name(d, i, name, sizeof name);
        const scn_follow *F = G->mission.kind == SHOAL_SCN_FOLLOW ? scn_follow_of(s, V) : NULL;
        if (F && F->form_n > 0)
            snprintf(notes, sizeof notes, "formation rms %.2f m, max %.2f m%s",
                     sqrt(F->form_sum2 / F->form_n), F->form_max,
                     F->lost_count ? ", leader lost" : "");
        else if (F)
            snprintf(notes, sizeof notes, "%s", F->lost_count ? "leader lost" : "");
        else if (G->mission.kind == SHOAL_SCN_RENDEZVOUS && V->t_arrive_s >= 0)
            snprintf(notes, sizeof notes, "arrived at %.1f s", V->t_arrive_s);
        else if (V->wp_count)
            snprintf(notes, sizeof notes, "%u waypoints, %zu passed wide, cross-track max %.1f m",
                     V->wp_count, V->guid.missed, V->guid.max_xtrack_m);
        if (s->seabed && V->alt_unknown_s > 0) {
            size_t l = strlen(notes);
            snprintf(notes + l, sizeof notes - l, "%saltitude unknown %.1f s", l ? "; " : "",
                     V->alt_unknown_s);
        }
        if (V->nreconfig) {
            size_t l = strlen(notes);
            snprintf(notes + l, sizeof notes - l, "%s%u reconfiguration%s", l ? "; " : "",
                     V->nreconfig, V->nreconfig > 1 ? "s" : "");
        }
        shoal_fleet_energy e;
        shoal_fleet_get_energy(s->fleet, i, &e);
        char left[16] = "-";
        if (e.capacity_J > 0.0)
            snprintf(left, sizeof left, "%.1f%%", 100.0 * e.left_J / e.capacity_J);
        fprintf(out, "  %-14s %-18s %6.2f %-10s %-12s %9.1f %8.2f %6s %5d  %s\n", name,
                shoal_fleet_lane_def(s->fleet, i)->name, vv->mass_kg,
                shoal_scn_mission_name(G->mission.kind), shoal_scn_result_name(final_result(V, G)),
                V->distance_m, (e.prop_J + e.hotel_J + e.extra_J) / 3600.0, left, V->collided,
                notes);
    }
    if (show < s->n)
        fprintf(out, "  ... %zu more (summary.json lists the first %zu)\n", s->n - show,
                s->n <= 10000 ? s->n : (size_t)10000);
}

/* Where each of the first vehicles ended, on the globe (WGS-84). */
static void print_ended_at(shoal_scn_sim *s, FILE *out, size_t show) {
    const shoal_scn_def *d = s->def;
    if (!s->geo) return;
    shoal_fleet_view fv;
    shoal_fleet_get_view(s->fleet, &fv);
    fprintf(out, "\n  ended at (WGS-84; origin %.6f°, %.6f° is NED 0, 0):\n", d->origin.lat_deg,
            d->origin.lon_deg);
    for (size_t i = 0; i < show; i++) {
        const double p[3] = {fv.pos[0][i], fv.pos[1][i], fv.pos[2][i]};
        double lat, lon;
        char name[SHOAL_SCN_NAME_MAX + 16];
        shoal_scn_vehicle_name(d, i, name, sizeof name);
        if (shoal_geo_to_wgs84(s->geo, p, &lat, &lon, NULL, NULL) == SHOAL_OK)
            fprintf(out, "  %-14s %11.7f° %c  %12.7f° %c  depth %6.1f m\n", name, fabs(lat),
                    lat >= 0 ? 'N' : 'S', fabs(lon), lon >= 0 ? 'E' : 'W', p[2]);
    }
}

/* One line per group whose mission has an outcome: coverage, target found, formation, meeting. */
static void print_groups(shoal_scn_sim *s, FILE *out) {
    const shoal_scn_def *d = s->def;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_group *G = &d->groups[g];
        const scn_group_rt *R = &s->grt[g];
        switch (G->mission.kind) {
        case SHOAL_SCN_SURVEY:
            fprintf(out, "  survey %-12s coverage %.1f %% of %.0f m2 (%u lanes, swath %.0f m)",
                    G->name, coverage_pct(s, g),
                    shoal_scn_polygon_area(G->mission.npoly, (const double(*)[2])G->mission.poly_m),
                    R->nlanes, G->mission.swath_m);
            if (no_seabed_pct(s, g) > 0)
                fprintf(out, "; %.1f %% of the area has no seabed", no_seabed_pct(s, g));
            fprintf(out, "\n");
            break;
        case SHOAL_SCN_SEARCH: {
            char who[SHOAL_SCN_NAME_MAX + 16] = "-";
            if (R->found) shoal_scn_vehicle_name(d, R->found_by, who, sizeof who);
            fprintf(out, "  search %-12s %s", G->name,
                    R->found ? "target found" : "target NOT found");
            if (R->found) fprintf(out, " by %s at %.1f s", who, R->t_found_s);
            if (R->t_all_know_s > 0) fprintf(out, ", whole team knew at %.1f s", R->t_all_know_s);
            fprintf(out, " (coverage %.1f %%)\n", coverage_pct(s, g));
            break;
        }
        case SHOAL_SCN_FOLLOW: {
            double rms, mx;
            uint32_t lost;
            formation(s, g, &rms, &mx, &lost);
            fprintf(out,
                    "  follow %-12s formation rms %.2f m, max %.2f m after %.0f s behind %s; "
                    "leader lost %u time%s\n",
                    G->name, rms, mx, G->mission.settle_s, G->mission.leader, lost,
                    lost == 1 ? "" : "s");
            break;
        }
        case SHOAL_SCN_RENDEZVOUS:
            if (R->measured)
                fprintf(out,
                        "  rendezvous %-8s spread %.2f m at %.0f s (farthest %.2f m from the "
                        "point)\n",
                        G->name, R->spread_m, G->mission.time_s, R->max_dist_m);
            else
                fprintf(out, "  rendezvous %-8s deadline %.0f s not reached\n", G->name,
                        G->mission.time_s);
            break;
        default: break;
        }
    }
}

/* One line per reconfiguration applied. */
static void print_reconfigs(shoal_scn_sim *s, FILE *out) {
    const shoal_scn_def *d = s->def;
    for (size_t e = 0; e < d->nevents; e++) {
        const scn_reconfig *R = &s->rec[e];
        const shoal_scn_event *E = &d->events[e];
        if (!R->applied) continue;
        fprintf(out,
                "  reconfiguration of %s at %.1f s: %s %s%s%s, mass %.2f -> %.2f kg, W-B %+.2f -> "
                "%+.2f N; |z - z_d| max %.3f m before, %.3f m in the %.0f s after\n",
                E->vehicle, R->t_s, E->kind == SHOAL_SCN_EVENT_DROP ? "dropped" : "swapped",
                E->module, E->kind == SHOAL_SCN_EVENT_SWAP ? " for " : "",
                E->kind == SHOAL_SCN_EVENT_SWAP ? E->with.name : "", R->mass_before_kg,
                R->mass_after_kg, R->wb_before_N, R->wb_after_N, R->exc_before_m, R->exc_after_m,
                R->window_s);
    }
}

void shoal_scn_print_summary(shoal_scn_sim *s, FILE *out) {
    const shoal_scn_def *d = s->def;
    const double t_end = (double)s->step * d->dt_s;
    fprintf(out, "\nshoal run: %s (%s)%s\n", d->name, d->source,
            s->interrupted ? "  INTERRUPTED" : "");
    fprintf(out,
            "  %.1f s of %.1f s simulated in %.1f s wall (%.3gx real time), %zu vehicles, "
            "state hash %016llx\n",
            t_end, s->duration_s, s->wall_s, s->wall_s > 0 ? t_end / s->wall_s : 0.0, s->n,
            (unsigned long long)shoal_scn_state_hash(s));
    {
        const double nv = s->n ? (double)s->n : 1.0;
        fprintf(out,
                "  start-up %.2f s to the first step, %.2f s of CPU (load %.2f, world %.2f, starts "
                "and plan %.2f, fleet %.2f, attach and comms %.2f)\n",
                s->startup.total_s, s->startup.cpu_s, s->startup.load_s, s->startup.world_s,
                s->startup.plan_s, s->startup.fleet_s, s->startup.attach_s);
        fprintf(out,
                "  memory per vehicle: fleet %.0f B + scenario %.0f B = %.0f B; resident %.0f B "
                "at the first step (%.0f MB; peak %.0f MB)\n",
                (double)s->startup.fleet_bytes / nv, (double)s->startup.scn_bytes / nv,
                (double)(s->startup.fleet_bytes + s->startup.scn_bytes) / nv,
                (double)s->startup.rss_first / nv, (double)s->startup.rss_first / 1048576.0,
                (double)s->startup.rss_peak / 1048576.0);
    }
    if (s->resumed_at_s >= 0)
        fprintf(out, "  resumed from the checkpoint at %.2f s\n", s->resumed_at_s);
    const size_t show = s->n <= 40 ? s->n : 40;
    print_vehicles(s, out, show);
    print_ended_at(s, out, show);
    fprintf(out, "\n");
    print_groups(s, out);
    shoal_scn_comms_stats cs;
    shoal_scn_comms_get_stats(s->comms, &cs);
    if (cs.attempts)
        fprintf(out,
                "  comms: %llu broadcasts, %llu deliveries tried: %llu delivered, %llu lost, "
                "%llu out of range\n",
                (unsigned long long)cs.broadcasts, (unsigned long long)cs.attempts,
                (unsigned long long)cs.delivered, (unsigned long long)cs.lost,
                (unsigned long long)cs.out_of_range);
    print_reconfigs(s, out);
    fprintf(out, "  output in %s/: state.csv, events.csv, summary.json\n", s->out_dir);
}

/* ---------------------------------------------------------------- plots */

/* One plotted vehicle's log: time, true position (north x, east y, depth z), altitude, and its
 * estimated position (NaN where state.csv has none); nav: its group navigates (not truth). */
enum { TR_T, TR_X, TR_Y, TR_Z, TR_A, TR_EX, TR_EY, TR_N };
typedef struct track {
    size_t n, cap;
    double *c[TR_N];
    int nav;
} track;

static int track_push(track *tr, const double v[TR_N]) {
    if (tr->n == tr->cap) {
        const size_t cap = tr->cap ? 2 * tr->cap : 256;
        for (int k = 0; k < TR_N; k++) { /* each kept as it grows: a failure frees nothing twice */
            double *q = realloc(tr->c[k], cap * sizeof *q);
            if (!q) return -1;
            tr->c[k] = q;
        }
        tr->cap = cap;
    }
    for (int k = 0; k < TR_N; k++) tr->c[k][tr->n] = v[k];
    tr->n++;
    return 0;
}

static void gp_quote(FILE *f, const char *s) {
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') fputc('\\', f);
        if (*s == '_') fputs("\\\\", f); /* no enhanced-text subscripts in names */
        fputc(*s, f);
    }
    fputc('"', f);
}

/* Close a plot file: SHOAL_OK, or SHOAL_ERR_IO naming it when opening it (f NULL), a write to it
 * or its close failed; *write_failed is then set (the run fails: a plot is a file like the
 * others), unlike a missing or failing gnuplot. */
static shoal_status plot_close(FILE *f, const char *path, int *write_failed, shoal_error *err) {
    if (!f) {
        *write_failed = 1;
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s", strerror(errno));
    }
    errno = 0;
    const int failed = ferror(f);
    if (fclose(f) != 0 || failed) {
        *write_failed = 1;
        return shoal_error_set(err, SHOAL_ERR_IO, path, 0, 0, "cannot write: %s",
                               strerror(errno ? errno : EIO));
    }
    return SHOAL_OK;
}

/* What the plot stages share: the run, the tracks read back from state.csv, the plotted area
 * (north x0..x1, east y0..y1, m) and what the data files hold. */
typedef struct plot_ctx {
    const shoal_scn_sim *s;
    const shoal_scn_def *d;
    char dir[SHOAL_SCN_PATH_MAX + 16];
    size_t nt, maxv; /* tracks read, at most maxv (output.plot_vehicles) */
    size_t *ids;     /* (nt) the vehicle id of each track */
    track *tr;       /* (nt) */
    double bx0, bx1, by0, by1, tmax;
    int have_bed; /* seabed.dat has a finite depth */
    size_t nareas, npts;
    int *write_failed;
    shoal_error *err;
} plot_ctx;

/* The columns the plots read from state.csv, found by name in its header line; the estimated
 * position's (PC_EX, PC_EY) only when some group navigates (the log has them then). */
enum { PC_T, PC_ID, PC_X, PC_Y, PC_Z, PC_ALT, PC_N, PC_EX = PC_N, PC_EY, PC_NE };
static const char *const plot_cols[PC_NE] = {"t_s", "id", "x_m", "y_m", "z_m", "altitude_m",
                                             SHOAL_CSV_NAME_EST_X, SHOAL_CSV_NAME_EST_Y};

/* The index of each of names[0..n) among the header's comma-separated column names; a missing
 * one is refused naming it and the file. */
static shoal_status csv_find_columns(const char *header, const char *path, const char *const *names,
                                     int n, int *idx, shoal_error *err) {
    for (int k = 0; k < n; k++) idx[k] = -1;
    int col = 0;
    for (const char *p = header;; col++) {
        const size_t len = strcspn(p, ",\r\n");
        for (int k = 0; k < n; k++)
            if (idx[k] < 0 && strlen(names[k]) == len && !strncmp(p, names[k], len)) idx[k] = col;
        if (p[len] != ',') break;
        p += len + 1;
    }
    for (int k = 0; k < n; k++)
        if (idx[k] < 0)
            return shoal_error_set(err, SHOAL_ERR_INVALID, path, 1, 0,
                                   "no column '%s' in the header line", names[k]);
    return SHOAL_OK;
}

/* Stage 1: the tracks of the first plot_vehicles logged vehicles, from state.csv, and the box
 * they span. */
static shoal_status plot_read_log(plot_ctx *P) {
    char path[SHOAL_SCN_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/state.csv", P->s->out_dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return shoal_error_set(P->err, SHOAL_ERR_IO, path, 0, 0, "cannot read: %s",
                               strerror(errno));
    shoal_status st = SHOAL_OK;
    char line[1024];
    int idx[PC_NE], last = 0;
    const int nav = shoal_fleet_nav_on(P->s->fleet); /* the log's header has them (runlog.c) */
    const int ncols = nav ? PC_NE : PC_N;
    idx[PC_EX] = idx[PC_EY] = -1;
    if (!fgets(line, sizeof line, f)) line[0] = '\0';
    if ((st = csv_find_columns(line, path, plot_cols, ncols, idx, P->err))) {
        fclose(f);
        return st;
    }
    for (int k = 0; k < ncols; k++) last = idx[k] > last ? idx[k] : last;
    P->bx0 = INFINITY, P->bx1 = -INFINITY, P->by0 = INFINITY, P->by1 = -INFINITY, P->tmax = 0;
    while (fgets(line, sizeof line, f)) {
        double v[PC_NE] = {0};
        int got = 0;
        char *p = line;
        for (int c = 0; c <= last; c++) {
            char *e;
            const double x = strtod(p, &e);
            for (int k = 0; k < ncols; k++)
                if (idx[k] == c && e != p) v[k] = x, got++;
            p = strchr(p, ',');
            if (!p) break;
            p++;
        }
        if (got != ncols) continue; /* not a row of numbers */
        const double t = v[PC_T], x = v[PC_X], y = v[PC_Y], z = v[PC_Z], a = v[PC_ALT];
        if (!(v[PC_ID] >= 0 && v[PC_ID] < (double)P->s->n)) continue; /* not one of ours */
        const size_t id = (size_t)v[PC_ID];
        size_t k = 0;
        while (k < P->nt && P->ids[k] != id) k++;
        if (k == P->nt) {
            if (P->nt == P->maxv) continue;
            P->ids[P->nt++] = id;
            /* a vehicle on the truth logs its true position as the estimate: not drawn twice */
            P->tr[k].nav = nav && P->d->groups[P->s->veh[id].group].navigation != SHOAL_NAV_TRUTH;
        }
        const double row[TR_N] = {t, x, y, z, a < 0 ? NAN : a, P->tr[k].nav ? v[PC_EX] : NAN,
                                  P->tr[k].nav ? v[PC_EY] : NAN};
        if (track_push(&P->tr[k], row)) {
            st = shoal_error_set(P->err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
            break;
        }
        P->bx0 = fmin(P->bx0, x);
        P->bx1 = fmax(P->bx1, x);
        P->by0 = fmin(P->by0, y);
        P->by1 = fmax(P->by1, y);
        P->tmax = fmax(P->tmax, t);
        if (isfinite(row[TR_EX]) && isfinite(row[TR_EY])) { /* the estimate drawn in the box too */
            P->bx0 = fmin(P->bx0, row[TR_EX]);
            P->bx1 = fmax(P->bx1, row[TR_EX]);
            P->by0 = fmin(P->by0, row[TR_EY]);
            P->by1 = fmax(P->by1, row[TR_EY]);
        }
    }
    fclose(f);
    if (!st && P->nt == 0)
        st = shoal_error_set(P->err, SHOAL_ERR_INVALID, path, 0, 0, "nothing logged to plot");
    return st;
}

/* Stage 2: the plotted area, the tracks' box grown to the mission polygons and by a margin. */
static void plot_bounds(plot_ctx *P) {
    const shoal_scn_def *d = P->d;
    for (size_t g = 0; g < d->ngroups; g++) {
        const shoal_scn_mission_def *m = &d->groups[g].mission;
        for (size_t i = 0; i < m->npoly; i++) {
            P->bx0 = fmin(P->bx0, m->poly_m[i][0]);
            P->bx1 = fmax(P->bx1, m->poly_m[i][0]);
            P->by0 = fmin(P->by0, m->poly_m[i][1]);
            P->by1 = fmax(P->by1, m->poly_m[i][1]);
        }
    }
    const double mx = 0.08 * fmax(P->bx1 - P->bx0, 20.0), my = 0.08 * fmax(P->by1 - P->by0, 20.0);
    P->bx0 -= mx;
    P->bx1 += mx;
    P->by0 -= my;
    P->by1 += my;
}

/* Stage 3: tracks.dat, one index block per vehicle: east north depth altitude time (true), then
 * estimated east and north (NaN for a vehicle on the truth). */
static shoal_status plot_tracks_data(plot_ctx *P) {
    char path[SHOAL_SCN_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/tracks.dat", P->dir);
    FILE *df = fopen(path, "w");
    if (!df) return plot_close(NULL, path, P->write_failed, P->err);
    for (size_t k = 0; k < P->nt; k++) {
        const track *t = &P->tr[k];
        char name[SHOAL_SCN_NAME_MAX + 16];
        shoal_scn_vehicle_name(P->d, P->ids[k], name, sizeof name);
        fprintf(df, "# %s\n", name);
        for (size_t j = 0; j < t->n; j++) {
            fprintf(df, "%.3f %.3f %.3f %.3f %.2f", t->c[TR_Y][j], t->c[TR_X][j], t->c[TR_Z][j],
                    t->c[TR_A][j], t->c[TR_T][j]);
            for (int e = TR_EY; e >= TR_EX; e--) /* east, then north */
                if (isfinite(t->c[e][j]))
                    fprintf(df, " %.3f", t->c[e][j]);
                else
                    fprintf(df, " NaN");
            fprintf(df, "\n");
        }
        fprintf(df, "\n\n");
    }
    return plot_close(df, path, P->write_failed, P->err);
}

/* Stage 4: seabed.dat, the seabed depth straight down from the surface (obstacles standing on
 * it included) on a 160 × 160 grid over the plotted area. */
static shoal_status plot_seabed_data(plot_ctx *P) {
    if (!P->s->world) return SHOAL_OK;
    enum { NG = 160 };
    char path[SHOAL_SCN_PATH_MAX + 64], num[64];
    double *qx = malloc(NG * NG * sizeof *qx), *qy = malloc(NG * NG * sizeof *qy),
           *qz = calloc(NG * NG, sizeof *qz), *qa = malloc(NG * NG * sizeof *qa);
    shoal_status st = SHOAL_OK;
    if (!qx || !qy || !qz || !qa) {
        st = shoal_error_set(P->err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
        goto out;
    }
    for (int a = 0; a < NG; a++)
        for (int b = 0; b < NG; b++) {
            qx[a * NG + b] = P->bx0 + (P->bx1 - P->bx0) * (a + 0.5) / NG;
            qy[a * NG + b] = P->by0 + (P->by1 - P->by0) * (b + 0.5) / NG;
        }
    shoal_world_altitude(P->s->world, NG * NG, qx, qy, qz, qa, NULL);
    snprintf(path, sizeof path, "%s/seabed.dat", P->dir);
    FILE *df = fopen(path, "w");
    if (df) {
        for (int a = 0; a < NG; a++) {
            for (int b = 0; b < NG; b++) {
                const double v = qa[a * NG + b];
                if (isfinite(v)) P->have_bed = 1;
                fprintf(df, "%.3f %.3f %s\n", qy[a * NG + b], qx[a * NG + b],
                        isfinite(v) ? (snprintf(num, sizeof num, "%.3f", v), num) : "NaN");
            }
            fprintf(df, "\n");
        }
    }
    st = plot_close(df, path, P->write_failed, P->err);
out:
    free(qx);
    free(qy);
    free(qz);
    free(qa);
    return st;
}

/* Stage 5: areas.dat (the survey and search polygons, closed) and points.dat (search targets,
 * rendezvous points). */
static shoal_status plot_areas_data(plot_ctx *P) {
    const shoal_scn_def *d = P->d;
    char path[SHOAL_SCN_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/areas.dat", P->dir);
    FILE *df = fopen(path, "w");
    if (df) {
        for (size_t g = 0; g < d->ngroups; g++) {
            const shoal_scn_mission_def *m = &d->groups[g].mission;
            if (!m->npoly) continue;
            for (size_t i = 0; i <= m->npoly; i++)
                fprintf(df, "%.3f %.3f\n", m->poly_m[i % m->npoly][1], m->poly_m[i % m->npoly][0]);
            fprintf(df, "\n\n");
            P->nareas++;
        }
    }
    shoal_status st = plot_close(df, path, P->write_failed, P->err);
    if (st) return st;
    snprintf(path, sizeof path, "%s/points.dat", P->dir);
    df = fopen(path, "w");
    if (df) {
        for (size_t g = 0; g < d->ngroups; g++) {
            const shoal_scn_mission_def *m = &d->groups[g].mission;
            if (m->kind == SHOAL_SCN_SEARCH) {
                fprintf(df, "%.3f %.3f target\n", m->target_m[1], m->target_m[0]);
                P->npts++;
            }
            if (m->kind == SHOAL_SCN_RENDEZVOUS) {
                fprintf(df, "%.3f %.3f rendezvous\n", m->point_m[1], m->point_m[0]);
                P->npts++;
            }
        }
    }
    return plot_close(df, path, P->write_failed, P->err);
}

/* The gnuplot line type of the k-th vehicle's lines in tracks.png and profiles.png: types 1-7
 * (purple, green, sky blue, orange, yellow, blue, red), cycling; 8 is black, the mission areas'
 * colour, so no vehicle is drawn in it. */
static size_t track_line_type(size_t k) { return 1 + k % 7; }

/* Stage 6: tracks.gp (plan view: the seabed as an image, the mission areas, every track with
 * its start — solid, and for a vehicle that navigates its estimated track dashed in the same
 * colour beside it —, the targets and meeting points), drawn into tracks.png. */
static shoal_status plot_tracks_script(plot_ctx *P) {
    const shoal_scn_def *d = P->d;
    const double bx0 = P->bx0, bx1 = P->bx1, by0 = P->by0, by1 = P->by1;
    char path[SHOAL_SCN_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/tracks.gp", P->dir);
    FILE *gp = fopen(path, "w");
    if (!gp) return plot_close(NULL, path, P->write_failed, P->err);
    {
        const double w = by1 - by0, h = bx1 - bx0;
        int pw = 1200, ph = (int)(1200.0 * h / w) + 60;
        if (ph > 1400) {
            ph = 1400;
            pw = (int)(1400.0 * w / h) + 200;
        }
        if (ph < 500) ph = 500;
        if (pw < 700) pw = 700;
        fprintf(gp,
                "# shoal run: plan view of %s (east across, north up). Redraw: gnuplot "
                "tracks.gp\nset terminal pngcairo size %d,%d font 'Sans,11'\n",
                d->name, pw, ph);
    }
    fprintf(gp, "cd '%s'\nset output '../tracks.png'\n", P->dir);
    fprintf(gp, "set title ");
    {
        char title[SHOAL_SCN_NAME_MAX + 80];
        snprintf(title, sizeof title, "%s: tracks over the seabed (%.0f s)", d->name, P->tmax);
        gp_quote(gp, title);
    }
    fprintf(gp, "\nset xlabel 'east y (m)'\nset ylabel 'north x (m)'\nset size ratio -1\n");
    fprintf(gp, "set xrange [%.3f:%.3f]\nset yrange [%.3f:%.3f]\n", by0, by1, bx0, bx1);
    fprintf(gp, "set key outside right top box opaque\nset grid front\n");
    fprintf(gp, "set palette defined (0 '#d8f0ff', 1 '#6fa8dc', 2 '#1c4587', 3 '#0b1a3a')\n");
    fprintf(gp, "set cblabel 'seabed depth (m)'\n");
    fprintf(gp, "plot ");
    int first = 1;
    if (P->have_bed) {
        fprintf(gp, "'seabed.dat' using 1:2:3 with image notitle");
        first = 0;
    }
    if (P->nareas) {
        fprintf(gp,
                "%s'areas.dat' using 1:2 with lines dt 2 lw 2 lc rgb '#000000' title 'mission "
                "areas'",
                first ? "" : ", \\\n     ");
        first = 0;
    }
    for (size_t k = 0; k < P->nt; k++) {
        char name[SHOAL_SCN_NAME_MAX + 16];
        shoal_scn_vehicle_name(d, P->ids[k], name, sizeof name);
        const size_t lt = track_line_type(k);
        fprintf(gp, "%s'tracks.dat' index %zu using 1:2 with lines lw 2 lt %zu title ",
                first ? "" : ", \\\n     ", k, lt);
        if (P->tr[k].nav) { /* the key says which line is which */
            char both[SHOAL_SCN_NAME_MAX + 40];
            snprintf(both, sizeof both, "%s true", name);
            gp_quote(gp, both);
            /* its estimate (columns 6, 7) dashed in the same colour: where it believes it was */
            fprintf(gp,
                    ", \\\n     'tracks.dat' index %zu using 6:7 with lines lw 1.5 lt %zu dt 2 "
                    "title ",
                    k, lt);
            snprintf(both, sizeof both, "%s estimated", name);
            gp_quote(gp, both);
        } else {
            gp_quote(gp, name);
        }
        fprintf(gp,
                ", \\\n     'tracks.dat' index %zu every ::0::0 using 1:2 with points pt 7 ps 1.2 "
                "lt %zu notitle",
                k, lt);
        first = 0;
    }
    if (P->npts)
        fprintf(gp, ", \\\n     'points.dat' using 1:2 with points pt 3 ps 3 lw 2 lc rgb '#cc0000' "
                    "title 'target / meeting point'");
    fprintf(gp, "\n");
    shoal_status st = plot_close(gp, path, P->write_failed, P->err);
    if (!st && P->s->draw) st = P->s->draw(path, P->err);
    return st;
}

/* Stage 7: profiles.gp (depth, and altitude above the seabed, against time), drawn into
 * profiles.png. */
static shoal_status plot_profiles_script(plot_ctx *P) {
    const shoal_scn_def *d = P->d;
    char path[SHOAL_SCN_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/profiles.gp", P->dir);
    FILE *gp = fopen(path, "w");
    if (!gp) return plot_close(NULL, path, P->write_failed, P->err);
    fprintf(gp,
            "# shoal run: depth and altitude of %s. Redraw: gnuplot profiles.gp\n"
            "set terminal pngcairo size 1200,900 font 'Sans,11'\ncd '%s'\n"
            "set output '../profiles.png'\nset multiplot layout 2,1\n"
            "set key outside right top\nset grid\nset xrange [0:%.3f]\n",
            d->name, P->dir, P->tmax > 0 ? P->tmax : 1.0);
    fprintf(gp, "set title ");
    {
        char title[SHOAL_SCN_NAME_MAX + 40];
        snprintf(title, sizeof title, "%s: depth", d->name);
        gp_quote(gp, title);
    }
    fprintf(gp, "\nset ylabel 'depth z (m)'\nset yrange [*:*] reverse\nplot ");
    for (size_t k = 0; k < P->nt; k++) {
        char name[SHOAL_SCN_NAME_MAX + 16];
        shoal_scn_vehicle_name(d, P->ids[k], name, sizeof name);
        fprintf(gp, "%s'tracks.dat' index %zu using 5:3 with lines lw 1.5 lt %zu title ",
                k ? ", \\\n     " : "", k, track_line_type(k));
        gp_quote(gp, name);
    }
    fprintf(gp, "\nset title 'altitude above the seabed'\nset ylabel 'altitude (m)'\n"
                "set xlabel 'time (s)'\nset yrange [0:*] noreverse\n");
    if (P->have_bed) {
        fprintf(gp, "plot ");
        for (size_t k = 0; k < P->nt; k++) {
            char name[SHOAL_SCN_NAME_MAX + 16];
            shoal_scn_vehicle_name(d, P->ids[k], name, sizeof name);
            fprintf(gp, "%s'tracks.dat' index %zu using 5:4 with lines lw 1.5 lt %zu title ",
                    k ? ", \\\n     " : "", k, track_line_type(k));
            gp_quote(gp, name);
        }
        fprintf(gp, "\n");
    } else {
        fprintf(gp, "set label 1 'open water: no seabed' at graph 0.5, graph 0.5 center\n"
                    "plot 2 notitle lc rgb 'white'\n");
    }
    fprintf(gp, "unset multiplot\n");
    shoal_status st = plot_close(gp, path, P->write_failed, P->err);
    if (!st && P->s->draw) st = P->s->draw(path, P->err);
    return st;
}

shoal_status shoal_scn_plot(shoal_scn_sim *s, int *write_failed, shoal_error *err) {
    *write_failed = 0;
    plot_ctx P;
    memset(&P, 0, sizeof P);
    P.s = s;
    P.d = s->def;
    P.write_failed = write_failed;
    P.err = err;
    snprintf(P.dir, sizeof P.dir, "%s/plot", s->out_dir);
    if (mkdir(P.dir, 0755) && errno != EEXIST)
        return shoal_error_set(err, SHOAL_ERR_IO, P.dir, 0, 0, "cannot make: %s", strerror(errno));
    P.maxv = P.d->output.plot_vehicles;
    P.ids = calloc(P.maxv, sizeof *P.ids);
    P.tr = calloc(P.maxv, sizeof *P.tr);
    shoal_status st = SHOAL_OK;
    if (!P.ids || !P.tr) st = shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    if (!st) st = plot_read_log(&P);
    if (!st) plot_bounds(&P);
    if (!st) st = plot_tracks_data(&P);
    if (!st) st = plot_seabed_data(&P);
    if (!st) st = plot_areas_data(&P);
    if (!st) st = plot_tracks_script(&P);
    if (!st) st = plot_profiles_script(&P);
    for (size_t k = 0; P.tr && k < P.nt; k++) {
        for (int c = 0; c < TR_N; c++) free(P.tr[k].c[c]);
    }
    free(P.tr);
    free(P.ids);
    return st;
}
