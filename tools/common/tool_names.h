/* The names ngrid-bench and ngrid-view give the library's enum values on
 * their command lines and in their output: one table per enum, shared by
 * both tools. The methods' names are the library's own (ngrid_method_name),
 * so no tool keeps a copy of them. */
#ifndef NGRID_TOOLS_TOOL_NAMES_H
#define NGRID_TOOLS_TOOL_NAMES_H

#include <stddef.h>

typedef struct tool_name {
    const char *name;
    int value;
} tool_name;

typedef struct tool_names {
    const tool_name *entries;
    size_t count;
} tool_names;

extern const tool_names tool_scenes;      /* NGRID_SCENE_*: paper|random|clustered|dam */
extern const tool_names tool_sorts;       /* NGRID_SORT_*: full|incremental */
extern const tool_names tool_integrators; /* NGRID_INTEGRATOR_*: euler|symplectic|verlet|position */
extern const tool_names tool_lattices;    /* NGRID_LATTICE_*: auto|cubic */

/* The name of value in t; "?" for a value without one. */
const char *tool_name_of(const tool_names *t, int value);

/* Sets *value to the value named name in t and returns 1; 0 if none. */
int tool_value_of(const tool_names *t, const char *name, int *value);

/* The names of t as "a|b|c" into buf (truncated to cap). */
void tool_names_choices(const tool_names *t, char *buf, size_t cap);

/* tool_name_of on each table. */
const char *tool_scene_name(int scene);
const char *tool_sort_name(int sort);
const char *tool_integrator_name(int integrator);
const char *tool_lattice_name(int lattice);

/* ngrid_method_name, with "?" for a value that names no method. */
const char *tool_method_name(int method);

/* How many methods the library names: NGRID_METHOD_* are 1 .. that count. */
int tool_method_count(void);

/* Sets *method to the NGRID_METHOD_* the library names name and returns 1;
 * 0 if none. */
int tool_method_lookup(const char *name, int *method);

/* The library's method names as "ng|ug|brute" into buf (truncated to cap). */
void tool_method_choices(char *buf, size_t cap);

#endif /* NGRID_TOOLS_TOOL_NAMES_H */
