/* Brute force: every pair, tiled through local memory. The exact reference
 * for small N: O(N^2), so meant for N up to 65,536 (larger N works, slowly). */
#include "method.h"

#define BRUTE_TILE 64

static int search(ngrid_sim *sim, ngridi_state *st) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel c = sim->kernels->brute_collide;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells;
    /* The kernel pads the last tile (records may be any count). */
    size_t tile = records < BRUTE_TILE ? records : BRUTE_TILE;
    cl_int err = ngridi_state_set_collide_args(c, st);
    err |= clSetKernelArg(c, 5, sizeof records, &records);
    err |= clSetKernelArg(c, 6, sizeof phys, &phys);
    err |= clSetKernelArg(c, 7, tile * 4 * sizeof(cl_float), NULL);
    NGRIDI_CL(ctx, err);
    return ngridi_enqueue(sim, c, records, tile, NGRID_PHASE_GATHER);
}

static int list(ngrid_sim *sim, ngridi_state *st) {
    cl_kernel k = sim->kernels->position_list_all;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells, arg = 0;
    int status = ngridi_position_list_args(sim, st, k, &arg);
    if (status != NGRID_OK) return status;
    cl_int err = clSetKernelArg(k, arg++, sizeof records, &records);
    err |= clSetKernelArg(k, arg++, sizeof phys, &phys);
    NGRIDI_CL(sim->ctx, err);
    return ngridi_enqueue(sim, k, records, 0, NGRID_PHASE_GATHER);
}

const ngridi_method ngridi_brute_force = {
    .id = NGRID_METHOD_BRUTE_FORCE,
    .name = "brute",
    .exact = 1,
    .keeps_lattice_order = 1, /* it reads the records where they are */
    .max_lane_width = 0,
    .search = search,
    .list = list,
    .release = NULL,
};
