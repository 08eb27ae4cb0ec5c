/* ngrid-bench: running one configuration and measuring it. */
#include "bench_run.h"

#include "scene_box.h"
#include "tool_names.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const int phase_ids[BENCH_PHASE_COUNT] = {NGRID_PHASE_ORGANIZE, NGRID_PHASE_GATHER,
                                                 NGRID_PHASE_INTEGRATE};
static const char *const phase_columns[BENCH_PHASE_COUNT] = {"ms_organize", "ms_gather",
                                                             "ms_integrate"};

bench_config bench_config_from_options(const bench_options *opt, int method, uint32_t particles) {
    bench_config cfg;
    memset(&cfg, 0, sizeof(cfg));
    cfg.method = method;
    cfg.radius = opt->radius;
    cfg.set_radius = opt->radius_given;
    cfg.sort = opt->sort;
    cfg.passes = opt->passes;
    cfg.lattice = opt->lattice;
    /* A radius asked for is a fixed radius: the library must not adapt it. */
    cfg.recall_target = opt->recall_target_given ? opt->recall_target
                        : opt->radius_given      ? 0.0
                                                 : -1.0;
    cfg.target_implied = !opt->recall_target_given && opt->radius_given;
    cfg.integrator = opt->integrator;
    cfg.max_substeps = opt->max_substeps;
    cfg.dims = opt->dims;
    cfg.scene = opt->scene;
    cfg.particles = particles;
    cfg.box = opt->box;
    cfg.steps = opt->steps;
    cfg.warmup = opt->warmup;
    cfg.tail = opt->tail;
    cfg.sample_every = opt->sample_every;
    cfg.seed = opt->seed;
    return cfg;
}

int bench_method_has_lattice(int method) { return method == NGRID_METHOD_NEIGHBORHOOD_GRID; }

void bench_config_label(const bench_config *cfg, int detailed, char *buf, size_t cap) {
    const char *method = tool_method_name(cfg->method);
    unsigned long n = (unsigned long)cfg->particles;
    char radius[16] = "r=default", target[32] = "";
    if (!detailed || !bench_method_has_lattice(cfg->method)) {
        snprintf(buf, cap, "%s %lu", method, n);
        return;
    }
    if (cfg->set_radius) snprintf(radius, sizeof(radius), "r=%d", cfg->radius);
    if (cfg->recall_target > 0) snprintf(target, sizeof(target), " target=%g", cfg->recall_target);
    if (cfg->sort == NGRID_SORT_INCREMENTAL)
        snprintf(buf, cap, "%s %s incremental/%d%s %lu", method, radius, cfg->passes, target, n);
    else
        snprintf(buf, cap, "%s %s %s%s %lu", method, radius, tool_sort_name(cfg->sort), target, n);
}

double bench_config_work(const bench_config *cfg) {
    double n = (double)cfg->particles, candidates;
    if (cfg->method == NGRID_METHOD_NEIGHBORHOOD_GRID)
        candidates = pow(2.0 * cfg->radius + 1.0, cfg->dims);
    else if (cfg->method == NGRID_METHOD_UNIFORM_GRID)
        candidates = 2.0 * pow(3.0, cfg->dims); /* the cells it visits, and its sort */
    else
        candidates = n;
    return n * candidates * (double)(cfg->warmup + cfg->steps + cfg->tail);
}

static int compare_doubles(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorts v in place; the median (mean of the middle two for an even count). */
static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof(*v), compare_doubles);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct run {
    bench_session *s;
    const bench_config *cfg;
    const char *label;
    ngrid_sim *sim;
    char what[128]; /* the call that failed */
};

/* Passes status through; names the failed call when it is not OK. */
static int called(struct run *r, int status, const char *what) {
    if (status != NGRID_OK) snprintf(r->what, sizeof(r->what), "%s", what);
    return status;
}

static int set_i(struct run *r, int param, int64_t value, const char *name, const char *text) {
    int status = ngrid_sim_set_param_i(r->sim, param, value);
    if (status != NGRID_OK) {
        if (text)
            snprintf(r->what, sizeof(r->what), "setting %s=%s", name, text);
        else
            snprintf(r->what, sizeof(r->what), "setting %s=%lld", name, (long long)value);
    }
    return status;
}

