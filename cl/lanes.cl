/* Vector lanes for CPUs: the types of NG_ROW_WIDTH lanes and the sphere
 * contact of cl/physics.cl lane for lane, shared by the row gather
 * (ngrid_gather_rows.cl) and the uniform grid's lane collide (hash.cl).
 * Needs ngrid_shared.h and physics.cl. */

/* NG_ROW_WIDTH, 4, 8 or 16, comes with the build options (per device). */
#if NG_ROW_WIDTH == 16
#define ROWF float16
#define ROWI int16
#define ROWU uint16
#define ROW_VLOAD vload16
#define ROW_STORE vstore16
#define ROW_TO_FLOAT convert_float16
#define ROW_AS_UINT as_uint16
#define ROW_LANES (ROWI)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)
#elif NG_ROW_WIDTH == 8
#define ROWF float8
#define ROWI int8
#define ROWU uint8
#define ROW_VLOAD vload8
#define ROW_STORE vstore8
#define ROW_TO_FLOAT convert_float8
#define ROW_AS_UINT as_uint8
#define ROW_LANES (ROWI)(0, 1, 2, 3, 4, 5, 6, 7)
#else
#define ROWF float4
#define ROWI int4
#define ROWU uint4
#define ROW_VLOAD vload4
#define ROW_STORE vstore4
#define ROW_TO_FLOAT convert_float4
#define ROW_AS_UINT as_uint4
#define ROW_LANES (ROWI)(0, 1, 2, 3)
#endif

/* PoCL builds vloadn from a float pointer out of 8-byte loads and shuffles:
 * there (NG_POCL, from the host) a vector type with the alignment of its
 * element gives one unaligned load. */
#if defined(NG_POCL) && defined(__clang__)
typedef float row_unaligned __attribute__((ext_vector_type(NG_ROW_WIDTH), aligned(4)));
#define ROW_LOAD(p) (*(__global const row_unaligned *)(p))
#else
#define ROW_LOAD(p) ROW_VLOAD(0, p)
#endif

/* Whether any lane of a mask is set. PoCL builds any() out of a chain of
 * branches; there the or-reduction builtin is one mask test (the or of the
 * halves below costs two more instructions, 10% of the r=2 gather).
 * Elsewhere plain OpenCL C: SPIR-V translators may reject the builtin. */
#if defined(NG_POCL) && defined(__has_builtin)
#if __has_builtin(__builtin_reduce_or)
#define ROW_ANY(mask) (__builtin_reduce_or(mask) != 0)
#endif
#endif
#ifndef ROW_ANY
inline int row_any(ROWI mask) {
#if NG_ROW_WIDTH == 16
    int8 eight = mask.lo | mask.hi;
    int4 four = eight.lo | eight.hi;
#elif NG_ROW_WIDTH == 8
    int4 four = mask.lo | mask.hi;
#else
    int4 four = mask;
#endif
    int2 two = four.lo | four.hi;
    return (two.x | two.y) != 0; /* lanes are 0 or -1 */
}
#define ROW_ANY(mask) row_any(mask)
#endif

/* dot_dims of cl/physics.cl, lane for lane. */
inline ROWF row_dot(ROWF ax, ROWF ay, ROWF az, ROWF bx, ROWF by, ROWF bz) {
#if NG_DIMS == 3
    return ax * bx + ay * by + az * bz;
#else
    return ax * bx + ay * by;
#endif
}

/* coincident_direction of cl/physics.cl, lane for lane. */
inline void coincident_directions(ROWU id_a, ROWU id_b, ROWF *dx, ROWF *dy, ROWF *dz) {
    ROWU lo = min(id_a, id_b), hi = max(id_a, id_b);
    ROWU h = lo * 0x9E3779B1u ^ (hi + 0x7F4A7C15u) * 0x85EBCA77u;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    ROWF x = ROW_TO_FLOAT(h & 1023u) - 511.5f;
    ROWF y = ROW_TO_FLOAT((h >> 10) & 1023u) - 511.5f;
#if NG_DIMS == 3
    ROWF z = ROW_TO_FLOAT((h >> 20) & 1023u) - 511.5f;
    ROWF len = sqrt(x * x + y * y + z * z);
#else
    ROWF z = (ROWF)(0.0f);
    ROWF len = sqrt(x * x + y * y);
#endif
    x = x / len;
    y = y / len;
    z = z / len;
    ROWI flip = !(id_a < id_b);
    *dx = select(x, -x, flip);
    *dy = select(y, -y, flip);
    *dz = select(z, -z, flip);
}

