/* ngrid-bench: option parsing, defaults, names and the --help text. */
#include "bench_options.h"

#include "scene_box.h"

#include <ngrid/ngrid.h>

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The timed window: steps 150..250 of the run, where the paper block's
 * collapse in the scaled box has its most kinetic energy at every count
 * (measured on PoCL: the peak falls between steps 150 and 300 from 1,024 to
 * 262,144; by step 400 the small blocks have come to rest, 1% of the peak).
 * The run goes on untimed to step 500, so that its samples (every 50 steps,
 * 11 or 12 in all) see the settled pile too, where a lattice left disordered
 * by the collapse misses contacts most. */
#define DEFAULT_STEPS 100
#define DEFAULT_WARMUP 150
#define DEFAULT_TAIL 250
#define DEFAULT_SAMPLE_EVERY 50
#define DEFAULT_PARETO_PARTICLES 65536u
#define DEFAULT_STRESS_PARTICLES 4096u
#define DEFAULT_TRACK_PARTICLES 32768u
#define DEFAULT_TRACK_STEPS 1000
#define DEFAULT_LONG_STEPS 100000
#define DEFAULT_SWEEP_STEPS 2000
#define DEFAULT_STRESS_SAMPLE_EVERY 1
#define DEFAULT_ROOFLINE_STEPS 10
#define DEFAULT_ROOFLINE_WARMUP 2
#define DEFAULT_ROOFLINE_MIB 64
#define SWEEP_MIN_LOG2 10 /* 1,024 */
#define SWEEP_MAX_LOG2 18 /* 262,144 */

struct name_value {
    const char *name;
    int value;
};

static const struct name_value method_names[] = {{"ng", NGRID_METHOD_NEIGHBORHOOD_GRID},
                                                 {"ug", NGRID_METHOD_UNIFORM_GRID},
                                                 {"brute", NGRID_METHOD_BRUTE_FORCE}};
static const struct name_value scene_names[] = {{"paper", NGRID_SCENE_PAPER},
                                                {"random", NGRID_SCENE_RANDOM},
                                                {"clustered", NGRID_SCENE_CLUSTERED},
                                                {"dam", NGRID_SCENE_DAM}};
static const struct name_value sort_names[] = {{"full", NGRID_SORT_FULL},
                                               {"incremental", NGRID_SORT_INCREMENTAL}};
static const struct name_value integrator_names[] = {
    {"euler", NGRID_INTEGRATOR_EULER},
    {"symplectic", NGRID_INTEGRATOR_SYMPLECTIC_EULER},
    {"verlet", NGRID_INTEGRATOR_VERLET},
    {"position", NGRID_INTEGRATOR_POSITION}};
static const struct name_value lattice_names[] = {{"auto", NGRID_LATTICE_AUTO},
                                                  {"cubic", NGRID_LATTICE_CUBIC}};

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

static const char *name_of(const struct name_value *table, size_t n, int value) {
    size_t i;
    for (i = 0; i < n; i++)
        if (table[i].value == value) return table[i].name;
    return "?";
}

static int value_of(const struct name_value *table, size_t n, const char *name, int *value) {
    size_t i;
    for (i = 0; i < n; i++) {
        if (strcmp(table[i].name, name) == 0) {
            *value = table[i].value;
            return 1;
        }
    }
    return 0;
}

const char *bench_method_name(int method) {
    return name_of(method_names, COUNT_OF(method_names), method);
}
const char *bench_scene_name(int scene) {
    return name_of(scene_names, COUNT_OF(scene_names), scene);
}
const char *bench_sort_name(int sort) { return name_of(sort_names, COUNT_OF(sort_names), sort); }
const char *bench_integrator_name(int integrator) {
    return name_of(integrator_names, COUNT_OF(integrator_names), integrator);
}

const char *bench_lattice_name(int lattice) {
    return name_of(lattice_names, COUNT_OF(lattice_names), lattice);
}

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