static int metric_status(struct run *r, int status, const char *column) {
    return bench_metric_status(r->s, status, column, r->what, sizeof(r->what));
}

static int measure(struct run *r, int metric, const char *column, bench_metric *m) {
    m->status = ngrid_sim_measure(r->sim, metric, &m->value);
    return metric_status(r, m->status, column);
}

/* 1 when this library build knows the parameter at all. */
static int param_known(int param) {
    double lo, hi;
    return ngrid_param_bounds(param, &lo, &hi) == NGRID_OK;
}

/* A lattice parameter of the newer API (recall target, lattice shape). A
 * build that does not know it cannot run a row that asks for it (a skip, not
 * a failure); the fixed radius's implied target 0 is what such a build does
 * anyway, so it is left unset there, said once. */
static int set_newer(struct run *r, int param, int is_float, double value, int implied,
                     const char *name, const char *text) {
    int status;
    if (!param_known(param)) {
        if (implied) {
            bench_session_note_once(r->s, name,
                                    "this library has no recall target: its radius is fixed "
                                    "anyway, so none is set");
            return NGRID_OK;
        }
        snprintf(r->what, sizeof(r->what), "setting %s=%s (not known to this library build)", name,
                 text);
        return NGRID_ERR_UNSUPPORTED;
    }
    if (is_float) {
        status = ngrid_sim_set_param_f(r->sim, param, value);
        if (status != NGRID_OK) snprintf(r->what, sizeof(r->what), "setting %s=%s", name, text);
        return status;
    }
    return set_i(r, param, (int64_t)value, name, text);
}

static int set_lattice(struct run *r) {
    const bench_config *c = r->cfg;
    char text[32];
    int status = NGRID_OK;
    if (c->set_radius) status = set_i(r, NGRID_PARAM_NG_RADIUS, c->radius, "radius", NULL);
    if (status == NGRID_OK)
        status = set_i(r, NGRID_PARAM_SORT, c->sort, "sort", tool_sort_name(c->sort));
    if (status == NGRID_OK && c->sort == NGRID_SORT_INCREMENTAL)
        status = set_i(r, NGRID_PARAM_SORT_PASSES, c->passes, "passes", NULL);
    if (status == NGRID_OK && c->lattice > 0)
        status = set_newer(r, NGRID_PARAM_LATTICE, 0, c->lattice, 0, "lattice",
                           tool_lattice_name(c->lattice));
    if (status == NGRID_OK && c->recall_target >= 0) {
        snprintf(text, sizeof(text), "%g", c->recall_target);
        status = set_newer(r, NGRID_PARAM_RECALL_TARGET, 1, c->recall_target, c->target_implied,
                           "recall target", text);
    }
    return status;
}

/* Runs a hook; a failure it does not name is named for it. */
static int run_hook(struct run *r, bench_hook hook, const char *generic) {
    int status;
    if (!hook) return NGRID_OK;
    r->what[0] = '\0';
    status = hook(r->sim, r->cfg->hook_user, r->what, sizeof(r->what));
    if (status != NGRID_OK && r->what[0] == '\0') snprintf(r->what, sizeof(r->what), "%s", generic);
    return status;
}

