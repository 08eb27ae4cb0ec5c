/* ngrid-bench sweep: step time and accuracy over particle counts, in long
 * form, or the paper's Table 1 in wide form (--table1). */
#include "bench.h"

#include <string.h>

const char bench_sweep_columns[] =
    "format_version,lib_version,device,scene,dims,method,particles,radius_cells,sort,passes,"
    "integrator,steps,ms_step_median,ms_step_min,ms_organize,ms_gather,ms_integrate,"
    "contact_recall,force_rel_error,contacts_per_particle";

static const char table1_columns[] =
    "particles,uniform_grid_ms,neighborhood_grid_ms,speedup,contact_recall";

void bench_metric_field(bench_csv *w, const bench_metric *m, int digits) {
    if (m->status == NGRID_OK)
        bench_csv_real(w, m->value, digits);
    else
        bench_csv_empty(w);
}

void bench_sweep_fields(bench_session *s, const bench_config *cfg, const bench_result *res) {
    bench_csv *w = &s->csv;
    int lattice = bench_method_has_lattice(cfg->method), k;
    bench_csv_int(w, BENCH_FORMAT_VERSION);
    bench_csv_token(w, ngrid_version_string());
    bench_csv_text(w, ngrid_context_device_name(s->ctx));
    bench_csv_token(w, bench_scene_name(cfg->scene));
    bench_csv_int(w, cfg->dims);
    bench_csv_token(w, bench_method_name(cfg->method));
    bench_csv_int(w, cfg->particles);
    if (lattice)
        bench_csv_int(w, cfg->radius);
    else
        bench_csv_token(w, "-");
    bench_csv_token(w, lattice ? bench_sort_name(cfg->sort) : "-");
    /* Passes only mean something to the incremental sort. */
    if (lattice && cfg->sort == NGRID_SORT_INCREMENTAL)
        bench_csv_int(w, cfg->passes);
    else
        bench_csv_token(w, "-");
    bench_csv_token(w, bench_integrator_name(cfg->integrator));
    bench_csv_int(w, cfg->steps);
    bench_csv_real(w, res->ms_step_median, BENCH_DIGITS);
    bench_csv_real(w, res->ms_step_min, BENCH_DIGITS);
    for (k = 0; k < BENCH_PHASE_COUNT; k++)
        bench_metric_field(w, &res->ms_phase[k], BENCH_DIGITS);
    bench_metric_field(w, &res->contact_recall, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &res->force_rel_error, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &res->contacts_per_particle, BENCH_DIGITS);
}

static int run_one(bench_session *s, const bench_config *cfg, bench_result *res) {
    char label[96];
    bench_config_label(cfg, 0, label, sizeof(label));
    return bench_run(s, cfg, label, res);
}

static void long_rows(bench_session *s, const bench_options *opt, uint32_t particles) {
    int m;
    for (m = 0; m < opt->method_count; m++) {
        bench_config cfg = bench_config_from_options(opt, opt->methods[m], particles);
        bench_result res;
        if (run_one(s, &cfg, &res) != BENCH_RUN_OK) continue;
        bench_sweep_fields(s, &cfg, &res);
        bench_csv_end_row(&s->csv);
        s->rows_written++;
    }
}

/* One Table 1 row; a method that could not run leaves its fields (and the
 * speedup) empty. */
static void table1_row(bench_session *s, const bench_options *opt, uint32_t particles) {
    bench_config ug = bench_config_from_options(opt, NGRID_METHOD_UNIFORM_GRID, particles);
    bench_config ng = bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, particles);
    bench_result ug_res, ng_res;
    int ug_ok = run_one(s, &ug, &ug_res) == BENCH_RUN_OK;
    int ng_ok = run_one(s, &ng, &ng_res) == BENCH_RUN_OK;
    bench_csv *w = &s->csv;

    if (!ug_ok && !ng_ok) return;
    bench_csv_int(w, particles);
    if (ug_ok)
        bench_csv_real(w, ug_res.ms_step_median, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    if (ng_ok)
        bench_csv_real(w, ng_res.ms_step_median, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    if (ug_ok && ng_ok)
        bench_csv_real(w, ug_res.ms_step_median / ng_res.ms_step_median, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    if (ng_ok)
        bench_metric_field(w, &ng_res.contact_recall, BENCH_ERROR_DIGITS);
    else
        bench_csv_empty(w);
    bench_csv_end_row(w);
    s->rows_written++;
}

int bench_sweep_main(const bench_options *opt) {
    static const int table1_methods[] = {NGRID_METHOD_UNIFORM_GRID, NGRID_METHOD_NEIGHBORHOOD_GRID};
    const int *methods = opt->table1 ? table1_methods : opt->methods;
    const int method_count = opt->table1 ? 2 : opt->method_count;
    bench_session s;
    double work = 0.0;
    int c, m;

    if (bench_session_open(&s, opt) != 0) return 1;
    for (c = 0; c < opt->count_count; c++) {
        for (m = 0; m < method_count; m++) {
            bench_config cfg = bench_config_from_options(opt, methods[m], opt->counts[c]);
            work += bench_config_work(&cfg);
        }
    }
    bench_progress_begin(&s.progress, opt->quiet, opt->count_count * method_count, work);
    bench_csv_header(&s.csv, opt->table1 ? table1_columns : bench_sweep_columns);
    for (c = 0; c < opt->count_count; c++) {
        if (opt->table1)
            table1_row(&s, opt, opt->counts[c]);
        else
            long_rows(&s, opt, opt->counts[c]);
    }
    return bench_session_close(&s);
}
