"""ngrid from Python: a ctypes + numpy binding of include/ngrid/ngrid.h.

No compiled extension: the module loads libngrid.so with ctypes. It looks for
the library in this order:

1. the path in the environment variable NGRID_LIBRARY;
2. next to this module (libngrid.so*);
3. the build tree, build/libngrid.so* under the repository root;
4. the system loader (an installed libngrid.so.0).

Usage::

    import numpy as np, ngrid
    with ngrid.Context() as ctx, ctx.simulation(4096, dims=3) as sim:
        sim.load_scene("PAPER", seed=1)
        sim.time_step = 0.25                 # or sim.set("TIME_STEP", 0.25)
        sim.step(10)
        pos, vel = sim.read_state()          # float32 arrays of shape (n, dims)
        recall = sim.measure("CONTACT_RECALL")

Arrays: positions and velocities are numpy float32 arrays of shape
(particle_count, dims) in C order, particle id order. Arrays of that exact
layout are passed to the library without a copy (``read_state(pos, vel)``
fills caller arrays in place); an array of another dtype, shape or length
raises ValueError before any call into the library. A float32 input of the
right shape that is not C-contiguous (a strided view) is copied once.

Errors: a failing library call raises NgridError, carrying ``status`` (an
NGRID_ERR_* value) and ``message`` (the library's detailed message from
ngrid_context_errmsg, or the status text where the call has no context).

Threads: as in C, different contexts (each with its sims) may be used from
different threads at once; one context and its sims from one thread at a time.

The module never prints.
"""

import ctypes
import ctypes.util
import glob
import numbers
import operator
import os
import weakref

import numpy as np

__all__ = [
    "NgridError",
    "Context",
    "Simulation",
    "load_library",
    "library_path",
    "version_number",
    "version_string",
    "status_string",
    "device_count",
    "device_name",
    "devices",
    "param_bounds",
    "param_names",
    "CONSTANTS",
]

# ---- Constants, copied from include/ngrid/ngrid.h ------------------------
# tests/test_ffi.py parses the header and checks that CONSTANTS holds every
# NGRID_* value with the same value, and nothing else.

_NAMES_BEFORE_CONSTANTS = set(globals())

VERSION_MAJOR = 0
VERSION_MINOR = 1
VERSION_PATCH = 0
VERSION_NUMBER = VERSION_MAJOR * 10000 + VERSION_MINOR * 100 + VERSION_PATCH
VERSION_STRING = "0.1.0"

OK = 0
ERR_INVALID_ARG = -1
ERR_OUT_OF_MEMORY = -2
ERR_NO_DEVICE = -3
ERR_BUILD = -4
ERR_OPENCL = -5
ERR_UNSUPPORTED = -6
ERR_STATE = -7

METHOD_NEIGHBORHOOD_GRID = 1
METHOD_UNIFORM_GRID = 2
METHOD_BRUTE_FORCE = 3

SORT_FULL = 1
SORT_INCREMENTAL = 2

INTEGRATOR_EULER = 1
INTEGRATOR_SYMPLECTIC_EULER = 2
INTEGRATOR_VERLET = 3

SHAPE_SPHERE = 1
SHAPE_BOX = 2

LATTICE_AUTO = 1
LATTICE_CUBIC = 2

PARAM_METHOD = 100
PARAM_NG_RADIUS = 101
PARAM_SORT = 102
PARAM_SORT_PASSES = 103
PARAM_INTEGRATOR = 104
PARAM_SHAPE = 105
PARAM_SPECIALIZE = 106
PARAM_WALLS = 107
PARAM_TIMINGS = 108
PARAM_LATTICE = 109
PARAM_TIME_STEP = 200
PARAM_PARTICLE_RADIUS = 201
PARAM_SPRING = 202
PARAM_DAMPING = 203
PARAM_SHEAR = 204
PARAM_ATTRACTION = 205
PARAM_BOUNDARY_DAMPING = 206
PARAM_GLOBAL_DAMPING = 207
PARAM_GRAVITY_X = 208
PARAM_GRAVITY_Y = 209
PARAM_GRAVITY_Z = 210
PARAM_BOX_MIN = 211
PARAM_BOX_MAX = 212
PARAM_COLLIDER_X = 213
PARAM_COLLIDER_Y = 214
PARAM_COLLIDER_Z = 215
PARAM_COLLIDER_RADIUS = 216
PARAM_MAX_SPEED = 217
PARAM_RECALL_TARGET = 218

