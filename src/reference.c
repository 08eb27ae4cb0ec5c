/* The physics of cl/physics.cl in double precision on the CPU, over an
 * explicit candidate list: the yardstick the tests hold the device to. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static double dot(const double *a, const double *b, uint32_t dims) {
    double s = 0.0;
    for (uint32_t k = 0; k < dims; k++) s += a[k] * b[k];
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
    for (uint32_t k = 0; k < dims; k++) n[k] = sign * d[k] / len;
}

/* Adds the impulse on A from B (rel_pos = pB - pA, rel_vel = vB - vA). */
static void add_pair_impulse(const ngridi_physics *P, uint32_t dims, const double *rel_pos,
                             double dist, const double *rel_vel, double collide_dist,
                             uint32_t id_a, uint32_t id_b, double *impulse) {
    double n[3];
    if (dist > 0.0)
        for (uint32_t k = 0; k < dims; k++) n[k] = rel_pos[k] / dist;
    else
        coincident_direction(id_a, id_b, dims, n);
    double normal_speed = dot(rel_vel, n, dims);
    for (uint32_t k = 0; k < dims; k++) {
        double tangential = rel_vel[k] - normal_speed * n[k];
        impulse[k] += -P->spring * (collide_dist - dist) * n[k] + P->damping * rel_vel[k] +
                      P->shear * tangential + P->attraction * rel_pos[k];
    }
}

static void integrate(const ngridi_physics *P, uint32_t dims, uint32_t id, double *p, double *v,
                      const double *v_before, const double *impulse) {
    double rel[3], rel_vel[3], collider_push[3] = {0, 0, 0};
    for (uint32_t k = 0; k < dims; k++) {
        rel[k] = P->collider[k] - p[k];
        rel_vel[k] = -v_before[k];
    }
    double dist = sqrt(dot(rel, rel, dims)), reach = (double)P->radius + P->collider[3];
    if (dist < reach)
        add_pair_impulse(P, dims, rel, dist, rel_vel, reach, id, 0xFFFFFFFFu, collider_push);
    for (uint32_t k = 0; k < dims; k++) {
        v[k] = v_before[k] + impulse[k] + collider_push[k];
        v[k] += P->gravity[k] * (double)P->time_step;
        v[k] *= P->global_damping;
    }
    if (P->max_speed > 0.0f) {
        double speed = sqrt(dot(v, v, dims));
        if (speed > P->max_speed)
            for (uint32_t k = 0; k < dims; k++) v[k] *= P->max_speed / speed;
    }
    double hi = (double)P->box_max - P->radius, lo = (double)P->box_min + P->radius;
    for (uint32_t k = 0; k < dims; k++) {
        p[k] += v[k] * P->time_step;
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
            double dist = sqrt(dot(rel, rel, dims));
            if (dist < collide_dist) {
                add_pair_impulse(phys, dims, rel, dist, rel_vel, collide_dist, i, j,
                                 &impulse[(size_t)i * dims]);
                touching++;
            }
        }
        if (counts) counts[i] = touching;
    }
    for (uint32_t i = 0; i < n; i++) {
        double v_before[3];
        memcpy(v_before, &vel[(size_t)i * dims], dims * sizeof(double));
        integrate(phys, dims, i, &pos[(size_t)i * dims], &vel[(size_t)i * dims], v_before,
                  &impulse[(size_t)i * dims]);
    }
    free(impulse);
    return NGRID_OK;
}
