/* The uniform grid: cell hash, stable LSD radix sort of (cell, record) in
 * chunks, cell ranges, and the 27-cell collide. Exact: no per-cell capacity,
 * every particle in a neighbouring cell is tested. */
#include <math.h>

#include "method.h"

/* Most cells the grid may have, whatever the radius: past it cells grow. */
#define MAX_GRID_CELLS (1u << 22)
#define SCAN_GROUP 256

/* Cells of at least 2R (a hair more, so rounding can never split a contact
 * over two cells that are not neighbours), clamped to MAX_GRID_CELLS. */
static void grid_shape(const ngrid_sim *sim, ngridi_grid *g) {
    double lo = sim->fparam[NGRID_PARAM_BOX_MIN - 200], hi = sim->fparam[NGRID_PARAM_BOX_MAX - 200];
    double cell = 2.0 * sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200] * (1.0 + 1e-5);
    double extent = hi - lo;
    double per_axis_cap =
        sim->dims == 3 ? cbrt((double)MAX_GRID_CELLS) : sqrt((double)MAX_GRID_CELLS);
    double per_axis = ceil(extent / cell);
    if (per_axis > per_axis_cap) {
        per_axis = floor(per_axis_cap);
        cell = extent / per_axis;
    }
    if (per_axis < 1) per_axis = 1;
    uint32_t side = (uint32_t)per_axis;
    g->origin = (float)lo;
    g->inv_cell = (float)(1.0 / cell);
    g->size[0] = side;
    g->size[1] = side;
    g->size[2] = sim->dims == 3 ? side : 1;
    g->size[3] = 0;
    g->cell_count = g->size[0] * g->size[1] * g->size[2];
}

/* Chunks of the radix sort: a few per compute unit on a CPU (each is one
 * work-item's serial loop), many small ones elsewhere. */
static uint32_t chunk_count(const ngrid_sim *sim) {
    uint32_t chunk_len = sim->ctx->is_cpu ? 4096 : 256;
    uint32_t chunks = (sim->cell_capacity + chunk_len - 1) / chunk_len;
    return chunks ? chunks : 1;
}

static void release(ngrid_sim *sim) {
    ngridi_hash_buffers *h = &sim->hash;
    cl_mem *const all[] = {&h->keys[0], &h->keys[1], &h->vals[0],
                           &h->vals[1], &h->hist,    &h->cell_first};
    ngridi_buffers_release(all, sizeof all / sizeof all[0]);
    h->cell_capacity = 0;
}

static int reserve(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    ngridi_hash_buffers *h = &sim->hash;
    ngridi_grid grid;
    grid_shape(sim, &grid);
    /* The radius may have changed: regrow the cell ranges when needed. */
    if (h->cell_capacity < grid.cell_count) {
        if (h->cell_first) clReleaseMemObject(h->cell_first);
        h->cell_first = NULL;
        h->cell_capacity = 0;
    }
    size_t records = (size_t)sim->cell_capacity * sizeof(cl_uint);
    h->chunks = chunk_count(sim);
    int status = NGRID_OK;
    cl_mem *per_record[] = {&h->keys[0], &h->keys[1], &h->vals[0], &h->vals[1]};
    for (size_t i = 0; i < 4 && status == NGRID_OK; i++)
        status = ngridi_buffer_reserve(ctx, per_record[i], records);
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &h->hist,
                                       (size_t)NGRIDI_RADIX_BINS * h->chunks * sizeof(cl_uint));
    size_t ranges = ((size_t)grid.cell_count + 1) * sizeof(cl_uint);
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &h->cell_first, ranges);
    if (status == NGRID_OK) h->cell_capacity = grid.cell_count;
    return status;
}

