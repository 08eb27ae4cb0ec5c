/* test_physics: one device step against the CPU double-precision reference
 * (ngridi_reference_step) over the very candidates the gather visits, no NaN
 * from coincident particles, id-order state round trips, determinism with
 * golden hashes, and walls that keep everything in the box. */
#include "test_lattice.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- reference comparison ---- */

typedef struct ref_case {
    uint32_t n, dims, r;
    double attraction, global_damping, max_speed;
} ref_case;

static void set_f(ngrid_context *ctx, ngrid_sim *sim, int param, double v) {
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, param, v));
}

/* Most particles in a dense cube around the collider, the rest next to a wall
 * and moving into it, so contacts, the collider and the walls all act. */
static void reference_state(const ref_case *rc, float radius, float *pos, float *vel) {
    const uint32_t n = rc->n, dims = rc->dims;
    uint64_t s = 1234 + n + dims;
    ngt_dense_positions(n, dims, radius, 4.0, 99 + n, pos);
    for (size_t i = 0; i < (size_t)n * dims; i++)
        vel[i] = ngt_uniform(&s, -0.004f, 0.004f);
    const float edge = 1.0f - radius - 0.002f; /* box [-1, 1] */
    for (uint32_t i = 0; i < n; i += 8) {
        uint32_t a = ngt_below(&s, dims);
        float side = ngt_below(&s, 2) ? 1.0f : -1.0f;
        for (uint32_t k = 0; k < dims; k++)
            pos[(size_t)i * dims + k] = ngt_uniform(&s, -0.8f, 0.8f);
        pos[(size_t)i * dims + a] = side * edge;
        vel[(size_t)i * dims + a] = side * 0.01f;
    }
}

