/* test_metrics: ngrid_sim_measure against CPU values computed from what the
 * sim holds (read_state, the raw lattice): contact recall from the window
 * counts and the all-pairs count, force error from the impulses that steps
 * expose as velocities, the energies as double sums, escaped and non-finite
 * particles as exact counts, the deepest penetration; exact methods give
 * recall 1 and force error 0 (brute force: float noise). A metric call leaves
 * the state bitwise unchanged, and the next steps equal those of a twin that
 * made no metric calls. Undefined metrics and bad arguments give INVALID_ARG
 * with a message. */
#include "test_util.h"

#include "internal.h"
#include "test_lattice.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const int ALL_METRICS[] = {
    NGRID_METRIC_CONTACT_RECALL, NGRID_METRIC_FORCE_ERROR,     NGRID_METRIC_KINETIC_ENERGY,
    NGRID_METRIC_TOTAL_ENERGY,   NGRID_METRIC_MAX_PENETRATION, NGRID_METRIC_ESCAPED,
    NGRID_METRIC_NONFINITE,
};
#define METRIC_COUNT (sizeof ALL_METRICS / sizeof ALL_METRICS[0])

static const char *metric_name(int metric) {
    static const char *names[] = {"?",       "CONTACT_RECALL", "FORCE_ERROR",
                                  "KINETIC", "TOTAL_ENERGY",   "MAX_PENETRATION",
                                  "ESCAPED", "NONFINITE"};
    return metric >= 1 && metric <= 7 ? names[metric] : "unknown";
}

static double measure(ngrid_context *ctx, ngrid_sim *sim, int metric) {
    double value = NAN;
    int status = ngrid_sim_measure(sim, metric, &value);
    if (status != NGRID_OK) {
        fail_msg("measure(%s) = %s (%d): %s", metric_name(metric), ngrid_status_string(status),
                 status, ngrid_context_errmsg(ctx));
    }
    return value;
}

/* |a - b| <= rel * scale, or fail with both values. */
static void expect_close(const char *what, double got, double want, double rel, double scale) {
    if (!(fabs(got - want) <= rel * scale)) {
        fail_msg("%s: device %.17g, CPU %.17g (difference %.3g, allowed %.3g)", what, got, want,
                 fabs(got - want), rel * scale);
    }
}

/* ---- contact recall ---- */

/* On a freshly loaded (fully sorted) lattice, the recall is the window's
 * contacts on that lattice over all pairs' contacts, both counted on the CPU
 * in float as the device tests them; it also equals what the next step's
 * gather finds over the exact count. */
static double check_recall_loaded(ngrid_context *ctx, uint32_t n, uint32_t dims, uint32_t r,
                                  int scene) {
    char what[96];
    snprintf(what, sizeof what, "recall n=%u dims=%u r=%u scene=%d", (unsigned)n, (unsigned)dims,
             (unsigned)r, scene);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_NG_RADIUS, r);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, scene, 3 + n + r));
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    uint32_t *window = ngt_alloc(sizeof(uint32_t) * n), *all = ngt_alloc(sizeof(uint32_t) * n);
    uint32_t *dev = ngt_alloc(sizeof(uint32_t) * n);
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    ngt_check_sorted(&l, pos, what); /* the premise: the lattice the search will see */
    ngt_window_counts(&l, r, radius, window);
    ngt_brute_counts(pos, n, dims, radius, all);
    uint64_t found = ngt_sum_counts(window, n), exact = ngt_sum_counts(all, n);
    assert_true(exact > 0);
    double want = (double)found / (double)exact;
    double got = measure(ctx, sim, NGRID_METRIC_CONTACT_RECALL);
    if (got != want) {
        fail_msg("%s: CONTACT_RECALL %.17g, CPU %llu / %llu = %.17g", what, got,
                 (unsigned long long)found, (unsigned long long)exact, want);
    }
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, dev, n));
    if (ngt_sum_counts(dev, n) != found) {
        fail_msg("%s: the step's gather found %llu contact ends, the recall counted %llu", what,
                 (unsigned long long)ngt_sum_counts(dev, n), (unsigned long long)found);
    }
    print_message("%s: recall %.6f (%llu / %llu)\n", what, got, (unsigned long long)found,
                  (unsigned long long)exact);
    ngt_free_lattice(&l);
    free(pos);
    free(window);
    free(all);
    free(dev);
    ngrid_sim_destroy(sim);
    return got;
}

static void test_recall_cpu(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        double clustered = check_recall_loaded(ctx, 1000, dims, 1, NGRID_SCENE_CLUSTERED);
        if (!(clustered < 1.0)) {
            fail_msg("dims %u: r=1 on the clustered scene should miss contacts, recall %.17g",
                     (unsigned)dims, clustered);
        }
        check_recall_loaded(ctx, 1000, dims, 2, NGRID_SCENE_CLUSTERED);
        check_recall_loaded(ctx, 2048, dims, 1, NGRID_SCENE_PAPER);
    }
}

