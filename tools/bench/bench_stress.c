/* ngrid-bench stress: numerical stability and bad input, one row per
 * scenario, integrator and dimension, each judged pass or fail against the
 * criteria of the stability issue (see the --help text, which states them). */
#include "bench_stress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char stress_columns[] =
    "scenario,integrator,dims,particles,steps,time_step,result,nonfinite,escaped,max_penetration,"
    "energy_drift,detail,method,radius_cells,sort,passes";

const char *const stress_scenario_names[SC_COUNT] = {
    "long_run",  "dt_sweep",        "coincident", "compression",
    "injection", "dam_incremental", "nan_state",  "param_bounds"};

/* The criteria (the stability issue's). */
#define LONG_MAX_PENETRATION 0.5 /* R */
#define LONG_ENERGY_RISE 0.01    /* of |E0| */
#define STABLE_MAX_PENETRATION 1.0
#define DAM_RECALL_TOLERANCE 0.005
/* NGRID_INTEGRATOR_POSITION's targets (issue 20): it never lets particles
 * pass through, so its penetration is judged where the explicit ones' is
 * not, and its stable dt against EULER's. */
#define POSITION_LONG_MAX_PENETRATION 0.1  /* R */
#define POSITION_FAST_MAX_PENETRATION 0.25 /* R, the dam and the injection */
#define POSITION_DT_OVER_EULER 2.0

/* The time-step sweep: dt = DT_FIRST * DT_RATIO^k, ascending, until the
 * first unstable dt or DT_LAST. */
#define DT_FIRST 0.125
#define DT_RATIO 1.4142135623730951
#define DT_LAST 4.0
/* Then geometric bisections between the last stable and the first unstable
 * dt: 3 narrow the sqrt(2) bracket to 2^(1/16), ~4%. */
#define DT_REFINE 3

#define COINCIDENT_PARTICLES 1024u
#define COINCIDENT_STEPS 1000
#define COMPRESSION_STEPS 2000
#define INJECTION_STEPS 1000
#define INJECTION_SPEED 5.0 /* times 2R/dt */
#define DAM_STEPS 1000
#define DAM_MAX_PASSES 16

/* ---- Physics per integrator ------------------------------------------- */

/* The contact parameters in physical units: the library's defaults (the
 * sample's impulse form at its time step) divided by that time step. EULER
 * at time step dt gets them times dt, the same physics (the header's
 * mapping); the physical integrators get them as they are. */
struct physics {
    double spring, damping, shear, attraction; /* physical */
    double default_dt;
};

static const int contact_params[4] = {NGRID_PARAM_SPRING, NGRID_PARAM_DAMPING, NGRID_PARAM_SHEAR,
                                      NGRID_PARAM_ATTRACTION};
static const char *const contact_names[4] = {"spring", "damping", "shear", "attraction"};

static int read_physics(ngrid_sim *sim, struct physics *ph) {
    double v[4];
    int status = ngrid_sim_get_param_f(sim, NGRID_PARAM_TIME_STEP, &ph->default_dt), k;
    for (k = 0; k < 4 && status == NGRID_OK; k++)
        status = ngrid_sim_get_param_f(sim, contact_params[k], &v[k]);
    if (status != NGRID_OK) return status;
    ph->spring = v[0] / ph->default_dt;
    ph->damping = v[1] / ph->default_dt;
    ph->shear = v[2] / ph->default_dt;
    ph->attraction = v[3] / ph->default_dt;
    return NGRID_OK;
}

/* Sets TIME_STEP and the contact parameters for the integrator at dt. */
static int apply_physics(ngrid_sim *sim, int integrator, double dt, char *what, size_t cap) {
    struct physics ph;
    double v[4], scale;
    int status = read_physics(sim, &ph), k;
    if (status != NGRID_OK) {
        snprintf(what, cap, "reading the default parameters");
        return status;
    }
    scale = integrator == NGRID_INTEGRATOR_EULER ? dt : 1.0;
    v[0] = ph.spring * scale;
    v[1] = ph.damping * scale;
    v[2] = ph.shear * scale;
    v[3] = ph.attraction * scale;
    status = ngrid_sim_set_param_f(sim, NGRID_PARAM_TIME_STEP, dt);
    if (status != NGRID_OK) snprintf(what, cap, "setting time step=%g", dt);
    for (k = 0; k < 4 && status == NGRID_OK; k++) {
        status = ngrid_sim_set_param_f(sim, contact_params[k], v[k]);
        if (status != NGRID_OK) snprintf(what, cap, "setting %s=%g", contact_names[k], v[k]);
    }
    return status;
}

/* ---- One run's set-up (the bench_config prepare hook) ---------------- */

static int set_f(ngrid_sim *sim, int param, double value, const char *name, char *what,
                 size_t cap) {
    int status = ngrid_sim_set_param_f(sim, param, value);
    if (status != NGRID_OK) snprintf(what, cap, "setting %s=%g", name, value);
    return status;
}

/* The smallest side s with s^dims >= n: the paper scene's lattice. */
static uint32_t lattice_side(uint32_t n, int dims) {
    uint32_t s = 1;
    while ((dims == 3 ? (uint64_t)s * s * s : (uint64_t)s * s) < n)
        s++;
    return s;
}

/* Fast velocities: even ids toward their nearest wall, odd ids toward the
 * centre of the box (so across one another). */
