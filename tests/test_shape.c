/* Lattices of any shape (issue 17): the shape chosen from the extents, the
 * full sort and the placement on odd shapes, gathers on odd shapes against
 * brute force, and the recall check and target on a moving scene. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_lattice.h"

static uint64_t product(const uint32_t s[3]) { return (uint64_t)s[0] * s[1] * s[2]; }

/* Positions uniform in a box of the given side lengths (z ignored in 2D). */
static float *box_positions(uint32_t n, uint32_t dims, const double side[3], uint64_t seed) {
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t a = 0; a < dims; a++)
            pos[(size_t)i * dims + a] = (float)(side[a] * ngt_unit(&seed));
    return pos;
}

/* Extents to shape: cells per axis in proportion to the extents, product
 * >= n and within the capacity, for layers, cubes and sticks. */
static void test_shape_from_extents(void **state) {
    (void)state;
    static const struct {
        uint32_t n, dims;
        double side[3];
        uint32_t expect[3]; /* 0: only the proportions are checked */
    } cases[] = {
        {32768, 3, {2.0, 0.25, 2.0}, {0, 0, 0}}, /* a collapsed layer */
        {68921, 3, {1.0, 1.0, 1.0}, {0, 0, 0}},  /* 41^3 in a cube */
        {4096, 3, {1.0, 1.0, 1.0}, {16, 16, 16}}, {32761, 2, {1.0, 1.0, 0.0}, {181, 181, 1}},
        {1000, 3, {8.0, 0.001, 8.0}, {0, 1, 0}}, /* one cell thick */
        {500, 2, {4.0, 0.5, 0.0}, {0, 0, 1}},     {7, 3, {1.0, 1.0, 1.0}, {0, 0, 0}},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        uint32_t n = cases[k].n, dims = cases[k].dims, s[3];
        float *pos = box_positions(n, dims, cases[k].side, 7 + k);
        uint32_t capacity = ngridi_lattice_capacity(n, dims);
        ngridi_lattice_shape_auto(pos, n, dims, 1e-4, capacity, s);
        free(pos);
        assert_true(product(s) >= n);
        assert_true(product(s) <= capacity);
        /* Removing a cell from any axis would no longer hold n. */
        for (uint32_t a = 0; a < dims; a++)
            assert_true(s[a] == 1 || product(s) / s[a] * (s[a] - 1) < n);
        if (dims == 2) assert_int_equal(s[2], 1);
        for (uint32_t a = 0; a < 3; a++)
            if (cases[k].expect[a]) assert_int_equal(s[a], cases[k].expect[a]);
        /* Cell spacing within 35% across the axes wider than a cell. */
        double lo = INFINITY, hi = 0.0;
        for (uint32_t a = 0; a < dims; a++) {
            if (s[a] < 4) continue;
            double spacing = cases[k].side[a] / s[a];
            lo = spacing < lo ? spacing : lo;
            hi = spacing > hi ? spacing : hi;
        }
        if (hi > 0.0) assert_true(hi / lo < 1.35);
    }
    /* A few outliers far away leave the shape as it was. */
    uint32_t n = 32768, with[3], without[3];
    double layer[3] = {2.0, 0.25, 2.0};
    float *pos = box_positions(n, 3, layer, 99);
    uint32_t capacity = ngridi_lattice_capacity(n, 3);
    ngridi_lattice_shape_auto(pos, n, 3, 1e-4, capacity, without);
    for (uint32_t i = 0; i < 40; i++)
        pos[(size_t)i * 797 * 3 + 1] = 50.0f; /* sprayed far above (ids < n) */
    ngridi_lattice_shape_auto(pos, n, 3, 1e-4, capacity, with);
    free(pos);
    for (int a = 0; a < 3; a++)
        assert_int_equal(with[a], without[a]);
    assert_true(without[1] * 4 < without[0]);
}

/* Scrambled records in a forced shape: the device's full sort must leave
 * every line of every axis in order, on every sort path. */
