/* NGRID_INTEGRATOR_POSITION: a position-based (XPBD) contact solver on the
 * neighbour sets of any method (src/position.c).
 *
 * 1. List: the method's search, in list mode, records for each record the
 *    partners (record indices, this step's order) that may touch within the
 *    step: apart now by less than 2R + POSITION_MARGIN R plus what the two
 *    can travel in dt (position_may_touch). The test is symmetric in
 *    the pair, so if i lists j then j lists i. At most `cap` partners per
 *    record; the rest are dropped and counted in *overflow.
 * 2. Predict: v += g dt, global damping, speed clamp; x* = x + v dt.
 * 3. Iterate (Jacobi, K times, ping-pong): each record projects its own
 *    listed contacts, XPBD with compliance alpha (alpha~ = alpha / dt^2,
 *    accumulated lambda per list entry, clamped to push only), averages the
 *    corrections over its active contacts with relaxation omega, then the
 *    collider and the walls as constraints. Each record writes only its own
 *    position and lambdas: no atomics. Rigid (alpha 0), two passes, a
 *    split impulse: the solve keeps a pair from closing further than it
 *    began the step (2R at most; position_target), and gives the
 *    velocities; then K more iterations stabilize, pushing what overlap is
 *    left out to 2R, positions only. A solve to 2R would turn last step's
 *    leftover overlap into speed (v = dx/dt), and a pile at rest would
 *    heat up. Compliant, one pass to 2R: its overlap is the spring's.
 * 4. Finalize: v = (x_solve - x) / dt, friction and damping at velocity
 *    level from SHEAR and DAMPING (physical units), wall bounce
 *    (BOUNDARY_DAMPING), and the record moves to x_stable, written to the
 *    state's other pair of buffers (the partners' start positions are read
 *    meanwhile).
 *
 * Needs ngrid_shared.h, physics.cl, window.cl (in_window) and grid.cl
 * (grid_cell, grid_index). */

/* Margin of the list's reach, in R: pairs that end a step this close are
 * listed, so contacts forming between two steps' lists start projected. */
#define POSITION_MARGIN 0.25f

/* The pair's closest approach over the step (rel_pos = pB - pA, rel_vel =
 * vB - vA): rel_pos + t rel_vel dt at the t in [0, 1] nearest 0.
 * Symmetric: negating both gives the same bits. */
inline float4 position_closest(float4 rel_pos, float4 rel_vel, ngridi_physics P) {
    float4 motion = rel_vel * P.time_step;
    float mm = dot_dims(motion, motion);
    float t = mm > 0.0f ? clamp(-dot_dims(rel_pos, motion) / mm, 0.0f, 1.0f) : 0.0f;
    return rel_pos + motion * t;
}

/* Whether the pair, rel_pos apart now, may come within 2R + POSITION_MARGIN
 * R over the step however their paths bend: closer than that plus the
 * distance both can travel (speeds |va| + |vb| times dt). Straight paths
 * alone miss a pair that a wall or a third particle turns toward each
 * other within the step (README, "Design notes": the injection, 0.34 R). */
inline int position_may_touch(float4 rel_pos, float4 va, float4 vb, ngridi_physics P) {
    float travel = (sqrt(dot_dims(va, va)) + sqrt(dot_dims(vb, vb))) * P.time_step;
    float reach = (2.0f + POSITION_MARGIN) * P.radius + travel;
    if (SHAPE(P) == NGRIDI_SHAPE_BOX) return boxes_within(rel_pos, reach);
    return dot_dims(rel_pos, rel_pos) < reach * reach;
}

/* The squared closest approach of records c and j (the list's priority). */
inline float position_key(__global const float4 *pos, __global const float4 *vel, uint c, uint j,
                          ngridi_physics P) {
    float4 closest = position_closest(dims_mask(pos[j] - pos[c]), dims_mask(vel[j] - vel[c]), P);
    return dot_dims(closest, closest);
}

/* Adds partner j of record c when the pair may touch; counts a contact
 * (the search's count: touching now) when it does. A full list keeps the
 * cap nearest approaches: the new partner replaces the farthest listed
 * one if it comes nearer (the first such, so the order is the visit's);
 * either way one partner is dropped and counted. */
