/* The physics of cl/physics.cl in double precision on the CPU, over an
 * explicit candidate list: the yardstick the tests hold the device to. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static double dot(const double *a, const double *b, uint32_t dims) {
    double s = 0.0;
    for (uint32_t k = 0; k < dims; k++)
        s += a[k] * b[k];
    return s;
}

/* Same hash as coincident_direction() in cl/physics.cl. */
static void coincident_direction(uint32_t id_a, uint32_t id_b, uint32_t dims, double *n) {
    uint32_t lo = id_a < id_b ? id_a : id_b, hi = id_a < id_b ? id_b : id_a;
    uint32_t h = (lo * 0x9E3779B1u) ^ ((hi + 0x7F4A7C15u) * 0x85EBCA77u);
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    double d[3] = {(double)(h & 1023u) - 511.5, (double)((h >> 10) & 1023u) - 511.5,
                   (double)((h >> 20) & 1023u) - 511.5};
    double len = sqrt(dot(d, d, dims)), sign = id_a < id_b ? 1.0 : -1.0;
    for (uint32_t k = 0; k < dims; k++)
        n[k] = sign * d[k] / len;
}

/* Narrow phase of shape_contact() in cl/physics.cl (rel_pos = pB - pA): spheres
 * touch below collide_dist with the normal along rel_pos; axis-aligned boxes
 * touch when they overlap on every axis, the normal along the axis of least
 * overlap (largest separation, ties to the lowest axis) and *dist the
 * separation on that axis. Returns 1 when touching. */
static int shape_contact(const ngridi_physics *P, uint32_t dims, const double *rel_pos,
                         double collide_dist, uint32_t id_a, uint32_t id_b, double *n,
                         double *dist) {
    if (P->shape == NGRID_SHAPE_BOX) {
        double gap[3] = {0.0, 0.0, 0.0};
        for (uint32_t k = 0; k < dims; k++) {
            gap[k] = fabs(rel_pos[k]);
            if (!(gap[k] < collide_dist)) return 0;
        }
        uint32_t axis = gap[1] > gap[0] ? 1 : 0;
        if (dims == 3 && gap[2] > gap[axis]) axis = 2;
        double along = rel_pos[axis], coincident[3];
        coincident_direction(id_a, id_b, dims, coincident);
        double sign =
            along > 0.0 ? 1.0 : (along < 0.0 ? -1.0 : (coincident[0] >= 0.0 ? 1.0 : -1.0));
        for (uint32_t k = 0; k < dims; k++)
            n[k] = k == axis ? sign : 0.0;
        *dist = fabs(along);
        return 1;
    }
    double d = sqrt(dot(rel_pos, rel_pos, dims));
    if (!(d < collide_dist)) return 0;
    if (d > 0.0)
        for (uint32_t k = 0; k < dims; k++)
            n[k] = rel_pos[k] / d;
    else
        coincident_direction(id_a, id_b, dims, n);
    *dist = d;
    return 1;
}

/* Adds pair_push() of cl/physics.cl for a touching pair (rel_pos = pB - pA,
 * rel_vel = vB - vA): an impulse for EULER, an acceleration otherwise. */
static void add_pair_push(const ngridi_physics *P, uint32_t dims, const double *n, double dist,
                          const double *rel_pos, const double *rel_vel, double collide_dist,
                          double *push) {
    double normal_speed = dot(rel_vel, n, dims);
    for (uint32_t k = 0; k < dims; k++) {
        double tangential = rel_vel[k] - normal_speed * n[k];
        push[k] += -P->spring * (collide_dist - dist) * n[k] + P->damping * rel_vel[k] +
                   P->shear * tangential + P->attraction * rel_pos[k];
    }
}

/* contact_inertia() of cl/physics.cl: the physical integrators' guard. */
static double contact_inertia(const ngridi_physics *P, double contacts) {
    double dt = P->time_step;
    double s = contacts * (((double)P->spring + fabs((double)P->attraction)) * dt * dt +
                           2.0 * ((double)P->damping + P->shear) * dt);
    return s > 1.9 ? s / 1.9 : 1.0;
}

