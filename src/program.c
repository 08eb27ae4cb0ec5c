/* Kernel sources (embedded at build time or read from NGRID_KERNEL_DIR) and
 * the per-context caches: programs, each built from the pieces its group
 * lists, keyed by (group, options); and variants, the ngridi_kernels a sim
 * uses, gathered from one program of every group. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* The kernel sources, cl/<name>: ngrid_shared.h is the first piece of every
 * program; each group lists the .cl pieces that follow, in order. */
enum {
    SRC_NONE, /* ends a group's list */
    SRC_SHARED,
    SRC_PHYSICS,
    SRC_LANES,
    SRC_WINDOW,
    SRC_STEP,
    SRC_SORT,
    SRC_GATHER,
    SRC_GATHER_ROWS,
    SRC_GRID,
    SRC_HASH,
    SRC_BRUTE,
    SRC_POSITION,
    SRC_METRICS,
    SRC_COUNT
};
static const char *const source_names[SRC_COUNT] = {NULL,
                                                    "ngrid_shared.h",
                                                    "physics.cl",
                                                    "lanes.cl",
                                                    "window.cl",
                                                    "step.cl",
                                                    "ngrid_sort.cl",
                                                    "ngrid_gather.cl",
                                                    "ngrid_gather_rows.cl",
                                                    "grid.cl",
                                                    "hash.cl",
                                                    "brute.cl",
                                                    "position.cl",
                                                    "metrics.cl"};

typedef struct kernel_entry {
    const char *name; /* __kernel function */
    size_t offset;    /* its member of ngridi_kernels */
} kernel_entry;
#define KERNEL(fn, member)                                                                         \
    { fn, offsetof(ngridi_kernels, member) }

static const kernel_entry step_kernels[] = {KERNEL("ngrid_place", place),
                                            KERNEL("ngrid_extract", extract),
                                            KERNEL("ngrid_integrate", integrate)};
static const kernel_entry sort_kernels[] = {
    KERNEL("ngrid_sort_lines", sort_lines), KERNEL("ngrid_sort_lines_serial", sort_lines_serial),
    KERNEL("ngrid_sort_step", sort_step), KERNEL("ngrid_oddeven_lines", oddeven_lines),
    KERNEL("ngrid_sort_flags_begin", sort_flags_begin)};
static const kernel_entry gather_kernels[] = {
    KERNEL("ngrid_pack", pack), KERNEL("ngrid_gather", gather),
    KERNEL("ngrid_gather_rows", gather_rows), KERNEL("ngrid_cell_of", cell_of),
    KERNEL("ngrid_complete", complete)};
static const kernel_entry hash_kernels[] = {KERNEL("ngrid_hash", hash),
                                            KERNEL("ngrid_radix_count", radix_count),
                                            KERNEL("ngrid_scan", scan),
                                            KERNEL("ngrid_radix_scatter", radix_scatter),
                                            KERNEL("ngrid_reorder", reorder),
                                            KERNEL("ngrid_cell_ranges", cell_ranges),
                                            KERNEL("ngrid_hash_collide", hash_collide),
                                            KERNEL("ngrid_hash_collide_lanes", hash_collide_lanes),
                                            KERNEL("ngrid_hash_check", hash_check)};
static const kernel_entry brute_kernels[] = {KERNEL("ngrid_brute_collide", brute_collide)};
static const kernel_entry position_kernels[] = {
    KERNEL("ngrid_position_list_window", position_list_window),
    KERNEL("ngrid_position_list_complete", position_list_complete),
    KERNEL("ngrid_position_max_speed", position_max_speed),
    KERNEL("ngrid_position_list_cells", position_list_cells),
    KERNEL("ngrid_position_list_all", position_list_all),
    KERNEL("ngrid_position_predict", position_predict),
    KERNEL("ngrid_position_iterate", position_iterate),
    KERNEL("ngrid_position_finalize", position_finalize)};
