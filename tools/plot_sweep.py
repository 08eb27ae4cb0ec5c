#!/usr/bin/env python3
"""Plots ngrid-bench results as PNG (matplotlib).

    tools/plot_sweep.py [SWEEP.csv] [--out SWEEP.png]
                        [--pareto PARETO.csv --pareto-out PARETO.png]
                        [--track TRACK.csv --track-out TRACK.png]
                        [--paper data/paper_table1.csv | --no-paper]
    tools/plot_sweep.py --frontier PARETO.csv   # track arguments of the frontier

SWEEP.csv is `ngrid-bench sweep` output, in long form or in the --table1
wide form. It is drawn as the paper's Figure 4: milliseconds per step against
the particle count, both axes in log2 scale, one line per method (and per
radius, sort, dims and scene when the file holds several), with the paper's
own Table 1 overlaid (measured on a GTX 480, its times include rendering a
frame, so they are an anchor, not a like-for-like comparison).

PARETO.csv is `ngrid-bench pareto` output: milliseconds per step (the timed
window) against the minimum contact recall over the run (recall_min; the
recall at the end of the timed steps for a format 1 CSV), one labelled marker
per configuration (colour = fixed radius, shape = sort schedule), the
library's default (adaptive radius) as a plus, the exact methods as stars,
and the frontier (the cheapest configuration at each recall) as a dashed
step line. With --track, a second panel draws recall against step for the
frontier's configurations.

TRACK.csv is `ngrid-bench track` output (rows from several runs may be
concatenated under one header): recall and max penetration against step,
one line per configuration. --frontier prints the `ngrid-bench track`
arguments that run each frontier configuration, for a script to collect.

A tool, not a test dependency: it needs matplotlib (pip install matplotlib).
"""

import argparse
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_PAPER = os.path.join(HERE, os.pardir, "data", "paper_table1.csv")

METHOD_NAMES = {"ng": "neighborhood grid", "ug": "uniform grid", "brute": "brute force"}
SORT_MARKERS = {("full", "-"): "o", ("incremental", "1"): "s", ("incremental", "2"): "^"}


