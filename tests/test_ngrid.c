/* test_ngrid: the neighborhood grid itself, through the internal hooks:
 * lattice shape, the sorted state after a full sort (local-memory and
 * global-memory paths, ties, sentinels), and gather completeness: the device
 * finds exactly the contacts of the extended Moore window, no more, no less.
 * Also that the vector (CPU) kernels of both grids give the per-cell
 * kernels' bits. */
#include "test_util.h"

#include "internal.h"
#include "test_lattice.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- lattice shape ---- */

static void test_lattice_shape(void **state) {
    (void)state;
    const struct {
        uint32_t n, dims, x, y, z;
    } known[] = {
        {1, 3, 1, 1, 1},
        {2, 3, 2, 1, 1},
        {3, 3, 2, 2, 1},
        {4, 3, 2, 2, 1},
        {8, 3, 2, 2, 2},
        {9, 3, 4, 2, 2},
        {512, 3, 8, 8, 8},
        {1000, 3, 16, 8, 8},
        {1024, 3, 16, 8, 8},
        {1025, 3, 16, 16, 8},
        {3000, 3, 16, 16, 16},
        {4096, 3, 16, 16, 16},
        {262144, 3, 64, 64, 64},
        {16777216, 3, 256, 256, 256},
        {1, 2, 1, 1, 1},
        {2, 2, 2, 1, 1},
        {5, 2, 4, 2, 1},
        {64, 2, 8, 8, 1},
        {256, 2, 16, 16, 1},
        {1000, 2, 32, 32, 1},
        {2048, 2, 64, 32, 1},
        {3000, 2, 64, 64, 1},
        {4096, 2, 64, 64, 1},
        {262144, 2, 512, 512, 1},
        {16777216, 2, 4096, 4096, 1},
    };
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) {
        uint32_t s[3] = {0, 0, 0};
        ngridi_lattice_shape(known[i].n, known[i].dims, s);
        if (s[0] != known[i].x || s[1] != known[i].y || s[2] != known[i].z) {
            fail_msg("lattice_shape(%u, %u) = %ux%ux%u, expected %ux%ux%u", (unsigned)known[i].n,
                     (unsigned)known[i].dims, (unsigned)s[0], (unsigned)s[1], (unsigned)s[2],
                     (unsigned)known[i].x, (unsigned)known[i].y, (unsigned)known[i].z);
        }
    }
    /* The rule over a sweep of counts: powers of two, the smallest product >= n. */
    for (uint32_t dims = 2; dims <= 3; dims++) {
        for (uint32_t n = 1; n <= 70000; n += 1 + n / 7) {
            uint32_t s[3] = {0, 0, 0}, e[3];
            ngridi_lattice_shape(n, dims, s);
            ngt_expected_shape(n, dims, e);
            if (s[0] != e[0] || s[1] != e[1] || s[2] != e[2]) {
                fail_msg("lattice_shape(%u, %u) = %ux%ux%u, expected %ux%ux%u", (unsigned)n,
                         (unsigned)dims, (unsigned)s[0], (unsigned)s[1], (unsigned)s[2],
                         (unsigned)e[0], (unsigned)e[1], (unsigned)e[2]);
            }
        }
    }
}

static void test_sim_lattice(void **state) {
    /* The sim uses that shape, and a fresh sim is a valid lattice too. */
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t cases[][2] = {{1, 3}, {7, 3}, {1000, 3}, {1, 2}, {7, 2}, {3000, 2}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ngrid_sim *sim = ngt_sim_create(ctx, cases[i][0], cases[i][1]);
        ngt_lattice l = ngt_read_lattice(ctx, sim);
        float *pos = ngt_alloc(sizeof(float) * l.n * l.dims);
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, l.n));
        ngt_check_sorted(&l, pos, "fresh sim");
        NGT_OK(ctx, ngridi_sim_read_lattice(sim, l.pos4, NULL, l.cells)); /* vel may be NULL */
        free(pos);
        ngt_free_lattice(&l);
        ngrid_sim_destroy(sim);
    }
}

