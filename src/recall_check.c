/* The neighborhood grid's recall check, every NGRIDI_CHECK_EVERY steps (up
 * to NGRIDI_CHECK_EVERY_MAX while the scene is still): every exact contact
 * is binned by its per-axis lattice offset (between the two particles'
 * cells), on the device with a recall target (completion.c), else for a
 * host sample on a hashed grid of cells 2R wide. The share within a window
 * is the recall it gives, for every window at once (window.c). From it the
 * controller picks the cheapest window that meets
 * NGRID_PARAM_RECALL_TARGET, re-shapes and re-places the lattice when a
 * fresh placement would do better, hands the window's misses to the exact
 * completion, and runs the exact uniform grid where no window up to
 * NGRIDI_MAX_RADIUS can, or (NGRID_PARAM_LEAST_COST, search_cost.c) where
 * the uniform grid was timed cheaper than the window that would do. */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 199309L
#endif
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "internal.h"

/* Lattice offsets binned per axis up to here; the last bin is "farther". */
#define BINS NGRIDI_CHECK_BINS
#define HISTOGRAM NGRIDI_CHECK_HISTOGRAM

/* Checks in a row that allow a cheaper window before it is taken. */
#define CALM_CHECKS 3

/* Motion between checks (99th percentile, in R) past which they come twice
 * as often. */
#define FAST_MOTION 3.0

/* A shape is re-chosen when an axis drifts this far from the ideal one. */
#define SHAPE_DRIFT 0.1

static double now_ms(void) {
#if defined(_WIN32)
    return 1000.0 * (double)clock() / CLOCKS_PER_SEC;
#else
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
#endif
}

void ngridi_check_reset(ngrid_sim *sim) {
    ngridi_check *c = &sim->check;
    c->next_step = sim->steps_done;
    c->estimate = -1.0;
    c->fallback = 0;
    c->fallback_steps = 0;
    c->calm = 0;
    c->interval = NGRIDI_CHECK_EVERY;
    c->last_pos_set = 0;
    c->last_recall_set = 0;
    for (int r = 0; r < NGRIDI_MAX_RADIUS_SLOTS; r++)
        c->ms_ng[r] = -1.0;
    c->ms_ug = c->ms_on_window = -1.0;
    ngridi_completion_clear(sim);
    c->ug_timed_at = c->ng_timed_at = sim->steps_done;
    c->rng = 0x6E67726964ull ^ sim->particle_count; /* the same run gives the same samples */
}

void ngridi_check_destroy(ngrid_sim *sim) {
    ngridi_check_release(sim);
    free(sim->check.last_pos);
    sim->check.last_pos = NULL;
    sim->check.last_pos_set = 0;
}

/* Particles whose motion since the last check is looked at. */
#define MOTION_SAMPLE 8192

/* How far the particles moved since the last check, in R: the 99th
 * percentile over a sample (a few sprayed ones do not count), or -1 when
 * there is no last check of this state; then keeps pos as the last. */
static double motion_since_last(ngrid_sim *sim, const float *pos) {
    ngridi_check *c = &sim->check;
    uint32_t n = sim->particle_count, dims = sim->dims;
    size_t floats = (size_t)n * dims;
    if (!c->last_pos) c->last_pos = malloc(floats * sizeof *c->last_pos);
    if (!c->last_pos) return -1.0; /* not steady: checked every NGRIDI_CHECK_EVERY */
    double moved = -1.0;
    uint32_t samples = n < MOTION_SAMPLE ? n : MOTION_SAMPLE;
    float *step = c->last_pos_set ? malloc(samples * sizeof *step) : NULL;
    if (step) {
        for (uint32_t k = 0; k < samples; k++) {
            size_t i = (size_t)(samples == n ? k : (uint64_t)k * n / samples);
            double d2 = 0.0;
            for (uint32_t a = 0; a < dims; a++) {
                double d = (double)pos[i * dims + a] - (double)c->last_pos[i * dims + a];
                d2 += d * d;
            }
            step[k] = (float)sqrt(d2);
        }
        double radius = sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200];
        moved = ngridi_select_kth(step, samples, (uint32_t)(0.99 * (samples - 1))) / radius;
        free(step);
    }
    memcpy(c->last_pos, pos, floats * sizeof *pos);
    c->last_pos_set = 1;
    c->last_pos_step = sim->steps_done;
    return moved;
}

