# libFuzzer harness (issue 9): only with -DNGRID_FUZZ=ON, which needs Clang
# and instruments the whole build (top-level CMakeLists.txt). Not a ctest
# test: .ci/run builds the target in build-fuzz and runs it for about 60 s
# from the committed seeds in corpus/ (a copy, so the committed seeds stay
# as they are):
#   build-fuzz/tests/fuzz/fuzz_api -max_total_time=60 <work dir> tests/fuzz/corpus
# It links ngrid_internal for the memory-limit hook and the program count.
add_executable(fuzz_api fuzz_api.c)
target_link_libraries(fuzz_api PRIVATE ngrid_internal)
target_link_options(fuzz_api PRIVATE -fsanitize=fuzzer)
if(UNIX)
    target_link_libraries(fuzz_api PRIVATE m)
endif()
