/* ngrid-bench: command line options (the contract: ngrid-bench --help). */
#ifndef NGRID_BENCH_OPTIONS_H
#define NGRID_BENCH_OPTIONS_H

#include <stdint.h>

/* Subcommands. */
#define BENCH_CMD_DEVICES 0
#define BENCH_CMD_SWEEP 1
#define BENCH_CMD_PARETO 2
#define BENCH_CMD_SKIP 3
#define BENCH_CMD_STRESS 4
#define BENCH_CMD_ROOFLINE 5
#define BENCH_CMD_TRACK 6
#define BENCH_CMD_COUNT 7

/* What bench_options_parse found: run, or answer --help / --version, or stop
 * on a usage error (already reported on stderr). */
#define BENCH_PARSE_RUN 0
#define BENCH_PARSE_HELP 1
#define BENCH_PARSE_VERSION 2
#define BENCH_PARSE_USAGE 3

#define BENCH_MAX_COUNTS 64
#define BENCH_MAX_METHODS 3

typedef struct bench_options {
    const char *device;   /* --device; NULL: the library's default choice */
    const char *csv_path; /* --csv; "-" is stdout */
    int dims;
    int scene;  /* NGRID_SCENE_* */
    int steps;  /* timed steps per row */
    int warmup; /* untimed steps before them */
    int tail;   /* untimed steps after them, still sampled */
    uint64_t seed;
    int methods[BENCH_MAX_METHODS]; /* NGRID_METHOD_*, in run order */
    int method_count;
    int radius;     /* NGRID_PARAM_NG_RADIUS, with radius_given */
    int sort;       /* NGRID_SORT_* */
    int passes;     /* NGRID_PARAM_SORT_PASSES */
    int integrator; /* NGRID_INTEGRATOR_* */
    int quiet;
    int table1;                        /* sweep --table1 */
    uint32_t counts[BENCH_MAX_COUNTS]; /* sweep particle counts */
    int count_count;
    uint32_t particles;    /* pareto, skip, stress --particles */
    int dims_given;        /* --dims was given (stress: else both) */
    int method_given;      /* --method was given */
    int integrator_given;  /* --integrator was given (stress: else all three) */
    int long_steps;        /* stress --long-steps */
    int sweep_steps;       /* stress --sweep-steps */
    int sample_every;      /* --sample-every: steps between the exact comparisons */
    const char *scenarios; /* stress --scenarios: names, comma-separated; NULL = all */
    int mib;               /* roofline --mib: MiB per triad buffer */
    int box;               /* --box: SCENE_BOX_* */
    int radius_given;      /* --radius was given: a fixed radius */
    double recall_target;  /* --recall-target, with recall_target_given */
    int recall_target_given;
    int lattice; /* --lattice: NGRID_LATTICE_*; 0 leaves the library's default */
} bench_options;

/* Fills opt with the defaults of `command`, then parses argv[0..argc-1] (the
 * arguments after the subcommand). Returns BENCH_PARSE_*. */
int bench_options_parse(int command, int argc, char **argv, bench_options *opt);

/* Prints "ngrid-bench: <reason> (see --help)" on stderr; returns exit code 2. */
int bench_usage_error(const char *fmt, ...);

/* The subcommand's name; "?" for a value without one. The enum values'
 * names are tools/common/tool_names.h's, shared with the viewer. */
const char *bench_command_name(int command);

/* BENCH_CMD_* of a subcommand name, or -1. */
int bench_command_lookup(const char *name);

/* The subcommand names as "a, b, c or d" (the usage errors'). */
const char *bench_command_list(void);

/* Their one-paragraph summaries, as --help lists them. */
void bench_print_commands(void);

/* The --help text. */
void bench_print_help(void);

#endif /* NGRID_BENCH_OPTIONS_H */
