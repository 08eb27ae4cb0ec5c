/* ngrid-bench stress: what its scenario files share (bench_stress.c: the
 * physics scenarios, the sampling and the rows; bench_stress_input.c: the bad
 * input scenarios). */
#ifndef NGRID_BENCH_STRESS_H
#define NGRID_BENCH_STRESS_H

#include "bench.h"

#include <stddef.h>
#include <stdint.h>

/* Scenarios, in run order. */
enum stress_scenario {
    SC_LONG_RUN,
    SC_DT_SWEEP,
    SC_COINCIDENT,
    SC_COMPRESSION,
    SC_INJECTION,
    SC_DAM,
    SC_NAN_STATE,
    SC_PARAM_BOUNDS,
    SC_COUNT
};

extern const char *const stress_scenario_names[SC_COUNT];

/* The subcommand's state. */
struct stress {
    bench_session s;
    const bench_options *opt;
    int method; /* for the physics scenarios */
    int rows_failed;
    double euler_dt[4]; /* the sweep's largest stable dt per dims, euler's; 0 unknown */
};

/* One run's set-up, done by the prepare hook stress_open_run installs. */
struct stress_setup {
    int integrator;
    double dt;
    int no_gravity;
    int fill_final_box;      /* compression: R so the lattice just fills the half-width box */
    int coincident;          /* every particle at the box centre */
    int injection;           /* random positions, fast velocities */
    double radius_used;      /* out: the particle radius */
    double box_min, box_max; /* out: the box */
};

/* What the prepare hook is given. */
struct stress_hook {
    struct stress_setup *su;
    uint32_t particles;
    int dims;
    uint64_t seed; /* the scene's */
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

/* A row with its identity and the lattice settings of cfg (NULL: none). */
void stress_row_init(struct stress_row *r, const char *scenario, int integrator, int dims,
                     uint32_t particles, const bench_config *cfg);

/* Writes the row, counts it (and its failure) and ends its progress item. */
void stress_row_done(struct stress *st, const struct stress_row *r);

/* The config of one scenario's run on the physics scenarios' method. */
bench_config stress_config(const struct stress *st, int integrator, int dims, int scene,
                           uint32_t particles);

/* Opens the run's sim with the set-up su (the prepare hook, through hu); on
 * failure reports the row as not produced, ends its progress item, destroys
 * the sim and returns the status. */
int stress_open_run(struct stress *st, bench_config *cfg, struct stress_setup *su,
                    struct stress_hook *hu, const char *label, ngrid_sim **sim);

/* A run that failed after its sim was opened: reported as not produced, its
 * progress item ended, the sim destroyed. */
void stress_run_failed(struct stress *st, ngrid_sim *sim, int method, const char *label, int status,
                       const char *what);

/* The progress label of a row ("long_run euler 3D"); integrator 0 is "-". */
void stress_label(char *buf, size_t cap, int scenario, int integrator, int dims);

/* The bad input scenarios (bench_stress_input.c), one row each. */
void stress_nan_state(struct stress *st, int dims);
void stress_param_bounds(struct stress *st, int dims);

#endif /* NGRID_BENCH_STRESS_H */
