/* Kernel sources (embedded at build time or read from NGRID_KERNEL_DIR) and
 * the per-context cache of program variants, keyed by build options. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

struct ngridi_embedded_source {
    const char *name;
    const char *text;
    size_t length;
};
extern const struct ngridi_embedded_source ngridi_embedded_sources[];
extern const size_t ngridi_embedded_source_count;

/* Reads a whole file; NULL on failure. */
static char *read_file(const char *path, size_t *length) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *text = NULL;
    if (fseek(f, 0, SEEK_END) == 0) {
        long size = ftell(f);
        if (size >= 0 && fseek(f, 0, SEEK_SET) == 0) {
            text = malloc((size_t)size + 1);
            if (text && fread(text, 1, (size_t)size, f) != (size_t)size) {
                free(text);
                text = NULL;
            }
            if (text) {
                text[size] = '\0';
                *length = (size_t)size;
            }
        }
    }
    fclose(f);
    return text;
}

/* The concatenated kernel sources, physics.cl first (the embedded order). */
static int load_sources(ngrid_context *ctx, char **out) {
    const char *dir = getenv("NGRID_KERNEL_DIR");
    size_t total = 0;
    char *texts[16] = {0};
    size_t lengths[16] = {0};
    size_t count = ngridi_embedded_source_count;
    int status = NGRID_OK;
    for (size_t i = 0; i < count && status == NGRID_OK; i++) {
        if (dir && *dir) {
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", dir, ngridi_embedded_sources[i].name);
            texts[i] = read_file(path, &lengths[i]);
            if (!texts[i])
                status = ngridi_fail(ctx, NGRID_ERR_BUILD,
                                     "NGRID_KERNEL_DIR: cannot read kernel source %s", path);
        } else {
            lengths[i] = ngridi_embedded_sources[i].length;
        }
        total += lengths[i] + 1;
    }
    char *all = status == NGRID_OK ? malloc(total + 1) : NULL;
    if (status == NGRID_OK && !all)
        status = ngridi_fail(ctx, NGRID_ERR_OUT_OF_MEMORY, "out of host memory");
    if (all) {
        size_t used = 0;
        for (size_t i = 0; i < count; i++) {
            memcpy(all + used, texts[i] ? texts[i] : ngridi_embedded_sources[i].text, lengths[i]);
            used += lengths[i];
            all[used++] = '\n';
        }
        all[used] = '\0';
    }
    for (size_t i = 0; i < count; i++)
        free(texts[i]);
    *out = all;
    return status;
}

static void release_kernels(ngridi_kernels *k) {
    /* ngridi_kernels holds cl_kernel members up to lane_width. */
    cl_kernel *all = (cl_kernel *)k;
    for (size_t i = 0; i < NGRIDI_KERNEL_COUNT; i++)
        if (all[i]) clReleaseKernel(all[i]);
}

static int create_kernel(ngrid_context *ctx, cl_program program, const char *name, cl_kernel *out) {
    cl_int err;
    *out = clCreateKernel(program, name, &err);
    if (err != CL_SUCCESS) {
        char call[128];
        snprintf(call, sizeof call, "clCreateKernel(%s)", name);
        return ngridi_fail_cl(ctx, err, call);
    }
    return NGRID_OK;
}

static int create_kernels(ngrid_context *ctx, cl_program program, ngridi_kernels *k) {
    struct {
        const char *name;
        cl_kernel *slot;
    } table[] = {{"ngrid_place", &k->place},
                 {"ngrid_extract", &k->extract},
                 {"ngrid_sort_lines", &k->sort_lines},
                 {"ngrid_sort_step", &k->sort_step},
                 {"ngrid_sort_lines_serial", &k->sort_lines_serial},
                 {"ngrid_oddeven_lines", &k->oddeven_lines},
                 {"ngrid_sort_flags_begin", &k->sort_flags_begin},
                 {"ngrid_hash", &k->hash},
                 {"ngrid_radix_count", &k->radix_count},
                 {"ngrid_scan", &k->scan},
                 {"ngrid_radix_scatter", &k->radix_scatter},
                 {"ngrid_reorder", &k->reorder},
                 {"ngrid_cell_ranges", &k->cell_ranges},
                 {"ngrid_hash_collide", &k->hash_collide},
                 {"ngrid_hash_collide_lanes", &k->hash_collide_lanes},
                 {"ngrid_brute_collide", &k->brute_collide},
                 {"ngrid_metric_values", &k->metric_values},
                 {"ngrid_scatter_by_id", &k->scatter_by_id},
                 {"ngrid_force_error_values", &k->force_error_values},
                 {"ngrid_reduce", &k->reduce},
                 {"ngrid_counts_values", &k->counts_values},
                 {"ngrid_gather", &k->gather},
                 {"ngrid_pack", &k->pack},
                 {"ngrid_gather_rows", &k->gather_rows},
                 {"ngrid_integrate", &k->integrate},
                 {"ngrid_hash_check", &k->hash_check},
                 {"ngrid_cell_of", &k->cell_of},
                 {"ngrid_complete", &k->complete},
                 {"ngrid_position_list_window", &k->position_list_window},
                 {"ngrid_position_list_complete", &k->position_list_complete},
                 {"ngrid_position_max_speed", &k->position_max_speed},
                 {"ngrid_position_list_cells", &k->position_list_cells},
                 {"ngrid_position_list_all", &k->position_list_all},
                 {"ngrid_position_predict", &k->position_predict},
                 {"ngrid_position_iterate", &k->position_iterate},
                 {"ngrid_position_finalize", &k->position_finalize}};
    /* Every kernel member of ngridi_kernels, and only those, is in the table. */
    typedef char table_covers_every_kernel[sizeof table / sizeof table[0] == NGRIDI_KERNEL_COUNT &&
                                                   offsetof(ngridi_kernels, lane_width) ==
                                                       NGRIDI_KERNEL_COUNT * sizeof(cl_kernel)
                                               ? 1
                                               : -1];
    (void)sizeof(table_covers_every_kernel);
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        int status = create_kernel(ctx, program, table[i].name, table[i].slot);
        if (status != NGRID_OK) return status;
    }
    return NGRID_OK;
}

