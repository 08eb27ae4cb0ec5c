/* Failure paths (issue 9): every way the device or the caller can say no
 * returns the documented status, leaves a message, keeps the caller's state
 * and leaves the context usable:
 * - buffers past the device's memory (the memory-limit hook) give
 *   OUT_OF_MEMORY from sim_create, from the uniform grid's lazy buffers at
 *   the first step and from measure's scratch; a smaller sim still works;
 * - a broken kernel source (NGRID_KERNEL_DIR) gives BUILD with the build log;
 * - an unknown device spec gives NO_DEVICE;
 * - a failed write_state, a rejected parameter or scene leaves the state
 *   bitwise unchanged, down to the next steps;
 * - destroying a sim after a failed call releases every OpenCL object: the
 *   cl_context's reference count, less the program cache's, comes back to
 *   what it was (PoCL retains the context for each buffer and program, and
 *   drops its finished commands' references from a worker thread, so the
 *   count may take a moment).
 * White-box: links ngrid_internal for the hooks and the context's cl_context.
 * NGRID_CL_SOURCE_DIR (from CMake) is the source tree's cl/ directory. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "internal.h"
#include "test_util.h"

#ifndef NGRID_CL_SOURCE_DIR
#error "NGRID_CL_SOURCE_DIR must name the cl/ source directory"
#endif

/* ---- helpers ---- */

/* References to the cl_context beyond the program cache's own (each cached
 * program holds one): buffers and other objects of live sims. */
static long context_refs(ngrid_context *ctx) {
    cl_uint refs = 0;
    cl_int err = clGetContextInfo(ctx->cl, CL_CONTEXT_REFERENCE_COUNT, sizeof refs, &refs, NULL);
    if (err != CL_SUCCESS) fail_msg("clGetContextInfo(CL_CONTEXT_REFERENCE_COUNT) = %d", err);
    return (long)refs - ctx->program_count;
}

/* The context's references come back to `refs`. PoCL drops the references
 * its finished commands hold from a worker thread, after clFinish has
 * returned, so on a loaded machine that can take a moment: wait up to 2 s. */
static void expect_refs_back(ngrid_context *ctx, long refs) {
    long now = context_refs(ctx);
    for (int tries = 0; now != refs && tries < 200; tries++) {
        nanosleep(&(struct timespec){0, 10 * 1000 * 1000}, NULL);
        now = context_refs(ctx);
    }
    assert_int_equal(now, refs);
}

/* A sim of n particles steps, reads back finite values and is destroyed. */
static void expect_working_sim(ngrid_context *ctx, uint32_t n, uint32_t dims) {
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    float *pos = ngt_alloc(sizeof(float) * n * dims);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_RANDOM, 5));
    NGT_OK(ctx, ngrid_sim_step(sim, 3));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    assert_true(ngt_all_finite(pos, (size_t)n * dims));
    free(pos);
    ngrid_sim_destroy(sim);
}

/* Everything observable about a sim: id-order state, raw lattice (order and
 * sentinels), contact counts and every parameter. */
typedef struct snapshot {
    uint32_t n, dims, cells;
    float *pos, *vel, *pos4, *vel4;
    uint32_t *counts;
    int64_t iparam[NGRIDI_IPARAMS];
    double fparam[NGRIDI_FPARAMS];
} snapshot;

