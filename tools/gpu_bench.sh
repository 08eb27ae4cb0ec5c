#!/usr/bin/env bash
# Benchmarks ngrid on a machine with an OpenCL GPU and writes the results for
# data/bench/<gpu-slug>/: the device list, a sweep of both methods over
# 1,024..1,048,576 particles (long and Table 1 forms), the pareto table and the
# track of its frontier: the same moving, run-long tables as
# tools/make_reference.sh (scaled box, timed steps 150..250 of a 500-step run,
# the exact comparison every 50 steps). Meant to finish within 10 minutes on a
# current GPU.
#
#   tools/gpu_bench.sh [DEVICE_SPEC]        (default: nvidia)
#
# Needs cmake and a C compiler; OpenCL headers and an ICD loader come from
# Debian's packages or, on a CUDA machine, from the CUDA toolkit. When the
# NVIDIA driver's ICD is installed but not registered, a vendors directory
# naming libnvidia-opencl.so.1 is made for this run (no root needed).
# QUICK=1 runs tiny sizes, to check the script itself on any device.
set -euo pipefail
cd "$(dirname "$0")/.."
spec="${1:-nvidia}"
build=build-gpu

if [ ! -e /etc/OpenCL/vendors/nvidia.icd ] && ldconfig -p 2>/dev/null | grep -q libnvidia-opencl.so.1; then
    vendors=$(mktemp -d)
    echo libnvidia-opencl.so.1 > "$vendors/nvidia.icd"
    for f in /etc/OpenCL/vendors/*.icd; do [ -e "$f" ] && cp "$f" "$vendors/"; done
    export OCL_ICD_VENDORS="$vendors"
fi

cmake_args=(-DCMAKE_BUILD_TYPE=Release -DNGRID_BUILD_TESTS=OFF -DNGRID_BUILD_VIEWER=OFF)
if [ ! -e /usr/include/CL/cl.h ] && [ -e /usr/local/cuda/include/CL/cl.h ]; then
    cmake_args+=(-DOpenCL_INCLUDE_DIR=/usr/local/cuda/include)
    for lib in /usr/local/cuda/lib64/libOpenCL.so /usr/local/cuda/lib64/libOpenCL.so.1; do
        [ -e "$lib" ] && cmake_args+=(-DOpenCL_LIBRARY="$lib") && break
    done
fi
cmake -S . -B "$build" "${cmake_args[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)" --target ngrid-bench >/dev/null
bench="$build/tools/ngrid-bench"

"$bench" devices
name=$("$bench" sweep --device "$spec" --counts 1024 --steps 1 --warmup 0 --tail 0 --method ng -q |
       python3 -c 'import csv,sys; print(list(csv.DictReader(sys.stdin))[0]["device"])')
slug=$(printf '%s' "${name##*/ }" | tr 'A-Z' 'a-z' | tr -cs 'a-z0-9' '-' | sed 's/^-//; s/-$//')
out="data/bench/$slug"
mkdir -p "$out"
echo "gpu_bench.sh: $name -> $out" >&2

if [ "${QUICK:-0}" = 1 ]; then
    counts=1024,4096
    window=(--steps 3 --warmup 20 --tail 20 --sample-every 10)
    pareto=(--particles 4096 "${window[@]}")
    track=(--particles 4096 --steps 40 --sample-every 10)
else
    counts=1024,2048,4096,8192,16384,32768,65536,131072,262144,524288,1048576
    window=()
    pareto=(--particles 262144)
    track=(--particles 262144)
fi
"$bench" devices > "$out/devices.txt"
"$bench" sweep --device "$spec" --counts "$counts" "${window[@]}" --csv "$out/sweep.csv"
"$bench" sweep --device "$spec" --counts "$counts" "${window[@]}" --table1 --csv "$out/table1.csv"
"$bench" pareto --device "$spec" "${pareto[@]}" --csv "$out/pareto.csv"
# The frontier's track needs plot_sweep.py's --frontier (python3, no matplotlib).
python3 tools/plot_sweep.py --frontier "$out/pareto.csv" | {
    first=1
    while read -r config; do
        # shellcheck disable=SC2086
        "$bench" track --device "$spec" "${track[@]}" $config -q --csv "$out/track_one.csv"
        if [ "$first" = 1 ]; then cat "$out/track_one.csv"; else tail -n +2 "$out/track_one.csv"; fi
        first=0
    done
} > "$out/track.csv"
rm -f "$out/track_one.csv"
if python3 -c 'import matplotlib' 2>/dev/null && [ -e tools/plot_sweep.py ]; then
    python3 tools/plot_sweep.py "$out/sweep.csv" --out "$out/sweep.png" \
        --pareto "$out/pareto.csv" --pareto-out "$out/pareto.png" \
        --track "$out/track.csv" --track-out "$out/track.png"
fi
cat "$out/table1.csv"
