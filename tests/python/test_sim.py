"""Simulations: creation and its errors, scenes, steps, phases, contact
counts, metrics, determinism, and that nothing prints."""

import contextlib
import io
import os
import sys
import tempfile

import numpy as np
import pytest

import ngrid

from conftest import N, expect_error


def test_create_errors_carry_the_library_message(ctx):
    err = expect_error(ngrid.ERR_INVALID_ARG, ctx.simulation, 0, 3)
    assert "particle_count" in err.message
    assert err.function == "ngrid_sim_create"
    err = expect_error(ngrid.ERR_INVALID_ARG, ctx.simulation, 64, 4)
    assert "dims" in err.message
    assert ctx.errmsg == err.message
    expect_error(ngrid.ERR_INVALID_ARG, ctx.simulation, ngrid.MAX_PARTICLES + 1, 3)
    with pytest.raises(ValueError):
        ctx.simulation(2**32 + 64, 3)  # would wrap to 64 in a uint32_t
    with pytest.raises(ValueError):
        ctx.simulation(-1, 3)
    with pytest.raises(TypeError):
        ctx.simulation(64.0, 3)
    with pytest.raises(TypeError):
        ngrid.Simulation("not a context", 64)


def test_context_manager(ctx):
    with ctx.simulation(N, 2) as sim:
        assert sim.state_shape == (N, 2)
        assert sim.particle_count == N and sim.dims == 2
        assert sim.context is ctx
        assert repr(sim) == "<ngrid.Simulation %d particles, 2D>" % N
    assert sim.closed
    sim.close()
    with pytest.raises(ValueError):
        sim.read_state()
    with pytest.raises(ValueError):
        sim.run(1)


def test_scenes(sim):
    for scene in ("PAPER", "RANDOM", "CLUSTERED", "DAM"):
        sim.load_scene(scene, seed=7)
        a = sim.positions
        sim.load_scene(getattr(ngrid, "SCENE_" + scene), seed=7)
        assert np.array_equal(a, sim.positions), scene + ": same seed, same scene"
        assert np.isfinite(a).all()
        assert not sim.velocities.any(), "scenes start at rest"
    sim.load_scene("RANDOM", seed=2**64 - 1)
    err = expect_error(ngrid.ERR_INVALID_ARG, sim.load_scene, 99)
    assert err.function == "ngrid_sim_load_scene"


def test_step_phases_counts_metrics(sim):
    sim.load_scene("PAPER", seed=1)
    counts = sim.read_contact_counts()
    assert counts.dtype == np.uint32 and counts.shape == (N,)
    assert not counts.any(), "zero before the first step"
    err = expect_error(ngrid.ERR_STATE, sim.phase_ms, "TOTAL")
    assert err.function == "ngrid_sim_phase_ms"
    sim.step(3)
    sim.finish()
    sim.step()
    sim.step(0)
    phases = {p: sim.phase_ms(p) for p in ("ORGANIZE", "GATHER", "INTEGRATE")}
    for name, ms in phases.items():
        assert ms >= 0.0, name
    assert sim.phase_ms() == pytest.approx(sum(phases.values()), abs=1e-6)
    assert sim.phase_ms(ngrid.PHASE_GATHER) == phases["GATHER"]
    expect_error(ngrid.ERR_INVALID_ARG, sim.phase_ms, 0)
    out = np.zeros(N, np.uint32)
    assert sim.read_contact_counts(out) is out
    assert int(out.sum()) % 2 == 0, "each pair counts twice"
    assert int(out.sum()) > 0, "the paper scene's lattice touches"
    before_pos, before_vel = sim.read_state()
    for name in ("CONTACT_RECALL", "FORCE_ERROR", "KINETIC_ENERGY", "TOTAL_ENERGY",
                 "MAX_PENETRATION", "ESCAPED", "NONFINITE"):
        value = sim.measure(name)
        assert np.isfinite(value), name
        assert value == sim.measure(getattr(ngrid, "METRIC_" + name)), name
    assert 0.0 <= sim.measure("CONTACT_RECALL") <= 1.0
    # The live estimate (a check ran at the scene load) and the lattice in use.
    assert 0.0 <= sim.measure("RECALL_ESTIMATE") <= 1.0
    assert sim.measure("FALLBACK_STEPS") == 0.0
    assert sim.phase_ms("RECALL_ESTIMATE") >= 0.0
    shape = sim.lattice_shape()
    assert len(shape) == 3 and shape[0] * shape[1] * shape[2] >= N
    # The window in use: a radius per axis, the largest NG_RADIUS.
    window = sim.window_radius()
    assert len(window) == 3 and min(window) >= 1 and max(window) == sim.get("NG_RADIUS")
    assert sim.measure("NONFINITE") == 0.0
    after_pos, after_vel = sim.read_state()
    assert np.array_equal(before_pos, after_pos), "measure changes nothing"
    assert np.array_equal(before_vel, after_vel)
    expect_error(ngrid.ERR_INVALID_ARG, sim.measure, 99)
    # Without timings the step keeps no profiling events; the library says so.
    sim.timings = 0
    sim.step(1)
    err = expect_error(ngrid.ERR_STATE, sim.phase_ms, "GATHER")
    assert "TIMINGS" in err.message


def test_lattice_2d(ctx):
    with ctx.simulation(N, 2) as sim:
        sim.step(1)
        assert sim.lattice_shape()[2] == 1
        assert sim.window_radius()[2] == 0


def test_deterministic(ctx):
    results = []
    for _ in range(2):
        with ctx.simulation(N, 3) as sim:
            sim.least_cost = 0  # else the method may follow timings (ngrid.h)
            sim.load_scene("CLUSTERED", seed=5)
            sim.step(4)
            results.append(sim.read_state())
    assert np.array_equal(results[0][0], results[1][0])
    assert np.array_equal(results[0][1], results[1][1])


def test_binding_and_library_print_nothing():
    """Neither the binding nor the library writes to stdout or stderr, at the
    Python level or at the file-descriptor level."""
    with tempfile.TemporaryFile() as sink:
        sys.stdout.flush()
        sys.stderr.flush()
        saved = os.dup(1), os.dup(2)
        py_out, py_err = io.StringIO(), io.StringIO()
        try:
            os.dup2(sink.fileno(), 1)
            os.dup2(sink.fileno(), 2)
            with contextlib.redirect_stdout(py_out), contextlib.redirect_stderr(py_err):
                with ngrid.Context() as ctx, ctx.simulation(64, 2) as sim:
                    for _ in sim.run(4, every=2, metrics=("CONTACT_RECALL",)):
                        pass
                    try:
                        sim.load_scene(99)
                    except ngrid.NgridError:
                        pass
                try:
                    ngrid.Context("no-such-device-xyzzy")
                except ngrid.NgridError:
                    pass
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
        sink.seek(0)
        assert sink.read() == b""
        assert py_out.getvalue() + py_err.getvalue() == ""
