/* Exact completion of the neighborhood grid's window: the recall check
 * finds every exact contact (on the device, ngridi_exact_contacts below),
 * and hands the ones outside the window to the device as lists by id;
 * every gather until the next check adds those that lie outside the window
 * then (cl/ngrid_gather.cl, ngrid_complete). The pairs a window misses in a
 * settled pile are the same step after step (measured: 69 of 112,110
 * contacts in the 3D paper pile at step 1,000, r = 3, all at lattice
 * distance 4, half of them overlapping by more than 0.8 R), so completing
 * them stops particles sinking into each other where recall alone would
 * call the window good. */
#include <stdlib.h>

#include "internal.h"

void ngridi_completion_release(ngrid_sim *sim) {
    ngridi_completion *k = &sim->completion;
    cl_mem *const all[] = {&k->cell_of, &k->owners, &k->start,      &k->partners,
                           &k->bins,    &k->found,  &k->found_count};
    ngridi_buffers_release(all, sizeof all / sizeof all[0]);
    k->owner_count = 0;
    k->partner_capacity = 0;
    k->found_capacity = 0;
}

void ngridi_completion_clear(ngrid_sim *sim) { sim->completion.owner_count = 0; }

/* *buf holding at least `need` items of item_bytes (*capacity of them):
 * grown by doubling, so a run settles on one buffer. */
static int reserve_grown(ngrid_context *ctx, cl_mem *buf, size_t *capacity, size_t need,
                         size_t item_bytes) {
    if (*buf && need <= *capacity) return NGRID_OK;
    size_t grown = *capacity ? *capacity : 1024;
    while (grown < need)
        grown *= 2;
    if (*buf) clReleaseMemObject(*buf);
    *buf = NULL;
    *capacity = 0;
    int status = ngridi_buffer_reserve(ctx, buf, grown * item_bytes);
    if (status == NGRID_OK) *capacity = grown;
    return status;
}

int ngridi_completion_set(ngrid_sim *sim, const uint32_t *owners, const uint32_t *start,
                          uint32_t owner_count, const uint32_t *partners) {
    ngrid_context *ctx = sim->ctx;
    ngridi_completion *k = &sim->completion;
    uint32_t n = sim->particle_count;
    k->owner_count = 0;
    if (owner_count == 0) return NGRID_OK;
    int status = ngridi_buffer_reserve(ctx, &k->cell_of, (size_t)n * sizeof(cl_uint));
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &k->owners, (size_t)n * sizeof(cl_uint));
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &k->start, ((size_t)n + 1) * sizeof(cl_uint));
    size_t count = start[owner_count];
    if (status == NGRID_OK)
        status = reserve_grown(ctx, &k->partners, &k->partner_capacity, count, sizeof(cl_uint));
    if (status != NGRID_OK) return status;
    cl_int err = clEnqueueWriteBuffer(ctx->queue, k->owners, CL_FALSE, 0,
                                      owner_count * sizeof(cl_uint), owners, 0, NULL, NULL);
    if (err == CL_SUCCESS)
        err =
            clEnqueueWriteBuffer(ctx->queue, k->start, CL_FALSE, 0,
                                 ((size_t)owner_count + 1) * sizeof(cl_uint), start, 0, NULL, NULL);
    if (err == CL_SUCCESS)
        err = clEnqueueWriteBuffer(ctx->queue, k->partners, CL_TRUE, 0, count * sizeof(cl_uint),
                                   partners, 0, NULL, NULL);
    if (err != CL_SUCCESS) clFinish(ctx->queue);
    NGRIDI_CL(ctx, err);
    k->owner_count = owner_count;
    return NGRID_OK;
}