/* Box, then scene: the library lays the scene out in the box it has. */
static int open_sim(struct run *r, bench_result *out) {
    const bench_config *c = r->cfg;
    double half = 0.0;
    int64_t radius = 0;
    int status = called(r, ngrid_sim_create(r->s->ctx, c->particles, (uint32_t)c->dims, &r->sim),
                        "ngrid_sim_create");
    if (status == NGRID_OK)
        status = set_i(r, NGRID_PARAM_METHOD, c->method, "method", tool_method_name(c->method));
    if (status == NGRID_OK && bench_method_has_lattice(c->method)) status = set_lattice(r);
    if (status == NGRID_OK)
        status = set_i(r, NGRID_PARAM_INTEGRATOR, c->integrator, "integrator",
                       tool_integrator_name(c->integrator));
    if (status == NGRID_OK && c->max_substeps > 0) {
        char text[16];
        snprintf(text, sizeof(text), "%d", c->max_substeps);
        status =
            set_newer(r, NGRID_PARAM_MAX_SUBSTEPS, 0, c->max_substeps, 0, "max substeps", text);
    }
    if (status == NGRID_OK)
        status = scene_box_apply(r->sim, c->box, c->particles, c->dims, c->box_half, &half, r->what,
                                 sizeof(r->what));
    if (status == NGRID_OK)
        status = called(r, ngrid_sim_get_param_i(r->sim, NGRID_PARAM_NG_RADIUS, &radius),
                        "reading the radius");
    if (status == NGRID_OK)
        status = called(r, ngrid_sim_load_scene(r->sim, c->scene, c->seed), "loading the scene");
    if (status == NGRID_OK) status = run_hook(r, c->prepare, "preparing the row");
    if (out) {
        out->box_half = half;
        out->radius_start = radius;
    }
    return status;
}

int bench_sim_open(bench_session *s, const bench_config *cfg, ngrid_sim **out, char *what,
                   size_t cap) {
    struct run r;
    int status;
    memset(&r, 0, sizeof(r));
    r.s = s;
    r.cfg = cfg;
    status = open_sim(&r, NULL);
    *out = r.sim;
    if (what && cap > 0) snprintf(what, cap, "%s", status == NGRID_OK ? "" : r.what);
    return status;
}

int bench_lattice_now(bench_session *s, ngrid_sim *sim, int method, bench_metric *radius,
                      bench_metric *fallback, char *what, size_t cap) {
    int64_t r = 0;
    int status;
    radius->status = fallback->status = NGRID_ERR_STATE;
    if (!bench_method_has_lattice(method)) return NGRID_OK;
    radius->status = ngrid_sim_get_param_i(sim, NGRID_PARAM_NG_RADIUS, &r);
    radius->value = (double)r;
    if (radius->status != NGRID_OK) {
        snprintf(what, cap, "reading the radius");
        return radius->status;
    }
    fallback->status = ngrid_sim_measure(sim, NGRID_METRIC_FALLBACK_STEPS, &fallback->value);
    status = bench_optional_status(s, fallback->status, "fallback_steps", what, cap);
    return status;
}

void bench_window_now(ngrid_sim *sim, int method, bench_window *out) {
    out->status = bench_method_has_lattice(method) ? ngrid_sim_window_radius(sim, out->radius)
                                                   : NGRID_ERR_STATE;
}

int bench_settings_now(bench_session *s, ngrid_sim *sim, int method, bench_metric *target,
                       bench_metric *lattice, char *what, size_t cap) {
    int64_t shape = 0;
    int status;
    target->status = lattice->status = NGRID_ERR_STATE;
    if (!bench_method_has_lattice(method)) return NGRID_OK;
    target->status = ngrid_sim_get_param_f(sim, NGRID_PARAM_RECALL_TARGET, &target->value);
    status = bench_optional_status(s, target->status, "recall_target", what, cap);
    if (status != NGRID_OK) return status;
    lattice->status = ngrid_sim_get_param_i(sim, NGRID_PARAM_LATTICE, &shape);
    lattice->value = (double)shape;
    return bench_optional_status(s, lattice->status, "lattice", what, cap);
}

/* The scene's bounding box (its particles' centres +- R, within the box) as
 * a share of the box's volume: the fraction of the box the scene fills. */
