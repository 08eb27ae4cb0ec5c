/* ngrid: real-time particle simulation on the neighborhood grid, in C99 + OpenCL.
 *
 * The one public header. Conventions (see also the README):
 * - Every fallible function returns int: NGRID_OK (0) or a negative NGRID_ERR_*.
 * - Only fixed-width integers, size_t, float, double, const char * and opaque
 *   pointers cross the API: no struct by value, no union, no varargs.
 * - Bulk data is caller-owned memory with an explicit element count.
 * - *_destroy(NULL) is a no-op. The library never prints, aborts or exits:
 *   it returns a status and leaves a message in ngrid_context_errmsg().
 * - Threads: different contexts (each with its sims) may be used from
 *   different threads at once; one context and its sims from one thread at a
 *   time.
 */
#ifndef NGRID_NGRID_H
#define NGRID_NGRID_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(NGRID_STATIC_DEFINE)
#define NGRID_API
#elif defined(_WIN32)
#ifdef NGRID_BUILDING_LIBRARY
#define NGRID_API __declspec(dllexport)
#else
#define NGRID_API __declspec(dllimport)
#endif
#elif defined(__GNUC__)
#define NGRID_API __attribute__((visibility("default")))
#else
#define NGRID_API
#endif

/* ---- Version ------------------------------------------------------------ */

#define NGRID_VERSION_MAJOR 0
#define NGRID_VERSION_MINOR 1
#define NGRID_VERSION_PATCH 0
#define NGRID_VERSION_NUMBER                                                                       \
    (NGRID_VERSION_MAJOR * 10000 + NGRID_VERSION_MINOR * 100 + NGRID_VERSION_PATCH)
#define NGRID_VERSION_STRING "0.1.0"

/* The version the library was built as (may differ from the header's). */
NGRID_API int ngrid_version_number(void);
NGRID_API const char *ngrid_version_string(void);

/* ---- Status codes (values pinned, never reused) ------------------------- */

#define NGRID_OK 0
#define NGRID_ERR_INVALID_ARG (-1)   /* NULL, unknown enum, out of bounds, NaN/Inf */
#define NGRID_ERR_OUT_OF_MEMORY (-2) /* host or device allocation failed */
#define NGRID_ERR_NO_DEVICE (-3)     /* no OpenCL platform/device matches */
#define NGRID_ERR_BUILD (-4)         /* kernel build failed; errmsg has the log */
#define NGRID_ERR_OPENCL (-5)        /* an OpenCL call failed; errmsg names it */
#define NGRID_ERR_UNSUPPORTED (-6)   /* the device or build lacks a feature */
#define NGRID_ERR_STATE (-7)         /* call not valid now */

/* Static text for any int (unknown values get a generic text). Never NULL. */
NGRID_API const char *ngrid_status_string(int status);

/* ---- Devices and contexts ----------------------------------------------- */

typedef struct ngrid_context ngrid_context;

/* Number of OpenCL devices over all platforms; 0 when there are none. */
NGRID_API int ngrid_device_count(void);

/* Writes "platform / device" for device `index` (0..count-1) into buf,
 * NUL-terminated and truncated to cap bytes (cap >= 1).
 * Errors: INVALID_ARG (buf NULL, cap 0, index out of range). */
NGRID_API int ngrid_device_name(int index, char *buf, size_t cap);

/* Creates a context (device, queue, program cache) on the device that
 * device_spec names:
 *   NULL or ""  the environment variable NGRID_DEVICE if set, else the first
 *               GPU, else the first device;
 *   "3"         the device with that index (as ngrid_device_name counts);
 *   "pthread"   the first device whose platform or device name contains the
 *               text, case-insensitive.
 * *out is set even on failure where memory allows, so ngrid_context_errmsg
 * can explain it; destroy it either way.
 * Errors: INVALID_ARG (out NULL), NO_DEVICE, OPENCL, OUT_OF_MEMORY. */
NGRID_API int ngrid_context_create(const char *device_spec, ngrid_context **out);

/* Destroys a context. Destroy its sims first. NULL is a no-op. */
NGRID_API void ngrid_context_destroy(ngrid_context *ctx);

/* "platform / device" of the context's device; "" if it has none. */
NGRID_API const char *ngrid_context_device_name(const ngrid_context *ctx);

