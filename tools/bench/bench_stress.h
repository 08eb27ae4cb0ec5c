/* ngrid-bench stress: what its files share. They are layered, each calling
 * only those below it:
 *   bench_stress.c          the scenario table, --scenarios, the run loop, --help;
 *   bench_stress_physics.c  the physics scenarios;
 *   bench_stress_input.c    the bad input scenarios;
 *   bench_stress_run.c      a scenario's set-up, the watched run, the rows. */
#ifndef NGRID_BENCH_STRESS_H
#define NGRID_BENCH_STRESS_H

#include "bench.h"

#include <stddef.h>
#include <stdint.h>

/* The subcommand's state. */
struct stress {
    bench_session s;
    const bench_options *opt;
    int method; /* for the physics scenarios */
    int rows_failed;
    double euler_dt[4]; /* the sweep's largest stable dt per dims, euler's; 0 unknown */
};

/* What a run must keep to, checked at every sample (besides 0 non-finite
 * and 0 escaped, which every run must keep to). */
struct criteria {
    double max_penetration;  /* > 0: penetration must stay below it (R) */
    double energy_rise;      /* > 0: energy must stay below E0 + energy_rise |E0| */
    int stop_on_fail;        /* stop at the first violation (a sweep trial) */
    double recall_tolerance; /* dam_incremental: how far its recall may fall behind */
};

/* One run's set-up, done by the prepare hook stress_open_run installs. */
struct stress_setup {
    int integrator;
    double dt;
    int no_gravity;
    /* gravity y the 3D default's in radii per step (-0.0003 at R = 1/64):
     * the dam then falls alike in 2D, where the 2D default gravity, 3,000
     * times weaker, barely moves it in 1,000 steps */
    int gravity_as_3d;
    int fill_final_box;      /* compression: R so the lattice just fills the half-width box */
    int coincident;          /* every particle at the box centre */
    double injection;        /* > 0: random positions, this fast (times 2R/dt) */
    int sample_every;        /* > 0: steps between samples, instead of --sample-every */
    double radius_used;      /* out: the particle radius */
    double box_min, box_max; /* out: the box */
};

struct stress_run;

/* One scenario: a row of the table in bench_stress.c, the one place that
 * names it. */
struct stress_scenario {
    const char *name;
    int scene;          /* NGRID_SCENE_* */
    int method;         /* NGRID_METHOD_*; 0: the physics scenarios' (--method, default ug) */
    int steps;          /* per run; STRESS_STEPS_LONG, _SWEEP: --long-steps, --sweep-steps */
    int runs;           /* runs per row, for the progress estimate */
    uint32_t limit;     /* > 0: at most this many particles */
    int per_integrator; /* a row per integrator (else one, on euler, integrator "-") */
    struct criteria criteria;
    /* > 0: NGRID_INTEGRATOR_POSITION's penetration limit, where it never
     * lets particles pass through and the explicit ones are not judged. */
    double position_max_penetration;
    /* > 0: the explicit integrators' penetration limit is the same scene's
     * converged run's (dt / CONVERGED_DT_DIVISOR, same physics) plus this
     * margin (R), instead of criteria.max_penetration. */
    double converged_margin;
    struct stress_setup setup; /* the flags; integrator and dt are the run's */
    void (*run)(struct stress *st, const struct stress_run *run);
    const char *help; /* --help's lines, continuation lines indented 20 */
};

#define STRESS_STEPS_LONG (-1)
#define STRESS_STEPS_SWEEP (-2)

/* A scenario's row begun (stress_begin): what it runs on, its set-up and
 * label, its progress row started. */
struct stress_run {
    const struct stress_scenario *sc;
    int integrator; /* 0: "-" (the run uses euler) */
    int dims;
    uint32_t particles;
    int steps;
    struct criteria criteria; /* the scenario's, for this integrator */
    bench_config cfg;         /* on the physics scenarios' method */
    struct stress_setup su;
    char label[96]; /* "long_run euler 3D" */
};

