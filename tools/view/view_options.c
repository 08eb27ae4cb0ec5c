/* ngrid-view: option parsing, names and the --help text. */
#include "view_options.h"

#include "scene_box.h"

#include <ngrid/ngrid.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct name_value {
    const char *name;
    int value;
};

static const struct name_value method_names[] = {{"ng", NGRID_METHOD_NEIGHBORHOOD_GRID},
                                                 {"ug", NGRID_METHOD_UNIFORM_GRID},
                                                 {"brute", NGRID_METHOD_BRUTE_FORCE}};
static const struct name_value scene_names[] = {{"paper", NGRID_SCENE_PAPER},
                                                {"random", NGRID_SCENE_RANDOM},
                                                {"clustered", NGRID_SCENE_CLUSTERED},
                                                {"dam", NGRID_SCENE_DAM}};
static const struct name_value integrator_names[] = {
    {"euler", NGRID_INTEGRATOR_EULER},
    {"symplectic", NGRID_INTEGRATOR_SYMPLECTIC_EULER},
    {"verlet", NGRID_INTEGRATOR_VERLET},
    {"position", NGRID_INTEGRATOR_POSITION}};
static const struct name_value color_names[] = {{"speed", VIEW_COLOR_SPEED},
                                                {"contacts", VIEW_COLOR_CONTACTS}};

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

static const char *name_of(const struct name_value *t, size_t n, int value) {
    for (size_t i = 0; i < n; i++)
        if (t[i].value == value) return t[i].name;
    return "?";
}

static int value_of(const struct name_value *t, size_t n, const char *name, int *value) {
    for (size_t i = 0; i < n; i++)
        if (strcmp(t[i].name, name) == 0) {
            *value = t[i].value;
            return 1;
        }
    return 0;
}

const char *view_method_name(int m) { return name_of(method_names, COUNT_OF(method_names), m); }
const char *view_scene_name(int s) { return name_of(scene_names, COUNT_OF(scene_names), s); }
const char *view_integrator_name(int i) {
    return name_of(integrator_names, COUNT_OF(integrator_names), i);
}

static void usage(FILE *f) {
    fprintf(f,
            "usage: ngrid-view [options]\n"
            "  --particles N      particle count (default 16384)\n"
            "  --dims 2|3         dimensions (default 3)\n"
            "  --scene NAME       paper, random, clustered, dam (default paper)\n"
            "  --method NAME      ng, ug, brute (default ng)\n"
            "  --radius R         neighborhood grid radius 1..8 (default 2)\n"
            "  --box MODE         scaled or fixed (default scaled): scaled grows the box with\n"
            "                     the count, [-b, b] with b = s * 2R (s the paper block's side),\n"
            "                     so the paper block fills 1/8 of it in 3D (1/4 in 2D) at every\n"
            "                     count, the collider scaled by b, as ngrid-bench --box does;\n"
            "                     fixed is the [-1, 1] box of the NVIDIA sample\n"
            "  --color MODE       speed or contacts (default speed)\n"
            "  --steps-per-frame K  simulation steps per rendered frame (default 1)\n"
            "  --seed S           scene seed (default 1)\n"
            "  --device SPEC      OpenCL device: index or name substring (default: NGRID_DEVICE,\n"
            "                     else the first GPU, else the first device)\n"
            "  --size WxH         window size (default 1024x768)\n"
            "  --frames N         render N frames, then exit (headless use)\n"
            "  --screenshot FILE  write the last frame as PNG (with --frames)\n"
            "  --keys KEYS        press these keys, one per frame from frame 1 (tests)\n"
            "  --help             this text; press h in the window for the keys\n");
}

static int bad(const char *what, const char *value) {
    fprintf(stderr, "ngrid-view: bad %s '%s' (see --help)\n", what, value ? value : "");
    return -1;
}

static int parse_long(const char *s, long lo, long hi, long *out) {
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi) return 0;
    *out = v;
    return 1;
}

int view_options_parse(int argc, char **argv, view_options *opt) {
    memset(opt, 0, sizeof *opt);
    opt->width = 1024;
    opt->height = 768;
    opt->particles = 16384;
    opt->dims = 3;
    opt->scene = NGRID_SCENE_PAPER;
    opt->method = NGRID_METHOD_NEIGHBORHOOD_GRID;
    opt->radius = 2;
    opt->box = SCENE_BOX_SCALED;
    opt->color = VIEW_COLOR_SPEED;
    opt->steps_per_frame = 1;
    opt->seed = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 1;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "ngrid-view: unknown option or missing value: %s (see --help)\n", a);
            return -1;
        }
        const char *v = argv[++i];
        long n;
        if (strcmp(a, "--particles") == 0) {
            if (!parse_long(v, 1, (long)NGRID_MAX_PARTICLES, &n)) return bad("particle count", v);
            opt->particles = (uint32_t)n;
        } else if (strcmp(a, "--dims") == 0) {
            if (!parse_long(v, 2, 3, &n)) return bad("dims (2 or 3)", v);
            opt->dims = (uint32_t)n;
        } else if (strcmp(a, "--scene") == 0) {
            if (!value_of(scene_names, COUNT_OF(scene_names), v, &opt->scene))
                return bad("scene", v);
        } else if (strcmp(a, "--method") == 0) {
            if (!value_of(method_names, COUNT_OF(method_names), v, &opt->method))
                return bad("method", v);
        } else if (strcmp(a, "--radius") == 0) {
            if (!parse_long(v, 1, 8, &n)) return bad("radius (1..8)", v);
            opt->radius = (int)n;
        } else if (strcmp(a, "--box") == 0) {
            opt->box = scene_box_lookup(v);
            if (opt->box < 0) return bad("box (scaled or fixed)", v);
        } else if (strcmp(a, "--color") == 0) {
            if (!value_of(color_names, COUNT_OF(color_names), v, &opt->color))
                return bad("color mode", v);
        } else if (strcmp(a, "--steps-per-frame") == 0) {
            if (!parse_long(v, 0, 1000, &n)) return bad("steps per frame (0..1000)", v);
            opt->steps_per_frame = (int)n;
        } else if (strcmp(a, "--seed") == 0) {
            char *end;
            errno = 0;
            unsigned long long s = strtoull(v, &end, 10);
            if (errno || end == v || *end) return bad("seed", v);
            opt->seed = (uint64_t)s;
        } else if (strcmp(a, "--device") == 0) {
            opt->device = v;
        } else if (strcmp(a, "--size") == 0) {
            int w, h;
            char extra;
            if (sscanf(v, "%dx%d%c", &w, &h, &extra) != 2 || w < 16 || h < 16 || w > 16384 ||
                h > 16384)
                return bad("size (WxH, 16..16384)", v);
            opt->width = w;
            opt->height = h;
        } else if (strcmp(a, "--frames") == 0) {
            if (!parse_long(v, 1, 100000000L, &n)) return bad("frame count", v);
            opt->frames = (int)n;
        } else if (strcmp(a, "--keys") == 0) {
            opt->keys = v;
        } else if (strcmp(a, "--screenshot") == 0) {
            opt->screenshot = v;
        } else {
            fprintf(stderr, "ngrid-view: unknown option %s (see --help)\n", a);
            return -1;
        }
    }
    if (opt->screenshot && opt->frames == 0) {
        fprintf(stderr, "ngrid-view: --screenshot needs --frames N\n");
        return -1;
    }
    if (opt->method == NGRID_METHOD_BRUTE_FORCE && opt->particles > 65536u) {
        fprintf(stderr, "ngrid-view: brute force only up to 65536 particles\n");
        return -1;
    }
    return 0;
}
