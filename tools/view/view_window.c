/* ngrid-view: window, context, keys and mouse. */
#include "view_window.h"

#include <stdio.h>
#include <string.h>

#include "gl_loader.h"
#include "tool_names.h"

static char glfw_error[256] = "";

static void on_glfw_error(int code, const char *description) {
    snprintf(glfw_error, sizeof glfw_error, "%s (GLFW error 0x%x)",
             description ? description : "unknown", code);
}

void view_window_print_help(void) {
    printf("ngrid-view keys\n"
           "  space    pause / run\n"
           "  n        one step (pauses)\n"
           "  m        cycle method ng / ug / brute (brute up to %u particles)\n"
           "  + / -    neighborhood grid radius r\n"
           "  1 - 4    scene paper / random / clustered / dam\n"
           "  r        reload the scene\n"
           "  i        cycle integrator (unsupported ones are skipped)\n"
           "  c        color by speed / by contact count\n"
           "  s (hold) the collider sphere follows the mouse\n"
           "  v        reset the view\n"
           "  h        this help\n"
           "  q, Esc   quit\n"
           "mouse: left drag orbits (pans in 2D), right or shift+left drag pans, wheel zooms\n",
           VIEW_BRUTE_MAX_PARTICLES);
    fflush(stdout);
}

static void move_collider(view_app *app) {
    int w, h;
    float centre[3];
    glfwGetWindowSize(app->window, &w, &h);
    view_camera_unproject(&app->cam, w, h, app->cursor_x, app->cursor_y, app->sim.collider, centre);
    view_sim_set_collider(&app->sim, centre);
}

void view_window_press(view_app *app, unsigned int c) {
    GLFWwindow *window = app->window;
    view_sim *vs = &app->sim;
    switch (c) {
    case ' ':
        vs->paused = !vs->paused;
        fprintf(stderr, "ngrid-view: %s\n", vs->paused ? "paused" : "running");
        break;
    case 'n':
        vs->paused = 1;
        vs->step_requested = 1;
        break;
    case 'm': view_sim_cycle_method(vs); break;
    case '+':
    case '=': view_sim_change_radius(vs, +1); break;
    case '-':
    case '_': view_sim_change_radius(vs, -1); break;
    case '1':
    case '2':
    case '3':
    case '4':
        if (view_sim_load(vs, (int)(c - '0')) == 0)
            fprintf(stderr, "ngrid-view: scene %s\n", tool_scene_name(vs->scene));
        break;
    case 'r':
        if (view_sim_load(vs, vs->scene) == 0)
            fprintf(stderr, "ngrid-view: scene %s reloaded\n", tool_scene_name(vs->scene));
        break;
    case 'i': view_sim_cycle_integrator(vs); break;
    case 'c':
        app->color = app->color == VIEW_COLOR_SPEED ? VIEW_COLOR_CONTACTS : VIEW_COLOR_SPEED;
        app->value_range = 0.0f;
        fprintf(stderr, "ngrid-view: color by %s\n",
                app->color == VIEW_COLOR_SPEED ? "speed" : "contact count");
        break;
    case 'v': view_camera_reset(&app->cam, (int)vs->dims, vs->box_lo, vs->box_hi); break;
    case 'h': view_window_print_help(); break;
    case 'q': glfwSetWindowShouldClose(window, GLFW_TRUE); break;
    default: break; /* 's' is a held key, handled in on_key */
    }
}

static void on_char(GLFWwindow *window, unsigned int c) {
    view_window_press(glfwGetWindowUserPointer(window), c);
}

static void on_key(GLFWwindow *window, int key, int scancode, int action, int mods) {
    view_app *app = glfwGetWindowUserPointer(window);
    (void)scancode;
    (void)mods;
    if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS) glfwSetWindowShouldClose(window, GLFW_TRUE);
    if (key == GLFW_KEY_S && action != GLFW_REPEAT) {
        app->grabbing = action == GLFW_PRESS;
        if (app->grabbing) move_collider(app);
    }
}

static void on_mouse_button(GLFWwindow *window, int button, int action, int mods) {
    view_app *app = glfwGetWindowUserPointer(window);
    if (action == GLFW_PRESS && app->drag_button < 0) {
        app->drag_button = button;
        app->drag_pan =
            button != GLFW_MOUSE_BUTTON_LEFT || (mods & GLFW_MOD_SHIFT) || app->sim.dims == 2;
        glfwGetCursorPos(window, &app->cursor_x, &app->cursor_y);
    } else if (action == GLFW_RELEASE && button == app->drag_button) {
        app->drag_button = -1;
    }
}

static void on_cursor(GLFWwindow *window, double x, double y) {
    view_app *app = glfwGetWindowUserPointer(window);
    float dx = (float)(x - app->cursor_x), dy = (float)(y - app->cursor_y);
    app->cursor_x = x;
    app->cursor_y = y;
    if (app->grabbing) {
        move_collider(app);
        return;
    }
    if (app->drag_button < 0) return;
    if (app->drag_pan) {
        int w, h;
        glfwGetWindowSize(window, &w, &h);
        view_camera_pan(&app->cam, dx, dy, h);
    } else {
        view_camera_orbit(&app->cam, dx, dy);
    }
}

static void on_scroll(GLFWwindow *window, double dx, double dy) {
    view_app *app = glfwGetWindowUserPointer(window);
    (void)dx;
    view_camera_zoom(&app->cam, (float)dy);
}

int view_window_open(view_app *app, const char *title) {
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        fprintf(stderr, "ngrid-view: cannot start GLFW (no display?): %s\n",
                glfw_error[0] ? glfw_error : "unknown error");
        return -1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    if (app->opt.frames) glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    app->window = glfwCreateWindow(app->opt.width, app->opt.height, title, NULL, NULL);
    if (!app->window) {
        fprintf(stderr, "ngrid-view: cannot create a window with an OpenGL 3.3 core context: %s\n",
                glfw_error[0] ? glfw_error : "unknown error");
        glfwTerminate();
        return -1;
    }
    glfwMakeContextCurrent(app->window);
    char missing[64];
    if (view_gl_load(missing, sizeof missing) != 0) {
        fprintf(stderr, "ngrid-view: the OpenGL context lacks %s (OpenGL 3.3 core needed)\n",
                missing);
        view_window_close(app);
        return -1;
    }
    /* Interactive: follow the display; headless: as fast as it renders. */
    glfwSwapInterval(app->opt.frames ? 0 : 1);
    app->drag_button = -1;
    glfwSetWindowUserPointer(app->window, app);
    glfwSetCharCallback(app->window, on_char);
    glfwSetKeyCallback(app->window, on_key);
    glfwSetMouseButtonCallback(app->window, on_mouse_button);
    glfwSetCursorPosCallback(app->window, on_cursor);
    glfwSetScrollCallback(app->window, on_scroll);
    return 0;
}

void view_window_close(view_app *app) {
    if (app->window) glfwDestroyWindow(app->window);
    app->window = NULL;
    glfwTerminate();
}
