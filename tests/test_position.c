/* test_position: NGRID_INTEGRATOR_POSITION, the position-level contact
 * solver (issue 20).
 * - A resting stack (a 3D column and a 2D pile, every method) stays within
 *   0.05 R of overlap for 2,000 steps at the sample's time step.
 * - A head-on impact at 5 x 2R/dt per particle neither tunnels (the pair
 *   keeps its order along the axis, and stays 2R apart within 5%) nor
 *   explodes (finite, no speed above the impact's), on the methods whose
 *   neighbour sets reach that far in one step (brute force, the
 *   neighborhood grid).
 * - With COMPLIANCE = 1/SPRING (physical) and no damping, POSITION is the
 *   implicit spring: on a two-particle collision it agrees with the
 *   converged explicit (SYMPLECTIC_EULER, dt = 1/512) trajectory after the
 *   bounce, within POSITION_PAIR_TOLERANCE, and its error shrinks with dt.
 * - The stress rows' short versions: the 3D paper scene's long run
 *   (penetration < 0.1 R), the dam and the injection's first steps
 *   (< 0.25 R), 0 non-finite and 0 escaped.
 * - A follower behind a leader that a wall stops within the step does not
 *   land on it, with substeps and with one list per step.
 * - A pair at rest pressed onto the ceiling or under the collider (the
 *   upper one on the surface, the lower overlapping it by 1 R) is apart
 *   within 0.05 R after one step: the blocked share goes to the free one.
 * - Listed once per step, the lists hold the pairs touching at the step's
 *   end (the 3D paper collapse: all of them on the uniform grid, all but
 *   0.1% on the neighborhood grid).
 * - The 2D paper pile at rest stays at rest: its total energy never rises
 *   more than 1% of |E_0| (the split impulse: leftover overlap is pushed
 *   out without speed).
 * - Same input, same bits; the list's overflow is counted, not hidden.
 * - Bad input: SOLVER_ITERATIONS outside 1..256 and a negative COMPLIANCE
 *   are rejected with a message, and nothing changes. */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static const char *method_name(int method) { return ngrid_method_name(method); }

/* A sim on POSITION with the sample's material in physical units (its
 * impulse-form values / its dt 0.5), built once specialized. The
 * neighborhood grid keeps the library's default recall target (its window
 * and exact completion: a fixed r = 2 window misses contacts in a pile,
 * and then no solver can keep them apart), without LEAST_COST, so that
 * runs repeat bit for bit. */
static ngrid_sim *position_sim(ngrid_context *ctx, uint32_t n, uint32_t dims, int method) {
    ngrid_sim *sim = ngt_sim_create(ctx, n, dims);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 0);
    ngt_set_f(ctx, sim, NGRID_PARAM_RECALL_TARGET, 0.99);
    ngt_set_i(ctx, sim, NGRID_PARAM_LEAST_COST, 0);
    ngt_set_i(ctx, sim, NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_POSITION);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, method);
    ngt_set_f(ctx, sim, NGRID_PARAM_SPRING, 1.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_DAMPING, 0.04);
    ngt_set_f(ctx, sim, NGRID_PARAM_SHEAR, 0.2);
    return sim;
}

static void expect_sound(ngrid_context *ctx, ngrid_sim *sim, const char *what, int step) {
    double nonfinite = ngt_metric(ctx, sim, NGRID_METRIC_NONFINITE);
    double escaped = ngt_metric(ctx, sim, NGRID_METRIC_ESCAPED);
    if (nonfinite != 0.0 || escaped != 0.0)
        fail_msg("%s, step %d: NONFINITE %g, ESCAPED %g", what, step, nonfinite, escaped);
}

/* Steps `steps`, measuring the exact max penetration every `every`; fails
 * past limit (R); returns the largest seen. */
static double watch_penetration(ngrid_context *ctx, ngrid_sim *sim, int steps, int every,
                                double limit, const char *what) {
    double worst = 0.0;
    for (int s = every; s <= steps; s += every) {
        NGT_OK(ctx, ngrid_sim_step(sim, (uint32_t)every));
        expect_sound(ctx, sim, what, s);
        double pen = ngt_metric(ctx, sim, NGRID_METRIC_MAX_PENETRATION);
        if (pen > worst) worst = pen;
        if (!(pen < limit))
            fail_msg("%s, step %d: max penetration %.4f R (limit %.3g R)", what, s, pen, limit);
    }
    printf("  %s: max penetration %.4f R over %d steps\n", what, worst, steps);
    return worst;
}

