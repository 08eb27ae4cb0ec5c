/* test_skip: "skip what a scene doesn't need" must not change the results.
 * - Specialized kernels (NGRID_PARAM_SPECIALIZE = 1) and the generic ones give
 *   the same bits after 50 steps, for every feature set (each feature off in
 *   turn, all off, box shape, each integrator, the incremental sort, another
 *   window radius), 2D and 3D; also for parameter values that round to 0 in
 *   float.
 * - The incremental sort does exactly SORT_PASSES odd-even passes per axis
 *   per step (checked cell by cell against a CPU emulation), so its device
 *   side skip only ever skips passes that would change nothing; under motion
 *   below the particle spacing per step it keeps the lattice sorted; once
 *   motion stops it converges to the sorted state and then stays bitwise
 *   still; after a switch from the full sort it still runs its passes.
 * - write_state (and load_scene) always leave a fully sorted lattice.
 * - Switching kernel variants mid-run keeps the state: bitwise equal to a twin
 *   that never switched; setting a parameter to its current value (VERLET
 *   included) changes nothing.
 * - A state at rest stays bitwise unchanged under the incremental sort. */
#include "test_lattice.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parameter helpers ---- */

typedef struct setting {
    int param; /* NGRID_PARAM_*: 1xx integer, 2xx float */
    double value;
} setting;

static void set_one(ngrid_context *ctx, ngrid_sim *sim, setting s) {
    if (s.param < 200)
        NGT_OK(ctx, ngrid_sim_set_param_i(sim, s.param, (int64_t)s.value));
    else
        NGT_OK(ctx, ngrid_sim_set_param_f(sim, s.param, s.value));
}

/* Applies the settings on the generic variant (no build per intermediate
 * feature set), then selects `specialize`: one kernel build at most. */
static void configure(ngrid_context *ctx, ngrid_sim *sim, const setting *list, size_t count,
                      int specialize) {
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SPECIALIZE, 0));
    for (size_t i = 0; i < count; i++)
        set_one(ctx, sim, list[i]);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SPECIALIZE, specialize));
}

/* Still particles, no forces at all: the only motion is v*dt. */
static const setting FREE_FLIGHT[] = {
    {NGRID_PARAM_GRAVITY_X, 0.0},  {NGRID_PARAM_GRAVITY_Y, 0.0},       {NGRID_PARAM_GRAVITY_Z, 0.0},
    {NGRID_PARAM_SPRING, 0.0},     {NGRID_PARAM_DAMPING, 0.0},         {NGRID_PARAM_SHEAR, 0.0},
    {NGRID_PARAM_ATTRACTION, 0.0}, {NGRID_PARAM_COLLIDER_RADIUS, 0.0},
};
#define FREE_FLIGHT_COUNT (sizeof FREE_FLIGHT / sizeof FREE_FLIGHT[0])

static void free_flight(ngrid_context *ctx, ngrid_sim *sim, int passes) {
    setting sort[2] = {{NGRID_PARAM_SORT, NGRID_SORT_INCREMENTAL},
                       {NGRID_PARAM_SORT_PASSES, passes}};
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SPECIALIZE, 0));
    for (size_t i = 0; i < FREE_FLIGHT_COUNT; i++)
        set_one(ctx, sim, FREE_FLIGHT[i]);
    configure(ctx, sim, sort, 2, 1);
}

/* ---- state helpers ---- */

typedef struct snapshot {
    float *pos, *vel;
    uint32_t *counts;
    ngt_lattice lattice;
} snapshot;

static snapshot take_snapshot(ngrid_context *ctx, ngrid_sim *sim) {
    snapshot s;
    const size_t k = (size_t)sim->particle_count * sim->dims;
    s.pos = ngt_alloc(sizeof(float) * k);
    s.vel = ngt_alloc(sizeof(float) * k);
    s.counts = ngt_alloc(sizeof(uint32_t) * sim->particle_count);
    NGT_OK(ctx, ngrid_sim_read_state(sim, s.pos, s.vel, sim->particle_count));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, s.counts, sim->particle_count));
    s.lattice = ngt_read_lattice(ctx, sim);
    return s;
}

static void free_snapshot(snapshot *s) {
    free(s->pos);
    free(s->vel);
    free(s->counts);
    ngt_free_lattice(&s->lattice);
}

/* Fails unless a and b hold the same bits: id-order state, contact counts and
 * the raw lattice (same arrangement, same records). */
static void expect_same_bits(const snapshot *a, const snapshot *b, const char *what) {
    const ngt_lattice *la = &a->lattice, *lb = &b->lattice;
    const size_t k = (size_t)la->n * la->dims;
    for (size_t i = 0; i < k; i++) {
        if (memcmp(&a->pos[i], &b->pos[i], sizeof(float)) ||
            memcmp(&a->vel[i], &b->vel[i], sizeof(float))) {
            fail_msg("%s: id %zu axis %zu: pos %.9g vs %.9g, vel %.9g vs %.9g", what, i / la->dims,
                     i % la->dims, (double)a->pos[i], (double)b->pos[i], (double)a->vel[i],
                     (double)b->vel[i]);
        }
    }
    for (uint32_t i = 0; i < la->n; i++) {
        if (a->counts[i] != b->counts[i])
            fail_msg("%s: id %u: %u vs %u contacts", what, (unsigned)i, (unsigned)a->counts[i],
                     (unsigned)b->counts[i]);
    }
    if (memcmp(la->pos4, lb->pos4, sizeof(float) * 4 * la->cells) ||
        memcmp(la->vel4, lb->vel4, sizeof(float) * 4 * la->cells)) {
        for (uint32_t c = 0; c < la->cells; c++) {
            if (memcmp(&la->pos4[4 * (size_t)c], &lb->pos4[4 * (size_t)c], 4 * sizeof(float)) ||
                memcmp(&la->vel4[4 * (size_t)c], &lb->vel4[4 * (size_t)c], 4 * sizeof(float)))
                fail_msg("%s: lattice cell %u holds id %u vs id %u (or other bits)", what,
                         (unsigned)c, (unsigned)ngt_cell_id(la, c), (unsigned)ngt_cell_id(lb, c));
        }
    }
}

