/* ngrid-view: orbit camera (3D) or pan/zoom camera (2D), column-major 4x4
 * matrices as OpenGL takes them. */
#ifndef NGRID_VIEW_CAMERA_H
#define NGRID_VIEW_CAMERA_H

typedef struct view_camera {
    int dims;
    float yaw, pitch; /* radians; 2D keeps both 0 (looking down -z) */
    float distance;   /* eye to target */
    float target[3];
    float fovy; /* radians */
    float home_distance;
} view_camera;

/* Frames the box [lo, hi]^dims from a three-quarter view (3D) or face on (2D). */
void view_camera_reset(view_camera *cam, int dims, float lo, float hi);

/* Mouse moves in pixels, with the viewport height for scale. */
void view_camera_orbit(view_camera *cam, float dx, float dy);
void view_camera_pan(view_camera *cam, float dx, float dy, int viewport_h);
void view_camera_zoom(view_camera *cam, float wheel_steps);

/* proj * view, and proj[1][1] (for point sprite sizes). */
void view_camera_matrix(const view_camera *cam, float aspect, float mvp[16], float *proj_y);

/* The point where the ray through window pixel (x, y) meets the plane
 * through `through` facing the camera (2D: the plane z = 0). */
void view_camera_unproject(const view_camera *cam, int viewport_w, int viewport_h, double x,
                           double y, const float through[3], float out[3]);

#endif
