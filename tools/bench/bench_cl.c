/* ngrid-bench: the OpenCL device behind a library device index (bench_cl.h). */
#include "bench_cl.h"

#include <ngrid/ngrid.h>

#include <stdio.h>
#include <string.h>

#define MAX_PLATFORMS 16
#define MAX_DEVICES 64

cl_device_id bench_cl_device(int index) {
    cl_platform_id platforms[MAX_PLATFORMS];
    cl_device_id found = NULL;
    cl_uint platform_count = 0, p;
    char ngrid_name[512], name[256] = "";
    const char *trimmed;
    int total = 0;

    if (ngrid_device_name(index, ngrid_name, sizeof ngrid_name) != NGRID_OK) return NULL;
    if (clGetPlatformIDs(MAX_PLATFORMS, platforms, &platform_count) != CL_SUCCESS) return NULL;
    if (platform_count > MAX_PLATFORMS) platform_count = MAX_PLATFORMS;
    /* Every device of every platform in order, as the library counts them. */
    for (p = 0; p < platform_count; p++) {
        cl_device_id ids[MAX_DEVICES];
        cl_uint count = 0;
        if (clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES, ids, &count) !=
            CL_SUCCESS)
            continue;
        if (count > MAX_DEVICES) count = MAX_DEVICES;
        if (index >= total && index < total + (int)count) found = ids[index - total];
        total += (int)count;
    }
    if (!found || total != ngrid_device_count()) return NULL;
    clGetDeviceInfo(found, CL_DEVICE_NAME, sizeof name - 1, name, NULL);
    for (trimmed = name; *trimmed == ' '; trimmed++)
        ;
    return trimmed[0] && strstr(ngrid_name, trimmed) ? found : NULL;
}

static void type_text(cl_device_type type, char *buf, size_t cap) {
    static const struct {
        cl_device_type bit;
        const char *name;
    } types[] = {{CL_DEVICE_TYPE_GPU, "gpu"},
                 {CL_DEVICE_TYPE_CPU, "cpu"},
                 {CL_DEVICE_TYPE_ACCELERATOR, "accelerator"},
                 {CL_DEVICE_TYPE_CUSTOM, "custom"}};
    size_t i;
    buf[0] = '\0';
    for (i = 0; i < sizeof(types) / sizeof(types[0]); i++) {
        if (!(type & types[i].bit)) continue;
        if (buf[0]) strncat(buf, "+", cap - strlen(buf) - 1);
        strncat(buf, types[i].name, cap - strlen(buf) - 1);
    }
    if (!buf[0]) snprintf(buf, cap, "other");
}

int bench_cl_device_details(int index, char *type, size_t cap, unsigned *compute_units,
                            uint64_t *global_memory) {
    cl_device_id device = bench_cl_device(index);
    cl_device_type bits = 0;
    cl_uint units = 0;
    cl_ulong memory = 0;
    if (!device) return -1;
    clGetDeviceInfo(device, CL_DEVICE_TYPE, sizeof bits, &bits, NULL);
    clGetDeviceInfo(device, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof units, &units, NULL);
    clGetDeviceInfo(device, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof memory, &memory, NULL);
    type_text(bits, type, cap);
    *compute_units = units;
    *global_memory = memory;
    return 0;
}