/* ---- sorted state ---- */

enum { SPREAD_UNIFORM, SPREAD_TIES, SPREAD_COINCIDENT };

static void fill_positions(uint32_t n, uint32_t dims, int spread, uint64_t seed, float *pos) {
    uint64_t s = seed;
    for (size_t i = 0; i < (size_t)n * dims; i++) {
        switch (spread) {
        case SPREAD_UNIFORM: pos[i] = ngt_uniform(&s, -0.95f, 0.95f); break;
        case SPREAD_TIES: /* five values per axis: most keys tie on the coordinate */
            pos[i] = -0.5f + 0.25f * (float)ngt_below(&s, 5);
            break;
        default: /* every particle at one point */ pos[i] = 0.125f; break;
        }
    }
}

static void check_sort_case(ngrid_context *ctx, uint32_t n, uint32_t dims, uint32_t cap,
                            int spread) {
    char what[128];
    snprintf(what, sizeof what, "n=%u dims=%u cap=%u spread=%d", (unsigned)n, (unsigned)dims,
             (unsigned)cap, spread);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngridi_sim_set_sort_line_cap(sim, cap);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    float *vel = ngt_alloc(sizeof(float) * n * dims);
    fill_positions(n, dims, spread, 1000 + n + dims + cap, pos);
    ngt_random_state(77 + n, n, dims, -0.01f, 0.01f, 0.0f, vel, NULL);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    ngt_check_sorted(&l, pos, what);
    /* Velocities travel with their particles. */
    for (uint32_t c = 0; c < l.cells; c++) {
        uint32_t id = ngt_cell_id(&l, c);
        if (id >= n) continue;
        if (memcmp(&l.vel4[4 * (size_t)c], &vel[(size_t)id * dims], sizeof(float) * dims) != 0) {
            fail_msg("%s: velocity of id %u did not follow it to cell %u", what, (unsigned)id,
                     (unsigned)c);
        }
    }
    ngt_free_lattice(&l);

    /* A second write (positions shuffled among ids) sorts from scratch again. */
    uint64_t s = 5;
    for (uint32_t i = n - 1; i > 0; i--) {
        uint32_t j = ngt_below(&s, i + 1);
        for (uint32_t a = 0; a < dims; a++) {
            float t = pos[(size_t)i * dims + a];
            pos[(size_t)i * dims + a] = pos[(size_t)j * dims + a];
            pos[(size_t)j * dims + a] = t;
        }
    }
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    l = ngt_read_lattice(ctx, sim);
    ngt_check_sorted(&l, pos, what);
    ngt_free_lattice(&l);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_sort_3d(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_sort_case(ctx, 4096, 3, 0, SPREAD_UNIFORM);
    check_sort_case(ctx, 1000, 3, 0, SPREAD_UNIFORM);
    check_sort_case(ctx, 777, 3, 0, SPREAD_UNIFORM);
    check_sort_case(ctx, 4096, 3, 0, SPREAD_TIES);
    check_sort_case(ctx, 1000, 3, 0, SPREAD_COINCIDENT);
}

static void test_sort_2d(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_sort_case(ctx, 4096, 2, 0, SPREAD_UNIFORM);
    check_sort_case(ctx, 3000, 2, 0, SPREAD_UNIFORM);
    check_sort_case(ctx, 1000, 2, 0, SPREAD_UNIFORM);
    check_sort_case(ctx, 2048, 2, 0, SPREAD_TIES);
    check_sort_case(ctx, 3000, 2, 0, SPREAD_COINCIDENT);
}

static void test_sort_global_fallback(void **state) {
    /* cap 4: every line is sorted by the global-memory path. */
    ngrid_context *ctx = ngt_ctx(state);
    check_sort_case(ctx, 4096, 3, 4, SPREAD_UNIFORM);
    check_sort_case(ctx, 1000, 3, 4, SPREAD_UNIFORM);
    check_sort_case(ctx, 1000, 3, 4, SPREAD_TIES);
    check_sort_case(ctx, 4096, 2, 4, SPREAD_UNIFORM);
    check_sort_case(ctx, 3000, 2, 4, SPREAD_UNIFORM);
    check_sort_case(ctx, 3000, 2, 4, SPREAD_TIES);
    check_sort_case(ctx, 1000, 3, 1, SPREAD_UNIFORM);
}

static void test_sort_mixed_paths(void **state) {
    /* Long axes global, short ones local: 1000 in 3D is 16x8x8, 2048 in 2D is
     * 64x32. */
    ngrid_context *ctx = ngt_ctx(state);
    check_sort_case(ctx, 1000, 3, 8, SPREAD_UNIFORM);
    check_sort_case(ctx, 2048, 2, 32, SPREAD_UNIFORM);
    check_sort_case(ctx, 2048, 2, 32, SPREAD_TIES);
}

static void test_sort_scene(void **state) {
    /* Scenes leave the lattice sorted too. */
    ngrid_context *ctx = ngt_ctx(state);
    const int scenes[] = {NGRID_SCENE_PAPER, NGRID_SCENE_RANDOM, NGRID_SCENE_CLUSTERED,
                          NGRID_SCENE_DAM};
    for (uint32_t dims = 2; dims <= 3; dims++) {
        const uint32_t n = 3000;
        ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
        float *pos = ngt_alloc(sizeof(float) * n * dims);
        for (size_t i = 0; i < sizeof scenes / sizeof scenes[0]; i++) {
            char what[64];
            snprintf(what, sizeof what, "scene %d dims %u", scenes[i], (unsigned)dims);
            NGT_OK(ctx, ngrid_sim_load_scene(sim, scenes[i], 3));
            NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
            ngt_lattice l = ngt_read_lattice(ctx, sim);
            ngt_check_sorted(&l, pos, what);
            ngt_free_lattice(&l);
        }
        free(pos);
        ngrid_sim_destroy(sim);
    }
}

/* ---- gather ---- */

static void check_gather(ngrid_context *ctx, uint32_t n, uint32_t dims, uint32_t r) {
    char what[96];
    snprintf(what, sizeof what, "gather n=%u dims=%u r=%u", (unsigned)n, (unsigned)dims,
             (unsigned)r);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, r));
    ngt_freeze_physics(ctx, sim);
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    uint32_t *dev = ngt_alloc(sizeof(uint32_t) * n);
    uint32_t *cpu = ngt_alloc(sizeof(uint32_t) * n);
    uint32_t *all = ngt_alloc(sizeof(uint32_t) * n);
    ngt_dense_positions(n, dims, radius, 4.0, 31 * n + 7 * r + dims, pos);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, dev, n));
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    /* The premise: nothing moved, so this is the lattice the gather saw
     * (whether or not it is sorted: test_sort_* judge the order). */
    ngt_check_permutation(&l, pos, what);

    ngt_window_counts(&l, r, radius, cpu);
    ngt_brute_counts(pos, n, dims, radius, all);
    uint32_t bad = 0, first = 0;
    for (uint32_t i = 0; i < n; i++) {
        if (dev[i] != cpu[i] && bad++ == 0) first = i;
        if (cpu[i] > all[i]) fail_msg("%s: window count above brute force for id %u", what, i);
    }
    if (bad) {
        fail_msg("%s: %u particles with wrong contact counts; first id %u: device %u, "
                 "window %u (brute force %u)",
                 what, (unsigned)bad, (unsigned)first, (unsigned)dev[first], (unsigned)cpu[first],
                 (unsigned)all[first]);
    }
    uint64_t sum = ngt_sum_counts(dev, n), exact = ngt_sum_counts(all, n);
    if (sum % 2 != 0) fail_msg("%s: contact count sum %llu is odd", what, (unsigned long long)sum);
    if (sum == 0) fail_msg("%s: no contacts found in a dense configuration", what);
    print_message("%s: %llu of %llu contact ends (recall %.4f)\n", what, (unsigned long long)sum,
                  (unsigned long long)exact, exact ? (double)sum / (double)exact : 1.0);
    ngt_free_lattice(&l);
    free(pos);
    free(dev);
    free(cpu);
    free(all);
    ngrid_sim_destroy(sim);
}