static int radix_pass(ngrid_sim *sim, int in, uint32_t shift, int phase) {
    ngrid_context *ctx = sim->ctx;
    const ngridi_kernels *k = sim->kernels;
    ngridi_hash_buffers *h = &sim->hash;
    cl_uint records = sim->cells, chunks = h->chunks, chunk_len = (records + chunks - 1) / chunks;
    cl_uint sh = shift, hist_len = NGRIDI_RADIX_BINS * chunks;
    cl_int err = CL_SUCCESS;
    err |= clSetKernelArg(k->radix_count, 0, sizeof(cl_mem), &h->keys[in]);
    err |= clSetKernelArg(k->radix_count, 1, sizeof(cl_mem), &h->hist);
    err |= clSetKernelArg(k->radix_count, 2, sizeof records, &records);
    err |= clSetKernelArg(k->radix_count, 3, sizeof chunk_len, &chunk_len);
    err |= clSetKernelArg(k->radix_count, 4, sizeof chunks, &chunks);
    err |= clSetKernelArg(k->radix_count, 5, sizeof sh, &sh);
    err |= clSetKernelArg(k->scan, 0, sizeof(cl_mem), &h->hist);
    err |= clSetKernelArg(k->scan, 1, sizeof hist_len, &hist_len);
    err |= clSetKernelArg(k->scan, 2, SCAN_GROUP * sizeof(cl_uint), NULL);
    err |= clSetKernelArg(k->radix_scatter, 0, sizeof(cl_mem), &h->keys[in]);
    err |= clSetKernelArg(k->radix_scatter, 1, sizeof(cl_mem), &h->vals[in]);
    err |= clSetKernelArg(k->radix_scatter, 2, sizeof(cl_mem), &h->keys[1 - in]);
    err |= clSetKernelArg(k->radix_scatter, 3, sizeof(cl_mem), &h->vals[1 - in]);
    err |= clSetKernelArg(k->radix_scatter, 4, sizeof(cl_mem), &h->hist);
    err |= clSetKernelArg(k->radix_scatter, 5, sizeof records, &records);
    err |= clSetKernelArg(k->radix_scatter, 6, sizeof chunk_len, &chunk_len);
    err |= clSetKernelArg(k->radix_scatter, 7, sizeof chunks, &chunks);
    err |= clSetKernelArg(k->radix_scatter, 8, sizeof sh, &sh);
    NGRIDI_CL(ctx, err);
    int status = ngridi_enqueue(sim, k->radix_count, chunks, 0, phase);
    if (status == NGRID_OK) status = ngridi_enqueue(sim, k->scan, SCAN_GROUP, SCAN_GROUP, phase);
    if (status == NGRID_OK) status = ngridi_enqueue(sim, k->radix_scatter, chunks, 0, phase);
    return status;
}

