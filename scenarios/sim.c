/* sim.c — one scenario run, the top of scenarios/: the options, the run built (sim_create.c),
 * its logs opened (runlog.c), then the tick loop calling the stages in order — sense
 * (measure.c), shard exchange (shard.c), measure (measure.c), comms (broadcast.c), events
 * (reconfigure.c), DDS commands, behave (behave.c), log (runlog.c), DDS output — and the
 * fleet's steps between ticks;
 * checkpoints on time, the end of the run, the summary (report.c). The tick is described in
 * shoal_scenario.h; which file calls which in scenarios/README.md.
 *
 * Time is counted in dt steps (an integer), t = step·dt, so ticks, logs and checkpoints fall on
 * the same steps in a run and in its resumption. The fleet does guidance → control → actuators
 * → RK4 inside shoal_fleet_step; the stages only write its hooks (altitude, current), its
 * setpoints (shoal_fleet_command), and freeze or reconfigure lanes between steps.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../fleet/dds/shoal_dds.h"
#include "scn_internal.h"

void shoal_scn_run_opts_default(shoal_scn_run_opts *o) {
    memset(o, 0, sizeof *o);
    o->plots = -1;
    o->progress_every_s = 0.5;
    o->dds_domain = -1;
}

/* A line "Key:  N kB" of /proc/self/status, in bytes; 0 where it cannot be read (not Linux). */
static size_t proc_status_bytes(const char *key) {
    FILE *f = fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    size_t kb = 0, len = strlen(key);
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, key, len) && line[len] == ':') {
            kb = (size_t)strtoull(line + len + 1, NULL, 10);
            break;
        }
    fclose(f);
    return kb * 1024;
}

/* ---------------------------------------------------------------- the run */

/* What this layer holds besides the fleet and the world: per-vehicle records and sensing
 * arrays, the plan's waypoint pool and coverage grids, the world's attachment to the fleet,
 * comms, commanded routes. */
static size_t scn_bytes(const shoal_scn_sim *s) {
    const shoal_scn_def *d = s->def;
    size_t b = sizeof *s + s->n * (sizeof *s->veh + sizeof *s->alt + sizeof *s->thrust) +
               s->nfollow * sizeof *s->follow + s->capwp * sizeof *s->wp +
               d->ngroups * sizeof *s->grt + (d->nevents ? d->nevents : 1) * sizeof *s->rec;
    for (size_t g = 0; g < d->ngroups; g++)
        if (s->grid && s->grid[g])
            b += 2 * (size_t)s->grt[g].gnx * s->grt[g].gny; /* grid and inside, a byte a cell */
    if (s->cmd_route) b += s->n * sizeof *s->cmd_route;
    return b + shoal_fleet_world_bytes(s->fw) + shoal_scn_comms_bytes(s->comms);
}

/* Vehicles in a state, of those this process runs (a shard's own; every one unsharded). */
static size_t count_state(const shoal_scn_sim *s, int state) {
    size_t c = 0;
    for (size_t i = s->lane_first; i < s->lane_end; i++) c += s->veh[i].state == state;
    return c;
}

/* ---------------------------------------------------------------- before anything is built */

/* The options that need no scenario: an output folder, a duration in range. */
static shoal_status check_opts(const shoal_scn_run_opts *o, shoal_error *err) {
    if (!o->out_dir || !o->out_dir[0])
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "no output folder");
    if (o->duration_s < 0 || o->duration_s > SHOAL_SCN_DURATION_MAX_S || isnan(o->duration_s))
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "duration must be in (0, %g] s (got %g)", SHOAL_SCN_DURATION_MAX_S,
                               o->duration_s);
    if (strlen(o->out_dir) >= SHOAL_SCN_PATH_MAX)
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "the output folder name is %zu characters, over the limit of %d",
                               strlen(o->out_dir), SHOAL_SCN_PATH_MAX - 1);
    return SHOAL_OK;
}

