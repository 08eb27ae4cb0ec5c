/* Extended Moore gather: each particle visits the (2r+1)^d - 1 cells around
 * its own in lattice index space, clipped at the lattice border, and sums
 * the contact impulses of those it touches. The window is symmetric, so if i
 * sees j then j sees i and impulses stay pairwise equal and opposite. */

/* Specialized builds fix the radius at compile time so the loops unroll;
 * generic builds (NGRID_PARAM_SPECIALIZE = 0) read it from the argument. */
#ifdef NG_RADIUS
#define WINDOW_RADIUS NG_RADIUS
#else
#define WINDOW_RADIUS radius_cells
#endif

/* The contact terms of the particle in cell c (record p, velocity v) from
 * the record in cell j, if they touch. Sentinels sit at +inf and never do. */
inline void visit(__global const float4 *pos, __global const float4 *vel, uint j, float4 p,
                  float4 v, uint id, float collide_dist, float4 *sum, uint *touching,
                  ngrid_physics P) {
    float4 q = pos[j];
    float4 rel_pos = dims_mask(q - p), n;
    float dist;
    if (shape_contact(rel_pos, collide_dist, id, record_id(q), &n, &dist, P)) {
        *sum += pair_push(n, dist, rel_pos, dims_mask(vel[j] - v), collide_dist, P);
        (*touching)++;
    }
}

__kernel void ngrid_gather(__global const float4 *pos, __global const float4 *vel,
                           __global float4 *impulse, __global uint *counts, uint lx, uint ly,
                           uint lz, int radius_cells, ngrid_physics P) {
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
    float collide_dist = 2.0f * P.radius;
    float4 sum = (float4)(0.0f);
    uint touching = 0;
#if NG_DIMS == 3
    int zr = WINDOW_RADIUS;
#else
    int zr = 0;
#endif
    int r = WINDOW_RADIUS;
    if (cx >= r && cx + r < (int)lx && cy >= r && cy + r < (int)ly && cz >= zr &&
        cz + zr < (int)lz) {
        /* Interior: a fixed window at fixed offsets from c (compile-time when
         * specialized, so the loops unroll and neighbouring work-items read
         * neighbouring records). */
        for (int dz = -zr; dz <= zr; dz++)
            for (int dy = -r; dy <= r; dy++)
                for (int dx = -r; dx <= r; dx++) {
                    if (dx == 0 && dy == 0 && dz == 0) continue;
                    uint j = (uint)((int)c + dx + (int)lx * (dy + (int)ly * dz));
                    visit(pos, vel, j, p, v, id, collide_dist, &sum, &touching, P);
                }
    } else {
        /* Border: the window clipped to the lattice. */
        int x0 = max(cx - r, 0), x1 = min(cx + r, (int)lx - 1);
        int y0 = max(cy - r, 0), y1 = min(cy + r, (int)ly - 1);
        int z0 = max(cz - zr, 0), z1 = min(cz + zr, (int)lz - 1);
        for (int z = z0; z <= z1; z++)
            for (int y = y0; y <= y1; y++) {
                uint row = (uint)(y + (int)ly * z) * lx;
                for (int x = x0; x <= x1; x++) {
                    uint j = row + (uint)x;
                    if (j != c) visit(pos, vel, j, p, v, id, collide_dist, &sum, &touching, P);
                }
            }
    }
    impulse[c] = sum;
    counts[id] = touching;
}
