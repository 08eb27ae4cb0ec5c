/* ngrid-view: drawing. Particles are point sprites shaded as spheres (flat
 * discs in 2D) and colored by a per-particle value; the box is a wire frame,
 * the collider a wire sphere (circle in 2D). */
#ifndef NGRID_VIEW_RENDER_H
#define NGRID_VIEW_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "gl_loader.h"
#include "view_camera.h"

typedef struct view_renderer {
    uint32_t dims;
    GLuint point_program, line_program;
    GLint point_mvp, point_size, point_max_size, point_scale, point_sphere;
    GLint line_mvp, line_place, line_color;
    GLuint particle_vao, particle_vbo;
    size_t particle_bytes;   /* size of the particle buffer's store */
    uint32_t particle_count; /* particles in the buffer, 0 after a failed unmap */
    GLuint box_vao, box_vbo, sphere_vao, sphere_vbo;
    GLsizei box_vertices, sphere_vertices;
    float max_point_size;
} view_renderer;

typedef struct view_frame {
    int width, height; /* framebuffer pixels */
    const view_camera *cam;
    float box_lo, box_hi;
    float particle_radius;
    float collider[4];    /* centre, radius */
    float value_scale;    /* value * value_scale in [0, 1] picks the color */
    int collider_grabbed; /* draw the collider highlighted */
} view_frame;

/* Compiles the shaders and makes the static geometry. Returns 0, or -1 with
 * the reason in err. Needs a current GL 3.3 core context with gl loaded. */
int view_render_init(view_renderer *r, uint32_t dims, char *err, size_t cap);
void view_render_free(view_renderer *r);

/* Maps the particle buffer for `count` particles, write only: *pos gets
 * count*dims floats (particle-major, as ngrid_sim_read_state writes them),
 * *value count floats. Returns 0, or -1 when GL could not map it. */
int view_render_map(view_renderer *r, uint32_t count, float **pos, float **value);
/* Ends the write; the frame draws nothing if GL lost the buffer meanwhile. */
void view_render_unmap(view_renderer *r);

void view_render_draw(view_renderer *r, const view_frame *f);

#endif
