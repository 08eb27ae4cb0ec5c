/* ngrid_sim: parameters, buffers, state in and out, and the step pipeline. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "method.h"

#define NGRID_SIM_CHECK(sim)                                                                       \
    do {                                                                                           \
        if (!(sim)) return NGRID_ERR_INVALID_ARG;                                                  \
    } while (0)

static void release_buffers(ngrid_sim *sim) {
    ngridi_state_release(&sim->state);
    cl_mem *const all[] = {&sim->staging_pos, &sim->staging_vel, &sim->sort_changed, &sim->soa};
    ngridi_buffers_release(all, sizeof all / sizeof all[0]);
}

static int create_buffers(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    size_t records = (size_t)sim->cell_capacity * 4 * sizeof(float);
    size_t staged = (size_t)sim->particle_count * sim->dims * sizeof(float);
    sim->soa_stride = sim->cell_capacity + 2 * NGRIDI_ROW_PAD;
    size_t soa = (size_t)NGRIDI_SOA_ARRAYS * sim->soa_stride * sizeof(cl_float);
    size_t total = 5 * records + 2 * staged + soa + (size_t)sim->particle_count * sizeof(cl_uint);
    NGRIDI_FAIL_IF(ctx, total > ctx->global_mem_bytes, NGRID_ERR_OUT_OF_MEMORY,
                   "%u particles need %zu bytes of device memory; the device has %llu",
                   sim->particle_count, total, (unsigned long long)ctx->global_mem_bytes);
    int status = ngridi_state_reserve(sim, &sim->state);
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &sim->staging_pos, staged);
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &sim->staging_vel, staged);
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &sim->sort_changed, sizeof(cl_uint));
    if (status == NGRID_OK) {
        /* The padding around the cells stays +inf: never touching. */
        cl_float inf = (cl_float)INFINITY;
        status = ngridi_buffer_reserve(ctx, &sim->soa, soa);
        if (status == NGRID_OK)
            NGRIDI_CL(ctx, clEnqueueFillBuffer(ctx->queue, sim->soa, &inf, sizeof inf, 0, soa, 0,
                                               NULL, NULL));
    }
    if (status == NGRID_OK) {
        cl_uint zero = 0;
        NGRIDI_CL(ctx, clEnqueueFillBuffer(ctx->queue, sim->state.counts, &zero, sizeof zero, 0,
                                           (size_t)sim->particle_count * sizeof(cl_uint), 0, NULL,
                                           NULL));
    }
    return status;
}

static int load_scene(ngrid_sim *sim, int scene, uint64_t seed, int check);

int ngrid_sim_create(ngrid_context *ctx, uint32_t particle_count, uint32_t dims, ngrid_sim **out) {
    if (!out) return ngridi_fail(ctx, NGRID_ERR_INVALID_ARG, "ngrid_sim_create: out is NULL");
    *out = NULL;
    if (!ctx) return NGRID_ERR_INVALID_ARG;
    NGRIDI_FAIL_IF(ctx, !ctx->queue, NGRID_ERR_STATE,
                   "ngrid_sim_create: the context has no device (its creation failed)");
    NGRIDI_FAIL_IF(ctx, particle_count < 1 || particle_count > NGRID_MAX_PARTICLES,
                   NGRID_ERR_INVALID_ARG, "particle_count %u is outside [1, %u]", particle_count,
                   NGRID_MAX_PARTICLES);
    NGRIDI_FAIL_IF(ctx, dims != 2 && dims != 3, NGRID_ERR_INVALID_ARG,
                   "dims must be 2 or 3, not %u", dims);
    ngrid_sim *sim = calloc(1, sizeof *sim);
    NGRIDI_FAIL_IF(ctx, !sim, NGRID_ERR_OUT_OF_MEMORY, "out of host memory");
    sim->ctx = ctx;
    sim->particle_count = particle_count;
    sim->dims = dims;
    ngridi_param_defaults(dims, sim->iparam, sim->fparam);
    ngridi_lattice_shape(particle_count, dims, sim->lattice);
    sim->cells = sim->lattice[0] * sim->lattice[1] * sim->lattice[2];
    sim->cell_capacity = ngridi_lattice_capacity(particle_count, dims);
    ngridi_window_of_radius((int)sim->iparam[NGRID_PARAM_NG_RADIUS - 100], dims, sim->window);
    int status = create_buffers(sim);
    if (status == NGRID_OK)
        status = ngridi_variant_select(sim, sim->iparam, sim->window, &sim->kernels);
    if (status == NGRID_OK) status = load_scene(sim, NGRID_SCENE_PAPER, 0, 0);
    if (status != NGRID_OK) {
        ngrid_sim_destroy(sim);
        return status;
    }
    *out = sim;
    return NGRID_OK;
}

