/* ngrid-bench stress: the bad input scenarios. NaN/Inf in write_state must
 * be rejected with the state bitwise unchanged; every parameter value just
 * outside its bounds must be rejected with the parameter unchanged. */
#include "bench_stress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int states_equal(const float *a, const float *b, size_t values) {
    return memcmp(a, b, values * sizeof(float)) == 0;
}

void stress_nan_state(struct stress *st, const struct stress_run *run) {
    const uint32_t n = run->particles;
    const int steps = run->steps;
    const size_t values = (size_t)n * run->dims;
    struct stress_setup su = run->su;
    ngrid_sim *sim[2] = {NULL, NULL};
    float *pos = malloc(values * sizeof(float)), *vel = malloc(values * sizeof(float));
    float *bad = malloc(values * sizeof(float)), *pos2 = malloc(values * sizeof(float));
    float *vel2 = malloc(values * sizeof(float));
    struct stress_row r;
    char what[128] = "", fails[400] = "";
    const float nan = (float)NAN, inf = (float)INFINITY;
    /* Which array gets the bad value, where, and what. */
    struct {
        int in_vel;
        size_t at;
        float value;
        const char *name;
    } cases[4];
    int status = NGRID_OK, k, rejected = 0, unchanged = 0, twin_equal = 0;
    double nf = 0, esc = 0, pen = 0;

    cases[0].in_vel = 0, cases[0].at = 0, cases[0].value = nan, cases[0].name = "NaN in pos";
    cases[1].in_vel = 0, cases[1].at = values - 1, cases[1].value = inf,
    cases[1].name = "+Inf in pos";
    cases[2].in_vel = 1, cases[2].at = values / 2, cases[2].value = -inf,
    cases[2].name = "-Inf in vel";
    cases[3].in_vel = 1, cases[3].at = values - 1, cases[3].value = nan,
    cases[3].name = "NaN in vel";

    if (!pos || !vel || !bad || !pos2 || !vel2) {
        bench_progress_note(&st->s.progress, "%s: out of host memory", run->label);
        st->s.runs_failed++;
        goto done;
    }
    /* Two sims, the same scene and steps: the second gets no bad writes. */
    for (k = 0; k < 2; k++) {
        bench_config c = run->cfg;
        if (stress_open_run(st, run, &c, &su, &sim[k]) != NGRID_OK) goto done;
        status = ngrid_sim_step(sim[k], (uint32_t)steps);
        if (status == NGRID_OK) status = ngrid_sim_finish(sim[k]);
        if (status != NGRID_OK) {
            snprintf(what, sizeof(what), "ngrid_sim_step");
            goto failed;
        }
    }
    status = ngrid_sim_read_state(sim[0], pos, vel, n);
    if (status != NGRID_OK) {
        snprintf(what, sizeof(what), "reading the state");
        goto failed;
    }
    for (k = 0; k < 4; k++) {
        const float *src = cases[k].in_vel ? vel : pos;
        int got;
        memcpy(bad, src, values * sizeof(float));
        bad[cases[k].at] = cases[k].value;
        got = cases[k].in_vel ? ngrid_sim_write_state(sim[0], pos, bad, n)
                              : ngrid_sim_write_state(sim[0], bad, vel, n);
        status = ngrid_sim_read_state(sim[0], pos2, vel2, n);
        if (status != NGRID_OK) {
            snprintf(what, sizeof(what), "reading the state");
            goto failed;
        }
        if (got == NGRID_ERR_INVALID_ARG) rejected++;
        if (states_equal(pos, pos2, values) && states_equal(vel, vel2, values)) unchanged++;
        if (got != NGRID_ERR_INVALID_ARG || !states_equal(pos, pos2, values) ||
            !states_equal(vel, vel2, values)) {
            size_t used = strlen(fails);
            snprintf(fails + used, sizeof(fails) - used, "%s%s: %s%s", used ? "; " : "",
                     cases[k].name,
                     got == NGRID_ERR_INVALID_ARG ? "rejected" : ngrid_status_string(got),
                     states_equal(pos, pos2, values) && states_equal(vel, vel2, values)
                         ? ""
                         : ", state changed");
        }
    }
    /* Nothing hidden changed either: both sims step on alike. */
    for (k = 0; k < 2 && status == NGRID_OK; k++) {
        status = ngrid_sim_step(sim[k], (uint32_t)steps);
        if (status == NGRID_OK) status = ngrid_sim_finish(sim[k]);
    }
    if (status == NGRID_OK) status = ngrid_sim_read_state(sim[0], pos, vel, n);
    if (status == NGRID_OK) status = ngrid_sim_read_state(sim[1], pos2, vel2, n);
    if (status != NGRID_OK) {
        snprintf(what, sizeof(what), "stepping on after the bad writes");
        goto failed;
    }
    twin_equal = states_equal(pos, pos2, values) && states_equal(vel, vel2, values);
    status = ngrid_sim_measure(sim[0], NGRID_METRIC_NONFINITE, &nf);
    if (status == NGRID_OK) status = ngrid_sim_measure(sim[0], NGRID_METRIC_ESCAPED, &esc);
    if (status == NGRID_OK) status = ngrid_sim_measure(sim[0], NGRID_METRIC_MAX_PENETRATION, &pen);
    if (status != NGRID_OK) {
        snprintf(what, sizeof(what), "measuring");
        goto failed;
    }
    stress_row_init(&r, run, &run->cfg);
    r.steps = 2 * steps;
    r.time_step = su.dt;
    r.has_metrics = 1;
    r.nonfinite = nf;
    r.escaped = esc;
    r.penetration = pen;
    r.pass = rejected == 4 && unchanged == 4 && twin_equal && nf == 0;
    snprintf(r.detail, sizeof(r.detail),
             "%d of 4 bad writes (NaN/+Inf in pos, -Inf/NaN in vel) rejected with INVALID_ARG, "
             "%d of 4 left the state bitwise unchanged; %d steps on, it %s a sim that got none%s%s",
             rejected, unchanged, steps, twin_equal ? "equals" : "DIFFERS from",
             fails[0] ? "; " : "", fails);
    ngrid_sim_destroy(sim[0]);
    ngrid_sim_destroy(sim[1]);
    sim[0] = sim[1] = NULL;
    stress_row_done(st, &r);
    goto done;
failed:
    ngrid_sim_destroy(sim[1]);
    sim[1] = NULL;
    stress_run_failed(st, sim[0], run, status, what);
    sim[0] = NULL;
done:
    ngrid_sim_destroy(sim[0]);
    ngrid_sim_destroy(sim[1]);
    free(pos);
    free(vel);
    free(bad);
    free(pos2);
    free(vel2);
}

