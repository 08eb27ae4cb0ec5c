/* test_hash: the exact baselines. On the same state, the uniform grid's
 * per-particle contact counts equal brute force's exactly (and a CPU count in
 * float where N allows), and their contact impulses agree to float tolerance
 * (NGRID_METRIC_FORCE_ERROR and the velocities after one step): random,
 * clustered and paper scenes in 2D and 3D up to 16,384 particles, every
 * particle in one cell, particles outside the box, cells grown past the
 * uniform grid's cell cap, and the box shape. The neighborhood grid with a
 * window that covers its whole lattice equals both. Public API only. */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Above this, the CPU all-pairs count is skipped (the device brute force is
 * the reference there). */
#define CPU_COUNT_LIMIT 4096u

/* Tolerances of the impulse comparisons: relative L2 over all particles
 * (FORCE_ERROR) and per particle, against the sum of the magnitudes it adds. */
#define FORCE_TOL 1e-5

/* ---- set-up ---- */

/* The physics of every comparison here: the defaults, except an open box (so
 * particles written outside it stay there and no wall reflects one method's
 * particle and not the other's) and no collider (its push would only add
 * rounding noise to the velocity comparison). */
static void hash_physics(ngrid_context *ctx, ngrid_sim *sim) {
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_WALLS, 0));
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_COLLIDER_RADIUS, 0.0));
}

/* The radius that gives about `contacts` contacts per particle to n particles
 * uniform in the box [-1, 1]^dims. */
static double radius_for(uint32_t n, uint32_t dims, double contacts) {
    const double pi = 3.14159265358979323846;
    double volume = dims == 3 ? 8.0 : 4.0;
    double ball = dims == 3 ? 4.0 / 3.0 * pi : pi; /* per unit contact distance^dims */
    double d = pow(contacts * volume / ((double)n * ball), 1.0 / (double)dims);
    return d / 2.0;
}

/* Small random velocities, so the damping and shear terms take part. */
static void small_velocities(uint64_t seed, uint32_t n, uint32_t dims, float vmax, float *vel) {
    uint64_t s = seed;
    for (size_t i = 0; i < (size_t)n * dims; i++)
        vel[i] = ngt_uniform(&s, -vmax, vmax);
}

/* count points uniform in the box [lo, hi] (per axis) from particle `first`. */
static void fill_block(float *pos, uint32_t dims, uint32_t first, uint32_t count, const float *lo,
                       const float *hi, uint64_t seed) {
    uint64_t s = seed;
    for (uint32_t i = first; i < first + count; i++) {
        for (uint32_t a = 0; a < dims; a++)
            pos[(size_t)i * dims + a] = ngt_uniform(&s, lo[a], hi[a]);
    }
}

/* ---- the comparison ---- */

/* Contacts per id, all pairs on the CPU, for the box shape: overlap on every
 * axis, |dx| < 2R in float as the device tests it. */
static void cpu_box_counts(const float *pos, uint32_t n, uint32_t dims, float radius,
                           uint32_t *counts) {
    const float two_r = 2.0f * radius;
    for (uint32_t i = 0; i < n; i++) {
        const float *a = pos + (size_t)i * dims;
        uint32_t c = 0;
        for (uint32_t j = 0; j < n; j++) {
            const float *b = pos + (size_t)j * dims;
            int touching = j != i;
            for (uint32_t k = 0; k < dims && touching; k++)
                touching = fabsf(b[k] - a[k]) < two_r;
            c += (uint32_t)touching;
        }
        counts[i] = c;
    }
}

typedef struct method_run {
    uint32_t *counts;   /* contacts per id found by the step's gather */
    float *pos, *vel;   /* the state after the step */
    double force_error; /* NGRID_METRIC_FORCE_ERROR on the written state */
} method_run;

static method_run run_alloc(uint32_t n, uint32_t dims) {
    method_run r;
    r.counts = ngt_alloc(sizeof(uint32_t) * n);
    r.pos = ngt_alloc(sizeof(float) * n * dims);
    r.vel = ngt_alloc(sizeof(float) * n * dims);
    r.force_error = -1.0;
    return r;
}

static void run_free(method_run *r) {
    free(r->counts);
    free(r->pos);
    free(r->vel);
}

/* Writes (pos, vel) under `method`, measures its force error against the
 * uniform grid, then steps once: the counts are from that step's gather,
 * which saw exactly the written positions. */