static int build_program(ngrid_context *ctx, const char *options, ngridi_program *slot) {
    char *source = NULL;
    int status = load_sources(ctx, &source);
    if (status != NGRID_OK) return status;
    cl_int err;
    const char *text = source;
    cl_program program = clCreateProgramWithSource(ctx->cl, 1, &text, NULL, &err);
    free(source);
    NGRIDI_CL(ctx, err);
    err = clBuildProgram(program, 1, &ctx->device, options, NULL, NULL);
    if (err != CL_SUCCESS) {
        size_t used = (size_t)snprintf(ctx->errmsg, sizeof ctx->errmsg,
                                       "kernel build failed (%s) with options \"%s\":\n",
                                       ngridi_cl_error_name(err), options);
        if (used < sizeof ctx->errmsg)
            clGetProgramBuildInfo(program, ctx->device, CL_PROGRAM_BUILD_LOG,
                                  sizeof ctx->errmsg - used, ctx->errmsg + used, NULL);
        ctx->errmsg[sizeof ctx->errmsg - 1] = '\0';
        clReleaseProgram(program);
        return err == CL_BUILD_PROGRAM_FAILURE || err == CL_INVALID_BUILD_OPTIONS
                   ? NGRID_ERR_BUILD
                   : ngridi_fail_cl(ctx, err, "clBuildProgram");
    }
    ngridi_kernels kernels;
    memset(&kernels, 0, sizeof kernels);
    status = create_kernels(ctx, program, &kernels);
    if (status != NGRID_OK) {
        release_kernels(&kernels);
        clReleaseProgram(program);
        return status;
    }
    snprintf(slot->options, sizeof slot->options, "%s", options);
    slot->program = program;
    slot->kernels = kernels;
    return NGRID_OK;
}

int ngridi_program_get(ngrid_context *ctx, const char *options, uint32_t lane_width,
                       const ngridi_kernels **out) {
    for (int i = 0; i < ctx->program_count; i++) {
        if (strcmp(ctx->programs[i].options, options) == 0 &&
            ctx->programs[i].kernels.lane_width == lane_width) {
            *out = &ctx->programs[i].kernels;
            return NGRID_OK;
        }
    }
    NGRIDI_FAIL_IF(ctx, strlen(options) >= NGRIDI_OPTIONS_CAP, NGRID_ERR_INVALID_ARG,
                   "build options too long");
    /* No eviction: sims hold pointers to their variant's kernels. */
    if (ctx->program_count == NGRIDI_PROGRAM_CACHE_CAP)
        return ngridi_fail(ctx, NGRID_ERR_STATE, "program cache full (%d variants)",
                           NGRIDI_PROGRAM_CACHE_CAP);
    ngridi_program *slot = &ctx->programs[ctx->program_count];
    int status = build_program(ctx, options, slot);
    if (status != NGRID_OK) return status;
    slot->kernels.lane_width = lane_width;
    ctx->program_count++;
    *out = &slot->kernels;
    return NGRID_OK;
}

void ngridi_program_cache_release(ngrid_context *ctx) {
    for (int i = 0; i < ctx->program_count; i++) {
        release_kernels(&ctx->programs[i].kernels);
        clReleaseProgram(ctx->programs[i].program);
    }
    ctx->program_count = 0;
}
