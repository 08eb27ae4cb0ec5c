/* Metric reductions: per-particle values, then partial sums or maxima per
 * work-group that the host finishes in double precision. Needs
 * ngrid_shared.h (NGRIDI_VALUE_*, NGRIDI_REDUCE_*) and physics.cl. */

/* One value per record for an energy or a count; sentinels give 0. */
__kernel void ngrid_metric_values(__global const float4 *pos, __global const float4 *vel,
                                  __global float *values, uint records, uint metric,
                                  ngridi_physics P) {
    uint i = get_global_id(0);
    if (i >= records) return;
    float4 p = pos[i], v = dims_mask(vel[i]);
    float value = 0.0f;
    if (record_id(p) < P.particle_count) {
        float4 g = dims_mask((float4)(P.gravity[0], P.gravity[1], P.gravity[2], 0.0f));
        float4 q = dims_mask(p);
        float kinetic = 0.5f * dot_dims(v, v);
        int finite = isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(v.x) &&
                     isfinite(v.y) && isfinite(v.z);
        int inside = q.x >= P.box_min && q.x <= P.box_max && q.y >= P.box_min && q.y <= P.box_max;
#if NG_DIMS == 3
        inside = inside && q.z >= P.box_min && q.z <= P.box_max;
#endif
        switch (metric) {
        case NGRIDI_VALUE_KINETIC: value = kinetic; break;
        case NGRIDI_VALUE_TOTAL: value = kinetic - dot_dims(g, q); break;
        case NGRIDI_VALUE_ESCAPED: value = finite && !inside ? 1.0f : 0.0f; break;
        default: value = finite ? 0.0f : 1.0f;
        }
    }
    values[i] = value;
}

/* Impulses from record order into id order. */
__kernel void ngrid_scatter_by_id(__global const float4 *pos, __global const float4 *impulse,
                                  __global float4 *by_id, uint records, uint particle_count) {
    uint i = get_global_id(0);
    if (i >= records) return;
    uint id = record_id(pos[i]);
    if (id < particle_count) by_id[id] = impulse[i];
}

/* |a - b|^2 and |b|^2 per particle, interleaved (2 values each). */
__kernel void ngrid_force_error_values(__global const float4 *a, __global const float4 *b,
                                       __global float *values, uint particle_count) {
    uint i = get_global_id(0);
    if (i >= particle_count) return;
    float4 d = dims_mask(a[i] - b[i]), r = dims_mask(b[i]);
    values[2 * i] = dot_dims(d, d);
    values[2 * i + 1] = dot_dims(r, r);
}

/* Sum (NGRIDI_REDUCE_SUM) or maximum (NGRIDI_REDUCE_MAX) of `stride`-strided
 * series: partial[g * stride + s] reduces values[s], values[s + stride], ...
 * over work-group g's span.
 * Partial sums of up to a work-group's values stay exact for counts. */
__kernel void ngrid_reduce(__global const float *values, uint count, uint stride, uint op,
                           __global float *partials, __local float *scratch) {
    uint lid = get_local_id(0), lsz = get_local_size(0), group = get_group_id(0);
    uint i = get_global_id(0);
    for (uint s = 0; s < stride; s++) {
        float v = i < count ? values[i * stride + s] : 0.0f;
        scratch[lid] = v;
        barrier(CLK_LOCAL_MEM_FENCE);
        for (uint half_size = lsz >> 1; half_size > 0; half_size >>= 1) {
            if (lid < half_size) {
                float other = scratch[lid + half_size];
                scratch[lid] =
                    op == NGRIDI_REDUCE_SUM ? scratch[lid] + other : max(scratch[lid], other);
            }
            barrier(CLK_LOCAL_MEM_FENCE);
        }
        if (lid == 0) partials[group * stride + s] = scratch[0];
        barrier(CLK_LOCAL_MEM_FENCE);
    }
}

/* Contact counts (id order) as floats, for ngrid_reduce. */
__kernel void ngrid_counts_values(__global const uint *counts, __global float *values,
                                  uint particle_count) {
    uint i = get_global_id(0);
    if (i < particle_count) values[i] = (float)counts[i];
}
