/* Sorting the neighborhood grid: every lattice line along one axis is sorted
 * by (coordinate on that axis, id). Sorting one axis can break another's
 * order, so a fully sorted state takes rounds of x, y(, z) passes until none
 * changes anything (*changed stays 0); a step runs one round, as the paper.
 * Lines are addressed by (line, stride): cell k of line g is
 * base + k * stride with base = (g % stride) + (g / stride) * stride * line_len.
 * Needs ngrid_shared.h (NGRIDI_SORT_FLAG_*) and physics.cl (record_id). */

inline uint line_base(uint line, uint line_len, uint stride) {
    return (line % stride) + (line / stride) * stride * line_len;
}

/* (coordinate, id) as one integer whose unsigned order is the lexicographic
 * order: the float's bits made monotonic (with -0 as +0), then the id. */
inline ulong sort_key(float4 p, uint axis) {
    float f = (axis == 0 ? p.x : (axis == 1 ? p.y : p.z)) + 0.0f;
    uint u = as_uint(f);
    u ^= (u >> 31) ? 0xFFFFFFFFu : 0x80000000u;
    return ((ulong)u << 32) | record_id(p);
}

/* Lines of any length sort with the bitonic network of the next power of
 * two in its form where every comparator puts the smaller key first: stage
 * k opens with the mirrored pairs (i, k - 1 - i) of each block of k, then
 * the half-cleaners (a, a + j). Cells past the line's end would hold keys
 * above all others and never move, so their comparators are skipped. */
inline uint padded_length(uint line_len) {
    uint p = 1;
    while (p < line_len)
        p <<= 1;
    return p;
}

inline void bitonic_pair(uint t, uint k, uint j, uint *a, uint *b) {
    if (j == k >> 1) {
        uint block = t / j, i = t % j;
        *a = block * k + i;
        *b = block * k + k - 1 - i;
    } else {
        *a = 2 * j * (t / j) + (t % j);
        *b = *a + j;
    }
}

/* Lines already in order are the common case from one step to the next:
 * both kernels below test that first and then write nothing, so sort work
 * goes only where the order broke. A line out of order is sorted completely
 * with bitonic sort on (key, slot) pairs in local memory, its records staged
 * there too and written back in place in their new order. */

/* A work-group per line, a work-item per compare-exchange (longer lines
 * loop). Suits GPUs. */
