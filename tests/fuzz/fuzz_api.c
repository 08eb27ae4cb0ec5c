/* libFuzzer harness over the public API (issue 9). Each input is a program:
 * a sequence of opcodes with their arguments, run against up to MAX_SIMS
 * live sims of at most MAX_N particles on one context that lives for the
 * whole process (kernel builds are expensive; PoCL also caches them on disk).
 *
 * Every call must return a status from API.md's table (0..-7) and every
 * contract that can be checked cheaply must hold; anything else abort()s so
 * libFuzzer reports the input. Checked besides the status range:
 * - sim_create: *out is NULL on failure, set on success;
 * - set_param: on success get_param returns the value, on failure the old
 *   value stays; read-only calls leave state alone;
 * - write_state: on success read_state returns the same bits (vel NULL gives
 *   zero velocity); on failure the state read before is still there;
 * - ngrid_status_string and ngrid_context_errmsg are never NULL.
 *
 * Kernel variants: every specialised combination of parameters is its own
 * program (about a second to build once per process), so after
 * VARIANT_BUDGET variants the harness keeps new sims on the generic kernels
 * and ignores requests to specialise them; the cache's own limit
 * (NGRIDI_VARIANT_CACHE_CAP, 64) is never reached from here.
 *
 * Build: -DNGRID_FUZZ=ON with CC=clang (tests/fuzz/CMakeLists.txt); run:
 *   build-fuzz/tests/fuzz/fuzz_api -max_total_time=60 tests/fuzz/corpus */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define MAX_SIMS 3
#define MAX_N 256
#define VARIANT_BUDGET 40

static ngrid_context *ctx;

/* ---- input ---- */

typedef struct input {
    const uint8_t *p;
    size_t left;
} input;

static uint8_t u8(input *in) {
    if (!in->left) return 0;
    in->left--;
    return *in->p++;
}

static uint32_t u32(input *in) {
    uint32_t v = 0;
    for (int i = 0; i < 4; i++)
        v = v << 8 | u8(in);
    return v;
}

static uint64_t u64(input *in) { return (uint64_t)u32(in) << 32 | u32(in); }

