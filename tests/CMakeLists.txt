# cmocka suites, one executable per area (STYLE.md). Public-API suites link
# `ngrid`; suites that use the internal hooks link `ngrid_internal` only.
# Every suite needs an OpenCL device: NGRID_DEVICE picks it (ngrid_context_create
# with NULL), and a missing device fails the suite instead of skipping it.

find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# ngrid_add_suite(NAME LIBRARY LABEL [extra sources...])
function(ngrid_add_suite name library label)
    add_executable(${name} ${name}.c test_util.c ${ARGN})
    target_link_libraries(${name} PRIVATE ${library} PkgConfig::CMOCKA)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
    if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
        # The CPU side of the contact tests must round exactly as the device
        # does (no fused multiply-add).
        target_compile_options(${name} PRIVATE -ffp-contract=off)
    endif()
    if(UNIX)
        target_link_libraries(${name} PRIVATE m)
    endif()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${label};device" TIMEOUT 600)
endfunction()

ngrid_add_suite(test_api ngrid api)
ngrid_add_suite(test_params ngrid params)
ngrid_add_suite(test_ngrid ngrid_internal ngrid test_lattice.c)
ngrid_add_suite(test_physics ngrid_internal physics test_lattice.c)
