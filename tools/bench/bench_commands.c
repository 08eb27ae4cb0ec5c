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
     OPT(SAMPLE_EVERY))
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