/* Mid-run (the lattice unsorted by the last integration), the measure runs
 * the method's organize and gather on a copy: exactly what the next step
 * will do, so recall = that step's contact total / the CPU's all pairs on
 * the same positions. */
static void check_recall_running(ngrid_context *ctx, uint32_t n, uint32_t dims, int method,
                                 int sort) {
    char what[96];
    snprintf(what, sizeof what, "running recall n=%u dims=%u method=%d sort=%d", (unsigned)n,
             (unsigned)dims, method, sort);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, method);
    ngt_set_i(ctx, sim, NGRID_PARAM_NG_RADIUS, 1);
    ngt_set_i(ctx, sim, NGRID_PARAM_SORT, sort);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_CLUSTERED, 7 + n));
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    uint32_t *all = ngt_alloc(sizeof(uint32_t) * n), *dev = ngt_alloc(sizeof(uint32_t) * n);
    NGT_OK(ctx, ngrid_sim_step(sim, 5));
    for (int round = 0; round < 3; round++) {
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
        ngt_brute_counts(pos, n, dims, radius, all);
        double got = measure(ctx, sim, NGRID_METRIC_CONTACT_RECALL);
        NGT_OK(ctx, ngrid_sim_step(sim, 1));
        NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, dev, n));
        uint64_t found = ngt_sum_counts(dev, n), exact = ngt_sum_counts(all, n);
        double want = (double)found / (double)exact;
        if (got != want) {
            fail_msg("%s, round %d: CONTACT_RECALL %.17g, next step %llu / CPU %llu = %.17g", what,
                     round, got, (unsigned long long)found, (unsigned long long)exact, want);
        }
        if (method != NGRID_METHOD_NEIGHBORHOOD_GRID && got != 1.0) {
            fail_msg("%s: an exact method has recall %.17g", what, got);
        }
        NGT_OK(ctx, ngrid_sim_step(sim, 2));
    }
    free(pos);
    free(all);
    free(dev);
    ngrid_sim_destroy(sim);
}

static void test_recall_running(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_recall_running(ctx, 1000, dims, NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_SORT_FULL);
        check_recall_running(ctx, 1000, dims, NGRID_METHOD_NEIGHBORHOOD_GRID,
                             NGRID_SORT_INCREMENTAL);
        check_recall_running(ctx, 1000, dims, NGRID_METHOD_UNIFORM_GRID, NGRID_SORT_FULL);
        check_recall_running(ctx, 1000, dims, NGRID_METHOD_BRUTE_FORCE, NGRID_SORT_FULL);
    }
}

/* ---- force error ---- */

/* Under an open box with no collider and no gravity, a step from zero
 * velocity leaves exactly the contact impulse as the velocity (EULER:
 * v = 0 + F), so the impulses of the method and of the uniform grid can be
 * read back and the force error computed on the CPU in double. */
static void impulse_physics(ngrid_context *ctx, ngrid_sim *sim) {
    ngt_set_i(ctx, sim, NGRID_PARAM_WALLS, 0);
    ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_RADIUS, 0.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_X, 0.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_Y, 0.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_Z, 0.0);
}

static void step_impulses(ngrid_context *ctx, ngrid_sim *sim, int method, uint32_t n,
                          const float *pos, float *scratch, float *impulse) {
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, method);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_state(sim, scratch, impulse, n));
}

static void check_force_error(ngrid_context *ctx, uint32_t n, uint32_t dims, int method, uint32_t r,
                              int scene) {
    char what[96];
    snprintf(what, sizeof what, "force error n=%u dims=%u method=%d r=%u scene=%d", (unsigned)n,
             (unsigned)dims, method, (unsigned)r, scene);
    const size_t k = (size_t)n * dims;
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    impulse_physics(ctx, sim);
    ngt_set_i(ctx, sim, NGRID_PARAM_NG_RADIUS, r);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, method);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, scene, 11 + n + r));
    float *pos = ngt_alloc(sizeof(float) * k), *scratch = ngt_alloc(sizeof(float) * k);
    float *f_m = ngt_alloc(sizeof(float) * k), *f_ug = ngt_alloc(sizeof(float) * k);
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    double got = measure(ctx, sim, NGRID_METRIC_FORCE_ERROR);
    double recall = measure(ctx, sim, NGRID_METRIC_CONTACT_RECALL);
    step_impulses(ctx, sim, method, n, pos, scratch, f_m);
    step_impulses(ctx, sim, NGRID_METHOD_UNIFORM_GRID, n, pos, scratch, f_ug);
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < k; i++) {
        double d = (double)f_m[i] - (double)f_ug[i];
        num += d * d;
        den += (double)f_ug[i] * f_ug[i];
    }
    assert_true(den > 0.0);
    double want = sqrt(num / den);
    print_message("%s: recall %.6f, force error %.6g (CPU %.6g)\n", what, recall, got, want);
    if (method == NGRID_METHOD_UNIFORM_GRID) {
        if (got != 0.0) fail_msg("%s: %.17g, expected exactly 0", what, got);
        if (want != 0.0) fail_msg("%s: the uniform grid's impulses differ between runs", what);
    } else if (method == NGRID_METHOD_BRUTE_FORCE || recall == 1.0) {
        if (!(got >= 0.0 && got < 1e-5)) fail_msg("%s: %.9g, expected below 1e-5", what, got);
        expect_close(what, got, want, 1e-3, want + 1e-9);
    } else {
        if (!(got > 0.0)) fail_msg("%s: %.17g with recall %.9g, expected > 0", what, got, recall);
        expect_close(what, got, want, 1e-5, want);
    }
    free(pos);
    free(scratch);
    free(f_m);
    free(f_ug);
    ngrid_sim_destroy(sim);
}