static int same_state(const snapshot *a, const snapshot *b) {
    const size_t k = (size_t)a->lattice.n * a->lattice.dims;
    return memcmp(a->pos, b->pos, sizeof(float) * k) == 0 &&
           memcmp(a->vel, b->vel, sizeof(float) * k) == 0;
}

/* A dense cube (about 3 contacts per particle) towards the +corner of the
 * box [-1, 1], velocities up to vmax per axis: in 50 steps of 0.5 it reaches
 * the walls, so contacts, walls, the collider and the speed clamp all act. */
static void busy_state(uint32_t n, uint32_t dims, float radius, float vmax, uint64_t seed,
                       float *pos, float *vel) {
    const size_t k = (size_t)n * dims;
    uint64_t s = seed;
    ngt_dense_positions(n, dims, radius, 3.0, seed, pos);
    for (size_t i = 0; i < k; i++) {
        pos[i] += 0.6f;
        vel[i] = ngt_uniform(&s, -vmax, vmax);
    }
}

/* ---- specialized vs generic ---- */

typedef struct feature_set {
    const char *name;
    setting change[10];
    size_t count;
    int physics; /* 1: changes the trajectory (0: the incremental sort may find the same) */
} feature_set;

/* Every feature on: gravity on all axes, walls, a collider inside the cube,
 * damping, shear, attraction, global damping, the speed clamp. */
static void base_settings(float radius, setting *out, size_t *count) {
    const double centre = 0.6; /* inside busy_state's cube, 2D and 3D */
    const setting base[] = {
        {NGRID_PARAM_GRAVITY_X, 0.0002},
        {NGRID_PARAM_GRAVITY_Y, -0.0005},
        {NGRID_PARAM_GRAVITY_Z, 0.0001},
        {NGRID_PARAM_WALLS, 1},
        {NGRID_PARAM_COLLIDER_X, centre},
        {NGRID_PARAM_COLLIDER_Y, centre},
        {NGRID_PARAM_COLLIDER_Z, centre},
        {NGRID_PARAM_COLLIDER_RADIUS, 4.0 * radius},
        {NGRID_PARAM_SPRING, 0.5},
        {NGRID_PARAM_DAMPING, 0.02},
        {NGRID_PARAM_SHEAR, 0.1},
        {NGRID_PARAM_ATTRACTION, 0.01},
        {NGRID_PARAM_GLOBAL_DAMPING, 0.995},
        {NGRID_PARAM_MAX_SPEED, 0.02},
    };
    *count = sizeof base / sizeof base[0];
    memcpy(out, base, sizeof base);
}

static const feature_set FEATURE_SETS[] = {
    {"all on", {{0, 0}}, 0, 1},
    {"no gravity",
     {{NGRID_PARAM_GRAVITY_X, 0}, {NGRID_PARAM_GRAVITY_Y, 0}, {NGRID_PARAM_GRAVITY_Z, 0}},
     3,
     1},
    {"no walls", {{NGRID_PARAM_WALLS, 0}}, 1, 1},
    {"no collider", {{NGRID_PARAM_COLLIDER_RADIUS, 0}}, 1, 1},
    {"no damping", {{NGRID_PARAM_DAMPING, 0}}, 1, 1},
    {"no shear", {{NGRID_PARAM_SHEAR, 0}}, 1, 1},
    {"no attraction", {{NGRID_PARAM_ATTRACTION, 0}}, 1, 1},
    {"no global damping", {{NGRID_PARAM_GLOBAL_DAMPING, 1}}, 1, 1},
    {"no speed clamp", {{NGRID_PARAM_MAX_SPEED, 0}}, 1, 1},
    {"all off",
     {{NGRID_PARAM_GRAVITY_X, 0},
      {NGRID_PARAM_GRAVITY_Y, 0},
      {NGRID_PARAM_GRAVITY_Z, 0},
      {NGRID_PARAM_WALLS, 0},
      {NGRID_PARAM_COLLIDER_RADIUS, 0},
      {NGRID_PARAM_DAMPING, 0},
      {NGRID_PARAM_SHEAR, 0},
      {NGRID_PARAM_ATTRACTION, 0},
      {NGRID_PARAM_GLOBAL_DAMPING, 1},
      {NGRID_PARAM_MAX_SPEED, 0}},
     10,
     1},
    {"box shape", {{NGRID_PARAM_SHAPE, NGRID_SHAPE_BOX}}, 1, 1},
    {"symplectic euler", {{NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_SYMPLECTIC_EULER}}, 1, 1},
    {"verlet", {{NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_VERLET}}, 1, 1},
    {"incremental sort",
     {{NGRID_PARAM_SORT, NGRID_SORT_INCREMENTAL}, {NGRID_PARAM_SORT_PASSES, 2}},
     2,
     0},
    {"window radius 3", {{NGRID_PARAM_NG_RADIUS, 3}}, 1, 1},
};
#define FEATURE_SET_COUNT (sizeof FEATURE_SETS / sizeof FEATURE_SETS[0])

