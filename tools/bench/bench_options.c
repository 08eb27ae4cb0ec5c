/* ngrid-bench: option parsing, defaults, names and the --help text. */
#include "bench_options.h"

#include "scene_box.h"
#include "tool_names.h"

#include <ngrid/ngrid.h>

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* sweep's default counts: 2^10 .. 2^18. */
#define SWEEP_MIN_LOG2 10 /* 1,024 */
#define SWEEP_MAX_LOG2 18 /* 262,144 */

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

int bench_usage_error(const char *fmt, ...) {
    va_list ap;
    fputs("ngrid-bench: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputs(" (see --help)\n", stderr);
    return 2;
}

/* ---- Option table ------------------------------------------------------ */

struct opt_spec {
    const char *name;
    int id; /* BENCH_OPT_*: which commands take it is theirs to say (bench_commands.c) */
    int takes_value;
};

static const struct opt_spec opt_specs[] = {
    {"--device", BENCH_OPT_DEVICE, 1},
    {"--dims", BENCH_OPT_DIMS, 1},
    {"--scene", BENCH_OPT_SCENE, 1},
    {"--steps", BENCH_OPT_STEPS, 1},
    {"--warmup", BENCH_OPT_WARMUP, 1},
    {"--tail", BENCH_OPT_TAIL, 1},
    {"--seed", BENCH_OPT_SEED, 1},
    {"--csv", BENCH_OPT_CSV, 1},
    {"--method", BENCH_OPT_METHOD, 1},
    {"--radius", BENCH_OPT_RADIUS, 1},
    {"--sort", BENCH_OPT_SORT, 1},
    {"--passes", BENCH_OPT_PASSES, 1},
    {"--recall-target", BENCH_OPT_RECALL_TARGET, 1},
    {"--lattice", BENCH_OPT_LATTICE, 1},
    {"--box", BENCH_OPT_BOX, 1},
    {"--integrator", BENCH_OPT_INTEGRATOR, 1},
    {"--max-substeps", BENCH_OPT_MAX_SUBSTEPS, 1},
    {"-q", BENCH_OPT_QUIET, 0},
    {"--quiet", BENCH_OPT_QUIET, 0},
    {"--table1", BENCH_OPT_TABLE1, 0},
    {"--counts", BENCH_OPT_COUNTS, 1},
    {"--particles", BENCH_OPT_PARTICLES, 1},
    {"--long-steps", BENCH_OPT_LONG_STEPS, 1},
    {"--sweep-steps", BENCH_OPT_SWEEP_STEPS, 1},
    {"--sample-every", BENCH_OPT_SAMPLE_EVERY, 1},
    {"--scenarios", BENCH_OPT_SCENARIOS, 1},
    {"--mib", BENCH_OPT_MIB, 1},
    {"-h", BENCH_OPT_HELP, 0},
    {"--help", BENCH_OPT_HELP, 0},
    {"--version", BENCH_OPT_VERSION, 0},
};

/* ---- Values ------------------------------------------------------------ */

/* Parses a whole decimal integer in [lo, hi]. */
static int parse_integer(const char *text, long long lo, long long hi, long long *out) {
    char *end;
    long long v;
    if (text[0] == '\0' || text[0] == ' ' || text[0] == '+') return 0;
    errno = 0;
    v = strtoll(text, &end, 10);
    if (errno != 0 || *end != '\0' || v < lo || v > hi) return 0;
    *out = v;
    return 1;
}

static int parse_u64(const char *text, uint64_t *out) {
    char *end;
    unsigned long long v;
    if (text[0] < '0' || text[0] > '9') return 0;
    errno = 0;
    v = strtoull(text, &end, 10);
    if (errno != 0 || *end != '\0') return 0;
    *out = (uint64_t)v;
    return 1;
}

/* The library's bounds for an integer parameter, or the given fallback when
 * it cannot say. */
static void int_bounds(int param, long long fallback_lo, long long fallback_hi, long long *lo,
                       long long *hi) {
    double l, h;
    *lo = fallback_lo;
    *hi = fallback_hi;
    if (ngrid_param_bounds(param, &l, &h) == NGRID_OK && l <= h) {
        *lo = (long long)l;
        *hi = h < 9e18 ? (long long)h : fallback_hi;
    }
}

static int parse_counts(const char *text, bench_options *opt) {
    char item[32];
    const char *p = text;
    opt->count_count = 0;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        long long v;
        if (opt->count_count == BENCH_MAX_COUNTS)
            return bench_usage_error("--counts takes at most %d counts", BENCH_MAX_COUNTS);
        if (len == 0 || len >= sizeof(item))
            return bench_usage_error("bad --counts '%s': expected counts like 1024,4096", text);
        memcpy(item, p, len);
        item[len] = '\0';
        if (!parse_integer(item, 1, NGRID_MAX_PARTICLES, &v))
            return bench_usage_error("bad particle count '%s' in --counts: expected 1..%lu", item,
                                     (unsigned long)NGRID_MAX_PARTICLES);
        opt->counts[opt->count_count++] = (uint32_t)v;
        if (!comma) return 0;
        p = comma + 1;
    }
}

