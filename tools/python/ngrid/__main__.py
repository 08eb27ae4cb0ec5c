"""``python -m ngrid``: checks an install in one line.

Lists the OpenCL devices, then runs a short timed demo (the PAPER scene on
the default device) and prints its ms per step, the exact contact recall,
the library's own running estimate, the window radius the recall target
chose and how many steps ran the exact uniform grid instead. Exit status 0 on success, 1 when there
is no device or a call fails.

    python -m ngrid [--device SPEC] [--particles N] [--steps S] [--dims 2|3] [--list]
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import List, Optional

from . import Context, NgridError, __version__, devices, library_path, version_string


def _demo(args: argparse.Namespace) -> None:
    with Context(args.device) as ctx, ctx.simulation(args.particles, args.dims) as sim:
        print("demo on %s: PAPER scene, %d particles, %dD, %d steps"
              % (ctx.device_name, args.particles, args.dims, args.steps))
        sim.load_scene("PAPER", seed=1)
        sim.step(1)  # the first step builds the kernels: keep it out of the timing
        sim.finish()
        start = time.perf_counter()
        sim.step(args.steps)
        sim.finish()
        ms = (time.perf_counter() - start) * 1e3 / max(args.steps, 1)
        recall = sim.measure("CONTACT_RECALL")
        estimate = sim.measure("RECALL_ESTIMATE")
        fallback = sim.measure("FALLBACK_STEPS")
        print("  %.3f ms/step, contact recall %.4f (exact), estimate %.4f, window radius %d, "
              "%d of %d steps on the exact uniform grid"
              % (ms, recall, estimate, sim.ng_radius, fallback, args.steps + 1))


def main(argv: Optional[List[str]] = None) -> int:
    """The command line; returns the exit status."""
    parser = argparse.ArgumentParser(prog="python -m ngrid", description=__doc__.split("\n")[0])
    parser.add_argument("--device", default=None,
                        help="index or part of a device name (default: NGRID_DEVICE, else the "
                             "first GPU, else the first device)")
    parser.add_argument("--particles", type=int, default=16384)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--dims", type=int, choices=(2, 3), default=3)
    parser.add_argument("--list", action="store_true", help="list the devices only")
    args = parser.parse_args(argv)
    try:
        print("ngrid %s (libngrid %s, %s)" % (__version__, version_string(), library_path()))
        found = devices()
        print("devices: %d" % len(found))
        for device in found:
            print("  %d: %s" % (device.index, device))
        if not found:
            print("python -m ngrid: no OpenCL device; install a driver, e.g. "
                  "sudo apt-get install pocl-opencl-icd", file=sys.stderr)
            return 1
        if not args.list:
            _demo(args)
    except (NgridError, OSError, ValueError) as err:
        print("python -m ngrid: %s" % err, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
