/* ngrid-bench roofline: a streaming kernel's GB/s and an arithmetic kernel's
 * GFLOP/s on the library's --device, which the public API does not expose as
 * OpenCL: it is found again by its index (bench_cl.c) and opened here
 * directly, the bench's only OpenCL work of its own. */
#include "bench.h"

#include "bench_cl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* fma8's flops per work-item: FMA_ITERS x FMA_ACCS accumulators x 8 lanes x 2. */
#define FMA_ITERS 2048
#define FMA_ACCS 8
#define STR(x) #x
#define XSTR(x) STR(x)
#define FMA_BUILD_OPTIONS "-cl-mad-enable -DITERS=" XSTR(FMA_ITERS)

static const char roofline_columns[] = "device,kernel,work,ms_median,gb_per_s,gflop_per_s";

static const char roofline_source[] =
    "__kernel void triad(__global float4 *a, __global const float4 *b,\n"
    "                    __global const float4 *c, float s) {\n"
    "    size_t i = get_global_id(0);\n"
    "    a[i] = b[i] + s * c[i];\n"
    "}\n"
    "#pragma OPENCL FP_CONTRACT ON\n"
    "__kernel void fma8(__global float *out, float x, float y) {\n"
    "    float8 a0 = (float8)((float)get_global_id(0) * 1e-7f), a1 = a0 + 1.0f;\n"
    "    float8 a2 = a0 + 2.0f, a3 = a0 + 3.0f, a4 = a0 + 4.0f, a5 = a0 + 5.0f;\n"
    "    float8 a6 = a0 + 6.0f, a7 = a0 + 7.0f;\n"
    "    for (int i = 0; i < ITERS; i++) { /* a*b+c: FMA; mad() measured slower on PoCL */\n"
    "        a0 = a0 * x + y; a1 = a1 * x + y; a2 = a2 * x + y; a3 = a3 * x + y;\n"
    "        a4 = a4 * x + y; a5 = a5 * x + y; a6 = a6 * x + y; a7 = a7 * x + y;\n"
    "    }\n"
    "    float8 t = ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7));\n"
    "    out[get_global_id(0)] = dot(t.lo + t.hi, (float4)(1.0f));\n"
    "}\n";

/* The index of the device the library chose (its name is chosen_name): the
 * index spec itself, else the first device of that name, which is the one the
 * library's name and first-GPU rules pick among same-named devices. */
