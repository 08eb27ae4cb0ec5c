/* ngrid-bench skip: what skipping buys. Each case runs one scene twice from
 * the same initial state, the same steps, timed as sweep times them: once on
 * the unskipped path (generic kernels with run-time branches, a 3D sim, the
 * full sort) and once on the skipping one (kernels specialized to the
 * scene's features, a 2D sim, the incremental sort), and says whether both
 * ended in the same state. */
#include "bench.h"

#include "scene_box.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char skip_columns[] =
    "case,particles,ms_generic,ms_specialized,speedup,identical,ms_organize_generic,"
    "ms_organize_specialized,recall_generic,recall_specialized,compare,max_abs_diff,detail,"
    "recall_min_generic,recall_min_specialized,penetration_max_generic,"
    "penetration_max_specialized,samples,box";

/* Two sorts may reach different, equally sorted lattices, so the sort cases
 * compare what the sort is for: the contacts found. */
#define RECALL_TOLERANCE 0.005

/* The settled pile: the paper scene stepped on the exact uniform grid in
 * chunks until its kinetic energy falls below SETTLE_FRACTION of its peak
 * (it has come to rest), at most SETTLE_MAX steps. */
#define SETTLE_CHUNK 50
#define SETTLE_MAX 2000
#define SETTLE_FRACTION 1e-3

/* The dam rows' warm-up is at least this long, so the timed steps (and the
 * recall at their end) fall in the collapse, not in the still column. */
#define DAM_LEAD 150

/* Terms a feature case switches off (their parameters set to 0). */
#define OFF_GRAVITY 1u
#define OFF_WALLS 2u
#define OFF_COLLIDER 4u
#define OFF_DAMPING 8u /* DAMPING and SHEAR: a pure spring */

struct feature_case {
    const char *name;
    unsigned off;
};

static const struct feature_case feature_cases[] = {
    {"all_on", 0u},
    {"no_gravity", OFF_GRAVITY},
    {"no_walls", OFF_WALLS},
    {"no_collider", OFF_COLLIDER},
    {"pure_spring", OFF_DAMPING},
    {"minimal", OFF_GRAVITY | OFF_COLLIDER | OFF_DAMPING},
};
#define FEATURE_CASES (int)(sizeof(feature_cases) / sizeof(feature_cases[0]))

/* What one run's hooks do: set-up before the warm-up, the final state after. */
struct run_state {
    int dims;                         /* the sim's */
    int specialize;                   /* NGRID_PARAM_SPECIALIZE */
    unsigned off;                     /* OFF_* */
    double radius;                    /* > 0: PARTICLE_RADIUS to set first */
    int flat;                         /* a 2D set in a 3D sim: collider and gravity at z = 0 */
    const float *init_pos, *init_vel; /* a state to write (init_dims per particle), or NULL */
    int init_dims;
    size_t count;
    float *final_pos, *final_vel; /* count * dims each, filled by inspect */
};

static int set_f(ngrid_sim *sim, int param, double value, const char *name, char *what,
                 size_t cap) {
    int status = ngrid_sim_set_param_f(sim, param, value);
    if (status != NGRID_OK) snprintf(what, cap, "setting %s=%g", name, value);
    return status;
}

/* Writes init_pos/init_vel into the sim, a 2D set padded with z = 0. */
static int write_initial(ngrid_sim *sim, const struct run_state *rs, char *what, size_t cap) {
    size_t values = rs->count * (size_t)rs->dims, i;
    float *pos, *vel;
    int a, status;
    if (rs->init_dims == rs->dims) {
        status = ngrid_sim_write_state(sim, rs->init_pos, rs->init_vel, rs->count);
        if (status != NGRID_OK) snprintf(what, cap, "writing the initial state");
        return status;
    }
    pos = calloc(values, sizeof(*pos));
    vel = calloc(values, sizeof(*vel));
    if (!pos || !vel) {
        free(pos);
        free(vel);
        snprintf(what, cap, "allocating the initial state");
        return NGRID_ERR_OUT_OF_MEMORY;
    }
    for (i = 0; i < rs->count; i++) {
        for (a = 0; a < rs->init_dims && a < rs->dims; a++) {
            pos[i * rs->dims + a] = rs->init_pos[i * rs->init_dims + a];
            if (rs->init_vel) vel[i * rs->dims + a] = rs->init_vel[i * rs->init_dims + a];
        }
    }
    status = ngrid_sim_write_state(sim, pos, vel, rs->count);
    if (status != NGRID_OK) snprintf(what, cap, "writing the initial state");
    free(pos);
    free(vel);
    return status;
}

