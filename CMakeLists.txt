cmake_minimum_required(VERSION 3.16)
# The one version is NGRID_VERSION_STRING in the header (pyproject.toml reads
# the same line for the Python package).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/ngrid/ngrid.h NGRID_VERSION_LINE
     REGEX "^#define[ \t]+NGRID_VERSION_STRING[ \t]+\"[0-9]+\\.[0-9]+\\.[0-9]+\"")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" NGRID_HEADER_VERSION "${NGRID_VERSION_LINE}")
if(NOT NGRID_HEADER_VERSION)
  message(FATAL_ERROR "no NGRID_VERSION_STRING \"X.Y.Z\" in include/ngrid/ngrid.h")
endif()
project(ngrid VERSION ${NGRID_HEADER_VERSION} LANGUAGES C)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS include/ngrid/ngrid.h)

option(BUILD_SHARED_LIBS "Build libngrid as a shared library" ON)
option(NGRID_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(NGRID_BUILD_TESTS "Build the test suites" ON)
option(NGRID_BUILD_TOOLS "Build ngrid-bench" ON)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes)
  if(NGRID_WERROR)
    add_compile_options(-Werror)
  endif()
endif()

# -DNGRID_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on the
# library, the tools and the tests (.ci/run builds build-asan this way). UB
# halts at the first report. Leaks inside the OpenCL runtime are suppressed by
# tests/lsan.supp, which the test environment names (tests/CMakeLists.txt).
option(NGRID_SANITIZE "Build everything with ASan + UBSan" OFF)
if(NGRID_SANITIZE)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "NGRID_SANITIZE needs GCC or Clang")
  endif()
  set(NGRID_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                           -fno-omit-frame-pointer -g)
  add_compile_options(${NGRID_SANITIZE_FLAGS})
  add_link_options(${NGRID_SANITIZE_FLAGS})
endif()
# -DNGRID_FUZZ=ON (Clang only): the libFuzzer harness tests/fuzz/fuzz_api, a
# plain target outside ctest; everything gets coverage instrumentation and
# ASan + UBSan (.ci/run builds build-fuzz this way and runs it for 60 s).
option(NGRID_FUZZ "Build the libFuzzer harness tests/fuzz (needs Clang)" OFF)
if(NGRID_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NGRID_FUZZ needs Clang (libFuzzer): configure with CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCL REQUIRED)
find_library(MATH_LIBRARY m)

# Embed every kernel source, cl/*.cl and cl/ngrid_shared.h, as a byte array in
# the build tree (never committed), under its file name: src/program.c names
# the pieces of each program and their order, so nothing here is ordered.
# cl/ngrid_shared.h is also a C header (src/internal.h includes it).
file(GLOB NGRID_CL_ABS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cl/*.cl)
list(SORT NGRID_CL_ABS)
list(INSERT NGRID_CL_ABS 0 ${CMAKE_CURRENT_SOURCE_DIR}/cl/ngrid_shared.h)
set(NGRID_EMBEDDED_C ${CMAKE_CURRENT_BINARY_DIR}/embedded_kernels.c)
string(REPLACE ";" "," NGRID_CL_ARG "${NGRID_CL_ABS}")
add_custom_command(
  OUTPUT ${NGRID_EMBEDDED_C}
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${NGRID_CL_ARG}" -DOUTPUT=${NGRID_EMBEDDED_C}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed_cl.cmake
  DEPENDS ${NGRID_CL_ABS} ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed_cl.cmake
  COMMENT "Embedding OpenCL kernel sources" VERBATIM)

set(NGRID_LIB_SOURCES
    src/error.c src/context.c src/program.c src/device.c src/state.c src/variant.c src/sim.c src/params.c src/ngrid_sort.c src/ngrid_method.c
    src/hash_method.c src/brute_method.c src/method.c src/metrics.c src/position.c src/position_list.c
    src/scenes.c src/reference.c src/lattice.c src/recall_check.c src/search_cost.c src/window.c
    src/completion.c
    ${NGRID_EMBEDDED_C})

# One set of objects: the public library, and a static copy with the internal
# symbols visible for the white-box tests.
add_library(ngrid_objects OBJECT ${NGRID_LIB_SOURCES})
set_target_properties(ngrid_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
                                               C_VISIBILITY_PRESET hidden)
target_include_directories(ngrid_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ngrid_objects PUBLIC OpenCL::OpenCL)
target_compile_definitions(ngrid_objects PRIVATE NGRID_BUILDING_LIBRARY)
if(NOT BUILD_SHARED_LIBS)
  target_compile_definitions(ngrid_objects PUBLIC NGRID_STATIC_DEFINE)
endif()

add_library(ngrid $<TARGET_OBJECTS:ngrid_objects>)
add_library(ngrid::ngrid ALIAS ngrid)
set_target_properties(ngrid PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
                                       C_VISIBILITY_PRESET hidden)
target_include_directories(ngrid PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(ngrid PRIVATE OpenCL::OpenCL)
if(MATH_LIBRARY)
  target_link_libraries(ngrid PRIVATE ${MATH_LIBRARY})
endif()
if(NOT BUILD_SHARED_LIBS)
  target_compile_definitions(ngrid PUBLIC NGRID_STATIC_DEFINE)
  target_link_libraries(ngrid PUBLIC OpenCL::OpenCL)
endif()

add_library(ngrid_internal STATIC $<TARGET_OBJECTS:ngrid_objects>)
target_include_directories(ngrid_internal PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(ngrid_internal PUBLIC NGRID_STATIC_DEFINE)
target_link_libraries(ngrid_internal PUBLIC OpenCL::OpenCL)
if(MATH_LIBRARY)
  target_link_libraries(ngrid_internal PUBLIC ${MATH_LIBRARY})
endif()

include(GNUInstallDirs)
include(tools/ngrid_install.cmake)

if(NGRID_BUILD_TOOLS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()
if(NGRID_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  enable_testing()
  add_subdirectory(tests)
endif()
