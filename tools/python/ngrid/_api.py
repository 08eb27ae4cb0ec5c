"""Module-level functions: version, status text, devices, parameter bounds."""

from __future__ import annotations

import ctypes
from dataclasses import dataclass
from typing import List, Tuple, Union

from . import _checks, _loader
from ._checks import members
from ._constants import OK
from ._errors import NgridError


def version_number() -> int:
    """The version libngrid was built as: major*10000 + minor*100 + patch."""
    return int(_loader.lib().ngrid_version_number())


def version_string() -> str:
    """libngrid's version, e.g. ``"0.1.0"`` (``ngrid.__version__`` is the
    binding's; the two are the same in a consistent install)."""
    return _loader.text(_loader.lib().ngrid_version_string())


def status_string(status: int) -> str:
    """Static text for any status value (``NGRID_OK``, ``NGRID_ERR_*`` or any int)."""
    status = _checks.int32(status, "status")
    return _loader.text(_loader.lib().ngrid_status_string(status))


def method_name(method: Union[int, str]) -> str:
    """The method's short name, the library's own (``ngrid_method_name``) and
    the one ngrid-bench and ngrid-view take: ``"ng"``, ``"ug"`` or
    ``"brute"``. ``method`` is a ``METHOD_*`` value or its name
    (``"UNIFORM_GRID"``); ValueError for one that names no method."""
    value = _checks.enum(method, "METHOD", "method")
    name = _loader.lib().ngrid_method_name(value)
    if name is None:
        raise ValueError("no method %d" % value)
    return _loader.text(name)


def device_count() -> int:
    """The number of OpenCL devices over all platforms (0 when there are none)."""
    return int(_loader.lib().ngrid_device_count())


def device_name(index: int) -> str:
    """``"platform / device"`` of device ``index`` (0 .. device_count()-1).
    NgridError(ERR_INVALID_ARG) for another index."""
    index = _checks.int32(index, "index")
    buf = ctypes.create_string_buffer(1024)
    status = _loader.lib().ngrid_device_name(index, buf, len(buf))
    if status != OK:
        raise NgridError(
            status, "no device %d (there are %d)" % (index, device_count()), "ngrid_device_name"
        )
    return _loader.text(buf.value)


@dataclass(frozen=True)
class Device:
    """One OpenCL device, as :func:`devices` lists it.

    ``index`` opens it (``ngrid.Context(device.index)``); ``platform`` and
    ``name`` are the two halves of the library's ``"platform / device"``
    text, which ``str(device)`` gives back whole.
    """

    index: int
    platform: str
    name: str

    def __str__(self) -> str:
        return "%s / %s" % (self.platform, self.name) if self.platform else self.name


def devices() -> List[Device]:
    """Every OpenCL device of every platform, in index order, as
    :class:`Device` records (an empty list when there is none)."""
    out = []
    for index in range(device_count()):
        platform, sep, name = device_name(index).partition(" / ")
        out.append(Device(index, platform, name) if sep else Device(index, "", platform))
    return out


def param_value(param: Union[int, str]) -> int:
    """A parameter's value from its int or its name (``"TIME_STEP"``, ``"time_step"``)."""
    return _checks.enum(param, "PARAM", "parameter")


def param_names() -> List[str]:
    """The name of every parameter (``"METHOD"``, ``"TIME_STEP"``, ...), by value."""
    return [name for name, _ in sorted(members("PARAM").items(), key=lambda kv: kv[1])]


def param_bounds(param: Union[int, str]) -> Tuple[float, float]:
    """``(lo, hi)``: the closed range that parameter ``param`` (name or
    value) accepts. NgridError(ERR_INVALID_ARG) for an unknown value."""
    param = param_value(param)
    lo, hi = ctypes.c_double(), ctypes.c_double()
    status = _loader.lib().ngrid_param_bounds(param, ctypes.byref(lo), ctypes.byref(hi))
    if status != OK:
        raise NgridError(status, "unknown parameter %d" % param, "ngrid_param_bounds")
    return lo.value, hi.value