static void test_gather_3d(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t r = 1; r <= 3; r++)
        check_gather(ctx, 3000, 3, r);
    check_gather(ctx, 4096, 3, 2);
}

static void test_gather_2d(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t r = 1; r <= 3; r++)
        check_gather(ctx, 1000, 2, r);
    check_gather(ctx, 4096, 2, 2);
}

static void test_gather_global_sort(void **state) {
    /* The same through the global-memory sort. */
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 1000, dims = 3, r = 2;
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngridi_sim_set_sort_line_cap(sim, 4);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, r));
    ngt_freeze_physics(ctx, sim);
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    uint32_t *dev = ngt_alloc(sizeof(uint32_t) * n), *cpu = ngt_alloc(sizeof(uint32_t) * n);
    ngt_dense_positions(n, dims, radius, 4.0, 99, pos);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, dev, n));
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    ngt_check_permutation(&l, pos, "gather after global sort");
    ngt_window_counts(&l, r, radius, cpu);
    for (uint32_t i = 0; i < n; i++) {
        if (dev[i] != cpu[i]) {
            fail_msg("id %u: device %u contacts, window %u", (unsigned)i, (unsigned)dev[i],
                     (unsigned)cpu[i]);
        }
    }
    ngt_free_lattice(&l);
    free(pos);
    free(dev);
    free(cpu);
    ngrid_sim_destroy(sim);
}

