/* ngrid-bench: the exact comparison sampled over a run, and the status rules
 * of a measured value. */
#ifndef NGRID_BENCH_SAMPLE_H
#define NGRID_BENCH_SAMPLE_H

#include "bench_session.h"

#include <stddef.h>

/* One measured value; status is NGRID_OK when value holds, else the reason it
 * is unavailable (its CSV field is left empty). */
typedef struct bench_metric {
    int status;
    double value;
} bench_metric;

/* The neighborhood grid's window: radius per lattice axis when status is
 * NGRID_OK. */
typedef struct bench_window {
    int status;
    uint32_t radius[3];
} bench_window;

/* A metric's status as a row sees it: UNSUPPORTED is not an error (the field
 * stays empty, said once per column and reason); any other failure is, and
 * names itself in what[cap]. Returns NGRID_OK or that failure. */
int bench_metric_status(bench_session *s, int status, const char *column, char *what, size_t cap);

/* For a value this library build may not have yet (a metric or parameter it
 * does not know: INVALID_ARG, or UNSUPPORTED): the field stays empty, said
 * once per column. Any other failure is returned as bench_metric_status does. */
int bench_optional_status(bench_session *s, int status, const char *column, char *what, size_t cap);

/* One sample of the exact comparison on the sim's current state. recall and
 * force_error have status INVALID_ARG where they are undefined (no contacts,
 * no exact force); such a sample leaves them out of the run's summary. */
typedef struct bench_sample {
    bench_metric recall, penetration, force_error;
} bench_sample;

/* The run-long summary of the samples taken. */
typedef struct bench_sampler {
    bench_session *s;
    int skip_force;     /* 1: do not measure the force error (track rows have none) */
    int unsupported[3]; /* a metric this build lacks: not asked again */
    double recall_min, recall_sum;
    int recall_n;
    double force_sum;
    int force_n;
    double penetration_max;
    int penetration_n;
    int taken;
    double ms_sum; /* wall time of the samples taken (each drained) */
} bench_sampler;

void bench_sampler_init(bench_sampler *sp, bench_session *s, int skip_force);

/* Measures one sample (the exact searches run untimed, between steps) and adds
 * it to the summary. Returns an NGRID status; a failure names itself in what. */
int bench_sampler_take(bench_sampler *sp, ngrid_sim *sim, bench_sample *out, char *what,
                       size_t cap);

/* The summary's values; a metric no sample defined has status STATE. */
void bench_sampler_summary(const bench_sampler *sp, bench_metric *recall_min,
                           bench_metric *recall_mean, bench_metric *penetration_max,
                           bench_metric *force_error_mean);

/* 1 when step (of a run of total steps, counted from the scene's load) is
 * sampled: step 0, every `every` steps, and the last. */
int bench_sample_due(int step, int total, int every);

#endif /* NGRID_BENCH_SAMPLE_H */