static int parse_int_option(const char *name, const char *value, long long lo, long long hi,
                            int *out) {
    long long v;
    if (!parse_integer(value, lo, hi, &v))
        return bench_usage_error("bad %s '%s': expected an integer in %lld..%lld", name, value, lo,
                                 hi);
    *out = (int)v;
    return 0;
}

static int parse_name_option(const char *name, const char *value, const tool_names *table,
                             int *out) {
    char choices[128];
    if (tool_value_of(table, value, out)) return 0;
    tool_names_choices(table, choices, sizeof(choices));
    return bench_usage_error("bad %s '%s': expected %s", name, value, choices);
}

/* A recall target within the library's bounds for it ([0, 1] where this
 * build cannot say: it does not know the parameter yet, and a row that sets
 * it says so). */
static int parse_recall_target(const char *value, bench_options *opt) {
    double lo = 0.0, hi = 1.0, v;
    char *end;
    if (ngrid_param_bounds(NGRID_PARAM_RECALL_TARGET, &lo, &hi) != NGRID_OK) {
        lo = 0.0;
        hi = 1.0;
    }
    errno = 0;
    v = strtod(value, &end);
    if (value[0] == '\0' || errno != 0 || *end != '\0' || !(v >= lo && v <= hi))
        return bench_usage_error("bad --recall-target '%s': expected a number in %g..%g", value, lo,
                                 hi);
    opt->recall_target = v;
    return 0;
}

