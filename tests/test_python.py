"""test_python.py: the Python package against the squama command.

Run by ctest as `python3 tests/test_python.py` with SQUAMA_LIBRARY (the
shared library of the build under test), SQUAMA_CLI (its squama command)
and SQUAMA_EXAMPLE_C (the C example, examples/c/pillar.c, built).  The
package's results must be the command's: summary.csv, timeseries.csv and
sweep.csv are compared as text, byte for byte, for the same inputs.
"""
import os
import subprocess
import sys
import tempfile
import unittest
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(SRC, "python"))
import numpy as np  # noqa: E402

import squama  # noqa: E402

CLI = os.environ.get("SQUAMA_CLI", os.path.join(SRC, "build", "squama"))
EX = os.path.join(SRC, "examples")

try:
    import pandas  # noqa: F401
    HAVE_PANDAS = True
except ImportError:
    HAVE_PANDAS = False


def cli(*args):
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    return p.returncode, p.stderr


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


class Runs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def same_as_cli(self, ini, sets, name):
        out = os.path.join(self.dir, name)
        args = ["run", ini, "--out", out, "--quiet", "--no-figures"]
        for k, v in sets.items():
            args += ["--set", "%s=%s" % (k, squama._run.value_text(v))]
        rc, err = cli(*args)
        r = squama.run(ini, set=sets, check=False)
        self.assertEqual(r.summary_csv(), read(os.path.join(out, "summary.csv")))
        self.assertEqual(r.timeseries_csv(), read(os.path.join(out, "timeseries.csv")))
        return r, rc

    def test_tolerances_follow_the_method(self):
        # integrator.abs_tol and rel_tol, where not given, are the method's:
        # 1e-6 for implicit and auto, 1e-9 for rkf45; a given one stays
        ini = os.path.join(SRC, "examples", "engagement_active.ini")
        r = squama.Run(ini)
        self.assertEqual(r["integrator.abs_tol"], 1e-9)
        for method, tol in (("implicit", 1e-6), ("auto", 1e-6), ("rkf45", 1e-9), ("rk4", 1e-9)):
            r["integrator.method"] = method
            self.assertEqual((r["integrator.abs_tol"], r["integrator.rel_tol"]), (tol, tol), method)
        r["integrator.abs_tol"] = 1e-7
        r["integrator.method"] = "auto"
        self.assertEqual((r["integrator.abs_tol"], r["integrator.rel_tol"]), (1e-7, 1e-6))
        r["integrator.method"] = "rk8pd"
        self.assertEqual((r["integrator.abs_tol"], r["integrator.rel_tol"]), (1e-7, 1e-9))
        # and the recorded run.ini gives it back
        self.assertIn("abs_tol = 1e-07", r.to_ini())
        self.assertIn("rel_tol = 1e-09", r.to_ini())
        # the library's one default, which the world API's integrators use too
        from squama._lib import lib
        for method, tol in (("implicit", 1e-6), ("auto", 1e-6), ("rkf45", 1e-9), ("rk4", 1e-9)):
            k = lib.sq_integrator_kind_from_name(method.encode())
            self.assertEqual(lib.sq_default_tolerance(k), tol, method)

    def test_missing_declarations_are_named(self):
        # a library without its squama_cdef.h beside it is refused with a
        # message that names the missing file, not "not found"
        lib = os.path.join(self.dir, "bare", "libsquama.so.0")
        os.makedirs(os.path.dirname(lib))
        with open(squama.library_path(), "rb") as f, open(lib, "wb") as g:
            g.write(f.read())
        env = dict(os.environ, SQUAMA_LIBRARY=lib)
        r = subprocess.run([sys.executable, "-c", "import squama"], env=env, capture_output=True,
                           text=True, cwd=os.path.join(SRC, "python"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("squama_cdef.h are missing", r.stderr)
        self.assertIn(lib, r.stderr)

    def test_engagement_as_the_cli(self):
        r, rc = self.same_as_cli(os.path.join(EX, "engagement_active.ini"),
                                 {"scale.theta_free_deg": 12}, "act12")
        self.assertEqual(rc, 0)
        s = r.summary
        # typed values, in summary.csv's order
        self.assertEqual(list(s)[:3], ["engaged", "first_contact_t_s", "lost_contact_t_s"])
        self.assertIs(s["engaged"], True)
        self.assertIsInstance(s["steps"], int)
        self.assertIsInstance(s["peak_F_N"], float)
        self.assertIsInstance(s["end_reason"], str)
        ts = r.timeseries
        self.assertEqual(ts["t_s"].dtype, np.float64)
        self.assertEqual(ts["n_contacts"].dtype, np.int64)
        self.assertIn(ts["state"][0], ("none", "stick", "slip"))
        self.assertEqual(len({len(a) for a in ts.values()}), 1)
        # a value set from Python is the run's (and so in its run file)
        self.assertIn("theta_free_deg = 12 ", r.run_ini)

    def test_glass_arm_and_passive_as_the_cli(self):
        self.same_as_cli(os.path.join(EX, "glass_arm_a3.ini"), {"run.t_end_s": 0.05}, "ga")
        self.same_as_cli(os.path.join(EX, "engagement_passive.ini"),
                         {"run.t_end_s": 0.02, "contact.floor": False}, "pas")

    def test_numerical_failure_as_the_cli(self):
        # a step far beyond RK4's limit: the CLI exits 3 and still writes
        # the files; Python raises, or with check=False returns the same
        sets = {"integrator.dt_s": 2e-4, "run.t_end_s": 0.01}
        r, rc = self.same_as_cli(os.path.join(EX, "engagement_active.ini"), sets, "fail")
        self.assertEqual(rc, 3)
        self.assertFalse(r.ok)
        self.assertTrue(r.status.startswith("SQ_ERR_"), r.status)
        self.assertIn("integrator.dt_s", r.message)
        with self.assertRaises(squama.NumericalError) as e:
            squama.run(os.path.join(EX, "engagement_active.ini"), set=sets)
        self.assertEqual(e.exception.result.status, r.status)

    def test_frame(self):
        if not HAVE_PANDAS:
            self.skipTest("pandas is not installed")
        r = squama.run(os.path.join(EX, "glass_arm_a3.ini"), set={"run.t_end_s": 0.01})
        df = r.frame()
        self.assertEqual(list(df.columns), list(r.timeseries))
        self.assertEqual(len(df), len(r.timeseries["t_s"]))

    def test_frames(self):
        out = os.path.join(self.dir, "fr")
        sets = {"run.t_end_s": 0.01}
        cli("run", os.path.join(EX, "glass_arm_a3.ini"), "--out", out, "--quiet", "--no-figures",
            "--set", "run.t_end_s=0.01")
        r = squama.run(os.path.join(EX, "glass_arm_a3.ini"), set=sets, frames=True)
        f = r.frames
        lines = ["t_s,body,node,x_mm,y_mm"] + [
            "%.10g,%s,%d,%.10g,%.10g" % row
            for row in zip(f["t_s"], f["body"], f["node"], f["x_mm"], f["y_mm"])]
        self.assertEqual("\n".join(lines) + "\n", read(os.path.join(out, "frames.csv")))

    def test_bad_input(self):
        with self.assertRaises(squama.InputError) as e:
            squama.run(os.path.join(EX, "engagement_active.ini"), set={"scale.no_such_key": 1})
        self.assertIn("no_such_key", str(e.exception))
        with self.assertRaises(squama.InputError) as e:
            squama.run(os.path.join(EX, "engagement_active.ini"), set={"scale.theta0_deg": 200})
        self.assertIn("theta0_deg", str(e.exception))
        bad = os.path.join(self.dir, "bad.ini")
        with open(bad, "w") as f:
            f.write("[run]\nkind = engagement\nt_end_s = -1\n")
        with self.assertRaises(squama.InputError) as e:
            squama.run(bad)
        self.assertIn("bad.ini:3", str(e.exception))
        self.assertIsInstance(e.exception, ValueError)

    def test_run_object(self):
        run = squama.Run(os.path.join(EX, "engagement_active.ini"))
        self.assertEqual(run.kind, "engagement")
        run["scale.k_base_Nmm_per_rad"] = 5.12
        self.assertEqual(run["scale.k_base_Nmm_per_rad"], 5.12)
        # each key as its own type (a choice read as 0.0 before)
        self.assertEqual((run["path.kind"], run["scale.segments"], run["run.stop_on_lost_contact"]),
                         ("constant_velocity", 8, True))
        self.assertIsInstance(run["scale.segments"], int)
        run["scale.theta_free_deg"] = "initial"  # read back as set, not as the angle it resolves to
        self.assertEqual(run["scale.theta_free_deg"], "initial")
        belly = squama.Run(os.path.join(EX, "belly_drag_backward.ini"))
        belly["scale.3.segments"] = 4  # a numbered scale's key
        self.assertEqual(belly["scale.3.segments"], 4)
        self.assertEqual(squama.key_range("glass_arm.contact_height_mm"), (0.05, 1000.0))
        # a numbered scale's or pillar's key has its section's range, or its own
        self.assertEqual(squama.key_range("scale.3.theta_free_deg"),
                         squama.key_range("scale.theta_free_deg"))
        self.assertEqual(squama.key_range("pillar.2.height_mm"), (0.5, 100.0))
        self.assertEqual(squama._run.value_text(np.float32(12.1)), "12.1")
        # a subnormal time is finite, and out of the key's range (it was "not a finite number")
        with self.assertRaisesRegex(squama.InputError, "out of range"):
            run["run.t_end_s"] = 5e-324
        self.assertIsNone(squama.key_range("path.kind"))
        with self.assertRaises(KeyError):
            run["scale.no_such_key"]
        # a negative zero is written as 0, as the CLI writes it
        self.assertEqual((squama._run.csv_number(-0.0), squama._run.csv_number(0.0)), ("0", "0"))
        self.assertIn("scale.theta_free_deg", run.keys())
        names = [k for k, _, _ in squama.keys()]
        self.assertIn("path.length_unit_mm", names)
        # update() is all or nothing: a refused key, or a refused check, leaves every key as it was
        before = run.to_ini()
        with self.assertRaises(squama.InputError):
            run.update({"scale.k_base_Nmm_per_rad": 7.0, "scale.segments": 3})
        with self.assertRaises(squama.InputError):
            run.update({"scale.k_base_Nmm_per_rad": 7.0, "run.t_end_s": 1e-9})
        self.assertEqual(run.to_ini(), before)
        run.update({"scale.k_base_Nmm_per_rad": 7.0})
        self.assertEqual(run["scale.k_base_Nmm_per_rad"], 7.0)

    def test_interrupt_from_a_callback(self):
        def progress(t, t_end):
            if t > 0.005:
                raise KeyboardInterrupt
        with self.assertRaises(KeyboardInterrupt):
            squama.run(os.path.join(EX, "engagement_active.ini"), progress=progress)

    def test_a_failing_progress_stops_the_run(self):
        # progress returns nothing, so its exception must stop the run
        # through the interrupt: it is raised once, and progress is not
        # called again after it
        calls = []

        def progress(t, t_end):
            calls.append(t)
            if t > 0.005:
                raise RuntimeError("stop here")
        seen = []  # what cffi would print as "Exception ignored" (a TypeError before)
        old_hook = sys.unraisablehook
        sys.unraisablehook = lambda u: seen.append(u.exc_type.__name__)
        try:
            with self.assertRaises(RuntimeError):
                squama.run(os.path.join(EX, "engagement_active.ini"), progress=progress)
        finally:
            sys.unraisablehook = old_hook
        self.assertEqual(seen, [], "tracebacks printed besides the exception raised")
        self.assertLess(calls[-1], 0.01, "the run went on after the exception")
        self.assertEqual(sum(1 for t in calls if t > 0.005), 1)

    def test_bad_text_and_types(self):
        ini = os.path.join(EX, "engagement_active.ini")
        for bad in (ini + "\0junk",):
            with self.assertRaises(ValueError):
                squama.Run(bad)
        r = squama.Run(ini)
        with self.assertRaises(ValueError):
            r["scale.theta0_deg\0x"] = 5
        with self.assertRaises(ValueError):
            r["scale.theta0_deg"] = "5\0junk"
        with self.assertRaises(ValueError):
            squama.keys("bogus")
        with self.assertRaises(TypeError):
            squama.keys(3)
        self.assertTrue(squama.keys("belly"))
        with self.assertRaises(ValueError):
            squama.sweep(os.path.join(EX, "fig7_sweep_quick.ini"), threads=-1)

    def test_tracker_units_from_the_header(self):
        # a Tracker export in s and m, and a run file that names no unit:
        # the base travels the track's 2.5 mm, not 2.5 um
        d = os.path.join(self.dir, "trk")
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "track.txt"), "w") as f:
            f.write("mass A\nt (s)\tx (m)\ty (m)\n")
            for k in range(11):
                f.write(("%.3f\t%.5f\t0,00000\n" % (k * 0.001, 0.010 + 0.00025 * k))
                        .replace(".", ","))
        ini = os.path.join(d, "r.ini")
        with open(os.path.join(EX, "engagement_active.ini")) as f, open(ini, "w") as g:
            text = f.read().replace("kind = constant_velocity\nvx_mm_s = 26.2",
                                    "kind = table\nfile = track.txt")
            g.write(text.replace("t_end_s = 0.3", "t_end_s = 0.012"))
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            r = squama.run(ini, check=False)
        self.assertTrue(any("units from its header" in str(x.message) for x in w),
                        [str(x.message) for x in w])
        # the track is linear: 0.25 mm per ms, read as metres (not as mm)
        t, bx = r.timeseries["t_s"], r.timeseries["base_x_mm"]
        self.assertGreater(t[-1], 0.004)
        inside = t <= 0.010
        self.assertLess(np.max(np.abs((bx - bx[0] - 250.0 * t)[inside])), 1e-9)
        # and the CLI says the same and writes the same
        out = os.path.join(self.dir, "trk_out")
        rc, err = cli("run", ini, "--out", out, "--quiet", "--no-figures")
        self.assertIn("units from its header", err)
        self.assertEqual(r.timeseries_csv(), read(os.path.join(out, "timeseries.csv")))