int ngridi_check_enabled(const ngrid_sim *sim) {
    return sim->iparam[NGRID_PARAM_METHOD - 100] == NGRID_METHOD_NEIGHBORHOOD_GRID &&
           (sim->iparam[NGRID_PARAM_LATTICE - 100] == NGRID_LATTICE_AUTO ||
            sim->fparam[NGRID_PARAM_RECALL_TARGET - 200] > 0.0);
}

/* ---- exact contacts of the sample (host) ---- */

/* Particles by bucket of a hashed grid of cells 2R wide. Each slot keeps
 * its cell's key and its position beside its id, so that a neighbour scan
 * reads slots in order (measured: the scan over every particle of the 3D
 * paper pile, 32,768, took 30-47 ms reading them through the ids). */
typedef struct host_grid {
    double cell;
    uint32_t mask;       /* table size - 1 */
    uint32_t *start;     /* mask + 2 entries: bucket b holds slots start[b] .. start[b+1] */
    uint32_t *items;     /* the id in each slot */
    uint64_t *key;       /* the cell of each slot (cell_key) */
    float *slot_pos;     /* dims floats per slot */
    int32_t *coordinate; /* the cell of each id, dims entries; INT32_MIN for non-finite */
} host_grid;

static int32_t cell_coordinate(float x, double cell) {
    double c = floor((double)x / cell);
    if (!(c > -1e9)) return INT32_MIN + 1; /* -inf or far below */
    return c > 1e9 ? 1000000000 : (int32_t)c;
}

/* A cell's coordinates in one integer, 21 bits each: cells that share a key
 * but lie 2^21 cells apart are told apart by the distance test. */
static uint64_t cell_key(const int32_t *c, uint32_t dims) {
    uint64_t z = dims == 3 ? (uint32_t)c[2] & 0x1FFFFFu : 0u;
    return ((uint64_t)((uint32_t)c[0] & 0x1FFFFFu) << 42) |
           ((uint64_t)((uint32_t)c[1] & 0x1FFFFFu) << 21) | z;
}

static uint32_t bucket_of(const int32_t *c, uint32_t dims, uint32_t mask) {
    uint32_t h = (uint32_t)c[0] * 73856093u ^ (uint32_t)c[1] * 19349663u;
    if (dims == 3) h ^= (uint32_t)c[2] * 83492791u;
    return (h ^ (h >> 16)) & mask;
}

static void host_grid_free(host_grid *g) {
    free(g->start);
    free(g->items);
    free(g->key);
    free(g->slot_pos);
    free(g->coordinate);
}

static int host_grid_build(host_grid *g, const float *pos, uint32_t n, uint32_t dims,
                           double radius) {
    /* Four buckets a particle: few cells share one. */
    uint32_t table = 1;
    while (table < 4 * n)
        table <<= 1;
    g->cell = 2.0 * radius * (1.0 + 1e-5);
    g->mask = table - 1;
    g->start = calloc((size_t)table + 1, sizeof *g->start);
    g->items = malloc((size_t)n * sizeof *g->items);
    g->key = malloc((size_t)n * sizeof *g->key);
    g->slot_pos = malloc((size_t)n * dims * sizeof *g->slot_pos);
    g->coordinate = malloc((size_t)n * dims * sizeof *g->coordinate);
    if (!g->start || !g->items || !g->key || !g->slot_pos || !g->coordinate)
        return NGRID_ERR_OUT_OF_MEMORY;
    for (uint32_t i = 0; i < n; i++) {
        int32_t *c = g->coordinate + (size_t)i * dims;
        int finite = 1;
        for (uint32_t a = 0; a < dims; a++) {
            float x = pos[(size_t)i * dims + a];
            finite = finite && isfinite(x);
            c[a] = cell_coordinate(x, g->cell);
        }
        if (!finite) c[0] = INT32_MIN; /* never a neighbour */
        g->start[bucket_of(c, dims, g->mask) + 1]++;
    }
    for (uint32_t b = 0; b < table; b++)
        g->start[b + 1] += g->start[b];
    uint32_t *fill = malloc((size_t)table * sizeof *fill);
    if (!fill) return NGRID_ERR_OUT_OF_MEMORY;
    memcpy(fill, g->start, (size_t)table * sizeof *fill);
    for (uint32_t i = 0; i < n; i++) {
        const int32_t *c = g->coordinate + (size_t)i * dims;
        uint32_t slot = fill[bucket_of(c, dims, g->mask)]++;
        g->items[slot] = i;
        g->key[slot] = c[0] == INT32_MIN ? UINT64_MAX : cell_key(c, dims);
        memcpy(g->slot_pos + (size_t)slot * dims, pos + (size_t)i * dims, dims * sizeof(float));
    }
    free(fill);
    return NGRID_OK;
}

