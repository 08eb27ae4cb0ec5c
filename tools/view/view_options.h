/* ngrid-view: command line options. */
#ifndef NGRID_VIEW_OPTIONS_H
#define NGRID_VIEW_OPTIONS_H

#include <stdint.h>

typedef struct view_options {
    int frames;             /* 0: interactive; N: render N frames, then exit */
    const char *screenshot; /* PNG written after the last frame (needs frames) */
    int width, height;      /* window size in screen coordinates */
    uint32_t particles;
    uint32_t dims;
    int scene;  /* NGRID_SCENE_* */
    int method; /* NGRID_METHOD_* */
    int radius; /* NG_RADIUS */
    int box;    /* SCENE_BOX_* (tools/common/scene_box.h) */
    int color;  /* VIEW_COLOR_* */
    int steps_per_frame;
    uint64_t seed;
    const char *device; /* ngrid_context_create spec; NULL: the default */
    const char *keys;   /* pressed one per frame from frame 1 (scripted tests) */
} view_options;

enum { VIEW_COLOR_SPEED = 0, VIEW_COLOR_CONTACTS = 1 };

/* Fills opt from argv. Returns 0 to run, 1 when --help was printed (exit 0),
 * -1 after printing one line on stderr (exit 1). */
int view_options_parse(int argc, char **argv, view_options *opt);

#endif