enum opt_id {
    OPT_DEVICE,
    OPT_DIMS,
    OPT_SCENE,
    OPT_STEPS,
    OPT_WARMUP,
    OPT_TAIL,
    OPT_SEED,
    OPT_CSV,
    OPT_METHOD,
    OPT_RADIUS,
    OPT_SORT,
    OPT_PASSES,
    OPT_INTEGRATOR,
    OPT_QUIET,
    OPT_TABLE1,
    OPT_COUNTS,
    OPT_PARTICLES,
    OPT_LONG_STEPS,
    OPT_SWEEP_STEPS,
    OPT_SAMPLE_EVERY,
    OPT_SCENARIOS,
    OPT_MIB,
    OPT_BOX,
    OPT_RECALL_TARGET,
    OPT_LATTICE,
    OPT_HELP,
    OPT_VERSION
};

#define FOR_DEVICES (1u << BENCH_CMD_DEVICES)
#define FOR_SWEEP (1u << BENCH_CMD_SWEEP)
#define FOR_PARETO (1u << BENCH_CMD_PARETO)
#define FOR_SKIP (1u << BENCH_CMD_SKIP)
#define FOR_STRESS (1u << BENCH_CMD_STRESS)
#define FOR_ROOFLINE (1u << BENCH_CMD_ROOFLINE)
#define FOR_TRACK (1u << BENCH_CMD_TRACK)
#define FOR_TIMED (FOR_SWEEP | FOR_PARETO | FOR_SKIP)
#define FOR_RUNS (FOR_TIMED | FOR_STRESS | FOR_TRACK)
#define FOR_ALL (FOR_DEVICES | FOR_RUNS | FOR_ROOFLINE)

struct opt_spec {
    const char *name;
    enum opt_id id;
    int takes_value;
    unsigned commands; /* the subcommands it applies to, one bit each */
};

/* pareto sweeps radius, sort and passes itself and runs its own methods, so
 * those options would be silently ignored there: they are refused instead.
 * Likewise skip (its cases set scene, method and sort), stress (its
 * scenarios set scene and step counts) and track (no warm-up: every step is
 * tracked). */
