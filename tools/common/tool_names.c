/* The name tables of ngrid-bench and ngrid-view (see tool_names.h). */
#include "tool_names.h"

#include <ngrid/ngrid.h>

#include <stdio.h>
#include <string.h>

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

/* Methods are numbered from 1 (NGRID_METHOD_*); the library names each one
 * up to the last. More than this many would be a broken library. */
#define METHOD_LIMIT 64

static const tool_name scenes[] = {{"paper", NGRID_SCENE_PAPER},
                                   {"random", NGRID_SCENE_RANDOM},
                                   {"clustered", NGRID_SCENE_CLUSTERED},
                                   {"dam", NGRID_SCENE_DAM}};
static const tool_name sorts[] = {{"full", NGRID_SORT_FULL},
                                  {"incremental", NGRID_SORT_INCREMENTAL}};
static const tool_name integrators[] = {{"euler", NGRID_INTEGRATOR_EULER},
                                        {"symplectic", NGRID_INTEGRATOR_SYMPLECTIC_EULER},
                                        {"verlet", NGRID_INTEGRATOR_VERLET},
                                        {"position", NGRID_INTEGRATOR_POSITION}};
static const tool_name lattices[] = {{"auto", NGRID_LATTICE_AUTO}, {"cubic", NGRID_LATTICE_CUBIC}};

const tool_names tool_scenes = {scenes, COUNT_OF(scenes)};
const tool_names tool_sorts = {sorts, COUNT_OF(sorts)};
const tool_names tool_integrators = {integrators, COUNT_OF(integrators)};
const tool_names tool_lattices = {lattices, COUNT_OF(lattices)};

const char *tool_name_of(const tool_names *t, int value) {
    size_t i;
    for (i = 0; i < t->count; i++)
        if (t->entries[i].value == value) return t->entries[i].name;
    return "?";
}

int tool_value_of(const tool_names *t, const char *name, int *value) {
    size_t i;
    for (i = 0; i < t->count; i++) {
        if (strcmp(t->entries[i].name, name) == 0) {
            *value = t->entries[i].value;
            return 1;
        }
    }
    return 0;
}

const char *tool_scene_name(int scene) { return tool_name_of(&tool_scenes, scene); }
const char *tool_sort_name(int sort) { return tool_name_of(&tool_sorts, sort); }
const char *tool_integrator_name(int integrator) {
    return tool_name_of(&tool_integrators, integrator);
}
const char *tool_lattice_name(int lattice) { return tool_name_of(&tool_lattices, lattice); }

/* Appends "|name" (or "name" first) to buf. */
static void append_choice(char *buf, size_t cap, const char *name) {
    size_t used = strlen(buf);
    if (used < cap) snprintf(buf + used, cap - used, "%s%s", used ? "|" : "", name);
}

void tool_names_choices(const tool_names *t, char *buf, size_t cap) {
    size_t i;
    if (cap == 0) return;
    buf[0] = '\0';
    for (i = 0; i < t->count; i++)
        append_choice(buf, cap, t->entries[i].name);
}

const char *tool_method_name(int method) {
    const char *name = ngrid_method_name(method);
    return name ? name : "?";
}

int tool_method_count(void) {
    int count = 0;
    while (count < METHOD_LIMIT && ngrid_method_name(count + 1) != NULL)
        count++;
    return count;
}

int tool_method_lookup(const char *name, int *method) {
    int m, count = tool_method_count();
    for (m = 1; m <= count; m++) {
        if (strcmp(ngrid_method_name(m), name) == 0) {
            *method = m;
            return 1;
        }
    }
    return 0;
}

void tool_method_choices(char *buf, size_t cap) {
    int m, count = tool_method_count();
    if (cap == 0) return;
    buf[0] = '\0';
    for (m = 1; m <= count; m++)
        append_choice(buf, cap, ngrid_method_name(m));
}
