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
