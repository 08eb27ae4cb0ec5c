#!/bin/sh
# Regenerates the reference results of one device under data/bench/<device-slug>/:
#   sweep.csv   ngrid-bench sweep (defaults: paper scene, 3D, 1,024..262,144, ng and ug,
#               scaled box, timed steps 150..250 of a 500-step run sampled every 50)
#   table1.csv  ngrid-bench sweep --table1 (the paper's Table 1, same defaults; ng at
#               the library's defaults and at the paper's r = 4)
#   pareto.csv  ngrid-bench pareto (65,536 particles)
#   track.csv   ngrid-bench track (1,000 steps) of each configuration on the pareto
#               frontier (by recall_min), at the pareto's count
#   sweep.png, pareto.png (with recall against step of the frontier), track.png
#               tools/plot_sweep.py on them
# With --all also skip.csv (ngrid-bench skip) and stress.csv (ngrid-bench stress).
#
# Usage (from anywhere; build first, see the README):
#   tools/make_reference.sh [--device SPEC] [--build DIR] [--out DIR] [--quick] [--all]
#
#   --device SPEC  as ngrid-bench --device (default: $NGRID_DEVICE, else the first GPU,
#                  else the first device)
#   --build DIR    the build tree holding tools/ngrid-bench (default: build)
#   --out DIR      where to write (default: data/bench/<slug>, the slug made from the
#                  device name the bench reports, e.g. pthread-skylake-avx512-intel-xeon-processor)
#   --quick        small sizes, to test this script (counts 1024,2048, 2 timed steps,
#                  pareto, track and skip at 4,096, short runs and stress), written by default to
#                  <build>/reference-quick/<slug>, not data/: never commit its output
#   --all          also skip.csv and stress.csv
#
# Run it on an otherwise idle machine: the numbers are timings.
set -eu

repo=$(cd "$(dirname "$0")/.." && pwd)
build="$repo/build"
out=""
quick=0
all=0
device=""

while [ $# -gt 0 ]; do
    case "$1" in
    --device) device="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --all) all=1; shift ;;
    -h | --help) sed -n '2,28p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make_reference.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
done

bench="$build/tools/ngrid-bench"
if [ ! -x "$bench" ]; then
    echo "make_reference.sh: no $bench: build first (cmake -S . -B build && cmake --build build)" >&2
    exit 1
fi
python=${PYTHON:-python3}
if ! "$python" -c "import matplotlib" 2>/dev/null; then
    echo "make_reference.sh: $python cannot import matplotlib (pip install matplotlib)" >&2
    exit 1
fi

set --
[ -n "$device" ] && set -- --device "$device"
if [ "$quick" = 1 ]; then
    sweep_args="--counts 1024,2048 --steps 2 --warmup 20 --tail 20 --sample-every 10"
    pareto_args="--particles 4096 --steps 2 --warmup 20 --tail 20 --sample-every 10"
    track_args="--particles 4096 --steps 40 --sample-every 10"
    skip_args="--particles 4096 --steps 2 --warmup 1 --tail 0 --sample-every 10"
    stress_args="--long-steps 500 --sweep-steps 200 --sample-every 50"
else
    sweep_args=""
    pareto_args=""
    track_args="--particles 65536"
    skip_args=""
    stress_args=""
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "make_reference.sh: sweep" >&2
# shellcheck disable=SC2086
"$bench" sweep "$@" $sweep_args --csv "$tmp/sweep.csv"

# The device as the bench named it (the CSV's third column, quoted), made a slug
# from its device part: lower case, runs of anything else than a-z0-9 as one '-'.
name=$(sed -n '2p' "$tmp/sweep.csv" | sed 's/^[^,]*,[^,]*,"\([^"]*\)".*/\1/')
slug=$(printf '%s\n' "${name##*/ }" | tr 'A-Z' 'a-z' | sed 's/(r)//g; s/(tm)//g' |
    sed 's/[^a-z0-9][^a-z0-9]*/-/g; s/^-//; s/-$//' | cut -c1-64)
[ -n "$slug" ] || slug=unknown-device
if [ -z "$out" ] && [ "$quick" = 1 ]; then out="$build/reference-quick/$slug"; fi
[ -n "$out" ] || out="$repo/data/bench/$slug"
mkdir -p "$out"
echo "make_reference.sh: device '$name' -> $out" >&2

echo "make_reference.sh: sweep --table1" >&2
# shellcheck disable=SC2086
"$bench" sweep --table1 "$@" $sweep_args --csv "$tmp/table1.csv"
echo "make_reference.sh: pareto" >&2
# shellcheck disable=SC2086
"$bench" pareto "$@" $pareto_args --csv "$tmp/pareto.csv"
echo "make_reference.sh: track of the pareto frontier" >&2
# One track run per frontier configuration, concatenated under one header.
"$python" "$repo/tools/plot_sweep.py" --frontier "$tmp/pareto.csv" >"$tmp/frontier.txt"
first=1
while read -r config; do
    # shellcheck disable=SC2086
    "$bench" track "$@" $track_args $config --csv "$tmp/track_one.csv"
    if [ "$first" = 1 ]; then cat "$tmp/track_one.csv"; else tail -n +2 "$tmp/track_one.csv"; fi
    first=0
done <"$tmp/frontier.txt" >"$tmp/track.csv"
if [ "$all" = 1 ]; then
    echo "make_reference.sh: skip" >&2
    # shellcheck disable=SC2086
    "$bench" skip "$@" $skip_args --csv "$tmp/skip.csv"
    echo "make_reference.sh: stress (exit 1 when a row fails: its rows are kept)" >&2
    # shellcheck disable=SC2086
    "$bench" stress "$@" $stress_args --csv "$tmp/stress.csv" || [ $? -eq 1 ]
fi

"$python" "$repo/tools/plot_sweep.py" "$tmp/sweep.csv" --out "$tmp/sweep.png" \
    --pareto "$tmp/pareto.csv" --pareto-out "$tmp/pareto.png" \
    --track "$tmp/track.csv" --track-out "$tmp/track.png"

for f in sweep.csv table1.csv pareto.csv track.csv sweep.png pareto.png track.png skip.csv \
    stress.csv; do
    if [ -f "$tmp/$f" ]; then cp "$tmp/$f" "$out/$f"; fi
done
echo "make_reference.sh: wrote $(cd "$out" && ls | tr '\n' ' ')in $out" >&2
