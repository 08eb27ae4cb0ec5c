"""NgridError: a failing library call, with the library's status and message."""

from __future__ import annotations

from typing import Optional

from . import _loader
from ._checks import members


def status_text(status: int) -> str:
    """ngrid_status_string(status), or "status" where the library cannot load."""
    try:
        return _loader.text(_loader.lib().ngrid_status_string(status))
    except OSError:
        return "status"


class NgridError(RuntimeError):
    """A library call returned a negative ``NGRID_ERR_*`` status.

    Attributes: ``status`` (the ``NGRID_ERR_*`` value), ``message`` (the
    library's detailed message from ngrid_context_errmsg, or the status text
    where the call has no context) and ``function`` (the C function that
    failed, e.g. ``"ngrid_sim_load_scene"``).
    """

    status: int
    message: str
    function: Optional[str]

    def __init__(self, status: int, message: str, function: Optional[str] = None) -> None:
        self.status = int(status)
        self.message = str(message)
        self.function = function
        where = function + ": " if function else ""
        super().__init__(
            "%s%s (%d): %s" % (where, status_text(self.status), self.status, self.message)
        )

    @property
    def status_name(self) -> str:
        """The status by name, ``"ERR_INVALID_ARG"`` and so on; "" for an unknown one."""
        for name, value in members("ERR").items():
            if value == self.status:
                return "ERR_" + name
        return ""
