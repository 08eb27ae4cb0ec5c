/* test_params: every parameter's kind, default (API.md), bounds, the values
 * at and just outside its bounds, and what a rejected set leaves behind. */
#include "test_util.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct param_info {
    int id;
    const char *name;
    int is_int;
    double default_3d;
    double default_2d;
} param_info;

static const param_info params[] = {
    {NGRID_PARAM_METHOD, "METHOD", 1, NGRID_METHOD_NEIGHBORHOOD_GRID,
     NGRID_METHOD_NEIGHBORHOOD_GRID},
    {NGRID_PARAM_NG_RADIUS, "NG_RADIUS", 1, 2, 2},
    {NGRID_PARAM_SORT, "SORT", 1, NGRID_SORT_FULL, NGRID_SORT_FULL},
    {NGRID_PARAM_SORT_PASSES, "SORT_PASSES", 1, 1, 1},
    {NGRID_PARAM_INTEGRATOR, "INTEGRATOR", 1, NGRID_INTEGRATOR_EULER, NGRID_INTEGRATOR_EULER},
    {NGRID_PARAM_SHAPE, "SHAPE", 1, NGRID_SHAPE_SPHERE, NGRID_SHAPE_SPHERE},
    {NGRID_PARAM_SPECIALIZE, "SPECIALIZE", 1, 1, 1},
    {NGRID_PARAM_WALLS, "WALLS", 1, 1, 1},
    {NGRID_PARAM_TIMINGS, "TIMINGS", 1, 1, 1},
    {NGRID_PARAM_SOLVER_ITERATIONS, "SOLVER_ITERATIONS", 1, 16, 16},
    {NGRID_PARAM_MAX_SUBSTEPS, "MAX_SUBSTEPS", 1, 16, 16},
    {NGRID_PARAM_TIME_STEP, "TIME_STEP", 0, 0.5, 0.5},
    {NGRID_PARAM_PARTICLE_RADIUS, "PARTICLE_RADIUS", 0, 1.0 / 64.0, 1.0 / 512.0},
    {NGRID_PARAM_SPRING, "SPRING", 0, 0.5, 0.5},
    {NGRID_PARAM_DAMPING, "DAMPING", 0, 0.02, 0.02},
    {NGRID_PARAM_SHEAR, "SHEAR", 0, 0.1, 0.1},
    {NGRID_PARAM_ATTRACTION, "ATTRACTION", 0, 0.0, 0.0},
    {NGRID_PARAM_BOUNDARY_DAMPING, "BOUNDARY_DAMPING", 0, -0.5, -0.5},
    {NGRID_PARAM_GLOBAL_DAMPING, "GLOBAL_DAMPING", 0, 1.0, 1.0},
    {NGRID_PARAM_GRAVITY_X, "GRAVITY_X", 0, 0.0, 0.0},
    {NGRID_PARAM_GRAVITY_Y, "GRAVITY_Y", 0, -0.0003, -1e-7},
    {NGRID_PARAM_GRAVITY_Z, "GRAVITY_Z", 0, 0.0, 0.0},
    {NGRID_PARAM_BOX_MIN, "BOX_MIN", 0, -1.0, -1.0},
    {NGRID_PARAM_BOX_MAX, "BOX_MAX", 0, 1.0, 1.0},
    {NGRID_PARAM_COLLIDER_X, "COLLIDER_X", 0, -1.2, -1.2},
    {NGRID_PARAM_COLLIDER_Y, "COLLIDER_Y", 0, -0.8, -0.8},
    {NGRID_PARAM_COLLIDER_Z, "COLLIDER_Z", 0, 0.8, 0.8},
    {NGRID_PARAM_COLLIDER_RADIUS, "COLLIDER_RADIUS", 0, 0.2, 0.2},
    {NGRID_PARAM_MAX_SPEED, "MAX_SPEED", 0, 0.0, 0.0},
    {NGRID_PARAM_COMPLIANCE, "COMPLIANCE", 0, 0.0, 0.0},
};
#define PARAM_COUNT (sizeof params / sizeof params[0])

static int close_to(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(1.0, fabs(b)); }

static void bounds_of(const param_info *p, double *lo, double *hi) {
    int status = ngrid_param_bounds(p->id, lo, hi);
    if (status != NGRID_OK) fail_msg("ngrid_param_bounds(%s) = %d", p->name, status);
}