static int set_option(const struct opt_spec *spec, const char *value, bench_options *opt) {
    long long lo, hi, v;
    int method;
    switch (spec->id) {
    case BENCH_OPT_DEVICE: opt->device = value; return 0;
    case BENCH_OPT_DIMS:
        if (strcmp(value, "2") != 0 && strcmp(value, "3") != 0)
            return bench_usage_error("bad --dims '%s': expected 2 or 3", value);
        opt->dims = value[0] - '0';
        return 0;
    case BENCH_OPT_SCENE: return parse_name_option(spec->name, value, &tool_scenes, &opt->scene);
    case BENCH_OPT_STEPS: return parse_int_option(spec->name, value, 1, 1000000, &opt->steps);
    case BENCH_OPT_WARMUP: return parse_int_option(spec->name, value, 0, 1000000, &opt->warmup);
    case BENCH_OPT_TAIL: return parse_int_option(spec->name, value, 0, 1000000, &opt->tail);
    case BENCH_OPT_SEED:
        if (!parse_u64(value, &opt->seed))
            return bench_usage_error("bad --seed '%s': expected an unsigned 64-bit integer", value);
        return 0;
    case BENCH_OPT_CSV:
        if (value[0] == '\0') return bench_usage_error("--csv needs a path, or - for stdout");
        opt->csv_path = value;
        return 0;
    case BENCH_OPT_METHOD:
        if (strcmp(value, "both") == 0) {
            opt->methods[0] = NGRID_METHOD_NEIGHBORHOOD_GRID;
            opt->methods[1] = NGRID_METHOD_UNIFORM_GRID;
            opt->method_count = 2;
            return 0;
        }
        if (!tool_method_lookup(value, &method)) {
            char choices[128];
            tool_method_choices(choices, sizeof(choices));
            return bench_usage_error("bad --method '%s': expected %s|both", value, choices);
        }
        opt->methods[0] = method;
        opt->method_count = 1;
        return 0;
    case BENCH_OPT_RADIUS:
        int_bounds(NGRID_PARAM_NG_RADIUS, 1, 8, &lo, &hi);
        return parse_int_option(spec->name, value, lo, hi, &opt->radius);
    case BENCH_OPT_SORT: return parse_name_option(spec->name, value, &tool_sorts, &opt->sort);
    case BENCH_OPT_PASSES:
        int_bounds(NGRID_PARAM_SORT_PASSES, 1, 1000000, &lo, &hi);
        return parse_int_option(spec->name, value, lo, hi, &opt->passes);
    case BENCH_OPT_INTEGRATOR:
        return parse_name_option(spec->name, value, &tool_integrators, &opt->integrator);
    case BENCH_OPT_MAX_SUBSTEPS:
        int_bounds(NGRID_PARAM_MAX_SUBSTEPS, 1, 256, &lo, &hi);
        return parse_int_option(spec->name, value, lo, hi, &opt->max_substeps);
    case BENCH_OPT_QUIET: opt->quiet = 1; return 0;
    case BENCH_OPT_TABLE1: opt->table1 = 1; return 0;
    case BENCH_OPT_COUNTS: return parse_counts(value, opt);
    case BENCH_OPT_PARTICLES:
        if (!parse_integer(value, 1, NGRID_MAX_PARTICLES, &v))
            return bench_usage_error("bad --particles '%s': expected an integer in 1..%lu", value,
                                     (unsigned long)NGRID_MAX_PARTICLES);
        opt->particles = (uint32_t)v;
        return 0;
    case BENCH_OPT_LONG_STEPS:
        return parse_int_option(spec->name, value, 1, 100000000, &opt->long_steps);
    case BENCH_OPT_SWEEP_STEPS:
        return parse_int_option(spec->name, value, 1, 100000000, &opt->sweep_steps);
    case BENCH_OPT_SAMPLE_EVERY:
        return parse_int_option(spec->name, value, 1, 100000000, &opt->sample_every);
    case BENCH_OPT_SCENARIOS:
        if (value[0] == '\0') return bench_usage_error("--scenarios needs scenario names");
        opt->scenarios = value;
        return 0;
    case BENCH_OPT_MIB: return parse_int_option(spec->name, value, 1, 65536, &opt->mib);
    case BENCH_OPT_BOX:
        opt->box = scene_box_lookup(value);
        if (opt->box < 0) return bench_usage_error("bad --box '%s': expected scaled|fixed", value);
        return 0;
    case BENCH_OPT_RECALL_TARGET: return parse_recall_target(value, opt);
    case BENCH_OPT_LATTICE:
        return parse_name_option(spec->name, value, &tool_lattices, &opt->lattice);
    case BENCH_OPT_HELP:
    case BENCH_OPT_VERSION: return 0;
    }
    return 0;
}

/* The defaults every command starts from; the command's own hook then
 * changes what differs for it. */