static int touching(const float *p, const float *q, uint32_t dims, double reach, int boxes) {
    double d2 = 0.0;
    for (uint32_t a = 0; a < dims; a++) {
        double d = (double)q[a] - (double)p[a];
        if (boxes && !(fabs(d) < reach)) return 0;
        d2 += d * d;
    }
    return boxes || d2 < reach * reach;
}

/* The histogram bin of cells a and b's offset (as cl/hash.cl's check). */
static uint32_t offset_bin(uint32_t a, uint32_t b, const uint32_t shape[3]) {
    uint32_t lx = shape[0], ly = shape[1];
    int64_t d[3] = {(int64_t)(a % lx) - (int64_t)(b % lx),
                    (int64_t)(a / lx % ly) - (int64_t)(b / lx % ly),
                    (int64_t)(a / lx / ly) - (int64_t)(b / lx / ly)};
    uint32_t bin = 0;
    for (int k = 2; k >= 0; k--) {
        int64_t v = d[k] < 0 ? -d[k] : d[k];
        bin = bin * BINS + (uint32_t)(v < BINS - 1 ? v : BINS - 1);
    }
    return bin;
}

/* The sample's exact contacts as (i, j) pairs into pairs[0 .. 2 * *count). */
typedef struct contact_list {
    uint32_t *pairs;
    size_t count, cap;
} contact_list;

static int contact_add(contact_list *l, uint32_t i, uint32_t j) {
    if (l->count == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 4096;
        uint32_t *grown = realloc(l->pairs, cap * 2 * sizeof *grown);
        if (!grown) return NGRID_ERR_OUT_OF_MEMORY;
        l->pairs = grown;
        l->cap = cap;
    }
    l->pairs[2 * l->count] = i;
    l->pairs[2 * l->count + 1] = j;
    l->count++;
    return NGRID_OK;
}

/* Exact contacts of the sampled particles, both directions, grouped by the
 * sampled id. */
static int sample_contacts(const ngrid_sim *sim, const float *pos, const host_grid *g,
                           const uint32_t *sample, uint32_t samples, contact_list *out) {
    uint32_t dims = sim->dims;
    double reach = 2.0 * sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200];
    int boxes = sim->iparam[NGRID_PARAM_SHAPE - 100] == NGRID_SHAPE_BOX;
    int zr = dims == 3 ? 1 : 0;
    for (uint32_t s = 0; s < samples; s++) {
        uint32_t i = sample[s];
        const int32_t *own = g->coordinate + (size_t)i * dims;
        const float *p = pos + (size_t)i * dims;
        if (own[0] == INT32_MIN) continue;
        for (int dz = -zr; dz <= zr; dz++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int32_t c[3] = {own[0] + dx, own[1] + dy, dims == 3 ? own[2] + dz : 0};
                    uint32_t b = bucket_of(c, dims, g->mask);
                    uint64_t want = cell_key(c, dims);
                    for (uint32_t k = g->start[b]; k < g->start[b + 1]; k++) {
                        /* Another cell hashed to this bucket is not a neighbour here. */
                        if (g->key[k] != want || g->items[k] == i) continue;
                        if (!touching(p, g->slot_pos + (size_t)k * dims, dims, reach, boxes))
                            continue;
                        int status = contact_add(out, i, g->items[k]);
                        if (status != NGRID_OK) return status;
                    }
                }
    }
    return NGRID_OK;
}