static void injection_velocities(const float *pos, float *vel, uint32_t n, int dims, double box_min,
                                 double box_max, double speed) {
    const double centre = 0.5 * (box_min + box_max);
    uint32_t i;
    int a;
    for (i = 0; i < n; i++) {
        const float *p = pos + (size_t)i * dims;
        float *v = vel + (size_t)i * dims;
        for (a = 0; a < dims; a++)
            v[a] = 0.0f;
        if (i % 2 == 0) {
            int best = 0;
            double best_gap = 1e300, sign = 1.0;
            for (a = 0; a < dims; a++) {
                double lo = p[a] - box_min, hi = box_max - p[a];
                if (lo < best_gap) best_gap = lo, best = a, sign = -1.0;
                if (hi < best_gap) best_gap = hi, best = a, sign = 1.0;
            }
            v[best] = (float)(sign * speed);
        } else {
            double len = 0.0;
            for (a = 0; a < dims; a++)
                len += (centre - p[a]) * (centre - p[a]);
            len = sqrt(len);
            for (a = 0; a < dims; a++)
                v[a] = len > 0 ? (float)(speed * (centre - p[a]) / len) : 0.0f;
            if (len == 0) v[0] = (float)speed;
        }
    }
}

static int write_special_state(ngrid_sim *sim, struct stress_setup *su, uint32_t n, int dims,
                               char *what, size_t cap) {
    const size_t values = (size_t)n * dims;
    float *pos = calloc(values, sizeof(float)), *vel = calloc(values, sizeof(float));
    int status = NGRID_OK;
    size_t i;
    if (!pos || !vel) {
        free(pos);
        free(vel);
        snprintf(what, cap, "allocating the state");
        return NGRID_ERR_OUT_OF_MEMORY;
    }
    if (su->coincident) {
        for (i = 0; i < values; i++)
            pos[i] = (float)(0.5 * (su->box_min + su->box_max));
    } else {
        /* The random scene as loaded, with fast velocities added. */
        status = ngrid_sim_read_state(sim, pos, NULL, n);
        if (status != NGRID_OK) snprintf(what, cap, "reading the scene");
        injection_velocities(pos, vel, n, dims, su->box_min, su->box_max,
                             INJECTION_SPEED * 2.0 * su->radius_used / su->dt);
    }
    if (status == NGRID_OK) {
        status = ngrid_sim_write_state(sim, pos, vel, n);
        if (status != NGRID_OK) snprintf(what, cap, "writing the state");
    }
    free(pos);
    free(vel);
    return status;
}

static int prepare(ngrid_sim *sim, void *user, char *what, size_t cap) {
    struct stress_hook *hu = user;
    struct stress_setup *su = hu->su;
    int status = apply_physics(sim, su->integrator, su->dt, what, cap);
    if (status == NGRID_OK && su->no_gravity) {
        status = set_f(sim, NGRID_PARAM_GRAVITY_X, 0.0, "gravity x", what, cap);
        if (status == NGRID_OK)
            status = set_f(sim, NGRID_PARAM_GRAVITY_Y, 0.0, "gravity y", what, cap);
        if (status == NGRID_OK)
            status = set_f(sim, NGRID_PARAM_GRAVITY_Z, 0.0, "gravity z", what, cap);
    }
    if (status == NGRID_OK) {
        status = ngrid_sim_get_param_f(sim, NGRID_PARAM_BOX_MIN, &su->box_min);
        if (status == NGRID_OK)
            status = ngrid_sim_get_param_f(sim, NGRID_PARAM_BOX_MAX, &su->box_max);
        if (status != NGRID_OK) snprintf(what, cap, "reading the box");
    }
    if (status == NGRID_OK && su->fill_final_box) {
        /* The lattice of side s at spacing 2R just fills the final box. */
        double width = 0.5 * (su->box_max - su->box_min);
        double r = width / (2.0 * lattice_side(hu->particles, hu->dims));
        status = set_f(sim, NGRID_PARAM_PARTICLE_RADIUS, r, "particle radius", what, cap);
        if (status == NGRID_OK) {
            /* The scene was laid out with the old radius: lay it out again. */
            status = ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, hu->seed);
            if (status != NGRID_OK) snprintf(what, cap, "reloading the scene");
        }
    }
    if (status == NGRID_OK) {
        status = ngrid_sim_get_param_f(sim, NGRID_PARAM_PARTICLE_RADIUS, &su->radius_used);
        if (status != NGRID_OK) snprintf(what, cap, "reading the particle radius");
    }
    if (status == NGRID_OK && (su->coincident || su->injection))
        status = write_special_state(sim, su, hu->particles, hu->dims, what, cap);
    return status;
}

/* ---- Watching a run --------------------------------------------------- */

struct sample {
    double nonfinite, escaped, penetration, energy;
};

static const int sample_metrics[4] = {NGRID_METRIC_NONFINITE, NGRID_METRIC_ESCAPED,
                                      NGRID_METRIC_MAX_PENETRATION, NGRID_METRIC_TOTAL_ENERGY};
static const char *const sample_names[4] = {"nonfinite", "escaped", "max_penetration",
                                            "total energy"};

static int take_sample(ngrid_sim *sim, struct sample *x, char *what, size_t cap) {
    double v[4];
    int k, status = NGRID_OK;
    for (k = 0; k < 4 && status == NGRID_OK; k++) {
        status = ngrid_sim_measure(sim, sample_metrics[k], &v[k]);
        if (status != NGRID_OK) snprintf(what, cap, "measuring %s", sample_names[k]);
    }
    x->nonfinite = v[0];
    x->escaped = v[1];
    x->penetration = v[2];
    x->energy = v[3];
    return status;
}