def fail(message):
    print(f"plot_sweep.py: {message}", file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if not rows:
        fail(f"{path} has no rows")
    return rows


def number(text):
    """A CSV field as a float; None when empty or not a number."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def import_pyplot():
    try:
        import matplotlib
    except ImportError:
        fail("needs matplotlib: pip install matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def log2_axes(ax, counts):
    ax.set_xscale("log", base=2)
    ax.set_yscale("log", base=2)
    ax.set_xticks(counts)
    ax.set_xticklabels([f"{c:,}" if c < 1000 else f"{c // 1024}K" for c in counts])
    ax.grid(True, which="major", alpha=0.3)


def sweep_series(rows):
    """{label: [(particles, ms)]} from long-form or --table1 rows, and a title part."""
    series = {}
    if "uniform_grid_ms" in rows[0]:
        for r in rows:
            n = int(r["particles"])
            for key, method in (("uniform_grid_ms", "ug"), ("neighborhood_grid_ms", "ng")):
                ms = number(r.get(key))
                if ms is not None:
                    series.setdefault(METHOD_NAMES[method], []).append((n, ms))
        return series, "Table 1 form"
    if "ms_step_median" not in rows[0]:
        fail("not a sweep CSV: no ms_step_median or uniform_grid_ms column")
    # One line per configuration; the label names only what varies.
    keys = ["method", "radius_cells", "sort", "passes", "dims", "scene", "integrator", "box"]
    varying = {k for k in keys if len({r.get(k) for r in rows}) > 1}
    for r in rows:
        ms = number(r["ms_step_median"])
        if ms is None:
            continue
        parts = [METHOD_NAMES.get(r["method"], r["method"])]
        if r["method"] == "ng":
            sort = r["sort"] if r["passes"] in ("-", "") else f"{r['sort']}/{r['passes']}"
            if adaptive(r):
                parts.append(f"recall target {number(r['recall_target']):g}, {sort}")
            else:
                parts.append(f"r={r['radius_cells']} {sort}")
        for k in ("dims", "scene", "integrator", "box"):
            if k in varying:
                parts.append(f"{r[k]}D" if k == "dims" else r[k])
        series.setdefault(", ".join(parts), []).append((int(r["particles"]), ms))
    first = rows[0]
    title = f"{first.get('scene', '?')} scene, {first.get('dims', '?')}D"
    if first.get("box") and "box" not in varying:
        title += f", {first['box']} box"
    if "dims" in varying or "scene" in varying:
        title = "several scenes"
    return series, title


def device_of(rows):
    return rows[0].get("device", "") if rows else ""


def plot_sweep(path, out, paper_path):
    plt = import_pyplot()
    rows = read_rows(path)
    series, what = sweep_series(rows)
    if not series:
        fail(f"{path}: no timed rows to draw")
    fig, ax = plt.subplots(figsize=(8, 5.2))
    counts = set()
    for label, points in sorted(series.items()):
        points.sort()
        xs, ys = zip(*points)
        counts.update(xs)
        marker = "s" if label.startswith("uniform") else "o"
        ax.plot(xs, ys, marker=marker, linewidth=2, label=f"{label} (this run)")
    if paper_path:
        paper = read_rows(paper_path)
        for key, name, marker in (
            ("uniform_grid_ms", "spatial hash", "s"),
            ("neighborhood_grid_ms", "neighborhood grid", "o"),
        ):
            pts = [(int(r["particles"]), number(r[key])) for r in paper if number(r[key])]
            if pts:
                xs, ys = zip(*sorted(pts))
                counts.update(xs)
                ax.plot(xs, ys, marker=marker, linestyle="--", color="0.45" if marker == "s"
                        else "0.7", markerfacecolor="none",
                        label=f"paper Table 1: {name} (GTX 480, incl. rendering)")
    log2_axes(ax, sorted(counts))
    ax.set_xlabel("particles (log2 scale)")
    ax.set_ylabel("milliseconds per step (log2 scale)")
    device = device_of(rows)
    ax.set_title(f"ngrid sweep: {what}" + (f"\n{device}" if device else ""), fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"plot_sweep.py: wrote {out}", file=sys.stderr)


def is_exact(row):
    return row["method"] in ("ug", "brute")


def adaptive(row):
    """True for a neighborhood-grid row at a recall target (the library's
    default setting): its radius is the library's choice, not fixed."""
    target = number(row.get("recall_target"))
    return row["method"] == "ng" and target is not None and target > 0


def config_key(row):
    """What identifies a configuration across pareto and track CSVs."""
    if row["method"] != "ng":
        return (row["method"],)
    if adaptive(row):
        return ("ng", "target", row.get("recall_target"), row["sort"], row["passes"])
    return ("ng", row["radius_cells"], row["sort"], row["passes"])


def config_label(row):
    if row["method"] != "ng":
        return f"{METHOD_NAMES.get(row['method'], row['method'])} (exact)"
    sort = row["sort"] if row["passes"] in ("-", "") else f"{row['sort']}/{row['passes']}"
    if adaptive(row):
        chosen = row.get("radius_chosen", "")
        end = f", r={chosen} at the end" if chosen not in ("", "-", None) else ""
        return f"library default (target {number(row['recall_target']):g}{end})"
    return f"r={row['radius_cells']} {sort}"


def track_args(row):
    """ngrid-bench track arguments that run a pareto row's configuration."""
    if row["method"] != "ng":
        return f"--method {row['method']}"
    if adaptive(row):
        return f"--method ng --recall-target {row['recall_target']}"
    args = f"--method ng --radius {row['radius_cells']} --sort {row['sort']}"
    if row["passes"] not in ("-", ""):
        args += f" --passes {row['passes']}"
    return args


def recall_column(rows):
    """The run-long recall_min where the CSV has it (format 2), else the
    recall at the end of the timed steps."""
    return "recall_min" if "recall_min" in rows[0] else "contact_recall"


def frontier(rows, recall_key):
    """The rows no other row beats on both time and recall: ascending time,
    each with a higher recall than every faster one."""
    points = [r for r in rows
              if number(r["ms_step_median"]) is not None and number(r[recall_key]) is not None]
    points.sort(key=lambda r: (number(r["ms_step_median"]), -number(r[recall_key])))
    best, out = -1.0, []
    for r in points:
        if number(r[recall_key]) > best:
            best = number(r[recall_key])
            out.append(r)
    return out


def draw_pareto(ax, plt, rows, recall_key):
    cmap = plt.get_cmap("viridis")
    radii = sorted({int(r["radius_cells"]) for r in rows
                    if r["method"] == "ng" and not adaptive(r) and r["radius_cells"] not in ("-", "")})
    seen = set()
    for r in rows:
        ms, recall = number(r["ms_step_median"]), number(r[recall_key])
        if ms is None or recall is None:
            continue
        label = config_label(r)
        if is_exact(r):
            ax.scatter([recall], [ms], marker="*", s=260, color="crimson", zorder=3,
                       edgecolors="black", linewidths=0.5, label=label)
        elif adaptive(r):
            ax.scatter([recall], [ms], marker="P", s=140, color="darkorange", zorder=3,
                       edgecolors="black", linewidths=0.5, label=label)
        else:
            key = (r["sort"], r["passes"])
            seen.add(key)
            colour = cmap(radii.index(int(r["radius_cells"])) / max(1, len(radii) - 1))
            ax.scatter([recall], [ms], marker=SORT_MARKERS.get(key, "D"), s=60, color=colour,
                       edgecolors="black", linewidths=0.5, zorder=2)
        ax.annotate(label if not is_exact(r) and not adaptive(r) else label.split(" (")[0],
                    (recall, ms), textcoords="offset points", xytext=(5, 3), fontsize=6.5)
    edge = frontier(rows, recall_key)
    if len(edge) > 1:
        xs = [number(r[recall_key]) for r in edge]
        ys = [number(r["ms_step_median"]) for r in edge]
        ax.step(xs, ys, where="pre", linestyle="--", color="0.35", linewidth=1, zorder=1,
                label="frontier (cheapest at each recall)")
    from matplotlib.lines import Line2D

    for key in sorted(seen):
        sort_label = "full sort" if key[0] == "full" else f"incremental, {key[1]} pass"
        ax.add_line(Line2D([], [], linestyle="none", marker=SORT_MARKERS.get(key, "D"),
                           markersize=8, color="0.6", markeredgecolor="black",
                           label=f"fixed r, {sort_label}"))
    if radii:
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(min(radii), max(radii)))
        bar = plt.colorbar(sm, ax=ax, ticks=radii, pad=0.02)
        bar.set_label("fixed neighborhood-grid radius r")
    ax.set_yscale("log", base=2)
    what = ("minimum contact recall over the run (found / exact, sampled)"
            if recall_key == "recall_min" else "contact recall at the end of the timed steps")
    ax.set_xlabel(what)
    ax.set_ylabel("milliseconds per step, timed window (log2 scale)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")


