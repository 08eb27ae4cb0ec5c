/* The uniform grid (the NVIDIA particles sample's spatial hash, exact): a
 * cell of at least 2R per particle, a stable LSD radix sort of (cell, record)
 * in chunks, cell ranges, and the 27-cell (9 in 2D) collide, a row of three
 * cells at a time (on CPUs a vector lane per record, ngrid_hash_collide_lanes).
 * Needs ngrid_shared.h (ngridi_grid), physics.cl, lanes.cl, window.cl and
 * grid.cl. */

/* Cell per record; sentinels get cell_count so they sort last. */
__kernel void ngrid_hash(__global const float4 *pos, __global uint *keys, __global uint *vals,
                         uint records, uint particle_count, ngridi_grid G) {
    uint i = get_global_id(0);
    if (i >= records) return;
    float4 p = pos[i];
    keys[i] = record_id(p) >= particle_count ? G.cell_count : grid_index(grid_cell(p, G), G);
    vals[i] = i;
}

/* Radix pass, step 1: each work-item counts the digits of one chunk into
 * hist[digit * chunk_count + chunk] (digit-major, so one scan orders it). */
__kernel void ngrid_radix_count(__global const uint *keys, __global uint *hist, uint records,
                                uint chunk_len, uint chunk_count, uint shift) {
    uint chunk = get_global_id(0);
    if (chunk >= chunk_count) return;
    uint counts[NGRIDI_RADIX_BINS];
    for (uint b = 0; b < NGRIDI_RADIX_BINS; b++)
        counts[b] = 0;
    uint end = min(records, (chunk + 1) * chunk_len);
    for (uint i = chunk * chunk_len; i < end; i++)
        counts[(keys[i] >> shift) & (NGRIDI_RADIX_BINS - 1)]++;
    for (uint b = 0; b < NGRIDI_RADIX_BINS; b++)
        hist[b * chunk_count + chunk] = counts[b];
}

/* Exclusive prefix sum of count values in one work-group: each work-item
 * scans a contiguous segment, the segment totals are scanned in local
 * memory, then added back. */
