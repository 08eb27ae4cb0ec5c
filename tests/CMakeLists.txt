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
ngrid_add_suite(test_hash ngrid hash)
ngrid_add_suite(test_metrics ngrid_internal metrics test_lattice.c)
ngrid_add_suite(test_skip ngrid_internal skip test_lattice.c)
ngrid_add_suite(test_stability ngrid_internal stability test_lattice.c)
ngrid_add_suite(test_shape ngrid_internal shape test_lattice.c)
ngrid_add_suite(test_window ngrid_internal window test_lattice.c)
ngrid_add_suite(test_position ngrid_internal position)

# ---- FFI, ABI, install and threads (issue 7) -------------------------------
# Labels ffi, python, pip, abi, install, threads. The Python and ABI tests
# need the shared library; the C++ header test only runs where a C++ compiler
# exists.
if(BUILD_SHARED_LIBS)
    set(Python3_FIND_UNVERSIONED_NAMES FIRST) # the `python3` that setup.sh gave numpy
    find_package(Python3 COMPONENTS Interpreter)
    if(Python3_Interpreter_FOUND)
        # The package ngrid (issue 19): tests/python under pytest, against the
        # source tree's package and this build's library.
        set(NGRID_PYTEST ${Python3_EXECUTABLE} -m pytest -p no:cacheprovider -ra)
        set(NGRID_PYTHON_ENV "NGRID_LIBRARY=$<TARGET_FILE:ngrid>"
            "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/python" "PYTHONDONTWRITEBYTECODE=1")
        add_test(NAME test_python
                 COMMAND ${NGRID_PYTEST} -m "not install" ${CMAKE_CURRENT_SOURCE_DIR}/python)
        add_test(NAME test_python_example
                 COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/python/example.py
                         --particles 1024 --steps 5 --png ${CMAKE_CURRENT_BINARY_DIR}/example.png)
        set_tests_properties(test_python test_python_example PROPERTIES
            LABELS "python;ffi;device" TIMEOUT 600 ENVIRONMENT "${NGRID_PYTHON_ENV}")
        # pip install of the source tree into fresh venvs, and pip wheel (the
        # build backend and numpy come from PyPI or the pip configuration).
        # Not in the sanitizer builds: pip builds its own, plain libngrid.
        if(NOT NGRID_SANITIZE AND NOT NGRID_FUZZ)
            add_test(NAME test_python_install
                     COMMAND ${NGRID_PYTEST} -m install ${CMAKE_CURRENT_SOURCE_DIR}/python)
            set_tests_properties(test_python_install PROPERTIES
                LABELS "python;pip;device" TIMEOUT 1200 ENVIRONMENT "${NGRID_PYTHON_ENV}")
        endif()
    else()
        message(WARNING "python3 not found: test_python will fail (run tools/setup.sh)")
        add_test(NAME test_python COMMAND ${CMAKE_COMMAND} -E false)
        set_tests_properties(test_python PROPERTIES LABELS "python;ffi;device")
    endif()

    add_test(NAME test_abi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_abi.sh
                                   $<TARGET_FILE:ngrid> ${PROJECT_SOURCE_DIR}/include/ngrid/ngrid.h)
    set_tests_properties(test_abi PROPERTIES LABELS "abi")

    add_test(NAME test_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh
                                       ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                                       ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                                       ${CMAKE_CURRENT_BINARY_DIR}/install_test ${CMAKE_C_COMPILER})
    set_tests_properties(test_install PROPERTIES LABELS "install;device" TIMEOUT 600)
endif()