/* ---- resting stack ---- */

#define STACK_STEPS 2000
#define STACK_LIMIT 0.05 /* R */

/* 3D: a column of 16 touching spheres on the floor; 2D: a 16 x 16 square
 * pile of touching discs on the floor (every particle 2R from its
 * neighbours, a 1e-3 R jitter so that no two share an x). */
static void stack_positions(uint32_t dims, uint32_t n, float radius, float *pos) {
    uint64_t rng = 7;
    for (uint32_t i = 0; i < n; i++) {
        float *p = pos + (size_t)i * dims;
        uint32_t col = dims == 3 ? 0 : i % 16, row = dims == 3 ? i : i / 16;
        p[0] = -0.5f + 2.0f * radius * (float)col + ngt_uniform(&rng, -1e-3f, 1e-3f) * radius;
        p[1] = -1.0f + radius + 2.0f * radius * (float)row;
        if (dims == 3) p[2] = ngt_uniform(&rng, -1e-3f, 1e-3f) * radius;
    }
}

/* The 3D column on every method; the 2D pile on the exact ones: the
 * neighborhood grid's window misses contacts when that square pile shears
 * over (measured: 1.7 R at step 100 with its recall target, 1.9 R at a
 * fixed r = 2), which no solver of listed contacts can undo. */
static void test_resting_stack(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const int methods[] = {NGRID_METHOD_UNIFORM_GRID, NGRID_METHOD_BRUTE_FORCE,
                           NGRID_METHOD_NEIGHBORHOOD_GRID};
    for (uint32_t dims = 2; dims <= 3; dims++) {
        const uint32_t n = dims == 3 ? 16 : 256;
        for (size_t m = 0; m < sizeof methods / sizeof methods[0] - (dims == 2); m++) {
            ngrid_sim *sim = position_sim(ctx, n, dims, methods[m]);
            ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
            float radius = ngt_radius(sim);
            float *pos = ngt_alloc(sizeof(float) * n * dims);
            stack_positions(dims, n, radius, pos);
            NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, n));
            char what[64];
            snprintf(what, sizeof what, "resting stack, %uD, %s", (unsigned)dims,
                     method_name(methods[m]));
            watch_penetration(ctx, sim, STACK_STEPS, 100, STACK_LIMIT, what);
            free(pos);
            ngrid_sim_destroy(sim);
        }
    }
}

/* ---- head-on impact ---- */

#define IMPACT_SPEED 5.0 /* x 2R/dt, each particle */

static void test_head_on_impact(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const int methods[] = {NGRID_METHOD_BRUTE_FORCE, NGRID_METHOD_NEIGHBORHOOD_GRID};
    for (uint32_t dims = 2; dims <= 3; dims++) {
        for (size_t m = 0; m < sizeof methods / sizeof methods[0]; m++) {
            ngrid_sim *sim = position_sim(ctx, 2, dims, methods[m]);
            ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_Y, 0.0);
            ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
            float radius = ngt_radius(sim);
            double dt = 0.5;
            float speed = (float)(IMPACT_SPEED * 2.0 * radius / dt);
            /* 0.3 apart: they meet inside a step, whichever. */
            float pos[6] = {0}, vel[6] = {0};
            pos[0] = -0.15f;
            pos[dims] = 0.15f;
            pos[1] = 0.01f * radius; /* slightly off-axis */
            vel[0] = speed;
            vel[dims] = -speed;
            NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, 2));
            char what[64];
            snprintf(what, sizeof what, "head-on impact, %uD, %s", (unsigned)dims,
                     method_name(methods[m]));
            for (int s = 1; s <= 20; s++) {
                NGT_OK(ctx, ngrid_sim_step(sim, 1));
                expect_sound(ctx, sim, what, s);
                NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, 2));
                /* Tunnelling: A passed B. Overlap: closer than 2R (5%). The
                 * pair may slide apart sideways (it met 0.01 R off-axis). */
                float gap = pos[dims] - pos[0], distance2 = 0.0f;
                for (uint32_t a = 0; a < dims; a++)
                    distance2 += (pos[dims + a] - pos[a]) * (pos[dims + a] - pos[a]);
                if (!(gap > 0.0f))
                    fail_msg("%s, step %d: x_B - x_A = %g: tunnelled", what, s, (double)gap);
                if (!(distance2 > 4.0f * radius * radius * 0.95f * 0.95f))
                    fail_msg("%s, step %d: %g apart (2R = %g): overlapping", what, s,
                             (double)sqrtf(distance2), 2.0 * radius);
                for (uint32_t a = 0; a < 2 * dims; a++)
                    if (!(fabsf(vel[a]) <= speed * 1.0001f))
                        fail_msg("%s, step %d: velocity component %g above the impact's %g", what,
                                 s, (double)vel[a], (double)speed);
            }
            printf("  %s: x_B - x_A %.3f R after 20 steps, vx %.3g / %.3g, vy %.3g / %.3g\n", what,
                   (double)((pos[dims] - pos[0]) / radius), (double)vel[0], (double)vel[dims],
                   (double)vel[1], (double)vel[dims + 1]);
            ngrid_sim_destroy(sim);
        }
    }
}

