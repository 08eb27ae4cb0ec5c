/* ngrid-view: which data path feeds the particle vertex buffer.
 *
 * Where the device offers cl_khr_gl_sharing, the state could go straight
 * into a GL buffer shared with OpenCL (clCreateFromGLBuffer), with no copy
 * through the host. The public ngrid API has no call for that yet (it would
 * need the context created with the GL context's properties and a function
 * such as ngrid_sim_read_state_gl(sim, cl_mem)), so today every device uses
 * the fallback: ngrid_sim_read_state once per frame straight into the mapped
 * vertex buffer (glMapBufferRange). This module finds out whether the shared
 * path would be possible and says so. */
#ifndef NGRID_VIEW_INTEROP_H
#define NGRID_VIEW_INTEROP_H

/* 1 if the OpenCL device named device_name ("platform / device", as
 * ngrid_context_device_name gives it) lists cl_khr_gl_sharing, else 0. */
int view_interop_has_gl_sharing(const char *device_name);

/* One line on stderr: the device and the data path in use, and why. */
void view_interop_report(const char *device_name);

#endif
