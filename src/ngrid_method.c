/* The neighborhood grid: lattice shape, the full per-axis sort, the gather. */
#include <math.h>
#include <stdio.h>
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
    cl_int err = clEnqueueWriteBuffer(ctx->queue, sim->pos[sim->cur], CL_FALSE, 0, bytes, records,
                                      0, NULL, NULL);
    if (err == CL_SUCCESS)
        err = clEnqueueWriteBuffer(ctx->queue, sim->vel[sim->cur], CL_TRUE, 0, bytes, velocities, 0,
                                   NULL, NULL);
    if (err != CL_SUCCESS) clFinish(ctx->queue);
    free(records);
    NGRIDI_CL(ctx, err);
    memcpy(sim->lattice, shape, 3 * sizeof(uint32_t));
    sim->cells = cells;
    return ngridi_ng_sort_until_sorted(sim);
}

/* Appends to buf (NUL-terminated, cap bytes). */
static void append(char *buf, size_t cap, const char *fmt, int value) {
    size_t used = strlen(buf);
    if (used < cap) snprintf(buf + used, cap - used, fmt, value);
}

uint32_t ngridi_lane_width(const ngrid_context *ctx, const int64_t *iparam) {
    /* The uniform grid's lanes walk cell ranges of different lengths, so
     * more of them idle: 16 lanes measured slower than 8 there (collide
     * 9.7-10.8 against 7.5-7.9 ms at 262,144 on AVX-512). */
    if (iparam[NGRID_PARAM_METHOD - 100] == NGRID_METHOD_UNIFORM_GRID && ctx->row_width > 8)
        return 8;
    return ctx->row_width;
}

void ngridi_ng_build_options(const ngrid_sim *sim, const int64_t *iparam, const int window[3],
                             char *buf, size_t cap) {
    snprintf(buf, cap, "-DNG_DIMS=%u -DNG_ROW_WIDTH=%u", sim->dims,
             ngridi_lane_width(sim->ctx, iparam));
    if (sim->ctx->is_pocl) append(buf, cap, " -DNG_POCL=%d", 1);
    if (sim->ctx->correct_div_sqrt) append(buf, cap, " -cl-fp32-correctly-rounded-divide-sqrt", 0);
    if (!iparam[NGRID_PARAM_SPECIALIZE - 100]) return; /* generic: run-time branches */
    /* Features from the values the kernels will see: floats, so that a
     * double that rounds to 0 does not switch a term on. */
    const double *f = sim->fparam;
#define FP(name) ((float)f[NGRID_PARAM_##name - 200])
#define IP(name) iparam[NGRID_PARAM_##name - 100]
    int gravity =
        FP(GRAVITY_X) != 0 || FP(GRAVITY_Y) != 0 || (sim->dims == 3 && FP(GRAVITY_Z) != 0);
    append(buf, cap, " -DNG_SPECIALIZED", 0);
    /* Only the windows the gathers unroll get a build of their own: the
     * others run the same loops at a run-time radius (the same bits), and
     * the recall target moves among them, each new build a compile
     * (measured, PoCL on 2 cores: 2-7 s, where unrolling gains 0-15% of the
     * gather at r <= 3). So only the symmetric small windows unroll. */
    int symmetric = window[0] == window[1] && (sim->dims == 2 || window[1] == window[2]);
    if (symmetric && window[0] <= NGRIDI_UNROLLED_MAX_RADIUS) {
        append(buf, cap, " -DNG_WINDOW_X=%d", window[0]);
        append(buf, cap, " -DNG_WINDOW_Y=%d", window[1]);
        append(buf, cap, " -DNG_WINDOW_Z=%d", window[2]);
    }
    append(buf, cap, " -DNG_INTEGRATOR=%d", (int)IP(INTEGRATOR));
    append(buf, cap, " -DNG_SHAPE=%d", (int)IP(SHAPE));
    append(buf, cap, " -DNG_FEAT_GRAVITY=%d", gravity);
    append(buf, cap, " -DNG_FEAT_WALLS=%d", IP(WALLS) != 0);
    append(buf, cap, " -DNG_FEAT_COLLIDER=%d", FP(COLLIDER_RADIUS) > 0);
    append(buf, cap, " -DNG_FEAT_DAMPING=%d", FP(DAMPING) != 0);
    append(buf, cap, " -DNG_FEAT_SHEAR=%d", FP(SHEAR) != 0);
    append(buf, cap, " -DNG_FEAT_ATTRACTION=%d", FP(ATTRACTION) != 0);
    append(buf, cap, " -DNG_FEAT_GLOBAL_DAMPING=%d", FP(GLOBAL_DAMPING) != 1);
    append(buf, cap, " -DNG_FEAT_MAX_SPEED=%d", FP(MAX_SPEED) > 0);
    append(buf, cap, " -DNG_FEAT_TRACK_MOTION=%d", IP(SORT) == NGRID_SORT_INCREMENTAL);
#undef FP
#undef IP
}

