/* ngrid-bench: the subcommand table, the one place that lists them (the
 * dispatch, the usage errors and --help all read it). */
#include "bench.h"

#include <stdio.h>
#include <string.h>

typedef struct bench_command {
    const char *name;
    int (*run)(const bench_options *opt);
    const char *summary; /* --help's text, continuation lines indented 12 */
} bench_command;

/* Indexed by BENCH_CMD_*. */
static const bench_command commands[BENCH_CMD_COUNT] = {
    {"devices", bench_devices_main,
     "list the OpenCL devices (index, platform, device, type, compute units,\n"
     "            global memory)"},
    {"sweep", bench_sweep_main,
     "step time and run-long accuracy over particle counts, one row per\n"
     "            (method, count); --table1 the paper's Table 1"},
    {"pareto", bench_pareto_main,
     "step time against run-long error at one count: radius 1..6 x {full,\n"
     "            incremental passes 1, 2} at a fixed radius, the library's defaults,\n"
     "            and the exact uniform grid as reference"},
    {"skip", bench_skip_main,
     "what skipping buys: each case's step time on the unskipped and on the\n"
     "            skipping path, from the same state, and whether both end alike"},
    {"stress", bench_stress_main,
     "numerical stability and bad input: one pass/fail row per scenario,\n"
     "            integrator and dimension"},
    {"roofline", bench_roofline_main,
     "this device's ceilings: a streaming kernel's GB/s and an arithmetic\n"
     "            kernel's GFLOP/s"},
    {"track", bench_track_main,
     "accuracy over time: one row per sampled step of one run per method\n"
     "            (recall, penetration, kinetic energy, ms/step)"},
};

const char *bench_command_name(int command) {
    return command >= 0 && command < BENCH_CMD_COUNT ? commands[command].name : "?";
}

int bench_command_lookup(const char *name) {
    int i;
    for (i = 0; i < BENCH_CMD_COUNT; i++)
        if (strcmp(commands[i].name, name) == 0) return i;
    return -1;
}

const char *bench_command_list(void) {
    static char list[128];
    size_t used = 0;
    int i;
    if (list[0]) return list;
    for (i = 0; i < BENCH_CMD_COUNT; i++) {
        const char *sep = i == 0 ? "" : i == BENCH_CMD_COUNT - 1 ? " or " : ", ";
        used += (size_t)snprintf(list + used, sizeof(list) - used, "%s%s", sep, commands[i].name);
        if (used >= sizeof(list)) break;
    }
    return list;
}

void bench_print_commands(void) {
    int i;
    for (i = 0; i < BENCH_CMD_COUNT; i++)
        printf("  %-9s %s\n", commands[i].name, commands[i].summary);
}

int bench_command_run(int command, const bench_options *opt) { return commands[command].run(opt); }
