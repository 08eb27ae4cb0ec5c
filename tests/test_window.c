/* Windows with a radius per lattice axis (issue 17): every window's recall
 * from the check's histogram, the cheapest window that meets an aim, the
 * gathers over uneven windows against the same window walked on the host,
 * and the window as the API reads it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_lattice.h"

#define BINS NGRIDI_CHECK_BINS

static double *histogram(void) {
    double *h = ngt_alloc(sizeof(double) * NGRIDI_CHECK_HISTOGRAM);
    for (int b = 0; b < NGRIDI_CHECK_HISTOGRAM; b++)
        h[b] = 0.0;
    return h;
}

static double *bin(double *h, int x, int y, int z) { return &h[x + BINS * (y + BINS * z)]; }

/* The summed table gives every window the share of contacts inside it,
 * summed directly, and 1 with no contacts at all. */
static void test_recall_table_sums(void **state) {
    (void)state;
    double *h = histogram();
    uint64_t seed = 5;
    double all = 0.0;
    for (int b = 0; b < NGRIDI_CHECK_HISTOGRAM; b++) {
        h[b] = floor(50.0 * ngt_unit(&seed));
        all += h[b];
    }
    ngridi_recall_table *t = ngt_alloc(sizeof *t);
    ngridi_recall_table_fill(h, t);
    for (int z = 0; z <= NGRIDI_MAX_RADIUS; z++)
        for (int y = 0; y <= NGRIDI_MAX_RADIUS; y++)
            for (int x = 0; x <= NGRIDI_MAX_RADIUS; x++) {
                double inside = 0.0;
                for (int c = 0; c <= z; c++)
                    for (int b = 0; b <= y; b++)
                        for (int a = 0; a <= x; a++)
                            inside += *bin(h, a, b, c);
                int w[3] = {x, y, z};
                assert_true(fabs(ngridi_window_recall(t, w) - inside / all) < 1e-12);
            }
    memset(h, 0, sizeof(double) * NGRIDI_CHECK_HISTOGRAM);
    ngridi_recall_table_fill(h, t);
    assert_true(ngridi_window_recall(t, (int[3]){1, 1, 1}) == 1.0);
    free(t);
    free(h);
}

/* Contacts reaching 1 cell along x, 3 along y, 2 along z: the cheapest
 * window for each aim, the trend since the last check, 2D, and none. */
static void test_cheapest_window(void **state) {
    (void)state;
    double *h = histogram();
    *bin(h, 1, 0, 0) = 900.0;
    *bin(h, 0, 3, 0) = 90.0;
    *bin(h, 0, 0, 2) = 10.0;
    ngridi_recall_table *now = ngt_alloc(sizeof *now), *then = ngt_alloc(sizeof *then);
    ngridi_recall_table_fill(h, now);
    int w[3];
    assert_true(ngridi_window_cheapest(now, NULL, 0.99, 3, w)); /* 990 of 1000 */
    assert_memory_equal(w, ((int[3]){1, 3, 1}), sizeof w);
    assert_true(ngridi_window_cheapest(now, NULL, 0.995, 3, w));
    assert_memory_equal(w, ((int[3]){1, 3, 2}), sizeof w);
    assert_true(ngridi_window_cells(w) == 3.0 * 7.0 * 5.0);
    /* At the last check (1,3,1) saw everything: by the next it may lose as
     * much again, so it no longer meets 0.99. */
    double *h_then = histogram();
    *bin(h_then, 1, 0, 0) = 1000.0;
    ngridi_recall_table_fill(h_then, then);
    assert_false(ngridi_window_meets(now, then, (int[3]){1, 3, 1}, 0.99));
    assert_true(ngridi_window_cheapest(now, then, 0.99, 3, w));
    assert_memory_equal(w, ((int[3]){1, 3, 2}), sizeof w);
    /* In 2D the z radius is 0 (the lattice has one layer). */
    *bin(h, 0, 0, 2) = 0.0;
    ngridi_recall_table_fill(h, now);
    assert_true(ngridi_window_cheapest(now, NULL, 0.999, 2, w));
    assert_memory_equal(w, ((int[3]){1, 3, 0}), sizeof w);
    /* A contact past NGRIDI_MAX_RADIUS (the "farther" bin): no window. */
    *bin(h, BINS - 1, 0, 0) = 500.0;
    ngridi_recall_table_fill(h, now);
    assert_false(ngridi_window_cheapest(now, NULL, 0.99, 3, w));
    /* Two axes far, one near: the near one stays at 1. */
    memset(h, 0, sizeof(double) * NGRIDI_CHECK_HISTOGRAM);
    *bin(h, 3, 0, 0) = 1.0;
    *bin(h, 0, 0, 3) = 1.0;
    ngridi_recall_table_fill(h, now);
    assert_true(ngridi_window_cheapest(now, NULL, 1.0, 3, w));
    assert_memory_equal(w, ((int[3]){3, 1, 3}), sizeof w);
    free(h_then);
    free(then);
    free(now);
    free(h);
}

