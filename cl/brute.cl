/* Brute force: every pair. Needs ngrid_shared.h and physics.cl. */

/* All pairs, tiled through local memory: the O(n^2) reference. */
__kernel void ngrid_brute_collide(__global const float4 *pos, __global const float4 *vel,
                                  __global float4 *impulse, __global uint *counts,
                                  __global float *overlap, uint records, ngridi_physics P,
                                  __local float4 *tile) {
    uint i = get_global_id(0), lid = get_local_id(0), lsz = get_local_size(0);
    /* The last group may reach past the records (a lattice of any shape):
     * those work-items only help load tiles, as sentinels. */
    int inside = i < records;
    float4 p = inside ? pos[i] : (float4)(INFINITY, INFINITY, INFINITY, as_float(0xFFFFFFFFu));
    uint id = record_id(p);
    int active = inside && id < P.particle_count;
    float4 v = inside ? vel[i] : (float4)(0.0f);
    float collide_dist = 2.0f * P.radius;
    float4 sum = (float4)(0.0f);
    uint touching = 0;
    float deepest = 0.0f;
    for (uint base = 0; base < records; base += lsz) {
        tile[lid] = base + lid < records
                        ? pos[base + lid]
                        : (float4)(INFINITY, INFINITY, INFINITY, as_float(0xFFFFFFFFu));
        barrier(CLK_LOCAL_MEM_FENCE);
        for (uint t = 0; t < lsz && base + t < records; t++) {
            float4 q = tile[t];
            float4 rel_pos = dims_mask(q - p), n;
            float dist;
            if (active && base + t != i &&
                shape_contact(rel_pos, collide_dist, id, record_id(q), &n, &dist, P)) {
                sum += pair_push(n, dist, rel_pos, dims_mask(vel[base + t] - v), collide_dist, P);
                touching++;
                deepest = max(deepest, collide_dist - dist);
            }
        }
        barrier(CLK_LOCAL_MEM_FENCE);
    }
    if (!inside) return;
    sum.w = (float)touching;
    impulse[i] = active ? sum : (float4)(0.0f);
    overlap[i] = deepest;
    if (active) counts[id] = touching;
}
