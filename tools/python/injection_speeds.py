#!/usr/bin/env python3
"""The start of ngrid-bench stress's injection row (the random scene in the bench's scaled box,
even ids toward their nearest wall, odd ids toward the centre at 5 x 2R/dt) on POSITION and the
uniform grid, 4,096 particles: at sampled steps (every one of the first 50, then some) the max
penetration (R), the fastest, 99th-percentile and mean speed (R per step), which set how many
substeps a step runs, and the fastest particle's y velocity (up, against gravity); at the end
the largest penetration sampled.

    PYTHONPATH=tools/python python3 tools/python/injection_speeds.py [dims] [steps] [max_substeps]
        [seed]
"""
import sys

import numpy as np

import ngrid

PARTICLES = 4096
SAMPLED = tuple(range(1, 51)) + (100, 150, 200, 300, 500, 1000)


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
        sim.load_scene("RANDOM", seed=int(args[3]) if len(args) > 3 else 1)
        pos, _ = sim.read_state()
        print(f"start: max penetration {sim.measure('MAX_PENETRATION'):.3f} R")
        sim.write_state(pos, injection_velocities(np.asarray(pos), half,
                                                  5 * 2 * radius / dt).astype(np.float32))
        print("step,penetration,fastest,p99,mean,fastest_vy", flush=True)
        worst = 0.0
        for step in range(1, steps + 1):
            sim.step(1)
            if step in SAMPLED or step == steps:
                _, vel = sim.read_state()
                vel = np.asarray(vel) * dt / radius
                speed = np.linalg.norm(vel, axis=1)
                penetration = sim.measure('MAX_PENETRATION')
                worst = max(worst, penetration)
                print(f"{step},{penetration:.3f},{speed.max():.2f},{np.percentile(speed, 99):.2f},"
                      f"{speed.mean():.3f},{vel[np.argmax(speed), 1]:.2f}", flush=True)
        print(f"max penetration sampled: {worst:.3f} R")


if __name__ == "__main__":
    main(sys.argv[1:])
