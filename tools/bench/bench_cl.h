/* ngrid-bench: the OpenCL device behind one of the library's device indices.
 *
 * The bench lists and chooses devices through the public API only
 * (ngrid_device_count, ngrid_device_name, ngrid_context_create with its
 * device spec). OpenCL is reached here, and only for what the API does not
 * give: the devices listing's type, compute units and global memory, and
 * the device roofline runs its own kernels on. A device is found only where
 * OpenCL counts the devices as the library does and the names agree. */
#ifndef NGRID_BENCH_CL_H
#define NGRID_BENCH_CL_H

#include <stddef.h>
#include <stdint.h>

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#ifdef __APPLE__
#include <OpenCL/opencl.h>
#else
#include <CL/cl.h>
#endif

/* The OpenCL device of library device `index`, or NULL. */
cl_device_id bench_cl_device(int index);

/* What the devices listing shows of library device `index` besides its
 * name: type ("gpu", "cpu", "cpu+accelerator", ...), compute units and
 * global memory in bytes. Returns 0, or -1 where the device is not found. */
int bench_cl_device_details(int index, char *type, size_t cap, unsigned *compute_units,
                            uint64_t *global_memory);

#endif /* NGRID_BENCH_CL_H */