static void test_force_error(void **state) {
    /* r only matters to the neighborhood grid, but it is a kernel variant:
     * every case uses r = 1, so they share one build per dims. */
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_force_error(ctx, 2000, dims, NGRID_METHOD_UNIFORM_GRID, 1, NGRID_SCENE_CLUSTERED);
        check_force_error(ctx, 2000, dims, NGRID_METHOD_BRUTE_FORCE, 1, NGRID_SCENE_CLUSTERED);
        check_force_error(ctx, 2000, dims, NGRID_METHOD_UNIFORM_GRID, 1, NGRID_SCENE_PAPER);
        check_force_error(ctx, 2000, dims, NGRID_METHOD_BRUTE_FORCE, 1, NGRID_SCENE_PAPER);
        /* Misses contacts: recall < 1 and a positive error, equal to the CPU's. */
        check_force_error(ctx, 2000, dims, NGRID_METHOD_NEIGHBORHOOD_GRID, 1,
                          NGRID_SCENE_CLUSTERED);
    }
    /* A window over the whole lattice (8x8x8) misses nothing (test_hash has
     * more of these). */
    check_force_error(ctx, 512, 3, NGRID_METHOD_NEIGHBORHOOD_GRID, 8, NGRID_SCENE_CLUSTERED);
}

/* ---- energies ---- */

typedef struct energies {
    double kinetic, total, scale; /* scale: sum of |terms|, for the tolerance */
} energies;

static energies cpu_energies(const float *pos, const float *vel, uint32_t n, uint32_t dims,
                             const double *g) {
    energies e = {0.0, 0.0, 0.0};
    for (uint32_t i = 0; i < n; i++) {
        double ke = 0.0, gp = 0.0;
        for (uint32_t a = 0; a < dims; a++) {
            double v = vel[(size_t)i * dims + a];
            ke += 0.5 * v * v;
            gp += (double)(float)g[a] * pos[(size_t)i * dims + a];
        }
        e.kinetic += ke;
        e.total += ke - gp;
        e.scale += ke + fabs(gp);
    }
    return e;
}

static void expect_energies(ngrid_context *ctx, ngrid_sim *sim, const char *what, uint32_t n,
                            uint32_t dims, const double *g) {
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    energies e = cpu_energies(pos, vel, n, dims, g);
    char label[160];
    snprintf(label, sizeof label, "%s: KINETIC_ENERGY", what);
    expect_close(label, measure(ctx, sim, NGRID_METRIC_KINETIC_ENERGY), e.kinetic, 1e-5, e.kinetic);
    snprintf(label, sizeof label, "%s: TOTAL_ENERGY", what);
    expect_close(label, measure(ctx, sim, NGRID_METRIC_TOTAL_ENERGY), e.total, 1e-5, e.scale);
    free(pos);
    free(vel);
}

static void check_energies(ngrid_context *ctx, uint32_t n, uint32_t dims, int method) {
    char what[96];
    snprintf(what, sizeof what, "energies n=%u dims=%u method=%d", (unsigned)n, (unsigned)dims,
             method);
    const double g[3] = {0.0011, -0.0003, dims == 3 ? -0.0007 : 0.0};
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, method);
    ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_X, g[0]);
    ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_Y, g[1]);
    if (dims == 3) ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_Z, g[2]);
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    /* Written: positions in one octant so -g.p keeps one sign on the whole. */
    ngt_random_state(17 + n + dims, n, dims, 0.05f, 0.95f, 0.05f, pos, vel);
    for (size_t i = 0; i < (size_t)n * dims; i += dims)
        pos[i] = -pos[i]; /* x < 0, against g.x > 0 */
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    expect_energies(ctx, sim, what, n, dims, g);
    /* Running: the paper scene after some steps (records in search order). */
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 5 + n));
    NGT_OK(ctx, ngrid_sim_step(sim, 20));
    expect_energies(ctx, sim, what, n, dims, g);
    /* At rest: no kinetic energy at all, and the potential alone. */
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    if (measure(ctx, sim, NGRID_METRIC_KINETIC_ENERGY) != 0.0)
        fail_msg("%s: kinetic energy of a state at rest is not 0", what);
    expect_energies(ctx, sim, what, n, dims, g);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_energies(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_energies(ctx, 1000, dims, NGRID_METHOD_NEIGHBORHOOD_GRID);
        check_energies(ctx, 16384, dims, NGRID_METHOD_NEIGHBORHOOD_GRID);
        check_energies(ctx, 3000, dims, NGRID_METHOD_UNIFORM_GRID);
        check_energies(ctx, 3000, dims, NGRID_METHOD_BRUTE_FORCE);
    }
}

