# A user's project built against an installed ngrid (tests/test_install.sh):
#   cmake -S tests/consumer -B b -DCMAKE_PREFIX_PATH=PREFIX                  find_package(ngrid)
#   cmake -S tests/consumer -B b -DNGRID_CONSUMER_PKGCONFIG=ON ...          pkg-config ngrid
cmake_minimum_required(VERSION 3.16)
project(ngrid_consumer LANGUAGES C)

option(NGRID_CONSUMER_PKGCONFIG "Find ngrid with pkg-config instead of find_package" OFF)

add_executable(consumer main.c)
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(NGRID_CONSUMER_PKGCONFIG)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(NGRID REQUIRED IMPORTED_TARGET ngrid)
  target_link_libraries(consumer PRIVATE PkgConfig::NGRID)
else()
  find_package(ngrid 0.1 REQUIRED CONFIG)
  target_link_libraries(consumer PRIVATE ngrid::ngrid)
endif()
find_library(CONSUMER_MATH m)
if(CONSUMER_MATH)
  target_link_libraries(consumer PRIVATE ${CONSUMER_MATH})
endif()