void ngrid_sim_destroy(ngrid_sim *sim) {
    if (!sim) return;
    if (sim->ctx->queue) clFinish(sim->ctx->queue);
    ngridi_step_events_release(sim);
    ngridi_check_destroy(sim);
    ngridi_completion_release(sim);
    ngridi_position_release(sim);
    release_buffers(sim);
    ngridi_methods_release(sim);
    ngridi_probe_release(sim);
    free(sim);
}

static int check_box_and_radius(ngrid_sim *sim, int param, double value) {
    double lo = sim->fparam[NGRID_PARAM_BOX_MIN - 200], hi = sim->fparam[NGRID_PARAM_BOX_MAX - 200];
    double radius = sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200];
    if (param == NGRID_PARAM_BOX_MIN) lo = value;
    if (param == NGRID_PARAM_BOX_MAX) hi = value;
    if (param == NGRID_PARAM_PARTICLE_RADIUS) radius = value;
    NGRIDI_FAIL_IF(sim->ctx, !(hi - lo > 2.0 * radius), NGRID_ERR_INVALID_ARG,
                   "%s = %g: the box [%g, %g] must be wider than a particle (2R = %g)",
                   ngridi_param_name(param), value, lo, hi, 2.0 * radius);
    return NGRID_OK;
}

static int upload_state(ngrid_sim *sim, const float *pos, const float *vel);

/* The same particles in the shape NGRID_PARAM_LATTICE now asks for. */
static int replace_lattice(ngrid_sim *sim) {
    size_t values = (size_t)sim->particle_count * sim->dims;
    float *pos = malloc(2 * values * sizeof *pos);
    NGRIDI_FAIL_IF(sim->ctx, !pos, NGRID_ERR_OUT_OF_MEMORY, "set LATTICE: out of host memory");
    int verlet_started = sim->verlet_started;
    int status = ngrid_sim_read_state(sim, pos, pos + values, sim->particle_count);
    if (status == NGRID_OK) status = upload_state(sim, pos, pos + values);
    sim->verlet_started = verlet_started;
    free(pos);
    return status;
}

int ngrid_sim_set_param_i(ngrid_sim *sim, int param, int64_t value) {
    NGRID_SIM_CHECK(sim);
    int status = ngridi_param_check(sim->ctx, param, 1, (double)value);
    if (status != NGRID_OK) return status;
    int64_t next[NGRIDI_IPARAMS];
    memcpy(next, sim->iparam, sizeof next);
    next[param - 100] = value;
    /* Setting NG_RADIUS sets the symmetric window (until a recall target's
     * check picks another). */
    int window[3];
    memcpy(window, sim->window, sizeof window);
    if (param == NGRID_PARAM_NG_RADIUS) ngridi_window_of_radius((int)value, sim->dims, window);
    const ngridi_kernels *kernels;
    status = ngridi_variant_select(sim, next, window, &kernels);
    if (status != NGRID_OK) return status;
    int64_t previous = sim->iparam[param - 100];
    /* The incremental passes trust the flags only the incremental variant
     * keeps: a change of sort makes the next passes look. */
    if (param == NGRID_PARAM_SORT && value != previous) {
        static const cl_uint dirty[3] = {1, 1, 1};
        NGRIDI_CL(sim->ctx, clEnqueueWriteBuffer(sim->ctx->queue, sim->state.sort_flags, CL_TRUE, 0,
                                                 sizeof dirty, dirty, 0, NULL, NULL));
    }
    if (param == NGRID_PARAM_INTEGRATOR && value != previous) sim->verlet_started = 0;
    ngridi_variant_commit(sim, next, window, kernels);
    /* With a recall target, a window set by hand is checked at the next
     * step: the completion's lists were taken for the one before. */
    if (param == NGRID_PARAM_NG_RADIUS && value != previous &&
        sim->fparam[NGRID_PARAM_RECALL_TARGET - 200] > 0.0)
        sim->check.next_step = sim->steps_done;
    /* What the checks decided holds for the search they watched. */
    if ((param == NGRID_PARAM_METHOD || param == NGRID_PARAM_LATTICE) && value != previous) {
        sim->check.next_step = sim->steps_done;
        sim->check.fallback = 0;
    }
    if (param == NGRID_PARAM_LATTICE && value != previous) return replace_lattice(sim);
    return NGRID_OK;
}