static const struct opt_spec opt_specs[] = {
    {"--device", OPT_DEVICE, 1, FOR_RUNS | FOR_ROOFLINE},
    {"--dims", OPT_DIMS, 1, FOR_RUNS},
    {"--scene", OPT_SCENE, 1, FOR_SWEEP | FOR_PARETO | FOR_TRACK},
    {"--steps", OPT_STEPS, 1, FOR_TIMED | FOR_ROOFLINE | FOR_TRACK},
    {"--warmup", OPT_WARMUP, 1, FOR_TIMED | FOR_ROOFLINE},
    {"--tail", OPT_TAIL, 1, FOR_TIMED},
    {"--seed", OPT_SEED, 1, FOR_RUNS},
    {"--csv", OPT_CSV, 1, FOR_ALL},
    {"--method", OPT_METHOD, 1, FOR_SWEEP | FOR_STRESS | FOR_TRACK},
    {"--radius", OPT_RADIUS, 1, FOR_SWEEP | FOR_SKIP | FOR_STRESS | FOR_TRACK},
    {"--sort", OPT_SORT, 1, FOR_SWEEP | FOR_STRESS | FOR_TRACK},
    {"--passes", OPT_PASSES, 1, FOR_SWEEP | FOR_SKIP | FOR_STRESS | FOR_TRACK},
    {"--recall-target", OPT_RECALL_TARGET, 1, FOR_SWEEP | FOR_SKIP | FOR_STRESS | FOR_TRACK},
    {"--lattice", OPT_LATTICE, 1, FOR_RUNS},
    {"--box", OPT_BOX, 1, FOR_RUNS},
    {"--integrator", OPT_INTEGRATOR, 1, FOR_RUNS},
    {"-q", OPT_QUIET, 0, FOR_ALL},
    {"--quiet", OPT_QUIET, 0, FOR_ALL},
    {"--table1", OPT_TABLE1, 0, FOR_SWEEP},
    {"--counts", OPT_COUNTS, 1, FOR_SWEEP},
    {"--particles", OPT_PARTICLES, 1, FOR_PARETO | FOR_SKIP | FOR_STRESS | FOR_TRACK},
    {"--long-steps", OPT_LONG_STEPS, 1, FOR_STRESS},
    {"--sweep-steps", OPT_SWEEP_STEPS, 1, FOR_STRESS},
    {"--sample-every", OPT_SAMPLE_EVERY, 1, FOR_RUNS},
    {"--scenarios", OPT_SCENARIOS, 1, FOR_STRESS},
    {"--mib", OPT_MIB, 1, FOR_ROOFLINE},
    {"-h", OPT_HELP, 0, FOR_ALL},
    {"--help", OPT_HELP, 0, FOR_ALL},
    {"--version", OPT_VERSION, 0, FOR_ALL},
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

static int parse_name_option(const char *name, const char *value, const struct name_value *table,
                             size_t n, int *out) {
    if (!value_of(table, n, value, out)) {
        char choices[128] = "";
        size_t i;
        for (i = 0; i < n; i++) {
            if (i > 0) strcat(choices, "|");
            strcat(choices, table[i].name);
        }
        return bench_usage_error("bad %s '%s': expected %s", name, value, choices);
    }
    return 0;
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
    case OPT_DEVICE: opt->device = value; return 0;
    case OPT_DIMS:
        if (strcmp(value, "2") != 0 && strcmp(value, "3") != 0)
            return bench_usage_error("bad --dims '%s': expected 2 or 3", value);
        opt->dims = value[0] - '0';
        return 0;
    case OPT_SCENE:
        return parse_name_option(spec->name, value, scene_names, COUNT_OF(scene_names),
                                 &opt->scene);
    case OPT_STEPS: return parse_int_option(spec->name, value, 1, 1000000, &opt->steps);
    case OPT_WARMUP: return parse_int_option(spec->name, value, 0, 1000000, &opt->warmup);
    case OPT_TAIL: return parse_int_option(spec->name, value, 0, 1000000, &opt->tail);
    case OPT_SEED:
        if (!parse_u64(value, &opt->seed))
            return bench_usage_error("bad --seed '%s': expected an unsigned 64-bit integer", value);
        return 0;
    case OPT_CSV:
        if (value[0] == '\0') return bench_usage_error("--csv needs a path, or - for stdout");
        opt->csv_path = value;
        return 0;
    case OPT_METHOD:
        if (strcmp(value, "both") == 0) {
            opt->methods[0] = NGRID_METHOD_NEIGHBORHOOD_GRID;
            opt->methods[1] = NGRID_METHOD_UNIFORM_GRID;
            opt->method_count = 2;
            return 0;
        }
        if (!value_of(method_names, COUNT_OF(method_names), value, &method))
            return bench_usage_error("bad --method '%s': expected ng|ug|brute|both", value);
        opt->methods[0] = method;
        opt->method_count = 1;
        return 0;
    case OPT_RADIUS:
        int_bounds(NGRID_PARAM_NG_RADIUS, 1, 8, &lo, &hi);
        return parse_int_option(spec->name, value, lo, hi, &opt->radius);
    case OPT_SORT:
        return parse_name_option(spec->name, value, sort_names, COUNT_OF(sort_names), &opt->sort);
    case OPT_PASSES:
        int_bounds(NGRID_PARAM_SORT_PASSES, 1, 1000000, &lo, &hi);
        return parse_int_option(spec->name, value, lo, hi, &opt->passes);
    case OPT_INTEGRATOR:
        return parse_name_option(spec->name, value, integrator_names, COUNT_OF(integrator_names),
                                 &opt->integrator);
    case OPT_QUIET: opt->quiet = 1; return 0;
    case OPT_TABLE1: opt->table1 = 1; return 0;
    case OPT_COUNTS: return parse_counts(value, opt);
    case OPT_PARTICLES:
        if (!parse_integer(value, 1, NGRID_MAX_PARTICLES, &v))
            return bench_usage_error("bad --particles '%s': expected an integer in 1..%lu", value,
                                     (unsigned long)NGRID_MAX_PARTICLES);
        opt->particles = (uint32_t)v;
        return 0;
    case OPT_LONG_STEPS: return parse_int_option(spec->name, value, 1, 100000000, &opt->long_steps);
    case OPT_SWEEP_STEPS:
        return parse_int_option(spec->name, value, 1, 100000000, &opt->sweep_steps);
    case OPT_SAMPLE_EVERY:
        return parse_int_option(spec->name, value, 1, 100000000, &opt->sample_every);
    case OPT_SCENARIOS:
        if (value[0] == '\0') return bench_usage_error("--scenarios needs scenario names");
        opt->scenarios = value;
        return 0;
    case OPT_MIB: return parse_int_option(spec->name, value, 1, 65536, &opt->mib);
    case OPT_BOX:
        opt->box = scene_box_lookup(value);
        if (opt->box < 0) return bench_usage_error("bad --box '%s': expected scaled|fixed", value);
        return 0;
    case OPT_RECALL_TARGET: return parse_recall_target(value, opt);
    case OPT_LATTICE:
        return parse_name_option(spec->name, value, lattice_names, COUNT_OF(lattice_names),
                                 &opt->lattice);
    case OPT_HELP:
    case OPT_VERSION: return 0;
    }
    return 0;
}

