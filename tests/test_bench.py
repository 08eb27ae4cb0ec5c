#!/usr/bin/env python3
"""ngrid-bench's run-long benchmark (issue 16), through its command line.

    tests/test_bench.py PATH/TO/ngrid-bench

- The scaled box rule: box_half = s * 2R (s the smallest integer with
  s^dims >= N) and the paper scene's bounding box filling 1/2^dims of the box
  (less where its last layer is partial), 2D and 3D, up to 262,144; the fixed
  box is [-1, 1].
- The run-long columns of sweep, pareto, --table1 and track: present,
  consistent (recall_min <= recall_mean <= 1, exactly 1 for the exact
  methods, samples >= 2), the exact rows' recall 1.
- The sampling is not timed: with a sample after every timed step, the
  median step time stays far below the cost of one sample.

Small runs only (about 30 s with PoCL's kernel cache warm). Needs an OpenCL
device, as NGRID_DEVICE picks it; only the standard library.
"""

import csv
import io
import math
import subprocess
import sys

BENCH = None
FAILURES = []

# The library's default particle radius per dims (NGRID_PARAM_PARTICLE_RADIUS).
RADIUS = {3: 1.0 / 64.0, 2: 1.0 / 512.0}

# Tiny runs: no warm-up beyond what a check needs, one sample at each end.
TINY = ["--warmup", "0", "--steps", "1", "--tail", "0", "--sample-every", "1", "-q"]


