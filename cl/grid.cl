/* The uniform grid's cells of positions, for its own kernels (hash.cl) and
 * the position solver's list (position.cl). Needs ngrid_shared.h
 * (ngridi_grid). */

/* The cell of a position, clamped to the grid: outside the box means the
 * border cell, never a wrap-around. */
inline int4 grid_cell(float4 p, ngridi_grid G) {
    float4 f = floor((p - (float4)(G.origin)) * G.inv_cell);
    int4 c = convert_int4_sat(f);
    c = clamp(c, (int4)(0), (int4)((int)G.size[0] - 1, (int)G.size[1] - 1, (int)G.size[2] - 1, 0));
#if NG_DIMS == 2
    c.z = 0;
#endif
    c.w = 0;
    return c;
}

inline uint grid_index(int4 c, ngridi_grid G) {
    return (uint)c.x + G.size[0] * ((uint)c.y + G.size[1] * (uint)c.z);
}

/* The block of cells within `reach` cells of p's on each axis, clipped to
 * the grid: the inclusive bounds per axis (z 0..0 in 2D). */
inline void grid_block(float4 p, ngridi_grid G, int reach, int *x0, int *x1, int *y0, int *y1,
                       int *z0, int *z1) {
    int4 c = grid_cell(p, G);
    *x0 = max(c.x - reach, 0);
    *x1 = min(c.x + reach, (int)G.size[0] - 1);
    *y0 = max(c.y - reach, 0);
    *y1 = min(c.y + reach, (int)G.size[1] - 1);
#if NG_DIMS == 3
    *z0 = max(c.z - reach, 0);
    *z1 = min(c.z + reach, (int)G.size[2] - 1);
#else
    *z0 = *z1 = 0;
#endif
}