static void check_full_window(ngrid_context *ctx, uint32_t n, uint32_t dims) {
    /* r = 8 covers a lattice of at most 9 cells per axis from any cell: the
     * gather is then exact and must equal brute force. */
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 8));
    ngt_freeze_physics(ctx, sim);
    for (int a = 0; a < 3; a++)
        assert_true(sim->lattice[a] <= 9);
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    uint32_t *dev = ngt_alloc(sizeof(uint32_t) * n), *all = ngt_alloc(sizeof(uint32_t) * n);
    ngt_dense_positions(n, dims, radius, 4.0, 5 + dims, pos);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, dev, n));
    ngt_brute_counts(pos, n, dims, radius, all);
    for (uint32_t i = 0; i < n; i++) {
        if (dev[i] != all[i]) {
            fail_msg("n=%u dims=%u r=8, id %u: device %u contacts, brute force %u", (unsigned)n,
                     (unsigned)dims, (unsigned)i, (unsigned)dev[i], (unsigned)all[i]);
        }
    }
    assert_true(ngt_sum_counts(dev, n) > 0);
    free(pos);
    free(dev);
    free(all);
    ngrid_sim_destroy(sim);
}

static void test_gather_full_window(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_full_window(ctx, 512, 3); /* 8x8x8 */
    check_full_window(ctx, 500, 3); /* with sentinels */
    check_full_window(ctx, 64, 2);  /* 8x8 */
    check_full_window(ctx, 60, 2);
}

/* A simulation of `method` with its contact kernel forced to `path`, from
 * (pos, vel); generic builds get an attraction term too, so every term runs. */
static ngrid_sim *path_sim(ngrid_context *ctx, uint32_t n, uint32_t dims, int method, uint32_t r,
                           int specialize, int path, const float *pos, const float *vel) {
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngridi_sim_set_gather_path(sim, path);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_METHOD, method));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, r));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SPECIALIZE, specialize));
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_ATTRACTION, specialize ? 0.0 : 0.01));
    /* A physical integrator: its stiffness guard reads the contact count
     * each kernel writes beside its sums (cl/physics.cl). */
    NGT_OK(ctx,
           ngrid_sim_set_param_i(sim, NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_SYMPLECTIC_EULER));
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    return sim;
}

/* Runs 12 steps from (pos, vel) through one gather kernel and returns the
 * raw lattice and contact counts it ends with. */
