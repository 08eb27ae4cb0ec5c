#!/usr/bin/env python3
"""Plots ngrid-bench results as PNG (matplotlib).

    tools/plot_sweep.py SWEEP.csv [--out SWEEP.png]
                        [--pareto PARETO.csv --pareto-out PARETO.png]
                        [--paper data/paper_table1.csv | --no-paper]

SWEEP.csv is `ngrid-bench sweep` output, in long form or in the --table1
wide form. It is drawn as the paper's Figure 4: milliseconds per step against
the particle count, both axes in log2 scale, one line per method (and per
radius, sort, dims and scene when the file holds several), with the paper's
own Table 1 overlaid (measured on a GTX 480, its times include rendering a
frame, so they are an anchor, not a like-for-like comparison).

PARETO.csv is `ngrid-bench pareto` output: milliseconds per step against
contact recall, one marker per configuration (colour = radius, shape = sort
schedule), the exact uniform grid as the reference star.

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
    keys = ["method", "radius_cells", "sort", "passes", "dims", "scene", "integrator"]
    varying = {k for k in keys if len({r.get(k) for r in rows}) > 1}
    for r in rows:
        ms = number(r["ms_step_median"])
        if ms is None:
            continue
        parts = [METHOD_NAMES.get(r["method"], r["method"])]
        if r["method"] == "ng":
            sort = r["sort"] if r["passes"] in ("-", "") else f"{r['sort']}/{r['passes']}"
            parts.append(f"r={r['radius_cells']} {sort}")
        for k in ("dims", "scene", "integrator"):
            if k in varying:
                parts.append(f"{r[k]}D" if k == "dims" else r[k])
        series.setdefault(", ".join(parts), []).append((int(r["particles"]), ms))
    first = rows[0]
    title = f"{first.get('scene', '?')} scene, {first.get('dims', '?')}D"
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


def plot_pareto(path, out):
    plt = import_pyplot()
    rows = read_rows(path)
    if "contact_recall" not in rows[0] or "ms_step_median" not in rows[0]:
        fail(f"{path}: not a pareto CSV (needs contact_recall and ms_step_median)")
    fig, ax = plt.subplots(figsize=(8, 5.2))
    cmap = plt.get_cmap("viridis")
    radii = sorted({int(r["radius_cells"]) for r in rows if r["radius_cells"] not in ("-", "")})
    seen = set()
    for r in rows:
        ms, recall = number(r["ms_step_median"]), number(r["contact_recall"])
        if ms is None or recall is None:
            continue
        if r["method"] != "ng":
            ax.scatter([recall], [ms], marker="*", s=220, color="crimson", zorder=3,
                       label=f"{METHOD_NAMES.get(r['method'], r['method'])} (exact reference)")
            continue
        radius = int(r["radius_cells"])
        key = (r["sort"], r["passes"])
        seen.add(key)
        colour = cmap(radii.index(radius) / max(1, len(radii) - 1))
        ax.scatter([recall], [ms], marker=SORT_MARKERS.get(key, "D"), s=60, color=colour,
                   edgecolors="black", linewidths=0.5, zorder=2)
        ax.annotate(f"r={radius}", (recall, ms), textcoords="offset points", xytext=(5, 3),
                    fontsize=7)
    # Legend entries for the shapes in grey; the colours are the radius.
    from matplotlib.lines import Line2D

    for key in sorted(seen):
        sort_label = "full sort" if key[0] == "full" else f"incremental, {key[1]} pass"
        ax.add_line(Line2D([], [], linestyle="none", marker=SORT_MARKERS.get(key, "D"),
                           markersize=8, color="0.6", markeredgecolor="black", label=sort_label))
    if radii:
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(min(radii), max(radii)))
        bar = fig.colorbar(sm, ax=ax, ticks=radii, pad=0.02)
        bar.set_label("neighborhood-grid radius r")
    ax.set_yscale("log", base=2)
    ax.set_xlabel("contact recall (found / exact contacts)")
    ax.set_ylabel("milliseconds per step (log2 scale)")
    ax.grid(True, alpha=0.3)
    first = rows[0]
    device = device_of(rows)
    ax.set_title(f"ngrid pareto: {first.get('scene', '?')} scene, {first.get('dims', '?')}D, "
                 f"{first.get('particles', '?')} particles"
                 + (f"\n{device}" if device else ""), fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"plot_sweep.py: wrote {out}", file=sys.stderr)


def main(argv):
    parser = argparse.ArgumentParser(
        description="Draw ngrid-bench sweep (Figure 4 style) and pareto CSVs as PNG.")
    parser.add_argument("csv", help="ngrid-bench sweep CSV (long form or --table1)")
    parser.add_argument("--out", help="PNG to write (default: the CSV's name with .png)")
    parser.add_argument("--pareto", help="ngrid-bench pareto CSV to draw as well")
    parser.add_argument("--pareto-out", help="its PNG (default: the pareto CSV's name with .png)")
    parser.add_argument("--paper", default=DEFAULT_PAPER,
                        help="the paper's Table 1 CSV to overlay (default data/paper_table1.csv)")
    parser.add_argument("--no-paper", action="store_true", help="do not overlay the paper")
    args = parser.parse_args(argv)
    paper = None if args.no_paper else args.paper
    if paper and not os.path.exists(paper):
        fail(f"no paper table at {paper} (use --paper PATH or --no-paper)")
    plot_sweep(args.csv, args.out or os.path.splitext(args.csv)[0] + ".png", paper)
    if args.pareto:
        plot_pareto(args.pareto, args.pareto_out or os.path.splitext(args.pareto)[0] + ".png")
    elif args.pareto_out:
        fail("--pareto-out needs --pareto CSV")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
