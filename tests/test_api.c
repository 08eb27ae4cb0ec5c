/* test_api: the public contract's edges: version, status strings, device
 * listing, contexts, and every function's answer to NULL handles, NULL
 * pointers, unknown enums, wrong counts and bad state (API.md). */
#include "test_util.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const int all_statuses[] = {
    NGRID_OK,        NGRID_ERR_INVALID_ARG, NGRID_ERR_OUT_OF_MEMORY, NGRID_ERR_NO_DEVICE,
    NGRID_ERR_BUILD, NGRID_ERR_OPENCL,      NGRID_ERR_UNSUPPORTED,   NGRID_ERR_STATE,
};
#define STATUS_COUNT (sizeof all_statuses / sizeof all_statuses[0])

/* ---- without the shared context ---- */

static void test_version(void **state) {
    (void)state;
    char text[64];
    assert_int_equal(NGRID_VERSION_NUMBER,
                     NGRID_VERSION_MAJOR * 10000 + NGRID_VERSION_MINOR * 100 + NGRID_VERSION_PATCH);
    snprintf(text, sizeof text, "%d.%d.%d", NGRID_VERSION_MAJOR, NGRID_VERSION_MINOR,
             NGRID_VERSION_PATCH);
    assert_string_equal(text, NGRID_VERSION_STRING);
    assert_int_equal(ngrid_version_number(), NGRID_VERSION_NUMBER);
    assert_non_null(ngrid_version_string());
    assert_string_equal(ngrid_version_string(), NGRID_VERSION_STRING);
}

static void test_status_values(void **state) {
    (void)state;
    /* Pinned by API.md. */
    assert_int_equal(NGRID_OK, 0);
    assert_int_equal(NGRID_ERR_INVALID_ARG, -1);
    assert_int_equal(NGRID_ERR_OUT_OF_MEMORY, -2);
    assert_int_equal(NGRID_ERR_NO_DEVICE, -3);
    assert_int_equal(NGRID_ERR_BUILD, -4);
    assert_int_equal(NGRID_ERR_OPENCL, -5);
    assert_int_equal(NGRID_ERR_UNSUPPORTED, -6);
    assert_int_equal(NGRID_ERR_STATE, -7);
}

static void test_status_strings(void **state) {
    (void)state;
    const int unknown[] = {1, 2, -8, -100, 12345, INT_MIN, INT_MAX};
    for (size_t i = 0; i < STATUS_COUNT; i++) {
        const char *s = ngrid_status_string(all_statuses[i]);
        assert_non_null(s);
        assert_true(strlen(s) > 0);
        /* Each known code has its own text. */
        for (size_t j = 0; j < i; j++) {
            assert_string_not_equal(s, ngrid_status_string(all_statuses[j]));
        }
    }
    for (size_t i = 0; i < sizeof unknown / sizeof unknown[0]; i++) {
        const char *s = ngrid_status_string(unknown[i]);
        assert_non_null(s);
        assert_true(strlen(s) > 0);
    }
}

/* Every method the METHOD parameter takes has its bench name, and nothing
 * else has one. */
static void test_method_names(void **state) {
    (void)state;
    double lo, hi;
    assert_int_equal(ngrid_param_bounds(NGRID_PARAM_METHOD, &lo, &hi), NGRID_OK);
    assert_string_equal(ngrid_method_name(NGRID_METHOD_NEIGHBORHOOD_GRID), "ng");
    assert_string_equal(ngrid_method_name(NGRID_METHOD_UNIFORM_GRID), "ug");
    assert_string_equal(ngrid_method_name(NGRID_METHOD_BRUTE_FORCE), "brute");
    for (int m = (int)lo; m <= (int)hi; m++)
        assert_non_null(ngrid_method_name(m));
    const int unknown[] = {(int)lo - 1, (int)hi + 1, -1, 1000, INT_MIN, INT_MAX};
    for (size_t i = 0; i < sizeof unknown / sizeof unknown[0]; i++)
        assert_null(ngrid_method_name(unknown[i]));
}

