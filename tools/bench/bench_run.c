/* ngrid-bench: running one configuration and measuring it. */
#include "bench_run.h"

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
    cfg.sort = opt->sort;
    cfg.passes = opt->passes;
    cfg.integrator = opt->integrator;
    cfg.dims = opt->dims;
    cfg.scene = opt->scene;
    cfg.particles = particles;
    cfg.steps = opt->steps;
    cfg.warmup = opt->warmup;
    cfg.seed = opt->seed;
    return cfg;
}

int bench_method_has_lattice(int method) { return method == NGRID_METHOD_NEIGHBORHOOD_GRID; }

void bench_config_label(const bench_config *cfg, int detailed, char *buf, size_t cap) {
    const char *method = bench_method_name(cfg->method);
    unsigned long n = (unsigned long)cfg->particles;
    if (!detailed || !bench_method_has_lattice(cfg->method))
        snprintf(buf, cap, "%s %lu", method, n);
    else if (cfg->sort == NGRID_SORT_INCREMENTAL)
        snprintf(buf, cap, "%s r=%d incremental/%d %lu", method, cfg->radius, cfg->passes, n);
    else
        snprintf(buf, cap, "%s r=%d %s %lu", method, cfg->radius, bench_sort_name(cfg->sort), n);
}

double bench_config_work(const bench_config *cfg) {
    double n = (double)cfg->particles, candidates;
    if (cfg->method == NGRID_METHOD_NEIGHBORHOOD_GRID)
        candidates = pow(2.0 * cfg->radius + 1.0, cfg->dims);
    else if (cfg->method == NGRID_METHOD_UNIFORM_GRID)
        candidates = 2.0 * pow(3.0, cfg->dims); /* the cells it visits, and its sort */
    else
        candidates = n;
    return n * candidates * (double)(cfg->steps + cfg->warmup);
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

/* An unavailable metric: UNSUPPORTED leaves its field empty (said once per
 * column and reason) and is not an error; any other failure is. */
static int metric_status(struct run *r, int status, const char *column) {
    char key[512], text[768];
    const char *msg;
    if (status != NGRID_ERR_UNSUPPORTED) {
        if (status != NGRID_OK) snprintf(r->what, sizeof(r->what), "measuring %s", column);
        return status;
    }
    msg = bench_session_errmsg(r->s, status);
    snprintf(key, sizeof(key), "metric %s %s", column, msg);
    snprintf(text, sizeof(text), "%s unavailable (%s): its field is left empty", column, msg);
    bench_session_note_once(r->s, key, text);
    return NGRID_OK;
}

static int measure(struct run *r, int metric, const char *column, bench_metric *m) {
    m->status = ngrid_sim_measure(r->sim, metric, &m->value);
    return metric_status(r, m->status, column);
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

static int open_sim(struct run *r) {
    const bench_config *c = r->cfg;
    int status = called(r, ngrid_sim_create(r->s->ctx, c->particles, (uint32_t)c->dims, &r->sim),
                        "ngrid_sim_create");
    if (status == NGRID_OK)
        status = set_i(r, NGRID_PARAM_METHOD, c->method, "method", bench_method_name(c->method));
    if (status == NGRID_OK && bench_method_has_lattice(c->method)) {
        status = set_i(r, NGRID_PARAM_NG_RADIUS, c->radius, "radius", NULL);
        if (status == NGRID_OK)
            status = set_i(r, NGRID_PARAM_SORT, c->sort, "sort", bench_sort_name(c->sort));
        if (status == NGRID_OK && c->sort == NGRID_SORT_INCREMENTAL)
            status = set_i(r, NGRID_PARAM_SORT_PASSES, c->passes, "passes", NULL);
    }
    if (status == NGRID_OK)
        status = set_i(r, NGRID_PARAM_INTEGRATOR, c->integrator, "integrator",
                       bench_integrator_name(c->integrator));
    if (status == NGRID_OK)
        status = called(r, ngrid_sim_load_scene(r->sim, c->scene, c->seed), "loading the scene");
    if (status == NGRID_OK) status = run_hook(r, c->prepare, "preparing the row");
    return status;
}

static int setup(struct run *r) {
    const bench_config *c = r->cfg;
    int status = open_sim(r);
    if (status == NGRID_OK && c->warmup > 0) {
        status = called(r, ngrid_sim_step(r->sim, (uint32_t)c->warmup), "warm-up steps");
        if (status == NGRID_OK) status = called(r, ngrid_sim_finish(r->sim), "warm-up steps");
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
    status = open_sim(&r);
    *out = r.sim;
    if (what && cap > 0) snprintf(what, cap, "%s", status == NGRID_OK ? "" : r.what);
    return status;
}

/* The timed steps: the wall time of each (step + finish), and the device
 * phase times read after it, outside the timed window. samples holds
 * steps * (1 + BENCH_PHASE_COUNT) doubles: the wall times, then each phase's. */
static int timed_steps(struct run *r, double *samples, bench_result *out) {
    double *wall = samples;
    const int n = r->cfg->steps;
    int status = NGRID_OK, i, k;

    for (k = 0; k < BENCH_PHASE_COUNT; k++)
        out->ms_phase[k].status = NGRID_OK;
    for (i = 0; i < n && status == NGRID_OK; i++) {
        double t0 = bench_now_s();
        status = called(r, ngrid_sim_step(r->sim, 1), "ngrid_sim_step");
        if (status == NGRID_OK) status = called(r, ngrid_sim_finish(r->sim), "ngrid_sim_finish");
        wall[i] = (bench_now_s() - t0) * 1e3;
        for (k = 0; k < BENCH_PHASE_COUNT && status == NGRID_OK; k++) {
            bench_metric *m = &out->ms_phase[k];
            if (m->status != NGRID_OK) continue; /* unsupported: asked once */
            m->status = ngrid_sim_phase_ms(r->sim, phase_ids[k], &samples[(size_t)n * (k + 1) + i]);
            status = metric_status(r, m->status, phase_columns[k]);
        }
        bench_progress_tick(&r->s->progress, i + 1, n);
    }
    if (status != NGRID_OK) return status;
    out->ms_step_median = median(wall, n);
    out->ms_step_min = wall[0]; /* median() sorted them */
    for (k = 0; k < BENCH_PHASE_COUNT; k++)
        if (out->ms_phase[k].status == NGRID_OK)
            out->ms_phase[k].value = median(samples + (size_t)n * (k + 1), n);
    return NGRID_OK;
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

/* Relative change from e0 to e1; 0 when both are 0. */
static double relative_change(double e0, double e1) {
    if (e0 == e1) return 0.0;
    return (e1 - e0) / fabs(e0);
}

static void result_summary(const bench_result *res, char *buf, size_t cap) {
    if (res->contact_recall.status == NGRID_OK)
        snprintf(buf, cap, "%.3g ms/step, recall %.4f", res->ms_step_median,
                 res->contact_recall.value);
    else
        snprintf(buf, cap, "%.3g ms/step", res->ms_step_median);
}

static int run_measured(struct run *r, double *samples, bench_result *out) {
    bench_metric e0 = {NGRID_ERR_STATE, 0.0}, e1 = {NGRID_ERR_STATE, 0.0};
    int status = setup(r);
    if (status == NGRID_OK && r->cfg->energy)
        status = measure(r, NGRID_METRIC_TOTAL_ENERGY, "energy_drift", &e0);
    if (status == NGRID_OK) status = timed_steps(r, samples, out);
    if (status == NGRID_OK) status = contacts_per_particle(r, &out->contacts_per_particle);
    if (status == NGRID_OK)
        status = measure(r, NGRID_METRIC_CONTACT_RECALL, "contact_recall", &out->contact_recall);
    if (status == NGRID_OK)
        status = measure(r, NGRID_METRIC_FORCE_ERROR, "force_rel_error", &out->force_rel_error);
    if (status == NGRID_OK && r->cfg->energy) {
        status = measure(r, NGRID_METRIC_MAX_PENETRATION, "max_penetration", &out->max_penetration);
        if (status == NGRID_OK && e0.status == NGRID_OK)
            status = measure(r, NGRID_METRIC_TOTAL_ENERGY, "energy_drift", &e1);
        if (status == NGRID_OK && e0.status == NGRID_OK && e1.status == NGRID_OK) {
            out->energy_drift.status = NGRID_OK;
            out->energy_drift.value = relative_change(e0.value, e1.value);
        }
    }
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
        snprintf(key, sizeof(key), "skip %s %s %s", bench_method_name(method), what, msg);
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

int bench_run(bench_session *s, const bench_config *cfg, const char *label, bench_result *out) {
    struct run r;
    double *samples;
    char summary[96];
    int status, outcome = BENCH_RUN_OK, k;

    memset(&r, 0, sizeof(r));
    r.s = s;
    r.cfg = cfg;
    r.label = label;
    memset(out, 0, sizeof(*out));
    /* Not measured until run_measured says otherwise. */
    for (k = 0; k < BENCH_PHASE_COUNT; k++)
        out->ms_phase[k].status = NGRID_ERR_STATE;
    out->contact_recall.status = out->force_rel_error.status = NGRID_ERR_STATE;
    out->contacts_per_particle.status = NGRID_ERR_STATE;
    out->energy_drift.status = out->max_penetration.status = NGRID_ERR_STATE;

    bench_progress_row(&s->progress, label, bench_config_work(cfg));
    samples = malloc((size_t)cfg->steps * (1 + BENCH_PHASE_COUNT) * sizeof(*samples));
    status = samples ? run_measured(&r, samples, out)
                     : called(&r, NGRID_ERR_OUT_OF_MEMORY, "allocating the step times");
    free(samples);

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