/* The value a parameter holds, as a double either kind. */
static int get_value(ngrid_sim *sim, int param, int is_int, double *out) {
    int64_t i;
    int status;
    if (!is_int) return ngrid_sim_get_param_f(sim, param, out);
    status = ngrid_sim_get_param_i(sim, param, &i);
    *out = (double)i;
    return status;
}

struct bounds_tally {
    int tried, rejected, params;
    char fails[512];
};

/* One value that must be refused with INVALID_ARG, the parameter unchanged. */
static void expect_rejected(ngrid_sim *sim, int param, int is_int, int as_int, double value,
                            struct bounds_tally *t) {
    double before = 0, after = 0;
    int got, ok;
    get_value(sim, param, is_int, &before);
    got = as_int ? ngrid_sim_set_param_i(sim, param, (int64_t)value)
                 : ngrid_sim_set_param_f(sim, param, value);
    get_value(sim, param, is_int, &after);
    ok = got == NGRID_ERR_INVALID_ARG && memcmp(&before, &after, sizeof(before)) == 0;
    t->tried++;
    if (ok) {
        t->rejected++;
    } else {
        size_t used = strlen(t->fails);
        if (used + 80 < sizeof(t->fails))
            snprintf(t->fails + used, sizeof(t->fails) - used, "%s%d=%.17g via set_param_%s: %s%s",
                     used ? "; " : "", param, value, as_int ? "i" : "f", ngrid_status_string(got),
                     memcmp(&before, &after, sizeof(before)) == 0 ? "" : ", value changed");
    }
}