/* Which scenario file the run reads: the one given, or a resumption's from its checkpoint's
 * header (with the duration, vehicle limit and the file's hash it ran with). */
static shoal_status scenario_of(const char *scenario_path, shoal_scn_run_opts *o, char *path,
                                size_t n, uint64_t *want_hash, shoal_error *err) {
    if (!o->resume) {
        snprintf(path, n, "%s", scenario_path);
        return SHOAL_OK;
    }
    double dur = 0;
    uint64_t maxv = 0;
    shoal_status st = shoal_scn_checkpoint_peek(o->out_dir, path, n, want_hash, &dur, &maxv, err);
    if (st) return st;
    o->duration_s = dur;
    o->max_vehicles = (size_t)maxv;
    return SHOAL_OK;
}

/* --dds D and --dds-rate HZ over the scenario's output.dds. */
static shoal_status dds_overrides(shoal_scn_def *def, const shoal_scn_run_opts *o,
                                  shoal_error *err) {
    if (o->dds_domain >= 0) { /* --dds D */
        if (o->dds_domain > (int)SHOAL_DDS_DOMAIN_MAX)
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "opts.dds_domain: the domain must be in [0, %d] (got %d)",
                                   (int)SHOAL_DDS_DOMAIN_MAX, o->dds_domain);
        def->output.dds = 1;
        def->output.dds_domain = (unsigned)o->dds_domain;
        if (def->output.dds_rate_hz > def->guidance_rate_hz)
            def->output.dds_rate_hz = def->guidance_rate_hz;
    }
    if (o->dds_rate_hz > 0) { /* --dds-rate HZ */
        if (o->dds_rate_hz > def->guidance_rate_hz * (1.0 + 1e-12))
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "opts.dds_rate_hz: snapshots go out on ticks, at most the "
                                   "scenario's guidance_rate_hz = %g Hz (got %g)",
                                   def->guidance_rate_hz, o->dds_rate_hz);
        def->output.dds_rate_hz = o->dds_rate_hz;
    }
    return SHOAL_OK;
}

/* The loaded scenario against the run's options: a resumption reads the same file, the vehicle
 * limit, the DDS overrides, the fleet's name and the DDS configuration (*fleet: the name on
 * DDS), then the output folder is made. Nothing is written before all of it holds. */
static shoal_status check_loaded(shoal_scn_def *def, const shoal_scn_run_opts *o, const char *path,
                                 uint64_t want_hash, const char **fleet, shoal_error *err) {
    shoal_status st;
    if (o->resume && def->source_hash != want_hash)
        return shoal_error_set(err, SHOAL_ERR_INVALID, path, 0, 0,
                               "the scenario file changed since the checkpoint in %s was written "
                               "(a resumed run must read the same file)",
                               o->out_dir);
    if ((st = shoal_scn_limit_vehicles(def, o->max_vehicles, err))) return st;
    if ((st = dds_overrides(def, o, err))) return st;
    /* The fleet's name and the DDS configuration, checked before anything is written. */
    const int uses_dds = def->output.dds || o->shard_n > 0;
    if (!uses_dds && (o->fleet || o->dds_config || o->accept_commands))
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "opts.fleet, opts.dds_config and opts.accept_commands are for a run "
                               "on DDS: give opts.dds_domain (or output.dds in the scenario, or "
                               "opts.shard_n)");
    *fleet = o->fleet ? o->fleet : def->name;
    if (uses_dds && ((st = shoal_dds_fleet_check(*fleet,
                                                 o->fleet ? "opts.fleet"
                                                          : "the scenario's name, the fleet's on "
                                                            "DDS unless opts.fleet is given",
                                                 err)) ||
                     (o->dds_config && (st = shoal_dds_config_check(o->dds_config, err)))))
        return st;
    return shoal_scn_make_dir(o->out_dir, err);
}

/* ---------------------------------------------------------------- up to the first tick */