static void run_method(ngrid_context *ctx, ngrid_sim *sim, uint32_t n, int method, const float *pos,
                       const float *vel, method_run *out) {
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_METHOD, method));
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_measure(sim, NGRID_METRIC_FORCE_ERROR, &out->force_error));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, out->counts, n));
    NGT_OK(ctx, ngrid_sim_read_state(sim, out->pos, out->vel, n));
}

/* Fails unless the counts agree for every id. */
static void expect_same_counts(const char *what, const char *a_name, const uint32_t *a,
                               const char *b_name, const uint32_t *b, uint32_t n) {
    uint32_t bad = 0, first = 0;
    for (uint32_t i = 0; i < n; i++) {
        if (a[i] != b[i] && bad++ == 0) first = i;
    }
    if (bad) {
        fail_msg("%s: %u of %u particles differ in contact count; first id %u: %s %u, %s %u", what,
                 (unsigned)bad, (unsigned)n, (unsigned)first, a_name, (unsigned)a[first], b_name,
                 (unsigned)b[first]);
    }
}

/* The velocities after the step are v + impulse + g dt in both runs (open
 * box, no collider, EULER), so they differ by the impulse difference only:
 * the same float terms summed in another order. Per particle, that is a few
 * ulps of the sum of the term magnitudes, bounded by contacts * pair_bound. */
static void expect_same_impulses(const char *what, const method_run *ug, const method_run *other,
                                 const char *other_name, uint32_t n, uint32_t dims,
                                 double pair_bound, double vel_bound) {
    double worst = 0.0;
    uint32_t worst_id = 0;
    for (uint32_t i = 0; i < n; i++) {
        double d2 = 0.0;
        for (uint32_t a = 0; a < dims; a++) {
            double d = (double)ug->vel[(size_t)i * dims + a] - other->vel[(size_t)i * dims + a];
            d2 += d * d;
        }
        double tol = FORCE_TOL * ((double)ug->counts[i] * pair_bound + vel_bound);
        double ratio = sqrt(d2) / tol;
        if (ratio > worst) {
            worst = ratio;
            worst_id = i;
        }
    }
    if (worst > 1.0) {
        fail_msg("%s: id %u (%u contacts): velocity after the step differs between the uniform "
                 "grid and %s by %.3g of the tolerance",
                 what, (unsigned)worst_id, (unsigned)ug->counts[worst_id], other_name, worst);
    }
}

typedef struct exact_case {
    const char *what;
    uint32_t n, dims;
    float vmax;            /* bound on |v| per axis of the written state */
    uint64_t min_contacts; /* the state must have at least this many contact ends */
} exact_case;

/* On the state (pos, vel): the uniform grid's counts equal brute force's
 * (and the CPU's for small N) per particle, their impulses agree, and the
 * uniform grid's force error against itself is exactly 0. */
static void check_exact(ngrid_context *ctx, ngrid_sim *sim, const exact_case *c, const float *pos,
                        const float *vel) {
    const uint32_t n = c->n, dims = c->dims;
    int64_t shape = 0;
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_SHAPE, &shape));
    const float radius = ngt_radius(sim);
    method_run ug = run_alloc(n, dims), bf = run_alloc(n, dims);
    run_method(ctx, sim, n, NGRID_METHOD_UNIFORM_GRID, pos, vel, &ug);
    run_method(ctx, sim, n, NGRID_METHOD_BRUTE_FORCE, pos, vel, &bf);

    expect_same_counts(c->what, "uniform grid", ug.counts, "brute force", bf.counts, n);
    uint64_t ends = ngt_sum_counts(ug.counts, n);
    if (ends % 2 != 0) fail_msg("%s: odd contact sum %llu", c->what, (unsigned long long)ends);
    if (ends < c->min_contacts) {
        fail_msg("%s: only %llu contact ends, the case wants at least %llu", c->what,
                 (unsigned long long)ends, (unsigned long long)c->min_contacts);
    }
    if (n <= CPU_COUNT_LIMIT) {
        uint32_t *cpu = ngt_alloc(sizeof(uint32_t) * n);
        if (shape == NGRID_SHAPE_BOX) {
            cpu_box_counts(pos, n, dims, radius, cpu);
        } else {
            ngt_brute_counts(pos, n, dims, radius, cpu);
        }
        expect_same_counts(c->what, "uniform grid", ug.counts, "CPU", cpu, n);
        free(cpu);
    }

    /* |pair term| <= SPRING*2R + (DAMPING + 2*SHEAR)*|relVel|, relVel <= 2*vmax*sqrt(dims). */
    double spring, damping, shear, gy, dt;
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_SPRING, &spring));
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_DAMPING, &damping));
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_SHEAR, &shear));
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_GRAVITY_Y, &gy));
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_TIME_STEP, &dt));
    double rel_vel = 2.0 * c->vmax * sqrt((double)dims);
    double pair_bound = spring * 2.0 * radius + (damping + 2.0 * shear) * rel_vel;
    double vel_bound = c->vmax * sqrt((double)dims) + fabs(gy) * dt;
    expect_same_impulses(c->what, &ug, &bf, "brute force", n, dims, pair_bound, vel_bound);

    if (ug.force_error != 0.0) {
        fail_msg("%s: FORCE_ERROR of the uniform grid against itself is %.9g, expected exactly 0",
                 c->what, ug.force_error);
    }
    if (!(bf.force_error >= 0.0 && bf.force_error < FORCE_TOL)) {
        fail_msg("%s: FORCE_ERROR of brute force is %.9g, expected below %g", c->what,
                 bf.force_error, FORCE_TOL);
    }
    print_message("%s: %llu contact ends, brute-force force error %.3g\n", c->what,
                  (unsigned long long)ends, bf.force_error);
    run_free(&ug);
    run_free(&bf);
}

