/* The neighborhood grid's lattice order: its shape, the placement of a new
 * state, the full per-axis sort and the incremental passes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

void ngridi_ng_wanted_shape(const ngrid_sim *sim, const float *pos, uint32_t shape[3]) {
    if (sim->iparam[NGRID_PARAM_LATTICE - 100] == NGRID_LATTICE_CUBIC)
        ngridi_lattice_shape(sim->particle_count, sim->dims, shape);
    else
        ngridi_lattice_shape_auto(pos, sim->particle_count, sim->dims,
                                  sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200],
                                  sim->cell_capacity, shape);
}

int ngridi_ng_upload_placed(ngrid_sim *sim, const float *pos, const float *vel,
                            const uint32_t shape[3], const uint32_t *id_of_cell) {
    ngrid_context *ctx = sim->ctx;
    uint32_t n = sim->particle_count, dims = sim->dims;
    uint32_t cells = shape[0] * shape[1] * shape[2];
    size_t bytes = (size_t)cells * 4 * sizeof(float);
    float *records = malloc(2 * bytes);
    NGRIDI_FAIL_IF(ctx, !records, NGRID_ERR_OUT_OF_MEMORY,
                   "placing the lattice: out of host memory");
    float *velocities = records + (size_t)cells * 4;
    memset(records, 0, 2 * bytes);
    uint32_t spare = n;
    for (uint32_t c = 0; c < cells; c++) {
        float *p = records + (size_t)c * 4, *v = velocities + (size_t)c * 4;
        /* Sentinels at +inf with ids n, n + 1, ... in cell order, so that
         * their ties sort in place (as ngrid_place's, whose ids are cells). */
        int real = id_of_cell[c] != UINT32_MAX;
        uint32_t id = real ? id_of_cell[c] : spare++;
        for (uint32_t a = 0; a < 3; a++)
            p[a] = real ? (a < dims ? pos[(size_t)id * dims + a] : 0.0f) : INFINITY;
        for (uint32_t a = 0; real && vel && a < dims; a++)
            v[a] = vel[(size_t)id * dims + a];
        memcpy(&p[3], &id, sizeof id);
    }
    cl_int err = clEnqueueWriteBuffer(ctx->queue, sim->state.pos[sim->state.cur], CL_FALSE, 0,
                                      bytes, records, 0, NULL, NULL);
    if (err == CL_SUCCESS)
        err = clEnqueueWriteBuffer(ctx->queue, sim->state.vel[sim->state.cur], CL_TRUE, 0, bytes,
                                   velocities, 0, NULL, NULL);
    if (err != CL_SUCCESS) clFinish(ctx->queue);
    free(records);
    NGRIDI_CL(ctx, err);
    memcpy(sim->lattice, shape, 3 * sizeof(uint32_t));
    sim->cells = cells;
    return ngridi_ng_sort_until_sorted(sim, &sim->state);
}

/* The power of two whose bitonic network sorts a line of len cells (the
 * kernels skip the comparators past its end: cl/ngrid_sort.cl). */
static uint32_t padded_length(uint32_t len) {
    uint32_t p = 1;
    while (p < len)
        p <<= 1;
    return p;
}

/* Local memory per line cell: a 64-bit key, a 32-bit slot, the record. */
#define SORT_BYTES_PER_CELL (8 + 4 + 32)
/* Lines per work-group of the serial kernel (its lanes). */
#define SERIAL_LANES 16

static void set_line_args(ngrid_sim *sim, ngridi_state *st, cl_kernel k, uint32_t axis,
                          uint32_t len, uint32_t stride, size_t lanes, cl_int *err) {
    cl_uint a = axis, l = len, s = stride;
    *err |= clSetKernelArg(k, 0, sizeof(cl_mem), &st->pos[st->cur]);
    *err |= clSetKernelArg(k, 1, sizeof(cl_mem), &st->vel[st->cur]);
    *err |= clSetKernelArg(k, 2, sizeof a, &a);
    *err |= clSetKernelArg(k, 3, sizeof l, &l);
    *err |= clSetKernelArg(k, 4, sizeof s, &s);
    *err |= clSetKernelArg(k, 5, sizeof(cl_mem), &sim->sort_changed);
    *err |= clSetKernelArg(k, 6, lanes * len * sizeof(cl_ulong), NULL);
    *err |= clSetKernelArg(k, 7, lanes * len * sizeof(cl_uint), NULL);
    *err |= clSetKernelArg(k, 8, lanes * len * 4 * sizeof(cl_float), NULL);
    *err |= clSetKernelArg(k, 9, lanes * len * 4 * sizeof(cl_float), NULL);
}