/* What a run must keep to, checked at every sample. */
struct criteria {
    double max_penetration; /* > 0: penetration must stay below it (R) */
    int energy;             /* energy must stay below E0 + LONG_ENERGY_RISE |E0| */
    int stop_on_fail;       /* stop at the first violation (a sweep trial) */
};

/* What the samples showed. */
struct watch {
    struct sample first, last;
    double max_nonfinite, max_escaped, max_penetration, max_energy;
    int max_energy_step, max_penetration_step;
    int steps_run;
    int failed;       /* a criterion was violated */
    char reason[160]; /* the first violation */
    int samples;
};

static double energy_limit(const struct watch *w) {
    return w->first.energy + LONG_ENERGY_RISE * fabs(w->first.energy);
}

static void watch_add(struct watch *w, const struct sample *x, int step, const struct criteria *c) {
    if (w->samples++ == 0) {
        w->first = *x;
        w->max_energy = x->energy;
        w->max_nonfinite = w->max_escaped = 0;
        w->max_penetration = x->penetration;
    }
    w->last = *x;
    w->steps_run = step;
    if (x->nonfinite > w->max_nonfinite) w->max_nonfinite = x->nonfinite;
    if (x->escaped > w->max_escaped) w->max_escaped = x->escaped;
    if (!(x->penetration <= w->max_penetration)) {
        w->max_penetration = x->penetration;
        w->max_penetration_step = step;
    }
    if (!(x->energy <= w->max_energy)) {
        w->max_energy = x->energy;
        w->max_energy_step = step;
    }
    if (w->failed) return;
    if (x->nonfinite > 0) {
        snprintf(w->reason, sizeof(w->reason), "%.0f non-finite particles at step %d", x->nonfinite,
                 step);
        w->failed = 1;
    } else if (x->escaped > 0) {
        snprintf(w->reason, sizeof(w->reason), "%.0f escaped at step %d", x->escaped, step);
        w->failed = 1;
    } else if (c->max_penetration > 0 && !(x->penetration < c->max_penetration)) {
        snprintf(w->reason, sizeof(w->reason), "penetration %.3g R at step %d (limit %g R)",
                 x->penetration, step, c->max_penetration);
        w->failed = 1;
    } else if (c->energy && !(x->energy <= energy_limit(w))) {
        snprintf(w->reason, sizeof(w->reason),
                 "energy %.6g at step %d above start %.6g + %g%% of |start|", x->energy, step,
                 w->first.energy, 100.0 * LONG_ENERGY_RISE);
        w->failed = 1;
    }
}

static double relative_change(double e0, double e1) {
    if (e0 == e1) return 0.0;
    return (e1 - e0) / fabs(e0);
}

/* What a run does besides stepping and sampling (any member may be NULL). */
struct run_hooks {
    /* Before each step (the run then steps one at a time). */
    int (*per_step)(ngrid_sim *sim, int step, int steps, void *user, char *what, size_t cap);
    /* After each sample, with its index (0 at step 0). */
    int (*per_sample)(ngrid_sim *sim, int sample, void *user, char *what, size_t cap);
    void *user;
};

struct stress;

/* Steps sim `steps` times, sampling at 0, every `every` steps and at the
 * end; stops early when the criteria say so or a sample is non-finite.
 * hooks may be NULL. */
static int run_watched(struct stress *st, ngrid_sim *sim, int steps, const struct criteria *c,
                       const struct run_hooks *hooks, struct watch *w, char *what, size_t cap);

/* take_sample, watch_add and the per-sample hook. */
static int watch_sample(ngrid_sim *sim, int step, const struct criteria *c,
                        const struct run_hooks *hooks, struct sample *x, struct watch *w,
                        char *what, size_t cap) {
    int status = take_sample(sim, x, what, cap);
    if (status != NGRID_OK) return status;
    watch_add(w, x, step, c);
    if (hooks && hooks->per_sample)
        status = hooks->per_sample(sim, w->samples - 1, hooks->user, what, cap);
    return status;
}

static int run_watched(struct stress *st, ngrid_sim *sim, int steps, const struct criteria *c,
                       const struct run_hooks *hooks, struct watch *w, char *what, size_t cap) {
    const int every = st->opt->sample_every;
    struct sample x;
    int done = 0, status;
    memset(w, 0, sizeof(*w));
    status = watch_sample(sim, 0, c, hooks, &x, w, what, cap);
    while (status == NGRID_OK && done < steps) {
        int chunk = steps - done < every ? steps - done : every, k;
        if (hooks && hooks->per_step) {
            for (k = 0; k < chunk && status == NGRID_OK; k++) {
                status = hooks->per_step(sim, done + k, steps, hooks->user, what, cap);
                if (status == NGRID_OK) {
                    status = ngrid_sim_step(sim, 1);
                    if (status != NGRID_OK) snprintf(what, cap, "ngrid_sim_step");
                }
            }
        } else {
            status = ngrid_sim_step(sim, (uint32_t)chunk);
            if (status != NGRID_OK) snprintf(what, cap, "ngrid_sim_step");
        }
        if (status == NGRID_OK) {
            status = ngrid_sim_finish(sim);
            if (status != NGRID_OK) snprintf(what, cap, "ngrid_sim_finish");
        }
        done += chunk;
        if (status == NGRID_OK) status = watch_sample(sim, done, c, hooks, &x, w, what, cap);
        if (status != NGRID_OK) break;
        bench_progress_tick(&st->s.progress, done, steps);
        if (x.nonfinite > 0 || (w->failed && c->stop_on_fail)) break;
    }
    return status;
}

