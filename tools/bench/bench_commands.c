/* ngrid-bench: the subcommand table, the one place that lists them (the
 * dispatch, the usage errors and --help all read it). A new subcommand is
 * one file (bench_<name>.c: its run, help and defaults) and one row here. */
#include "bench.h"

#include <stdio.h>
#include <string.h>

#define OPT(id) BENCH_OPT_BIT(BENCH_OPT_##id)

/* What the commands share: every one writes a CSV; every one that runs sims
 * opens a device and sets the scene up alike; the timed ones time a window
 * between an untimed warm-up and tail; the neighborhood grid's own. */
#define OPTS_ANY (OPT(CSV) | OPT(QUIET) | OPT(HELP) | OPT(VERSION))
#define OPTS_RUNS                                                                                  \
    (OPTS_ANY | OPT(DEVICE) | OPT(DIMS) | OPT(SEED) | OPT(BOX) | OPT(INTEGRATOR) | OPT(LATTICE) |  \
     OPT(SAMPLE_EVERY) | OPT(MAX_SUBSTEPS))
#define OPTS_TIMED (OPT(STEPS) | OPT(WARMUP) | OPT(TAIL))
#define OPTS_NG (OPT(RADIUS) | OPT(SORT) | OPT(PASSES) | OPT(RECALL_TARGET))

/* An option a command would silently ignore is refused instead: pareto
 * sweeps radius, sort and passes itself and runs its own methods; skip's
 * cases set scene, method and sort; stress's scenarios set scene and step
 * counts; track has no warm-up (every step is tracked). */
static const bench_command commands[] = {
    {"devices",
     "list the OpenCL devices (index, platform, device, type, compute units,\n"
     "            global memory)",
     bench_devices_main, NULL, OPTS_ANY, NULL},
    {"sweep",
     "step time and run-long accuracy over particle counts, one row per\n"
     "            (method, count); --table1 the paper's Table 1",
     bench_sweep_main, bench_sweep_help,
     OPTS_RUNS | OPTS_TIMED | OPTS_NG | OPT(SCENE) | OPT(METHOD) | OPT(TABLE1) | OPT(COUNTS), NULL},
    {"pareto",
     "step time against run-long error at one count: radius 1..6 x {full,\n"
     "            incremental passes 1, 2} at a fixed radius, the library's defaults,\n"
     "            and the exact uniform grid as reference",
     bench_pareto_main, bench_pareto_help, OPTS_RUNS | OPTS_TIMED | OPT(SCENE) | OPT(PARTICLES),
     NULL},
    {"skip",
     "what skipping buys: each case's step time on the unskipped and on the\n"
     "            skipping path, from the same state, and whether both end alike",
     bench_skip_main, bench_skip_help,
     OPTS_RUNS | OPTS_TIMED | OPT(RADIUS) | OPT(PASSES) | OPT(RECALL_TARGET) | OPT(PARTICLES),
     NULL},
    {"stress",
     "numerical stability and bad input: one pass/fail row per scenario,\n"
     "            integrator and dimension",
     bench_stress_main, bench_stress_help,
     OPTS_RUNS | OPTS_NG | OPT(METHOD) | OPT(PARTICLES) | OPT(LONG_STEPS) | OPT(SWEEP_STEPS) |
         OPT(SCENARIOS),
     bench_stress_defaults},
    {"roofline",
     "this device's ceilings: a streaming kernel's GB/s and an arithmetic\n"
     "            kernel's GFLOP/s",
     bench_roofline_main, bench_roofline_help,
     OPTS_ANY | OPT(DEVICE) | OPT(STEPS) | OPT(WARMUP) | OPT(MIB), bench_roofline_defaults},
    {"track",
     "accuracy over time: one row per sampled step of one run per method\n"
     "            (recall, penetration, kinetic energy, ms/step)",
     bench_track_main, bench_track_help,
     OPTS_RUNS | OPTS_NG | OPT(SCENE) | OPT(STEPS) | OPT(METHOD) | OPT(PARTICLES),
     bench_track_defaults},
};

#define COMMAND_COUNT (int)(sizeof(commands) / sizeof(commands[0]))

const bench_command *bench_command_lookup(const char *name) {
    int i;
    for (i = 0; i < COMMAND_COUNT; i++)
        if (strcmp(commands[i].name, name) == 0) return &commands[i];
    return NULL;
}

const char *bench_command_list(void) {
    static char list[128];
    size_t used = 0;
    int i;
    if (list[0]) return list;
    for (i = 0; i < COMMAND_COUNT; i++) {
        const char *sep = i == 0 ? "" : i == COMMAND_COUNT - 1 ? " or " : ", ";
        used += (size_t)snprintf(list + used, sizeof(list) - used, "%s%s", sep, commands[i].name);
        if (used >= sizeof(list)) break;
    }
    return list;
}

void bench_print_commands(void) {
    int i;
    for (i = 0; i < COMMAND_COUNT; i++)
        printf("  %-9s %s\n", commands[i].name, commands[i].summary);
}

void bench_print_command_help(void) {
    int i;
    for (i = 0; i < COMMAND_COUNT; i++)
        if (commands[i].help) commands[i].help();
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
        "  --max-substeps K    POSITION's NGRID_PARAM_MAX_SUBSTEPS, 1..256 (default: the\n"
        "                      library's, 16): most substeps a fast step is split into\n"
        "  --csv PATH          where the CSV goes; - is stdout (default -; also for devices)\n"
        "  -q, --quiet         no progress on stderr (warnings and errors still print)\n"
        "  -h, --help          this text\n"
        "  --version           bench and library versions\n"
        "\n",
        BENCH_DEFAULT_STEPS, BENCH_DEFAULT_TRACK_STEPS, BENCH_DEFAULT_WARMUP, BENCH_DEFAULT_TAIL,
        BENCH_DEFAULT_SAMPLE_EVERY);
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
        "\n");
    bench_print_command_help();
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