static int64_t get_i(ngrid_context *ctx, ngrid_sim *sim, const param_info *p) {
    int64_t v = -12345;
    int status = ngrid_sim_get_param_i(sim, p->id, &v);
    if (status != NGRID_OK) {
        fail_msg("get_param_i(%s) = %d: %s", p->name, status, ngrid_context_errmsg(ctx));
    }
    return v;
}

static double get_f(ngrid_context *ctx, ngrid_sim *sim, const param_info *p) {
    double v = -12345.0;
    int status = ngrid_sim_get_param_f(sim, p->id, &v);
    if (status != NGRID_OK) {
        fail_msg("get_param_f(%s) = %d: %s", p->name, status, ngrid_context_errmsg(ctx));
    }
    return v;
}

/* Sets v, expects `expected`; on a rejection the old value must stay. */
static void set_i_expect(ngrid_context *ctx, ngrid_sim *sim, const param_info *p, int64_t v,
                         int expected) {
    int64_t before = get_i(ctx, sim, p);
    int status = ngrid_sim_set_param_i(sim, p->id, v);
    if (status != expected) {
        fail_msg("set_param_i(%s, %lld) = %s (%d), expected %s (%d): %s", p->name, (long long)v,
                 ngrid_status_string(status), status, ngrid_status_string(expected), expected,
                 ngrid_context_errmsg(ctx));
    }
    int64_t after = get_i(ctx, sim, p);
    if (status == NGRID_OK) {
        if (after != v)
            fail_msg("%s set to %lld reads %lld", p->name, (long long)v, (long long)after);
    } else {
        NGT_EXPECT_ERRMSG(ctx);
        if (after != before) {
            fail_msg("rejected set of %s to %lld changed it from %lld to %lld", p->name,
                     (long long)v, (long long)before, (long long)after);
        }
    }
}

static void set_f_expect(ngrid_context *ctx, ngrid_sim *sim, const param_info *p, double v,
                         int expected) {
    double before = get_f(ctx, sim, p);
    int status = ngrid_sim_set_param_f(sim, p->id, v);
    if (status != expected) {
        fail_msg("set_param_f(%s, %.17g) = %s (%d), expected %s (%d): %s", p->name, v,
                 ngrid_status_string(status), status, ngrid_status_string(expected), expected,
                 ngrid_context_errmsg(ctx));
    }
    double after = get_f(ctx, sim, p);
    if (status == NGRID_OK) {
        if (after != v) fail_msg("%s set to %.17g reads %.17g", p->name, v, after);
    } else {
        NGT_EXPECT_ERRMSG(ctx);
        if (memcmp(&after, &before, sizeof after) != 0) {
            fail_msg("rejected set of %s to %.17g changed it from %.17g to %.17g", p->name, v,
                     before, after);
        }
    }
}

static const param_info *find(int id) {
    for (size_t i = 0; i < PARAM_COUNT; i++) {
        if (params[i].id == id) return &params[i];
    }
    fail_msg("no param %d in the table", id);
    return NULL;
}

/* ---- tests ---- */

static void test_bounds_sane(void **state) {
    (void)state;
    for (size_t i = 0; i < PARAM_COUNT; i++) {
        const param_info *p = &params[i];
        double lo = NAN, hi = NAN;
        bounds_of(p, &lo, &hi);
        if (!(lo <= hi) || isnan(lo) || isnan(hi)) {
            fail_msg("%s: bounds [%g, %g]", p->name, lo, hi);
        }
        for (uint32_t dims = 2; dims <= 3; dims++) {
            double d = dims == 3 ? p->default_3d : p->default_2d;
            if (d < lo || d > hi) fail_msg("%s: default %g outside [%g, %g]", p->name, d, lo, hi);
        }
        if (p->is_int && (lo != floor(lo) || hi != floor(hi))) {
            fail_msg("%s: integer parameter with bounds [%g, %g]", p->name, lo, hi);
        }
    }
    /* The enumerations' ranges are known exactly. */
    const struct {
        int id;
        double lo, hi;
    } exact[] = {
        {NGRID_PARAM_METHOD, 1, 3}, {NGRID_PARAM_NG_RADIUS, 1, 8},
        {NGRID_PARAM_SORT, 1, 2},   {NGRID_PARAM_INTEGRATOR, 1, 4},
        {NGRID_PARAM_SHAPE, 1, 2},  {NGRID_PARAM_SPECIALIZE, 0, 1},
        {NGRID_PARAM_WALLS, 0, 1},  {NGRID_PARAM_TIMINGS, 0, 1},
    };
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++) {
        double lo, hi;
        bounds_of(find(exact[i].id), &lo, &hi);
        if (lo != exact[i].lo || hi != exact[i].hi) {
            fail_msg("%s: bounds [%g, %g], expected [%g, %g]", find(exact[i].id)->name, lo, hi,
                     exact[i].lo, exact[i].hi);
        }
    }
    double lo, hi;
    bounds_of(find(NGRID_PARAM_TIME_STEP), &lo, &hi);
    assert_true(lo > 0.0); /* a zero or negative step is not a step */
    bounds_of(find(NGRID_PARAM_PARTICLE_RADIUS), &lo, &hi);
    assert_true(lo > 0.0);
    bounds_of(find(NGRID_PARAM_SORT_PASSES), &lo, &hi);
    assert_true(lo >= 1.0);
    bounds_of(find(NGRID_PARAM_MAX_SPEED), &lo, &hi);
    assert_true(lo == 0.0);
}