static void test_destroy_null(void **state) {
    (void)state;
    ngrid_context_destroy(NULL);
    ngrid_sim_destroy(NULL);
}

static void test_static_texts_on_null(void **state) {
    (void)state;
    assert_non_null(ngrid_context_errmsg(NULL));
    assert_non_null(ngrid_context_device_name(NULL));
}

static void test_param_bounds_misuse(void **state) {
    (void)state;
    double lo = 0.0, hi = 0.0;
    assert_int_equal(ngrid_param_bounds(NGRID_PARAM_NG_RADIUS, NULL, &hi), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_param_bounds(NGRID_PARAM_NG_RADIUS, &lo, NULL), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_param_bounds(NGRID_PARAM_NG_RADIUS, NULL, NULL), NGRID_ERR_INVALID_ARG);
    const int unknown[] = {-1, 0, 99, 113, 199, 220, 300, INT_MAX, INT_MIN};
    for (size_t i = 0; i < sizeof unknown / sizeof unknown[0]; i++) {
        assert_int_equal(ngrid_param_bounds(unknown[i], &lo, &hi), NGRID_ERR_INVALID_ARG);
    }
}

static void test_devices(void **state) {
    (void)state;
    char full[512], small[8];
    int count = ngrid_device_count();
    if (count < 1) fail_msg("ngrid_device_count() = %d: no OpenCL device visible", count);
    for (int i = 0; i < count; i++) {
        memset(full, 'x', sizeof full);
        assert_int_equal(ngrid_device_name(i, full, sizeof full), NGRID_OK);
        assert_non_null(memchr(full, '\0', sizeof full));
        assert_true(strlen(full) > 0);
        assert_non_null(strchr(full, '/')); /* "platform / device" */

        /* cap 1: just the terminator. */
        small[0] = 'x';
        assert_int_equal(ngrid_device_name(i, small, 1), NGRID_OK);
        assert_int_equal(small[0], '\0');

        /* Truncation keeps a NUL-terminated prefix. */
        memset(small, 'x', sizeof small);
        assert_int_equal(ngrid_device_name(i, small, 5), NGRID_OK);
        assert_true(strlen(small) <= 4);
        assert_memory_equal(small, full, strlen(small));
        assert_int_equal(small[5], 'x'); /* nothing written past cap */
    }
    assert_int_equal(ngrid_device_name(-1, full, sizeof full), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_device_name(count, full, sizeof full), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_device_name(INT_MAX, full, sizeof full), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_device_name(0, NULL, 16), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_device_name(0, full, 0), NGRID_ERR_INVALID_ARG);
}

static void test_context_create_misuse(void **state) {
    (void)state;
    assert_int_equal(ngrid_context_create(NULL, NULL), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_context_create("no-such-device-xyz", NULL), NGRID_ERR_INVALID_ARG);

    ngrid_context *ctx = NULL;
    int status = ngrid_context_create("no-such-device-xyz", &ctx);
    assert_int_equal(status, NGRID_ERR_NO_DEVICE);
    assert_non_null(ctx); /* set on failure so the message can be read */
    NGT_EXPECT_ERRMSG(ctx);
    ngrid_context_destroy(ctx);

    /* An index past the last device (digits only: an index, not a name). */
    char spec[32];
    snprintf(spec, sizeof spec, "%d", ngrid_device_count() + 987654);
    ctx = NULL;
    status = ngrid_context_create(spec, &ctx);
    assert_int_equal(status, NGRID_ERR_NO_DEVICE);
    if (ctx != NULL) NGT_EXPECT_ERRMSG(ctx);
    ngrid_context_destroy(ctx);
}