static void run_gather_path(ngrid_context *ctx, uint32_t n, uint32_t dims, uint32_t r,
                            int specialize, int path, const float *pos, const float *vel,
                            float *lattice, uint32_t *counts) {
    ngrid_sim *sim =
        path_sim(ctx, n, dims, NGRID_METHOD_NEIGHBORHOOD_GRID, r, specialize, path, pos, vel);
    NGT_OK(ctx, ngrid_sim_step(sim, 12));
    NGT_OK(ctx, ngridi_sim_read_lattice(sim, lattice, NULL, sim->cells));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
    ngrid_sim_destroy(sim);
}

/* The path tests' state: dense positions (seed pos_seed) and velocities
 * uniform in +-0.01 (seed vel_seed), the first `crowd` particles then moved
 * within R of one point (same generator), and particles 1 and 2 coincident. */
static void path_state(uint32_t n, uint32_t dims, float radius, uint64_t pos_seed,
                       uint64_t vel_seed, uint32_t crowd, float *pos, float *vel) {
    ngt_dense_positions(n, dims, radius, 4.0, pos_seed, pos);
    uint64_t rng = vel_seed;
    for (size_t i = 0; i < (size_t)n * dims; i++)
        vel[i] = ngt_uniform(&rng, -0.01f, 0.01f);
    for (uint32_t i = 0; i < crowd; i++)
        for (uint32_t k = 0; k < dims; k++)
            pos[i * dims + k] = 0.1f + ngt_uniform(&rng, 0.0f, radius);
    for (uint32_t k = 0; k < dims; k++)
        pos[2 * dims + k] = pos[dims + k];
}

static void test_gather_paths_agree(void **state) {
    /* The row kernel (a vector lane per cell, CPUs) and the per-cell kernel
     * execute the same arithmetic in the same order: the same bits, on rows
     * that are not a multiple of the vector width, with coincident pairs,
     * specialized or not, with 16, 8 and 4 lanes at every unrolled radius.
     * A context of its own: these variants would crowd the shared cache. */
    (void)state;
    ngrid_context *ctx = NULL;
    if (ngrid_context_create(NULL, &ctx) != NGRID_OK)
        fail_msg("ngrid_context_create: %s", ngrid_context_errmsg(ctx));
    for (int lattice = 0; lattice < 4; lattice++) {
        /* 3D 16x16x16 and 8x4x4, 2D 32x32 and 8x8: rows shorter than a vector too. */
        const uint32_t dims = lattice < 2 ? 3 : 2;
        const uint32_t n = (const uint32_t[]){3000, 100, 1000, 50}[lattice];
        ngrid_sim *probe = ngt_sim_create(ctx, n, dims);
        const size_t cells = probe->cells;
        const float radius = ngt_radius(probe);
        ngrid_sim_destroy(probe);
        float *pos = ngt_alloc(sizeof(float) * n * dims),
              *vel = ngt_alloc(sizeof(float) * n * dims);
        path_state(n, dims, radius, 17 + dims, 5, 0, pos, vel);
        float *rows = ngt_alloc(sizeof(float) * 4 * cells),
              *per_cell = ngt_alloc(sizeof(float) * 4 * cells);
        uint32_t *rows_counts = ngt_alloc(sizeof(uint32_t) * n),
                 *cell_counts = ngt_alloc(sizeof(uint32_t) * n);
        const uint32_t device_width = ctx->row_width;
        for (uint32_t width = 4; width <= 16; width *= 2) {
            /* Every lane count the library picks from (per device). */
            ngridi_context_set_row_width(ctx, width);
            for (uint32_t r = 1; r <= 3; r++) {
                for (int specialize = 0; specialize <= 1; specialize++) {
                    if (!specialize && r != 2) continue; /* generic: r is a run-time value */
                    run_gather_path(ctx, n, dims, r, specialize, NGRIDI_GATHER_PATH_ROWS, pos, vel,
                                    rows, rows_counts);
                    run_gather_path(ctx, n, dims, r, specialize, NGRIDI_GATHER_PATH_CELLS, pos, vel,
                                    per_cell, cell_counts);
                    if (memcmp(rows, per_cell, sizeof(float) * 4 * cells) != 0 ||
                        memcmp(rows_counts, cell_counts, sizeof(uint32_t) * n) != 0)
                        fail_msg("dims %u r=%u %u lanes specialize=%d: row and per-cell gathers "
                                 "differ",
                                 (unsigned)dims, (unsigned)r, (unsigned)width, specialize);
                    assert_true(ngt_sum_counts(rows_counts, n) > 0);
                }
            }
        }
        ngridi_context_set_row_width(ctx, device_width);
        free(pos);
        free(vel);
        free(rows);
        free(per_cell);
        free(rows_counts);
        free(cell_counts);
    }
    ngrid_context_destroy(ctx);
}

