/* ngrid-bench: running one configuration (one row). */
#ifndef NGRID_BENCH_RUN_H
#define NGRID_BENCH_RUN_H

#include "bench_session.h"

#include <stdint.h>

/* One measured value; status is NGRID_OK when value holds, else the reason it
 * is unavailable (its CSV field is left empty). */
typedef struct bench_metric {
    int status;
    double value;
} bench_metric;

typedef struct bench_config {
    int method; /* NGRID_METHOD_* */
    int radius; /* the neighborhood grid's; ignored by the other methods */
    int sort;
    int passes; /* used with NGRID_SORT_INCREMENTAL */
    int integrator;
    int dims;
    int scene;
    uint32_t particles;
    int steps;
    int warmup;
    uint64_t seed;
    int energy; /* also measure energy_drift and max_penetration */
} bench_config;

/* Indexes of bench_result.ms_phase. */
#define BENCH_PHASE_ORGANIZE 0
#define BENCH_PHASE_GATHER 1
#define BENCH_PHASE_INTEGRATE 2
#define BENCH_PHASE_COUNT 3

typedef struct bench_result {
    double ms_step_median, ms_step_min;       /* wall time, queue drained */
    bench_metric ms_phase[BENCH_PHASE_COUNT]; /* device time medians */
    bench_metric contact_recall, force_rel_error, contacts_per_particle;
    bench_metric energy_drift, max_penetration; /* with config.energy */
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

/* Runs one row: create the sim, set its parameters, load the scene, warm-up
 * steps untimed, then timed steps one at a time each drained with
 * ngrid_sim_finish, then the accuracy metrics on the final state. Shows
 * progress under `label`; on SKIPPED or FAILED says why on stderr and records
 * the row as not produced. */
int bench_run(bench_session *s, const bench_config *cfg, const char *label, bench_result *out);

#endif /* NGRID_BENCH_RUN_H */