int ngrid_sim_set_param_f(ngrid_sim *sim, int param, double value) {
    NGRID_SIM_CHECK(sim);
    int status = ngridi_param_check(sim->ctx, param, 0, value);
    if (status == NGRID_OK && (param == NGRID_PARAM_BOX_MIN || param == NGRID_PARAM_BOX_MAX ||
                               param == NGRID_PARAM_PARTICLE_RADIUS))
        status = check_box_and_radius(sim, param, value);
    if (status != NGRID_OK) return status;
    /* A term switched on or off selects another kernel variant; without a
     * recall target the window is NG_RADIUS's, symmetric. */
    double previous = sim->fparam[param - 200];
    sim->fparam[param - 200] = value;
    int window[3];
    memcpy(window, sim->window, sizeof window);
    if (param == NGRID_PARAM_RECALL_TARGET && value <= 0.0)
        ngridi_window_of_radius((int)sim->iparam[NGRID_PARAM_NG_RADIUS - 100], sim->dims, window);
    const ngridi_kernels *kernels;
    status = ngridi_variant_select(sim, sim->iparam, window, &kernels);
    if (status != NGRID_OK) {
        sim->fparam[param - 200] = previous;
        return status;
    }
    ngridi_variant_commit(sim, sim->iparam, window, kernels);
    if (param == NGRID_PARAM_RECALL_TARGET && value != previous) {
        sim->check.next_step = sim->steps_done;
        if (value <= 0.0) sim->check.fallback = 0; /* the fixed window runs */
    }
    return NGRID_OK;
}

int ngrid_sim_get_param_i(const ngrid_sim *sim, int param, int64_t *value) {
    NGRID_SIM_CHECK(sim);
    NGRIDI_FAIL_IF(sim->ctx, !value, NGRID_ERR_INVALID_ARG, "get_param_i: value is NULL");
    NGRIDI_FAIL_IF(sim->ctx, ngridi_param_kind(param) != 1, NGRID_ERR_INVALID_ARG,
                   "%d is not an integer parameter", param);
    *value = sim->iparam[param - 100];
    return NGRID_OK;
}

int ngrid_sim_get_param_f(const ngrid_sim *sim, int param, double *value) {
    NGRID_SIM_CHECK(sim);
    NGRIDI_FAIL_IF(sim->ctx, !value, NGRID_ERR_INVALID_ARG, "get_param_f: value is NULL");
    NGRIDI_FAIL_IF(sim->ctx, ngridi_param_kind(param) != 0, NGRID_ERR_INVALID_ARG,
                   "%d is not a float parameter", param);
    *value = sim->fparam[param - 200];
    return NGRID_OK;
}

/* ---- state in and out ---- */

static int all_finite(const float *values, size_t count) {
    for (size_t i = 0; i < count; i++)
        if (!isfinite(values[i])) return 0;
    return 1;
}

