/* Metrics on the current state (ngrid_sim_measure). Everything runs on the
 * device: searches on a copy of the state (so the state never changes),
 * per-particle values, then work-group partial sums that the host finishes
 * in double precision. */
#include <math.h>
#include <stdlib.h>

#include "method.h"

#define REDUCE_GROUP 256

static size_t reduce_groups(size_t count) { return (count + REDUCE_GROUP - 1) / REDUCE_GROUP; }

static int probe_reserve(ngrid_sim *sim) {
    ngrid_context *ctx = sim->ctx;
    ngridi_probe_buffers *b = &sim->probe;
    size_t by_id = (size_t)sim->particle_count * 4 * sizeof(cl_float);
    size_t values = (size_t)sim->cell_capacity * 2; /* >= 2 per particle for the force error */
    int status = ngridi_state_reserve(sim, &b->state);
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &b->by_id[0], by_id);
    if (status == NGRID_OK) status = ngridi_buffer_reserve(ctx, &b->by_id[1], by_id);
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &b->values, values * sizeof(cl_float));
    if (status == NGRID_OK)
        status = ngridi_buffer_reserve(ctx, &b->partials,
                                       (reduce_groups(values) * 2 + 2) * sizeof(cl_float));
    return status;
}

void ngridi_probe_release(ngrid_sim *sim) {
    ngridi_probe_buffers *b = &sim->probe;
    ngridi_state_release(&b->state);
    cl_mem *const all[] = {&b->by_id[0], &b->by_id[1], &b->values, &b->partials};
    ngridi_buffers_release(all, sizeof all / sizeof all[0]);
}

/* Sums (or maxima) of `stride` interleaved series of `count` values each. */
static int reduce(ngrid_sim *sim, cl_mem values, uint32_t count, uint32_t stride, int op,
                  double *out) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->reduce;
    size_t groups = reduce_groups(count);
    cl_uint n = count, s = stride, o = (cl_uint)op;
    cl_int err = CL_SUCCESS;
    err |= clSetKernelArg(k, 0, sizeof(cl_mem), &values);
    err |= clSetKernelArg(k, 1, sizeof n, &n);
    err |= clSetKernelArg(k, 2, sizeof s, &s);
    err |= clSetKernelArg(k, 3, sizeof o, &o);
    err |= clSetKernelArg(k, 4, sizeof(cl_mem), &sim->probe.partials);
    err |= clSetKernelArg(k, 5, REDUCE_GROUP * sizeof(cl_float), NULL);
    NGRIDI_CL(ctx, err);
    int status = ngridi_enqueue(sim, k, groups * REDUCE_GROUP, REDUCE_GROUP, 0);
    if (status != NGRID_OK) return status;
    float *partials = malloc(groups * stride * sizeof *partials);
    NGRIDI_FAIL_IF(ctx, !partials, NGRID_ERR_OUT_OF_MEMORY, "measure: out of host memory");
    err = clEnqueueReadBuffer(ctx->queue, sim->probe.partials, CL_TRUE, 0,
                              groups * stride * sizeof *partials, partials, 0, NULL, NULL);
    if (err == CL_SUCCESS) {
        for (uint32_t j = 0; j < stride; j++) {
            double acc = 0.0;
            for (size_t g = 0; g < groups; g++) {
                double v = partials[g * stride + j];
                acc = op == NGRIDI_REDUCE_SUM ? acc + v : (g == 0 || v > acc ? v : acc);
            }
            out[j] = acc;
        }
    }
    free(partials);
    NGRIDI_CL(ctx, err);
    return NGRID_OK;
}

/* Runs `method`'s search on the probe, a copy of the state (which stays as
 * it was): its contact total, its impulses in id order (by_id may be NULL). */
