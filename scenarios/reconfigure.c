/* reconfigure.c — the scenario's scheduled reconfigurations: a module dropped or swapped on a
 * lane at its time (the fleet re-assembles the vehicle and re-designs its controllers), with
 * what changed recorded for the summary and logged; resume replays them (checkpoint.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scn_internal.h"

/* "depth ahrs dvl gps modem ..." of a suite's kinds (shoal_sensor_kind_name), "none" for none. */
static void sensor_kinds(unsigned has, char *buf, size_t n) {
    size_t k = 0;
    buf[0] = 0;
    for (int q = 0; q < SHOAL_SENSOR_KINDS; q++)
        if (has & (1u << q))
            k += (size_t)snprintf(buf + k, k < n ? n - k : 0, "%s%s", k ? " " : "",
                                  shoal_sensor_kind_name(1u << q));
    if (!has) snprintf(buf, n, "none");
}

/* What a suite's navigation integrates: "dvl" (bottom lock or water track), else "speed" (the
 * propeller's estimate through the water), else "none". */
static const char *velocity_source(unsigned has) {
    return has & SHOAL_SENSOR_DVL ? "dvl" : has & SHOAL_SENSOR_SPEED ? "speed" : "none";
}

shoal_status shoal_scn_apply_event(shoal_scn_sim *s, size_t ei, double t, int log,
                                   shoal_error *err) {
    const shoal_scn_event *E = &s->def->events[ei];
    scn_reconfig *R = &s->rec[ei];
    const size_t lane = E->lane;
    shoal_vehicle_def *work = malloc(sizeof *work);
    if (!work) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "out of memory");
    *work = *shoal_fleet_lane_def(s->fleet, lane);
    const shoal_vehicle *before = &shoal_fleet_lane_vehicle(s->fleet, lane)->v;
    R->t_s = t;
    R->mass_before_kg = before->mass_kg;
    R->wb_before_N = before->weight_N - before->buoyancy_N;
    R->length_before_m = before->length_m;
    memcpy(R->rg_before_m, before->rg_m, sizeof R->rg_before_m);
    R->energy_before_J = before->energy_J;
    R->hotel_before_W = before->hotel_W;
    const unsigned sensors_before = before->sensors.has;
    int mi = -1;
    for (size_t k = 0; k < work->nmod && mi < 0; k++)
        if (!strcmp(work->mods[k].name, E->module)) mi = (int)k;
    shoal_status st = mi < 0 ? shoal_error_set(err, SHOAL_ERR_UNKNOWN, s->def->source, E->line,
                                               E->column, "no module '%s' on %s", E->module,
                                               E->vehicle)
                      : E->kind == SHOAL_SCN_EVENT_DROP
                          ? shoal_vehicle_def_remove(work, (size_t)mi, err)
                          : shoal_vehicle_def_replace(work, (size_t)mi, &E->with, err);
    if (!st) st = shoal_fleet_reconfigure(s->fleet, lane, work, err);
    free(work);
    if (st) {
        R->failed = 1;
        char buf[700];
        if (log)
            shoal_scn_event_log(s, lane, "reconfigure_failed", "%s",
                                shoal_error_format(err, buf, sizeof buf));
        return st;
    }
    const shoal_vehicle *after = &shoal_fleet_lane_vehicle(s->fleet, lane)->v;
    R->applied = 1;
    R->mass_after_kg = after->mass_kg;
    R->wb_after_N = after->weight_N - after->buoyancy_N;
    R->length_after_m = after->length_m;
    memcpy(R->rg_after_m, after->rg_m, sizeof R->rg_after_m);
    R->energy_after_J = after->energy_J;
    R->hotel_after_W = after->hotel_W;
    s->veh[lane].nreconfig++; /* the world attachment takes the new hull at its next query */
    if (log)
        shoal_scn_event_log(s, lane, "reconfigured",
                            "%s %s%s%s: mass %.3f -> %.3f kg, W-B %+.3f -> %+.3f N, length %.3f "
                            "-> %.3f m, battery %.1f -> %.1f Wh, hotel %.2f -> %.2f W; "
                            "controllers re-designed",
                            E->kind == SHOAL_SCN_EVENT_DROP ? "dropped" : "swapped", E->module,
                            E->kind == SHOAL_SCN_EVENT_SWAP ? " for " : "",
                            E->kind == SHOAL_SCN_EVENT_SWAP ? E->with.name : "", R->mass_before_kg,
                            R->mass_after_kg, R->wb_before_N, R->wb_after_N, R->length_before_m,
                            R->length_after_m, R->energy_before_J / 3600.0,
                            R->energy_after_J / 3600.0, R->hotel_before_W, R->hotel_after_W);
    /* The suite is the modules': what the vehicle can measure changes at that instant, and with
     * it the velocity the navigation integrates (the DVL's, else the speed sensor's: one of them
     * stays, the loader and shoal_fleet_reconfigure refuse the rest). */
    if (log && after->sensors.has != sensors_before) {
        char was[128], now[128], vel[256] = "";
        sensor_kinds(sensors_before, was, sizeof was);
        sensor_kinds(after->sensors.has, now, sizeof now);
        const int mode = s->def->groups[s->veh[lane].group].navigation;
        const int nav = mode != SHOAL_NAV_TRUTH;
        const unsigned has = after->sensors.has;
        const char *vs_was = velocity_source(sensors_before), *vs_now = velocity_source(has);
        if (nav && strcmp(vs_was, vs_now))
            snprintf(vel, sizeof vel, "; velocity source %s -> %s%s", vs_was, vs_now,
                     has & SHOAL_SENSOR_DVL ? ""
                     : mode == SHOAL_NAV_EKF
                         ? ": the ekf on the propeller's speed estimate through the water plus "
                           "its estimated current"
                         : ": dead reckoning on the propeller's speed estimate through the water "
                           "(no current estimate)");
        shoal_scn_event_log(s, lane, "sensors_changed", "sensors %s -> %s%s%s", was, now, vel,
                            nav && !(has & SHOAL_SENSOR_AHRS)
                                ? "; no AHRS left: the heading is then taken as exact"
                                : "");
    }
    return SHOAL_OK;
}

void shoal_scn_events_tick(shoal_scn_sim *s, double t) {
    const shoal_scn_def *d = s->def;
    while (s->next_event < d->nevents && d->events[s->next_event].time_s <= t + 1e-9) {
        const size_t e = s->next_event++;
        if (s->veh[d->events[e].lane].state == SCN_FROZEN) {
            shoal_scn_event_log(s, d->events[e].lane, "reconfigure_skipped",
                                "the vehicle is frozen");
            continue;
        }
        shoal_error err;
        shoal_scn_apply_event(s, e, t, 1, &err);
    }
}
