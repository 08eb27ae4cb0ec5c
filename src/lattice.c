/* The neighborhood grid's lattice on the host: its shape (the first
 * release's near-cube, or cells in proportion to the particles' extents)
 * and the first placement of the particles into it by median splits. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

void ngridi_lattice_shape(uint32_t n, uint32_t dims, uint32_t shape[3]) {
    uint32_t e = 0;
    while ((1u << e) < n)
        e++;
    if (dims == 2) {
        shape[0] = 1u << ((e + 1) / 2);
        shape[1] = 1u << (e / 2);
        shape[2] = 1;
    } else {
        shape[0] = 1u << ((e + 2) / 3);
        shape[1] = 1u << ((e + 1) / 3);
        shape[2] = 1u << (e / 3);
    }
}

uint32_t ngridi_lattice_capacity(uint32_t n, uint32_t dims) {
    uint32_t cubic[3];
    ngridi_lattice_shape(n, dims, cubic);
    uint64_t cubic_cells = (uint64_t)cubic[0] * cubic[1] * cubic[2];
    /* Rounding a proportional shape up to n cells wastes at most a slab of
     * its finest axis: n/8 covers every axis of 8 cells or more. */
    uint64_t spare = (uint64_t)n + n / 8 + 64;
    return (uint32_t)(cubic_cells > spare ? cubic_cells : spare);
}

float ngridi_select_kth(float *v, uint32_t count, uint32_t k) {
    uint32_t lo = 0, hi = count - 1;
    while (lo < hi) {
        float pivot = v[lo + (hi - lo) / 2];
        uint32_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot)
                i++;
            while (v[j] > pivot)
                j--;
            if (i <= j) {
                float t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                if (j == 0) break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return v[k];
    }
    return v[k];
}

/* Sample size for the extents' percentiles: enough for 0.5% tails. */
#define EXTENT_SAMPLE 8192

static uint64_t cells_of(const uint32_t s[3]) { return (uint64_t)s[0] * s[1] * s[2]; }

void ngridi_lattice_shape_auto(const float *pos, uint32_t n, uint32_t dims, double radius,
                               uint32_t capacity, uint32_t shape[3]) {
    /* Extents between the 0.5th and 99.5th percentiles, so a few particles
     * sprayed far away do not stretch the lattice. The sample is pseudo-
     * random (a stride would alias with a lattice start) and seeded, so the
     * same positions give the same shape. */
    uint32_t samples = n < EXTENT_SAMPLE ? n : EXTENT_SAMPLE;
    float *axis_values = malloc(samples * sizeof *axis_values);
    double extent[3] = {1.0, 1.0, 1.0};
    for (uint32_t a = 0; a < dims; a++) {
        double lo = 0.0, hi = 0.0;
        uint64_t rng = 0x9E3779B97F4A7C15ull;
        if (axis_values) {
            for (uint32_t i = 0; i < samples; i++) {
                uint32_t id = samples == n ? i : (uint32_t)(ngridi_splitmix64(&rng) % n);
                axis_values[i] = pos[(size_t)id * dims + a];
            }
            lo = ngridi_select_kth(axis_values, samples, (uint32_t)(0.005 * (samples - 1)));
            hi = ngridi_select_kth(axis_values, samples, (uint32_t)(0.995 * (samples - 1) + 0.5));
        }
        extent[a] = hi - lo + 2.0 * radius;
    }
    free(axis_values);
    double volume = 1.0;
    for (uint32_t a = 0; a < dims; a++)
        volume *= extent[a];
    double per_length = pow((double)n / volume, 1.0 / dims);
    uint32_t s[3] = {1, 1, 1};
    for (uint32_t a = 0; a < dims; a++) {
        double cells = floor(extent[a] * per_length + 0.5);
        s[a] = cells < 1.0 ? 1u : (cells > n ? n : (uint32_t)cells);
    }
    /* Up to n cells along the axis whose cells are widest, then down along
     * the axis whose cells are narrowest while n still fit. */
    while (cells_of(s) < n) {
        uint32_t widest = 0;
        for (uint32_t a = 1; a < dims; a++)
            if (extent[a] / s[a] > extent[widest] / s[widest]) widest = a;
        s[widest]++;
    }
    for (;;) {
        int narrowest = -1;
        for (uint32_t a = 0; a < dims; a++) {
            if (s[a] < 2 || cells_of(s) / s[a] * (s[a] - 1) < n) continue;
            if (narrowest < 0 || extent[a] / s[a] < extent[narrowest] / s[narrowest])
                narrowest = (int)a;
        }
        if (narrowest < 0) break;
        s[narrowest]--;
    }
    if (cells_of(s) > capacity) ngridi_lattice_shape(n, dims, s);
    memcpy(shape, s, sizeof s);
}