static const kernel_entry metrics_kernels[] = {
    KERNEL("ngrid_metric_values", metric_values), KERNEL("ngrid_scatter_by_id", scatter_by_id),
    KERNEL("ngrid_force_error_values", force_error_values), KERNEL("ngrid_reduce", reduce),
    KERNEL("ngrid_counts_values", counts_values)};
#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* A program: the pieces it is built from and the kernels taken from it.
 * The window's build options (NG_WINDOW_*) reach only the neighborhood
 * grid's programs, so that a window change rebuilds those alone: its gather
 * reads them; its sort does not, but changes with its method's window
 * (test_failure expects a new window to rebuild a broken ngrid_sort.cl). */
typedef struct program_group {
    const char *name;
    int sources[6];   /* after ngrid_shared.h, up to SRC_NONE */
    int keeps_window; /* built with the NG_WINDOW_* options */
    const kernel_entry *kernels;
    size_t kernel_count;
} program_group;

static const program_group groups[] = {
    {"step", {SRC_PHYSICS, SRC_STEP}, 0, step_kernels, COUNT(step_kernels)},
    {"sort", {SRC_PHYSICS, SRC_SORT}, 1, sort_kernels, COUNT(sort_kernels)},
    {"gather",
     {SRC_PHYSICS, SRC_LANES, SRC_WINDOW, SRC_GATHER, SRC_GATHER_ROWS},
     1,
     gather_kernels,
     COUNT(gather_kernels)},
    {"hash",
     {SRC_PHYSICS, SRC_LANES, SRC_WINDOW, SRC_GRID, SRC_HASH},
     0,
     hash_kernels,
     COUNT(hash_kernels)},
    {"brute", {SRC_PHYSICS, SRC_BRUTE}, 0, brute_kernels, COUNT(brute_kernels)},
    {"position",
     {SRC_PHYSICS, SRC_WINDOW, SRC_GRID, SRC_POSITION},
     0,
     position_kernels,
     COUNT(position_kernels)},
    {"metrics", {SRC_PHYSICS, SRC_METRICS}, 0, metrics_kernels, COUNT(metrics_kernels)}};

/* Every kernel member of ngridi_kernels, and only those, is in one group
 * (a member listed twice leaves another unset: the variant checks that). */
NGRIDI_STATIC_CHECK(groups_cover_every_kernel,
                    COUNT(step_kernels) + COUNT(sort_kernels) + COUNT(gather_kernels) +
                                COUNT(hash_kernels) + COUNT(brute_kernels) +
                                COUNT(position_kernels) + COUNT(metrics_kernels) ==
                            NGRIDI_KERNEL_COUNT &&
                        offsetof(ngridi_kernels, lane_width) ==
                            NGRIDI_KERNEL_COUNT * sizeof(cl_kernel));
NGRIDI_STATIC_CHECK(group_count, COUNT(groups) == NGRIDI_PROGRAM_GROUPS);

const char *ngridi_kernel_source_name(size_t index) {
    return index + 1 < SRC_COUNT ? source_names[index + 1] : NULL;
}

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

static const struct ngridi_embedded_source *embedded(const char *name) {
    for (size_t i = 0; i < ngridi_embedded_source_count; i++)
        if (strcmp(ngridi_embedded_sources[i].name, name) == 0) return &ngridi_embedded_sources[i];
    return NULL;
}

/* One piece's text (malloc'ed), from NGRID_KERNEL_DIR when it is set. */
static int load_piece(ngrid_context *ctx, int source, char **text, size_t *length) {
    const char *name = source_names[source];
    const char *dir = getenv("NGRID_KERNEL_DIR");
    if (dir && *dir) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        *text = read_file(path, length);
        if (!*text)
            return ngridi_fail(ctx, NGRID_ERR_BUILD,
                               "NGRID_KERNEL_DIR: cannot read kernel source %s", path);
        return NGRID_OK;
    }
    const struct ngridi_embedded_source *e = embedded(name);
    NGRIDI_FAIL_IF(ctx, !e, NGRID_ERR_BUILD, "kernel source %s was not embedded", name);
    *text = malloc(e->length + 1);
    NGRIDI_FAIL_IF(ctx, !*text, NGRID_ERR_OUT_OF_MEMORY, "out of host memory");
    memcpy(*text, e->text, e->length + 1);
    *length = e->length;
    return NGRID_OK;
}

