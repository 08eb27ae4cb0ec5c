/* Internals shared by the library's source files (never installed). */
#ifndef NGRID_INTERNAL_H
#define NGRID_INTERNAL_H

#define CL_TARGET_OPENCL_VERSION 120
#define CL_USE_DEPRECATED_OPENCL_1_2_APIS
#include <CL/cl.h>

#include "ngrid/ngrid.h"

/* ngridi_physics, ngridi_grid and the constants the kernels also read. */
#include "../cl/ngrid_shared.h"
NGRIDI_STATIC_CHECK(integrator_euler, NGRIDI_INTEGRATOR_EULER == NGRID_INTEGRATOR_EULER);
NGRIDI_STATIC_CHECK(shape_box, NGRIDI_SHAPE_BOX == NGRID_SHAPE_BOX);

#define NGRIDI_ERRMSG_CAP 16384
/* Variants (sets of kernels) a context keeps, and programs: a variant takes
 * one program of each of program.c's NGRIDI_PROGRAM_GROUPS groups. */
#define NGRIDI_VARIANT_CACHE_CAP 64
#define NGRIDI_PROGRAM_GROUPS 7
#define NGRIDI_PROGRAM_CACHE_CAP (NGRIDI_PROGRAM_GROUPS * NGRIDI_VARIANT_CACHE_CAP)
#define NGRIDI_OPTIONS_CAP 512
#define NGRIDI_PHASES 4 /* NGRID_PHASE_ORGANIZE..TOTAL */

/* The kernels of one variant, from one program of each group (program.c). */
typedef struct ngridi_kernels {
    cl_kernel place;             /* id-order staging -> lattice records */
    cl_kernel extract;           /* lattice records -> id-order staging */
    cl_kernel sort_lines;        /* bitonic sort of whole lattice lines, a work-group each */
    cl_kernel sort_lines_serial; /* the same, a work-item each (CPUs) */
    cl_kernel sort_step;         /* one global bitonic compare-exchange stage */
    cl_kernel oddeven_lines;     /* incremental sort: odd-even passes per line */
    cl_kernel sort_flags_begin;
    cl_kernel pack;               /* structure-of-arrays copy of the lattice for the gathers */
    cl_kernel gather;             /* extended Moore gather + collide, a work-item per cell */
    cl_kernel gather_rows;        /* the same, a vector lane per cell of a row (CPUs) */
    cl_kernel integrate;          /* external forces, integrator, walls */
    cl_kernel hash;               /* uniform grid: cell per record */
    cl_kernel radix_count;        /* digit histogram per chunk */
    cl_kernel scan;               /* exclusive prefix sum, one work-group */
    cl_kernel radix_scatter;      /* stable scatter per chunk */
    cl_kernel reorder;            /* records into cell order */
    cl_kernel cell_ranges;        /* [start, end) per cell */
    cl_kernel hash_collide;       /* 27-cell (9 in 2D) collide */
    cl_kernel hash_collide_lanes; /* the same, a vector lane per record (CPUs) */
    cl_kernel brute_collide;      /* all pairs, tiled */
    cl_kernel metric_values;      /* energies and counts per record */
    cl_kernel scatter_by_id;      /* impulses into id order */
    cl_kernel force_error_values;
    cl_kernel reduce; /* partial sums or maxima per work-group */
    cl_kernel counts_values;
    cl_kernel hash_check; /* recall check: exact contacts by lattice distance (uniform grid) */
    cl_kernel cell_of;    /* exact completion: each id's cell */
    cl_kernel complete;   /* exact completion: listed contacts beyond the window */
    /* NGRID_INTEGRATOR_POSITION (cl/position.cl, src/position.c). */
    cl_kernel position_list_window;   /* NG: partners in the window */
    cl_kernel position_list_complete; /* NG: the completion's partners beyond it */
    cl_kernel position_max_speed;     /* UG: how far its list must reach */
    cl_kernel position_list_cells;    /* UG: partners in the cells the motion may cross */
    cl_kernel position_list_all;      /* brute force: every record */
    cl_kernel position_predict;
    cl_kernel position_iterate; /* one Jacobi iteration */
    cl_kernel position_finalize;
    /* Last (release_kernels counts the kernels up to it): NG_ROW_WIDTH of this
     * variant, which sizes its lane kernels' launches. */
    uint32_t lane_width;
} ngridi_kernels;
/* How many cl_kernel members come before lane_width (program.c checks its
 * table against it at compile time). */
