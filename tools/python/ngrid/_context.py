"""Context: an OpenCL device with its queue and program cache (ngrid_context)."""

from __future__ import annotations

import ctypes
import weakref
from typing import TYPE_CHECKING, Any, Optional, Union

from . import _checks, _loader
from ._api import Device
from ._constants import OK
from ._errors import NgridError, status_text

if TYPE_CHECKING:
    from ._simulation import Simulation


class Context:
    """An OpenCL device with its queue and program cache (ngrid_context).

    ``device``: None or "" (the ``NGRID_DEVICE`` environment variable, else
    the first GPU, else the first device), an index (``0``, ``"1"``, a
    :class:`ngrid.Device`) or a case-insensitive part of the platform or
    device name (``"pthread"``, ``"nvidia"``). Raises NgridError
    (``ERR_NO_DEVICE`` and the library's message) where none matches.

    Close it with :meth:`close` or a ``with`` block; closing it closes its
    simulations first. One context and its simulations from one thread at a
    time; different contexts from different threads at once.
    """

    def __init__(self, device: Union[None, int, str, Device] = None) -> None:
        if isinstance(device, Device):
            device = device.index
        if device is None:
            spec: Optional[bytes] = None
        elif isinstance(device, str):
            spec = device.encode("utf-8")
        else:
            spec = str(_checks.int32(device, "device index")).encode("ascii")
        self._handle: Any = None
        self._sims: "weakref.WeakSet[Simulation]" = weakref.WeakSet()
        lib = _loader.lib()
        handle = _loader.CONTEXT_P()
        status = lib.ngrid_context_create(spec, ctypes.byref(handle))
        if status != OK:
            message = _loader.text(lib.ngrid_context_errmsg(handle)) if handle else ""
            lib.ngrid_context_destroy(handle)
            raise NgridError(status, message or status_text(status), "ngrid_context_create")
        self._handle = handle

    def _live(self) -> Any:
        if self._handle is None:
            raise ValueError("the ngrid context is closed")
        return self._handle

    def _raise(self, status: int, function: str) -> None:
        lib = _loader.lib()
        message = _loader.text(lib.ngrid_context_errmsg(self._handle)) if self._handle else ""
        raise NgridError(status, message or status_text(status), function)

    @property
    def closed(self) -> bool:
        """True once :meth:`close` has run."""
        return self._handle is None

    @property
    def device_name(self) -> str:
        """``"platform / device"`` of the context's device."""
        return _loader.text(_loader.lib().ngrid_context_device_name(self._live()))

    @property
    def errmsg(self) -> str:
        """The last detailed message left on this context or its simulations."""
        return _loader.text(_loader.lib().ngrid_context_errmsg(self._live()))

    def simulation(self, particle_count: int, dims: int = 3) -> "Simulation":
        """A new :class:`ngrid.Simulation` of ``particle_count`` particles in
        ``dims`` (2 or 3) dimensions on this context."""
        from ._simulation import Simulation

        return Simulation(self, particle_count, dims)

    def close(self) -> None:
        """Destroys the context after its live simulations. Safe to call twice."""
        if self._handle is None:
            return
        for sim in list(self._sims):
            sim.close()
        handle, self._handle = self._handle, None
        _loader.lib().ngrid_context_destroy(handle)

    def __enter__(self) -> "Context":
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
        if self._handle is None:
            return "<ngrid.Context closed>"
        return "<ngrid.Context %r>" % self.device_name
