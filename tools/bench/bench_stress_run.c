/* ngrid-bench stress: what every scenario's run shares: the physics per
 * integrator, the set-up hook, the sampling against the criteria, and the
 * rows. It calls nothing of the scenarios above it. */
#include "bench_stress.h"

#include "scene_box.h"
#include "tool_names.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* What the prepare hook is given. */
struct stress_hook {
    struct stress_setup *su;
    uint32_t particles;
    int dims;
    uint64_t seed; /* the scene's */
};

int stress_set_f(ngrid_sim *sim, int param, double value, const char *name, char *what,
                 size_t cap) {
    int status = ngrid_sim_set_param_f(sim, param, value);
    if (status != NGRID_OK) snprintf(what, cap, "setting %s=%g", name, value);
    return status;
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
                             su->injection * 2.0 * su->radius_used / su->dt);
    }
    if (status == NGRID_OK) {
        status = ngrid_sim_write_state(sim, pos, vel, n);
        if (status != NGRID_OK) snprintf(what, cap, "writing the state");
    }
    free(pos);
    free(vel);
    return status;
}

/* The library's 3D defaults of GRAVITY_Y and PARTICLE_RADIUS (ngrid.h). */
#define GRAVITY_3D_DEFAULT (-0.0003)
#define RADIUS_3D_DEFAULT (1.0 / 64.0)