/* A work-group per line, a work-item per compare-exchange. */
static int sort_axis_group(ngrid_sim *sim, ngridi_state *st, uint32_t axis, uint32_t len,
                           uint32_t stride, int phase) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->sort_lines;
    size_t local = padded_length(len) / 2, limit = ngridi_work_group_limit(ctx, k);
    while (local > limit)
        local >>= 1;
    cl_int err = CL_SUCCESS;
    set_line_args(sim, st, k, axis, len, stride, 1, &err);
    err |= clSetKernelArg(k, 10, sizeof(cl_uint), NULL);
    NGRIDI_CL(ctx, err);
    return ngridi_enqueue(sim, k, (size_t)(sim->cells / len) * local, local, phase);
}

/* A work-item per line, SERIAL_LANES lines per work-group. */
static int sort_axis_serial(ngrid_sim *sim, ngridi_state *st, uint32_t axis, uint32_t len,
                            uint32_t stride, int phase) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->sort_lines_serial;
    cl_uint lines = sim->cells / len;
    size_t lanes = SERIAL_LANES < lines ? SERIAL_LANES : lines;
    cl_int err = CL_SUCCESS;
    set_line_args(sim, st, k, axis, len, stride, lanes, &err);
    err |= clSetKernelArg(k, 10, sizeof lines, &lines);
    NGRIDI_CL(ctx, err);
    return ngridi_enqueue(sim, k, lines, lanes, phase);
}

/* Which kernel sorts lines of len cells: local memory must hold them. */
static int choose_sort_path(const ngrid_sim *sim, uint32_t len) {
    cl_ulong local = sim->ctx->local_mem_bytes / SORT_BYTES_PER_CELL;
    int path = sim->sort_path;
    if (path == NGRIDI_SORT_PATH_AUTO)
        path = sim->ctx->is_cpu ? NGRIDI_SORT_PATH_SERIAL : NGRIDI_SORT_PATH_GROUP;
    if (sim->sort_line_cap && len > sim->sort_line_cap) return NGRIDI_SORT_PATH_GLOBAL;
    if (path == NGRIDI_SORT_PATH_SERIAL && (cl_ulong)len * SERIAL_LANES > local)
        path = NGRIDI_SORT_PATH_GROUP;
    if (path == NGRIDI_SORT_PATH_GROUP && len > local) path = NGRIDI_SORT_PATH_GLOBAL;
    return path;
}