/* What `steps` uniform-grid steps from (pos, vel) end with, through one
 * collide kernel. */
typedef struct collide_run {
    float *pos, *vel;
    uint32_t *counts;
    double deepest; /* NGRID_METRIC_MAX_PENETRATION: the per-record overlaps */
} collide_run;

static void run_collide_path(ngrid_context *ctx, uint32_t n, uint32_t dims, int specialize,
                             int path, int steps, const float *pos, const float *vel,
                             collide_run *out) {
    ngrid_sim *sim =
        path_sim(ctx, n, dims, NGRID_METHOD_UNIFORM_GRID, 2, specialize, path, pos, vel);
    assert_int_equal(ngridi_uses_lane_kernels(sim), path == NGRIDI_GATHER_PATH_ROWS);
    /* The uniform grid's variants run at most 8 lanes (ngridi_lane_width). */
    assert_int_equal(sim->kernels->lane_width, ctx->row_width > 8 ? 8 : ctx->row_width);
    NGT_OK(ctx, ngrid_sim_step(sim, steps));
    NGT_OK(ctx, ngrid_sim_read_state(sim, out->pos, out->vel, n));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, out->counts, n));
    NGT_OK(ctx, ngrid_sim_measure(sim, NGRID_METRIC_MAX_PENETRATION, &out->deepest));
    ngrid_sim_destroy(sim);
}

static collide_run collide_run_alloc(uint32_t n, uint32_t dims) {
    collide_run r = {ngt_alloc(sizeof(float) * n * dims), ngt_alloc(sizeof(float) * n * dims),
                     ngt_alloc(sizeof(uint32_t) * n), 0.0};
    return r;
}

static void collide_run_free(collide_run *r) {
    free(r->pos);
    free(r->vel);
    free(r->counts);
}

/* n particles, the first `crowd` within R of one point, particles 1 and 2
 * coincident: both collide kernels, 1 and 12 steps, 4, 8 and 16 lanes (16 runs
 * as 8: the variant's width is asserted),
 * specialized (and generic at the device's width). */
static void check_collide_paths(ngrid_context *ctx, uint32_t n, uint32_t dims, uint32_t crowd) {
    const uint32_t device_width = ctx->row_width;
    /* The uniform grid runs at most 8 lanes (ngridi_lane_width). */
    const uint32_t device_lanes = device_width > 8 ? 8 : device_width;
    ngrid_sim *probe = ngt_sim_create(ctx, n, dims);
    const float radius = ngt_radius(probe);
    ngrid_sim_destroy(probe);
    const size_t values = (size_t)n * dims;
    float *pos = ngt_alloc(sizeof(float) * values), *vel = ngt_alloc(sizeof(float) * values);
    path_state(n, dims, radius, 29 + dims, 9, crowd, pos, vel);
    collide_run lanes = collide_run_alloc(n, dims), records = collide_run_alloc(n, dims);
    for (uint32_t width = 4; width <= 16; width *= 2) {
        ngridi_context_set_row_width(ctx, width);
        for (int specialize = 0; specialize <= 1; specialize++) {
            if (!specialize && width != device_lanes) continue; /* generic: one width */
            for (int steps = 1; steps <= 12; steps += 11) {
                run_collide_path(ctx, n, dims, specialize, NGRIDI_GATHER_PATH_ROWS, steps, pos, vel,
                                 &lanes);
                run_collide_path(ctx, n, dims, specialize, NGRIDI_GATHER_PATH_CELLS, steps, pos,
                                 vel, &records);
                if (memcmp(lanes.pos, records.pos, sizeof(float) * values) != 0 ||
                    memcmp(lanes.vel, records.vel, sizeof(float) * values) != 0 ||
                    memcmp(lanes.counts, records.counts, sizeof(uint32_t) * n) != 0 ||
                    lanes.deepest != records.deepest)
                    fail_msg("n=%u dims %u, %u lanes, specialize=%d, %d steps: the lane and "
                             "per-record collides differ",
                             (unsigned)n, (unsigned)dims, (unsigned)width, specialize, steps);
                uint32_t most = 0;
                for (uint32_t i = 0; i < n; i++)
                    most = lanes.counts[i] > most ? lanes.counts[i] : most;
                /* After one step the crowd still touches itself (and, among
                 * the others, still overlaps: the deepest overlap compared
                 * above is not 0). */
                if (steps == 1 && (most < crowd - 1 || (n > crowd && !(lanes.deepest > 0.0))))
                    fail_msg("n=%u dims %u: most contacts %u, deepest overlap %g R", (unsigned)n,
                             (unsigned)dims, (unsigned)most, lanes.deepest);
            }
        }
    }
    ngridi_context_set_row_width(ctx, device_width);
    collide_run_free(&lanes);
    collide_run_free(&records);
    free(pos);
    free(vel);
}

