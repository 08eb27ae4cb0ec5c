"""The package against include/ngrid/ngrid.h: every constant with its value,
every function with a prototype, the version in each place it appears."""

import ctypes
import importlib.metadata

import numpy as np
import pytest

import ngrid
from ngrid import _loader

from conftest import REAL_LIB, expect_error, header_constants, header_functions


def test_every_header_constant_and_only_those():
    header = header_constants()
    assert len(header) > 50
    assert sorted(set(header) - set(ngrid.CONSTANTS)) == [], "in the header, not in the package"
    assert sorted(set(ngrid.CONSTANTS) - set(header)) == [], "in the package, not in the header"
    for name, value in header.items():
        assert ngrid.CONSTANTS[name] == value, name
        assert getattr(ngrid, name[len("NGRID_"):]) == value, name
        assert name[len("NGRID_"):] in ngrid.__all__, name


def test_every_header_function_has_a_prototype():
    functions = header_functions()
    assert len(functions) >= 25
    assert sorted(functions - set(_loader.PROTOTYPES)) == [], "no prototype in ngrid/_loader.py"
    assert sorted(set(_loader.PROTOTYPES) - functions) == [], "a prototype of no header function"
    lib = REAL_LIB()
    for name in functions:
        assert getattr(lib, name).argtypes is not None, name


def test_pointer_arguments_are_typed():
    # A float* given a double array, or a uint32_t* an int32 one, must not pass.
    fn = REAL_LIB().ngrid_sim_read_state
    with pytest.raises(ctypes.ArgumentError):
        fn(None, np.zeros(3, np.float64).ctypes.data_as(ctypes.POINTER(ctypes.c_double)), None, 1)


def test_version_everywhere():
    assert ngrid.version_number() == ngrid.VERSION_NUMBER
    assert ngrid.version_string() == ngrid.VERSION_STRING
    assert ngrid.__version__ == ngrid.VERSION_STRING == header_constants()["NGRID_VERSION_STRING"]


def test_distribution_version_where_installed():
    # Installed with pip, the distribution's metadata (pyproject.toml reads
    # the header) matches; from the source tree there is no distribution.
    try:
        dist = importlib.metadata.distribution("ngrid")
    except importlib.metadata.PackageNotFoundError:
        assert "tools/python" in ngrid.__file__.replace("\\", "/")
        return
    assert dist.version == ngrid.__version__


def test_status_string():
    texts = set()
    for name, value in ngrid.CONSTANTS.items():
        if name == "NGRID_OK" or name.startswith("NGRID_ERR_"):
            text = ngrid.status_string(value)
            assert text
            texts.add(text)
    assert len(texts) == 8, "every status has its own text"
    assert ngrid.status_string(12345) and ngrid.status_string(12345) not in texts
    with pytest.raises(ValueError):
        ngrid.status_string(2**40)


def test_error_names_and_text():
    err = ngrid.NgridError(ngrid.ERR_STATE, "the library's words", "ngrid_sim_step")
    assert err.status_name == "ERR_STATE"
    assert str(err) == "ngrid_sim_step: %s (-7): the library's words" % ngrid.status_string(-7)
    assert ngrid.NgridError(-99, "x").status_name == ""
    assert isinstance(err, RuntimeError)


def test_method_name():
    assert ngrid.method_name(ngrid.METHOD_NEIGHBORHOOD_GRID) == "ng"
    assert ngrid.method_name("UNIFORM_GRID") == "ug"
    assert ngrid.method_name("brute_force") == "brute"
    with pytest.raises(ValueError):
        ngrid.method_name(0)
    with pytest.raises(ValueError):
        ngrid.method_name("SPHERE")


def test_param_names():
    names = ngrid.param_names()
    assert "TIME_STEP" in names
    assert len(names) == len([k for k in ngrid.CONSTANTS if k.startswith("NGRID_PARAM_")])
    values = [getattr(ngrid, "PARAM_" + n) for n in names]
    assert values == sorted(values)


def test_public_names_have_docstrings():
    for name in ngrid.__all__:
        obj = getattr(ngrid, name)
        if callable(obj):
            assert (obj.__doc__ or "").strip(), name
    for cls in (ngrid.Context, ngrid.Simulation, ngrid.Device, ngrid.Frame, ngrid.NgridError):
        for attr, member in vars(cls).items():
            if attr.startswith("_"):
                continue
            assert (getattr(member, "__doc__", None) or "").strip(), "%s.%s" % (cls.__name__, attr)
    assert ngrid.__doc__.strip()


def test_typed_package():
    import pathlib

    assert (pathlib.Path(ngrid.__file__).parent / "py.typed").is_file()


def test_library_errors_before_load(monkeypatch, tmp_path):
    # A path that is not libngrid names what was tried.
    with pytest.raises(OSError) as caught:
        _loader.load_library(str(tmp_path / "libnothing.so"))
    assert "libnothing.so" in str(caught.value)
    monkeypatch.setenv("NGRID_LIBRARY", "libngrid-no-such.so")
    assert _loader.candidates() == ["libngrid-no-such.so"]
    expect_error(ngrid.ERR_INVALID_ARG, ngrid.param_bounds, 999)
