"""Argument checks and conversions, all before any call into C."""

from __future__ import annotations

import ctypes
import operator
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np

from ._constants import CONSTANTS

_MEMBERS: Dict[str, Dict[str, int]] = {}


def members(group: str) -> Dict[str, int]:
    """``{"NAME": value}`` of one group of values: ``"SCENE" -> {"PAPER": 1, ...}``."""
    if group not in _MEMBERS:
        prefix = "NGRID_" + group + "_"
        _MEMBERS[group] = {
            key[len(prefix):]: int(value)
            for key, value in CONSTANTS.items()
            if key.startswith(prefix)
        }
    return _MEMBERS[group]


def name_of(group: str, value: int) -> str:
    """The name of ``value`` in ``group`` (``"METRIC", 8 -> "RECALL_ESTIMATE"``),
    or ``str(value)`` where the group has no such value."""
    for name, v in members(group).items():
        if v == value:
            return name
    return str(value)


def c_int_range(value: Any, lo: int, hi: int, what: str) -> int:
    """``value`` as an int in [lo, hi]: TypeError for a non-integer (a float
    included), ValueError outside the range (a C type would wrap it)."""
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError("%s must be an integer, not %s" % (what, type(value).__name__)) from None
    if not lo <= v <= hi:
        raise ValueError("%s = %d does not fit the C type (range [%d, %d])" % (what, v, lo, hi))
    return v


def int32(value: Any, what: str) -> int:
    return c_int_range(value, -(2**31), 2**31 - 1, what)


def uint32(value: Any, what: str) -> int:
    return c_int_range(value, 0, 2**32 - 1, what)


def uint64(value: Any, what: str) -> int:
    return c_int_range(value, 0, 2**64 - 1, what)


def int64(value: Any, what: str) -> int:
    return c_int_range(value, -(2**63), 2**63 - 1, what)


def enum(value: Union[int, str], group: str, what: str) -> int:
    """An enum value from its int or its name: ``"PAPER"``, ``"SCENE_PAPER"``
    or ``"NGRID_SCENE_PAPER"``, any case. ValueError for an unknown name."""
    if isinstance(value, str):
        name = value.upper()
        known = members(group)
        for prefix in ("NGRID_", group + "_"):
            if name.startswith(prefix) and name not in known:
                name = name[len(prefix):]
        if name not in known:
            raise ValueError("unknown %s %r; known: %s" % (what, value, ", ".join(sorted(known))))
        return known[name]
    return int32(value, what)


def array(
    arr: Any, shape: Tuple[int, ...], dtype: Any, what: str, writable: bool = False
) -> np.ndarray:
    """``arr`` itself when its layout can go to C as it is. A strided (or
    unaligned) input is copied once to C order; an output must be writable
    and C-contiguous. ValueError for anything else: another type, dtype,
    byte order or shape."""
    want = np.dtype(dtype)
    if not isinstance(arr, np.ndarray):
        raise ValueError(
            "%s must be a numpy array of dtype %s and shape %s, not %s (use np.asarray(x, "
            "dtype=np.%s))" % (what, want.name, shape, type(arr).__name__, want.name)
        )
    return _layout(arr, shape, want, what, writable)


def _layout(
    arr: np.ndarray, shape: Tuple[int, ...], want: np.dtype, what: str, writable: bool
) -> np.ndarray:
    if arr.dtype != want:
        raise ValueError(
            "%s has dtype %s; it must be %s (native byte order)" % (what, arr.dtype.str, want.name)
        )
    if arr.shape != shape:
        raise ValueError("%s has shape %s; it must be %s" % (what, arr.shape, shape))
    if writable:
        if not arr.flags.c_contiguous:
            raise ValueError("%s must be C-contiguous to be filled in place" % what)
        if not arr.flags.writeable:
            raise ValueError("%s is read-only" % what)
        return arr
    if not arr.flags.c_contiguous or not arr.flags.aligned:
        arr = np.ascontiguousarray(arr)
    return arr


def pointer(arr: Optional[np.ndarray], ctype: Any) -> Any:
    """A ctypes pointer to the array's data (None for None)."""
    return None if arr is None else arr.ctypes.data_as(ctypes.POINTER(ctype))