static int probe_search(ngrid_sim *sim, int method, double *contacts, cl_mem by_id) {
    ngrid_context *ctx = sim->ctx;
    ngridi_probe_buffers *b = &sim->probe;
    ngridi_state *probe = &b->state;
    int status = ngridi_state_copy(sim, &sim->state, probe);
    if (status == NGRID_OK) status = ngridi_method_search(sim, probe, method);
    cl_uint records = sim->cells, n = sim->particle_count;
    if (status == NGRID_OK && contacts) {
        cl_kernel k = sim->kernels->counts_values;
        cl_int err = clSetKernelArg(k, 0, sizeof(cl_mem), &probe->counts);
        err |= clSetKernelArg(k, 1, sizeof(cl_mem), &b->values);
        err |= clSetKernelArg(k, 2, sizeof n, &n);
        status = err == CL_SUCCESS ? ngridi_enqueue(sim, k, n, 0, 0)
                                   : ngridi_fail_cl(ctx, err, "clSetKernelArg(counts_values)");
        if (status == NGRID_OK) status = reduce(sim, b->values, n, 1, NGRIDI_REDUCE_SUM, contacts);
    }
    if (status == NGRID_OK && by_id) {
        cl_kernel k = sim->kernels->scatter_by_id;
        cl_int err = clSetKernelArg(k, 0, sizeof(cl_mem), &probe->pos[probe->cur]);
        err |= clSetKernelArg(k, 1, sizeof(cl_mem), &probe->force);
        err |= clSetKernelArg(k, 2, sizeof(cl_mem), &by_id);
        err |= clSetKernelArg(k, 3, sizeof records, &records);
        err |= clSetKernelArg(k, 4, sizeof n, &n);
        status = err == CL_SUCCESS ? ngridi_enqueue(sim, k, records, 0, 0)
                                   : ngridi_fail_cl(ctx, err, "clSetKernelArg(scatter_by_id)");
    }
    return status;
}

static int state_sum(ngrid_sim *sim, int which, double *value) {
    ngrid_context *ctx = sim->ctx;
    cl_kernel k = sim->kernels->metric_values;
    ngridi_physics phys;
    ngridi_physics_from_sim(sim, &phys);
    cl_uint records = sim->cells, metric = (cl_uint)which;
    cl_int err = CL_SUCCESS;
    err |= clSetKernelArg(k, 0, sizeof(cl_mem), &sim->state.pos[sim->state.cur]);
    err |= clSetKernelArg(k, 1, sizeof(cl_mem), &sim->state.vel[sim->state.cur]);
    err |= clSetKernelArg(k, 2, sizeof(cl_mem), &sim->probe.values);
    err |= clSetKernelArg(k, 3, sizeof records, &records);
    err |= clSetKernelArg(k, 4, sizeof metric, &metric);
    err |= clSetKernelArg(k, 5, sizeof phys, &phys);
    NGRIDI_CL(ctx, err);
    int status = ngridi_enqueue(sim, k, records, 0, 0);
    return status == NGRID_OK ? reduce(sim, sim->probe.values, records, 1, NGRIDI_REDUCE_SUM, value)
                              : status;
}

static int contact_recall(ngrid_sim *sim, int method, double *value) {
    double found = 0.0, exact = 0.0;
    int status = probe_search(sim, method, &found, NULL);
    if (status == NGRID_OK) status = probe_search(sim, ngridi_method_reference()->id, &exact, NULL);
    if (status != NGRID_OK) return status;
    NGRIDI_FAIL_IF(sim->ctx, exact == 0.0, NGRID_ERR_INVALID_ARG,
                   "measure: the state has no contacts, so contact recall is undefined");
    *value = found / exact;
    return NGRID_OK;
}

