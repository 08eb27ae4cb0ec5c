"""Devices and contexts: the records of ngrid.devices(), opening by index,
name part and record, and the library's messages on failure."""

import pytest

import ngrid

from conftest import expect_error


def test_devices_are_records():
    count = ngrid.device_count()
    assert count >= 1, "no OpenCL device: device tests never skip"
    found = ngrid.devices()
    assert len(found) == count
    for i, device in enumerate(found):
        assert isinstance(device, ngrid.Device)
        assert device.index == i
        assert device.platform and device.name
        assert str(device) == ngrid.device_name(i)
        assert "platform=" in repr(device) and repr(device).startswith("Device(")


def test_device_name_errors():
    expect_error(ngrid.ERR_INVALID_ARG, ngrid.device_name, -1)
    err = expect_error(ngrid.ERR_INVALID_ARG, ngrid.device_name, ngrid.device_count())
    assert err.function == "ngrid_device_name"
    with pytest.raises(TypeError):
        ngrid.device_name("0")


def test_context(ctx):
    assert ctx.device_name in [str(d) for d in ngrid.devices()]
    assert isinstance(ctx.errmsg, str)
    assert repr(ctx) == "<ngrid.Context %r>" % ctx.device_name


def test_context_by_index_name_and_record():
    first = ngrid.devices()[0]
    with ngrid.Context(0) as by_index:
        assert by_index.device_name == str(first)
    with ngrid.Context(first) as by_record:
        assert by_record.device_name == str(first)
    part = first.name[:6]
    with ngrid.Context(part.lower()) as by_name:
        assert part in by_name.device_name
    assert by_name.closed


def test_context_no_device_carries_the_library_message():
    err = expect_error(ngrid.ERR_NO_DEVICE, ngrid.Context, "no-such-device-xyzzy")
    assert "no-such-device-xyzzy" in err.message
    assert err.function == "ngrid_context_create"
    expect_error(ngrid.ERR_NO_DEVICE, ngrid.Context, 999)


def test_closed_context_closes_its_sims():
    ctx = ngrid.Context()
    sim = ctx.simulation(64, 2)
    ctx.close()
    assert sim.closed, "closing a context closes its sims first"
    ctx.close()
    sim.close()
    assert repr(ctx) == "<ngrid.Context closed>"
    with pytest.raises(ValueError):
        ctx.device_name
    with pytest.raises(ValueError):
        ctx.simulation(64, 2)
    with pytest.raises(ValueError):
        sim.step(1)