SCENE_PAPER = 1
SCENE_RANDOM = 2
SCENE_CLUSTERED = 3
SCENE_DAM = 4

PHASE_ORGANIZE = 1
PHASE_GATHER = 2
PHASE_INTEGRATE = 3
PHASE_TOTAL = 4
PHASE_RECALL_ESTIMATE = 5

METRIC_CONTACT_RECALL = 1
METRIC_FORCE_ERROR = 2
METRIC_KINETIC_ENERGY = 3
METRIC_TOTAL_ENERGY = 4
METRIC_MAX_PENETRATION = 5
METRIC_ESCAPED = 6
METRIC_NONFINITE = 7
METRIC_RECALL_ESTIMATE = 8
METRIC_FALLBACK_STEPS = 9

MAX_PARTICLES = 16777216

#: Every header constant: "NGRID_NAME" -> value (the module attribute is NAME).
CONSTANTS = {
    "NGRID_" + _name: _value
    for _name, _value in list(globals().items())
    if _name not in _NAMES_BEFORE_CONSTANTS and _name != "_NAMES_BEFORE_CONSTANTS"
}
del _NAMES_BEFORE_CONSTANTS

__version__ = VERSION_STRING

# Integer parameters whose values are named by a group (sim.method = "UNIFORM_GRID").
_VALUE_GROUPS = {
    PARAM_METHOD: "METHOD",
    PARAM_SORT: "SORT",
    PARAM_INTEGRATOR: "INTEGRATOR",
    PARAM_SHAPE: "SHAPE",
    PARAM_LATTICE: "LATTICE",
}


_MEMBERS = {}


def _members(group):
    """{"NAME": value} of one enum group: "SCENE" -> {"PAPER": 1, ...}."""
    if group not in _MEMBERS:
        prefix = "NGRID_" + group + "_"
        _MEMBERS[group] = {
            key[len(prefix):]: value for key, value in CONSTANTS.items() if key.startswith(prefix)
        }
    return _MEMBERS[group]


_PARAMS = _members("PARAM")
_PARAM_NAMES = {value: name for name, value in _PARAMS.items()}


def _is_int_param(param):
    """Integer parameters are 1xx, float ones 2xx (the header's rule)."""
    return 100 <= param < 200


def param_names():
    """The names of every parameter ("METHOD", "TIME_STEP", ...), by value."""
    return [name for name, _ in sorted(_PARAMS.items(), key=lambda kv: kv[1])]


# ---- Errors ---------------------------------------------------------------


class NgridError(RuntimeError):
    """A library call failed: ``status`` is the NGRID_ERR_* value, ``message``
    the library's detailed message, ``function`` the C function that failed."""

    def __init__(self, status, message, function=None):
        self.status = int(status)
        self.message = str(message)
        self.function = function
        where = function + ": " if function else ""
        super().__init__(
            "%s%s (%d): %s" % (where, _status_text(self.status), self.status, self.message)
        )

    @property
    def status_name(self):
        """"ERR_INVALID_ARG" and so on; "" for an unknown status."""
        for key, value in CONSTANTS.items():
            if key.startswith("NGRID_ERR_") and value == self.status:
                return key[len("NGRID_"):]
        return ""


def _status_text(status):
    try:
        return status_string(status)
    except Exception:  # the library could not be loaded
        return "status"


# ---- Loading the library --------------------------------------------------

_LIB = None
_LIB_PATH = None

_HERE = os.path.dirname(os.path.abspath(__file__))
_REPO = os.path.dirname(os.path.dirname(_HERE))