static void check_reference(ngrid_context *ctx, const ref_case *rc) {
    const uint32_t n = rc->n, dims = rc->dims;
    const size_t k = (size_t)n * dims;
    char what[128];
    snprintf(what, sizeof what, "reference n=%u dims=%u r=%u attr=%g gdamp=%g vmax=%g", (unsigned)n,
             (unsigned)dims, (unsigned)rc->r, rc->attraction, rc->global_damping, rc->max_speed);

    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, rc->r));
    set_f(ctx, sim, NGRID_PARAM_GRAVITY_X, 0.0007);
    set_f(ctx, sim, NGRID_PARAM_GRAVITY_Y, -0.003);
    set_f(ctx, sim, NGRID_PARAM_GRAVITY_Z, 0.0011);
    set_f(ctx, sim, NGRID_PARAM_COLLIDER_X, 0.003);
    set_f(ctx, sim, NGRID_PARAM_COLLIDER_Y, -0.002);
    set_f(ctx, sim, NGRID_PARAM_COLLIDER_Z, dims == 3 ? 0.001 : 0.0);
    set_f(ctx, sim, NGRID_PARAM_ATTRACTION, rc->attraction);
    set_f(ctx, sim, NGRID_PARAM_GLOBAL_DAMPING, rc->global_damping);
    set_f(ctx, sim, NGRID_PARAM_MAX_SPEED, rc->max_speed);
    const float radius = ngt_radius(sim);
    /* A collider a few particles wide, inside the dense cube. */
    set_f(ctx, sim, NGRID_PARAM_COLLIDER_RADIUS, 3.0 * radius);

    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    float *dp = ngt_alloc(sizeof(float) * k), *dv = ngt_alloc(sizeof(float) * k);
    double *rp = ngt_alloc(sizeof(double) * k), *rv = ngt_alloc(sizeof(double) * k);
    uint32_t *dev_counts = ngt_alloc(sizeof(uint32_t) * n);
    uint32_t *win_counts = ngt_alloc(sizeof(uint32_t) * n);
    reference_state(rc, radius, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));

    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_state(sim, dp, dv, n));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, dev_counts, n));

    /* The cells the step's gather saw: integration moves particles but not
     * records, so the lattice after the step has the arrangement of its sort;
     * put back the positions the gather saw (those written). */
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    ngt_check_permutation(&l, dp, what);
    ngt_lattice_set_positions(&l, pos);
    uint32_t *start, *cand;
    ngt_window_candidates(&l, rc->r, &start, &cand);
    ngt_window_counts(&l, rc->r, radius, win_counts);

    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    for (size_t i = 0; i < k; i++) {
        rp[i] = pos[i];
        rv[i] = vel[i];
    }
    ngridi_reference_step(&phys, dims, n, rp, rv, start, cand, NULL);

    /* Contacts: exactly those of the window, in float. */
    uint64_t contacts = 0;
    for (uint32_t i = 0; i < n; i++) {
        if (dev_counts[i] != win_counts[i]) {
            fail_msg("%s: id %u has %u contacts on the device, %u in the window", what, (unsigned)i,
                     (unsigned)dev_counts[i], (unsigned)win_counts[i]);
        }
        contacts += dev_counts[i];
    }
    if (contacts == 0) fail_msg("%s: no contacts: the case tests nothing", what);

    /* Positions: per component |a - b| <= 1e-5 * max(1, |b|). */
    for (size_t i = 0; i < k; i++) {
        double err = fabs((double)dp[i] - rp[i]);
        if (!(err <= 1e-5 * fmax(1.0, fabs(rp[i])))) {
            fail_msg("%s: id %zu axis %zu: position %.9g, reference %.9g (start %.9g, vel %.9g)",
                     what, i / dims, i % dims, (double)dp[i], rp[i], (double)pos[i],
                     (double)vel[i]);
        }
    }
    /* Velocities: norm-wise over all particles ||dv - rv|| <= 1e-5 ||rv||, and
     * per particle |dv_i - rv_i| <= 1e-5 * max(|rv_i|, rms |rv|). */
    double diff2 = 0.0, norm2 = 0.0;
    for (size_t i = 0; i < k; i++) {
        double d = (double)dv[i] - rv[i];
        diff2 += d * d;
        norm2 += rv[i] * rv[i];
    }
    if (!(sqrt(diff2) <= 1e-5 * sqrt(norm2))) {
        fail_msg("%s: velocity error %.3g relative (norm-wise)", what, sqrt(diff2 / norm2));
    }
    double rms = sqrt(norm2 / n);
    for (uint32_t i = 0; i < n; i++) {
        double e2 = 0.0, v2 = 0.0;
        for (uint32_t a = 0; a < dims; a++) {
            double d = (double)dv[(size_t)i * dims + a] - rv[(size_t)i * dims + a];
            e2 += d * d;
            v2 += rv[(size_t)i * dims + a] * rv[(size_t)i * dims + a];
        }
        if (!(sqrt(e2) <= 1e-5 * fmax(sqrt(v2), rms))) {
            fail_msg("%s: id %u: velocity (%.9g, %.9g, %.9g), reference (%.9g, %.9g, %.9g)", what,
                     (unsigned)i, (double)dv[(size_t)i * dims], (double)dv[(size_t)i * dims + 1],
                     dims == 3 ? (double)dv[(size_t)i * dims + 2] : 0.0, rv[(size_t)i * dims],
                     rv[(size_t)i * dims + 1], dims == 3 ? rv[(size_t)i * dims + 2] : 0.0);
        }
    }
    print_message("%s: %llu contact ends, velocity error %.3g\n", what,
                  (unsigned long long)contacts, sqrt(diff2 / norm2));

    ngt_free_lattice(&l);
    free(start);
    free(cand);
    free(pos);
    free(vel);
    free(dp);
    free(dv);
    free(rp);
    free(rv);
    free(dev_counts);
    free(win_counts);
    ngrid_sim_destroy(sim);
}

