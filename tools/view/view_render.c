/* ngrid-view: shaders, buffers and the draw calls. */
#include "view_render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *point_vs =
    "#version 330 core\n"
    "layout(location = 0) in vec3 a_pos;\n" /* z stays 0 for a 2D attribute */
    "layout(location = 1) in float a_value;\n"
    "uniform mat4 u_mvp;\n"
    "uniform float u_size;\n" /* sprite diameter in pixels at clip w = 1 */
    "uniform float u_max_size;\n"
    "uniform float u_scale;\n"
    "out float v_value;\n"
    "void main() {\n"
    "    gl_Position = u_mvp * vec4(a_pos, 1.0);\n"
    "    gl_PointSize = clamp(u_size / max(gl_Position.w, 1e-6), 2.0, u_max_size);\n"
    "    v_value = clamp(a_value * u_scale, 0.0, 1.0);\n"
    "}\n";

static const char *point_fs =
    "#version 330 core\n"
    "in float v_value;\n"
    "uniform int u_sphere;\n"
    "out vec4 o_color;\n"
    "vec3 ramp(float t) {\n" /* deep blue, cyan, yellow, red */
    "    vec3 a = vec3(0.16, 0.28, 0.86), b = vec3(0.10, 0.78, 0.78);\n"
    "    vec3 c = vec3(0.98, 0.86, 0.22), d = vec3(0.92, 0.22, 0.12);\n"
    "    if (t < 0.333) return mix(a, b, t * 3.0);\n"
    "    if (t < 0.667) return mix(b, c, t * 3.0 - 1.0);\n"
    "    return mix(c, d, t * 3.0 - 2.0);\n"
    "}\n"
    "void main() {\n"
    "    vec2 p = gl_PointCoord * 2.0 - 1.0;\n"
    "    float r2 = dot(p, p);\n"
    "    if (r2 > 1.0) discard;\n"
    "    vec3 base = ramp(v_value);\n"
    "    if (u_sphere != 0) {\n"
    "        vec3 n = vec3(p.x, -p.y, sqrt(1.0 - r2));\n"
    "        vec3 l = normalize(vec3(0.45, 0.65, 0.6));\n"
    "        float diffuse = max(dot(n, l), 0.0);\n"
    "        float spec = pow(max(dot(reflect(-l, n), vec3(0.0, 0.0, 1.0)), 0.0), 24.0);\n"
    "        o_color = vec4(base * (0.22 + 0.78 * diffuse) + vec3(0.3 * spec), 1.0);\n"
    "    } else {\n"
    "        o_color = vec4(base * (r2 > 0.65 ? 0.55 : 1.0), 1.0);\n"
    "    }\n"
    "}\n";

static const char *line_vs =
    "#version 330 core\n"
    "layout(location = 0) in vec3 a_pos;\n"
    "uniform mat4 u_mvp;\n"
    "uniform vec4 u_place;\n" /* offset xyz, scale w */
    "void main() {\n"
    "    gl_Position = u_mvp * vec4(a_pos * u_place.w + u_place.xyz, 1.0);\n"
    "}\n";

static const char *line_fs = "#version 330 core\n"
                             "uniform vec4 u_color;\n"
                             "out vec4 o_color;\n"
                             "void main() { o_color = u_color; }\n";

static GLuint compile(GLenum kind, const char *source, char *err, size_t cap) {
    GLuint s = gl.CreateShader(kind);
    GLint ok = 0;
    gl.ShaderSource(s, 1, &source, NULL);
    gl.CompileShader(s);
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        gl.GetShaderInfoLog(s, (GLsizei)sizeof log, NULL, log);
        log[strcspn(log, "\n")] = '\0';
        snprintf(err, cap, "shader compile failed: %s", log);
        gl.DeleteShader(s);
        return 0;
    }
    return s;
}

static GLuint link(const char *vs_source, const char *fs_source, char *err, size_t cap) {
    GLuint vs = compile(GL_VERTEX_SHADER, vs_source, err, cap);
    GLuint fs = vs ? compile(GL_FRAGMENT_SHADER, fs_source, err, cap) : 0;
    if (!fs) {
        if (vs) gl.DeleteShader(vs);
        return 0;
    }
    GLuint p = gl.CreateProgram();
    GLint ok = 0;
    gl.AttachShader(p, vs);
    gl.AttachShader(p, fs);
    gl.LinkProgram(p);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        gl.GetProgramInfoLog(p, (GLsizei)sizeof log, NULL, log);
        log[strcspn(log, "\n")] = '\0';
        snprintf(err, cap, "shader link failed: %s", log);
        gl.DeleteProgram(p);
        return 0;
    }
    return p;
}