/* ---- a follower behind a leader that a wall stops ---- */

/* Two particles at IMPACT_SPEED toward the +x wall, the follower
 * FOLLOW_GAP R behind, the leader 4 R from where it touches the wall:
 * their relative motion is 0, so straight paths alone never bring the pair
 * within the list's 2.25 R, yet the wall stops the leader within the step
 * and the follower lands on it. Substeps (the default) list anew; the
 * list's reach also grows by the pair's travel (position_may_touch), which
 * covers it with one list per step (MAX_SUBSTEPS 1; 2 R of overlap before
 * that reach). The largest overlap over FOLLOW_STEPS steps, in R. */
#define FOLLOW_GAP 2.42
#define FOLLOW_STEPS 4
static double follower_overlap(ngrid_context *ctx, int method, int64_t max_substeps) {
    ngrid_sim *sim = position_sim(ctx, 2, 3, method);
    ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_Y, 0.0);
    ngt_set_i(ctx, sim, NGRID_PARAM_MAX_SUBSTEPS, max_substeps);
    float radius = ngt_radius(sim);
    float speed = (float)(IMPACT_SPEED * 2.0 * radius / 0.5);
    float lead = 1.0f - 5.0f * radius;
    float pos[6] = {lead, 0, 0, lead - (float)FOLLOW_GAP * radius, 0, 0};
    float vel[6] = {speed, 0, 0, speed, 0, 0};
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, 2));
    double worst = 0.0;
    for (int s = 1; s <= FOLLOW_STEPS; s++) {
        NGT_OK(ctx, ngrid_sim_step(sim, 1));
        expect_sound(ctx, sim, "follower", s);
        worst = fmax(worst, ngt_metric(ctx, sim, NGRID_METRIC_MAX_PENETRATION));
    }
    ngrid_sim_destroy(sim);
    return worst;
}

static void test_follower_substeps(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const int methods[] = {NGRID_METHOD_UNIFORM_GRID, NGRID_METHOD_BRUTE_FORCE};
    for (size_t m = 0; m < sizeof methods / sizeof methods[0]; m++) {
        double substepped = follower_overlap(ctx, methods[m], NGRIDI_MAX_SUBSTEPS);
        double once = follower_overlap(ctx, methods[m], 1);
        printf("  follower at a wall, %s: max overlap %.4f R with substeps, %.4f R with one "
               "list per step\n",
               method_name(methods[m]), substepped, once);
        if (!(substepped < 0.05) || !(once < 0.05))
            fail_msg("%s: the follower overlaps its leader by %.4f R with substeps, %.4f R "
                     "with one list per step",
                     method_name(methods[m]), substepped, once);
    }
}

/* ---- a pair pressed onto a wall or the collider ---- */

#define PRESSED_OVERLAP 1.0 /* R, at the start */
#define PRESSED_LIMIT 0.05  /* R, after one step */

/* Two particles at rest, one on a surface and the other overlapping it by
 * PRESSED_OVERLAP on the far side, in line with gravity: under the ceiling,
 * and under the collider. Shock propagation gives the upper one ~1.9 of
 * the pair's 2 shares, which the surface blocks, so the lower one must
 * take the whole correction: one step separates them. */
