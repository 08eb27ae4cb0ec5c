/* The particles' device state (ngridi_state): the sim's, and the probe's
 * copy that ngrid_sim_measure searches. */
#include "internal.h"

int ngridi_state_reserve(ngrid_sim *sim, ngridi_state *st) {
    ngrid_context *ctx = sim->ctx;
    size_t records = (size_t)sim->cell_capacity * 4 * sizeof(cl_float);
    int status = NGRID_OK;
    cl_mem *per_record[] = {&st->pos[0], &st->pos[1], &st->vel[0], &st->vel[1], &st->force};
    for (size_t i = 0; i < 5 && status == NGRID_OK; i++)
        status = ngridi_buffer_reserve(ctx, per_record[i], records);
    if (status == NGRID_OK)
        status =
            ngridi_buffer_reserve(ctx, &st->counts, (size_t)sim->particle_count * sizeof(cl_uint));
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &st->sort_flags, 3 * sizeof(cl_uint));
    return status;
}

int ngridi_state_reserve_overlap(ngrid_sim *sim, ngridi_state *st) {
    return ngridi_buffer_reserve(sim->ctx, &st->overlap,
                                 (size_t)sim->cell_capacity * sizeof(cl_float));
}

void ngridi_state_release(ngridi_state *st) {
    cl_mem *const all[] = {&st->pos[0], &st->pos[1], &st->vel[0],  &st->vel[1],
                           &st->force,  &st->counts, &st->overlap, &st->sort_flags};
    ngridi_buffers_release(all, sizeof all / sizeof all[0]);
}

int ngridi_state_copy(ngrid_sim *sim, const ngridi_state *from, ngridi_state *to) {
    ngrid_context *ctx = sim->ctx;
    size_t bytes = (size_t)sim->cells * 4 * sizeof(cl_float);
    NGRIDI_CL(ctx, clEnqueueCopyBuffer(ctx->queue, from->pos[from->cur], to->pos[0], 0, 0, bytes, 0,
                                       NULL, NULL));
    NGRIDI_CL(ctx, clEnqueueCopyBuffer(ctx->queue, from->vel[from->cur], to->vel[0], 0, 0, bytes, 0,
                                       NULL, NULL));
    NGRIDI_CL(ctx, clEnqueueCopyBuffer(ctx->queue, from->sort_flags, to->sort_flags, 0, 0,
                                       3 * sizeof(cl_uint), 0, NULL, NULL));
    to->cur = 0;
    to->lattice_valid = from->lattice_valid;
    return NGRID_OK;
}

cl_int ngridi_state_set_collide_args(cl_kernel kernel, const ngridi_state *st) {
    cl_int err = clSetKernelArg(kernel, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(kernel, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(kernel, 2, sizeof(cl_mem), &st->force);
    err |= clSetKernelArg(kernel, 3, sizeof(cl_mem), &st->counts);
    err |= clSetKernelArg(kernel, 4, sizeof(cl_mem), &st->overlap);
    return err;
}
