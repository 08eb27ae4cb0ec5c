/* Two contexts, each with its sim, used from two threads at the same time
 * (the header's thread rule). Each thread's final state (positions,
 * velocities and contact counts) must equal, bit for bit, a single-threaded
 * run of the same job. The two jobs differ (3D and 2D, other seeds) so the
 * threads build different kernels at once, then step at once. */
#define _POSIX_C_SOURCE 200112L

#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ngrid/ngrid.h"

#define STEPS 25
#define ROUNDS 5 /* steps come in rounds with a read in between */

typedef struct job {
    uint32_t n, dims;
    int scene;
    uint64_t seed;
    /* results */
    float *pos, *vel;
    uint32_t *counts;
    int status;
    char where[64];
    char message[512];
} job;

static pthread_barrier_t start_together; /* both sims exist: step at once */
static int use_barrier;

static int fail(job *j, ngrid_context *ctx, int status, const char *where) {
    j->status = status;
    snprintf(j->where, sizeof j->where, "%s", where);
    snprintf(j->message, sizeof j->message, "%s", ngrid_context_errmsg(ctx));
    return status;
}

#define TRY(call)                                                                                  \
    do {                                                                                           \
        int st_ = (call);                                                                          \
        if (st_ != NGRID_OK) {                                                                     \
            fail(j, ctx, st_, #call);                                                              \
            goto done;                                                                             \
        }                                                                                          \
    } while (0)

static void run_job(job *j) {
    ngrid_context *ctx = NULL;
    ngrid_sim *sim = NULL;
    int waited = 0;
    size_t values = (size_t)j->n * j->dims;
    j->status = NGRID_OK;
    j->pos = calloc(values, sizeof(float));
    j->vel = calloc(values, sizeof(float));
    j->counts = calloc(j->n, sizeof(uint32_t));
    if (!j->pos || !j->vel || !j->counts) {
        j->status = NGRID_ERR_OUT_OF_MEMORY;
        snprintf(j->where, sizeof j->where, "calloc");
        goto done;
    }
    TRY(ngrid_context_create(NULL, &ctx));
    TRY(ngrid_sim_create(ctx, j->n, j->dims, &sim));
    TRY(ngrid_sim_load_scene(sim, j->scene, j->seed));
    TRY(ngrid_sim_set_param_f(sim, NGRID_PARAM_TIME_STEP, 0.4));
    if (use_barrier) {
        pthread_barrier_wait(&start_together);
        waited = 1;
    }
    for (int r = 0; r < ROUNDS; r++) {
        TRY(ngrid_sim_step(sim, STEPS / ROUNDS));
        TRY(ngrid_sim_read_state(sim, j->pos, j->vel, j->n));
    }
    TRY(ngrid_sim_finish(sim));
    TRY(ngrid_sim_read_contact_counts(sim, j->counts, j->n));
done:
    /* The other thread must not wait forever on a job that failed early. */
    if (use_barrier && !waited) pthread_barrier_wait(&start_together);
    ngrid_sim_destroy(sim);
    ngrid_context_destroy(ctx);
}

static void *thread_main(void *arg) {
    run_job(arg);
    return NULL;
}

static void free_job(job *j) {
    free(j->pos);
    free(j->vel);
    free(j->counts);
}

static int report(const char *what, const job *j) {
    if (j->status == NGRID_OK) return 0;
    fprintf(stderr, "test_threads: %s: %s gave %s (%d): %s\n", what, j->where,
            ngrid_status_string(j->status), j->status, j->message);
    return 1;
}

static int same(const char *what, const void *a, const void *b, size_t bytes) {
    if (memcmp(a, b, bytes) == 0) return 1;
    fprintf(stderr, "test_threads: %s differs between the threaded and the single-threaded run\n",
            what);
    return 0;
}

int main(void) {
    const job spec[2] = {
        {.n = 4096, .dims = 3, .scene = NGRID_SCENE_PAPER, .seed = 11},
        {.n = 2048, .dims = 2, .scene = NGRID_SCENE_CLUSTERED, .seed = 22},
    };
    job alone[2], threaded[2];
    int failed = 0;

    /* The references, one after the other on this thread. */
    for (int i = 0; i < 2; i++) {
        alone[i] = spec[i];
        run_job(&alone[i]);
        failed |= report("single-threaded run", &alone[i]);
    }

    /* Both at once, each on its own thread and context. */
    use_barrier = 1;
    if (pthread_barrier_init(&start_together, NULL, 2) != 0) {
        fprintf(stderr, "test_threads: pthread_barrier_init failed\n");
        return 1;
    }
    pthread_t threads[2];
    for (int i = 0; i < 2; i++) {
        threaded[i] = spec[i];
        if (pthread_create(&threads[i], NULL, thread_main, &threaded[i]) != 0) {
            fprintf(stderr, "test_threads: pthread_create failed\n");
            return 1;
        }
    }
    for (int i = 0; i < 2; i++)
        pthread_join(threads[i], NULL);
    pthread_barrier_destroy(&start_together);

    for (int i = 0; i < 2; i++) {
        failed |= report("threaded run", &threaded[i]);
        if (failed) continue;
        size_t bytes = (size_t)spec[i].n * spec[i].dims * sizeof(float);
        char what[64];
        snprintf(what, sizeof what, "job %d positions", i);
        failed |= !same(what, alone[i].pos, threaded[i].pos, bytes);
        snprintf(what, sizeof what, "job %d velocities", i);
        failed |= !same(what, alone[i].vel, threaded[i].vel, bytes);
        snprintf(what, sizeof what, "job %d contact counts", i);
        failed |= !same(what, alone[i].counts, threaded[i].counts, spec[i].n * sizeof(uint32_t));
        uint64_t contacts = 0;
        for (uint32_t k = 0; k < spec[i].n; k++)
            contacts += threaded[i].counts[k];
        if (contacts == 0) {
            fprintf(stderr, "test_threads: job %d found no contacts; the test would prove little\n",
                    i);
            failed = 1;
        }
    }
    for (int i = 0; i < 2; i++) {
        free_job(&alone[i]);
        free_job(&threaded[i]);
    }
    if (failed) return 1;
    printf("test_threads: two contexts on two threads match their single-threaded runs\n");
    return 0;
}