/* 50 steps of one feature set with SPECIALIZE = specialize. */
static snapshot run_feature_set(ngrid_context *ctx, uint32_t n, uint32_t dims,
                                const feature_set *fs, int specialize) {
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    const float radius = ngt_radius(sim);
    const size_t k = (size_t)n * dims;
    setting list[32];
    size_t count = 0;
    base_settings(radius, list, &count);
    for (size_t i = 0; i < fs->count; i++)
        list[count++] = fs->change[i];
    configure(ctx, sim, list, count, specialize);
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    busy_state(n, dims, radius, 0.02f, 500 + dims, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 50));
    snapshot s = take_snapshot(ctx, sim);
    if (!ngt_all_finite(s.pos, k) || !ngt_all_finite(s.vel, k))
        fail_msg("dims %u, %s, specialize %d: non-finite state", (unsigned)dims, fs->name,
                 specialize);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
    return s;
}

static void check_specialize(ngrid_context *ctx, uint32_t dims) {
    const uint32_t n = 2048;
    snapshot base = {0};
    for (size_t f = 0; f < FEATURE_SET_COUNT; f++) {
        const feature_set *fs = &FEATURE_SETS[f];
        char what[128];
        snprintf(what, sizeof what, "dims %u, %s: specialized vs generic after 50 steps",
                 (unsigned)dims, fs->name);
        snapshot spec = run_feature_set(ctx, n, dims, fs, 1);
        snapshot gen = run_feature_set(ctx, n, dims, fs, 0);
        expect_same_bits(&spec, &gen, what);
        uint64_t contacts = ngt_sum_counts(spec.counts, n);
        print_message("dims %u, %-18s bitwise equal (%llu contact ends in the last step)\n",
                      (unsigned)dims, fs->name, (unsigned long long)contacts);
        /* Each toggle must matter in this scene, or the case proves nothing. */
        if (f == 0) {
            if (contacts == 0) fail_msg("dims %u: the base scene has no contacts", (unsigned)dims);
            base = spec;
        } else {
            if (fs->physics && same_state(&base, &spec))
                fail_msg("dims %u, %s: same state as with every feature on: the feature did "
                         "not act in this scene",
                         (unsigned)dims, fs->name);
            free_snapshot(&spec);
        }
        free_snapshot(&gen);
    }
    free_snapshot(&base);
}

/* Each test builds ~30 variants; a context of its own keeps the shared
 * context's variant cache (NGRIDI_VARIANT_CACHE_CAP) for the other tests. */
static void with_own_context(void (*body)(ngrid_context *, uint32_t), uint32_t dims) {
    ngrid_context *ctx = NULL;
    int status = ngrid_context_create(NULL, &ctx);
    if (status != NGRID_OK) {
        fail_msg("ngrid_context_create: %s: %s", ngrid_status_string(status),
                 ngrid_context_errmsg(ctx));
    }
    body(ctx, dims);
    ngrid_context_destroy(ctx);
}

static void test_specialize_3d(void **state) {
    (void)ngt_ctx(state);
    with_own_context(check_specialize, 3);
}

static void test_specialize_2d(void **state) {
    (void)ngt_ctx(state);
    with_own_context(check_specialize, 2);
}

/* A feature counts as on when its double parameter is non-zero, but the
 * kernels see the float: a value that rounds to 0 in float must not turn the
 * specialized path into something the generic one does not do. */
static void test_specialize_float_underflow(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 512, dims = 3;
    const setting tiny[][1] = {{{NGRID_PARAM_MAX_SPEED, 1e-50}},
                               {{NGRID_PARAM_COLLIDER_RADIUS, 1e-50}}};
    const char *names[] = {"MAX_SPEED = 1e-50", "COLLIDER_RADIUS = 1e-50"};
    int failed = 0;
    for (size_t t = 0; t < 2; t++) {
        snapshot s[2];
        for (int spec = 0; spec <= 1; spec++) {
            ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
            const size_t k = (size_t)n * dims;
            float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
            setting list[4] = {{NGRID_PARAM_COLLIDER_X, 0.6},
                               {NGRID_PARAM_COLLIDER_Y, 0.6},
                               {NGRID_PARAM_COLLIDER_Z, 0.6},
                               tiny[t][0]};
            configure(ctx, sim, list, 4, spec);
            busy_state(n, dims, ngt_radius(sim), 0.02f, 77, pos, vel);
            /* Someone sits on the collider's centre. */
            pos[0] = pos[1] = pos[2] = 0.6f;
            NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
            NGT_OK(ctx, ngrid_sim_step(sim, 5));
            s[spec] = take_snapshot(ctx, sim);
            free(pos);
            free(vel);
            ngrid_sim_destroy(sim);
        }
        if (!same_state(&s[0], &s[1])) {
            const float *a = s[1].vel, *b = s[0].vel;
            print_error("%s: specialized and generic paths differ after 5 steps (id 0 velocity "
                        "specialized (%.9g, %.9g, %.9g), generic (%.9g, %.9g, %.9g))\n",
                        names[t], (double)a[0], (double)a[1], (double)a[2], (double)b[0],
                        (double)b[1], (double)b[2]);
            failed++;
        }
        free_snapshot(&s[0]);
        free_snapshot(&s[1]);
    }
    if (failed)
        fail_msg("%d parameter value(s) rounding to 0 in float split the two paths", failed);
}