def _candidates():
    env = os.environ.get("NGRID_LIBRARY")
    if env:
        # A relative path means this directory, not the loader's search path.
        return [os.path.abspath(env) if os.path.exists(env) else env]
    out = []
    for folder in (_HERE, os.path.join(_REPO, "build")):
        names = glob.glob(os.path.join(folder, "libngrid.so*"))
        # The SONAME first, then the plain name, then any versioned file.
        names.sort(key=lambda p: (not p.endswith(".so.0"), not p.endswith(".so"), p))
        out.extend(names)
    found = ctypes.util.find_library("ngrid")
    out.append(found or "libngrid.so.0")
    return out


def _declare(lib):
    """Prototypes of every exported function."""
    c_int, c_char_p, c_size_t = ctypes.c_int, ctypes.c_char_p, ctypes.c_size_t
    c_u32, c_u64, c_i64, c_double = ctypes.c_uint32, ctypes.c_uint64, ctypes.c_int64, ctypes.c_double
    ctx_p, sim_p = ctypes.POINTER(_CContext), ctypes.POINTER(_CSim)
    f32_p, u32_p = ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_uint32)
    dbl_p, i64_p = ctypes.POINTER(c_double), ctypes.POINTER(c_i64)
    table = {
        "ngrid_version_number": (c_int, []),
        "ngrid_version_string": (c_char_p, []),
        "ngrid_status_string": (c_char_p, [c_int]),
        "ngrid_device_count": (c_int, []),
        "ngrid_device_name": (c_int, [c_int, ctypes.c_char_p, c_size_t]),
        "ngrid_context_create": (c_int, [c_char_p, ctypes.POINTER(ctx_p)]),
        "ngrid_context_destroy": (None, [ctx_p]),
        "ngrid_context_device_name": (c_char_p, [ctx_p]),
        "ngrid_context_errmsg": (c_char_p, [ctx_p]),
        "ngrid_sim_create": (c_int, [ctx_p, c_u32, c_u32, ctypes.POINTER(sim_p)]),
        "ngrid_sim_destroy": (None, [sim_p]),
        "ngrid_sim_set_param_i": (c_int, [sim_p, c_int, c_i64]),
        "ngrid_sim_set_param_f": (c_int, [sim_p, c_int, c_double]),
        "ngrid_sim_get_param_i": (c_int, [sim_p, c_int, i64_p]),
        "ngrid_sim_get_param_f": (c_int, [sim_p, c_int, dbl_p]),
        "ngrid_param_bounds": (c_int, [c_int, dbl_p, dbl_p]),
        "ngrid_sim_load_scene": (c_int, [sim_p, c_int, c_u64]),
        "ngrid_sim_write_state": (c_int, [sim_p, f32_p, f32_p, c_size_t]),
        "ngrid_sim_read_state": (c_int, [sim_p, f32_p, f32_p, c_size_t]),
        "ngrid_sim_step": (c_int, [sim_p, c_u32]),
        "ngrid_sim_finish": (c_int, [sim_p]),
        "ngrid_sim_read_contact_counts": (c_int, [sim_p, u32_p, c_size_t]),
        "ngrid_sim_phase_ms": (c_int, [sim_p, c_int, dbl_p]),
        "ngrid_sim_measure": (c_int, [sim_p, c_int, dbl_p]),
        "ngrid_sim_lattice_shape": (c_int, [sim_p, u32_p]),
    }
    for name, (restype, argtypes) in table.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes
    return lib


class _CContext(ctypes.Structure):
    """struct ngrid_context (opaque)."""


class _CSim(ctypes.Structure):
    """struct ngrid_sim (opaque)."""


def load_library(path=None):
    """Loads libngrid (from ``path``, else the search order in the module
    doc) and returns the ctypes handle. Called on first use; calling it again
    with a path switches library only before any object exists."""
    global _LIB, _LIB_PATH
    if path is None and _LIB is not None:
        return _LIB
    tried = []
    for candidate in [path] if path else _candidates():
        try:
            lib = ctypes.CDLL(candidate)
        except OSError as exc:
            tried.append("%s (%s)" % (candidate, exc))
            continue
        try:
            _declare(lib)
        except AttributeError as exc:
            tried.append("%s (not libngrid: %s)" % (candidate, exc))
            continue
        _LIB, _LIB_PATH = lib, candidate
        return lib
    raise OSError(
        "ngrid: cannot load libngrid; set NGRID_LIBRARY to its path or build it "
        "into build/. Tried: " + "; ".join(tried)
    )