class Sweeps(unittest.TestCase):
    def test_sweep_csv_as_the_cli(self):
        with tempfile.TemporaryDirectory() as d:
            ini = os.path.join(d, "sw.ini")
            with open(os.path.join(EX, "fig7_sweep_quick.ini")) as f, open(ini, "w") as g:
                g.write(f.read().replace("t_end_s = 0.2", "t_end_s = 0.02")
                        .replace("count1 = 7", "count1 = 3").replace("count2 = 6", "count2 = 2"))
            rc, err = cli("sweep", ini, "--out", os.path.join(d, "sw"), "--quiet", "--threads", "2")
            self.assertEqual(rc, 0, err)
            done = []
            s = squama.sweep(ini, threads=2, progress=lambda k, n: done.append((k, n)))
            self.assertEqual(s.csv, read(os.path.join(d, "sw", "sweep.csv")))
            self.assertEqual(s.shape, (3, 2))
            self.assertEqual(done[-1], (6, 6))
            self.assertEqual(s.params, ["scale.theta_free_deg", "scale.k_base_Nmm_per_rad"])
            g = s.grid("scale.k_base_Nmm_per_rad")
            self.assertTrue(np.all(g[0] == g[1]))  # the last parameter varies fastest
            self.assertEqual(s.columns["engaged"].dtype, bool)
            # one thread gives the same file
            self.assertEqual(squama.sweep(ini, threads=1).csv, s.csv)
            # set= is the command's --set: the same file, a swept key refused
            rc, err = cli("sweep", ini, "--out", os.path.join(d, "sw_set"), "--quiet",
                          "--set", "scale.theta0_deg=6")
            self.assertEqual(rc, 0, err)
            s6 = squama.sweep(ini, threads=2, set={"scale.theta0_deg": 6})
            self.assertEqual(s6.csv, read(os.path.join(d, "sw_set", "sweep.csv")))
            self.assertNotEqual(s6.csv, s.csv)
            with self.assertRaises(squama.InputError) as e:
                squama.sweep(ini, set={"scale.k_base_Nmm_per_rad": 5})
            self.assertIn("scale.k_base_Nmm_per_rad is swept (param2)", str(e.exception))
            with self.assertRaises(squama.InputError):
                squama.sweep(ini, set={"scale.theta0_deg": 1e9})

    def test_sweep_stops_when_progress_raises(self):
        # an exception from the progress callback (or Ctrl-C) stops the
        # sweep: the queued points do not run
        with tempfile.TemporaryDirectory() as d:
            ini = os.path.join(d, "sw.ini")
            with open(os.path.join(EX, "fig7_sweep_quick.ini")) as f, open(ini, "w") as g:
                g.write(f.read().replace("t_end_s = 0.2", "t_end_s = 0.02"))
            calls = []

            def progress(k, n):
                calls.append(k)
                raise KeyboardInterrupt

            with self.assertRaises(KeyboardInterrupt):
                squama.sweep(ini, threads=2, progress=progress)
            self.assertLess(len(calls), 10)  # of 42: at most the points already started

    def test_refined_sweep_as_the_cli(self):
        with tempfile.TemporaryDirectory() as d:
            ini = os.path.join(d, "sw.ini")
            with open(os.path.join(EX, "fig7_sweep_quick.ini")) as f, open(ini, "w") as g:
                g.write(f.read().replace("t_end_s = 0.2", "t_end_s = 0.02")
                        .replace("count1 = 7", "count1 = 3").replace("count2 = 6", "count2 = 2")
                        + "refine_levels = 2\nrefine_tol_mm = 0.02\nrefine_params = scale.theta_free_deg\n")
            rc, err = cli("sweep", ini, "--out", os.path.join(d, "sw"), "--quiet", "--threads", "2")
            self.assertEqual(rc, 0, err)
            s = squama.sweep(ini, threads=2)
            self.assertEqual(s.csv, read(os.path.join(d, "sw", "sweep.csv")))
            lv = s.columns["level"]
            self.assertTrue(np.all(lv[:6] == 0) and lv.max() == 2)  # the grid, then the levels
            self.assertEqual(s.grid("level").shape, (3, 2))