static void test_collide_paths_agree(void **state) {
    /* The uniform grid's lane collide (a vector lane per record, CPUs) visits
     * each particle's candidates in the per-record kernel's order with the
     * same arithmetic: the same bits and the same deepest overlap, with
     * ranges longer than a vector (a crowd of 40 within R of a point), a
     * coincident pair, and lattices of fewer records than lanes (n = 3, 5:
     * lanes past the end and sentinels). */
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_collide_paths(ctx, 2001, dims, 40);
        check_collide_paths(ctx, 5, dims, 5);
        check_collide_paths(ctx, 3, dims, 3);
    }
}

static void test_metric_probe_widths(void **state) {
    /* A neighborhood-grid sim measures against the uniform grid's kernels of
     * its own variant, which on a 16-lane device run 16 lanes: every width
     * must measure the same values. */
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t device_width = ctx->row_width, n = 2001, dims = 3;
    static const int metrics[] = {NGRID_METRIC_CONTACT_RECALL, NGRID_METRIC_FORCE_ERROR,
                                  NGRID_METRIC_MAX_PENETRATION};
    ngrid_sim *probe = ngt_sim_create(ctx, n, dims);
    const float radius = ngt_radius(probe);
    ngrid_sim_destroy(probe);
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    path_state(n, dims, radius, 41, 3, 40, pos, vel);
    double first[3] = {0.0, 0.0, 0.0};
    for (uint32_t width = 4; width <= 16; width *= 2) {
        ngridi_context_set_row_width(ctx, width);
        ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
        assert_int_equal(sim->kernels->lane_width, width);
        NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
        NGT_OK(ctx, ngrid_sim_step(sim, 2));
        for (int m = 0; m < 3; m++) {
            double value = NAN;
            NGT_OK(ctx, ngrid_sim_measure(sim, metrics[m], &value));
            if (width == 4) first[m] = value;
            if (!(value == first[m]) || !isfinite(value))
                fail_msg("metric %d: %.17g with %u lanes, %.17g with 4", metrics[m], value,
                         (unsigned)width, first[m]);
        }
        ngrid_sim_destroy(sim);
    }
    if (!(first[2] > 0.0)) fail_msg("no overlap: the penetration compared nothing");
    ngridi_context_set_row_width(ctx, device_width);
    free(pos);
    free(vel);
}