/* ---- escaped and non-finite particles ---- */

static uint32_t cpu_escaped(const float *pos, uint32_t n, uint32_t dims, float lo, float hi) {
    uint32_t out = 0;
    for (uint32_t i = 0; i < n; i++) {
        const float *p = pos + (size_t)i * dims;
        int finite = 1, inside = 1;
        for (uint32_t a = 0; a < dims; a++) {
            finite = finite && isfinite(p[a]);
            inside = inside && p[a] >= lo && p[a] <= hi;
        }
        out += (uint32_t)(finite && !inside);
    }
    return out;
}

static uint32_t cpu_nonfinite(const float *pos, const float *vel, uint32_t n, uint32_t dims) {
    uint32_t bad = 0;
    for (uint32_t i = 0; i < n; i++)
        bad += (uint32_t) !(ngt_all_finite(pos + (size_t)i * dims, dims) &&
                            ngt_all_finite(vel + (size_t)i * dims, dims));
    return bad;
}

static void expect_count(ngrid_context *ctx, ngrid_sim *sim, const char *what, int metric,
                         uint32_t want) {
    double got = measure(ctx, sim, metric);
    if (got != (double)want) {
        fail_msg("%s: %s = %.17g, expected %u", what, metric_name(metric), got, (unsigned)want);
    }
}

static void check_escaped(ngrid_context *ctx, uint32_t n, uint32_t dims, float lo, float hi) {
    char what[96];
    snprintf(what, sizeof what, "escaped n=%u dims=%u box [%g, %g]", (unsigned)n, (unsigned)dims,
             (double)lo, (double)hi);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_WALLS, 0);
    ngt_set_f(ctx, sim, NGRID_PARAM_BOX_MIN, lo);
    ngt_set_f(ctx, sim, NGRID_PARAM_BOX_MAX, hi);
    const size_t k = (size_t)n * dims;
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    const float margin = 0.01f * (hi - lo);
    ngt_random_state(31 + n + dims, n, dims, lo + margin, hi - margin, 0.0f, pos, NULL);
    /* Every 7th particle leaves on one axis (cycling), by 1e-4 to 0.5 past
     * the wall, alternating sides; every 11th sits exactly on a wall (inside). */
    uint64_t s = 5;
    uint32_t placed = 0;
    for (uint32_t i = 0; i < n; i++) {
        float *p = pos + (size_t)i * dims;
        if (i % 7 == 3) {
            uint32_t a = (i / 7) % dims;
            float past = ngt_uniform(&s, 1e-4f, 0.5f);
            p[a] = (i / 7) % 2 ? hi + past : lo - past;
            if (i % 5 == 0) p[(a + 1) % dims] = hi + 0.25f; /* out on two axes: still one */
            placed++;
        } else if (i % 11 == 5) {
            p[(i / 11) % dims] = (i / 11) % 2 ? hi : lo;
        }
    }
    assert_int_equal(cpu_escaped(pos, n, dims, lo, hi), placed);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    expect_count(ctx, sim, what, NGRID_METRIC_ESCAPED, placed);
    expect_count(ctx, sim, what, NGRID_METRIC_NONFINITE, 0);

    /* Moving out through the open box: the count follows the state. */
    for (size_t i = 0; i < k; i++)
        vel[i] = pos[i] > 0.5f * (lo + hi) ? 0.004f : -0.004f;
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 3));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    uint32_t moved = cpu_escaped(pos, n, dims, lo, hi);
    assert_true(moved > placed);
    expect_count(ctx, sim, what, NGRID_METRIC_ESCAPED, moved);

    /* Walls: nothing stays out. */
    ngt_set_i(ctx, sim, NGRID_PARAM_WALLS, 1);
    NGT_OK(ctx, ngrid_sim_step(sim, 2));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    assert_int_equal(cpu_escaped(pos, n, dims, lo, hi), 0);
    expect_count(ctx, sim, what, NGRID_METRIC_ESCAPED, 0);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_escaped(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_escaped(ctx, 1000, dims, -1.0f, 1.0f);
        check_escaped(ctx, 5000, dims, -2.0f, 3.0f);
    }
}