static void test_reference_3d(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    /* r = 8 on 8x8x8: every pair is a candidate. */
    const ref_case all_pairs = {512, 3, 8, 0.0, 1.0, 0.0};
    const ref_case window = {1000, 3, 2, 0.0, 1.0, 0.0};
    const ref_case options = {512, 3, 2, 0.01, 0.99, 0.006};
    check_reference(ctx, &all_pairs);
    check_reference(ctx, &window);
    check_reference(ctx, &options);
}

static void test_reference_2d(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    /* r = 8 covers the whole lattice only up to 9 cells per axis: 64 is 8x8. */
    const ref_case all_pairs = {64, 2, 8, 0.0, 1.0, 0.0};
    const ref_case window = {256, 2, 2, 0.0, 1.0, 0.0};
    const ref_case sentinels = {1000, 2, 3, 0.0, 1.0, 0.0};
    const ref_case options = {256, 2, 2, 0.01, 0.99, 0.006};
    check_reference(ctx, &all_pairs);
    check_reference(ctx, &window);
    check_reference(ctx, &sentinels);
    check_reference(ctx, &options);
}

/* ---- coincident particles ---- */

static void check_coincident(ngrid_context *ctx, uint32_t dims) {
    const uint32_t n = 256;
    const size_t k = (size_t)n * dims;
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    uint64_t s = 17;

    /* Everything at one point. */
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    for (size_t i = 0; i < k; i++)
        pos[i] = 0.25f;
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    for (int round = 0; round < 4; round++) {
        NGT_OK(ctx, ngrid_sim_step(sim, round == 0 ? 1 : 5));
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
        if (!ngt_all_finite(pos, k) || !ngt_all_finite(vel, k)) {
            fail_msg("dims %u: non-finite state after coincident start (round %d)", (unsigned)dims,
                     round);
        }
    }
    ngrid_sim_destroy(sim);

    /* Coincident pairs (2i, 2i+1) spread in the box, no gravity: each pair
     * must come apart, equal and opposite. */
    sim = ngt_sim_create(ctx, n, dims);
    set_f(ctx, sim, NGRID_PARAM_GRAVITY_Y, 0.0);
    for (uint32_t i = 0; i < n; i += 2) {
        for (uint32_t a = 0; a < dims; a++) {
            float v = ngt_uniform(&s, -0.6f, 0.6f);
            pos[(size_t)i * dims + a] = v;
            pos[(size_t)(i + 1) * dims + a] = v;
        }
    }
    float *before = ngt_alloc(sizeof(float) * k);
    memcpy(before, pos, sizeof(float) * k);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    assert_true(ngt_all_finite(pos, k) && ngt_all_finite(vel, k));
    uint32_t stuck = 0;
    for (uint32_t i = 0; i < n; i += 2) {
        if (memcmp(&pos[(size_t)i * dims], &pos[(size_t)(i + 1) * dims], sizeof(float) * dims) == 0)
            stuck++;
    }
    if (stuck)
        fail_msg("dims %u: %u of %u coincident pairs did not separate", (unsigned)dims,
                 (unsigned)stuck, (unsigned)(n / 2));
    ngrid_sim_destroy(sim);
    free(before);
    free(pos);
    free(vel);
}

static void test_coincident_3d(void **state) { check_coincident(ngt_ctx(state), 3); }
static void test_coincident_2d(void **state) { check_coincident(ngt_ctx(state), 2); }

/* ---- id order ---- */