static void sort_forced_shape(ngrid_context *ctx, uint32_t n, uint32_t dims,
                              const uint32_t shape[3], int path, uint64_t seed) {
    char what[96];
    snprintf(what, sizeof what, "%ux%ux%u (n %u) path %d", (unsigned)shape[0], (unsigned)shape[1],
             (unsigned)shape[2], (unsigned)n, path);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims); /* no step: no check re-shapes it */
    assert_true(product(shape) <= sim->cell_capacity);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    ngt_random_state(seed, n, dims, -1.0f, 1.0f, 0.0f, pos, NULL);
    /* Ids in cell order: positions at random, nothing sorted; spare cells
     * spread over the lattice rather than at its end. */
    uint64_t cells = product(shape);
    uint32_t *id_of_cell = ngt_alloc(sizeof(uint32_t) * cells);
    for (uint64_t c = 0; c < cells; c++)
        id_of_cell[c] = UINT32_MAX;
    for (uint32_t i = 0; i < n; i++)
        id_of_cell[(uint64_t)i * cells / n] = i;
    ngridi_sim_set_sort_path(sim, path);
    NGT_OK(ctx, ngridi_ng_upload_placed(sim, pos, NULL, shape, id_of_cell));
    uint32_t got[3];
    NGT_OK(ctx, ngrid_sim_lattice_shape(sim, got));
    assert_memory_equal(got, shape, sizeof got);
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    /* The spare cells' sentinels reach the far end of every line. */
    ngt_check_sorted(&l, pos, what);
    ngt_free_lattice(&l);
    free(id_of_cell);
    free(pos);
    ngrid_sim_destroy(sim);
}

static void test_full_sort_odd_shapes(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    static const struct {
        uint32_t n, dims, shape[3];
    } cases[] = {
        {65000, 3, {41, 41, 39}}, {100, 3, {7, 3, 5}}, {32700, 2, {181, 181, 1}},
        {1000, 3, {40, 1, 26}},   {17, 3, {17, 1, 1}}, {3000, 2, {3, 1001, 1}},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        sort_forced_shape(ctx, cases[k].n, cases[k].dims, cases[k].shape, NGRIDI_SORT_PATH_AUTO,
                          11 + k);
    /* Each kernel of the full sort on a shape of odd lines. */
    const uint32_t odd[3] = {13, 7, 11};
    for (int path = NGRIDI_SORT_PATH_SERIAL; path <= NGRIDI_SORT_PATH_GLOBAL; path++)
        sort_forced_shape(ctx, 1000, 3, odd, path, 40 + (uint64_t)path);
}

/* The placement by median splits is sorted as it is made: the full sort
 * that confirms it moves nothing, and it holds every particle once. */
static void test_placement_is_sorted(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t counts[] = {1, 100, 4097, 30000};
    for (uint32_t dims = 2; dims <= 3; dims++) {
        for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
            uint32_t n = counts[k];
            ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
            NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
            float *pos = ngt_alloc(sizeof(float) * n * dims);
            double side[3] = {1.5, 0.2, 0.9};
            float *layer = box_positions(n, dims, side, 5 + k);
            memcpy(pos, layer, sizeof(float) * n * dims);
            free(layer);
            NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
            assert_int_equal(sim->sort_rounds, 1);
            ngt_lattice l = ngt_read_lattice(ctx, sim);
            ngt_check_sorted(&l, pos, "median-split placement");
            ngt_free_lattice(&l);
            free(pos);
            ngrid_sim_destroy(sim);
        }
    }
}

/* A window that covers the whole lattice finds every contact: on odd shapes
 * both gather kernels must give brute force's counts exactly. */
static void test_gather_odd_shapes_equals_brute(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    static const struct {
        uint32_t n, dims, shape[3];
    } cases[] = {{100, 3, {7, 3, 5}}, {60, 2, {13, 5, 1}}, {17, 3, {17, 1, 1}}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        uint32_t n = cases[k].n, dims = cases[k].dims;
        for (int path = NGRIDI_GATHER_PATH_CELLS; path <= NGRIDI_GATHER_PATH_ROWS; path++) {
            /* Cubic and a fixed radius: no check re-shapes the forced lattice. */
            ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
            NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_LATTICE, NGRID_LATTICE_CUBIC));
            NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
            NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 8));
            ngt_freeze_physics(ctx, sim);
            ngridi_sim_set_gather_path(sim, path);
            float radius = ngt_radius(sim);
            float *pos = ngt_alloc(sizeof(float) * n * dims);
            ngt_dense_positions(n, dims, radius, 6.0, 21 + k, pos);
            uint64_t cells = product(cases[k].shape);
            uint32_t *id_of_cell = ngt_alloc(sizeof(uint32_t) * cells);
            NGT_OK(ctx, ngridi_lattice_place(pos, n, dims, cases[k].shape, id_of_cell));
            NGT_OK(ctx, ngridi_ng_upload_placed(sim, pos, NULL, cases[k].shape, id_of_cell));
            NGT_OK(ctx, ngrid_sim_step(sim, 1));
            uint32_t *got = ngt_alloc(sizeof(uint32_t) * n),
                     *want = ngt_alloc(sizeof(uint32_t) * n);
            NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, got, n));
            ngt_brute_counts(pos, n, dims, radius, want);
            assert_true(ngt_sum_counts(want, n) > 0);
            assert_memory_equal(got, want, sizeof(uint32_t) * n);
            free(got);
            free(want);
            free(id_of_cell);
            free(pos);
            ngrid_sim_destroy(sim);
        }
    }
}