/* ---- Rows ------------------------------------------------------------- */

static void write_row(struct stress *st, const struct stress_row *r) {
    bench_csv *w = &st->s.csv;
    int lattice = r->method && bench_method_has_lattice(r->method);
    bench_csv_token(w, r->scenario);
    bench_csv_token(w, r->integrator ? bench_integrator_name(r->integrator) : "-");
    bench_csv_int(w, r->dims);
    bench_csv_int(w, r->particles);
    bench_csv_int(w, r->steps);
    if (r->time_step > 0)
        bench_csv_real(w, r->time_step, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    bench_csv_token(w, r->pass ? "pass" : "fail");
    if (r->has_metrics) {
        bench_csv_real(w, r->nonfinite, BENCH_DIGITS);
        bench_csv_real(w, r->escaped, BENCH_DIGITS);
        bench_csv_real(w, r->penetration, BENCH_DIGITS);
    } else {
        bench_csv_empty(w);
        bench_csv_empty(w);
        bench_csv_empty(w);
    }
    if (r->has_drift)
        bench_csv_real(w, r->drift, BENCH_ERROR_DIGITS);
    else
        bench_csv_empty(w);
    bench_csv_text(w, r->detail);
    bench_csv_token(w, r->method ? bench_method_name(r->method) : "-");
    if (lattice)
        bench_csv_int(w, r->radius);
    else
        bench_csv_token(w, "-");
    bench_csv_token(w, lattice ? bench_sort_name(r->sort) : "-");
    if (lattice && r->sort == NGRID_SORT_INCREMENTAL)
        bench_csv_int(w, r->passes);
    else
        bench_csv_token(w, "-");
    bench_csv_end_row(w);
    st->s.rows_written++;
    if (!r->pass) st->rows_failed++;
}

void stress_row_init(struct stress_row *r, const char *scenario, int integrator, int dims,
                     uint32_t particles, const bench_config *cfg) {
    memset(r, 0, sizeof(*r));
    r->scenario = scenario;
    r->integrator = integrator;
    r->dims = dims;
    r->particles = particles;
    if (cfg) {
        r->method = cfg->method;
        r->radius = cfg->radius;
        r->sort = cfg->sort;
        r->passes = cfg->passes;
    }
}

static void row_from_watch(struct stress_row *r, const struct watch *w) {
    r->has_metrics = 1;
    r->nonfinite = w->max_nonfinite;
    r->escaped = w->max_escaped;
    r->penetration = w->max_penetration;
    r->steps = w->steps_run;
    /* Relative to |E0|: undefined when the run starts at zero energy. */
    r->has_drift = isfinite(w->last.energy) && isfinite(w->first.energy) && w->first.energy != 0;
    r->drift = relative_change(w->first.energy, w->last.energy);
}

void stress_row_done(struct stress *st, const struct stress_row *r) {
    char summary[96];
    write_row(st, r);
    snprintf(summary, sizeof(summary), "%s", r->pass ? "pass" : "FAIL");
    bench_progress_done(&st->s.progress, summary, 1);
}

/* The config of one scenario's run (the physics scenarios' method). */
bench_config stress_config(const struct stress *st, int integrator, int dims, int scene,
                           uint32_t particles) {
    bench_config cfg = bench_config_from_options(st->opt, st->method, particles);
    cfg.integrator = integrator;
    cfg.dims = dims;
    cfg.scene = scene;
    cfg.steps = 0;
    cfg.warmup = 0;
    return cfg;
}

/* Opens the run's sim with the set-up su; on failure reports the row as not
 * produced and returns its status (the sim destroyed). The prepare hook runs
 * within the open only, so cfg keeps no pointer to hu after it. */
int stress_open_run(struct stress *st, bench_config *cfg, struct stress_setup *su,
                    struct stress_hook *hu, const char *label, ngrid_sim **sim) {
    char what[128];
    int status;
    hu->su = su;
    hu->particles = cfg->particles;
    hu->dims = cfg->dims;
    hu->seed = cfg->seed;
    cfg->prepare = prepare;
    cfg->hook_user = hu;
    status = bench_sim_open(&st->s, cfg, sim, what, sizeof(what));
    cfg->prepare = NULL;
    cfg->hook_user = NULL;
    if (status != NGRID_OK) {
        bench_run_not_produced(&st->s, cfg->method, label, status, what);
        bench_progress_done(&st->s.progress, "not produced", 0);
        ngrid_sim_destroy(*sim);
        *sim = NULL;
    }
    return status;
}

/* A run that failed after its sim was opened. */
void stress_run_failed(struct stress *st, ngrid_sim *sim, int method, const char *label, int status,
                       const char *what) {
    bench_run_not_produced(&st->s, method, label, status, what);
    bench_progress_done(&st->s.progress, "not produced", 0);
    ngrid_sim_destroy(sim);
}

void stress_label(char *buf, size_t cap, int scenario, int integrator, int dims) {
    snprintf(buf, cap, "%s %s %dD", stress_scenario_names[scenario],
             integrator ? bench_integrator_name(integrator) : "-", dims);
}

/* Opens the run's sim with the set-up su and watches it for `steps` steps
 * under c (and hooks); the sim is destroyed either way. On failure the run
 * is reported as not produced and its status returned. */
static int watched_run(struct stress *st, bench_config *cfg, struct stress_setup *su,
                       const char *label, int steps, const struct criteria *c,
                       const struct run_hooks *hooks, struct watch *w) {
    struct stress_hook hu;
    ngrid_sim *sim;
    char what[128] = "";
    int status = stress_open_run(st, cfg, su, &hu, label, &sim);
    if (status != NGRID_OK) return status;
    status = run_watched(st, sim, steps, c, hooks, w, what, sizeof(what));
    if (status != NGRID_OK) {
        stress_run_failed(st, sim, cfg->method, label, status, what);
        return status;
    }
    ngrid_sim_destroy(sim);
    return NGRID_OK;
}

/* The row of a watched run of `steps` steps at time step dt: it passes when
 * no criterion failed and every step ran. */
static void watched_row(struct stress_row *r, int scenario, int integrator, int dims,
                        uint32_t particles, const bench_config *cfg, const struct watch *w,
                        double dt, int steps) {
    stress_row_init(r, stress_scenario_names[scenario], integrator, dims, particles, cfg);
    row_from_watch(r, w);
    r->time_step = dt;
    r->pass = !w->failed && w->steps_run == steps;
}

/* ---- The physics scenarios --------------------------------------------- */

static void long_run(struct stress *st, int integrator, int dims) {
    const uint32_t n = st->opt->particles;
    const int steps = st->opt->long_steps;
    bench_config cfg = stress_config(st, integrator, dims, NGRID_SCENE_PAPER, n);
    struct stress_setup su;
    struct criteria c = {integrator == NGRID_INTEGRATOR_POSITION ? POSITION_LONG_MAX_PENETRATION
                                                                 : LONG_MAX_PENETRATION,
                         1, 0};
    struct watch w;
    struct stress_row r;
    char label[96];

    memset(&su, 0, sizeof(su));
    su.integrator = integrator;
    su.dt = 0.5;
    stress_label(label, sizeof(label), SC_LONG_RUN, integrator, dims);
    bench_progress_row(&st->s.progress, label, (double)steps * n);
    if (watched_run(st, &cfg, &su, label, steps, &c, NULL, &w) != NGRID_OK) return;
    watched_row(&r, SC_LONG_RUN, integrator, dims, n, &cfg, &w, su.dt, steps);
    snprintf(r.detail, sizeof(r.detail),
             "%s%spaper scene; max penetration %.3g R at step %d (limit < %g R); energy max "
             "%+.3g%% of |E0| at step %d (limit +%g%%), end %+.3g%%; sampled every %d steps",
             w.failed ? w.reason : "", w.failed ? "; " : "", w.max_penetration,
             w.max_penetration_step, c.max_penetration,
             100.0 * relative_change(w.first.energy, w.max_energy), w.max_energy_step,
             100.0 * LONG_ENERGY_RISE, 100.0 * r.drift, st->opt->sample_every);
    stress_row_done(st, &r);
}

/* One dt of the sweep: 0 stable, 1 not, or a negative status (reported). */
static int sweep_trial(struct stress *st, int integrator, int dims, double dt, const char *label,
                       struct watch *w, bench_config *cfg_out) {
    const uint32_t n = st->opt->particles;
    const int steps = st->opt->sweep_steps;
    bench_config cfg = stress_config(st, integrator, dims, NGRID_SCENE_PAPER, n);
    struct stress_setup su;
    struct criteria c = {STABLE_MAX_PENETRATION, 0, 1};
    int status;
    memset(&su, 0, sizeof(su));
    su.integrator = integrator;
    su.dt = dt;
    status = watched_run(st, &cfg, &su, label, steps, &c, NULL, w);
    *cfg_out = cfg;
    if (status != NGRID_OK) return status;
    return w->failed || w->steps_run < steps ? 1 : 0;
}

/* What a sweep tried ("0.125 ok, ...") and why its smallest unstable dt
 * failed. */
struct sweep_log {
    char series[512];
    char smallest_fail[200];
};

/* One trial of the sweep, logged: 0 stable, 1 not, or a negative status. */
static int logged_trial(struct stress *st, int integrator, int dims, double dt, const char *label,
                        struct watch *w, bench_config *cfg, struct sweep_log *log) {
    int outcome = sweep_trial(st, integrator, dims, dt, label, w, cfg);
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

static void dt_sweep(struct stress *st, int integrator, int dims) {
    const uint32_t n = st->opt->particles;
    struct watch w, best_w, first_w; /* first_w: the DT_FIRST trial's */
    struct stress_row r;
    struct sweep_log log = {"", ""};
    bench_config cfg;
    char label[96];
    double dt, best = 0.0, unstable = 0.0;
    struct sweep_cursor at = {0, 0};
    int outcome, first_stopped = 0;
    size_t used;

    stress_label(label, sizeof(label), SC_DT_SWEEP, integrator, dims);
    bench_progress_row(&st->s.progress, label, (8.0 + DT_REFINE) * st->opt->sweep_steps * n);
    memset(&best_w, 0, sizeof(best_w));
    memset(&first_w, 0, sizeof(first_w));
    for (dt = DT_FIRST; dt > 0.0; dt = next_sweep_dt(&at, best, unstable)) {
        outcome = logged_trial(st, integrator, dims, dt, label, &w, &cfg, &log);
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
    stress_row_init(&r, stress_scenario_names[SC_DT_SWEEP], integrator, dims, n, &cfg);
    if (best > 0) row_from_watch(&r, &best_w); /* the metrics of the largest stable dt */
    r.steps = st->opt->sweep_steps;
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
                            best, st->opt->sweep_steps, STABLE_MAX_PENETRATION, log.series);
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

static void coincident(struct stress *st, int integrator, int dims) {
    const uint32_t n =
        st->opt->particles < COINCIDENT_PARTICLES ? st->opt->particles : COINCIDENT_PARTICLES;
    bench_config cfg = stress_config(st, integrator, dims, NGRID_SCENE_PAPER, n);
    struct stress_setup su;
    struct stress_hook hu;
    struct criteria c = {0.0, 0, 0};
    struct watch w;
    struct sample x;
    struct stress_row r;
    ngrid_sim *sim;
    char label[96], what[128] = "";
    int status, separated_at = -1, done = 0;

    memset(&su, 0, sizeof(su));
    su.integrator = integrator;
    su.dt = 0.5;
    su.no_gravity = 1;
    su.coincident = 1;
    stress_label(label, sizeof(label), SC_COINCIDENT, integrator, dims);
    bench_progress_row(&st->s.progress, label, (double)COINCIDENT_STEPS * n);
    if (stress_open_run(st, &cfg, &su, &hu, label, &sim) != NGRID_OK) return;
    /* Sample by sample, to see when they separate. */
    memset(&w, 0, sizeof(w));
    status = take_sample(sim, &x, what, sizeof(what));
    if (status == NGRID_OK) watch_add(&w, &x, 0, &c);
    while (status == NGRID_OK && done < COINCIDENT_STEPS && x.nonfinite == 0) {
        int chunk = COINCIDENT_STEPS - done < st->opt->sample_every ? COINCIDENT_STEPS - done
                                                                    : st->opt->sample_every;
        status = ngrid_sim_step(sim, (uint32_t)chunk);
        if (status == NGRID_OK) status = ngrid_sim_finish(sim);
        if (status != NGRID_OK) snprintf(what, sizeof(what), "ngrid_sim_step");
        done += chunk;
        if (status == NGRID_OK) status = take_sample(sim, &x, what, sizeof(what));
        if (status != NGRID_OK) break;
        watch_add(&w, &x, done, &c);
        if (separated_at < 0 && x.penetration < STABLE_MAX_PENETRATION) separated_at = done;
        bench_progress_tick(&st->s.progress, done, COINCIDENT_STEPS);
    }
    if (status != NGRID_OK) {
        stress_run_failed(st, sim, cfg.method, label, status, what);
        return;
    }
    stress_row_init(&r, stress_scenario_names[SC_COINCIDENT], integrator, dims, n, &cfg);
    row_from_watch(&r, &w);
    r.penetration = w.last.penetration;
    r.time_step = su.dt;
    r.pass = !w.failed && separated_at >= 0 && w.steps_run == COINCIDENT_STEPS;
    if (separated_at >= 0)
        snprintf(r.detail, sizeof(r.detail),
                 "%s%sall %u at one point, gravity off; separated (penetration < %g R) at step "
                 "%d; penetration at the end %.3g R (shown)",
                 w.failed ? w.reason : "", w.failed ? "; " : "", n, STABLE_MAX_PENETRATION,
                 separated_at, w.last.penetration);
    else
        snprintf(r.detail, sizeof(r.detail),
                 "%s%sall %u at one point, gravity off; not separated (penetration < %g R) within "
                 "%d steps: least penetration sampled %.3g R",
                 w.failed ? w.reason : "", w.failed ? "; " : "", n, STABLE_MAX_PENETRATION,
                 COINCIDENT_STEPS, w.last.penetration);
    ngrid_sim_destroy(sim);
    stress_row_done(st, &r);
}

/* The box closes linearly, symmetric about its centre, from the set-up's box
 * (user: the stress_setup) to half its width at the last step. */
static int shrink_box(ngrid_sim *sim, int step, int steps, void *user, char *what, size_t cap) {
    const struct stress_setup *su = user;
    double f = 0.25 * (double)(step + 1) / (double)steps; /* of the width, per side */
    double width = su->box_max - su->box_min;
    int status = set_f(sim, NGRID_PARAM_BOX_MIN, su->box_min + f * width, "box min", what, cap);
    if (status == NGRID_OK)
        status = set_f(sim, NGRID_PARAM_BOX_MAX, su->box_max - f * width, "box max", what, cap);
    return status;
}

static void compression(struct stress *st, int integrator, int dims) {
    const uint32_t n = st->opt->particles;
    bench_config cfg = stress_config(st, integrator, dims, NGRID_SCENE_PAPER, n);
    struct stress_setup su;
    struct criteria c = {0.0, 0, 0};
    struct run_hooks hooks = {shrink_box, NULL, &su};
    struct watch w;
    struct stress_row r;
    char label[96];

    memset(&su, 0, sizeof(su));
    su.integrator = integrator;
    su.dt = 0.5;
    su.fill_final_box = 1;
    stress_label(label, sizeof(label), SC_COMPRESSION, integrator, dims);
    bench_progress_row(&st->s.progress, label, (double)COMPRESSION_STEPS * n);
    if (watched_run(st, &cfg, &su, label, COMPRESSION_STEPS, &c, &hooks, &w) != NGRID_OK) return;
    watched_row(&r, SC_COMPRESSION, integrator, dims, n, &cfg, &w, su.dt, COMPRESSION_STEPS);
    snprintf(r.detail, sizeof(r.detail),
             "%s%spaper scene with R = %.4g (its lattice just fills the final box); box [%g, %g] "
             "closed linearly to [%g, %g]; criteria 0 non-finite, 0 escaped; penetration at the "
             "end %.3g R (not judged)",
             w.failed ? w.reason : "", w.failed ? "; " : "", su.radius_used, su.box_min, su.box_max,
             su.box_min + 0.25 * (su.box_max - su.box_min),
             su.box_max - 0.25 * (su.box_max - su.box_min), w.last.penetration);
    stress_row_done(st, &r);
}

static void injection(struct stress *st, int integrator, int dims) {
    const uint32_t n = st->opt->particles;
    bench_config cfg = stress_config(st, integrator, dims, NGRID_SCENE_RANDOM, n);
    struct stress_setup su;
    struct criteria c = {
        integrator == NGRID_INTEGRATOR_POSITION ? POSITION_FAST_MAX_PENETRATION : 0.0, 0, 0};
    struct watch w;
    struct stress_row r;
    char label[96];

    memset(&su, 0, sizeof(su));
    su.integrator = integrator;
    su.dt = 0.5;
    su.injection = 1;
    stress_label(label, sizeof(label), SC_INJECTION, integrator, dims);
    bench_progress_row(&st->s.progress, label, (double)INJECTION_STEPS * n);
    if (watched_run(st, &cfg, &su, label, INJECTION_STEPS, &c, NULL, &w) != NGRID_OK) return;
    watched_row(&r, SC_INJECTION, integrator, dims, n, &cfg, &w, su.dt, INJECTION_STEPS);
    snprintf(r.detail, sizeof(r.detail),
             "%s%srandom scene at speed %g x 2R/dt = %.4g: even ids toward their nearest wall, "
             "odd ids toward the centre; criteria 0 non-finite, 0 escaped; max penetration "
             "%.3g R at step %d (%s)",
             w.failed ? w.reason : "", w.failed ? "; " : "", INJECTION_SPEED,
             INJECTION_SPEED * 2.0 * su.radius_used / su.dt, w.max_penetration,
             w.max_penetration_step, c.max_penetration > 0 ? "limit < 0.25 R" : "not judged");
    stress_row_done(st, &r);
}

/* The dam's per-sample hook: the contact recall into recall[sample]. */
static int record_recall(ngrid_sim *sim, int sample, void *user, char *what, size_t cap) {
    double *recall = user;
    int status = ngrid_sim_measure(sim, NGRID_METRIC_CONTACT_RECALL, &recall[sample]);
    if (status != NGRID_OK) snprintf(what, cap, "measuring contact_recall");
    return status;
}

/* Opens and runs the dam with the given sort (and passes). Returns the
 * status; on failure the run is reported and the row not produced. */
static int dam_sorted(struct stress *st, int integrator, int dims, int sort, int passes,
                      const char *label, double *recall, struct watch *w, bench_config *cfg_out) {
    bench_config cfg = stress_config(st, integrator, dims, NGRID_SCENE_DAM, st->opt->particles);
    const struct criteria c = {
        integrator == NGRID_INTEGRATOR_POSITION ? POSITION_FAST_MAX_PENETRATION : 0.0, 0, 0};
    const struct run_hooks hooks = {NULL, record_recall, recall};
    struct stress_setup su;
    cfg.method = NGRID_METHOD_NEIGHBORHOOD_GRID;
    cfg.sort = sort;
    cfg.passes = passes;
    memset(&su, 0, sizeof(su));
    su.integrator = integrator;
    su.dt = 0.5;
    *cfg_out = cfg;
    return watched_run(st, &cfg, &su, label, DAM_STEPS, &c, &hooks, w);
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
static void dam(struct stress *st, int integrator, int dims) {
    const uint32_t n = st->opt->particles;
    const int samples = DAM_STEPS / st->opt->sample_every + 2;
    double *full = calloc((size_t)samples, sizeof(double));
    double *inc = calloc((size_t)samples, sizeof(double));
    double *more_inc = calloc((size_t)samples, sizeof(double));
    bench_config cfg, ignored;
    struct watch w, full_w;
    struct stress_row r;
    char label[96], enough[96] = "";
    int worst, used, passes, sound, tracks = 0, tried = 0;

    stress_label(label, sizeof(label), SC_DAM, integrator, dims);
    bench_progress_row(&st->s.progress, label, 2.0 * DAM_STEPS * n); /* + any extra runs */
    if (!full || !inc || !more_inc) {
        bench_run_not_produced(&st->s, NGRID_METHOD_NEIGHBORHOOD_GRID, label,
                               NGRID_ERR_OUT_OF_MEMORY, "allocating the recall series");
        bench_progress_done(&st->s.progress, "not produced", 0);
        goto done;
    }
    if (dam_sorted(st, integrator, dims, NGRID_SORT_FULL, 1, label, full, &full_w, &ignored) !=
            NGRID_OK ||
        dam_sorted(st, integrator, dims, NGRID_SORT_INCREMENTAL, st->opt->passes, label, inc, &w,
                   &cfg) != NGRID_OK)
        goto done;
    used = w.samples < full_w.samples ? w.samples : full_w.samples;
    worst = worst_shortfall(inc, full, used);
    stress_row_init(&r, stress_scenario_names[SC_DAM], integrator, dims, n, &cfg);
    row_from_watch(&r, &w);
    r.time_step = 0.5;
    sound =
        !w.failed && w.steps_run == DAM_STEPS && !full_w.failed && full_w.steps_run == DAM_STEPS;
    r.pass = sound && full[worst] - inc[worst] <= DAM_RECALL_TOLERANCE;
    /* When only the recall falls behind: how many passes would keep up (not
     * judged: the row is about --passes). A failed extra run ends the search
     * and is said; the row stands. */
    for (passes = 2 * st->opt->passes; sound && !r.pass && passes <= DAM_MAX_PASSES; passes *= 2) {
        struct watch more;
        int k;
        if (dam_sorted(st, integrator, dims, NGRID_SORT_INCREMENTAL, passes, label, more_inc, &more,
                       &ignored) != NGRID_OK)
            break;
        tried = passes;
        if (more.failed || more.steps_run != DAM_STEPS) continue;
        k = worst_shortfall(more_inc, full, more.samples < used ? more.samples : used);
        if (full[k] - more_inc[k] <= DAM_RECALL_TOLERANCE) {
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
             full_w.failed ? "the full sort's run failed too; " : "", st->opt->passes,
             DAM_RECALL_TOLERANCE, inc[worst], full[worst], inc[worst] - full[worst],
             worst * st->opt->sample_every < DAM_STEPS ? worst * st->opt->sample_every : DAM_STEPS,
             inc[used - 1], full[used - 1], enough, w.max_penetration,
             integrator == NGRID_INTEGRATOR_POSITION ? "limit < 0.25 R"
                                                     : "not judged: missed contacts");
    stress_row_done(st, &r);
done:
    free(full);
    free(inc);
    free(more_inc);
}

/* ---- Main ------------------------------------------------------------- */

/* The scenarios asked for, one bit each; -1 after a usage error. */
static int parse_scenarios(const char *text) {
    int mask = 0, k;
    const char *p = text;
    if (!text) return (1 << SC_COUNT) - 1;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        for (k = 0; k < SC_COUNT; k++)
            if (strlen(stress_scenario_names[k]) == len &&
                strncmp(stress_scenario_names[k], p, len) == 0)
                break;
        if (k == SC_COUNT) {
            bench_usage_error("unknown scenario '%.*s' in --scenarios: expected long_run, "
                              "dt_sweep, coincident, compression, injection, dam_incremental, "
                              "nan_state or param_bounds",
                              (int)len, p);
            return -1;
        }
        mask |= 1 << k;
        if (!comma) return mask;
        p = comma + 1;
    }
}

int bench_stress_main(const bench_options *opt) {
    static const int integrators[] = {NGRID_INTEGRATOR_EULER, NGRID_INTEGRATOR_SYMPLECTIC_EULER,
                                      NGRID_INTEGRATOR_VERLET, NGRID_INTEGRATOR_POSITION};
    const int integrator_count = (int)(sizeof integrators / sizeof integrators[0]);
    struct stress st;
    int mask = parse_scenarios(opt->scenarios), dims_list[2], dims_count = 0, sc, d, i, code;
    int rows = 0;

    if (mask < 0) return 2;
    memset(&st, 0, sizeof(st));
    st.opt = opt;
    st.method = opt->method_given ? opt->methods[0] : NGRID_METHOD_UNIFORM_GRID;
    if (opt->dims_given) {
        dims_list[dims_count++] = opt->dims;
    } else {
        dims_list[dims_count++] = 2;
        dims_list[dims_count++] = 3;
    }
    for (sc = 0; sc < SC_COUNT; sc++) {
        int per_integrator = sc != SC_NAN_STATE && sc != SC_PARAM_BOUNDS;
        if (mask & (1 << sc))
            rows +=
                dims_count * (per_integrator ? (opt->integrator_given ? 1 : integrator_count) : 1);
    }
    if (bench_session_open(&st.s, opt) != 0) return 1;
    bench_progress_begin(&st.s.progress, opt->quiet, rows, (double)rows * opt->particles);
    bench_csv_header(&st.s.csv, stress_columns);
    for (sc = 0; sc < SC_COUNT; sc++) {
        if (!(mask & (1 << sc))) continue;
        for (d = 0; d < dims_count; d++) {
            const int dims = dims_list[d];
            if (sc == SC_NAN_STATE) {
                stress_nan_state(&st, dims);
                continue;
            }
            if (sc == SC_PARAM_BOUNDS) {
                stress_param_bounds(&st, dims);
                continue;
            }
            for (i = 0; i < integrator_count; i++) {
                const int integ = opt->integrator_given ? opt->integrator : integrators[i];
                if (opt->integrator_given && i > 0) break;
                switch (sc) {
                case SC_LONG_RUN: long_run(&st, integ, dims); break;
                case SC_DT_SWEEP: dt_sweep(&st, integ, dims); break;
                case SC_COINCIDENT: coincident(&st, integ, dims); break;
                case SC_COMPRESSION: compression(&st, integ, dims); break;
                case SC_INJECTION: injection(&st, integ, dims); break;
                default: dam(&st, integ, dims); break;
                }
            }
        }
    }
    if (st.rows_failed > 0)
        bench_progress_note(&st.s.progress, "%d row%s failed", st.rows_failed,
                            st.rows_failed == 1 ? "" : "s");
    code = bench_session_close(&st.s);
    return st.rows_failed > 0 ? 1 : code;
}
