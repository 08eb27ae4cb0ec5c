#!/usr/bin/env python3
"""The 2D default paper scene's pile on the exact uniform grid, every other parameter at its
2D default (EULER, R = 1/512, the [-1, 1] box): the largest penetration (R, sampled every
200 steps) and the step it came at, the penetration and kinetic energy at the end, per
particle count, at a given gravity (default: the 2D default's).

    PYTHONPATH=tools/python python3 tools/python/resting_pile_2d.py [steps] [gravity_y] [n ...]
"""
import sys

import ngrid

SAMPLE_EVERY = 200


def run(n, steps, gravity_y):
    """(peak penetration, its step, penetration at the end, kinetic energy at the end)."""
    with ngrid.Context() as ctx, ctx.simulation(n, 2) as sim:
        sim.set("METHOD", "UNIFORM_GRID")
        if gravity_y is not None:
            sim.set("GRAVITY_Y", gravity_y)
        sim.load_scene("PAPER", seed=1)
        peak, peak_step, penetration = 0.0, 0, 0.0
        for step in range(SAMPLE_EVERY, steps + 1, SAMPLE_EVERY):
            sim.step(SAMPLE_EVERY)
            penetration = sim.measure("MAX_PENETRATION")
            if penetration > peak:
                peak, peak_step = penetration, step
        return peak, peak_step, penetration, sim.measure("KINETIC_ENERGY")


def main(args):
    steps = int(args[0]) if args else 8000
    gravity_y = float(args[1]) if len(args) > 1 else None
    counts = [int(a) for a in args[2:]] or [1024, 4096, 16384, 65536, 262144]
    print("particles,steps,gravity_y,penetration_peak,peak_step,penetration_end,kinetic_end",
          flush=True)
    for n in counts:
        peak, peak_step, end, kinetic = run(n, steps, gravity_y)
        g = "default" if gravity_y is None else f"{gravity_y:g}"
        print(f"{n},{steps},{g},{peak:.4f},{peak_step},{end:.4f},{kinetic:.3g}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