static void check_defaults(ngrid_context *ctx, uint32_t dims) {
    ngrid_sim *sim = ngt_sim_create(ctx, 100, dims);
    for (size_t i = 0; i < PARAM_COUNT; i++) {
        const param_info *p = &params[i];
        double expected = dims == 3 ? p->default_3d : p->default_2d;
        if (p->is_int) {
            int64_t v = get_i(ctx, sim, p);
            if ((double)v != expected) {
                fail_msg("dims %u: %s default %lld, expected %g", (unsigned)dims, p->name,
                         (long long)v, expected);
            }
        } else {
            double v = get_f(ctx, sim, p);
            if (!close_to(v, expected)) {
                fail_msg("dims %u: %s default %.17g, expected %.17g", (unsigned)dims, p->name, v,
                         expected);
            }
        }
    }
    ngrid_sim_destroy(sim);
}

static void test_defaults_3d(void **state) { check_defaults(ngt_ctx(state), 3); }
static void test_defaults_2d(void **state) { check_defaults(ngt_ctx(state), 2); }

static void test_wrong_kind(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 100, 3);
    for (size_t i = 0; i < PARAM_COUNT; i++) {
        const param_info *p = &params[i];
        int64_t iv = -777;
        double fv = -777.0;
        if (p->is_int) {
            int64_t before = get_i(ctx, sim, p);
            NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG,
                       ngrid_sim_set_param_f(sim, p->id, p->default_3d));
            NGT_EXPECT_ERRMSG(ctx);
            NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_get_param_f(sim, p->id, &fv));
            NGT_EXPECT_ERRMSG(ctx);
            assert_int_equal(get_i(ctx, sim, p), before);
        } else {
            double before = get_f(ctx, sim, p);
            NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_set_param_i(sim, p->id, 0));
            NGT_EXPECT_ERRMSG(ctx);
            NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_get_param_i(sim, p->id, &iv));
            NGT_EXPECT_ERRMSG(ctx);
            assert_true(get_f(ctx, sim, p) == before);
        }
    }
    ngrid_sim_destroy(sim);
}

static void check_int_bounds(ngrid_context *ctx, uint32_t dims) {
    ngrid_sim *sim = ngt_sim_create(ctx, 100, dims);
    for (size_t i = 0; i < PARAM_COUNT; i++) {
        const param_info *p = &params[i];
        if (!p->is_int) continue;
        double lo, hi;
        bounds_of(p, &lo, &hi);
        int64_t ilo = lo > -9e18 ? (int64_t)lo : -INT64_C(9000000000000000000);
        int64_t ihi = hi < 9e18 ? (int64_t)hi : INT64_C(9000000000000000000);
        int64_t def = (int64_t)p->default_3d;

        /* Every value of a small range, else the ends, the middle and the default. */
        int64_t probe[4] = {ilo, ihi, ilo + (ihi - ilo) / 2, def};
        int64_t v = ilo;
        size_t k = 0;
        for (;;) {
            int64_t value = ihi - ilo <= 16 ? v : probe[k];
            set_i_expect(ctx, sim, p, value, NGRID_OK);
            if (ihi - ilo <= 16 ? ++v > ihi : ++k == 4) break;
        }
        set_i_expect(ctx, sim, p, def, NGRID_OK);

        /* Just outside (bounds that fit an int64 with room to spare). */
        if (lo > -9e18) set_i_expect(ctx, sim, p, ilo - 1, NGRID_ERR_INVALID_ARG);
        if (hi < 9e18) set_i_expect(ctx, sim, p, ihi + 1, NGRID_ERR_INVALID_ARG);
        set_i_expect(ctx, sim, p, INT64_MIN, NGRID_ERR_INVALID_ARG);
        set_i_expect(ctx, sim, p, INT64_MAX, NGRID_ERR_INVALID_ARG);
        assert_int_equal(get_i(ctx, sim, p), def);
    }
    ngrid_sim_destroy(sim);
}

