/* The public header compiled as strict C99 (-std=c99 -pedantic -Wall -Wextra
 * -Werror and then some): it must need no extension and no other header. */
#include "ngrid/ngrid.h"
#include "ngrid/ngrid.h" /* the include guard holds */

#include <stdio.h>
#include <string.h>

/* A compile-time check that works in C99. */
#define STATIC_CHECK(name, cond) typedef char name[(cond) ? 1 : -1]
STATIC_CHECK(version_number_adds_up,
             NGRID_VERSION_NUMBER ==
                 NGRID_VERSION_MAJOR * 10000 + NGRID_VERSION_MINOR * 100 + NGRID_VERSION_PATCH);
STATIC_CHECK(max_particles_fits_uint32, NGRID_MAX_PARTICLES <= 0xffffffffu);

int main(void) {
    /* The handle types are incomplete, pointers to them are fine. */
    ngrid_context *ctx = NULL;
    ngrid_sim *sim = NULL;
    ngrid_sim_destroy(sim);
    ngrid_context_destroy(ctx);
    if (ngrid_version_number() != NGRID_VERSION_NUMBER) return 1;
    if (strcmp(ngrid_version_string(), NGRID_VERSION_STRING) != 0) return 1;
    printf("ngrid.h compiles as C99 -pedantic\n");
    return 0;
}
