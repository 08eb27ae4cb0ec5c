/* Extended Moore gather: each particle visits the cells within its window
 * around its own in lattice index space (radius rx, ry, rz per axis: the
 * (2rx+1)(2ry+1)(2rz+1) - 1 cells of the box), clipped at the lattice
 * border, and sums the contact impulses of those it touches. The window is
 * symmetric, so if i sees j then j sees i and impulses stay pairwise equal
 * and opposite. Needs ngrid_shared.h, physics.cl and window.cl; the row
 * gather (ngrid_gather_rows.cl) follows it, with lanes.cl before. */

/* The window's radius per axis, from the int4 argument `window` (z is 0 in
 * 2D); specialized builds of small windows fix it at compile time
 * (NG_WINDOW_X, _Y, _Z from the host) so the loops unroll. */
#ifdef NG_WINDOW_X
#define WINDOW_X NG_WINDOW_X
#define WINDOW_Y NG_WINDOW_Y
#define WINDOW_Z NG_WINDOW_Z
#else
#define WINDOW_X window.x
#define WINDOW_Y window.y
#define WINDOW_Z window.z
#endif

/* The contact terms of the particle in cell c (record p, velocity v) from
 * the record in cell j, if they touch. Sentinels sit at +inf and never do. */
inline void visit(__global const float4 *pos, __global const float4 *vel, uint j, float4 p,
                  float4 v, uint id, float collide_dist, float4 *sum, uint *touching,
                  ngridi_physics P) {
    float4 q = pos[j];
    float4 rel_pos = dims_mask(q - p), n;
    float dist;
    if (shape_contact(rel_pos, collide_dist, id, record_id(q), &n, &dist, P)) {
        *sum += pair_push(n, dist, rel_pos, dims_mask(vel[j] - v), collide_dist, P);
        (*touching)++;
    }
}

/* The structure-of-arrays copy of the lattice the vector paths read: the
 * NGRIDI_SOA_* arrays, each `stride` floats with NGRIDI_ROW_PAD cells of +inf
 * before and after, so vector loads that reach past a row's or the
 * lattice's ends stay inside. */
__kernel void ngrid_pack(__global const float4 *pos, __global const float4 *vel,
                         __global float *soa, uint stride, uint cells) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    float4 p = pos[c], v = vel[c];
    __global float *at = soa + NGRIDI_ROW_PAD + c;
    at[NGRIDI_SOA_PX * stride] = p.x;
    at[NGRIDI_SOA_PY * stride] = p.y;
    at[NGRIDI_SOA_VX * stride] = v.x;
    at[NGRIDI_SOA_VY * stride] = v.y;
#if NG_DIMS == 3
    at[NGRIDI_SOA_PZ * stride] = p.z;
    at[NGRIDI_SOA_VZ * stride] = v.z;
#endif
    at[NGRIDI_SOA_ID * stride] = p.w;
}

/* Cells row + x .. row + x_end of one lattice row, eight at a time: a
 * vector test of the squared distances picks the few that may touch; only
 * those get the exact narrow phase, in increasing x. */
inline void visit_row(__global const float4 *pos, __global const float4 *vel,
                      __global const float *px, __global const float *py, __global const float *pz,
                      uint row, int x, int x_end, uint c, float4 p, float4 v, uint id,
                      float collide_dist, float guard, float4 *sum, uint *touching,
                      ngridi_physics P) {
    const int8 lane = (int8)(0, 1, 2, 3, 4, 5, 6, 7);
    for (; x <= x_end; x += 8) {
        uint first = row + (uint)x;
        float8 dx = vload8(0, px + first) - p.x;
        float8 dy = vload8(0, py + first) - p.y;
        float8 d2 = dx * dx + dy * dy;
#if NG_DIMS == 3
        float8 dz = vload8(0, pz + first) - p.z;
        d2 = d2 + dz * dz;
#endif
        int8 near = d2 < guard && (lane + x) <= x_end;
        if (!any(near)) continue;
        int hits[8];
        vstore8(near, 0, hits);
        for (int l = 0; l < 8; l++) {
            uint j = first + (uint)l;
            if (hits[l] && j != c) visit(pos, vel, j, p, v, id, collide_dist, sum, touching, P);
        }
    }
}

