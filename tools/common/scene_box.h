/* The box a tool runs a scene in (ngrid-bench and ngrid-view --box): one rule
 * shared by both, through the public API only.
 *
 * SCALED: the box grows with the particle count so that every scene fills the
 * same fraction of it at every N. The paper scene is a lattice of side s (the
 * smallest integer with s^dims >= N) at spacing 2R from the box's low corner,
 * so its block is b = s * 2R long; the box is [-b, b] on every axis and the
 * block fills 1/2^dims of it (3D: one eighth, as the 32,768 block fills the
 * [-1, 1] box; 2D: one quarter). The collider's centre and radius scale by b
 * (the library's defaults are those of a b = 1 box). The other scenes use the
 * paper scene's box at that N.
 * FIXED: the library's [-1, 1] box and collider, as the NVIDIA sample has. */
#ifndef NGRID_TOOLS_SCENE_BOX_H
#define NGRID_TOOLS_SCENE_BOX_H

#include <ngrid/ngrid.h>

#include <stddef.h>
#include <stdint.h>

#define SCENE_BOX_SCALED 1
#define SCENE_BOX_FIXED 2

/* "scaled" or "fixed"; "?" for another value. */
const char *scene_box_name(int mode);

/* SCENE_BOX_* of a name, or -1. */
int scene_box_lookup(const char *name);

/* The paper lattice's side: the smallest s with s^dims >= n (dims 2 or 3). */
uint32_t scene_box_side(uint32_t n, int dims);

/* The scaled box's half-width b = side * 2 * particle_radius. */
double scene_box_scaled_half(uint32_t n, int dims, double particle_radius);

/* Sets sim's box (and collider) for mode before its scene is loaded; call it
 * once, on a sim whose box and collider parameters are still the library's
 * defaults. half > 0 forces that half-width instead of the rule's (a scene
 * carried over from another sim's box); 0 applies the rule to the sim's own
 * particle count, dims and radius. *half_out (may be NULL) gets the box's
 * half-width in use (FIXED: read back from the sim). Returns an NGRID status;
 * on failure what[cap] names the parameter that failed. */
int scene_box_apply(ngrid_sim *sim, int mode, uint32_t n, int dims, double half, double *half_out,
                    char *what, size_t cap);

#endif /* NGRID_TOOLS_SCENE_BOX_H */
