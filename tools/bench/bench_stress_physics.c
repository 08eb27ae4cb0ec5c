/* ngrid-bench stress: the physics scenarios, each judged against the
 * criteria of its row of the scenario table (bench_stress.c). */
#include "bench_stress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* coincident: the particles count as separated below this penetration (R). */
#define SEPARATED_PENETRATION 1.0

/* The time-step sweep: dt = DT_FIRST * DT_RATIO^k, ascending, until the
 * first unstable dt or DT_LAST. */
#define DT_FIRST 0.125
#define DT_RATIO 1.4142135623730951
#define DT_LAST 4.0
/* Then geometric bisections between the last stable and the first unstable
 * dt: 3 narrow the sqrt(2) bracket to 2^(1/16), ~4%. */
#define DT_REFINE 3

/* dam_incremental: when the incremental sort falls behind, passes are
 * doubled up to this many to say how many would keep up. */
#define DAM_MAX_PASSES 16

/* NGRID_INTEGRATOR_POSITION's largest stable dt must reach this many times
 * EULER's (issue 20). */
#define POSITION_DT_OVER_EULER 2.0

/* The penetration limit a row keeps to, as its detail says it: "limit < x R",
 * or "not judged" where the scenario sets none for this integrator. */
static const char *judged(const struct stress_run *run, char *text, size_t cap) {
    if (!(run->criteria.max_penetration > 0)) return "not judged";
    snprintf(text, cap, "limit < %g R", run->criteria.max_penetration);
    return text;
}

/* The converged run of long_run's explicit integrators: the same scene and
 * physics at dt / CONVERGED_DT_DIVISOR, over the simulated time of the
 * first CONVERGED_STEPS steps (or all of a shorter run), sampled at the same
 * instants. Its peak penetration is what the physics itself reaches. */
#define CONVERGED_DT_DIVISOR 8
#define CONVERGED_STEPS 4000

/* The converged run's steps at dt: the first CONVERGED_STEPS of the run. */
static int converged_steps(const struct stress_run *run) {
    return run->steps < CONVERGED_STEPS ? run->steps : CONVERGED_STEPS;
}

/* The converged run's peak penetration (R), in *peak, at *peak_time time
 * units, *sound 0 when it had non-finite or escaped particles; a negative
 * status when it was not produced (reported). */
static int converged_peak(struct stress *st, const struct stress_run *run, double *peak,
                          double *peak_time, int *sound) {
    const struct criteria none = {0};
    bench_config cfg = run->cfg;
    struct stress_setup su = run->su;
    struct watch w;
    int status;
    su.dt = run->su.dt / CONVERGED_DT_DIVISOR;
    su.sample_every = st->opt->sample_every * CONVERGED_DT_DIVISOR;
    status = stress_watched_run(st, run, &cfg, &su, converged_steps(run) * CONVERGED_DT_DIVISOR,
                                &none, NULL, &w);
    if (status != NGRID_OK) return status;
    *peak = w.max_penetration;
    *peak_time = w.max_penetration_step * su.dt;
    *sound = !w.failed;
    return NGRID_OK;
}

void stress_long_run(struct stress *st, const struct stress_run *run) {
    struct stress_run limited = *run;
    const struct criteria *c = &limited.criteria;
    struct stress_setup su = run->su;
    struct watch w;
    struct stress_row r;
    char reference[200] = "";
    double peak = 0.0, peak_time = 0.0;

    if (run->sc->converged_margin > 0 && run->su.integrator != NGRID_INTEGRATOR_POSITION) {
        int sound = 1;
        if (converged_peak(st, run, &peak, &peak_time, &sound) != NGRID_OK) return;
        limited.criteria.max_penetration = peak + run->sc->converged_margin;
        snprintf(reference, sizeof(reference),
                 "converged run (dt %g, %d steps%s) peak %.3g R at t %g + margin %g R; ",
                 run->su.dt / CONVERGED_DT_DIVISOR, converged_steps(run) * CONVERGED_DT_DIVISOR,
                 sound ? "" : ", NOT SOUND: non-finite or escaped", peak, peak_time,
                 run->sc->converged_margin);
    }
    if (stress_watched_scenario(st, &limited, &su, NULL, &w, &r) != NGRID_OK) return;
    snprintf(r.detail, sizeof(r.detail),
             "%s%spaper scene; max penetration %.3g R at step %d (%slimit < %.3g R); energy max "
             "%+.3g%% of |E0| at step %d (limit +%g%%), end %+.3g%%; sampled every %d steps",
             w.failed ? w.reason : "", w.failed ? "; " : "", w.max_penetration,
             w.max_penetration_step, reference, c->max_penetration,
             100.0 * stress_relative_change(w.first.energy, w.max_energy), w.max_energy_step,
             100.0 * c->energy_rise, 100.0 * r.drift, st->opt->sample_every);
    stress_row_done(st, &r);
}

