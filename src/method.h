/* The search methods as one table (method.c), in the spirit of Box2D's
 * contact register: each method is one file exporting one descriptor, and
 * the sim, the metrics and the public names iterate the table. A new method
 * is its file, its line in method.c's table and its extern here, and its id
 * (ngrid.h, NGRIDI_METHOD_LAST); nothing else names methods. */
#ifndef NGRID_METHOD_H
#define NGRID_METHOD_H

#include "internal.h"

typedef struct ngridi_method {
    int id;           /* NGRID_METHOD_x: its index in the table */
    const char *name; /* ngrid_method_name: what the bench and the viewer take */
    int exact;        /* finds every contact, and each record's deepest overlap */
    /* Leaves the records in lattice order (else the neighborhood grid sorts
     * them again before its next search). */
    int keeps_lattice_order;
    /* Lanes its vector-lane kernels run at most; 0: the context's width. */
    uint32_t max_lane_width;
    /* Organizes st and collides: impulses into st->force, contacts per id
     * into st->counts, and for an exact method the overlaps into
     * st->overlap. Scratch the method keeps is the sim's, shared by every
     * state. */
    int (*search)(ngrid_sim *sim, ngridi_state *st);
    /* Organizes st as search does, then lists each record's partners for
     * the position solver (ngridi_position_list_args) instead of colliding. */
    int (*list)(ngrid_sim *sim, ngridi_state *st);
    /* Frees that scratch; NULL when it keeps none. */
    void (*release)(ngrid_sim *sim);
} ngridi_method;

extern const ngridi_method ngridi_neighborhood_grid;
extern const ngridi_method ngridi_uniform_grid;
extern const ngridi_method ngridi_brute_force;

/* The method with this id, or NULL. */
const ngridi_method *ngridi_method_of(int id);
/* The exact method the metrics measure against and the neighborhood grid
 * falls back to: the table's first exact one. */
const ngridi_method *ngridi_method_reference(void);
/* The method a step's search runs: the reference while the neighborhood
 * grid falls back to it, else NGRID_PARAM_METHOD. */
int ngridi_search_method(const ngrid_sim *sim);
/* Runs method's search on st, as its descriptor says. */
int ngridi_method_search(ngrid_sim *sim, ngridi_state *st, int method);
/* Runs method's list on st, as its descriptor says. */
int ngridi_method_list(ngrid_sim *sim, ngridi_state *st, int method);
/* Frees every method's scratch. */
void ngridi_methods_release(ngrid_sim *sim);

#endif /* NGRID_METHOD_H */
