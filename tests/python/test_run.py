"""Simulation.run: the same states as repeated step(), metrics as measure()
gives them, views that the library refills in place, and its argument checks."""

import numpy as np
import pytest

import ngrid

from conftest import N


def states_by_step(ctx, dims, scene, seed, chunks, metrics):
    with ctx.simulation(N, dims) as sim:
        sim.least_cost = 0  # the method follows the recall target only, not timings
        sim.load_scene(scene, seed=seed)
        out, done = [], 0
        for count in chunks:
            sim.step(count)
            done += count
            pos, vel = sim.read_state()
            out.append((done, pos, vel, {m: sim.measure(m) for m in metrics}))
        return out


@pytest.mark.parametrize("dims,every,steps", [(3, 5, 20), (2, 7, 23), (3, 30, 12)])
def test_run_yields_the_states_of_repeated_step(ctx, dims, every, steps):
    metrics = ("RECALL_ESTIMATE", "KINETIC_ENERGY", "CONTACT_RECALL")
    chunks = [every] * (steps // every) + ([steps % every] if steps % every else [])
    expected = states_by_step(ctx, dims, "DAM", 3, chunks, metrics)
    with ctx.simulation(N, dims) as sim:
        sim.least_cost = 0
        sim.load_scene("DAM", seed=3)
        start = sim.positions
        frames = []
        for frame in sim.run(steps, every=every, metrics=metrics):
            # Reused buffers: compare each frame before the next one.
            frames.append((frame.step, frame.positions.copy(), frame.velocities.copy(),
                           frame.metrics))
    assert [f[0] for f in frames] == [e[0] for e in expected]
    assert frames[-1][0] == steps
    for (step, pos, vel, values), (_, e_pos, e_vel, e_values) in zip(frames, expected):
        assert np.array_equal(pos, e_pos), "positions at step %d" % step
        assert np.array_equal(vel, e_vel), "velocities at step %d" % step
        assert values == e_values, "metrics at step %d" % step
    assert not np.array_equal(start, frames[0][1]), "the dam moved"


def test_run_reuses_two_read_only_buffers(sim):
    sim.load_scene("DAM", seed=1)
    addresses, last = set(), None
    for step, pos, vel, metrics in sim.run(6, every=2):
        assert pos.dtype == np.float32 and pos.shape == (N, 3) and pos.flags.c_contiguous
        assert not pos.flags.writeable and not vel.flags.writeable
        assert set(metrics) == {"RECALL_ESTIMATE"}
        with pytest.raises(ValueError):
            pos[0, 0] = 1.0
        addresses.add((pos.ctypes.data, vel.ctypes.data))
        if last is not None:
            assert pos is last, "the same view at every yield"
        last = pos
        assert np.array_equal(pos, sim.positions), "the view holds the current state"
    assert len(addresses) == 1, "no new arrays per yield"


def test_run_fresh_arrays_and_no_velocities(sim):
    sim.load_scene("DAM", seed=1)
    frames = list(sim.run(4, every=2, velocities=False, reuse=False,
                          metrics=[ngrid.METRIC_NONFINITE, "metric_escaped"]))
    assert [f.step for f in frames] == [2, 4]
    assert all(f.velocities is None for f in frames)
    assert frames[0].positions.flags.writeable
    assert not np.shares_memory(frames[0].positions, frames[1].positions)
    assert frames[1].metrics == {"NONFINITE": 0.0, "ESCAPED": 0.0}
    assert np.array_equal(frames[1].positions, sim.positions)


def test_run_checks_arguments_before_stepping(sim, forbid_c):
    for kwargs, error in (({"steps": -1}, ValueError), ({"steps": 1.5}, TypeError),
                          ({"steps": 4, "every": 0}, ValueError),
                          ({"steps": 4, "metrics": ["NO_SUCH_METRIC"]}, ValueError)):
        with pytest.raises(error):
            sim.run(**kwargs)


def test_run_zero_steps_yields_nothing(sim):
    before = sim.positions
    assert list(sim.run(0)) == []
    assert np.array_equal(sim.positions, before)


def test_run_metric_error_carries_the_message(sim):
    sim.recall_target = 0
    sim.lattice = "CUBIC"
    sim.load_scene("PAPER", seed=2)  # no recall check runs with a fixed window
    with pytest.raises(ngrid.NgridError) as caught:
        next(sim.run(1))
    assert caught.value.status == ngrid.ERR_STATE
    assert "recall" in caught.value.message