inline void position_consider(__global const float4 *pos, __global const float4 *vel, uint c,
                              uint j, float4 p, float4 v, uint cap, __global uint *list, uint *len,
                              uint *touching, __global uint *overflow, ngridi_physics P) {
    float4 q = pos[j];
    if (record_id(q) >= P.particle_count) return;
    float4 rel_pos = dims_mask(q - p), vj = dims_mask(vel[j]);
    if (!position_may_touch(rel_pos, dims_mask(v), vj, P)) return;
    float4 n;
    float dist;
    if (shape_contact(rel_pos, 2.0f * P.radius, record_id(p), record_id(q), &n, &dist, P))
        (*touching)++;
    __global uint *mine = list + (size_t)c * cap;
    if (*len < cap) {
        mine[(*len)++] = j;
        return;
    }
    atomic_inc(overflow);
    uint far = 0;
    float far_key = -1.0f;
    for (uint k = 0; k < cap; k++) {
        float key = position_key(pos, vel, c, mine[k], P);
        if (key > far_key) {
            far_key = key;
            far = k;
        }
    }
    float4 closest = position_closest(rel_pos, vj - dims_mask(v), P);
    if (dot_dims(closest, closest) < far_key) mine[far] = j;
}

/* position_consider for the records first .. end - 1 but c itself: a
 * lattice row of the window, the uniform grid's cells of one row, or all. */
inline void position_consider_range(__global const float4 *pos, __global const float4 *vel, uint c,
                                    uint first, uint end, float4 p, float4 v, uint cap,
                                    __global uint *list, uint *len, uint *touching,
                                    __global uint *overflow, ngridi_physics P) {
    for (uint j = first; j < end; j++)
        if (j != c) position_consider(pos, vel, c, j, p, v, cap, list, len, touching, overflow, P);
}

/* The neighborhood grid's window of cell c, clipped at the lattice border. */
__kernel void ngrid_position_list_window(__global const float4 *pos, __global const float4 *vel,
                                         __global uint *list, __global uint *list_len,
                                         __global uint *counts, __global uint *overflow, uint cap,
                                         uint lx, uint ly, uint lz, int4 window, ngridi_physics P) {
    uint c = get_global_id(0);
    if (c >= lx * ly * lz) return;
    float4 p = pos[c];
    uint id = record_id(p), len = 0, touching = 0;
    if (id < P.particle_count) {
        float4 v = vel[c];
        int cx = (int)(c % lx), cy = (int)((c / lx) % ly), cz = (int)(c / (lx * ly));
        int x0 = max(cx - window.x, 0), x1 = min(cx + window.x, (int)lx - 1);
        int y0 = max(cy - window.y, 0), y1 = min(cy + window.y, (int)ly - 1);
        int z0 = max(cz - window.z, 0), z1 = min(cz + window.z, (int)lz - 1);
        for (int z = z0; z <= z1; z++)
            for (int y = y0; y <= y1; y++) {
                uint row = (uint)(y + (int)ly * z) * lx;
                position_consider_range(pos, vel, c, row + (uint)x0, row + (uint)x1 + 1u, p, v, cap,
                                        list, &len, &touching, overflow, P);
            }
        counts[id] = touching;
    }
    list_len[c] = len;
}

/* The exact completion's lists (src/completion.c) added to the window's:
 * each owner appends its partners beyond the window. */
__kernel void ngrid_position_list_complete(__global const float4 *pos, __global const float4 *vel,
                                           __global uint *list, __global uint *list_len,
                                           __global uint *counts, __global uint *overflow, uint cap,
                                           __global const uint *cell_of,
                                           __global const uint *owners, __global const uint *start,
                                           uint owner_count, __global const uint *partners, uint lx,
                                           uint ly, int4 window, ngridi_physics P) {
    uint k = get_global_id(0);
    if (k >= owner_count) return;
    uint id = owners[k], c = cell_of[id];
    float4 p = pos[c], v = vel[c];
    int cx = (int)(c % lx), cy = (int)((c / lx) % ly), cz = (int)(c / (lx * ly));
    uint len = list_len[c], touching = 0;
    for (uint e = start[k]; e < start[k + 1]; e++) {
        uint j = cell_of[partners[e]];
        int dx = abs((int)(j % lx) - cx), dy = abs((int)((j / lx) % ly) - cy);
        int dz = abs((int)(j / (lx * ly)) - cz);
        if (in_window(dx, dy, dz, window)) continue;
        position_consider(pos, vel, c, j, p, v, cap, list, &len, &touching, overflow, P);
    }
    list_len[c] = len;
    counts[id] += touching;
}

