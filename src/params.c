/* The parameter table: kinds, bounds and defaults. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "internal.h"

typedef struct param_info {
    int param;
    const char *name;
    int is_int;
    double lo, hi;
    double default_3d, default_2d;
} param_info;

static const param_info PARAMS[] = {
    {NGRID_PARAM_METHOD, "METHOD", 1, 1, NGRIDI_METHOD_LAST, NGRID_METHOD_NEIGHBORHOOD_GRID,
     NGRID_METHOD_NEIGHBORHOOD_GRID},
    {NGRID_PARAM_NG_RADIUS, "NG_RADIUS", 1, 1, 8, 2, 2},
    {NGRID_PARAM_SORT, "SORT", 1, 1, 2, NGRID_SORT_FULL, NGRID_SORT_FULL},
    {NGRID_PARAM_SORT_PASSES, "SORT_PASSES", 1, 1, 64, 1, 1},
    {NGRID_PARAM_INTEGRATOR, "INTEGRATOR", 1, 1, NGRID_INTEGRATOR_POSITION, NGRID_INTEGRATOR_EULER,
     NGRID_INTEGRATOR_EULER},
    {NGRID_PARAM_SHAPE, "SHAPE", 1, 1, 2, NGRID_SHAPE_SPHERE, NGRID_SHAPE_SPHERE},
    {NGRID_PARAM_SPECIALIZE, "SPECIALIZE", 1, 0, 1, 1, 1},
    {NGRID_PARAM_WALLS, "WALLS", 1, 0, 1, 1, 1},
    {NGRID_PARAM_TIMINGS, "TIMINGS", 1, 0, 1, 1, 1},
    {NGRID_PARAM_LATTICE, "LATTICE", 1, 1, 2, NGRID_LATTICE_AUTO, NGRID_LATTICE_AUTO},
    {NGRID_PARAM_LEAST_COST, "LEAST_COST", 1, 0, 1, 1, 1},
    {NGRID_PARAM_SOLVER_ITERATIONS, "SOLVER_ITERATIONS", 1, 1, 256, NGRIDI_SOLVER_ITERATIONS,
     NGRIDI_SOLVER_ITERATIONS},
    {NGRID_PARAM_MAX_SUBSTEPS, "MAX_SUBSTEPS", 1, 1, 256, NGRIDI_MAX_SUBSTEPS, NGRIDI_MAX_SUBSTEPS},
    {NGRID_PARAM_TIME_STEP, "TIME_STEP", 0, 1e-6, 10, 0.5, 0.5},
    {NGRID_PARAM_PARTICLE_RADIUS, "PARTICLE_RADIUS", 0, 1e-6, 1, 1.0 / 64, 1.0 / 512},
    {NGRID_PARAM_SPRING, "SPRING", 0, 0, 100, 0.5, 0.5},
    {NGRID_PARAM_DAMPING, "DAMPING", 0, 0, 10, 0.02, 0.02},
    {NGRID_PARAM_SHEAR, "SHEAR", 0, 0, 10, 0.1, 0.1},
    {NGRID_PARAM_ATTRACTION, "ATTRACTION", 0, -10, 10, 0, 0},
    {NGRID_PARAM_BOUNDARY_DAMPING, "BOUNDARY_DAMPING", 0, -1, 0, -0.5, -0.5},
    {NGRID_PARAM_GLOBAL_DAMPING, "GLOBAL_DAMPING", 0, 0, 1, 1, 1},
    {NGRID_PARAM_GRAVITY_X, "GRAVITY_X", 0, -100, 100, 0, 0},
    /* 2D: weak enough that the default pile holds (ngrid.h, "Defaults") */
    {NGRID_PARAM_GRAVITY_Y, "GRAVITY_Y", 0, -100, 100, -0.0003, -1e-7},
    {NGRID_PARAM_GRAVITY_Z, "GRAVITY_Z", 0, -100, 100, 0, 0},
    {NGRID_PARAM_BOX_MIN, "BOX_MIN", 0, -1e4, 1e4, -1, -1},
    {NGRID_PARAM_BOX_MAX, "BOX_MAX", 0, -1e4, 1e4, 1, 1},
    {NGRID_PARAM_COLLIDER_X, "COLLIDER_X", 0, -1e4, 1e4, -1.2, -1.2},
    {NGRID_PARAM_COLLIDER_Y, "COLLIDER_Y", 0, -1e4, 1e4, -0.8, -0.8},
    {NGRID_PARAM_COLLIDER_Z, "COLLIDER_Z", 0, -1e4, 1e4, 0.8, 0.8},
    {NGRID_PARAM_COLLIDER_RADIUS, "COLLIDER_RADIUS", 0, 0, 1e4, 0.2, 0.2},
    {NGRID_PARAM_MAX_SPEED, "MAX_SPEED", 0, 0, 1e6, 0, 0},
    {NGRID_PARAM_RECALL_TARGET, "RECALL_TARGET", 0, 0, 1, 0.99, 0.99},
    {NGRID_PARAM_COMPLIANCE, "COMPLIANCE", 0, 0, 1e6, 0, 0},
};