/* A static line list of xyz floats in its own VAO (attribute 0). */
static void make_lines(const float *xyz, GLsizei vertices, GLuint *vao, GLuint *vbo) {
    gl.GenVertexArrays(1, vao);
    gl.GenBuffers(1, vbo);
    gl.BindVertexArray(*vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, *vbo);
    gl.BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(vertices * 3 * sizeof(float)), xyz, GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, (const void *)0);
    gl.BindVertexArray(0);
}

/* Edges of the unit cube [0,1]^3, or of the unit square at z = 0. */
static GLsizei box_edges(uint32_t dims, float *out) {
    GLsizei n = 0;
    for (int a = 0; a < (int)dims; a++)               /* the axis an edge runs along */
        for (int k = 0; k < (1 << (dims - 1)); k++) { /* its position on the others */
            float p[3] = {0, 0, 0};
            int bit = 0;
            for (int b = 0; b < (int)dims; b++)
                if (b != a) p[b] = (float)((k >> bit++) & 1);
            for (int end = 0; end < 2; end++) {
                p[a] = (float)end;
                memcpy(out + 3 * n++, p, sizeof p);
            }
        }
    return n;
}

#define SPHERE_SEGMENTS 48

/* Unit circles as line segments: in 3D the three great circles and two
 * latitudes (y = +-0.5), in 2D the one circle in the xy plane. */
static GLsizei sphere_lines(uint32_t dims, float *out) {
    GLsizei n = 0;
    int circles = dims == 3 ? 5 : 1;
    for (int c = 0; c < circles; c++)
        for (int s = 0; s < SPHERE_SEGMENTS; s++)
            for (int end = 0; end < 2; end++) {
                float t = 6.2831853f * (float)(s + end) / SPHERE_SEGMENTS;
                float u = cosf(t), v = sinf(t), *p = out + 3 * n++;
                switch (c) {
                case 0: p[0] = u, p[1] = v, p[2] = 0.0f; break;
                case 1: p[0] = u, p[1] = 0.0f, p[2] = v; break;
                case 2: p[0] = 0.0f, p[1] = u, p[2] = v; break;
                default: p[0] = 0.866f * u, p[1] = c == 3 ? 0.5f : -0.5f, p[2] = 0.866f * v;
                }
            }
    return n;
}

int view_render_init(view_renderer *r, uint32_t dims, char *err, size_t cap) {
    memset(r, 0, sizeof *r);
    r->dims = dims;
    r->point_program = link(point_vs, point_fs, err, cap);
    if (!r->point_program) return -1;
    r->line_program = link(line_vs, line_fs, err, cap);
    if (!r->line_program) return -1;
    r->point_mvp = gl.GetUniformLocation(r->point_program, "u_mvp");
    r->point_size = gl.GetUniformLocation(r->point_program, "u_size");
    r->point_max_size = gl.GetUniformLocation(r->point_program, "u_max_size");
    r->point_scale = gl.GetUniformLocation(r->point_program, "u_scale");
    r->point_sphere = gl.GetUniformLocation(r->point_program, "u_sphere");
    r->line_mvp = gl.GetUniformLocation(r->line_program, "u_mvp");
    r->line_place = gl.GetUniformLocation(r->line_program, "u_place");
    r->line_color = gl.GetUniformLocation(r->line_program, "u_color");

    float box[12 * 2 * 3], sphere[5 * SPHERE_SEGMENTS * 2 * 3];
    r->box_vertices = box_edges(dims, box);
    r->sphere_vertices = sphere_lines(dims, sphere);
    make_lines(box, r->box_vertices, &r->box_vao, &r->box_vbo);
    make_lines(sphere, r->sphere_vertices, &r->sphere_vao, &r->sphere_vbo);

    gl.GenVertexArrays(1, &r->particle_vao);
    gl.GenBuffers(1, &r->particle_vbo);
    float range[2] = {1.0f, 64.0f};
    gl.GetFloatv(GL_POINT_SIZE_RANGE, range);
    r->max_point_size = range[1] > 2.0f ? range[1] : 2.0f;
    gl.Enable(GL_PROGRAM_POINT_SIZE);
    gl.Enable(GL_DEPTH_TEST);
    if (gl.GetError() != GL_NO_ERROR) {
        snprintf(err, cap, "OpenGL error while setting up the renderer");
        return -1;
    }
    return 0;
}

