/* ngrid-view: GL 3.3 core entry points through glfwGetProcAddress. */
#include "gl_loader.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdio.h>

view_gl gl;

int view_gl_load(char *missing, size_t cap) {
    /* A GLFWglproc converts to any other function pointer type (C99 6.3.2.3). */
#define VIEW_GL_LOAD(type, name)                                                                   \
    gl.name = (type)glfwGetProcAddress("gl" #name);                                                \
    if (!gl.name) {                                                                                \
        snprintf(missing, cap, "gl%s", #name);                                                     \
        return -1;                                                                                 \
    }
    VIEW_GL_FUNCTIONS(VIEW_GL_LOAD)
#undef VIEW_GL_LOAD
    return 0;
}
