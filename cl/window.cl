/* The window as a test on lattice offsets, for the kernels that list pairs
 * beyond it (the recall check in hash.cl, the completion in
 * ngrid_gather.cl). Reads no build option: the window is an argument.
 * Needs nothing. */

/* Whether a lattice offset (|dx|, |dy|, |dz| in cells) lies in the window:
 * the pairs the gather finds itself, which the completion and the recall
 * check's lists leave to it. */
inline int in_window(int dx, int dy, int dz, int4 window) {
    return dx <= window.x && dy <= window.y && dz <= window.z;
}
