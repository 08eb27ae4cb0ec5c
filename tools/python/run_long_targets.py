#!/usr/bin/env python3
"""Run-long recall and penetration of the default neighborhood grid against the uniform grid on
the target scenes of the accuracy issue
and on starts of our own (write_state). Recall sampled every 100 steps and at step 0.

    PYTHONPATH=tools/python python3 tools/python/run_long_targets.py [scene ...]
"""
import sys, time, numpy as np, ngrid

def own_start(kind, n, dims, R):
    rng = np.random.default_rng(7)
    s = 2 * R
    if kind == "collide":  # two blocks thrown at each other
        half = n // 2; side = int(np.ceil(half ** (1 / dims)))
        g = np.stack(np.meshgrid(*[np.arange(side)] * dims, indexing="ij"), -1).reshape(-1, dims)[:half] * s
        a = g + np.array([-0.9] + [-0.3] * (dims - 1)); b = g + np.array([0.2] + [-0.3] * (dims - 1))
        pos = np.concatenate([a, b])[:n]; vel = np.zeros_like(pos)
        vel[:half, 0] = 0.01; vel[half:, 0] = -0.01
    elif kind == "layer":  # a thin layer, 3 particles thick, falling onto the floor
        side = int(np.ceil((n / 3) ** (1 / (dims - 1))))
        idx = np.arange(n); x = idx % side; z = (idx // side) % side if dims == 3 else None
        y = idx // (side ** (dims - 1))
        cols = [x * s - 0.95, y * s - 0.5] + ([z * s - 0.95] if dims == 3 else [])
        pos = np.stack(cols, -1) + rng.uniform(-0.01, 0.01, (n, dims)) * R; vel = np.zeros_like(pos)
    else:  # pour: a narrow jet falling into the box
        pos = rng.uniform(-0.1, 0.1, (n, dims)); pos[:, 1] = rng.uniform(0.0, 0.95, n)
        vel = np.zeros_like(pos); vel[:, 1] = -0.01
    return np.clip(pos, -1 + R, 1 - R).astype(np.float32), vel.astype(np.float32)

def run(n, dims, scene, steps, method):
    with ngrid.Context() as ctx, ctx.simulation(n, dims) as sim:
        sim.set("METHOD", method)
        if scene in ("collide", "layer", "pour"):
            pos, vel = own_start(scene, n, dims, sim.get("PARTICLE_RADIUS")); sim.write_state(pos, vel)
        else:
            sim.load_scene(scene.upper(), seed=1)
        rmin, pmax, t = 1.0, 0.0, 0.0
        radii = []
        for s in range(0, steps + 1, 100):
            if s:
                t0 = time.time(); sim.step(100); sim.finish(); t += time.time() - t0
            try: r = sim.measure("CONTACT_RECALL")
            except ngrid.NgridError: r = 1.0
            rmin = min(rmin, r); pmax = max(pmax, sim.measure("MAX_PENETRATION"))
            radii.append(sim.get("NG_RADIUS"))
        fb = sim.measure("FALLBACK_STEPS")
        return rmin, pmax, 1000 * t / steps, radii, fb, sim.lattice_shape()

cases = [(32768, 3, "paper", 1000), (32768, 2, "paper", 1000), (32768, 3, "random", 1000),
         (16384, 3, "clustered", 400), (16384, 3, "dam", 1500),
         (16384, 3, "collide", 600), (16384, 3, "layer", 600), (16384, 3, "pour", 600), (16384, 2, "collide", 600)]
sel = sys.argv[1:] 
print("n,dims,scene,steps,ng_recall_min,ng_pen_max,ug_pen_max,pen_ratio,ng_ms,ug_ms,radii,fallback_steps,final_shape", flush=True)
for n, dims, scene, steps in cases:
    if sel and scene not in sel: continue
    ng = run(n, dims, scene, steps, "NEIGHBORHOOD_GRID"); ug = run(n, dims, scene, steps, "UNIFORM_GRID")
    print(f"{n},{dims},{scene},{steps},{ng[0]:.4f},{ng[1]:.2f},{ug[1]:.2f},{ng[1]/max(ug[1],1e-9):.2f},{ng[2]:.1f},{ug[2]:.1f},{'/'.join(map(str,sorted(set(ng[3]))))},{ng[4]:.0f},{'x'.join(map(str,ng[5]))}", flush=True)