static int resolve_device(const char *spec, const char *chosen_name) {
    int n = ngrid_device_count(), i;
    char name[512], *end;
    long v;
    if (!spec || !*spec) spec = getenv("NGRID_DEVICE");
    v = spec && *spec ? strtol(spec, &end, 10) : -1;
    if (v >= 0 && v < n && *end == '\0' &&
        ngrid_device_name((int)v, name, sizeof name) == NGRID_OK && strcmp(name, chosen_name) == 0)
        return (int)v;
    for (i = 0; i < n; i++)
        if (ngrid_device_name(i, name, sizeof name) == NGRID_OK && strcmp(name, chosen_name) == 0)
            return i;
    return -1;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* One row: --warmup launches, then the median device (profiling event) ms of
 * --steps launches of k, written with its rate; or a note why it failed. */
static void run_row(bench_session *s, cl_command_queue q, cl_kernel k, const char *label,
                    size_t global, double work, int is_bytes) {
    int i, steps = s->opt->steps, warmup = s->opt->warmup;
    double *ms = malloc(sizeof(double) * (size_t)steps), median, rate;
    cl_int err = ms ? CL_SUCCESS : CL_OUT_OF_HOST_MEMORY;
    char done[64];
    bench_progress_row(&s->progress, label, 1.0);
    for (i = 0; err == CL_SUCCESS && i < warmup + steps; i++) {
        cl_event ev;
        cl_ulong t0 = 0, t1 = 0;
        err = clEnqueueNDRangeKernel(q, k, 1, NULL, &global, NULL, 0, NULL, &ev);
        if (err != CL_SUCCESS) break;
        err = clWaitForEvents(1, &ev);
        if (!err) err = clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_START, 8, &t0, NULL);
        if (!err) err = clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_END, 8, &t1, NULL);
        clReleaseEvent(ev);
        if (i >= warmup) ms[i - warmup] = (double)(t1 - t0) * 1e-6;
        bench_progress_tick(&s->progress, i + 1, warmup + steps);
    }
    if (err == CL_SUCCESS) qsort(ms, (size_t)steps, sizeof(double), cmp_double);
    median = err ? 0 : steps % 2 ? ms[steps / 2] : 0.5 * (ms[steps / 2 - 1] + ms[steps / 2]);
    free(ms);
    if (median <= 0) {
        bench_progress_done(&s->progress, "failed", 0);
        bench_progress_note(&s->progress, "%s failed: OpenCL error %d", label, (int)err);
        s->runs_failed++;
        bench_session_missing(s, label);
        return;
    }
    rate = work / (median * 1e-3) / 1e9;
    snprintf(done, sizeof done, "%.4g %s", rate, is_bytes ? "GB/s" : "GFLOP/s");
    bench_progress_done(&s->progress, done, 1);
    bench_progress_clear(&s->progress);
    bench_csv_text(&s->csv, ngrid_context_device_name(s->ctx));
    bench_csv_token(&s->csv, label);
    bench_csv_int(&s->csv, (int64_t)work);
    bench_csv_real(&s->csv, median, BENCH_DIGITS);
    if (!is_bytes) bench_csv_empty(&s->csv);
    bench_csv_real(&s->csv, rate, BENCH_DIGITS);
    if (is_bytes) bench_csv_empty(&s->csv);
    bench_csv_end_row(&s->csv);
    s->rows_written++;
}

/* Notes a failed OpenCL call; returns whether it failed. */
static int cl_failed(bench_session *s, cl_int err, const char *what) {
    if (err != CL_SUCCESS)
        bench_progress_note(&s->progress, "%s failed: OpenCL error %d", what, err);
    return err != CL_SUCCESS;
}

