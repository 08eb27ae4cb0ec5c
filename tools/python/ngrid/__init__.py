"""ngrid: real-time particle simulation on the neighborhood grid, from Python.

A ctypes + numpy binding of libngrid (include/ngrid/ngrid.h), no compiled
extension: ``pip install .`` puts the library inside this package. ::

    import ngrid
    with ngrid.Context() as ctx, ctx.simulation(65536, 3) as sim:
        sim.load_scene("PAPER", seed=1)
        for step, pos, vel, metrics in sim.run(100, every=10):
            print(step, metrics["RECALL_ESTIMATE"])

Arrays: positions and velocities are numpy float32 arrays of shape
(particle_count, dims), C order, particle id order. Arrays of that layout go
to and from the library without a copy (``read_state(pos, vel)`` fills the
caller's arrays); another dtype, shape or length raises ValueError before
any call into C, and a strided float32 input is copied once.

Errors: a failing library call raises :class:`NgridError` with ``status``
(an ``NGRID_ERR_*`` value) and ``message`` (the library's own message).

The library: ``NGRID_LIBRARY`` (a path) if set, else the one inside this
package, else the source tree's ``build/``, else the system's (see
``ngrid._loader``). Threads: different contexts from different threads at
once; one context with its simulations from one thread at a time. Neither
the binding nor the library prints; ``python -m ngrid`` checks an install.
"""

from ._api import (
    Device,
    device_count,
    device_name,
    devices,
    method_name,
    param_bounds,
    param_names,
    status_string,
    version_number,
    version_string,
)
from ._constants import *  # noqa: F401,F403  (every NGRID_* value, without the prefix)
from ._constants import CONSTANTS, VERSION_STRING
from ._context import Context
from ._errors import NgridError
from ._loader import library_path, load_library
from ._simulation import Frame, Simulation

#: The package's version: the header's NGRID_VERSION_STRING (pyproject.toml
#: reads the same line for the distribution's metadata).
__version__ = VERSION_STRING

__all__ = [
    "CONSTANTS",
    "Context",
    "Device",
    "Frame",
    "NgridError",
    "Simulation",
    "device_count",
    "device_name",
    "devices",
    "library_path",
    "load_library",
    "method_name",
    "param_bounds",
    "param_names",
    "status_string",
    "version_number",
    "version_string",
]
__all__ += sorted(name[len("NGRID_"):] for name in CONSTANTS)