static float raw_f32(input *in) {
    uint32_t bits = u32(in);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

static double raw_f64(input *in) {
    uint64_t bits = u64(in);
    double d;
    memcpy(&d, &bits, sizeof d);
    return d;
}

static const double odd_doubles[] = {0.0,       -0.0,    1.0,      -1.0,   0.5,     2.0,  1e-6,
                                     1e-7,      1e-300,  4.9e-324, 1e4,    10001.0, 1e6,  1e7,
                                     1e300,     DBL_MAX, -DBL_MAX, -1e300, NAN,     -NAN, INFINITY,
                                     -INFINITY, 100.0,   10.0,     -100.0};

static const int64_t odd_ints[] = {
    0, 1, 2, 3, 4, 8, 9, -1, 64, 65, 100, -2, INT64_MIN, INT64_MAX, INT32_MAX, (int64_t)1 << 32};

static const float odd_floats[] = {0.0f,   -0.0f,   1.0f,   -1.0f, 1e-3f,    -1e-3f,    1e30f,
                                   -1e30f, FLT_MAX, 1e-40f, NAN,   INFINITY, -INFINITY, 0.99f};

/* A parameter id: mostly a real one, sometimes any int. */
static int pick_param(input *in) {
    uint8_t b = u8(in);
    if (b < 100) return 100 + b % NGRIDI_IPARAMS;
    if (b < 230) return 200 + b % NGRIDI_FPARAMS;
    if (b < 240) return (int)(int8_t)u8(in) + 150;
    return (int)u32(in);
}

/* A double: inside the parameter's bounds, on them, odd, or raw bits. */
static double pick_double(input *in, int param) {
    uint8_t b = u8(in);
    double lo = 0, hi = 1;
    int known = ngrid_param_bounds(param, &lo, &hi) == NGRID_OK;
    switch (b % 6) {
    case 0:
    case 1:
        if (known) return lo + (hi - lo) * (u8(in) / 255.0);
        return u8(in) / 16.0;
    case 2: return known ? (u8(in) & 1 ? hi : lo) : 0.0;
    case 3:
    case 4: return odd_doubles[u8(in) % (sizeof odd_doubles / sizeof odd_doubles[0])];
    default: return raw_f64(in);
    }
}

static int64_t pick_int(input *in, int param) {
    uint8_t b = u8(in);
    double lo, hi;
    if (b % 4 < 2 && ngrid_param_bounds(param, &lo, &hi) == NGRID_OK && hi - lo < 1e6)
        return (int64_t)lo + (int64_t)(u8(in) % (uint32_t)(hi - lo + 1));
    if (b % 4 == 2) return odd_ints[u8(in) % (sizeof odd_ints / sizeof odd_ints[0])];
    return (int64_t)u64(in);
}

/* ---- checks ---- */

static void die(const char *what, int status) {
    fprintf(stderr, "fuzz_api: %s: status %d (%s); errmsg: %s\n", what, status,
            ngrid_status_string(status), ngrid_context_errmsg(ctx));
    abort();
}

static int check(int status, const char *what) {
    if (status > NGRID_OK || status < NGRID_ERR_STATE) die(what, status);
    return status;
}
#define CALL(call) check((call), #call)
#define REQUIRE(cond)                                                                              \
    do {                                                                                           \
        if (!(cond)) die("contract broken: " #cond, 0);                                            \
    } while (0)

/* ---- the sims ---- */

typedef struct slot {
    ngrid_sim *sim;
    uint32_t n, dims;
} slot;

static slot sims[MAX_SIMS];
static float pos_a[MAX_N * 3], vel_a[MAX_N * 3], pos_b[MAX_N * 3], vel_b[MAX_N * 3];
static uint32_t counts[MAX_N + 1];

static int generic_only(void) { return ctx->variant_count >= VARIANT_BUDGET; }

static void op_create(input *in, slot *s) {
    if (s->sim) {
        ngrid_sim_destroy(s->sim);
        s->sim = NULL;
    }
    uint8_t b = u8(in);
    uint32_t n = 1 + u8(in) % MAX_N, dims = 2 + (b & 1);
    if (b % 16 == 15) {
        /* Out of range: must be refused before anything is allocated. */
        static const uint32_t bad_n[] = {0, NGRID_MAX_PARTICLES + 1u, UINT32_MAX};
        uint32_t bad_dims[] = {0, 1, 4, UINT32_MAX};
        ngrid_sim *out = (ngrid_sim *)&out;
        int st = (b >> 4) & 1 ? CALL(ngrid_sim_create(ctx, bad_n[u8(in) % 3], dims, &out))
                              : CALL(ngrid_sim_create(ctx, n, bad_dims[u8(in) % 4], &out));
        REQUIRE(st == NGRID_ERR_INVALID_ARG && out == NULL);
        return;
    }
    ngrid_sim *out = (ngrid_sim *)&out;
    int st = CALL(ngrid_sim_create(ctx, n, dims, &out));
    REQUIRE((st == NGRID_OK) == (out != NULL));
    if (st != NGRID_OK) return;
    s->sim = out;
    s->n = n;
    s->dims = dims;
    if (generic_only() || (b & 2)) CALL(ngrid_sim_set_param_i(out, NGRID_PARAM_SPECIALIZE, 0));
}

static void op_set_param(input *in, slot *s) {
    int param = pick_param(in);
    int as_int = u8(in) & 1;
    if (as_int) {
        int64_t value = pick_int(in, param), before = 0, after = 0;
        if (param == NGRID_PARAM_SPECIALIZE && value == 1 && generic_only()) return;
        int had = ngrid_sim_get_param_i(s->sim, param, &before) == NGRID_OK;
        int st = CALL(ngrid_sim_set_param_i(s->sim, param, value));
        if (had) {
            CALL(ngrid_sim_get_param_i(s->sim, param, &after));
            REQUIRE(after == (st == NGRID_OK ? value : before));
        } else {
            REQUIRE(st != NGRID_OK);
        }
    } else {
        double value = pick_double(in, param), before = 0, after = 0;
        int had = ngrid_sim_get_param_f(s->sim, param, &before) == NGRID_OK;
        int st = CALL(ngrid_sim_set_param_f(s->sim, param, value));
        if (had) {
            CALL(ngrid_sim_get_param_f(s->sim, param, &after));
            REQUIRE(memcmp(&after, st == NGRID_OK ? &value : &before, sizeof after) == 0);
        } else {
            REQUIRE(st != NGRID_OK);
        }
    }
}

/* Fills k floats: a mode byte picks in-box values, raw bits, odd values
 * sprinkled in, or all equal (coincident particles). */
static void fill(input *in, float *v, size_t k) {
    uint8_t mode = u8(in) % 5;
    float same = (u8(in) - 128) / 130.0f;
    for (size_t i = 0; i < k; i++) {
        switch (mode) {
        case 0: v[i] = (u8(in) - 128) / 130.0f; break;
        case 1: v[i] = raw_f32(in); break;
        case 2:
            v[i] = (u8(in) - 128) / 130.0f;
            if (u8(in) < 16) v[i] = odd_floats[u8(in) % (sizeof odd_floats / sizeof odd_floats[0])];
            break;
        case 3: v[i] = same; break;
        default: v[i] = 0.0f; break;
        }
    }
}

static int read_ok(slot *s, float *pos, float *vel) {
    return CALL(ngrid_sim_read_state(s->sim, pos, vel, s->n)) == NGRID_OK;
}

static void op_write_state(input *in, slot *s) {
    size_t k = (size_t)s->n * s->dims;
    uint8_t b = u8(in);
    fill(in, pos_a, k);
    int with_vel = b & 1;
    if (with_vel) fill(in, vel_a, k);
    size_t count = s->n;
    if (b % 16 == 15) count = (size_t[]){0, s->n - 1u, s->n + 1u, SIZE_MAX}[u8(in) % 4];
    int have_before = read_ok(s, pos_b, vel_b);
    int st = CALL(ngrid_sim_write_state(s->sim, (b & 2) && b % 7 == 0 ? NULL : pos_a,
                                        with_vel ? vel_a : NULL, count));
    static float pos_c[MAX_N * 3], vel_c[MAX_N * 3];
    if (!read_ok(s, pos_c, vel_c)) return;
    if (st == NGRID_OK) {
        REQUIRE(memcmp(pos_c, pos_a, k * sizeof(float)) == 0);
        if (with_vel) {
            REQUIRE(memcmp(vel_c, vel_a, k * sizeof(float)) == 0);
        } else {
            for (size_t i = 0; i < k; i++)
                REQUIRE(vel_c[i] == 0.0f);
        }
    } else if (have_before && st == NGRID_ERR_INVALID_ARG) {
        REQUIRE(memcmp(pos_c, pos_b, k * sizeof(float)) == 0);
        REQUIRE(memcmp(vel_c, vel_b, k * sizeof(float)) == 0);
    }
}

static void op_reads(input *in, slot *s) {
    uint8_t b = u8(in);
    switch (b % 6) {
    case 0: {
        size_t count = b & 8 ? s->n + (b >> 4) - 8 : s->n;
        CALL(ngrid_sim_read_state(s->sim, b & 16 ? NULL : pos_a, b & 32 ? NULL : vel_a, count));
        break;
    }
    case 1: {
        size_t count = b & 8 ? (size_t)(b >> 4) : s->n;
        if (count > MAX_N) count = MAX_N;
        CALL(ngrid_sim_read_contact_counts(s->sim, b & 64 ? NULL : counts, count));
        break;
    }
    case 2: {
        double ms = 0;
        int st = CALL(ngrid_sim_phase_ms(s->sim, (int)(u8(in) % 7) - 1, b & 8 ? NULL : &ms));
        if (st == NGRID_OK) REQUIRE(ms >= 0.0 && isfinite(ms));
        break;
    }
    case 3: {
        double value = 0;
        int metric = (int)(u8(in) % 10) - 1;
        /* measure never changes the state. */
        int have = read_ok(s, pos_b, vel_b);
        CALL(ngrid_sim_measure(s->sim, metric, b & 8 ? NULL : &value));
        if (have && read_ok(s, pos_a, vel_a)) {
            size_t k = (size_t)s->n * s->dims;
            REQUIRE(memcmp(pos_a, pos_b, k * sizeof(float)) == 0);
            REQUIRE(memcmp(vel_a, vel_b, k * sizeof(float)) == 0);
        }
        break;
    }
    case 4: {
        int64_t iv;
        double fv;
        int param = pick_param(in);
        CALL(ngrid_sim_get_param_i(s->sim, param, b & 8 ? NULL : &iv));
        CALL(ngrid_sim_get_param_f(s->sim, param, b & 16 ? NULL : &fv));
        break;
    }
    default: CALL(ngrid_sim_finish(s->sim)); break;
    }
}

/* Calls that need no sim. */
static void op_global(input *in) {
    uint8_t b = u8(in);
    switch (b % 6) {
    case 0: REQUIRE(ngrid_status_string((int)u32(in)) != NULL); break;
    case 1: {
        double lo, hi;
        int param = pick_param(in);
        int st = CALL(ngrid_param_bounds(param, b & 8 ? NULL : &lo, b & 16 ? NULL : &hi));
        if (st == NGRID_OK) REQUIRE(lo <= hi);
        break;
    }
    case 2: {
        char buf[64];
        size_t cap = u8(in) % sizeof buf;
        CALL(ngrid_device_name((int)(int8_t)u8(in), b & 8 ? NULL : buf, cap));
        if (cap && !(b & 8)) REQUIRE(memchr(buf, '\0', cap) != NULL);
        break;
    }
    case 3: {
        /* Specs that match nothing: cheap, no device is opened. */
        static const char *const specs[] = {"no-such-device", "999999", "4294967296",
                                            "nothing-matches-this-42"};
        ngrid_context *other = NULL;
        int st = CALL(ngrid_context_create(specs[u8(in) % 4], b & 8 ? NULL : &other));
        REQUIRE(st != NGRID_OK || other != NULL);
        REQUIRE(ngrid_context_errmsg(other) != NULL);
        ngrid_context_destroy(other);
        break;
    }
    case 4: {
        /* The test hook: pretend the device is small (0 restores it). */
        uint64_t limit = b & 8 ? 0 : (uint64_t)u8(in) << (u8(in) % 24);
        ngridi_context_set_memory_limit(ctx, limit);
        break;
    }
    default: REQUIRE(ngrid_context_errmsg(ctx) != NULL); break;
    }
}

static void report(void) {
    fprintf(stderr, "fuzz_api: %d kernel variants built on the context\n", ctx->variant_count);
}

int LLVMFuzzerInitialize(int *argc, char ***argv) {
    (void)argc;
    (void)argv;
    int st = ngrid_context_create(NULL, &ctx);
    if (st != NGRID_OK) {
        fprintf(stderr, "fuzz_api: no context: %d: %s\n", st, ngrid_context_errmsg(ctx));
        abort();
    }
    fprintf(stderr, "fuzz_api: device %s\n", ngrid_context_device_name(ctx));
    atexit(report);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    input in = {data, size};
    for (int ops = 0; in.left && ops < 64; ops++) {
        uint8_t op = u8(&in);
        slot *s = &sims[(op >> 4) % MAX_SIMS];
        if (op % 16 == 0 || (!s->sim && op % 16 < 12)) {
            op_create(&in, s);
            continue;
        }
        switch (op % 16) {
        case 1:
        case 2:
        case 3: op_set_param(&in, s); break;
        case 4: {
            int scene = (int)(u8(&in) % 6);
            CALL(ngrid_sim_load_scene(s->sim, scene, u64(&in)));
            break;
        }
        case 5: op_write_state(&in, s); break;
        case 6:
        case 7: CALL(ngrid_sim_step(s->sim, u8(&in) % 5)); break;
        case 8:
        case 9: op_reads(&in, s); break;
        case 10:
            ngrid_sim_destroy(s->sim);
            s->sim = NULL;
            break;
        case 11: op_global(&in); break;
        default:
            /* NULL sims are refused everywhere. */
            REQUIRE(ngrid_sim_step(NULL, 1) == NGRID_ERR_INVALID_ARG);
            REQUIRE(ngrid_sim_set_param_f(NULL, NGRID_PARAM_SPRING, 1) == NGRID_ERR_INVALID_ARG);
            ngrid_sim_destroy(NULL);
            op_global(&in);
            break;
        }
    }
    for (int i = 0; i < MAX_SIMS; i++) {
        ngrid_sim_destroy(sims[i].sim);
        sims[i].sim = NULL;
    }
    ngridi_context_set_memory_limit(ctx, 0);
    return 0;
}