/* The largest speed of the records into *max_speed: one work-group. */
__kernel void ngrid_position_max_speed(__global const float4 *pos, __global const float4 *vel,
                                       __global float *max_speed, uint records,
                                       __local float *partial, ngridi_physics P) {
    uint lid = get_local_id(0), lsz = get_local_size(0);
    float fastest = 0.0f;
    for (uint i = lid; i < records; i += lsz) {
        float4 v = dims_mask(vel[i]);
        if (record_id(pos[i]) < P.particle_count) fastest = fmax(fastest, sqrt(dot_dims(v, v)));
    }
    partial[lid] = fastest;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (lid == 0) {
        for (uint t = 1; t < lsz; t++)
            fastest = fmax(fastest, partial[t]);
        max_speed[0] = fastest;
    }
}

/* Grid cells beyond the 3^d block the list of a fast record reaches. */
#define POSITION_MAX_REACH_CELLS 16

/* The uniform grid's cells around record i (records in cell order): the
 * 3^d block, widened by the cells the pair's motion over the step may
 * cross (its speed plus the fastest record's, from max_speed), so that
 * fast pairs are listed before they meet; at most POSITION_MAX_REACH_CELLS
 * more on each side. */
__kernel void ngrid_position_list_cells(__global const float4 *pos, __global const float4 *vel,
                                        __global uint *list, __global uint *list_len,
                                        __global uint *counts, __global uint *overflow, uint cap,
                                        __global const uint *cell_first,
                                        __global const float *max_speed, uint records,
                                        ngridi_grid G, ngridi_physics P) {
    uint i = get_global_id(0);
    if (i >= records) return;
    float4 p = pos[i];
    uint id = record_id(p), len = 0, touching = 0;
    if (id < P.particle_count) {
        float4 v = vel[i];
        float speed = sqrt(dot_dims(dims_mask(v), dims_mask(v)));
        float reach = ceil((speed + max_speed[0]) * P.time_step * G.inv_cell);
        int extra = 1 + (int)fmin(reach, (float)POSITION_MAX_REACH_CELLS);
        int x0, x1, y0, y1, z0, z1;
        grid_block(p, G, extra, &x0, &x1, &y0, &y1, &z0, &z1);
        for (int z = z0; z <= z1; z++)
            for (int y = y0; y <= y1; y++) {
                uint row = grid_index((int4)(0, y, z, 0), G);
                position_consider_range(pos, vel, i, cell_first[row + (uint)x0],
                                        cell_first[row + (uint)x1 + 1u], p, v, cap, list, &len,
                                        &touching, overflow, P);
            }
        counts[id] = touching;
    }
    list_len[i] = len;
}

/* Brute force: every other record. */
__kernel void ngrid_position_list_all(__global const float4 *pos, __global const float4 *vel,
                                      __global uint *list, __global uint *list_len,
                                      __global uint *counts, __global uint *overflow, uint cap,
                                      uint records, ngridi_physics P) {
    uint i = get_global_id(0);
    if (i >= records) return;
    float4 p = pos[i];
    uint id = record_id(p), len = 0, touching = 0;
    if (id < P.particle_count) {
        float4 v = vel[i];
        position_consider_range(pos, vel, i, 0, records, p, v, cap, list, &len, &touching, overflow,
                                P);
        counts[id] = touching;
    }
    list_len[i] = len;
}

/* Predicted positions from velocities and the external forces; the
 * predicted velocity replaces vel (finalize's wall bounce reads it). */
__kernel void ngrid_position_predict(__global const float4 *pos, __global float4 *vel,
                                     __global float4 *pred, uint cells, ngridi_physics P) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    float4 p = pos[c];
    if (record_id(p) >= P.particle_count) {
        pred[c] = p;
        return;
    }
    float4 v = dims_mask(vel[c]);
    if (HAS_GRAVITY(P)) {
        float4 g = (float4)(P.gravity[0], P.gravity[1], P.gravity[2], 0.0f);
        v += dims_mask(g) * P.time_step;
    }
    if (HAS_GLOBAL_DAMPING(P)) v *= P.global_damping;
    if (HAS_MAX_SPEED(P)) {
        float speed = sqrt(dot_dims(v, v));
        if (speed > P.max_speed) v *= P.max_speed / speed;
    }
    float4 x = p + dims_mask(v) * P.time_step;
    x.w = p.w;
    pred[c] = x;
    vel[c] = v;
}

