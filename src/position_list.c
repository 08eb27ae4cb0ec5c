/* The position solver's partner lists as the methods fill them in list
 * mode (ngrid_method.c, hash_method.c, brute_method.c, completion.c): the
 * list kernels' shared arguments, and the uniform grid's reach. Below the
 * methods; the solver's step (position.c) sits above the method table. */
#include "internal.h"

int ngridi_position_list_args(ngrid_sim *sim, const ngridi_state *st, cl_kernel k, cl_uint *arg) {
    ngridi_position *ps = &sim->position;
    cl_uint cap = ps->cap;
    cl_int err = clSetKernelArg(k, (*arg)++, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k, (*arg)++, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(k, (*arg)++, sizeof(cl_mem), &ps->list);
    err |= clSetKernelArg(k, (*arg)++, sizeof(cl_mem), &ps->list_len);
    err |= clSetKernelArg(k, (*arg)++, sizeof(cl_mem), &st->counts);
    err |= clSetKernelArg(k, (*arg)++, sizeof(cl_mem), &ps->overflow);
    err |= clSetKernelArg(k, (*arg)++, sizeof cap, &cap);
    NGRIDI_CL(sim->ctx, err);
    return NGRID_OK;
}

/* Work-items of ngrid_position_max_speed's one group. */
#define MAX_SPEED_GROUP 64

int ngridi_position_max_speed(ngrid_sim *sim, const ngridi_state *st, cl_mem *out) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->position_max_speed;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells;
    size_t group = ngridi_work_group_limit(ctx, k);
    if (group > MAX_SPEED_GROUP) group = MAX_SPEED_GROUP;
    cl_int err = clSetKernelArg(k, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(k, 2, sizeof(cl_mem), &sim->position.max_speed);
    err |= clSetKernelArg(k, 3, sizeof records, &records);
    err |= clSetKernelArg(k, 4, group * sizeof(cl_float), NULL);
    err |= clSetKernelArg(k, 5, sizeof phys, &phys);
    NGRIDI_CL(ctx, err);
    *out = sim->position.max_speed;
    return ngridi_enqueue(sim, k, group, group, NGRID_PHASE_GATHER);
}

int ngridi_position_fastest(ngrid_sim *sim, const ngridi_state *st, double *per_step) {
    /* Also before the solver's first step (the recall check runs first). */
    int status = ngridi_buffer_reserve(sim->ctx, &sim->position.max_speed, sizeof(cl_float));
    cl_mem fastest;
    if (status == NGRID_OK) status = ngridi_position_max_speed(sim, st, &fastest);
    cl_float speed = 0.0f;
    if (status == NGRID_OK)
        NGRIDI_CL(sim->ctx, clEnqueueReadBuffer(sim->ctx->queue, fastest, CL_TRUE, 0, sizeof speed,
                                                &speed, 0, NULL, NULL));
    *per_step = speed * sim->fparam[NGRID_PARAM_TIME_STEP - 200] /
                sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200];
    return status;
}