def library_path():
    """The path (or name) the library was loaded from."""
    _lib()
    return _LIB_PATH


def _lib():
    # Every call into C goes through here (the tests count on it).
    return _LIB if _LIB is not None else load_library()


def _text(raw):
    return raw.decode("utf-8", "replace") if raw else ""


# ---- Argument checks (all before any C call) -----------------------------


def _c_int_range(value, lo, hi, what):
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError("%s must be an integer, not %s" % (what, type(value).__name__)) from None
    if not lo <= v <= hi:
        raise ValueError("%s = %d does not fit the C type (range [%d, %d])" % (what, v, lo, hi))
    return v


def _int32(value, what):
    return _c_int_range(value, -(2**31), 2**31 - 1, what)


def _uint32(value, what):
    return _c_int_range(value, 0, 2**32 - 1, what)


def _uint64(value, what):
    return _c_int_range(value, 0, 2**64 - 1, what)


def _int64(value, what):
    return _c_int_range(value, -(2**63), 2**63 - 1, what)


def _enum(value, group, what):
    """An enum value from its int or its name ("PAPER", "SCENE_PAPER",
    "NGRID_SCENE_PAPER", any case)."""
    if isinstance(value, str):
        name = value.upper()
        members = _members(group)
        for prefix in ("NGRID_", group + "_"):
            if name.startswith(prefix) and name not in members:
                name = name[len(prefix):]
        if name not in members:
            raise ValueError(
                "unknown %s %r; known: %s" % (what, value, ", ".join(sorted(members)))
            )
        return members[name]
    return _int32(value, what)


