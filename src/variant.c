/* The kernel variant: the build options the parameters and the window call
 * for, the lane width of its vector-lane kernels, and selecting it. */
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "method.h"

/* Appends to buf (NUL-terminated, cap bytes). */
static void append(char *buf, size_t cap, const char *fmt, int value) {
    size_t used = strlen(buf);
    if (used < cap) snprintf(buf + used, cap - used, fmt, value);
}

uint32_t ngridi_lane_width(const ngrid_context *ctx, const int64_t *iparam) {
    const ngridi_method *m = ngridi_method_of((int)iparam[NGRID_PARAM_METHOD - 100]);
    if (m && m->max_lane_width && ctx->row_width > m->max_lane_width) return m->max_lane_width;
    return ctx->row_width;
}

void ngridi_variant_options(const ngrid_sim *sim, const int64_t *iparam, const int window[3],
                            char *buf, size_t cap) {
    snprintf(buf, cap, "-DNG_DIMS=%u -DNG_ROW_WIDTH=%u", sim->dims,
             ngridi_lane_width(sim->ctx, iparam));
    if (sim->ctx->is_pocl) append(buf, cap, " -DNG_POCL=%d", 1);
    if (sim->ctx->correct_div_sqrt) append(buf, cap, " -cl-fp32-correctly-rounded-divide-sqrt", 0);
    if (!iparam[NGRID_PARAM_SPECIALIZE - 100]) return; /* generic: run-time branches */
    /* Features from the values the kernels will see: floats, so that a
     * double that rounds to 0 does not switch a term on. */
    const double *f = sim->fparam;
#define FP(name) ((float)f[NGRID_PARAM_##name - 200])
#define IP(name) iparam[NGRID_PARAM_##name - 100]
    int gravity =
        FP(GRAVITY_X) != 0 || FP(GRAVITY_Y) != 0 || (sim->dims == 3 && FP(GRAVITY_Z) != 0);
    append(buf, cap, " -DNG_SPECIALIZED", 0);
    /* Only the windows the gathers unroll get a build of their own: the
     * others run the same loops at a run-time radius (the same bits), and
     * the recall target moves among them, each new build a compile. So only
     * the symmetric small windows unroll (data/bench/NOTES.md, "Tuning constants"). */
    int symmetric = window[0] == window[1] && (sim->dims == 2 || window[1] == window[2]);
    if (symmetric && window[0] <= NGRIDI_UNROLLED_MAX_RADIUS) {
        append(buf, cap, " -DNG_WINDOW_X=%d", window[0]);
        append(buf, cap, " -DNG_WINDOW_Y=%d", window[1]);
        append(buf, cap, " -DNG_WINDOW_Z=%d", window[2]);
    }
    append(buf, cap, " -DNG_INTEGRATOR=%d", (int)IP(INTEGRATOR));
    append(buf, cap, " -DNG_SHAPE=%d", (int)IP(SHAPE));
    append(buf, cap, " -DNG_FEAT_GRAVITY=%d", gravity);
    append(buf, cap, " -DNG_FEAT_WALLS=%d", IP(WALLS) != 0);
    append(buf, cap, " -DNG_FEAT_COLLIDER=%d", FP(COLLIDER_RADIUS) > 0);
    append(buf, cap, " -DNG_FEAT_DAMPING=%d", FP(DAMPING) != 0);
    append(buf, cap, " -DNG_FEAT_SHEAR=%d", FP(SHEAR) != 0);
    append(buf, cap, " -DNG_FEAT_ATTRACTION=%d", FP(ATTRACTION) != 0);
    append(buf, cap, " -DNG_FEAT_GLOBAL_DAMPING=%d", FP(GLOBAL_DAMPING) != 1);
    append(buf, cap, " -DNG_FEAT_MAX_SPEED=%d", FP(MAX_SPEED) > 0);
    append(buf, cap, " -DNG_FEAT_TRACK_MOTION=%d", IP(SORT) == NGRID_SORT_INCREMENTAL);
#undef FP
#undef IP
}

int ngridi_variant_select(ngrid_sim *sim, const int64_t *iparam, const int window[3],
                          const ngridi_kernels **out) {
    char options[NGRIDI_OPTIONS_CAP];
    ngridi_variant_options(sim, iparam, window, options, sizeof options);
    return ngridi_program_get(sim->ctx, options, ngridi_lane_width(sim->ctx, iparam), out);
}

void ngridi_variant_commit(ngrid_sim *sim, const int64_t *iparam, const int window[3],
                           const ngridi_kernels *kernels) {
    if (iparam != sim->iparam) memcpy(sim->iparam, iparam, sizeof sim->iparam);
    memcpy(sim->window, window, sizeof sim->window);
    sim->kernels = kernels;
}

int ngridi_sim_set_window(ngrid_sim *sim, const int window[3]) {
    if (!memcmp(window, sim->window, sizeof sim->window)) return NGRID_OK;
    int64_t next[NGRIDI_IPARAMS];
    memcpy(next, sim->iparam, sizeof next);
    next[NGRID_PARAM_NG_RADIUS - 100] = ngridi_window_largest(window);
    const ngridi_kernels *kernels;
    int status = ngridi_variant_select(sim, next, window, &kernels);
    if (status == NGRID_OK) ngridi_variant_commit(sim, next, window, kernels);
    return status;
}