/* Rebuilds the lattice from the id-order staging buffer and sorts it fully. */
static int place_staged(ngrid_sim *sim, int has_vel) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->place;
    cl_uint cells = sim->cells, count = sim->particle_count, vel_flag = (cl_uint)has_vel;
    NGRIDI_CL(ctx, clSetKernelArg(k, 0, sizeof(cl_mem), &sim->staging_pos));
    NGRIDI_CL(ctx, clSetKernelArg(k, 1, sizeof(cl_mem), &sim->staging_vel));
    NGRIDI_CL(ctx, clSetKernelArg(k, 2, sizeof(cl_mem), &sim->state.pos[sim->state.cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 3, sizeof(cl_mem), &sim->state.vel[sim->state.cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 4, sizeof cells, &cells));
    NGRIDI_CL(ctx, clSetKernelArg(k, 5, sizeof count, &count));
    NGRIDI_CL(ctx, clSetKernelArg(k, 6, sizeof vel_flag, &vel_flag));
    int status = ngridi_enqueue(sim, k, cells, 0, 0);
    if (status == NGRID_OK) status = ngridi_ng_sort_until_sorted(sim, &sim->state);
    sim->verlet_started = 0;
    return status;
}

/* NGRID_LATTICE_AUTO: the shape from the positions and a placement by
 * median splits, sorted from the start (the full sort confirms it). */
static int place_auto(ngrid_sim *sim, const float *pos, const float *vel) {
    uint32_t shape[3];
    ngridi_ng_wanted_shape(sim, pos, shape);
    uint32_t *id_of_cell = malloc((size_t)shape[0] * shape[1] * shape[2] * sizeof *id_of_cell);
    int status = id_of_cell
                     ? ngridi_lattice_place(pos, sim->particle_count, sim->dims, shape, id_of_cell)
                     : NGRID_ERR_OUT_OF_MEMORY;
    if (status == NGRID_OK) status = ngridi_ng_upload_placed(sim, pos, vel, shape, id_of_cell);
    free(id_of_cell);
    if (status == NGRID_ERR_OUT_OF_MEMORY)
        return ngridi_fail(sim->ctx, status, "placing the lattice: out of host memory");
    return status;
}

/* Uploads id-order arrays (already validated) and rebuilds the lattice. */
static int upload_state(ngrid_sim *sim, const float *pos, const float *vel) {
    ngrid_context *ctx = sim->ctx;
    if (sim->iparam[NGRID_PARAM_LATTICE - 100] == NGRID_LATTICE_AUTO) {
        int status = place_auto(sim, pos, vel);
        sim->verlet_started = 0;
        return status;
    }
    /* NGRID_LATTICE_CUBIC: the first release's shape, id order, then sorted. */
    ngridi_lattice_shape(sim->particle_count, sim->dims, sim->lattice);
    sim->cells = sim->lattice[0] * sim->lattice[1] * sim->lattice[2];
    size_t bytes = (size_t)sim->particle_count * sim->dims * sizeof(float);
    NGRIDI_CL(ctx, clEnqueueWriteBuffer(ctx->queue, sim->staging_pos, CL_TRUE, 0, bytes, pos, 0,
                                        NULL, NULL));
    if (vel)
        NGRIDI_CL(ctx, clEnqueueWriteBuffer(ctx->queue, sim->staging_vel, CL_TRUE, 0, bytes, vel, 0,
                                            NULL, NULL));
    return place_staged(sim, vel != NULL);
}

/* A new state gets its radius chosen before its first step. */
static int first_check(ngrid_sim *sim) {
    return ngridi_check_enabled(sim) ? ngridi_check_run(sim) : NGRID_OK;
}

int ngrid_sim_write_state(ngrid_sim *sim, const float *pos, const float *vel, size_t count) {
    NGRID_SIM_CHECK(sim);
    ngrid_context *ctx = sim->ctx;
    NGRIDI_FAIL_IF(ctx, !pos, NGRID_ERR_INVALID_ARG, "write_state: pos is NULL");
    NGRIDI_FAIL_IF(ctx, count != sim->particle_count, NGRID_ERR_INVALID_ARG,
                   "write_state: count %zu differs from the particle count %u", count,
                   sim->particle_count);
    size_t values = count * sim->dims;
    NGRIDI_FAIL_IF(ctx, !all_finite(pos, values), NGRID_ERR_INVALID_ARG,
                   "write_state: pos holds NaN or Inf; state unchanged");
    NGRIDI_FAIL_IF(ctx, vel && !all_finite(vel, values), NGRID_ERR_INVALID_ARG,
                   "write_state: vel holds NaN or Inf; state unchanged");
    int status = upload_state(sim, pos, vel);
    ngridi_check_reset(sim);
    return status == NGRID_OK ? first_check(sim) : status;
}

int ngrid_sim_read_state(ngrid_sim *sim, float *pos, float *vel, size_t count) {
    NGRID_SIM_CHECK(sim);
    ngrid_context *ctx = sim->ctx;
    NGRIDI_FAIL_IF(ctx, !pos, NGRID_ERR_INVALID_ARG, "read_state: pos is NULL");
    NGRIDI_FAIL_IF(ctx, count != sim->particle_count, NGRID_ERR_INVALID_ARG,
                   "read_state: count %zu differs from the particle count %u", count,
                   sim->particle_count);
    cl_kernel k = sim->kernels->extract;
    cl_uint cells = sim->cells, n = sim->particle_count;
    NGRIDI_CL(ctx, clSetKernelArg(k, 0, sizeof(cl_mem), &sim->state.pos[sim->state.cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 1, sizeof(cl_mem), &sim->state.vel[sim->state.cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 2, sizeof(cl_mem), &sim->staging_pos));
    NGRIDI_CL(ctx, clSetKernelArg(k, 3, sizeof(cl_mem), &sim->staging_vel));
    NGRIDI_CL(ctx, clSetKernelArg(k, 4, sizeof cells, &cells));
    NGRIDI_CL(ctx, clSetKernelArg(k, 5, sizeof n, &n));
    int status = ngridi_enqueue(sim, k, cells, 0, 0);
    if (status != NGRID_OK) return status;
    size_t bytes = (size_t)n * sim->dims * sizeof(float);
    NGRIDI_CL(ctx, clEnqueueReadBuffer(ctx->queue, sim->staging_pos, CL_TRUE, 0, bytes, pos, 0,
                                       NULL, NULL));
    if (vel)
        NGRIDI_CL(ctx, clEnqueueReadBuffer(ctx->queue, sim->staging_vel, CL_TRUE, 0, bytes, vel, 0,
                                           NULL, NULL));
    return NGRID_OK;
}

int ngrid_sim_load_scene(ngrid_sim *sim, int scene, uint64_t seed) {
    NGRID_SIM_CHECK(sim);
    return load_scene(sim, scene, seed, 1);
}

/* check: run the first recall check now (not at creation, where the
 * defaults are read back before anything is chosen). */
static int load_scene(ngrid_sim *sim, int scene, uint64_t seed, int check) {
    ngrid_context *ctx = sim->ctx;
    size_t values = (size_t)sim->particle_count * sim->dims;
    float *pos = malloc(values * sizeof *pos);
    NGRIDI_FAIL_IF(ctx, !pos, NGRID_ERR_OUT_OF_MEMORY, "load_scene: out of host memory");
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    int status = ngridi_scene_generate(scene, seed, sim->particle_count, sim->dims, &phys, pos);
    if (status == NGRID_ERR_INVALID_ARG)
        ngridi_fail(ctx, status, "load_scene: unknown scene %d", scene);
    if (status == NGRID_OK) status = upload_state(sim, pos, NULL);
    if (status == NGRID_OK) ngridi_check_reset(sim);
    if (status == NGRID_OK && check) status = first_check(sim);
    free(pos);
    return status;
}

/* ---- stepping ---- */

static int integrate(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->integrate;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint cells = sim->cells;
    NGRIDI_CL(ctx, clSetKernelArg(k, 0, sizeof(cl_mem), &sim->state.pos[sim->state.cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 1, sizeof(cl_mem), &sim->state.vel[sim->state.cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 2, sizeof(cl_mem), &sim->state.force));
    NGRIDI_CL(ctx, clSetKernelArg(k, 3, sizeof(cl_mem), &sim->state.sort_flags));
    NGRIDI_CL(ctx, clSetKernelArg(k, 4, sizeof cells, &cells));
    NGRIDI_CL(ctx, clSetKernelArg(k, 5, sizeof phys, &phys));
    int status = ngridi_enqueue(sim, k, cells, 0, NGRID_PHASE_INTEGRATE);
    if (status == NGRID_OK) sim->verlet_started = 1;
    return status;
}

int ngrid_sim_step(ngrid_sim *sim, uint32_t steps) {
    NGRID_SIM_CHECK(sim);
    int method = (int)sim->iparam[NGRID_PARAM_METHOD - 100];
    for (uint32_t s = 0; s < steps; s++) {
        /* The check reads the lattice back: the one host round trip of a
         * step, every NGRIDI_CHECK_EVERY steps. */
        if (ngridi_check_enabled(sim) && sim->steps_done >= sim->check.next_step) {
            int status = ngridi_check_run(sim);
            if (status != NGRID_OK) return status;
        }
        sim->recording = s + 1 == steps && sim->iparam[NGRID_PARAM_TIMINGS - 100];
        if (sim->recording) ngridi_step_events_release(sim);
        /* The step before a check is timed, so the check knows what its
         * search costs (NGRID_PARAM_LEAST_COST). */
        sim->check.timing =
            ngridi_check_enabled(sim) && sim->steps_done + 1 >= sim->check.next_step;
        if (sim->check.timing) {
            ngridi_check_release(sim);
            sim->check.timed_method = ngridi_search_method(sim);
            memcpy(sim->check.timed_window, sim->window, sizeof sim->window);
        }
        /* The position solver integrates in its own kernels. */
        int position = sim->iparam[NGRID_PARAM_INTEGRATOR - 100] == NGRID_INTEGRATOR_POSITION;
        int searched = ngridi_search_method(sim);
        int status = position ? ngridi_position_step(sim, &sim->state, searched)
                              : ngridi_method_search(sim, &sim->state, searched);
        sim->check.timing = 0;
        if (status == NGRID_OK && !position) status = integrate(sim);
        sim->recording = 0;
        if (status != NGRID_OK) return status;
        sim->steps_done++;
        if (ngridi_search_method(sim) != method) sim->check.fallback_steps++;
    }
    NGRIDI_CL(sim->ctx, clFlush(sim->ctx->queue));
    return NGRID_OK;
}

int ngrid_sim_finish(ngrid_sim *sim) {
    NGRID_SIM_CHECK(sim);
    NGRIDI_CL(sim->ctx, clFinish(sim->ctx->queue));
    return NGRID_OK;
}

int ngrid_sim_read_contact_counts(ngrid_sim *sim, uint32_t *counts, size_t count) {
    NGRID_SIM_CHECK(sim);
    ngrid_context *ctx = sim->ctx;
    NGRIDI_FAIL_IF(ctx, !counts, NGRID_ERR_INVALID_ARG, "read_contact_counts: counts is NULL");
    NGRIDI_FAIL_IF(ctx, count != sim->particle_count, NGRID_ERR_INVALID_ARG,
                   "read_contact_counts: count %zu differs from the particle count %u", count,
                   sim->particle_count);
    NGRIDI_CL(ctx, clEnqueueReadBuffer(ctx->queue, sim->state.counts, CL_TRUE, 0,
                                       count * sizeof(uint32_t), counts, 0, NULL, NULL));
    return NGRID_OK;
}

/* Device time from the start of a phase's first kernel to the end of its last. */
static int phase_span_ms(ngrid_sim *sim, int phase, double *ms) {
    return ngridi_event_span_ms(sim->ctx, sim->first_event[phase], sim->last_event[phase], ms);
}

int ngrid_sim_phase_ms(ngrid_sim *sim, int phase, double *ms) {
    NGRID_SIM_CHECK(sim);
    ngrid_context *ctx = sim->ctx;
    NGRIDI_FAIL_IF(ctx, !ms, NGRID_ERR_INVALID_ARG, "phase_ms: ms is NULL");
    NGRIDI_FAIL_IF(ctx, phase < NGRID_PHASE_ORGANIZE || phase > NGRID_PHASE_RECALL_ESTIMATE,
                   NGRID_ERR_INVALID_ARG, "phase_ms: unknown phase %d", phase);
    if (phase == NGRID_PHASE_RECALL_ESTIMATE) {
        NGRIDI_FAIL_IF(ctx, sim->check.estimate < 0.0, NGRID_ERR_STATE,
                       "phase_ms: no recall check has run (they run with NGRID_LATTICE_AUTO or "
                       "a recall target, on the neighborhood grid)");
        *ms = sim->check.ms;
        return NGRID_OK;
    }
    NGRIDI_FAIL_IF(ctx, sim->steps_done == 0, NGRID_ERR_STATE, "phase_ms: no step has run yet");
    NGRIDI_FAIL_IF(ctx, !sim->iparam[NGRID_PARAM_TIMINGS - 100], NGRID_ERR_STATE,
                   "phase_ms: timings are off (NGRID_PARAM_TIMINGS = 0)");
    if (phase != NGRID_PHASE_TOTAL) return phase_span_ms(sim, phase, ms);
    double total = 0.0;
    for (int p = NGRID_PHASE_ORGANIZE; p < NGRID_PHASE_TOTAL; p++) {
        double part;
        int status = phase_span_ms(sim, p, &part);
        if (status != NGRID_OK) return status;
        total += part;
    }
    *ms = total;
    return NGRID_OK;
}

int ngrid_sim_lattice_shape(const ngrid_sim *sim, uint32_t shape[3]) {
    NGRID_SIM_CHECK(sim);
    NGRIDI_FAIL_IF(sim->ctx, !shape, NGRID_ERR_INVALID_ARG, "lattice_shape: shape is NULL");
    memcpy(shape, sim->lattice, 3 * sizeof(uint32_t));
    return NGRID_OK;
}

int ngrid_sim_window_radius(const ngrid_sim *sim, uint32_t radius[3]) {
    NGRID_SIM_CHECK(sim);
    NGRIDI_FAIL_IF(sim->ctx, !radius, NGRID_ERR_INVALID_ARG, "window_radius: radius is NULL");
    for (int a = 0; a < 3; a++)
        radius[a] = (uint32_t)sim->window[a];
    return NGRID_OK;
}

/* ---- test hooks ---- */

int ngridi_sim_read_lattice(ngrid_sim *sim, float *pos4, float *vel4, size_t cells) {
    NGRID_SIM_CHECK(sim);
    ngrid_context *ctx = sim->ctx;
    NGRIDI_FAIL_IF(ctx, !pos4 || cells != sim->cells, NGRID_ERR_INVALID_ARG,
                   "read_lattice: need %u cells", sim->cells);
    size_t bytes = cells * 4 * sizeof(float);
    NGRIDI_CL(ctx, clEnqueueReadBuffer(ctx->queue, sim->state.pos[sim->state.cur], CL_TRUE, 0,
                                       bytes, pos4, 0, NULL, NULL));
    if (vel4)
        NGRIDI_CL(ctx, clEnqueueReadBuffer(ctx->queue, sim->state.vel[sim->state.cur], CL_TRUE, 0,
                                           bytes, vel4, 0, NULL, NULL));
    return NGRID_OK;
}

void ngridi_sim_set_sort_line_cap(ngrid_sim *sim, uint32_t cap) {
    if (sim) sim->sort_line_cap = cap;
}

void ngridi_sim_set_sort_path(ngrid_sim *sim, int path) {
    if (sim) sim->sort_path = path;
}

void ngridi_sim_set_gather_path(ngrid_sim *sim, int path) {
    if (sim) sim->gather_path = path;
}