#define NGRIDI_KERNEL_COUNT 36

/* Buffers of the uniform grid, allocated when first needed. */
typedef struct ngridi_hash_buffers {
    cl_mem keys[2], vals[2]; /* (cell, record) pairs, double-buffered per radix pass */
    cl_mem hist;             /* RADIX_BINS x chunks */
    cl_mem cell_first;       /* first record of each cell, cell_count + 1 entries */
    uint32_t cell_capacity;  /* cells the range buffers hold */
    uint32_t chunks;
} ngridi_hash_buffers;

/* The particles on the device: what a search reads and writes. The sim
 * holds one; ngrid_sim_measure's probe another, a copy that its searches
 * may reorder and overwrite while the sim's stays as it was. */
typedef struct ngridi_state {
    cl_mem pos[2], vel[2]; /* records; the other pair is the uniform grid's reorder target */
    int cur;               /* which of pos/vel holds the records */
    cl_mem force;          /* contact impulse per record, from the search */
    cl_mem counts;         /* contacts per particle, id order */
    cl_mem overlap;        /* deepest overlap per record (exact searches), for the metrics */
    cl_mem sort_flags;     /* incremental sort: dirty, swapped, moved (cl/ngrid_sort.cl) */
    int lattice_valid;     /* records are in lattice order (not after the uniform grid) */
} ngridi_state;

/* NGRID_INTEGRATOR_POSITION's buffers (position.c), allocated on first use:
 * each record's partners for the step (cap record indices), their
 * lambdas, and the predicted positions. */
typedef struct ngridi_position {
    cl_mem pred[3]; /* predicted: two ping-pong, one keeps the solve's result */
    cl_mem list, list_len, lambda;
    cl_mem overflow;  /* one uint: partners dropped past cap, since creation */
    cl_mem max_speed; /* one float: the fastest record's speed (the uniform grid's reach) */
    uint32_t cap;
    uint32_t substeps; /* of the step running; 0 between steps */
} ngridi_position;

/* Scratch of ngrid_sim_measure: a state to run searches on. */
typedef struct ngridi_probe_buffers {
    ngridi_state state;
    cl_mem by_id[2]; /* impulses in id order: the method's, the exact one's */
    cl_mem values, partials;
} ngridi_probe_buffers;

/* A program of one group (program.c), built with its share of a variant's
 * options; kernels holds its group's kernels, the other members NULL. */
typedef struct ngridi_program {
    int group;
    char options[NGRIDI_OPTIONS_CAP];
    cl_program program;
    ngridi_kernels kernels;
} ngridi_program;

/* A variant: the kernels for one set of build options and lane width. */
typedef struct ngridi_variant {
    char options[NGRIDI_OPTIONS_CAP];
    ngridi_kernels kernels;
} ngridi_variant;

struct ngrid_context {
    cl_device_id device;
    cl_context cl;
    cl_command_queue queue;
    cl_ulong local_mem_bytes;
    cl_ulong global_mem_bytes; /* as the device reports it, or a test's limit */
    cl_ulong device_global_mem_bytes;
    cl_ulong max_alloc_bytes;
    int is_cpu;
    int is_pocl;          /* PoCL: the kernels' NG_POCL code paths */
    int correct_div_sqrt; /* builds with -cl-fp32-correctly-rounded-divide-sqrt */
    uint32_t row_width;   /* lanes of the row gather: 4, 8 or 16 (ngridi_lane_width) */
    char device_name[512];
    char errmsg[NGRIDI_ERRMSG_CAP];
    ngridi_program programs[NGRIDI_PROGRAM_CACHE_CAP];
    int program_count; /* each holds a reference to cl */
    ngridi_variant variants[NGRIDI_VARIANT_CACHE_CAP];
    int variant_count;
};

/* Search methods' ids run 1..NGRIDI_METHOD_LAST, NGRID_PARAM_METHOD's
 * bounds (method.c checks its table against it). */
#define NGRIDI_METHOD_LAST NGRID_METHOD_BRUTE_FORCE

/* Integer parameters, by index NGRID_PARAM_x - 100. */
enum { NGRIDI_IPARAMS = 13 };
/* Float parameters, by index NGRID_PARAM_x - 200. */
enum { NGRIDI_FPARAMS = 20 };