class Sensitivity(unittest.TestCase):
    INI = """
[sensitivity]
parameters = start.F0_N, scale.k_base_Nmm_per_rad
lower = 0.05, 2
upper = 0.3, 12
samples = 4
bootstrap = 20
"""

    def test_sensitivity_as_the_cli(self):
        with tempfile.TemporaryDirectory() as d:
            ini = os.path.join(d, "s.ini")
            with open(os.path.join(EX, "engagement_active.ini")) as f, open(ini, "w") as g:
                g.write(f.read().replace("t_end_s = 0.3", "t_end_s = 0.02") + self.INI)
            rc, err = cli("sensitivity", ini, "--out", os.path.join(d, "s"), "--quiet",
                          "--threads", "2", "--no-figures")
            self.assertEqual(rc, 0, err)
            done = []
            z = squama.sensitivity(ini, threads=2, progress=lambda k, n: done.append((k, n)))
            for name, text in (("sobol.csv", z.sobol_csv), ("outputs.csv", z.outputs_csv),
                               ("samples.csv", z.samples_csv)):
                self.assertEqual(text, read(os.path.join(d, "s", name)), name)
            self.assertEqual(done[-1], (16, 16))  # 4 samples x (2 + 2) runs
            self.assertEqual(z.params, ["start.F0_N", "scale.k_base_Nmm_per_rad"])
            self.assertEqual(z.outputs, ["max_horizontal_disp_mm", "peak_F_N", "engaged"])
            self.assertEqual(list(z.columns["matrix"][:4]), ["A", "B", "AB1", "AB2"])
            # AB1 takes parameter 1 from B and the rest from A, exactly
            c = z.columns
            self.assertEqual(c["start.F0_N"][2], c["start.F0_N"][1])
            self.assertEqual(c["scale.k_base_Nmm_per_rad"][2], c["scale.k_base_Nmm_per_rad"][0])
            self.assertTrue(np.all((c["start.F0_N"] >= 0.05) & (c["start.F0_N"] <= 0.3)))
            self.assertEqual(z.stats["engaged"]["runs"], 16)
            v = z.indices["max_horizontal_disp_mm"]["start.F0_N"]
            self.assertEqual(sorted(v), sorted(["S1", "S1_lo", "S1_hi", "ST", "ST_lo", "ST_hi"]))
            self.assertEqual(squama.sensitivity(ini, threads=1).sobol_csv, z.sobol_csv)
            # set= is the command's --set; a parameter of the design is refused
            rc, err = cli("sensitivity", ini, "--out", os.path.join(d, "s6"), "--quiet",
                          "--no-figures", "--set", "scale.theta0_deg=6")
            self.assertEqual(rc, 0, err)
            z6 = squama.sensitivity(ini, threads=2, set={"scale.theta0_deg": 6})
            self.assertEqual(z6.samples_csv, read(os.path.join(d, "s6", "samples.csv")))
            self.assertNotEqual(z6.samples_csv, z.samples_csv)
            with self.assertRaises(squama.InputError) as e:
                squama.sensitivity(ini, set={"start.F0_N": 0.1})
            self.assertIn("start.F0_N is a parameter of the design", str(e.exception))

    def test_sensitivity_without_estimate(self):
        # every run fails (an unstable step): the command exits 3, and so
        # sensitivity() raises, with the study as .result (it returned NaNs)
        with tempfile.TemporaryDirectory() as d:
            ini = os.path.join(d, "s.ini")
            with open(os.path.join(EX, "engagement_active.ini")) as f, open(ini, "w") as g:
                g.write(f.read().replace("t_end_s = 0.3", "t_end_s = 0.02")
                        .replace("dt_s = 5e-7", "dt_s = 4e-5") + self.INI)
            with self.assertRaises(squama.NumericalError) as e:
                squama.sensitivity(ini, threads=np.int64(1))  # a numpy count is a count
            self.assertIn("no estimate", str(e.exception))
            self.assertTrue(e.exception.status.startswith("SQ_ERR_"), e.exception.status)
            z = e.exception.result
            self.assertEqual(z.stats["engaged"]["base_samples_used"], 0)
            # why each run failed, as the command says it
            self.assertEqual(sorted(z.failures), list(range(len(z.columns["status"]))))
            self.assertIn("dt_s", next(iter(z.failures.values())))
            self.assertTrue(all(s != "ok" for s in z.columns["status"]))
            z2 = squama.sensitivity(ini, threads=1, check=False)
            self.assertEqual(z2.sobol_csv, z.sobol_csv)

    def test_bad_sensitivity_file(self):
        with tempfile.TemporaryDirectory() as d:
            ini = os.path.join(d, "s.ini")
            with open(os.path.join(EX, "engagement_active.ini")) as f, open(ini, "w") as g:
                g.write(f.read() + self.INI.replace("upper = 0.3, 12", "upper = 0.3"))
            with self.assertRaises(squama.InputError) as e:
                squama.sensitivity(ini)
            self.assertIn("s.ini", str(e.exception))


