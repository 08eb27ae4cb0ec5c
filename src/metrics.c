/* Metrics on the current state (ngrid_sim_measure). */
#include "internal.h"

int ngrid_sim_measure(ngrid_sim *sim, int metric, double *value) {
    if (!sim) return NGRID_ERR_INVALID_ARG;
    NGRIDI_FAIL_IF(sim->ctx, !value, NGRID_ERR_INVALID_ARG, "measure: value is NULL");
    NGRIDI_FAIL_IF(sim->ctx, metric < NGRID_METRIC_CONTACT_RECALL || metric > NGRID_METRIC_NONFINITE,
                   NGRID_ERR_INVALID_ARG, "measure: unknown metric %d", metric);
    return ngridi_fail(sim->ctx, NGRID_ERR_UNSUPPORTED,
                       "measure: metric %d needs the exact methods, not built yet", metric);
}