static void test_int_bounds_3d(void **state) { check_int_bounds(ngt_ctx(state), 3); }
static void test_int_bounds_2d(void **state) { check_int_bounds(ngt_ctx(state), 2); }

static void check_float_bounds(ngrid_context *ctx, uint32_t dims) {
    ngrid_sim *sim = ngt_sim_create(ctx, 100, dims);
    for (size_t i = 0; i < PARAM_COUNT; i++) {
        const param_info *p = &params[i];
        if (p->is_int) continue;
        double lo, hi;
        bounds_of(p, &lo, &hi);
        double def = get_f(ctx, sim, p);

        /* The ends are accepted, except where they would break a rule between
         * parameters (BOX_MIN < BOX_MAX, 2R < box width): test_box_order and
         * test_radius_vs_box cover those. */
        int lo_free = p->id != NGRID_PARAM_BOX_MAX;
        int hi_free = p->id != NGRID_PARAM_BOX_MIN && p->id != NGRID_PARAM_PARTICLE_RADIUS;
        if (isfinite(lo) && lo_free) set_f_expect(ctx, sim, p, lo, NGRID_OK);
        if (isfinite(hi) && hi_free) set_f_expect(ctx, sim, p, hi, NGRID_OK);
        set_f_expect(ctx, sim, p, def, NGRID_OK);

        /* Just outside: the next double past each finite end. */
        if (isfinite(lo)) {
            set_f_expect(ctx, sim, p, nextafter(lo, -INFINITY), NGRID_ERR_INVALID_ARG);
            set_f_expect(ctx, sim, p, lo - fmax(1.0, fabs(lo)), NGRID_ERR_INVALID_ARG);
            set_f_expect(ctx, sim, p, -INFINITY, NGRID_ERR_INVALID_ARG);
        }
        if (isfinite(hi)) {
            set_f_expect(ctx, sim, p, nextafter(hi, INFINITY), NGRID_ERR_INVALID_ARG);
            set_f_expect(ctx, sim, p, hi + fmax(1.0, fabs(hi)), NGRID_ERR_INVALID_ARG);
            set_f_expect(ctx, sim, p, INFINITY, NGRID_ERR_INVALID_ARG);
        }
        set_f_expect(ctx, sim, p, NAN, NGRID_ERR_INVALID_ARG);
        set_f_expect(ctx, sim, p, -NAN, NGRID_ERR_INVALID_ARG);
        if (get_f(ctx, sim, p) != def) fail_msg("%s not back at its default", p->name);
    }
    ngrid_sim_destroy(sim);
}

static void test_float_bounds_3d(void **state) { check_float_bounds(ngt_ctx(state), 3); }
static void test_float_bounds_2d(void **state) { check_float_bounds(ngt_ctx(state), 2); }

static void test_box_order(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 100, 3);
    const param_info *bmin = find(NGRID_PARAM_BOX_MIN), *bmax = find(NGRID_PARAM_BOX_MAX);

    /* BOX_MIN >= BOX_MAX is rejected from either side. */
    set_f_expect(ctx, sim, bmin, 1.0, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmin, 1.5, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmax, -1.0, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmax, -2.0, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmin, 0.5, NGRID_OK);
    set_f_expect(ctx, sim, bmax, 0.5, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmax, 0.25, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmax, 0.75, NGRID_OK);
    set_f_expect(ctx, sim, bmin, 0.75, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmin, -1.0, NGRID_OK);
    set_f_expect(ctx, sim, bmax, 1.0, NGRID_OK);

    /* The far ends of the bounds, where the order allows them. */
    double lo_min, hi_min, lo_max, hi_max;
    bounds_of(bmin, &lo_min, &hi_min);
    bounds_of(bmax, &lo_max, &hi_max);
    if (isfinite(hi_max) && isfinite(hi_min)) {
        set_f_expect(ctx, sim, bmax, hi_max, NGRID_OK);
        set_f_expect(ctx, sim, bmin, hi_min, hi_min < hi_max ? NGRID_OK : NGRID_ERR_INVALID_ARG);
        set_f_expect(ctx, sim, bmin, -1.0, NGRID_OK);
        set_f_expect(ctx, sim, bmax, 1.0, NGRID_OK);
    }
    if (isfinite(lo_max) && isfinite(lo_min)) {
        set_f_expect(ctx, sim, bmin, lo_min, NGRID_OK);
        set_f_expect(ctx, sim, bmax, lo_max, lo_max > lo_min ? NGRID_OK : NGRID_ERR_INVALID_ARG);
        set_f_expect(ctx, sim, bmax, 1.0, NGRID_OK);
        set_f_expect(ctx, sim, bmin, -1.0, NGRID_OK);
    }
    ngrid_sim_destroy(sim);
}