/* Each id's lattice cell into k->cell_of, from the records in use. */
static int map_cells(ngrid_sim *sim, const ngridi_state *st, int phase) {
    ngrid_context *ctx = sim->ctx;
    ngridi_completion *k = &sim->completion;
    cl_uint cells = sim->cells, n = sim->particle_count;
    int status = ngridi_buffer_reserve(ctx, &k->cell_of, (size_t)n * sizeof(cl_uint));
    if (status != NGRID_OK) return status;
    cl_kernel at = sim->kernels->cell_of;
    cl_int err = clSetKernelArg(at, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(at, 1, sizeof(cl_mem), &k->cell_of);
    err |= clSetKernelArg(at, 2, sizeof cells, &cells);
    err |= clSetKernelArg(at, 3, sizeof n, &n);
    NGRIDI_CL(ctx, err);
    return ngridi_enqueue(sim, at, cells, 0, phase);
}

/* The completion kernels' arguments from cell_of on (ngrid_complete's and
 * ngrid_position_list_complete's), then the launch over the owners. */
static int enqueue_owners(ngrid_sim *sim, ngridi_state *st, cl_kernel add, cl_uint arg) {
    ngridi_completion *k = &sim->completion;
    ngrid_context *ctx = sim->ctx;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint owners = k->owner_count;
    cl_uint lx = sim->lattice[0], ly = sim->lattice[1];
    cl_int4 window = {{sim->window[0], sim->window[1], sim->window[2], 0}};
    cl_int err = CL_SUCCESS;
    err |= clSetKernelArg(add, arg++, sizeof(cl_mem), &k->cell_of);
    err |= clSetKernelArg(add, arg++, sizeof(cl_mem), &k->owners);
    err |= clSetKernelArg(add, arg++, sizeof(cl_mem), &k->start);
    err |= clSetKernelArg(add, arg++, sizeof owners, &owners);
    err |= clSetKernelArg(add, arg++, sizeof(cl_mem), &k->partners);
    err |= clSetKernelArg(add, arg++, sizeof lx, &lx);
    err |= clSetKernelArg(add, arg++, sizeof ly, &ly);
    err |= clSetKernelArg(add, arg++, sizeof window, &window);
    err |= clSetKernelArg(add, arg++, sizeof phys, &phys);
    NGRIDI_CL(ctx, err);
    int status = map_cells(sim, st, NGRID_PHASE_GATHER);
    return status == NGRID_OK ? ngridi_enqueue(sim, add, owners, 0, NGRID_PHASE_GATHER) : status;
}

int ngridi_completion_enqueue(ngrid_sim *sim, ngridi_state *st) {
    if (sim->completion.owner_count == 0) return NGRID_OK;
    cl_kernel add = sim->kernels->complete;
    cl_int err = clSetKernelArg(add, 0, sizeof(cl_mem), &st->pos[st->cur]);
    err |= clSetKernelArg(add, 1, sizeof(cl_mem), &st->vel[st->cur]);
    err |= clSetKernelArg(add, 2, sizeof(cl_mem), &st->force);
    err |= clSetKernelArg(add, 3, sizeof(cl_mem), &st->counts);
    NGRIDI_CL(sim->ctx, err);
    return enqueue_owners(sim, st, add, 4);
}

int ngridi_completion_enqueue_list(ngrid_sim *sim, ngridi_state *st) {
    if (sim->completion.owner_count == 0) return NGRID_OK;
    cl_kernel add = sim->kernels->position_list_complete;
    cl_uint arg = 0;
    int status = ngridi_position_list_args(sim, st, add, &arg);
    return status == NGRID_OK ? enqueue_owners(sim, st, add, arg) : status;
}

static int cl_status(ngrid_context *ctx, cl_int err, const char *call) {
    return err == CL_SUCCESS ? NGRID_OK : ngridi_fail_cl(ctx, err, call);
}

static int compare_triples(const void *a, const void *b) {
    const uint32_t *x = a, *y = b;
    if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
    return (x[1] > y[1]) - (x[1] < y[1]);
}

int ngridi_offset_in_window(uint32_t packed, const int window[3]) {
    return (int)NGRIDI_OFFSET_OF(packed, 0) <= window[0] &&
           (int)NGRIDI_OFFSET_OF(packed, 1) <= window[1] &&
           (int)NGRIDI_OFFSET_OF(packed, 2) <= window[2];
}

int ngridi_exact_contacts(ngrid_sim *sim, const int window[3], float skin, uint32_t capacity,
                          double hist[NGRIDI_CHECK_HISTOGRAM], uint32_t **found,
                          uint32_t *found_count) {
    ngrid_context *ctx = sim->ctx;
    ngridi_completion *k = &sim->completion;
    *found = NULL;
    *found_count = 0;
    /* Zeros to clear the counters with, then the histogram read back: the
     * queue is in order, so the read lands after the writes have read it. */
    cl_uint *bins = calloc(NGRIDI_CHECK_HISTOGRAM, sizeof *bins), count = 0;
    NGRIDI_FAIL_IF(ctx, !bins, NGRID_ERR_OUT_OF_MEMORY, "recall check: out of host memory");
    size_t bin_bytes = NGRIDI_CHECK_HISTOGRAM * sizeof *bins;
    int status = ngridi_buffer_reserve(ctx, &k->bins, bin_bytes);
    if (status == NGRID_OK)
        status = reserve_grown(ctx, &k->found, &k->found_capacity, capacity, 3 * sizeof(cl_uint));
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &k->found_count, sizeof(cl_uint));
    if (status == NGRID_OK) status = map_cells(sim, &sim->state, 0);
    /* The uniform grid orders a copy into the other record buffers: the
     * lattice stays as it is, and the search its kernels' own. */
    ngridi_state ordered = sim->state;
    if (status == NGRID_OK) status = ngridi_hash_organize(sim, &ordered, 0);
    if (status == NGRID_OK)
        status = cl_status(
            ctx,
            clEnqueueWriteBuffer(ctx->queue, k->bins, CL_FALSE, 0, bin_bytes, bins, 0, NULL, NULL),
            "clEnqueueWriteBuffer");
    if (status == NGRID_OK)
        status = cl_status(ctx,
                           clEnqueueWriteBuffer(ctx->queue, k->found_count, CL_FALSE, 0,
                                                sizeof(cl_uint), bins, 0, NULL, NULL),
                           "clEnqueueWriteBuffer");
    if (status == NGRID_OK)
        status = ngridi_hash_check(sim, &ordered, k->cell_of, window, skin, k->bins, k->found,
                                   k->found_count, capacity);
    if (status == NGRID_OK)
        status = cl_status(
            ctx,
            clEnqueueReadBuffer(ctx->queue, k->bins, CL_FALSE, 0, bin_bytes, bins, 0, NULL, NULL),
            "clEnqueueReadBuffer");
    if (status == NGRID_OK)
        status = cl_status(ctx,
                           clEnqueueReadBuffer(ctx->queue, k->found_count, CL_TRUE, 0, sizeof count,
                                               &count, 0, NULL, NULL),
                           "clEnqueueReadBuffer");
    if (status != NGRID_OK) clFinish(ctx->queue);
    for (int b = 0; status == NGRID_OK && b < NGRIDI_CHECK_HISTOGRAM; b++)
        hist[b] = (double)bins[b];
    free(bins);
    if (status != NGRID_OK) return status;
    if (count > capacity) {
        *found_count = count;
        return NGRID_OK;
    }
    uint32_t *triples = malloc(((size_t)count + 1) * 3 * sizeof *triples);
    NGRIDI_FAIL_IF(ctx, !triples, NGRID_ERR_OUT_OF_MEMORY, "recall check: out of host memory");
    cl_int err =
        count ? clEnqueueReadBuffer(ctx->queue, k->found, CL_TRUE, 0,
                                    (size_t)count * 3 * sizeof(cl_uint), triples, 0, NULL, NULL)
              : CL_SUCCESS;
    if (err != CL_SUCCESS) {
        free(triples);
        NGRIDI_CL(ctx, err);
    }
    /* Found in whatever order the device's atomics gave: sorted, the same
     * run gives the same lists. */
    qsort(triples, count, 3 * sizeof *triples, compare_triples);
    *found = triples;
    *found_count = count;
    return NGRID_OK;
}