/* ---- scenes ---- */

static void check_scene(ngrid_context *ctx, int scene, uint32_t n, uint32_t dims) {
    static const char *names[] = {"", "paper", "random", "clustered", "dam"};
    char what[96];
    snprintf(what, sizeof what, "%s n=%u dims=%u", names[scene], (unsigned)n, (unsigned)dims);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    hash_physics(ctx, sim);
    /* Uniform particles at the default radius barely touch: grow it so each
     * has a few contacts (and the grid a few cells per axis at small N). */
    if (scene == NGRID_SCENE_RANDOM) {
        NGT_OK(ctx,
               ngrid_sim_set_param_f(sim, NGRID_PARAM_PARTICLE_RADIUS, radius_for(n, dims, 3.0)));
    }
    NGT_OK(ctx, ngrid_sim_load_scene(sim, scene, 17 + n + dims));
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    const float vmax = 0.01f;
    small_velocities(5 * n + dims, n, dims, vmax, vel);
    exact_case c = {what, n, dims, vmax, n / 4};
    check_exact(ctx, sim, &c, pos, vel);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void check_scene_sizes(ngrid_context *ctx, int scene) {
    const uint32_t sizes[] = {1000, 4096, 16384};
    for (uint32_t dims = 2; dims <= 3; dims++) {
        for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
            check_scene(ctx, scene, sizes[i], dims);
    }
}

static void test_random_scene(void **state) {
    check_scene_sizes(ngt_ctx(state), NGRID_SCENE_RANDOM);
}

static void test_clustered_scene(void **state) {
    check_scene_sizes(ngt_ctx(state), NGRID_SCENE_CLUSTERED);
}

static void test_paper_scene(void **state) {
    /* A lattice of spacing 2R with +-0.01R jitter: about half the neighbours
     * are within 2R, so the comparison sits on the contact threshold. */
    check_scene_sizes(ngt_ctx(state), NGRID_SCENE_PAPER);
}

/* ---- crowded cells ---- */

/* `crowd` particles in a cube of side R around the centre of one grid cell
 * (cells are 2R*(1+1e-5) from BOX_MIN = -1), the rest, if any, uniform in the
 * box: every pair of the crowd touches. */
static void check_one_cell(ngrid_context *ctx, uint32_t n, uint32_t crowd, uint32_t dims,
                           int coincident) {
    char what[128];
    snprintf(what, sizeof what, "one cell: %u of n=%u dims=%u%s", (unsigned)crowd, (unsigned)n,
             (unsigned)dims, coincident ? " (coincident)" : "");
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    hash_physics(ctx, sim);
    const float radius = ngt_radius(sim);
    const double cell = 2.0 * radius * (1.0 + 1e-5);
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    float lo[3], hi[3];
    for (uint32_t a = 0; a < dims; a++) {
        double centre = -1.0 + cell * (17.5 + 3.0 * a); /* cell (17, 20, 23) */
        lo[a] = (float)(centre - 0.5 * radius);
        hi[a] = (float)(centre + 0.5 * radius);
        if (coincident) lo[a] = hi[a] = (float)centre;
    }
    fill_block(pos, dims, 0, crowd, lo, hi, 3 + n + dims);
    if (n > crowd) {
        const float blo[3] = {-0.999f, -0.999f, -0.999f}, bhi[3] = {0.999f, 0.999f, 0.999f};
        fill_block(pos, dims, crowd, n - crowd, blo, bhi, 11 + n + dims);
    }
    const float vmax = 0.01f;
    small_velocities(7 + n, n, dims, vmax, vel);
    exact_case c = {what, n, dims, vmax, (uint64_t)crowd * (crowd - 1)};
    check_exact(ctx, sim, &c, pos, vel);

    /* The crowd touches itself completely. */
    uint32_t *counts = ngt_alloc(sizeof(uint32_t) * n);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_METHOD, NGRID_METHOD_UNIFORM_GRID));
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
    for (uint32_t i = 0; i < crowd; i++) {
        if (counts[i] < crowd - 1 || (n == crowd && counts[i] != crowd - 1)) {
            fail_msg("%s: id %u has %u contacts, expected %s%u", what, (unsigned)i,
                     (unsigned)counts[i], n == crowd ? "" : "at least ", (unsigned)(crowd - 1));
        }
    }
    free(counts);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_one_cell(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_one_cell(ctx, 500, 500, dims, 0);  /* nothing but the crowd */
        check_one_cell(ctx, 4096, 500, dims, 0); /* the crowd among others */
        check_one_cell(ctx, 300, 300, dims, 1);  /* all at one point: |d| = 0 */
    }
}