static void test_context_by_index(void **state) {
    (void)state;
    /* "0" names the first device and "" behaves as NULL. */
    char expected[512];
    assert_int_equal(ngrid_device_name(0, expected, sizeof expected), NGRID_OK);
    ngrid_context *ctx = NULL;
    int status = ngrid_context_create("0", &ctx);
    if (status != NGRID_OK) {
        fail_msg("ngrid_context_create(\"0\") = %d: %s", status, ngrid_context_errmsg(ctx));
    }
    assert_string_equal(ngrid_context_device_name(ctx), expected);
    ngrid_context_destroy(ctx);

    ctx = NULL;
    status = ngrid_context_create("", &ctx);
    if (status != NGRID_OK) {
        fail_msg("ngrid_context_create(\"\") = %d: %s", status, ngrid_context_errmsg(ctx));
    }
    assert_true(strlen(ngrid_context_device_name(ctx)) > 0);
    ngrid_context_destroy(ctx);
}

/* ---- with the shared context ---- */

static void test_context_basics(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const char *name = ngrid_context_device_name(ctx);
    assert_non_null(name);
    assert_true(strlen(name) > 0);
    assert_non_null(ngrid_context_errmsg(ctx));
}

static void test_sim_create_misuse(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    static char marker;
    ngrid_sim *const junk = (ngrid_sim *)(void *)&marker; /* non-NULL: must be reset */
    ngrid_sim *sim = junk;

    assert_int_equal(ngrid_sim_create(NULL, 64, 3, &sim), NGRID_ERR_INVALID_ARG);
    assert_null(sim);
    assert_int_equal(ngrid_sim_create(ctx, 64, 3, NULL), NGRID_ERR_INVALID_ARG);

    const struct {
        uint32_t n, dims;
    } bad[] = {
        {0, 3}, {0, 2}, {NGRID_MAX_PARTICLES + 1u, 3}, {UINT32_MAX, 2}, {64, 0}, {64, 1}, {64, 4},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sim = junk;
        int status = ngrid_sim_create(ctx, bad[i].n, bad[i].dims, &sim);
        if (status != NGRID_ERR_INVALID_ARG) {
            fail_msg("ngrid_sim_create(n=%u, dims=%u) = %d, expected INVALID_ARG",
                     (unsigned)bad[i].n, (unsigned)bad[i].dims, status);
        }
        assert_null(sim);
        NGT_EXPECT_ERRMSG(ctx);
    }

    /* The smallest sims work. */
    for (uint32_t dims = 2; dims <= 3; dims++) {
        sim = ngt_sim_create(ctx, 1, dims);
        NGT_OK(ctx, ngrid_sim_step(sim, 2));
        NGT_OK(ctx, ngrid_sim_finish(sim));
        float pos[3];
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, 1));
        assert_true(ngt_all_finite(pos, dims));
        ngrid_sim_destroy(sim);
    }
}

static void test_null_sim(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    int64_t iv = 0;
    double fv = 0.0;
    float buf[6] = {0};
    uint32_t counts[2];
    (void)ctx;

    assert_int_equal(ngrid_sim_set_param_i(NULL, NGRID_PARAM_NG_RADIUS, 2), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_set_param_f(NULL, NGRID_PARAM_SPRING, 0.5), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_get_param_i(NULL, NGRID_PARAM_NG_RADIUS, &iv),
                     NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_get_param_f(NULL, NGRID_PARAM_SPRING, &fv), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_load_scene(NULL, NGRID_SCENE_PAPER, 1), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_write_state(NULL, buf, NULL, 2), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_read_state(NULL, buf, NULL, 2), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_step(NULL, 1), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_finish(NULL), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_read_contact_counts(NULL, counts, 2), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_phase_ms(NULL, NGRID_PHASE_TOTAL, &fv), NGRID_ERR_INVALID_ARG);
    assert_int_equal(ngrid_sim_measure(NULL, NGRID_METRIC_NONFINITE, &fv), NGRID_ERR_INVALID_ARG);
}

static void test_null_pointers(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 2, 3);

    assert_int_equal(ngrid_sim_get_param_i(sim, NGRID_PARAM_NG_RADIUS, NULL),
                     NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);
    assert_int_equal(ngrid_sim_get_param_f(sim, NGRID_PARAM_SPRING, NULL), NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);
    assert_int_equal(ngrid_sim_write_state(sim, NULL, NULL, 2), NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);
    assert_int_equal(ngrid_sim_read_state(sim, NULL, NULL, 2), NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);
    assert_int_equal(ngrid_sim_read_contact_counts(sim, NULL, 2), NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);

    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    assert_int_equal(ngrid_sim_phase_ms(sim, NGRID_PHASE_TOTAL, NULL), NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);
    ngrid_sim_destroy(sim);
}