static void test_counts_even_paper(void **state) {
    /* Under the default physics the symmetric window keeps the sum even. */
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        const uint32_t n = 4096;
        ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
        uint32_t *counts = ngt_alloc(sizeof(uint32_t) * n);
        NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 42));
        for (int round = 0; round < 3; round++) {
            NGT_OK(ctx, ngrid_sim_step(sim, 4));
            NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
            uint64_t sum = ngt_sum_counts(counts, n);
            if (sum % 2 != 0 || sum == 0) {
                fail_msg("paper dims %u after %d steps: contact sum %llu", (unsigned)dims,
                         4 * (round + 1), (unsigned long long)sum);
            }
        }
        free(counts);
        ngrid_sim_destroy(sim);
    }
}

static void test_wide_window_large_lattice(void **state) {
    /* Wide windows over a lattice of many row work-items: the largest
     * unrolled radius (3) and the first ones that are not. Unrolling r = 4
     * once crashed here: its unrolled copies kept private temporaries for
     * each of PoCL's default 4096 work-items of a group on one thread's
     * stack. The window is symmetric, so the contact sum stays even. */
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 65536;
    uint32_t *counts = ngt_alloc(sizeof(uint32_t) * n);
    for (uint32_t r = 3; r <= 5; r++) {
        ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
        NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, r));
        NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 3));
        NGT_OK(ctx, ngrid_sim_step(sim, 2));
        NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
        uint64_t sum = ngt_sum_counts(counts, n);
        if (sum == 0 || sum % 2 != 0)
            fail_msg("r=%u, 65,536: contact sum %llu", (unsigned)r, (unsigned long long)sum);
        ngrid_sim_destroy(sim);
    }
    free(counts);
}

/* A window change rebuilds only the neighborhood grid's programs, its sort
 * and its gather (src/program.c): the uniform grid's, the brute force's, the
 * metrics' and the step's kernels are those of the variant before. */
static void test_window_rebuilds_only_ng(void **state) {
    (void)state;
    ngrid_context *ctx = NULL;
    if (ngrid_context_create(NULL, &ctx) != NGRID_OK)
        fail_msg("ngrid_context_create: %s", ngrid_context_errmsg(ctx));
    ngrid_sim *sim = ngt_sim_create(ctx, 1000, 3);
    const ngridi_kernels *before = sim->kernels;
    int programs = ctx->program_count;
    assert_int_equal(programs, NGRIDI_PROGRAM_GROUPS);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 3));
    const ngridi_kernels *after = sim->kernels;
    assert_ptr_not_equal(before, after);
    assert_int_equal(ctx->program_count, programs + 2);
    assert_ptr_not_equal(before->gather, after->gather);
    assert_ptr_not_equal(before->sort_lines, after->sort_lines);
    assert_ptr_equal(before->hash_collide, after->hash_collide);
    assert_ptr_equal(before->hash_check, after->hash_check);
    assert_ptr_equal(before->brute_collide, after->brute_collide);
    assert_ptr_equal(before->reduce, after->reduce);
    assert_ptr_equal(before->integrate, after->integrate);
    /* Back to the first window: its variant, cached, builds nothing. */
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 2));
    assert_ptr_equal(sim->kernels, before);
    assert_int_equal(ctx->program_count, programs + 2);
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    ngrid_sim_destroy(sim);
    ngrid_context_destroy(ctx);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lattice_shape),
        cmocka_unit_test(test_sim_lattice),
        cmocka_unit_test(test_sort_3d),
        cmocka_unit_test(test_sort_2d),
        cmocka_unit_test(test_sort_global_fallback),
        cmocka_unit_test(test_sort_mixed_paths),
        cmocka_unit_test(test_sort_scene),
        cmocka_unit_test(test_gather_3d),
        cmocka_unit_test(test_gather_2d),
        cmocka_unit_test(test_gather_global_sort),
        cmocka_unit_test(test_gather_full_window),
        cmocka_unit_test(test_gather_paths_agree),
        cmocka_unit_test(test_collide_paths_agree),
        cmocka_unit_test(test_metric_probe_widths),
        cmocka_unit_test(test_counts_even_paper),
        cmocka_unit_test(test_wide_window_large_lattice),
        cmocka_unit_test(test_window_rebuilds_only_ng),
    };
    return cmocka_run_group_tests_name("ngrid", tests, ngt_group_setup, ngt_group_teardown);
}