int ngridi_hash_organize(ngrid_sim *sim, ngridi_state *st, int phase) {
    ngrid_context *ctx = sim->ctx;
    const ngridi_kernels *k = sim->kernels;
    ngridi_hash_buffers *h = &sim->hash;
    int status = reserve(sim);
    if (status != NGRID_OK) return status;
    ngridi_grid grid;
    grid_shape(sim, &grid);
    cl_uint records = sim->cells, count = sim->particle_count, cells = grid.cell_count;
    cl_int err = CL_SUCCESS;
    err |= clSetKernelArg(k->hash, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k->hash, 1, sizeof(cl_mem), &h->keys[0]);
    err |= clSetKernelArg(k->hash, 2, sizeof(cl_mem), &h->vals[0]);
    err |= clSetKernelArg(k->hash, 3, sizeof records, &records);
    err |= clSetKernelArg(k->hash, 4, sizeof count, &count);
    err |= clSetKernelArg(k->hash, 5, sizeof grid, &grid);
    NGRIDI_CL(ctx, err);
    status = ngridi_enqueue(sim, k->hash, records, 0, phase);
    /* Keys run 0..cell_count (sentinels): sort only the bits they use. */
    uint32_t bits = 0;
    while (bits < 32 && (1ull << bits) <= cells)
        bits++;
    int in = 0;
    for (uint32_t shift = 0; shift < bits && status == NGRID_OK; shift += NGRIDI_RADIX_BITS) {
        status = radix_pass(sim, in, shift, phase);
        in = 1 - in;
    }
    if (status != NGRID_OK) return status;
    int out = 1 - st->cur;
    err |= clSetKernelArg(k->reorder, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k->reorder, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(k->reorder, 2, sizeof(cl_mem), &st->pos[out]);
    err |= clSetKernelArg(k->reorder, 3, sizeof(cl_mem), &st->vel[out]);
    err |= clSetKernelArg(k->reorder, 4, sizeof(cl_mem), &h->vals[in]);
    err |= clSetKernelArg(k->reorder, 5, sizeof records, &records);
    err |= clSetKernelArg(k->cell_ranges, 0, sizeof(cl_mem), &h->keys[in]);
    err |= clSetKernelArg(k->cell_ranges, 1, sizeof(cl_mem), &h->cell_first);
    err |= clSetKernelArg(k->cell_ranges, 2, sizeof records, &records);
    err |= clSetKernelArg(k->cell_ranges, 3, sizeof cells, &cells);
    NGRIDI_CL(ctx, err);
    status = ngridi_enqueue(sim, k->reorder, records, 0, phase);
    if (status != NGRID_OK) return status;
    st->cur = out;
    return ngridi_enqueue(sim, k->cell_ranges, (size_t)records + 1, 0, phase);
}

static int collide(ngrid_sim *sim, ngridi_state *st) {
    ngrid_context *ctx = sim->ctx;
    const ngridi_kernels *k = sim->kernels;
    ngridi_hash_buffers *h = &sim->hash;
    ngridi_grid grid;
    grid_shape(sim, &grid);
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells;
    int lanes = ngridi_uses_lane_kernels(sim);
    cl_kernel c = lanes ? k->hash_collide_lanes : k->hash_collide;
    cl_int err = ngridi_state_set_collide_args(c, st);
    err |= clSetKernelArg(c, 5, sizeof(cl_mem), &h->cell_first);
    err |= clSetKernelArg(c, 6, sizeof records, &records);
    err |= clSetKernelArg(c, 7, sizeof grid, &grid);
    err |= clSetKernelArg(c, 8, sizeof phys, &phys);
    NGRIDI_CL(ctx, err);
    cl_uint width = k->lane_width;
    size_t items = lanes ? ((size_t)records + width - 1) / width : records;
    return ngridi_enqueue(sim, c, items, lanes ? ngridi_lane_group(ctx, c) : 0, NGRID_PHASE_GATHER);
}

/* Grid cells each side the check's search reaches at most. */
#define CHECK_MAX_BLOCK_CELLS 16

int ngridi_hash_check(ngrid_sim *sim, const ngridi_state *st, cl_mem cell_of, const int window[3],
                      float skin, cl_mem bins, cl_mem found, cl_mem found_count, cl_uint capacity) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->hash_check;
    ngridi_grid grid;
    grid_shape(sim, &grid);
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells, lx = sim->lattice[0], ly = sim->lattice[1];
    cl_int4 edge = {{window[0], window[1], window[2], 0}};
    /* Hard contacts need every near pair: the block widened to the reach. */
    double reach_cells = ceil((2.0 * phys.radius + skin) * grid.inv_cell);
    cl_int block = !ngridi_hard_contacts(sim)            ? 1
                   : reach_cells > CHECK_MAX_BLOCK_CELLS ? CHECK_MAX_BLOCK_CELLS
                                                         : (cl_int)reach_cells;
    cl_uint arg = 0;
    cl_int err = clSetKernelArg(k, arg++, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(k, arg++, sizeof(cl_mem), &sim->hash.cell_first);
    err |= clSetKernelArg(k, arg++, sizeof records, &records);
    err |= clSetKernelArg(k, arg++, sizeof grid, &grid);
    err |= clSetKernelArg(k, arg++, sizeof phys, &phys);
    err |= clSetKernelArg(k, arg++, sizeof(cl_mem), &cell_of);
    err |= clSetKernelArg(k, arg++, sizeof lx, &lx);
    err |= clSetKernelArg(k, arg++, sizeof ly, &ly);
    err |= clSetKernelArg(k, arg++, sizeof edge, &edge);
    err |= clSetKernelArg(k, arg++, sizeof skin, &skin);
    err |= clSetKernelArg(k, arg++, sizeof block, &block);
    err |= clSetKernelArg(k, arg++, sizeof(cl_mem), &bins);
    err |= clSetKernelArg(k, arg++, sizeof(cl_mem), &found);
    err |= clSetKernelArg(k, arg++, sizeof(cl_mem), &found_count);
    err |= clSetKernelArg(k, arg++, sizeof capacity, &capacity);
    NGRIDI_CL(ctx, err);
    /* A work-group shares one local histogram: as many as the lane kernels'. */
    return ngridi_enqueue(sim, k, records, ngridi_lane_group(ctx, k), 0);
}

static int search(ngrid_sim *sim, ngridi_state *st) {
    int status = ngridi_hash_organize(sim, st, NGRID_PHASE_ORGANIZE);
    return status == NGRID_OK ? collide(sim, st) : status;
}

static int list(ngrid_sim *sim, ngridi_state *st) {
    int status = ngridi_hash_organize(sim, st, NGRID_PHASE_ORGANIZE);
    if (status != NGRID_OK) return status;
    cl_kernel k = sim->kernels->position_list_cells;
    ngridi_grid grid;
    grid_shape(sim, &grid);
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells, arg = 0;
    cl_mem max_speed;
    status = ngridi_position_max_speed(sim, st, &max_speed);
    if (status == NGRID_OK) status = ngridi_position_list_args(sim, st, k, &arg);
    if (status != NGRID_OK) return status;
    cl_int err = clSetKernelArg(k, arg++, sizeof(cl_mem), &sim->hash.cell_first);
    err |= clSetKernelArg(k, arg++, sizeof(cl_mem), &max_speed);
    err |= clSetKernelArg(k, arg++, sizeof records, &records);
    err |= clSetKernelArg(k, arg++, sizeof grid, &grid);
    err |= clSetKernelArg(k, arg++, sizeof phys, &phys);
    NGRIDI_CL(sim->ctx, err);
    return ngridi_enqueue(sim, k, records, 0, NGRID_PHASE_GATHER);
}

const ngridi_method ngridi_uniform_grid = {
    .id = NGRID_METHOD_UNIFORM_GRID,
    .name = "ug",
    .exact = 1,
    .keeps_lattice_order = 0, /* the records end in cell order */
    /* Its lanes walk cell ranges of different lengths, so more of them
     * idle: 16 lanes measured slower than 8 (data/bench/NOTES.md, "Tuning constants"). */
    .max_lane_width = 8,
    .search = search,
    .list = list,
    .release = release,
};