/* A 3D sim of n particles holding recall target `target` with windows only
 * (LEAST_COST 0: no switch to the uniform grid for cost, runs repeat). */
static ngrid_sim *window_sim(ngrid_context *ctx, uint32_t n, double target) {
    ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, target));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_LEAST_COST, 0));
    return sim;
}

/* The default recall target on a collapsing block, windows only (no
 * switch for cost): the target holds against the exact search at every
 * sample, the estimate tracks it, and the lattice follows the block into a
 * layer. */
static void test_collapse_holds_recall_target(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 4096;
    ngrid_sim *sim = window_sim(ctx, n, 0.99); /* the default target */
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 3));
    uint32_t start[3], end[3];
    NGT_OK(ctx, ngrid_sim_lattice_shape(sim, start));
    assert_int_equal(start[0] * start[1] * start[2], n); /* a 16^3 block: 16x16x16 */
    /* The load checked already: the radius is chosen before the first step. */
    assert_true(ngt_metric(ctx, sim, NGRID_METRIC_RECALL_ESTIMATE) >= 0.99);
    double worst = 1.0;
    for (int s = 0; s < 30; s++) {
        NGT_OK(ctx, ngrid_sim_step(sim, 20));
        double recall = ngt_metric(ctx, sim, NGRID_METRIC_CONTACT_RECALL);
        double estimate = ngt_metric(ctx, sim, NGRID_METRIC_RECALL_ESTIMATE);
        assert_true(estimate >= 0.0 && estimate <= 1.0);
        assert_true(fabs(estimate - recall) < 0.02);
        worst = recall < worst ? recall : worst;
    }
    print_message("collapse 4096: worst recall %.4f over 600 steps\n", worst);
    assert_true(worst >= 0.99);
    NGT_OK(ctx, ngrid_sim_lattice_shape(sim, end));
    assert_true(end[1] * 2 < end[0] && end[1] * 2 < end[2]); /* a layer: y thin */
    double ms = -1.0;
    NGT_OK(ctx, ngrid_sim_phase_ms(sim, NGRID_PHASE_RECALL_ESTIMATE, &ms));
    assert_true(ms >= 0.0);
    ngrid_sim_destroy(sim);
}

/* A target no window can reach runs the exact uniform grid: recall 1, the
 * fallback steps counted; a target of 0 keeps the window as set. */
static void test_fallback_and_fixed_radius(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 30000;
    ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 1.0));
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_CLUSTERED, 5));
    NGT_OK(ctx, ngrid_sim_step(sim, 40));
    /* Dense blobs in a 31-cell lattice: some contact lies past r = 8. */
    assert_true(ngt_metric(ctx, sim, NGRID_METRIC_FALLBACK_STEPS) > 0.0);
    assert_true(ngt_metric(ctx, sim, NGRID_METRIC_CONTACT_RECALL) == 1.0);
    /* Every step either found every sampled contact or fell back. */
    assert_true(ngt_metric(ctx, sim, NGRID_METRIC_RECALL_ESTIMATE) == 1.0);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_CLUSTERED, 5));
    assert_true(ngt_metric(ctx, sim, NGRID_METRIC_FALLBACK_STEPS) == 0.0);

    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 1));
    NGT_OK(ctx, ngrid_sim_step(sim, 40));
    int64_t radius = 0;
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_NG_RADIUS, &radius));
    assert_int_equal(radius, 1);
    assert_true(ngt_metric(ctx, sim, NGRID_METRIC_FALLBACK_STEPS) == 0.0);
    /* Bad input leaves everything as it was. */
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG,
               ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 1.5));
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_set_param_i(sim, NGRID_PARAM_LATTICE, 3));
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_lattice_shape(sim, NULL));
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_lattice_shape(NULL, (uint32_t[3]){0}));
    ngrid_sim_destroy(sim);
}

