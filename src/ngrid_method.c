/* The neighborhood grid: each particle tests the extended Moore window of
 * its lattice cell (the gather), after the lattice is sorted (ngrid_sort.c)
 * and before the exact completion adds what the window missed. */
#include "method.h"

/* The row gather also needs padding for the window along its rows (x):
 * radii up to its cap. */
static int use_row_gather(const ngrid_sim *sim) {
    return ngridi_uses_lane_kernels(sim) && sim->window[0] <= NGRIDI_ROW_MAX_RADIUS;
}

static int gather(ngrid_sim *sim, ngridi_state *st) {
    ngrid_context *ctx = sim->ctx;
    const ngridi_kernels *k = sim->kernels;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint cells = sim->cells, lx = sim->lattice[0], ly = sim->lattice[1], lz = sim->lattice[2];
    cl_uint stride = sim->soa_stride;
    cl_int4 window = {{sim->window[0], sim->window[1], sim->window[2], 0}};
    int rows = use_row_gather(sim);
    cl_int err = clSetKernelArg(k->pack, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k->pack, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(k->pack, 2, sizeof(cl_mem), &sim->soa);
    err |= clSetKernelArg(k->pack, 3, sizeof stride, &stride);
    err |= clSetKernelArg(k->pack, 4, sizeof cells, &cells);
    cl_kernel g = rows ? k->gather_rows : k->gather;
    cl_uint arg = 0;
    if (!rows) {
        err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &st->pos[st->cur]);
        err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &st->vel[st->cur]);
    }
    err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &sim->soa);
    err |= clSetKernelArg(g, arg++, sizeof stride, &stride);
    err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &st->force);
    err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &st->counts);
    err |= clSetKernelArg(g, arg++, sizeof lx, &lx);
    err |= clSetKernelArg(g, arg++, sizeof ly, &ly);
    err |= clSetKernelArg(g, arg++, sizeof lz, &lz);
    err |= clSetKernelArg(g, arg++, sizeof window, &window);
    err |= clSetKernelArg(g, arg++, sizeof phys, &phys);
    NGRIDI_CL(ctx, err);
    /* The per-cell kernel reads the copy only in its row prefilter (x radius >= 3). */
    int status = rows || window.s[0] >= NGRIDI_ROW_PREFILTER_RADIUS
                     ? ngridi_enqueue(sim, k->pack, cells, 0, NGRID_PHASE_GATHER)
                     : NGRID_OK;
    cl_uint width = k->lane_width;
    size_t items = rows ? (size_t)(lx + width - 1) / width * ly * lz : cells;
    size_t group = rows ? ngridi_lane_group(ctx, g) : 0;
    if (status == NGRID_OK) status = ngridi_enqueue(sim, g, items, group, NGRID_PHASE_GATHER);
    return status == NGRID_OK ? ngridi_completion_enqueue(sim, st) : status;
}

static int search(ngrid_sim *sim, ngridi_state *st) {
    int status = ngridi_ng_sort(sim, st);
    return status == NGRID_OK ? gather(sim, st) : status;
}

/* The window's partners, then the completion's beyond it. */
static int list(ngrid_sim *sim, ngridi_state *st) {
    int status = ngridi_ng_sort(sim, st);
    if (status != NGRID_OK) return status;
    cl_kernel k = sim->kernels->position_list_window;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint lx = sim->lattice[0], ly = sim->lattice[1], lz = sim->lattice[2], arg = 0;
    cl_int4 window = {{sim->window[0], sim->window[1], sim->window[2], 0}};
    status = ngridi_position_list_args(sim, st, k, &arg);
    if (status != NGRID_OK) return status;
    cl_int err = clSetKernelArg(k, arg++, sizeof lx, &lx);
    err |= clSetKernelArg(k, arg++, sizeof ly, &ly);
    err |= clSetKernelArg(k, arg++, sizeof lz, &lz);
    err |= clSetKernelArg(k, arg++, sizeof window, &window);
    err |= clSetKernelArg(k, arg++, sizeof phys, &phys);
    NGRIDI_CL(sim->ctx, err);
    status = ngridi_enqueue(sim, k, sim->cells, 0, NGRID_PHASE_GATHER);
    return status == NGRID_OK ? ngridi_completion_enqueue_list(sim, st) : status;
}

const ngridi_method ngridi_neighborhood_grid = {
    .id = NGRID_METHOD_NEIGHBORHOOD_GRID,
    .name = "ng",
    .exact = 0,
    .keeps_lattice_order = 1,
    .max_lane_width = 0,
    .search = search,
    .list = list,
    .release = NULL,
};
