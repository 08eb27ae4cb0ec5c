/* Shared by every kernel file: the particle record, the contact model (both
 * shapes), the collider, the integrators and the walls. Needs ngrid_shared.h
 * (ngridi_physics); every program lists it first after that header
 * (src/program.c). No kernels: those of the step are in step.cl.
 *
 * Build options: NG_DIMS (2 or 3) always. With NG_SPECIALIZED, every feature
 * is a compile-time constant NG_FEAT_* (and NG_INTEGRATOR, NG_SHAPE), so a
 * scene pays only for the terms it uses; without it (NGRID_PARAM_SPECIALIZE
 * = 0) the same code tests the run-time values instead. Both paths execute
 * the same arithmetic, so they give the same bits. */

/* Bitwise-reproducible arithmetic: no fused multiply-add contraction. */
#pragma OPENCL FP_CONTRACT OFF

#ifndef NG_DIMS
#error "NG_DIMS must be defined (2 or 3)"
#endif

#ifdef NG_SPECIALIZED
#define FEATURE(name, runtime) (NG_FEAT_##name)
#define INTEGRATOR(P) (NG_INTEGRATOR)
#define SHAPE(P) (NG_SHAPE)
#else
#define FEATURE(name, runtime) (runtime)
#define INTEGRATOR(P) ((P).integrator)
#define SHAPE(P) ((P).shape)
#endif

#define HAS_GRAVITY(P)                                                                             \
    FEATURE(GRAVITY, (P).gravity[0] != 0.0f || (P).gravity[1] != 0.0f || (P).gravity[2] != 0.0f)
#define HAS_WALLS(P) FEATURE(WALLS, (P).walls != 0u)
#define HAS_COLLIDER(P) FEATURE(COLLIDER, (P).collider[3] > 0.0f)
#define HAS_DAMPING(P) FEATURE(DAMPING, (P).damping != 0.0f)
#define HAS_SHEAR(P) FEATURE(SHEAR, (P).shear != 0.0f)
#define HAS_ATTRACTION(P) FEATURE(ATTRACTION, (P).attraction != 0.0f)
#define HAS_GLOBAL_DAMPING(P) FEATURE(GLOBAL_DAMPING, (P).global_damping != 1.0f)
#define HAS_MAX_SPEED(P) FEATURE(MAX_SPEED, (P).max_speed > 0.0f)
#define TRACKS_MOTION(P) FEATURE(TRACK_MOTION, (P).track_motion != 0u)

/* A record's w component holds the particle id's bits; ids past the particle
 * count mark the lattice's empty cells (sentinels, at +inf). */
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
 * the pair so the two pushes stay equal and opposite. */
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

/* Whether the boxes' gap is below reach on every axis. */
inline int boxes_within(float4 rel_pos, float reach) {
    float4 gap = fabs(rel_pos);
    int near = gap.x < reach && gap.y < reach;
#if NG_DIMS == 3
    near = near && gap.z < reach;
#endif
    return near;
}

/* Whether a pair lies within `reach` of touching: the spheres' distance, or
 * the boxes' gap on every axis (the recall check's near pairs). */
inline int within_reach(float4 rel_pos, float reach, ngridi_physics P) {
    if (SHAPE(P) == NGRIDI_SHAPE_BOX) return boxes_within(rel_pos, reach);
    return dot_dims(rel_pos, rel_pos) < reach * reach;
}

/* Narrow phase. rel_pos = pB - pA. Spheres (circles): touching when the
 * distance is below collide_dist, normal along rel_pos. Axis-aligned boxes
 * of half-size R: touching when they overlap on every axis, normal along
 * the axis of least overlap; *dist is then the separation on that axis. */
inline int shape_contact(float4 rel_pos, float collide_dist, uint id_a, uint id_b, float4 *n,
                         float *dist, ngridi_physics P) {
    if (SHAPE(P) == NGRIDI_SHAPE_BOX) {
        if (!boxes_within(rel_pos, collide_dist)) return 0;
        float4 gap = fabs(rel_pos);
        /* Least overlap = largest separation on one axis (ties: lowest axis). */
        int axis = gap.y > gap.x ? 1 : 0;
#if NG_DIMS == 3
        if (gap.z > (axis == 1 ? gap.y : gap.x)) axis = 2;
#endif
        float along = axis == 0 ? rel_pos.x : (axis == 1 ? rel_pos.y : rel_pos.z);
        float4 coincident = coincident_direction(id_a, id_b);
        float sign =
            along > 0.0f ? 1.0f : (along < 0.0f ? -1.0f : (coincident.x >= 0.0f ? 1.0f : -1.0f));
        *n = (float4)(axis == 0 ? sign : 0.0f, axis == 1 ? sign : 0.0f, axis == 2 ? sign : 0.0f,
                      0.0f);
        *dist = fabs(along);
        return 1;
    }
    /* A conservative test on the squared distance first keeps the square
     * root off the hot path; the exact test on the distance decides. */
    float d2 = dot_dims(rel_pos, rel_pos);
    if (!(d2 < collide_dist * collide_dist * 1.0001f)) return 0;
    float d = sqrt(d2);
    if (!(d < collide_dist)) return 0;
    /* One division, three products: the division dominates vector gathers. */
    float inv_d = 1.0f / d;
    *n = d > 0.0f ? rel_pos * inv_d : coincident_direction(id_a, id_b);
    *dist = d;
    return 1;
}