static void set_defaults(const bench_command *cmd, bench_options *opt) {
    int i;
    memset(opt, 0, sizeof(*opt));
    opt->device = NULL;
    opt->csv_path = "-";
    opt->dims = 3;
    opt->scene = NGRID_SCENE_PAPER;
    opt->steps = BENCH_DEFAULT_STEPS;
    opt->warmup = BENCH_DEFAULT_WARMUP;
    opt->tail = BENCH_DEFAULT_TAIL;
    opt->seed = 1;
    opt->methods[0] = NGRID_METHOD_NEIGHBORHOOD_GRID;
    opt->methods[1] = NGRID_METHOD_UNIFORM_GRID;
    opt->method_count = 2;
    opt->radius = 2;
    opt->sort = NGRID_SORT_FULL;
    opt->passes = 1;
    opt->integrator = NGRID_INTEGRATOR_EULER;
    for (i = SWEEP_MIN_LOG2; i <= SWEEP_MAX_LOG2; i++)
        opt->counts[opt->count_count++] = 1u << i;
    opt->particles = BENCH_DEFAULT_PARETO_PARTICLES;
    opt->long_steps = BENCH_DEFAULT_LONG_STEPS;
    opt->sweep_steps = BENCH_DEFAULT_SWEEP_STEPS;
    opt->sample_every = BENCH_DEFAULT_SAMPLE_EVERY;
    opt->scenarios = NULL;
    opt->mib = BENCH_DEFAULT_ROOFLINE_MIB;
    opt->box = SCENE_BOX_SCALED;
    opt->lattice = 0;
    opt->max_substeps = 0;
    if (cmd->defaults) cmd->defaults(opt);
}

static const struct opt_spec *find_spec(const char *name, size_t name_len) {
    size_t i;
    for (i = 0; i < COUNT_OF(opt_specs); i++)
        if (strlen(opt_specs[i].name) == name_len &&
            strncmp(opt_specs[i].name, name, name_len) == 0)
            return &opt_specs[i];
    return NULL;
}

int bench_options_parse(const bench_command *cmd, int argc, char **argv, bench_options *opt) {
    unsigned seen = 0; /* one bit per BENCH_OPT_* given */
    int i, asked = BENCH_PARSE_RUN;

    set_defaults(cmd, opt);
    for (i = 0; i < argc; i++) {
        const char *arg = argv[i];
        const char *eq = strncmp(arg, "--", 2) == 0 ? strchr(arg, '=') : NULL;
        size_t name_len = eq ? (size_t)(eq - arg) : strlen(arg);
        const struct opt_spec *spec;
        const char *value = NULL;

        if (arg[0] != '-' || arg[1] == '\0') {
            bench_usage_error("unexpected argument '%s'", arg);
            return BENCH_PARSE_USAGE;
        }
        spec = find_spec(arg, name_len);
        if (!spec) {
            bench_usage_error("unknown option '%.*s'", (int)name_len, arg);
            return BENCH_PARSE_USAGE;
        }
        if (spec->id == BENCH_OPT_HELP) {
            asked = BENCH_PARSE_HELP;
            continue;
        }
        if (spec->id == BENCH_OPT_VERSION) {
            if (asked == BENCH_PARSE_RUN) asked = BENCH_PARSE_VERSION;
            continue;
        }
        if (!(cmd->options & BENCH_OPT_BIT(spec->id))) {
            bench_usage_error("%s does not apply to '%s'", spec->name, cmd->name);
            return BENCH_PARSE_USAGE;
        }
        if (spec->takes_value) {
            if (eq) {
                value = eq + 1;
            } else if (i + 1 < argc) {
                value = argv[++i];
            } else {
                bench_usage_error("%s needs a value", spec->name);
                return BENCH_PARSE_USAGE;
            }
        } else if (eq) {
            bench_usage_error("%s takes no value", spec->name);
            return BENCH_PARSE_USAGE;
        }
        if (set_option(spec, value, opt) != 0) return BENCH_PARSE_USAGE;
        seen |= BENCH_OPT_BIT(spec->id);
    }
    if (asked != BENCH_PARSE_RUN) return asked;
    opt->dims_given = (seen >> BENCH_OPT_DIMS) & 1u;
    opt->method_given = (seen >> BENCH_OPT_METHOD) & 1u;
    opt->integrator_given = (seen >> BENCH_OPT_INTEGRATOR) & 1u;
    opt->radius_given = (seen >> BENCH_OPT_RADIUS) & 1u;
    opt->recall_target_given = (seen >> BENCH_OPT_RECALL_TARGET) & 1u;
    if (opt->table1 && (seen & BENCH_OPT_BIT(BENCH_OPT_METHOD))) {
        bench_usage_error("--table1 always runs both ug and ng; drop --method");
        return BENCH_PARSE_USAGE;
    }
    return BENCH_PARSE_RUN;
}
