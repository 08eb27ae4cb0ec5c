#!/usr/bin/env python3
"""The Python binding (tools/python/ngrid.py) against the real library.

Calls every function the header exports (a recorder around the ctypes
handle checks that at the end), their error paths (NgridError with the right
status and a non-empty message), the numpy round trip, and that bad arrays
raise ValueError before any C call. Also checks that every NGRID_* value in
include/ngrid/ngrid.h equals the module's copy.

Run by ctest with NGRID_LIBRARY set to the built library:
    NGRID_LIBRARY=build/libngrid.so python3 tests/test_ffi.py
A device is required (NGRID_DEVICE picks it): no test skips for want of one.
"""

import contextlib
import io
import os
import re
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
HEADER = os.environ.get("NGRID_HEADER", os.path.join(REPO, "include", "ngrid", "ngrid.h"))
sys.path.insert(0, os.path.join(REPO, "tools", "python"))

try:
    import numpy as np
except ImportError:
    sys.stderr.write(
        "test_ffi: numpy is missing for %s; install it (python3 -m pip install numpy, "
        "as tools/setup.sh does)\n" % sys.executable
    )
    sys.exit(1)

import ngrid  # noqa: E402

N = 512  # particles of the small sims (a 8x8x8 lattice)


# ---- the header, parsed -----------------------------------------------------


def header_text():
    with open(HEADER, encoding="utf-8") as f:
        text = f.read()
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return text.replace("\\\n", " ")


# Macros that are not values: the include guard and the export macro.
NOT_VALUES = {"NGRID_NGRID_H", "NGRID_API", "NGRID_STATIC_DEFINE", "NGRID_BUILDING_LIBRARY"}


def header_constants():
    """{"NGRID_X": value} of every value macro in the header, expressions
    (NGRID_VERSION_NUMBER) evaluated."""
    values = {}
    for name, body in re.findall(r"^[ \t]*#[ \t]*define[ \t]+(NGRID_\w+)[ \t]*([^\n]*)$",
                                 header_text(), flags=re.M):
        if name in NOT_VALUES:
            continue
        body = body.strip()
        if not body:
            raise AssertionError("header macro %s has no value; teach test_ffi.py about it" % name)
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
    """The names of every NGRID_API function."""
    return set(re.findall(r"\bNGRID_API\b[^;(]*?\b(ngrid_\w+)\s*\(", header_text()))


# ---- call recording ---------------------------------------------------------

CALLED = set()
REAL_LIB = ngrid._lib


class Recorder:
    """Stands for the ctypes library; remembers which functions were used."""

    def __init__(self, lib):
        self._lib = lib

    def __getattr__(self, name):
        CALLED.add(name)
        return getattr(self._lib, name)


def recording_lib():
    return Recorder(REAL_LIB())


def no_c_call():
    raise AssertionError("a C function was called")


ngrid._lib = recording_lib
CTX = None


def setUpModule():
    global CTX
    CTX = ngrid.Context()


def tearDownModule():
    if CTX is not None:
        CTX.close()


def expect_error(test, status, fn, *args, **kwargs):
    with test.assertRaises(ngrid.NgridError) as caught:
        fn(*args, **kwargs)
    err = caught.exception
    test.assertEqual(err.status, status, str(err))
    test.assertIsInstance(err.message, str)
    test.assertTrue(err.message.strip(), "empty message for %r" % (err,))
    test.assertIn(str(status), str(err))
    return err


def small_sim(dims=3, n=N):
    return CTX.simulation(n, dims)