/* Bound on the squared distance of any touching pair (the box's corner for
 * boxes), a hair over, so the exact test alone decides. */
inline float touch_guard(float collide_dist, ngridi_physics P) {
    float corner = SHAPE(P) == NGRIDI_SHAPE_BOX ? (float)NG_DIMS : 1.0f;
    return collide_dist * collide_dist * corner * 1.0001f;
}

/* The NVIDIA sample's collideSpheres terms for a touching pair: spring,
 * damping, shear, attraction (rel_vel = vB - vA). EULER adds the result to
 * the velocity as is (an impulse); the physical integrators treat it as an
 * acceleration and scale it by the time step. */
inline float4 pair_push(float4 n, float dist, float4 rel_pos, float4 rel_vel, float collide_dist,
                        ngridi_physics P) {
    float4 f = -P.spring * (collide_dist - dist) * n;
    if (HAS_DAMPING(P)) f += P.damping * rel_vel;
    if (HAS_SHEAR(P)) f += P.shear * (rel_vel - dot_dims(rel_vel, n) * n);
    if (HAS_ATTRACTION(P)) f += P.attraction * rel_pos;
    return f;
}

/* The physical integrators' guard for a particle in `contacts` contacts:
 * its whole acceleration (contacts, collider, gravity) is divided by
 * m = max(1, s / 1.9), s = contacts ((SPRING + |ATTRACTION|) dt^2 +
 * 2 (DAMPING + SHEAR) dt): mass scaling. Symplectic Euler with per-particle
 * masses M, damping C and stiffness K stays stable while
 * M - dt/2 C - dt^2/4 K is positive definite; Gershgorin by rows of 2x2..3x3
 * blocks bounds the last two terms by s/2 for a particle (each contact adds
 * at most SPRING + |ATTRACTION| of stiffness while the overlap is below R),
 * so m > s/2 suffices, with a 5% margin. The rest state (forces + gravity =
 * 0) does not move; where s < 1.9, and so as dt shrinks, the step is the
 * plain explicit one. */
inline float contact_inertia(float contacts, ngridi_physics P) {
    float dt = P.time_step;
    float s =
        contacts * ((P.spring + fabs(P.attraction)) * dt * dt + 2.0f * (P.damping + P.shear) * dt);
    return fmax(1.0f, s / 1.9f);
}

/* One particle's step after the gather: collider, gravity, global damping,
 * the integrator, the speed clamp and the walls. `push` is the sum of its
 * contact terms (w: how many), vel_before its velocity when they were
 * computed. Sets *moved when the particle changed position and motion is
 * tracked. */
inline void integrate_particle(float4 *pos, float4 *vel, float4 vel_before, float4 push, uint id,
                               ngridi_physics P, __global uint *moved) {
    float4 p = *pos, v = dims_mask(vel_before);
    float contacts = push.w;
    if (HAS_COLLIDER(P)) {
        float4 centre = (float4)(P.collider[0], P.collider[1], P.collider[2], 0.0f);
        float4 to_collider = dims_mask(centre - p), n;
        float reach = P.radius + P.collider[3], dist;
        if (shape_contact(to_collider, reach, id, 0xFFFFFFFFu, &n, &dist, P)) {
            push += pair_push(n, dist, to_collider, -v, reach, P);
            contacts += 1.0f;
        }
    }
    /* EULER: pushes are impulses (the sample, as is); otherwise
     * accelerations, guarded in stiff piles. */
    float scale = P.kick, kick = P.time_step * P.kick;
    if (INTEGRATOR(P) != NGRIDI_INTEGRATOR_EULER) {
        kick /= contact_inertia(contacts, P);
        scale = kick;
    }
    v += dims_mask(push) * scale;
    if (HAS_GRAVITY(P)) {
        float4 g = (float4)(P.gravity[0], P.gravity[1], P.gravity[2], 0.0f);
        v += dims_mask(g) * kick;
    }
    if (HAS_GLOBAL_DAMPING(P)) v *= P.global_damping;
    if (HAS_MAX_SPEED(P)) {
        float speed = sqrt(dot_dims(v, v));
        if (speed > P.max_speed) v *= P.max_speed / speed;
    }
    float4 before = p;
    p += dims_mask(v) * P.time_step;
    if (HAS_WALLS(P)) {
        float hi = P.box_max - P.radius, lo = P.box_min + P.radius;
        /* fmin/fmax also pull a non-finite coordinate back onto a wall. */
        if (!(p.x <= hi)) {
            p.x = hi;
            v.x *= P.boundary_damping;
        }
        if (!(p.x >= lo)) {
            p.x = lo;
            v.x *= P.boundary_damping;
        }
        if (!(p.y <= hi)) {
            p.y = hi;
            v.y *= P.boundary_damping;
        }
        if (!(p.y >= lo)) {
            p.y = lo;
            v.y *= P.boundary_damping;
        }
#if NG_DIMS == 3
        if (!(p.z <= hi)) {
            p.z = hi;
            v.z *= P.boundary_damping;
        }
        if (!(p.z >= lo)) {
            p.z = lo;
            v.z *= P.boundary_damping;
        }
#endif
    }
    if (TRACKS_MOTION(P)) {
        int changed = p.x != before.x || p.y != before.y;
#if NG_DIMS == 3
        changed = changed || p.z != before.z;
#endif
        if (changed && !*moved) *moved = 1u;
    }
    p.w = as_float(id);
    v.w = 0.0f;
    *pos = p;
    *vel = v;
}
