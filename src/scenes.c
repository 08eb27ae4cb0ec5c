/* Initial states shared by the bench, the viewer and the tests. Every scene
 * comes from splitmix64, so a seed gives the same scene on every platform. */
#include <math.h>

#include "internal.h"

uint64_t ngridi_splitmix64(uint64_t *state) {
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform double in [0, 1) from the generator. */
static double random_unit(uint64_t *state) {
    return (double)(ngridi_splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

/* The NVIDIA sample's initGrid: a cubic lattice of side s (smallest s with
 * s^dims >= n), spacing 2R from the corner, jitter of +-0.01R per axis. */
static void scene_paper(uint64_t *rng, uint32_t n, uint32_t dims, const ngridi_physics *phys,
                        float *pos) {
    uint32_t side = 1;
    while ((dims == 3 ? (uint64_t)side * side * side : (uint64_t)side * side) < n)
        side++;
    double r = phys->radius, spacing = 2.0 * r, jitter = 0.01 * r;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t cell[3] = {i % side, (i / side) % side, i / (side * side)};
        for (uint32_t a = 0; a < dims; a++) {
            double offset = (2.0 * random_unit(rng) - 1.0) * jitter;
            pos[(size_t)i * dims + a] = (float)(phys->box_min + r + spacing * cell[a] + offset);
        }
    }
}

/* Uniform in the box, at least R from every wall. */
static void scene_random(uint64_t *rng, uint32_t n, uint32_t dims, const ngridi_physics *phys,
                         float *pos) {
    double lo = phys->box_min + phys->radius, span = phys->box_max - phys->radius - lo;
    for (size_t i = 0; i < (size_t)n * dims; i++)
        pos[i] = (float)(lo + span * random_unit(rng));
}

/* A point uniform in the ball (disc in 2D) of the given radius, by rejection. */
static void random_in_ball(uint64_t *rng, uint32_t dims, double radius, double *out) {
    double len2;
    do {
        len2 = 0.0;
        for (uint32_t a = 0; a < dims; a++) {
            out[a] = 2.0 * random_unit(rng) - 1.0;
            len2 += out[a] * out[a];
        }
    } while (len2 > 1.0);
    for (uint32_t a = 0; a < dims; a++)
        out[a] *= radius;
}

static double clamp_to_box(double x, const ngridi_physics *phys) {
    double lo = phys->box_min + phys->radius, hi = phys->box_max - phys->radius;
    return x < lo ? lo : (x > hi ? hi : x);
}

/* CLUSTER_SHARE of the particles in CLUSTERS dense blobs (volume fraction
 * about one half, so most of them overlap a little), the rest uniform: the
 * uneven density that costs the neighborhood grid recall and loads the
 * uniform grid's cells. */
#define CLUSTERS 4
#define CLUSTER_SHARE 0.8
static void scene_clustered(uint64_t *rng, uint32_t n, uint32_t dims, const ngridi_physics *phys,
                            float *pos) {
    uint32_t clustered = (uint32_t)(n * CLUSTER_SHARE);
    uint32_t per_blob = (clustered + CLUSTERS - 1) / CLUSTERS;
    double packing = 0.5, r = phys->radius;
    double blob = dims == 3 ? r * cbrt(per_blob / packing) : r * sqrt(per_blob / packing);
    double extent = phys->box_max - phys->box_min;
    if (blob > 0.25 * extent) blob = 0.25 * extent;
    double centres[CLUSTERS][3];
    for (int c = 0; c < CLUSTERS; c++)
        for (uint32_t a = 0; a < dims; a++)
            centres[c][a] = phys->box_min + blob + r + (extent - 2 * (blob + r)) * random_unit(rng);
    scene_random(rng, n, dims, phys, pos);
    for (uint32_t i = 0; i < clustered; i++) {
        double offset[3];
        random_in_ball(rng, dims, blob, offset);
        for (uint32_t a = 0; a < dims; a++)
            pos[(size_t)i * dims + a] =
                (float)clamp_to_box(centres[i % CLUSTERS][a] + offset[a], phys);
    }
}

/* A column in the corner, about three times as tall as it is wide (as the
 * box allows), on a lattice of spacing 2R with a little jitter: released at
 * rest, it collapses. */
static void scene_dam(uint64_t *rng, uint32_t n, uint32_t dims, const ngridi_physics *phys,
                      float *pos) {
    double r = phys->radius, spacing = 2.0 * r;
    double extent = phys->box_max - phys->box_min;
    uint32_t fit = (uint32_t)(extent / spacing);
    if (fit < 1) fit = 1;
    /* Footprint side k: k^(dims-1) * 3k >= n, yet no taller than the box. */
    uint32_t k = 1;
    while ((dims == 3 ? 3.0 * k * k * k : 3.0 * k * k) < n)
        k++;
    while (k < fit && (dims == 3 ? (double)k * k * fit : (double)k * fit) < n)
        k++;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t layer_size = dims == 3 ? k * k : k;
        uint32_t layer = i / layer_size, in_layer = i % layer_size;
        uint32_t cell[3] = {in_layer % k, layer, dims == 3 ? in_layer / k : 0};
        for (uint32_t a = 0; a < dims; a++) {
            double jitter = (2.0 * random_unit(rng) - 1.0) * 0.01 * r;
            double x = phys->box_min + r + spacing * cell[a] + jitter;
            pos[(size_t)i * dims + a] = (float)clamp_to_box(x, phys);
        }
    }
}

int ngridi_scene_generate(int scene, uint64_t seed, uint32_t n, uint32_t dims,
                          const ngridi_physics *phys, float *pos) {
    uint64_t rng = seed;
    switch (scene) {
    case NGRID_SCENE_PAPER: scene_paper(&rng, n, dims, phys, pos); return NGRID_OK;
    case NGRID_SCENE_RANDOM: scene_random(&rng, n, dims, phys, pos); return NGRID_OK;
    case NGRID_SCENE_CLUSTERED: scene_clustered(&rng, n, dims, phys, pos); return NGRID_OK;
    case NGRID_SCENE_DAM: scene_dam(&rng, n, dims, phys, pos); return NGRID_OK;
    default: return NGRID_ERR_INVALID_ARG;
    }
}
