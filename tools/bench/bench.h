/* ngrid-bench: the subcommands, and the row format sweep and pareto share. */
#ifndef NGRID_BENCH_H
#define NGRID_BENCH_H

#include "bench_options.h"
#include "bench_run.h"

/* The format_version column: bumped when a column's meaning changes. */
#define BENCH_FORMAT_VERSION 2

/* Significant digits of the CSV numbers, and of the errors (recall, force
 * error, drift), where one missed contact in a million must still show. */
#define BENCH_DIGITS 6
#define BENCH_ERROR_DIGITS 8

/* The subcommands' entries, one file each (bench_<name>.c), listed by the
 * table in bench_commands.c: the run (returns the process exit code), its
 * section of --help, and the defaults that differ from the common ones. */
int bench_devices_main(const bench_options *opt);
int bench_sweep_main(const bench_options *opt);
void bench_sweep_help(void);
int bench_pareto_main(const bench_options *opt);
void bench_pareto_help(void);
int bench_skip_main(const bench_options *opt);
void bench_skip_help(void);
int bench_stress_main(const bench_options *opt);
void bench_stress_help(void);
void bench_stress_defaults(bench_options *opt);
int bench_roofline_main(const bench_options *opt);
void bench_roofline_help(void);
void bench_roofline_defaults(bench_options *opt);
int bench_track_main(const bench_options *opt);
void bench_track_help(void);
void bench_track_defaults(bench_options *opt);

/* sweep's columns (fixed, append-only), and one row's fields in that order; the caller
 * appends any further fields and ends the row. */
extern const char bench_sweep_columns[];
/* The columns every long-format row starts with: format_version through
 * integrator (sweep, pareto and track rows name their run alike). */
void bench_identity_fields(bench_session *s, const bench_config *cfg, int64_t radius_start);
void bench_sweep_fields(bench_session *s, const bench_config *cfg, const bench_result *res);

/* The run-long columns every long-format row ends with (format_version 2),
 * after the subcommand's own, and their fields. */
extern const char bench_run_long_columns[];
void bench_run_long_fields(bench_session *s, const bench_config *cfg, const bench_result *res);

/* A lattice-only field: '-' for a method without a lattice, else the
 * metric's field (empty when unavailable). */
void bench_lattice_field(bench_csv *w, int method, const bench_metric *m, int digits);

/* The lattice shape's field: its name, '-' without a lattice, empty when
 * unavailable. */
void bench_lattice_shape_field(bench_csv *w, int method, const bench_metric *lattice);

/* The window's field: its radius per axis as XxYxZ, '-' without a lattice. */
void bench_window_field(bench_csv *w, int method, const bench_window *window);

/* A metric's field: its value, or empty when unavailable. */
void bench_metric_field(bench_csv *w, const bench_metric *m, int digits);

#endif /* NGRID_BENCH_H */
