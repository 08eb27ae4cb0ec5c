"""pip install from the source tree into a fresh virtual environment, and
pip wheel: the package imports and runs from outside the tree with no
environment variable, its library inside it (ctest: test_python_install).

Needs pip to reach a package index (PyPI, or PIP_INDEX_URL / PIP_FIND_LINKS)
for the build backend (scikit-build-core) and numpy.
"""

import json
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from conftest import REPO, header_constants

pytestmark = pytest.mark.install

VERSION = header_constants()["NGRID_VERSION_STRING"]

CHECK = r"""
import importlib.metadata, json, os, ngrid
with ngrid.Context() as ctx, ctx.simulation(1024, 3) as sim:
    steps = [f.step for f in sim.run(20, every=10)]
    recall = sim.measure("CONTACT_RECALL")
print(json.dumps({"file": ngrid.__file__, "lib": ngrid.library_path(),
                  "version": ngrid.__version__, "lib_version": ngrid.version_string(),
                  "dist_version": importlib.metadata.version("ngrid"), "steps": steps,
                  "recall": recall, "typed": os.path.isfile(os.path.join(
                      os.path.dirname(ngrid.__file__), "py.typed"))}))
"""


def clean_env():
    env = dict(os.environ)
    for name in ("NGRID_LIBRARY", "PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV"):
        env.pop(name, None)
    return env


def run(cmd, cwd):
    proc = subprocess.run([str(c) for c in cmd], cwd=str(cwd), env=clean_env(),
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, "%s exited %d:\n%s\n%s" % (
        " ".join(map(str, cmd)), proc.returncode, proc.stdout[-4000:], proc.stderr[-4000:])
    return proc.stdout


def new_venv(path):
    run([sys.executable, "-m", "venv", path], "/")
    return path / "bin" / "python"


def check_installed(python, venv):
    info = json.loads(run([python, "-c", CHECK], "/"))
    package = Path(info["file"]).parent
    assert package.is_relative_to(venv) if hasattr(package, "is_relative_to") else \
        str(package).startswith(str(venv))
    assert Path(info["lib"]).parent == package, "libngrid from inside the package"
    assert info["version"] == info["lib_version"] == info["dist_version"] == VERSION
    assert info["steps"] == [10, 20]
    assert 0 < info["recall"] <= 1
    assert info["typed"]
    out = run([python, "-m", "ngrid", "--particles", "2048", "--steps", "10"], "/")
    assert re.search(r"^devices: [1-9]", out, flags=re.M), out
    assert re.search(r"ms/step, contact recall [0-9.]+ \(exact\)", out), out


def test_pip_install_from_the_tree(tmp_path):
    python = new_venv(tmp_path / "venv")
    run([python, "-m", "pip", "install", "-q", REPO], tmp_path)
    check_installed(python, tmp_path / "venv")


def test_pip_wheel_installs_elsewhere(tmp_path):
    builder = new_venv(tmp_path / "builder")
    wheels = tmp_path / "wheels"
    run([builder, "-m", "pip", "wheel", "-q", "--no-deps", "-w", wheels, REPO], tmp_path)
    found = sorted(wheels.glob("*.whl"))
    assert len(found) == 1, found
    assert re.fullmatch(r"ngrid-%s-py3-none-linux_\w+\.whl" % re.escape(VERSION), found[0].name)
    with zipfile.ZipFile(found[0]) as whl:
        names = set(whl.namelist())
    sources = {"ngrid/" + p.name for p in (REPO / "tools" / "python" / "ngrid").iterdir()
               if p.is_file() and p.suffix in (".py", ".typed")}
    package = {n for n in names if not n.startswith("ngrid-%s.dist-info/" % VERSION)}
    assert package == sources | {"ngrid/libngrid.so"}, "the modules, py.typed and the library only"
    python = new_venv(tmp_path / "elsewhere")
    run([python, "-m", "pip", "install", "-q", found[0]], tmp_path)
    check_installed(python, tmp_path / "elsewhere")