/* The recall table of contacts by per-axis offset under cell_of (cells by id). */
static void offset_table(const contact_list *l, const uint32_t *cell_of, const uint32_t shape[3],
                         ngridi_recall_table *out) {
    double hist[HISTOGRAM] = {0};
    for (size_t k = 0; k < l->count; k++)
        hist[offset_bin(cell_of[l->pairs[2 * k]], cell_of[l->pairs[2 * k + 1]], shape)] += 1.0;
    ngridi_recall_table_fill(hist, out);
}

static int shape_drifted(const uint32_t want[3], const uint32_t have[3]) {
    for (int a = 0; a < 3; a++) {
        double tolerance = SHAPE_DRIFT * have[a];
        if (fabs((double)want[a] - (double)have[a]) > (tolerance > 1.0 ? tolerance : 1.0)) return 1;
    }
    return 0;
}

/* ---- the check ---- */

typedef struct check_scratch {
    float *records;   /* cells float4 positions, w: the id's bits */
    float *pos, *vel; /* by id, dims each */
    uint32_t *fresh_cell_of, *fresh_id_of_cell;
    uint32_t *sample;
    host_grid grid;
    contact_list contacts;
} check_scratch;

static void scratch_free(check_scratch *s) {
    free(s->records);
    free(s->pos);
    free(s->vel);
    free(s->fresh_cell_of);
    free(s->fresh_id_of_cell);
    free(s->sample);
    host_grid_free(&s->grid);
    free(s->contacts.pairs);
}

/* Scatters the first dims floats of every real cell's float4 of values to
 * by_id, the cell's id read from the w of its record (spare cells skipped). */
static void scatter_by_id(const float *records, const float *values, uint32_t cells, uint32_t n,
                          uint32_t dims, float *by_id) {
    for (uint32_t c = 0; c < cells; c++) {
        uint32_t id;
        memcpy(&id, &records[(size_t)c * 4 + 3], sizeof id);
        if (id < n) memcpy(by_id + (size_t)id * dims, values + (size_t)c * 4, dims * sizeof(float));
    }
}

/* Reads the records back: positions by id. */
static int read_records(ngrid_sim *sim, check_scratch *s) {
    ngrid_context *ctx = sim->ctx;
    uint32_t n = sim->particle_count, dims = sim->dims, cells = sim->cells;
    s->records = malloc((size_t)cells * 4 * sizeof(float));
    s->pos = malloc((size_t)n * dims * sizeof(float));
    NGRIDI_FAIL_IF(ctx, !s->records || !s->pos, NGRID_ERR_OUT_OF_MEMORY,
                   "recall check: out of host memory");
    NGRIDI_CL(ctx,
              clEnqueueReadBuffer(ctx->queue, sim->state.pos[sim->state.cur], CL_TRUE, 0,
                                  (size_t)cells * 4 * sizeof(float), s->records, 0, NULL, NULL));
    scatter_by_id(s->records, s->records, cells, n, dims, s->pos);
    return NGRID_OK;
}

/* Velocities by id, for a re-placement. */
static int read_velocities(ngrid_sim *sim, check_scratch *s) {
    ngrid_context *ctx = sim->ctx;
    uint32_t n = sim->particle_count, dims = sim->dims, cells = sim->cells;
    float *records = malloc((size_t)cells * 4 * sizeof(float));
    s->vel = malloc((size_t)n * dims * sizeof(float));
    if (!records || !s->vel) {
        free(records);
        return ngridi_fail(ctx, NGRID_ERR_OUT_OF_MEMORY, "recall check: out of host memory");
    }
    cl_int err = clEnqueueReadBuffer(ctx->queue, sim->state.vel[sim->state.cur], CL_TRUE, 0,
                                     (size_t)cells * 4 * sizeof(float), records, 0, NULL, NULL);
    if (err == CL_SUCCESS) scatter_by_id(s->records, records, cells, n, dims, s->vel);
    free(records);
    NGRIDI_CL(ctx, err);
    return NGRID_OK;
}

/* Host-side failures carry no message of their own. */
static int host_status(ngrid_sim *sim, int status) {
    if (status == NGRID_ERR_OUT_OF_MEMORY)
        return ngridi_fail(sim->ctx, status, "recall check: out of host memory");
    return status;
}

/* Hands the contacts outside window (the exact check's found triples,
 * sorted by id, both directions of every pair) to the exact completion. */