static void check_round_trip(ngrid_context *ctx, uint32_t n, uint32_t dims) {
    const size_t k = (size_t)n * dims;
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    float *p2 = ngt_alloc(sizeof(float) * k), *v2 = ngt_alloc(sizeof(float) * k);
    ngt_random_state(3 * n + dims, n, dims, -0.95f, 0.95f, 0.3f, pos, vel);
    /* Values the lattice would reorder, some ties and signed zeros. */
    pos[0] = -0.0f;
    vel[0] = -0.0f;
    if (n > 2) memcpy(&pos[dims], &pos[2 * dims], sizeof(float) * dims);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_read_state(sim, p2, v2, n));
    if (memcmp(pos, p2, sizeof(float) * k) != 0 || memcmp(vel, v2, sizeof(float) * k) != 0) {
        for (size_t i = 0; i < k; i++) {
            if (memcmp(&pos[i], &p2[i], sizeof(float)) || memcmp(&vel[i], &v2[i], sizeof(float)))
                fail_msg("n=%u dims=%u: id %zu axis %zu: wrote (%.9g, %.9g), read (%.9g, %.9g)",
                         (unsigned)n, (unsigned)dims, i / dims, i % dims, (double)pos[i],
                         (double)vel[i], (double)p2[i], (double)v2[i]);
        }
    }
    /* After steps: reading then writing back what was read is a no-op. */
    NGT_OK(ctx, ngrid_sim_step(sim, 3));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_read_state(sim, p2, v2, n));
    assert_memory_equal(pos, p2, sizeof(float) * k);
    assert_memory_equal(vel, v2, sizeof(float) * k);
    free(pos);
    free(vel);
    free(p2);
    free(v2);
    ngrid_sim_destroy(sim);
}

static void test_round_trip(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_round_trip(ctx, 1000, 3);
    check_round_trip(ctx, 4096, 3);
    check_round_trip(ctx, 3, 3);
    check_round_trip(ctx, 3000, 2);
    check_round_trip(ctx, 1024, 2);
    check_round_trip(ctx, 1, 2);
}

/* ---- determinism ---- */

/* FNV-1a 64 of read_state's pos then vel bytes after 100 steps of the paper
 * scene, seed 42, 4096 particles, default parameters, on a device whose name
 * contains `device`. Results differ between devices (OpenCL allows sqrt and
 * division to differ by a few ulp), so each device family has its own. A
 * value of 0 means not recorded yet: the test prints the hash and fails.
 * Any change to the sort, the gather order or the physics changes the hash:
 * record the new value the failing test prints, in the same commit. */
static const struct {
    const char *device;
    uint32_t dims;
    uint64_t hash;
} golden[] = {
    {"pthread", 3, UINT64_C(0x5c0d72b95521ba06)}, /* PoCL CPU */
    {"pthread", 2, UINT64_C(0xb137d06da7e22209)},
};

static uint64_t paper_hash(ngrid_context *ctx, uint32_t dims, uint32_t steps) {
    const uint32_t n = 4096;
    const size_t k = (size_t)n * dims;
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    /* The golden hashes pin the first release's lattice (the near-cube, a
     * fixed window); test_determinism holds the default to run-to-run. */
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_LATTICE, NGRID_LATTICE_CUBIC));
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 42));
    if (steps) NGT_OK(ctx, ngrid_sim_step(sim, steps));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    assert_true(ngt_all_finite(pos, k) && ngt_all_finite(vel, k));
    uint64_t h = ngt_fnv1a64(NGT_FNV_OFFSET, pos, sizeof(float) * k);
    h = ngt_fnv1a64(h, vel, sizeof(float) * k);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
    return h;
}

static void check_determinism(ngrid_context *ctx, uint32_t dims) {
    uint64_t h0 = paper_hash(ctx, dims, 0);
    uint64_t a = paper_hash(ctx, dims, 100);
    uint64_t b = paper_hash(ctx, dims, 100);
    print_message("dims %u: paper scene seed 42, 4096 particles, 100 steps: hash 0x%016llx\n",
                  (unsigned)dims, (unsigned long long)a);
    if (a != b) {
        fail_msg("dims %u: two identical runs differ: 0x%016llx vs 0x%016llx", (unsigned)dims,
                 (unsigned long long)a, (unsigned long long)b);
    }
    if (a == h0) fail_msg("dims %u: 100 steps left the state as it started", (unsigned)dims);

    const char *name = ngrid_context_device_name(ctx);
    for (size_t i = 0; i < sizeof golden / sizeof golden[0]; i++) {
        if (golden[i].dims != dims || strstr(name, golden[i].device) == NULL) continue;
        if (golden[i].hash == 0) {
            fail_msg("dims %u on '%s': golden hash not recorded yet; computed 0x%016llx",
                     (unsigned)dims, name, (unsigned long long)a);
        }
        if (golden[i].hash != a) {
            fail_msg("dims %u on '%s': hash 0x%016llx, golden 0x%016llx", (unsigned)dims, name,
                     (unsigned long long)a, (unsigned long long)golden[i].hash);
        }
        return;
    }
    print_message("dims %u: no golden hash for device '%s' (run-to-run determinism checked "
                  "only); computed 0x%016llx\n",
                  (unsigned)dims, name, (unsigned long long)a);
}

