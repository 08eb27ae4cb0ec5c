"""Parameters: defaults within bounds, each kind through its own calls and
the other kind's refused, names, properties and the library's messages."""

import pytest

import ngrid

from conftest import expect_error


def test_defaults_bounds_and_round_trip(sim):
    for name in ngrid.param_names():
        value = getattr(ngrid, "PARAM_" + name)
        lo, hi = ngrid.param_bounds(name)
        assert (lo, hi) == ngrid.param_bounds(value)
        assert lo <= hi
        current = sim.get(name)
        assert current == getattr(sim, name.lower()), name + " property"
        assert current == sim.get(value)
        assert lo <= current <= hi, name
        if value < 200:
            assert isinstance(current, int)
            assert sim.get_param_i(value) == current
            expect_error(ngrid.ERR_INVALID_ARG, sim.get_param_f, value)
            expect_error(ngrid.ERR_INVALID_ARG, sim.set_param_f, value, current)
            sim.set_param_i(value, current)
        else:
            assert isinstance(current, float)
            assert sim.get_param_f(value) == current
            expect_error(ngrid.ERR_INVALID_ARG, sim.get_param_i, value)
            expect_error(ngrid.ERR_INVALID_ARG, sim.set_param_i, value, 0)
            sim.set_param_f(value, current)
        if hi < 1e300:
            err = expect_error(ngrid.ERR_INVALID_ARG, sim.set, name, hi + 1)
            assert name in err.message, "the library names the parameter"
            assert err.message == sim.context.errmsg
            assert sim.get(name) == current, "a rejected value changes nothing"


def test_every_parameter_is_a_documented_property():
    for name in ngrid.param_names():
        prop = getattr(ngrid.Simulation, name.lower())
        assert ("NGRID_PARAM_" + name) in prop.__doc__


def test_bad_parameters(sim):
    expect_error(ngrid.ERR_INVALID_ARG, ngrid.param_bounds, 999)
    expect_error(ngrid.ERR_INVALID_ARG, sim.set_param_i, 999, 1)
    expect_error(ngrid.ERR_INVALID_ARG, sim.get_param_f, 999)
    expect_error(ngrid.ERR_INVALID_ARG, sim.set, "TIME_STEP", float("nan"))
    with pytest.raises(ValueError):
        sim.set("NO_SUCH_PARAM", 1)
    with pytest.raises(ValueError):
        sim.set("METHOD", 1.5)
    with pytest.raises(ValueError):
        sim.set("METHOD", "NO_SUCH_METHOD")
    with pytest.raises(TypeError):
        sim.set("TIME_STEP", "fast")
    with pytest.raises(ValueError):
        sim.set_param_i("NG_RADIUS", 2**63)


def test_by_name_and_property(sim):
    sim.time_step = 0.25
    assert sim.get("TIME_STEP") == 0.25
    sim.set("ngrid_param_spring", 0.75)
    assert sim.spring == 0.75
    sim.method = "UNIFORM_GRID"
    assert sim.method == ngrid.METHOD_UNIFORM_GRID
    sim.set(ngrid.PARAM_METHOD, "method_brute_force")
    assert sim.get("method") == ngrid.METHOD_BRUTE_FORCE
    sim.recall_target = 0
    sim.ng_radius = 3
    assert sim.ng_radius == 3
    sim.specialize = 0.0
    assert sim.specialize == 0
    params = sim.params()
    assert params["TIME_STEP"] == 0.25
    assert len(params) == len(ngrid.param_names())


def test_unsupported_is_reported(sim):
    # A feature this build lacks is UNSUPPORTED with a message, and nothing changes.
    for name, value in (("SORT", "INCREMENTAL"), ("INTEGRATOR", "VERLET"), ("SHAPE", "BOX")):
        before = sim.get(name)
        try:
            sim.set(name, value)
        except ngrid.NgridError as err:
            assert err.status == ngrid.ERR_UNSUPPORTED, str(err)
            assert err.message
            assert sim.get(name) == before
        else:
            assert sim.get(name) == getattr(ngrid, name + "_" + value)