/* One dt of the sweep: 0 stable, 1 not, or a negative status (reported). */
static int sweep_trial(struct stress *st, const struct stress_run *run, double dt,
                       struct watch *w) {
    bench_config cfg = run->cfg;
    struct stress_setup su = run->su;
    int status;
    su.dt = dt;
    status = stress_watched_run(st, run, &cfg, &su, run->steps, &run->criteria, NULL, w);
    if (status != NGRID_OK) return status;
    return w->failed || w->steps_run < run->steps ? 1 : 0;
}

/* What a sweep tried ("0.125 ok, ...") and why its smallest unstable dt
 * failed. */
struct sweep_log {
    char series[512];
    char smallest_fail[200];
};

/* One trial of the sweep, logged: 0 stable, 1 not, or a negative status. */
static int logged_trial(struct stress *st, const struct stress_run *run, double dt, struct watch *w,
                        struct sweep_log *log) {
    int outcome = sweep_trial(st, run, dt, w);
    size_t used = strlen(log->series);
    if (outcome < 0) return outcome; /* reported, and the row not produced */
    snprintf(log->series + used, sizeof(log->series) - used, "%s%.4g %s", used ? ", " : "", dt,
             outcome == 0 ? "ok" : "FAIL");
    if (outcome != 0)
        snprintf(log->smallest_fail, sizeof(log->smallest_fail), "%.4g: %s", dt,
                 w->reason[0] ? w->reason : "stopped early");
    return outcome;
}

/* Where the sweep is: its grid index and how many bisections it has done. */
struct sweep_cursor {
    int grid, refined;
};

/* The sweep's next dt, given the largest stable and the smallest unstable dt
 * so far (0: none yet): the geometric grid up to the first failure, then
 * DT_REFINE bisections of the bracket; 0 when done. */
static double next_sweep_dt(struct sweep_cursor *at, double best, double unstable) {
    if (unstable == 0.0) {
        double dt = DT_FIRST * pow(DT_RATIO, ++at->grid);
        return dt <= DT_LAST * 1.0001 ? dt : 0.0;
    }
    if (best == 0.0 || at->refined++ >= DT_REFINE) return 0.0;
    return sqrt(best * unstable);
}