static void snapshot_take(ngrid_context *ctx, ngrid_sim *sim, snapshot *s) {
    memset(s, 0, sizeof *s);
    s->n = sim->particle_count;
    s->dims = sim->dims;
    s->cells = sim->cells;
    size_t k = (size_t)s->n * s->dims;
    s->pos = ngt_alloc(sizeof(float) * k);
    s->vel = ngt_alloc(sizeof(float) * k);
    s->pos4 = ngt_alloc(sizeof(float) * 4 * s->cells);
    s->vel4 = ngt_alloc(sizeof(float) * 4 * s->cells);
    s->counts = ngt_alloc(sizeof(uint32_t) * s->n);
    NGT_OK(ctx, ngrid_sim_read_state(sim, s->pos, s->vel, s->n));
    NGT_OK(ctx, ngridi_sim_read_lattice(sim, s->pos4, s->vel4, s->cells));
    NGT_OK(ctx, ngrid_sim_read_contact_counts(sim, s->counts, s->n));
    for (int i = 0; i < NGRIDI_IPARAMS; i++) /* the unassigned values stay 0 */
        if (ngridi_param_kind(100 + i) == 1)
            NGT_OK(ctx, ngrid_sim_get_param_i(sim, 100 + i, &s->iparam[i]));
    for (int i = 0; i < NGRIDI_FPARAMS; i++)
        NGT_OK(ctx, ngrid_sim_get_param_f(sim, 200 + i, &s->fparam[i]));
}

static void snapshot_free(snapshot *s) {
    free(s->pos);
    free(s->vel);
    free(s->pos4);
    free(s->vel4);
    free(s->counts);
}

/* Fails unless the sim still matches the snapshot bit for bit. */
static void snapshot_expect(ngrid_context *ctx, ngrid_sim *sim, const snapshot *s,
                            const char *after) {
    snapshot now;
    snapshot_take(ctx, sim, &now);
    size_t k = (size_t)s->n * s->dims;
    const struct {
        const char *what;
        const void *a, *b;
        size_t bytes;
    } parts[] = {
        {"pos", s->pos, now.pos, sizeof(float) * k},
        {"vel", s->vel, now.vel, sizeof(float) * k},
        {"lattice pos", s->pos4, now.pos4, sizeof(float) * 4 * s->cells},
        {"lattice vel", s->vel4, now.vel4, sizeof(float) * 4 * s->cells},
        {"contact counts", s->counts, now.counts, sizeof(uint32_t) * s->n},
        {"integer parameters", s->iparam, now.iparam, sizeof s->iparam},
        {"float parameters", s->fparam, now.fparam, sizeof s->fparam},
    };
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++) {
        if (memcmp(parts[i].a, parts[i].b, parts[i].bytes) != 0) {
            snapshot_free(&now);
            fail_msg("%s changed after %s", parts[i].what, after);
        }
    }
    snapshot_free(&now);
}

/* FNV-1a of pos, vel and counts: the whole observable result of a run. */
static uint64_t state_hash(ngrid_context *ctx, ngrid_sim *sim) {
    snapshot s;
    snapshot_take(ctx, sim, &s);
    size_t k = (size_t)s.n * s.dims;
    uint64_t h = ngt_fnv1a64(NGT_FNV_OFFSET, s.pos, sizeof(float) * k);
    h = ngt_fnv1a64(h, s.vel, sizeof(float) * k);
    h = ngt_fnv1a64(h, s.counts, sizeof(uint32_t) * s.n);
    snapshot_free(&s);
    return h;
}

/* ---- out of memory ---- */

static void test_out_of_memory_create(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    long refs = context_refs(ctx);
    /* 1 MiB of "device memory": 2^20 particles need far more. */
    ngridi_context_set_memory_limit(ctx, UINT64_C(1) << 20);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        ngrid_sim *sim = (ngrid_sim *)&sim; /* must become NULL */
        NGT_EXPECT(ctx, NGRID_ERR_OUT_OF_MEMORY, ngrid_sim_create(ctx, 1u << 20, dims, &sim));
        assert_null(sim);
        NGT_EXPECT_ERRMSG(ctx);
        assert_non_null(strstr(ngrid_context_errmsg(ctx), "device memory"));
        expect_refs_back(ctx, refs);
        /* A smaller sim fits the same limit and works on the same context. */
        expect_working_sim(ctx, 1000, dims);
    }
    ngridi_context_set_memory_limit(ctx, 0);
    expect_refs_back(ctx, refs);
    /* And with the limit gone, the big one is no longer refused for memory. */
    ngrid_sim *big = NULL;
    int status = ngrid_sim_create(ctx, 1u << 16, 3, &big);
    NGT_EXPECT(ctx, NGRID_OK, status);
    ngrid_sim_destroy(big);
    expect_refs_back(ctx, refs);
}