/* The last detailed message left by a call on this context or its sims
 * (a build log, the failing OpenCL call, the argument that was rejected).
 * "" when nothing failed yet. ctx NULL gives a static text. */
NGRID_API const char *ngrid_context_errmsg(const ngrid_context *ctx);

/* ---- Simulations -------------------------------------------------------- */

typedef struct ngrid_sim ngrid_sim;

/* Methods (NGRID_PARAM_METHOD). */
#define NGRID_METHOD_NEIGHBORHOOD_GRID 1
#define NGRID_METHOD_UNIFORM_GRID 2
#define NGRID_METHOD_BRUTE_FORCE 3

/* The method's short name ("ng", "ug", "brute": the names ngrid-bench and
 * the viewer take), or NULL for a value that names no method. Lets a tool
 * list every method without a table of its own. */
NGRID_API const char *ngrid_method_name(int method);

/* Sorts of the neighborhood grid (NGRID_PARAM_SORT). */
#define NGRID_SORT_FULL 1        /* bitonic per axis, every step */
#define NGRID_SORT_INCREMENTAL 2 /* odd-even transposition passes */

/* Lattice shapes of the neighborhood grid (NGRID_PARAM_LATTICE). */
#define NGRID_LATTICE_AUTO                                                                         \
    1 /* cells per axis in proportion to the particles' occupied extents (any                      \
         integers), re-chosen as they move; the default */
#define NGRID_LATTICE_CUBIC 2 /* the power-of-two near-cube of the first release */

/* Integrators (NGRID_PARAM_INTEGRATOR). With relPos = pB - pA, n its unit
 * vector, relVel = vB - vA and overlap = 2R - |relPos|, every contact gives
 *   F = -SPRING*overlap*n + DAMPING*relVel + SHEAR*(relVel - (relVel.n)n)
 *       + ATTRACTION*relPos.
 * EULER (the NVIDIA particles sample, the default) adds F to the velocity as
 *   an impulse (unit mass, the time step folded into the parameters):
 *   v += F + collider;  v += g*dt;  v *= GLOBAL_DAMPING;  p += v*dt.
 * SYMPLECTIC_EULER and VERLET take F as an acceleration in physical units:
 *   v += (F + collider + g)*dt/m, then the same damping and p += v*dt.
 *   m guards stiff piles (mass scaling): for a particle in c contacts (the
 *   collider counts) s = c*((SPRING + |ATTRACTION|)*dt^2 + 2*(DAMPING +
 *   SHEAR)*dt), and m = max(1, s/1.9). m > s/2 keeps the explicit step
 *   stable by Gershgorin's bound for overlaps below R, whatever the
 *   arrangement of contacts; below s = 1.9 the step is the plain one, so
 *   as dt shrinks m becomes 1, and the rest state is unchanged.
 *   VERLET is leapfrog: the stored velocity is the half-step one, and the
 *   first step after a scene load or state write kicks by dt/2.
 * So EULER with parameters s at time step dt is the physical form with
 * s/dt: SPRING_physical = SPRING_euler/dt, likewise DAMPING, SHEAR and
 * ATTRACTION. Walls clamp and reflect (BOUNDARY_DAMPING) for all three.
 * POSITION is a position-based contact solver (XPBD) on the same neighbour
 *   sets: each step the method lists, per particle, the partners whose
 *   straight-line relative motion over dt comes within 2.25R (once per
 *   step: a contact between two particles that were farther apart at the
 *   step's start waits for the next step; on the neighborhood grid with a
 *   recall target the recall check hands every pair within max(0.5 R, what
 *   the fastest particle closes head-on in a step) of touching to the exact
 *   completion, not only the window's misses, and comes again before such
 *   a pair can close that gap, every step while particles move fast); it
 *   predicts p* = p + dt*v after
 *   v += g*dt, GLOBAL_DAMPING and MAX_SPEED; then SOLVER_ITERATIONS Jacobi
 *   iterations project every listed contact to |relPos| >= 2R (compliance
 *   COMPLIANCE, 0 = rigid: XPBD with alpha = COMPLIANCE, so COMPLIANCE =
 *   1/SPRING_physical is the implicit spring), each particle averaging its
 *   own corrections, then the collider and the walls; v = (p* - p)/dt.
 *   Rigid, a split impulse: a pair that began the step less than 0.025 R
 *   inside 2R is only kept from closing further, then SOLVER_ITERATIONS
 *   more iterations push what overlap is left out to 2R, moving the
 *   particles without changing v (the overlap iterations leave turns into
 *   no speed, so a pile at rest stays at rest), and
 *   DAMPING and SHEAR (physical units, as SYMPLECTIC_EULER) act on the
 *   relative velocity of the contacts at the end, each contact removing at
 *   most its share of it; walls reflect by BOUNDARY_DAMPING. SPRING and
 *   ATTRACTION are not used. Deterministic, no float atomics. */
