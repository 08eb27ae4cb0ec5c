/* ngrid-view: glReadPixels, flipped rows, libpng. */
#include "view_screenshot.h"

#include <png.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_loader.h"

/* Writes rows (top row first) with libpng; its errors long-jump back here.
 * Returns 0, or -1 with the reason in err. */
static int write_png(FILE *f, int width, int height, png_bytep *rows, char *err, size_t cap) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        snprintf(err, cap, "libpng could not start");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        snprintf(err, cap, "libpng failed while writing");
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}

int view_screenshot_write(const char *path, int width, int height) {
    size_t stride = (size_t)width * 3;
    unsigned char *pixels = malloc(stride * (size_t)height);
    png_bytep *rows = malloc((size_t)height * sizeof *rows);
    char err[128] = "";
    int status = -1;
    if (!pixels || !rows) {
        snprintf(err, sizeof err, "out of memory for %dx%d pixels", width, height);
        goto done;
    }
    gl.Finish();
    gl.ReadBuffer(GL_BACK);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels);
    if (gl.GetError() != GL_NO_ERROR) {
        snprintf(err, sizeof err, "glReadPixels failed");
        goto done;
    }
    /* GL's first row is the bottom one; PNG's is the top. */
    for (int y = 0; y < height; y++)
        rows[y] = pixels + stride * (size_t)(height - 1 - y);
    FILE *f = fopen(path, "wb");
    if (!f) {
        snprintf(err, sizeof err, "%s", strerror(errno));
        goto done;
    }
    status = write_png(f, width, height, rows, err, sizeof err);
    if (fclose(f) != 0 && status == 0) {
        snprintf(err, sizeof err, "%s", strerror(errno));
        status = -1;
    }
done:
    if (status != 0) fprintf(stderr, "ngrid-view: cannot write %s: %s\n", path, err);
    free(pixels);
    free(rows);
    return status;
}