static void set_defaults(int command, bench_options *opt) {
    int i;
    memset(opt, 0, sizeof(*opt));
    opt->device = NULL;
    opt->csv_path = "-";
    opt->dims = 3;
    opt->scene = NGRID_SCENE_PAPER;
    opt->steps = DEFAULT_STEPS;
    opt->warmup = DEFAULT_WARMUP;
    opt->tail = DEFAULT_TAIL;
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
    opt->particles =
        command == BENCH_CMD_STRESS ? DEFAULT_STRESS_PARTICLES : DEFAULT_PARETO_PARTICLES;
    opt->long_steps = DEFAULT_LONG_STEPS;
    opt->sweep_steps = DEFAULT_SWEEP_STEPS;
    opt->sample_every =
        command == BENCH_CMD_STRESS ? DEFAULT_STRESS_SAMPLE_EVERY : DEFAULT_SAMPLE_EVERY;
    opt->scenarios = NULL;
    opt->mib = DEFAULT_ROOFLINE_MIB;
    opt->box = SCENE_BOX_SCALED;
    opt->lattice = 0;
    if (command == BENCH_CMD_ROOFLINE) {
        opt->steps = DEFAULT_ROOFLINE_STEPS;
        opt->warmup = DEFAULT_ROOFLINE_WARMUP;
        opt->tail = 0;
    }
    if (command == BENCH_CMD_TRACK) {
        opt->steps = DEFAULT_TRACK_STEPS;
        opt->warmup = 0;
        opt->tail = 0;
        opt->particles = DEFAULT_TRACK_PARTICLES;
    }
}

static const struct opt_spec *find_spec(const char *name, size_t name_len) {
    size_t i;
    for (i = 0; i < COUNT_OF(opt_specs); i++)
        if (strlen(opt_specs[i].name) == name_len &&
            strncmp(opt_specs[i].name, name, name_len) == 0)
            return &opt_specs[i];
    return NULL;
}

int bench_options_parse(int command, int argc, char **argv, bench_options *opt) {
    unsigned seen = 0; /* one bit per enum opt_id given */
    int i, asked = BENCH_PARSE_RUN;

    set_defaults(command, opt);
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
        if (spec->id == OPT_HELP) {
            asked = BENCH_PARSE_HELP;
            continue;
        }
        if (spec->id == OPT_VERSION) {
            if (asked == BENCH_PARSE_RUN) asked = BENCH_PARSE_VERSION;
            continue;
        }
        if (!(spec->commands & (1u << command))) {
            bench_usage_error("%s does not apply to '%s'", spec->name, bench_command_name(command));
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
        seen |= 1u << spec->id;
    }
    if (asked != BENCH_PARSE_RUN) return asked;
    opt->dims_given = (seen >> OPT_DIMS) & 1u;
    opt->method_given = (seen >> OPT_METHOD) & 1u;
    opt->integrator_given = (seen >> OPT_INTEGRATOR) & 1u;
    opt->radius_given = (seen >> OPT_RADIUS) & 1u;
    opt->recall_target_given = (seen >> OPT_RECALL_TARGET) & 1u;
    if (command == BENCH_CMD_STRESS && opt->method_given && opt->method_count != 1) {
        bench_usage_error("stress runs one method: --method ng, ug or brute");
        return BENCH_PARSE_USAGE;
    }
    if (opt->table1 && (seen & (1u << OPT_METHOD))) {
        bench_usage_error("--table1 always runs both ug and ng; drop --method");
        return BENCH_PARSE_USAGE;
    }
    return BENCH_PARSE_RUN;
}

