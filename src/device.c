/* Device plumbing: buffers, launches and their events, work-group limits.
 * Below the methods and the sim: it calls nothing above it. */
#include "internal.h"

int ngridi_buffer_reserve(ngrid_context *ctx, cl_mem *buf, size_t bytes) {
    if (*buf) return NGRID_OK;
    cl_int err;
    /* Checked here too, so a test's memory limit reaches lazy allocations. */
    NGRIDI_FAIL_IF(
        ctx, bytes > ctx->max_alloc_bytes || bytes > ctx->global_mem_bytes, NGRID_ERR_OUT_OF_MEMORY,
        "a buffer of %zu bytes exceeds the device's memory (largest allocation %llu "
        "bytes, global memory %llu bytes)",
        bytes, (unsigned long long)ctx->max_alloc_bytes, (unsigned long long)ctx->global_mem_bytes);
    *buf = clCreateBuffer(ctx->cl, CL_MEM_READ_WRITE, bytes, NULL, &err);
    if (err != CL_SUCCESS) *buf = NULL;
    NGRIDI_CL(ctx, err);
    return NGRID_OK;
}

void ngridi_buffers_release(cl_mem *const *buffers, size_t count) {
    for (size_t i = 0; i < count; i++) {
        if (*buffers[i]) clReleaseMemObject(*buffers[i]);
        *buffers[i] = NULL;
    }
}

/* Keeps event as the span's last (and first, if none yet): one reference
 * for each slot it fills. */
static void keep_span(cl_event *first, cl_event *last, cl_event event) {
    if (!*first) {
        clRetainEvent(event);
        *first = event;
    }
    if (*last) clReleaseEvent(*last);
    clRetainEvent(event);
    *last = event;
}

int ngridi_enqueue(ngrid_sim *sim, cl_kernel kernel, size_t items, size_t local, int phase) {
    ngrid_context *ctx = sim->ctx;
    size_t global = local ? (items + local - 1) / local * local : items;
    int record = sim->recording && phase > 0;
    int timed = sim->check.timing && (phase == NGRID_PHASE_ORGANIZE || phase == NGRID_PHASE_GATHER);
    cl_event event = NULL;
    NGRIDI_CL(ctx,
              clEnqueueNDRangeKernel(ctx->queue, kernel, 1, NULL, &global, local ? &local : NULL, 0,
                                     NULL, record || timed ? &event : NULL));
    if (record) keep_span(&sim->first_event[phase], &sim->last_event[phase], event);
    if (timed) keep_span(&sim->check.timed_first, &sim->check.timed_last, event);
    if (event) clReleaseEvent(event);
    return NGRID_OK;
}

void ngridi_step_events_release(ngrid_sim *sim) {
    for (int p = 0; p <= NGRIDI_PHASES; p++) {
        if (sim->first_event[p]) clReleaseEvent(sim->first_event[p]);
        if (sim->last_event[p]) clReleaseEvent(sim->last_event[p]);
        sim->first_event[p] = sim->last_event[p] = NULL;
    }
}

int ngridi_event_span_ms(ngrid_context *ctx, cl_event first, cl_event last, double *ms) {
    *ms = 0.0;
    if (!first) return NGRID_OK;
    cl_ulong start = 0, end = 0;
    NGRIDI_CL(ctx, clWaitForEvents(1, &last));
    NGRIDI_CL(ctx, clGetEventProfilingInfo(first, CL_PROFILING_COMMAND_START, sizeof start, &start,
                                           NULL));
    NGRIDI_CL(ctx, clGetEventProfilingInfo(last, CL_PROFILING_COMMAND_END, sizeof end, &end, NULL));
    *ms = end > start ? (double)(end - start) * 1e-6 : 0.0;
    return NGRID_OK;
}

size_t ngridi_work_group_limit(ngrid_context *ctx, cl_kernel kernel) {
    size_t limit = 0;
    if (clGetKernelWorkGroupInfo(kernel, ctx->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof limit,
                                 &limit, NULL) != CL_SUCCESS ||
        limit == 0)
        limit = 1;
    return limit;
}

size_t ngridi_lane_group(ngrid_context *ctx, cl_kernel kernel) {
    size_t limit = ngridi_work_group_limit(ctx, kernel);
    return limit < NGRIDI_LANE_GROUP ? limit : NGRIDI_LANE_GROUP;
}

/* The vector-lane kernels pay where the per-cell and per-record kernels stay
 * scalar (PoCL on CPUs); they have the sphere narrow phase only. */
int ngridi_uses_lane_kernels(const ngrid_sim *sim) {
    int path = sim->gather_path;
    if (path == NGRIDI_GATHER_PATH_AUTO)
        path = sim->ctx->is_cpu ? NGRIDI_GATHER_PATH_ROWS : NGRIDI_GATHER_PATH_CELLS;
    return path == NGRIDI_GATHER_PATH_ROWS &&
           sim->iparam[NGRID_PARAM_SHAPE - 100] == NGRID_SHAPE_SPHERE;
}
