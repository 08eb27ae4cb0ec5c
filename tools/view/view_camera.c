/* ngrid-view: camera math. */
#include "view_camera.h"

#include <math.h>

#define PI_F 3.14159265f

static void normalize(float v[3]) {
    float len = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (len > 0.0f)
        for (int i = 0; i < 3; i++)
            v[i] /= len;
}

static void cross(const float a[3], const float b[3], float out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static float dot(const float a[3], const float b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The camera frame: eye position, forward, right and up unit vectors. */
static void frame(const view_camera *cam, float eye[3], float fwd[3], float right[3], float up[3]) {
    float cp = cosf(cam->pitch), sp = sinf(cam->pitch);
    float cy = cosf(cam->yaw), sy = sinf(cam->yaw);
    float back[3] = {cp * sy, sp, cp * cy}; /* from target to eye */
    const float world_up[3] = {0.0f, 1.0f, 0.0f};
    for (int i = 0; i < 3; i++) {
        eye[i] = cam->target[i] + cam->distance * back[i];
        fwd[i] = -back[i];
    }
    cross(fwd, world_up, right);
    normalize(right);
    cross(right, fwd, up);
}

void view_camera_reset(view_camera *cam, int dims, float lo, float hi) {
    float half = 0.5f * (hi - lo), mid = 0.5f * (hi + lo);
    cam->dims = dims;
    cam->fovy = 45.0f * PI_F / 180.0f;
    cam->target[0] = cam->target[1] = mid;
    cam->target[2] = dims == 3 ? mid : 0.0f;
    if (dims == 3) {
        /* From the (-x, -z) side, where the paper and dam scenes start. */
        cam->yaw = -145.0f * PI_F / 180.0f;
        cam->pitch = 25.0f * PI_F / 180.0f;
        /* The box's bounding sphere fits the vertical field of view. */
        cam->distance = 1.1f * half * sqrtf(3.0f) / sinf(0.5f * cam->fovy);
    } else {
        cam->yaw = cam->pitch = 0.0f;
        cam->distance = 1.08f * half / tanf(0.5f * cam->fovy);
    }
    cam->home_distance = cam->distance;
}

void view_camera_orbit(view_camera *cam, float dx, float dy) {
    if (cam->dims != 3) return;
    const float limit = 89.0f * PI_F / 180.0f;
    cam->yaw -= dx * 0.008f;
    cam->pitch += dy * 0.008f;
    if (cam->pitch > limit) cam->pitch = limit;
    if (cam->pitch < -limit) cam->pitch = -limit;
}

void view_camera_pan(view_camera *cam, float dx, float dy, int viewport_h) {
    float eye[3], fwd[3], right[3], up[3];
    frame(cam, eye, fwd, right, up);
    /* World units per pixel at the target's depth. */
    float scale =
        2.0f * cam->distance * tanf(0.5f * cam->fovy) / (float)(viewport_h ? viewport_h : 1);
    for (int i = 0; i < 3; i++)
        cam->target[i] += (-dx * right[i] + dy * up[i]) * scale;
}

void view_camera_zoom(view_camera *cam, float wheel_steps) {
    cam->distance *= powf(0.9f, wheel_steps);
    float lo = 0.02f * cam->home_distance, hi = 20.0f * cam->home_distance;
    if (cam->distance < lo) cam->distance = lo;
    if (cam->distance > hi) cam->distance = hi;
}

void view_camera_matrix(const view_camera *cam, float aspect, float mvp[16], float *proj_y) {
    float eye[3], fwd[3], right[3], up[3];
    frame(cam, eye, fwd, right, up);
    float view[16] = {right[0],         up[0],         -fwd[0],       0.0f,  right[1], up[1],
                      -fwd[1],          0.0f,          right[2],      up[2], -fwd[2],  0.0f,
                      -dot(right, eye), -dot(up, eye), dot(fwd, eye), 1.0f};
    float f = 1.0f / tanf(0.5f * cam->fovy);
    float znear = 0.01f * cam->distance, zfar = 100.0f * cam->distance;
    float proj[16] = {0};
    proj[0] = f / aspect;
    proj[5] = f;
    proj[10] = (zfar + znear) / (znear - zfar);
    proj[11] = -1.0f;
    proj[14] = 2.0f * zfar * znear / (znear - zfar);
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) {
            float s = 0.0f;
            for (int k = 0; k < 4; k++)
                s += proj[k * 4 + r] * view[c * 4 + k];
            mvp[c * 4 + r] = s;
        }
    *proj_y = f;
}

void view_camera_unproject(const view_camera *cam, int viewport_w, int viewport_h, double x,
                           double y, const float through[3], float out[3]) {
    float eye[3], fwd[3], right[3], up[3];
    frame(cam, eye, fwd, right, up);
    float h = viewport_h ? (float)viewport_h : 1.0f, w = viewport_w ? (float)viewport_w : 1.0f;
    float t = tanf(0.5f * cam->fovy);
    float nx = (2.0f * (float)x / w - 1.0f) * t * (w / h), ny = (1.0f - 2.0f * (float)y / h) * t;
    float dir[3], normal[3];
    for (int i = 0; i < 3; i++) {
        dir[i] = fwd[i] + nx * right[i] + ny * up[i];
        normal[i] = fwd[i];
    }
    float point[3] = {through[0], through[1], cam->dims == 3 ? through[2] : 0.0f};
    float diff[3] = {point[0] - eye[0], point[1] - eye[1], point[2] - eye[2]};
    float denom = dot(dir, normal);
    float s = denom > 1e-6f ? dot(diff, normal) / denom : 0.0f;
    for (int i = 0; i < 3; i++)
        out[i] = eye[i] + s * dir[i];
}