static const param_info *find_param(int param) {
    for (size_t i = 0; i < sizeof PARAMS / sizeof PARAMS[0]; i++)
        if (PARAMS[i].param == param) return &PARAMS[i];
    return NULL;
}

int ngridi_param_kind(int param) {
    const param_info *info = find_param(param);
    return info ? info->is_int : -1;
}

const char *ngridi_param_name(int param) {
    const param_info *info = find_param(param);
    return info ? info->name : "unknown";
}

int ngrid_param_bounds(int param, double *lo, double *hi) {
    const param_info *info = find_param(param);
    if (!info || !lo || !hi) return NGRID_ERR_INVALID_ARG;
    *lo = info->lo;
    *hi = info->hi;
    return NGRID_OK;
}

void ngridi_param_defaults(uint32_t dims, int64_t *iparam, double *fparam) {
    for (size_t i = 0; i < sizeof PARAMS / sizeof PARAMS[0]; i++) {
        const param_info *info = &PARAMS[i];
        double value = dims == 2 ? info->default_2d : info->default_3d;
        if (info->is_int)
            iparam[info->param - 100] = (int64_t)value;
        else
            fparam[info->param - 200] = value;
    }
}

int ngridi_param_check(ngrid_context *ctx, int param, int is_int, double value) {
    const param_info *info = find_param(param);
    NGRIDI_FAIL_IF(ctx, !info, NGRID_ERR_INVALID_ARG, "unknown parameter %d", param);
    NGRIDI_FAIL_IF(ctx, info->is_int != is_int, NGRID_ERR_INVALID_ARG,
                   "parameter %s is %s: use ngrid_sim_%s_param_%s", info->name,
                   info->is_int ? "an integer" : "a float", "set/get", info->is_int ? "i" : "f");
    NGRIDI_FAIL_IF(ctx, isnan(value) || value < info->lo || value > info->hi, NGRID_ERR_INVALID_ARG,
                   "parameter %s = %g is outside [%g, %g]", info->name, value, info->lo, info->hi);
    return NGRID_OK;
}

int ngridi_hard_contacts(const ngrid_sim *sim) {
    return sim->iparam[NGRID_PARAM_INTEGRATOR - 100] == NGRID_INTEGRATOR_POSITION;
}

void ngridi_physics_from_sim(const ngrid_sim *sim, ngridi_physics *out) {
    const double *f = sim->fparam;
#define F(name) ((float)f[NGRID_PARAM_##name - 200])
    memset(out, 0, sizeof *out);
    out->time_step = F(TIME_STEP);
    out->radius = F(PARTICLE_RADIUS);
    out->spring = F(SPRING);
    out->damping = F(DAMPING);
    out->shear = F(SHEAR);
    out->attraction = F(ATTRACTION);
    out->boundary_damping = F(BOUNDARY_DAMPING);
    out->global_damping = F(GLOBAL_DAMPING);
    out->gravity[0] = F(GRAVITY_X);
    out->gravity[1] = F(GRAVITY_Y);
    out->gravity[2] = sim->dims == 3 ? F(GRAVITY_Z) : 0.0f;
    out->collider[0] = F(COLLIDER_X);
    out->collider[1] = F(COLLIDER_Y);
    out->collider[2] = sim->dims == 3 ? F(COLLIDER_Z) : 0.0f;
    out->collider[3] = F(COLLIDER_RADIUS);
    out->box_min = F(BOX_MIN);
    out->box_max = F(BOX_MAX);
    out->max_speed = F(MAX_SPEED);
    out->particle_count = sim->particle_count;
#undef F
    /* A POSITION substep's physics: dt/n, and the damping that n of them
     * compound to the step's. */
    uint32_t substeps = sim->position.substeps;
    if (substeps > 1) {
        out->time_step = (float)(f[NGRID_PARAM_TIME_STEP - 200] / substeps);
        out->global_damping = (float)pow(f[NGRID_PARAM_GLOBAL_DAMPING - 200], 1.0 / substeps);
    }
    int64_t integrator = sim->iparam[NGRID_PARAM_INTEGRATOR - 100];
    out->kick = integrator == NGRID_INTEGRATOR_VERLET && !sim->verlet_started ? 0.5f : 1.0f;
    out->walls = (uint32_t)sim->iparam[NGRID_PARAM_WALLS - 100];
    out->integrator = (uint32_t)integrator;
    out->shape = (uint32_t)sim->iparam[NGRID_PARAM_SHAPE - 100];
    out->track_motion = sim->iparam[NGRID_PARAM_SORT - 100] == NGRID_SORT_INCREMENTAL;
}
