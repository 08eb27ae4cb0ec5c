/* What each search costs on this device, for NGRID_PARAM_LEAST_COST: the
 * step before each recall check has its organize and gather timed on the
 * device (ngridi_enqueue keeps the events), and the check books the time
 * under the exact fallback (the uniform grid) or the window's largest radius; from those the check
 * asks whether the uniform grid is the cheaper way to meet the recall target. */
#include <stdlib.h>

#include "method.h"

/* Steps between timings of the search not in use, as costs change with the
 * scene: one check interval in EXPLORE_STEPS runs the dearer one. */
#define EXPLORE_STEPS 300

/* The search in use gives way only to one timed this much cheaper, so that
 * timing noise does not flip it at every check. */
#define COST_MARGIN 0.9

void ngridi_check_release(ngrid_sim *sim) {
    ngridi_check *c = &sim->check;
    if (c->timed_first) clReleaseEvent(c->timed_first);
    if (c->timed_last) clReleaseEvent(c->timed_last);
    c->timed_first = c->timed_last = NULL;
}

static double blend(double old, double ms) { return old < 0.0 ? ms : 0.5 * (old + ms); }

/* Books the timed step's search under what ran in it. */
int ngridi_cost_harvest(ngrid_sim *sim) {
    ngridi_check *c = &sim->check;
    if (!c->timed_first) return NGRID_OK;
    double ms = 0.0;
    int status = ngridi_event_span_ms(sim->ctx, c->timed_first, c->timed_last, &ms);
    ngridi_check_release(sim);
    if (status != NGRID_OK) return status;
    if (c->timed_method == ngridi_method_reference()->id) {
        c->ms_ug = blend(c->ms_ug, ms);
        c->ug_timed_at = sim->steps_done;
    } else {
        int slot = ngridi_window_largest(c->timed_window);
        double cells = ngridi_window_cells(c->timed_window);
        /* Another window of the same largest radius: scaled to this one's cells. */
        double before = c->ms_ng[slot] < 0.0 ? -1.0 : c->ms_ng[slot] * cells / c->ms_ng_cells[slot];
        c->ms_ng[slot] = blend(before, ms);
        c->ms_ng_cells[slot] = cells;
        c->ng_timed_at = sim->steps_done;
    }
    return NGRID_OK;
}

void ngridi_cost_book_check(ngrid_sim *sim, double ms) {
    sim->check.ms_on_window = blend(sim->check.ms_on_window, ms);
}

/* The ms per step of window w: the search of the timed window nearest in
 * largest radius, scaled by window cells (the sort's share does not grow,
 * so this errs dear), and its recall checks, which the uniform grid needs
 * far less often (measured: a check of the 3D pile at 32,768, 7-8 ms, was
 * 2.3x the window's step); < 0 if no window was timed. */
static double window_cost(const ngridi_check *c, const int w[3]) {
    int near = -1, r = ngridi_window_largest(w);
    for (int t = 1; t <= NGRIDI_MAX_RADIUS; t++)
        if (c->ms_ng[t] >= 0.0 && (near < 0 || abs(t - r) < abs(near - r))) near = t;
    if (near < 0) return -1.0;
    /* Checked as often as now while the window runs; from the fallback, at the first interval. */
    uint32_t every = c->fallback ? NGRIDI_CHECK_EVERY : c->interval;
    double checks = c->ms_on_window > 0.0 ? c->ms_on_window / every : 0.0;
    return c->ms_ng[near] * ngridi_window_cells(w) / c->ms_ng_cells[near] + checks;
}

/* Whether the uniform grid should run instead of the window need, which
 * meets the aim: when timed cheaper, and for one interval in EXPLORE_STEPS,
 * whichever is dearer, to keep both timings current. */
int ngridi_cost_prefers_uniform_grid(const ngrid_sim *sim, const int need[3]) {
    const ngridi_check *c = &sim->check;
    double window = window_cost(c, need), grid = c->ms_ug;
    if (window < 0.0) return 0; /* time the window first */
    if (grid < 0.0) return 1;
    int cheaper = c->fallback ? window >= COST_MARGIN * grid : grid < COST_MARGIN * window;
    /* The window is re-timed only where its estimate leaves it a chance. */
    uint64_t now = sim->steps_done;
    if (cheaper && now - c->ng_timed_at >= EXPLORE_STEPS && window < grid / COST_MARGIN) return 0;
    if (!cheaper && !c->fallback && now - c->ug_timed_at >= EXPLORE_STEPS) return 1;
    return cheaper;
}