class TestConstants(unittest.TestCase):
    def test_header_values_match(self):
        header = header_constants()
        self.assertGreater(len(header), 50)
        missing = sorted(set(header) - set(ngrid.CONSTANTS))
        extra = sorted(set(ngrid.CONSTANTS) - set(header))
        self.assertEqual(missing, [], "in the header, not in ngrid.py")
        self.assertEqual(extra, [], "in ngrid.py, not in the header")
        for name, value in header.items():
            self.assertEqual(ngrid.CONSTANTS[name], value, name)
            self.assertEqual(getattr(ngrid, name[len("NGRID_"):]), value, name)

    def test_prototypes_cover_header(self):
        lib = REAL_LIB()
        for name in header_functions():
            self.assertIsNotNone(getattr(lib, name).argtypes, name + " has no prototype")

    def test_version(self):
        self.assertEqual(ngrid.version_number(), ngrid.VERSION_NUMBER)
        self.assertEqual(ngrid.version_string(), ngrid.VERSION_STRING)
        self.assertEqual(ngrid.__version__, ngrid.VERSION_STRING)

    def test_status_string(self):
        texts = set()
        for name, value in ngrid.CONSTANTS.items():
            if name == "NGRID_OK" or name.startswith("NGRID_ERR_"):
                text = ngrid.status_string(value)
                self.assertTrue(text)
                texts.add(text)
        self.assertEqual(len(texts), 8, "every status has its own text")
        self.assertTrue(ngrid.status_string(12345))
        self.assertNotIn(ngrid.status_string(12345), texts)
        with self.assertRaises(ValueError):
            ngrid.status_string(2**40)

    def test_param_names(self):
        names = ngrid.param_names()
        self.assertIn("TIME_STEP", names)
        self.assertEqual(len(names), len([k for k in ngrid.CONSTANTS if "_PARAM_" in k]))


class TestDevices(unittest.TestCase):
    def test_device_count_and_names(self):
        count = ngrid.device_count()
        self.assertGreaterEqual(count, 1, "no OpenCL device: device tests never skip")
        names = ngrid.devices()
        self.assertEqual(len(names), count)
        for name in names:
            self.assertIn(" / ", name)

    def test_device_name_errors(self):
        expect_error(self, ngrid.ERR_INVALID_ARG, ngrid.device_name, -1)
        expect_error(self, ngrid.ERR_INVALID_ARG, ngrid.device_name, ngrid.device_count())
        with self.assertRaises(TypeError):
            ngrid.device_name("0")

    def test_context(self):
        self.assertTrue(CTX.device_name)
        self.assertIsInstance(CTX.errmsg, str)
        self.assertIn(CTX.device_name, ngrid.devices())

    def test_context_by_index_and_name(self):
        with ngrid.Context(0) as ctx:
            self.assertEqual(ctx.device_name, ngrid.device_name(0))
        part = ngrid.device_name(0).split(" / ")[1][:6]
        with ngrid.Context(part.lower()) as ctx:
            self.assertIn(part, ctx.device_name)
        self.assertTrue(ctx.closed)

    def test_context_no_device(self):
        err = expect_error(self, ngrid.ERR_NO_DEVICE, ngrid.Context, "no-such-device-xyzzy")
        self.assertIn("no-such-device-xyzzy", err.message)
        self.assertEqual(err.function, "ngrid_context_create")
        expect_error(self, ngrid.ERR_NO_DEVICE, ngrid.Context, 999)

    def test_closed_context(self):
        ctx = ngrid.Context()
        sim = ctx.simulation(64, 2)
        ctx.close()
        self.assertTrue(sim.closed, "closing a context closes its sims first")
        ctx.close()
        sim.close()
        with self.assertRaises(ValueError):
            ctx.device_name
        with self.assertRaises(ValueError):
            ctx.simulation(64, 2)
        with self.assertRaises(ValueError):
            sim.step(1)