static size_t kernel_work_group_limit(ngrid_context *ctx, cl_kernel kernel) {
    size_t limit = 0;
    if (clGetKernelWorkGroupInfo(kernel, ctx->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof limit,
                                 &limit, NULL) != CL_SUCCESS ||
        limit == 0)
        limit = 1;
    return limit;
}

size_t ngridi_lane_group(ngrid_context *ctx, cl_kernel kernel) {
    size_t limit = kernel_work_group_limit(ctx, kernel);
    return limit < NGRIDI_LANE_GROUP ? limit : NGRIDI_LANE_GROUP;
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

static void set_line_args(ngrid_sim *sim, cl_kernel k, uint32_t axis, uint32_t len, uint32_t stride,
                          size_t lanes, cl_int *err) {
    cl_uint a = axis, l = len, s = stride;
    *err |= clSetKernelArg(k, 0, sizeof(cl_mem), &sim->pos[sim->cur]);
    *err |= clSetKernelArg(k, 1, sizeof(cl_mem), &sim->vel[sim->cur]);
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
static int sort_axis_group(ngrid_sim *sim, uint32_t axis, uint32_t len, uint32_t stride,
                           int phase) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->sort_lines;
    size_t local = padded_length(len) / 2, limit = kernel_work_group_limit(ctx, k);
    while (local > limit)
        local >>= 1;
    cl_int err = CL_SUCCESS;
    set_line_args(sim, k, axis, len, stride, 1, &err);
    err |= clSetKernelArg(k, 10, sizeof(cl_uint), NULL);
    NGRIDI_CL(ctx, err);
    return ngridi_enqueue(sim, k, (size_t)(sim->cells / len) * local, local, phase);
}

/* A work-item per line, SERIAL_LANES lines per work-group. */
static int sort_axis_serial(ngrid_sim *sim, uint32_t axis, uint32_t len, uint32_t stride,
                            int phase) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->sort_lines_serial;
    cl_uint lines = sim->cells / len;
    size_t lanes = SERIAL_LANES < lines ? SERIAL_LANES : lines;
    cl_int err = CL_SUCCESS;
    set_line_args(sim, k, axis, len, stride, lanes, &err);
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
static int sort_axis_global(ngrid_sim *sim, uint32_t axis, uint32_t len, uint32_t stride,
                            int phase) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->sort_step;
    cl_uint a = axis, l = len, s = stride, padded = padded_length(len);
    cl_uint pairs = sim->cells / len * (padded / 2);
    NGRIDI_CL(ctx, clSetKernelArg(k, 0, sizeof(cl_mem), &sim->pos[sim->cur]));
    NGRIDI_CL(ctx, clSetKernelArg(k, 1, sizeof(cl_mem), &sim->vel[sim->cur]));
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
static int full_sort(ngrid_sim *sim, int phase) {
    uint32_t stride = 1;
    for (uint32_t axis = 0; axis < sim->dims; axis++) {
        uint32_t len = sim->lattice[axis];
        int status = NGRID_OK;
        if (len >= 2) {
            switch (choose_sort_path(sim, len)) {
            case NGRIDI_SORT_PATH_SERIAL:
                status = sort_axis_serial(sim, axis, len, stride, phase);
                break;
            case NGRIDI_SORT_PATH_GROUP:
                status = sort_axis_group(sim, axis, len, stride, phase);
                break;
            default: status = sort_axis_global(sim, axis, len, stride, phase);
            }
        }
        if (status != NGRID_OK) return status;
        stride *= len;
    }
    return NGRID_OK;
}

/* SORT_PASSES odd-even passes per axis, each axis skipped on the device when
 * nothing can be out of order (see cl/ngrid_sort.cl). */
static int incremental_sort(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    const ngridi_kernels *k = sim->kernels;
    NGRIDI_CL(ctx, clSetKernelArg(k->sort_flags_begin, 0, sizeof(cl_mem), &sim->sort_flags));
    int status = ngridi_enqueue(sim, k->sort_flags_begin, 1, 0, NGRID_PHASE_ORGANIZE);
    cl_uint stride = 1, passes = (cl_uint)sim->iparam[NGRID_PARAM_SORT_PASSES - 100];
    for (uint32_t axis = 0; axis < sim->dims && status == NGRID_OK; axis++) {
        cl_uint a = axis, len = sim->lattice[axis], lines = sim->cells / len;
        if (len >= 2) {
            cl_kernel o = k->oddeven_lines;
            cl_int err = clSetKernelArg(o, 0, sizeof(cl_mem), &sim->pos[sim->cur]);
            err |= clSetKernelArg(o, 1, sizeof(cl_mem), &sim->vel[sim->cur]);
            err |= clSetKernelArg(o, 2, sizeof a, &a);
            err |= clSetKernelArg(o, 3, sizeof len, &len);
            err |= clSetKernelArg(o, 4, sizeof stride, &stride);
            err |= clSetKernelArg(o, 5, sizeof lines, &lines);
            err |= clSetKernelArg(o, 6, sizeof passes, &passes);
            err |= clSetKernelArg(o, 7, sizeof(cl_mem), &sim->sort_flags);
            NGRIDI_CL(ctx, err);
            status = ngridi_enqueue(sim, o, lines, 0, NGRID_PHASE_ORGANIZE);
        }
        stride *= len;
    }
    return status;
}

int ngridi_ng_organize(ngrid_sim *sim) {
    /* The uniform grid leaves the records in cell order: start over. */
    if (!sim->lattice_valid) {
        int status = ngridi_ng_sort_until_sorted(sim);
        if (status != NGRID_OK) return status;
    }
    if (sim->iparam[NGRID_PARAM_SORT - 100] == NGRID_SORT_INCREMENTAL) return incremental_sort(sim);
    return full_sort(sim, NGRID_PHASE_ORGANIZE);
}

int ngridi_ng_sort_until_sorted(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    for (int round = 0; round < NGRIDI_MAX_SORT_ROUNDS; round++) {
        cl_uint changed = 0;
        NGRIDI_CL(ctx, clEnqueueWriteBuffer(ctx->queue, sim->sort_changed, CL_FALSE, 0,
                                            sizeof changed, &changed, 0, NULL, NULL));
        int status = full_sort(sim, 0);
        if (status != NGRID_OK) return status;
        NGRIDI_CL(ctx, clEnqueueReadBuffer(ctx->queue, sim->sort_changed, CL_TRUE, 0,
                                           sizeof changed, &changed, 0, NULL, NULL));
        sim->sort_rounds = round + 1;
        if (!changed) break;
    }
    /* Sorted and at rest since: the incremental passes have nothing to do. */
    cl_uint clean[3] = {0, 0, 0};
    NGRIDI_CL(ctx, clEnqueueWriteBuffer(ctx->queue, sim->sort_flags, CL_TRUE, 0, sizeof clean,
                                        clean, 0, NULL, NULL));
    sim->lattice_valid = 1;
    return NGRID_OK;
}

/* The row gather also needs padding for the window along its rows (x):
 * radii up to its cap. */
static int use_row_gather(const ngrid_sim *sim) {
    return ngridi_uses_lane_kernels(sim) && sim->window[0] <= NGRIDI_ROW_MAX_RADIUS;
}

int ngridi_ng_gather(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    const ngridi_kernels *k = sim->kernels;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint cells = sim->cells, lx = sim->lattice[0], ly = sim->lattice[1], lz = sim->lattice[2];
    cl_uint stride = sim->soa_stride;
    cl_int4 window = {{sim->window[0], sim->window[1], sim->window[2], 0}};
    int rows = use_row_gather(sim);
    cl_int err = clSetKernelArg(k->pack, 0, sizeof(cl_mem), &sim->pos[sim->cur]);
    err |= clSetKernelArg(k->pack, 1, sizeof(cl_mem), &sim->vel[sim->cur]);
    err |= clSetKernelArg(k->pack, 2, sizeof(cl_mem), &sim->soa);
    err |= clSetKernelArg(k->pack, 3, sizeof stride, &stride);
    err |= clSetKernelArg(k->pack, 4, sizeof cells, &cells);
    cl_kernel g = rows ? k->gather_rows : k->gather;
    cl_uint arg = 0;
    if (!rows) {
        err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &sim->pos[sim->cur]);
        err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &sim->vel[sim->cur]);
    }
    err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &sim->soa);
    err |= clSetKernelArg(g, arg++, sizeof stride, &stride);
    err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &sim->force);
    err |= clSetKernelArg(g, arg++, sizeof(cl_mem), &sim->counts);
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
    return status == NGRID_OK ? ngridi_completion_enqueue(sim) : status;
}
