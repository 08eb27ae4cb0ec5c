/* Sorting the neighborhood grid: every lattice line along one axis is sorted
 * by (coordinate on that axis, id). Lines are addressed by (line, stride):
 * cell k of line g is base + k * stride with
 * base = (g % stride) + (g / stride) * stride * line_len. */

inline uint line_base(uint line, uint line_len, uint stride) {
    return (line % stride) + (line / stride) * stride * line_len;
}

inline float axis_key(float4 p, uint axis) { return axis == 0 ? p.x : (axis == 1 ? p.y : p.z); }

/* (key_a, id_a) > (key_b, id_b): ties break by id, so the order is total. */
inline int key_greater(float key_a, uint id_a, float key_b, uint id_b) {
    return key_a > key_b || (key_a == key_b && id_a > id_b);
}

/* One work-group sorts one whole line with bitonic sort in local memory,
 * moving only (key, id, slot) triples there; the records move once, from
 * the input buffers to the output buffers. */
__kernel void ngrid_sort_lines(__global const float4 *pos_in, __global const float4 *vel_in,
                               __global float4 *pos_out, __global float4 *vel_out, uint axis,
                               uint line_len, uint stride, __local float *keys,
                               __local uint *ids, __local uint *slots) {
    uint base = line_base(get_group_id(0), line_len, stride);
    uint lid = get_local_id(0), lsz = get_local_size(0);
    for (uint i = lid; i < line_len; i += lsz) {
        float4 p = pos_in[base + i * stride];
        keys[i] = axis_key(p, axis);
        ids[i] = record_id(p);
        slots[i] = i;
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    uint half_len = line_len >> 1;
    for (uint k = 2; k <= line_len; k <<= 1) {
        for (uint j = k >> 1; j > 0; j >>= 1) {
            for (uint t = lid; t < half_len; t += lsz) {
                uint a = 2 * j * (t / j) + (t % j), b = a + j;
                int ascending = (a & k) == 0;
                if (key_greater(keys[a], ids[a], keys[b], ids[b]) == ascending) {
                    float key = keys[a];
                    uint id = ids[a], slot = slots[a];
                    keys[a] = keys[b];
                    ids[a] = ids[b];
                    slots[a] = slots[b];
                    keys[b] = key;
                    ids[b] = id;
                    slots[b] = slot;
                }
            }
            barrier(CLK_LOCAL_MEM_FENCE);
        }
    }
    for (uint i = lid; i < line_len; i += lsz) {
        uint from = base + slots[i] * stride, to = base + i * stride;
        pos_out[to] = pos_in[from];
        vel_out[to] = vel_in[from];
    }
}

/* One compare-exchange stage (k, j) of bitonic sort over every line at once,
 * in place: the fallback for lines longer than local memory holds. */
__kernel void ngrid_sort_step(__global float4 *pos, __global float4 *vel, uint axis,
                              uint line_len, uint stride, uint k, uint j, uint pair_count) {
    uint t = get_global_id(0);
    if (t >= pair_count) return;
    uint half_len = line_len >> 1;
    uint line = t / half_len, u = t % half_len;
    uint a = 2 * j * (u / j) + (u % j), b = a + j;
    int ascending = (a & k) == 0;
    uint base = line_base(line, line_len, stride);
    uint ca = base + a * stride, cb = base + b * stride;
    float4 pa = pos[ca], pb = pos[cb];
    if (key_greater(axis_key(pa, axis), record_id(pa), axis_key(pb, axis), record_id(pb)) ==
        ascending) {
        float4 va = vel[ca];
        pos[ca] = pb;
        pos[cb] = pa;
        vel[ca] = vel[cb];
        vel[cb] = va;
    }
}
