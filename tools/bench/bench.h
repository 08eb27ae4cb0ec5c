/* ngrid-bench: the subcommands, and the row format sweep and pareto share. */
#ifndef NGRID_BENCH_H
#define NGRID_BENCH_H

#include "bench_options.h"
#include "bench_run.h"

/* The format_version column: bumped when a column's meaning changes. */
#define BENCH_FORMAT_VERSION 1

/* Significant digits of the CSV numbers, and of the errors (recall, force
 * error, drift), where one missed contact in a million must still show. */
#define BENCH_DIGITS 6
#define BENCH_ERROR_DIGITS 8

/* Each returns the process exit code. */
int bench_devices_main(const bench_options *opt);
int bench_sweep_main(const bench_options *opt);
int bench_pareto_main(const bench_options *opt);
int bench_skip_main(const bench_options *opt);
int bench_stress_main(const bench_options *opt);
int bench_roofline_main(const bench_options *opt);

/* sweep's columns (BENCH.md), and one row's fields in that order; the caller
 * appends any further fields and ends the row. */
extern const char bench_sweep_columns[];
void bench_sweep_fields(bench_session *s, const bench_config *cfg, const bench_result *res);

/* A metric's field: its value, or empty when unavailable. */
void bench_metric_field(bench_csv *w, const bench_metric *m, int digits);

#endif /* NGRID_BENCH_H */