/* The uniform grid allocates at its first step. A limit that lets some of
 * its buffers through and refuses a later one fails the step part-way; the
 * state is untouched, the sim can step once memory is back, and destroy
 * releases the buffers that were made. */
static void test_out_of_memory_step(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    long refs = context_refs(ctx);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        const uint32_t n = 4096;
        ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
        /* A fixed window: the recall target's fallback would reserve the
         * uniform grid's buffers before the step under test. */
        NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
        NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_RANDOM, 21));
        NGT_OK(ctx, ngrid_sim_step(sim, 2));
        NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_METHOD, NGRID_METHOD_UNIFORM_GRID));
        snapshot before;
        snapshot_take(ctx, sim, &before);

        /* Per-record key buffers fit (capacity * 4 bytes); the cell ranges
         * (one uint per grid cell, many more cells than records) do not. */
        ngridi_context_set_memory_limit(ctx, (uint64_t)sim->cell_capacity * 4);
        NGT_EXPECT(ctx, NGRID_ERR_OUT_OF_MEMORY, ngrid_sim_step(sim, 1));
        NGT_EXPECT_ERRMSG(ctx);
        assert_non_null(sim->hash.keys[0]); /* it did fail part-way */
        NGT_EXPECT(ctx, NGRID_ERR_OUT_OF_MEMORY, ngrid_sim_step(sim, 3));
        NGT_OK(ctx, ngrid_sim_finish(sim));
        snapshot_expect(ctx, sim, &before, "a step that ran out of memory");

        /* Memory back: the same sim steps with the uniform grid. */
        ngridi_context_set_memory_limit(ctx, 0);
        NGT_OK(ctx, ngrid_sim_step(sim, 2));
        float *pos = ngt_alloc(sizeof(float) * n * dims);
        NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
        assert_true(ngt_all_finite(pos, (size_t)n * dims));
        free(pos);
        snapshot_free(&before);
        ngrid_sim_destroy(sim);
        expect_refs_back(ctx, refs);
    }
}

/* Brute force needs only its own overlap buffer: under the limit that
 * fails the uniform grid part-way, it steps, and reserves none of the
 * uniform grid's buffers (it used to, for their overlap buffer). */
static void test_brute_force_needs_no_grid(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    long refs = context_refs(ctx);
    const uint32_t n = 4096;
    ngrid_sim *sim = ngt_sim_create(ctx, n, 3);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_RECALL_TARGET, 0.0));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_METHOD, NGRID_METHOD_BRUTE_FORCE));
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_RANDOM, 21));
    ngridi_context_set_memory_limit(ctx, (uint64_t)sim->cell_capacity * 4);
    NGT_OK(ctx, ngrid_sim_step(sim, 2));
    NGT_OK(ctx, ngrid_sim_finish(sim));
    assert_null(sim->hash.keys[0]);
    assert_null(sim->hash.cell_first);
    assert_non_null(sim->state.overlap);
    ngridi_context_set_memory_limit(ctx, 0);
    ngrid_sim_destroy(sim);
    expect_refs_back(ctx, refs);
}

static void test_destroy_after_failed_step(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    long refs = context_refs(ctx);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        ngrid_sim *sim = ngt_sim_create(ctx, 2048, dims);
        NGT_OK(ctx, ngrid_sim_step(sim, 1));
        ngridi_context_set_memory_limit(ctx, 1);
        NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_METHOD, NGRID_METHOD_UNIFORM_GRID));
        NGT_EXPECT(ctx, NGRID_ERR_OUT_OF_MEMORY, ngrid_sim_step(sim, 1));
        NGT_EXPECT_ERRMSG(ctx);
        /* measure's scratch buffers fail the same way. */
        double value = -1.0;
        NGT_EXPECT(ctx, NGRID_ERR_OUT_OF_MEMORY,
                   ngrid_sim_measure(sim, NGRID_METRIC_CONTACT_RECALL, &value));
        ngrid_sim_destroy(sim);
        expect_refs_back(ctx, refs);
        ngridi_context_set_memory_limit(ctx, 0);
        expect_working_sim(ctx, 2048, dims);
        expect_refs_back(ctx, refs);
    }
}