def _check_array(arr, shape, dtype, what, writable=False):
    """Returns arr itself when its layout can go to C as is; a C-contiguous
    copy for a strided read-only input; raises ValueError otherwise."""
    if not isinstance(arr, np.ndarray):
        raise ValueError(
            "%s must be a numpy array of dtype %s and shape %s, not %s (use np.asarray(x, "
            "dtype=np.%s))" % (what, np.dtype(dtype).name, shape, type(arr).__name__,
                               np.dtype(dtype).name)
        )
    if arr.dtype != np.dtype(dtype):
        raise ValueError(
            "%s has dtype %s; it must be %s (native byte order)"
            % (what, arr.dtype.str, np.dtype(dtype).name)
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


def _ptr(arr, ctype):
    return None if arr is None else arr.ctypes.data_as(ctypes.POINTER(ctype))


# ---- Module-level functions -----------------------------------------------


def version_number():
    """The version the library was built as: major*10000 + minor*100 + patch."""
    return _lib().ngrid_version_number()


def version_string():
    """The library's version, e.g. "0.1.0"."""
    return _text(_lib().ngrid_version_string())


def status_string(status):
    """Static text for any status value."""
    status = _int32(status, "status")
    return _text(_lib().ngrid_status_string(status))


def device_count():
    """Number of OpenCL devices over all platforms (0 when there are none)."""
    return _lib().ngrid_device_count()


def device_name(index):
    """"platform / device" of device ``index`` (0..device_count()-1)."""
    index = _int32(index, "index")
    buf = ctypes.create_string_buffer(1024)
    status = _lib().ngrid_device_name(index, buf, len(buf))
    if status != OK:
        raise NgridError(
            status, "no device %d (there are %d)" % (index, device_count()), "ngrid_device_name"
        )
    return _text(buf.value)


def devices():
    """Every device's "platform / device" text, in index order."""
    return [device_name(i) for i in range(device_count())]


def _param_value(param):
    """A parameter's value from its int or name ("TIME_STEP", "time_step")."""
    return _enum(param, "PARAM", "parameter")


def param_bounds(param):
    """(lo, hi): the closed range parameter ``param`` (name or value) accepts."""
    param = _param_value(param)
    lo, hi = ctypes.c_double(), ctypes.c_double()
    status = _lib().ngrid_param_bounds(param, ctypes.byref(lo), ctypes.byref(hi))
    if status != OK:
        raise NgridError(status, "unknown parameter %d" % param, "ngrid_param_bounds")
    return lo.value, hi.value


# ---- Context --------------------------------------------------------------


class Context:
    """An OpenCL device with its queue and program cache (ngrid_context).

    ``device``: None or "" (the NGRID_DEVICE environment variable, else the
    first GPU, else the first device), an index (int or "1") or a
    case-insensitive part of the platform or device name ("pthread").
    Close it with close() or a ``with`` block; closing it closes its sims.
    """

    def __init__(self, device=None):
        if device is None:
            spec = None
        elif isinstance(device, str):
            spec = device.encode("utf-8")
        else:
            spec = str(_int32(device, "device index")).encode("ascii")
        self._handle = None
        self._sims = weakref.WeakSet()
        lib = _lib()
        handle = ctypes.POINTER(_CContext)()
        status = lib.ngrid_context_create(spec, ctypes.byref(handle))
        if status != OK:
            message = _text(lib.ngrid_context_errmsg(handle)) if handle else ""
            lib.ngrid_context_destroy(handle)
            raise NgridError(status, message or _status_text(status), "ngrid_context_create")
        self._handle = handle

    def _live(self):
        if self._handle is None:
            raise ValueError("the ngrid context is closed")
        return self._handle

    def _raise(self, status, function):
        message = _text(_lib().ngrid_context_errmsg(self._handle)) if self._handle else ""
        raise NgridError(status, message or _status_text(status), function)

    @property
    def closed(self):
        return self._handle is None

    @property
    def device_name(self):
        """"platform / device" of the context's device."""
        handle = self._live()
        return _text(_lib().ngrid_context_device_name(handle))

    @property
    def errmsg(self):
        """The last detailed message left on this context or its sims."""
        handle = self._live()
        return _text(_lib().ngrid_context_errmsg(handle))

    def simulation(self, particle_count, dims=3):
        """A new Simulation on this context."""
        return Simulation(self, particle_count, dims)

    def close(self):
        """Destroys the context after its live sims. Safe to call twice."""
        if self._handle is None:
            return
        for sim in list(self._sims):
            sim.close()
        handle, self._handle = self._handle, None
        _lib().ngrid_context_destroy(handle)

    def __enter__(self):
        self._live()
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __repr__(self):
        if self._handle is None:
            return "<ngrid.Context closed>"
        return "<ngrid.Context %r>" % self.device_name


# ---- Simulation -----------------------------------------------------------


class Simulation:
    """A particle simulation (ngrid_sim) of ``particle_count`` particles in
    ``dims`` (2 or 3) dimensions on ``context``.

    Parameters are properties named after NGRID_PARAM_* in lower case
    (``sim.time_step``, ``sim.method``), or ``set(name, value)`` /
    ``get(name)`` with the name or the value. Integer parameters with named
    values also take the name: ``sim.method = "UNIFORM_GRID"``.
    """

    def __init__(self, context, particle_count, dims=3):
        if not isinstance(context, Context):
            raise TypeError("context must be an ngrid.Context")
        particle_count = _uint32(particle_count, "particle_count")
        dims = _uint32(dims, "dims")
        self._handle = None
        self._context = context
        ctx = context._live()
        handle = ctypes.POINTER(_CSim)()
        status = _lib().ngrid_sim_create(ctx, particle_count, dims, ctypes.byref(handle))
        if status != OK:
            context._raise(status, "ngrid_sim_create")
        self._handle = handle
        self._count = particle_count
        self._dims = dims
        context._sims.add(self)

    # -- lifetime --

    def _live(self):
        if self._handle is None:
            raise ValueError("the ngrid simulation is closed")
        return self._handle

    def _check(self, status, function):
        if status != OK:
            self._context._raise(status, function)

    @property
    def closed(self):
        return self._handle is None

    def close(self):
        """Destroys the simulation. Safe to call twice."""
        if self._handle is None:
            return
        handle, self._handle = self._handle, None
        self._context._sims.discard(self)
        _lib().ngrid_sim_destroy(handle)

    def __enter__(self):
        self._live()
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __repr__(self):
        state = " closed" if self._handle is None else ""
        return "<ngrid.Simulation %d particles, %dD%s>" % (self._count, self._dims, state)

    # -- shape --

    @property
    def context(self):
        return self._context

    @property
    def particle_count(self):
        return self._count

    @property
    def dims(self):
        return self._dims

    @property
    def state_shape(self):
        """(particle_count, dims): the shape of the state arrays. (``shape``
        is the particle shape parameter, NGRID_PARAM_SHAPE.)"""
        return (self._count, self._dims)

    # -- parameters --

    def set_param_i(self, param, value):
        """ngrid_sim_set_param_i: sets an integer parameter (name or value)."""
        param = _param_value(param)
        value = _int64(value, "value")
        handle = self._live()
        self._check(_lib().ngrid_sim_set_param_i(handle, param, value), "ngrid_sim_set_param_i")

    def set_param_f(self, param, value):
        """ngrid_sim_set_param_f: sets a float parameter (name or value)."""
        param = _param_value(param)
        if not isinstance(value, numbers.Real):
            raise TypeError("value must be a real number, not %s" % type(value).__name__)
        handle = self._live()
        self._check(
            _lib().ngrid_sim_set_param_f(handle, param, float(value)), "ngrid_sim_set_param_f"
        )

    def get_param_i(self, param):
        """ngrid_sim_get_param_i: an integer parameter's value."""
        param = _param_value(param)
        handle = self._live()
        out = ctypes.c_int64()
        self._check(
            _lib().ngrid_sim_get_param_i(handle, param, ctypes.byref(out)), "ngrid_sim_get_param_i"
        )
        return out.value

    def get_param_f(self, param):
        """ngrid_sim_get_param_f: a float parameter's value."""
        param = _param_value(param)
        handle = self._live()
        out = ctypes.c_double()
        self._check(
            _lib().ngrid_sim_get_param_f(handle, param, ctypes.byref(out)), "ngrid_sim_get_param_f"
        )
        return out.value

    def set(self, param, value):
        """Sets a parameter by name or value; the kind (integer for 1xx,
        float for 2xx) follows from the parameter. Integer parameters with
        named values take the name too ("UNIFORM_GRID")."""
        param = _param_value(param)
        if _is_int_param(param):
            if isinstance(value, str) and param in _VALUE_GROUPS:
                value = _enum(value, _VALUE_GROUPS[param], _PARAM_NAMES[param].lower())
            elif isinstance(value, float):
                if not value.is_integer():
                    raise ValueError("%s takes an integer, not %r" % (_PARAM_NAMES[param], value))
                value = int(value)
            self.set_param_i(param, value)
        else:
            self.set_param_f(param, value)

    def get(self, param):
        """A parameter's value by name or value (int or float by its kind)."""
        param = _param_value(param)
        return self.get_param_i(param) if _is_int_param(param) else self.get_param_f(param)

    def params(self):
        """{"NAME": value} of every parameter."""
        return {name: self.get(value) for name, value in sorted(_PARAMS.items(), key=lambda kv: kv[1])}

    # -- state --

    def load_scene(self, scene, seed=0):
        """Replaces the state with scene NGRID_SCENE_* (name or value) from seed."""
        scene = _enum(scene, "SCENE", "scene")
        seed = _uint64(seed, "seed")
        handle = self._live()
        self._check(_lib().ngrid_sim_load_scene(handle, scene, seed), "ngrid_sim_load_scene")

    def write_state(self, pos, vel=None):
        """Replaces positions (and velocities; None sets them to zero).
        float32 arrays of shape (particle_count, dims); a C-contiguous one
        goes to the library without a copy. NaN/Inf raise NgridError with
        the state unchanged."""
        pos = _check_array(pos, self.state_shape, np.float32, "pos")
        if vel is not None:
            vel = _check_array(vel, self.state_shape, np.float32, "vel")
        handle = self._live()
        f = ctypes.c_float
        self._check(
            _lib().ngrid_sim_write_state(handle, _ptr(pos, f), _ptr(vel, f), self._count),
            "ngrid_sim_write_state",
        )

    def read_state(self, pos=None, vel=None, velocities=True):
        """Returns (pos, vel): float32 arrays of shape (particle_count, dims)
        in particle id order. Arrays passed in are filled in place (no copy)
        and returned; otherwise new ones are made. With velocities=False (and
        no vel array) the velocities are skipped and vel is None."""
        if pos is None:
            pos = np.empty(self.state_shape, np.float32)
        else:
            pos = _check_array(pos, self.state_shape, np.float32, "pos", writable=True)
        if vel is not None:
            vel = _check_array(vel, self.state_shape, np.float32, "vel", writable=True)
        elif velocities:
            vel = np.empty(self.state_shape, np.float32)
        if vel is not None and np.may_share_memory(pos, vel):
            raise ValueError("pos and vel must not overlap")
        handle = self._live()
        f = ctypes.c_float
        self._check(
            _lib().ngrid_sim_read_state(handle, _ptr(pos, f), _ptr(vel, f), self._count),
            "ngrid_sim_read_state",
        )
        return pos, vel

    @property
    def positions(self):
        """A new (particle_count, dims) float32 array of the positions."""
        return self.read_state(velocities=False)[0]

    @property
    def velocities(self):
        """A new (particle_count, dims) float32 array of the velocities."""
        return self.read_state()[1]

    # -- stepping --

    def step(self, steps=1):
        """Queues ``steps`` steps (no host synchronisation)."""
        steps = _uint32(steps, "steps")
        handle = self._live()
        self._check(_lib().ngrid_sim_step(handle, steps), "ngrid_sim_step")

    def finish(self):
        """Waits until every queued step has finished."""
        handle = self._live()
        self._check(_lib().ngrid_sim_finish(handle), "ngrid_sim_finish")

    # -- results --

    def read_contact_counts(self, out=None):
        """Per particle (id order), the contacts the last step found: a uint32
        array of shape (particle_count,), ``out`` filled in place if given."""
        shape = (self._count,)
        if out is None:
            out = np.empty(shape, np.uint32)
        else:
            out = _check_array(out, shape, np.uint32, "out", writable=True)
        handle = self._live()
        self._check(
            _lib().ngrid_sim_read_contact_counts(handle, _ptr(out, ctypes.c_uint32), self._count),
            "ngrid_sim_read_contact_counts",
        )
        return out

    def phase_ms(self, phase="TOTAL"):
        """Device milliseconds of phase NGRID_PHASE_* (name or value) in the
        last step. NgridError(ERR_STATE) before the first step."""
        phase = _enum(phase, "PHASE", "phase")
        handle = self._live()
        out = ctypes.c_double()
        self._check(_lib().ngrid_sim_phase_ms(handle, phase, ctypes.byref(out)), "ngrid_sim_phase_ms")
        return out.value

    def measure(self, metric):
        """Metric NGRID_METRIC_* (name or value) on the current state."""
        metric = _enum(metric, "METRIC", "metric")
        handle = self._live()
        out = ctypes.c_double()
        self._check(_lib().ngrid_sim_measure(handle, metric, ctypes.byref(out)), "ngrid_sim_measure")
        return out.value

    def lattice_shape(self):
        """The neighborhood grid's lattice in use: (x, y, z) cells per axis
        (z is 1 in 2D)."""
        handle = self._live()
        out = (ctypes.c_uint32 * 3)()
        self._check(_lib().ngrid_sim_lattice_shape(handle, out), "ngrid_sim_lattice_shape")
        return tuple(int(v) for v in out)


def _param_property(name, value):
    def fget(self):
        return self.get(value)

    def fset(self, v):
        self.set(value, v)

    kind = "integer" if _is_int_param(value) else "float"
    doc = "NGRID_PARAM_%s (%s); see ngrid.h for its meaning and bounds." % (name, kind)
    return property(fget, fset, doc=doc)


for _name, _value in _PARAMS.items():
    # Never shadow a method; tests/test_ffi.py checks every parameter has one.
    if not hasattr(Simulation, _name.lower()):
        setattr(Simulation, _name.lower(), _param_property(_name, _value))
del _name, _value
