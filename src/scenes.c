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

double ngridi_random_unit(uint64_t *state) {
    return (double)(ngridi_splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

/* The NVIDIA sample's initGrid: a cubic lattice of side s (smallest s with
 * s^dims >= n), spacing 2R from the corner, jitter of +-0.01R per axis. */
static void scene_paper(uint64_t *rng, uint32_t n, uint32_t dims, const ngridi_physics *phys,
                        float *pos) {
    uint32_t side = 1;
    while ((dims == 3 ? (uint64_t)side * side * side : (uint64_t)side * side) < n) side++;
    double r = phys->radius, spacing = 2.0 * r, jitter = 0.01 * r;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t cell[3] = {i % side, (i / side) % side, i / (side * side)};
        for (uint32_t a = 0; a < dims; a++) {
            double offset = (2.0 * ngridi_random_unit(rng) - 1.0) * jitter;
            pos[(size_t)i * dims + a] = (float)(phys->box_min + r + spacing * cell[a] + offset);
        }
    }
}

/* Uniform in the box, at least R from every wall. */
static void scene_random(uint64_t *rng, uint32_t n, uint32_t dims, const ngridi_physics *phys,
                         float *pos) {
    double lo = phys->box_min + phys->radius, span = phys->box_max - phys->radius - lo;
    for (size_t i = 0; i < (size_t)n * dims; i++)
        pos[i] = (float)(lo + span * ngridi_random_unit(rng));
}

int ngridi_scene_generate(int scene, uint64_t seed, uint32_t n, uint32_t dims,
                          const ngridi_physics *phys, float *pos) {
    uint64_t rng = seed;
    switch (scene) {
    case NGRID_SCENE_PAPER: scene_paper(&rng, n, dims, phys, pos); return NGRID_OK;
    case NGRID_SCENE_RANDOM: scene_random(&rng, n, dims, phys, pos); return NGRID_OK;
    case NGRID_SCENE_CLUSTERED:
    case NGRID_SCENE_DAM: return NGRID_ERR_UNSUPPORTED;
    default: return NGRID_ERR_INVALID_ARG;
    }
}
