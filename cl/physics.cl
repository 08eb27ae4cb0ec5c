/* Shared by every kernel file: the particle record, the DEM contact force,
 * the collider, the integrator and the walls (the NVIDIA particles sample's
 * physics). Prepended to the other sources; build options set NG_DIMS and
 * NG_RADIUS. */

/* Bitwise-reproducible arithmetic: no fused multiply-add contraction. */
#pragma OPENCL FP_CONTRACT OFF

#ifndef NG_DIMS
#error "NG_DIMS must be defined (2 or 3)"
#endif

/* Mirrors ngridi_physics in src/internal.h: only 4-byte members. */
typedef struct ngrid_physics {
    float time_step;
    float radius;
    float spring;
    float damping;
    float shear;
    float attraction;
    float boundary_damping;
    float global_damping;
    float gravity[4];
    float collider[4]; /* x, y, z, radius */
    float box_min;
    float box_max;
    float max_speed;
    uint particle_count;
} ngrid_physics;

/* A record's w component holds the particle id's bits; ids past the particle
 * count mark the lattice's empty cells (sentinels). */
inline uint record_id(float4 pos) { return as_uint(pos.w); }

inline float4 dims_mask(float4 v) {
#if NG_DIMS == 2
    v.z = 0.0f;
#endif
    v.w = 0.0f;
    return v;
}

inline float dot_dims(float4 a, float4 b) {
#if NG_DIMS == 2
    return a.x * b.x + a.y * b.y;
#else
    return a.x * b.x + a.y * b.y + a.z * b.z;
#endif
}

/* A deterministic unit direction for coincident particles, antisymmetric in
 * the pair so the two impulses stay equal and opposite. */
inline float4 coincident_direction(uint id_a, uint id_b) {
    uint lo = min(id_a, id_b), hi = max(id_a, id_b);
    uint h = lo * 0x9E3779B1u ^ (hi + 0x7F4A7C15u) * 0x85EBCA77u;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    float4 d = (float4)((float)(h & 1023u) - 511.5f, (float)((h >> 10) & 1023u) - 511.5f,
                        (float)((h >> 20) & 1023u) - 511.5f, 0.0f);
    d = dims_mask(d);
    d = d / sqrt(dot_dims(d, d));
    return id_a < id_b ? d : -d;
}

/* The sample's collideSpheres for two touching particles: the impulse on A
 * from B (rel_pos = pB - pA at distance dist, rel_vel = vB - vA) from the
 * DEM spring, damping, shear and attraction terms. */
inline float4 pair_impulse(float4 rel_pos, float dist, float4 rel_vel, float collide_dist,
                           float attraction, uint id_a, uint id_b, ngrid_physics P) {
    float4 n = dist > 0.0f ? rel_pos / dist : coincident_direction(id_a, id_b);
    float4 tan_vel = rel_vel - dot_dims(rel_vel, n) * n;
    float4 f = -P.spring * (collide_dist - dist) * n;
    f += P.damping * rel_vel;
    f += P.shear * tan_vel;
    f += attraction * rel_pos;
    return f;
}

/* One particle's step after the gather: collider, gravity, damping, the
 * sample's explicit Euler, the speed clamp and the walls. */
inline void integrate_particle(float4 *pos, float4 *vel, float4 vel_before, float4 impulse,
                               uint id, ngrid_physics P) {
    float4 p = *pos, v = dims_mask(vel_before + impulse);
    float4 collider = (float4)(P.collider[0], P.collider[1], P.collider[2], 0.0f);
    float4 to_collider = dims_mask(collider - p);
    float collider_dist = sqrt(dot_dims(to_collider, to_collider));
    float reach = P.radius + P.collider[3];
    if (collider_dist < reach)
        v += pair_impulse(to_collider, collider_dist, dims_mask(-vel_before), reach,
                          P.attraction, id, 0xFFFFFFFFu, P);
    float4 g = (float4)(P.gravity[0], P.gravity[1], P.gravity[2], 0.0f);
    v += dims_mask(g) * P.time_step;
    v *= P.global_damping;
    if (P.max_speed > 0.0f) {
        float speed = sqrt(dot_dims(v, v));
        if (speed > P.max_speed) v *= P.max_speed / speed;
    }
    p += dims_mask(v) * P.time_step;
    float hi = P.box_max - P.radius, lo = P.box_min + P.radius;
    if (p.x > hi) { p.x = hi; v.x *= P.boundary_damping; }
    if (p.x < lo) { p.x = lo; v.x *= P.boundary_damping; }
    if (p.y > hi) { p.y = hi; v.y *= P.boundary_damping; }
    if (p.y < lo) { p.y = lo; v.y *= P.boundary_damping; }
#if NG_DIMS == 3
    if (p.z > hi) { p.z = hi; v.z *= P.boundary_damping; }
    if (p.z < lo) { p.z = lo; v.z *= P.boundary_damping; }
#endif
    p.w = as_float(id);
    v.w = 0.0f;
    *pos = p;
    *vel = v;
}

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

/* Integration over the lattice: impulse from the gather, velocity from before it. */
__kernel void ngrid_integrate(__global float4 *pos, __global float4 *vel,
                              __global const float4 *impulse, uint cells, ngrid_physics P) {
    uint c = get_global_id(0);
    if (c >= cells) return;
    float4 p = pos[c];
    uint id = record_id(p);
    if (id >= P.particle_count) return;
    float4 v;
    integrate_particle(&p, &v, vel[c], impulse[c], id, P);
    pos[c] = p;
    vel[c] = v;
}