static void check_nonfinite(ngrid_context *ctx, uint32_t n, uint32_t dims) {
    char what[96];
    snprintf(what, sizeof what, "nonfinite n=%u dims=%u", (unsigned)n, (unsigned)dims);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    const size_t k = (size_t)n * dims;
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    /* Ordinary states have none. */
    const int scenes[] = {NGRID_SCENE_PAPER, NGRID_SCENE_RANDOM, NGRID_SCENE_CLUSTERED,
                          NGRID_SCENE_DAM};
    for (size_t i = 0; i < sizeof scenes / sizeof scenes[0]; i++) {
        NGT_OK(ctx, ngrid_sim_load_scene(sim, scenes[i], 9));
        expect_count(ctx, sim, what, NGRID_METRIC_NONFINITE, 0);
        NGT_OK(ctx, ngrid_sim_step(sim, 10));
        expect_count(ctx, sim, what, NGRID_METRIC_NONFINITE, 0);
    }
    /* write_state refuses NaN/Inf, so overflow makes them: an open box, the
     * longest time step and a few isolated particles at 3e38 per axis step
     * to +-inf in one step (v*dt overflows; v itself stays finite). The
     * others sit on a sparse lattice, far from them and each other. */
    ngt_set_i(ctx, sim, NGRID_PARAM_WALLS, 0);
    double lo_dt, hi_dt;
    NGT_OK(ctx, ngrid_param_bounds(NGRID_PARAM_TIME_STEP, &lo_dt, &hi_dt));
    ngt_set_f(ctx, sim, NGRID_PARAM_TIME_STEP, hi_dt);
    uint32_t side = 1;
    while ((dims == 3 ? side * side * side : side * side) < n)
        side++;
    const float spacing = 1.8f / (float)side;
    uint32_t fast = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t cell[3] = {i % side, (i / side) % side, i / (side * side)};
        for (uint32_t a = 0; a < dims; a++) {
            pos[(size_t)i * dims + a] = -0.9f + spacing * ((float)cell[a] + 0.5f);
            vel[(size_t)i * dims + a] = 0.0f;
        }
        if (i % 97 == 13) {
            vel[(size_t)i * dims + (i / 97) % dims] = (i / 97) % 2 ? 3e38f : -3e38f;
            fast++;
        }
    }
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    expect_count(ctx, sim, what, NGRID_METRIC_NONFINITE, 0);
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    uint32_t bad = cpu_nonfinite(pos, vel, n, dims);
    if (bad != fast) {
        fail_msg("%s: premise: %u particles non-finite after the overflow step, expected %u", what,
                 (unsigned)bad, (unsigned)fast);
    }
    expect_count(ctx, sim, what, NGRID_METRIC_NONFINITE, bad);
    print_message("%s: %u particles overflowed to infinity\n", what, (unsigned)bad);
    /* ESCAPED counts finite particles only. */
    expect_count(ctx, sim, what, NGRID_METRIC_ESCAPED, cpu_escaped(pos, n, dims, -1.0f, 1.0f));
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_nonfinite(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_nonfinite(ctx, 1000, 2);
    check_nonfinite(ctx, 1000, 3);
}

/* ---- penetration ---- */

/* Deepest (2R - dist) over all pairs in float as the device computes it
 * (dist: the distance, or for boxes the largest per-axis separation), over R. */
static double cpu_penetration(const float *pos, uint32_t n, uint32_t dims, float radius, int box,
                              double radius_param) {
    const float two_r = 2.0f * radius;
    float deepest = 0.0f;
    for (uint32_t i = 0; i < n; i++) {
        const float *a = pos + (size_t)i * dims;
        for (uint32_t j = 0; j < n; j++) {
            if (j == i) continue;
            const float *b = pos + (size_t)j * dims;
            float dist;
            if (box) {
                int touching = 1;
                dist = 0.0f;
                for (uint32_t k = 0; k < dims; k++) {
                    float gap = fabsf(b[k] - a[k]);
                    touching = touching && gap < two_r;
                    if (gap > dist) dist = gap;
                }
                if (!touching) continue;
            } else {
                if (!ngt_contact(a, b, dims, two_r)) continue;
                float dx = b[0] - a[0], dy = b[1] - a[1];
                float d2 = dx * dx + dy * dy;
                if (dims == 3) {
                    float dz = b[2] - a[2];
                    d2 = d2 + dz * dz;
                }
                dist = sqrtf(d2);
            }
            float depth = two_r - dist;
            if (depth > deepest) deepest = depth;
        }
    }
    return (double)deepest / radius_param;
}