static int hand_to_completion(ngrid_sim *sim, const uint32_t *found, uint32_t count,
                              const int window[3]) {
    uint32_t *owners = malloc(((size_t)count + 1) * sizeof *owners);
    uint32_t *start = malloc(((size_t)count + 2) * sizeof *start);
    uint32_t *partners = malloc(((size_t)count + 1) * sizeof *partners);
    int status = NGRID_OK;
    if (!owners || !start || !partners) {
        status = host_status(sim, NGRID_ERR_OUT_OF_MEMORY);
    } else {
        uint32_t owner_count = 0, listed = 0;
        for (uint32_t k = 0; k < count; k++) {
            const uint32_t *t = found + 3 * (size_t)k;
            if (ngridi_offset_in_window(t[2], window)) continue;
            if (owner_count == 0 || owners[owner_count - 1] != t[0]) {
                owners[owner_count] = t[0];
                start[owner_count++] = listed;
            }
            partners[listed++] = t[1];
        }
        start[owner_count] = listed;
        status = ngridi_completion_set(sim, owners, start, owner_count, partners);
    }
    free(owners);
    free(start);
    free(partners);
    return status;
}

/* What the check decided. */
typedef struct check_choice {
    int window[3];   /* the window from now on */
    int fallback;    /* the uniform grid from now on */
    int replace;     /* upload the fresh placement */
    int calm;        /* the next check's ngridi_check.calm */
    double estimate; /* recall of what runs now */
} check_choice;

static int same_window(const int a[3], const int b[3]) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

static check_choice choose(const ngrid_sim *sim, int valid, const ngridi_recall_table *current,
                           const ngridi_recall_table *fresh) {
    const ngridi_check *c = &sim->check;
    double target = sim->fparam[NGRID_PARAM_RECALL_TARGET - 200];
    check_choice out = {{sim->window[0], sim->window[1], sim->window[2]}, 0, 0, 0, 1.0};
    if (target <= 0.0) {
        /* A fixed window: the fresh placement only where it sees more. */
        out.replace = fresh && (!valid || ngridi_window_recall(fresh, sim->window) >=
                                              ngridi_window_recall(current, sim->window));
        out.estimate = ngridi_window_recall(out.replace ? fresh : current, sim->window);
        return out;
    }
    /* Aim above the target, so recall still meets it by the next check. */
    double aim = target + 0.5 * (1.0 - target);
    /* The current lattice keeps drifting as it did; a fresh one starts over. */
    const ngridi_recall_table *trend = c->last_recall_set ? &c->last_recall : NULL;
    int need_current[3], need_fresh[3];
    int has_current = valid && ngridi_window_cheapest(current, trend, aim, sim->dims, need_current);
    int has_fresh = fresh && ngridi_window_cheapest(fresh, NULL, aim, sim->dims, need_fresh);
    out.replace =
        fresh && (!valid || (has_fresh && (!has_current || ngridi_window_cells(need_fresh) <=
                                                               ngridi_window_cells(need_current))));
    const int *need = out.replace ? need_fresh : need_current;
    if (!(out.replace ? has_fresh : has_current) || (sim->iparam[NGRID_PARAM_LEAST_COST - 100] &&
                                                     ngridi_cost_prefers_uniform_grid(sim, need))) {
        /* No window reaches the aim, or the uniform grid is the cheaper way
         * to: it completes exactly. */
        out.fallback = 1;
        out.replace = 0;
        return out;
    }
    /* Change at once where the window in use falls short; move to a cheaper
     * one only after CALM_CHECKS in a row allow it. */
    const ngridi_recall_table *use = out.replace ? fresh : current;
    int holds = !out.replace && !c->fallback && ngridi_window_meets(use, trend, sim->window, aim);
    if (!holds || c->calm + 1 >= CALM_CHECKS)
        memcpy(out.window, need, sizeof out.window);
    else if (ngridi_window_cells(need) < ngridi_window_cells(sim->window))
        out.calm = c->calm + 1;
    out.estimate = ngridi_window_recall(use, out.window);
    return out;
}

