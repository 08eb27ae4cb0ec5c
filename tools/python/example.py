#!/usr/bin/env python3
"""Runs the paper scene from Python and reports speed and contact recall.

    python3 tools/python/example.py [--particles N] [--steps S] [--device SPEC]
                                    [--dims 2|3] [--png FILE]

Loads NGRID_SCENE_PAPER, steps it, prints the wall-clock ms per step, the
device ms per step of the last step (ngrid_sim_phase_ms) and the contact
recall of the neighborhood grid against an exact search
(ngrid_sim_measure(NGRID_METRIC_CONTACT_RECALL)), and writes a PNG scatter of
the final state when matplotlib can be imported. The library is found as
the package finds it (NGRID_LIBRARY, inside an installed package, or the build tree).
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import ngrid  # noqa: E402


def write_png(path, pos, dims, box, title):
    """A scatter of the positions (x, y; coloured by z in 3D). False when
    matplotlib is not importable."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, ax = plt.subplots(figsize=(6, 6), dpi=100)
    if dims == 3:
        ax.scatter(pos[:, 0], pos[:, 1], s=2, c=pos[:, 2], cmap="viridis", linewidths=0)
    else:
        ax.scatter(pos[:, 0], pos[:, 1], s=2, c="tab:blue", linewidths=0)
    ax.set_xlim(*box)
    ax.set_ylim(*box)
    ax.set_aspect("equal")
    ax.set_title(title)
    fig.savefig(path)
    plt.close(fig)
    return True


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--particles", type=int, default=16384)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--dims", type=int, choices=(2, 3), default=3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--device", default=None, help="index or part of a device name")
    parser.add_argument("--png", default="ngrid_example.png", help="scatter plot to write")
    args = parser.parse_args(argv)

    try:
        with ngrid.Context(args.device) as ctx, ctx.simulation(args.particles, args.dims) as sim:
            print("ngrid %s on %s" % (ngrid.version_string(), ctx.device_name))
            sim.load_scene("PAPER", seed=args.seed)
            sim.step(1)  # the first step may build kernels: keep it out of the timing
            sim.finish()
            start = time.perf_counter()
            sim.step(args.steps)
            sim.finish()
            wall_ms = (time.perf_counter() - start) * 1e3 / max(args.steps, 1)
            device_ms = sim.phase_ms("TOTAL")
            recall = sim.measure("CONTACT_RECALL")
            pos, _ = sim.read_state(velocities=False)
            contacts = int(sim.read_contact_counts().sum()) // 2
            box = (sim.box_min, sim.box_max)
    except ngrid.NgridError as err:
        print("example: %s" % err, file=sys.stderr)
        return 1

    print("%d particles, %dD, %d steps" % (args.particles, args.dims, args.steps))
    print("%.3f ms/step (wall clock), %.3f ms device time in the last step" % (wall_ms, device_ms))
    print("contact recall %.6f (%d contact pairs found in the last step)" % (recall, contacts))
    title = "paper scene, %d particles, %d steps" % (args.particles, args.steps + 1)
    if write_png(args.png, pos, args.dims, box, title):
        print("wrote %s" % args.png)
    else:
        print("matplotlib is not installed: no PNG written (pip install matplotlib)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
