# ngrid-bench: the command line benchmarker (its CLI and CSV: ngrid-bench --help).
# It uses only the public header and links the public `ngrid` target, and
# lists and chooses devices through that API. It links OpenCL for what the
# API does not give (bench/bench_cl.c): the devices listing's type, compute
# units and memory, and the device roofline runs its own two kernels on.
if(NOT TARGET OpenCL::OpenCL)
  find_package(OpenCL REQUIRED)
endif()

add_executable(ngrid-bench
  bench/bench_main.c
  bench/bench_commands.c
  bench/bench_options.c
  bench/bench_csv.c
  bench/bench_progress.c
  bench/bench_session.c
  bench/bench_run.c
  bench/bench_sample.c
  bench/bench_sweep.c
  bench/bench_pareto.c
  bench/bench_track.c
  bench/bench_skip.c
  bench/bench_stress.c
  bench/bench_stress_physics.c
  bench/bench_stress_input.c
  bench/bench_stress_run.c
  bench/bench_devices.c
  bench/bench_cl.c
  bench/bench_roofline.c
  common/scene_box.c
  common/tool_names.c
)
# common/: what the bench and the viewer share (the scene box rule, the name
# tables).
target_include_directories(ngrid-bench PRIVATE common)
set_target_properties(ngrid-bench PROPERTIES
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF
)
target_compile_definitions(ngrid-bench PRIVATE CL_TARGET_OPENCL_VERSION=120)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ngrid-bench PRIVATE -Wall -Wextra -pedantic)
endif()
target_link_libraries(ngrid-bench PRIVATE ngrid OpenCL::OpenCL)
if(UNIX)
  target_link_libraries(ngrid-bench PRIVATE m)
endif()

install(TARGETS ngrid-bench RUNTIME DESTINATION bin)

# ngrid-view (tools/view): ON by default when GLFW (pkg-config glfw3), OpenGL
# and libpng are all found. The library itself never depends on them.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(NGRID_VIEW_GLFW3 QUIET glfw3)
endif()
find_package(OpenGL QUIET)
find_package(PNG QUIET)
if(NGRID_VIEW_GLFW3_FOUND AND OPENGL_FOUND AND PNG_FOUND)
  set(NGRID_VIEWER_DEFAULT ON)
else()
  set(NGRID_VIEWER_DEFAULT OFF)
endif()
option(NGRID_BUILD_VIEWER "Build ngrid-view (needs GLFW, OpenGL and libpng)"
       ${NGRID_VIEWER_DEFAULT})
if(NGRID_BUILD_VIEWER)
  add_subdirectory(view)
endif()