static void test_determinism_3d(void **state) { check_determinism(ngt_ctx(state), 3); }
static void test_determinism_2d(void **state) { check_determinism(ngt_ctx(state), 2); }

/* ---- walls ---- */

static void check_in_box(const float *pos, const float *vel, size_t k, uint32_t dims, float lo,
                         float hi, const char *what) {
    for (size_t i = 0; i < k; i++) {
        if (!isfinite(pos[i]) || !isfinite(vel[i])) {
            fail_msg("%s: id %zu axis %zu not finite (pos %g, vel %g)", what, i / dims, i % dims,
                     (double)pos[i], (double)vel[i]);
        }
        if (pos[i] < lo || pos[i] > hi) {
            fail_msg("%s: id %zu axis %zu at %.9g, outside [%.9g, %.9g]", what, i / dims, i % dims,
                     (double)pos[i], (double)lo, (double)hi);
        }
    }
}

static void check_walls(ngrid_context *ctx, uint32_t dims) {
    const uint32_t n = 4096;
    const size_t k = (size_t)n * dims;
    char what[96];
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    uint64_t s = 2024 + dims;

    /* The paper scene, kicked hard: up to 0.4 per unit time, 0.2 per step. */
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 42));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    for (size_t i = 0; i < k; i++)
        vel[i] = ngt_uniform(&s, -0.4f, 0.4f);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    for (int round = 1; round <= 4; round++) {
        NGT_OK(ctx, ngrid_sim_step(sim, 50));
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
        snprintf(what, sizeof what, "dims %u, box [-1, 1], after %d steps", (unsigned)dims,
                 50 * round);
        check_in_box(pos, vel, k, dims, -1.0f + radius, 1.0f - radius, what);
    }

    /* Shrink the box under the particles: one step puts them all back inside. */
    set_f(ctx, sim, NGRID_PARAM_BOX_MIN, -0.5);
    set_f(ctx, sim, NGRID_PARAM_BOX_MAX, 0.75);
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    snprintf(what, sizeof what, "dims %u, box [-0.5, 0.75], after 1 step", (unsigned)dims);
    check_in_box(pos, vel, k, dims, -0.5f + radius, 0.75f - radius, what);
    NGT_OK(ctx, ngrid_sim_step(sim, 20));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    snprintf(what, sizeof what, "dims %u, box [-0.5, 0.75], after 21 steps", (unsigned)dims);
    check_in_box(pos, vel, k, dims, -0.5f + radius, 0.75f - radius, what);

    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_walls_3d(void **state) { check_walls(ngt_ctx(state), 3); }
static void test_walls_2d(void **state) { check_walls(ngt_ctx(state), 2); }

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_3d),   cmocka_unit_test(test_reference_2d),
        cmocka_unit_test(test_coincident_3d),  cmocka_unit_test(test_coincident_2d),
        cmocka_unit_test(test_round_trip),     cmocka_unit_test(test_determinism_3d),
        cmocka_unit_test(test_determinism_2d), cmocka_unit_test(test_walls_3d),
        cmocka_unit_test(test_walls_2d),
    };
    return cmocka_run_group_tests_name("physics", tests, ngt_group_setup, ngt_group_teardown);
}