__kernel void ngrid_scan(__global uint *values, uint count, __local uint *totals) {
    uint lid = get_local_id(0), lsz = get_local_size(0);
    uint seg = (count + lsz - 1) / lsz;
    uint begin = min(count, lid * seg), end = min(count, begin + seg);
    uint sum = 0;
    for (uint i = begin; i < end; i++) {
        uint v = values[i];
        values[i] = sum;
        sum += v;
    }
    totals[lid] = sum;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (lid == 0) {
        uint run = 0;
        for (uint t = 0; t < lsz; t++) {
            uint v = totals[t];
            totals[t] = run;
            run += v;
        }
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    uint offset = totals[lid];
    for (uint i = begin; i < end; i++)
        values[i] += offset;
}

/* Radix pass, step 2: each chunk scatters its records in order (stable). */
__kernel void ngrid_radix_scatter(__global const uint *keys_in, __global const uint *vals_in,
                                  __global uint *keys_out, __global uint *vals_out,
                                  __global const uint *hist, uint records, uint chunk_len,
                                  uint chunk_count, uint shift) {
    uint chunk = get_global_id(0);
    if (chunk >= chunk_count) return;
    uint next[NGRIDI_RADIX_BINS];
    for (uint b = 0; b < NGRIDI_RADIX_BINS; b++)
        next[b] = hist[b * chunk_count + chunk];
    uint end = min(records, (chunk + 1) * chunk_len);
    for (uint i = chunk * chunk_len; i < end; i++) {
        uint key = keys_in[i];
        uint slot = next[(key >> shift) & (NGRIDI_RADIX_BINS - 1)]++;
        keys_out[slot] = key;
        vals_out[slot] = vals_in[i];
    }
}

/* Records into cell order, so each cell's particles are contiguous. */
__kernel void ngrid_reorder(__global const float4 *pos_in, __global const float4 *vel_in,
                            __global float4 *pos_out, __global float4 *vel_out,
                            __global const uint *order, uint records) {
    uint i = get_global_id(0);
    if (i >= records) return;
    uint from = order[i];
    pos_out[i] = pos_in[from];
    vel_out[i] = vel_in[from];
}

/* cell_first[c] = the first sorted record whose cell is >= c, for every c
 * in [0, cell_count]: cell c holds [cell_first[c], cell_first[c + 1]), and
 * cells in a row of the grid are consecutive, so a run of them is one range.
 * Record i writes the cells between its predecessor's and its own; every
 * entry is written once, so nothing needs clearing. */
__kernel void ngrid_cell_ranges(__global const uint *keys, __global uint *cell_first, uint records,
                                uint cell_count) {
    uint i = get_global_id(0);
    if (i > records) return;
    uint from = i == 0 ? 0u : keys[i - 1] + 1u;
    uint to = i == records ? cell_count : keys[i]; /* sentinels: cell_count */
    for (uint c = from; c <= to; c++)
        cell_first[c] = i;
}

/* The 3x3 (x3) block of grid cells around p's, clipped to the grid. */
inline void cell_block(float4 p, ngridi_grid G, int *x0, int *x1, int *y0, int *y1, int *z0,
                       int *z1) {
    grid_block(p, G, 1, x0, x1, y0, y1, z0, z1);
}

/* Collide against every particle of the 3^d cells around (clamped at the
 * grid border). Also the deepest overlap per particle, for the metrics. */
__kernel void ngrid_hash_collide(__global const float4 *pos, __global const float4 *vel,
                                 __global float4 *impulse, __global uint *counts,
                                 __global float *overlap, __global const uint *cell_first,
                                 uint records, ngridi_grid G, ngridi_physics P) {
    uint i = get_global_id(0);
    if (i >= records) return;
    float4 p = pos[i];
    uint id = record_id(p);
    if (id >= P.particle_count) {
        impulse[i] = (float4)(0.0f);
        overlap[i] = 0.0f;
        return;
    }
    float4 v = vel[i];
    int x0, x1, y0, y1, z0, z1;
    cell_block(p, G, &x0, &x1, &y0, &y1, &z0, &z1);
    float collide_dist = 2.0f * P.radius;
    float4 sum = (float4)(0.0f);
    uint touching = 0;
    float deepest = 0.0f;
    for (int z = z0; z <= z1; z++) {
        for (int y = y0; y <= y1; y++) {
            /* Cells x0..x1 of this row, in the order the cells are sorted. */
            uint row = grid_index((int4)(0, y, z, 0), G);
            uint end = cell_first[row + (uint)x1 + 1u];
            for (uint j = cell_first[row + (uint)x0]; j < end; j++) {
                if (j == i) continue;
                float4 q = pos[j];
                float4 rel_pos = dims_mask(q - p), n;
                float dist;
                if (shape_contact(rel_pos, collide_dist, id, record_id(q), &n, &dist, P)) {
                    sum += pair_push(n, dist, rel_pos, dims_mask(vel[j] - v), collide_dist, P);
                    touching++;
                    deepest = max(deepest, collide_dist - dist);
                }
            }
        }
    }
    sum.w = (float)touching;
    impulse[i] = sum;
    counts[id] = touching;
    overlap[i] = deepest;
}

/* The neighborhood grid's recall check (src/completion.c), on records the
 * uniform grid has put in cell order. Every exact contact, counted both
 * ways, is binned by its per-axis lattice offset (|dx|, |dy|, |dz| in cells
 * between the two particles' lattice cells: cell_of, by id; lattice
 * lx x ly x ...), NGRIDI_CHECK_BINS bins per axis, the last holding the farther
 * ones (bin x + NGRIDI_CHECK_BINS (y + NGRIDI_CHECK_BINS z)). The pairs outside the
 * window that touch, or come within `skin` of touching within `block`
 * grid cells of each other per axis (1: the 3^d block, which holds every
 * contact but not every near pair), are listed both ways as (id,
 * other id, NGRIDI_OFFSET_PACK of the offset, each axis capped) up to
 * `capacity`, their number in found_count[0] even past it. The histogram
 * is counted per work-group in local memory: most contacts fall in a few
 * bins. */
#if NG_DIMS == 3
#define CHECK_HISTOGRAM (NGRIDI_CHECK_BINS * NGRIDI_CHECK_BINS * NGRIDI_CHECK_BINS)
#else
#define CHECK_HISTOGRAM (NGRIDI_CHECK_BINS * NGRIDI_CHECK_BINS)
#endif

inline uint offset_bin(int d) { return (uint)min(d, NGRIDI_CHECK_BINS - 1); }

inline void check_contacts(__global const float4 *pos, __global const uint *cell_first, uint i,
                           ngridi_grid G, ngridi_physics P, __global const uint *cell_of, uint lx,
                           uint ly, int4 window, float skin, int block, __local uint *hist,
                           __global uint *found, __global uint *found_count, uint capacity) {
    float4 p = pos[i];
    uint id = record_id(p);
    if (id >= P.particle_count) return;
    uint own = cell_of[id];
    int ox = (int)(own % lx), oy = (int)((own / lx) % ly), oz = (int)(own / (lx * ly));
    int x0, x1, y0, y1, z0, z1;
    grid_block(p, G, block, &x0, &x1, &y0, &y1, &z0, &z1);
    float collide_dist = 2.0f * P.radius, reach = collide_dist + skin;
    for (int z = z0; z <= z1; z++) {
        for (int y = y0; y <= y1; y++) {
            uint row = grid_index((int4)(0, y, z, 0), G);
            /* Each pair once, from its lower record: the test is symmetric. */
            uint end = cell_first[row + (uint)x1 + 1u];
            for (uint j = max(cell_first[row + (uint)x0], i + 1u); j < end; j++) {
                float4 q = pos[j];
                float4 rel_pos = dims_mask(q - p), n;
                float dist;
                uint other = record_id(q);
                int touch = shape_contact(rel_pos, collide_dist, id, other, &n, &dist, P);
                if (!touch && !within_reach(rel_pos, reach, P)) continue;
                uint at = cell_of[other];
                int dx = abs((int)(at % lx) - ox), dy = abs((int)((at / lx) % ly) - oy);
                int dz = abs((int)(at / (lx * ly)) - oz);
                if (touch)
                    atomic_add(&hist[offset_bin(dx) +
                                     NGRIDI_CHECK_BINS *
                                         (offset_bin(dy) + NGRIDI_CHECK_BINS * offset_bin(dz))],
                               2u);
                if (in_window(dx, dy, dz, window)) continue;
                /* Listed both ways: each owner completes its own impulse. */
                uint slot = atomic_add(found_count, 2u);
                uint offset = NGRIDI_OFFSET_PACK((uint)min(dx, NGRIDI_OFFSET_MAX),
                                                 (uint)min(dy, NGRIDI_OFFSET_MAX),
                                                 (uint)min(dz, NGRIDI_OFFSET_MAX));
                if (slot + 1u < capacity) {
                    found[3 * slot] = id;
                    found[3 * slot + 1] = other;
                    found[3 * slot + 2] = offset;
                    found[3 * slot + 3] = other;
                    found[3 * slot + 4] = id;
                    found[3 * slot + 5] = offset;
                }
            }
        }
    }
}

__kernel void ngrid_hash_check(__global const float4 *pos, __global const uint *cell_first,
                               uint records, ngridi_grid G, ngridi_physics P,
                               __global const uint *cell_of, uint lx, uint ly, int4 window,
                               float skin, int block, __global uint *bins, __global uint *found,
                               __global uint *found_count, uint capacity) {
    __local uint hist[CHECK_HISTOGRAM];
    uint i = get_global_id(0), at = get_local_id(0), group = get_local_size(0);
    for (uint b = at; b < CHECK_HISTOGRAM; b += group)
        hist[b] = 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (i < records)
        check_contacts(pos, cell_first, i, G, P, cell_of, lx, ly, window, skin, block, hist, found,
                       found_count, capacity);
    barrier(CLK_LOCAL_MEM_FENCE);
    for (uint b = at; b < CHECK_HISTOGRAM; b += group)
        if (hist[b]) atomic_add(&bins[b], hist[b]);
}

/* ngrid_hash_collide for CPUs, where its loop stays scalar and its distance
 * test is a branch per candidate: a work-item takes NG_ROW_WIDTH consecutive
 * sorted records, one per vector lane, and walks their rows of cells
 * together, step k testing the k-th record of each lane's range (its
 * records loaded and transposed into lanes). Each lane visits its
 * candidates in the scalar kernel's order and lanes_push repeats its
 * arithmetic: the same bits. Spheres only; boxes use ngrid_hash_collide. */
__kernel void ngrid_hash_collide_lanes(__global const float4 *pos, __global const float4 *vel,
                                       __global float4 *impulse, __global uint *counts,
                                       __global float *overlap, __global const uint *cell_first,
                                       uint records, ngridi_grid G, ngridi_physics P) {
    uint base = get_global_id(0) * NG_ROW_WIDTH;
    if (base >= records) return;
    float4 own_p[NG_ROW_WIDTH], own_v[NG_ROW_WIDTH];
    int4 cell[NG_ROW_WIDTH];
    uint self[NG_ROW_WIDTH];
#pragma unroll
    for (int l = 0; l < NG_ROW_WIDTH; l++) {
        self[l] = min(base + (uint)l, records - 1u); /* lanes past the end: inactive */
        own_p[l] = pos[self[l]];
        own_v[l] = vel[self[l]];
        cell[l] = grid_cell(own_p[l], G);
    }
    ROWU lane_i = LANES_U(self);
    ROWU id = ROW_AS_UINT(LANES_OF(own_p, w));
    ROWI active = (ROW_LANES + (int)base) < (int)records && id < P.particle_count;
    int lane_active[NG_ROW_WIDTH];
    ROW_STORE(active, 0, lane_active);
    ROWF p_x = LANES_OF(own_p, x), p_y = LANES_OF(own_p, y), p_z = LANES_OF(own_p, z);
    ROWF v_x = LANES_OF(own_v, x), v_y = LANES_OF(own_v, y), v_z = LANES_OF(own_v, z);
    const float collide_dist = 2.0f * P.radius, guard = touch_guard(collide_dist, P);
    ROWF sum_x = (ROWF)(0.0f), sum_y = (ROWF)(0.0f), sum_z = (ROWF)(0.0f);
    ROWF deepest = (ROWF)(0.0f);
    ROWI touching = (ROWI)(0);
#if NG_DIMS == 3
    const int zr = 1;
#else
    const int zr = 0;
#endif
    for (int dz = -zr; dz <= zr; dz++) {
        for (int dy = -1; dy <= 1; dy++) {
            /* Each lane's range of sorted records in its row of three cells
             * (empty off the grid, and for sentinels and lanes past the
             * end), as the scalar kernel's clamped loops. */
            uint first[NG_ROW_WIDTH], len[NG_ROW_WIDTH];
            uint most = 0;
#pragma unroll
            for (int l = 0; l < NG_ROW_WIDTH; l++) {
                int y = cell[l].y + dy, z = cell[l].z + dz;
                first[l] = 0;
                len[l] = 0;
                if (lane_active[l] && y >= 0 && y < (int)G.size[1] && z >= 0 &&
                    z < (int)G.size[2]) {
                    int x0 = max(cell[l].x - 1, 0), x1 = min(cell[l].x + 1, (int)G.size[0] - 1);
                    uint row = grid_index((int4)(0, y, z, 0), G);
                    first[l] = cell_first[row + (uint)x0];
                    len[l] = cell_first[row + (uint)x1 + 1u] - first[l];
                }
                most = max(most, len[l]);
            }
            ROWU from = LANES_U(first), count = LANES_U(len);
            for (uint k = 0; k < most; k++) {
                ROWU j = from + k;
                ROWI near = active && k < count && j != lane_i;
                uint at[NG_ROW_WIDTH];
                ROW_STORE(select(lane_i, j, near), 0, at); /* idle lanes read their own */
                float4 q[NG_ROW_WIDTH];
#pragma unroll
                for (int l = 0; l < NG_ROW_WIDTH; l++)
                    q[l] = pos[at[l]];
                ROWF rx = LANES_OF(q, x) - p_x, ry = LANES_OF(q, y) - p_y;
#if NG_DIMS == 3
                ROWF rz = LANES_OF(q, z) - p_z;
#else
                ROWF rz = (ROWF)(0.0f);
#endif
                ROWF d2 = row_dot(rx, ry, rz, rx, ry, rz);
                near = near && d2 < guard;
                if (!ROW_ANY(near)) continue;
                ROWF ux = (ROWF)(0.0f), uy = (ROWF)(0.0f), uz = (ROWF)(0.0f), depth;
                if (HAS_DAMPING(P) || HAS_SHEAR(P)) {
                    float4 u[NG_ROW_WIDTH];
#pragma unroll
                    for (int l = 0; l < NG_ROW_WIDTH; l++)
                        u[l] = vel[at[l]];
                    ux = LANES_OF(u, x) - v_x;
                    uy = LANES_OF(u, y) - v_y;
#if NG_DIMS == 3
                    uz = LANES_OF(u, z) - v_z;
#endif
                }
                ROWI hit =
                    lanes_push(rx, ry, rz, d2, near, ux, uy, uz, id, ROW_AS_UINT(LANES_OF(q, w)),
                               collide_dist, &sum_x, &sum_y, &sum_z, &depth, P);
                deepest = select(deepest, max(deepest, depth), hit);
                touching -= hit; /* a true lane is -1 */
            }
        }
    }
    uint lanes = min((uint)NG_ROW_WIDTH, records - base);
    lanes_store(sum_x, sum_y, sum_z, id, touching, impulse + base, counts, lanes, P.particle_count);
    float lanes_deepest[NG_ROW_WIDTH];
    ROW_STORE(deepest, 0, lanes_deepest);
    for (uint l = 0; l < lanes; l++)
        overlap[base + l] = lanes_deepest[l];
}