static void test_pressed_on_surface(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++) {
        for (int surface = 0; surface < 2; surface++) {
            ngrid_sim *sim = position_sim(ctx, 2, dims, NGRID_METHOD_BRUTE_FORCE);
            float radius = ngt_radius(sim);
            double top = 0.0, centre[3] = {0.0, 0.0, 0.0}, collider_radius = 0.0;
            NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_BOX_MAX, &top));
            top -= radius; /* the ceiling's contact height */
            if (surface == 1) {
                /* The collider where the box leaves room below it. */
                collider_radius = 0.1;
                ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_X, centre[0]);
                ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_Y, centre[1]);
                ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_Z, centre[2]);
                ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_RADIUS, collider_radius);
                top = centre[1] - collider_radius - radius;
            }
            float pos[6] = {0};
            pos[1] = (float)top;
            pos[dims + 1] = (float)(top - (2.0 - PRESSED_OVERLAP) * radius);
            NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, 2));
            char what[64];
            snprintf(what, sizeof what, "pressed under the %s, %uD",
                     surface ? "collider" : "ceiling", (unsigned)dims);
            watch_penetration(ctx, sim, 1, 1, PRESSED_LIMIT, what);
            ngrid_sim_destroy(sim);
        }
    }
}

/* ---- agreement with the explicit integrator ---- */

/* Relative to the incoming relative speed: the outgoing velocities, and
 * the positions after the bounce in R. */
#define POSITION_PAIR_TOLERANCE 0.05
#define PAIR_SPRING 1.0
#define PAIR_SPEED 0.002 /* each, toward the other: peak overlap ~0.18 R */
#define PAIR_TIME 8.0

/* x of both particles and their x velocities after PAIR_TIME. */
static void pair_run(ngrid_context *ctx, int integrator, double dt, double out[4]) {
    ngrid_sim *sim = ngt_sim_create(ctx, 2, 3);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 0);
    ngt_set_i(ctx, sim, NGRID_PARAM_INTEGRATOR, integrator);
    ngt_set_i(ctx, sim, NGRID_PARAM_METHOD, NGRID_METHOD_BRUTE_FORCE);
    ngt_set_i(ctx, sim, NGRID_PARAM_SOLVER_ITERATIONS, 16);
    ngt_set_f(ctx, sim, NGRID_PARAM_TIME_STEP, dt);
    ngt_set_f(ctx, sim, NGRID_PARAM_SPRING, PAIR_SPRING);
    ngt_set_f(ctx, sim, NGRID_PARAM_COMPLIANCE, 1.0 / PAIR_SPRING);
    ngt_set_f(ctx, sim, NGRID_PARAM_DAMPING, 0.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_SHEAR, 0.0);
    ngt_set_f(ctx, sim, NGRID_PARAM_GRAVITY_Y, 0.0);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
    float radius = ngt_radius(sim);
    float pos[6] = {-radius - 0.002f, 0, 0, radius + 0.002f, 0, 0};
    float vel[6] = {(float)PAIR_SPEED, 0, 0, -(float)PAIR_SPEED, 0, 0};
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, 2));
    NGT_OK(ctx, ngrid_sim_step(sim, (uint32_t)lround(PAIR_TIME / dt)));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, vel, 2));
    out[0] = pos[0];
    out[1] = pos[3];
    out[2] = vel[0];
    out[3] = vel[3];
    ngrid_sim_destroy(sim);
}

/* The largest difference: positions in R, velocities per PAIR_SPEED. */
static double pair_error(const double *a, const double *b, double radius) {
    double e = 0.0;
    for (int k = 0; k < 2; k++)
        e = fmax(e, fabs(a[k] - b[k]) / radius);
    for (int k = 2; k < 4; k++)
        e = fmax(e, fabs(a[k] - b[k]) / PAIR_SPEED);
    return e;
}

static void test_pair_agrees_with_explicit(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const double radius = 1.0 / 64;
    double converged[4], coarse[4], fine[4];
    pair_run(ctx, NGRID_INTEGRATOR_SYMPLECTIC_EULER, 1.0 / 512, converged);
    pair_run(ctx, NGRID_INTEGRATOR_POSITION, 1.0 / 16, coarse);
    pair_run(ctx, NGRID_INTEGRATOR_POSITION, 1.0 / 64, fine);
    double e_coarse = pair_error(coarse, converged, radius);
    double e_fine = pair_error(fine, converged, radius);
    printf("  pair: explicit v_out %.6g; POSITION dt 1/16 v_out %.6g (error %.4f), dt 1/64 "
           "v_out %.6g (error %.4f)\n",
           converged[3], coarse[3], e_coarse, fine[3], e_fine);
    /* It bounced: the outgoing velocities point apart. */
    assert_true(converged[3] > 0.9 * PAIR_SPEED && fine[3] > 0.9 * PAIR_SPEED);
    if (!(e_fine < POSITION_PAIR_TOLERANCE))
        fail_msg("POSITION at dt 1/64 differs from the converged explicit run by %.4f "
                 "(tolerance %.3g)",
                 e_fine, POSITION_PAIR_TOLERANCE);
    /* First order (implicit Euler): 4x smaller dt, at least 2x smaller error. */
    if (!(e_fine < 0.5 * e_coarse))
        fail_msg("POSITION's error did not shrink with dt: %.4f at 1/16, %.4f at 1/64", e_coarse,
                 e_fine);
}