static int prepare(ngrid_sim *sim, void *user, char *what, size_t cap) {
    const struct run_state *rs = user;
    int status = ngrid_sim_set_param_i(sim, NGRID_PARAM_SPECIALIZE, rs->specialize);
    if (status != NGRID_OK) snprintf(what, cap, "setting specialize=%d", rs->specialize);
    if (status == NGRID_OK && rs->radius > 0)
        status = set_f(sim, NGRID_PARAM_PARTICLE_RADIUS, rs->radius, "particle radius", what, cap);
    if (status == NGRID_OK && rs->flat) {
        status = set_f(sim, NGRID_PARAM_GRAVITY_Z, 0.0, "gravity z", what, cap);
        if (status == NGRID_OK)
            status = set_f(sim, NGRID_PARAM_COLLIDER_Z, 0.0, "collider z", what, cap);
    }
    if (status == NGRID_OK && (rs->off & OFF_GRAVITY)) {
        status = set_f(sim, NGRID_PARAM_GRAVITY_X, 0.0, "gravity x", what, cap);
        if (status == NGRID_OK)
            status = set_f(sim, NGRID_PARAM_GRAVITY_Y, 0.0, "gravity y", what, cap);
        if (status == NGRID_OK)
            status = set_f(sim, NGRID_PARAM_GRAVITY_Z, 0.0, "gravity z", what, cap);
    }
    if (status == NGRID_OK && (rs->off & OFF_WALLS)) {
        status = ngrid_sim_set_param_i(sim, NGRID_PARAM_WALLS, 0);
        if (status != NGRID_OK) snprintf(what, cap, "setting walls=0");
    }
    if (status == NGRID_OK && (rs->off & OFF_COLLIDER))
        status = set_f(sim, NGRID_PARAM_COLLIDER_RADIUS, 0.0, "collider radius", what, cap);
    if (status == NGRID_OK && (rs->off & OFF_DAMPING)) {
        status = set_f(sim, NGRID_PARAM_DAMPING, 0.0, "damping", what, cap);
        if (status == NGRID_OK) status = set_f(sim, NGRID_PARAM_SHEAR, 0.0, "shear", what, cap);
    }
    if (status == NGRID_OK && rs->init_pos) status = write_initial(sim, rs, what, cap);
    return status;
}

static int inspect(ngrid_sim *sim, void *user, char *what, size_t cap) {
    struct run_state *rs = user;
    int status = ngrid_sim_read_state(sim, rs->final_pos, rs->final_vel, rs->count);
    if (status != NGRID_OK) snprintf(what, cap, "reading the final state");
    return status;
}

/* A run's hook state with room for its final state; 0, or -1 out of memory. */
static int run_state_init(struct run_state *rs, int dims, size_t count) {
    memset(rs, 0, sizeof(*rs));
    rs->dims = dims;
    rs->specialize = 1;
    rs->count = count;
    rs->final_pos = malloc(count * (size_t)dims * sizeof(float));
    rs->final_vel = malloc(count * (size_t)dims * sizeof(float));
    return rs->final_pos && rs->final_vel ? 0 : -1;
}

static void run_state_free(struct run_state *rs) {
    free(rs->final_pos);
    free(rs->final_vel);
    rs->final_pos = rs->final_vel = NULL;
}