#define NGRID_INTEGRATOR_EULER 1
#define NGRID_INTEGRATOR_SYMPLECTIC_EULER 2
#define NGRID_INTEGRATOR_VERLET 3
#define NGRID_INTEGRATOR_POSITION 4

/* Particle shapes (NGRID_PARAM_SHAPE). */
#define NGRID_SHAPE_SPHERE 1 /* circle in 2D */
#define NGRID_SHAPE_BOX                                                                            \
    2 /* axis-aligned, half-size R: normal along the axis of least                                 \
         overlap, overlap = 2R - |relPos| on that axis */

/* Parameters. Integer ones (set/get_param_i) are 1xx, float ones 2xx.
 *
 * Defaults: the NVIDIA particles sample's (TIME_STEP 0.5, SPRING 0.5,
 * DAMPING 0.02, SHEAR 0.1, BOUNDARY_DAMPING -0.5, the [-1, 1] box). Two
 * differ by dims. PARTICLE_RADIUS: 1/64 in 3D, 1/512 in 2D, so that 262,144
 * particles fill the box either way. GRAVITY_Y: -0.0003 in 3D, -1e-7 in 2D.
 * Why: under EULER a resting pile H particles high presses its foot
 * together in proportion to H*|g|*dt/SPRING (over R: in radii), and SPRING
 * cannot rise (EULER is stable to about 2*c*SPRING < 4, c = 6 neighbours in
 * a packed 2D pile). At R = 1/512 the sample's gravity crushes the 2D piles
 * (2 R of overlap, particles through each other, from 1,024 particles up);
 * -1e-7 holds the default paper scene's pile at every sweep size,
 * 1,024..262,144: at most 0.29 R while the lattice settles, 0.18 R at rest
 * at 262,144 (0.02-0.07 R up to 65,536). The price: a 2D scene falls about
 * 55 times slower than at -0.0003. In 3D the sample's value stands (the
 * paper's physics), though its 262,144 pile in the full box, where
 * H*|g|*dt/SPRING is 1.2 R, is past what the spring holds. */
#define NGRID_PARAM_METHOD 100
#define NGRID_PARAM_NG_RADIUS 101 /* extended Moore radius r, 1..8 */
#define NGRID_PARAM_SORT 102
#define NGRID_PARAM_SORT_PASSES 103
#define NGRID_PARAM_INTEGRATOR 104
#define NGRID_PARAM_SHAPE 105
#define NGRID_PARAM_SPECIALIZE 106
#define NGRID_PARAM_WALLS 107 /* 1: the box's walls collide; 0: an open box */
#define NGRID_PARAM_TIMINGS                                                                        \
    108                         /* 1: keep the last step's profiling events for                    \
                                   ngrid_sim_phase_ms; 0: none (phase_ms gives STATE) */