/* ---- the stress rows, short ---- */

/* The stress rows' sim: STRESS_PARTICLES on POSITION (position_sim),
 * specialized, in ngrid-bench stress's scaled box ([-b, b], b = the paper
 * block's side times 2R: 0.5 in 3D, 0.25 in 2D; the collider scaled by b),
 * with `scene` loaded (seed 1). */
#define STRESS_PARTICLES 4096
static ngrid_sim *stress_sim(ngrid_context *ctx, uint32_t dims, int method, int scene) {
    ngrid_sim *sim = position_sim(ctx, STRESS_PARTICLES, dims, method);
    uint32_t side = 1;
    while ((dims == 3 ? side * side * side : side * side) < STRESS_PARTICLES)
        side++;
    double b = side * 2.0 * ngt_radius(sim);
    ngt_set_f(ctx, sim, NGRID_PARAM_BOX_MIN, -b);
    ngt_set_f(ctx, sim, NGRID_PARAM_BOX_MAX, b);
    ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_X, -1.2 * b);
    ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_Y, -0.8 * b);
    ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_Z, 0.8 * b);
    ngt_set_f(ctx, sim, NGRID_PARAM_COLLIDER_RADIUS, 0.2 * b);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, scene, 1));
    return sim;
}

/* The stress injection's velocities, 5 x 2R/dt: even ids toward their
 * nearest wall, odd ids toward the box centre (so across one another). */
#define INJECTION_SPEED 5.0 /* x 2R/dt */
static void inject(ngrid_context *ctx, ngrid_sim *sim, uint32_t n, uint32_t dims) {
    double dt = 0.0, b = 0.0;
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_TIME_STEP, &dt));
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_BOX_MAX, &b));
    const float speed = (float)(INJECTION_SPEED * 2.0 * ngt_radius(sim) / dt);
    float *pos = ngt_alloc(sizeof(float) * n * dims), *vel = ngt_alloc(sizeof(float) * n * dims);
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, NULL, n));
    for (uint32_t i = 0; i < n; i++) {
        const float *p = pos + (size_t)i * dims;
        float *v = vel + (size_t)i * dims;
        double len = 0.0, gap = INFINITY;
        uint32_t wall = 0;
        for (uint32_t a = 0; a < dims; a++) {
            len += (double)p[a] * p[a];
            if (b - fabs(p[a]) < gap) gap = b - fabs(p[a]), wall = a;
        }
        for (uint32_t a = 0; a < dims; a++)
            v[a] = i % 2 == 0 ? (a == wall ? copysignf(speed, p[a]) : 0.0f)
                              : (float)(-speed * p[a] / sqrt(len));
    }
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, vel, n));
    free(pos);
    free(vel);
}

/* The stress rows' targets, short: on the exact uniform grid (the stress
 * default) the long run for 1,000 steps (the collapse and its settling;
 * the full row runs --long-steps), the dam and the injection's first
 * INJECTION_STEPS steps, every step (its deepest overlaps come in steps
 * 1-40, while the fast particles land); the dam on the neighborhood grid
 * too (the stress's dam row). */
