/* Helpers shared by the cmocka suites: the context fixture, status checks
 * that print the library's message, a seeded RNG, FNV-1a and a brute-force
 * contact count. Only the public API is used here, so every suite (public or
 * internal) can link this file. Include after <cmocka.h>'s prerequisites. */
#ifndef NGRID_TEST_UTIL_H
#define NGRID_TEST_UTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ngrid/ngrid.h"

/* ---- fixture ---- */

/* Group setup: creates the context every test of the executable shares, on
 * the device NGRID_DEVICE names (ngrid_context_create(NULL, ...)); *state
 * becomes the ngrid_context *. A failure prints the library's message and
 * fails the whole group: device tests never skip. */
int ngt_group_setup(void **state);
int ngt_group_teardown(void **state);

/* The shared context from a test's state. */
ngrid_context *ngt_ctx(void **state);

/* Creates a sim or fails the test with the status and ngrid_context_errmsg. */
ngrid_sim *ngt_sim_create(ngrid_context *ctx, uint32_t n, uint32_t dims);
/* Sets a parameter, failing the test (with the library's message) if refused. */
void ngt_set_i(ngrid_context *ctx, ngrid_sim *sim, int param, int64_t value);
void ngt_set_f(ngrid_context *ctx, ngrid_sim *sim, int param, double value);
/* A metric of the sim's state, failing the test if the call fails. */
double ngt_metric(ngrid_context *ctx, ngrid_sim *sim, int metric);

/* Fails the test unless status == expected, printing both statuses, the call
 * text and the context's message. */
void ngt_expect_status(ngrid_context *ctx, int status, int expected, const char *call,
                       const char *file, int line);

#define NGT_EXPECT(ctx, expected, call)                                                            \
    ngt_expect_status((ctx), (call), (expected), #call, __FILE__, __LINE__)
#define NGT_OK(ctx, call) NGT_EXPECT((ctx), NGRID_OK, call)

/* Fails unless the context's message is a non-empty string. */
void ngt_expect_errmsg(ngrid_context *ctx, const char *file, int line);
#define NGT_EXPECT_ERRMSG(ctx) ngt_expect_errmsg((ctx), __FILE__, __LINE__)

/* ---- numbers ---- */

#define NGT_FNV_OFFSET 0xcbf29ce484222325ull
#define NGT_FNV_PRIME 0x100000001b3ull

/* FNV-1a 64 of bytes, continuing from h (start with NGT_FNV_OFFSET). */
uint64_t ngt_fnv1a64(uint64_t h, const void *data, size_t bytes);

/* The tests' own generator (independent of the library's). */
uint64_t ngt_splitmix64(uint64_t *state);
/* Uniform double in [0, 1). */
double ngt_unit(uint64_t *state);
/* Uniform float in [lo, hi] (computed in double, rounded once). */
float ngt_uniform(uint64_t *state, float lo, float hi);
/* Uniform integer in [0, n). */
uint32_t ngt_below(uint64_t *state, uint32_t n);

/* Fills pos (n*dims) uniform in [lo, hi] per axis and, if vel is not NULL,
 * vel (n*dims) uniform in [-vmax, vmax], from seed. */
void ngt_random_state(uint64_t seed, uint32_t n, uint32_t dims, float lo, float hi, float vmax,
                      float *pos, float *vel);

/* 1 when every one of the n floats is finite. */
int ngt_all_finite(const float *v, size_t n);

/* ---- contacts, the way the device computes them ---- */

/* dist = sqrtf(dx*dx + dy*dy (+ dz*dz)) in float with dx = b.x - a.x; contact
 * when dist < two_r. a and b point at dims floats (stride free). This file is
 * compiled with FP contraction off, so it matches the device bit for bit. */
int ngt_contact(const float *a, const float *b, uint32_t dims, float two_r);

/* counts[i] = number of j != i in contact with i, all pairs (id order). */
void ngt_brute_counts(const float *pos, uint32_t n, uint32_t dims, float radius, uint32_t *counts);

/* Sum of n counts. */
uint64_t ngt_sum_counts(const uint32_t *counts, size_t n);

/* The particle radius the sim uses, as the float the device sees. */
float ngt_radius(ngrid_sim *sim);

/* Dense random positions, uniform in a cube centred in the box whose side
 * gives about `contacts` contacts per particle at this radius. */
void ngt_dense_positions(uint32_t n, uint32_t dims, float radius, double contacts, uint64_t seed,
                         float *pos);

/* Parameters under which a step moves nothing: zero velocity stays exactly
 * zero (no contact or collider force, no gravity, the smallest time step), so
 * positions after the step are those the step's gather saw. */
void ngt_freeze_physics(ngrid_context *ctx, ngrid_sim *sim);

/* calloc that fails the test instead of returning NULL. */
void *ngt_alloc(size_t bytes);

#endif /* NGRID_TEST_UTIL_H */