static void check_penetration(ngrid_context *ctx, uint32_t n, uint32_t dims, int method, int shape,
                              int running) {
    char what[128];
    snprintf(what, sizeof what, "penetration n=%u dims=%u method=%d shape=%d %s", (unsigned)n,
             (unsigned)dims, method, shape, running ? "running" : "written");
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, method);
    ngt_set_i(ctx, sim, NGRID_PARAM_SHAPE, shape);
    ngt_set_i(ctx, sim, NGRID_PARAM_NG_RADIUS, 1);
    const float radius = ngt_radius(sim);
    double radius_param;
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_PARTICLE_RADIUS, &radius_param));
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    if (running) {
        NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_CLUSTERED, 3 + n));
        NGT_OK(ctx, ngrid_sim_step(sim, 10));
    } else {
        ngt_dense_positions(n, dims, radius, 6.0, 19 + n + dims, pos);
        NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    }
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    double want = cpu_penetration(pos, n, dims, radius, shape == NGRID_SHAPE_BOX, radius_param);
    double got = measure(ctx, sim, NGRID_METRIC_MAX_PENETRATION);
    assert_true(want > 0.0);
    expect_close(what, got, want, 1e-6, want);
    /* Two particles made to coincide: the deepest possible, 2R / R = 2. */
    for (uint32_t a = 0; a < dims; a++)
        pos[dims + a] = pos[a];
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    expect_close(what, measure(ctx, sim, NGRID_METRIC_MAX_PENETRATION),
                 (double)(2.0f * radius) / radius_param, 1e-12, 1.0);
    free(pos);
    ngrid_sim_destroy(sim);
}

static void test_penetration(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_penetration(ctx, 2000, dims, NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_SHAPE_SPHERE, 0);
        check_penetration(ctx, 2000, dims, NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_SHAPE_SPHERE, 1);
        check_penetration(ctx, 2000, dims, NGRID_METHOD_UNIFORM_GRID, NGRID_SHAPE_SPHERE, 1);
        check_penetration(ctx, 2000, dims, NGRID_METHOD_BRUTE_FORCE, NGRID_SHAPE_SPHERE, 0);
        check_penetration(ctx, 2000, dims, NGRID_METHOD_UNIFORM_GRID, NGRID_SHAPE_BOX, 0);
    }
}

/* ---- metrics never change the state ---- */

typedef struct snapshot {
    float *pos, *vel;   /* read_state, id order */
    float *pos4, *vel4; /* the raw records, in the sim's order */
    uint32_t *counts;   /* the last step's contact counts */
} snapshot;

static snapshot snapshot_take(ngrid_context *ctx, ngrid_sim *sim) {
    const uint32_t n = sim->particle_count, dims = sim->dims, cells = sim->cells;
    snapshot s;
    s.pos = ngt_alloc(sizeof(float) * n * dims);
    s.vel = ngt_alloc(sizeof(float) * n * dims);
    s.pos4 = ngt_alloc(sizeof(float) * 4 * cells);
    s.vel4 = ngt_alloc(sizeof(float) * 4 * cells);
    s.counts = ngt_alloc(sizeof(uint32_t) * n);
    NGT_OK(ctx, ngrid_sim_read_state(sim, s.pos, s.vel, n));
    NGT_OK(ctx, ngridi_sim_read_lattice(sim, s.pos4, s.vel4, cells));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, s.counts, n));
    return s;
}

static void snapshot_free(snapshot *s) {
    free(s->pos);
    free(s->vel);
    free(s->pos4);
    free(s->vel4);
    free(s->counts);
}

static void expect_same_snapshot(const char *what, const ngrid_sim *sim, const snapshot *a,
                                 const snapshot *b) {
    const size_t values = (size_t)sim->particle_count * sim->dims;
    const size_t records = (size_t)sim->cells * 4;
    const struct {
        const char *name;
        const void *x, *y;
        size_t bytes;
    } parts[] = {
        {"positions", a->pos, b->pos, values * sizeof(float)},
        {"velocities", a->vel, b->vel, values * sizeof(float)},
        {"lattice positions", a->pos4, b->pos4, records * sizeof(float)},
        {"lattice velocities", a->vel4, b->vel4, records * sizeof(float)},
        {"contact counts", a->counts, b->counts, sim->particle_count * sizeof(uint32_t)},
    };
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++) {
        if (memcmp(parts[i].x, parts[i].y, parts[i].bytes) != 0) {
            const unsigned char *x = parts[i].x, *y = parts[i].y;
            size_t at = 0;
            while (x[at] == y[at])
                at++;
            fail_msg("%s: %s differ (first at byte %zu of %zu)", what, parts[i].name, at,
                     parts[i].bytes);
        }
    }
}

typedef struct method_config {
    int method, sort, integrator;
} method_config;

static ngrid_sim *config_sim(ngrid_context *ctx, const method_config *c, uint32_t n,
                             uint32_t dims) {
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, c->method);
    ngt_set_i(ctx, sim, NGRID_PARAM_SORT, c->sort);
    ngt_set_i(ctx, sim, NGRID_PARAM_INTEGRATOR, c->integrator);
    return sim;
}