/* Lines longer than local memory holds: every bitonic stage in global memory. */
static int sort_axis_global(ngrid_sim *sim, ngridi_state *st, uint32_t axis, uint32_t len,
                            uint32_t stride, int phase) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->sort_step;
    cl_uint a = axis, l = len, s = stride, padded = padded_length(len);
    cl_uint pairs = sim->cells / len * (padded / 2);
    NGRIDI_CL(ctx, clSetKernelArg(k, 0, sizeof(cl_mem), &st->pos[st->cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 1, sizeof(cl_mem), &st->vel[st->cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 2, sizeof a, &a));
    NGRIDI_CL(ctx, clSetKernelArg(k, 3, sizeof l, &l));
    NGRIDI_CL(ctx, clSetKernelArg(k, 4, sizeof s, &s));
    NGRIDI_CL(ctx, clSetKernelArg(k, 7, sizeof pairs, &pairs));
    NGRIDI_CL(ctx, clSetKernelArg(k, 8, sizeof(cl_mem), &sim->sort_changed));
    for (cl_uint stage = 2; stage <= padded; stage <<= 1) {
        for (cl_uint j = stage >> 1; j > 0; j >>= 1) {
            NGRIDI_CL(ctx, clSetKernelArg(k, 5, sizeof stage, &stage));
            NGRIDI_CL(ctx, clSetKernelArg(k, 6, sizeof j, &j));
            int status = ngridi_enqueue(sim, k, pairs, 0, phase);
            if (status != NGRID_OK) return status;
        }
    }
    return NGRID_OK;
}

/* One round of the full sort: every line of every axis sorted completely
 * (bitonic), filing events under phase. Sorting one axis can break the order
 * of another, so one round leaves the lattice nearly, not always, sorted. */
static int full_sort(ngrid_sim *sim, ngridi_state *st, int phase) {
    uint32_t stride = 1;
    for (uint32_t axis = 0; axis < sim->dims; axis++) {
        uint32_t len = sim->lattice[axis];
        int status = NGRID_OK;
        if (len >= 2) {
            switch (choose_sort_path(sim, len)) {
            case NGRIDI_SORT_PATH_SERIAL:
                status = sort_axis_serial(sim, st, axis, len, stride, phase);
                break;
            case NGRIDI_SORT_PATH_GROUP:
                status = sort_axis_group(sim, st, axis, len, stride, phase);
                break;
            default: status = sort_axis_global(sim, st, axis, len, stride, phase);
            }
        }
        if (status != NGRID_OK) return status;
        stride *= len;
    }
    return NGRID_OK;
}

/* SORT_PASSES odd-even passes per axis, each axis skipped on the device when
 * nothing can be out of order (see cl/ngrid_sort.cl). */
static int incremental_sort(ngrid_sim *sim, ngridi_state *st) {
    ngrid_context *ctx = sim->ctx;
    const ngridi_kernels *k = sim->kernels;
    NGRIDI_CL(ctx, clSetKernelArg(k->sort_flags_begin, 0, sizeof(cl_mem), &st->sort_flags));
    int status = ngridi_enqueue(sim, k->sort_flags_begin, 1, 0, NGRID_PHASE_ORGANIZE);
    cl_uint stride = 1, passes = (cl_uint)sim->iparam[NGRID_PARAM_SORT_PASSES - 100];
    for (uint32_t axis = 0; axis < sim->dims && status == NGRID_OK; axis++) {
        cl_uint a = axis, len = sim->lattice[axis], lines = sim->cells / len;
        if (len >= 2) {
            cl_kernel o = k->oddeven_lines;
            cl_int err = clSetKernelArg(o, 0, sizeof(cl_mem), &st->pos[st->cur]);
            err |= clSetKernelArg(o, 1, sizeof(cl_mem), &st->vel[st->cur]);
            err |= clSetKernelArg(o, 2, sizeof a, &a);
            err |= clSetKernelArg(o, 3, sizeof len, &len);
            err |= clSetKernelArg(o, 4, sizeof stride, &stride);
            err |= clSetKernelArg(o, 5, sizeof lines, &lines);
            err |= clSetKernelArg(o, 6, sizeof passes, &passes);
            err |= clSetKernelArg(o, 7, sizeof(cl_mem), &st->sort_flags);
            NGRIDI_CL(ctx, err);
            status = ngridi_enqueue(sim, o, lines, 0, NGRID_PHASE_ORGANIZE);
        }
        stride *= len;
    }
    return status;
}

int ngridi_ng_sort(ngrid_sim *sim, ngridi_state *st) {
    /* The uniform grid leaves the records in cell order: start over. */
    if (!st->lattice_valid) {
        int status = ngridi_ng_sort_until_sorted(sim, st);
        if (status != NGRID_OK) return status;
    }
    if (sim->iparam[NGRID_PARAM_SORT - 100] == NGRID_SORT_INCREMENTAL)
        return incremental_sort(sim, st);
    return full_sort(sim, st, NGRID_PHASE_ORGANIZE);
}

int ngridi_ng_sort_until_sorted(ngrid_sim *sim, ngridi_state *st) {
    ngrid_context *ctx = sim->ctx;
    for (int round = 0; round < NGRIDI_MAX_SORT_ROUNDS; round++) {
        cl_uint changed = 0;
        NGRIDI_CL(ctx, clEnqueueWriteBuffer(ctx->queue, sim->sort_changed, CL_FALSE, 0,
                                            sizeof changed, &changed, 0, NULL, NULL));
        int status = full_sort(sim, st, 0);
        if (status != NGRID_OK) return status;
        NGRIDI_CL(ctx, clEnqueueReadBuffer(ctx->queue, sim->sort_changed, CL_TRUE, 0,
                                           sizeof changed, &changed, 0, NULL, NULL));
        sim->sort_rounds = round + 1;
        if (!changed) break;
    }
    /* Sorted and at rest since: the incremental passes have nothing to do. */
    cl_uint clean[3] = {0, 0, 0};
    NGRIDI_CL(ctx, clEnqueueWriteBuffer(ctx->queue, st->sort_flags, CL_TRUE, 0, sizeof clean, clean,
                                        0, NULL, NULL));
    st->lattice_valid = 1;
    return NGRID_OK;
}
