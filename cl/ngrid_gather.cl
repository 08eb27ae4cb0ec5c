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
    int x0 = max(cx - WINDOW_RADIUS, 0), x1 = min(cx + WINDOW_RADIUS, (int)lx - 1);
    int y0 = max(cy - WINDOW_RADIUS, 0), y1 = min(cy + WINDOW_RADIUS, (int)ly - 1);
#if NG_DIMS == 3
    int z0 = max(cz - WINDOW_RADIUS, 0), z1 = min(cz + WINDOW_RADIUS, (int)lz - 1);
#else
    int z0 = cz, z1 = cz;
#endif
    float collide_dist = 2.0f * P.radius;
    float4 sum = (float4)(0.0f);
    uint touching = 0;
    for (int z = z0; z <= z1; z++) {
        for (int y = y0; y <= y1; y++) {
            uint row = (uint)(y + (int)ly * z) * lx;
            for (int x = x0; x <= x1; x++) {
                uint j = row + (uint)x;
                if (j == c) continue;
                float4 q = pos[j];
                uint other = record_id(q);
                if (other >= P.particle_count) continue;
                float4 rel_pos = dims_mask(q - p), n;
                float dist;
                if (shape_contact(rel_pos, collide_dist, id, other, &n, &dist, P)) {
                    sum += pair_push(n, dist, rel_pos, dims_mask(vel[j] - v), collide_dist, P);
                    touching++;
                }
            }
        }
    }
    impulse[c] = sum;
    counts[id] = touching;
}