def draw_track_recall(ax, rows, keys=None):
    """Recall against step, one line per configuration in the track CSV (only
    those in keys, when given)."""
    drawn = 0
    for key, label, points in track_series(rows, "recall"):
        if keys is not None and key not in keys:
            continue
        xs, ys = zip(*points)
        ax.plot(xs, ys, marker=".", linewidth=1.5, label=label)
        drawn += 1
    ax.set_xlabel("step")
    ax.set_ylabel("contact recall (found / exact)")
    ax.grid(True, alpha=0.3)
    if drawn:
        ax.legend(fontsize=7, loc="lower left")
    return drawn


def run_title(rows, what):
    first = rows[0]
    device = device_of(rows)
    box = f", {first['box']} box" if first.get("box") else ""
    return (f"ngrid {what}: {first.get('scene', '?')} scene, {first.get('dims', '?')}D, "
            f"{first.get('particles', '?')} particles{box}" + (f"\n{device}" if device else ""))


def plot_pareto(path, out, track_path=None):
    plt = import_pyplot()
    rows = read_rows(path)
    if "ms_step_median" not in rows[0] or "contact_recall" not in rows[0]:
        fail(f"{path}: not a pareto CSV (needs contact_recall and ms_step_median)")
    recall_key = recall_column(rows)
    track = read_rows(track_path) if track_path else None
    panels = 2 if track else 1
    fig, axes = plt.subplots(1, panels, figsize=(8 * panels, 5.6), squeeze=False)
    draw_pareto(axes[0][0], plt, rows, recall_key)
    axes[0][0].set_title(run_title(rows, "pareto"), fontsize=9)
    if track:
        keys = {config_key(r) for r in frontier(rows, recall_key)}
        ax = axes[0][1]
        if not draw_track_recall(ax, track, keys):
            draw_track_recall(ax, track)  # the track ran other configurations: draw them all
        ax.set_title("recall against step, the frontier's configurations (track)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"plot_sweep.py: wrote {out}", file=sys.stderr)


def track_series(rows, column):
    """[(key, label, [(step, value)])] per configuration of a track CSV."""
    if "step" not in rows[0] or column not in rows[0]:
        fail(f"not a track CSV: no step or {column} column")
    series = {}
    for r in rows:
        v = number(r[column])
        if v is None:
            continue
        key = config_key(r)
        series.setdefault(key, (config_label(r), []))[1].append((int(r["step"]), v))
    return [(k, label, sorted(points)) for k, (label, points) in series.items()]


def plot_track(path, out):
    plt = import_pyplot()
    rows = read_rows(path)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7.5), sharex=True)
    draw_track_recall(top, rows)
    top.set_xlabel("")
    for _, label, points in track_series(rows, "penetration"):
        xs, ys = zip(*points)
        bottom.plot(xs, ys, marker=".", linewidth=1.5, label=label)
    bottom.axhline(2.0, color="crimson", linestyle=":", linewidth=1,
                   label="2 R: two particles at one place")
    bottom.set_xlabel("step")
    bottom.set_ylabel("max penetration (particle radii R)")
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize=7, loc="upper right")
    top.set_title(run_title(rows, "track"), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"plot_sweep.py: wrote {out}", file=sys.stderr)


