/* ngrid-view: the simulation behind the window, driven only through the
 * public ngrid API: stepping, the key toggles, the per-frame read back and
 * the once-a-second statistics. Messages for the user go to stderr. */
#ifndef NGRID_VIEW_SIM_H
#define NGRID_VIEW_SIM_H

#include <stddef.h>
#include <stdint.h>

#include <ngrid/ngrid.h>

#include "view_options.h"

#define VIEW_BRUTE_MAX_PARTICLES 65536u

typedef struct view_sim {
    ngrid_context *ctx;
    ngrid_sim *sim;
    uint32_t count, dims;
    int method, radius, integrator, scene;
    uint64_t seed;
    int steps_per_frame;
    int paused, step_requested;
    float *vel;       /* count*dims, for the speed colors */
    uint32_t *counts; /* count, for the contact colors */
    float box_lo, box_hi, particle_radius;
    float collider[4];
    double ms_sum; /* device ms of the steps since the last statistics */
    int ms_steps;
    double ms_per_step; /* < 0: not measured yet */
    double recall;      /* < 0: undefined (no contacts) or not measured */
    double estimate;    /* the library's live recall estimate; < 0: none yet */
    uint32_t window[3]; /* the window's radius per axis (ngrid_sim_window_radius) */
} view_sim;

/* Creates the context and the simulation, sets the options' method and
 * radius and loads the scene. Returns 0, or -1 after one line on stderr. */
int view_sim_open(view_sim *vs, const view_options *opt);
void view_sim_close(view_sim *vs);

/* Runs this frame's steps (none while paused, one after `n`). Returns 0, or
 * -1 after one line on stderr (the simulation failed). */
int view_sim_advance(view_sim *vs);

/* Reads the state into pos (count*dims floats) and one color value per
 * particle into value (speed, or contact count); *value_max gets the largest.
 * Returns 0, or -1 after one line on stderr. */
int view_sim_read(view_sim *vs, int color, float *pos, float *value, float *value_max);

/* Measures recall and averages ms per step since the last call. */
void view_sim_statistics(view_sim *vs);

/* The keys. Each prints what it did, or why it did nothing. */
void view_sim_cycle_method(view_sim *vs);
void view_sim_change_radius(view_sim *vs, int delta);
void view_sim_cycle_integrator(view_sim *vs);
int view_sim_load(view_sim *vs, int scene); /* -1 after a message if it failed */
void view_sim_set_collider(view_sim *vs, const float centre[3]);

/* "ngrid-view  N=4096  ng r=2  0.84 ms/step  recall 0.998" (+ "  paused"). */
void view_sim_title(const view_sim *vs, char *buf, size_t cap);

#endif
