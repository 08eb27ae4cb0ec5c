#!/usr/bin/env bash
# One-stop set-up for a fresh Debian/Ubuntu machine: installs what is missing,
# builds ngrid into build/, and runs the main job (the default ngrid-bench
# sweep, 1,024..262,144 particles, both methods, written to build/sweep.csv).
#   tools/setup.sh              install + build + sweep
#   tools/setup.sh --no-run     install + build only
#   tools/setup.sh --werror     warnings are errors (CI)
set -euo pipefail
cd "$(dirname "$0")/.."

run_job=1
werror=OFF
extra=()
for arg in "$@"; do
    case "$arg" in
    --no-run) run_job=0 ;;
    --werror) werror=ON ;;
    -D*) extra+=("$arg") ;;
    *) echo "setup.sh: unknown option $arg" >&2; exit 2 ;;
    esac
done

packages=(build-essential cmake pkg-config ocl-icd-opencl-dev opencl-headers pocl-opencl-icd
          clinfo libcmocka-dev python3 python3-numpy python3-pytest python3-venv python3-pip
          libglfw3-dev libgl-dev libpng-dev
          xvfb xauth libgl1-mesa-dri
          valgrind clang libclang-rt-dev) # .ci/run: memcheck, and libFuzzer for tests/fuzz
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    echo "setup.sh: installing ${missing[*]}" >&2
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# The python3 on PATH may be a pyenv one that does not see Debian's
# python3-numpy and python3-pytest: give that interpreter its own
# (tests/python). Its venv module must work too: test_python_install and
# .ci/run pip-install the package into fresh venvs (pip fetches the build
# backend, scikit-build-core, into an isolated build environment itself).
for module in numpy pytest; do
    if ! python3 -c "import $module" 2>/dev/null; then
        echo "setup.sh: installing $module for $(command -v python3)" >&2
        python3 -m pip install -q "$module"
    fi
done
if ! python3 -c 'import ensurepip, venv' 2>/dev/null; then
    echo "setup.sh: $(command -v python3) has no working venv module (python3-venv)" >&2
    exit 1
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DNGRID_WERROR="$werror" "${extra[@]}"
cmake --build build -j"$(nproc)"

if [ "$run_job" -eq 1 ]; then
    ./build/tools/ngrid-bench devices
    ./build/tools/ngrid-bench sweep --csv build/sweep.csv
    echo "setup.sh: the sweep is in build/sweep.csv" >&2
    cat build/sweep.csv
fi