/* The sphere contact terms of the lanes in `near` (their squared distance
 * d2 below the guard), lane for lane as cl/physics.cl's shape_contact and
 * pair_push: r = q - p, u = vq - vp (read only with damping or shear; z = 0
 * in 2D). Adds them to the sums of the lanes that touch, which it returns;
 * *depth = 2R - |r| (meaningful on those lanes). The row gather and the
 * uniform grid's lane collide (cl/hash.cl) share it. */
inline ROWI lanes_push(ROWF rx, ROWF ry, ROWF rz, ROWF d2, ROWI near, ROWF ux, ROWF uy, ROWF uz,
                       ROWU id_a, ROWU id_b, float collide_dist, ROWF *sum_x, ROWF *sum_y,
                       ROWF *sum_z, ROWF *depth, ngridi_physics P) {
    ROWF d = sqrt(d2);
    ROWI hit = near && d < collide_dist;
    ROWF inv_d = 1.0f / d;
    ROWF nx = rx * inv_d, ny = ry * inv_d, nz = rz * inv_d;
    ROWI coincident = hit && !(d > 0.0f);
    if (ROW_ANY(coincident)) {
        ROWF cx, cy, cz;
        coincident_directions(id_a, id_b, &cx, &cy, &cz);
        nx = select(nx, cx, coincident);
        ny = select(ny, cy, coincident);
        nz = select(nz, cz, coincident);
    }
    ROWF spring = -P.spring * (collide_dist - d);
    ROWF fx = spring * nx, fy = spring * ny, fz = spring * nz;
    if (HAS_DAMPING(P) || HAS_SHEAR(P)) {
        ROWF along = row_dot(ux, uy, uz, nx, ny, nz);
        if (HAS_DAMPING(P)) {
            fx += P.damping * ux;
            fy += P.damping * uy;
            fz += P.damping * uz;
        }
        if (HAS_SHEAR(P)) {
            fx += P.shear * (ux - along * nx);
            fy += P.shear * (uy - along * ny);
            fz += P.shear * (uz - along * nz);
        }
    }
    if (HAS_ATTRACTION(P)) {
        fx += P.attraction * rx;
        fy += P.attraction * ry;
        fz += P.attraction * rz;
    }
    *sum_x = select(*sum_x, *sum_x + fx, hit);
    *sum_y = select(*sum_y, *sum_y + fy, hit);
    *sum_z = select(*sum_z, *sum_z + fz, hit);
    *depth = collide_dist - d;
    return hit;
}

/* Writes the first `lanes` lanes' sums to impulse[0 .. lanes) (w: how many
 * contacts) and their contact counts by id (sentinel ids have none). */
inline void lanes_store(ROWF sum_x, ROWF sum_y, ROWF sum_z, ROWU id, ROWI touching,
                        __global float4 *impulse, __global uint *counts, uint lanes,
                        uint particle_count) {
    float lanes_x[NG_ROW_WIDTH], lanes_y[NG_ROW_WIDTH], lanes_z[NG_ROW_WIDTH];
    uint lanes_id[NG_ROW_WIDTH];
    int lanes_touching[NG_ROW_WIDTH];
    ROW_STORE(sum_x, 0, lanes_x);
    ROW_STORE(sum_y, 0, lanes_y);
    ROW_STORE(sum_z, 0, lanes_z);
    ROW_STORE(id, 0, lanes_id);
    ROW_STORE(touching, 0, lanes_touching);
    for (uint l = 0; l < lanes; l++) {
        impulse[l] = (float4)(lanes_x[l], lanes_y[l], lanes_z[l], (float)lanes_touching[l]);
        if (lanes_id[l] < particle_count) counts[lanes_id[l]] = (uint)lanes_touching[l];
    }
}

/* Lane l of a vector from a private array of NG_ROW_WIDTH records: a[l].c. */
#if NG_ROW_WIDTH == 16 /* a neighborhood-grid variant (its metrics run the UG); UG ones run 8 */
#define LANES_OF(a, c)                                                                             \
    (ROWF)(a[0].c, a[1].c, a[2].c, a[3].c, a[4].c, a[5].c, a[6].c, a[7].c, a[8].c, a[9].c,         \
           a[10].c, a[11].c, a[12].c, a[13].c, a[14].c, a[15].c)
#define LANES_U(a)                                                                                 \
    (ROWU)(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12], a[13], \
           a[14], a[15])
#elif NG_ROW_WIDTH == 8
#define LANES_OF(a, c) (ROWF)(a[0].c, a[1].c, a[2].c, a[3].c, a[4].c, a[5].c, a[6].c, a[7].c)
#define LANES_U(a) (ROWU)(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7])
#else
#define LANES_OF(a, c) (ROWF)(a[0].c, a[1].c, a[2].c, a[3].c)
#define LANES_U(a) (ROWU)(a[0], a[1], a[2], a[3])
#endif