class TestSimulation(unittest.TestCase):
    def test_create_errors(self):
        err = expect_error(self, ngrid.ERR_INVALID_ARG, CTX.simulation, 0, 3)
        self.assertIn("particle_count", err.message)
        err = expect_error(self, ngrid.ERR_INVALID_ARG, CTX.simulation, 64, 4)
        self.assertIn("dims", err.message)
        self.assertEqual(CTX.errmsg, err.message)
        expect_error(self, ngrid.ERR_INVALID_ARG, CTX.simulation, ngrid.MAX_PARTICLES + 1, 3)
        with self.assertRaises(ValueError):
            CTX.simulation(2**32 + 64, 3)  # would wrap to 64 in a uint32_t
        with self.assertRaises(ValueError):
            CTX.simulation(-1, 3)
        with self.assertRaises(TypeError):
            CTX.simulation(64.0, 3)

    def test_context_manager(self):
        with small_sim(2) as sim:
            self.assertEqual(sim.state_shape, (N, 2))
            self.assertEqual(sim.particle_count, N)
            self.assertEqual(sim.dims, 2)
            self.assertIs(sim.context, CTX)
        self.assertTrue(sim.closed)
        sim.close()
        with self.assertRaises(ValueError):
            sim.read_state()

    def test_params_defaults_bounds_and_round_trip(self):
        with small_sim() as sim:
            for name in ngrid.param_names():
                value = getattr(ngrid, "PARAM_" + name)
                lo, hi = ngrid.param_bounds(name)
                self.assertEqual((lo, hi), ngrid.param_bounds(value))
                self.assertLessEqual(lo, hi)
                current = sim.get(name)
                self.assertEqual(current, getattr(sim, name.lower()), name + " property")
                self.assertEqual(current, sim.get(value))
                self.assertTrue(lo <= current <= hi, name)
                if value < 200:
                    self.assertIsInstance(current, int)
                    self.assertEqual(sim.get_param_i(value), current)
                    expect_error(self, ngrid.ERR_INVALID_ARG, sim.get_param_f, value)
                    expect_error(self, ngrid.ERR_INVALID_ARG, sim.set_param_f, value, current)
                    sim.set_param_i(value, current)
                else:
                    self.assertIsInstance(current, float)
                    self.assertEqual(sim.get_param_f(value), current)
                    expect_error(self, ngrid.ERR_INVALID_ARG, sim.get_param_i, value)
                    expect_error(self, ngrid.ERR_INVALID_ARG, sim.set_param_i, value, 0)
                    sim.set_param_f(value, current)
                if hi < 1e300:
                    err = expect_error(self, ngrid.ERR_INVALID_ARG, sim.set, name, hi + 1)
                    self.assertIn(name, err.message)
                    self.assertEqual(sim.get(name), current, "a rejected value changes nothing")
            expect_error(self, ngrid.ERR_INVALID_ARG, ngrid.param_bounds, 999)
            expect_error(self, ngrid.ERR_INVALID_ARG, sim.set_param_i, 999, 1)
            expect_error(self, ngrid.ERR_INVALID_ARG, sim.get_param_f, 999)
            expect_error(self, ngrid.ERR_INVALID_ARG, sim.set, "TIME_STEP", float("nan"))
            with self.assertRaises(ValueError):
                sim.set("NO_SUCH_PARAM", 1)
            with self.assertRaises(ValueError):
                sim.set("METHOD", 1.5)
            with self.assertRaises(ValueError):
                sim.set("METHOD", "NO_SUCH_METHOD")
            with self.assertRaises(TypeError):
                sim.set("TIME_STEP", "fast")

    def test_params_by_name_and_property(self):
        with small_sim() as sim:
            sim.time_step = 0.25
            self.assertEqual(sim.get("TIME_STEP"), 0.25)
            sim.set("ngrid_param_spring", 0.75)
            self.assertEqual(sim.spring, 0.75)
            sim.method = "UNIFORM_GRID"
            self.assertEqual(sim.method, ngrid.METHOD_UNIFORM_GRID)
            sim.set(ngrid.PARAM_METHOD, "method_brute_force")
            self.assertEqual(sim.get("method"), ngrid.METHOD_BRUTE_FORCE)
            sim.ng_radius = 3
            self.assertEqual(sim.ng_radius, 3)
            sim.specialize = 0.0
            self.assertEqual(sim.specialize, 0)
            params = sim.params()
            self.assertEqual(params["TIME_STEP"], 0.25)
            self.assertEqual(len(params), len(ngrid.param_names()))

    def test_unsupported_is_reported(self):
        # Features that later issues add may already be built; where one is
        # not, the error is UNSUPPORTED with a message, and nothing changes.
        with small_sim() as sim:
            for name, value in (("SORT", "INCREMENTAL"), ("INTEGRATOR", "VERLET"),
                                ("SHAPE", "BOX")):
                before = sim.get(name)
                try:
                    sim.set(name, value)
                except ngrid.NgridError as err:
                    self.assertEqual(err.status, ngrid.ERR_UNSUPPORTED, str(err))
                    self.assertTrue(err.message)
                    self.assertEqual(sim.get(name), before)

    def test_scenes(self):
        with small_sim() as sim:
            for scene in ("PAPER", "RANDOM", "CLUSTERED", "DAM"):
                sim.load_scene(scene, seed=7)
                a = sim.positions
                sim.load_scene(getattr(ngrid, "SCENE_" + scene), seed=7)
                b = sim.positions
                self.assertTrue(np.array_equal(a, b), scene + ": same seed, same scene")
                self.assertTrue(np.isfinite(a).all())
                self.assertFalse(sim.velocities.any(), "scenes start at rest")
            sim.load_scene("RANDOM", seed=2**64 - 1)
            expect_error(self, ngrid.ERR_INVALID_ARG, sim.load_scene, 99)
            with self.assertRaises(ValueError):
                sim.load_scene("NO_SUCH_SCENE")
            with self.assertRaises(ValueError):
                sim.load_scene("PAPER", seed=-1)

    def test_numpy_round_trip(self):
        rng = np.random.default_rng(11)
        for dims in (2, 3):
            with small_sim(dims) as sim:
                pos = rng.uniform(-0.9, 0.9, (N, dims)).astype(np.float32)
                vel = rng.uniform(-1e-3, 1e-3, (N, dims)).astype(np.float32)
                sim.write_state(pos, vel)
                got_pos, got_vel = sim.read_state()
                self.assertEqual(got_pos.dtype, np.float32)
                self.assertEqual(got_pos.shape, (N, dims))
                self.assertTrue(got_pos.flags.c_contiguous)
                self.assertTrue(np.array_equal(got_pos, pos), "positions bit for bit")
                self.assertTrue(np.array_equal(got_vel, vel), "velocities bit for bit")
                # Zero copy out: caller arrays are filled and returned.
                out_pos = np.zeros((N, dims), np.float32)
                out_vel = np.zeros((N, dims), np.float32)
                r_pos, r_vel = sim.read_state(out_pos, out_vel)
                self.assertIs(r_pos, out_pos)
                self.assertIs(r_vel, out_vel)
                self.assertTrue(np.array_equal(out_pos, pos))
                p_only, v_none = sim.read_state(velocities=False)
                self.assertIsNone(v_none)
                self.assertTrue(np.array_equal(p_only, pos))
                # vel None writes zero velocity.
                sim.write_state(pos)
                self.assertFalse(sim.velocities.any())
                # A strided float32 view of the right shape is copied once.
                wide = np.zeros((N, dims * 2), np.float32)
                wide[:, ::2] = pos
                sim.write_state(wide[:, ::2])
                self.assertTrue(np.array_equal(sim.positions, pos))

    def test_nan_rejected_state_unchanged(self):
        with small_sim() as sim:
            sim.load_scene("RANDOM", seed=3)
            before = sim.positions
            bad = before.copy()
            bad[5, 1] = np.nan
            err = expect_error(self, ngrid.ERR_INVALID_ARG, sim.write_state, bad)
            self.assertIn("NaN", err.message)
            vel = np.zeros_like(before)
            vel[0, 0] = np.inf
            expect_error(self, ngrid.ERR_INVALID_ARG, sim.write_state, before, vel)
            self.assertTrue(np.array_equal(sim.positions, before))

    def test_bad_arrays_raise_before_c(self):
        with small_sim(3) as sim:
            good = np.zeros((N, 3), np.float32)
            bad_inputs = [
                good.astype(np.float64),                      # dtype
                good.astype(">f4"),                           # byte order
                good.astype(np.int32),
                np.zeros((N, 2), np.float32),                 # shape
                np.zeros((N - 1, 3), np.float32),             # length
                np.zeros((N + 1, 3), np.float32),
                np.zeros(N * 3, np.float32),                  # flat
                np.zeros((N, 3, 1), np.float32),
                good.tolist(),                                # not an array
            ]
            real = ngrid._lib
            ngrid._lib = no_c_call
            try:
                for bad in bad_inputs:
                    with self.assertRaises(ValueError):
                        sim.write_state(bad)
                    with self.assertRaises(ValueError):
                        sim.write_state(good, bad)
                    if isinstance(bad, np.ndarray):
                        with self.assertRaises(ValueError):
                            sim.read_state(bad)
                        with self.assertRaises(ValueError):
                            sim.read_state(good, bad)
                strided = np.zeros((N, 6), np.float32)[:, ::2]
                with self.assertRaises(ValueError):
                    sim.read_state(strided)           # cannot fill in place
                readonly = np.zeros((N, 3), np.float32)
                readonly.flags.writeable = False
                with self.assertRaises(ValueError):
                    sim.read_state(readonly)
                with self.assertRaises(ValueError):
                    sim.read_state(good, good)        # overlapping outputs
                with self.assertRaises(ValueError):
                    sim.read_contact_counts(np.zeros(N, np.int32))
                with self.assertRaises(ValueError):
                    sim.read_contact_counts(np.zeros(N - 1, np.uint32))
                with self.assertRaises(ValueError):
                    sim.step(-1)
                with self.assertRaises(ValueError):
                    sim.step(2**32)
                with self.assertRaises(ValueError):
                    sim.measure("NO_SUCH_METRIC")
                with self.assertRaises(ValueError):
                    sim.phase_ms("NO_SUCH_PHASE")
            finally:
                ngrid._lib = real

    def test_step_phases_counts_metrics(self):
        with small_sim() as sim:
            sim.load_scene("PAPER", seed=1)
            counts = sim.read_contact_counts()
            self.assertEqual(counts.dtype, np.uint32)
            self.assertEqual(counts.shape, (N,))
            self.assertFalse(counts.any(), "zero before the first step")
            err = expect_error(self, ngrid.ERR_STATE, sim.phase_ms, "TOTAL")
            self.assertEqual(err.function, "ngrid_sim_phase_ms")
            sim.step(3)
            sim.finish()
            sim.step()
            sim.step(0)
            phases = {p: sim.phase_ms(p) for p in ("ORGANIZE", "GATHER", "INTEGRATE")}
            total = sim.phase_ms()
            for name, ms in phases.items():
                self.assertGreaterEqual(ms, 0.0, name)
            self.assertAlmostEqual(total, sum(phases.values()), places=6)
            self.assertEqual(sim.phase_ms(ngrid.PHASE_GATHER), phases["GATHER"])
            expect_error(self, ngrid.ERR_INVALID_ARG, sim.phase_ms, 0)
            out = np.zeros(N, np.uint32)
            self.assertIs(sim.read_contact_counts(out), out)
            self.assertEqual(int(out.sum()) % 2, 0, "each pair counts twice")
            self.assertGreater(int(out.sum()), 0, "the paper scene's lattice touches")
            before_pos, before_vel = sim.read_state()
            for name in ("CONTACT_RECALL", "FORCE_ERROR", "KINETIC_ENERGY", "TOTAL_ENERGY",
                         "MAX_PENETRATION", "ESCAPED", "NONFINITE"):
                value = sim.measure(name)
                self.assertTrue(np.isfinite(value), name)
                self.assertEqual(value, sim.measure(getattr(ngrid, "METRIC_" + name)), name)
            self.assertTrue(0.0 <= sim.measure("CONTACT_RECALL") <= 1.0)
            # The live estimate (a check ran at the first step) and the lattice in use.
            self.assertTrue(0.0 <= sim.measure("RECALL_ESTIMATE") <= 1.0)
            self.assertEqual(sim.measure("FALLBACK_STEPS"), 0.0)
            self.assertGreaterEqual(sim.phase_ms("RECALL_ESTIMATE"), 0.0)
            shape = sim.lattice_shape()
            self.assertEqual(len(shape), 3)
            self.assertGreaterEqual(shape[0] * shape[1] * shape[2], N)
            if sim.dims == 2:
                self.assertEqual(shape[2], 1)
            self.assertEqual(sim.measure("NONFINITE"), 0.0)
            after_pos, after_vel = sim.read_state()
            self.assertTrue(np.array_equal(before_pos, after_pos), "measure changes nothing")
            self.assertTrue(np.array_equal(before_vel, after_vel))
            expect_error(self, ngrid.ERR_INVALID_ARG, sim.measure, 99)
            # Without timings the step keeps no profiling events.
            sim.timings = 0
            sim.step(1)
            err = expect_error(self, ngrid.ERR_STATE, sim.phase_ms, "GATHER")
            self.assertIn("TIMINGS", err.message)

    def test_deterministic(self):
        results = []
        for _ in range(2):
            with small_sim() as sim:
                sim.load_scene("CLUSTERED", seed=5)
                sim.step(4)
                results.append(sim.read_state())
        self.assertTrue(np.array_equal(results[0][0], results[1][0]))
        self.assertTrue(np.array_equal(results[0][1], results[1][1]))