/* Whether two positions lie in neighbouring cells of the uniform grid the
 * check runs (cells 2R (1 + 1e-5) from the box's low corner, as
 * grid_cell in cl/hash.cl): the pairs its 27-cell blocks see. */
static int neighbouring_cells(const float *p, const float *q, double radius, double box_min) {
    float inv_cell = (float)(1.0 / (2.0 * radius * (1.0 + 1e-5))), origin = (float)box_min;
    for (int a = 0; a < 3; a++) {
        int cp = (int)floorf((p[a] - origin) * inv_cell),
            cq = (int)floorf((q[a] - origin) * inv_cell);
        if (abs(cp - cq) > 1) return 0;
    }
    return 1;
}

/* The recall check's exact contacts on the device (the uniform grid over a
 * copy, beside the lattice): the count by per-axis lattice offset, and the
 * list of the pairs outside an uneven window that touch or come within the
 * skin of it (those in neighbouring grid cells), equal a brute force over
 * the lattice read back, pair by pair; and the lattice is left as it was. */
static void exact_check_equals_brute(void **state, int hard) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 3000;
    const int window[3] = {3, 2, 3};
    ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 1));
    if (hard)
        NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_POSITION));
    float *pos = ngt_alloc(sizeof(float) * n * 3);
    ngt_random_state(17, n, 3, -0.3f, 0.3f, 0.0f, pos, NULL); /* ~2 contacts each */
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    double *hist = ngt_alloc(sizeof(double) * NGRIDI_CHECK_HISTOGRAM);
    double *want = ngt_alloc(sizeof(double) * NGRIDI_CHECK_HISTOGRAM);
    for (int b = 0; b < NGRIDI_CHECK_HISTOGRAM; b++)
        want[b] = 0.0;
    uint32_t *found = NULL, count = 0;
    const float two_r = 2.0f / 64.0f, skin = (hard ? 0.5f : 0.25f) * two_r, reach = two_r + skin;
    NGT_OK(ctx, ngridi_exact_contacts(sim, window, skin, NGRIDI_EXACT_FOUND_CAP(n), hist, &found,
                                      &count));
    assert_true(found != NULL); /* within the list's capacity */
    ngt_lattice after = ngt_read_lattice(ctx, sim);
    assert_memory_equal(after.pos4, l.pos4, sizeof(float) * 4 * l.cells);
    ngt_free_lattice(&after);
    uint32_t *cell_of = ngt_alloc(sizeof(uint32_t) * n);
    for (uint32_t c = 0; c < l.cells; c++)
        if (ngt_cell_id(&l, c) < n) cell_of[ngt_cell_id(&l, c)] = c;
    uint32_t listed = 0, inside = 0, near = 0, beyond_block = 0, lx = l.shape[0], ly = l.shape[1];
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = 0; j < n; j++) {
            uint32_t a = cell_of[i], b = cell_of[j];
            const float *p = &l.pos4[(size_t)a * 4], *q = &l.pos4[(size_t)b * 4];
            float rx = q[0] - p[0], ry = q[1] - p[1], rz = q[2] - p[2];
            int touch = i != j && ngt_contact(p, q, 3, two_r);
            int within = rx * rx + ry * ry + rz * rz < reach * reach;
            int blocked = !neighbouring_cells(p, q, two_r / 2.0, -1.0);
            int close = within && (hard || !blocked);
            if (i == j || (!touch && !close)) continue;
            beyond_block += (uint32_t)blocked;
            int dx = abs((int)(a % lx) - (int)(b % lx));
            int dy = abs((int)(a / lx % ly) - (int)(b / lx % ly));
            int dz = abs((int)(a / (lx * ly)) - (int)(b / (lx * ly)));
            const int last = NGRIDI_CHECK_BINS - 1;
            int bx = dx < last ? dx : last, by = dy < last ? dy : last, bz = dz < last ? dz : last;
            if (touch) want[bx + NGRIDI_CHECK_BINS * (by + NGRIDI_CHECK_BINS * bz)] += 1.0;
            if (dx <= window[0] && dy <= window[1] && dz <= window[2]) {
                inside += (uint32_t)touch;
                continue;
            }
            near += (uint32_t)!touch;
            /* Sorted by (id, other): i, j in loop order. */
            assert_true(listed < count);
            assert_int_equal(found[3 * listed], i);
            assert_int_equal(found[3 * listed + 1], j);
            assert_int_equal(found[3 * listed + 2],
                             (uint32_t)dx | (uint32_t)dy << 8 | (uint32_t)dz << 16);
            assert_false(ngridi_offset_in_window(found[3 * listed + 2], window));
            listed++;
        }
    assert_int_equal(listed, count);
    /* Both sides of the window, and near pairs, were tested. */
    assert_true(count > 100 && inside > 100 && near > 100);
    /* Hard contacts: near pairs two grid cells apart were found too. */
    assert_true(!hard || beyond_block > 10);
    /* Past the capacity: no list, and how many there were (what a caller
     * grows the capacity to). */
    uint32_t *none = NULL, past = 0;
    NGT_OK(ctx, ngridi_exact_contacts(sim, window, skin, count - 1, hist, &none, &past));
    assert_null(none);
    assert_int_equal(past, count);
    for (int b = 0; b < NGRIDI_CHECK_HISTOGRAM; b++)
        assert_true(hist[b] == want[b]);
    free(hist);
    free(want);
    free(found);
    free(cell_of);
    free(pos);
    ngt_free_lattice(&l);
    ngrid_sim_destroy(sim);
}

