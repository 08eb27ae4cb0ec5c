/* The search methods as one table; what runs a search goes through it. */
#include <stddef.h>

#include "method.h"

/* By id, every id 1..NGRIDI_METHOD_LAST filled; the first exact one is the
 * metrics' reference and the neighborhood grid's fallback. */
static const ngridi_method *const methods[] = {
    [NGRID_METHOD_NEIGHBORHOOD_GRID] = &ngridi_neighborhood_grid,
    [NGRID_METHOD_UNIFORM_GRID] = &ngridi_uniform_grid,
    [NGRID_METHOD_BRUTE_FORCE] = &ngridi_brute_force,
};
#define METHOD_SLOTS ((int)(sizeof methods / sizeof methods[0]))
typedef char ngridi_method_table_matches_last[METHOD_SLOTS == NGRIDI_METHOD_LAST + 1 ? 1 : -1];

const ngridi_method *ngridi_method_of(int id) {
    return id >= 0 && id < METHOD_SLOTS ? methods[id] : NULL;
}

const ngridi_method *ngridi_method_reference(void) {
    for (int id = 1; id < METHOD_SLOTS; id++)
        if (methods[id] && methods[id]->exact) return methods[id];
    return NULL;
}

const char *ngrid_method_name(int method) {
    const ngridi_method *m = ngridi_method_of(method);
    return m ? m->name : NULL;
}

int ngridi_search_method(const ngrid_sim *sim) {
    int method = (int)sim->iparam[NGRID_PARAM_METHOD - 100];
    if (!ngridi_method_of(method)->exact && sim->check.fallback)
        return ngridi_method_reference()->id;
    return method;
}

int ngridi_method_search(ngrid_sim *sim, ngridi_state *st, int method) {
    const ngridi_method *m = ngridi_method_of(method);
    int status = m->exact ? ngridi_state_reserve_overlap(sim, st) : NGRID_OK;
    if (status == NGRID_OK) status = m->search(sim, st);
    if (!m->keeps_lattice_order) st->lattice_valid = 0;
    return status;
}

int ngridi_method_list(ngrid_sim *sim, ngridi_state *st, int method) {
    const ngridi_method *m = ngridi_method_of(method);
    int status = m->list(sim, st);
    if (!m->keeps_lattice_order) st->lattice_valid = 0;
    return status;
}

void ngridi_methods_release(ngrid_sim *sim) {
    for (int id = 1; id < METHOD_SLOTS; id++)
        if (methods[id] && methods[id]->release) methods[id]->release(sim);
}
