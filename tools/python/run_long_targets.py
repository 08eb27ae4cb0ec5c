#!/usr/bin/env python3
"""Run-long recall, penetration and speed of the neighborhood grid at its defaults against the
exact uniform grid, on the target scenes of the accuracy issue and on starts of our own
(write_state): two blocks thrown at each other, a thin layer falling, a pour.

Recall is the exact contact recall, sampled at step 0 and every 100 steps; penetration the
largest overlap (in R) at the same samples; ms the mean wall time per step over the run,
samples excluded, the library's own checks included. Each case runs three times: the default
(recall target 0.99, least cost), the uniform grid, and the window alone (LEAST_COST 0: the
uniform grid only where no window meets the target).

    PYTHONPATH=tools/python python3 tools/python/run_long_targets.py [scene ...]
"""
import sys
import time

import numpy as np

import ngrid

CASES = [(32768, 3, "paper", 1000), (32768, 2, "paper", 1000), (32768, 3, "random", 1000),
         (16384, 3, "clustered", 400), (16384, 3, "dam", 1500), (16384, 3, "collide", 600),
         (8192, 3, "layer", 600), (16384, 3, "pour", 600), (16384, 2, "collide", 600)]
OWN_STARTS = ("collide", "layer", "pour")


def own_start(kind, n, dims, radius):
    """Positions and velocities of one of our own starts, inside the [-1, 1] box."""
    rng = np.random.default_rng(7)
    step = 2 * radius
    if kind == "collide":  # two blocks thrown at each other
        half = n // 2
        side = int(np.ceil(half ** (1 / dims)))
        grid = np.stack(np.meshgrid(*[np.arange(side)] * dims, indexing="ij"), -1)
        grid = grid.reshape(-1, dims)[:half] * step
        a = grid + np.array([-0.9] + [-0.3] * (dims - 1))
        b = grid + np.array([0.2] + [-0.3] * (dims - 1))
        pos = np.concatenate([a, b])[:n]
        vel = np.zeros_like(pos)
        vel[:half, 0], vel[half:, 0] = 0.01, -0.01
    elif kind == "layer":  # a layer 3 particles thick, falling onto the floor
        side = int(np.ceil((n / 3) ** (1 / (dims - 1))))
        idx = np.arange(n)
        cols = [idx % side * step - 0.95, idx // side ** (dims - 1) * step - 0.5]
        if dims == 3:
            cols.append(idx // side % side * step - 0.95)
        pos = np.stack(cols, -1) + rng.uniform(-0.01, 0.01, (n, dims)) * radius
        vel = np.zeros_like(pos)
    else:  # pour: a narrow jet falling into the box
        pos = rng.uniform(-0.1, 0.1, (n, dims))
        pos[:, 1] = rng.uniform(0.0, 0.95, n)
        vel = np.zeros_like(pos)
        vel[:, 1] = -0.01
    return np.clip(pos, -1 + radius, 1 - radius).astype(np.float32), vel.astype(np.float32)


def run(n, dims, scene, steps, method, least_cost=1):
    """(recall_min, penetration_max, ms_per_step, radii, fallback_steps, shape) of one run."""
    with ngrid.Context() as ctx, ctx.simulation(n, dims) as sim:
        sim.set("METHOD", method)
        sim.set("LEAST_COST", least_cost)
        if scene in OWN_STARTS:
            sim.write_state(*own_start(scene, n, dims, sim.get("PARTICLE_RADIUS")))
        else:
            sim.load_scene(scene.upper(), seed=1)
        recall_min, penetration_max, seconds, radii = 1.0, 0.0, 0.0, set()
        for step in range(0, steps + 1, 100):
            if step:
                t0 = time.perf_counter()
                sim.step(100)
                sim.finish()
                seconds += time.perf_counter() - t0
            try:
                recall_min = min(recall_min, sim.measure("CONTACT_RECALL"))
            except ngrid.NgridError:  # no contacts: recall undefined
                pass
            penetration_max = max(penetration_max, sim.measure("MAX_PENETRATION"))
            radii.add(sim.get("NG_RADIUS"))
        return (recall_min, penetration_max, 1000 * seconds / steps, sorted(radii),
                sim.measure("FALLBACK_STEPS"), sim.lattice_shape())


def main(selected):
    print("n,dims,scene,steps,ng_recall_min,ng_pen_max,ug_pen_max,pen_ratio,ng_ms,ug_ms,ms_ratio,"
          "radii,fallback_steps,final_shape,window_only_recall_min,window_only_pen_max,"
          "window_only_ms", flush=True)
    for n, dims, scene, steps in CASES:
        if selected and scene not in selected:
            continue
        ng = run(n, dims, scene, steps, "NEIGHBORHOOD_GRID")
        ug = run(n, dims, scene, steps, "UNIFORM_GRID")
        window = run(n, dims, scene, steps, "NEIGHBORHOOD_GRID", least_cost=0)
        print(f"{n},{dims},{scene},{steps},{ng[0]:.4f},{ng[1]:.2f},{ug[1]:.2f},"
              f"{ng[1] / max(ug[1], 1e-9):.2f},{ng[2]:.2f},{ug[2]:.2f},{ng[2] / ug[2]:.2f},"
              f"{'/'.join(map(str, ng[3]))},{ng[4]:.0f},{'x'.join(map(str, ng[5]))},"
              f"{window[0]:.4f},{window[1]:.2f},{window[2]:.2f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
