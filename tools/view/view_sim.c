/* ngrid-view: simulation control through the public API. */
#include "view_sim.h"

#include "scene_box.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One line naming the failed call, its status and the library's message. */
static int report(const view_sim *vs, const char *what, int status) {
    const char *detail = vs->ctx ? ngrid_context_errmsg(vs->ctx) : "";
    fprintf(stderr, "ngrid-view: %s: %s%s%s\n", what, ngrid_status_string(status),
            detail[0] ? ": " : "", detail);
    return -1;
}

static int get_f(view_sim *vs, int param, float *out) {
    double v = 0.0;
    int status = ngrid_sim_get_param_f(vs->sim, param, &v);
    if (status == NGRID_OK) *out = (float)v;
    return status;
}

int view_sim_open(view_sim *vs, const view_options *opt) {
    memset(vs, 0, sizeof *vs);
    vs->count = opt->particles;
    vs->dims = opt->dims;
    vs->scene = opt->scene;
    vs->seed = opt->seed;
    vs->steps_per_frame = opt->steps_per_frame;
    vs->integrator = NGRID_INTEGRATOR_EULER;
    vs->ms_per_step = -1.0;
    vs->recall = -1.0;
    vs->estimate = -1.0;
    int status = ngrid_context_create(opt->device, &vs->ctx);
    if (status != NGRID_OK) return report(vs, "cannot open the OpenCL device", status);
    status = ngrid_sim_create(vs->ctx, vs->count, vs->dims, &vs->sim);
    if (status != NGRID_OK) return report(vs, "cannot create the simulation", status);
    status = ngrid_sim_set_param_i(vs->sim, NGRID_PARAM_METHOD, opt->method);
    if (status != NGRID_OK) return report(vs, "cannot set the method", status);
    vs->method = opt->method;
    status = ngrid_sim_set_param_i(vs->sim, NGRID_PARAM_NG_RADIUS, opt->radius);
    if (status != NGRID_OK) return report(vs, "cannot set the radius", status);
    vs->radius = opt->radius;
    vs->window[0] = vs->window[1] = (uint32_t)opt->radius;
    vs->window[2] = opt->dims == 3 ? (uint32_t)opt->radius : 0;
    /* Before the box and collider are read: the renderer frames that box. */
    char what[128];
    status =
        scene_box_apply(vs->sim, opt->box, vs->count, (int)vs->dims, 0.0, NULL, what, sizeof what);
    if (status != NGRID_OK) return report(vs, what, status);
    if ((status = get_f(vs, NGRID_PARAM_BOX_MIN, &vs->box_lo)) != NGRID_OK ||
        (status = get_f(vs, NGRID_PARAM_BOX_MAX, &vs->box_hi)) != NGRID_OK ||
        (status = get_f(vs, NGRID_PARAM_PARTICLE_RADIUS, &vs->particle_radius)) != NGRID_OK ||
        (status = get_f(vs, NGRID_PARAM_COLLIDER_X, &vs->collider[0])) != NGRID_OK ||
        (status = get_f(vs, NGRID_PARAM_COLLIDER_Y, &vs->collider[1])) != NGRID_OK ||
        (status = get_f(vs, NGRID_PARAM_COLLIDER_Z, &vs->collider[2])) != NGRID_OK ||
        (status = get_f(vs, NGRID_PARAM_COLLIDER_RADIUS, &vs->collider[3])) != NGRID_OK)
        return report(vs, "cannot read the parameters", status);
    vs->vel = malloc((size_t)vs->count * vs->dims * sizeof *vs->vel);
    vs->counts = malloc((size_t)vs->count * sizeof *vs->counts);
    if (!vs->vel || !vs->counts) {
        fprintf(stderr, "ngrid-view: out of host memory for %lu particles\n",
                (unsigned long)vs->count);
        return -1;
    }
    return view_sim_load(vs, vs->scene);
}

void view_sim_close(view_sim *vs) {
    ngrid_sim_destroy(vs->sim);
    ngrid_context_destroy(vs->ctx);
    free(vs->vel);
    free(vs->counts);
    memset(vs, 0, sizeof *vs);
}

int view_sim_advance(view_sim *vs) {
    uint32_t steps = vs->paused ? (vs->step_requested ? 1u : 0u) : (uint32_t)vs->steps_per_frame;
    vs->step_requested = 0;
    if (steps == 0) return 0;
    int status = ngrid_sim_step(vs->sim, steps);
    if (status != NGRID_OK) return report(vs, "step failed", status);
    double ms = 0.0;
    /* Device time of the last step (waits for it); stands for all of them.
     * Without profiling (NGRID_PARAM_TIMINGS 0) the title shows "-". */
    if (ngrid_sim_phase_ms(vs->sim, NGRID_PHASE_TOTAL, &ms) == NGRID_OK) {
        vs->ms_sum += ms * steps;
        vs->ms_steps += (int)steps;
    }
    return 0;
}

