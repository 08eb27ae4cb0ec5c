#!/usr/bin/env bash
# ctest "viewer": ngrid-view renders the paper scene headless under Xvfb with
# Mesa; frame 1 and frame 30 must show particles and differ.
#   test_viewer.sh VIEWER CHECKER OUTDIR
# A missing xvfb-run or python3 fails the test (CI installs both).
set -euo pipefail
viewer=$1
checker=$2
outdir=$3
for tool in xvfb-run python3; do
    command -v "$tool" >/dev/null || { echo "test_viewer: $tool not found" >&2; exit 1; }
done
mkdir -p "$outdir"
common=(--size 320x240 --particles 8192 --scene paper --dims 3)
for frames in 1 30; do
    rm -f "$outdir/frame$frames.png"
    xvfb-run -a -s "-screen 0 1024x768x24" \
        "$viewer" "${common[@]}" --frames "$frames" --screenshot "$outdir/frame$frames.png"
    [ -s "$outdir/frame$frames.png" ] || { echo "test_viewer: no frame$frames.png" >&2; exit 1; }
done
python3 "$checker" "$outdir/frame1.png" "$outdir/frame30.png"

# Bad input fails with one line and status 1, never a crash.
set +e
DISPLAY= WAYLAND_DISPLAY= "$viewer" --frames 1 2>"$outdir/nodisplay.txt"
status=$?
set -e
lines=$(wc -l <"$outdir/nodisplay.txt")
if [ "$status" -ne 1 ] || [ "$lines" -ne 1 ]; then
    echo "test_viewer: without a display: status $status, $lines lines (want 1 and 1):" >&2
    cat "$outdir/nodisplay.txt" >&2
    exit 1
fi
echo "ok: without a display: $(cat "$outdir/nodisplay.txt")"