static void test_unknown_enums(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 8, 3);
    int64_t iv = 0;
    double fv = 0.0;

    const int scenes[] = {0, 5, -1, 100, INT_MAX};
    for (size_t i = 0; i < sizeof scenes / sizeof scenes[0]; i++) {
        assert_int_equal(ngrid_sim_load_scene(sim, scenes[i], 1), NGRID_ERR_INVALID_ARG);
        NGT_EXPECT_ERRMSG(ctx);
    }
    const int params[] = {-1, 0, 99, 113, 150, 199, 220, 300, INT_MAX};
    for (size_t i = 0; i < sizeof params / sizeof params[0]; i++) {
        assert_int_equal(ngrid_sim_set_param_i(sim, params[i], 1), NGRID_ERR_INVALID_ARG);
        assert_int_equal(ngrid_sim_set_param_f(sim, params[i], 1.0), NGRID_ERR_INVALID_ARG);
        assert_int_equal(ngrid_sim_get_param_i(sim, params[i], &iv), NGRID_ERR_INVALID_ARG);
        assert_int_equal(ngrid_sim_get_param_f(sim, params[i], &fv), NGRID_ERR_INVALID_ARG);
        NGT_EXPECT_ERRMSG(ctx);
    }
    const int metrics[] = {0, 10, -1, 1000};
    for (size_t i = 0; i < sizeof metrics / sizeof metrics[0]; i++) {
        assert_int_equal(ngrid_sim_measure(sim, metrics[i], &fv), NGRID_ERR_INVALID_ARG);
        NGT_EXPECT_ERRMSG(ctx);
    }

    /* Phases: checked after a step so that STATE cannot come first. */
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    const int phases[] = {0, 6, -1, 1000};
    for (size_t i = 0; i < sizeof phases / sizeof phases[0]; i++) {
        assert_int_equal(ngrid_sim_phase_ms(sim, phases[i], &fv), NGRID_ERR_INVALID_ARG);
        NGT_EXPECT_ERRMSG(ctx);
    }
    ngrid_sim_destroy(sim);
}

static void test_phase_ms(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 512, 3);
    double ms = -1.0;

    for (int phase = NGRID_PHASE_ORGANIZE; phase <= NGRID_PHASE_TOTAL; phase++) {
        assert_int_equal(ngrid_sim_phase_ms(sim, phase, &ms), NGRID_ERR_STATE);
        NGT_EXPECT_ERRMSG(ctx);
    }
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 1));
    NGT_OK(ctx, ngrid_sim_step(sim, 3));
    for (int phase = NGRID_PHASE_ORGANIZE; phase <= NGRID_PHASE_TOTAL; phase++) {
        ms = -1.0;
        NGT_OK(ctx, ngrid_sim_phase_ms(sim, phase, &ms));
        assert_true(isfinite(ms));
        assert_true(ms >= 0.0);
    }
    ngrid_sim_destroy(sim);
}

static void test_scenes_load(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const int scenes[] = {NGRID_SCENE_PAPER, NGRID_SCENE_RANDOM, NGRID_SCENE_CLUSTERED,
                          NGRID_SCENE_DAM};
    for (uint32_t dims = 2; dims <= 3; dims++) {
        const uint32_t n = 1000;
        ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
        float *a = ngt_alloc(sizeof(float) * n * dims);
        float *b = ngt_alloc(sizeof(float) * n * dims);
        float *v = ngt_alloc(sizeof(float) * n * dims);
        for (size_t s = 0; s < sizeof scenes / sizeof scenes[0]; s++) {
            NGT_OK(ctx, ngrid_sim_load_scene(sim, scenes[s], 7));
            NGT_OK(ctx, ngrid_sim_read_state(sim, a, v, n));
            /* Inside the box, finite, at rest; the same seed gives the same scene. */
            for (size_t i = 0; i < (size_t)n * dims; i++) {
                assert_true(isfinite(a[i]));
                if (a[i] < -1.0f || a[i] > 1.0f) {
                    fail_msg("scene %d dims %u: coordinate %zu = %g outside the box", scenes[s],
                             (unsigned)dims, i, (double)a[i]);
                }
                assert_true(v[i] == 0.0f);
            }
            NGT_OK(ctx, ngrid_sim_load_scene(sim, scenes[s], 7));
            NGT_OK(ctx, ngrid_sim_read_state(sim, b, NULL, n));
            assert_memory_equal(a, b, sizeof(float) * n * dims);
        }
        free(a);
        free(b);
        free(v);
        ngrid_sim_destroy(sim);
    }
}