static int prepare(ngrid_sim *sim, void *user, char *what, size_t cap) {
    struct stress_hook *hu = user;
    struct stress_setup *su = hu->su;
    int status = apply_physics(sim, su->integrator, su->dt, what, cap);
    if (status == NGRID_OK && su->no_gravity) {
        status = stress_set_f(sim, NGRID_PARAM_GRAVITY_X, 0.0, "gravity x", what, cap);
        if (status == NGRID_OK)
            status = stress_set_f(sim, NGRID_PARAM_GRAVITY_Y, 0.0, "gravity y", what, cap);
        if (status == NGRID_OK)
            status = stress_set_f(sim, NGRID_PARAM_GRAVITY_Z, 0.0, "gravity z", what, cap);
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
        double r = width / (2.0 * scene_box_side(hu->particles, hu->dims));
        status = stress_set_f(sim, NGRID_PARAM_PARTICLE_RADIUS, r, "particle radius", what, cap);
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
    if (status == NGRID_OK && su->gravity_as_3d)
        status = stress_set_f(sim, NGRID_PARAM_GRAVITY_Y,
                              GRAVITY_3D_DEFAULT * su->radius_used / RADIUS_3D_DEFAULT, "gravity y",
                              what, cap);
    if (status == NGRID_OK && (su->coincident || su->injection > 0))
        status = write_special_state(sim, su, hu->particles, hu->dims, what, cap);
    return status;
}

/* ---- Watching a run --------------------------------------------------- */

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

static double energy_limit(const struct watch *w, const struct criteria *c) {
    return w->first.energy + c->energy_rise * fabs(w->first.energy);
}

static void watch_add(struct watch *w, const struct sample *x, int step, const struct criteria *c) {
    if (w->samples++ == 0) {
        w->first = *x;
        w->max_energy = x->energy;
        w->max_nonfinite = w->max_escaped = 0;
        w->max_penetration = 0;
    }
    w->last = *x;
    w->steps_run = step;
    if (x->nonfinite > w->max_nonfinite) w->max_nonfinite = x->nonfinite;
    if (x->escaped > w->max_escaped) w->max_escaped = x->escaped;
    /* The start's overlap (a random scene's, all particles at one point) is
     * the scene's, not the integrator's: penetration counts from step 1. */
    if (step > 0 && !(x->penetration <= w->max_penetration)) {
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
    } else if (step > 0 && c->max_penetration > 0 && !(x->penetration < c->max_penetration)) {
        snprintf(w->reason, sizeof(w->reason), "penetration %.3g R at step %d (limit %g R)",
                 x->penetration, step, c->max_penetration);
        w->failed = 1;
    } else if (c->energy_rise > 0 && !(x->energy <= energy_limit(w, c))) {
        snprintf(w->reason, sizeof(w->reason),
                 "energy %.6g at step %d above start %.6g + %g%% of |start|", x->energy, step,
                 w->first.energy, 100.0 * c->energy_rise);
        w->failed = 1;
    }
}

double stress_relative_change(double e0, double e1) {
    if (e0 == e1) return 0.0;
    return (e1 - e0) / fabs(e0);
}

/* ---- The watched run -------------------------------------------------- */

/* take_sample, watch_add and the per-sample hook. */
static int watch_sample(ngrid_sim *sim, int step, const struct criteria *c,
                        const struct run_hooks *hooks, struct sample *x, struct watch *w,
                        char *what, size_t cap) {
    int status = take_sample(sim, x, what, cap);
    if (status != NGRID_OK) return status;
    watch_add(w, x, step, c);
    if (hooks && hooks->per_sample)
        status = hooks->per_sample(sim, w->samples - 1, step, x, hooks->user, what, cap);
    return status;
}

/* Steps sim `steps` times, sampling at 0, every --sample-every steps and at
 * the end; stops early when the criteria say so or a sample is non-finite. */
static int run_watched(struct stress *st, ngrid_sim *sim, int steps, int every,
                       const struct criteria *c, const struct run_hooks *hooks, struct watch *w,
                       char *what, size_t cap) {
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

/* ---- A scenario's row -------------------------------------------------- */

void stress_begin(struct stress *st, const struct stress_scenario *sc, int integrator, int dims,
                  struct stress_run *run) {
    const bench_options *opt = st->opt;
    const int used = integrator ? integrator : NGRID_INTEGRATOR_EULER;
    memset(run, 0, sizeof(*run));
    run->sc = sc;
    run->integrator = integrator;
    run->dims = dims;
    run->particles = sc->limit && opt->particles > sc->limit ? sc->limit : opt->particles;
    run->criteria = sc->criteria;
    if (used == NGRID_INTEGRATOR_POSITION && sc->position_max_penetration > 0)
        run->criteria.max_penetration = sc->position_max_penetration;
    run->steps = sc->steps == STRESS_STEPS_LONG    ? opt->long_steps
                 : sc->steps == STRESS_STEPS_SWEEP ? opt->sweep_steps
                                                   : sc->steps;
    run->cfg = bench_config_from_options(opt, sc->method ? sc->method : st->method, run->particles);
    run->cfg.integrator = used;
    run->cfg.dims = dims;
    run->cfg.scene = sc->scene;
    run->cfg.steps = 0;
    run->cfg.warmup = 0;
    run->su = sc->setup;
    run->su.integrator = used;
    run->su.dt = 0.5;
    snprintf(run->label, sizeof(run->label), "%s %s %dD", sc->name,
             integrator ? tool_integrator_name(integrator) : "-", dims);
    bench_progress_row(&st->s.progress, run->label, (double)sc->runs * run->steps * run->particles);
}

/* The prepare hook runs within the open only, so cfg keeps no pointer to
 * the hook's data after it. */
int stress_open_run(struct stress *st, const struct stress_run *run, bench_config *cfg,
                    struct stress_setup *su, ngrid_sim **sim) {
    struct stress_hook hu;
    char what[128];
    int status;
    hu.su = su;
    hu.particles = cfg->particles;
    hu.dims = cfg->dims;
    hu.seed = cfg->seed;
    cfg->prepare = prepare;
    cfg->hook_user = &hu;
    status = bench_sim_open(&st->s, cfg, sim, what, sizeof(what));
    cfg->prepare = NULL;
    cfg->hook_user = NULL;
    if (status != NGRID_OK) {
        bench_run_not_produced(&st->s, cfg->method, run->label, status, what);
        bench_progress_done(&st->s.progress, "not produced", 0);
        ngrid_sim_destroy(*sim);
        *sim = NULL;
    }
    return status;
}

void stress_run_failed(struct stress *st, ngrid_sim *sim, const struct stress_run *run, int status,
                       const char *what) {
    bench_run_not_produced(&st->s, run->cfg.method, run->label, status, what);
    bench_progress_done(&st->s.progress, "not produced", 0);
    ngrid_sim_destroy(sim);
}

int stress_watched_run(struct stress *st, const struct stress_run *run, bench_config *cfg,
                       struct stress_setup *su, int steps, const struct criteria *c,
                       const struct run_hooks *hooks, struct watch *w) {
    ngrid_sim *sim;
    char what[128] = "";
    int status = stress_open_run(st, run, cfg, su, &sim);
    if (status != NGRID_OK) return status;
    status =
        run_watched(st, sim, steps, su->sample_every > 0 ? su->sample_every : st->opt->sample_every,
                    c, hooks, w, what, sizeof(what));
    if (status != NGRID_OK) {
        stress_run_failed(st, sim, run, status, what);
        return status;
    }
    ngrid_sim_destroy(sim);
    return NGRID_OK;
}

/* ---- Rows ------------------------------------------------------------- */

static void write_row(struct stress *st, const struct stress_row *r) {
    bench_csv *w = &st->s.csv;
    int lattice = r->method && bench_method_has_lattice(r->method);
    bench_csv_token(w, r->scenario);
    bench_csv_token(w, r->integrator ? tool_integrator_name(r->integrator) : "-");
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
    bench_csv_token(w, r->method ? tool_method_name(r->method) : "-");
    if (lattice)
        bench_csv_int(w, r->radius);
    else
        bench_csv_token(w, "-");
    bench_csv_token(w, lattice ? tool_sort_name(r->sort) : "-");
    if (lattice && r->sort == NGRID_SORT_INCREMENTAL)
        bench_csv_int(w, r->passes);
    else
        bench_csv_token(w, "-");
    bench_csv_end_row(w);
    st->s.rows_written++;
    if (!r->pass) st->rows_failed++;
}

void stress_row_init(struct stress_row *r, const struct stress_run *run, const bench_config *cfg) {
    memset(r, 0, sizeof(*r));
    r->scenario = run->sc->name;
    r->integrator = run->integrator;
    r->dims = run->dims;
    r->particles = run->particles;
    if (cfg) {
        r->method = cfg->method;
        r->radius = cfg->radius;
        r->sort = cfg->sort;
        r->passes = cfg->passes;
    }
}

void stress_row_from_watch(struct stress_row *r, const struct watch *w) {
    r->has_metrics = 1;
    r->nonfinite = w->max_nonfinite;
    r->escaped = w->max_escaped;
    r->penetration = w->max_penetration;
    r->steps = w->steps_run;
    /* Relative to |E0|: undefined when the run starts at zero energy. */
    r->has_drift = isfinite(w->last.energy) && isfinite(w->first.energy) && w->first.energy != 0;
    r->drift = stress_relative_change(w->first.energy, w->last.energy);
}

/* The row of a watched run of run's steps at its time step. */
static void watched_row(struct stress_row *r, const struct stress_run *run, const struct watch *w) {
    stress_row_init(r, run, &run->cfg);
    stress_row_from_watch(r, w);
    r->time_step = run->su.dt;
    r->pass = !w->failed && w->steps_run == run->steps;
}

int stress_watched_scenario(struct stress *st, const struct stress_run *run,
                            struct stress_setup *su, const struct run_hooks *hooks, struct watch *w,
                            struct stress_row *r) {
    bench_config cfg = run->cfg;
    int status = stress_watched_run(st, run, &cfg, su, run->steps, &run->criteria, hooks, w);
    if (status == NGRID_OK) watched_row(r, run, w);
    return status;
}

void stress_row_done(struct stress *st, const struct stress_row *r) {
    char summary[96];
    write_row(st, r);
    snprintf(summary, sizeof(summary), "%s", r->pass ? "pass" : "FAIL");
    bench_progress_done(&st->s.progress, summary, 1);
}