/* (coordinate, id) as one integer ordered as the device's sort_key
 * (cl/ngrid_sort.cl): monotonic float bits, -0 as +0, then the id. */
static uint64_t sort_key(float coordinate, uint32_t id) {
    float f = coordinate + 0.0f;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    u ^= (u >> 31) ? 0xFFFFFFFFu : 0x80000000u;
    return ((uint64_t)u << 32) | id;
}

static int compare_keys(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Sorts ids[0..count) by axis a. */
static void sort_ids(const float *pos, uint32_t dims, uint32_t a, uint32_t *ids, uint32_t count,
                     uint64_t *keys) {
    for (uint32_t i = 0; i < count; i++)
        keys[i] = sort_key(pos[(size_t)ids[i] * dims + a], ids[i]);
    qsort(keys, count, sizeof *keys, compare_keys);
    for (uint32_t i = 0; i < count; i++)
        ids[i] = (uint32_t)keys[i];
}

/* Median splits of ids[0..count) along order[level..dims), blocks of
 * block[level] cells; writes each id's lattice coordinates. */
static void split(const float *pos, uint32_t dims, const uint32_t *order, const uint64_t *block,
                  uint32_t level, uint32_t *ids, uint32_t count, uint64_t *keys,
                  uint32_t (*where)[3]) {
    uint32_t a = order[level];
    sort_ids(pos, dims, a, ids, count, keys);
    for (uint64_t first = 0, index = 0; first < count; first += block[level], index++) {
        uint32_t part = (uint32_t)(count - first < block[level] ? count - first : block[level]);
        for (uint32_t i = 0; i < part; i++)
            where[ids[first + i]][a] = (uint32_t)index;
        if (level + 1 < dims && level + 1 < 3)
            split(pos, dims, order, block, level + 1, ids + first, part, keys, where);
    }
}

int ngridi_lattice_place(const float *pos, uint32_t n, uint32_t dims, const uint32_t shape[3],
                         uint32_t *id_of_cell) {
    uint64_t cells = cells_of(shape);
    uint64_t *keys = malloc((size_t)n * sizeof *keys);
    uint32_t *ids = malloc((size_t)n * sizeof *ids);
    uint32_t(*where)[3] = calloc(n, sizeof *where);
    if (!keys || !ids || !where) {
        free(keys);
        free(ids);
        free(where);
        return NGRID_ERR_OUT_OF_MEMORY;
    }
    /* Median splits, the axes of most cells first: each block holds the
     * smallest coordinates of the one it was cut from, so every line of
     * every axis ends sorted, and the axis of fewest cells (a layer's
     * thickness) is sorted last, within the smallest blocks, where local
     * order matters most (measured: recall at r = 2 on a collapsed block
     * 0.98 against 0.71 with that axis split first). Spare cells end every
     * line: a block fills its first sub-blocks first. */
    uint32_t order[3] = {0, 1, 2};
    for (uint32_t i = 0; i < dims; i++)
        for (uint32_t j = i + 1; j < dims; j++)
            if (shape[order[j]] > shape[order[i]] ||
                (shape[order[j]] == shape[order[i]] && order[j] > order[i])) {
                uint32_t t = order[i];
                order[i] = order[j];
                order[j] = t;
            }
    uint64_t block[3];
    uint64_t rest = cells;
    for (uint32_t level = 0; level < dims; level++) {
        rest /= shape[order[level]];
        block[level] = rest;
    }
    for (uint32_t i = 0; i < n; i++)
        ids[i] = i;
    split(pos, dims, order, block, 0, ids, n, keys, where);
    for (uint64_t c = 0; c < cells; c++)
        id_of_cell[c] = UINT32_MAX;
    for (uint32_t i = 0; i < n; i++)
        id_of_cell[where[i][0] + shape[0] * (where[i][1] + (uint64_t)shape[1] * where[i][2])] = i;
    free(keys);
    free(ids);
    free(where);
    return NGRID_OK;
}