void stress_dt_sweep(struct stress *st, const struct stress_run *run) {
    const int integrator = run->integrator, dims = run->dims;
    const double limit = run->criteria.max_penetration;
    struct watch w, best_w, first_w; /* first_w: the DT_FIRST trial's */
    struct stress_row r;
    struct sweep_log log = {"", ""};
    double dt, best = 0.0, unstable = 0.0;
    struct sweep_cursor at = {0, 0};
    int outcome, first_stopped = 0;
    size_t used;

    memset(&best_w, 0, sizeof(best_w));
    memset(&first_w, 0, sizeof(first_w));
    for (dt = DT_FIRST; dt > 0.0; dt = next_sweep_dt(&at, best, unstable)) {
        outcome = logged_trial(st, run, dt, &w, &log);
        if (outcome < 0) return;
        if (dt == DT_FIRST) {
            first_w = w;
            first_stopped = outcome != 0;
        }
        if (outcome != 0) {
            unstable = dt;
        } else {
            best = dt;
            best_w = w;
        }
    }
    stress_row_init(&r, run, &run->cfg);
    if (best > 0) stress_row_from_watch(&r, &best_w); /* the metrics of the largest stable dt */
    r.steps = run->steps;
    r.time_step = best;
    /* Stable at the library's default time step at least; POSITION at
     * POSITION_DT_OVER_EULER x EULER's too. */
    r.pass = best >= 0.5;
    if (integrator == NGRID_INTEGRATOR_POSITION && st->euler_dt[dims] > 0)
        r.pass = r.pass && best >= POSITION_DT_OVER_EULER * st->euler_dt[dims];
    if (integrator == NGRID_INTEGRATOR_EULER) st->euler_dt[dims] = best;
    used = (size_t)snprintf(r.detail, sizeof(r.detail),
                            "largest stable dt %.4g (stable: %d steps, 0 non-finite, 0 escaped, "
                            "penetration < %g R; same physics at every dt); tried %s",
                            best, run->steps, limit, log.series);
    if (log.smallest_fail[0] && used < sizeof(r.detail))
        used += (size_t)snprintf(r.detail + used, sizeof(r.detail) - used, "; smallest unstable %s",
                                 log.smallest_fail);
    /* The smallest dt's run is the nearest to the converged physics (at the
     * default 2,000 steps, 250 time units: the paper block's whole collapse):
     * its penetration is what the physics itself reaches, which the 1 R
     * limit must leave room for. */
    if (used < sizeof(r.detail))
        used += (size_t)snprintf(r.detail + used, sizeof(r.detail) - used,
                                 "; penetration at dt %g over %d steps (%g time units%s): %.3g R",
                                 DT_FIRST, first_w.steps_run, first_w.steps_run * DT_FIRST,
                                 first_stopped ? ", stopped at its first failure" : "",
                                 first_w.max_penetration);
    if (integrator != NGRID_INTEGRATOR_EULER && st->euler_dt[dims] > 0 && used < sizeof(r.detail))
        snprintf(r.detail + used, sizeof(r.detail) - used, "; %.3gx euler's%s",
                 best / st->euler_dt[dims],
                 integrator == NGRID_INTEGRATOR_POSITION ? " (target >= 2x)" : "");
    stress_row_done(st, &r);
}

/* The coincident run's per-sample hook: the first step (after step 0) where
 * they are separated, into *(int *)user. */
static int note_separation(ngrid_sim *sim, int sample, int step, const struct sample *x, void *user,
                           char *what, size_t cap) {
    int *separated_at = user;
    (void)sim, (void)sample, (void)what, (void)cap;
    if (step > 0 && *separated_at < 0 && x->penetration < SEPARATED_PENETRATION)
        *separated_at = step;
    return NGRID_OK;
}

void stress_coincident(struct stress *st, const struct stress_run *run) {
    const uint32_t n = run->particles;
    bench_config cfg = run->cfg;
    struct stress_setup su = run->su;
    struct watch w;
    struct stress_row r;
    int separated_at = -1;
    const struct run_hooks hooks = {NULL, note_separation, &separated_at};

    /* Sample by sample, to see when they separate. */
    if (stress_watched_run(st, run, &cfg, &su, run->steps, &run->criteria, &hooks, &w) != NGRID_OK)
        return;
    stress_row_init(&r, run, &run->cfg);
    stress_row_from_watch(&r, &w);
    r.penetration = w.last.penetration;
    r.time_step = su.dt;
    r.pass = !w.failed && separated_at >= 0 && w.steps_run == run->steps;
    if (separated_at >= 0)
        snprintf(r.detail, sizeof(r.detail),
                 "%s%sall %u at one point, gravity off; separated (penetration < %g R) at step "
                 "%d; penetration at the end %.3g R (shown)",
                 w.failed ? w.reason : "", w.failed ? "; " : "", n, SEPARATED_PENETRATION,
                 separated_at, w.last.penetration);
    else
        snprintf(r.detail, sizeof(r.detail),
                 "%s%sall %u at one point, gravity off; not separated (penetration < %g R) within "
                 "%d steps: least penetration sampled %.3g R",
                 w.failed ? w.reason : "", w.failed ? "; " : "", n, SEPARATED_PENETRATION,
                 run->steps, w.last.penetration);
    stress_row_done(st, &r);
}

