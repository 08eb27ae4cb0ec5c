/* ngrid-bench track: a run's accuracy over time. One run per method asked,
 * one row per sampled step: the exact comparison (recall, penetration), the
 * kinetic energy, and the wall time per step since the previous sample. */
#include "bench.h"

#include "scene_box.h"

#include <stdio.h>
#include <string.h>

static const char track_columns[] =
    "format_version,lib_version,device,scene,dims,method,particles,radius_cells,sort,passes,"
    "integrator,box,step,recall,penetration,kinetic_energy,ms_step,recall_estimate,radius,"
    "fallback_steps,recall_target,lattice,window";

struct track_run {
    bench_session *s;
    const bench_config *cfg;
    ngrid_sim *sim;
    bench_sampler sampler;
    int64_t radius_start;
    char what[128];
};

static void identity_fields(struct track_run *t) {
    bench_identity_fields(t->s, t->cfg, t->radius_start);
    bench_csv_token(&t->s->csv, scene_box_name(t->cfg->box));
}

/* The row of step `step`: sampled now; ms_step < 0 leaves its field empty
 * (step 0 has no steps before it). */
static int sample_row(struct track_run *t, int step, double ms_step) {
    bench_csv *w = &t->s->csv;
    bench_sample x;
    bench_metric ke, estimate, radius, fallback, target, lattice;
    int status = bench_sampler_take(&t->sampler, t->sim, &x, t->what, sizeof(t->what));
    if (status == NGRID_OK) {
        ke.status = ngrid_sim_measure(t->sim, NGRID_METRIC_KINETIC_ENERGY, &ke.value);
        status = bench_metric_status(t->s, ke.status, "kinetic_energy", t->what, sizeof(t->what));
    }
    if (status == NGRID_OK) {
        /* STATE before the library's first check: an empty field, not an error. */
        estimate.status = ngrid_sim_measure(t->sim, NGRID_METRIC_RECALL_ESTIMATE, &estimate.value);
        if (estimate.status != NGRID_ERR_STATE)
            status = bench_optional_status(t->s, estimate.status, "recall_estimate", t->what,
                                           sizeof(t->what));
    }
    if (status == NGRID_OK)
        status = bench_lattice_now(t->s, t->sim, t->cfg->method, &radius, &fallback, t->what,
                                   sizeof(t->what));
    if (status == NGRID_OK)
        status = bench_settings_now(t->s, t->sim, t->cfg->method, &target, &lattice, t->what,
                                    sizeof(t->what));
    if (status != NGRID_OK) return status;
    identity_fields(t);
    bench_csv_int(w, step);
    bench_metric_field(w, &x.recall, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &x.penetration, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &ke, BENCH_DIGITS);
    if (ms_step >= 0)
        bench_csv_real(w, ms_step, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    bench_metric_field(w, &estimate, BENCH_ERROR_DIGITS);
    bench_lattice_field(w, t->cfg->method, &radius, BENCH_DIGITS);
    bench_lattice_field(w, t->cfg->method, &fallback, BENCH_DIGITS);
    bench_lattice_field(w, t->cfg->method, &target, BENCH_DIGITS);
    bench_lattice_shape_field(w, t->cfg->method, &lattice);
    bench_window window;
    bench_window_now(t->sim, t->cfg->method, &window);
    bench_window_field(w, t->cfg->method, &window);
    bench_csv_end_row(w);
    t->s->rows_written++;
    return NGRID_OK;
}

/* Steps one at a time, each drained and timed alone; a row at every sample. */
static int track_steps(struct track_run *t) {
    const int total = t->cfg->steps, every = t->cfg->sample_every;
    double ms_sum = 0.0;
    int status = sample_row(t, 0, -1.0), step, since = 0;
    for (step = 1; step <= total && status == NGRID_OK; step++) {
        double t0 = bench_now_s();
        status = ngrid_sim_step(t->sim, 1);
        if (status == NGRID_OK) status = ngrid_sim_finish(t->sim);
        ms_sum += (bench_now_s() - t0) * 1e3;
        since++;
        if (status != NGRID_OK) {
            snprintf(t->what, sizeof(t->what), "ngrid_sim_step");
        } else if (bench_sample_due(step, total, every)) {
            status = sample_row(t, step, ms_sum / since);
            ms_sum = 0.0;
            since = 0;
        }
        bench_progress_tick(&t->s->progress, step, total);
    }
    return status;
}

static void track_method(bench_session *s, const bench_config *cfg) {
    struct track_run t;
    char label[96];
    int status, ok;
    memset(&t, 0, sizeof(t));
    t.s = s;
    t.cfg = cfg;
    bench_sampler_init(&t.sampler, s, 1);
    bench_config_label(cfg, 1, label, sizeof(label));
    bench_progress_row(&s->progress, label, bench_config_work(cfg));
    status = bench_sim_open(s, cfg, &t.sim, t.what, sizeof(t.what));
    if (status == NGRID_OK) {
        status = ngrid_sim_get_param_i(t.sim, NGRID_PARAM_NG_RADIUS, &t.radius_start);
        if (status != NGRID_OK) snprintf(t.what, sizeof(t.what), "reading the radius");
    }
    if (status == NGRID_OK) status = track_steps(&t);
    ok = status == NGRID_OK;
    if (!ok && bench_run_not_produced(s, cfg->method, label, status, t.what) == BENCH_RUN_SKIPPED)
        snprintf(t.what, sizeof(t.what), "skipped (unsupported)");
    else
        snprintf(t.what, sizeof(t.what), "%s", ok ? "tracked" : "failed");
    /* Destroyed after the message is read: destroying may reset it. */
    ngrid_sim_destroy(t.sim);
    bench_progress_done(&s->progress, t.what, ok);
}

int bench_track_main(const bench_options *opt) {
    bench_config cfgs[BENCH_MAX_METHODS];
    bench_session s;
    double work = 0.0;
    int m;

    if (bench_session_open(&s, opt) != 0) return 1;
    for (m = 0; m < opt->method_count; m++) {
        /* Every step of the run is a "timed" one here: no warm-up. */
        cfgs[m] = bench_config_from_options(opt, opt->methods[m], opt->particles);
        cfgs[m].warmup = 0;
        work += bench_config_work(&cfgs[m]);
    }
    bench_progress_begin(&s.progress, opt->quiet, opt->method_count, work);
    bench_csv_header(&s.csv, track_columns);
    for (m = 0; m < opt->method_count; m++)
        track_method(&s, &cfgs[m]);
    return bench_session_close(&s);
}

/* Its section of --help. */
void bench_track_help(void) {
    printf("track options:\n"
           "  --particles N       particle count (default %u)\n"
           "  --method M          ng|ug|brute|both (default both), one run each\n"
           "  One row per sampled step (0, every --sample-every, the last): format_version,\n"
           "  lib_version,device,scene,dims,method,particles,radius_cells,sort,passes,\n"
           "  integrator,box, then step,recall,penetration,kinetic_energy,ms_step (mean wall\n"
           "  ms per step, each drained, since the previous sample; empty at step 0),\n"
           "  recall_estimate (the library's own, empty before its first check),radius (in\n"
           "  use: the window's largest),fallback_steps,recall_target,lattice,window (the\n"
           "  window's radius per axis, XxYxZ).\n"
           "\n",
           BENCH_DEFAULT_TRACK_PARTICLES);
}

/* No warm-up and no tail: every step is tracked. */
void bench_track_defaults(bench_options *opt) {
    opt->steps = BENCH_DEFAULT_TRACK_STEPS;
    opt->warmup = 0;
    opt->tail = 0;
    opt->particles = BENCH_DEFAULT_TRACK_PARTICLES;
}
