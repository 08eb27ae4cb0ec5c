/* ngrid-bench: running one configuration (one row). */
#ifndef NGRID_BENCH_RUN_H
#define NGRID_BENCH_RUN_H

#include "bench_sample.h"
#include "bench_session.h"

#include <stddef.h>
#include <stdint.h>

/* A row's own set-up, after the scene is loaded and before the warm-up (more
 * parameters, a state to write), or its own look at the final state after the
 * metrics. Returns an NGRID status; on failure writes what failed into
 * what[cap] (or leaves it empty for a generic "preparing the row"). */
typedef int (*bench_hook)(ngrid_sim *sim, void *user, char *what, size_t cap);

typedef struct bench_config {
    int method;     /* NGRID_METHOD_* */
    int radius;     /* the neighborhood grid's, with set_radius; ignored by the other methods */
    int set_radius; /* 0: the library's default radius (which it may adapt) */
    int sort;
    int passes;           /* used with NGRID_SORT_INCREMENTAL */
    int lattice;          /* NGRID_LATTICE_*; 0: the library's default */
    double recall_target; /* >= 0: NGRID_PARAM_RECALL_TARGET; < 0: the library's default */
    int target_implied;   /* recall_target is the 0 a fixed --radius implies, not asked */
    int integrator;
    int max_substeps; /* NGRID_PARAM_MAX_SUBSTEPS; 0: the library's default */
    int dims;
    int scene;
    uint32_t particles;
    int box;          /* SCENE_BOX_* */
    double box_half;  /* > 0: this box half-width instead of the rule's */
    int steps;        /* timed steps, after the warm-up */
    int warmup;       /* untimed steps after the scene's load */
    int tail;         /* untimed steps after the timed ones, still sampled */
    int sample_every; /* steps between samples of the exact comparison (whole run) */
    uint64_t seed;
    int energy;         /* also measure energy_drift and max_penetration */
    bench_hook prepare; /* optional, see bench_hook */
    bench_hook inspect; /* optional: called on the final state, before the sim is destroyed */
    void *hook_user;
} bench_config;

/* Indexes of bench_result.ms_phase. */
#define BENCH_PHASE_ORGANIZE 0
#define BENCH_PHASE_GATHER 1
#define BENCH_PHASE_INTEGRATE 2
#define BENCH_PHASE_COUNT 3

typedef struct bench_result {
    double ms_step_median, ms_step_min;       /* wall time, queue drained */
    bench_metric ms_phase[BENCH_PHASE_COUNT]; /* device time medians */
    /* At the end of the timed steps. */
    bench_metric contact_recall, force_rel_error, contacts_per_particle;
    bench_metric energy_drift, max_penetration; /* with config.energy */
    /* Over the whole run's samples (step 0, every sample_every, the last). */
    bench_metric recall_min, recall_mean, penetration_max, force_error_mean;
    int samples; /* the samples with a defined recall (what recall_min/mean are over) */
    /* The lattice's settings: the radius before the first step and after the
     * last (the library may adapt it), the steps it ran the exact fallback,
     * the recall target and lattice shape in use (read back). */
    int64_t radius_start;
    bench_metric radius_chosen, fallback_steps, recall_target, lattice;
    bench_window window_chosen;    /* the window's radius per axis after the last step */
    double box_half;               /* the box is [-box_half, box_half] per axis */
    bench_metric scene_fill;       /* the scene's bounding box / the box, by volume, at the start */
    bench_metric ke_start, ke_end; /* kinetic energy at the timed window's ends */
    double ms_sample;              /* mean wall time of one sample (never in the timed steps) */
} bench_result;

#define BENCH_RUN_OK 0
#define BENCH_RUN_SKIPPED 1 /* the library does not support what the row asks */
#define BENCH_RUN_FAILED 2

/* A config from the options, for one method and particle count. */
bench_config bench_config_from_options(const bench_options *opt, int method, uint32_t particles);

/* 1 if the method organises a lattice (has radius, sort, passes). */
int bench_method_has_lattice(int method);

/* Short label naming the row ("ng 65536", "ng r=3 incremental/2 65536"). */
void bench_config_label(const bench_config *cfg, int detailed, char *buf, size_t cap);

/* The row's expected cost in arbitrary units, to estimate the time left. */
double bench_config_work(const bench_config *cfg);

/* Creates the sim of cfg, sets its method, lattice and integrator parameters
 * and its box, loads the scene and runs cfg->prepare: what bench_run does before its
 * warm-up, for a subcommand that steps the sim its own way. *out is the sim
 * (destroy it) or NULL; on failure what[cap] names the call that failed. */
int bench_sim_open(bench_session *s, const bench_config *cfg, ngrid_sim **out, char *what,
                   size_t cap);

/* The lattice's radius in use (NG_RADIUS, which the library may adapt) and
 * the steps it ran the exact fallback, on sim now; a method without a lattice
 * gets status STATE in both, a value this library build lacks UNSUPPORTED or
 * INVALID_ARG (said once). Returns an NGRID status, naming a failure in what. */
int bench_lattice_now(bench_session *s, ngrid_sim *sim, int method, bench_metric *radius,
                      bench_metric *fallback, char *what, size_t cap);

/* The window sim has now (ngrid_sim_window_radius); status STATE without a
 * lattice. */
void bench_window_now(ngrid_sim *sim, int method, bench_window *out);

/* The recall target and lattice shape sim has now (read back: the library's
 * defaults where the row set none); status STATE without a lattice, and as
 * bench_lattice_now for a value this build lacks. */
int bench_settings_now(bench_session *s, ngrid_sim *sim, int method, bench_metric *target,
                       bench_metric *lattice, char *what, size_t cap);

/* Reports a row that could not be produced because `what` returned status
 * (not NGRID_OK): UNSUPPORTED is a skip, said once per method and reason;
 * anything else a failure. Records the row as not produced. Call it before
 * destroying the sim (that may reset the message). Returns BENCH_RUN_SKIPPED
 * or BENCH_RUN_FAILED. */
int bench_run_not_produced(bench_session *s, int method, const char *label, int status,
                           const char *what);

/* Runs one row: create the sim, set its parameters, load the scene, warm-up
 * steps untimed, then timed steps one at a time each drained with
 * ngrid_sim_finish, then tail steps untimed, sampling the exact comparison at
 * step 0, every sample_every steps of the whole run, at the end of the timed
 * steps and at the run's end (between steps, outside the timed window), then
 * cfg->inspect if set. Shows
 * progress under `label`; on SKIPPED or FAILED says why on stderr and records
 * the row as not produced. */
int bench_run(bench_session *s, const bench_config *cfg, const char *label, bench_result *out);

#endif /* NGRID_BENCH_RUN_H */
