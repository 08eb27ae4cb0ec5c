/* The scene box rule of ngrid-bench and ngrid-view (see scene_box.h). */
#include "scene_box.h"

#include <stdio.h>
#include <string.h>

const char *scene_box_name(int mode) {
    return mode == SCENE_BOX_SCALED ? "scaled" : mode == SCENE_BOX_FIXED ? "fixed" : "?";
}

int scene_box_lookup(const char *name) {
    if (strcmp(name, "scaled") == 0) return SCENE_BOX_SCALED;
    if (strcmp(name, "fixed") == 0) return SCENE_BOX_FIXED;
    return -1;
}

/* As the library's paper scene counts it (the NVIDIA sample's initGrid). */
uint32_t scene_box_side(uint32_t n, int dims) {
    uint32_t side = 1;
    while ((dims == 3 ? (uint64_t)side * side * side : (uint64_t)side * side) < n)
        side++;
    return side;
}

double scene_box_scaled_half(uint32_t n, int dims, double particle_radius) {
    return (double)scene_box_side(n, dims) * 2.0 * particle_radius;
}

static int get_f(ngrid_sim *sim, int param, const char *name, double *value, char *what,
                 size_t cap) {
    int status = ngrid_sim_get_param_f(sim, param, value);
    if (status != NGRID_OK) snprintf(what, cap, "reading %s", name);
    return status;
}

static int set_f(ngrid_sim *sim, int param, const char *name, double value, char *what,
                 size_t cap) {
    int status = ngrid_sim_set_param_f(sim, param, value);
    if (status != NGRID_OK) snprintf(what, cap, "setting %s=%g", name, value);
    return status;
}

int scene_box_apply(ngrid_sim *sim, int mode, uint32_t n, int dims, double half, double *half_out,
                    char *what, size_t cap) {
    static const int collider[4] = {NGRID_PARAM_COLLIDER_X, NGRID_PARAM_COLLIDER_Y,
                                    NGRID_PARAM_COLLIDER_Z, NGRID_PARAM_COLLIDER_RADIUS};
    static const char *const collider_names[4] = {"collider x", "collider y", "collider z",
                                                  "collider radius"};
    double radius = 0.0, b = 0.0, value = 0.0;
    int status = NGRID_OK, k;

    if (mode == SCENE_BOX_FIXED) {
        status = get_f(sim, NGRID_PARAM_BOX_MAX, "the box", &b, what, cap);
        if (status == NGRID_OK && half_out) *half_out = b;
        return status;
    }
    b = half;
    if (b <= 0.0) {
        status = get_f(sim, NGRID_PARAM_PARTICLE_RADIUS, "the particle radius", &radius, what, cap);
        if (status != NGRID_OK) return status;
        b = scene_box_scaled_half(n, dims, radius);
    }
    /* The low side first: -b < the default 1 whatever b is, so the box stays
     * valid (min < max) between the two calls. */
    status = set_f(sim, NGRID_PARAM_BOX_MIN, "box min", -b, what, cap);
    if (status == NGRID_OK) status = set_f(sim, NGRID_PARAM_BOX_MAX, "box max", b, what, cap);
    for (k = 0; k < 4 && status == NGRID_OK; k++) {
        status = get_f(sim, collider[k], collider_names[k], &value, what, cap);
        if (status == NGRID_OK)
            status = set_f(sim, collider[k], collider_names[k], b * value, what, cap);
    }
    if (status == NGRID_OK && half_out) *half_out = b;
    return status;
}