__kernel void ngrid_gather(__global const float4 *pos, __global const float4 *vel,
                           __global const float *soa, uint stride, __global float4 *impulse,
                           __global uint *counts, uint lx, uint ly, uint lz, int4 window,
                           ngridi_physics P) {
    uint c = get_global_id(0);
    if (c >= lx * ly * lz) return;
    float4 p = pos[c];
    uint id = record_id(p);
    if (id >= P.particle_count) {
        impulse[c] = (float4)(0.0f);
        return;
    }
    float4 v = vel[c];
    int cx = (int)(c % lx), cy = (int)((c / lx) % ly), cz = (int)(c / (lx * ly));
    int r = WINDOW_X, yr = WINDOW_Y;
#if NG_DIMS == 3
    int zr = WINDOW_Z;
#else
    int zr = 0;
#endif
    float collide_dist = 2.0f * P.radius;
    float4 sum = (float4)(0.0f);
    uint touching = 0;
    int x0 = max(cx - r, 0), x1 = min(cx + r, (int)lx - 1);
    int y0 = max(cy - yr, 0), y1 = min(cy + yr, (int)ly - 1);
    int z0 = max(cz - zr, 0), z1 = min(cz + zr, (int)lz - 1);
    /* Every path visits the same cells in the same order: the same bits. */
    if (r >= NGRIDI_ROW_PREFILTER_RADIUS) {
        float guard = touch_guard(collide_dist, P);
        __global const float *px = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_PX * stride;
        __global const float *py = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_PY * stride;
        __global const float *pz = soa + NGRIDI_ROW_PAD + NGRIDI_SOA_PZ * stride;
        for (int z = z0; z <= z1; z++)
            for (int y = y0; y <= y1; y++)
                visit_row(pos, vel, px, py, pz, (uint)(y + (int)ly * z) * lx, x0, x1, c, p, v, id,
                          collide_dist, guard, &sum, &touching, P);
    } else if (cx >= r && cx + r < (int)lx && cy >= yr && cy + yr < (int)ly && cz >= zr &&
               cz + zr < (int)lz) {
        /* Interior: a fixed window at fixed offsets from c (compile-time when
         * specialized, so the loops unroll). */
        for (int dz = -zr; dz <= zr; dz++)
            for (int dy = -yr; dy <= yr; dy++)
                for (int dx = -r; dx <= r; dx++) {
                    if (dx == 0 && dy == 0 && dz == 0) continue;
                    uint j = (uint)((int)c + dx + (int)lx * (dy + (int)ly * dz));
                    visit(pos, vel, j, p, v, id, collide_dist, &sum, &touching, P);
                }
    } else {
        /* Border: the window clipped to the lattice. */
        for (int z = z0; z <= z1; z++)
            for (int y = y0; y <= y1; y++) {
                uint row = (uint)(y + (int)ly * z) * lx;
                for (int x = x0; x <= x1; x++) {
                    uint j = row + (uint)x;
                    if (j != c) visit(pos, vel, j, p, v, id, collide_dist, &sum, &touching, P);
                }
            }
    }
    sum.w = (float)touching;
    impulse[c] = sum;
    counts[id] = touching;
}

/* Exact completion (src/completion.c): each particle's cell, by id, so that
 * the completion finds the records of the ids it lists. */
__kernel void ngrid_cell_of(__global const float4 *pos, __global uint *cell_of, uint cells,
                            uint particle_count) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    uint id = record_id(pos[c]);
    if (id < particle_count) cell_of[id] = c;
}

/* The contacts the last recall check found at or beyond the window's edge,
 * listed by id: owner k's partners are partners[start[k] .. start[k + 1]).
 * Each owner adds, to its own impulse and count, those that lie beyond the
 * window now (the gather has the others), so nothing is counted twice; the
 * lists hold both directions of each pair, so impulses stay equal and
 * opposite. */
__kernel void ngrid_complete(__global const float4 *pos, __global const float4 *vel,
                             __global float4 *impulse, __global uint *counts,
                             __global const uint *cell_of, __global const uint *owners,
                             __global const uint *start, uint owner_count,
                             __global const uint *partners, uint lx, uint ly, int4 window,
                             ngridi_physics P) {
    uint k = get_global_id(0);
    if (k >= owner_count) return;
    uint id = owners[k], c = cell_of[id];
    float4 p = pos[c], v = vel[c];
    int cx = (int)(c % lx), cy = (int)((c / lx) % ly), cz = (int)(c / (lx * ly));
    float collide_dist = 2.0f * P.radius;
    float4 sum = (float4)(0.0f);
    uint touching = 0;
    for (uint e = start[k]; e < start[k + 1]; e++) {
        uint j = cell_of[partners[e]];
        int dx = abs((int)(j % lx) - cx), dy = abs((int)((j / lx) % ly) - cy);
        int dz = abs((int)(j / (lx * ly)) - cz);
        if (in_window(dx, dy, dz, window)) continue;
        visit(pos, vel, j, p, v, id, collide_dist, &sum, &touching, P);
    }
    sum.w = (float)touching;
    impulse[c] += sum;
    counts[id] += touching;
}