#define INJECTION_STEPS 60
static void test_stress_rows_short(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = stress_sim(ctx, 3, NGRID_METHOD_UNIFORM_GRID, NGRID_SCENE_PAPER);
    watch_penetration(ctx, sim, 1000, 5, 0.1, "long run, 3D paper, 4096, ug");
    ngrid_sim_destroy(sim);
    sim = stress_sim(ctx, 3, NGRID_METHOD_UNIFORM_GRID, NGRID_SCENE_DAM);
    watch_penetration(ctx, sim, 1000, 5, 0.25, "dam, 3D, 4096, ug");
    ngrid_sim_destroy(sim);
    sim = stress_sim(ctx, 3, NGRID_METHOD_UNIFORM_GRID, NGRID_SCENE_RANDOM);
    inject(ctx, sim, STRESS_PARTICLES, 3);
    watch_penetration(ctx, sim, INJECTION_STEPS, 1, 0.25, "injection, 3D, 4096, ug");
    ngrid_sim_destroy(sim);
    /* The window's path (no timed fallback to the uniform grid): every near
     * pair is completed, and checked again before it can close
     * (recall_check.c, hard contacts; 1.77 R when only the window's misses
     * were completed, every 10 steps). */
    sim = stress_sim(ctx, 3, NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_SCENE_DAM);
    ngt_set_i(ctx, sim, NGRID_PARAM_LEAST_COST, 0);
    watch_penetration(ctx, sim, 1000, 5, 0.25, "dam, 3D, 4096, ng");
    ngrid_sim_destroy(sim);
}

/* The 2D paper scene at the 2D defaults, 4,096 particles, in the bench's
 * scaled box ([-0.25, 0.25]): the pile settles and stays at rest, total
 * energy never above its start + PILE_2D_ENERGY_RISE of |start|, checked
 * every 10 steps over PILE_2D_STEPS. A solve that turned the overlap its
 * iterations leave into speed heated this pile (measured before the split
 * impulse: +69% of |E_0| by step 10; 0.155 R by step 1,540). */
#define PILE_2D_STEPS 600
#define PILE_2D_ENERGY_RISE 0.01

static void test_pile_2d_at_rest(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = stress_sim(ctx, 2, NGRID_METHOD_UNIFORM_GRID, NGRID_SCENE_PAPER);
    double e0 = ngt_metric(ctx, sim, NGRID_METRIC_TOTAL_ENERGY), highest = e0;
    for (int s = 10; s <= PILE_2D_STEPS; s += 10) {
        NGT_OK(ctx, ngrid_sim_step(sim, 10));
        expect_sound(ctx, sim, "2D pile", s);
        double e = ngt_metric(ctx, sim, NGRID_METRIC_TOTAL_ENERGY);
        if (e > highest) highest = e;
        if (!(e <= e0 + PILE_2D_ENERGY_RISE * fabs(e0)))
            fail_msg("2D pile, step %d: total energy %.9g above its start %.9g + %g%%", s, e, e0,
                     100.0 * PILE_2D_ENERGY_RISE);
    }
    double pen = ngt_metric(ctx, sim, NGRID_METRIC_MAX_PENETRATION);
    assert_true(pen < 0.05);
    printf("  2D pile, 4096: energy at most %+.3f%% of |E_0| over %d steps, end penetration "
           "%.4f R\n",
           100.0 * (highest - e0) / fabs(e0), PILE_2D_STEPS, pen);
    ngrid_sim_destroy(sim);
}

/* ---- listing once per step ---- */

/* Of the pairs touching (d < 2R, as the device tests it) at the end of a
 * sampled step, how many were not in that step's list (record i's or
 * j's); *touching gets the count. Reads the records and the lists the
 * step left on the device. */
static long unlisted_contacts(ngrid_context *ctx, ngrid_sim *sim, long *touching) {
    const uint32_t cells = sim->cells, cap = sim->position.cap, n = sim->particle_count;
    const uint32_t dims = sim->dims;
    const float two_r = 2.0f * ngt_radius(sim);
    float *rec = ngt_alloc((size_t)cells * 4 * sizeof(float));
    uint32_t *list = ngt_alloc((size_t)cells * cap * sizeof(uint32_t));
    uint32_t *len = ngt_alloc((size_t)cells * sizeof(uint32_t));
    NGT_OK(ctx, ngridi_sim_read_lattice(sim, rec, NULL, cells));
    assert_int_equal(clEnqueueReadBuffer(ctx->queue, sim->position.list, CL_TRUE, 0,
                                         (size_t)cells * cap * sizeof(uint32_t), list, 0, NULL,
                                         NULL),
                     CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(ctx->queue, sim->position.list_len, CL_TRUE, 0,
                                         (size_t)cells * sizeof(uint32_t), len, 0, NULL, NULL),
                     CL_SUCCESS);
    long missed = 0;
    *touching = 0;
    for (uint32_t i = 0; i < cells; i++) {
        uint32_t id_i;
        memcpy(&id_i, &rec[(size_t)i * 4 + 3], sizeof id_i);
        if (id_i >= n) continue;
        for (uint32_t j = i + 1; j < cells; j++) {
            uint32_t id_j;
            memcpy(&id_j, &rec[(size_t)j * 4 + 3], sizeof id_j);
            if (id_j >= n) continue;
            if (!ngt_contact(&rec[(size_t)i * 4], &rec[(size_t)j * 4], dims, two_r)) continue;
            int listed = 0;
            for (uint32_t k = 0; k < len[i] && !listed; k++)
                listed = list[(size_t)i * cap + k] == j;
            for (uint32_t k = 0; k < len[j] && !listed; k++)
                listed = list[(size_t)j * cap + k] == i;
            (*touching)++;
            missed += !listed;
        }
    }
    free(rec);
    free(list);
    free(len);
    return missed;
}