/* The contact normal and separation of a listed pair at predicted
 * positions (rel = qB - pA): along rel, unless the pair has passed through
 * each other since the step began (rel against rel0, their relative
 * position then): then along rel0, so that it is pushed back, not through. */
inline float position_separation(float4 rel, float4 rel0, uint id_a, uint id_b, float4 *n,
                                 ngridi_physics P) {
    if (SHAPE(P) == NGRIDI_SHAPE_BOX) {
        float dist;
        float4 rel_n = dot_dims(rel, rel0) > 0.0f ? rel : rel0;
        /* Boxes: the axis of least overlap of the (unflipped) offset. */
        shape_contact(rel_n, INFINITY, id_a, id_b, n, &dist, P);
        return dot_dims(rel, *n);
    }
    float d2 = dot_dims(rel, rel);
    if (dot_dims(rel, rel0) > 0.0f && d2 > 0.0f) {
        float d = sqrt(d2);
        *n = rel / d;
        return d;
    }
    float r2 = dot_dims(rel0, rel0);
    *n = r2 > 0.0f ? rel0 / sqrt(r2) : coincident_direction(id_a, id_b);
    return dot_dims(rel, *n);
}

/* The collider and the walls as constraints: projected onto the surface. */
inline float4 position_bounds(float4 x, uint id, ngridi_physics P) {
    if (HAS_COLLIDER(P)) {
        float4 centre = (float4)(P.collider[0], P.collider[1], P.collider[2], 0.0f);
        float4 out = dims_mask(x - centre);
        float reach = P.radius + P.collider[3], d2 = dot_dims(out, out);
        if (d2 < reach * reach) {
            float4 n = d2 > 0.0f ? out / sqrt(d2) : coincident_direction(id, 0xFFFFFFFFu);
            float w = x.w;
            x = centre + n * reach;
            x.w = w;
        }
    }
    if (HAS_WALLS(P)) {
        float hi = P.box_max - P.radius, lo = P.box_min + P.radius;
        /* fmin/fmax also pull a non-finite coordinate back onto a wall. */
        x.x = fmax(fmin(x.x, hi), lo);
        x.y = fmax(fmin(x.y, hi), lo);
#if NG_DIMS == 3
        x.z = fmax(fmin(x.z, hi), lo);
#endif
    }
    return x;
}

/* position_free: a record this close to the collider's surface (squared
 * distance over the squared reach) lies on it. */
#define POSITION_ON_SURFACE 1.0001f
/* The smallest weight of a pair worth projecting: below it both pushes
 * are all but blocked, and 1 / w would blow the free remainder up. */
#define POSITION_MIN_WEIGHT 0.05f

/* Shock propagation (Guendelman et al. 2003; Macklin et al. 2014, "mass
 * scaling" by height): a contact moves the particle higher against gravity
 * more, the lower one less, so a pile's weight reaches the floor in a few
 * iterations instead of a column height's. Record a's share of the pair's
 * correction, times 2 (1 for a level pair, or without gravity): a logistic
 * of their height difference in units of 2R / POSITION_SHOCK; b's is 2
 * minus it, so the pair's corrections still sum to the projection.
 *
 * Only for pairs that rest on their lower particle: the share fades to 1
 * (equal masses) as the lower one's rise over the substep (its predicted
 * velocity against gravity times dt) reaches POSITION_IMPACT R. An
 * impact scaled by height makes the lower particle the heavier, so it
 * keeps its speed and hands it on up: in the injection every fast
 * particle ended moving up at ~2x the injected speed, and the particles it
 * pressed against the ceiling were pushed sideways into one another
 * (measured: README, "Design notes", the injection). */