/* Both gather kernels over uneven windows (unrolled symmetric, run-time
 * uneven, and the per-cell kernel's row prefilter from x radius 3) count
 * exactly the contacts the same window finds walked on the host. */
static void test_uneven_window_gathers(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    static const struct {
        uint32_t dims;
        int window[3];
    } cases[] = {{3, {1, 3, 1}}, {3, {3, 1, 2}}, {3, {2, 2, 2}},
                 {3, {5, 1, 1}}, {2, {1, 4, 0}}, {2, {3, 1, 0}}};
    const uint32_t n = 3000;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        uint32_t dims = cases[k].dims;
        for (int path = NGRIDI_GATHER_PATH_CELLS; path <= NGRIDI_GATHER_PATH_ROWS; path++) {
            ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
            NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
            ngt_freeze_physics(ctx, sim);
            ngridi_sim_set_gather_path(sim, path);
            float radius = ngt_radius(sim);
            float *pos = ngt_alloc(sizeof(float) * n * dims);
            ngt_dense_positions(n, dims, radius, 6.0, 40 + k, pos);
            NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
            NGT_OK(ctx, ngridi_sim_set_window(sim, cases[k].window));
            uint32_t got[3];
            NGT_OK(ctx, ngrid_sim_window_radius(sim, got));
            for (int a = 0; a < 3; a++)
                assert_int_equal(got[a], cases[k].window[a]);
            NGT_OK(ctx, ngrid_sim_step(sim, 1));
            ngt_lattice l = ngt_read_lattice(ctx, sim); /* the lattice the step searched */
            uint32_t *counts = ngt_alloc(sizeof(uint32_t) * n),
                     *want = ngt_alloc(sizeof(uint32_t) * n);
            NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
            ngt_window_counts_box(&l, cases[k].window, radius, want);
            assert_true(ngt_sum_counts(want, n) > n);
            assert_memory_equal(counts, want, sizeof(uint32_t) * n);
            ngt_free_lattice(&l);
            free(counts);
            free(want);
            free(pos);
            ngrid_sim_destroy(sim);
        }
    }
}

/* The window as the API reads it: NG_RADIUS r on every axis (z 0 in 2D);
 * with the default target on a block collapsing into a layer, an uneven
 * window whose largest radius NG_RADIUS reads; a target of 0 makes it
 * symmetric again; NULL is refused. */
static void test_window_api(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *flat = ngt_sim_create(ctx, 1000, 2);
    uint32_t w[3];
    NGT_OK(ctx, ngrid_sim_set_param_i(flat, NGRID_PARAM_NG_RADIUS, 3));
    NGT_OK(ctx, ngrid_sim_window_radius(flat, w));
    assert_true(w[0] == 3 && w[1] == 3 && w[2] == 0);
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_window_radius(flat, NULL));
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_window_radius(NULL, w));
    ngrid_sim_destroy(flat);

    ngrid_sim *sim = ngt_sim_create(ctx, 4096, 3);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.99)); /* the default */
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_LEAST_COST, 0));
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 3));
    int uneven = 0;
    for (int s = 0; s < 30; s++) {
        NGT_OK(ctx, ngrid_sim_step(sim, 20));
        int64_t largest = 0;
        NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_NG_RADIUS, &largest));
        NGT_OK(ctx, ngrid_sim_window_radius(sim, w));
        uint32_t m = w[0] > w[1] ? (w[0] > w[2] ? w[0] : w[2]) : (w[1] > w[2] ? w[1] : w[2]);
        assert_int_equal(largest, m);
        assert_true(w[0] >= 1 && w[1] >= 1 && w[2] >= 1);
        uneven |= w[0] != w[1] || w[1] != w[2];
    }
    assert_true(uneven);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
    int64_t r = 0;
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_NG_RADIUS, &r));
    NGT_OK(ctx, ngrid_sim_window_radius(sim, w));
    assert_true(w[0] == r && w[1] == r && w[2] == r);
    ngrid_sim_destroy(sim);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recall_table_sums),
        cmocka_unit_test(test_cheapest_window),
        cmocka_unit_test(test_uneven_window_gathers),
        cmocka_unit_test(test_window_api),
    };
    return cmocka_run_group_tests(tests, ngt_group_setup, ngt_group_teardown);
}