/* The 3D paper block's collapse, 4,096 particles: listed once per step
 * from the step's start, the uniform grid's lists hold every pair touching
 * at the step's end; the neighborhood grid's (its window and completion)
 * all but LISTED_NG_MISS_MAX of them (measured: 0 of 91,571 here, where
 * the collapse runs on its exact completion; 15 of 100,808 over 300 steps
 * with least cost on: pairs its window had not seen). */
#define LISTED_STEPS 150
#define LISTED_EVERY 15
#define LISTED_NG_MISS_MAX 1e-3
static void test_listed_once_per_step(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    const int methods[] = {NGRID_METHOD_UNIFORM_GRID, NGRID_METHOD_NEIGHBORHOOD_GRID};
    for (size_t m = 0; m < 2; m++) {
        ngrid_sim *sim = stress_sim(ctx, 3, methods[m], NGRID_SCENE_PAPER);
        long touching = 0, missed = 0;
        for (int s = LISTED_EVERY; s <= LISTED_STEPS; s += LISTED_EVERY) {
            NGT_OK(ctx, ngrid_sim_step(sim, LISTED_EVERY));
            long here = 0;
            missed += unlisted_contacts(ctx, sim, &here);
            touching += here;
        }
        printf("  listed once per step, %s: %ld of %ld touching pairs not listed\n",
               method_name(methods[m]), missed, touching);
        assert_true(touching > 0);
        if (methods[m] == NGRID_METHOD_UNIFORM_GRID && missed != 0)
            fail_msg("uniform grid: %ld of %ld touching pairs were not listed", missed, touching);
        if (!((double)missed <= LISTED_NG_MISS_MAX * (double)touching))
            fail_msg("%s: %ld of %ld touching pairs not listed (limit %g of them)",
                     method_name(methods[m]), missed, touching, LISTED_NG_MISS_MAX);
        ngrid_sim_destroy(sim);
    }
}

/* ---- determinism and the list's overflow ---- */

static uint64_t run_hash(ngrid_context *ctx, uint32_t dims) {
    ngrid_sim *sim = position_sim(ctx, 1024, dims, NGRID_METHOD_NEIGHBORHOOD_GRID);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
    NGT_OK(ctx, ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 3));
    NGT_OK(ctx, ngrid_sim_step(sim, 100));
    size_t k = (size_t)1024 * dims;
    float *pos = ngt_alloc(2 * k * sizeof(float));
    NGT_OK(ctx, ngrid_sim_read_state(sim, pos, pos + k, 1024));
    uint64_t h = ngt_fnv1a64(NGT_FNV_OFFSET, pos, 2 * k * sizeof(float));
    free(pos);
    ngrid_sim_destroy(sim);
    return h;
}

static void test_deterministic(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    for (uint32_t dims = 2; dims <= 3; dims++)
        assert_true(run_hash(ctx, dims) == run_hash(ctx, dims));
}

static void test_overflow_counted(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    /* A normal pile drops nothing. */
    ngrid_sim *sim = position_sim(ctx, 1024, 3, NGRID_METHOD_BRUTE_FORCE);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
    NGT_OK(ctx, ngrid_sim_step(sim, 20));
    uint32_t dropped = 1;
    NGT_OK(ctx, ngridi_position_overflow(sim, &dropped));
    assert_int_equal(dropped, 0);
    /* 64 coincident particles: each may touch 63, more than the 32 a record lists. */
    float pos[64 * 3];
    for (int i = 0; i < 64 * 3; i++)
        pos[i] = 0.0f;
    ngrid_sim_destroy(sim);
    sim = position_sim(ctx, 64, 3, NGRID_METHOD_BRUTE_FORCE);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
    NGT_OK(ctx, ngrid_sim_write_state(sim, pos, NULL, 64));
    NGT_OK(ctx, ngrid_sim_step(sim, 1));
    NGT_OK(ctx, ngridi_position_overflow(sim, &dropped));
    assert_int_equal(dropped, 64 * (63 - 32));
    /* Still sound, and they come apart. */
    NGT_OK(ctx, ngrid_sim_step(sim, 500));
    expect_sound(ctx, sim, "64 coincident", 501);
    ngrid_sim_destroy(sim);
}