/* ---- the incremental sort, emulated on the CPU ---- */

/* (coordinate, id) order of cl/ngrid_sort.cl's sort_key, on finite and +inf
 * coordinates (-0 and +0 compare equal, as the kernel's + 0.0f makes them). */
static int key_greater(const float *pos4, uint32_t ca, uint32_t cb, uint32_t axis) {
    float a = pos4[4 * (size_t)ca + axis], b = pos4[4 * (size_t)cb + axis];
    if (a != b) return a > b;
    uint32_t ia, ib;
    memcpy(&ia, &pos4[4 * (size_t)ca + 3], sizeof ia);
    memcpy(&ib, &pos4[4 * (size_t)cb + 3], sizeof ib);
    return ia > ib;
}

static void swap4(float *v, uint32_t a, uint32_t b) {
    float t[4];
    memcpy(t, &v[4 * (size_t)a], sizeof t);
    memcpy(&v[4 * (size_t)a], &v[4 * (size_t)b], sizeof t);
    memcpy(&v[4 * (size_t)b], t, sizeof t);
}

/* `passes` odd-even transposition passes (even pairs, then odd pairs) over
 * every line of every axis, x first: what one incremental organize does.
 * Returns the number of swaps. */
static uint64_t emulate_passes(ngt_lattice *l, uint32_t passes) {
    const uint32_t stride[3] = {1, l->shape[0], l->shape[0] * l->shape[1]};
    uint64_t swaps = 0;
    for (uint32_t axis = 0; axis < l->dims; axis++) {
        const uint32_t len = l->shape[axis];
        for (uint32_t c = 0; c < l->cells; c++) {
            if ((c / stride[axis]) % len != 0) continue; /* c is the first cell of a line */
            for (uint32_t p = 0; p < passes; p++) {
                for (uint32_t parity = 0; parity < 2; parity++) {
                    for (uint32_t a = parity; a + 1 < len; a += 2) {
                        uint32_t ca = c + a * stride[axis], cb = ca + stride[axis];
                        if (key_greater(l->pos4, ca, cb, axis)) {
                            swap4(l->pos4, ca, cb);
                            swap4(l->vel4, ca, cb);
                            swaps++;
                        }
                    }
                }
            }
        }
    }
    return swaps;
}

/* Out-of-order neighbour pairs over every axis (0 = sorted). */
static uint64_t disorder(const ngt_lattice *l) {
    const uint32_t stride[3] = {1, l->shape[0], l->shape[0] * l->shape[1]};
    uint64_t bad = 0;
    for (uint32_t axis = 0; axis < l->dims; axis++) {
        for (uint32_t c = 0; c < l->cells; c++) {
            if ((c / stride[axis]) % l->shape[axis] + 1 >= l->shape[axis]) continue;
            bad += (uint64_t)key_greater(l->pos4, c, c + stride[axis], axis);
        }
    }
    return bad;
}

/* One step with the lattice checked against the emulation: the arrangement
 * the step's organize left (the lattice after the step: integration moves
 * particles, not records) must be the previous lattice after `passes` passes
 * on the positions the step started from. Returns the emulated swaps; *before
 * receives the positions the step started from (id order) when not NULL. */
static uint64_t step_emulated(ngrid_context *ctx, ngrid_sim *sim, uint32_t passes, const char *what,
                              int step, float *before) {
    ngt_lattice expected = ngt_read_lattice(ctx, sim);
    if (before) NGT_OK(ctx, ngrid_sim_read_state(sim, before, NULL, sim->particle_count));
    uint64_t swaps = emulate_passes(&expected, passes);
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    ngt_lattice got = ngt_read_lattice(ctx, sim);
    for (uint32_t c = 0; c < got.cells; c++) {
        uint32_t want = ngt_cell_id(&expected, c), have = ngt_cell_id(&got, c);
        if (want != have) {
            fail_msg("%s, step %d: cell %u holds id %u, the emulated passes (%llu swaps) put "
                     "id %u there",
                     what, step, (unsigned)c, (unsigned)have, (unsigned long long)swaps,
                     (unsigned)want);
        }
    }
    ngt_free_lattice(&expected);
    ngt_free_lattice(&got);
    return swaps;
}

/* Positions in bands: row (y, z) of the lattice holds band (y, z), whose y
 * (and z) stay inside the band whatever the motion; x is uniform random.
 * Particle c starts in cell c (ngrid_place), i.e. in its band's row, so the
 * sorted state has every row = one band, sorted by x. Velocities: x up to
 * vx, y and z up to vyz. */