/* ---- particles outside the box ---- */

static void check_outside(ngrid_context *ctx, uint32_t n, uint32_t dims) {
    char what[96];
    snprintf(what, sizeof what, "outside the box n=%u dims=%u", (unsigned)n, (unsigned)dims);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    hash_physics(ctx, sim);
    const float radius = ngt_radius(sim);
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    /* Four dense slabs that straddle or lie beyond the walls by up to 0.5,
     * each thin across (so the border cells fill): past +x, past -x and -y,
     * beyond the corner on every axis, and a slab across +y. The border
     * cells hold everything out there, together with the particles inside. */
    const float w = 8.0f * radius; /* half the slab's thickness across */
    const float blocks[4][2][3] = {
        {{0.9f, -w, -w}, {1.5f, w, w}},
        {{-1.5f, -1.5f, -w}, {-0.9f, -0.9f, w}},
        {{-1.5f, -1.5f, -1.5f}, {-1.0f, -1.0f, -1.0f}},
        {{-w, 0.95f, 0.3f}, {w, 1.5f, 0.3f + 2.0f * w}},
    };
    /* Share the particles so each slab has a few contacts per particle. */
    for (uint32_t b = 0; b < 4; b++) {
        uint32_t first = n / 4 * b, count = b == 3 ? n - first : n / 4;
        fill_block(pos, dims, first, count, blocks[b][0], blocks[b][1], 100 + 7 * b + n + dims);
    }
    uint32_t outside = 0;
    for (uint32_t i = 0; i < n; i++) {
        for (uint32_t a = 0; a < dims; a++) {
            float x = pos[(size_t)i * dims + a];
            if (x < -1.0f || x > 1.0f) {
                outside++;
                break;
            }
        }
    }
    if (outside < n / 2) fail_msg("%s: only %u particles outside", what, (unsigned)outside);
    const float vmax = 0.01f;
    small_velocities(13 + n, n, dims, vmax, vel);
    exact_case c = {what, n, dims, vmax, n / 4};
    check_exact(ctx, sim, &c, pos, vel);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_outside_box(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_outside(ctx, 4096, dims);
        check_outside(ctx, 16384, dims);
    }
}

/* ---- cells grown past the cap ---- */

static void check_grown_cells(ngrid_context *ctx, uint32_t n, uint32_t dims, double radius) {
    /* At this radius the box would need more than 2^22 cells of 2R (3D:
     * 512^3; 2D: 10,000^2), so the grid grows its cells instead. */
    char what[96];
    snprintf(what, sizeof what, "grown cells R=%g n=%u dims=%u", radius, (unsigned)n,
             (unsigned)dims);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    hash_physics(ctx, sim);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_PARTICLE_RADIUS, radius));
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    ngt_dense_positions(n, dims, ngt_radius(sim), 4.0, 21 + n + dims, pos);
    const float vmax = 0.01f;
    small_velocities(23 + n, n, dims, vmax, vel);
    exact_case c = {what, n, dims, vmax, n};
    check_exact(ctx, sim, &c, pos, vel);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_grown_cells(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_grown_cells(ctx, 16384, 3, 1.0 / 512);
    check_grown_cells(ctx, 4096, 3, 1.0 / 512);
    check_grown_cells(ctx, 16384, 2, 1e-4);
    check_grown_cells(ctx, 4096, 2, 1e-4);
}

/* ---- box shape ---- */

