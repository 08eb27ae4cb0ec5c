/* ngrid-bench pareto: step time against run-long error at one particle
 * count, over the neighborhood grid's radius and sort schedule at a fixed
 * radius, the library's own defaults (its adaptive radius), and the exact
 * uniform grid as the reference row; then both of the last under each
 * other integrator (NGRID_INTEGRATOR_POSITION's cost beside its error). */
#include "bench.h"

#include <stdio.h>

#define PARETO_MIN_RADIUS 1
#define PARETO_MAX_RADIUS 6
/* The integrators the last rows compare (each one the options did not pick). */
static const int pareto_integrators[] = {NGRID_INTEGRATOR_EULER, NGRID_INTEGRATOR_SYMPLECTIC_EULER,
                                         NGRID_INTEGRATOR_VERLET, NGRID_INTEGRATOR_POSITION};
#define PARETO_INTEGRATORS ((int)(sizeof pareto_integrators / sizeof pareto_integrators[0]))
#define PARETO_ROWS (2 + 3 * (PARETO_MAX_RADIUS - PARETO_MIN_RADIUS + 1) + 2 * PARETO_INTEGRATORS)

static const char pareto_extra_columns[] = ",energy_drift,max_penetration";

/* The reference row first, then for each radius (recall target 0: fixed):
 * full, incremental 1, 2; last, the library's defaults (no radius, recall
 * target or lattice set; the full sort), told apart by its recall_target. */
static int pareto_configs(const bench_options *opt, bench_config *cfgs) {
    static const int sorts[3] = {NGRID_SORT_FULL, NGRID_SORT_INCREMENTAL, NGRID_SORT_INCREMENTAL};
    static const int passes[3] = {1, 1, 2};
    int n = 0, r, k;
    cfgs[n++] = bench_config_from_options(opt, NGRID_METHOD_UNIFORM_GRID, opt->particles);
    for (r = PARETO_MIN_RADIUS; r <= PARETO_MAX_RADIUS; r++) {
        for (k = 0; k < 3; k++) {
            bench_config *c = &cfgs[n++];
            *c = bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, opt->particles);
            c->radius = r;
            c->set_radius = 1;
            c->recall_target = 0.0;
            c->target_implied = 1;
            c->sort = sorts[k];
            c->passes = passes[k];
        }
    }
    /* The library's own setting, lattice shape included even under --lattice. */
    cfgs[n] = bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, opt->particles);
    cfgs[n].lattice = 0;
    n++;
    /* The other integrators beside it, on the library's setting and on the
     * exact reference: their cost against their penetration (the contact
     * parameters as given, as --integrator does). */
    for (k = 0; k < PARETO_INTEGRATORS; k++) {
        if (pareto_integrators[k] == opt->integrator) continue;
        cfgs[n] = bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, opt->particles);
        cfgs[n].lattice = 0;
        cfgs[n++].integrator = pareto_integrators[k];
        cfgs[n] = bench_config_from_options(opt, NGRID_METHOD_UNIFORM_GRID, opt->particles);
        cfgs[n++].integrator = pareto_integrators[k];
    }
    for (k = 0; k < n; k++)
        cfgs[k].energy = 1;
    return n;
}

int bench_pareto_main(const bench_options *opt) {
    bench_config cfgs[PARETO_ROWS];
    bench_session s;
    double work = 0.0;
    int n = pareto_configs(opt, cfgs), i;
    char header[1024];

    if (bench_session_open(&s, opt) != 0) return 1;
    for (i = 0; i < n; i++)
        work += bench_config_work(&cfgs[i]);
    bench_progress_begin(&s.progress, opt->quiet, n, work);
    snprintf(header, sizeof(header), "%s%s%s", bench_sweep_columns, pareto_extra_columns,
             bench_run_long_columns);
    bench_csv_header(&s.csv, header);
    for (i = 0; i < n; i++) {
        bench_result res;
        char label[96];
        bench_config_label(&cfgs[i], 1, label, sizeof(label));
        if (bench_run(&s, &cfgs[i], label, &res) != BENCH_RUN_OK) continue;
        bench_sweep_fields(&s, &cfgs[i], &res);
        bench_metric_field(&s.csv, &res.energy_drift, BENCH_ERROR_DIGITS);
        bench_metric_field(&s.csv, &res.max_penetration, BENCH_ERROR_DIGITS);
        bench_run_long_fields(&s, &cfgs[i], &res);
        bench_csv_end_row(&s.csv);
        s.rows_written++;
    }
    return bench_session_close(&s);
}

/* Its section of --help. */
void bench_pareto_help(void) {
    printf("pareto options:\n"
           "  --particles N       particle count (default %u)\n"
           "  Rows: the exact uniform grid; r = 1..6 x {full, incremental passes 1, 2} at a\n"
           "  fixed radius (recall target 0); the library's defaults (recall_target 0.99 and\n"
           "  an adaptive radius in the row; label 'r=default'). pareto sets method, radius,\n"
           "  sort, passes and recall target itself, so --method, --radius, --sort, --passes\n"
           "  and --recall-target are refused; its columns are sweep's, then\n"
           "  energy_drift,max_penetration over the timed steps, then the run-long ones.\n"
           "  Read its frontier by recall_min.\n"
           "\n",
           BENCH_DEFAULT_PARETO_PARTICLES);
}
