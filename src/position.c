/* NGRID_INTEGRATOR_POSITION: the method lists each record's partners once
 * per substep (its search in list mode), then predict, K Jacobi iterations
 * over the records that solve for the velocities, K more that stabilize
 * (predicted positions ping-pong between buffers; the solve's result stays
 * for finalize) and finalize (cl/position.cl). Records keep the method's
 * order for the whole substep, so the listed record indices stay valid. A
 * step runs as many substeps as its fastest particle needs (usually 1). */
#include <math.h>

#include "method.h"

/* Partners a record lists: 3D spheres touch at most 12 others, 2D discs 6;
 * the rest is the margin's room (POSITION_MARGIN in cl/position.cl). */
#define LIST_CAP_3D 32u
#define LIST_CAP_2D 16u
/* Relaxation of the averaged Jacobi correction (Macklin et al. 2014 use
 * 1..2): measured in README, "Integrators". */
#define POSITION_OMEGA 1.8f

void ngridi_position_release(ngrid_sim *sim) {
    ngridi_position *ps = &sim->position;
    cl_mem *const all[] = {&ps->pred[0],  &ps->pred[1], &ps->pred[2],  &ps->list,
                           &ps->list_len, &ps->lambda,  &ps->overflow, &ps->max_speed};
    ngridi_buffers_release(all, sizeof all / sizeof all[0]);
    ps->cap = 0;
}

static int reserve(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    ngridi_position *ps = &sim->position;
    if (ps->overflow) return NGRID_OK;
    uint32_t cap = sim->dims == 3 ? LIST_CAP_3D : LIST_CAP_2D;
    size_t records = sim->cell_capacity;
    size_t need = records * (3 * 4 * sizeof(cl_float) + (2 * (size_t)cap + 1) * sizeof(cl_uint));
    NGRIDI_FAIL_IF(ctx, need > ctx->global_mem_bytes, NGRID_ERR_OUT_OF_MEMORY,
                   "the position solver needs %zu more bytes of device memory", need);
    int status = NGRID_OK;
    for (int i = 0; i < 3 && status == NGRID_OK; i++)
        status = ngridi_buffer_reserve(ctx, &ps->pred[i], records * 4 * sizeof(cl_float));
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &ps->list, records * cap * sizeof(cl_uint));
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &ps->lambda, records * cap * sizeof(cl_float));
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &ps->list_len, records * sizeof(cl_uint));
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &ps->overflow, sizeof(cl_uint));
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &ps->max_speed, sizeof(cl_float));
    if (status == NGRID_OK) {
        cl_uint zero = 0;
        NGRIDI_CL(ctx, clEnqueueFillBuffer(ctx->queue, ps->overflow, &zero, sizeof zero, 0,
                                           sizeof zero, 0, NULL, NULL));
        ps->cap = cap;
    }
    if (status != NGRID_OK) ngridi_position_release(sim);
    return status;
}