static void test_write_state_rejects(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        const uint32_t n = 300;
        const size_t k = (size_t)n * dims;
        ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
        float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
        float *bad = ngt_alloc(sizeof(float) * k);
        float *rp = ngt_alloc(sizeof(float) * k), *rv = ngt_alloc(sizeof(float) * k);
        ngt_random_state(11 + dims, n, dims, -0.9f, 0.9f, 0.01f, pos, vel);
        NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));

        const float poison[] = {NAN, -NAN, INFINITY, -INFINITY};
        const size_t where[] = {0, k / 2, k - 1};
        for (size_t p = 0; p < sizeof poison / sizeof poison[0]; p++) {
            for (size_t w = 0; w < sizeof where / sizeof where[0]; w++) {
                /* Bad position, then bad velocity. */
                for (int in_vel = 0; in_vel <= 1; in_vel++) {
                    memcpy(bad, in_vel ? vel : pos, sizeof(float) * k);
                    bad[where[w]] = poison[p];
                    int status = in_vel ? ngrid_sim_write_state(sim, pos, bad, n)
                                        : ngrid_sim_write_state(sim, bad, vel, n);
                    if (status != NGRID_ERR_INVALID_ARG) {
                        fail_msg("dims %u: write_state with %g in %s[%zu] = %d", (unsigned)dims,
                                 (double)poison[p], in_vel ? "vel" : "pos", where[w], status);
                    }
                    NGT_EXPECT_ERRMSG(ctx);
                    NGT_OK(ctx, ngrid_sim_read_state(sim, rp, rv, n));
                    assert_memory_equal(rp, pos, sizeof(float) * k);
                    assert_memory_equal(rv, vel, sizeof(float) * k);
                }
            }
        }
        /* Wrong counts, NULL pos. */
        const size_t counts[] = {0, n - 1, n + 1, SIZE_MAX};
        for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++) {
            assert_int_equal(ngrid_sim_write_state(sim, pos, vel, counts[c]),
                             NGRID_ERR_INVALID_ARG);
            NGT_EXPECT_ERRMSG(ctx);
            assert_int_equal(ngrid_sim_read_state(sim, rp, rv, counts[c]), NGRID_ERR_INVALID_ARG);
            NGT_EXPECT_ERRMSG(ctx);
        }
        assert_int_equal(ngrid_sim_write_state(sim, NULL, vel, n), NGRID_ERR_INVALID_ARG);
        NGT_EXPECT_ERRMSG(ctx);
        NGT_OK(ctx, ngrid_sim_read_state(sim, rp, rv, n));
        assert_memory_equal(rp, pos, sizeof(float) * k);
        assert_memory_equal(rv, vel, sizeof(float) * k);

        /* vel NULL on write gives zero velocity; on read it is skipped. */
        NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
        memset(rv, 0x7f, sizeof(float) * k);
        NGT_OK(ctx, ngrid_sim_read_state(sim, rp, rv, n));
        assert_memory_equal(rp, pos, sizeof(float) * k);
        for (size_t i = 0; i < k; i++)
            assert_true(rv[i] == 0.0f);
        memset(rp, 0, sizeof(float) * k);
        NGT_OK(ctx, ngrid_sim_read_state(sim, rp, NULL, n));
        assert_memory_equal(rp, pos, sizeof(float) * k);

        free(pos);
        free(vel);
        free(bad);
        free(rp);
        free(rv);
        ngrid_sim_destroy(sim);
    }
}