/* Steps to the next check. A window that holds its shape and the aim
 * with room to spare, in a scene that has moved less than R since the last
 * check (moved: in R, over `steps` steps; < 0 unknown), is checked less and
 * less often, up to NGRIDI_CHECK_EVERY_MAX (the checks cost host time, the
 * more the larger the run); any change starts over at NGRIDI_CHECK_EVERY.
 * On the uniform grid, once its first interval is timed, the check only
 * asks whether a window would do again: after NGRIDI_FALLBACK_CHECK_EVERY
 * steps, then twice as long each time it stays, up to
 * NGRIDI_FALLBACK_CHECK_EVERY_MAX: each is a fresh placement on the host
 * (data/bench/NOTES.md, "Tuning constants"). */
static uint32_t next_interval(const ngrid_sim *sim, const check_choice *pick, int was_fallback,
                              const int window_before[3], double moved, uint64_t steps) {
    const ngridi_check *c = &sim->check;
    if (pick->fallback) {
        if (!was_fallback) return NGRIDI_CHECK_EVERY;
        uint32_t next = c->interval < NGRIDI_FALLBACK_CHECK_EVERY ? NGRIDI_FALLBACK_CHECK_EVERY
                                                                  : 2 * c->interval;
        return next < NGRIDI_FALLBACK_CHECK_EVERY_MAX ? next : NGRIDI_FALLBACK_CHECK_EVERY_MAX;
    }
    /* Fast motion halves it: an impact can fall between two checks. The
     * motion is taken per NGRIDI_CHECK_EVERY steps, so that the halved
     * interval does not halve it back. */
    double per_check = steps > 0 ? moved * NGRIDI_CHECK_EVERY / (double)steps : 0.0;
    if (moved > 0.0 && per_check > FAST_MOTION) return NGRIDI_CHECK_EVERY / 2;
    double target = sim->fparam[NGRID_PARAM_RECALL_TARGET - 200];
    double room = target + 0.75 * (1.0 - target);
    int steady = !was_fallback && !pick->replace && same_window(pick->window, window_before) &&
                 pick->estimate >= room && moved >= 0.0 && moved <= 1.0;
    if (!steady || c->interval < NGRIDI_CHECK_EVERY) return NGRIDI_CHECK_EVERY;
    return c->interval * 2 < NGRIDI_CHECK_EVERY_MAX ? c->interval * 2 : NGRIDI_CHECK_EVERY_MAX;
}

/* Hard contacts cannot wait a whole interval for a pair the completion did
 * not list: one that closes unlisted passes into its partner (the 3D dam:
 * 0.72 R with a check every 10 steps). The completion lists every pair
 * within the skin of touching (completed_beyond; the skin at least what
 * two particles close in a step), and the next check comes before two at
 * the fastest one's speed, head-on, cover it (closing: in R per step; 0
 * without hard contacts). */
static uint32_t hard_contact_interval(const check_choice *pick, uint32_t interval, double skin,
                                      double closing) {
    if (pick->fallback || !(closing > 0.0)) return interval;
    double covered = floor(skin / closing);
    if (covered < 1.0) return 1;
    return covered < (double)interval ? (uint32_t)covered : interval;
}

/* The host's exact contacts of a sample of particles, for a lattice the
 * device does not hold (a fresh placement, or none on the uniform grid). */
static int sample_on_host(ngrid_sim *sim, check_scratch *s) {
    uint32_t n = sim->particle_count;
    uint32_t samples = n < NGRIDI_CHECK_SAMPLES ? n : NGRIDI_CHECK_SAMPLES;
    s->sample = malloc((size_t)samples * sizeof *s->sample);
    if (!s->sample) return NGRID_ERR_OUT_OF_MEMORY;
    int status = host_grid_build(&s->grid, s->pos, n, sim->dims,
                                 sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200]);
    if (status != NGRID_OK) return status;
    for (uint32_t k = 0; k < samples; k++)
        s->sample[k] = samples == n ? k : (uint32_t)(ngridi_splitmix64(&sim->check.rng) % n);
    return sample_contacts(sim, s->pos, &s->grid, s->sample, samples, &s->contacts);
}

/* The check's host side, on the positions read back: the wanted shape;
 * the current lattice's recall table from a sample where the device did
 * not give it (sample_current); and, where it may pay (the first lattice,
 * the shape drifted, or recall below the target), a fresh placement in the
 * wanted shape and its table (*fresh_table = fresh), from a sample. */