int view_sim_read(view_sim *vs, int color, float *pos, float *value, float *value_max) {
    int status = ngrid_sim_read_state(vs->sim, pos, vs->vel, vs->count);
    if (status != NGRID_OK) return report(vs, "cannot read the state", status);
    float top = 0.0f;
    if (color == VIEW_COLOR_CONTACTS) {
        status = ngrid_sim_read_contact_counts(vs->sim, vs->counts, vs->count);
        if (status != NGRID_OK) return report(vs, "cannot read the contact counts", status);
        for (uint32_t i = 0; i < vs->count; i++) {
            value[i] = (float)vs->counts[i];
            if (value[i] > top) top = value[i];
        }
    } else {
        for (uint32_t i = 0; i < vs->count; i++) {
            const float *v = vs->vel + (size_t)i * vs->dims;
            float s = v[0] * v[0] + v[1] * v[1] + (vs->dims == 3 ? v[2] * v[2] : 0.0f);
            value[i] = sqrtf(s);
            if (value[i] > top) top = value[i];
        }
    }
    *value_max = top;
    return 0;
}

void view_sim_statistics(view_sim *vs) {
    if (vs->ms_steps > 0) vs->ms_per_step = vs->ms_sum / vs->ms_steps;
    vs->ms_sum = 0.0;
    vs->ms_steps = 0;
    double recall = -1.0;
    /* INVALID_ARG means no contacts: recall is undefined, shown as "-". */
    if (ngrid_sim_measure(vs->sim, NGRID_METRIC_CONTACT_RECALL, &recall) != NGRID_OK) recall = -1.0;
    vs->recall = recall;
    /* The estimate the library keeps, and the radius its recall target chose. */
    double estimate = -1.0;
    if (ngrid_sim_measure(vs->sim, NGRID_METRIC_RECALL_ESTIMATE, &estimate) != NGRID_OK)
        estimate = -1.0;
    vs->estimate = estimate;
    int64_t radius = vs->radius;
    if (ngrid_sim_get_param_i(vs->sim, NGRID_PARAM_NG_RADIUS, &radius) == NGRID_OK)
        vs->radius = (int)radius;
    if (ngrid_sim_window_radius(vs->sim, vs->window) != NGRID_OK)
        vs->window[0] = vs->window[1] = vs->window[2] = (uint32_t)vs->radius;
}

void view_sim_cycle_method(view_sim *vs) {
    static const int order[3] = {NGRID_METHOD_NEIGHBORHOOD_GRID, NGRID_METHOD_UNIFORM_GRID,
                                 NGRID_METHOD_BRUTE_FORCE};
    int at = 0;
    for (int i = 0; i < 3; i++)
        if (order[i] == vs->method) at = i;
    for (int k = 1; k <= 3; k++) {
        int next = order[(at + k) % 3];
        if (next == vs->method) break;
        if (next == NGRID_METHOD_BRUTE_FORCE && vs->count > VIEW_BRUTE_MAX_PARTICLES) {
            fprintf(stderr, "ngrid-view: method brute skipped: only up to %u particles\n",
                    VIEW_BRUTE_MAX_PARTICLES);
            continue;
        }
        int status = ngrid_sim_set_param_i(vs->sim, NGRID_PARAM_METHOD, next);
        if (status == NGRID_OK) {
            vs->method = next;
            vs->ms_sum = 0.0;
            vs->ms_steps = 0;
            fprintf(stderr, "ngrid-view: method %s\n", view_method_name(next));
            return;
        }
        fprintf(stderr, "ngrid-view: method %s skipped: %s: %s\n", view_method_name(next),
                ngrid_status_string(status), ngrid_context_errmsg(vs->ctx));
    }
    fprintf(stderr, "ngrid-view: method stays %s\n", view_method_name(vs->method));
}

void view_sim_change_radius(view_sim *vs, int delta) {
    double lo = 1.0, hi = 8.0;
    ngrid_param_bounds(NGRID_PARAM_NG_RADIUS, &lo, &hi);
    int next = vs->radius + delta;
    if (next < (int)lo || next > (int)hi) {
        fprintf(stderr, "ngrid-view: radius stays %d (range %d..%d)\n", vs->radius, (int)lo,
                (int)hi);
        return;
    }
    /* A radius chosen by hand is kept: the recall target would move it. */
    int status = ngrid_sim_set_param_f(vs->sim, NGRID_PARAM_RECALL_TARGET, 0.0);
    if (status == NGRID_OK) status = ngrid_sim_set_param_i(vs->sim, NGRID_PARAM_NG_RADIUS, next);
    if (status != NGRID_OK) {
        report(vs, "cannot set the radius", status);
        return;
    }
    vs->radius = next;
    vs->ms_sum = 0.0;
    vs->ms_steps = 0;
    fprintf(stderr, "ngrid-view: radius %d, fixed (recall target off)%s\n", next,
            vs->method == NGRID_METHOD_NEIGHBORHOOD_GRID ? "" : " (used by method ng)");
}

/* EULER takes the contact parameters as impulses (time step folded in), the
 * other integrators as physical forces: s_physical = s_euler / dt (see
 * ngrid.h). Converting keeps the scene's material the same across the switch.
 * Returns NGRID_OK, or the status of the first set that failed. */
