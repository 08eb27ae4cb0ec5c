/* The step's kernels on the records: staging in and out (id order, dims
 * floats per particle) and the integration after a search. Needs
 * ngrid_shared.h and physics.cl. */

/* Staging (id order, dims floats per particle) -> lattice records. Cell c
 * receives particle c; cells past the count become sentinels. */
__kernel void ngrid_place(__global const float *staged_pos, __global const float *staged_vel,
                          __global float4 *pos, __global float4 *vel, uint cells,
                          uint particle_count, uint has_vel) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    if (c >= particle_count) {
        pos[c] = (float4)(INFINITY, INFINITY, INFINITY, as_float(c));
        vel[c] = (float4)(0.0f);
        return;
    }
    float4 p = (float4)(0.0f), v = (float4)(0.0f);
    p.x = staged_pos[c * NG_DIMS];
    p.y = staged_pos[c * NG_DIMS + 1];
#if NG_DIMS == 3
    p.z = staged_pos[c * NG_DIMS + 2];
#endif
    if (has_vel) {
        v.x = staged_vel[c * NG_DIMS];
        v.y = staged_vel[c * NG_DIMS + 1];
#if NG_DIMS == 3
        v.z = staged_vel[c * NG_DIMS + 2];
#endif
    }
    p.w = as_float(c);
    pos[c] = p;
    vel[c] = v;
}

/* Lattice records -> staging in id order. */
__kernel void ngrid_extract(__global const float4 *pos, __global const float4 *vel,
                            __global float *staged_pos, __global float *staged_vel, uint cells,
                            uint particle_count) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    float4 p = pos[c], v = vel[c];
    uint id = record_id(p);
    if (id >= particle_count) return;
    staged_pos[id * NG_DIMS] = p.x;
    staged_pos[id * NG_DIMS + 1] = p.y;
    staged_vel[id * NG_DIMS] = v.x;
    staged_vel[id * NG_DIMS + 1] = v.y;
#if NG_DIMS == 3
    staged_pos[id * NG_DIMS + 2] = p.z;
    staged_vel[id * NG_DIMS + 2] = v.z;
#endif
}

/* Integration over the records: pushes from the gather, velocity from before it. */
__kernel void ngrid_integrate(__global float4 *pos, __global float4 *vel,
                              __global const float4 *push, __global uint *sort_flags, uint cells,
                              ngridi_physics P) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    float4 p = pos[c];
    uint id = record_id(p);
    if (id >= P.particle_count) return;
    float4 v;
    integrate_particle(&p, &v, vel[c], push[c], id, P, sort_flags + NGRIDI_SORT_FLAG_MOVED);
    pos[c] = p;
    vel[c] = v;
}