#define NGRID_PARAM_LATTICE 109 /* NGRID_LATTICE_*, default AUTO */
/* Jacobi iterations per step of NGRID_INTEGRATOR_POSITION, 1..256. */
#define NGRID_PARAM_SOLVER_ITERATIONS 110
#define NGRID_PARAM_TIME_STEP 200
#define NGRID_PARAM_PARTICLE_RADIUS 201 /* may change at any time */
#define NGRID_PARAM_SPRING 202
#define NGRID_PARAM_DAMPING 203
#define NGRID_PARAM_SHEAR 204
#define NGRID_PARAM_ATTRACTION 205
#define NGRID_PARAM_BOUNDARY_DAMPING 206
#define NGRID_PARAM_GLOBAL_DAMPING 207
#define NGRID_PARAM_GRAVITY_X 208
#define NGRID_PARAM_GRAVITY_Y 209
#define NGRID_PARAM_GRAVITY_Z 210
#define NGRID_PARAM_BOX_MIN 211 /* same on every axis; must stay < BOX_MAX */
#define NGRID_PARAM_BOX_MAX 212
#define NGRID_PARAM_COLLIDER_X 213
#define NGRID_PARAM_COLLIDER_Y 214
#define NGRID_PARAM_COLLIDER_Z 215
#define NGRID_PARAM_COLLIDER_RADIUS 216
#define NGRID_PARAM_MAX_SPEED 217 /* speed clamp per step; 0 = off */
/* NGRID_INTEGRATOR_POSITION's contact compliance (XPBD alpha, the inverse
 * of a stiffness in physical units), 0..1e6; 0 = rigid, the default. */
#define NGRID_PARAM_COMPLIANCE 219
/* The neighborhood grid keeps its estimated contact recall at or above this
 * (default 0.99): it picks the window's radius per lattice axis
 * (ngrid_sim_window_radius; NG_RADIUS then reads back the largest),
 * re-shapes the lattice, and where no window up to 8 per axis reaches it,
 * runs the exact uniform grid instead until one does. 0: the fixed,
 * symmetric NG_RADIUS of the first release. */
#define NGRID_PARAM_RECALL_TARGET 218
/* With a recall target, 1 (default): the exact uniform grid also runs where
 * it was timed cheaper on this device than the window that meets the target
 * (each is timed every few hundred steps), so the target costs the least
 * this device allows; the choice follows timings, so runs may differ. 0:
 * the uniform grid only where no window can meet the target: the same run
 * repeats bit for bit. */
#define NGRID_PARAM_LEAST_COST 111
/* Most substeps NGRID_INTEGRATOR_POSITION splits a step into, 1..256
 * (default 16; 1: one list and solve per step). A step whose fastest
 * particle would move more than R/4 runs n = ceil(4*speed*dt/R) substeps
 * of dt/n, up to this, each listing and solving anew (GLOBAL_DAMPING
 * applied as its n-th root), so that a contact a fast particle meets
 * after a deflection within the step is listed before it closes. Slower
 * steps run one, so a scene that moves less pays only for reading the
 * fastest speed back each step; one fast particle makes the whole step
 * substep. */
#define NGRID_PARAM_MAX_SUBSTEPS 112

/* Scenes (ngrid_sim_load_scene). */
#define NGRID_SCENE_PAPER 1     /* the NVIDIA sample's cubic lattice, jittered */
#define NGRID_SCENE_RANDOM 2    /* uniform in the box */
#define NGRID_SCENE_CLUSTERED 3 /* a few dense blobs and a thin rest */
#define NGRID_SCENE_DAM 4       /* a tall column that collapses */

/* Phases (ngrid_sim_phase_ms). */
#define NGRID_PHASE_ORGANIZE 1 /* sort, or hash + sort + cell ranges */
#define NGRID_PHASE_GATHER 2   /* gather + collide */
#define NGRID_PHASE_INTEGRATE 3
#define NGRID_PHASE_TOTAL 4           /* ORGANIZE + GATHER + INTEGRATE */
#define NGRID_PHASE_RECALL_ESTIMATE 5 /* the last recall check (host and device, wall time) */

/* Metrics (ngrid_sim_measure), on the current state. */
#define NGRID_METRIC_CONTACT_RECALL 1
#define NGRID_METRIC_FORCE_ERROR 2
#define NGRID_METRIC_KINETIC_ENERGY 3
#define NGRID_METRIC_TOTAL_ENERGY 4
#define NGRID_METRIC_MAX_PENETRATION 5
#define NGRID_METRIC_ESCAPED 6
#define NGRID_METRIC_NONFINITE 7
/* The contact recall the library estimated at its last check (an exact test
 * of a random sample of particles; 1 for the exact methods): no search runs
 * at the call. STATE before the first check. */
#define NGRID_METRIC_RECALL_ESTIMATE 8
/* Steps the neighborhood grid ran the exact completion (the uniform grid)
 * since the scene was loaded or the state written. */
#define NGRID_METRIC_FALLBACK_STEPS 9

#define NGRID_MAX_PARTICLES 16777216u

