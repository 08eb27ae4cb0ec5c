/* A tiny program built against an installed ngrid, as any user would build
 * it: creates a context, a 64-particle sim, steps it and reads the state. */
#include <math.h>
#include <stdio.h>

#include <ngrid/ngrid.h>

#define N 64
#define DIMS 3

int main(void) {
    ngrid_context *ctx = NULL;
    ngrid_sim *sim = NULL;
    float pos[N * DIMS], vel[N * DIMS];
    int status = ngrid_context_create(NULL, &ctx);
    if (status == NGRID_OK) status = ngrid_sim_create(ctx, N, DIMS, &sim);
    if (status == NGRID_OK) status = ngrid_sim_load_scene(sim, NGRID_SCENE_PAPER, 1);
    if (status == NGRID_OK) status = ngrid_sim_step(sim, 5);
    if (status == NGRID_OK) status = ngrid_sim_read_state(sim, pos, vel, N);
    if (status != NGRID_OK) {
        fprintf(stderr, "consumer: %s: %s\n", ngrid_status_string(status),
                ngrid_context_errmsg(ctx));
        ngrid_sim_destroy(sim);
        ngrid_context_destroy(ctx);
        return 1;
    }
    double sum = 0.0;
    for (int i = 0; i < N * DIMS; i++) {
        if (!isfinite(pos[i]) || !isfinite(vel[i])) {
            fprintf(stderr, "consumer: non-finite state\n");
            return 1;
        }
        sum += pos[i];
    }
    printf("consumer: ngrid %s (header %s) on %s: %d particles, mean coordinate %.6f\n",
           ngrid_version_string(), NGRID_VERSION_STRING, ngrid_context_device_name(ctx), N,
           sum / (N * DIMS));
    ngrid_sim_destroy(sim);
    ngrid_context_destroy(ctx);
    return 0;
}