static int convert_contact_params(view_sim *vs, int from, int to) {
    static const int params[4] = {NGRID_PARAM_SPRING, NGRID_PARAM_DAMPING, NGRID_PARAM_SHEAR,
                                  NGRID_PARAM_ATTRACTION};
    int from_euler = from == NGRID_INTEGRATOR_EULER, to_euler = to == NGRID_INTEGRATOR_EULER;
    if (from_euler == to_euler) return NGRID_OK;
    double dt = 0.5, value[4], lo, hi;
    int status = ngrid_sim_get_param_f(vs->sim, NGRID_PARAM_TIME_STEP, &dt);
    for (int k = 0; k < 4 && status == NGRID_OK; k++) {
        status = ngrid_sim_get_param_f(vs->sim, params[k], &value[k]);
        value[k] = from_euler ? value[k] / dt : value[k] * dt;
        if (status == NGRID_OK) status = ngrid_param_bounds(params[k], &lo, &hi);
        if (status == NGRID_OK && (value[k] < lo || value[k] > hi)) status = NGRID_ERR_INVALID_ARG;
    }
    for (int k = 0; k < 4 && status == NGRID_OK; k++)
        status = ngrid_sim_set_param_f(vs->sim, params[k], value[k]);
    if (status == NGRID_OK)
        fprintf(stderr,
                "ngrid-view: contact parameters in the %s form: spring %g damping %g "
                "shear %g attraction %g\n",
                to_euler ? "impulse" : "physical", value[0], value[1], value[2], value[3]);
    return status;
}

void view_sim_cycle_integrator(view_sim *vs) {
    static const int order[] = {NGRID_INTEGRATOR_EULER, NGRID_INTEGRATOR_SYMPLECTIC_EULER,
                                NGRID_INTEGRATOR_VERLET, NGRID_INTEGRATOR_POSITION};
    const int count = (int)(sizeof order / sizeof order[0]);
    int at = 0;
    for (int i = 0; i < count; i++)
        if (order[i] == vs->integrator) at = i;
    for (int k = 1; k < count; k++) {
        int next = order[(at + k) % count];
        int status = ngrid_sim_set_param_i(vs->sim, NGRID_PARAM_INTEGRATOR, next);
        if (status == NGRID_OK) {
            int previous = vs->integrator;
            vs->integrator = next;
            fprintf(stderr, "ngrid-view: integrator %s\n", view_integrator_name(next));
            if (convert_contact_params(vs, previous, next) != NGRID_OK)
                fprintf(stderr,
                        "ngrid-view: contact parameters left as they were (out of bounds at "
                        "this time step): the material changes with the integrator\n");
            return;
        }
        fprintf(stderr, "ngrid-view: integrator %s skipped: %s: %s\n", view_integrator_name(next),
                ngrid_status_string(status), ngrid_context_errmsg(vs->ctx));
    }
    fprintf(stderr, "ngrid-view: integrator stays %s\n", view_integrator_name(vs->integrator));
}

int view_sim_load(view_sim *vs, int scene) {
    int status = ngrid_sim_load_scene(vs->sim, scene, vs->seed);
    if (status != NGRID_OK) {
        report(vs, "cannot load the scene", status);
        return -1;
    }
    vs->scene = scene;
    return 0;
}

void view_sim_set_collider(view_sim *vs, const float centre[3]) {
    static const int params[3] = {NGRID_PARAM_COLLIDER_X, NGRID_PARAM_COLLIDER_Y,
                                  NGRID_PARAM_COLLIDER_Z};
    for (uint32_t a = 0; a < vs->dims; a++) {
        int status = ngrid_sim_set_param_f(vs->sim, params[a], centre[a]);
        if (status != NGRID_OK) {
            report(vs, "cannot move the collider", status);
            return;
        }
        vs->collider[a] = centre[a];
    }
}

void view_sim_title(const view_sim *vs, char *buf, size_t cap) {
    char ms[32] = "-", recall[32] = "-", estimate[32] = "-";
    if (vs->ms_per_step >= 0.0) snprintf(ms, sizeof ms, "%.2f", vs->ms_per_step);
    if (vs->recall >= 0.0) snprintf(recall, sizeof recall, "%.4f", vs->recall);
    if (vs->estimate >= 0.0) snprintf(estimate, sizeof estimate, "%.4f", vs->estimate);
    char window[48];
    if (vs->dims == 3)
        snprintf(window, sizeof window, "%ux%ux%u", (unsigned)vs->window[0],
                 (unsigned)vs->window[1], (unsigned)vs->window[2]);
    else
        snprintf(window, sizeof window, "%ux%u", (unsigned)vs->window[0], (unsigned)vs->window[1]);
    snprintf(buf, cap, "ngrid-view  N=%lu %uD  %s window %s  %s ms/step  recall %s (estimate %s)%s",
             (unsigned long)vs->count, (unsigned)vs->dims, view_method_name(vs->method), window, ms,
             recall, estimate, vs->paused ? "  paused" : "");
}