static int scene_fill(struct run *r, double half, bench_metric *m) {
    const size_t n = r->cfg->particles;
    const int dims = r->cfg->dims;
    float *pos = malloc(n * (size_t)dims * sizeof(*pos));
    double radius = 0.0, fill = 1.0;
    int status, a;
    size_t i;
    m->status = NGRID_ERR_STATE;
    if (!pos) return called(r, NGRID_ERR_OUT_OF_MEMORY, "allocating the scene's positions");
    status = called(r, ngrid_sim_read_state(r->sim, pos, NULL, n), "reading the scene");
    if (status == NGRID_OK)
        status = called(r, ngrid_sim_get_param_f(r->sim, NGRID_PARAM_PARTICLE_RADIUS, &radius),
                        "reading the particle radius");
    for (a = 0; a < dims && status == NGRID_OK; a++) {
        double lo = pos[a], hi = pos[a];
        for (i = 1; i < n; i++) {
            double x = pos[i * (size_t)dims + (size_t)a];
            if (x < lo) lo = x;
            if (x > hi) hi = x;
        }
        lo = lo - radius < -half ? -half : lo - radius;
        hi = hi + radius > half ? half : hi + radius;
        fill *= (hi - lo) / (2.0 * half);
    }
    free(pos);
    if (status == NGRID_OK) {
        m->status = NGRID_OK;
        m->value = fill;
    }
    return status;
}

/* The run as it goes: the sampler, the step reached (counted from the
 * scene's load), the last sample taken and the one at the end of the timed
 * steps (the end-of-window columns'). */
struct progress_state {
    bench_sampler sampler;
    int step, total, timed_end;
    bench_sample last, at_timed_end;
};

static int sample_due(const struct run *r, const struct progress_state *ps) {
    return ps->step == ps->timed_end || bench_sample_due(ps->step, ps->total, r->cfg->sample_every);
}

static int take_sample(struct run *r, struct progress_state *ps) {
    return bench_sampler_take(&ps->sampler, r->sim, &ps->last, r->what, sizeof(r->what));
}

/* Untimed steps up to step `to`, in chunks that end at each sample due (the
 * end of the timed window is a step where no untimed chunk ends). */
static int untimed_steps(struct run *r, struct progress_state *ps, int to) {
    const int every = r->cfg->sample_every;
    int status = NGRID_OK;
    while (status == NGRID_OK && ps->step < to) {
        int next = (ps->step / every + 1) * every;
        if (next > to) next = to;
        status = called(r, ngrid_sim_step(r->sim, (uint32_t)(next - ps->step)), "untimed steps");
        if (status == NGRID_OK) status = called(r, ngrid_sim_finish(r->sim), "untimed steps");
        ps->step = next;
        if (status == NGRID_OK && sample_due(r, ps)) status = take_sample(r, ps);
        bench_progress_tick(&r->s->progress, ps->step, ps->total);
    }
    return status;
}

/* Contacts the last step found, per particle. */
static int contacts_per_particle(struct run *r, bench_metric *m) {
    const size_t n = r->cfg->particles;
    uint32_t *counts = malloc(n * sizeof(*counts));
    uint64_t sum = 0;
    size_t i;
    if (!counts) return called(r, NGRID_ERR_OUT_OF_MEMORY, "allocating the contact counts");
    m->status = ngrid_sim_read_contact_counts(r->sim, counts, n);
    if (m->status == NGRID_OK) {
        for (i = 0; i < n; i++)
            sum += counts[i];
        m->value = (double)sum / (double)n;
    }
    free(counts);
    return metric_status(r, m->status, "contacts_per_particle");
}

/* The timed steps: the wall time of each (step + finish) alone. The device
 * phase times, the contact counts after the last step and the samples due
 * are read after the clock stops, outside the timed window. times holds
 * steps * (1 + BENCH_PHASE_COUNT) doubles: the wall times, then each phase's. */