# The header as strict C99 and as C++ (built here; a header that does not
# compile fails the build).
add_executable(test_header_c99 test_header_c99.c)
target_link_libraries(test_header_c99 PRIVATE ngrid)
set_target_properties(test_header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                  C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(test_header_c99 PRIVATE -pedantic-errors -Wall -Wextra -Werror)
endif()
add_test(NAME test_header_c99 COMMAND test_header_c99)
set_tests_properties(test_header_c99 PROPERTIES LABELS "abi")

include(CheckLanguage)
check_language(CXX)
if(CMAKE_CXX_COMPILER)
    enable_language(CXX)
    add_executable(test_header_cxx test_header_cxx.cpp)
    target_link_libraries(test_header_cxx PRIVATE ngrid)
    set_target_properties(test_header_cxx PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON
                                                     CXX_EXTENSIONS OFF)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
        # Not the directory's C warning set: -Wstrict-prototypes is C only.
        set_property(TARGET test_header_cxx PROPERTY COMPILE_OPTIONS
                     -Wall -Wextra -Wpedantic -Werror)
    endif()
    add_test(NAME test_header_cxx COMMAND test_header_cxx)
    set_tests_properties(test_header_cxx PROPERTIES LABELS "abi")
else()
    message(STATUS "no C++ compiler: test_header_cxx is not built")
endif()

find_package(Threads REQUIRED)
add_executable(test_threads test_threads.c)
target_link_libraries(test_threads PRIVATE ngrid Threads::Threads)
set_target_properties(test_threads PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
add_test(NAME test_threads COMMAND test_threads)
set_tests_properties(test_threads PROPERTIES LABELS "threads;device" TIMEOUT 600)
# ---- end of FFI, ABI, install and threads ----------------------------------

# ---- ngrid-view (issue 8) ---------------------------------------------------
# Renders the paper scene headless under Xvfb with Mesa and checks the PNGs of
# frames 1 and 30 (tests/viewer_png_check.py, no numpy). Registered when the
# viewer is built and xvfb-run exists; CI (-Werror) registers it regardless,
# so a missing xvfb-run fails there instead of skipping (tools/setup.sh
# installs it).
if(TARGET ngrid-view)
    find_program(NGRID_XVFB_RUN xvfb-run)
    if(NGRID_XVFB_RUN OR NGRID_WERROR)
        add_test(NAME test_viewer
                 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_viewer.sh $<TARGET_FILE:ngrid-view>
                         ${CMAKE_CURRENT_SOURCE_DIR}/viewer_png_check.py
                         ${CMAKE_CURRENT_BINARY_DIR}/viewer)
        set_tests_properties(test_viewer PROPERTIES LABELS "viewer;device" TIMEOUT 300)
    else()
        message(STATUS "test_viewer not registered: xvfb-run not found")
    endif()
endif()
# ---- end ngrid-view ----------------------------------------------------------

# ---- reliability (issue 9) ---------------------------------------------------
# test_failure: failure paths through the internal hooks and NGRID_KERNEL_DIR
# (it copies the kernel sources from cl/). test_determinism: same seed, same
# state for every method, integrator and dimension.
ngrid_add_suite(test_failure ngrid_internal failure)
target_compile_definitions(test_failure PRIVATE NGRID_CL_SOURCE_DIR="${PROJECT_SOURCE_DIR}/cl")
ngrid_add_suite(test_determinism ngrid determinism)

# Valgrind memcheck over test_api: no definite leak, no invalid access
# (about 10 s with PoCL's kernel cache warm). tests/valgrind.supp holds PoCL's,
# LLVM's and ld.so's own noise. PoCL runs with its SSE4.1 kernel library
# (POCL_KERNELLIB_NAME=sse41, target "penryn"): under valgrind it sees a
# Haswell CPU and LLVM's AVX code uses an encoding valgrind 3.19 cannot run
# (SIGILL in a kernel). A native run of test_api first fills PoCL's kernel
# cache for that target, which compiling under valgrind would take minutes;
# both runs use 8 vector lanes (NGRID_LANE_WIDTH=8): natively PoCL reports
# AVX-512's 16, under valgrind 8, and different widths are different kernels.
# Not in the sanitizer builds (valgrind and ASan exclude each other). CI
# (-Werror) registers it regardless, so a missing valgrind fails there
# (tools/setup.sh installs it).
if(NOT NGRID_SANITIZE AND NOT NGRID_FUZZ)
    find_program(NGRID_VALGRIND valgrind)
    if(NGRID_VALGRIND OR NGRID_WERROR)
        if(NOT NGRID_VALGRIND)
            set(NGRID_VALGRIND valgrind)
        endif()
        add_test(NAME test_api_valgrind_kcache COMMAND test_api)
        add_test(NAME test_api_valgrind
                 COMMAND ${NGRID_VALGRIND} --tool=memcheck --leak-check=full
                         --errors-for-leak-kinds=definite --show-leak-kinds=definite
                         --error-exitcode=1 --num-callers=40
                         --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp
                         $<TARGET_FILE:test_api>)
        set_tests_properties(test_api_valgrind_kcache test_api_valgrind PROPERTIES
                             LABELS "valgrind;device"
                             ENVIRONMENT "POCL_KERNELLIB_NAME=sse41;NGRID_LANE_WIDTH=8")
        set_tests_properties(test_api_valgrind_kcache PROPERTIES
                             FIXTURES_SETUP ngrid_valgrind_kcache TIMEOUT 600)
        set_tests_properties(test_api_valgrind PROPERTIES
                             FIXTURES_REQUIRED ngrid_valgrind_kcache TIMEOUT 900)
    else()
        message(STATUS "test_api_valgrind not registered: valgrind not found")
    endif()
endif()

if(NGRID_FUZZ)
    add_subdirectory(fuzz)
endif()

# Sanitizer builds: every test of this directory gets the LSan suppressions
# (the OpenCL runtime's own leaks, tests/lsan.supp) and halts on UB. Tests
# whose process is not ours (python3 loading libngrid, the install test's
# consumers built without sanitizer flags) get the ASan runtime preloaded and
# no leak check (the interpreter's and the toolchain's leaks are not ours);
# the viewer skips the leak check because GLFW dlclose()s the X and GL
# libraries, whose remaining blocks LSan then reports from "<unknown module>".
# Deferred to the end of this directory so tests added below are covered too.
function(ngrid_sanitizer_test_env)
    get_property(tests DIRECTORY PROPERTY TESTS)
    if(CMAKE_C_COMPILER_ID MATCHES "Clang")
        set(asan_name libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)
    else()
        set(asan_name libasan.so)
    endif()
    # libstdc++ too: ASan's __cxa_throw interceptor needs it loaded at start-up,
    # or a C++ extension module that throws (matplotlib's) trips a CHECK.
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=${asan_name}
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(lsan "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
    set(ubsan "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
    foreach(t ${tests})
        get_property(labels TEST ${t} PROPERTY LABELS)
        set(env ${lsan} ${ubsan})
        if("ffi" IN_LIST labels OR "install" IN_LIST labels)
            list(APPEND env "ASAN_OPTIONS=detect_leaks=0" "LD_PRELOAD=${asan_runtime}:${cxx_runtime}")
        elseif("viewer" IN_LIST labels)
            list(APPEND env "ASAN_OPTIONS=detect_leaks=0")
        else()
            list(APPEND env "ASAN_OPTIONS=detect_leaks=1")
        endif()
        set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT ${env})
    endforeach()
endfunction()
if(NGRID_SANITIZE)
    if(CMAKE_VERSION VERSION_LESS 3.19)
        message(FATAL_ERROR "NGRID_SANITIZE needs CMake >= 3.19 (cmake_language(DEFER))")
    endif()
    cmake_language(DEFER CALL ngrid_sanitizer_test_env)
endif()
# ---- end reliability -----------------------------------------------------------

# ---- ngrid-bench, run-long (issue 16) ------------------------------------------
# tests/test_bench.py drives ngrid-bench: the scaled box rule (extents and fill
# per N, 2D and 3D), the run-long columns, the sampling left out of the timing
# (about 35 s on PoCL). Registered where the bench is built.
if(TARGET ngrid-bench)
    find_package(Python3 COMPONENTS Interpreter)
    if(Python3_Interpreter_FOUND)
        add_test(NAME test_bench COMMAND ${Python3_EXECUTABLE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench.py $<TARGET_FILE:ngrid-bench>)
    else()
        message(WARNING "python3 not found: test_bench will fail (run tools/setup.sh)")
        add_test(NAME test_bench COMMAND ${CMAKE_COMMAND} -E false)
    endif()
    set_tests_properties(test_bench PROPERTIES LABELS "bench;device" TIMEOUT 300)
endif()
# ---- end ngrid-bench, run-long ---------------------------------------------------

# ---- layers (issue 18) -----------------------------------------------------------
# tests/test_layers.py: no circle of cross-file calls in src/, the bench or the
# viewer (tools/call_graph.py), and the graph finds one where there is one.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
    add_test(NAME test_layers COMMAND ${Python3_EXECUTABLE}
             ${CMAKE_CURRENT_SOURCE_DIR}/test_layers.py ${PROJECT_SOURCE_DIR})
else()
    message(WARNING "python3 not found: test_layers will fail (run tools/setup.sh)")
    add_test(NAME test_layers COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(test_layers PROPERTIES LABELS "style")
