"""Simulation: a particle simulation on a context (ngrid_sim), and its run loop."""

from __future__ import annotations

import ctypes
import numbers
from typing import (
    TYPE_CHECKING,
    Any,
    Dict,
    Iterable,
    Iterator,
    NamedTuple,
    Optional,
    Tuple,
    Union,
    overload,
)

import numpy as np

from . import _checks, _loader
from ._api import param_names, param_value
from ._checks import members, name_of
from ._constants import OK
from ._context import Context

if TYPE_CHECKING:
    import numpy.typing as npt

    FloatArray = npt.NDArray[np.float32]
    UIntArray = npt.NDArray[np.uint32]
else:
    FloatArray = np.ndarray
    UIntArray = np.ndarray

# Integer parameters whose values have names (sim.method = "UNIFORM_GRID").
_VALUE_GROUPS = {"METHOD": "METHOD", "SORT": "SORT", "INTEGRATOR": "INTEGRATOR",
                 "SHAPE": "SHAPE", "LATTICE": "LATTICE"}


def is_int_param(param: int) -> bool:
    """Integer parameters are 1xx, float ones 2xx (the header's rule)."""
    return 100 <= param < 200


class Frame(NamedTuple):
    """One state of :meth:`Simulation.run`: unpacks as
    ``(step, positions, velocities, metrics)``.

    ``step``: steps taken since the run began; ``positions`` and
    ``velocities``: float32 arrays of shape (particle_count, dims) in particle
    id order (``velocities`` is None with ``velocities=False``); ``metrics``:
    ``{"RECALL_ESTIMATE": value, ...}`` of the metrics asked for, measured on
    this state.
    """

    step: int
    positions: FloatArray
    velocities: Optional[FloatArray]
    metrics: Dict[str, float]


class _Param:
    """A parameter as a property (``sim.time_step``)."""

    def __init__(self, name: str, doc: str) -> None:
        self.param_name = name
        self.__doc__ = "NGRID_PARAM_%s: %s" % (name, doc)


class _IntParam(_Param):
    """An integer parameter (set_param_i / get_param_i)."""

    @overload
    def __get__(self, obj: None, owner: Any = None) -> "_IntParam": ...

    @overload
    def __get__(self, obj: "Simulation", owner: Any = None) -> int: ...

    def __get__(self, obj: Optional["Simulation"], owner: Any = None) -> Any:
        if obj is None:
            return self
        return obj.get_param_i(self.param_name)

    def __set__(self, obj: "Simulation", value: Union[int, str]) -> None:
        obj.set(self.param_name, value)


class _FloatParam(_Param):
    """A float parameter (set_param_f / get_param_f)."""

    @overload
    def __get__(self, obj: None, owner: Any = None) -> "_FloatParam": ...

    @overload
    def __get__(self, obj: "Simulation", owner: Any = None) -> float: ...

    def __get__(self, obj: Optional["Simulation"], owner: Any = None) -> Any:
        if obj is None:
            return self
        return obj.get_param_f(self.param_name)

    def __set__(self, obj: "Simulation", value: float) -> None:
        obj.set(self.param_name, value)


