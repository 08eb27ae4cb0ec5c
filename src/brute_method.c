/* Brute force: every pair, tiled through local memory. The exact reference
 * for small N: O(N^2), so meant for N up to 65,536 (larger N works, slowly). */
#include "internal.h"

#define BRUTE_TILE 64

int ngridi_brute_collide(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    int status = ngridi_hash_reserve(sim); /* for its overlap buffer */
    if (status != NGRID_OK) return status;
    cl_kernel c = sim->kernels->brute_collide;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells;
    /* The kernel pads the last tile (records may be any count). */
    size_t tile = records < BRUTE_TILE ? records : BRUTE_TILE;
    cl_int err = CL_SUCCESS;
    err |= clSetKernelArg(c, 0, sizeof(cl_mem), &sim->pos[sim->cur]);
    err |= clSetKernelArg(c, 1, sizeof(cl_mem), &sim->vel[sim->cur]);
    err |= clSetKernelArg(c, 2, sizeof(cl_mem), &sim->force);
    err |= clSetKernelArg(c, 3, sizeof(cl_mem), &sim->counts);
    err |= clSetKernelArg(c, 4, sizeof(cl_mem), &sim->hash.overlap);
    err |= clSetKernelArg(c, 5, sizeof records, &records);
    err |= clSetKernelArg(c, 6, sizeof phys, &phys);
    err |= clSetKernelArg(c, 7, tile * 4 * sizeof(cl_float), NULL);
    NGRIDI_CL(ctx, err);
    return ngridi_enqueue(sim, c, records, tile, NGRID_PHASE_GATHER);
}
