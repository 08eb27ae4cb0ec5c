/* ngrid-view: the state one viewer run shares between its modules. */
#ifndef NGRID_VIEW_APP_H
#define NGRID_VIEW_APP_H

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "view_camera.h"
#include "view_options.h"
#include "view_render.h"
#include "view_sim.h"

typedef struct view_app {
    view_options opt;
    GLFWwindow *window;
    view_camera cam;
    view_renderer renderer;
    view_sim sim;
    int color;         /* VIEW_COLOR_* */
    float value_range; /* the color ramp spans [0, value_range] */
    int drag_button;   /* GLFW mouse button held, or -1 */
    int drag_pan;      /* the drag pans instead of orbiting */
    double cursor_x, cursor_y;
    int grabbing; /* the collider key is held: the sphere follows the mouse */
} view_app;

#endif