class TestQuiet(unittest.TestCase):
    def test_binding_and_library_print_nothing(self):
        """Neither the binding nor the library writes to stdout or stderr,
        at the Python level or at the file-descriptor level."""
        with tempfile.TemporaryFile() as sink:
            sys.stdout.flush()
            sys.stderr.flush()
            saved = os.dup(1), os.dup(2)
            py_out, py_err = io.StringIO(), io.StringIO()
            try:
                os.dup2(sink.fileno(), 1)
                os.dup2(sink.fileno(), 2)
                with contextlib.redirect_stdout(py_out), contextlib.redirect_stderr(py_err):
                    with ngrid.Context() as ctx, ctx.simulation(64, 2) as sim:
                        sim.step(2)
                        sim.measure("CONTACT_RECALL")
                        try:
                            sim.load_scene(99)
                        except ngrid.NgridError:
                            pass
                    try:
                        ngrid.Context("no-such-device-xyzzy")
                    except ngrid.NgridError:
                        pass
            finally:
                os.dup2(saved[0], 1)
                os.dup2(saved[1], 2)
                os.close(saved[0])
                os.close(saved[1])
            sink.seek(0)
            self.assertEqual(sink.read(), b"")
            self.assertEqual(py_out.getvalue() + py_err.getvalue(), "")


def main():
    result = unittest.main(exit=False, verbosity=2).result
    run = result.testsRun
    failed = len(result.failures) + len(result.errors)
    if failed == 0:
        # Only meaningful when every test ran to its end.
        run += 1
        missing = sorted(header_functions() - CALLED)
        if missing:
            print("test_ffi: exported functions never called: " + ", ".join(missing))
            failed += 1
        else:
            print("test_ffi: all %d exported functions were called" % len(header_functions()))
    print("%d passed, %d failed" % (max(run - failed, 0), failed))
    return 0 if failed == 0 and result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