/* Creates a simulation of particle_count (1..NGRID_MAX_PARTICLES) particles in
 * dims (2 or 3) dimensions, with every parameter at its default and the
 * NGRID_SCENE_PAPER scene of seed 0 loaded.
 * *out is NULL on failure; the reason is in ngrid_context_errmsg(ctx).
 * Errors: INVALID_ARG, OUT_OF_MEMORY, BUILD, OPENCL. */
NGRID_API int ngrid_sim_create(ngrid_context *ctx, uint32_t particle_count, uint32_t dims,
                               ngrid_sim **out);

/* Destroys a simulation (before its context). NULL is a no-op. */
NGRID_API void ngrid_sim_destroy(ngrid_sim *sim);

/* Sets or reads one parameter. A value outside ngrid_param_bounds, an unknown
 * parameter or one of the wrong kind (i vs f) gives INVALID_ARG and leaves
 * the simulation unchanged; a feature this build lacks gives UNSUPPORTED. */
NGRID_API int ngrid_sim_set_param_i(ngrid_sim *sim, int param, int64_t value);
NGRID_API int ngrid_sim_set_param_f(ngrid_sim *sim, int param, double value);
NGRID_API int ngrid_sim_get_param_i(const ngrid_sim *sim, int param, int64_t *value);
NGRID_API int ngrid_sim_get_param_f(const ngrid_sim *sim, int param, double *value);

/* The closed range [lo, hi] a parameter accepts. Errors: INVALID_ARG. */
NGRID_API int ngrid_param_bounds(int param, double *lo, double *hi);

/* Replaces the state with scene NGRID_SCENE_* generated from seed (the same
 * seed gives the same scene on every platform) and sorts the grid fully. */
NGRID_API int ngrid_sim_load_scene(ngrid_sim *sim, int scene, uint64_t seed);

/* pos and vel are count*dims floats, particle-major (numpy (count, dims)),
 * in particle id order; count must equal the particle count.
 * write: vel NULL sets zero velocity; NaN/Inf gives INVALID_ARG with the
 * state unchanged; the grid is re-sorted fully. read: vel NULL skips it. */
NGRID_API int ngrid_sim_write_state(ngrid_sim *sim, const float *pos, const float *vel,
                                    size_t count);
NGRID_API int ngrid_sim_read_state(ngrid_sim *sim, float *pos, float *vel, size_t count);

/* Queues `steps` steps with no host synchronisation. */
NGRID_API int ngrid_sim_step(ngrid_sim *sim, uint32_t steps);

/* Waits until every queued step has finished. */
NGRID_API int ngrid_sim_finish(ngrid_sim *sim);

/* Per particle, in id order: the contacts the last step's gather found
 * (pairs with |d| < 2R). Summed, twice the contact pairs found. Zero before
 * the first step. */
NGRID_API int ngrid_sim_read_contact_counts(ngrid_sim *sim, uint32_t *counts, size_t count);

/* Device time in milliseconds of phase NGRID_PHASE_* in the last step
 * (profiling events). Waits for that step. STATE before the first step or
 * when NGRID_PARAM_TIMINGS is 0. */
NGRID_API int ngrid_sim_phase_ms(ngrid_sim *sim, int phase, double *ms);

/* Computes metric NGRID_METRIC_* on the current state; may run extra device
 * work (an exact search) but never changes the simulation state. */
NGRID_API int ngrid_sim_measure(ngrid_sim *sim, int metric, double *value);

/* The neighborhood grid's lattice in use: cells per axis (z is 1 in 2D).
 * Errors: INVALID_ARG (NULL). */
NGRID_API int ngrid_sim_lattice_shape(const ngrid_sim *sim, uint32_t shape[3]);

/* The neighborhood grid's window in use: its radius in cells along each
 * lattice axis (z is 0 in 2D). NGRID_PARAM_NG_RADIUS r gives r on every
 * axis; with a recall target the checks pick the cheapest window that meets
 * it, and NG_RADIUS reads its largest radius. Errors: INVALID_ARG (NULL). */
NGRID_API int ngrid_sim_window_radius(const ngrid_sim *sim, uint32_t radius[3]);

#ifdef __cplusplus
}
#endif

#endif /* NGRID_NGRID_H */