/* One CSV row. */
struct stress_row {
    const char *scenario;
    int integrator; /* 0: "-" */
    int dims;
    uint32_t particles;
    int steps;
    double time_step; /* <= 0: empty */
    int pass;
    int has_metrics;
    double nonfinite, escaped, penetration;
    int has_drift;
    double drift;
    char detail[768];
    int method, radius, sort, passes; /* method 0: "-" */
};

/* The metrics sampled. */
struct sample {
    double nonfinite, escaped, penetration, energy;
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

/* What a run does besides stepping and sampling (any member may be NULL). */
struct run_hooks {
    /* Before each step (the run then steps one at a time). */
    int (*per_step)(ngrid_sim *sim, int step, int steps, void *user, char *what, size_t cap);
    /* After each sample x, with its index (0 at step 0) and step. */
    int (*per_sample)(ngrid_sim *sim, int sample, int step, const struct sample *x, void *user,
                      char *what, size_t cap);
    void *user;
};

/* Begins a row of scenario sc: its particles, steps, config, set-up (time
 * step 0.5, the library's default) and label; starts its progress row. */
void stress_begin(struct stress *st, const struct stress_scenario *sc, int integrator, int dims,
                  struct stress_run *run);

/* Opens the run's sim with the set-up su (by default run's); on failure
 * reports the row as not produced, ends its progress item and returns the
 * status (the sim destroyed). */
int stress_open_run(struct stress *st, const struct stress_run *run, bench_config *cfg,
                    struct stress_setup *su, ngrid_sim **sim);

/* A run that failed after its sim was opened: reported as not produced, its
 * progress item ended, the sim destroyed. */
void stress_run_failed(struct stress *st, ngrid_sim *sim, const struct stress_run *run, int status,
                       const char *what);

/* Opens the sim with cfg and su, watches it for `steps` steps under c (and
 * hooks, may be NULL) and destroys it. On failure the run is reported as not
 * produced and its status returned. */
int stress_watched_run(struct stress *st, const struct stress_run *run, bench_config *cfg,
                       struct stress_setup *su, int steps, const struct criteria *c,
                       const struct run_hooks *hooks, struct watch *w);

/* Sets a float parameter; on failure what names it. */
int stress_set_f(ngrid_sim *sim, int param, double value, const char *name, char *what, size_t cap);

/* (e1 - e0) / |e0|; 0 when equal. */
double stress_relative_change(double e0, double e1);

/* A row with run's identity and the lattice settings of cfg (NULL: none). */
void stress_row_init(struct stress_row *r, const struct stress_run *run, const bench_config *cfg);

/* The row's metrics and steps from the samples w. */
void stress_row_from_watch(struct stress_row *r, const struct watch *w);

/* The usual scenario: one watched run of run's steps on its config under its
 * criteria, with the set-up su (run's, copied by the caller; the run fills
 * in the radius and box) and hooks, and its row, which passes when no criterion failed and every
 * step ran. On
 * failure the run is reported and its status returned. */
int stress_watched_scenario(struct stress *st, const struct stress_run *run,
                            struct stress_setup *su, const struct run_hooks *hooks, struct watch *w,
                            struct stress_row *r);

/* Writes the row, counts it (and its failure) and ends its progress item. */
void stress_row_done(struct stress *st, const struct stress_row *r);

/* The scenarios' runs (the table's run members). */
void stress_long_run(struct stress *st, const struct stress_run *run);
void stress_dt_sweep(struct stress *st, const struct stress_run *run);
void stress_coincident(struct stress *st, const struct stress_run *run);
void stress_compression(struct stress *st, const struct stress_run *run);
void stress_injection(struct stress *st, const struct stress_run *run);
void stress_dam(struct stress *st, const struct stress_run *run);
void stress_nan_state(struct stress *st, const struct stress_run *run);
void stress_param_bounds(struct stress *st, const struct stress_run *run);

#endif /* NGRID_BENCH_STRESS_H */