/* ---- broken kernels ---- */

static char *read_whole(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) fail_msg("cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = ngt_alloc((size_t)size + 1);
    if (fread(text, 1, (size_t)size, f) != (size_t)size) fail_msg("cannot read %s", path);
    fclose(f);
    *len = (size_t)size;
    return text;
}

static void write_whole(const char *path, const char *text, size_t len, const char *suffix) {
    FILE *f = fopen(path, "wb");
    if (!f) fail_msg("cannot create %s", path);
    if (fwrite(text, 1, len, f) != len) fail_msg("cannot write %s", path);
    if (suffix) fputs(suffix, f);
    fclose(f);
}

#define BROKEN_LINE "\n__kernel void ngrid_broken_on_purpose(void) { this is not OpenCL C }\n"

/* Copies cl/ into dir, appending BROKEN_LINE to `broken` (NULL: none). */
static void copy_kernels(const char *dir, const char *broken) {
    const char *name;
    for (size_t i = 0; (name = ngridi_kernel_source_name(i)) != NULL; i++) {
        char from[4096], to[4096];
        snprintf(from, sizeof from, "%s/%s", NGRID_CL_SOURCE_DIR, name);
        snprintf(to, sizeof to, "%s/%s", dir, name);
        size_t len;
        char *text = read_whole(from, &len);
        int is_broken = broken && strcmp(broken, name) == 0;
        write_whole(to, text, len, is_broken ? BROKEN_LINE : NULL);
        free(text);
    }
}

static void remove_kernels(const char *dir) {
    const char *name;
    for (size_t i = 0; (name = ngridi_kernel_source_name(i)) != NULL; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        unlink(path);
    }
    rmdir(dir);
}

/* The sources program.c builds from are the ones the build embedded: a file
 * in cl/ that no program lists, or a listed one CMake missed, shows here. */
static void test_kernel_sources_listed(void **state) {
    (void)state;
    size_t listed = 0;
    for (const char *name; (name = ngridi_kernel_source_name(listed)) != NULL; listed++) {
        size_t i = 0;
        while (i < ngridi_embedded_source_count && strcmp(ngridi_embedded_sources[i].name, name))
            i++;
        if (i == ngridi_embedded_source_count) fail_msg("%s is listed but not embedded", name);
    }
    if (listed != ngridi_embedded_source_count)
        fail_msg("%zu sources embedded, %zu listed", ngridi_embedded_source_count, listed);
}

/* Restores NGRID_KERNEL_DIR as the test found it. */
static char *saved_kernel_dir;
static void kernel_dir_save(void) {
    const char *v = getenv("NGRID_KERNEL_DIR");
    saved_kernel_dir = v ? strdup(v) : NULL;
}
static void kernel_dir_restore(void) {
    if (saved_kernel_dir)
        setenv("NGRID_KERNEL_DIR", saved_kernel_dir, 1);
    else
        unsetenv("NGRID_KERNEL_DIR");
    free(saved_kernel_dir);
    saved_kernel_dir = NULL;
}

static ngrid_context *fresh_context(void) {
    ngrid_context *ctx = NULL;
    int status = ngrid_context_create(NULL, &ctx);
    if (status != NGRID_OK)
        fail_msg("ngrid_context_create = %d: %s", status, ngrid_context_errmsg(ctx));
    return ctx;
}