static void banded_state(uint32_t dims, const uint32_t shape[3], float vx, float vyz, uint64_t seed,
                         float *pos, float *vel) {
    const uint32_t lx = shape[0], ly = shape[1], lz = shape[2];
    const uint32_t n = lx * ly * lz;
    uint64_t s = seed;
    for (uint32_t c = 0; c < n; c++) {
        float *p = &pos[(size_t)c * dims], *v = &vel[(size_t)c * dims];
        uint32_t band[2] = {(c / lx) % ly, c / (lx * ly)};
        uint32_t bands[2] = {ly, lz};
        p[0] = ngt_uniform(&s, -0.9f, 0.9f);
        v[0] = ngt_uniform(&s, -vx, vx);
        for (uint32_t a = 1; a < dims; a++) {
            float pitch = 1.8f / (float)bands[a - 1];
            float centre = -0.9f + pitch * ((float)band[a - 1] + 0.5f);
            p[a] = centre + ngt_uniform(&s, -0.1f, 0.1f) * pitch;
            v[a] = ngt_uniform(&s, -vyz, vyz);
        }
    }
}

/* Motion below the particle spacing per step keeps the lattice sorted.
 * Rows are bands (see banded_state), so only crossings along x break the
 * order, and the y/z order holds by construction (band drift over the run
 * stays under 0.3 of a band pitch): the x passes alone must repair it. Per
 * step |vx*dt| <= 0.1 of the mean x spacing. x is uniform random, so close
 * triples exist and two crossings can overlap: one pass (one even + one odd
 * phase) fixes only non-overlapping adjacent inversions, so SORT_PASSES 1
 * leaves a few (measured: 1-3 pairs on some steps, of ~2000); SORT_PASSES 2
 * and 3 must leave none after every step, which is what is asserted. Passes
 * 1 is held to <= n/200 out-of-order pairs per step. The check uses the
 * positions the step's gather saw. */
static void check_small_motion(ngrid_context *ctx, uint32_t dims, uint32_t passes) {
    const int steps = 40;
    const float dt = 0.5f;
    uint32_t shape[3];
    const uint32_t n = 2048;
    ngt_expected_shape(n, dims, shape);
    const size_t k = (size_t)n * dims;
    char what[96];
    snprintf(what, sizeof what, "small motion, dims %u, passes %u", (unsigned)dims,
             (unsigned)passes);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    /* The cubic lattice: no recall check re-places it between the passes. */
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_LATTICE, NGRID_LATTICE_CUBIC));
    free_flight(ctx, sim, (int)passes);
    float spacing = 1.8f / (float)shape[0];
    /* The narrower band: more cells along y than z (16x16x8 in 3D). */
    float band_pitch = 1.8f / (float)shape[1];
    float vx = 0.1f * spacing / dt, vyz = 0.3f * band_pitch / (dt * (float)steps);
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    float *before = ngt_alloc(sizeof(float) * k);
    banded_state(dims, shape, vx, vyz, 40 + dims + passes, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    ngt_lattice start = ngt_read_lattice(ctx, sim);
    ngt_check_sorted(&start, pos, what);
    uint64_t swaps = 0, worst = 0;
    for (int s = 1; s <= steps; s++) {
        swaps += step_emulated(ctx, sim, passes, what, s, before);
        ngt_lattice l = ngt_read_lattice(ctx, sim);
        ngt_lattice_set_positions(&l, before);
        char at[128];
        snprintf(at, sizeof at, "%s, after step %d", what, s);
        ngt_check_permutation(&l, before, at);
        uint64_t bad = disorder(&l);
        worst = bad > worst ? bad : worst;
        if (passes >= 2) ngt_check_order(&l, at);
        if (bad > n / 200)
            fail_msg("%s: %llu out-of-order neighbour pairs", at, (unsigned long long)bad);
        ngt_free_lattice(&l);
    }
    /* Meaningful only if the passes did the work: without them, the start
     * arrangement would be out of order by now. */
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    ngt_lattice_set_positions(&start, pos);
    uint64_t stale = disorder(&start);
    print_message("%s: at most %llu out-of-order pairs after each of %d steps; %llu swaps by "
                  "the passes; the start arrangement would have %llu\n",
                  what, (unsigned long long)worst, steps, (unsigned long long)swaps,
                  (unsigned long long)stale);
    if (swaps < 100 || stale == 0)
        fail_msg("%s: only %llu swaps, %llu stale pairs: the motion tested nothing", what,
                 (unsigned long long)swaps, (unsigned long long)stale);
    ngt_free_lattice(&start);
    free(pos);
    free(vel);
    free(before);
    ngrid_sim_destroy(sim);
}

static void test_incremental_small_motion(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_small_motion(ctx, 2, 2);
    check_small_motion(ctx, 3, 2);
    check_small_motion(ctx, 2, 3);
    check_small_motion(ctx, 3, 3);
    check_small_motion(ctx, 2, 1);
    check_small_motion(ctx, 3, 1);
}

/* Any motion (a random state, where swaps on one axis break another's order):
 * every step does exactly the emulated passes, skipped or not; once motion
 * stops (GLOBAL_DAMPING 0 zeroes every velocity) the passes converge to the
 * sorted state, and from then on the lattice stays bitwise still. */
