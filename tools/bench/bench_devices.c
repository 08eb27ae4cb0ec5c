/* ngrid-bench devices: the OpenCL devices as the library counts them, with
 * the type, compute units and global memory, which the public API does not
 * expose and are read from OpenCL directly. */
#include "bench.h"

#include <stdio.h>
#include <string.h>

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#ifdef __APPLE__
#include <OpenCL/opencl.h>
#else
#include <CL/cl.h>
#endif

#define MAX_CL_DEVICES 64

static const char devices_columns[] = "index,platform,device,type,compute_units,global_memory_mib";

struct cl_device_info {
    char name[256];
    cl_device_type type;
    cl_uint compute_units;
    cl_ulong global_memory;
};

/* Every device of every platform, in the order the library counts them. */
static int list_cl_devices(struct cl_device_info *out, int cap) {
    cl_platform_id platforms[16];
    cl_uint platform_count = 0, p;
    int n = 0;
    if (clGetPlatformIDs(16, platforms, &platform_count) != CL_SUCCESS) return 0;
    if (platform_count > 16) platform_count = 16;
    for (p = 0; p < platform_count; p++) {
        cl_device_id ids[MAX_CL_DEVICES];
        cl_uint count = 0, d;
        if (clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, MAX_CL_DEVICES, ids, &count) !=
            CL_SUCCESS)
            continue;
        for (d = 0; d < count && d < MAX_CL_DEVICES && n < cap; d++, n++) {
            struct cl_device_info *info = &out[n];
            memset(info, 0, sizeof(*info));
            clGetDeviceInfo(ids[d], CL_DEVICE_NAME, sizeof(info->name) - 1, info->name, NULL);
            clGetDeviceInfo(ids[d], CL_DEVICE_TYPE, sizeof(info->type), &info->type, NULL);
            clGetDeviceInfo(ids[d], CL_DEVICE_MAX_COMPUTE_UNITS, sizeof(info->compute_units),
                            &info->compute_units, NULL);
            clGetDeviceInfo(ids[d], CL_DEVICE_GLOBAL_MEM_SIZE, sizeof(info->global_memory),
                            &info->global_memory, NULL);
        }
    }
    return n;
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

/* The OpenCL details apply to library device i only if both enumerations
 * agree, checked by the device name. */
static const struct cl_device_info *details_for(const char *ngrid_name, int i,
                                                const struct cl_device_info *infos, int info_count,
                                                int ngrid_count) {
    const char *name;
    if (info_count != ngrid_count || i >= info_count) return NULL;
    name = infos[i].name;
    while (*name == ' ')
        name++;
    return name[0] && strstr(ngrid_name, name) ? &infos[i] : NULL;
}

int bench_devices_main(const bench_options *opt) {
    static struct cl_device_info infos[MAX_CL_DEVICES];
    int n = ngrid_device_count(), info_count, i, failed = 0;
    bench_csv w;

    if (bench_csv_open(&w, opt->csv_path) != 0) {
        perror("ngrid-bench: cannot write the CSV");
        return 1;
    }
    bench_csv_header(&w, devices_columns);
    if (n <= 0) fputs("ngrid-bench: there are no OpenCL devices\n", stderr);
    info_count = n > 0 ? list_cl_devices(infos, MAX_CL_DEVICES) : 0;
    for (i = 0; i < n; i++) {
        char name[512], type[64];
        const char *sep;
        const struct cl_device_info *info;
        if (ngrid_device_name(i, name, sizeof(name)) != NGRID_OK) {
            fprintf(stderr, "ngrid-bench: device %d has no name\n", i);
            failed = 1;
            continue;
        }
        info = details_for(name, i, infos, info_count, n);
        bench_csv_int(&w, i);
        /* "platform / device", split at the first separator. */
        sep = strstr(name, " / ");
        if (sep) {
            name[sep - name] = '\0';
            bench_csv_text(&w, name);
            bench_csv_text(&w, sep + 3);
        } else {
            bench_csv_text(&w, "");
            bench_csv_text(&w, name);
        }
        if (info) {
            type_text(info->type, type, sizeof(type));
            bench_csv_token(&w, type);
            bench_csv_int(&w, info->compute_units);
            bench_csv_int(&w, (int64_t)(info->global_memory / (1024u * 1024u)));
        } else {
            bench_csv_empty(&w);
            bench_csv_empty(&w);
            bench_csv_empty(&w);
        }
        bench_csv_end_row(&w);
    }
    if (bench_csv_close(&w) != 0) {
        fputs("ngrid-bench: writing the CSV failed\n", stderr);
        failed = 1;
    }
    return failed;
}
