/* The window's shape: a radius per lattice axis. Once the lattice follows
 * the particles' extents its axes still differ in how far a contact reaches
 * in cells (a settled layer's lattice is thin along the vertical, and its
 * contacts reach further there), so the cheapest window meeting a recall
 * target is rarely a cube (measured on the 3D scenes: 15-68% of the cube's
 * cells at 99.5%). The recall check bins every contact by its per-axis
 * offset; from that every window's recall is one table lookup. */
#include "internal.h"

#define SLOTS NGRIDI_MAX_RADIUS_SLOTS
#define BINS NGRIDI_CHECK_BINS

void ngridi_recall_table_fill(const double *hist, ngridi_recall_table *out) {
    double all = 0.0;
    for (int b = 0; b < NGRIDI_CHECK_HISTOGRAM; b++)
        all += hist[b];
    /* Summed-volume table: within[z][y][x] counts offsets <= (x, y, z). */
    for (int z = 0; z < SLOTS; z++)
        for (int y = 0; y < SLOTS; y++)
            for (int x = 0; x < SLOTS; x++) {
                double v = hist[x + BINS * (y + BINS * z)];
                if (x) v += out->at[z][y][x - 1];
                if (y) v += out->at[z][y - 1][x];
                if (z) v += out->at[z - 1][y][x];
                if (x && y) v -= out->at[z][y - 1][x - 1];
                if (x && z) v -= out->at[z - 1][y][x - 1];
                if (y && z) v -= out->at[z - 1][y - 1][x];
                if (x && y && z) v += out->at[z - 1][y - 1][x - 1];
                out->at[z][y][x] = v;
            }
    for (int z = 0; z < SLOTS; z++)
        for (int y = 0; y < SLOTS; y++)
            for (int x = 0; x < SLOTS; x++)
                out->at[z][y][x] = all > 0.0 ? out->at[z][y][x] / all : 1.0;
}

double ngridi_window_recall(const ngridi_recall_table *t, const int window[3]) {
    return t->at[window[2]][window[1]][window[0]];
}

double ngridi_window_cells(const int window[3]) {
    return (2.0 * window[0] + 1.0) * (2.0 * window[1] + 1.0) * (2.0 * window[2] + 1.0);
}

int ngridi_window_largest(const int window[3]) {
    int m = window[0] > window[1] ? window[0] : window[1];
    return m > window[2] ? m : window[2];
}

int ngridi_window_meets(const ngridi_recall_table *now, const ngridi_recall_table *trend,
                        const int window[3], double aim) {
    double recall = ngridi_window_recall(now, window);
    double then = trend ? ngridi_window_recall(trend, window) : recall;
    /* The lattice keeps drifting as it did since the last check. */
    double fall = then > recall ? then - recall : 0.0;
    return recall - fall >= aim;
}

int ngridi_window_cheapest(const ngridi_recall_table *now, const ngridi_recall_table *trend,
                           double aim, uint32_t dims, int out[3]) {
    int found = 0, z_first = dims == 3 ? 1 : 0, z_last = dims == 3 ? NGRIDI_MAX_RADIUS : 0;
    double best_cells = 0.0;
    int best_largest = 0;
    for (int z = z_first; z <= z_last; z++)
        for (int y = 1; y <= NGRIDI_MAX_RADIUS; y++)
            for (int x = 1; x <= NGRIDI_MAX_RADIUS; x++) {
                int w[3] = {x, y, z};
                if (!ngridi_window_meets(now, trend, w, aim)) continue;
                double cells = ngridi_window_cells(w);
                int largest = ngridi_window_largest(w);
                if (found &&
                    (cells > best_cells || (cells == best_cells && largest >= best_largest)))
                    continue;
                found = 1;
                best_cells = cells;
                best_largest = largest;
                out[0] = x;
                out[1] = y;
                out[2] = z;
            }
    return found;
}

int ngridi_window_within(const int inner[3], const int outer[3]) {
    return inner[0] <= outer[0] && inner[1] <= outer[1] && inner[2] <= outer[2];
}

void ngridi_window_of_radius(int r, uint32_t dims, int out[3]) {
    out[0] = out[1] = r;
    out[2] = dims == 3 ? r : 0;
}
