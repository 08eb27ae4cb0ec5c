"""numpy in and out: dtype, shape, strides, in-place outputs, read-only and
overlapping outputs refused, all checked before any call into C."""

import numpy as np
import pytest

import ngrid

from conftest import N, expect_error


@pytest.mark.parametrize("dims", [2, 3])
def test_round_trip(ctx, dims):
    rng = np.random.default_rng(11)
    with ctx.simulation(N, dims) as sim:
        pos = rng.uniform(-0.9, 0.9, (N, dims)).astype(np.float32)
        vel = rng.uniform(-1e-3, 1e-3, (N, dims)).astype(np.float32)
        sim.write_state(pos, vel)
        got_pos, got_vel = sim.read_state()
        for got in (got_pos, got_vel):
            assert got.dtype == np.float32
            assert got.shape == (N, dims) == sim.state_shape
            assert got.strides == (4 * dims, 4)
            assert got.flags.c_contiguous and got.flags.writeable
        assert np.array_equal(got_pos, pos), "positions bit for bit"
        assert np.array_equal(got_vel, vel), "velocities bit for bit"
        # Caller arrays are filled in place and returned.
        out_pos = np.zeros((N, dims), np.float32)
        out_vel = np.zeros((N, dims), np.float32)
        r_pos, r_vel = sim.read_state(out_pos, out_vel)
        assert r_pos is out_pos and r_vel is out_vel
        assert np.array_equal(out_pos, pos) and np.array_equal(out_vel, vel)
        p_only, v_none = sim.read_state(velocities=False)
        assert v_none is None and np.array_equal(p_only, pos)
        # vel None writes zero velocity.
        sim.write_state(pos)
        assert not sim.velocities.any()


def test_inputs_strided_and_read_only(sim):
    pos = np.random.default_rng(2).uniform(-0.9, 0.9, (N, 3)).astype(np.float32)
    # A strided float32 view of the right shape is copied once and accepted.
    wide = np.zeros((N, 6), np.float32)
    wide[:, ::2] = pos
    assert not wide[:, ::2].flags.c_contiguous
    sim.write_state(wide[:, ::2])
    assert np.array_equal(sim.positions, pos)
    # A Fortran-order copy too.
    sim.write_state(np.asfortranarray(pos * 0.5))
    assert np.array_equal(sim.positions, pos * 0.5)
    # A read-only input is fine: the library only reads it.
    frozen = pos.copy()
    frozen.flags.writeable = False
    sim.write_state(frozen, frozen)
    assert np.array_equal(sim.velocities, pos)


def test_nan_rejected_state_unchanged(sim):
    sim.load_scene("RANDOM", seed=3)
    before = sim.positions
    bad = before.copy()
    bad[5, 1] = np.nan
    err = expect_error(ngrid.ERR_INVALID_ARG, sim.write_state, bad)
    assert "NaN" in err.message
    vel = np.zeros_like(before)
    vel[0, 0] = np.inf
    expect_error(ngrid.ERR_INVALID_ARG, sim.write_state, before, vel)
    assert np.array_equal(sim.positions, before)


BAD = [
    lambda good: good.astype(np.float64),  # dtype
    lambda good: good.astype(">f4"),  # byte order
    lambda good: good.astype(np.int32),
    lambda good: np.zeros((N, 2), np.float32),  # shape
    lambda good: np.zeros((N - 1, 3), np.float32),  # length
    lambda good: np.zeros((N + 1, 3), np.float32),
    lambda good: np.zeros(N * 3, np.float32),  # flat
    lambda good: np.zeros((N, 3, 1), np.float32),
    lambda good: good.tolist(),  # not an array
]


@pytest.mark.parametrize("make", BAD)
def test_bad_arrays_raise_before_c(sim, forbid_c, make):
    good = np.zeros((N, 3), np.float32)
    bad = make(good)
    with pytest.raises(ValueError):
        sim.write_state(bad)
    with pytest.raises(ValueError):
        sim.write_state(good, bad)
    with pytest.raises(ValueError):
        sim.read_state(bad)
    with pytest.raises(ValueError):
        sim.read_state(good, bad)


def test_bad_outputs_raise_before_c(sim, forbid_c):
    good = np.zeros((N, 3), np.float32)
    strided = np.zeros((N, 6), np.float32)[:, ::2]
    with pytest.raises(ValueError, match="C-contiguous"):
        sim.read_state(strided)  # cannot be filled in place
    readonly = np.zeros((N, 3), np.float32)
    readonly.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        sim.read_state(readonly)
    with pytest.raises(ValueError, match="read-only"):
        sim.read_state(good, readonly)
    with pytest.raises(ValueError, match="overlap"):
        sim.read_state(good, good)
    with pytest.raises(ValueError):
        sim.read_contact_counts(np.zeros(N, np.int32))
    with pytest.raises(ValueError):
        sim.read_contact_counts(np.zeros(N - 1, np.uint32))
    ro_counts = np.zeros(N, np.uint32)
    ro_counts.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        sim.read_contact_counts(ro_counts)
    for bad_steps in (-1, 2**32):
        with pytest.raises(ValueError):
            sim.step(bad_steps)
    with pytest.raises(TypeError):
        sim.step(1.0)
    with pytest.raises(ValueError):
        sim.measure("NO_SUCH_METRIC")
    with pytest.raises(ValueError):
        sim.phase_ms("NO_SUCH_PHASE")
    with pytest.raises(ValueError):
        sim.load_scene("NO_SUCH_SCENE")
    with pytest.raises(ValueError):
        sim.load_scene("PAPER", seed=-1)


def test_forbid_c_forbids(sim, forbid_c):
    # The guard of the tests above does catch a call into C.
    with pytest.raises(AssertionError, match="C function"):
        sim.step(1)