static void check_exact_passes(ngrid_context *ctx, uint32_t n, uint32_t dims, uint32_t passes) {
    const size_t k = (size_t)n * dims;
    char what[96];
    snprintf(what, sizeof what, "random state, n %u, dims %u, passes %u", (unsigned)n,
             (unsigned)dims, (unsigned)passes);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    free_flight(ctx, sim, (int)passes);
    uint32_t shape[3];
    ngt_expected_shape(n, dims, shape);
    float spacing = 1.8f / powf((float)n, 1.0f / (float)dims);
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    ngt_random_state(7 * n + dims + passes, n, dims, -0.9f, 0.9f, 0.2f * spacing / 0.5f, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    uint64_t moving_swaps = 0;
    int s = 1;
    for (; s <= 20; s++)
        moving_swaps += step_emulated(ctx, sim, passes, what, s, NULL);
    if (moving_swaps == 0) fail_msg("%s: no swaps under motion: the case tests nothing", what);

    /* Stop: the next step zeroes the velocities and moves nobody. */
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_GLOBAL_DAMPING, 0.0));
    int converged_at = 0;
    for (; s <= 220 && !converged_at; s++) {
        if (step_emulated(ctx, sim, passes, what, s, NULL) == 0) converged_at = s;
    }
    if (!converged_at) fail_msg("%s: still swapping 200 steps after motion stopped", what);
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, n));
    ngt_check_sorted(&l, pos, what);
    for (size_t i = 0; i < k; i++) {
        if (vel[i] != 0.0f)
            fail_msg("%s: velocity %g after GLOBAL_DAMPING 0", what, (double)vel[i]);
    }
    /* At rest and sorted: steps leave every bit of the lattice alone. */
    NGT_OK(ctx, ngrid_sim_step(sim, 5));
    ngt_lattice after = ngt_read_lattice(ctx, sim);
    if (memcmp(l.pos4, after.pos4, sizeof(float) * 4 * l.cells) ||
        memcmp(l.vel4, after.vel4, sizeof(float) * 4 * l.cells))
        fail_msg("%s: the lattice changed at rest", what);
    print_message("%s: %llu swaps in 20 moving steps; sorted %d steps after stopping\n", what,
                  (unsigned long long)moving_swaps, converged_at - 21);
    ngt_free_lattice(&l);
    ngt_free_lattice(&after);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_incremental_exact_passes(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_exact_passes(ctx, 2048, 3, 1);
    check_exact_passes(ctx, 2048, 2, 1);
    check_exact_passes(ctx, 1000, 3, 2); /* with sentinels */
    check_exact_passes(ctx, 3000, 2, 3);
}

/* The skip must also hold when the sort switches to incremental mid-run: the
 * full sort's steps moved particles since the last sort, so the first
 * incremental step has work to do. */
static void test_incremental_after_full(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const uint32_t n = 2048, dims = 3;
    const size_t k = (size_t)n * dims;
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    free_flight(ctx, sim, 1);
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SORT, NGRID_SORT_FULL));
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    ngt_random_state(4242, n, dims, -0.9f, 0.9f, 0.02f, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_step(sim, 5));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_SORT, NGRID_SORT_INCREMENTAL));
    uint64_t swaps = 0;
    for (int s = 1; s <= 3; s++)
        swaps += step_emulated(ctx, sim, 1, "full sort for 5 steps, then incremental", s, NULL);
    assert_true(swaps > 0);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

/* ---- write_state and load_scene sort fully ---- */

static void check_write_sorts(ngrid_context *ctx, uint32_t n, uint32_t dims) {
    const size_t k = (size_t)n * dims;
    char what[96];
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    free_flight(ctx, sim, 1);
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    /* A shuffled state: odd-even passes would need Theta(n) steps for it. */
    ngt_random_state(900 + n + dims, n, dims, -0.95f, 0.95f, 0.01f, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    ngt_lattice l = ngt_read_lattice(ctx, sim);
    snprintf(what, sizeof what, "n %u dims %u: right after write_state", (unsigned)n,
             (unsigned)dims);
    ngt_check_sorted(&l, pos, what);
    ngt_free_lattice(&l);

    /* Mid-run, after incremental steps, another shuffled state. */
    NGT_OK(ctx, ngrid_sim_step(sim, 7));
    ngt_random_state(901 + n + dims, n, dims, -0.95f, 0.95f, 0.01f, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    l = ngt_read_lattice(ctx, sim);
    snprintf(what, sizeof what, "n %u dims %u: write_state after 7 incremental steps", (unsigned)n,
             (unsigned)dims);
    ngt_check_sorted(&l, pos, what);
    ngt_free_lattice(&l);

    /* A scene load sorts too. */
    NGT_OK(ctx, ngrid_sim_step(sim, 3));
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_RANDOM, 5));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    l = ngt_read_lattice(ctx, sim);
    snprintf(what, sizeof what, "n %u dims %u: load_scene RANDOM", (unsigned)n, (unsigned)dims);
    ngt_check_sorted(&l, pos, what);
    ngt_free_lattice(&l);
    free(pos);
    free(vel);
    ngrid_sim_destroy(sim);
}

static void test_write_state_sorts_fully(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_write_sorts(ctx, 2048, 3);
    check_write_sorts(ctx, 2048, 2);
    check_write_sorts(ctx, 1000, 3);
    check_write_sorts(ctx, 3000, 2);
}

/* ---- switching variants mid-run ---- */

/* Two sims on the same state; `a` switches variants, `b` never does. */
typedef struct twins {
    ngrid_sim *a, *b;
    uint32_t n, dims;
} twins;