static int timed_steps(struct run *r, struct progress_state *ps, double *times, bench_result *out) {
    double *wall = times;
    const int n = r->cfg->steps;
    int status = NGRID_OK, i, k;

    for (k = 0; k < BENCH_PHASE_COUNT; k++)
        out->ms_phase[k].status = NGRID_OK;
    for (i = 0; i < n && status == NGRID_OK; i++) {
        double t0 = bench_now_s();
        status = called(r, ngrid_sim_step(r->sim, 1), "ngrid_sim_step");
        if (status == NGRID_OK) status = called(r, ngrid_sim_finish(r->sim), "ngrid_sim_finish");
        wall[i] = (bench_now_s() - t0) * 1e3;
        ps->step++;
        for (k = 0; k < BENCH_PHASE_COUNT && status == NGRID_OK; k++) {
            bench_metric *m = &out->ms_phase[k];
            if (m->status != NGRID_OK) continue; /* unsupported: asked once */
            m->status = ngrid_sim_phase_ms(r->sim, phase_ids[k], &times[(size_t)n * (k + 1) + i]);
            status = metric_status(r, m->status, phase_columns[k]);
        }
        if (status == NGRID_OK && i == n - 1)
            status = contacts_per_particle(r, &out->contacts_per_particle);
        if (status == NGRID_OK && sample_due(r, ps)) status = take_sample(r, ps);
        bench_progress_tick(&r->s->progress, ps->step, ps->total);
    }
    if (status != NGRID_OK) return status;
    out->ms_step_median = median(wall, n);
    out->ms_step_min = wall[0]; /* median() sorted them */
    for (k = 0; k < BENCH_PHASE_COUNT; k++)
        if (out->ms_phase[k].status == NGRID_OK)
            out->ms_phase[k].value = median(times + (size_t)n * (k + 1), n);
    return NGRID_OK;
}

/* Relative change from e0 to e1; 0 when both are 0. */
static double relative_change(double e0, double e1) {
    if (e0 == e1) return 0.0;
    return (e1 - e0) / fabs(e0);
}

static void result_summary(const bench_result *res, char *buf, size_t cap) {
    if (res->recall_min.status == NGRID_OK)
        snprintf(buf, cap, "%.3g ms/step, recall min %.4f over %d samples", res->ms_step_median,
                 res->recall_min.value, res->samples);
    else
        snprintf(buf, cap, "%.3g ms/step", res->ms_step_median);
}

/* The end of the run: the sample at the end of the timed steps gives the
 * end-of-window columns (recall, force error, penetration); then the
 * run-long summary and the lattice's settings at the run's end. */
static int finish_row(struct run *r, struct progress_state *ps, bench_result *out) {
    const bench_sample *last = &ps->at_timed_end;
    int status;
    out->contact_recall = last->recall;
    out->force_rel_error = last->force_error;
    if (r->cfg->energy) out->max_penetration = last->penetration;
    bench_sampler_summary(&ps->sampler, &out->recall_min, &out->recall_mean, &out->penetration_max,
                          &out->force_error_mean);
    out->samples = ps->sampler.recall_n;
    out->ms_sample = ps->sampler.taken ? ps->sampler.ms_sum / ps->sampler.taken : 0.0;
    status = bench_lattice_now(r->s, r->sim, r->cfg->method, &out->radius_chosen,
                               &out->fallback_steps, r->what, sizeof(r->what));
    bench_window_now(r->sim, r->cfg->method, &out->window_chosen);
    if (status == NGRID_OK)
        status = bench_settings_now(r->s, r->sim, r->cfg->method, &out->recall_target,
                                    &out->lattice, r->what, sizeof(r->what));
    return status;
}