def main(argv):
    parser = argparse.ArgumentParser(
        description="Draw ngrid-bench sweep (Figure 4 style), pareto and track CSVs as PNG.")
    parser.add_argument("csv", nargs="?", help="ngrid-bench sweep CSV (long form or --table1)")
    parser.add_argument("--out", help="PNG to write (default: the CSV's name with .png)")
    parser.add_argument("--pareto", help="ngrid-bench pareto CSV to draw as well")
    parser.add_argument("--pareto-out", help="its PNG (default: the pareto CSV's name with .png)")
    parser.add_argument("--track", help="ngrid-bench track CSV: drawn on its own (recall and "
                        "penetration against step) and, with --pareto, as the pareto figure's "
                        "second panel (the frontier's configurations)")
    parser.add_argument("--track-out", help="its PNG (default: the track CSV's name with .png)")
    parser.add_argument("--frontier", metavar="PARETO_CSV",
                        help="print the ngrid-bench track arguments of each configuration on "
                        "the pareto frontier (by recall_min), one line each, and exit")
    parser.add_argument("--paper", default=DEFAULT_PAPER,
                        help="the paper's Table 1 CSV to overlay (default data/paper_table1.csv)")
    parser.add_argument("--no-paper", action="store_true", help="do not overlay the paper")
    args = parser.parse_args(argv)
    if args.frontier:
        rows = read_rows(args.frontier)
        for r in frontier(rows, recall_column(rows)):
            print(track_args(r))
        return 0
    if not (args.csv or args.pareto or args.track):
        fail("nothing to draw: give a sweep CSV, --pareto or --track")
    if args.csv:
        paper = None if args.no_paper else args.paper
        if paper and not os.path.exists(paper):
            fail(f"no paper table at {paper} (use --paper PATH or --no-paper)")
        plot_sweep(args.csv, args.out or os.path.splitext(args.csv)[0] + ".png", paper)
    if args.pareto:
        plot_pareto(args.pareto, args.pareto_out or os.path.splitext(args.pareto)[0] + ".png",
                    args.track)
    elif args.pareto_out:
        fail("--pareto-out needs --pareto CSV")
    if args.track:
        plot_track(args.track, args.track_out or os.path.splitext(args.track)[0] + ".png")
    elif args.track_out:
        fail("--track-out needs --track CSV")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