static void check_unchanged(ngrid_context *ctx, const method_config *c, uint32_t n, uint32_t dims) {
    char what[128];
    snprintf(what, sizeof what, "unchanged n=%u dims=%u method=%d sort=%d integrator=%d",
             (unsigned)n, (unsigned)dims, c->method, c->sort, c->integrator);
    ngrid_sim *sim = config_sim(ctx, c, n, dims);
    ngrid_sim *twin = config_sim(ctx, c, n, dims);
    ngrid_sim *both[2] = {sim, twin};
    for (int i = 0; i < 2; i++) {
        NGT_OK(ctx, ngrid_sim_load_scene(both[i], NGRID_SCENE_CLUSTERED, 23));
        NGT_OK(ctx, ngrid_sim_step(both[i], 4)); /* moving, the lattice out of order */
    }
    for (int round = 0; round < 2; round++) {
        for (size_t m = 0; m < METRIC_COUNT; m++) {
            snapshot before = snapshot_take(ctx, sim);
            double value = NAN;
            NGT_OK(ctx, ngrid_sim_measure(sim, ALL_METRICS[m], &value));
            snapshot after = snapshot_take(ctx, sim);
            char label[192];
            snprintf(label, sizeof label, "%s round %d after %s", what, round,
                     metric_name(ALL_METRICS[m]));
            expect_same_snapshot(label, sim, &before, &after);
            snapshot_free(&before);
            snapshot_free(&after);
        }
        /* The steps after the metric calls are those of the twin that made none. */
        snapshot start = snapshot_take(ctx, sim);
        NGT_OK(ctx, ngrid_sim_step(sim, 3));
        NGT_OK(ctx, ngrid_sim_step(twin, 3));
        snapshot a = snapshot_take(ctx, sim), b = snapshot_take(ctx, twin);
        /* The premise: the state moves, so equal twins are not a given. */
        if (memcmp(start.pos, a.pos, sizeof(float) * n * dims) == 0)
            fail_msg("%s round %d: nothing moved in 3 steps", what, round);
        snapshot_free(&start);
        char label[192];
        snprintf(label, sizeof label, "%s round %d: steps after the metrics vs the twin", what,
                 round);
        expect_same_snapshot(label, sim, &a, &b);
        snapshot_free(&a);
        snapshot_free(&b);
    }
    ngrid_sim_destroy(sim);
    ngrid_sim_destroy(twin);
}

static void test_state_unchanged(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const method_config configs[] = {
        {NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_SORT_FULL, NGRID_INTEGRATOR_EULER},
        {NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_SORT_INCREMENTAL, NGRID_INTEGRATOR_EULER},
        {NGRID_METHOD_UNIFORM_GRID, NGRID_SORT_FULL, NGRID_INTEGRATOR_EULER},
        {NGRID_METHOD_BRUTE_FORCE, NGRID_SORT_FULL, NGRID_INTEGRATOR_EULER},
    };
    for (uint32_t dims = 2; dims <= 3; dims++) {
        for (size_t i = 0; i < sizeof configs / sizeof configs[0]; i++)
            check_unchanged(ctx, &configs[i], 2000, dims);
    }
    /* VERLET's opening half kick must not be spent (or skipped) by a measure. */
    const method_config verlet = {NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_SORT_FULL,
                                  NGRID_INTEGRATOR_VERLET};
    ngrid_sim *sim = config_sim(ctx, &verlet, 1000, 3), *twin = config_sim(ctx, &verlet, 1000, 3);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_DAM, 2));
    NGT_OK(ctx, ngrid_sim_load_scene(twin, NGRID_SCENE_DAM, 2));
    for (size_t m = 0; m < METRIC_COUNT; m++) {
        double value;
        int status = ngrid_sim_measure(sim, ALL_METRICS[m], &value);
        /* At rest on a lattice some pairs touch, but the exact force may vanish. */
        if (status != NGRID_OK && status != NGRID_ERR_INVALID_ARG) NGT_OK(ctx, status);
    }
    NGT_OK(ctx, ngrid_sim_step(sim, 2));
    NGT_OK(ctx, ngrid_sim_step(twin, 2));
    snapshot a = snapshot_take(ctx, sim), b = snapshot_take(ctx, twin);
    expect_same_snapshot("VERLET: first steps after metrics vs the twin", sim, &a, &b);
    snapshot_free(&a);
    snapshot_free(&b);
    ngrid_sim_destroy(sim);
    ngrid_sim_destroy(twin);
}

/* ---- bad input ---- */

static void expect_invalid(ngrid_context *ctx, ngrid_sim *sim, int metric, const char *what) {
    double value = 12345.0;
    int status = ngrid_sim_measure(sim, metric, &value);
    if (status != NGRID_ERR_INVALID_ARG) {
        fail_msg("%s: measure(%d) = %s (%d), value %.17g; expected INVALID_ARG", what, metric,
                 ngrid_status_string(status), status, value);
    }
    NGT_EXPECT_ERRMSG(ctx);
}

