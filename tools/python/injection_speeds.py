#!/usr/bin/env python3
"""The start of ngrid-bench stress's injection row (the random scene in the bench's scaled box,
even ids toward their nearest wall, odd ids toward the centre at 5 x 2R/dt) on POSITION and the
uniform grid, 4,096 particles: at sampled steps the max penetration (R) and the fastest,
99th-percentile and mean speed (R per step), which set how many substeps a step runs.

    PYTHONPATH=tools/python python3 tools/python/injection_speeds.py [dims] [steps] [max_substeps]
"""
import sys

import numpy as np

import ngrid

PARTICLES = 4096
SAMPLED = (1, 2, 3, 5, 10, 20, 30, 50, 100, 150, 200, 300, 500, 1000)


def injection_velocities(pos, half, speed):
    """Even ids toward their nearest wall, odd ids toward the centre (bench_stress_run.c)."""
    vel = np.zeros_like(pos)
    for i, p in enumerate(pos):
        if i % 2 == 0:
            gap, axis, sign = min([(p[a] + half, a, -1.0) for a in range(len(p))] +
                                  [(half - p[a], a, 1.0) for a in range(len(p))])
            vel[i, axis] = sign * speed
        else:
            length = np.linalg.norm(p)
            vel[i] = speed * -p / length if length > 0 else 0.0
    return vel


def main(args):
    dims = int(args[0]) if args else 3
    steps = int(args[1]) if len(args) > 1 else 20
    with ngrid.Context() as ctx, ctx.simulation(PARTICLES, dims) as sim:
        sim.set("INTEGRATOR", "POSITION")
        sim.set("METHOD", "UNIFORM_GRID")
        if len(args) > 2:
            sim.set("MAX_SUBSTEPS", int(args[2]))
        radius, dt = sim.get("PARTICLE_RADIUS"), sim.get("TIME_STEP")
        side = 1
        while side ** dims < PARTICLES:
            side += 1
        half = side * 2 * radius
        sim.set("BOX_MIN", -half)
        sim.set("BOX_MAX", half)
        for name in ("COLLIDER_X", "COLLIDER_Y", "COLLIDER_Z", "COLLIDER_RADIUS"):
            sim.set(name, half * sim.get(name))
        sim.load_scene("RANDOM", seed=1)
        pos, _ = sim.read_state()
        print(f"start: max penetration {sim.measure('MAX_PENETRATION'):.3f} R")
        sim.write_state(pos, injection_velocities(np.asarray(pos), half,
                                                  5 * 2 * radius / dt).astype(np.float32))
        print("step,penetration,fastest,p99,mean", flush=True)
        for step in range(1, steps + 1):
            sim.step(1)
            if step in SAMPLED or step == steps:
                _, vel = sim.read_state()
                speed = np.linalg.norm(np.asarray(vel), axis=1) * dt / radius
                print(f"{step},{sim.measure('MAX_PENETRATION'):.3f},{speed.max():.2f},"
                      f"{np.percentile(speed, 99):.2f},{speed.mean():.3f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