static void check_box_shape(ngrid_context *ctx, uint32_t n, uint32_t dims, int paper) {
    char what[96];
    snprintf(what, sizeof what, "box shape %s n=%u dims=%u", paper ? "paper" : "dense", (unsigned)n,
             (unsigned)dims);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    hash_physics(ctx, sim);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SHAPE, NGRID_SHAPE_BOX));
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    if (paper) {
        /* Lattice neighbours 2R +- 0.02R apart on one axis and +-0.02R on the
         * others: boxes overlap about half the time, diagonals a quarter. */
        NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 29 + n));
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    } else {
        ngt_dense_positions(n, dims, ngt_radius(sim), 4.0, 31 + n + dims, pos);
    }
    const float vmax = 0.01f;
    small_velocities(37 + n, n, dims, vmax, vel);
    exact_case c = {what, n, dims, vmax, n / 4};
    check_exact(ctx, sim, &c, pos, vel);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_box_shape(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        check_box_shape(ctx, 4096, dims, 0);
        check_box_shape(ctx, 4096, dims, 1);
        check_box_shape(ctx, 16384, dims, 0);
    }
}

/* ---- the neighborhood grid with a window over the whole lattice ---- */

/* A lattice of at most L cells per axis is covered from every cell by the
 * window of radius L - 1: the gather then tests every pair and must equal
 * brute force, contact for contact. 512 particles in 3D and 64 in 2D have an
 * 8-cell lattice per axis (API.md: the smallest power of two >= N, split
 * evenly), so r = 7 is the smallest exact radius and r = 8 the largest. */
static void check_full_window(ngrid_context *ctx, uint32_t n, uint32_t dims, uint32_t r,
                              int scene) {
    char what[96];
    snprintf(what, sizeof what, "neighborhood grid r=%u scene=%d n=%u dims=%u", (unsigned)r, scene,
             (unsigned)n, (unsigned)dims);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    hash_physics(ctx, sim);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, r));
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    if (scene) {
        NGT_OK(ctx, ngrid_sim_load_scene(sim, scene, 41 + n + r));
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    } else {
        ngt_dense_positions(n, dims, ngt_radius(sim), 4.0, 43 + n + r, pos);
    }
    const float vmax = 0.01f;
    small_velocities(47 + n, n, dims, vmax, vel);
    /* The uniform grid and brute force first (they agree with each other and
     * the CPU), then the neighborhood grid on the same state. */
    exact_case c = {what, n, dims, vmax, 2};
    check_exact(ctx, sim, &c, pos, vel);
    method_run bf = run_alloc(n, dims), ng = run_alloc(n, dims);
    run_method(ctx, sim, n, NGRID_METHOD_BRUTE_FORCE, pos, vel, &bf);
    run_method(ctx, sim, n, NGRID_METHOD_NEIGHBORHOOD_GRID, pos, vel, &ng);
    expect_same_counts(what, "neighborhood grid", ng.counts, "brute force", bf.counts, n);
    double recall = -1.0;
    NGT_OK(ctx, ngrid_sim_measure(sim, NGRID_METRIC_CONTACT_RECALL, &recall));
    if (recall != 1.0) fail_msg("%s: CONTACT_RECALL %.17g, expected exactly 1", what, recall);
    if (!(ng.force_error >= 0.0 && ng.force_error < FORCE_TOL)) {
        fail_msg("%s: FORCE_ERROR %.9g, expected below %g", what, ng.force_error, FORCE_TOL);
    }
    run_free(&bf);
    run_free(&ng);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_full_window(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const int scenes[] = {0, NGRID_SCENE_PAPER, NGRID_SCENE_CLUSTERED};
    for (size_t s = 0; s < sizeof scenes / sizeof scenes[0]; s++) {
        check_full_window(ctx, 512, 3, 7, scenes[s]); /* 8x8x8 */
        check_full_window(ctx, 500, 3, 8, scenes[s]); /* 8x8x8 with sentinels */
        check_full_window(ctx, 64, 2, 7, scenes[s]);  /* 8x8 */
        check_full_window(ctx, 60, 2, 8, scenes[s]);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_scene), cmocka_unit_test(test_clustered_scene),
        cmocka_unit_test(test_paper_scene),  cmocka_unit_test(test_one_cell),
        cmocka_unit_test(test_outside_box),  cmocka_unit_test(test_grown_cells),
        cmocka_unit_test(test_box_shape),    cmocka_unit_test(test_full_window),
    };
    return cmocka_run_group_tests_name("hash", tests, ngt_group_setup, ngt_group_teardown);
}