/* The run's options the stages read, copied into the built sim. */
static void take_opts(shoal_scn_sim *s, const shoal_scn_run_opts *o, const char *fleet,
                      double load_s) {
    s->startup.load_s = load_s;
    snprintf(s->out_dir, sizeof s->out_dir, "%s", o->out_dir);
    s->draw = o->draw;
    shoal_scn_copy(s->dds_fleet, sizeof s->dds_fleet, fleet); /* checked: at most 31 */
    s->dds_config = o->dds_config;
    s->dds_accept_commands = o->accept_commands;
    s->state_log_bytes = s->events_log_bytes = -1;
}

/* Everything that can refuse the run once it is built (the shard's limits, a resumption's
 * checkpoint and logs, the shard, DDS), then the logs opened and the start logged. */
static shoal_status open_run(shoal_scn_sim *s, const shoal_scn_run_opts *o, shoal_error *err) {
    const shoal_scn_def *def = s->def;
    shoal_status st;
    if (o->shard_n > 0 && (o->resume || o->checkpoint_every_s > 0))
        return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0,
                               "opts.shard_n cannot be combined with checkpoints or opts.resume");
    /* Resuming, the logs are cut back only once everything that can refuse the resume has
     * (checkpoint, logs, shard, DDS): a failed resume leaves the folder as it was. */
    if (o->resume && ((st = shoal_scn_checkpoint_read(s, err)) ||
                      (st = shoal_scn_check_log(s->out_dir, "state.csv", shoal_scn_state_header(s),
                                                s->state_log_bytes, err)) ||
                      (st = shoal_scn_check_log(s->out_dir, "events.csv", shoal_scn_events_header,
                                                s->events_log_bytes, err))))
        return st;
    if (o->shard_n > 0 && (st = shoal_scn_shard_open(s, o->shard_k, o->shard_n, o->shard_domain,
                                                     o->shard_timeout_s, err)))
        return st;
    /* After the shard: a shard publishes and takes commands for its own vehicles only. */
    if (def->output.dds && (st = shoal_scn_dds_open(s, err))) return st;
    if (s->dds) s->event_out = shoal_scn_dds_event; /* every event on DDS too */
    if (!(s->state_log = shoal_scn_open_log(s->out_dir, "state.csv", shoal_scn_state_header(s),
                                            s->state_log_bytes, err)) ||
        !(s->events_log = shoal_scn_open_log(s->out_dir, "events.csv", shoal_scn_events_header,
                                             s->events_log_bytes, err)))
        return SHOAL_ERR_IO;
    /* A resumed run adds no row of its own: its logs read as the uninterrupted run's. */
    if (!o->resume)
        shoal_scn_event_log(s, (size_t)-1, "start", "%s: %zu vehicles, %zu groups, %g s", def->name,
                            s->n, def->ngroups, s->duration_s);
    /* The world's answers for the state the first tick starts from (a resumed run's too: the
     * uninterrupted run had them from the query that ended its previous chunk). */
    if (s->fw) shoal_fleet_world_query(s->fw);
    return SHOAL_OK;
}