/* How two final states compare: on the axes both have, and the axes only
 * the larger has must hold exact zeros. */
struct comparison {
    int bitwise;     /* every float has the same bits */
    double max_diff; /* largest |a - b| over positions and velocities */
};

static void compare_arrays(const float *a, int da, const float *b, int db, size_t count,
                           struct comparison *c) {
    int common = da < db ? da : db, wide = da > db ? da : db, k;
    size_t i;
    for (i = 0; i < count; i++) {
        for (k = 0; k < wide; k++) {
            float x = k < da ? a[i * da + k] : 0.0f, y = k < db ? b[i * db + k] : 0.0f;
            double d = fabs((double)x - (double)y);
            if (k >= common) {
                /* The flat axis: it must stay exactly zero. */
                const float z = k < da ? x : y;
                if (z != 0.0f) c->bitwise = 0;
                d = fabs((double)z);
            } else if (memcmp(&x, &y, sizeof(x)) != 0) {
                c->bitwise = 0;
            }
            if (!(d <= c->max_diff)) c->max_diff = d; /* a NaN shows as NaN */
        }
    }
}

static struct comparison compare_states(const struct run_state *a, const struct run_state *b) {
    struct comparison c = {1, 0.0};
    compare_arrays(a->final_pos, a->dims, b->final_pos, b->dims, a->count, &c);
    compare_arrays(a->final_vel, a->dims, b->final_vel, b->dims, a->count, &c);
    return c;
}

/* A config's progress weight for `steps` steps. */
static double work_of_steps(const bench_config *cfg, int steps) {
    return bench_config_work(cfg) / (double)(cfg->warmup + cfg->steps + cfg->tail) * (double)steps;
}

/* ---- Rows ------------------------------------------------------------- */

struct skip_run {
    bench_config cfg;
    struct run_state rs;
    bench_result res;
    int ok; /* bench_run gave BENCH_RUN_OK */
};

static int skip_run_init(struct skip_run *r, const bench_options *opt, int dims, int scene) {
    memset(r, 0, sizeof(*r));
    r->cfg = bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, opt->particles);
    r->cfg.dims = dims;
    r->cfg.scene = scene;
    r->cfg.sort = NGRID_SORT_FULL;
    r->cfg.prepare = prepare;
    r->cfg.inspect = inspect;
    r->cfg.hook_user = &r->rs;
    return run_state_init(&r->rs, dims, opt->particles);
}

static void skip_run_go(bench_session *s, struct skip_run *r, const char *label) {
    r->ok = bench_run(s, &r->cfg, label, &r->res) == BENCH_RUN_OK;
}

static void phase_field(bench_csv *w, const bench_result *res) {
    bench_metric_field(w, &res->ms_phase[BENCH_PHASE_ORGANIZE], BENCH_DIGITS);
}

/* One row from the unskipped run g and the skipping run p; identical is
 * "yes", "no" or NULL (cannot say). */
static void write_row(bench_session *s, const char *name, const struct skip_run *g,
                      const struct skip_run *p, const char *identical, const char *rule,
                      const struct comparison *c, const char *detail) {
    bench_csv *w = &s->csv;
    bench_csv_token(w, name);
    bench_csv_int(w, g->cfg.particles);
    bench_csv_real(w, g->res.ms_step_median, BENCH_DIGITS);
    bench_csv_real(w, p->res.ms_step_median, BENCH_DIGITS);
    bench_csv_real(w, g->res.ms_step_median / p->res.ms_step_median, BENCH_DIGITS);
    if (identical)
        bench_csv_token(w, identical);
    else
        bench_csv_empty(w);
    phase_field(w, &g->res);
    phase_field(w, &p->res);
    bench_metric_field(w, &g->res.contact_recall, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &p->res.contact_recall, BENCH_ERROR_DIGITS);
    bench_csv_token(w, rule);
    bench_csv_real(w, c->max_diff, BENCH_DIGITS);
    bench_csv_text(w, detail);
    bench_metric_field(w, &g->res.recall_min, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &p->res.recall_min, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &g->res.penetration_max, BENCH_ERROR_DIGITS);
    bench_metric_field(w, &p->res.penetration_max, BENCH_ERROR_DIGITS);
    bench_csv_int(w, g->res.samples);
    bench_csv_token(w, scene_box_name(g->cfg.box));
    bench_csv_end_row(w);
    s->rows_written++;
}