/* The box closes linearly, symmetric about its centre, from the set-up's box
 * (user: the stress_setup) to half its width at the last step. */
static int shrink_box(ngrid_sim *sim, int step, int steps, void *user, char *what, size_t cap) {
    const struct stress_setup *su = user;
    double f = 0.25 * (double)(step + 1) / (double)steps; /* of the width, per side */
    double width = su->box_max - su->box_min;
    int status =
        stress_set_f(sim, NGRID_PARAM_BOX_MIN, su->box_min + f * width, "box min", what, cap);
    if (status == NGRID_OK)
        status =
            stress_set_f(sim, NGRID_PARAM_BOX_MAX, su->box_max - f * width, "box max", what, cap);
    return status;
}

void stress_compression(struct stress *st, const struct stress_run *run) {
    struct stress_setup su = run->su;
    const struct run_hooks hooks = {shrink_box, NULL, &su};
    struct watch w;
    struct stress_row r;

    if (stress_watched_scenario(st, run, &su, &hooks, &w, &r) != NGRID_OK) return;
    snprintf(r.detail, sizeof(r.detail),
             "%s%spaper scene with R = %.4g (its lattice just fills the final box); box [%g, %g] "
             "closed linearly to [%g, %g]; criteria 0 non-finite, 0 escaped; penetration at the "
             "end %.3g R (not judged)",
             w.failed ? w.reason : "", w.failed ? "; " : "", su.radius_used, su.box_min, su.box_max,
             su.box_min + 0.25 * (su.box_max - su.box_min),
             su.box_max - 0.25 * (su.box_max - su.box_min), w.last.penetration);
    stress_row_done(st, &r);
}

void stress_injection(struct stress *st, const struct stress_run *run) {
    char judged_text[32];
    struct stress_setup su = run->su;
    struct watch w;
    struct stress_row r;

    if (stress_watched_scenario(st, run, &su, NULL, &w, &r) != NGRID_OK) return;
    snprintf(r.detail, sizeof(r.detail),
             "%s%srandom scene at speed %g x 2R/dt = %.4g: even ids toward their nearest wall, "
             "odd ids toward the centre; criteria 0 non-finite, 0 escaped; max penetration "
             "%.3g R at step %d (%s)",
             w.failed ? w.reason : "", w.failed ? "; " : "", su.injection,
             su.injection * 2.0 * su.radius_used / su.dt, w.max_penetration, w.max_penetration_step,
             judged(run, judged_text, sizeof judged_text));
    stress_row_done(st, &r);
}

/* The dam's per-sample hook: the contact recall into recall[sample]. */
static int record_recall(ngrid_sim *sim, int sample, int step, const struct sample *x, void *user,
                         char *what, size_t cap) {
    double *recall = user;
    (void)step, (void)x;
    int status = ngrid_sim_measure(sim, NGRID_METRIC_CONTACT_RECALL, &recall[sample]);
    if (status != NGRID_OK) snprintf(what, cap, "measuring contact_recall");
    return status;
}

/* Opens and runs the dam with the given sort (and passes). Returns the
 * status; on failure the run is reported and the row not produced. */
static int dam_sorted(struct stress *st, const struct stress_run *run, int sort, int passes,
                      double *recall, struct watch *w, bench_config *cfg_out) {
    bench_config cfg = run->cfg;
    const struct run_hooks hooks = {NULL, record_recall, recall};
    struct stress_setup su = run->su;
    cfg.sort = sort;
    cfg.passes = passes;
    *cfg_out = cfg;
    return stress_watched_run(st, run, &cfg, &su, run->steps, &run->criteria, &hooks, w);
}

