/* ngrid-bench sweep: step time and accuracy over particle counts, in long
 * form, or the paper's Table 1 in wide form (--table1). */
#include "bench.h"

#include "scene_box.h"
#include "tool_names.h"

#include <stdio.h>
#include <string.h>

const char bench_sweep_columns[] =
    "format_version,lib_version,device,scene,dims,method,particles,radius_cells,sort,passes,"
    "integrator,steps,ms_step_median,ms_step_min,ms_organize,ms_gather,ms_integrate,"
    "contact_recall,force_rel_error,contacts_per_particle";

/* The paper's own columns, then the run-long ones of the neighborhood grid's
 * row (and the exact grid's penetration beside them). */
static const char table1_columns[] =
    "particles,uniform_grid_ms,neighborhood_grid_ms,speedup,contact_recall,recall_min,"
    "recall_mean,penetration_max,force_error_mean,samples,box,radius_cells,recall_target,"
    "radius_chosen,fallback_steps,ug_penetration_max";

/* The paper ran its Table 1 at this radius. */
#define TABLE1_PAPER_RADIUS 4

/* Appended in format_version 2, after any subcommand columns (append-only). */
const char bench_run_long_columns[] =
    ",recall_min,recall_mean,penetration_max,force_error_mean,samples,box,radius_chosen,"
    "fallback_steps,recall_target,lattice,warmup,tail,sample_every,box_half,scene_fill,"
    "ke_timed_start,ke_timed_end,ms_sample,window_chosen";

void bench_metric_field(bench_csv *w, const bench_metric *m, int digits) {
    if (m->status == NGRID_OK)
        bench_csv_real(w, m->value, digits);
    else
        bench_csv_empty(w);
}

void bench_lattice_field(bench_csv *w, int method, const bench_metric *m, int digits) {
    if (!bench_method_has_lattice(method))
        bench_csv_token(w, "-");
    else
        bench_metric_field(w, m, digits);
}

void bench_lattice_shape_field(bench_csv *w, int method, const bench_metric *lattice) {
    if (!bench_method_has_lattice(method))
        bench_csv_token(w, "-");
    else if (lattice->status == NGRID_OK)
        bench_csv_token(w, tool_lattice_name((int)lattice->value));
    else
        bench_csv_empty(w);
}

void bench_window_field(bench_csv *w, int method, const bench_window *window) {
    char text[48];
    if (!bench_method_has_lattice(method)) {
        bench_csv_token(w, "-");
    } else if (window->status == NGRID_OK) {
        snprintf(text, sizeof text, "%ux%ux%u", (unsigned)window->radius[0],
                 (unsigned)window->radius[1], (unsigned)window->radius[2]);
        bench_csv_token(w, text);
    } else {
        bench_csv_empty(w);
    }
}

void bench_run_long_fields(bench_session *s, const bench_config *cfg, const bench_result *res) {
    bench_csv *w = &s->csv;
    bench_metric_field(w, &res->recall_min, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &res->recall_mean, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &res->penetration_max, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &res->force_error_mean, BENCH_ERROR_DIGITS);
    bench_csv_int(w, res->samples);
    bench_csv_token(w, scene_box_name(cfg->box));
    bench_lattice_field(w, cfg->method, &res->radius_chosen, BENCH_DIGITS);
    bench_lattice_field(w, cfg->method, &res->fallback_steps, BENCH_DIGITS);
    bench_lattice_field(w, cfg->method, &res->recall_target, BENCH_DIGITS);
    bench_lattice_shape_field(w, cfg->method, &res->lattice);
    bench_csv_int(w, cfg->warmup);
    bench_csv_int(w, cfg->tail);
    bench_csv_int(w, cfg->sample_every);
    bench_csv_real(w, res->box_half, BENCH_DIGITS);
    bench_metric_field(w, &res->scene_fill, BENCH_DIGITS);
    bench_metric_field(w, &res->ke_start, BENCH_DIGITS);
    bench_metric_field(w, &res->ke_end, BENCH_DIGITS);
    bench_csv_real(w, res->ms_sample, BENCH_DIGITS);
    bench_window_field(w, cfg->method, &res->window_chosen);
}

void bench_identity_fields(bench_session *s, const bench_config *cfg, int64_t radius_start) {
    bench_csv *w = &s->csv;
    int lattice = bench_method_has_lattice(cfg->method);
    bench_csv_int(w, BENCH_FORMAT_VERSION);
    bench_csv_token(w, ngrid_version_string());
    bench_csv_text(w, ngrid_context_device_name(s->ctx));
    bench_csv_token(w, tool_scene_name(cfg->scene));
    bench_csv_int(w, cfg->dims);
    bench_csv_token(w, tool_method_name(cfg->method));
    bench_csv_int(w, cfg->particles);
    /* The radius the run started with: the one asked, or the library's. */
    if (lattice)
        bench_csv_int(w, radius_start);
    else
        bench_csv_token(w, "-");
    bench_csv_token(w, lattice ? tool_sort_name(cfg->sort) : "-");
    /* Passes only mean something to the incremental sort. */
    if (lattice && cfg->sort == NGRID_SORT_INCREMENTAL)
        bench_csv_int(w, cfg->passes);
    else
        bench_csv_token(w, "-");
    bench_csv_token(w, tool_integrator_name(cfg->integrator));
}

void bench_sweep_fields(bench_session *s, const bench_config *cfg, const bench_result *res) {
    bench_csv *w = &s->csv;
    int k;
    bench_identity_fields(s, cfg, res->radius_start);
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
        bench_run_long_fields(s, &cfg, &res);
        bench_csv_end_row(&s->csv);
        s->rows_written++;
    }
}