static int host_part(ngrid_sim *sim, check_scratch *s, int sample_current,
                     ngridi_recall_table *current, uint32_t shape[3], ngridi_recall_table *fresh,
                     const ngridi_recall_table **fresh_table) {
    uint32_t n = sim->particle_count;
    int valid = sim->state.lattice_valid && !sim->check.fallback;
    ngridi_ng_wanted_shape(sim, s->pos, shape);
    if (sample_current) {
        int status = sample_on_host(sim, s);
        uint32_t *cell_of = malloc((size_t)n * sizeof *cell_of);
        if (status == NGRID_OK && !cell_of) status = NGRID_ERR_OUT_OF_MEMORY;
        for (uint32_t cell = 0; status == NGRID_OK && cell < sim->cells; cell++) {
            uint32_t id;
            memcpy(&id, &s->records[(size_t)cell * 4 + 3], sizeof id);
            if (id < n) cell_of[id] = cell;
        }
        if (status == NGRID_OK) offset_table(&s->contacts, cell_of, sim->lattice, current);
        free(cell_of);
        if (status != NGRID_OK) return status;
    }
    double target = sim->fparam[NGRID_PARAM_RECALL_TARGET - 200];
    if (valid && !shape_drifted(shape, sim->lattice) &&
        !(target > 0.0 && ngridi_window_recall(current, sim->window) < target))
        return NGRID_OK;
    uint64_t cells = (uint64_t)shape[0] * shape[1] * shape[2];
    s->fresh_id_of_cell = malloc((size_t)cells * sizeof(uint32_t));
    s->fresh_cell_of = malloc((size_t)n * sizeof(uint32_t));
    if (!s->fresh_id_of_cell || !s->fresh_cell_of) return NGRID_ERR_OUT_OF_MEMORY;
    int status = s->sample ? NGRID_OK : sample_on_host(sim, s);
    if (status == NGRID_OK)
        status = ngridi_lattice_place(s->pos, n, sim->dims, shape, s->fresh_id_of_cell);
    if (status != NGRID_OK) return status;
    for (uint64_t cell = 0; cell < cells; cell++)
        if (s->fresh_id_of_cell[cell] != UINT32_MAX)
            s->fresh_cell_of[s->fresh_id_of_cell[cell]] = (uint32_t)cell;
    offset_table(&s->contacts, s->fresh_cell_of, shape, fresh);
    *fresh_table = fresh;
    return NGRID_OK;
}

/* The window beyond which the completion lists near pairs. Hard contacts:
 * none, every near pair is listed, inside the window too, since the
 * lattice moves between checks and a pair the window held at the check may
 * leave it while still close (the 3D dam, least cost off: 0.29 R with the
 * window's misses alone completed, 0.064 R with every near pair, as on the
 * uniform grid). The list kernel skips those the window holds at the step. */
static const int *completed_beyond(const ngrid_sim *sim, const int window[3]) {
    static const int every[3] = {0, 0, 0};
    return ngridi_hard_contacts(sim) ? every : window;
}

/* The exact check on the device, into a recall table; the pairs it lists
 * for the completion include those within the skin of touching. */
static int exact_table(ngrid_sim *sim, const int window[3], double skin_radii,
                       ngridi_recall_table *table, uint32_t **found, uint32_t *found_count) {
    double hist[HISTOGRAM];
    float skin = (float)(skin_radii * sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200]);
    const int *beyond = completed_beyond(sim, window);
    uint32_t capacity = NGRIDI_EXACT_FOUND_CAP(sim->particle_count);
    int status = ngridi_exact_contacts(sim, beyond, skin, capacity, hist, found, found_count);
    /* Too many near pairs to list: hard contacts get the room they need,
     * else the contacts alone. */
    if (status == NGRID_OK && !*found && ngridi_hard_contacts(sim))
        status = ngridi_exact_contacts(sim, beyond, skin, *found_count, hist, found, found_count);
    else if (status == NGRID_OK && !*found && skin > 0.0f)
        status = ngridi_exact_contacts(sim, beyond, 0.0f, capacity, hist, found, found_count);
    if (status == NGRID_OK) ngridi_recall_table_fill(hist, table);
    return status;
}

