#include "test_lattice.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ngt_expected_shape(uint32_t n, uint32_t dims, uint32_t shape[3]) {
    uint32_t e = 0;
    while ((UINT64_C(1) << e) < n)
        e++;
    if (dims == 3) {
        shape[0] = 1u << ((e + 2) / 3);
        shape[1] = 1u << ((e + 1) / 3);
        shape[2] = 1u << (e / 3);
    } else {
        shape[0] = 1u << ((e + 1) / 2);
        shape[1] = 1u << (e / 2);
        shape[2] = 1;
    }
}

ngt_lattice ngt_read_lattice(ngrid_context *ctx, ngrid_sim *sim) {
    ngt_lattice l;
    l.n = sim->particle_count;
    l.dims = sim->dims;
    uint32_t cubic[3];
    ngt_expected_shape(l.n, l.dims, cubic);
    NGT_OK(ctx, ngrid_sim_lattice_shape(sim, l.shape));
    int64_t lattice = 0;
    NGT_OK(ctx, ngrid_sim_get_param_i(sim, NGRID_PARAM_LATTICE, &lattice));
    uint64_t cells = (uint64_t)l.shape[0] * l.shape[1] * l.shape[2];
    int cubic_differs = lattice == NGRID_LATTICE_CUBIC && memcmp(cubic, l.shape, sizeof cubic);
    if (cubic_differs || cells < l.n || cells > sim->cell_capacity ||
        (l.dims == 2 && l.shape[2] != 1))
        fail_msg("n=%u dims=%u lattice %d: shape %ux%ux%u (cubic %ux%ux%u, capacity %u)",
                 (unsigned)l.n, (unsigned)l.dims, (int)lattice, (unsigned)l.shape[0],
                 (unsigned)l.shape[1], (unsigned)l.shape[2], (unsigned)cubic[0], (unsigned)cubic[1],
                 (unsigned)cubic[2], (unsigned)sim->cell_capacity);
    l.cells = l.shape[0] * l.shape[1] * l.shape[2];
    assert_int_equal(sim->cells, l.cells);
    l.pos4 = ngt_alloc(sizeof(float) * 4 * l.cells);
    l.vel4 = ngt_alloc(sizeof(float) * 4 * l.cells);
    NGT_OK(ctx, ngridi_sim_read_lattice(sim, l.pos4, l.vel4, l.cells));
    return l;
}

void ngt_free_lattice(ngt_lattice *l) {
    free(l->pos4);
    free(l->vel4);
    l->pos4 = l->vel4 = NULL;
}

uint32_t ngt_cell_id(const ngt_lattice *l, uint32_t c) {
    uint32_t id;
    memcpy(&id, &l->pos4[4 * (size_t)c + 3], sizeof id);
    return id;
}

/* Key of cell c along axis a: (coordinate, id), lexicographic. */
static int key_less(const ngt_lattice *l, uint32_t c0, uint32_t c1, uint32_t a) {
    float x0 = l->pos4[4 * (size_t)c0 + a], x1 = l->pos4[4 * (size_t)c1 + a];
    if (x0 < x1) return 1;
    if (x0 > x1) return 0;
    return ngt_cell_id(l, c0) < ngt_cell_id(l, c1);
}

void ngt_check_permutation(const ngt_lattice *l, const float *pos, const char *what) {
    const uint32_t n = l->n, dims = l->dims;
    unsigned char *seen = ngt_alloc(n);
    uint32_t sentinels = 0;
    for (uint32_t c = 0; c < l->cells; c++) {
        uint32_t id = ngt_cell_id(l, c);
        const float *p = &l->pos4[4 * (size_t)c];
        if (id >= n) {
            sentinels++;
            for (uint32_t a = 0; a < dims; a++) {
                if (!(isinf(p[a]) && p[a] > 0)) {
                    fail_msg("%s: sentinel id %u in cell %u has coordinate %u = %g", what,
                             (unsigned)id, (unsigned)c, (unsigned)a, (double)p[a]);
                }
            }
            continue;
        }
        if (seen[id]) fail_msg("%s: id %u appears twice (cell %u)", what, (unsigned)id, c);
        seen[id] = 1;
        for (uint32_t a = 0; a < dims; a++) {
            if (memcmp(&p[a], &pos[(size_t)id * dims + a], sizeof(float)) != 0) {
                fail_msg("%s: id %u in cell %u: coordinate %u is %.9g, expected %.9g", what,
                         (unsigned)id, (unsigned)c, (unsigned)a, (double)p[a],
                         (double)pos[(size_t)id * dims + a]);
            }
        }
        if (dims == 2 && p[2] != 0.0f) {
            fail_msg("%s: 2D id %u has z = %g", what, (unsigned)id, (double)p[2]);
        }
    }
    free(seen);
    if (sentinels != l->cells - n) {
        fail_msg("%s: %u sentinels, expected %u", what, (unsigned)sentinels,
                 (unsigned)(l->cells - n));
    }
}