static int force_error(ngrid_sim *sim, int method, double *value) {
    ngridi_probe_buffers *b = &sim->probe;
    int status = probe_search(sim, method, NULL, b->by_id[0]);
    if (status == NGRID_OK)
        status = probe_search(sim, ngridi_method_reference()->id, NULL, b->by_id[1]);
    if (status != NGRID_OK) return status;
    cl_kernel k = sim->kernels->force_error_values;
    cl_uint n = sim->particle_count;
    cl_int err = clSetKernelArg(k, 0, sizeof(cl_mem), &b->by_id[0]);
    err |= clSetKernelArg(k, 1, sizeof(cl_mem), &b->by_id[1]);
    err |= clSetKernelArg(k, 2, sizeof(cl_mem), &b->values);
    err |= clSetKernelArg(k, 3, sizeof n, &n);
    NGRIDI_CL(sim->ctx, err);
    status = ngridi_enqueue(sim, k, n, 0, 0);
    double sums[2] = {0.0, 0.0};
    if (status == NGRID_OK) status = reduce(sim, b->values, n, 2, NGRIDI_REDUCE_SUM, sums);
    if (status != NGRID_OK) return status;
    NGRIDI_FAIL_IF(sim->ctx, sums[1] == 0.0, NGRID_ERR_INVALID_ARG,
                   "measure: the exact contact force is zero, so the force error is undefined");
    *value = sqrt(sums[0] / sums[1]);
    return NGRID_OK;
}

static int max_penetration(ngrid_sim *sim, double *value) {
    int status = probe_search(sim, ngridi_method_reference()->id, NULL, NULL);
    double deepest = 0.0;
    if (status == NGRID_OK)
        status = reduce(sim, sim->probe.state.overlap, sim->cells, 1, NGRIDI_REDUCE_MAX, &deepest);
    if (status != NGRID_OK) return status;
    *value = deepest / sim->fparam[NGRID_PARAM_PARTICLE_RADIUS - 200];
    return NGRID_OK;
}

int ngrid_sim_measure(ngrid_sim *sim, int metric, double *value) {
    if (!sim) return NGRID_ERR_INVALID_ARG;
    ngrid_context *ctx = sim->ctx;
    NGRIDI_FAIL_IF(ctx, !value, NGRID_ERR_INVALID_ARG, "measure: value is NULL");
    NGRIDI_FAIL_IF(ctx,
                   metric < NGRID_METRIC_CONTACT_RECALL || metric > NGRID_METRIC_FALLBACK_STEPS,
                   NGRID_ERR_INVALID_ARG, "measure: unknown metric %d", metric);
    int method = (int)sim->iparam[NGRID_PARAM_METHOD - 100];
    if (metric == NGRID_METRIC_FALLBACK_STEPS) {
        *value = (double)sim->check.fallback_steps;
        return NGRID_OK;
    }
    if (metric == NGRID_METRIC_RECALL_ESTIMATE) {
        if (ngridi_method_of(method)->exact || sim->check.fallback) {
            *value = 1.0; /* an exact search runs */
            return NGRID_OK;
        }
        NGRIDI_FAIL_IF(ctx, sim->check.estimate < 0.0, NGRID_ERR_STATE,
                       "measure: no recall check has run yet (the neighborhood grid checks "
                       "every %d steps with NGRID_LATTICE_AUTO or a recall target)",
                       NGRIDI_CHECK_EVERY);
        *value = sim->check.estimate;
        return NGRID_OK;
    }
    int status = probe_reserve(sim);
    if (status != NGRID_OK) return status;
    switch (metric) {
    case NGRID_METRIC_CONTACT_RECALL: return contact_recall(sim, ngridi_search_method(sim), value);
    case NGRID_METRIC_FORCE_ERROR: return force_error(sim, ngridi_search_method(sim), value);
    case NGRID_METRIC_KINETIC_ENERGY: return state_sum(sim, NGRIDI_VALUE_KINETIC, value);
    case NGRID_METRIC_TOTAL_ENERGY: return state_sum(sim, NGRIDI_VALUE_TOTAL, value);
    case NGRID_METRIC_MAX_PENETRATION: return max_penetration(sim, value);
    case NGRID_METRIC_ESCAPED: return state_sum(sim, NGRIDI_VALUE_ESCAPED, value);
    default: return state_sum(sim, NGRIDI_VALUE_NONFINITE, value);
    }
}