/* ---- bad input ---- */

static void test_bad_input(void **state) {
    ngrid_context *ctx = ngt_ctx(state);
    ngrid_sim *sim = position_sim(ctx, 256, 3, NGRID_METHOD_NEIGHBORHOOD_GRID);
    ngt_set_i(ctx, sim, NGRID_PARAM_SPECIALIZE, 1);
    NGT_OK(ctx, ngrid_sim_step(sim, 5));
    size_t k = 256 * 3;
    float *before = ngt_alloc(2 * k * sizeof(float)), *after = ngt_alloc(2 * k * sizeof(float));
    NGT_OK(ctx, ngrid_sim_read_state(sim, before, before + k, 256));
    int64_t iterations = 0;
    double compliance = -1.0;
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_SOLVER_ITERATIONS, &iterations));
    assert_int_equal(iterations, NGRIDI_SOLVER_ITERATIONS);
    const int64_t bad_iterations[] = {0, -1, 257, INT64_MAX};
    for (size_t i = 0; i < sizeof bad_iterations / sizeof bad_iterations[0]; i++) {
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG,
                   ngrid_sim_set_param_i(sim, NGRID_PARAM_SOLVER_ITERATIONS, bad_iterations[i]));
        assert_non_null(strstr(ngrid_context_errmsg(ctx), "SOLVER_ITERATIONS"));
    }
    const double bad_compliance[] = {-1e-9, -1.0, NAN, 1e7};
    for (size_t i = 0; i < sizeof bad_compliance / sizeof bad_compliance[0]; i++) {
        NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG,
                   ngrid_sim_set_param_f(sim, NGRID_PARAM_COMPLIANCE, bad_compliance[i]));
        assert_non_null(strstr(ngrid_context_errmsg(ctx), "COMPLIANCE"));
    }
    /* An integrator past POSITION is no integrator. */
    NGT_EXPECT(ctx, NGRID_ERR_INVALID_ARG,
               ngrid_sim_set_param_i(sim, NGRID_PARAM_INTEGRATOR, NGRID_INTEGRATOR_POSITION + 1));
    int64_t now_iterations = -1, integrator = -1;
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_SOLVER_ITERATIONS, &now_iterations));
    NGT_OK(ctx, ngrid_sim_get_param_f(sim, NGRID_PARAM_COMPLIANCE, &compliance));
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_INTEGRATOR, &integrator));
    assert_int_equal(now_iterations, iterations);
    assert_true(compliance == 0.0);
    assert_int_equal(integrator, NGRID_INTEGRATOR_POSITION);
    NGT_OK(ctx, ngrid_sim_read_state(sim, after, after + k, 256));
    assert_memory_equal(before, after, 2 * k * sizeof(float));
    double lo = 0, hi = 0;
    NGT_OK(ctx, ngrid_param_bounds(NGRID_PARAM_SOLVER_ITERATIONS, &lo, &hi));
    assert_true(lo == 1 && hi == 256);
    NGT_OK(ctx, ngrid_param_bounds(NGRID_PARAM_COMPLIANCE, &lo, &hi));
    assert_true(lo == 0 && hi == 1e6);
    free(before);
    free(after);
    ngrid_sim_destroy(sim);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_overflow_counted),
        cmocka_unit_test(test_pair_agrees_with_explicit),
        cmocka_unit_test(test_head_on_impact),
        cmocka_unit_test(test_follower_substeps),
        cmocka_unit_test(test_resting_stack),
        cmocka_unit_test(test_stress_rows_short),
        cmocka_unit_test(test_listed_once_per_step),
        cmocka_unit_test(test_pressed_on_surface),
        cmocka_unit_test(test_pile_2d_at_rest),
    };
    return cmocka_run_group_tests_name("position", tests, ngt_group_setup, ngt_group_teardown);
}