static void test_radius_vs_box(void **state) {
    /* A particle must fit in the box: 2R < BOX_MAX - BOX_MIN, from either side. */
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 100, 3);
    const param_info *rad = find(NGRID_PARAM_PARTICLE_RADIUS);
    const param_info *bmin = find(NGRID_PARAM_BOX_MIN), *bmax = find(NGRID_PARAM_BOX_MAX);
    double lo_r, hi_r, lo_min, hi_min, lo_max, hi_max;
    bounds_of(rad, &lo_r, &hi_r);
    bounds_of(bmin, &lo_min, &hi_min);
    bounds_of(bmax, &lo_max, &hi_max);

    /* Box [-1, 1]: R = 1 is too big, R = 0.9 fits. */
    if (hi_r >= 1.0) set_f_expect(ctx, sim, rad, 1.0, NGRID_ERR_INVALID_ARG);
    if (hi_r >= 0.9) set_f_expect(ctx, sim, rad, 0.9, NGRID_OK);
    /* Now the box cannot shrink below 2R = 1.8. */
    set_f_expect(ctx, sim, bmax, 0.5, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, bmin, -0.5, NGRID_ERR_INVALID_ARG);
    set_f_expect(ctx, sim, rad, 1.0 / 64.0, NGRID_OK);
    set_f_expect(ctx, sim, bmax, 0.5, NGRID_OK);
    set_f_expect(ctx, sim, bmax, 1.0, NGRID_OK);

    /* The largest radius fits the widest box, if that one is wide enough. */
    if (isfinite(lo_min) && isfinite(hi_max) && isfinite(hi_r)) {
        set_f_expect(ctx, sim, bmin, lo_min, NGRID_OK);
        set_f_expect(ctx, sim, bmax, hi_max, NGRID_OK);
        set_f_expect(ctx, sim, rad, hi_r,
                     2.0 * hi_r < hi_max - lo_min ? NGRID_OK : NGRID_ERR_INVALID_ARG);
    }
    ngrid_sim_destroy(sim);
}

static void test_params_survive_scene(void **state) {
    /* Loading a scene or a state replaces particles, not parameters. */
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 256, 3);
    NGT_OK(ctx, ngrid_sim_set_param_f(sim, NGRID_PARAM_SPRING, 0.25));
    NGT_OK(ctx, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 3));
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 5));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    assert_true(get_f(ctx, sim, find(NGRID_PARAM_SPRING)) == 0.25);
    assert_int_equal(get_i(ctx, sim, find(NGRID_PARAM_NG_RADIUS)), 3);
    ngrid_sim_destroy(sim);
}

static void test_rejected_set_keeps_stepping(void **state) {
    /* A rejected value must not reach the device: the sim steps on as before. */
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = ngt_sim_create(ctx, 512, 3);
    float pos[512 * 3];
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_RANDOM, 9));
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_set_param_f(sim, NGRID_PARAM_TIME_STEP, NAN));
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 0));
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG, ngrid_sim_set_param_i(sim, NGRID_PARAM_NG_RADIUS, 9));
    NGT_OK(ctx, ngrid_sim_step(sim, 3));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, 512));
    assert_true(ngt_all_finite(pos, 512 * 3));
    ngrid_sim_destroy(sim);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bounds_sane),
        cmocka_unit_test(test_defaults_3d),
        cmocka_unit_test(test_defaults_2d),
        cmocka_unit_test(test_wrong_kind),
        cmocka_unit_test(test_int_bounds_3d),
        cmocka_unit_test(test_int_bounds_2d),
        cmocka_unit_test(test_float_bounds_3d),
        cmocka_unit_test(test_float_bounds_2d),
        cmocka_unit_test(test_box_order),
        cmocka_unit_test(test_radius_vs_box),
        cmocka_unit_test(test_params_survive_scene),
        cmocka_unit_test(test_rejected_set_keeps_stepping),
    };
    return cmocka_run_group_tests_name("params", tests, ngt_group_setup, ngt_group_teardown);
}