static twins make_twins(ngrid_context *ctx, uint32_t n, uint32_t dims, const setting *list,
                        size_t count) {
    twins t = {ngt_sim_create(ctx, n, dims), ngt_sim_create(ctx, n, dims), n, dims};
    const size_t k = (size_t)n * dims;
    float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
    const float radius = ngt_radius(t.a);
    setting all[16];
    size_t m = 0;
    const setting collider[] = {{NGRID_PARAM_COLLIDER_X, 0.6},
                                {NGRID_PARAM_COLLIDER_Y, 0.6},
                                {NGRID_PARAM_COLLIDER_Z, 0.6},
                                {NGRID_PARAM_COLLIDER_RADIUS, 4.0 * radius}};
    for (size_t i = 0; i < 4; i++)
        all[m++] = collider[i];
    for (size_t i = 0; i < count; i++)
        all[m++] = list[i];
    configure(ctx, t.a, all, m, 1);
    configure(ctx, t.b, all, m, 1);
    busy_state(n, dims, radius, 0.02f, 31 + dims, pos, vel);
    NGT_OK(ctx, ngrid_sim_write_state(t.a, pos, vel, n));
    NGT_OK(ctx, ngrid_sim_write_state(t.b, pos, vel, n));
    free(pos);
    free(vel);
    return t;
}

static void expect_twins_equal(ngrid_context *ctx, twins *t, const char *what) {
    snapshot a = take_snapshot(ctx, t->a), b = take_snapshot(ctx, t->b);
    expect_same_bits(&a, &b, what);
    free_snapshot(&a);
    free_snapshot(&b);
}

static void free_twins(twins *t) {
    ngrid_sim_destroy(t->a);
    ngrid_sim_destroy(t->b);
}

/* Parameters toggled away and back between steps, and the generic path for
 * a stretch of the run. */
static void check_switching(ngrid_context *ctx, uint32_t dims, const setting *list, size_t count,
                            const char *name) {
    const uint32_t n = 2048;
    char what[160];
    twins t = make_twins(ctx, n, dims, list, count);
    double radius = 0.0, gravity = 0.0;
    NGT_OK(ctx, ngrid_sim_get_param_f(t.a, NGRID_PARAM_COLLIDER_RADIUS, &radius));
    NGT_OK(ctx, ngrid_sim_get_param_f(t.a, NGRID_PARAM_GRAVITY_Y, &gravity));
    const setting away[] = {
        {NGRID_PARAM_GRAVITY_Y, 0.0},       {NGRID_PARAM_WALLS, 0},
        {NGRID_PARAM_COLLIDER_RADIUS, 0.0}, {NGRID_PARAM_SHAPE, NGRID_SHAPE_BOX},
        {NGRID_PARAM_DAMPING, 0.0},         {NGRID_PARAM_NG_RADIUS, 3},
        {NGRID_PARAM_SPECIALIZE, 0},        {NGRID_PARAM_METHOD, NGRID_METHOD_UNIFORM_GRID},
    };
    const setting back[] = {
        {NGRID_PARAM_GRAVITY_Y, gravity},      {NGRID_PARAM_WALLS, 1},
        {NGRID_PARAM_COLLIDER_RADIUS, radius}, {NGRID_PARAM_SHAPE, NGRID_SHAPE_SPHERE},
        {NGRID_PARAM_DAMPING, 0.02},           {NGRID_PARAM_NG_RADIUS, 2},
        {NGRID_PARAM_SPECIALIZE, 1},           {NGRID_PARAM_METHOD, NGRID_METHOD_NEIGHBORHOOD_GRID},
    };
    NGT_OK(ctx, ngrid_sim_step(t.a, 20));
    NGT_OK(ctx, ngrid_sim_step(t.b, 20));
    for (size_t i = 0; i < sizeof away / sizeof away[0]; i++) {
        set_one(ctx, t.a, away[i]);
        set_one(ctx, t.a, back[i]);
        snprintf(what, sizeof what, "dims %u, %s: parameter %d away and back after 20 steps",
                 (unsigned)dims, name, away[i].param);
        expect_twins_equal(ctx, &t, what);
    }
    /* All away at once, then all back. */
    for (size_t i = 0; i < sizeof away / sizeof away[0]; i++)
        set_one(ctx, t.a, away[i]);
    for (size_t i = 0; i < sizeof back / sizeof back[0]; i++)
        set_one(ctx, t.a, back[i]);
    NGT_OK(ctx, ngrid_sim_step(t.a, 5));
    NGT_OK(ctx, ngrid_sim_step(t.b, 5));
    snprintf(what, sizeof what, "dims %u, %s: every toggle away and back, 5 steps", (unsigned)dims,
             name);
    expect_twins_equal(ctx, &t, what);
    /* A stretch on the generic kernels, then back. */
    NGT_OK(ctx, ngrid_sim_set_param_i(t.a, NGRID_PARAM_SPECIALIZE, 0));
    NGT_OK(ctx, ngrid_sim_step(t.a, 10));
    NGT_OK(ctx, ngrid_sim_set_param_i(t.a, NGRID_PARAM_SPECIALIZE, 1));
    NGT_OK(ctx, ngrid_sim_step(t.a, 10));
    NGT_OK(ctx, ngrid_sim_step(t.b, 20));
    snprintf(what, sizeof what, "dims %u, %s: 10 generic steps mid-run", (unsigned)dims, name);
    expect_twins_equal(ctx, &t, what);
    print_message("dims %u, %s: switching twin bitwise equal to the twin that never switched\n",
                  (unsigned)dims, name);
    free_twins(&t);
}

