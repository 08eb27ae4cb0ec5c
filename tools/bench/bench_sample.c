/* ngrid-bench: sampling the exact comparison over a run. */
#include "bench_sample.h"

#include <stdio.h>
#include <string.h>

int bench_metric_status(bench_session *s, int status, const char *column, char *what, size_t cap) {
    char key[512], text[768];
    const char *msg;
    if (status != NGRID_ERR_UNSUPPORTED) {
        if (status != NGRID_OK) snprintf(what, cap, "measuring %s", column);
        return status;
    }
    msg = bench_session_errmsg(s, status);
    snprintf(key, sizeof(key), "metric %s %s", column, msg);
    snprintf(text, sizeof(text), "%s unavailable (%s): its field is left empty", column, msg);
    bench_session_note_once(s, key, text);
    return NGRID_OK;
}

int bench_optional_status(bench_session *s, int status, const char *column, char *what,
                          size_t cap) {
    char key[512], text[768];
    const char *msg;
    if (status != NGRID_ERR_INVALID_ARG) return bench_metric_status(s, status, column, what, cap);
    msg = bench_session_errmsg(s, status);
    snprintf(key, sizeof(key), "optional %s %s", column, msg);
    snprintf(text, sizeof(text), "%s not known to this library build (%s): its field is left empty",
             column, msg);
    bench_session_note_once(s, key, text);
    return NGRID_OK;
}

void bench_sampler_init(bench_sampler *sp, bench_session *s, int skip_force) {
    memset(sp, 0, sizeof(*sp));
    sp->s = s;
    sp->skip_force = skip_force;
}

enum { SAMPLE_RECALL, SAMPLE_PENETRATION, SAMPLE_FORCE };

static const int sample_metrics[3] = {NGRID_METRIC_CONTACT_RECALL, NGRID_METRIC_MAX_PENETRATION,
                                      NGRID_METRIC_FORCE_ERROR};
static const char *const sample_columns[3] = {"recall", "penetration", "force error"};

/* One metric of a sample. INVALID_ARG of recall and force error is their
 * "undefined on this state" (the library says why in its message), not a
 * failure: the state has no contacts, or no exact contact force. */
static int take_one(bench_sampler *sp, ngrid_sim *sim, int k, bench_metric *m, char *what,
                    size_t cap) {
    m->status = NGRID_ERR_UNSUPPORTED;
    m->value = 0.0;
    if (sp->unsupported[k]) return NGRID_OK;
    m->status = ngrid_sim_measure(sim, sample_metrics[k], &m->value);
    if (m->status == NGRID_ERR_INVALID_ARG && k != SAMPLE_PENETRATION) return NGRID_OK;
    if (m->status == NGRID_ERR_UNSUPPORTED) sp->unsupported[k] = 1;
    return bench_metric_status(sp->s, m->status, sample_columns[k], what, cap);
}

int bench_sampler_take(bench_sampler *sp, ngrid_sim *sim, bench_sample *out, char *what,
                       size_t cap) {
    double t0 = bench_now_s();
    int status = take_one(sp, sim, SAMPLE_RECALL, &out->recall, what, cap);
    if (status == NGRID_OK)
        status = take_one(sp, sim, SAMPLE_PENETRATION, &out->penetration, what, cap);
    out->force_error.status = NGRID_ERR_STATE;
    if (status == NGRID_OK && !sp->skip_force)
        status = take_one(sp, sim, SAMPLE_FORCE, &out->force_error, what, cap);
    if (status != NGRID_OK) return status;
    /* measure returns its value on the host: the device work is done. */
    sp->ms_sum += (bench_now_s() - t0) * 1e3;
    sp->taken++;
    if (out->recall.status == NGRID_OK) {
        if (sp->recall_n == 0 || out->recall.value < sp->recall_min)
            sp->recall_min = out->recall.value;
        sp->recall_sum += out->recall.value;
        sp->recall_n++;
    }
    if (out->penetration.status == NGRID_OK) {
        if (sp->penetration_n == 0 || out->penetration.value > sp->penetration_max)
            sp->penetration_max = out->penetration.value;
        sp->penetration_n++;
    }
    if (out->force_error.status == NGRID_OK) {
        sp->force_sum += out->force_error.value;
        sp->force_n++;
    }
    return NGRID_OK;
}

static bench_metric metric_of(int defined, double value) {
    bench_metric m;
    m.status = defined ? NGRID_OK : NGRID_ERR_STATE;
    m.value = defined ? value : 0.0;
    return m;
}

void bench_sampler_summary(const bench_sampler *sp, bench_metric *recall_min,
                           bench_metric *recall_mean, bench_metric *penetration_max,
                           bench_metric *force_error_mean) {
    *recall_min = metric_of(sp->recall_n > 0, sp->recall_min);
    *recall_mean = metric_of(sp->recall_n > 0, sp->recall_sum / (sp->recall_n ? sp->recall_n : 1));
    *penetration_max = metric_of(sp->penetration_n > 0, sp->penetration_max);
    *force_error_mean = metric_of(sp->force_n > 0, sp->force_sum / (sp->force_n ? sp->force_n : 1));
}

int bench_sample_due(int step, int total, int every) {
    return step == 0 || step == total || step % every == 0;
}
