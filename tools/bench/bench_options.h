/* ngrid-bench: command line options (the contract: ngrid-bench --help). */
#ifndef NGRID_BENCH_OPTIONS_H
#define NGRID_BENCH_OPTIONS_H

#include <stdint.h>

/* Options, one bit each in a command's mask (bench_commands.c says which
 * command takes which). */
enum bench_opt {
    BENCH_OPT_DEVICE,
    BENCH_OPT_DIMS,
    BENCH_OPT_SCENE,
    BENCH_OPT_STEPS,
    BENCH_OPT_WARMUP,
    BENCH_OPT_TAIL,
    BENCH_OPT_SEED,
    BENCH_OPT_CSV,
    BENCH_OPT_METHOD,
    BENCH_OPT_RADIUS,
    BENCH_OPT_SORT,
    BENCH_OPT_PASSES,
    BENCH_OPT_INTEGRATOR,
    BENCH_OPT_QUIET,
    BENCH_OPT_TABLE1,
    BENCH_OPT_COUNTS,
    BENCH_OPT_PARTICLES,
    BENCH_OPT_LONG_STEPS,
    BENCH_OPT_SWEEP_STEPS,
    BENCH_OPT_SAMPLE_EVERY,
    BENCH_OPT_SCENARIOS,
    BENCH_OPT_MIB,
    BENCH_OPT_BOX,
    BENCH_OPT_RECALL_TARGET,
    BENCH_OPT_LATTICE,
    BENCH_OPT_MAX_SUBSTEPS,
    BENCH_OPT_HELP,   /* taken by every command */
    BENCH_OPT_VERSION /* likewise */
};
#define BENCH_OPT_BIT(id) (1u << (id))

/* The timed window: steps 150..250 of the run, where the paper block's
 * collapse in the scaled box has its most kinetic energy at every count
 * (measured on PoCL: the peak falls between steps 150 and 300 from 1,024 to
 * 262,144; by step 400 the small blocks have come to rest, 1% of the peak).
 * The run goes on untimed to step 500, so that its samples (every 50 steps,
 * 11 or 12 in all) see the settled pile too, where a lattice left disordered
 * by the collapse misses contacts most. */
#define BENCH_DEFAULT_STEPS 100
#define BENCH_DEFAULT_WARMUP 150
#define BENCH_DEFAULT_TAIL 250
#define BENCH_DEFAULT_SAMPLE_EVERY 50
#define BENCH_DEFAULT_PARETO_PARTICLES 65536u
#define BENCH_DEFAULT_STRESS_PARTICLES 4096u
#define BENCH_DEFAULT_TRACK_PARTICLES 32768u
#define BENCH_DEFAULT_TRACK_STEPS 1000
#define BENCH_DEFAULT_LONG_STEPS 100000
#define BENCH_DEFAULT_SWEEP_STEPS 2000
#define BENCH_DEFAULT_STRESS_SAMPLE_EVERY 1
#define BENCH_DEFAULT_ROOFLINE_STEPS 10
#define BENCH_DEFAULT_ROOFLINE_WARMUP 2
#define BENCH_DEFAULT_ROOFLINE_MIB 64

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
    int lattice;      /* --lattice: NGRID_LATTICE_*; 0 leaves the library's default */
    int max_substeps; /* --max-substeps: NGRID_PARAM_MAX_SUBSTEPS; 0 leaves the library's */
} bench_options;

/* One subcommand: a row of the table in bench_commands.c, the one place
 * that lists them (the dispatch, the usage errors and --help all read it). */
typedef struct bench_command {
    const char *name;
    /* Its paragraph in --help's list, continuation lines indented 12. */
    const char *summary;
    /* Runs it; returns the process exit code. */
    int (*run)(const struct bench_options *opt);
    /* Prints its section of --help; NULL: none. */
    void (*help)(void);
    /* The BENCH_OPT_BITs it takes; any other option is refused (help and
     * version: every command takes them). */
    unsigned options;
    /* Sets the defaults that differ from the common ones; may be NULL. */
    void (*defaults)(struct bench_options *opt);
} bench_command;

/* Fills opt with the defaults of cmd, then parses argv[0..argc-1] (the
 * arguments after the subcommand). Returns BENCH_PARSE_*. */
int bench_options_parse(const bench_command *cmd, int argc, char **argv, bench_options *opt);

/* Prints "ngrid-bench: <reason> (see --help)" on stderr; returns exit code 2. */
int bench_usage_error(const char *fmt, ...);

/* The subcommand of that name, or NULL. */
const bench_command *bench_command_lookup(const char *name);

/* The subcommand names as "a, b, c or d" (the usage errors'). */
const char *bench_command_list(void);

/* Their one-paragraph summaries, as --help lists them. */
void bench_print_commands(void);

/* Each command's own section of --help, in the table's order. */
void bench_print_command_help(void);

/* The --help text. */
void bench_print_help(void);

#endif /* NGRID_BENCH_OPTIONS_H */
