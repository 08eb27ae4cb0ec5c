// The public header compiled as C++ (-std=c++11 -Wall -Wextra -Wpedantic
// -Werror): it must parse, and its extern "C" block must give the C names, so
// linking against libngrid resolves every function taken below.
#include "ngrid/ngrid.h"
#include "ngrid/ngrid.h" // the include guard holds

#include <cstdio>
#include <cstring>

namespace {

// Every function, by address: a missing extern "C" fails at link time.
typedef void (*any_fn)();
const any_fn functions[] = {
    reinterpret_cast<any_fn>(&ngrid_version_number),
    reinterpret_cast<any_fn>(&ngrid_version_string),
    reinterpret_cast<any_fn>(&ngrid_status_string),
    reinterpret_cast<any_fn>(&ngrid_device_count),
    reinterpret_cast<any_fn>(&ngrid_device_name),
    reinterpret_cast<any_fn>(&ngrid_context_create),
    reinterpret_cast<any_fn>(&ngrid_context_destroy),
    reinterpret_cast<any_fn>(&ngrid_context_device_name),
    reinterpret_cast<any_fn>(&ngrid_context_errmsg),
    reinterpret_cast<any_fn>(&ngrid_sim_create),
    reinterpret_cast<any_fn>(&ngrid_sim_destroy),
    reinterpret_cast<any_fn>(&ngrid_sim_set_param_i),
    reinterpret_cast<any_fn>(&ngrid_sim_set_param_f),
    reinterpret_cast<any_fn>(&ngrid_sim_get_param_i),
    reinterpret_cast<any_fn>(&ngrid_sim_get_param_f),
    reinterpret_cast<any_fn>(&ngrid_param_bounds),
    reinterpret_cast<any_fn>(&ngrid_sim_load_scene),
    reinterpret_cast<any_fn>(&ngrid_sim_write_state),
    reinterpret_cast<any_fn>(&ngrid_sim_read_state),
    reinterpret_cast<any_fn>(&ngrid_sim_step),
    reinterpret_cast<any_fn>(&ngrid_sim_finish),
    reinterpret_cast<any_fn>(&ngrid_sim_read_contact_counts),
    reinterpret_cast<any_fn>(&ngrid_sim_phase_ms),
    reinterpret_cast<any_fn>(&ngrid_sim_measure),
};

// The macros are constant expressions C++ can use.
static_assert(NGRID_VERSION_NUMBER ==
                  NGRID_VERSION_MAJOR * 10000 + NGRID_VERSION_MINOR * 100 + NGRID_VERSION_PATCH,
              "version number");
static_assert(NGRID_OK == 0 && NGRID_ERR_INVALID_ARG < 0, "status values");
static_assert(NGRID_MAX_PARTICLES > 0u, "particle limit");

} // namespace

int main() {
    for (any_fn f : functions)
        if (!f) return 1;
    if (ngrid_version_number() != NGRID_VERSION_NUMBER) {
        std::fprintf(stderr, "library %d, header %d\n", ngrid_version_number(),
                     NGRID_VERSION_NUMBER);
        return 1;
    }
    if (std::strcmp(ngrid_version_string(), NGRID_VERSION_STRING) != 0) return 1;
    ngrid_context_destroy(nullptr);
    ngrid_sim_destroy(nullptr);
    std::printf("ngrid.h compiles and links as C++ (%zu functions)\n",
                sizeof functions / sizeof functions[0]);
    return 0;
}