void bench_print_help(void) {
    printf("Usage: ngrid-bench COMMAND [OPTIONS]\n"
           "\n"
           "Benchmarks the ngrid library (neighborhood grid against the uniform grid) and writes\n"
           "CSV; progress and messages go to stderr. Exit 0 on success, 1 on a run failure\n"
           "(or when no row at all could be produced; stress: also when a row fails), 2 on a\n"
           "usage error.\n"
           "\n"
           "Commands:\n");
    bench_print_commands();
    printf(
        "\n"
        "Common options (sweep, pareto, skip, stress, track unless said):\n"
        "  --device SPEC       device index, or a case-insensitive part of its platform or\n"
        "                      device name (default: $NGRID_DEVICE, else the first GPU,\n"
        "                      else the first device; see 'ngrid-bench devices')\n"
        "  --dims 2|3          dimensions (default 3; stress: both unless given)\n"
        "  --scene NAME        paper|random|clustered|dam (default paper; sweep, pareto, track)\n"
        "  --box scaled|fixed  scaled (default): the box grows with the count so that every\n"
        "                      scene fills the same share of it at every N: [-b, b] per axis,\n"
        "                      b = s * 2R with s the smallest integer with s^dims >= N (the\n"
        "                      paper block's side; R the particle radius, 1/64 in 3D, 1/512\n"
        "                      in 2D), so the paper block fills 1/8 of the box in 3D (1/4 in\n"
        "                      2D) as at 32,768 in [-1, 1]^3; the collider scales by b; the\n"
        "                      other scenes use the paper scene's box. fixed: the [-1, 1] box\n"
        "                      of the NVIDIA sample\n"
        "  --steps N           timed steps per row, each waited for (default %d; track: the\n"
        "                      run's steps, default %d; not stress)\n"
        "  --warmup N          untimed steps before them (default %d: the timed window is\n"
        "                      the paper block's collapse, its kinetic energy near its peak\n"
        "                      at every count in the scaled box; not stress, track)\n"
        "  --tail N            untimed steps after them, still sampled (default %d: the run\n"
        "                      ends at step 500, the pile settled; sweep, pareto, skip)\n"
        "  --sample-every K    steps between samples of the exact comparison over the whole\n"
        "                      run, warm-up included (default %d; stress: see below). Samples\n"
        "                      are taken between steps, outside the timed window\n"
        "  --seed N            scene seed (default 1)\n"
        "  --integrator NAME   euler|symplectic|verlet|position (default euler, the paper's;\n"
        "                      stress: all four unless given; pareto: the others get rows\n"
        "                      of their own on the defaults and the uniform grid)\n"
        "  --csv PATH          where the CSV goes; - is stdout (default -; also for devices)\n"
        "  -q, --quiet         no progress on stderr (warnings and errors still print)\n"
        "  -h, --help          this text\n"
        "  --version           bench and library versions\n"
        "\n",
        DEFAULT_STEPS, DEFAULT_TRACK_STEPS, DEFAULT_WARMUP, DEFAULT_TAIL, DEFAULT_SAMPLE_EVERY);
    printf(
        "Neighborhood-grid options (sweep, skip, stress, track; pareto: --lattice only):\n"
        "  --radius R          a fixed radius r, 1..8 (sets the recall target 0 unless\n"
        "                      --recall-target is given). Default: the library's (r = 2 to\n"
        "                      start, adapted to its recall target); the paper's Table 1 used 4\n"
        "  --recall-target X   NGRID_PARAM_RECALL_TARGET, 0..1: the estimated recall the\n"
        "                      library keeps by adapting r (0: a fixed r; default: the\n"
        "                      library's, 0.99)\n"
        "  --lattice L         auto|cubic: NGRID_PARAM_LATTICE (default: the library's, auto)\n"
        "  --sort S            full|incremental (default full, the paper's)\n"
        "  --passes K          odd-even passes per axis per step with --sort incremental\n"
        "                      (default 1)\n"
        "\n"
        "sweep options:\n"
        "  --counts A,B,...    particle counts (default 1024,2048,...,262144)\n"
        "  --method M          ng|ug|brute|both (default both: ng and ug)\n"
        "  --table1            write the paper's Table 1 instead: particles,uniform_grid_ms,\n"
        "                      neighborhood_grid_ms,speedup,contact_recall, then the\n"
        "                      neighborhood grid's recall_min,recall_mean,penetration_max,\n"
        "                      force_error_mean,samples, and box,radius_cells,recall_target,\n"
        "                      radius_chosen,fallback_steps,ug_penetration_max. Runs ug once\n"
        "                      per count and ng twice, one row each: at the options' setting\n"
        "                      (the library's defaults) and at the paper's fixed r = 4; with\n"
        "                      --radius only at that radius\n"
        "  Long-format columns (sweep, pareto) end, after the subcommand's own, with the\n"
        "  run-long ones: recall_min,recall_mean (contact recall over the samples where it is\n"
        "  defined, i.e. the state has contacts), penetration_max (R), force_error_mean,\n"
        "  samples (the count recall_min/mean are over), box, radius_chosen (NG_RADIUS at the\n"
        "  end), fallback_steps (steps the library ran its exact fallback), recall_target,\n"
        "  lattice (read back from the sim; '-' without a lattice), warmup, tail, sample_every,\n"
        "  box_half (b), scene_fill (the scene's bounding box over the box, by volume, at the\n"
        "  start), ke_timed_start,ke_timed_end (kinetic energy at the timed window's ends:\n"
        "  is it moving?), ms_sample (mean wall ms of one sample: what the exact comparison\n"
        "  costs, kept out of ms_step_*), window_chosen (the window's radius per lattice\n"
        "  axis at the end, XxYxZ; radius_chosen is the largest).\n"
        "\n"
        "pareto options:\n"
        "  --particles N       particle count (default %u)\n"
        "  Rows: the exact uniform grid; r = 1..6 x {full, incremental passes 1, 2} at a\n"
        "  fixed radius (recall target 0); the library's defaults (recall_target 0.99 and\n"
        "  an adaptive radius in the row; label 'r=default'). pareto sets method, radius,\n"
        "  sort, passes and recall target itself, so --method, --radius, --sort, --passes\n"
        "  and --recall-target are refused; its columns are sweep's, then\n"
        "  energy_drift,max_penetration over the timed steps, then the run-long ones.\n"
        "  Read its frontier by recall_min.\n"
        "\n"
        "track options:\n"
        "  --particles N       particle count (default %u)\n"
        "  --method M          ng|ug|brute|both (default both), one run each\n"
        "  One row per sampled step (0, every --sample-every, the last): format_version,\n"
        "  lib_version,device,scene,dims,method,particles,radius_cells,sort,passes,\n"
        "  integrator,box, then step,recall,penetration,kinetic_energy,ms_step (mean wall\n"
        "  ms per step, each drained, since the previous sample; empty at step 0),\n"
        "  recall_estimate (the library's own, empty before its first check),radius (in\n"
        "  use: the window's largest),fallback_steps,recall_target,lattice,window (the\n"
        "  window's radius per axis, XxYxZ).\n"
        "\n",
        DEFAULT_PARETO_PARTICLES, DEFAULT_TRACK_PARTICLES);
    printf("skip options:\n"
           "  --particles N       particle count (default 65536)\n"
           "  --radius R, --recall-target X, --lattice L   as for sweep\n"
           "  --passes K          the settled pile's incremental passes (default 1)\n"
           "  --dims N            dims of every case but 2d_vs_3d (always 2D against 3D)\n"
           "  Columns: case,particles,ms_generic,ms_specialized,speedup,identical, then\n"
           "  ms_organize_generic,ms_organize_specialized (device ms of the organize phase),\n"
           "  recall_generic,recall_specialized, compare (the rule identical follows),\n"
           "  max_abs_diff (largest |difference| of the final positions and velocities), detail,\n"
           "  recall_min_generic,recall_min_specialized,penetration_max_generic,\n"
           "  penetration_max_specialized (run-long, as sweep's), samples, box.\n"
           "  speedup = ms_generic / ms_specialized. All cases run the neighborhood grid, timed\n"
           "  as sweep times them (warm-up untimed, median wall ms per drained step).\n"
           "  Cases:\n"
           "    all_on, no_gravity, no_walls (NGRID_PARAM_WALLS 0, an open box), no_collider\n"
           "    (collider radius 0), pure_spring (damping and shear 0), minimal (no gravity,\n"
           "    collider, damping, shear): the paper scene in --dims, generic kernels\n"
           "    (NGRID_PARAM_SPECIALIZE 0) against specialized ones (1); identical: the final\n"
           "    states bitwise equal.\n"
           "    2d_vs_3d: the 2D paper scene run as dims=2 (ms_specialized) and embedded in a\n"
           "    dims=3 sim at z = 0 with gravity and collider z 0 and the 2D radius\n"
           "    (ms_generic); identical: x,y bitwise equal and z exactly 0 at the end.\n"
           "    settled_pile: the paper scene stepped on the exact uniform grid until its\n"
           "    kinetic energy is below 1e-3 of its peak (at most 2000 steps), that state\n"
           "    written to both runs: full sort (ms_generic) against the incremental sort\n"
           "    (ms_specialized).\n"
           "    dam_incremental_1, _2: the dam collapse with the full sort (ms_generic) against\n"
           "    the incremental sort with 1 and 2 passes (ms_specialized), timed after at least\n"
           "    150 untimed steps so the timed steps fall in the collapse.\n"
           "    The sort cases are identical \"within recall\": yes when the contact recalls\n"
           "    at the end of the timed steps differ by at most 0.005 (two sorts may reach\n"
           "    different, equally sorted lattices, so their states need not be bitwise equal).\n"
           "  A closing line on stderr gives the best and median speedup of the feature cases\n"
           "  and the pile's incremental organize time as a share of the full sort's.\n"
           "\n");
    printf("stress options:\n"
           "  --particles N       particle count (default %u; coincident uses at most 1024)\n"
           "  --method M          ng|ug|brute for the physics scenarios (default ug: exact, so\n"
           "                      that a failure is the integrator's, not a missed contact's);\n"
           "                      dam_incremental always runs ng\n"
           "  --radius R, --sort S, --passes K   the neighborhood grid's, as for sweep\n"
           "                      (dam_incremental's incremental sort uses --passes)\n"
           "  --long-steps N      long_run steps (default %d, as the stability issue asks)\n"
           "  --sweep-steps N     steps per dt_sweep trial (default %d)\n"
           "  --sample-every N    steps between samples of the metrics (default %d: every\n"
           "                      criterion at every step; a larger N runs faster but can\n"
           "                      miss a peak between samples)\n"
           "  --scenarios A,B     run only these scenarios (default all)\n"
           "  Columns: scenario,integrator,dims,particles,steps,time_step,result,nonfinite,\n"
           "  escaped,max_penetration,energy_drift,detail, then method,radius_cells,sort,passes.\n"
           "  nonfinite, escaped (particles outside the box) and max_penetration (R) are the\n"
           "  largest sampled, energy_drift = (E_end - E_0) / |E_0| (total energy, unit masses).\n"
           "  Metrics are sampled at step 0, every --sample-every steps and at the end; every\n"
           "  row requires 0 non-finite and 0 escaped at every sample. Physics: EULER takes the\n"
           "  library's impulse-form defaults (spring 0.5, damping 0.02, shear 0.1 at dt 0.5);\n"
           "  SYMPLECTIC, VERLET and POSITION the same physics in physical units, those\n"
           "  values / 0.5 (spring 1, damping 0.04, shear 0.2; the header's mapping). dt_sweep\n"
           "  keeps that\n"
           "  physics at every dt: the physical integrators keep their values and EULER gets\n"
           "  them times dt, so all three integrate the same system.\n"
           "  Scenarios (rows per dims, and per integrator except the last two):\n",
           DEFAULT_STRESS_PARTICLES, DEFAULT_LONG_STEPS, DEFAULT_SWEEP_STEPS,
           DEFAULT_STRESS_SAMPLE_EVERY);
    fputs(""
          "    long_run        paper scene, --long-steps steps: penetration < 0.5 R (position:\n"
          "                    < 0.1 R) and total energy <= E_0 + 1% of |E_0| at every sample\n"
          "    dt_sweep        paper scene, dt = 0.125 * sqrt(2)^k up to 4, ascending, until\n"
          "                    the first unstable one, then 3 geometric bisections between the\n"
          "                    last stable and the first unstable dt (to ~4%); stable:\n"
          "                    --sweep-steps steps, penetration < 1 R; time_step = the largest\n"
          "                    stable dt; pass when that is >= 0.5, the default (position: and\n"
          "                    >= 2x euler's); detail lists the series\n"
          "    coincident      1,024 particles at the box centre, gravity off (so that it judges\n"
          "                    the separation, not a pile's weight), 1,000 steps: separated\n"
          "                    (penetration < 1 R) at some sample within them\n"
          "    compression     paper scene with R set so its lattice just fills the final box;\n"
          "                    the box closes linearly to half its width over 2,000 steps\n"
          "    injection       random scene at 5 x 2R/dt, even ids toward their nearest wall,\n"
          "                    odd ids toward the centre, 1,000 steps (position: penetration\n"
          "                    < 0.25 R)\n"
          "    dam_incremental the dam on ng with the incremental sort beside the full sort,\n"
          "                    1,000 steps: recall within 0.005 of the full sort's at every\n"
          "                    sample; when it falls behind, detail says how many passes\n"
          "                    (doubling, up to 16) keep up (position: penetration < 0.25 R)\n"
          "    nan_state       NaN/+Inf in pos, -Inf/NaN in vel: each write_state rejected with\n"
          "                    INVALID_ARG, read_state bitwise unchanged, and 10 steps later\n"
          "                    equal to a sim that got no bad write\n"
          "    param_bounds    every parameter just outside ngrid_param_bounds (integers lo-1,\n"
          "                    hi+1; floats the next double outside, NaN, +-Inf), the wrong kind,\n"
          "                    unknown parameters, a box no wider than 2R: each INVALID_ARG with\n"
          "                    the value unchanged\n"
          "\n",
          stdout);
    printf("roofline options (also --device, --csv, -q):\n"
           "  --mib N             MiB per triad buffer (default %d; three buffers)\n"
           "  --steps N, --warmup N   timed and untimed launches per kernel (default %d, %d)\n"
           "  Columns: device,kernel,work,ms_median,gb_per_s,gflop_per_s. stream_triad_float4:\n"
           "  a[i] = b[i] + s * c[i] over float4 buffers, work = bytes moved (3 x the buffer,\n"
           "  write-allocate traffic not counted). fma_float8: 8 independent float8 a*b+c\n"
           "  chains (FP contraction on) per work-item, compute units x 1024 work-items,\n"
           "  work = flops (2 per multiply-add). ms_median: median event time of one launch;\n"
           "  GB/s and GFLOP/s are 1e9 per second.\n"
           "\n",
           DEFAULT_ROOFLINE_MIB, DEFAULT_ROOFLINE_STEPS, DEFAULT_ROOFLINE_WARMUP);
    printf("Times are wall ms per step with the queue drained (median and min over the timed\n"
           "steps, which follow --warmup untimed ones) and device phase medians.\n"
           "contact_recall and force_rel_error are measured against the exact method at the\n"
           "end of the timed steps; the run-long columns over samples every --sample-every\n"
           "steps of the whole run (each an exact search, never timed). Exact methods give\n"
           "recall 1. A method or metric this library build does not support is reported on\n"
           "stderr; its rows are left out, its fields empty.\n"
           "\n"
           "Examples:\n"
           "  ngrid-bench devices\n"
           "  ngrid-bench sweep --csv sweep.csv\n"
           "  ngrid-bench sweep --table1 --csv table1.csv  # library defaults and r = 4\n"
           "  ngrid-bench sweep --box fixed --radius 4  # the paper's box and radius\n"
           "  ngrid-bench pareto --particles 65536 --csv pareto.csv\n"
           "  ngrid-bench track --particles 32768 --csv track.csv\n"
           "  ngrid-bench skip --csv skip.csv\n"
           "  ngrid-bench stress --csv stress.csv       # exit 1 if a row fails\n"
           "  ngrid-bench roofline --csv roofline.csv\n");
}