static int predict(ngrid_sim *sim, ngridi_state *st, const ngridi_physics *phys) {
    cl_kernel k = sim->kernels->position_predict;
    cl_uint cells = sim->cells;
    cl_int err = clSetKernelArg(k, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(k, 2, sizeof(cl_mem), &sim->position.pred[0]);
    err |= clSetKernelArg(k, 3, sizeof cells, &cells);
    err |= clSetKernelArg(k, 4, sizeof *phys, phys);
    NGRIDI_CL(sim->ctx, err);
    return ngridi_enqueue(sim, k, cells, 0, NGRID_PHASE_INTEGRATE);
}

/* One pass of `iterations` Jacobi iterations: from pred[from] into pred[a],
 * then back and forth between pred[a] and pred[b] (pred[from] is kept when
 * it is neither); *result: the buffer holding their result. */
static int iterate(ngrid_sim *sim, cl_uint to_contact, int64_t iterations, int from, int a, int b,
                   int *result) {
    cl_kernel k = sim->kernels->position_iterate;
    cl_mem *pred = sim->position.pred;
    int in = from, out = a;
    for (int64_t i = 0; i < iterations; i++) {
        cl_uint first = i == 0;
        cl_int err = clSetKernelArg(k, 2, sizeof(cl_mem), &pred[in]);
        err |= clSetKernelArg(k, 3, sizeof(cl_mem), &pred[out]);
        err |= clSetKernelArg(k, 11, sizeof to_contact, &to_contact);
        err |= clSetKernelArg(k, 12, sizeof first, &first);
        NGRIDI_CL(sim->ctx, err);
        int status = ngridi_enqueue(sim, k, sim->cells, 0, NGRID_PHASE_INTEGRATE);
        if (status != NGRID_OK) return status;
        in = out;
        out = out == a ? b : a;
    }
    *result = in;
    return NGRID_OK;
}

/* The iterations' arguments that hold for the whole step. */
static int iterate_args(ngrid_sim *sim, ngridi_state *st, const ngridi_physics *phys) {
    ngridi_position *ps = &sim->position;
    cl_kernel k = sim->kernels->position_iterate;
    cl_uint cells = sim->cells, cap = ps->cap;
    double dt = phys->time_step;
    cl_float compliance = (cl_float)(sim->fparam[NGRID_PARAM_COMPLIANCE - 200] / (dt * dt));
    cl_float omega = POSITION_OMEGA;
    cl_int err = clSetKernelArg(k, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(k, 4, sizeof(cl_mem), &ps->list);
    err |= clSetKernelArg(k, 5, sizeof(cl_mem), &ps->list_len);
    err |= clSetKernelArg(k, 6, sizeof(cl_mem), &ps->lambda);
    err |= clSetKernelArg(k, 7, sizeof cap, &cap);
    err |= clSetKernelArg(k, 8, sizeof cells, &cells);
    err |= clSetKernelArg(k, 9, sizeof compliance, &compliance);
    err |= clSetKernelArg(k, 10, sizeof omega, &omega);
    err |= clSetKernelArg(k, 13, sizeof *phys, phys);
    NGRIDI_CL(sim->ctx, err);
    return NGRID_OK;
}

/* Into st's other pair of record buffers, which then holds the records:
 * the partners' start positions stay readable while every record moves.
 * solved: the solve's positions (the velocities), stable: the moves. */
static int finalize(ngrid_sim *sim, ngridi_state *st, const ngridi_physics *phys, int solved,
                    int stable) {
    ngridi_position *ps = &sim->position;
    cl_kernel k = sim->kernels->position_finalize;
    cl_uint cells = sim->cells, cap = ps->cap;
    int out = 1 - st->cur;
    cl_int err = clSetKernelArg(k, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(k, 2, sizeof(cl_mem), &st->pos[out]);
    err |= clSetKernelArg(k, 3, sizeof(cl_mem), &st->vel[out]);
    err |= clSetKernelArg(k, 4, sizeof(cl_mem), &ps->pred[solved]);
    err |= clSetKernelArg(k, 5, sizeof(cl_mem), &ps->pred[stable]);
    err |= clSetKernelArg(k, 6, sizeof(cl_mem), &ps->list);
    err |= clSetKernelArg(k, 7, sizeof(cl_mem), &ps->list_len);
    err |= clSetKernelArg(k, 8, sizeof(cl_mem), &st->sort_flags);
    err |= clSetKernelArg(k, 9, sizeof cap, &cap);
    err |= clSetKernelArg(k, 10, sizeof cells, &cells);
    err |= clSetKernelArg(k, 11, sizeof *phys, phys);
    NGRIDI_CL(sim->ctx, err);
    int status = ngridi_enqueue(sim, k, cells, 0, NGRID_PHASE_INTEGRATE);
    if (status == NGRID_OK) st->cur = out;
    return status;
}

/* A (sub)step: list, predict into pred[0], solve (pred[0] and pred[1]);
 * when rigid, stabilize from the solve's result into pred[2] and the other
 * one (cl/position.cl: the split impulse; compliant contacts solve to 2R). */
static int substep(ngrid_sim *sim, ngridi_state *st, int method) {
    int status = ngridi_method_list(sim, st, method);
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    int64_t iterations = sim->iparam[NGRID_PARAM_SOLVER_ITERATIONS - 100];
    int solved = 0, stable;
    if (status == NGRID_OK) status = predict(sim, st, &phys);
    if (status == NGRID_OK) status = iterate_args(sim, st, &phys);
    cl_uint rigid = !(sim->fparam[NGRID_PARAM_COMPLIANCE - 200] > 0.0);
    if (status == NGRID_OK) status = iterate(sim, !rigid, iterations, 0, 1, 0, &solved);
    stable = solved;
    if (status == NGRID_OK && rigid)
        status = iterate(sim, 1, iterations, solved, 2, 1 - solved, &stable);
    if (status == NGRID_OK) status = finalize(sim, st, &phys, solved, stable);
    return status;
}

/* Most of R the fastest particle moves in one substep. The list reaches
 * what a pair can travel, but one solve per fast step cannot hold it: the
 * injection's step 1 left 1.79 R with one substep, 0.009 R with 16
 * (measured: data/bench/NOTES.md, "2026-12-20"). */
#define SUBSTEP_TRAVEL 0.25

/* Substeps for this step: ceil(fastest speed * dt / (SUBSTEP_TRAVEL R)),
 * 1 .. NGRID_PARAM_MAX_SUBSTEPS; the speed is read back (one float). */
static int substep_count(ngrid_sim *sim, const ngridi_state *st, uint32_t *count) {
    int64_t most = sim->iparam[NGRID_PARAM_MAX_SUBSTEPS - 100];
    *count = 1;
    if (most <= 1) return NGRID_OK;
    double per_step = 0.0;
    int status = ngridi_position_fastest(sim, st, &per_step);
    double want = ceil(per_step / SUBSTEP_TRAVEL);
    /* !(want >= 1): a speed of 0, or not finite (the predict clamps nothing). */
    *count = !(want >= 1.0) ? 1u : want >= (double)most ? (uint32_t)most : (uint32_t)want;
    return status;
}

/* The step: as many substeps of dt/n as its fastest particle needs. */
int ngridi_position_step(ngrid_sim *sim, ngridi_state *st, int method) {
    int status = reserve(sim);
    uint32_t count = 1;
    if (status == NGRID_OK) status = substep_count(sim, st, &count);
    sim->position.substeps = count;
    for (uint32_t k = 0; k < count && status == NGRID_OK; k++)
        status = substep(sim, st, method);
    sim->position.substeps = 0;
    return status;
}

int ngridi_position_overflow(ngrid_sim *sim, uint32_t *dropped) {
    *dropped = 0;
    if (!sim->position.overflow) return NGRID_OK;
    cl_uint value = 0;
    NGRIDI_CL(sim->ctx, clEnqueueReadBuffer(sim->ctx->queue, sim->position.overflow, CL_TRUE, 0,
                                            sizeof value, &value, 0, NULL, NULL));
    *dropped = value;
    return NGRID_OK;
}