/* Windows up to this radius are compiled for their radius (unrolled, as
 * ROW_UNROLL in cl/ngrid_gather_rows.cl); larger ones share one build. */
#define NGRIDI_UNROLLED_MAX_RADIUS 3
#define NGRIDI_MAX_RADIUS_SLOTS (NGRIDI_MAX_RADIUS + 1)

/* The recall of every window (radius x, y, z per axis, each
 * 0..NGRIDI_MAX_RADIUS) on one lattice, from a check's histogram (window.c). */
typedef struct ngridi_recall_table {
    double at[NGRIDI_MAX_RADIUS_SLOTS][NGRIDI_MAX_RADIUS_SLOTS]
             [NGRIDI_MAX_RADIUS_SLOTS]; /* z y x */
} ngridi_recall_table;

/* Most pairs beyond the window one exact check lists: far more than a
 * window meeting its target leaves (below 0.5% of the contacts), with the
 * near pairs of NGRIDI_CHECK_SKIN. */
#define NGRIDI_EXACT_FOUND_CAP(n) ((n) / 4 + 1024)

/* Exact completion of the window (completion.c): contacts by id that the
 * last check found at or beyond the window's edge. */
typedef struct ngridi_completion {
    cl_mem cell_of;       /* n: each id's cell, from the records */
    cl_mem owners, start; /* owner_count ids, and their lists' offsets (+1) */
    cl_mem partners;      /* partner_capacity ids */
    uint32_t owner_count; /* 0: nothing to complete */
    size_t partner_capacity;
    cl_mem bins, found, found_count; /* the exact check's (ngridi_exact_contacts) */
    size_t found_capacity;           /* triples found holds */
} ngridi_completion;

/* The recall check and what it decided (recall_check.c). */
typedef struct ngridi_check {
    uint64_t next_step;      /* steps_done at which the next check runs */
    uint64_t rng;            /* picks the sampled particles */
    double estimate;         /* recall of the search in use at the last check; < 0: none yet */
    double ms;               /* wall time of the last check */
    double ms_on_window;     /* of the checks of a window (blended); < 0: none yet */
    uint64_t fallback_steps; /* steps run on the uniform grid since the state was set */
    int fallback;            /* the uniform grid runs until a window reaches the target */
    int calm;                /* checks in a row that allowed a smaller radius */
    uint32_t interval;       /* steps from this check to the next */
    float *last_pos;         /* positions by id at the last check, for the motion since */
    int last_pos_set;        /* last_pos holds this state's positions */
    uint64_t last_pos_step;  /* steps_done when last_pos was kept */
    ngridi_recall_table last_recall; /* by window at the last check */
    int last_recall_set;             /* last_recall holds the lattice in use */
    /* What each search costs here, for NGRID_PARAM_LEAST_COST: device ms of
     * one step's organize and gather, timed on the step before a check. */
    int timing;                        /* this step's search is timed */
    cl_event timed_first, timed_last;  /* its first and last kernels */
    int timed_method, timed_window[3]; /* what ran in it */
    double ms_ug;                      /* the uniform grid's; < 0: not yet timed */
    /* The window's, by its largest radius, and the cells it was timed at. */
    double ms_ng[NGRIDI_MAX_RADIUS_SLOTS]; /* < 0: not yet */
    double ms_ng_cells[NGRIDI_MAX_RADIUS_SLOTS];
    uint64_t ug_timed_at, ng_timed_at; /* steps_done when each was last timed */
} ngridi_check;

struct ngrid_sim {
    ngrid_context *ctx;
    uint32_t particle_count;
    uint32_t dims;
    int64_t iparam[NGRIDI_IPARAMS];
    double fparam[NGRIDI_FPARAMS];

    uint32_t lattice[3];    /* cells per axis, any counts; z is 1 in 2D */
    uint32_t cells;         /* lattice[0] * lattice[1] * lattice[2]: the records in use */
    uint32_t cell_capacity; /* records the buffers hold: every shape fits (lattice.c) */

    ngridi_state state;
    cl_mem soa;          /* NGRIDI_SOA_ARRAYS arrays of soa_stride floats (cl/ngrid_gather.cl) */
    uint32_t soa_stride; /* cells + 2 NGRIDI_ROW_PAD */
    cl_mem staging_pos;  /* count*dims floats in id order, for read/write */
    cl_mem staging_vel;
    uint32_t sort_line_cap; /* test hook: 0 = as local memory allows */
    int sort_path;          /* test hook: NGRIDI_SORT_PATH_* */
    int gather_path;        /* test hook: NGRIDI_GATHER_PATH_* */
    cl_mem sort_changed;    /* one uint: set by a sort pass that moved anything */
    int window[3];          /* the gather's radius per axis (z 0 in 2D); NG_RADIUS the largest */
    int verlet_started;     /* VERLET's opening half kick is done */
    int sort_rounds;        /* rounds the last sort_until_sorted took (test_shape reads it) */

