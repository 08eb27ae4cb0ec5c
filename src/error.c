/* Status codes and error messages: what every layer reports failures
 * through (ctx->errmsg), below all of them. */
#include <stdarg.h>
#include <stdio.h>

#include "internal.h"

const char *ngrid_status_string(int status) {
    switch (status) {
    case NGRID_OK: return "success";
    case NGRID_ERR_INVALID_ARG: return "invalid argument";
    case NGRID_ERR_OUT_OF_MEMORY: return "out of memory";
    case NGRID_ERR_NO_DEVICE: return "no matching OpenCL device";
    case NGRID_ERR_BUILD: return "kernel build failed";
    case NGRID_ERR_OPENCL: return "OpenCL call failed";
    case NGRID_ERR_UNSUPPORTED: return "unsupported by this device or build";
    case NGRID_ERR_STATE: return "call not valid in the current state";
    default: return "unknown status code";
    }
}

int ngridi_fail(ngrid_context *ctx, int status, const char *fmt, ...) {
    if (ctx) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(ctx->errmsg, sizeof ctx->errmsg, fmt, args);
        va_end(args);
    }
    return status;
}

const char *ngridi_cl_error_name(cl_int err) {
    switch (err) {
#define NAME(code)                                                                                 \
    case code: return #code
        NAME(CL_DEVICE_NOT_FOUND);
        NAME(CL_DEVICE_NOT_AVAILABLE);
        NAME(CL_COMPILER_NOT_AVAILABLE);
        NAME(CL_MEM_OBJECT_ALLOCATION_FAILURE);
        NAME(CL_OUT_OF_RESOURCES);
        NAME(CL_OUT_OF_HOST_MEMORY);
        NAME(CL_PROFILING_INFO_NOT_AVAILABLE);
        NAME(CL_BUILD_PROGRAM_FAILURE);
        NAME(CL_INVALID_VALUE);
        NAME(CL_INVALID_DEVICE);
        NAME(CL_INVALID_CONTEXT);
        NAME(CL_INVALID_COMMAND_QUEUE);
        NAME(CL_INVALID_MEM_OBJECT);
        NAME(CL_INVALID_BUILD_OPTIONS);
        NAME(CL_INVALID_PROGRAM);
        NAME(CL_INVALID_PROGRAM_EXECUTABLE);
        NAME(CL_INVALID_KERNEL_NAME);
        NAME(CL_INVALID_KERNEL);
        NAME(CL_INVALID_ARG_INDEX);
        NAME(CL_INVALID_ARG_VALUE);
        NAME(CL_INVALID_ARG_SIZE);
        NAME(CL_INVALID_KERNEL_ARGS);
        NAME(CL_INVALID_WORK_DIMENSION);
        NAME(CL_INVALID_WORK_GROUP_SIZE);
        NAME(CL_INVALID_WORK_ITEM_SIZE);
        NAME(CL_INVALID_GLOBAL_OFFSET);
        NAME(CL_INVALID_EVENT);
        NAME(CL_INVALID_OPERATION);
        NAME(CL_INVALID_BUFFER_SIZE);
        NAME(CL_INVALID_GLOBAL_WORK_SIZE);
        NAME(CL_INVALID_PLATFORM);
#undef NAME
    default: return "unknown OpenCL error";
    }
}

int ngridi_fail_cl(ngrid_context *ctx, cl_int err, const char *call) {
    int status = NGRID_ERR_OPENCL;
    if (err == CL_MEM_OBJECT_ALLOCATION_FAILURE || err == CL_OUT_OF_HOST_MEMORY ||
        err == CL_OUT_OF_RESOURCES || err == CL_INVALID_BUFFER_SIZE)
        status = NGRID_ERR_OUT_OF_MEMORY;
    return ngridi_fail(ctx, status, "%s failed: %s (%d)", call, ngridi_cl_error_name(err), err);
}