/* The group's program text: ngrid_shared.h, then its pieces, each opened by a
 * #line naming its file so that build logs point into cl/. */
static int load_sources(ngrid_context *ctx, const program_group *g, char **out) {
    int pieces[1 + COUNT(g->sources)];
    size_t count = 0;
    pieces[count++] = SRC_SHARED;
    for (size_t i = 0; i < COUNT(g->sources) && g->sources[i] != SRC_NONE; i++)
        pieces[count++] = g->sources[i];
    char *texts[COUNT(pieces)] = {0};
    size_t lengths[COUNT(pieces)] = {0}, total = 1;
    int status = NGRID_OK;
    for (size_t i = 0; i < count && status == NGRID_OK; i++) {
        status = load_piece(ctx, pieces[i], &texts[i], &lengths[i]);
        total += lengths[i] + strlen(source_names[pieces[i]]) + 16;
    }
    char *all = status == NGRID_OK ? malloc(total) : NULL;
    if (status == NGRID_OK && !all)
        status = ngridi_fail(ctx, NGRID_ERR_OUT_OF_MEMORY, "out of host memory");
    if (all) {
        size_t used = 0;
        for (size_t i = 0; i < count; i++) {
            used += (size_t)snprintf(all + used, total - used, "#line 1 \"%s\"\n",
                                     source_names[pieces[i]]);
            memcpy(all + used, texts[i], lengths[i]);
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

/* The variant's options as the group builds with them: without the
 * -DNG_WINDOW_* definitions unless it keeps them. */
static void group_options(const program_group *g, const char *options, char *out, size_t cap) {
    static const char window[] = "-DNG_WINDOW_";
    size_t used = 0;
    out[0] = '\0';
    for (const char *at = options; *at;) {
        size_t len = strcspn(at, " ");
        if (len > 0 && (g->keeps_window || strncmp(at, window, sizeof window - 1) != 0)) {
            if (used + len + 2 > cap) break; /* not reached: out is as large as options */
            if (used) out[used++] = ' ';
            memcpy(out + used, at, len);
            used += len;
            out[used] = '\0';
        }
        at += len;
        while (*at == ' ')
            at++;
    }
}

static void release_kernels(ngridi_kernels *k) {
    /* ngridi_kernels holds cl_kernel members up to lane_width. */
    cl_kernel *all = (cl_kernel *)k;
    for (size_t i = 0; i < NGRIDI_KERNEL_COUNT; i++)
        if (all[i]) clReleaseKernel(all[i]);
}

static cl_kernel *kernel_slot(ngridi_kernels *k, size_t offset) {
    return (cl_kernel *)((char *)k + offset);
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

static int build_program(ngrid_context *ctx, int group, const char *options, ngridi_program *slot) {
    const program_group *g = &groups[group];
    char *source = NULL;
    int status = load_sources(ctx, g, &source);
    if (status != NGRID_OK) return status;
    cl_int err;
    const char *text = source;
    cl_program program = clCreateProgramWithSource(ctx->cl, 1, &text, NULL, &err);
    free(source);
    NGRIDI_CL(ctx, err);
    err = clBuildProgram(program, 1, &ctx->device, options, NULL, NULL);
    if (err != CL_SUCCESS) {
        size_t used =
            (size_t)snprintf(ctx->errmsg, sizeof ctx->errmsg,
                             "kernel build failed (%s), program %s, with options \"%s\":\n",
                             ngridi_cl_error_name(err), g->name, options);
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
    for (size_t i = 0; i < g->kernel_count && status == NGRID_OK; i++)
        status = create_kernel(ctx, program, g->kernels[i].name,
                               kernel_slot(&kernels, g->kernels[i].offset));
    if (status != NGRID_OK) {
        release_kernels(&kernels);
        clReleaseProgram(program);
        return status;
    }
    slot->group = group;
    snprintf(slot->options, sizeof slot->options, "%s", options);
    slot->program = program;
    slot->kernels = kernels;
    return NGRID_OK;
}

/* The group's program for these (its) options, built on first use. */
static int program_get(ngrid_context *ctx, int group, const char *options,
                       const ngridi_program **out) {
    for (int i = 0; i < ctx->program_count; i++) {
        if (ctx->programs[i].group == group && strcmp(ctx->programs[i].options, options) == 0) {
            *out = &ctx->programs[i];
            return NGRID_OK;
        }
    }
    /* No eviction: variants point at their programs' kernels. */
    if (ctx->program_count == NGRIDI_PROGRAM_CACHE_CAP)
        return ngridi_fail(ctx, NGRID_ERR_STATE, "program cache full (%d programs)",
                           NGRIDI_PROGRAM_CACHE_CAP);
    ngridi_program *slot = &ctx->programs[ctx->program_count];
    int status = build_program(ctx, group, options, slot);
    if (status != NGRID_OK) return status;
    ctx->program_count++;
    *out = slot;
    return NGRID_OK;
}

int ngridi_program_get(ngrid_context *ctx, const char *options, uint32_t lane_width,
                       const ngridi_kernels **out) {
    for (int i = 0; i < ctx->variant_count; i++) {
        if (strcmp(ctx->variants[i].options, options) == 0 &&
            ctx->variants[i].kernels.lane_width == lane_width) {
            *out = &ctx->variants[i].kernels;
            return NGRID_OK;
        }
    }
    NGRIDI_FAIL_IF(ctx, strlen(options) >= NGRIDI_OPTIONS_CAP, NGRID_ERR_INVALID_ARG,
                   "build options too long");
    /* No eviction: sims hold pointers to their variant's kernels. */
    if (ctx->variant_count == NGRIDI_VARIANT_CACHE_CAP)
        return ngridi_fail(ctx, NGRID_ERR_STATE, "program cache full (%d variants)",
                           NGRIDI_VARIANT_CACHE_CAP);
    ngridi_kernels kernels;
    memset(&kernels, 0, sizeof kernels);
    for (int group = 0; group < (int)COUNT(groups); group++) {
        char own[NGRIDI_OPTIONS_CAP];
        group_options(&groups[group], options, own, sizeof own);
        const ngridi_program *program = NULL;
        int status = program_get(ctx, group, own, &program);
        if (status != NGRID_OK) return status;
        for (size_t i = 0; i < groups[group].kernel_count; i++) {
            size_t offset = groups[group].kernels[i].offset;
            *kernel_slot(&kernels, offset) =
                *(const cl_kernel *)((const char *)&program->kernels + offset);
        }
    }
    cl_kernel *all = (cl_kernel *)&kernels;
    for (size_t i = 0; i < NGRIDI_KERNEL_COUNT; i++)
        NGRIDI_FAIL_IF(ctx, !all[i], NGRID_ERR_STATE, "no program group has kernel member %zu", i);
    kernels.lane_width = lane_width;
    ngridi_variant *slot = &ctx->variants[ctx->variant_count++];
    snprintf(slot->options, sizeof slot->options, "%s", options);
    slot->kernels = kernels;
    *out = &slot->kernels;
    return NGRID_OK;
}

void ngridi_program_cache_release(ngrid_context *ctx) {
    for (int i = 0; i < ctx->program_count; i++) {
        release_kernels(&ctx->programs[i].kernels);
        clReleaseProgram(ctx->programs[i].program);
    }
    ctx->program_count = 0;
    ctx->variant_count = 0;
}