/* The sort cases' rule: the recalls within RECALL_TOLERANCE. */
static const char *recall_verdict(const bench_result *a, const bench_result *b) {
    if (a->contact_recall.status != NGRID_OK || b->contact_recall.status != NGRID_OK) return NULL;
    return fabs(a->contact_recall.value - b->contact_recall.value) <= RECALL_TOLERANCE ? "yes"
                                                                                       : "no";
}

static void off_text(unsigned off, char *buf, size_t cap) {
    snprintf(buf, cap, "%s%s%s%s", off & OFF_GRAVITY ? " gravity" : "",
             off & OFF_WALLS ? " walls" : "", off & OFF_COLLIDER ? " collider" : "",
             off & OFF_DAMPING ? " damping shear" : "");
}

/* Speedups of the feature cases, for the closing summary. */
struct summary {
    double speedups[FEATURE_CASES];
    int speedup_count;
    double organize_ratio; /* the pile's incremental / full organize time; < 0 unknown */
};

static void feature_case(bench_session *s, const bench_options *opt, const struct feature_case *fc,
                         struct summary *sum) {
    struct skip_run g, p;
    char label[96], off[64], detail[256];
    int g_ok = skip_run_init(&g, opt, opt->dims, NGRID_SCENE_PAPER) == 0;
    int p_ok = skip_run_init(&p, opt, opt->dims, NGRID_SCENE_PAPER) == 0;
    if (!g_ok || !p_ok) {
        bench_progress_note(&s->progress, "%s: out of host memory", fc->name);
        s->runs_failed++;
        goto done;
    }
    g.rs.specialize = 0;
    g.rs.off = p.rs.off = fc->off;
    snprintf(label, sizeof(label), "%s generic %lu", fc->name, (unsigned long)opt->particles);
    skip_run_go(s, &g, label);
    snprintf(label, sizeof(label), "%s specialized %lu", fc->name, (unsigned long)opt->particles);
    skip_run_go(s, &p, label);
    if (g.ok && p.ok) {
        struct comparison c = compare_states(&g.rs, &p.rs);
        off_text(fc->off, off, sizeof(off));
        snprintf(detail, sizeof(detail), "%dD paper scene, off:%s; generic = SPECIALIZE 0",
                 opt->dims, off[0] ? off : " nothing");
        write_row(s, fc->name, &g, &p, c.bitwise ? "yes" : "no", "bitwise", &c, detail);
        sum->speedups[sum->speedup_count++] = g.res.ms_step_median / p.res.ms_step_median;
    }
done:
    run_state_free(&g.rs);
    run_state_free(&p.rs);
}

/* The paper scene's initial state in dims (its positions; velocities zero),
 * its particle radius and its box's half-width. */
static int scene_state(bench_session *s, const bench_options *opt, int dims, float **pos,
                       double *radius, double *half) {
    bench_config cfg =
        bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, opt->particles);
    ngrid_sim *sim = NULL;
    char what[128];
    int status;
    cfg.dims = dims;
    cfg.scene = NGRID_SCENE_PAPER;
    cfg.sort = NGRID_SORT_FULL;
    *pos = malloc((size_t)opt->particles * (size_t)dims * sizeof(float));
    if (!*pos) return NGRID_ERR_OUT_OF_MEMORY;
    status = bench_sim_open(s, &cfg, &sim, what, sizeof(what));
    if (status == NGRID_OK) {
        snprintf(what, sizeof(what), "reading the 2D scene");
        status = ngrid_sim_read_state(sim, *pos, NULL, opt->particles);
    }
    if (status == NGRID_OK) {
        snprintf(what, sizeof(what), "reading the 2D particle radius");
        status = ngrid_sim_get_param_f(sim, NGRID_PARAM_PARTICLE_RADIUS, radius);
    }
    if (status == NGRID_OK) {
        snprintf(what, sizeof(what), "reading the 2D box");
        status = ngrid_sim_get_param_f(sim, NGRID_PARAM_BOX_MAX, half);
    }
    if (status != NGRID_OK) bench_run_not_produced(s, cfg.method, "2d_vs_3d scene", status, what);
    ngrid_sim_destroy(sim);
    return status;
}