/* Start-up ends where the first tick begins; what the run holds is allocated. */
static void startup_measure(shoal_scn_sim *s, double t_entry) {
    s->startup.fleet_bytes = shoal_fleet_bytes(s->fleet);
    s->startup.scn_bytes = scn_bytes(s);
    s->startup.rss_first = proc_status_bytes("VmRSS");
    s->startup.total_s = shoal_scn_wall_now() - t_entry;
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    s->startup.cpu_s = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------------------------------------------------------------- the ticks */

/* The tick loop's clock: dt steps to the end, checkpoints every ck_every steps (0: none), the
 * step it started from, and the wall clock of this part of the run. */
typedef struct run_clock {
    double dt;
    uint64_t end_step, ck_every, first_step, next_ck;
    double wall0, wall_before, wall_last;
} run_clock;

static void clock_start(run_clock *c, const shoal_scn_sim *s, const shoal_scn_run_opts *o) {
    c->dt = s->def->dt_s;
    c->end_step = (uint64_t)floor(s->duration_s / c->dt + 0.5);
    c->ck_every = o->checkpoint_every_s > 0 ? (uint64_t)floor(o->checkpoint_every_s / c->dt + 0.5)
                                            : 0;
    c->first_step = s->step;
    c->next_ck = c->ck_every ? (s->step / c->ck_every + 1) * c->ck_every : UINT64_MAX;
}

/* A checkpoint holds the state at the top of a tick, before anything of it ran: every
 * ck_every steps, and when the run is stopped. */
static shoal_status checkpoint_due(shoal_scn_sim *s, run_clock *c, double t, int stop,
                                   shoal_error *err) {
    if (!c->ck_every || s->step == c->first_step || !(s->step >= c->next_ck || stop))
        return SHOAL_OK;
    s->wall_s = c->wall_before + (shoal_scn_wall_now() - c->wall0);
    shoal_status st = shoal_scn_checkpoint_write(s, err);
    if (st) return st;
    if (s->dds) { /* not a row of events.csv: a resumed run's log must not differ */
        char text[SHOAL_SCN_PATH_MAX + 64];
        snprintf(text, sizeof text, "state at %.2f s in %s/checkpoint.bin", t, s->out_dir);
        shoal_scn_dds_event(s, (size_t)-1, "checkpoint", text);
    }
    c->next_ck = (s->step / c->ck_every + 1) * c->ck_every;
    return SHOAL_OK;
}

/* The stages of one tick at t, in order (shoal_scenario.h describes the tick). */
static shoal_status tick_stages(shoal_scn_sim *s, double t, shoal_error *err) {
    shoal_status st;
    /* Sense first: it reads only this process's lanes, and what it decides at t (a collision,
     * a containment freeze) then travels with the state at t, so a replica stops broadcasting
     * at the tick its owner does. */
    shoal_scn_sense(s, t);
    if (s->shard && (st = shoal_scn_shard_sync(s, t, err))) return st;
    shoal_scn_measure(s, t);
    shoal_scn_comms_tick(s, t);
    shoal_scn_events_tick(s, t);
    if (s->dds) shoal_scn_dds_commands(s, t); /* between steps, before the behaviours */
    shoal_scn_behave(s, t);
    shoal_scn_log_tick(s, t);
    if (s->log_errno && (st = shoal_scn_logs_flush(s, err))) return st;
    if (s->dds) shoal_scn_dds_tick(s, t);
    return SHOAL_OK;
}

/* opts.progress, every progress_every_s of wall time, at the last tick and when the run ends
 * for want of active vehicles (last). */
static void report_progress(const shoal_scn_sim *s, const shoal_scn_run_opts *o, run_clock *c,
                            double t, size_t active, int last) {
    const double wnow = shoal_scn_wall_now();
    if (!o->progress ||
        !(wnow - c->wall_last >= o->progress_every_s || s->step >= c->end_step || last))
        return;
    c->wall_last = wnow;
    shoal_scn_progress p;
    p.t_s = t;
    p.duration_s = s->duration_s;
    p.wall_s = c->wall_before + (wnow - c->wall0);
    const double sim_done = (double)(s->step - c->first_step) * c->dt;
    p.rtf = wnow > c->wall0 ? sim_done / (wnow - c->wall0) : 0.0;
    p.eta_s = p.rtf > 0 ? (s->duration_s - t) / p.rtf : 0.0;
    p.active = active;
    p.done = count_state(s, SCN_DONE);
    p.frozen = count_state(s, SCN_FROZEN);
    o->progress(o->user, &p);
}

/* Hold the pace: simulated time so far / max_rtf of wall time. A signal wakes the sleep early;
 * the stop flag is read at the top of the next tick. */
static void hold_pace(const shoal_scn_sim *s, const shoal_scn_run_opts *o, const run_clock *c) {
    if (!(o->max_rtf > 0)) return;
    const double ahead = (double)(s->step - c->first_step) * c->dt / o->max_rtf -
                         (shoal_scn_wall_now() - c->wall0);
    if (ahead > 0) {
        struct timespec ts = {(time_t)ahead, (long)((ahead - floor(ahead)) * 1e9)};
        nanosleep(&ts, NULL);
    }
}

/* Tick after tick, the fleet's steps between them, until the end, a stop, or no vehicle left
 * active; s->wall_s then holds the wall time of every part of the run. */
static shoal_status run_ticks(shoal_scn_sim *s, const shoal_scn_run_opts *o, shoal_error *err) {
    const shoal_scn_def *def = s->def;
    shoal_status st = SHOAL_OK;
    run_clock c;
    clock_start(&c, s, o);
    c.wall0 = shoal_scn_wall_now();
    c.wall_before = s->wall_s;
    c.wall_last = c.wall0;
    for (;;) {
        const double t = (double)s->step * c.dt;
        const int stop = o->stop && *o->stop;
        if ((st = checkpoint_due(s, &c, t, stop, err))) return st;
        if (stop) {
            s->interrupted = 1;
            shoal_scn_event_log(s, (size_t)-1, "interrupted", "stopped at %.2f s", t);
            break;
        }
        if ((st = tick_stages(s, t, err))) return st;
        const size_t active = count_state(s, SCN_ACTIVE);
        /* None active: the run ends, as one process does when every vehicle is done. A shard
         * whose own vehicles are done goes on (logging them parked, as one process would) while
         * a remote vehicle it hears is active, so it ends where that vehicle's shard does. */
        const int none = active == 0 && !(s->shard && shoal_scn_shard_remote_active(s));
        report_progress(s, o, &c, t, active, none);
        if (s->step >= c.end_step) break;
        if (none) {
            /* A shard's vehicles are all done: its peers get their final (parked) states for
             * the next tick and stop waiting for them (shard.c), so it may leave now. */
            if (s->shard &&
                (st = shoal_scn_shard_publish(s, (double)(s->step + def->tick_steps) * c.dt, err)))
                return st;
            break;
        }
        hold_pace(s, o, &c);
        if (s->fw)
            shoal_fleet_world_step(s->fw, def->tick_steps);
        else
            shoal_fleet_step(s->fleet, def->tick_steps);
        s->step += def->tick_steps;
        s->tick++;
    }
    s->wall_s = c.wall_before + (shoal_scn_wall_now() - c.wall0);
    return SHOAL_OK;
}

/* ---------------------------------------------------------------- the end of the run */

/* The last measures and the end row, then both logs closed (and checked) before the summary
 * says the run is complete. */
static shoal_status close_run(shoal_scn_sim *s, shoal_error *err) {
    const shoal_scn_def *def = s->def;
    const double t_end = (double)s->step * def->dt_s;
    shoal_status st;
    s->startup.rss_peak = proc_status_bytes("VmHWM");
    if (!s->interrupted) {
        shoal_fleet_view v;
        shoal_fleet_get_view(s->fleet, &v);
        for (size_t g = 0; g < def->ngroups; g++)
            if (def->groups[g].mission.kind == SHOAL_SCN_RENDEZVOUS)
                shoal_scn_rendezvous_measure(s, g, t_end, &v, 1);
    }
    shoal_scn_event_log(s, (size_t)-1, "end", "at %.2f s: %zu active, %zu done, %zu frozen", t_end,
                        count_state(s, SCN_ACTIVE), count_state(s, SCN_DONE),
                        count_state(s, SCN_FROZEN));
    if ((st = shoal_scn_logs_flush(s, err))) return st;
    FILE *logs[2] = {s->state_log, s->events_log};
    const char *names[2] = {"state.csv", "events.csv"};
    s->state_log = s->events_log = NULL;
    for (int k = 0; k < 2; k++) {
        errno = 0;
        if (fclose(logs[k]) != 0 && !s->log_errno) shoal_scn_log_failed(s, names[k]);
    }
    return shoal_scn_logs_flush(s, err);
}

/* summary.json, the readable summary (and a shard's line) to o->summary when not NULL, the
 * caller's result. */
static shoal_status report_run(shoal_scn_sim *s, const shoal_scn_run_opts *o, shoal_scn_result *res,
                               shoal_error *err) {
    shoal_status st = shoal_scn_write_summary(s, err);
    if (st) return st;
    if (o->summary) shoal_scn_print_summary(s, o->summary);
    if (o->summary && s->shard) {
        size_t f0, f1;
        uint64_t applied;
        double waited;
        shoal_scn_shard_stats(s, &f0, &f1, &applied, &waited);
        fprintf(o->summary,
                "shard %u/%u: vehicles %zu..%zu, %llu remote states applied, %.2f s waiting\n",
                o->shard_k, o->shard_n, f0, f1 - 1, (unsigned long long)applied, waited);
    }
    if (res) {
        res->interrupted = s->interrupted;
        res->t_end_s = (double)s->step * s->def->dt_s;
        res->state_hash = shoal_scn_state_hash(s);
        res->active = count_state(s, SCN_ACTIVE);
        res->done = count_state(s, SCN_DONE);
        res->frozen = count_state(s, SCN_FROZEN);
    }
    return SHOAL_OK;
}

/* The plots (opts.plots, else the scenario's output.plots) when there is a state log: a file
 * that cannot be written fails the run, a missing gnuplot only fills res->plot_error. */
static shoal_status plot_run(shoal_scn_sim *s, const shoal_scn_run_opts *o, shoal_scn_result *res,
                             shoal_error *err) {
    const int plots = o->plots >= 0 ? o->plots : s->def->output.plots;
    if (!plots || !s->log_every_steps) return SHOAL_OK;
    shoal_error perr;
    int write_failed = 0;
    if (shoal_scn_plot(s, &write_failed, &perr)) {
        if (write_failed) {
            if (err) *err = perr;
            return SHOAL_ERR_IO;
        }
        if (res) shoal_error_format(&perr, res->plot_error, sizeof res->plot_error);
    } else if (res) {
        res->plotted = s->draw != NULL;
    }
    return SHOAL_OK;
}

shoal_status shoal_scn_run(const char *scenario_path, const shoal_scn_run_opts *o,
                           shoal_scn_result *res, shoal_error *err) {
    shoal_status st;
    shoal_scn_def def;
    shoal_scn_run_opts opts = *o;
    char path[SHOAL_SCN_PATH_MAX];
    uint64_t want_hash = 0;
    const char *fleet = NULL;
    const double t_entry = shoal_scn_wall_now();
    if ((st = check_opts(&opts, err)) ||
        (st = scenario_of(scenario_path, &opts, path, sizeof path, &want_hash, err)) ||
        (st = shoal_scn_load(path, &def, err)))
        return st;
    if ((st = check_loaded(&def, &opts, path, want_hash, &fleet, err))) {
        shoal_scn_free(&def);
        return st;
    }
    const double load_s = shoal_scn_wall_now() - t_entry;
    shoal_scn_sim *s = NULL;
    if ((st = shoal_scn_sim_create(&def, &opts, &s, err))) {
        shoal_scn_free(&def);
        return st;
    }
    take_opts(s, &opts, fleet, load_s);
    if (res) memset(res, 0, sizeof *res);
    if ((st = open_run(s, &opts, err))) goto out;
    startup_measure(s, t_entry);
    if (!(st = run_ticks(s, &opts, err)) && !(st = shoal_scn_shard_finish(s, err)) &&
        !(st = close_run(s, err)) && !(st = report_run(s, &opts, res, err)))
        st = plot_run(s, &opts, res, err);
out:
    if (s && s->shard) shoal_scn_shard_close(s);
    if (s && s->dds) shoal_scn_dds_close(s);
    shoal_scn_sim_destroy(s);
    shoal_scn_free(&def);
    return st;
}
