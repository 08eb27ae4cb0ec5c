#!/usr/bin/env python3
"""NGRID_INTEGRATOR_POSITION on the 2D paper pile, by solver iterations: the largest
penetration (R, sampled every 10 steps) and the total energy's highest rise over its start
(in % of |E_0|), and the kinetic energy at the end; 4,096 particles, the uniform grid, the
bench's scaled box ([-0.25, 0.25]: the paper block's side times 2R) and the sample's damping
and shear in physical units, as `ngrid-bench stress` runs it, but for the collider: it stays
at its default, outside that box (the bench's scaled one only grazes the wall).

    PYTHONPATH=tools/python python3 tools/python/position_pile_2d.py [steps] [iterations ...]
"""
import sys

import ngrid


def run(iterations, steps):
    """(penetration max, energy rise %, kinetic energy at the end) of one run."""
    with ngrid.Context() as ctx, ctx.simulation(4096, 2) as sim:
        sim.set("METHOD", "UNIFORM_GRID")
        sim.set("INTEGRATOR", "POSITION")
        sim.set("DAMPING", 0.02 / 0.5)
        sim.set("SHEAR", 0.1 / 0.5)
        sim.set("SOLVER_ITERATIONS", iterations)
        sim.set("BOX_MIN", -0.25)
        sim.set("BOX_MAX", 0.25)
        sim.load_scene("PAPER", seed=1)
        e0 = sim.measure("TOTAL_ENERGY")
        penetration, energy = 0.0, e0
        for _ in range(0, steps, 10):
            sim.step(10)
            penetration = max(penetration, sim.measure("MAX_PENETRATION"))
            energy = max(energy, sim.measure("TOTAL_ENERGY"))
        return penetration, 100.0 * (energy - e0) / abs(e0), sim.measure("KINETIC_ENERGY")


def main(args):
    steps = int(args[0]) if args else 1200
    print("iterations,steps,penetration_max,energy_rise_percent,kinetic_energy_end", flush=True)
    for iterations in [int(a) for a in args[1:]] or [16, 48]:
        pen, rise, kinetic = run(iterations, steps)
        print(f"{iterations},{steps},{pen:.4f},{rise:.1f},{kinetic:.3g}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
