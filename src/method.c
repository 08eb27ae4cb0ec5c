/* The search methods as one table: their public names. */
#include <stddef.h>

#include "internal.h"

static const char *const method_names[] = {
    [NGRID_METHOD_NEIGHBORHOOD_GRID] = "ng",
    [NGRID_METHOD_UNIFORM_GRID] = "ug",
    [NGRID_METHOD_BRUTE_FORCE] = "brute",
};

const char *ngrid_method_name(int method) {
    int count = (int)(sizeof method_names / sizeof method_names[0]);
    return method >= 0 && method < count ? method_names[method] : NULL;
}