/* Table 1's neighborhood-grid settings: those the options give (the
 * library's defaults unless --radius or --recall-target), and beside them
 * the paper's fixed radius, unless a radius was asked for. */
static int table1_ng_configs(const bench_options *opt, uint32_t particles, bench_config *cfgs) {
    int n = 0;
    cfgs[n++] = bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, particles);
    if (!opt->radius_given) {
        bench_config *c = &cfgs[n++];
        *c = bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, particles);
        c->radius = TABLE1_PAPER_RADIUS;
        c->set_radius = 1;
        c->recall_target = 0.0;
        c->target_implied = 1;
    }
    return n;
}

/* One Table 1 row; a method that could not run leaves its fields (and the
 * speedup) empty. */
static void table1_row(bench_session *s, const bench_config *ng, const bench_result *ng_res,
                       int ng_ok, const bench_result *ug_res, int ug_ok) {
    bench_csv *w = &s->csv;
    if (!ug_ok && !ng_ok) return;
    bench_csv_int(w, ng->particles);
    if (ug_ok)
        bench_csv_real(w, ug_res->ms_step_median, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    if (ng_ok)
        bench_csv_real(w, ng_res->ms_step_median, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    if (ug_ok && ng_ok)
        bench_csv_real(w, ug_res->ms_step_median / ng_res->ms_step_median, BENCH_DIGITS);
    else
        bench_csv_empty(w);
    if (ng_ok) {
        bench_metric_field(w, &ng_res->contact_recall, BENCH_ERROR_DIGITS);
        bench_metric_field(w, &ng_res->recall_min, BENCH_ERROR_DIGITS);
        bench_metric_field(w, &ng_res->recall_mean, BENCH_ERROR_DIGITS);
        bench_metric_field(w, &ng_res->penetration_max, BENCH_ERROR_DIGITS);
        bench_metric_field(w, &ng_res->force_error_mean, BENCH_ERROR_DIGITS);
        bench_csv_int(w, ng_res->samples);
    } else {
        int k;
        for (k = 0; k < 6; k++)
            bench_csv_empty(w);
    }
    bench_csv_token(w, scene_box_name(ng->box));
    if (ng_ok) {
        bench_csv_int(w, ng_res->radius_start);
        bench_metric_field(w, &ng_res->recall_target, BENCH_DIGITS);
        bench_metric_field(w, &ng_res->radius_chosen, BENCH_DIGITS);
        bench_metric_field(w, &ng_res->fallback_steps, BENCH_DIGITS);
    } else {
        int k;
        for (k = 0; k < 4; k++)
            bench_csv_empty(w);
    }
    if (ug_ok)
        bench_metric_field(w, &ug_res->penetration_max, BENCH_ERROR_DIGITS);
    else
        bench_csv_empty(w);
    bench_csv_end_row(w);
    s->rows_written++;
}

/* The exact grid once per count, then one row per neighborhood-grid setting. */
static void table1_rows(bench_session *s, const bench_options *opt, uint32_t particles) {
    bench_config ug = bench_config_from_options(opt, NGRID_METHOD_UNIFORM_GRID, particles);
    bench_config ngs[2];
    bench_result ug_res, ng_res;
    char label[96];
    int n = table1_ng_configs(opt, particles, ngs), k;
    int ug_ok = run_one(s, &ug, &ug_res) == BENCH_RUN_OK;
    for (k = 0; k < n; k++) {
        int ng_ok;
        bench_config_label(&ngs[k], 1, label, sizeof(label));
        ng_ok = bench_run(s, &ngs[k], label, &ng_res) == BENCH_RUN_OK;
        table1_row(s, &ngs[k], &ng_res, ng_ok, &ug_res, ug_ok);
    }
}

/* The runs of one count, for the progress estimate. */
static int count_configs(const bench_options *opt, uint32_t particles, bench_config *cfgs) {
    int n = 0, m;
    if (opt->table1) {
        cfgs[n++] = bench_config_from_options(opt, NGRID_METHOD_UNIFORM_GRID, particles);
        return n + table1_ng_configs(opt, particles, cfgs + n);
    }
    for (m = 0; m < opt->method_count; m++)
        cfgs[n++] = bench_config_from_options(opt, opt->methods[m], particles);
    return n;
}

int bench_sweep_main(const bench_options *opt) {
    bench_config cfgs[BENCH_MAX_METHODS];
    bench_session s;
    double work = 0.0;
    int c, k, runs = 0;
    char header[1024];

    if (bench_session_open(&s, opt) != 0) return 1;
    for (c = 0; c < opt->count_count; c++) {
        int n = count_configs(opt, opt->counts[c], cfgs);
        for (k = 0; k < n; k++)
            work += bench_config_work(&cfgs[k]);
        runs += n;
    }
    bench_progress_begin(&s.progress, opt->quiet, runs, work);
    snprintf(header, sizeof(header), "%s%s", bench_sweep_columns, bench_run_long_columns);
    bench_csv_header(&s.csv, opt->table1 ? table1_columns : header);
    for (c = 0; c < opt->count_count; c++) {
        if (opt->table1)
            table1_rows(&s, opt, opt->counts[c]);
        else
            long_rows(&s, opt, opt->counts[c]);
    }
    return bench_session_close(&s);
}

/* Its section of --help. */
void bench_sweep_help(void) {
    fputs("sweep options:\n"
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
          "\n",
          stdout);
}
