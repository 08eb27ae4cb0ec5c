"""Shared fixtures of the ngrid package's tests (pytest).

The package under test is whichever `import ngrid` finds: the source tree's
(ctest sets PYTHONPATH=tools/python and NGRID_LIBRARY to the build's
library) or an installed one (.ci/run runs this suite with a fresh venv's
python and NGRID_TEST_INSTALLED=1, which fails the run unless the package
and its library come from that install).

Every call into C goes through ngrid._loader.lib, which a session fixture
wraps in a recorder: when the whole suite ran and passed, the session fails
if an NGRID_API function of the header was never called. A device is
required (NGRID_DEVICE picks it): no test skips for want of one.
"""

import os
import re
from pathlib import Path

import pytest

import ngrid
from ngrid import _loader

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
HEADER = Path(os.environ.get("NGRID_HEADER", REPO / "include" / "ngrid" / "ngrid.h"))

N = 512  # particles of the small sims (an 8x8x8 lattice)

# Macros that are not values: the include guard and the export macros.
NOT_VALUES = {"NGRID_NGRID_H", "NGRID_API", "NGRID_STATIC_DEFINE", "NGRID_BUILDING_LIBRARY"}


def header_text():
    """ngrid.h without comments and with continuation lines joined."""
    text = HEADER.read_text(encoding="utf-8")
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return text.replace("\\\n", " ")


def header_constants():
    """{"NGRID_X": value} of every value macro in the header, expressions
    (NGRID_VERSION_NUMBER) evaluated: parsed here independently of the
    package's copy."""
    values = {}
    for name, body in re.findall(r"^[ \t]*#[ \t]*define[ \t]+(NGRID_\w+)[ \t]*([^\n]*)$",
                                 header_text(), flags=re.M):
        if name in NOT_VALUES:
            continue
        body = body.strip()
        if not body:
            raise AssertionError("header macro %s has no value; teach conftest.py about it" % name)
        if body.startswith('"'):
            values[name] = body.strip('"')
            continue
        expr = re.sub(r"\b(\d+)[uUlL]+\b", r"\1", body)
        expr = re.sub(r"\bNGRID_\w+\b", lambda m: repr(values[m.group(0)]), expr)
        if not re.fullmatch(r"[\d\s()+\-*/]+", expr):
            raise AssertionError("cannot evaluate %s = %s" % (name, body))
        values[name] = eval(expr.replace("/", "//"), {"__builtins__": {}})
    return values


def header_functions():
    """The names of every NGRID_API function of the header."""
    return set(re.findall(r"\bNGRID_API\b[^;(]*?\b(ngrid_\w+)\s*\(", header_text()))


def expect_error(status, fn, *args, **kwargs):
    """Calls fn, which must raise NgridError with ``status`` and a message."""
    with pytest.raises(ngrid.NgridError) as caught:
        fn(*args, **kwargs)
    err = caught.value
    assert err.status == status, str(err)
    assert isinstance(err.message, str) and err.message.strip(), "empty message: %r" % (err,)
    assert str(status) in str(err) and err.message in str(err)
    return err


# ---- call recording -----------------------------------------------------------

CALLED = set()
REAL_LIB = _loader.lib


class Recorder:
    """Stands for the ctypes library; remembers which functions were used."""

    def __init__(self, cdll):
        self._cdll = cdll

    def __getattr__(self, name):
        CALLED.add(name)
        return getattr(self._cdll, name)


def no_c_call():
    raise AssertionError("a C function was called")


@pytest.fixture(scope="session", autouse=True)
def record_calls():
    _loader.lib = lambda: Recorder(REAL_LIB())
    yield
    _loader.lib = REAL_LIB


@pytest.fixture(scope="session")
def ctx(record_calls):
    with ngrid.Context() as context:
        yield context


@pytest.fixture
def sim(ctx):
    with ctx.simulation(N, 3) as s:
        yield s


@pytest.fixture
def forbid_c(monkeypatch):
    """Within the test, any call into C fails it."""
    monkeypatch.setattr(_loader, "lib", no_c_call)


# ---- the session ----------------------------------------------------------------

_FULL = {"run": True}


def installed_problem():
    """Why the package under test is not an installed one ("" when it is)."""
    package = Path(ngrid.__file__).resolve().parent
    if package == (REPO / "tools" / "python" / "ngrid").resolve():
        return "ngrid was imported from the source tree (%s)" % package
    lib = Path(ngrid.library_path()).resolve()
    if lib.parent != package:
        return "libngrid came from %s, not from the package (%s)" % (lib, package)
    return ""


def pytest_configure(config):
    config.addinivalue_line("markers", "install: builds and installs the package into new "
                            "virtual environments with pip (ctest: test_python_install)")


def pytest_sessionstart(session):
    if os.environ.get("NGRID_TEST_INSTALLED") == "1":
        problem = installed_problem()
        if problem:
            pytest.exit("NGRID_TEST_INSTALLED=1 but " + problem, returncode=1)


def pytest_report_header(config):
    return "ngrid %s from %s, libngrid %s" % (ngrid.__version__, ngrid.__file__,
                                              ngrid.library_path())


def pytest_collection_finish(session):
    files = {Path(str(item.fspath)).name for item in session.items}
    expected = {p.name for p in HERE.glob("test_*.py")} - {"test_install.py"}
    if not expected <= files:
        _FULL["run"] = False


def pytest_deselected(items):
    if any(item.get_closest_marker("install") is None for item in items):
        _FULL["run"] = False


def pytest_sessionfinish(session, exitstatus):
    if not _FULL["run"] or exitstatus != 0:
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    missing = sorted(header_functions() - CALLED)
    if missing:
        if reporter:
            reporter.write_line("\nFAILED: exported functions never called: " + ", ".join(missing))
        session.exitstatus = 1
    elif reporter:
        reporter.write_line("all %d exported functions were called" % len(header_functions()))