/* integrate_particle() of cl/physics.cl: collider, the integrator's velocity
 * update (EULER: pushes as impulses; SYMPLECTIC_EULER and VERLET: as
 * accelerations times dt over the contact inertia; both scaled by the kick,
 * 0.5 on VERLET's first step), gravity, global damping, the speed clamp,
 * p += v*dt, the walls. */
static void integrate(const ngridi_physics *P, uint32_t dims, uint32_t id, double *p, double *v,
                      const double *v_before, const double *impulse, uint32_t touching) {
    double push[3] = {0.0, 0.0, 0.0}, contacts = touching;
    for (uint32_t k = 0; k < dims; k++)
        push[k] = impulse[k];
    if (P->collider[3] > 0.0f) {
        double rel[3], rel_vel[3], n[3], dist;
        for (uint32_t k = 0; k < dims; k++) {
            rel[k] = P->collider[k] - p[k];
            rel_vel[k] = -v_before[k];
        }
        double reach = (double)P->radius + P->collider[3];
        if (shape_contact(P, dims, rel, reach, id, 0xFFFFFFFFu, n, &dist)) {
            add_pair_push(P, dims, n, dist, rel, rel_vel, reach, push);
            contacts += 1.0;
        }
    }
    double scale = P->kick, kick = (double)P->time_step * P->kick;
    if (P->integrator != NGRID_INTEGRATOR_EULER) {
        kick /= contact_inertia(P, contacts);
        scale = kick;
    }
    for (uint32_t k = 0; k < dims; k++) {
        v[k] = v_before[k] + push[k] * scale;
        v[k] += P->gravity[k] * kick;
        v[k] *= P->global_damping;
    }
    if (P->max_speed > 0.0f) {
        double speed = sqrt(dot(v, v, dims));
        if (speed > P->max_speed)
            for (uint32_t k = 0; k < dims; k++)
                v[k] *= P->max_speed / speed;
    }
    double hi = (double)P->box_max - P->radius, lo = (double)P->box_min + P->radius;
    for (uint32_t k = 0; k < dims; k++) {
        p[k] += v[k] * P->time_step;
        if (!P->walls) continue;
        if (p[k] > hi) {
            p[k] = hi;
            v[k] *= P->boundary_damping;
        }
        if (p[k] < lo) {
            p[k] = lo;
            v[k] *= P->boundary_damping;
        }
    }
}

int ngridi_reference_step(const ngridi_physics *phys, uint32_t dims, uint32_t n, double *pos,
                          double *vel, const uint32_t *cand_start, const uint32_t *cand,
                          uint32_t *counts) {
    double *impulse = calloc((size_t)n * dims, sizeof *impulse);
    if (!impulse) return NGRID_ERR_OUT_OF_MEMORY;
    double collide_dist = 2.0 * phys->radius;
    /* Every impulse from the state before the step, then the integration. */
    uint32_t *touching_of = calloc(n ? n : 1, sizeof *touching_of);
    if (!touching_of) {
        free(impulse);
        return NGRID_ERR_OUT_OF_MEMORY;
    }
    for (uint32_t i = 0; i < n; i++) {
        uint32_t touching = 0;
        for (uint32_t c = cand_start[i]; c < cand_start[i + 1]; c++) {
            uint32_t j = cand[c];
            if (j == i) continue;
            double rel[3], rel_vel[3];
            for (uint32_t k = 0; k < dims; k++) {
                rel[k] = pos[(size_t)j * dims + k] - pos[(size_t)i * dims + k];
                rel_vel[k] = vel[(size_t)j * dims + k] - vel[(size_t)i * dims + k];
            }
            double normal[3], dist;
            if (shape_contact(phys, dims, rel, collide_dist, i, j, normal, &dist)) {
                add_pair_push(phys, dims, normal, dist, rel, rel_vel, collide_dist,
                              &impulse[(size_t)i * dims]);
                touching++;
            }
        }
        touching_of[i] = touching;
        if (counts) counts[i] = touching;
    }
    for (uint32_t i = 0; i < n; i++) {
        double v_before[3];
        memcpy(v_before, &vel[(size_t)i * dims], dims * sizeof(double));
        integrate(phys, dims, i, &pos[(size_t)i * dims], &vel[(size_t)i * dims], v_before,
                  &impulse[(size_t)i * dims], touching_of[i]);
    }
    free(touching_of);
    free(impulse);
    return NGRID_OK;
}