static void test_broken_kernel_source(void **state) {
    (void)state;
    char dir[] = "/tmp/ngrid_kernels_XXXXXX";
    if (!mkdtemp(dir)) fail_msg("mkdtemp failed");
    kernel_dir_save();
    setenv("NGRID_KERNEL_DIR", dir, 1);

    /* Control: intact copies build (the same text as the embedded sources). */
    copy_kernels(dir, NULL);
    ngrid_context *ctx = fresh_context();
    expect_working_sim(ctx, 500, 3);
    ngrid_context_destroy(ctx);

    /* One file with a syntax error: BUILD, the log names the error. */
    for (uint32_t dims = 2; dims <= 3; dims++) {
        copy_kernels(dir, dims == 3 ? "ngrid_gather.cl" : "physics.cl");
        ctx = fresh_context();
        long refs = context_refs(ctx);
        ngrid_sim *sim = (ngrid_sim *)&sim;
        NGT_EXPECT(ctx, NGRID_ERR_BUILD, ngrid_sim_create(ctx, 500, dims, &sim));
        assert_null(sim);
        /* The compiler's own diagnostic, not only ngrid's first line. */
        const char *msg = ngrid_context_errmsg(ctx);
        const char *diag = strstr(msg, "error:");
        if (!strstr(msg, "kernel build failed") || !diag)
            fail_msg("errmsg holds no build log:\n%s", msg);
        print_message("dims %u: build log: ...%.100s\n", (unsigned)dims, diag);
        expect_refs_back(ctx, refs);
        /* A failed build is not cached: the embedded sources build on the
         * same context once the variable is gone. */
        unsetenv("NGRID_KERNEL_DIR");
        expect_working_sim(ctx, 500, dims);
        setenv("NGRID_KERNEL_DIR", dir, 1);
        expect_refs_back(ctx, refs);
        ngrid_context_destroy(ctx);
    }

    /* A missing file: BUILD naming the path. */
    copy_kernels(dir, NULL);
    char missing[4096];
    snprintf(missing, sizeof missing, "%s/hash.cl", dir);
    unlink(missing);
    ctx = fresh_context();
    ngrid_sim *sim = NULL;
    NGT_EXPECT(ctx, NGRID_ERR_BUILD, ngrid_sim_create(ctx, 500, 3, &sim));
    assert_null(sim);
    assert_non_null(strstr(ngrid_context_errmsg(ctx), "hash.cl"));
    ngrid_context_destroy(ctx);

    /* A parameter whose kernel variant fails to build is rejected and the
     * sim keeps its state, its parameters and its working kernels. */
    unsetenv("NGRID_KERNEL_DIR");
    ctx = fresh_context();
    sim = ngt_sim_create(ctx, 1000, 3);
    NGT_OK(ctx, ngrid_sim_step(sim, 2));
    snapshot before;
    snapshot_take(ctx, sim, &before);
    copy_kernels(dir, "ngrid_sort.cl");
    setenv("NGRID_KERNEL_DIR", dir, 1);
    NGT_EXPECT(ctx, NGRID_ERR_BUILD, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 3));
    NGT_EXPECT(ctx, NGRID_ERR_BUILD, ngrid_sim_set_param_f(sim, NGRID_PARAM_ATTRACTION, 0.01));
    snapshot_expect(ctx, sim, &before, "a parameter whose kernels failed to build");
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    snapshot_free(&before);
    ngrid_sim_destroy(sim);
    ngrid_context_destroy(ctx);

    kernel_dir_restore();
    remove_kernels(dir);
}

/* ---- devices ---- */