/* The largest shortfall of inc[] against full[] over n samples (its index). */
static int worst_shortfall(const double *inc, const double *full, int n) {
    int k, worst = 0;
    for (k = 1; k < n; k++)
        if (full[k] - inc[k] > full[worst] - inc[worst]) worst = k;
    return worst;
}

/* The dam on the neighborhood grid with the incremental sort (--passes),
 * judged against the same run with the full sort, sample for sample; when
 * it falls behind, the passes are doubled (up to DAM_MAX_PASSES) to report
 * how many would keep up. */
void stress_dam(struct stress *st, const struct stress_run *run) {
    char judged_text[32];
    const int steps = run->steps, samples = steps / st->opt->sample_every + 2;
    const double tolerance = run->criteria.recall_tolerance;
    double *full = calloc((size_t)samples, sizeof(double));
    double *inc = calloc((size_t)samples, sizeof(double));
    double *more_inc = calloc((size_t)samples, sizeof(double));
    bench_config cfg, ignored;
    struct watch w, full_w;
    struct stress_row r;
    char enough[96] = "";
    int worst, used, passes, sound, tracks = 0, tried = 0;

    if (!full || !inc || !more_inc) {
        bench_run_not_produced(&st->s, run->cfg.method, run->label, NGRID_ERR_OUT_OF_MEMORY,
                               "allocating the recall series");
        bench_progress_done(&st->s.progress, "not produced", 0);
        goto done;
    }
    if (dam_sorted(st, run, NGRID_SORT_FULL, 1, full, &full_w, &ignored) != NGRID_OK ||
        dam_sorted(st, run, NGRID_SORT_INCREMENTAL, st->opt->passes, inc, &w, &cfg) != NGRID_OK)
        goto done;
    used = w.samples < full_w.samples ? w.samples : full_w.samples;
    worst = worst_shortfall(inc, full, used);
    stress_row_init(&r, run, &cfg);
    stress_row_from_watch(&r, &w);
    r.time_step = run->su.dt;
    sound = !w.failed && w.steps_run == steps && !full_w.failed && full_w.steps_run == steps;
    r.pass = sound && full[worst] - inc[worst] <= tolerance;
    /* When only the recall falls behind: how many passes would keep up (not
     * judged: the row is about --passes). A failed extra run ends the search
     * and is said; the row stands. */
    for (passes = 2 * st->opt->passes; sound && !r.pass && passes <= DAM_MAX_PASSES; passes *= 2) {
        struct watch more;
        int k;
        if (dam_sorted(st, run, NGRID_SORT_INCREMENTAL, passes, more_inc, &more, &ignored) !=
            NGRID_OK)
            break;
        tried = passes;
        if (more.failed || more.steps_run != steps) continue;
        k = worst_shortfall(more_inc, full, more.samples < used ? more.samples : used);
        if (full[k] - more_inc[k] <= tolerance) {
            tracks = passes;
            break;
        }
    }
    if (tracks)
        snprintf(enough, sizeof(enough), "; %d passes keep up", tracks);
    else if (tried)
        snprintf(enough, sizeof(enough), "; %d..%d passes do not keep up either",
                 2 * st->opt->passes, tried);
    snprintf(r.detail, sizeof(r.detail),
             "%s%s%sdam collapse, incremental sort (passes %d) beside the full sort; criteria 0 "
             "non-finite, 0 escaped, recall within %g of the full sort's at every sample: worst "
             "%.4f vs %.4f (%+.4f) at step %d, end %.4f vs %.4f%s; max penetration %.3g R (%s)",
             w.failed ? w.reason : "", w.failed ? "; " : "",
             full_w.failed ? "the full sort's run failed too; " : "", st->opt->passes, tolerance,
             inc[worst], full[worst], inc[worst] - full[worst],
             worst * st->opt->sample_every < steps ? worst * st->opt->sample_every : steps,
             inc[used - 1], full[used - 1], enough, w.max_penetration,
             run->criteria.max_penetration > 0 ? judged(run, judged_text, sizeof judged_text)
                                               : "not judged: missed contacts");
    stress_row_done(st, &r);
done:
    free(full);
    free(inc);
    free(more_inc);
}
