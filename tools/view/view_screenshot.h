/* ngrid-view: the rendered frame as a PNG file (libpng). */
#ifndef NGRID_VIEW_SCREENSHOT_H
#define NGRID_VIEW_SCREENSHOT_H

/* Reads the back buffer (width x height pixels, before the swap) and writes
 * it to path as 8-bit RGB. Returns 0, or -1 after one line on stderr. */
int view_screenshot_write(const char *path, int width, int height);

#endif
