# ngrid-view: the GLFW + OpenGL 3.3 core viewer. Built only when
# NGRID_BUILD_VIEWER is ON (tools/CMakeLists.txt defaults it ON when glfw3,
# OpenGL and PNG are found); the library never depends on any of them.
# GL entry points are loaded at run time with glfwGetProcAddress (gl_loader.c).
# It uses the public ngrid API only (devices, names, sims): no OpenCL of its own.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
find_package(OpenGL REQUIRED)
find_package(PNG REQUIRED)

add_executable(ngrid-view
  view_main.c
  view_options.c
  view_window.c
  view_camera.c
  view_render.c
  view_sim.c
  view_screenshot.c
  gl_loader.c
  ../common/scene_box.c
  ../common/tool_names.c
)
target_include_directories(ngrid-view PRIVATE ../common)
set_target_properties(ngrid-view PROPERTIES
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF
)
target_link_libraries(ngrid-view PRIVATE ngrid PkgConfig::GLFW3 OpenGL::GL PNG::PNG)
if(UNIX)
  target_link_libraries(ngrid-view PRIVATE m)
endif()

install(TARGETS ngrid-view RUNTIME DESTINATION bin)