int bench_roofline_main(const bench_options *opt) {
    bench_session s;
    char log[4096] = "";
    const char *src = roofline_source;
    cl_context cl = NULL;
    cl_command_queue q = NULL;
    cl_program prog = NULL;
    cl_kernel triad = NULL, fma8 = NULL;
    cl_mem buf[4] = {NULL, NULL, NULL, NULL};
    cl_device_id dev = NULL;
    cl_uint cus = 1;
    cl_int err = CL_SUCCESS;
    size_t n4 = (size_t)opt->mib * 1024u * 1024u / 16u, bytes = n4 * 16u, fma_global;
    float zero = 0.0f, one = 1.0f, s_val = 3.0f, x = 0.999f, y = 0.001f;
    int i, index;

    if (bench_session_open(&s, opt) != 0) return 1; /* the library's device errors */
    bench_progress_begin(&s.progress, opt->quiet, 2, 2.0);
    bench_csv_header(&s.csv, roofline_columns);
    index = resolve_device(opt->device, ngrid_context_device_name(s.ctx));
    if (index < 0 || !(dev = bench_cl_device(index))) err = CL_DEVICE_NOT_FOUND;
    if (cl_failed(&s, err, "finding the library's device in OpenCL")) goto done;
    err = clGetDeviceInfo(dev, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof cus, &cus, NULL);
    if (cl_failed(&s, err, "clGetDeviceInfo")) goto done;
    fma_global = (size_t)(cus ? cus : 1) * 1024u;
    cl = clCreateContext(NULL, 1, &dev, NULL, NULL, &err);
    if (!err) q = clCreateCommandQueue(cl, dev, CL_QUEUE_PROFILING_ENABLE, &err);
    if (cl_failed(&s, err, "creating an OpenCL context and queue")) goto done;
    for (i = 0; i < 4 && !err; i++)
        buf[i] = clCreateBuffer(cl, CL_MEM_READ_WRITE, i < 3 ? bytes : fma_global * 4, NULL, &err);
    for (i = 0; i < 3 && !err; i++)
        err = clEnqueueFillBuffer(q, buf[i], i ? &one : &zero, sizeof(float), 0, bytes, 0, NULL,
                                  NULL);
    if (!err) err = clFinish(q);
    if (cl_failed(&s, err, "allocating the buffers (see --mib)")) goto done;
    prog = clCreateProgramWithSource(cl, 1, &src, NULL, &err);
    if (!err && (err = clBuildProgram(prog, 1, &dev, FMA_BUILD_OPTIONS, NULL, NULL)) != 0)
        clGetProgramBuildInfo(prog, dev, CL_PROGRAM_BUILD_LOG, sizeof log - 1, log, NULL);
    if (log[0]) bench_progress_note(&s.progress, "build log: %s", log);
    if (!err) triad = clCreateKernel(prog, "triad", &err);
    if (!err) fma8 = clCreateKernel(prog, "fma8", &err);
    for (i = 0; i < 3 && !err; i++)
        err = clSetKernelArg(triad, (cl_uint)i, sizeof(cl_mem), &buf[i]);
    if (!err) err = clSetKernelArg(triad, 3, sizeof(float), &s_val);
    if (!err) err = clSetKernelArg(fma8, 0, sizeof(cl_mem), &buf[3]);
    if (!err) err = clSetKernelArg(fma8, 1, sizeof(float), &x);
    if (!err) err = clSetKernelArg(fma8, 2, sizeof(float), &y);
    if (cl_failed(&s, err, "building the kernels")) goto done;
    run_row(&s, q, triad, "stream_triad_float4", n4, 3.0 * (double)bytes, 1);
    run_row(&s, q, fma8, "fma_float8", fma_global,
            2.0 * FMA_ITERS * FMA_ACCS * 8.0 * (double)fma_global, 0);
done:
    if (err != CL_SUCCESS) s.runs_failed++;
    if (fma8) clReleaseKernel(fma8);
    if (triad) clReleaseKernel(triad);
    if (prog) clReleaseProgram(prog);
    for (i = 0; i < 4; i++)
        if (buf[i]) clReleaseMemObject(buf[i]);
    if (q) clReleaseCommandQueue(q);
    if (cl) clReleaseContext(cl);
    return bench_session_close(&s);
}

/* Its section of --help. */
void bench_roofline_help(void) {
    printf("roofline options (also --device, --csv, -q):\n"
           "  --mib N             MiB per triad buffer (default %d; three buffers)\n"
           "  --steps N, --warmup N   timed and untimed launches per kernel (default %d, %d)\n"
           "  Columns: device,kernel,work,ms_median,gb_per_s,gflop_per_s. stream_triad_float4:\n"
           "  a[i] = b[i] + s * c[i] over float4 buffers, work = bytes moved (3 x the buffer,\n"
           "  write-allocate traffic not counted). fma_float8: 8 independent float8 a*b+c\n"
           "  chains (FP contraction on) per work-item, compute units x 1024 work-items,\n"
           "  work = flops (2 per multiply-add). ms_median: median event time of one launch;\n"
           "  GB/s and GFLOP/s are 1e9 per second.\n"
           "\n",
           BENCH_DEFAULT_ROOFLINE_MIB, BENCH_DEFAULT_ROOFLINE_STEPS, BENCH_DEFAULT_ROOFLINE_WARMUP);
}

void bench_roofline_defaults(bench_options *opt) {
    opt->steps = BENCH_DEFAULT_ROOFLINE_STEPS;
    opt->warmup = BENCH_DEFAULT_ROOFLINE_WARMUP;
    opt->tail = 0;
}
