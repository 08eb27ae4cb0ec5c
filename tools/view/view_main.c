/* ngrid-view: a real-time viewer of an ngrid simulation (GLFW, OpenGL 3.3
 * core), also usable headless: --frames N --screenshot out.png. */
#include <stdio.h>
#include <string.h>

#include <ngrid/ngrid.h>

#include "tool_names.h"
#include "view_app.h"
#include "view_screenshot.h"
#include "view_window.h"

#define TITLE_PERIOD_S 1.0 /* title and recall refresh */

/* The data path: the state read once per frame straight into the mapped
 * vertex buffer. Where the device offers cl_khr_gl_sharing, the state could
 * go straight into a GL buffer shared with OpenCL, with no copy through the
 * host, but the public ngrid API has no call for that (it would need the
 * context created with the GL context's properties and a function such as
 * ngrid_sim_read_state_gl); the viewer uses that API only, so it does not
 * ask OpenCL whether the device could. */
static int upload_frame(view_app *app) {
    float *pos, *value, top = 0.0f;
    if (view_render_map(&app->renderer, app->sim.count, &pos, &value) != 0) {
        fprintf(stderr, "ngrid-view: glMapBufferRange failed for the particle buffer\n");
        return -1;
    }
    int status = view_sim_read(&app->sim, app->color, pos, value, &top);
    view_render_unmap(&app->renderer);
    if (status != 0) return -1;
    /* The ramp's top follows the largest value at once and decays slowly, so
     * colors stay steady from frame to frame. Contacts span a fixed range. */
    if (app->color == VIEW_COLOR_CONTACTS)
        app->value_range = app->sim.dims == 3 ? 12.0f : 6.0f;
    else
        app->value_range = top > app->value_range ? top : 0.995f * app->value_range;
    return 0;
}

static void draw_frame(view_app *app) {
    view_frame f;
    memset(&f, 0, sizeof f);
    glfwGetFramebufferSize(app->window, &f.width, &f.height);
    f.cam = &app->cam;
    f.box_lo = app->sim.box_lo;
    f.box_hi = app->sim.box_hi;
    f.particle_radius = app->sim.particle_radius;
    memcpy(f.collider, app->sim.collider, sizeof f.collider);
    f.value_scale = app->value_range > 1e-12f ? 1.0f / app->value_range : 0.0f;
    f.collider_grabbed = app->grabbing;
    view_render_draw(&app->renderer, &f);
}

static void refresh_title(view_app *app) {
    char title[192];
    view_sim_statistics(&app->sim);
    view_sim_title(&app->sim, title, sizeof title);
    glfwSetWindowTitle(app->window, title);
}

static int run(view_app *app) {
    double last_title = glfwGetTime();
    for (int frame = 1; !glfwWindowShouldClose(app->window); frame++) {
        glfwPollEvents();
        if (app->opt.keys && (size_t)frame <= strlen(app->opt.keys))
            view_window_press(app, (unsigned char)app->opt.keys[frame - 1]);
        if (view_sim_advance(&app->sim) != 0 || upload_frame(app) != 0) return -1;
        draw_frame(app);
        if (app->opt.frames && frame >= app->opt.frames) {
            int w, h;
            glfwGetFramebufferSize(app->window, &w, &h);
            if (app->opt.screenshot && view_screenshot_write(app->opt.screenshot, w, h) != 0)
                return -1;
            char title[192];
            refresh_title(app);
            view_sim_title(&app->sim, title, sizeof title);
            fprintf(stderr, "%s; %d frames%s%s\n", title, frame,
                    app->opt.screenshot ? ", wrote " : "",
                    app->opt.screenshot ? app->opt.screenshot : "");
            return 0;
        }
        glfwSwapBuffers(app->window);
        double now = glfwGetTime();
        if (now - last_title >= TITLE_PERIOD_S) {
            refresh_title(app);
            last_title = now;
        }
    }
    return 0;
}

int main(int argc, char **argv) {
    static view_app app; /* zeroed; large enough to keep off the stack */
    int parsed = view_options_parse(argc, argv, &app.opt);
    if (parsed != 0) return parsed > 0 ? 0 : 1;
    app.color = app.opt.color;

    if (view_window_open(&app, "ngrid-view") != 0) return 1;
    char err[256] = "";
    int status = 1;
    if (view_render_init(&app.renderer, app.opt.dims, err, sizeof err) != 0) {
        fprintf(stderr, "ngrid-view: cannot set up OpenGL rendering: %s\n", err);
        view_window_close(&app);
        return 1;
    }
    if (view_sim_open(&app.sim, &app.opt) == 0) {
        fprintf(stderr,
                "ngrid-view: device %s; data path: read_state into a mapped buffer (the ngrid "
                "API has no shared-buffer call yet)\n",
                ngrid_context_device_name(app.sim.ctx));
        view_camera_reset(&app.cam, (int)app.sim.dims, app.sim.box_lo, app.sim.box_hi);
        if (!app.opt.frames) {
            fprintf(stderr, "ngrid-view: %s, %s scene; press h for the keys\n",
                    (const char *)gl.GetString(GL_RENDERER), tool_scene_name(app.sim.scene));
        }
        status = run(&app) == 0 ? 0 : 1;
    }
    view_sim_close(&app.sim);
    view_render_free(&app.renderer);
    view_window_close(&app);
    return status;
}