static void test_contact_counts_misuse(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 100;
    ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
    uint32_t *counts = ngt_alloc(sizeof(uint32_t) * (n + 1));

    /* Zero before the first step. */
    memset(counts, 0xff, sizeof(uint32_t) * n);
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
    for (uint32_t i = 0; i < n; i++)
        assert_int_equal(counts[i], 0);

    assert_int_equal(ngrid_sim_read_contact_counts(sim, counts, n - 1), NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);
    assert_int_equal(ngrid_sim_read_contact_counts(sim, counts, n + 1), NGRID_ERR_INVALID_ARG);
    NGT_EXPECT_ERRMSG(ctx);
    assert_int_equal(ngrid_sim_read_contact_counts(sim, counts, 0), NGRID_ERR_INVALID_ARG);
    free(counts);
    ngrid_sim_destroy(sim);
}

static void test_two_sims_one_context(void **state) {
    /* Sims are independent: stepping one leaves the other as it was. */
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 256;
    ngrid_sim *a = ngt_sim_create(ctx, n, 3);
    ngrid_sim *b = ngt_sim_create(ctx, n, 2);
    float *pa = ngt_alloc(sizeof(float) * n * 3), *pb = ngt_alloc(sizeof(float) * n * 2);
    float *qb = ngt_alloc(sizeof(float) * n * 2);
    NGT_OK(ctx, ngrid_sim_load_scene(a, NGRID_SCENE_RANDOM, 3));
    NGT_OK(ctx, ngrid_sim_load_scene(b, NGRID_SCENE_RANDOM, 3));
    NGT_OK(ctx, ngrid_sim_read_state(b, pb, NULL, n));
    NGT_OK(ctx, ngrid_sim_step(a, 5));
    NGT_OK(ctx, ngrid_sim_finish(a));
    NGT_OK(ctx, ngrid_sim_read_state(a, pa, NULL, n));
    NGT_OK(ctx, ngrid_sim_read_state(b, qb, NULL, n));
    assert_memory_equal(pb, qb, sizeof(float) * n * 2);
    ngrid_sim_destroy(b);
    /* a still works after b is gone. */
    NGT_OK(ctx, ngrid_sim_step(a, 1));
    NGT_OK(ctx, ngrid_sim_read_state(a, pa, NULL, n));
    assert_true(ngt_all_finite(pa, (size_t)n * 3));
    free(pa);
    free(pb);
    free(qb);
    ngrid_sim_destroy(a);
}

int main(void) {
    const struct CMUnitTest own_context[] = {
        cmocka_unit_test(test_version),
        cmocka_unit_test(test_status_values),
        cmocka_unit_test(test_status_strings),
        cmocka_unit_test(test_method_names),
        cmocka_unit_test(test_destroy_null),
        cmocka_unit_test(test_static_texts_on_null),
        cmocka_unit_test(test_param_bounds_misuse),
        cmocka_unit_test(test_devices),
        cmocka_unit_test(test_context_create_misuse),
        cmocka_unit_test(test_context_by_index),
    };
    const struct CMUnitTest with_device[] = {
        cmocka_unit_test(test_context_basics),
        cmocka_unit_test(test_sim_create_misuse),
        cmocka_unit_test(test_null_sim),
        cmocka_unit_test(test_null_pointers),
        cmocka_unit_test(test_unknown_enums),
        cmocka_unit_test(test_phase_ms),
        cmocka_unit_test(test_scenes_load),
        cmocka_unit_test(test_write_state_rejects),
        cmocka_unit_test(test_contact_counts_misuse),
        cmocka_unit_test(test_two_sims_one_context),
    };
    int failed = cmocka_run_group_tests_name("api", own_context, NULL, NULL);
    failed += cmocka_run_group_tests_name("api_shared_context", with_device, ngt_group_setup,
                                          ngt_group_teardown);
    return failed ? 1 : 0;
}
