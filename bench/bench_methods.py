#!/usr/bin/env python3
"""bench_methods.py: RK4, the implicit and the automatic method side by side
(issue 11, items 3 and 6; docs/benchmarks.md#rk4-the-implicit-and-the-automatic-method-issue-11).

For each shipped example named, in one session and alternating (so that the
machine's load falls on all methods alike): RK4 at 1 us (the largest stable
step of the engagement), RK4 at the example's own step (0.5 us) and
integrator.method = implicit at abs_tol = rel_tol = TOL, and
integrator.method = auto at 0.5 us and each --auto-tol.  The wall time is
the integration's (sq_drive's), the best of --reps runs; steps, right-hand
sides, Jacobians and contact events are the run's own counts.  Prints a
Markdown table and the speed-ups of the implicit and automatic methods over
RK4 at 1 us and at 0.5 us.

usage: bench/bench_methods.py [--examples NAME,...] [--reps N] [--tol TOL,...]
                              [--auto-tol TOL,...]
Runs through the Python package (python/squama over build/libsquama.so, or
SQUAMA_LIBRARY).
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(SRC, "python"))
import squama  # noqa: E402

EX = os.path.join(SRC, "examples")
DEFAULT = "engagement_active,engagement_passive,glass_arm_a3,glass_arm_a3.5"


def methods(tols, auto_tols):
    return [("RK4 1 us", {"integrator.method": "rk4", "integrator.dt_s": "1e-6"}),
            ("RK4 0.5 us", {"integrator.method": "rk4", "integrator.dt_s": "5e-7"})] + [
            ("implicit %s" % tol, {"integrator.method": "implicit", "integrator.abs_tol": tol,
                                   "integrator.rel_tol": tol}) for tol in tols.split(",")] + [
            ("auto %s" % tol, {"integrator.method": "auto", "integrator.dt_s": "5e-7",
                               "integrator.abs_tol": tol, "integrator.rel_tol": tol})
            for tol in auto_tols.split(",") if tol]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--examples", default=DEFAULT)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--tol", default="1e-5", help="one implicit run per tolerance; the ratios use the first")
    ap.add_argument("--auto-tol", default="1e-6",
                    help="one run of the automatic method (RK4 at 0.5 us) per tolerance; '' = none")
    a = ap.parse_args()
    ms = methods(a.tol, a.auto_tol)
    print("| example | method | wall (s) | steps | right-hand sides | Jacobians | events | "
          "max_horizontal_disp_mm | peak_F_N | end |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---|")
    ratios = []
    for name in a.examples.split(","):
        ini = os.path.join(EX, name + ".ini")
        best, vals = {}, {}
        for _ in range(a.reps):
            for label, sets in ms:
                r = squama.run(ini, set=sets, check=False)
                if label not in best or r.wall_s < best[label]:
                    best[label] = r.wall_s
                vals[label] = r.values
        for label, _ in ms:
            v = vals[label]
            print("| %s | %s | %.3f | %d | %d | %d | %d | %.5f | %.4f | %s |" % (
                name, label, best[label], v["steps"], v["rhs_evals"], v.get("jac_evals") or 0,
                v.get("events") or 0, v["max_horizontal_disp_mm"], v["peak_F_N"], v["end_reason"]))
        for label, _ in ms[2:]:
            if label == ms[2][0] or label.startswith("auto"):
                ratios.append((name, label, best[ms[0][0]] / best[label],
                               best[ms[1][0]] / best[label]))
    print()
    for name, label, r1, r05 in ratios:
        print("%s: %s is %.2fx as fast as RK4 at 1 us, %.2fx as fast as RK4 at 0.5 us"
              % (name, label, r1, r05))


if __name__ == "__main__":
    main()