#ifndef POSITION_SHOCK
#define POSITION_SHOCK 3.0f
#endif
#ifndef POSITION_IMPACT
#define POSITION_IMPACT 0.005f
#endif
inline float position_share(float4 a, float4 b, float4 va, float4 vb, ngridi_physics P) {
    if (!HAS_GRAVITY(P)) return 1.0f;
    float4 g = dims_mask((float4)(P.gravity[0], P.gravity[1], P.gravity[2], 0.0f));
    float4 down = g / sqrt(dot_dims(g, g));
    float up = -dot_dims(dims_mask(a - b), down);                    /* a above b */
    float rise = -dot_dims(up > 0.0f ? vb : va, down) * P.time_step; /* the lower one's */
    float rest = clamp(1.0f - rise / (POSITION_IMPACT * P.radius), 0.0f, 1.0f);
    float scaled = 2.0f / (1.0f + exp(-POSITION_SHOCK * up / (2.0f * P.radius)));
    return 1.0f + (scaled - 1.0f) * rest;
}

/* The share of a unit push d that record y can take: 1 less the squares
 * of d's components into a wall y lies on (or past), and into the
 * collider when y lies on its surface: position_bounds undoes those. */
inline float position_free(float4 y, float4 d, ngridi_physics P) {
    float free = dot_dims(d, d);
    if (HAS_WALLS(P)) {
        float hi = P.box_max - P.radius, lo = P.box_min + P.radius;
        if ((y.x >= hi && d.x > 0.0f) || (y.x <= lo && d.x < 0.0f)) free -= d.x * d.x;
        if ((y.y >= hi && d.y > 0.0f) || (y.y <= lo && d.y < 0.0f)) free -= d.y * d.y;
#if NG_DIMS == 3
        if ((y.z >= hi && d.z > 0.0f) || (y.z <= lo && d.z < 0.0f)) free -= d.z * d.z;
#endif
    }
    if (HAS_COLLIDER(P)) {
        float4 out = dims_mask(y - (float4)(P.collider[0], P.collider[1], P.collider[2], 0.0f));
        float reach = P.radius + P.collider[3], d2 = dot_dims(out, out);
        float into = dot_dims(out, d);
        if (d2 <= reach * reach * POSITION_ON_SURFACE && into < 0.0f) free -= into * into / d2;
    }
    return fmax(free, 0.0f);
}

/* Overlap (in R) the solve holds rather than undoes: what the previous
 * step's iterations left. Deeper overlap is pushed back to it with
 * velocity, as a pile needs to hold its weight up. */
#ifndef POSITION_SLOP
#define POSITION_SLOP 0.025f
#endif

/* The solve's target distance for a pair `start` apart at the step's
 * start: 2R, or as close as it began if that is less than POSITION_SLOP
 * closer. */
inline float position_target(float start, ngridi_physics P) {
    float contact = 2.0f * P.radius;
    return clamp(start, contact - POSITION_SLOP * P.radius, contact);
}

/* One Jacobi iteration: pred_in -> pred_out. compliance_dt2 is alpha / dt^2;
 * omega the relaxation of the averaged correction; to_contact: targets 2R
 * (the stabilizing pass, and a compliant solve, whose overlap is the
 * spring's), else position_target; first: the pass's first iteration (its
 * lambdas start at 0); vel: the predicted velocities (position_share). */
__kernel void ngrid_position_iterate(__global const float4 *pos, __global const float4 *vel,
                                     __global const float4 *pred_in, __global float4 *pred_out,
                                     __global const uint *list, __global const uint *list_len,
                                     __global float *lambda, uint cap, uint cells,
                                     float compliance_dt2, float omega, uint to_contact, uint first,
                                     ngridi_physics P) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    float4 x = pred_in[c];
    uint id = record_id(x);
    if (id >= P.particle_count) {
        pred_out[c] = x;
        return;
    }
    float4 x0 = pos[c], v = vel[c], correction = (float4)(0.0f);
    float contact = 2.0f * P.radius;
    uint active = 0, len = list_len[c];
    for (uint k = 0; k < len; k++) {
        size_t e = (size_t)c * cap + k;
        uint j = list[e];
        float4 q = pred_in[j];
        float4 n, rel0 = dims_mask(pos[j] - x0);
        float d = position_separation(dims_mask(q - x), rel0, id, record_id(q), &n, P);
        float lam = first ? 0.0f : lambda[e];
        float target = to_contact ? contact : position_target(dot_dims(rel0, n), P);
        float violation = d - target; /* C: < 0 closer than the target */
        if (first) lambda[e] = 0.0f;
        if (violation >= 0.0f && lam == 0.0f) continue;
        /* XPBD: dl = (-C - alpha~ lambda) / (w_a + w_b + alpha~), with
         * w_a + w_b = 2 (unit masses) split by height (shock propagation),
         * less the part of each push a wall or the collider blocks: a pair
         * pressed onto one is then separated by the free particle alone,
         * instead of losing the blocked one's share each iteration (under
         * a ceiling the upper one's share is ~1.9 of 2). */
        float share = position_share(x, q, v, vel[j], P);
        float w = share * position_free(x, -n, P) + (2.0f - share) * position_free(q, n, P);
        if (!(w > POSITION_MIN_WEIGHT)) continue;
        float next = fmax(lam + (-violation - compliance_dt2 * lam) / (w + compliance_dt2), 0.0f);
        lambda[e] = next;
        correction -= n * ((next - lam) * share);
        active++;
    }
    /* Averaged and over-relaxed, never beyond the full correction: a lone
     * contact is solved exactly. */
    if (active) x += dims_mask(correction) * fmin(omega / (float)active, 1.0f);
    pred_out[c] = position_bounds(x, id, P);
}