static void test_unknown_device(void **state) {
    (void)state;
    const char *specs[] = {"no-such-device-xyz", "999999", "gpu-that-is-not-there-42"};
    for (size_t i = 0; i < sizeof specs / sizeof specs[0]; i++) {
        ngrid_context *ctx = NULL;
        int status = ngrid_context_create(specs[i], &ctx);
        if (status != NGRID_ERR_NO_DEVICE)
            fail_msg("context_create(\"%s\") = %d, want NO_DEVICE", specs[i], status);
        assert_non_null(ctx);
        NGT_EXPECT_ERRMSG(ctx);
        assert_string_equal(ngrid_context_device_name(ctx), "");
        /* The failed context refuses sims instead of crashing. */
        ngrid_sim *sim = NULL;
        NGT_EXPECT(ctx, NGRID_ERR_STATE, ngrid_sim_create(ctx, 10, 3, &sim));
        assert_null(sim);
        ngrid_context_destroy(ctx);
    }
    /* Through NGRID_DEVICE when the spec is NULL. */
    const char *old = getenv("NGRID_DEVICE");
    char *saved = old ? strdup(old) : NULL;
    setenv("NGRID_DEVICE", "no-such-device-xyz", 1);
    ngrid_context *ctx = NULL;
    assert_int_equal(ngrid_context_create(NULL, &ctx), NGRID_ERR_NO_DEVICE);
    assert_non_null(strstr(ngrid_context_errmsg(ctx), "no-such-device-xyz"));
    ngrid_context_destroy(ctx);
    if (saved)
        setenv("NGRID_DEVICE", saved, 1);
    else
        unsetenv("NGRID_DEVICE");
    free(saved);
}

/* ---- rejected calls keep the state ---- */

