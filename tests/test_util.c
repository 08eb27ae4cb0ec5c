#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- fixture ---- */

int ngt_group_setup(void **state) {
    ngrid_context *ctx = NULL;
    const char *env = getenv("NGRID_DEVICE");
    int status = ngrid_context_create(NULL, &ctx);
    if (status != NGRID_OK) {
        print_error("ngrid_context_create(NULL) failed (NGRID_DEVICE=%s): %s (%d): %s\n",
                    env ? env : "(unset)", ngrid_status_string(status), status,
                    ngrid_context_errmsg(ctx));
        ngrid_context_destroy(ctx);
        *state = NULL;
        return -1;
    }
    print_message("device: %s\n", ngrid_context_device_name(ctx));
    *state = ctx;
    return 0;
}

int ngt_group_teardown(void **state) {
    ngrid_context_destroy((ngrid_context *)*state);
    *state = NULL;
    return 0;
}

ngrid_context *ngt_ctx(void **state) {
    ngrid_context *ctx = (ngrid_context *)*state;
    if (ctx == NULL) fail_msg("no context (group setup failed)");
    return ctx;
}

ngrid_sim *ngt_sim_create(ngrid_context *ctx, uint32_t n, uint32_t dims) {
    ngrid_sim *sim = NULL;
    int status = ngrid_sim_create(ctx, n, dims, &sim);
    if (status != NGRID_OK || sim == NULL) {
        fail_msg("ngrid_sim_create(n=%u, dims=%u) = %s (%d): %s", (unsigned)n, (unsigned)dims,
                 ngrid_status_string(status), status, ngrid_context_errmsg(ctx));
    }
    /* The suites hold a fixed window to exact results; test_shape and
     * test_ffi test the recall target that moves it (the default). */
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
    return sim;
}

void ngt_expect_status(ngrid_context *ctx, int status, int expected, const char *call,
                       const char *file, int line) {
    if (status == expected) return;
    fail_msg("%s:%d: %s\n  returned %s (%d), expected %s (%d)\n  errmsg: %s", file, line, call,
             ngrid_status_string(status), status, ngrid_status_string(expected), expected,
             ctx ? ngrid_context_errmsg(ctx) : "(no context)");
}

void ngt_expect_errmsg(ngrid_context *ctx, const char *file, int line) {
    const char *msg = ngrid_context_errmsg(ctx);
    if (msg == NULL || msg[0] == '\0') {
        fail_msg("%s:%d: ngrid_context_errmsg is %s after a failed call", file, line,
                 msg ? "empty" : "NULL");
    }
}

/* ---- numbers ---- */

uint64_t ngt_fnv1a64(uint64_t h, const void *data, size_t bytes) {
    const unsigned char *p = (const unsigned char *)data;
    for (size_t i = 0; i < bytes; i++) {
        h ^= p[i];
        h *= NGT_FNV_PRIME;
    }
    return h;
}

uint64_t ngt_splitmix64(uint64_t *state) {
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

double ngt_unit(uint64_t *state) { return (double)(ngt_splitmix64(state) >> 11) * 0x1.0p-53; }

float ngt_uniform(uint64_t *state, float lo, float hi) {
    float v = (float)((double)lo + ((double)hi - (double)lo) * ngt_unit(state));
    /* Rounding to float may step past hi by half an ulp. */
    return v > hi ? hi : (v < lo ? lo : v);
}

uint32_t ngt_below(uint64_t *state, uint32_t n) { return (uint32_t)(ngt_unit(state) * (double)n); }

void ngt_random_state(uint64_t seed, uint32_t n, uint32_t dims, float lo, float hi, float vmax,
                      float *pos, float *vel) {
    uint64_t s = seed;
    for (size_t i = 0; i < (size_t)n * dims; i++)
        pos[i] = ngt_uniform(&s, lo, hi);
    if (vel != NULL) {
        for (size_t i = 0; i < (size_t)n * dims; i++)
            vel[i] = ngt_uniform(&s, -vmax, vmax);
    }
}

int ngt_all_finite(const float *v, size_t n) {
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i])) return 0;
    }
    return 1;
}

/* ---- contacts ---- */

int ngt_contact(const float *a, const float *b, uint32_t dims, float two_r) {
    float dx = b[0] - a[0];
    float dy = b[1] - a[1];
    float d2 = dx * dx + dy * dy;
    if (dims == 3) {
        float dz = b[2] - a[2];
        d2 = d2 + dz * dz;
    }
    return sqrtf(d2) < two_r;
}

void ngt_brute_counts(const float *pos, uint32_t n, uint32_t dims, float radius, uint32_t *counts) {
    float two_r = 2.0f * radius;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t c = 0;
        for (uint32_t j = 0; j < n; j++) {
            if (j != i && ngt_contact(pos + (size_t)i * dims, pos + (size_t)j * dims, dims, two_r))
                c++;
        }
        counts[i] = c;
    }
}

uint64_t ngt_sum_counts(const uint32_t *counts, size_t n) {
    uint64_t s = 0;
    for (size_t i = 0; i < n; i++)
        s += counts[i];
    return s;
}

float ngt_radius(ngrid_sim *sim) {
    double r = 0.0;
    int status = ngrid_sim_get_param_f(sim, NGRID_PARAM_PARTICLE_RADIUS, &r);
    if (status != NGRID_OK) fail_msg("get PARTICLE_RADIUS = %d", status);
    return (float)r;
}

void ngt_dense_positions(uint32_t n, uint32_t dims, float radius, double contacts, uint64_t seed,
                         float *pos) {
    const double pi = 3.14159265358979323846;
    double d = 2.0 * (double)radius;
    double ball = dims == 3 ? 4.0 / 3.0 * pi * d * d * d : pi * d * d;
    double side = pow((double)n * ball / contacts, 1.0 / (double)dims);
    float h = (float)(side / 2.0);
    ngt_random_state(seed, n, dims, -h, h, 0.0f, pos, NULL);
}

void ngt_freeze_physics(ngrid_context *ctx, ngrid_sim *sim) {
    double lo, hi;
    NGT_OK(ctx, ngrid_param_bounds(NGRID_PARAM_TIME_STEP, &lo, &hi));
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_TIME_STEP, lo));
    const int zero[] = {NGRID_PARAM_GRAVITY_X, NGRID_PARAM_GRAVITY_Y, NGRID_PARAM_GRAVITY_Z,
                        NGRID_PARAM_SPRING,    NGRID_PARAM_DAMPING,   NGRID_PARAM_SHEAR,
                        NGRID_PARAM_ATTRACTION};
    for (size_t i = 0; i < sizeof zero / sizeof zero[0]; i++) {
        NGT_OK(ctx, ngrid_sim_set_param_f(sim, zero[i], 0.0));
    }
}

void *ngt_alloc(size_t bytes) {
    void *p = calloc(1, bytes ? bytes : 1);
    if (p == NULL) fail_msg("out of host memory (%zu bytes)", bytes);
    return p;
}

void ngt_set_i(ngrid_context *ctx, ngrid_sim *sim, int param, int64_t value) {
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, param, value));
}

void ngt_set_f(ngrid_context *ctx, ngrid_sim *sim, int param, double value) {
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, param, value));
}

double ngt_metric(ngrid_context *ctx, ngrid_sim *sim, int metric) {
    double value = NAN;
    NGT_OK(ctx, ngrid_sim_measure(sim, metric, &value));
    return value;
}
