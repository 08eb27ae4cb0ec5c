/* The extended Moore gather for CPUs, a lattice row at a time: a work-item
 * takes ROW_WIDTH neighbouring cells of one row, one per vector lane. For a
 * window offset the neighbours of those cells are again neighbouring cells,
 * so each offset is one contiguous vector load per coordinate (from the
 * structure-of-arrays copy ngrid_pack writes) and the narrow phase runs
 * on every lane at once: what PoCL cannot get from the per-cell kernel,
 * whose window loop stays scalar.
 *
 * Lane for lane it executes the arithmetic of ngrid_gather (cl/physics.cl's
 * shape_contact and pair_push for spheres) over the same cells in the same
 * order, so both kernels give the same bits. Spheres only; boxes use
 * ngrid_gather. Needs ngrid_shared.h, physics.cl, lanes.cl (the lane types
 * and lanes_push) and ngrid_gather.cl (WINDOW_X, _Y, _Z, compile-time when
 * specialized). */

/* Specialized small windows unroll their rows (the self offset and the lane
 * masks resolve at compile time); larger ones would only grow the code. */
#if defined(NG_WINDOW_X)
#define ROW_UNROLL _Pragma("unroll")
#else
#define ROW_UNROLL
#endif

/* The largest x radius the kernel sees (the host's cap when generic). */
#ifdef NG_WINDOW_X
#define ROW_RADIUS_CAP NG_WINDOW_X
#else
#define ROW_RADIUS_CAP NGRIDI_ROW_MAX_RADIUS
#endif

/* The vector (x, y, z)[j .. j + lanes) - (ox, oy, oz): dims_mask(q - p) of
 * cl/physics.cl, lane for lane (z is 0 in 2D). */
inline void row_difference(__global const float *x, __global const float *y,
                           __global const float *z, int j, ROWF ox, ROWF oy, ROWF oz, ROWF *dx,
                           ROWF *dy, ROWF *dz) {
    *dx = ROW_LOAD(x + j) - ox;
    *dy = ROW_LOAD(y + j) - oy;
#if NG_DIMS == 3
    *dz = ROW_LOAD(z + j) - oz;
#else
    *dz = (ROWF)(0.0f);
#endif
}

__kernel void ngrid_gather_rows(__global const float *soa, uint stride, __global float4 *impulse,
                                __global uint *counts, uint lx, uint ly, uint lz, int4 window,
                                ngridi_physics P) {
    uint chunks = (lx + NG_ROW_WIDTH - 1) / NG_ROW_WIDTH;
    uint item = get_global_id(0);
    if (item >= chunks * ly * lz) return;
    int x0 = (int)((item % chunks) * NG_ROW_WIDTH);
    int y = (int)((item / chunks) % ly), z = (int)(item / (chunks * ly));
    /* Signed: window offsets reach before the first cell (into the padding). */
    int first = (y + (int)ly * z) * (int)lx + x0;

    __global const float *px = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_PX * stride;
    __global const float *py = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_PY * stride;
    __global const float *pz = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_PZ * stride;
    __global const float *vx = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_VX * stride;
    __global const float *vy = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_VY * stride;
    __global const float *vz = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_VZ * stride;
    __global const float *pid = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_ID * stride;

    const ROWI lane_x = ROW_LANES + x0;
    ROWU id = ROW_AS_UINT(ROW_LOAD(pid + first));
    ROWI own = lane_x < (int)lx && id < P.particle_count;
    ROWF p_x = ROW_LOAD(px + first), p_y = ROW_LOAD(py + first);
    ROWF v_x = ROW_LOAD(vx + first), v_y = ROW_LOAD(vy + first);
#if NG_DIMS == 3
    ROWF p_z = ROW_LOAD(pz + first), v_z = ROW_LOAD(vz + first);
    const int zr = WINDOW_Z, yr = WINDOW_Y, r = WINDOW_X;
#else
    ROWF p_z = (ROWF)(0.0f), v_z = (ROWF)(0.0f); /* unused: row_difference gives z = 0 */
    const int zr = 0, yr = WINDOW_Y, r = WINDOW_X;
#endif
    const float collide_dist = 2.0f * P.radius, guard = touch_guard(collide_dist, P);
    ROWF sum_x = (ROWF)(0.0f), sum_y = (ROWF)(0.0f), sum_z = (ROWF)(0.0f);
    ROWI touching = (ROWI)(0);
    /* Which lanes have a cell dx along their row: it depends on dx only. */
    ROWI column_ok[2 * ROW_RADIUS_CAP + 1];
    ROW_UNROLL
    for (int dx = -r; dx <= r; dx++)
        column_ok[dx + r] = own && lane_x + dx >= 0 && lane_x + dx < (int)lx;

    for (int dz = -zr; dz <= zr; dz++) {
        if (z + dz < 0 || z + dz >= (int)lz) continue;
        ROW_UNROLL
        for (int dy = -yr; dy <= yr; dy++) {
            if (y + dy < 0 || y + dy >= (int)ly) continue;
            int row_shift = (int)lx * (dy + (int)ly * dz);
            ROW_UNROLL
            for (int dx = -r; dx <= r; dx++) {
                if (dx == 0 && dy == 0 && dz == 0) continue;
                int j = first + row_shift + dx;
                ROWF rx, ry, rz;
                row_difference(px, py, pz, j, p_x, p_y, p_z, &rx, &ry, &rz);
                ROWF d2 = row_dot(rx, ry, rz, rx, ry, rz);
                ROWI near = column_ok[dx + r] && d2 < guard;
                if (!ROW_ANY(near)) continue;
                ROWF ux = (ROWF)(0.0f), uy = (ROWF)(0.0f), uz = (ROWF)(0.0f), depth;
                if (HAS_DAMPING(P) || HAS_SHEAR(P))
                    row_difference(vx, vy, vz, j, v_x, v_y, v_z, &ux, &uy, &uz);
                ROWI hit =
                    lanes_push(rx, ry, rz, d2, near, ux, uy, uz, id, ROW_AS_UINT(ROW_LOAD(pid + j)),
                               collide_dist, &sum_x, &sum_y, &sum_z, &depth, P);
                touching -= hit; /* a true lane is -1 */
            }
        }
    }

    lanes_store(sum_x, sum_y, sum_z, id, touching, impulse + first, counts,
                (uint)min(NG_ROW_WIDTH, (int)lx - x0), P.particle_count);
}