static int run_measured(struct run *r, double *times, bench_result *out) {
    bench_metric e0 = {NGRID_ERR_STATE, 0.0}, e1 = {NGRID_ERR_STATE, 0.0};
    struct progress_state ps;
    int status;

    memset(&ps, 0, sizeof(ps));
    bench_sampler_init(&ps.sampler, r->s, 0);
    ps.timed_end = r->cfg->warmup + r->cfg->steps;
    ps.total = ps.timed_end + r->cfg->tail;
    status = open_sim(r, out);
    if (status == NGRID_OK) status = scene_fill(r, out->box_half, &out->scene_fill);
    if (status == NGRID_OK) status = take_sample(r, &ps);
    if (status == NGRID_OK) status = untimed_steps(r, &ps, r->cfg->warmup);
    if (status == NGRID_OK && r->cfg->energy)
        status = measure(r, NGRID_METRIC_TOTAL_ENERGY, "energy_drift", &e0);
    if (status == NGRID_OK)
        status = measure(r, NGRID_METRIC_KINETIC_ENERGY, "ke_timed_start", &out->ke_start);
    if (status == NGRID_OK) status = timed_steps(r, &ps, times, out);
    if (status == NGRID_OK)
        status = measure(r, NGRID_METRIC_KINETIC_ENERGY, "ke_timed_end", &out->ke_end);
    if (status == NGRID_OK && r->cfg->energy && e0.status == NGRID_OK) {
        status = measure(r, NGRID_METRIC_TOTAL_ENERGY, "energy_drift", &e1);
        if (status == NGRID_OK && e1.status == NGRID_OK) {
            out->energy_drift.status = NGRID_OK;
            out->energy_drift.value = relative_change(e0.value, e1.value);
        }
    }
    if (status == NGRID_OK) {
        ps.at_timed_end = ps.last;
        status = untimed_steps(r, &ps, ps.total);
    }
    if (status == NGRID_OK) status = finish_row(r, &ps, out);
    if (status == NGRID_OK) status = run_hook(r, r->cfg->inspect, "inspecting the final state");
    return status;
}

int bench_run_not_produced(bench_session *s, int method, const char *label, int status,
                           const char *what) {
    const char *msg = bench_session_errmsg(s, status);
    char key[512], text[768];
    int outcome;
    if (status == NGRID_ERR_UNSUPPORTED) {
        /* Said once per method and reason; the closing summary lists every row. */
        outcome = BENCH_RUN_SKIPPED;
        snprintf(key, sizeof(key), "skip %s %s %s", tool_method_name(method), what, msg);
        snprintf(text, sizeof(text), "skipped %s: %s: %s", label, what, msg);
        bench_session_note_once(s, key, text);
    } else {
        outcome = BENCH_RUN_FAILED;
        bench_progress_note(&s->progress, "%s: %s failed: %s: %s", label, what,
                            ngrid_status_string(status), msg);
        s->runs_failed++;
    }
    bench_session_missing(s, label);
    return outcome;
}

/* Every value starts "not measured"; run_measured fills what it reaches. */
static void result_init(bench_result *out) {
    bench_metric none = {NGRID_ERR_STATE, 0.0};
    int k;
    memset(out, 0, sizeof(*out));
    for (k = 0; k < BENCH_PHASE_COUNT; k++)
        out->ms_phase[k] = none;
    out->contact_recall = out->force_rel_error = out->contacts_per_particle = none;
    out->energy_drift = out->max_penetration = none;
    out->recall_min = out->recall_mean = out->penetration_max = out->force_error_mean = none;
    out->radius_chosen = out->fallback_steps = out->recall_target = out->lattice = none;
    out->window_chosen.status = NGRID_ERR_STATE;
    out->scene_fill = out->ke_start = out->ke_end = none;
}

int bench_run(bench_session *s, const bench_config *cfg, const char *label, bench_result *out) {
    struct run r;
    double *times;
    char summary[96];
    int status, outcome = BENCH_RUN_OK;

    memset(&r, 0, sizeof(r));
    r.s = s;
    r.cfg = cfg;
    r.label = label;
    result_init(out);

    bench_progress_row(&s->progress, label, bench_config_work(cfg));
    times = malloc((size_t)cfg->steps * (1 + BENCH_PHASE_COUNT) * sizeof(*times));
    status = times ? run_measured(&r, times, out)
                   : called(&r, NGRID_ERR_OUT_OF_MEMORY, "allocating the step times");
    free(times);

    if (status == NGRID_OK) {
        result_summary(out, summary, sizeof(summary));
    } else {
        outcome = bench_run_not_produced(s, cfg->method, label, status, r.what);
        snprintf(summary, sizeof(summary), "%s",
                 outcome == BENCH_RUN_SKIPPED ? "skipped (unsupported)" : "failed");
    }
    /* Destroyed after the message is read: destroying may reset it. */
    ngrid_sim_destroy(r.sim);
    bench_progress_done(&s->progress, summary, outcome == BENCH_RUN_OK);
    return outcome;
}