    ngridi_hash_buffers hash;
    ngridi_probe_buffers probe;
    ngridi_check check;
    ngridi_completion completion;
    ngridi_position position;

    const ngridi_kernels *kernels; /* the current variant's, owned by the context */
    uint64_t steps_done;
    int recording;                           /* keep events for this step */
    cl_event first_event[NGRIDI_PHASES + 1]; /* per phase, of the last step */
    cl_event last_event[NGRIDI_PHASES + 1];
};

/* ---- errors (error.c) ---- */

/* Formats a message into ctx->errmsg and returns status. ctx may be NULL. */
int ngridi_fail(ngrid_context *ctx, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Records a failed OpenCL call and maps its code to an NGRID status. */
int ngridi_fail_cl(ngrid_context *ctx, cl_int err, const char *call);
const char *ngridi_cl_error_name(cl_int err);

/* Checks an OpenCL call; returns from the caller with the mapped status. */
#define NGRIDI_CL(ctx, call)                                                                       \
    do {                                                                                           \
        cl_int ngridi_err_ = (call);                                                               \
        if (ngridi_err_ != CL_SUCCESS) return ngridi_fail_cl((ctx), ngridi_err_, #call);           \
    } while (0)

/* Returns from the caller with status and a message when cond holds. */
#define NGRIDI_FAIL_IF(ctx, cond, status, ...)                                                     \
    do {                                                                                           \
        if (cond) return ngridi_fail((ctx), (status), __VA_ARGS__);                                \
    } while (0)

/* ---- parameters (params.c) ---- */

/* Checks kind, bounds and support of a parameter value; INVALID_ARG or
 * UNSUPPORTED with a message, NGRID_OK when it may be set. */
int ngridi_param_check(ngrid_context *ctx, int param, int is_int, double value);
/* Fills iparam/fparam with the defaults for dims. */
void ngridi_param_defaults(uint32_t dims, int64_t *iparam, double *fparam);
const char *ngridi_param_name(int param);
/* 1 for an integer parameter, 0 for a float one, -1 for an unknown one. */
int ngridi_param_kind(int param);

/* ---- programs (program.c) ---- */

/* The variant built with `options`, whose lane kernels run lane_width lanes:
 * every group's program for its share of the options, each built on first
 * use. BUILD with the build log in errmsg. */
int ngridi_program_get(ngrid_context *ctx, const char *options, uint32_t lane_width,
                       const ngridi_kernels **out);
void ngridi_program_cache_release(ngrid_context *ctx);
/* The file name of the index-th kernel source (cl/), NULL past the last:
 * what NGRID_KERNEL_DIR must hold. */
const char *ngridi_kernel_source_name(size_t index);
/* The kernel sources as the build embedded them (embedded_kernels.c). */
struct ngridi_embedded_source {
    const char *name;
    const char *text;
    size_t length;
};
extern const struct ngridi_embedded_source ngridi_embedded_sources[];
extern const size_t ngridi_embedded_source_count;

/* The physics parameters as the kernels take them (params.c). */
void ngridi_physics_from_sim(const ngrid_sim *sim, ngridi_physics *out);
/* Whether the integrator is NGRID_INTEGRATOR_POSITION, whose solver holds
 * only the pairs it lists (hard contacts): the recall check then lists
 * every near pair, as far as the fastest particle may close in a step. */
int ngridi_hard_contacts(const ngrid_sim *sim);

/* ---- device plumbing (device.c) ---- */

/* Creates *buf (bytes, read-write) unless it exists; OUT_OF_MEMORY past the
 * device's largest allocation. */
int ngridi_buffer_reserve(ngrid_context *ctx, cl_mem *buf, size_t bytes);
/* Releases the buffers that exist and clears every pointer. */
void ngridi_buffers_release(cl_mem *const *buffers, size_t count);
/* Enqueues a 1D kernel over `items` work-items (rounded up to `local`; 0 lets
 * the runtime choose) and files its event under `phase` (0: none) when the
 * step is being recorded, or timed for the recall check's costs. */
int ngridi_enqueue(ngrid_sim *sim, cl_kernel kernel, size_t items, size_t local, int phase);
/* Drops the events the last recorded step kept per phase. */
void ngridi_step_events_release(ngrid_sim *sim);
/* Device ms from the start of first to the end of last (0 without first). */
int ngridi_event_span_ms(ngrid_context *ctx, cl_event first, cl_event last, double *ms);
/* The largest work-group the kernel may run (at least 1). */
size_t ngridi_work_group_limit(ngrid_context *ctx, cl_kernel kernel);
/* Whether the vector-lane kernels run (ngrid_gather_rows, within its radius
 * cap, and ngrid_hash_collide_lanes): the gather path resolved for the
 * device (sim->gather_path, a test hook), spheres. */
int ngridi_uses_lane_kernels(const ngrid_sim *sim);

/* ---- device states (state.c) ---- */

/* Creates a state's record, force, count and sort-flag buffers (overlap
 * comes with the first exact search). */
int ngridi_state_reserve(ngrid_sim *sim, ngridi_state *st);
int ngridi_state_reserve_overlap(ngrid_sim *sim, ngridi_state *st);
void ngridi_state_release(ngridi_state *st);
/* Enqueues a copy of from's records and sort flags into to's first pair. */
int ngridi_state_copy(ngrid_sim *sim, const ngridi_state *from, ngridi_state *to);
/* The exact collide kernels' first five arguments: records, velocities,
 * force, counts, overlap (cl/hash.cl). Their OR-ed status. */
cl_int ngridi_state_set_collide_args(cl_kernel kernel, const ngridi_state *st);

/* ---- kernel variants (variant.c) ---- */

/* Build options of the kernel variant for iparam and window. */
void ngridi_variant_options(const ngrid_sim *sim, const int64_t *iparam, const int window[3],
                            char *buf, size_t cap);
/* The variant iparam and window call for, built on first use. */
int ngridi_variant_select(ngrid_sim *sim, const int64_t *iparam, const int window[3],
                          const ngridi_kernels **out);
/* Makes iparam, window and their variant (from ngridi_variant_select) the
 * sim's: after every other step that could fail, so a refused change leaves
 * the sim as it was. */
void ngridi_variant_commit(ngrid_sim *sim, const int64_t *iparam, const int window[3],
                           const ngridi_kernels *kernels);
/* NG_ROW_WIDTH of the variant iparam calls for: the context's row width,
 * capped by the method's max_lane_width (method.h). */
uint32_t ngridi_lane_width(const ngrid_context *ctx, const int64_t *iparam);
/* Sets the window's radius per axis (each 0..NGRIDI_MAX_RADIUS, the largest
 * >= 1, z 0 in 2D), selecting its kernel variant; NG_RADIUS reads the
 * largest. */
int ngridi_sim_set_window(ngrid_sim *sim, const int window[3]);

/* ---- the lattice on the host (lattice.c) ---- */

/* NGRID_LATTICE_CUBIC for n particles: powers of two, product the smallest
 * power of two >= n, split as evenly as possible with x getting the surplus. */
void ngridi_lattice_shape(uint32_t n, uint32_t dims, uint32_t shape[3]);
/* Records the buffers of n particles hold: the cubic shape, and room for any
 * NGRID_LATTICE_AUTO shape. */
uint32_t ngridi_lattice_capacity(uint32_t n, uint32_t dims);
/* NGRID_LATTICE_AUTO: cells per axis in proportion to the extents between
 * the 0.5th and 99.5th percentiles of pos (n*dims, id order; plus 2R), any
 * counts, product >= n and as small as that allows; the cubic shape if it
 * would exceed capacity. Deterministic. */
void ngridi_lattice_shape_auto(const float *pos, uint32_t n, uint32_t dims, double radius,
                               uint32_t capacity, uint32_t shape[3]);
/* The first placement by median splits (kd-style): id_of_cell (one entry per
 * cell of `shape`, UINT32_MAX for a spare one) such that every line of every
 * axis is sorted as the device sorts it, spare cells last. NGRID_OK or
 * OUT_OF_MEMORY (no message). */
int ngridi_lattice_place(const float *pos, uint32_t n, uint32_t dims, const uint32_t shape[3],
                         uint32_t *id_of_cell);

/* ---- the window's shape (window.c) ---- */

/* The recall table of a histogram of contacts by per-axis offset
 * (NGRIDI_CHECK_HISTOGRAM bins; every window 1 with no contacts). */
void ngridi_recall_table_fill(const double *hist, ngridi_recall_table *out);
double ngridi_window_recall(const ngridi_recall_table *t, const int window[3]);
/* Cells a window visits: (2x + 1)(2y + 1)(2z + 1). */
double ngridi_window_cells(const int window[3]);
/* Whether window's recall, less its fall since the last check (trend, the
 * table then; NULL: none), reaches aim. */
int ngridi_window_meets(const ngridi_recall_table *now, const ngridi_recall_table *trend,
                        const int window[3], double aim);
/* The window of fewest cells that meets aim (radius 1..NGRIDI_MAX_RADIUS on
 * every axis, z 0 in 2D; ties to the smaller largest radius, then z, y, x
 * smallest); 0 if none does. */
int ngridi_window_cheapest(const ngridi_recall_table *now, const ngridi_recall_table *trend,
                           double aim, uint32_t dims, int out[3]);
/* Whether inner lies within outer on every axis. */
int ngridi_window_within(const int inner[3], const int outer[3]);
/* The symmetric window of NG_RADIUS r (z 0 in 2D). */
void ngridi_window_of_radius(int r, uint32_t dims, int out[3]);
/* The largest radius of a window. */
int ngridi_window_largest(const int window[3]);

/* ---- the recall check (recall_check.c) ---- */

#define NGRIDI_CHECK_EVERY 10          /* steps between checks */
#define NGRIDI_CHECK_EVERY_MAX 40      /* a steady window's longest interval (recall_check.c) */
#define NGRIDI_FALLBACK_CHECK_EVERY 50 /* on the uniform grid, which has no recall to guard */
#define NGRIDI_FALLBACK_CHECK_EVERY_MAX 200 /* doubled up to here while the fallback holds */
#define NGRIDI_CHECK_SAMPLES 4096           /* particles whose exact contacts a check finds */
/* The completion also lists the pairs outside the window within this many
 * R of touching, so that contacts forming before the next check are
 * completed too (the value: data/bench/NOTES.md, "Tuning constants"). Only
 * pairs in neighbouring cells of the check's grid (2R wide) are seen: most
 * of the skin's shell. */
#define NGRIDI_CHECK_SKIN 0.5

/* Whether checks run: the neighborhood grid with LATTICE_AUTO or a recall target. */
int ngridi_check_enabled(const ngrid_sim *sim);
/* Forgets what earlier checks decided; the next step checks. */
void ngridi_check_reset(ngrid_sim *sim);
/* Reads the lattice back, estimates the recall of every radius on a sample
 * and applies the controller's choice (radius, re-placement, fallback). */
int ngridi_check_run(ngrid_sim *sim);

/* Releases the events the check timed (search_cost.c). */
void ngridi_check_release(ngrid_sim *sim);
/* Books the timed step's device ms under the search that ran in it. */
int ngridi_cost_harvest(ngrid_sim *sim);
/* Books a check's wall ms on the window (it adds to the window's cost). */
void ngridi_cost_book_check(ngrid_sim *sim, double ms);
/* Whether the uniform grid should run instead of the window `need` (which
 * meets the target): timed cheaper, or due to be timed. */
int ngridi_cost_prefers_uniform_grid(const ngrid_sim *sim, const int need[3]);
/* Frees what the check keeps between checks, and its events. */
void ngridi_check_destroy(ngrid_sim *sim);
/* The k-th smallest of v[0..count) by selection (v is reordered): linear on
 * average, where a sort would be n log n, for a percentile. */
float ngridi_select_kth(float *v, uint32_t count, uint32_t k);

/* ---- the neighborhood grid's lattice order (ngrid_sort.c) ---- */

/* The shape NGRID_PARAM_LATTICE asks for, given positions by id. */
void ngridi_ng_wanted_shape(const ngrid_sim *sim, const float *pos, uint32_t shape[3]);
/* Takes `shape` and writes the particles (pos, vel: n*dims by id; vel may be
 * NULL for zero) into the cells id_of_cell gives (ngridi_lattice_place),
 * sentinels into its spare cells; then confirms the order with the full sort. */
int ngridi_ng_upload_placed(ngrid_sim *sim, const float *pos, const float *vel,
                            const uint32_t shape[3], const uint32_t *id_of_cell);
/* Orders st's lattice for the gather as NGRID_PARAM_SORT says (sorted
 * again first when the last search left it out of lattice order). */
int ngridi_ng_sort(ngrid_sim *sim, ngridi_state *st);
/* Rounds until a round changes nothing (at most NGRIDI_MAX_SORT_ROUNDS;
 * reads a device flag after each): after a scene load or a state write. */
int ngridi_ng_sort_until_sorted(ngrid_sim *sim, ngridi_state *st);
#define NGRIDI_MAX_SORT_ROUNDS 256

/* ---- the uniform grid's cell order (hash_method.c) ---- */

/* Hash, stable radix sort and cell ranges; st's records end in cell order
 * (in its other pair of buffers). */
int ngridi_hash_organize(ngrid_sim *sim, ngridi_state *st, int phase);
/* On records ngridi_hash_organize ordered: the recall check's kernel
 * (ngrid_hash_check in cl/hash.cl), cell_of mapping ids to the lattice. */
int ngridi_hash_check(ngrid_sim *sim, const ngridi_state *st, cl_mem cell_of, const int window[3],
                      float skin, cl_mem bins, cl_mem found, cl_mem found_count, cl_uint capacity);

/* ---- metrics (metrics.c) ---- */

void ngridi_probe_release(ngrid_sim *sim);

/* Exact completion (completion.c): set replaces the lists (owner k's
 * partners are partners[start[k] .. start[k + 1]), both directions of every
 * pair); enqueue adds them after a gather; clear drops them. */
int ngridi_completion_set(ngrid_sim *sim, const uint32_t *owners, const uint32_t *start,
                          uint32_t owner_count, const uint32_t *partners);
int ngridi_completion_enqueue(ngrid_sim *sim, ngridi_state *st);
/* The exact contacts of every particle, found on the device by the uniform
 * grid without disturbing the lattice: hist gets their number by per-axis
 * lattice offset (NGRIDI_CHECK_HISTOGRAM bins), and *found (malloc'ed, the
 * caller frees it) the *found_count (id, other id, offset) triples outside
 * `window`, sorted, the offset packed x | y << 8 | z << 16 (each capped at
 * 255). When there were more than `capacity`, *found is NULL and
 * *found_count says how many. */
int ngridi_exact_contacts(ngrid_sim *sim, const int window[3], float skin, uint32_t capacity,
                          double hist[NGRIDI_CHECK_HISTOGRAM], uint32_t **found,
                          uint32_t *found_count);
/* Whether a packed offset (as ngridi_exact_contacts lists) lies in window. */
int ngridi_offset_in_window(uint32_t packed, const int window[3]);
/* The same lists into NGRID_INTEGRATOR_POSITION's partner lists. */
int ngridi_completion_enqueue_list(ngrid_sim *sim, ngridi_state *st);
void ngridi_completion_clear(ngrid_sim *sim);
void ngridi_completion_release(ngrid_sim *sim);

/* ---- the position solver (position.c) ---- */

/* NGRID_PARAM_SOLVER_ITERATIONS's default (measured: README, "Integrators"). */
#define NGRIDI_SOLVER_ITERATIONS 16
/* NGRID_PARAM_MAX_SUBSTEPS's default (measured: README, "Design notes"). */
#define NGRIDI_MAX_SUBSTEPS 16

/* One NGRID_INTEGRATOR_POSITION step of st: the method's list, predict,
 * NGRID_PARAM_SOLVER_ITERATIONS Jacobi iterations, finalize. */
int ngridi_position_step(ngrid_sim *sim, ngridi_state *st, int method);
void ngridi_position_release(ngrid_sim *sim);
/* Test hook: partners the lists dropped past their capacity since creation. */
int ngridi_position_overflow(ngrid_sim *sim, uint32_t *dropped);

/* ---- the position solver's partner lists (position_list.c) ---- */

/* Sets a list kernel's first arguments (pos, vel, list, list_len, counts,
 * overflow, cap); *arg is the next one's index. */
int ngridi_position_list_args(ngrid_sim *sim, const ngridi_state *st, cl_kernel k, cl_uint *arg);
/* Enqueues the fastest record's speed into *out (a one-float buffer). */
int ngridi_position_max_speed(ngrid_sim *sim, const ngridi_state *st, cl_mem *out);
/* That speed read back, in R per (whole) step. */
int ngridi_position_fastest(ngrid_sim *sim, const ngridi_state *st, double *per_step);

/* ---- scenes (scenes.c) ---- */

/* Fills pos (n*dims floats, id order) with scene `scene`; velocities zero. */
int ngridi_scene_generate(int scene, uint64_t seed, uint32_t n, uint32_t dims,
                          const ngridi_physics *phys, float *pos);
uint64_t ngridi_splitmix64(uint64_t *state);

/* ---- CPU double-precision reference (reference.c) ---- */

/* One step of the physics of cl/physics.cl in double precision, as phys says:
 * any integrator (with its kick: 0.5 on VERLET's first step), sphere or box
 * shape, walls on or off, the collider when its radius is > 0. Particle i is
 * tested against the candidates
 * cand[cand_start[i] .. cand_start[i+1]-1] (ids). pos/vel are n*dims, id
 * order, updated in place; counts (may be NULL) receives contacts per id.
 * Returns NGRID_OK or NGRID_ERR_OUT_OF_MEMORY. */
int ngridi_reference_step(const ngridi_physics *phys, uint32_t dims, uint32_t n, double *pos,
                          double *vel, const uint32_t *cand_start, const uint32_t *cand,
                          uint32_t *counts);

/* How the full sort runs a line: chosen per device, or forced by tests. */
enum {
    NGRIDI_SORT_PATH_AUTO = 0,   /* serial lanes on CPUs, work-groups elsewhere */
    NGRIDI_SORT_PATH_SERIAL = 1, /* a work-item per line */
    NGRIDI_SORT_PATH_GROUP = 2,  /* a work-group per line */
    NGRIDI_SORT_PATH_GLOBAL = 3  /* every stage in global memory */
};

/* Work-group size of the vector-lane kernels (ngrid_gather_rows,
 * ngrid_hash_collide_lanes): PoCL keeps a whole group's private
 * temporaries on one thread's stack, which a large group overflows
 * (data/bench/NOTES.md, "Tuning constants"). */
#define NGRIDI_LANE_GROUP 64
/* NGRIDI_LANE_GROUP, or less where the kernel allows less (device.c). */
size_t ngridi_lane_group(ngrid_context *ctx, cl_kernel kernel);

/* Which kernel runs the neighborhood grid's gather, and the uniform grid's
 * collide (spheres: ngrid_hash_collide_lanes for ROWS, else ngrid_hash_collide). */
enum {
    NGRIDI_GATHER_PATH_AUTO = 0,  /* rows (lanes) on CPUs where they apply, cells elsewhere */
    NGRIDI_GATHER_PATH_CELLS = 1, /* ngrid_gather: a work-item per cell (UG: per record) */
    NGRIDI_GATHER_PATH_ROWS = 2   /* ngrid_gather_rows: a vector lane per cell (UG: per record) */
};

/* ---- test hooks (sim.c): internal, for the test suites ---- */

/* Copies the raw lattice: cells float4 positions (w holds the id's bits;
 * ids >= particle_count are sentinels) and float4 velocities (vel may be NULL). */
int ngridi_sim_read_lattice(ngrid_sim *sim, float *pos4, float *vel4, size_t cells);
/* Overrides the local-memory line capacity of the sort (0 = device limit), so
 * tests can drive the global-memory fallback on small lattices. */
void ngridi_sim_set_sort_line_cap(ngrid_sim *sim, uint32_t cap);
/* Forces one NGRIDI_SORT_PATH_* for every line (AUTO restores the choice). */
void ngridi_sim_set_sort_path(ngrid_sim *sim, int path);
/* Forces one NGRIDI_GATHER_PATH_* for both grids (ROWS still needs spheres,
 * and r <= NGRIDI_ROW_MAX_RADIUS for the NG; otherwise the per-cell kernels run). */
void ngridi_sim_set_gather_path(ngrid_sim *sim, int path);
/* Pretends the device has only `bytes` of global memory (0 restores the
 * real size), so tests can reach NGRID_ERR_OUT_OF_MEMORY. */
void ngridi_context_set_memory_limit(ngrid_context *ctx, uint64_t bytes);
/* Sets the context's lane width (4, 8 or 16): kernel variants selected from
 * now on are built with it (the uniform grid's at most 8). */
void ngridi_context_set_row_width(ngrid_context *ctx, uint32_t width);

#endif /* NGRID_INTERNAL_H */