static void test_exact_check_equals_brute(void **state) { exact_check_equals_brute(state, 0); }

/* With NGRID_INTEGRATOR_POSITION (hard contacts) every pair within the
 * skin is found, though two grid cells apart: the search is widened. */
static void test_exact_check_hard_contacts(void **state) { exact_check_equals_brute(state, 1); }

/* With a recall target the window's misses are completed: after a check,
 * the step's contacts per particle (window + completion) equal a brute
 * force over the positions the step searched, though the window alone
 * misses some (the completion had contacts to add: a target of 0.9 leaves
 * the window a few percent to miss). */
static void test_completion_finds_every_contact(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 4096;
    ngrid_sim *sim = window_sim(ctx, n, 0.9);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 3));
    NGT_OK(ctx, ngrid_sim_step(sim, 400));
    float *pos = ngt_alloc(sizeof(float) * n * 3), *vel = ngt_alloc(sizeof(float) * n * 3);
    uint32_t *counts = ngt_alloc(sizeof(uint32_t) * n), *exact = ngt_alloc(sizeof(uint32_t) * n);
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n)); /* checks at once */
    assert_int_equal(sim->check.fallback, 0);
    assert_true(sim->completion.owner_count > 0);
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
    ngt_brute_counts(pos, n, 3, 1.0f / 64.0f, exact);
    for (uint32_t i = 0; i < n; i++)
        assert_int_equal(counts[i], exact[i]);
    free(pos);
    free(vel);
    free(counts);
    free(exact);
    ngrid_sim_destroy(sim);
}

/* Checks come as the scene needs them: a still pile (no gravity, at rest)
 * stretches the interval up to NGRIDI_CHECK_EVERY_MAX; the same pile moving
 * fast (every particle 0.5 R a step, so over 3 R between checks) brings it
 * down to half of NGRIDI_CHECK_EVERY. */
static void test_check_interval_follows_motion(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 4096;
    ngrid_sim *sim = window_sim(ctx, n, 0.99);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_GRAVITY_Y, 0.0));
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_COLLIDER_RADIUS, 0.0));
    float *pos = ngt_alloc(sizeof(float) * n * 3), *vel = ngt_alloc(sizeof(float) * n * 3);
    /* A 16^3 block at 2.2 R spacing: no contacts, nothing to push it. */
    const float spacing = 2.2f / 64.0f;
    for (uint32_t i = 0; i < n; i++) {
        pos[3 * i] = -0.5f + spacing * (float)(i % 16);
        pos[3 * i + 1] = -0.5f + spacing * (float)(i / 16 % 16);
        pos[3 * i + 2] = -0.5f + spacing * (float)(i / 256);
    }
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    for (int checks = 0; checks < 6; checks++)
        NGT_OK(ctx, ngrid_sim_step(sim, (uint32_t)(sim->check.next_step - sim->steps_done + 1)));
    assert_int_equal(sim->check.next_step - sim->steps_done + 1, NGRIDI_CHECK_EVERY_MAX);
    for (uint32_t i = 0; i < n; i++) {
        vel[3 * i] = 0.5f / 64.0f / 0.5f; /* 0.5 R a step at the default dt 0.5 */
        vel[3 * i + 1] = vel[3 * i + 2] = 0.0f;
    }
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    for (int checks = 0; checks < 2; checks++)
        NGT_OK(ctx, ngrid_sim_step(sim, (uint32_t)(sim->check.next_step - sim->steps_done + 1)));
    assert_int_equal(sim->check.next_step - sim->steps_done + 1, NGRIDI_CHECK_EVERY / 2);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

