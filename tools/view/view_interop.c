/* ngrid-view: probing cl_khr_gl_sharing with plain OpenCL queries. */
#include "view_interop.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef __APPLE__
#include <OpenCL/cl.h>
#else
#include <CL/cl.h>
#endif

#define MAX_PLATFORMS 16
#define MAX_DEVICES 64

static int device_has_extension(cl_device_id device, const char *name) {
    size_t size = 0;
    if (clGetDeviceInfo(device, CL_DEVICE_EXTENSIONS, 0, NULL, &size) != CL_SUCCESS || size == 0)
        return 0;
    char *text = malloc(size + 1);
    if (!text) return 0;
    int found = 0;
    if (clGetDeviceInfo(device, CL_DEVICE_EXTENSIONS, size, text, NULL) == CL_SUCCESS) {
        text[size] = '\0';
        size_t len = strlen(name);
        for (char *p = strstr(text, name); p && !found; p = strstr(p + 1, name))
            found = (p == text || p[-1] == ' ') && (p[len] == ' ' || p[len] == '\0');
    }
    free(text);
    return found;
}

int view_interop_has_gl_sharing(const char *device_name) {
    cl_platform_id platforms[MAX_PLATFORMS];
    cl_uint platform_count = 0;
    if (!device_name || clGetPlatformIDs(MAX_PLATFORMS, platforms, &platform_count) != CL_SUCCESS)
        return 0;
    if (platform_count > MAX_PLATFORMS) platform_count = MAX_PLATFORMS;
    for (cl_uint p = 0; p < platform_count; p++) {
        cl_device_id devices[MAX_DEVICES];
        cl_uint device_count = 0;
        char platform_name[256] = "";
        if (clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES, devices, &device_count) !=
            CL_SUCCESS)
            continue;
        if (device_count > MAX_DEVICES) device_count = MAX_DEVICES;
        clGetPlatformInfo(platforms[p], CL_PLATFORM_NAME, sizeof platform_name, platform_name,
                          NULL);
        platform_name[sizeof platform_name - 1] = '\0';
        for (cl_uint d = 0; d < device_count; d++) {
            char name[256] = "", full[520];
            clGetDeviceInfo(devices[d], CL_DEVICE_NAME, sizeof name, name, NULL);
            name[sizeof name - 1] = '\0';
            snprintf(full, sizeof full, "%s / %s", platform_name, name);
            if (strcmp(full, device_name) == 0)
                return device_has_extension(devices[d], "cl_khr_gl_sharing");
        }
    }
    return 0;
}

void view_interop_report(const char *device_name) {
    if (view_interop_has_gl_sharing(device_name))
        fprintf(stderr,
                "ngrid-view: device %s; data path: read_state into a mapped buffer "
                "(the device has cl_khr_gl_sharing, but the ngrid API has no shared-buffer "
                "call yet)\n",
                device_name);
    else
        fprintf(stderr,
                "ngrid-view: device %s; data path: read_state into a mapped buffer "
                "(no cl_khr_gl_sharing)\n",
                device_name);
}