static void flat_case(bench_session *s, const bench_options *opt) {
    struct skip_run g, p;
    float *pos = NULL;
    double radius = 0.0, half = 0.0;
    char label[96];
    int g_ok = skip_run_init(&g, opt, 3, NGRID_SCENE_PAPER) == 0;
    int p_ok = skip_run_init(&p, opt, 2, NGRID_SCENE_PAPER) == 0;
    if (!g_ok || !p_ok) {
        bench_progress_note(&s->progress, "2d_vs_3d: out of host memory");
        s->runs_failed++;
        goto done;
    }
    if (scene_state(s, opt, 2, &pos, &radius, &half) != NGRID_OK) goto done;
    /* The 3D sim runs the 2D scene in the 2D sim's box (and collider). */
    g.cfg.box_half = half;
    g.rs.init_pos = p.rs.init_pos = pos;
    g.rs.init_dims = p.rs.init_dims = 2;
    g.rs.radius = radius;
    g.rs.flat = 1;
    snprintf(label, sizeof(label), "2d_vs_3d 3D %lu", (unsigned long)opt->particles);
    skip_run_go(s, &g, label);
    snprintf(label, sizeof(label), "2d_vs_3d 2D %lu", (unsigned long)opt->particles);
    skip_run_go(s, &p, label);
    if (g.ok && p.ok) {
        struct comparison c = compare_states(&g.rs, &p.rs);
        write_row(s, "2d_vs_3d", &g, &p, c.bitwise ? "yes" : "no", "bitwise_xy", &c,
                  "2D paper scene as dims=2 (ms_specialized) and in a dims=3 sim at z=0, gravity "
                  "and collider z 0, the 2D radius (ms_generic); x,y compared, z must stay 0");
    }
done:
    free(pos);
    run_state_free(&g.rs);
    run_state_free(&p.rs);
}

/* Steps the paper scene on the exact uniform grid until it rests; the state
 * in *pos, *vel (caller frees), how it went in detail. */
static int settle_pile(bench_session *s, const bench_options *opt, float **pos, float **vel,
                       char *detail, size_t cap) {
    bench_config cfg = bench_config_from_options(opt, NGRID_METHOD_UNIFORM_GRID, opt->particles);
    const size_t values = (size_t)opt->particles * (size_t)opt->dims;
    ngrid_sim *sim = NULL;
    char what[128] = "", label[96];
    double ke = 0.0, peak = 0.0;
    int status, steps = 0, rested = 0;

    cfg.scene = NGRID_SCENE_PAPER;
    snprintf(label, sizeof(label), "settling the pile %lu", (unsigned long)opt->particles);
    bench_progress_row(&s->progress, label, work_of_steps(&cfg, SETTLE_MAX));
    *pos = malloc(values * sizeof(float));
    *vel = malloc(values * sizeof(float));
    status =
        *pos && *vel ? bench_sim_open(s, &cfg, &sim, what, sizeof(what)) : NGRID_ERR_OUT_OF_MEMORY;
    while (status == NGRID_OK && steps < SETTLE_MAX && !rested) {
        snprintf(what, sizeof(what), "settling steps");
        status = ngrid_sim_step(sim, SETTLE_CHUNK);
        if (status == NGRID_OK) status = ngrid_sim_finish(sim);
        steps += SETTLE_CHUNK;
        if (status == NGRID_OK) {
            snprintf(what, sizeof(what), "measuring the kinetic energy");
            status = ngrid_sim_measure(sim, NGRID_METRIC_KINETIC_ENERGY, &ke);
        }
        if (ke > peak) peak = ke;
        rested = status == NGRID_OK && peak > 0.0 && ke < SETTLE_FRACTION * peak;
        bench_progress_tick(&s->progress, steps, SETTLE_MAX);
    }
    if (status == NGRID_OK) {
        snprintf(what, sizeof(what), "reading the settled state");
        status = ngrid_sim_read_state(sim, *pos, *vel, opt->particles);
    }
    if (status == NGRID_OK) {
        snprintf(detail, cap,
                 "paper scene settled %d steps on the exact uniform grid (kinetic energy %.3g, "
                 "%.2g of its peak%s), then written to both runs",
                 steps, ke, peak > 0 ? ke / peak : 0.0, rested ? "" : "; not yet at rest");
        bench_progress_done(&s->progress, rested ? "at rest" : "stopped before rest", 1);
    } else {
        bench_run_not_produced(s, cfg.method, "settled_pile", status, what);
        bench_progress_done(&s->progress, "failed", 0);
    }
    ngrid_sim_destroy(sim);
    return status;
}