int ngridi_check_run(ngrid_sim *sim) {
    ngridi_check *c = &sim->check;
    /* The steps queued before are theirs, not the check's, to time. */
    NGRIDI_CL(sim->ctx, clFinish(sim->ctx->queue));
    double start = now_ms();
    check_scratch s;
    memset(&s, 0, sizeof s);
    int valid = sim->state.lattice_valid && !c->fallback, was_fallback = c->fallback;
    int window_before[3];
    memcpy(window_before, sim->window, sizeof window_before);
    double target = sim->fparam[NGRID_PARAM_RECALL_TARGET - 200];
    int status = ngridi_cost_harvest(sim);
    if (status == NGRID_OK) status = read_records(sim, &s);
    uint64_t steps_since = sim->steps_done - c->last_pos_step;
    double moved = status == NGRID_OK ? motion_since_last(sim, s.pos) : -1.0;
    double closing = 0.0, skin = NGRIDI_CHECK_SKIN; /* R per step, R */
    /* Hard contacts with a recall target (the completion runs): the skin
     * from the fastest particle (on the device: one float read back). */
    if (status == NGRID_OK && ngridi_hard_contacts(sim) && target > 0.0) {
        double fastest = 0.0;
        status = ngridi_position_fastest(sim, &sim->state, &fastest);
        closing = 2.0 * fastest;
        if (closing > skin) skin = closing;
    }
    /* With a recall target, the lattice in use is checked whole, on the
     * device, and the contacts beyond the window go to the exact completion;
     * without one (the check only re-shapes) a host sample does. */
    ngridi_recall_table tables[2];
    memset(tables, 0, sizeof tables);
    ngridi_recall_table *current = &tables[0], *fresh = &tables[1];
    uint32_t *found = NULL, found_count = 0;
    int on_device = valid && target > 0.0;
    if (status == NGRID_OK && on_device)
        status = exact_table(sim, window_before, skin, current, &found, &found_count);
    const ngridi_recall_table *fresh_table = NULL;
    uint32_t shape[3];
    if (status == NGRID_OK)
        status = host_status(
            sim, host_part(sim, &s, valid && !on_device, current, shape, fresh, &fresh_table));
    if (status == NGRID_OK) {
        check_choice pick = choose(sim, valid, current, fresh_table);
        if (pick.replace) status = read_velocities(sim, &s);
        if (status == NGRID_OK && pick.replace)
            status = ngridi_ng_upload_placed(sim, s.pos, s.vel, shape, s.fresh_id_of_cell);
        if (status == NGRID_OK) status = ngridi_sim_set_window(sim, pick.window);
        /* With a recall target, what the window misses is completed, until
         * the next check looks again. The lists hold what lay outside the
         * window checked: a fresh lattice, or a window not within that one,
         * is checked again at once, or its misses would go uncompleted for an
         * interval (data/bench/NOTES.md, "Tuning constants"). */
        ngridi_completion_clear(sim);
        int recheck = pick.replace || (found && !ngridi_window_within(window_before, pick.window));
        if (status == NGRID_OK && target > 0.0 && !pick.fallback && recheck) {
            free(found);
            found = NULL;
            status = exact_table(sim, pick.window, skin, fresh, &found, &found_count);
            if (status == NGRID_OK) pick.estimate = ngridi_window_recall(fresh, pick.window);
        }
        if (status == NGRID_OK && target > 0.0 && !pick.fallback && found)
            status =
                hand_to_completion(sim, found, found_count, completed_beyond(sim, pick.window));
        if (status == NGRID_OK) {
            c->interval = hard_contact_interval(
                &pick, next_interval(sim, &pick, was_fallback, window_before, moved, steps_since),
                skin, closing);
            c->fallback = pick.fallback;
            c->calm = pick.calm;
            c->estimate = pick.estimate;
            const ngridi_recall_table *kept = pick.replace ? fresh : (valid ? current : NULL);
            c->last_recall_set = kept && !pick.fallback;
            if (c->last_recall_set) c->last_recall = *kept;
        }
    }
    free(found);
    scratch_free(&s);
    c->next_step = sim->steps_done + c->interval;
    c->ms = now_ms() - start;
    if (on_device) ngridi_cost_book_check(sim, c->ms);
    return status;
}
