/* Lattice helpers for the suites that link ngrid_internal: read the raw
 * lattice through ngridi_sim_read_lattice, check the sorted state, and walk
 * the extended Moore window the way the gather does. */
#ifndef NGRID_TEST_LATTICE_H
#define NGRID_TEST_LATTICE_H

#include "test_util.h"

#include "internal.h"

typedef struct ngt_lattice {
    uint32_t n, dims;
    uint32_t shape[3]; /* cells per axis; z is 1 in 2D */
    uint32_t cells;
    float *pos4, *vel4; /* cells float4 records each */
} ngt_lattice;

/* The lattice shape the design asks for: powers of two, product the smallest
 * power of two >= n, exponents split evenly with x getting the surplus. */
void ngt_expected_shape(uint32_t n, uint32_t dims, uint32_t shape[3]);

/* Reads the sim's lattice; fails the test unless its shape holds the
 * particles within the capacity, and is the expected (cubic) one under
 * NGRID_LATTICE_CUBIC. */
ngt_lattice ngt_read_lattice(ngrid_context *ctx, ngrid_sim *sim);
void ngt_free_lattice(ngt_lattice *l);

/* The id in cell c (the bits of pos.w); ids >= n are sentinels. */
uint32_t ngt_cell_id(const ngt_lattice *l, uint32_t c);

/* Fails the test unless the lattice holds every particle once with the
 * positions pos (id order, bit-exact; z = 0 in 2D) and the rest of the cells
 * hold sentinels at +inf. */
void ngt_check_permutation(const ngt_lattice *l, const float *pos, const char *what);

/* Fails the test unless every line along every axis strictly increases in
 * (coordinate, id): the sorted state of a full sort. */
void ngt_check_order(const ngt_lattice *l, const char *what);

/* Overwrites the coordinates of every particle's record with pos (id order),
 * e.g. to see the lattice as it was before a step's integration. */
void ngt_lattice_set_positions(ngt_lattice *l, const float *pos);

/* Both of the above. */
void ngt_check_sorted(const ngt_lattice *l, const float *pos, const char *what);

/* Calls visit(ctx, id, other_id) for each non-sentinel cell and each
 * non-sentinel cell of its window of radius r (clipped, itself excluded). */
typedef void (*ngt_window_visit)(void *ctx, uint32_t id, uint32_t other, const float *a,
                                 const float *b);
void ngt_window_walk(const ngt_lattice *l, uint32_t r, ngt_window_visit visit, void *ctx);
/* The same over a window of radius window[a] along axis a (z 0 in 2D). */
void ngt_window_walk_box(const ngt_lattice *l, const int window[3], ngt_window_visit visit,
                         void *ctx);

/* Contacts per id that the window of radius r finds on the lattice, computed
 * as the device does (ngt_contact). counts has n entries. */
void ngt_window_counts(const ngt_lattice *l, uint32_t r, float radius, uint32_t *counts);
void ngt_window_counts_box(const ngt_lattice *l, const int window[3], float radius,
                           uint32_t *counts);

/* The candidate lists of the window, as ngridi_reference_step takes them:
 * *start gets n+1 offsets, *cand the ids (both malloc'ed, free them). */
void ngt_window_candidates(const ngt_lattice *l, uint32_t r, uint32_t **start, uint32_t **cand);

#endif /* NGRID_TEST_LATTICE_H */
