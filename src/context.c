/* Devices and contexts. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define MAX_PLATFORMS 16
#define MAX_DEVICES_PER_PLATFORM 64

int ngrid_version_number(void) { return NGRID_VERSION_NUMBER; }

const char *ngrid_version_string(void) { return NGRID_VERSION_STRING; }

/* Every device of every platform, in the order ngrid_device_name counts. */
typedef struct device_list {
    cl_platform_id platform[MAX_PLATFORMS * MAX_DEVICES_PER_PLATFORM];
    cl_device_id device[MAX_PLATFORMS * MAX_DEVICES_PER_PLATFORM];
    int count;
} device_list;

static void list_devices(device_list *list) {
    cl_platform_id platforms[MAX_PLATFORMS];
    cl_uint platform_count = 0;
    list->count = 0;
    if (clGetPlatformIDs(MAX_PLATFORMS, platforms, &platform_count) != CL_SUCCESS) return;
    if (platform_count > MAX_PLATFORMS) platform_count = MAX_PLATFORMS;
    for (cl_uint p = 0; p < platform_count; p++) {
        cl_device_id devices[MAX_DEVICES_PER_PLATFORM];
        cl_uint device_count = 0;
        if (clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES_PER_PLATFORM, devices,
                           &device_count) != CL_SUCCESS)
            continue;
        if (device_count > MAX_DEVICES_PER_PLATFORM) device_count = MAX_DEVICES_PER_PLATFORM;
        for (cl_uint d = 0; d < device_count; d++) {
            list->platform[list->count] = platforms[p];
            list->device[list->count] = devices[d];
            list->count++;
        }
    }
}

static void describe_device(cl_platform_id platform, cl_device_id device, char *buf, size_t cap) {
    char platform_name[256] = "?", device_name[256] = "?";
    clGetPlatformInfo(platform, CL_PLATFORM_NAME, sizeof platform_name, platform_name, NULL);
    clGetDeviceInfo(device, CL_DEVICE_NAME, sizeof device_name, device_name, NULL);
    platform_name[sizeof platform_name - 1] = '\0';
    device_name[sizeof device_name - 1] = '\0';
    snprintf(buf, cap, "%s / %s", platform_name, device_name);
}

int ngrid_device_count(void) {
    device_list *list = malloc(sizeof *list);
    if (!list) return 0;
    list_devices(list);
    int count = list->count;
    free(list);
    return count;
}

int ngrid_device_name(int index, char *buf, size_t cap) {
    if (!buf || cap == 0) return NGRID_ERR_INVALID_ARG;
    buf[0] = '\0';
    device_list *list = malloc(sizeof *list);
    if (!list) return NGRID_ERR_OUT_OF_MEMORY;
    list_devices(list);
    int status = NGRID_ERR_INVALID_ARG;
    if (index >= 0 && index < list->count) {
        describe_device(list->platform[index], list->device[index], buf, cap);
        status = NGRID_OK;
    }
    free(list);
    return status;
}

static int contains_ignoring_case(const char *haystack, const char *needle) {
    size_t n = strlen(needle);
    for (; *haystack; haystack++) {
        size_t i = 0;
        while (i < n && haystack[i] &&
               tolower((unsigned char)haystack[i]) == tolower((unsigned char)needle[i]))
            i++;
        if (i == n) return 1;
    }
    return n == 0;
}

static int parse_index(const char *spec, int *index) {
    char *end = NULL;
    long value = strtol(spec, &end, 10);
    if (end == spec || *end != '\0' || value < 0 || value > 1000000) return 0;
    *index = (int)value;
    return 1;
}

/* Applies the selection rules of ngrid_context_create; -1 when nothing matches. */
static int choose_device(const device_list *list, const char *spec) {
    if (!spec || !*spec) {
        for (int i = 0; i < list->count; i++) {
            cl_device_type type = 0;
            clGetDeviceInfo(list->device[i], CL_DEVICE_TYPE, sizeof type, &type, NULL);
            if (type & CL_DEVICE_TYPE_GPU) return i;
        }
        return list->count > 0 ? 0 : -1;
    }
    int index;
    if (parse_index(spec, &index)) return index < list->count ? index : -1;
    for (int i = 0; i < list->count; i++) {
        char name[512];
        describe_device(list->platform[i], list->device[i], name, sizeof name);
        if (contains_ignoring_case(name, spec)) return i;
    }
    return -1;
}

static void list_names(const device_list *list, char *buf, size_t cap) {
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < list->count && used + 1 < cap; i++) {
        char name[512];
        describe_device(list->platform[i], list->device[i], name, sizeof name);
        int n = snprintf(buf + used, cap - used, "%s[%d] %s", i ? ", " : "", i, name);
        if (n < 0) break;
        used += (size_t)n;
    }
    if (list->count == 0) snprintf(buf, cap, "none");
}