static void pile_case(bench_session *s, const bench_options *opt, struct summary *sum) {
    struct skip_run g, p;
    float *pos = NULL, *vel = NULL;
    char label[96], settled[256], detail[512];
    int g_ok = skip_run_init(&g, opt, opt->dims, NGRID_SCENE_PAPER) == 0;
    int p_ok = skip_run_init(&p, opt, opt->dims, NGRID_SCENE_PAPER) == 0;
    if (!g_ok || !p_ok) {
        bench_progress_note(&s->progress, "settled_pile: out of host memory");
        s->runs_failed++;
        goto done;
    }
    if (settle_pile(s, opt, &pos, &vel, settled, sizeof(settled)) != NGRID_OK) goto done;
    g.rs.init_pos = p.rs.init_pos = pos;
    g.rs.init_vel = p.rs.init_vel = vel;
    g.rs.init_dims = p.rs.init_dims = opt->dims;
    p.cfg.sort = NGRID_SORT_INCREMENTAL;
    snprintf(label, sizeof(label), "settled_pile full %lu", (unsigned long)opt->particles);
    skip_run_go(s, &g, label);
    snprintf(label, sizeof(label), "settled_pile incremental/%d %lu", p.cfg.passes,
             (unsigned long)opt->particles);
    skip_run_go(s, &p, label);
    if (g.ok && p.ok) {
        struct comparison c = compare_states(&g.rs, &p.rs);
        const bench_metric *og = &g.res.ms_phase[BENCH_PHASE_ORGANIZE];
        const bench_metric *op = &p.res.ms_phase[BENCH_PHASE_ORGANIZE];
        snprintf(detail, sizeof(detail), "%s; full sort vs incremental passes %d%s", settled,
                 p.cfg.passes, c.bitwise ? "; final states bitwise equal" : "");
        write_row(s, "settled_pile", &g, &p, recall_verdict(&g.res, &p.res), "recall+-0.005", &c,
                  detail);
        if (og->status == NGRID_OK && op->status == NGRID_OK && og->value > 0)
            sum->organize_ratio = op->value / og->value;
    }
done:
    free(pos);
    free(vel);
    run_state_free(&g.rs);
    run_state_free(&p.rs);
}