static void test_rejections_keep_state(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        const uint32_t n = 777;
        const size_t k = (size_t)n * dims;
        /* Two sims with the same history; only `a` gets the bad calls. */
        ngrid_sim *a = ngt_sim_create(ctx, n, dims), *b = ngt_sim_create(ctx, n, dims);
        ngrid_sim *both[] = {a, b};
        for (int i = 0; i < 2; i++) {
            NGT_OK(ctx,
                   ngrid_sim_set_param_i(both[i], NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_VERLET));
            NGT_OK(ctx, ngrid_sim_load_scene(both[i], NGRID_SCENE_CLUSTERED, 9));
            NGT_OK(ctx, ngrid_sim_step(both[i], 4));
        }
        snapshot before;
        snapshot_take(ctx, a, &before);

        float *pos = ngt_alloc(sizeof(float) * k), *vel = ngt_alloc(sizeof(float) * k);
        memcpy(pos, before.pos, sizeof(float) * k);
        memcpy(vel, before.vel, sizeof(float) * k);
        const float poison[] = {NAN, INFINITY, -INFINITY};
        for (size_t p = 0; p < 3; p++) {
            pos[k - 1] = poison[p];
            NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_write_state(a, pos, vel, n));
            pos[k - 1] = before.pos[k - 1];
            vel[0] = poison[p];
            NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_write_state(a, pos, vel, n));
            vel[0] = before.vel[0];
        }
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_write_state(a, pos, vel, n - 1));
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_write_state(a, NULL, vel, n));
        snapshot_expect(ctx, a, &before, "rejected write_state calls");

        const struct {
            int param;
            double value;
        } bad_f[] = {
            {NGRID_PARAM_TIME_STEP, NAN},
            {NGRID_PARAM_TIME_STEP, 0.0},
            {NGRID_PARAM_TIME_STEP, -1.0},
            {NGRID_PARAM_TIME_STEP, INFINITY},
            {NGRID_PARAM_SPRING, -INFINITY},
            {NGRID_PARAM_SPRING, 1e300},
            {NGRID_PARAM_GRAVITY_Y, NAN},
            {NGRID_PARAM_PARTICLE_RADIUS, 2.0},
            {NGRID_PARAM_PARTICLE_RADIUS, 1.0}, /* 2R as wide as the box */
            {NGRID_PARAM_BOX_MIN, 1.0},
            {NGRID_PARAM_BOX_MAX, -1.0},
            {NGRID_PARAM_BOX_MAX, -0.999},
            {NGRID_PARAM_MAX_SPEED, -1e-30},
            {NGRID_PARAM_COMPLIANCE, -1e-30},
            {NGRID_PARAM_METHOD, 1.0}, /* an integer parameter */
            {199, 0.0},
            {200 + NGRIDI_FPARAMS, 0.0},
            {-200, 0.0},
        };
        for (size_t i = 0; i < sizeof bad_f / sizeof bad_f[0]; i++) {
            int status = ngrid_sim_set_param_f(a, bad_f[i].param, bad_f[i].value);
            if (status != NGRID_ERR_INVALID_ARG)
                fail_msg("set_param_f(%d, %g) = %d", bad_f[i].param, bad_f[i].value, status);
            NGT_EXPECT_ERRMSG(ctx);
        }
        const struct {
            int param;
            int64_t value;
        } bad_i[] = {
            {NGRID_PARAM_METHOD, 0},
            {NGRID_PARAM_METHOD, 4},
            {NGRID_PARAM_METHOD, INT64_MIN},
            {NGRID_PARAM_NG_RADIUS, 9},
            {NGRID_PARAM_NG_RADIUS, -1},
            {NGRID_PARAM_SORT_PASSES, INT64_MAX},
            {NGRID_PARAM_INTEGRATOR, 0},
            {NGRID_PARAM_SHAPE, 3},
            {NGRID_PARAM_SPECIALIZE, 2},
            {NGRID_PARAM_TIMINGS, -1},
            {NGRID_PARAM_TIME_STEP, 1}, /* a float parameter */
            {99, 1},
            {NGRID_PARAM_SOLVER_ITERATIONS, 0},
            {NGRID_PARAM_SOLVER_ITERATIONS, 257},
            {NGRID_PARAM_MAX_SUBSTEPS, 0},
            {NGRID_PARAM_MAX_SUBSTEPS, 257},
            {100 + NGRIDI_IPARAMS, 1},
        };
        for (size_t i = 0; i < sizeof bad_i / sizeof bad_i[0]; i++) {
            int status = ngrid_sim_set_param_i(a, bad_i[i].param, bad_i[i].value);
            if (status != NGRID_ERR_INVALID_ARG)
                fail_msg("set_param_i(%d, %lld) = %d", bad_i[i].param, (long long)bad_i[i].value,
                         status);
            NGT_EXPECT_ERRMSG(ctx);
        }
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_load_scene(a, 0, 1));
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_load_scene(a, 99, 1));
        double value;
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_measure(a, 0, &value));
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_phase_ms(a, 0, &value));
        snapshot_expect(ctx, a, &before, "rejected parameters and scenes");

        /* Hidden state too (VERLET's half kick, the sort's bookkeeping):
         * the next steps match the sim that never saw the bad calls. */
        NGT_OK(ctx, ngrid_sim_step(a, 5));
        NGT_OK(ctx, ngrid_sim_step(b, 5));
        assert_true(state_hash(ctx, a) == state_hash(ctx, b));

        free(pos);
        free(vel);
        snapshot_free(&before);
        ngrid_sim_destroy(a);
        ngrid_sim_destroy(b);
    }
}

int main(void) {
    const struct CMUnitTest shared[] = {
        cmocka_unit_test(test_out_of_memory_create),
        cmocka_unit_test(test_out_of_memory_step),
        cmocka_unit_test(test_brute_force_needs_no_grid),
        cmocka_unit_test(test_destroy_after_failed_step),
        cmocka_unit_test(test_rejections_keep_state),
    };
    const struct CMUnitTest own[] = {
        cmocka_unit_test(test_kernel_sources_listed),
        cmocka_unit_test(test_broken_kernel_source),
        cmocka_unit_test(test_unknown_device),
    };
    int failed = cmocka_run_group_tests_name("failure_shared_context", shared, ngt_group_setup,
                                             ngt_group_teardown);
    failed += cmocka_run_group_tests_name("failure_own_contexts", own, NULL, NULL);
    return failed ? 1 : 0;
}