void view_render_free(view_renderer *r) {
    GLuint vaos[3] = {r->particle_vao, r->box_vao, r->sphere_vao};
    GLuint vbos[3] = {r->particle_vbo, r->box_vbo, r->sphere_vbo};
    gl.DeleteVertexArrays(3, vaos);
    gl.DeleteBuffers(3, vbos);
    if (r->point_program) gl.DeleteProgram(r->point_program);
    if (r->line_program) gl.DeleteProgram(r->line_program);
    memset(r, 0, sizeof *r);
}

int view_render_map(view_renderer *r, uint32_t count, float **pos, float **value) {
    size_t pos_bytes = (size_t)count * r->dims * sizeof(float);
    size_t bytes = pos_bytes + (size_t)count * sizeof(float);
    gl.BindVertexArray(r->particle_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, r->particle_vbo);
    if (bytes != r->particle_bytes) {
        gl.BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)bytes, NULL, GL_STREAM_DRAW);
        gl.EnableVertexAttribArray(0);
        gl.VertexAttribPointer(0, (GLint)r->dims, GL_FLOAT, GL_FALSE, 0, (const void *)0);
        gl.EnableVertexAttribArray(1);
        gl.VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 0, (const void *)pos_bytes);
        r->particle_bytes = bytes;
    }
    /* Invalidating orphans last frame's store, so the map never waits on it. */
    char *p = gl.MapBufferRange(GL_ARRAY_BUFFER, 0, (GLsizeiptr)bytes,
                                GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT);
    gl.BindVertexArray(0);
    r->particle_count = 0;
    if (!p) return -1;
    *pos = (float *)p;
    *value = (float *)(p + pos_bytes);
    r->particle_count = count;
    return 0;
}

void view_render_unmap(view_renderer *r) {
    gl.BindBuffer(GL_ARRAY_BUFFER, r->particle_vbo);
    if (gl.UnmapBuffer(GL_ARRAY_BUFFER) != GL_TRUE) r->particle_count = 0;
}

static void draw_lines(view_renderer *r, GLuint vao, GLsizei n, const float place[4], float red,
                       float green, float blue) {
    gl.Uniform4f(r->line_place, place[0], place[1], place[2], place[3]);
    gl.Uniform4f(r->line_color, red, green, blue, 1.0f);
    gl.BindVertexArray(vao);
    gl.DrawArrays(GL_LINES, 0, n);
}

void view_render_draw(view_renderer *r, const view_frame *f) {
    float mvp[16], proj_y;
    float aspect = f->height > 0 ? (float)f->width / (float)f->height : 1.0f;
    view_camera_matrix(f->cam, aspect, mvp, &proj_y);
    gl.Viewport(0, 0, f->width, f->height);
    gl.ClearColor(0.06f, 0.07f, 0.09f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    gl.UseProgram(r->line_program);
    gl.UniformMatrix4fv(r->line_mvp, 1, GL_FALSE, mvp);
    float box_place[4] = {f->box_lo, f->box_lo, r->dims == 3 ? f->box_lo : 0.0f,
                          f->box_hi - f->box_lo};
    draw_lines(r, r->box_vao, r->box_vertices, box_place, 0.55f, 0.58f, 0.62f);
    float sphere_place[4] = {f->collider[0], f->collider[1], r->dims == 3 ? f->collider[2] : 0.0f,
                             f->collider[3]};
    if (f->collider_grabbed)
        draw_lines(r, r->sphere_vao, r->sphere_vertices, sphere_place, 1.0f, 0.95f, 0.5f);
    else
        draw_lines(r, r->sphere_vao, r->sphere_vertices, sphere_place, 0.95f, 0.55f, 0.2f);

    if (r->particle_count) {
        gl.UseProgram(r->point_program);
        gl.UniformMatrix4fv(r->point_mvp, 1, GL_FALSE, mvp);
        gl.Uniform1f(r->point_size, f->particle_radius * proj_y * (float)f->height);
        gl.Uniform1f(r->point_max_size, r->max_point_size);
        gl.Uniform1f(r->point_scale, f->value_scale);
        gl.Uniform1i(r->point_sphere, r->dims == 3);
        gl.BindVertexArray(r->particle_vao);
        gl.DrawArrays(GL_POINTS, 0, (GLsizei)r->particle_count);
    }
    gl.BindVertexArray(0);
    gl.UseProgram(0);
}
