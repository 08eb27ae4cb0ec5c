#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, then builds tests/consumer
# against that prefix three ways (a plain compiler line from pkg-config, CMake
# with pkg-config, CMake with find_package(ngrid)) and runs each program.
#   test_install.sh CMAKE BUILD_DIR CONSUMER_SRC WORK_DIR C_COMPILER
set -euo pipefail
cmake=$1
build=$2
consumer=$3
work=$4
cc=$5

prefix=$work/prefix
rm -rf "$work"
mkdir -p "$work"
step() { echo "test_install: $*"; }

step "cmake --install $build --prefix $prefix"
"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log"

header=$prefix/include/ngrid/ngrid.h
[ -f "$header" ] || { echo "test_install: no $header" >&2; exit 1; }
pc=$(find "$prefix" -name ngrid.pc -path '*/pkgconfig/*' | head -n 1)
config=$(find "$prefix" -name ngridConfig.cmake | head -n 1)
version=$(find "$prefix" -name ngridConfigVersion.cmake | head -n 1)
lib=$(find "$prefix" -name 'libngrid.so.0' | head -n 1)
for f in "$pc" "$config" "$version" "$lib"; do
    [ -n "$f" ] || { echo "test_install: the install lacks a file; it holds:" >&2; find "$prefix" >&2; exit 1; }
done
libdir=$(dirname "$lib")
step "installed $lib, $pc, $config"

# 1. pkg-config, by hand.
export PKG_CONFIG_PATH=$(dirname "$pc")
pkg-config --exists --print-errors ngrid
[ "$(pkg-config --modversion ngrid)" = "$(sed -n 's/^#define NGRID_VERSION_STRING "\(.*\)"/\1/p' "$header")" ] ||
    { echo "test_install: ngrid.pc version differs from the header's" >&2; exit 1; }
# shellcheck disable=SC2046
"$cc" -std=c99 -Wall -Wextra -pedantic -Werror -o "$work/consumer_cc" "$consumer/main.c" \
    $(pkg-config --cflags --libs ngrid) -lm
step "run the consumer built with $cc \$(pkg-config --cflags --libs ngrid)"
LD_LIBRARY_PATH=$libdir "$work/consumer_cc"

# 2. CMake through pkg-config, 3. CMake through find_package(ngrid).
for mode in pkgconfig find_package; do
    flag=OFF
    [ "$mode" = pkgconfig ] && flag=ON
    "$cmake" -S "$consumer" -B "$work/$mode" -DCMAKE_C_COMPILER="$cc" \
        -DCMAKE_PREFIX_PATH="$prefix" -DNGRID_CONSUMER_PKGCONFIG=$flag >"$work/$mode.log"
    "$cmake" --build "$work/$mode" >>"$work/$mode.log" ||
        { cat "$work/$mode.log" >&2; exit 1; }
    step "run the consumer built by CMake with $mode"
    LD_LIBRARY_PATH=$libdir "$work/$mode/consumer"
done
# find_package must have found this prefix's package, not another one.
grep -q "ngrid_DIR:PATH=$(dirname "$config")" "$work/find_package/CMakeCache.txt" ||
    { echo "test_install: find_package(ngrid) found another package" >&2; exit 1; }
step "ok"