static int open_device(ngrid_context *ctx, cl_platform_id platform, cl_device_id device) {
    cl_int err;
    ctx->device = device;
    describe_device(platform, device, ctx->device_name, sizeof ctx->device_name);
    NGRIDI_CL(ctx, clGetDeviceInfo(device, CL_DEVICE_LOCAL_MEM_SIZE, sizeof ctx->local_mem_bytes,
                                   &ctx->local_mem_bytes, NULL));
    NGRIDI_CL(ctx, clGetDeviceInfo(device, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof ctx->global_mem_bytes,
                                   &ctx->global_mem_bytes, NULL));
    ctx->device_global_mem_bytes = ctx->global_mem_bytes;
    NGRIDI_CL(ctx, clGetDeviceInfo(device, CL_DEVICE_MAX_MEM_ALLOC_SIZE,
                                   sizeof ctx->max_alloc_bytes, &ctx->max_alloc_bytes, NULL));
    cl_device_type type = 0;
    NGRIDI_CL(ctx, clGetDeviceInfo(device, CL_DEVICE_TYPE, sizeof type, &type, NULL));
    ctx->is_cpu = (type & CL_DEVICE_TYPE_CPU) != 0;
    /* PoCL gets kernel code written around its code generation (NG_POCL);
     * device_name starts with the platform's name. */
    static const char pocl[] = "Portable Computing Language";
    ctx->is_pocl = strncmp(ctx->device_name, pocl, sizeof pocl - 1) == 0;
    /* Correctly rounded sqrt and division where the device has them: the
     * vector and scalar kernels, and the CPU reference, then round alike. */
    cl_device_fp_config fp = 0;
    clGetDeviceInfo(device, CL_DEVICE_SINGLE_FP_CONFIG, sizeof fp, &fp, NULL);
    ctx->correct_div_sqrt = (fp & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) != 0;
    /* The row gather's lanes: as many as the device's float vectors hold,
     * 4, 8 or 16 (on AVX-512, 16 lanes: r=1 gather 1.64-1.88 ms against
     * 2.12-2.59 with 8 at 262,144; data/bench/NOTES.md). */
    cl_uint native = 0;
    NGRIDI_CL(ctx, clGetDeviceInfo(device, CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT, sizeof native,
                                   &native, NULL));
    ctx->row_width = native >= 16 ? 16 : native >= 8 ? 8 : 4;
    /* NGRID_LANE_WIDTH (4, 8 or 16; anything else is ignored) overrides it:
     * to compare widths, or so that a kernel cache warmed outside valgrind,
     * which hides AVX-512, also serves a run under it. */
    const char *forced = getenv("NGRID_LANE_WIDTH");
    if (forced && (!strcmp(forced, "4") || !strcmp(forced, "8") || !strcmp(forced, "16")))
        ctx->row_width = (uint32_t)atoi(forced);
    cl_context_properties props[] = {CL_CONTEXT_PLATFORM, (cl_context_properties)platform, 0};
    ctx->cl = clCreateContext(props, 1, &device, NULL, NULL, &err);
    NGRIDI_CL(ctx, err);
    ctx->queue = clCreateCommandQueue(ctx->cl, device, CL_QUEUE_PROFILING_ENABLE, &err);
    NGRIDI_CL(ctx, err);
    return NGRID_OK;
}

int ngrid_context_create(const char *device_spec, ngrid_context **out) {
    if (!out) return NGRID_ERR_INVALID_ARG;
    ngrid_context *ctx = calloc(1, sizeof *ctx);
    *out = ctx;
    if (!ctx) return NGRID_ERR_OUT_OF_MEMORY;
    device_list *list = malloc(sizeof *list);
    if (!list) return ngridi_fail(ctx, NGRID_ERR_OUT_OF_MEMORY, "out of host memory");
    list_devices(list);
    const char *spec = device_spec;
    if (!spec || !*spec) spec = getenv("NGRID_DEVICE");
    int index = choose_device(list, spec);
    int status;
    if (index < 0) {
        char names[2048];
        list_names(list, names, sizeof names);
        status =
            ngridi_fail(ctx, NGRID_ERR_NO_DEVICE, "no OpenCL device matches \"%s\"; devices: %s",
                        spec ? spec : "", names);
    } else {
        status = open_device(ctx, list->platform[index], list->device[index]);
    }
    free(list);
    return status;
}

void ngrid_context_destroy(ngrid_context *ctx) {
    if (!ctx) return;
    ngridi_program_cache_release(ctx);
    if (ctx->queue) clReleaseCommandQueue(ctx->queue);
    if (ctx->cl) clReleaseContext(ctx->cl);
    free(ctx);
}

const char *ngrid_context_device_name(const ngrid_context *ctx) {
    return ctx ? ctx->device_name : "";
}

const char *ngrid_context_errmsg(const ngrid_context *ctx) {
    return ctx ? ctx->errmsg : "no context (NULL handle)";
}

void ngridi_context_set_memory_limit(ngrid_context *ctx, uint64_t bytes) {
    if (!ctx) return;
    ctx->global_mem_bytes = bytes ? bytes : ctx->device_global_mem_bytes;
}

void ngridi_context_set_row_width(ngrid_context *ctx, uint32_t width) {
    if (ctx && (width == 4 || width == 8 || width == 16)) ctx->row_width = width;
}