def bench(*args):
    """Runs ngrid-bench; its CSV (stdout) as a list of dict rows."""
    proc = subprocess.run([BENCH, *args], capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        raise AssertionError(f"ngrid-bench {' '.join(args)} exited {proc.returncode}:\n"
                             f"{proc.stderr}")
    return list(csv.DictReader(io.StringIO(proc.stdout)))


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print(f"FAIL: {message}", file=sys.stderr)


def close(a, b, rel=1e-6):
    return abs(a - b) <= rel * max(abs(a), abs(b))


def side(n, dims):
    s = 1
    while s ** dims < n:
        s += 1
    return s


def expected_fill(n, dims):
    """The paper block's bounding box over a [-b, b] box: full layers on every
    axis but the last (the lattice fills x, then y, then z), which holds
    ceil(n / s^(dims-1)) of its s layers."""
    s = side(n, dims)
    layers = math.ceil(n / s ** (dims - 1))
    return 0.5 ** dims * layers / s


def test_scaled_box():
    cases = {3: [1000, 1024, 4096, 32768, 262144], 2: [1000, 65536, 262144]}
    for dims, counts in cases.items():
        rows = bench("sweep", "--dims", str(dims), "--method", "ug", "--counts",
                     ",".join(map(str, counts)), *TINY)
        check(len(rows) == len(counts), f"{dims}D box sweep: {len(rows)} rows")
        for row in rows:
            n = int(row["particles"])
            half = float(row["box_half"])
            want = side(n, dims) * 2 * RADIUS[dims]
            check(row["box"] == "scaled", f"{dims}D {n}: box {row['box']}, not scaled")
            check(close(half, want), f"{dims}D {n}: box_half {half}, want {want}")
            # The lattice's jitter (0.01 R) may widen the bounding box a little.
            fill, want_fill = float(row["scene_fill"]), expected_fill(n, dims)
            check(abs(fill - want_fill) <= 0.002 * want_fill,
                  f"{dims}D {n}: scene_fill {fill}, want {want_fill}")
    # The paper's own geometry: the 32,768 block in [-1, 1]^3, 65,536 in 2D.
    for dims, n in ((3, 32768), (2, 65536)):
        check(close(side(n, dims) * 2 * RADIUS[dims], 1.0), f"{dims}D {n} should give b = 1")
    rows = bench("sweep", "--box", "fixed", "--method", "ug", "--counts", "4096", *TINY)
    check(rows[0]["box"] == "fixed" and float(rows[0]["box_half"]) == 1.0,
          f"fixed box: box {rows[0]['box']}, half {rows[0]['box_half']}")
    check(abs(float(rows[0]["scene_fill"]) - 0.25 ** 3) <= 0.002 * 0.25 ** 3,
          f"fixed box 4096: scene_fill {rows[0]['scene_fill']}, want 1/64")


def check_run_long(row, where):
    """The run-long columns of one long-format row."""
    exact = row["method"] in ("ug", "brute")
    rmin, rmean = float(row["recall_min"]), float(row["recall_mean"])
    check(int(row["format_version"]) == 2, f"{where}: format_version {row['format_version']}")
    check(int(row["samples"]) >= 2, f"{where}: samples {row['samples']}")
    check(0.0 <= rmin <= rmean <= 1.0, f"{where}: recall_min {rmin}, recall_mean {rmean}")
    check(float(row["penetration_max"]) >= 0.0, f"{where}: penetration_max {row['penetration_max']}")
    check(float(row["ms_sample"]) > 0.0, f"{where}: ms_sample {row['ms_sample']}")
    if exact:
        check(rmin == 1.0 and rmean == 1.0 and float(row["contact_recall"]) == 1.0,
              f"{where}: an exact method's recall {rmin} / {rmean} / {row['contact_recall']}")
        for col in ("radius_cells", "radius_chosen", "fallback_steps", "recall_target", "lattice",
                    "window_chosen"):
            check(row[col] == "-", f"{where}: {col} '{row[col]}' without a lattice")
    else:
        check(1 <= int(row["radius_chosen"]) <= 8, f"{where}: radius_chosen {row['radius_chosen']}")
        check(row["lattice"] in ("auto", "cubic", ""), f"{where}: lattice {row['lattice']}")
        check_window(row["window_chosen"], int(row["radius_chosen"]), int(row["dims"]), where)


def check_window(text, largest, dims, where):
    """A window field: XxYxZ, each 0..8, the largest NG_RADIUS, z 0 exactly in 2D."""
    parts = text.split("x")
    check(len(parts) == 3 and all(p.isdigit() for p in parts), f"{where}: window '{text}'")
    radius = [int(p) for p in parts]
    check(max(radius) == largest and (radius[2] == 0) == (dims == 2),
          f"{where}: window {text} against the radius {largest} in {dims}D")


def test_sweep_columns():
    # Samples at 0, 20, 40, 60 (the timed window's end), 80 and 100.
    rows = bench("sweep", "--counts", "1024", "--warmup", "40", "--steps", "20", "--tail", "40",
                 "--sample-every", "20", "-q")
    check(sorted(r["method"] for r in rows) == ["ng", "ug"], "sweep rows: ng and ug")
    for row in rows:
        check_run_long(row, f"sweep {row['method']}")
        check(int(row["samples"]) <= 6, f"sweep {row['method']}: samples {row['samples']} > 6")
        check(row["warmup"] == "40" and row["tail"] == "40" and row["sample_every"] == "20",
              f"sweep {row['method']}: warmup/tail/sample_every as asked")
    # A fixed radius sets the recall target 0: the radius stays as asked.
    rows = bench("sweep", "--counts", "1024", "--method", "ng", "--radius", "3", "--warmup", "20",
                 "--steps", "5", "--tail", "0", "--sample-every", "10", "-q")
    row = rows[0]
    check(row["radius_cells"] == "3" and row["radius_chosen"] == "3",
          f"--radius 3: radius_cells {row['radius_cells']}, radius_chosen {row['radius_chosen']}")
    check(row["recall_target"] in ("0", ""), f"--radius 3: recall_target {row['recall_target']}")


def test_table1_and_pareto():
    rows = bench("sweep", "--table1", "--counts", "1024", "--warmup", "10", "--steps", "3",
                 "--tail", "0", "--sample-every", "5", "-q")
    check([r["radius_cells"] for r in rows][1:] == ["4"],
          f"table1: a row at the library's default and one at r = 4, got "
          f"{[r['radius_cells'] for r in rows]}")
    for row in rows:
        check(0.0 <= float(row["recall_min"]) <= float(row["recall_mean"]) <= 1.0,
              f"table1 {row['radius_cells']}: recall_min/mean")
        check(int(row["samples"]) >= 2, f"table1: samples {row['samples']}")
    rows = bench("pareto", "--particles", "512", "--warmup", "10", "--steps", "3", "--tail", "0",
                 "--sample-every", "5", "-q")
    check(len(rows) == 26, f"pareto: {len(rows)} rows, want 1 + 18 + 1 + 3 x 2")
    for row in rows:
        check_run_long(row, f"pareto {row['method']} r={row['radius_cells']} {row['sort']}")
    fixed = rows[1:19]
    check(all(r["recall_target"] in ("0", "") for r in fixed), "pareto: fixed rows at target 0")
    check(rows[0]["method"] == "ug", "pareto: the exact reference row first")
    # The other integrators beside euler (the default): the library's setting and the exact one.
    others = [(r["integrator"], r["method"]) for r in rows[20:]]
    want = [(i, m) for i in ("symplectic", "verlet", "position") for m in ("ng", "ug")]
    check(others == want, f"pareto: integrator rows {others}, want {want}")


def test_track():
    rows = bench("track", "--particles", "1024", "--steps", "60", "--sample-every", "20", "-q")
    for method in ("ng", "ug"):
        steps = [int(r["step"]) for r in rows if r["method"] == method]
        check(steps == [0, 20, 40, 60], f"track {method}: steps {steps}")
    for row in rows:
        where = f"track {row['method']} step {row['step']}"
        check(row["box"] == "scaled", f"{where}: box {row['box']}")
        check(row["recall"] == "" or 0.0 <= float(row["recall"]) <= 1.0, f"{where}: recall")
        check(float(row["kinetic_energy"]) >= 0.0, f"{where}: kinetic_energy")
        check((row["ms_step"] == "") == (row["step"] == "0"), f"{where}: ms_step '{row['ms_step']}'")
        if row["method"] == "ug":
            check(row["recall"] in ("", "1"), f"{where}: the exact method's recall {row['recall']}")
            check(row["radius"] == "-", f"{where}: radius '{row['radius']}' without a lattice")
            check(row["window"] == "-", f"{where}: window '{row['window']}' without a lattice")
        else:
            check_window(row["window"], int(row["radius"]), int(row["dims"]), where)


def test_sampling_untimed():
    """A sample after every timed step. Were it inside the timed window,
    every step's time would include one sample (an exact search: several
    times a step of the neighborhood grid at r = 1), so the median would be
    at least ms_sample; untimed, it stays near the rarely sampled run's.
    Timings on a shared machine are noisy: the claim must hold in one of
    three tries (sampling that is timed fails all three)."""
    args = ["sweep", "--counts", "2048", "--method", "ng", "--radius", "1", "--warmup", "0",
            "--steps", "40", "--tail", "0", "-q"]
    seen = []
    for _ in range(3):
        every = bench(*args, "--sample-every", "1")[0]
        rare = bench(*args, "--sample-every", "1000000")[0]
        ms_every, ms_rare = float(every["ms_step_median"]), float(rare["ms_step_median"])
        ms_sample = float(every["ms_sample"])
        seen.append((ms_every, ms_rare, ms_sample))
        check(int(every["samples"]) >= 40 and int(rare["samples"]) == 2,
              f"sampling: samples {every['samples']} and {rare['samples']}")
        if ms_every < ms_rare + 0.5 * ms_sample:
            return
    check(False, f"sampling looks timed: (median every step, median rare, ms_sample) = {seen}")


def main():
    global BENCH
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    BENCH = sys.argv[1]
    for test in (test_scaled_box, test_sweep_columns, test_table1_and_pareto, test_track,
                 test_sampling_untimed):
        try:
            test()
        except AssertionError as e:
            FAILURES.append(f"{test.__name__}: {e}")
            print(f"FAIL: {test.__name__}: {e}", file=sys.stderr)
        print(f"{test.__name__}: done", file=sys.stderr)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed", file=sys.stderr)
        return 1
    print("all checks passed", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