__kernel void ngrid_sort_lines(__global float4 *pos, __global float4 *vel, uint axis, uint line_len,
                               uint stride, __global uint *changed, __local ulong *keys,
                               __local uint *slots, __local float4 *stage_pos,
                               __local float4 *stage_vel, __local uint *unsorted) {
    uint base = line_base(get_group_id(0), line_len, stride);
    uint lid = get_local_id(0), lsz = get_local_size(0);
    if (lid == 0) *unsorted = 0u;
    for (uint i = lid; i < line_len; i += lsz) {
        keys[i] = sort_key(pos[base + i * stride], axis);
        slots[i] = i;
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    for (uint i = lid; i + 1 < line_len; i += lsz)
        if (keys[i] > keys[i + 1]) *unsorted = 1u;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (!*unsorted) return; /* uniform over the group */
    if (lid == 0) *changed = 1u;
    for (uint i = lid; i < line_len; i += lsz) {
        stage_pos[i] = pos[base + i * stride];
        stage_vel[i] = vel[base + i * stride];
    }
    uint half_len = padded_length(line_len) >> 1;
    for (uint k = 2; k <= 2 * half_len; k <<= 1) {
        for (uint j = k >> 1; j > 0; j >>= 1) {
            for (uint t = lid; t < half_len; t += lsz) {
                uint a, b;
                bitonic_pair(t, k, j, &a, &b);
                if (b >= line_len) continue;
                ulong ka = keys[a], kb = keys[b];
                uint sa = slots[a], sb = slots[b];
                int swap = ka > kb;
                keys[a] = swap ? kb : ka;
                keys[b] = swap ? ka : kb;
                slots[a] = swap ? sb : sa;
                slots[b] = swap ? sa : sb;
            }
            barrier(CLK_LOCAL_MEM_FENCE);
        }
    }
    for (uint i = lid; i < line_len; i += lsz) {
        pos[base + i * stride] = stage_pos[slots[i]];
        vel[base + i * stride] = stage_vel[slots[i]];
    }
}

/* A work-item per line, each owning a strided slice of local memory
 * (element i of lane l at i * lanes + l), no barriers: each line skips or
 * sorts on its own. Suits CPUs. */
__kernel void ngrid_sort_lines_serial(__global float4 *pos, __global float4 *vel, uint axis,
                                      uint line_len, uint stride, __global uint *changed,
                                      __local ulong *keys, __local uint *slots,
                                      __local float4 *stage_pos, __local float4 *stage_vel,
                                      uint line_count) {
    /* The last group may reach past the lines (any lattice shape). */
    if (get_global_id(0) >= line_count) return;
    uint lanes = get_local_size(0), lane = get_local_id(0);
    __local ulong *key = keys + lane;
    __local uint *slot = slots + lane;
    uint base = line_base(get_global_id(0), line_len, stride);
    int unsorted = 0;
    ulong previous = 0;
    for (uint i = 0; i < line_len; i++) {
        ulong k = sort_key(pos[base + i * stride], axis);
        unsorted |= i > 0 && k < previous;
        previous = k;
        key[i * lanes] = k;
        slot[i * lanes] = i;
    }
    if (!unsorted) return;
    *changed = 1u;
    __local float4 *staged_pos = stage_pos + lane, *staged_vel = stage_vel + lane;
    for (uint i = 0; i < line_len; i++) {
        staged_pos[i * lanes] = pos[base + i * stride];
        staged_vel[i * lanes] = vel[base + i * stride];
    }
    uint half_len = padded_length(line_len) >> 1;
    for (uint k = 2; k <= 2 * half_len; k <<= 1) {
        for (uint j = k >> 1; j > 0; j >>= 1) {
            for (uint t = 0; t < half_len; t++) {
                uint a, b;
                bitonic_pair(t, k, j, &a, &b);
                if (b >= line_len) continue;
                ulong ka = key[a * lanes], kb = key[b * lanes];
                if (ka > kb) {
                    key[a * lanes] = kb;
                    key[b * lanes] = ka;
                    uint s = slot[a * lanes];
                    slot[a * lanes] = slot[b * lanes];
                    slot[b * lanes] = s;
                }
            }
        }
    }
    for (uint i = 0; i < line_len; i++) {
        uint from = slot[i * lanes] * lanes;
        pos[base + i * stride] = staged_pos[from];
        vel[base + i * stride] = staged_vel[from];
    }
}

/* One compare-exchange stage (k, j) of bitonic sort over every line at once,
 * in place: the fallback for lines longer than local memory holds.
 * pair_count is lines * padded_length(line_len) / 2. */
__kernel void ngrid_sort_step(__global float4 *pos, __global float4 *vel, uint axis, uint line_len,
                              uint stride, uint k, uint j, uint pair_count,
                              __global uint *changed) {
    uint t = get_global_id(0);
    if (t >= pair_count) return;
    uint half_len = padded_length(line_len) >> 1;
    uint line = t / half_len, a, b;
    bitonic_pair(t % half_len, k, j, &a, &b);
    if (b >= line_len) return;
    uint base = line_base(line, line_len, stride);
    uint ca = base + a * stride, cb = base + b * stride;
    float4 pa = pos[ca], pb = pos[cb];
    if (sort_key(pa, axis) > sort_key(pb, axis)) {
        float4 va = vel[ca];
        *changed = 1u;
        pos[ca] = pb;
        pos[cb] = pa;
        vel[ca] = vel[cb];
        vel[cb] = va;
    }
}

/* The incremental sort: `passes` odd-even transposition passes (even pairs,
 * then odd pairs) over each line, a work-item per line, swapping records in
 * place. The DIRTY flag says whether the lattice may be out of order (a pass
 * swapped something, or a particle moved, since the last clean pass); when
 * it is not, the kernel does no work. SWAPPED collects swaps. */
__kernel void ngrid_oddeven_lines(__global float4 *pos, __global float4 *vel, uint axis,
                                  uint line_len, uint stride, uint line_count, uint passes,
                                  __global uint *flags) {
    uint line = get_global_id(0);
    if (line >= line_count || !flags[NGRIDI_SORT_FLAG_DIRTY]) return;
    uint base = line_base(line, line_len, stride);
    int any = 0;
    for (uint pass = 0; pass < passes; pass++) {
        for (uint parity = 0; parity < 2; parity++) {
            for (uint a = parity; a + 1 < line_len; a += 2) {
                uint ca = base + a * stride, cb = ca + stride;
                float4 pa = pos[ca], pb = pos[cb];
                if (sort_key(pa, axis) > sort_key(pb, axis)) {
                    float4 va = vel[ca];
                    pos[ca] = pb;
                    pos[cb] = pa;
                    vel[ca] = vel[cb];
                    vel[cb] = va;
                    any = 1;
                }
            }
        }
    }
    if (any && !flags[NGRIDI_SORT_FLAG_SWAPPED]) flags[NGRIDI_SORT_FLAG_SWAPPED] = 1u;
}

/* Before a step's incremental passes: the lattice may be out of order if the
 * last passes swapped anything or a particle has moved since (SWAPPED,
 * MOVED, the latter set by the integration); DIRTY carries that to the
 * passes, and the others restart. */
__kernel void ngrid_sort_flags_begin(__global uint *flags) {
    if (get_global_id(0) != 0) return;
    flags[NGRIDI_SORT_FLAG_DIRTY] = flags[NGRIDI_SORT_FLAG_SWAPPED] | flags[NGRIDI_SORT_FLAG_MOVED];
    flags[NGRIDI_SORT_FLAG_SWAPPED] = 0u;
    flags[NGRIDI_SORT_FLAG_MOVED] = 0u;
}