static void check_no_contacts(ngrid_context *ctx, uint32_t dims, int method) {
    char what[96];
    snprintf(what, sizeof what, "no contacts dims=%u method=%d", (unsigned)dims, method);
    const uint32_t n = 1000;
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, method);
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    /* A lattice of spacing 5R, far apart. */
    uint32_t side = 1;
    while ((dims == 3 ? side * side * side : side * side) < n)
        side++;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t cell[3] = {i % side, (i / side) % side, i / (side * side)};
        for (uint32_t a = 0; a < dims; a++)
            pos[(size_t)i * dims + a] = -0.9f + 5.0f * radius * (float)cell[a];
    }
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    snapshot before = snapshot_take(ctx, sim);
    expect_invalid(ctx, sim, NGRID_METRIC_CONTACT_RECALL, what);
    expect_invalid(ctx, sim, NGRID_METRIC_FORCE_ERROR, what);
    /* The rest are defined: no penetration, nobody out, nothing moving. */
    if (measure(ctx, sim, NGRID_METRIC_MAX_PENETRATION) != 0.0)
        fail_msg("%s: MAX_PENETRATION without contacts is not 0", what);
    expect_count(ctx, sim, what, NGRID_METRIC_ESCAPED, 0);
    expect_count(ctx, sim, what, NGRID_METRIC_NONFINITE, 0);
    if (measure(ctx, sim, NGRID_METRIC_KINETIC_ENERGY) != 0.0)
        fail_msg("%s: KINETIC_ENERGY at rest is not 0", what);
    snapshot after = snapshot_take(ctx, sim);
    expect_same_snapshot(what, sim, &before, &after);
    snapshot_free(&before);
    snapshot_free(&after);
    /* Still usable: a contact makes both defined. */
    pos[dims] = pos[0] + radius;
    for (uint32_t a = 1; a < dims; a++)
        pos[dims + a] = pos[a];
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    if (measure(ctx, sim, NGRID_METRIC_CONTACT_RECALL) != 1.0)
        fail_msg("%s: recall of one touching pair is not 1", what);
    double fe = measure(ctx, sim, NGRID_METRIC_FORCE_ERROR);
    if (!(fe >= 0.0 && fe < 1e-5)) fail_msg("%s: force error of one pair %.9g", what, fe);
    free(pos);
    ngrid_sim_destroy(sim);
}

static void test_no_contacts(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_no_contacts(ctx, dims, NGRID_METHOD_NEIGHBORHOOD_GRID);
        check_no_contacts(ctx, dims, NGRID_METHOD_UNIFORM_GRID);
        check_no_contacts(ctx, dims, NGRID_METHOD_BRUTE_FORCE);
    }
}

static void test_zero_exact_force(void **state) {
    /* Contacts but no force (spring, damping and shear off, at rest): recall
     * is defined, the force error is not. */
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 1000, dims = 3;
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_f(ctx, sim, NGRID_PARAM_SPRING, 0.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_DAMPING, 0.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_SHEAR, 0.0);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    ngt_dense_positions(n, dims, ngt_radius(sim), 4.0, 3, pos);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    double recall = measure(ctx, sim, NGRID_METRIC_CONTACT_RECALL);
    assert_true(recall > 0.0 && recall <= 1.0);
    expect_invalid(ctx, sim, NGRID_METRIC_FORCE_ERROR, "zero exact force");
    free(pos);
    ngrid_sim_destroy(sim);
}

static void test_bad_arguments(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 256, 3);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 1));
    snapshot before = snapshot_take(ctx, sim);
    const int unknown[] = {0, -1, 10, 100, NGRID_PARAM_METHOD, INT32_MIN, INT32_MAX};
    for (size_t i = 0; i < sizeof unknown / sizeof unknown[0]; i++)
        expect_invalid(ctx, sim, unknown[i], "unknown metric");
    for (size_t m = 0; m < METRIC_COUNT; m++) {
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_measure(sim, ALL_METRICS[m], NULL));
        NGT_EXPECT_ERRMSG(ctx);
        double value = 0.0;
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_measure(NULL, ALL_METRICS[m], &value));
    }
    snapshot after = snapshot_take(ctx, sim);
    expect_same_snapshot("after rejected measures", sim, &before, &after);
    snapshot_free(&before);
    snapshot_free(&after);
    ngrid_sim_destroy(sim);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recall_cpu),    cmocka_unit_test(test_recall_running),
        cmocka_unit_test(test_force_error),   cmocka_unit_test(test_energies),
        cmocka_unit_test(test_escaped),       cmocka_unit_test(test_nonfinite),
        cmocka_unit_test(test_penetration),   cmocka_unit_test(test_state_unchanged),
        cmocka_unit_test(test_no_contacts),   cmocka_unit_test(test_zero_exact_force),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests_name("metrics", tests, ngt_group_setup, ngt_group_teardown);
}
