/* What the host and the kernels both read, defined once: valid C99 (src/internal.h
 * includes it) and OpenCL C (src/program.c puts it first in every program).
 * The structs the kernels take by value hold only 4-byte members
 * (ngridi_u32, float, arrays of them), so both sides lay them out alike; the
 * size checks below, compiled on both sides, stop a member that would not
 * (a float3, a size_t, a bool). */
#ifndef NGRID_SHARED_H
#define NGRID_SHARED_H

#if defined(__OPENCL_VERSION__) || defined(__OPENCL_C_VERSION__)
typedef uint ngridi_u32;
#else
#include <stdint.h>
typedef uint32_t ngridi_u32;
#endif

/* A compile-time check in both languages (C99 has no _Static_assert): the
 * array size is negative, an error, when cond is false. */
#define NGRIDI_STATIC_CHECK(name, cond) typedef char ngridi_static_check_##name[(cond) ? 1 : -1]

/* Physics parameters as every kernel receives them. */
typedef struct ngridi_physics {
    float time_step;
    float radius;
    float spring;
    float damping;
    float shear;
    float attraction;
    float boundary_damping;
    float global_damping;
    float gravity[4];  /* x, y, z, unused */
    float collider[4]; /* x, y, z, radius */
    float box_min;
    float box_max;
    float max_speed;
    float kick; /* velocity update scale: 0.5 on VERLET's first step, else 1 */
    ngridi_u32 particle_count;
    ngridi_u32 walls;        /* 0: open box */
    ngridi_u32 integrator;   /* NGRID_INTEGRATOR_* */
    ngridi_u32 shape;        /* NGRID_SHAPE_* */
    ngridi_u32 track_motion; /* integrate flags any particle that moved */
} ngridi_physics;
#define NGRIDI_PHYSICS_WORDS 25
NGRIDI_STATIC_CHECK(physics_layout, sizeof(ngridi_physics) == 4 * NGRIDI_PHYSICS_WORDS);

/* The uniform grid as its kernels receive it. */
typedef struct ngridi_grid {
    float origin;          /* box minimum, every axis */
    float inv_cell;        /* 1 / cell size */
    ngridi_u32 size[4];    /* cells per axis (z is 1 in 2D), unused */
    ngridi_u32 cell_count; /* the sentinels' cell, past the others */
} ngridi_grid;
#define NGRIDI_GRID_WORDS 7
NGRIDI_STATIC_CHECK(grid_layout, sizeof(ngridi_grid) == 4 * NGRIDI_GRID_WORDS);

/* The public enum values the kernels test (src/internal.h checks them
 * against include/ngrid/ngrid.h, which the kernels cannot include). */
#define NGRIDI_INTEGRATOR_EULER 1 /* NGRID_INTEGRATOR_EULER */
#define NGRIDI_SHAPE_BOX 2        /* NGRID_SHAPE_BOX */

/* The uniform grid's LSD radix sort: digits of this many bits. */
#define NGRIDI_RADIX_BITS 8
#define NGRIDI_RADIX_BINS (1u << NGRIDI_RADIX_BITS)

/* What ngrid_metric_values computes per record, and ngrid_reduce's ops. */
enum {
    NGRIDI_VALUE_KINETIC = 0,
    NGRIDI_VALUE_TOTAL = 1,
    NGRIDI_VALUE_ESCAPED = 2,
    NGRIDI_VALUE_NONFINITE = 3
};
enum { NGRIDI_REDUCE_SUM = 0, NGRIDI_REDUCE_MAX = 1 };

/* The window's largest radius on any axis. */
#define NGRIDI_MAX_RADIUS 8
/* The recall check's lattice-offset bins per axis, 0..NGRIDI_MAX_RADIUS + 1,
 * the last holding the farther ones; its histogram has one bin per (x, y, z)
 * offset: x + BINS (y + BINS z) (2D: z is 0). */
#define NGRIDI_CHECK_BINS (NGRIDI_MAX_RADIUS + 2)
#define NGRIDI_CHECK_HISTOGRAM (NGRIDI_CHECK_BINS * NGRIDI_CHECK_BINS * NGRIDI_CHECK_BINS)
/* A pair's lattice offset as the check lists it: x | y << 8 | z << 16, each
 * capped at NGRIDI_OFFSET_MAX (unsigned x, y, z). */
#define NGRIDI_OFFSET_BITS 8
#define NGRIDI_OFFSET_MAX 255
#define NGRIDI_OFFSET_PACK(x, y, z)                                                                \
    ((x) | (y) << NGRIDI_OFFSET_BITS | (z) << (2 * NGRIDI_OFFSET_BITS))
#define NGRIDI_OFFSET_OF(packed, axis) ((packed) >> ((axis)*NGRIDI_OFFSET_BITS) & NGRIDI_OFFSET_MAX)

/* The structure-of-arrays copy of the lattice (ngrid_pack): these arrays,
 * each padded with +inf by NGRIDI_ROW_PAD cells on both sides. */
enum {
    NGRIDI_SOA_PX,
    NGRIDI_SOA_PY,
    NGRIDI_SOA_PZ,
    NGRIDI_SOA_VX,
    NGRIDI_SOA_VY,
    NGRIDI_SOA_VZ,
    NGRIDI_SOA_ID, /* the id's bits */
    NGRIDI_SOA_ARRAYS
};
#define NGRIDI_ROW_PAD 32
/* The most lanes of the vector-lane kernels (NG_ROW_WIDTH: 4, 8 or 16). */
#define NGRIDI_ROW_WIDTH_MAX 16
/* The largest radius the row gather's padding allows: its loads reach
 * NG_ROW_WIDTH - 1 + r cells past a row. */
#define NGRIDI_ROW_MAX_RADIUS (NGRIDI_ROW_PAD - NGRIDI_ROW_WIDTH_MAX + 1)
/* From this x radius on, ngrid_gather tests the window's rows eight cells at
 * a time (2r + 1 >= 7 fills a float8), reading the structure of arrays;
 * below it the scalar window is faster. */
#define NGRIDI_ROW_PREFILTER_RADIUS 3

/* The incremental sort's flags (uints): the lattice may be out of order, a
 * pass swapped something, a particle moved (set by ngrid_integrate). */
enum {
    NGRIDI_SORT_FLAG_DIRTY,
    NGRIDI_SORT_FLAG_SWAPPED,
    NGRIDI_SORT_FLAG_MOVED,
    NGRIDI_SORT_FLAGS
};

#endif /* NGRID_SHARED_H */
