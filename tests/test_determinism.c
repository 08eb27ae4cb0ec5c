/* Determinism (issue 9): the same seed gives the same state, bit for bit, for
 * every method (neighborhood grid, uniform grid, brute force), every
 * integrator, 2D and 3D, and the neighborhood grid's other paths (incremental
 * sort, box shape, generic kernels). Each job runs three times: on the shared
 * context, on a fresh context (an empty program cache), and on the shared
 * context again after an unrelated job has used it (nothing carries over
 * from one sim to the next). test_physics holds the golden hashes of the
 * default configuration; test_threads runs contexts in threads at once. */
#include <stdio.h>
#include <stdlib.h>

#include "test_util.h"

typedef struct job {
    uint32_t dims;
    int method, integrator, sort, shape, specialize;
} job;

#define JOB_N 1500 /* not a power of two: sentinels in the lattice */
#define JOB_STEPS 40

static const char *method_name(int m) {
    return m == NGRID_METHOD_NEIGHBORHOOD_GRID ? "ng"
           : m == NGRID_METHOD_UNIFORM_GRID    ? "ug"
                                               : "brute";
}

/* FNV-1a of pos, vel and contact counts after the job's steps. */
static uint64_t run_job(ngrid_context *ctx, const job *j) {
    const size_t k = (size_t)JOB_N * j->dims;
    ngrid_sim *sim = ngt_sim_create(ctx, JOB_N, j->dims);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_METHOD, j->method));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_INTEGRATOR, j->integrator));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SORT, j->sort));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SHAPE, j->shape));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SPECIALIZE, j->specialize));
    if (j->integrator != NGRID_INTEGRATOR_EULER) {
        /* Physical-form parameters near the defaults' (the header's s/dt)
         * but not equal, so the runs differ from EULER's. */
        NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_SPRING, 0.9));
        NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_DAMPING, 0.05));
        NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_SHEAR, 0.3));
    }
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_CLUSTERED, 1234));
    /* Steps in uneven batches with reads in between (reads must not perturb). */
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    uint32_t *counts = ngt_alloc(sizeof(uint32_t) * JOB_N);
    const uint32_t batches[] = {1, 7, 13, JOB_STEPS - 21};
    for (size_t b = 0; b < sizeof batches / sizeof batches[0]; b++) {
        NGT_OK(ctx, ngrid_sim_step(sim, batches[b]));
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, JOB_N));
    }
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, JOB_N));
    assert_true(ngt_all_finite(pos, k) && ngt_all_finite(vel, k));
    /* A job where nothing touches proves nothing. */
    assert_true(ngt_sum_counts(counts, JOB_N) > 0);
    uint64_t h = ngt_fnv1a64(NGT_FNV_OFFSET, pos, sizeof(float) * k);
    h = ngt_fnv1a64(h, vel, sizeof(float) * k);
    h = ngt_fnv1a64(h, counts, sizeof(uint32_t) * JOB_N);
    free(pos);
    free(vel);
    free(counts);
    ngrid_sim_destroy(sim);
    return h;
}

/* An unrelated job: other size, scene, parameters; leaves buffers dirty. */
static void disturb(ngrid_context *ctx, uint32_t dims) {
    ngrid_sim *sim = ngt_sim_create(ctx, 3000, dims);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_ATTRACTION, 0.001));
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_DAM, 77));
    NGT_OK(ctx, ngrid_sim_step(sim, 5));
    NGT_OK(ctx, ngrid_sim_finish(sim));
    ngrid_sim_destroy(sim);
}

static void check_jobs(ngrid_context *ctx, const job *jobs, size_t count) {
    ngrid_context *fresh = NULL;
    int status = ngrid_context_create(NULL, &fresh);
    if (status != NGRID_OK)
        fail_msg("context_create = %d: %s", status, ngrid_context_errmsg(fresh));
    int bad = 0;
    for (size_t i = 0; i < count; i++) {
        const job *j = &jobs[i];
        uint64_t a = run_job(ctx, j);
        uint64_t b = run_job(fresh, j);
        disturb(ctx, j->dims);
        uint64_t c = run_job(ctx, j);
        print_message("%uD %-5s integrator %d sort %d shape %d specialize %d: 0x%016llx%s\n",
                      (unsigned)j->dims, method_name(j->method), j->integrator, j->sort, j->shape,
                      j->specialize, (unsigned long long)a, a == b && b == c ? "" : "  DIFFERS");
        if (a != b || b != c) {
            print_error("  runs: 0x%016llx 0x%016llx 0x%016llx\n", (unsigned long long)a,
                        (unsigned long long)b, (unsigned long long)c);
            bad++;
        }
    }
    ngrid_context_destroy(fresh);
    if (bad) fail_msg("%d configurations are not deterministic", bad);
}

static void check_dims(void **state, uint32_t dims) {
    ngrid_context *ctx = ngt_ctx(state);
    job jobs[3 * 3 + 3];
    size_t count = 0;
    const int methods[] = {NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_METHOD_UNIFORM_GRID,
                           NGRID_METHOD_BRUTE_FORCE};
    for (int m = 0; m < 3; m++) {
        for (int integ = NGRID_INTEGRATOR_EULER; integ <= NGRID_INTEGRATOR_VERLET; integ++) {
            job j = {dims, methods[m], integ, NGRID_SORT_FULL, NGRID_SHAPE_SPHERE, 1};
            jobs[count++] = j;
        }
    }
    const job extra[] = {
        {dims, NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_INTEGRATOR_EULER, NGRID_SORT_INCREMENTAL,
         NGRID_SHAPE_SPHERE, 1},
        {dims, NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_INTEGRATOR_EULER, NGRID_SORT_FULL,
         NGRID_SHAPE_BOX, 1},
        {dims, NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_INTEGRATOR_SYMPLECTIC_EULER, NGRID_SORT_FULL,
         NGRID_SHAPE_SPHERE, 0},
    };
    for (size_t i = 0; i < sizeof extra / sizeof extra[0]; i++)
        jobs[count++] = extra[i];
    check_jobs(ctx, jobs, count);
}

static void test_determinism_2d(void **state) { check_dims(state, 2); }
static void test_determinism_3d(void **state) { check_dims(state, 3); }

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_determinism_2d),
        cmocka_unit_test(test_determinism_3d),
    };
    return cmocka_run_group_tests_name("determinism", tests, ngt_group_setup, ngt_group_teardown)
               ? 1
               : 0;
}