void ngt_check_order(const ngt_lattice *l, const char *what) {
    const uint32_t dims = l->dims;
    const uint32_t Lx = l->shape[0], Ly = l->shape[1], Lz = l->shape[2];
    const uint32_t stride[3] = {1, Lx, Lx * Ly};
    uint32_t bad[3] = {0, 0, 0}, first[3] = {0, 0, 0};
    for (uint32_t a = 0; a < dims; a++) {
        for (uint32_t c = 0; c < l->cells; c++) {
            uint32_t xyz[3] = {c % Lx, (c / Lx) % Ly, c / (Lx * Ly)};
            if (xyz[a] + 1 >= l->shape[a]) continue;
            if (!key_less(l, c, c + stride[a], a) && bad[a]++ == 0) first[a] = c;
        }
    }
    for (uint32_t a = 0; a < dims; a++) {
        if (bad[a] == 0) continue;
        uint32_t c = first[a], next = c + stride[a];
        fail_msg("%s: lattice %ux%ux%u: %u out-of-order neighbour pairs along axis %u "
                 "(x:%u y:%u z:%u); first at cell (%u,%u,%u) [id %u, %.9g] then [id %u, %.9g]",
                 what, (unsigned)Lx, (unsigned)Ly, (unsigned)Lz, (unsigned)bad[a], (unsigned)a,
                 (unsigned)bad[0], (unsigned)bad[1], (unsigned)bad[2], (unsigned)(c % Lx),
                 (unsigned)((c / Lx) % Ly), (unsigned)(c / (Lx * Ly)), (unsigned)ngt_cell_id(l, c),
                 (double)l->pos4[4 * (size_t)c + a], (unsigned)ngt_cell_id(l, next),
                 (double)l->pos4[4 * (size_t)next + a]);
    }
}

void ngt_check_sorted(const ngt_lattice *l, const float *pos, const char *what) {
    ngt_check_permutation(l, pos, what);
    ngt_check_order(l, what);
}

void ngt_lattice_set_positions(ngt_lattice *l, const float *pos) {
    for (uint32_t c = 0; c < l->cells; c++) {
        uint32_t id = ngt_cell_id(l, c);
        if (id >= l->n) continue;
        for (uint32_t a = 0; a < l->dims; a++) {
            l->pos4[4 * (size_t)c + a] = pos[(size_t)id * l->dims + a];
        }
    }
}

void ngt_window_walk(const ngt_lattice *l, uint32_t r, ngt_window_visit visit, void *ctx) {
    const int window[3] = {(int)r, (int)r, l->dims == 3 ? (int)r : 0};
    ngt_window_walk_box(l, window, visit, ctx);
}

void ngt_window_walk_box(const ngt_lattice *l, const int window[3], ngt_window_visit visit,
                         void *ctx) {
    const int Lx = (int)l->shape[0], Ly = (int)l->shape[1], Lz = (int)l->shape[2];
    const int rx = window[0], ry = window[1], rz = window[2];
    for (int z = 0; z < Lz; z++) {
        for (int y = 0; y < Ly; y++) {
            for (int x = 0; x < Lx; x++) {
                uint32_t c = (uint32_t)(x + Lx * (y + Ly * z));
                uint32_t id = ngt_cell_id(l, c);
                if (id >= l->n) continue;
                for (int dz = -rz; dz <= rz; dz++) {
                    int zz = z + dz;
                    if (zz < 0 || zz >= Lz) continue;
                    for (int dy = -ry; dy <= ry; dy++) {
                        int yy = y + dy;
                        if (yy < 0 || yy >= Ly) continue;
                        for (int dx = -rx; dx <= rx; dx++) {
                            int xx = x + dx;
                            if (xx < 0 || xx >= Lx) continue;
                            uint32_t o = (uint32_t)(xx + Lx * (yy + Ly * zz));
                            uint32_t other = ngt_cell_id(l, o);
                            if (o == c || other >= l->n) continue;
                            visit(ctx, id, other, &l->pos4[4 * (size_t)c], &l->pos4[4 * (size_t)o]);
                        }
                    }
                }
            }
        }
    }
}

typedef struct count_walk {
    uint32_t *counts;
    uint32_t dims;
    float two_r;
} count_walk;

static void count_visit(void *ctx, uint32_t id, uint32_t other, const float *a, const float *b) {
    count_walk *w = (count_walk *)ctx;
    (void)other;
    w->counts[id] += (uint32_t)ngt_contact(a, b, w->dims, w->two_r);
}

void ngt_window_counts(const ngt_lattice *l, uint32_t r, float radius, uint32_t *counts) {
    const int window[3] = {(int)r, (int)r, l->dims == 3 ? (int)r : 0};
    ngt_window_counts_box(l, window, radius, counts);
}

void ngt_window_counts_box(const ngt_lattice *l, const int window[3], float radius,
                           uint32_t *counts) {
    count_walk w = {counts, l->dims, 2.0f * radius};
    memset(counts, 0, sizeof(uint32_t) * l->n);
    ngt_window_walk_box(l, window, count_visit, &w);
}

typedef struct cand_walk {
    uint32_t *start; /* n+1: first a per-id count, then the offsets */
    uint32_t *cand;  /* NULL on the counting pass */
    uint32_t *fill;
} cand_walk;

static void cand_visit(void *ctx, uint32_t id, uint32_t other, const float *a, const float *b) {
    cand_walk *w = (cand_walk *)ctx;
    (void)a;
    (void)b;
    if (w->cand == NULL) {
        w->start[id + 1]++;
    } else {
        w->cand[w->start[id] + w->fill[id]++] = other;
    }
}

void ngt_window_candidates(const ngt_lattice *l, uint32_t r, uint32_t **start, uint32_t **cand) {
    cand_walk w;
    w.start = ngt_alloc(sizeof(uint32_t) * ((size_t)l->n + 1));
    w.cand = NULL;
    w.fill = ngt_alloc(sizeof(uint32_t) * l->n);
    ngt_window_walk(l, r, cand_visit, &w);
    for (uint32_t i = 0; i < l->n; i++)
        w.start[i + 1] += w.start[i];
    w.cand = ngt_alloc(sizeof(uint32_t) * ((size_t)w.start[l->n] + 1));
    ngt_window_walk(l, r, cand_visit, &w);
    free(w.fill);
    *start = w.start;
    *cand = w.cand;
}