/* Velocities from the solve's position change (pred), friction and
 * damping against the listed partners touching there, the walls' bounce;
 * then the move to the stabilized position. */
__kernel void ngrid_position_finalize(__global const float4 *pos, __global const float4 *vel,
                                      __global float4 *pos_out, __global float4 *vel_out,
                                      __global const float4 *pred, __global const float4 *stable,
                                      __global const uint *list, __global const uint *list_len,
                                      __global uint *sort_flags, uint cap, uint cells,
                                      ngridi_physics P) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    float4 x0 = pos[c];
    uint id = record_id(x0);
    if (id >= P.particle_count) {
        pos_out[c] = x0;
        vel_out[c] = vel[c];
        return;
    }
    float inv_dt = 1.0f / P.time_step;
    float4 x = pred[c], v_pred = vel[c];
    float4 v = dims_mask(x - x0) * inv_dt;
    float4 sum_rel = (float4)(0.0f), sum_tangential = (float4)(0.0f);
    float contact = 2.0f * P.radius * 1.0001f;
    uint len = list_len[c], touching = 0;
    for (uint k = 0; k < len; k++) {
        uint j = list[(size_t)c * cap + k];
        float4 q = pred[j];
        float4 rel = dims_mask(q - x), n;
        float dist;
        if (!shape_contact(rel, contact, id, record_id(q), &n, &dist, P)) continue;
        float4 rel_vel = dims_mask(q - pos[j]) * inv_dt - v;
        sum_rel += rel_vel;
        sum_tangential += rel_vel - dot_dims(rel_vel, n) * n;
        touching++;
    }
    /* As the explicit terms (DAMPING on the relative velocity, SHEAR on its
     * tangential part, times dt), half to each particle of the pair; each
     * contact removes at most its share of the relative motion, so they
     * never reverse it however many contacts there are. */
    if (touching) {
        float share = 1.0f / (float)touching;
        if (HAS_DAMPING(P)) v += sum_rel * (0.5f * fmin(P.damping * P.time_step, share));
        if (HAS_SHEAR(P)) v += sum_tangential * (0.5f * fmin(P.shear * P.time_step, share));
    }
    if (HAS_WALLS(P)) {
        float hi = P.box_max - P.radius, lo = P.box_min + P.radius;
        if (x.x >= hi && v_pred.x > 0.0f) v.x = v_pred.x * P.boundary_damping;
        if (x.x <= lo && v_pred.x < 0.0f) v.x = v_pred.x * P.boundary_damping;
        if (x.y >= hi && v_pred.y > 0.0f) v.y = v_pred.y * P.boundary_damping;
        if (x.y <= lo && v_pred.y < 0.0f) v.y = v_pred.y * P.boundary_damping;
#if NG_DIMS == 3
        if (x.z >= hi && v_pred.z > 0.0f) v.z = v_pred.z * P.boundary_damping;
        if (x.z <= lo && v_pred.z < 0.0f) v.z = v_pred.z * P.boundary_damping;
#endif
    }
    x = stable[c];
    if (TRACKS_MOTION(P)) {
        int changed = x.x != x0.x || x.y != x0.y;
#if NG_DIMS == 3
        changed = changed || x.z != x0.z;
#endif
        if (changed && !sort_flags[2]) sort_flags[2] = 1u;
    }
    x.w = as_float(id);
    v.w = 0.0f;
    pos_out[c] = x;
    vel_out[c] = v;
}