void stress_param_bounds(struct stress *st, const struct stress_run *run) {
    bench_config cfg = run->cfg;
    struct stress_setup su = run->su;
    struct bounds_tally t;
    struct stress_row r;
    ngrid_sim *sim;
    char what[128] = "";
    int param, status;
    double nf = 0, box_max = 0, radius = 0;

    memset(&t, 0, sizeof(t));
    if (stress_open_run(st, run, &cfg, &su, &sim) != NGRID_OK) return;
    /* Every parameter the library knows (integer ones are 1xx, float 2xx). */
    for (param = 100; param < 300; param++) {
        double lo, hi;
        int is_int = param < 200;
        if (ngrid_param_bounds(param, &lo, &hi) != NGRID_OK) continue;
        t.params++;
        if (is_int) {
            expect_rejected(sim, param, 1, 1, lo - 1, &t);
            expect_rejected(sim, param, 1, 1, hi + 1, &t);
            expect_rejected(sim, param, 1, 0, lo, &t); /* the wrong kind */
        } else {
            expect_rejected(sim, param, 0, 0, nextafter(lo, -INFINITY), &t);
            expect_rejected(sim, param, 0, 0, nextafter(hi, INFINITY), &t);
            expect_rejected(sim, param, 0, 0, NAN, &t);
            expect_rejected(sim, param, 0, 0, INFINITY, &t);
            expect_rejected(sim, param, 0, 0, -INFINITY, &t);
            expect_rejected(sim, param, 0, 1, 0, &t); /* the wrong kind */
        }
    }
    /* Unknown parameters, and a box no wider than a particle (the header:
     * BOX_MIN must stay below BOX_MAX). */
    expect_rejected(sim, 99, 1, 1, 0, &t);
    expect_rejected(sim, 299, 0, 0, 0, &t);
    status = ngrid_sim_get_param_f(sim, NGRID_PARAM_BOX_MAX, &box_max);
    if (status == NGRID_OK)
        status = ngrid_sim_get_param_f(sim, NGRID_PARAM_PARTICLE_RADIUS, &radius);
    if (status == NGRID_OK) {
        expect_rejected(sim, NGRID_PARAM_BOX_MIN, 0, 0, box_max, &t);
        expect_rejected(sim, NGRID_PARAM_BOX_MIN, 0, 0, box_max - radius, &t);
    }
    /* And it still runs. */
    if (status == NGRID_OK) status = ngrid_sim_step(sim, (uint32_t)run->steps);
    if (status == NGRID_OK) status = ngrid_sim_finish(sim);
    if (status == NGRID_OK) status = ngrid_sim_measure(sim, NGRID_METRIC_NONFINITE, &nf);
    if (status != NGRID_OK) {
        snprintf(what, sizeof(what), "stepping after the rejected values");
        stress_run_failed(st, sim, run, status, what);
        return;
    }
    stress_row_init(&r, run, &run->cfg);
    r.steps = run->steps;
    r.has_metrics = 0;
    r.pass = t.rejected == t.tried && nf == 0;
    snprintf(r.detail, sizeof(r.detail),
             "%d of %d values rejected with INVALID_ARG and the parameter unchanged, over %d "
             "parameters: lo-1 and hi+1 (integer), the next double outside [lo, hi], NaN, "
             "+-Inf (float), the wrong kind, 2 unknown parameters, a box no wider than 2R%s%s",
             t.rejected, t.tried, t.params, t.fails[0] ? "; not rejected: " : "", t.fails);
    ngrid_sim_destroy(sim);
    stress_row_done(st, &r);
}
