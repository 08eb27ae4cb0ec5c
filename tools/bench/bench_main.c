/* ngrid-bench: the command line benchmarker of ngrid (its CLI and CSV: --help).
 * Uses only the public header, as any user would. */
#include "bench.h"

#include <locale.h>
#include <stdio.h>
#include <string.h>

static void print_version(void) {
    printf("ngrid-bench %s (library %s)\n", NGRID_VERSION_STRING, ngrid_version_string());
}

int main(int argc, char **argv) {
    bench_options opt;
    const bench_command *command;

    /* Numbers in the CSV are read by machines: never a decimal comma, even
     * if something in the process changes the locale. */
    setlocale(LC_ALL, "C");

    if (argc < 2) return bench_usage_error("missing command: %s", bench_command_list());
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
        bench_print_help();
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        print_version();
        return 0;
    }
    command = bench_command_lookup(argv[1]);
    if (!command) {
        if (argv[1][0] == '-')
            return bench_usage_error("expected a command before option '%s'", argv[1]);
        return bench_usage_error("unknown command '%s': expected %s", argv[1],
                                 bench_command_list());
    }
    switch (bench_options_parse(command, argc - 2, argv + 2, &opt)) {
    case BENCH_PARSE_HELP: bench_print_help(); return 0;
    case BENCH_PARSE_VERSION: print_version(); return 0;
    case BENCH_PARSE_USAGE: return 2;
    default: break;
    }
    return command->run(&opt);
}
