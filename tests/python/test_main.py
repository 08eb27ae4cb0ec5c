"""python -m ngrid: the device list and the timed demo, from outside the tree."""

import os
import re
import subprocess
import sys

import ngrid
from ngrid import __main__ as cli


def run_cli(args, cwd):
    # The package under test, wherever the current directory is.
    env = dict(os.environ)
    parent = os.path.dirname(os.path.dirname(os.path.abspath(ngrid.__file__)))
    env["PYTHONPATH"] = os.pathsep.join(p for p in (parent, env.get("PYTHONPATH")) if p)
    return subprocess.run([sys.executable, "-m", "ngrid"] + args, cwd=str(cwd), env=env,
                          capture_output=True, text=True, timeout=600)


def test_lists_devices_and_runs_the_demo(tmp_path):
    proc = run_cli(["--particles", "2048", "--steps", "10"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert out.startswith("ngrid %s (libngrid %s, " % (ngrid.__version__, ngrid.version_string()))
    for device in ngrid.devices():
        assert "  %d: %s\n" % (device.index, device) in out
    line = re.search(r"^  ([0-9.]+) ms/step, contact recall ([0-9.]+) \(exact\), "
                     r"estimate ([0-9.]+), window radius (\d), (\d+) of 11 steps on the exact "
                     r"uniform grid$", out, flags=re.M)
    assert line, out
    assert float(line.group(1)) > 0
    assert 0 < float(line.group(2)) <= 1 and 0 < float(line.group(3)) <= 1
    assert 1 <= int(line.group(4)) <= 8 and int(line.group(5)) <= 11
    assert proc.stderr == ""


def test_list_only(capsys):
    assert cli.main(["--list"]) == 0
    out = capsys.readouterr().out
    assert "devices: %d" % ngrid.device_count() in out
    assert "demo" not in out


def test_bad_device_fails_with_the_library_message(capsys):
    assert cli.main(["--device", "no-such-device-xyzzy", "--steps", "1"]) == 1
    err = capsys.readouterr().err
    assert "no-such-device-xyzzy" in err and "ngrid_context_create" in err