class Simulation:
    """A particle simulation (ngrid_sim) of ``particle_count`` particles in
    ``dims`` (2 or 3) dimensions on ``context``, with every parameter at its
    default and the PAPER scene of seed 0 loaded.

    Parameters are properties named after ``NGRID_PARAM_*`` in lower case
    (``sim.time_step = 0.25``, ``sim.method = "UNIFORM_GRID"``), or
    :meth:`set` / :meth:`get` with the name or the value. Arrays in and out
    are numpy float32 of shape ``(particle_count, dims)``, C order, particle
    id order; a failing call raises :class:`ngrid.NgridError` with the
    library's message. Close it with :meth:`close` or a ``with`` block
    (closing its context closes it too).
    """

    def __init__(self, context: Context, particle_count: int, dims: int = 3) -> None:
        if not isinstance(context, Context):
            raise TypeError("context must be an ngrid.Context")
        particle_count = _checks.uint32(particle_count, "particle_count")
        dims = _checks.uint32(dims, "dims")
        self._handle: Any = None
        self._context = context
        ctx = context._live()
        handle = _loader.SIM_P()
        status = _loader.lib().ngrid_sim_create(ctx, particle_count, dims, ctypes.byref(handle))
        if status != OK:
            context._raise(status, "ngrid_sim_create")
        self._handle = handle
        self._count = particle_count
        self._dims = dims
        context._sims.add(self)

    # -- lifetime --

    def _live(self) -> Any:
        if self._handle is None:
            raise ValueError("the ngrid simulation is closed")
        return self._handle

    def _check(self, status: int, function: str) -> None:
        if status != OK:
            self._context._raise(status, function)

    @property
    def closed(self) -> bool:
        """True once :meth:`close` has run (or its context closed)."""
        return self._handle is None

    def close(self) -> None:
        """Destroys the simulation. Safe to call twice."""
        if self._handle is None:
            return
        handle, self._handle = self._handle, None
        self._context._sims.discard(self)
        _loader.lib().ngrid_sim_destroy(handle)

    def __enter__(self) -> "Simulation":
        self._live()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass

    def __repr__(self) -> str:
        state = " closed" if self._handle is None else ""
        return "<ngrid.Simulation %d particles, %dD%s>" % (self._count, self._dims, state)

    # -- shape --

    @property
    def context(self) -> Context:
        """The :class:`ngrid.Context` this simulation runs on."""
        return self._context

    @property
    def particle_count(self) -> int:
        """The number of particles."""
        return self._count

    @property
    def dims(self) -> int:
        """2 or 3."""
        return self._dims

    @property
    def state_shape(self) -> Tuple[int, int]:
        """``(particle_count, dims)``: the shape of the state arrays. (``shape``
        is the particle shape parameter, NGRID_PARAM_SHAPE.)"""
        return (self._count, self._dims)

    # -- parameters --

    def set_param_i(self, param: Union[int, str], value: int) -> None:
        """ngrid_sim_set_param_i: sets an integer parameter (name or value).
        NgridError(ERR_INVALID_ARG) out of bounds or for a float parameter."""
        param = param_value(param)
        value = _checks.int64(value, "value")
        handle = self._live()
        self._check(_loader.lib().ngrid_sim_set_param_i(handle, param, value),
                    "ngrid_sim_set_param_i")

    def set_param_f(self, param: Union[int, str], value: float) -> None:
        """ngrid_sim_set_param_f: sets a float parameter (name or value).
        NgridError(ERR_INVALID_ARG) out of bounds, for NaN or for an integer
        parameter."""
        param = param_value(param)
        if not isinstance(value, numbers.Real):
            raise TypeError("value must be a real number, not %s" % type(value).__name__)
        handle = self._live()
        self._check(_loader.lib().ngrid_sim_set_param_f(handle, param, float(value)),
                    "ngrid_sim_set_param_f")

    def get_param_i(self, param: Union[int, str]) -> int:
        """ngrid_sim_get_param_i: an integer parameter's value."""
        param = param_value(param)
        handle = self._live()
        out = ctypes.c_int64()
        self._check(_loader.lib().ngrid_sim_get_param_i(handle, param, ctypes.byref(out)),
                    "ngrid_sim_get_param_i")
        return int(out.value)

    def get_param_f(self, param: Union[int, str]) -> float:
        """ngrid_sim_get_param_f: a float parameter's value."""
        param = param_value(param)
        handle = self._live()
        out = ctypes.c_double()
        self._check(_loader.lib().ngrid_sim_get_param_f(handle, param, ctypes.byref(out)),
                    "ngrid_sim_get_param_f")
        return float(out.value)

    def set(self, param: Union[int, str], value: Union[int, float, str]) -> None:
        """Sets a parameter by name or value; integer (1xx) or float (2xx)
        follows from the parameter. Integer parameters with named values
        take the name too (``sim.set("METHOD", "UNIFORM_GRID")``)."""
        param = param_value(param)
        name = name_of("PARAM", param)
        if is_int_param(param):
            if isinstance(value, str) and name in _VALUE_GROUPS:
                value = _checks.enum(value, _VALUE_GROUPS[name], name.lower())
            elif isinstance(value, float):
                if not value.is_integer():
                    raise ValueError("%s takes an integer, not %r" % (name, value))
                value = int(value)
            self.set_param_i(param, value)  # type: ignore[arg-type]
        else:
            self.set_param_f(param, value)  # type: ignore[arg-type]

    def get(self, param: Union[int, str]) -> Union[int, float]:
        """A parameter's value by name or value (int or float by its kind)."""
        param = param_value(param)
        return self.get_param_i(param) if is_int_param(param) else self.get_param_f(param)

    def params(self) -> Dict[str, Union[int, float]]:
        """``{"NAME": value}`` of every parameter."""
        return {name: self.get(name) for name in param_names()}

    method = _IntParam("METHOD", "NEIGHBORHOOD_GRID (default), UNIFORM_GRID or BRUTE_FORCE")
    ng_radius = _IntParam("NG_RADIUS", "the window's extended Moore radius r, 1..8 (default 2; "
                          "the recall target moves it)")
    sort = _IntParam("SORT", "FULL (bitonic per axis, every step; default) or INCREMENTAL")
    sort_passes = _IntParam("SORT_PASSES", "odd-even passes per axis per step with SORT_INCREMENTAL")
    integrator = _IntParam("INTEGRATOR", "EULER (default), SYMPLECTIC_EULER, VERLET or POSITION "
                           "(the position-level contact solver)")
    solver_iterations = _IntParam("SOLVER_ITERATIONS", "Jacobi iterations per step of POSITION, "
                                  "1..256")
    max_substeps = _IntParam("MAX_SUBSTEPS", "most substeps POSITION splits a fast step into, "
                             "1..256 (default 16; 1: none)")
    shape = _IntParam("SHAPE", "SPHERE (circle in 2D; default) or BOX (axis-aligned, half-size R)")
    specialize = _IntParam("SPECIALIZE", "1: kernels specialized to the scene's features; 0: "
                           "generic kernels")
    walls = _IntParam("WALLS", "1: the box's walls collide; 0: an open box")
    timings = _IntParam("TIMINGS", "1: keep per-phase device timings for phase_ms; 0: none")
    lattice = _IntParam("LATTICE", "AUTO (shape follows the particles; default) or CUBIC")
    least_cost = _IntParam("LEAST_COST", "with a recall target, 1 (default): the uniform grid "
                           "also runs where it was timed cheaper than the window that meets "
                           "the target; 0: only where no window can (runs repeat bit for bit)")
    time_step = _FloatParam("TIME_STEP", "dt (default 0.5)")
    particle_radius = _FloatParam("PARTICLE_RADIUS", "R (default 1/64 in 3D, 1/512 in 2D)")
    spring = _FloatParam("SPRING", "contact spring (default 0.5)")
    damping = _FloatParam("DAMPING", "contact damping (default 0.02)")
    shear = _FloatParam("SHEAR", "contact shear (default 0.1)")
    attraction = _FloatParam("ATTRACTION", "contact attraction (default 0)")
    boundary_damping = _FloatParam("BOUNDARY_DAMPING", "velocity factor at a wall (default -0.5)")
    global_damping = _FloatParam("GLOBAL_DAMPING", "velocity factor per step (default 1)")
    gravity_x = _FloatParam("GRAVITY_X", "gravity, x (default 0)")
    gravity_y = _FloatParam("GRAVITY_Y", "gravity, y (default -0.0003 in 3D, -1e-7 in 2D)")
    gravity_z = _FloatParam("GRAVITY_Z", "gravity, z (default 0)")
    box_min = _FloatParam("BOX_MIN", "the box's lower bound on every axis (default -1)")
    box_max = _FloatParam("BOX_MAX", "the box's upper bound on every axis (default 1)")
    collider_x = _FloatParam("COLLIDER_X", "the movable sphere's centre, x (default -1.2)")
    collider_y = _FloatParam("COLLIDER_Y", "the movable sphere's centre, y (default -0.8)")
    collider_z = _FloatParam("COLLIDER_Z", "the movable sphere's centre, z (default 0.8)")
    collider_radius = _FloatParam("COLLIDER_RADIUS", "the movable sphere's radius (default 0.2)")
    max_speed = _FloatParam("MAX_SPEED", "speed clamp per step; 0 = off (default)")
    compliance = _FloatParam("COMPLIANCE", "POSITION's contact compliance (XPBD alpha); "
                             "0 = rigid (default)")
    recall_target = _FloatParam("RECALL_TARGET", "the neighborhood grid keeps its estimated "
                                "contact recall at or above this (default 0.99); 0 = fixed "
                                "NG_RADIUS")

    # -- state --

    def load_scene(self, scene: Union[int, str], seed: int = 0) -> None:
        """Replaces the state with scene ``NGRID_SCENE_*`` (name or value:
        ``"PAPER"``, ``"RANDOM"``, ``"CLUSTERED"``, ``"DAM"``) made from
        ``seed`` (the same on every platform)."""
        scene = _checks.enum(scene, "SCENE", "scene")
        seed = _checks.uint64(seed, "seed")
        handle = self._live()
        self._check(_loader.lib().ngrid_sim_load_scene(handle, scene, seed),
                    "ngrid_sim_load_scene")

    def write_state(self, pos: FloatArray, vel: Optional[FloatArray] = None) -> None:
        """Replaces the positions and velocities (None: zero velocity).

        float32 arrays of shape (particle_count, dims); a C-contiguous one
        goes to the library without a copy, a strided one is copied once.
        ValueError for another dtype or shape (before any call into C);
        NaN/Inf raise NgridError(ERR_INVALID_ARG) with the state unchanged.
        """
        pos = _checks.array(pos, self.state_shape, np.float32, "pos")
        if vel is not None:
            vel = _checks.array(vel, self.state_shape, np.float32, "vel")
        handle = self._live()
        f = ctypes.c_float
        self._check(
            _loader.lib().ngrid_sim_write_state(
                handle, _checks.pointer(pos, f), _checks.pointer(vel, f), self._count),
            "ngrid_sim_write_state",
        )

    def read_state(
        self,
        pos: Optional[FloatArray] = None,
        vel: Optional[FloatArray] = None,
        velocities: bool = True,
    ) -> Tuple[FloatArray, Optional[FloatArray]]:
        """Returns ``(pos, vel)``: float32 arrays of shape (particle_count,
        dims) in particle id order, written by the library directly.

        Arrays passed in are filled in place and returned (they must be
        float32, C-contiguous, writable and not overlap: ValueError
        otherwise); new ones are made for the others. With
        ``velocities=False`` (and no ``vel``) velocities are skipped and
        ``vel`` is None.
        """
        if pos is None:
            pos = np.empty(self.state_shape, np.float32)
        else:
            pos = _checks.array(pos, self.state_shape, np.float32, "pos", writable=True)
        if vel is not None:
            vel = _checks.array(vel, self.state_shape, np.float32, "vel", writable=True)
        elif velocities:
            vel = np.empty(self.state_shape, np.float32)
        if vel is not None and np.may_share_memory(pos, vel):
            raise ValueError("pos and vel must not overlap")
        handle = self._live()
        f = ctypes.c_float
        self._check(
            _loader.lib().ngrid_sim_read_state(
                handle, _checks.pointer(pos, f), _checks.pointer(vel, f), self._count),
            "ngrid_sim_read_state",
        )
        return pos, vel

    @property
    def positions(self) -> FloatArray:
        """A new (particle_count, dims) float32 array of the positions."""
        return self.read_state(velocities=False)[0]

    @property
    def velocities(self) -> FloatArray:
        """A new (particle_count, dims) float32 array of the velocities."""
        vel = self.read_state()[1]
        assert vel is not None
        return vel

    # -- stepping --

    def step(self, steps: int = 1) -> None:
        """Queues ``steps`` steps (0 .. 2**32-1) with no host synchronisation."""
        steps = _checks.uint32(steps, "steps")
        handle = self._live()
        self._check(_loader.lib().ngrid_sim_step(handle, steps), "ngrid_sim_step")

    def finish(self) -> None:
        """Waits until every queued step has finished."""
        self._check(_loader.lib().ngrid_sim_finish(self._live()), "ngrid_sim_finish")

    def run(
        self,
        steps: int,
        every: int = 1,
        metrics: Iterable[Union[int, str]] = ("RECALL_ESTIMATE",),
        velocities: bool = True,
        reuse: bool = True,
    ) -> Iterator[Frame]:
        """Steps ``steps`` times, yielding a :class:`Frame` ``(step,
        positions, velocities, metrics)`` after every ``every`` steps and
        after the last one (``step`` counts from the start of this run).

        The states are those that ``step(every)`` and ``read_state()`` give
        (bit for bit where runs repeat: with ``least_cost = 0`` the method
        does not follow timings), and ``metrics`` holds :meth:`measure` of each metric
        asked for (names or values; ``CONTACT_RECALL`` runs an exact search
        at each yield, ``RECALL_ESTIMATE`` costs nothing but gives
        NgridError(ERR_STATE) before the library's first recall check).

        With ``reuse=True`` (the default) nothing is allocated or copied per
        yield: ``positions`` and ``velocities`` are read-only views of two
        arrays the library fills in place, so each frame's arrays change at
        the next one (keep one with ``.copy()``). ``reuse=False`` gives new,
        writable arrays each time. Arguments are checked at the call, before
        any step (ValueError, TypeError).
        """
        steps = _checks.uint32(steps, "steps")
        every = _checks.uint32(every, "every")
        if every < 1:
            raise ValueError("every must be at least 1, not %d" % every)
        wanted = [_checks.enum(m, "METRIC", "metric") for m in metrics]
        names = [name_of("METRIC", m) for m in wanted]
        self._live()
        return self._run(steps, every, list(zip(names, wanted)), velocities, reuse)

    def _run(self, steps: int, every: int, metrics: Any, velocities: bool,
             reuse: bool) -> Iterator[Frame]:
        pos_buf = np.empty(self.state_shape, np.float32) if reuse else None
        vel_buf = np.empty(self.state_shape, np.float32) if reuse and velocities else None
        pos_view, vel_view = _read_only(pos_buf), _read_only(vel_buf)
        done = 0
        while done < steps:
            count = min(every, steps - done)
            self.step(count)
            done += count
            if reuse:
                self.read_state(pos_buf, vel_buf, velocities=False)
                pos, vel = pos_view, vel_view
            else:
                pos, vel = self.read_state(velocities=velocities)
            values = {name: self.measure(metric) for name, metric in metrics}
            assert pos is not None
            yield Frame(done, pos, vel, values)

    # -- results --

    def read_contact_counts(self, out: Optional[UIntArray] = None) -> UIntArray:
        """Per particle (id order), the contacts the last step's gather
        found: a uint32 array of shape (particle_count,), ``out`` filled in
        place if given. Summed, twice the contact pairs; zero before the
        first step."""
        shape = (self._count,)
        if out is None:
            out = np.empty(shape, np.uint32)
        else:
            out = _checks.array(out, shape, np.uint32, "out", writable=True)
        handle = self._live()
        self._check(
            _loader.lib().ngrid_sim_read_contact_counts(
                handle, _checks.pointer(out, ctypes.c_uint32), self._count),
            "ngrid_sim_read_contact_counts",
        )
        return out

    def phase_ms(self, phase: Union[int, str] = "TOTAL") -> float:
        """Device milliseconds of phase ``NGRID_PHASE_*`` (name or value) in
        the last step; waits for it. NgridError(ERR_STATE) before the first
        step or with ``timings = 0``."""
        phase = _checks.enum(phase, "PHASE", "phase")
        handle = self._live()
        out = ctypes.c_double()
        self._check(_loader.lib().ngrid_sim_phase_ms(handle, phase, ctypes.byref(out)),
                    "ngrid_sim_phase_ms")
        return float(out.value)

    def measure(self, metric: Union[int, str]) -> float:
        """Metric ``NGRID_METRIC_*`` (name or value) on the current state;
        never changes the state (``CONTACT_RECALL`` and ``FORCE_ERROR`` run an
        exact search)."""
        metric = _checks.enum(metric, "METRIC", "metric")
        handle = self._live()
        out = ctypes.c_double()
        self._check(_loader.lib().ngrid_sim_measure(handle, metric, ctypes.byref(out)),
                    "ngrid_sim_measure")
        return float(out.value)

    def lattice_shape(self) -> Tuple[int, int, int]:
        """The neighborhood grid's lattice in use: (x, y, z) cells per axis
        (z is 1 in 2D)."""
        out = (ctypes.c_uint32 * 3)()
        self._check(_loader.lib().ngrid_sim_lattice_shape(self._live(), out),
                    "ngrid_sim_lattice_shape")
        return (int(out[0]), int(out[1]), int(out[2]))

    def window_radius(self) -> Tuple[int, int, int]:
        """The neighborhood grid's window in use: its radius in cells along
        each lattice axis, (x, y, z) (z is 0 in 2D)."""
        out = (ctypes.c_uint32 * 3)()
        self._check(_loader.lib().ngrid_sim_window_radius(self._live(), out),
                    "ngrid_sim_window_radius")
        return (int(out[0]), int(out[1]), int(out[2]))


def _read_only(buf: Optional[np.ndarray]) -> Optional[np.ndarray]:
    if buf is None:
        return None
    view = buf.view()
    view.flags.writeable = False
    return view


# A parameter the header gained before a property was written here still
# gets one (generic text); tests/python/test_params.py checks them all.
for _name, _value in members("PARAM").items():
    if not hasattr(Simulation, _name.lower()):
        _cls = _IntParam if is_int_param(_value) else _FloatParam
        setattr(Simulation, _name.lower(), _cls(_name, "see include/ngrid/ngrid.h"))