static void dam_case(bench_session *s, const bench_options *opt) {
    struct skip_run full, inc;
    int passes, lead = opt->warmup > DAM_LEAD ? opt->warmup : DAM_LEAD;
    char label[96], name[32], detail[256];
    if (skip_run_init(&full, opt, opt->dims, NGRID_SCENE_DAM) != 0) {
        bench_progress_note(&s->progress, "dam: out of host memory");
        s->runs_failed++;
        run_state_free(&full.rs);
        return;
    }
    full.cfg.warmup = lead;
    snprintf(label, sizeof(label), "dam full %lu", (unsigned long)opt->particles);
    skip_run_go(s, &full, label);
    for (passes = 1; passes <= 2; passes++) {
        snprintf(name, sizeof(name), "dam_incremental_%d", passes);
        if (skip_run_init(&inc, opt, opt->dims, NGRID_SCENE_DAM) != 0) {
            bench_progress_note(&s->progress, "%s: out of host memory", name);
            s->runs_failed++;
        } else if (full.ok) {
            inc.cfg.warmup = lead;
            inc.cfg.sort = NGRID_SORT_INCREMENTAL;
            inc.cfg.passes = passes;
            snprintf(label, sizeof(label), "dam incremental/%d %lu", passes,
                     (unsigned long)opt->particles);
            skip_run_go(s, &inc, label);
            if (inc.ok) {
                struct comparison c = compare_states(&full.rs, &inc.rs);
                snprintf(detail, sizeof(detail),
                         "%dD dam collapse, timed after %d untimed steps; full sort vs "
                         "incremental passes %d; recall at the end of the timed steps",
                         opt->dims, lead, passes);
                write_row(s, name, &full, &inc, recall_verdict(&full.res, &inc.res),
                          "recall+-0.005", &c, detail);
            }
        }
        run_state_free(&inc.rs);
    }
    run_state_free(&full.rs);
}

static int compare_doubles(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The targets, on stderr: best and median speedup of the feature
 * cases, the pile's organize time ratio. */
static void print_summary(bench_session *s, struct summary *sum) {
    double best, med;
    int n = sum->speedup_count;
    if (!s->progress.enabled) return;
    bench_progress_clear(&s->progress);
    if (n > 0) {
        qsort(sum->speedups, (size_t)n, sizeof(double), compare_doubles);
        best = sum->speedups[n - 1];
        med =
            n % 2 ? sum->speedups[n / 2] : 0.5 * (sum->speedups[n / 2 - 1] + sum->speedups[n / 2]);
        fprintf(stderr,
                "ngrid-bench: specialization over %d feature cases: best %.3fx, median %.3fx\n", n,
                best, med);
    }
    if (sum->organize_ratio >= 0)
        fprintf(stderr,
                "ngrid-bench: settled pile: incremental organize = %.1f%% of the full sort's\n",
                100.0 * sum->organize_ratio);
}

int bench_skip_main(const bench_options *opt) {
    bench_session s;
    struct summary sum;
    bench_config one =
        bench_config_from_options(opt, NGRID_METHOD_NEIGHBORHOOD_GRID, opt->particles);
    bench_config dam = one;
    bench_config ug = bench_config_from_options(opt, NGRID_METHOD_UNIFORM_GRID, opt->particles);
    double work;
    int i, runs;

    if (bench_session_open(&s, opt) != 0) return 1;
    memset(&sum, 0, sizeof(sum));
    sum.organize_ratio = -1.0;
    /* Progress items: two runs per feature case, the 2D/3D pair, the settle
     * and the pile pair, the three dam runs. */
    runs = 2 * FEATURE_CASES + 2 + 1 + 2 + 3;
    dam.warmup = opt->warmup > DAM_LEAD ? opt->warmup : DAM_LEAD;
    work = bench_config_work(&one) * (2 * FEATURE_CASES + 4) + work_of_steps(&ug, SETTLE_MAX) +
           3 * bench_config_work(&dam);
    bench_progress_begin(&s.progress, opt->quiet, runs, work);
    bench_csv_header(&s.csv, skip_columns);
    for (i = 0; i < FEATURE_CASES; i++)
        feature_case(&s, opt, &feature_cases[i], &sum);
    flat_case(&s, opt);
    pile_case(&s, opt, &sum);
    dam_case(&s, opt);
    print_summary(&s, &sum);
    return bench_session_close(&s);
}

/* Its section of --help. */
void bench_skip_help(void) {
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
}
