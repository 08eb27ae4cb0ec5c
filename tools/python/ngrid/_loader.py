"""Finding and loading libngrid, and the ctypes prototype of every function.

The search order (the first that loads and exports every function wins):

1. the path in the environment variable ``NGRID_LIBRARY``;
2. next to these modules (``libngrid.so*``): where ``pip install`` puts it;
3. the build tree, ``build/libngrid.so*`` at the root of the source tree
   these modules came from (``tools/python/ngrid`` in a clone);
4. the system loader (an installed ``libngrid.so.0``).

Every call into C goes through :func:`lib`, looked up at the call: the tests
replace it to record or forbid calls.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import glob
import os
from typing import List, Optional

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))


class CContext(ctypes.Structure):
    """``struct ngrid_context`` (opaque)."""


class CSim(ctypes.Structure):
    """``struct ngrid_sim`` (opaque)."""


CONTEXT_P = ctypes.POINTER(CContext)
SIM_P = ctypes.POINTER(CSim)

_c_int, _c_char_p, _c_size_t = ctypes.c_int, ctypes.c_char_p, ctypes.c_size_t
_u32, _u64, _i64, _dbl = ctypes.c_uint32, ctypes.c_uint64, ctypes.c_int64, ctypes.c_double
_f32_p, _u32_p = ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_uint32)
_dbl_p, _i64_p = ctypes.POINTER(_dbl), ctypes.POINTER(_i64)

#: name -> (restype, argtypes) of every NGRID_API function of ngrid.h.
PROTOTYPES = {
    "ngrid_version_number": (_c_int, []),
    "ngrid_version_string": (_c_char_p, []),
    "ngrid_status_string": (_c_char_p, [_c_int]),
    "ngrid_method_name": (_c_char_p, [_c_int]),
    "ngrid_device_count": (_c_int, []),
    "ngrid_device_name": (_c_int, [_c_int, _c_char_p, _c_size_t]),
    "ngrid_context_create": (_c_int, [_c_char_p, ctypes.POINTER(CONTEXT_P)]),
    "ngrid_context_destroy": (None, [CONTEXT_P]),
    "ngrid_context_device_name": (_c_char_p, [CONTEXT_P]),
    "ngrid_context_errmsg": (_c_char_p, [CONTEXT_P]),
    "ngrid_sim_create": (_c_int, [CONTEXT_P, _u32, _u32, ctypes.POINTER(SIM_P)]),
    "ngrid_sim_destroy": (None, [SIM_P]),
    "ngrid_sim_set_param_i": (_c_int, [SIM_P, _c_int, _i64]),
    "ngrid_sim_set_param_f": (_c_int, [SIM_P, _c_int, _dbl]),
    "ngrid_sim_get_param_i": (_c_int, [SIM_P, _c_int, _i64_p]),
    "ngrid_sim_get_param_f": (_c_int, [SIM_P, _c_int, _dbl_p]),
    "ngrid_param_bounds": (_c_int, [_c_int, _dbl_p, _dbl_p]),
    "ngrid_sim_load_scene": (_c_int, [SIM_P, _c_int, _u64]),
    "ngrid_sim_write_state": (_c_int, [SIM_P, _f32_p, _f32_p, _c_size_t]),
    "ngrid_sim_read_state": (_c_int, [SIM_P, _f32_p, _f32_p, _c_size_t]),
    "ngrid_sim_step": (_c_int, [SIM_P, _u32]),
    "ngrid_sim_finish": (_c_int, [SIM_P]),
    "ngrid_sim_read_contact_counts": (_c_int, [SIM_P, _u32_p, _c_size_t]),
    "ngrid_sim_phase_ms": (_c_int, [SIM_P, _c_int, _dbl_p]),
    "ngrid_sim_measure": (_c_int, [SIM_P, _c_int, _dbl_p]),
    "ngrid_sim_lattice_shape": (_c_int, [SIM_P, _u32_p]),
    "ngrid_sim_window_radius": (_c_int, [SIM_P, _u32_p]),
}

_LIB: Optional[ctypes.CDLL] = None
_LIB_PATH: Optional[str] = None


def _sorted_names(folder: str) -> List[str]:
    names = glob.glob(os.path.join(folder, "libngrid.so*"))
    # The SONAME first, then the plain name, then any versioned file.
    names.sort(key=lambda p: (not p.endswith(".so.0"), not p.endswith(".so"), p))
    return names


def candidates() -> List[str]:
    """The paths (or names) :func:`load_library` tries, in order."""
    env = os.environ.get("NGRID_LIBRARY")
    if env:
        # A relative path means the current directory, not the loader's search path.
        return [os.path.abspath(env) if os.path.exists(env) else env]
    out = _sorted_names(HERE)
    if os.path.isfile(os.path.join(SOURCE_ROOT, "include", "ngrid", "ngrid.h")):
        out += _sorted_names(os.path.join(SOURCE_ROOT, "build"))
    out.append(ctypes.util.find_library("ngrid") or "libngrid.so.0")
    return out


def _declare(cdll: ctypes.CDLL) -> ctypes.CDLL:
    for name, (restype, argtypes) in PROTOTYPES.items():
        fn = getattr(cdll, name)
        fn.restype = restype
        fn.argtypes = argtypes
    return cdll


def load_library(path: Optional[str] = None) -> ctypes.CDLL:
    """Loads libngrid from ``path``, else from the first place of the search
    order (see the module ``ngrid._loader``), and returns its ctypes handle.

    Called on first use; calling it with a path switches to that library
    (do that before any object exists). Raises OSError naming every place
    tried when none loads.
    """
    global _LIB, _LIB_PATH
    if path is None and _LIB is not None:
        return _LIB
    tried = []
    for candidate in [path] if path else candidates():
        try:
            cdll = ctypes.CDLL(candidate)
        except OSError as exc:
            tried.append("%s (%s)" % (candidate, exc))
            continue
        try:
            _declare(cdll)
        except AttributeError as exc:
            tried.append("%s (not libngrid: %s)" % (candidate, exc))
            continue
        _LIB, _LIB_PATH = cdll, candidate
        return cdll
    raise OSError(
        "ngrid: cannot load libngrid; reinstall the package (pip install .), set "
        "NGRID_LIBRARY to its path or build it into build/. Tried: " + "; ".join(tried)
    )


def library_path() -> str:
    """The path (or name) libngrid was loaded from; loads it if needed."""
    lib()
    assert _LIB_PATH is not None
    return _LIB_PATH


def lib() -> ctypes.CDLL:
    """The loaded library (loaded on first use)."""
    return _LIB if _LIB is not None else load_library()


def text(raw: Optional[bytes]) -> str:
    """A C string from the library as str ("" for NULL)."""
    return raw.decode("utf-8", "replace") if raw else ""