def loaded_pillar():
    """The 8-segment pillar under a 0.1 N tip load ramped over 2 ms
    (examples/c/pillar.c): the model and the pillar's body index."""
    w = squama.World()
    p = w.add_pillar(segments=8)
    w.add_load(p, segment=8, r_mm=w.segment(p, 8)["length_mm"], fx_N=0.1, ramp_s=2e-3)
    return w.build(), p


class Worlds(unittest.TestCase):
    def test_contact_events_field(self):
        # sqIntegratorDef.contact_events: RK4 takes it, rkf45 refuses it by name
        w = squama.World()
        w.add_pillar(segments=8)
        m = w.build()
        m.integrator("rk4", dt_s=1e-6, contact_events=1)
        with self.assertRaises(squama.InputError) as e:
            m.integrator("rkf45", dt_s=1e-6, contact_events=1)
        self.assertIn("contact_events is for rk4", str(e.exception))
        r = squama.run(os.path.join(EX, "engagement_active.ini"),
                       set={"run.t_end_s": "0.002", "integrator.contact_events": "true"})
        self.assertTrue(r.values["engaged"])

    def test_auto_method(self):
        # integrator.method = auto: by name, its switch_ratio checked, its split counted
        w = squama.World()
        w.add_pillar(segments=8)
        m = w.build()
        m.integrator("auto", dt_s=5e-7, abs_tol=1e-6, rel_tol=1e-6, switch_ratio=8)
        with self.assertRaises(squama.InputError) as e:
            m.integrator("auto", dt_s=5e-7, abs_tol=1e-6, rel_tol=1e-6, switch_ratio=0.5)
        self.assertIn("switch_ratio", str(e.exception))
        r = squama.run(os.path.join(EX, "engagement_active.ini"),
                       set={"run.t_end_s": "0.004", "integrator.method": "auto",
                            "integrator.abs_tol": "1e-6", "integrator.rel_tol": "1e-6"})
        v = r.values
        self.assertTrue(v["engaged"])
        self.assertGreater(v["switches"], 0)
        self.assertGreater(v["rk4_steps"], 0)
        self.assertLess(v["rk4_steps"], v["steps"])
        # integrator.contact_events reaches its RK4 stints: they locate switches
        ev = squama.run(os.path.join(EX, "engagement_active.ini"),
                        set={"run.t_end_s": "0.004", "integrator.method": "auto",
                             "integrator.abs_tol": "1e-6", "integrator.rel_tol": "1e-6",
                             "integrator.contact_events": "true"}).values
        self.assertEqual(v["events"], 0)  # no root in the implicit stretches of these 4 ms
        self.assertGreater(ev["events"], 0)
        self.assertNotEqual(ev["steps"], v["steps"])
        # RK4's stability check runs on a stint's first step: a dt_s beyond
        # RK4's limit (about 1.6 us here) is refused, not integrated to NaN
        u = squama.run(os.path.join(EX, "engagement_active.ini"), check=False,
                       set={"run.t_end_s": "0.004", "integrator.method": "auto",
                            "integrator.dt_s": "3e-6", "integrator.abs_tol": "1e-6",
                            "integrator.rel_tol": "1e-6"})
        self.assertEqual(u.values["end_reason"], "SQ_ERR_UNSTABLE")

    def test_auto_rescues_a_failed_implicit_step(self):
        # an implicit step that fails (here its step collapses at a minimum
        # step of 0.1 ms) is taken by RK4 in the automatic method: the pillar
        # under a dead tip load settles where RK4 puts it, and Clapeyron holds
        m, p = loaded_pillar()
        tol = dict(abs_tol=1e-6, rel_tol=1e-6, min_dt_s=1e-4)
        # (the implicit method alone would collapse at its first step, and
        # is refused such a minimum step; auto keeps it)
        with self.assertRaises(ValueError) as e:
            m.integrator("implicit", dt_s=1e-6, **tol)
        self.assertIn("min_dt = 0.0001 s is above the first step dt = 1e-06 s", str(e.exception))
        s, r = m.state(), m.state()
        m.integrator("auto", dt_s=1e-6, **tol).advance(s, 20e-3)
        m.integrator("rk4", dt_s=1e-6).advance(r, 20e-3)
        x, xr = s.node(p, 8)[0], r.node(p, 8)[0]
        self.assertAlmostEqual(x, xr, delta=1e-5 * xr)
        en = s.energy()
        self.assertAlmostEqual(en["spring_mJ"] / (0.5 * 0.1 * x), 1.0, delta=0.01)

    def test_auto_stint_is_its_own_states(self):
        # one automatic integrator, stopped in an RK4 stint on one state and
        # then given a fresh one, steps the fresh one exactly as a new
        # integrator does: a stint goes on only on the state it left
        m, p = loaded_pillar()
        tol = dict(abs_tol=1e-6, rel_tol=1e-6)
        shared, first = m.integrator("auto", dt_s=1e-6, **tol), m.state()
        for _ in range(10):
            shared.step(first, 1.0)
        steps = [first.time_s]
        shared.step(first, 1.0)  # still in the stint: one RK4 step
        self.assertAlmostEqual(first.time_s - steps[0], 1e-6, delta=1e-12)
        again, fresh = m.state(), m.state()
        shared.advance(again, 5e-3)
        m.integrator("auto", dt_s=1e-6, **tol).advance(fresh, 5e-3)
        self.assertEqual(again.steps, fresh.steps)
        self.assertEqual(list(again.vector()), list(fresh.vector()))

    def test_energy_check_is_its_own_states(self):
        # RK4's energy check (an unloaded pillar: energy must not grow) of
        # one integrator holds each state to its own energy: a state bent
        # further than the one before it is not a growth of energy
        w = squama.World()
        w.add_pillar(segments=8)
        m = w.build()

        def bent(rad):
            s = m.state()
            y = list(s.vector())
            for j in range(8):
                y[j] = rad * (j + 1) / 8
            s.set_vector(0.0, y)
            return s

        rk4 = m.integrator("rk4", dt_s=1e-6)
        low, high, alone = bent(0.01), bent(0.03), bent(0.03)
        rk4.advance(low, 2e-3)
        rk4.advance(high, 2e-3)
        m.integrator("rk4", dt_s=1e-6).advance(alone, 2e-3)
        self.assertEqual(list(high.vector()), list(alone.vector()))
        # and a state set from outside between steps starts afresh too
        rk4.advance(low, 3e-3)
        low.set_vector(low.time_s, list(bent(0.03).vector()))
        rk4.advance(low, 4e-3)

    def test_states_stepped_in_turn(self):
        # two states stepped in turn by one integrator: RK4 (which keeps
        # nothing of its own between steps) and rkf45 (whose GSL memory
        # starts again from each state's own step) give each the bits it
        # gets alone; the implicit method restarts on each, and stays within
        # its tolerance of the state alone
        m, p = loaded_pillar()
        tol = dict(abs_tol=1e-6, rel_tol=1e-6)
        for kind, kw in (("rk4", {}), ("rkf45", tol), ("implicit", tol)):
            shared, a, b = m.integrator(kind, dt_s=1e-6, **kw), m.state(), m.state()
            while a.time_s < 5e-3:
                shared.step(a, 5e-3)
                shared.step(b, 5e-3)
            alone = m.state()
            m.integrator(kind, dt_s=1e-6, **kw).advance(alone, 5e-3)
            if kind == "implicit":
                self.assertAlmostEqual(a.node(p, 8)[0], alone.node(p, 8)[0], delta=1e-4)
            else:
                self.assertEqual(list(a.vector()), list(alone.vector()), kind)
                self.assertEqual(a.steps, alone.steps, kind)

    def test_energy_check_of_states_stepped_in_turn(self):
        # RK4 beyond its stability limit (the limit check off), on an
        # unloaded bent pillar: the energy check stops it at the same time
        # whether or not another state is stepped in turn
        w = squama.World()
        w.add_pillar(segments=8)
        m = w.build()
        dt = 2.9 / m.max_frequency_rad_s()  # beyond RK4's 2.785 / w

        def bent():
            s = m.state()
            y = list(s.vector())
            for j in range(8):
                y[j] = 0.03 * (j + 1) / 8
            s.set_vector(0.0, y)
            return s

        ends = []
        for in_turn in (False, True):
            rk4, a, b = m.integrator("rk4", dt_s=dt, check_stability=0, check_every=10), bent(), bent()
            with self.assertRaises(squama.StepError) as e:
                for _ in range(200000):
                    rk4.step(a, 1.0)
                    if in_turn:
                        rk4.step(b, 1.0)
            self.assertIn("SQ_ERR_ENERGY", str(e.exception))
            ends.append(a.time_s)
        self.assertEqual(ends[0], ends[1])

    def test_a_state_set_to_its_own_values_starts_afresh(self):
        # set from outside, even to the values it had, a state starts as
        # with a new integrator (its contact history was cleared by the set)
        m, p = loaded_pillar()
        tol = dict(abs_tol=1e-6, rel_tol=1e-6)
        for kind in ("auto", "implicit", "rkf45"):
            shared, x = m.integrator(kind, dt_s=1e-6, **tol), m.state()
            for _ in range(10):
                shared.step(x, 1.0)
            y = x.copy()
            x.set_vector(x.time_s, list(x.vector()))
            y.set_vector(y.time_s, list(y.vector()))
            shared.advance(x, 5e-3)
            m.integrator(kind, dt_s=1e-6, **tol).advance(y, 5e-3)
            self.assertEqual(list(x.vector()), list(y.vector()), kind)
            self.assertEqual(x.steps, y.steps, kind)

    def test_pillar_as_the_c_example(self):
        # examples/c/pillar.c, from Python: the same numbers
        m, p = loaded_pillar()
        s = m.state()
        rk4 = m.integrator("rk4", dt_s=1e-6)
        rk4.advance(s, 20e-3)
        x, y = s.node(p, 8)
        exe = os.environ.get("SQUAMA_EXAMPLE_C")
        if exe:
            out = subprocess.run([exe], capture_output=True, text=True).stdout
            self.assertIn("tip at x = %.5f mm" % x, out)
            self.assertIn("%d RK4 steps" % s.steps, out)
        # near rest under a dead load the spring holds half the work the
        # load did (Clapeyron: U = F x / 2 for a linear structure)
        e = s.energy()
        self.assertLess(e["kinetic_mJ"], 1e-9)
        self.assertAlmostEqual(e["spring_mJ"] / (0.5 * 0.1 * x), 1.0, delta=0.01)
        self.assertAlmostEqual(e["load_mJ"], -0.1 * x, places=12)

    def test_step_and_state(self):
        w = squama.World()
        w.add_body([dict(length_mm=1.0, thickness_mm=0.12, width_mm=24.2)] * 4,
                   name="rod", youngs_modulus_MPa=2280, density_kg_m3=1390,
                   base_stiffness_Nmm_per_rad=5.0, initial_direction_deg=80)
        m = w.build()
        self.assertEqual((m.body_count, m.dof, m.body_name(0)), (1, 4, "rod"))
        s = m.state()
        rk4 = m.integrator("rk4", dt_s=2.5e-7)
        e0 = sum(s.energy().values())
        for _ in range(8000):
            rk4.step(s, 1.0)
        self.assertAlmostEqual(s.time_s, 2e-3, places=12)
        # undamped, unloaded: the energy of the released spring is kept (to
        # RK4's small dissipation at this step)
        e1 = sum(s.energy().values())
        self.assertGreater(e0, 0)
        self.assertGreater(s.energy()["kinetic_mJ"], 0.01 * e0)
        self.assertAlmostEqual(e1 / e0, 1.0, delta=1e-5)
        y = s.vector()
        s2 = s.copy()
        s2.set_vector(s.time_s, y)
        self.assertTrue(np.array_equal(s2.vector(), y))
        with self.assertRaises(squama.InputError):
            squama.World().build()
        # a state of another model, of the same size, is refused, not stepped
        w2 = squama.World()
        for name in ("a", "b"):
            w2.add_body([dict(length_mm=1.0, thickness_mm=0.12, width_mm=24.2)] * 2, name=name,
                        youngs_modulus_MPa=2280, density_kg_m3=1390,
                        base_stiffness_Nmm_per_rad=5.0)
        m2 = w2.build()
        self.assertEqual(m2.dof, m.dof)
        with self.assertRaises(ValueError):
            m2.integrator("rk4", dt_s=2.5e-7).step(s, 1.0)
        # a body, node or segment the model does not have is an IndexError
        # (the library reads NaN; it indexed past its arrays before)
        for call in (lambda: s.node(1, 0), lambda: s.node(0, 5), lambda: s.node(-1, 0),
                     lambda: s.angle_rad(0, 0), lambda: s.angle_rad(0, 5),
                     lambda: m.segment_count(9), lambda: m.body_name(9),
                     lambda: m.body_name(-1), lambda: m.segment(1, 1)):
            with self.assertRaises(IndexError):
                call()
        self.assertEqual(s.node(np.int64(0), np.int64(4)), s.node(0, 4))
        self.assertEqual(m.segment_count(np.int64(0)), 4)
        # a time or value that is not finite is a ValueError (advance to
        # infinity never ended; a NaN in set_vector said only SQ_ERR_INPUT)
        with self.assertRaises(ValueError):
            rk4.advance(s, float("inf"))
        with self.assertRaises(ValueError):
            s.set_vector(0.0, [float("nan")] * len(y))
        # step to NaN names the time (it blamed the state's model); to inf: no limit
        with self.assertRaisesRegex(ValueError, "t_max_s = nan"):
            rk4.step(s, float("nan"))
        t0 = s.time_s
        rk4.step(s, float("inf"))
        self.assertAlmostEqual(s.time_s - t0, 2.5e-7, delta=1e-15)

    def test_definitions_checked_in_python(self):
        # what cffi would take and the library then read past: refused by name
        with self.assertRaisesRegex(ValueError, "3, 2 and 3 values"):
            squama.World().add_pillar(path=dict(kind="table", t_s=[0, 1e-3, 2e-3],
                                                dx_mm=[0, 1], dy_mm=[0, 0, 0]))
        with self.assertRaisesRegex(ValueError, "dx_mm, dy_mm missing"):
            squama.World().add_pillar(path=dict(kind="table", t_s=[0, 1e-3]))
        for field in ({"segment_count": 100}, {"segment_count": 4}):
            with self.assertRaisesRegex(TypeError, "segment_count"):
                squama.World().add_pillar(**field)
        with self.assertRaisesRegex(ValueError, "material = 'steel': one of scale, plastic"):
            squama.World().add_pillar(material="steel")
        with self.assertRaisesRegex(ValueError, "path kind = 'const'"):
            squama.World().add_pillar(path=dict(kind="const"))
        with self.assertRaisesRegex(ValueError, "segments = 1000000000000"):
            squama.World().add_pillar(segments=10**12)
        with self.assertRaisesRegex(ValueError, "two values"):
            squama.World(gravity_mm_s2=(-9806.65,))
        with self.assertRaises(IndexError):
            squama.World().segment(3, 1)
        with self.assertRaisesRegex(TypeError, "a dict"):
            squama.run(os.path.join(EX, "engagement_active.ini"), set=[("a", 1)])
        # a good table still builds and is followed
        w = squama.World()
        p = w.add_pillar(path=dict(kind="table", t_s=[0, 1e-3, 2e-3], dx_mm=[0, 1, 2],
                                   dy_mm=[0, 0, 0]))
        m = w.build()
        s = m.state()
        m.integrator("rk4", dt_s=1e-6).advance(s, 1e-3)
        self.assertAlmostEqual(s.node(p, 0)[0], 1.0, places=9)

    def test_ctrl_c_stops_a_long_advance(self):
        # Ctrl-C (here interrupt_main, which Python handles as SIGINT)
        # stops an advance of an hour within a part of _ADVANCE_STEPS
        # steps, the state at a step; advancing on reaches the bits of an
        # advance never stopped
        import _thread
        import threading
        import time
        m, p = loaded_pillar()
        rk4 = m.integrator("rk4", dt_s=1e-7)
        s = m.state()
        timer = threading.Timer(0.3, _thread.interrupt_main)
        t0 = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                rk4.advance(s, 100.0)  # 1e9 steps: an hour
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - t0, 10.0)
        self.assertGreater(s.time_s, 0.0)
        self.assertLess(s.time_s, 1.0)
        self.assertGreater(s.steps, 0)
        t_on = s.time_s + 5e-3  # on from where it stopped, however far that was
        rk4.advance(s, t_on)
        alone = m.state()
        m.integrator("rk4", dt_s=1e-7).advance(alone, t_on)
        self.assertEqual(list(s.vector()), list(alone.vector()))
        self.assertEqual(s.steps, alone.steps)

    def test_one_integrator_two_threads(self):
        # one Integrator stepping two states from two threads: they take
        # turns, and each state ends as if stepped alone (its buffers were
        # shared mid-step: wrong states, or spurious StepErrors)
        import threading
        m, p = loaded_pillar()
        shared = m.integrator("rk4", dt_s=1e-6)
        states = [m.state(), m.state()]
        def go(s):
            t = 0.0
            while t < 5e-3 - 1e-12:
                t += 1e-4
                shared.advance(s, t)
        th = [threading.Thread(target=go, args=(s,)) for s in states]
        for t in th:
            t.start()
        for t in th:
            t.join()
        alone = m.state()
        # the same chunks, one thread, its own integrator
        own = m.integrator("rk4", dt_s=1e-6)
        t = 0.0
        while t < 5e-3 - 1e-12:
            t += 1e-4
            own.advance(alone, t)
        for s in states:
            self.assertEqual(list(s.vector()), list(alone.vector()))


class Example(unittest.TestCase):
    def test_fig5_script(self):
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            self.skipTest("matplotlib is not installed")
        with tempfile.TemporaryDirectory() as d:
            env = dict(os.environ, PYTHONPATH=os.path.join(SRC, "python"))
            p = subprocess.run([sys.executable, os.path.join(SRC, "python", "examples", "fig5.py"),
                                "--out", d, "--t-end-s", "0.02"], capture_output=True, text=True,
                               env=env)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(d, "fig5_py.png"), "rb") as f:
                png = f.read()
            self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
            self.assertGreater(len(png), 20000)  # drawn, not blank
            with open(os.path.join(d, "fig5_py.pdf"), "rb") as f:
                self.assertEqual(f.read(5), b"%PDF-")


if __name__ == "__main__":
    unittest.main(verbosity=1)