static void test_switch_keeps_state(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const setting incremental[] = {{NGRID_PARAM_SORT, NGRID_SORT_INCREMENTAL},
                                   {NGRID_PARAM_SORT_PASSES, 2}};
    const setting symplectic[] = {{NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_SYMPLECTIC_EULER}};
    check_switching(ctx, 3, NULL, 0, "defaults");
    check_switching(ctx, 2, NULL, 0, "defaults");
    check_switching(ctx, 3, incremental, 2, "incremental sort");
    check_switching(ctx, 3, symplectic, 1, "symplectic euler");
}

/* Setting a parameter to the value it already has is no switch at all; in
 * particular it must not restart VERLET's leapfrog (a second half kick). */
static void test_switch_same_value(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const setting verlet[] = {{NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_VERLET}};
    twins t = make_twins(ctx, 1024, 3, verlet, 1);
    NGT_OK(ctx, ngrid_sim_step(t.a, 10));
    NGT_OK(ctx, ngrid_sim_step(t.b, 10));
    NGT_OK(ctx, ngrid_sim_set_param_i(t.a, NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_VERLET));
    NGT_OK(ctx, ngrid_sim_step(t.a, 10));
    NGT_OK(ctx, ngrid_sim_step(t.b, 10));
    expect_twins_equal(ctx, &t, "VERLET: INTEGRATOR set to VERLET again after 10 steps");
    free_twins(&t);
}

/* ---- at rest ---- */

static double organize_ms(ngrid_context *ctx, ngrid_sim *sim) {
    double ms = -1.0;
    NGT_OK(ctx, ngrid_sim_phase_ms(sim, NGRID_PHASE_ORGANIZE, &ms));
    return ms;
}

/* No gravity, zero velocity, no contacts: incremental steps leave every bit
 * of the state alone, the contact counts stay zero as a brute-force count
 * says, and the organize phase has nothing to do. */
static void check_rest(ngrid_context *ctx, uint32_t dims) {
    const uint32_t n = 2048;
    const size_t k = (size_t)n * dims;
    char what[64];
    snprintf(what, sizeof what, "at rest, dims %u", (unsigned)dims);
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims), *full = ngt_sim_create(ctx, n, dims);
    const float radius = ngt_radius(sim);
    const setting rest[] = {{NGRID_PARAM_GRAVITY_Y, 0.0},
                            {NGRID_PARAM_SORT, NGRID_SORT_INCREMENTAL}};
    configure(ctx, sim, rest, 2, 1);
    configure(ctx, full, rest, 1, 1);
    /* A jittered grid of pitch 4R: nobody touches anybody. */
    uint32_t side = 1;
    while ((dims == 3 ? side * side * side : side * side) < n)
        side++;
    float *pos = ngt_alloc(sizeof(float) * k);
    uint32_t *counts = ngt_alloc(sizeof(uint32_t) * n), *brute = ngt_alloc(sizeof(uint32_t) * n);
    uint64_t s = 11 + dims;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t cell[3] = {i % side, (i / side) % side, i / (side * side)};
        for (uint32_t a = 0; a < dims; a++)
            pos[(size_t)i * dims + a] =
                -0.9f + 4.0f * radius * ((float)cell[a] + ngt_uniform(&s, -0.1f, 0.1f));
    }
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
    NGT_OK(ctx, ngrid_sim_write_state(full, pos, NULL, n));
    snapshot before = take_snapshot(ctx, sim);
    NGT_OK(ctx, ngrid_sim_step(sim, 100));
    NGT_OK(ctx, ngrid_sim_step(full, 100));
    snapshot after = take_snapshot(ctx, sim);
    expect_same_bits(&before, &after, what);
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, counts, n));
    ngt_brute_counts(pos, n, dims, radius, brute);
    for (uint32_t i = 0; i < n; i++) {
        if (counts[i] != brute[i] || counts[i] != 0)
            fail_msg("%s: id %u: %u contacts, brute force %u", what, (unsigned)i,
                     (unsigned)counts[i], (unsigned)brute[i]);
    }
    print_message("%s: 100 steps, bitwise still; organize %.4f ms (incremental, skipped) vs "
                  "%.4f ms (full sort)\n",
                  what, organize_ms(ctx, sim), organize_ms(ctx, full));
    free_snapshot(&before);
    free_snapshot(&after);
    free(pos);
    free(counts);
    free(brute);
    ngrid_sim_destroy(sim);
    ngrid_sim_destroy(full);
}

static void test_rest_stays_still(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    check_rest(ctx, 3);
    check_rest(ctx, 2);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_specialize_3d),
        cmocka_unit_test(test_specialize_2d),
        cmocka_unit_test(test_specialize_float_underflow),
        cmocka_unit_test(test_incremental_small_motion),
        cmocka_unit_test(test_incremental_exact_passes),
        cmocka_unit_test(test_incremental_after_full),
        cmocka_unit_test(test_write_state_sorts_fully),
        cmocka_unit_test(test_switch_keeps_state),
        cmocka_unit_test(test_switch_same_value),
        cmocka_unit_test(test_rest_stays_still),
    };
    return cmocka_run_group_tests_name("skip", tests, ngt_group_setup, ngt_group_teardown);
}