/* LEAST_COST times the uniform grid as soon as the window is timed (at the
 * check after the first, by step 40 however steady the window), and the
 * target still holds; LEAST_COST 0 runs the window only and repeats bit for
 * bit. */
static void test_least_cost(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 4096;
    float *a = ngt_alloc(sizeof(float) * n * 3), *b = ngt_alloc(sizeof(float) * n * 3);
    ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.99));
    int64_t least = -1;
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_LEAST_COST, &least));
    assert_int_equal(least, 1); /* the default */
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 3));
    NGT_OK(ctx, ngrid_sim_step(sim, 40));
    assert_true(ngt_metric(ctx, sim, NGRID_METRIC_FALLBACK_STEPS) >= 10.0);
    for (int s = 0; s < 10; s++) {
        NGT_OK(ctx, ngrid_sim_step(sim, 20));
        assert_true(ngt_metric(ctx, sim, NGRID_METRIC_CONTACT_RECALL) >= 0.99);
    }
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_LEAST_COST, 0));
    for (int run = 0; run < 2; run++) {
        /* The radius the last run left is where the next starts from. */
        NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 2));
        NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 3));
        NGT_OK(ctx, ngrid_sim_step(sim, 200));
        assert_true(ngt_metric(ctx, sim, NGRID_METRIC_FALLBACK_STEPS) == 0.0);
        NGT_OK(ctx, ngrid_sim_read_state(sim, run ? b : a, NULL, n));
    }
    assert_memory_equal(a, b, sizeof(float) * n * 3);
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_set_param_i(sim, NGRID_PARAM_LEAST_COST, 2));
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_LEAST_COST, &least));
    assert_int_equal(least, 0);
    free(a);
    free(b);
    ngrid_sim_destroy(sim);
}

/* Switching to the cubic lattice re-places the same particles at once. */
static void test_switch_to_cubic(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 5000;
    ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_DAM, 2));
    NGT_OK(ctx, ngrid_sim_step(sim, 30));
    float *before = ngt_alloc(sizeof(float) * n * 3), *after = ngt_alloc(sizeof(float) * n * 3);
    NGT_OK(ctx, ngrid_sim_read_state(sim, before, NULL, n));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_LATTICE, NGRID_LATTICE_CUBIC));
    NGT_OK(ctx, ngrid_sim_read_state(sim, after, NULL, n));
    assert_memory_equal(before, after, sizeof(float) * n * 3);
    ngt_lattice l = ngt_read_lattice(ctx, sim); /* checks the cubic shape */
    ngt_check_sorted(&l, before, "re-placed cubic");
    ngt_free_lattice(&l);
    free(before);
    free(after);
    ngrid_sim_destroy(sim);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shape_from_extents),
        cmocka_unit_test(test_full_sort_odd_shapes),
        cmocka_unit_test(test_placement_is_sorted),
        cmocka_unit_test(test_gather_odd_shapes_equals_brute),
        cmocka_unit_test(test_collapse_holds_recall_target),
        cmocka_unit_test(test_fallback_and_fixed_radius),
        cmocka_unit_test(test_exact_check_equals_brute),
        cmocka_unit_test(test_exact_check_hard_contacts),
        cmocka_unit_test(test_completion_finds_every_contact),
        cmocka_unit_test(test_check_interval_follows_motion),
        cmocka_unit_test(test_least_cost),
        cmocka_unit_test(test_switch_to_cubic),
    };
    return cmocka_run_group_tests(tests, ngt_group_setup, ngt_group_teardown);
}
