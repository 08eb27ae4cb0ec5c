/* ngrid-view: the GLFW window, its GL 3.3 core context and the input. */
#ifndef NGRID_VIEW_WINDOW_H
#define NGRID_VIEW_WINDOW_H

#include "view_app.h"

/* Opens app->opt.width x height with a GL 3.3 core context, loads the GL
 * functions and installs the input callbacks. Returns 0, or -1 after one
 * line on stderr (no display, no GL 3.3, a failed context). */
int view_window_open(view_app *app, const char *title);
void view_window_close(view_app *app);

/* What pressing the key that types c does (also replays --keys). */
void view_window_press(view_app *app, unsigned int c);

/* The keys and the mouse, printed to stdout (the h key). */
void view_window_print_help(void);

#endif
