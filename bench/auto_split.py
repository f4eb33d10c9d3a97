#!/usr/bin/env python3
"""auto_split.py: where the automatic method's work goes on Fig. 7 points
(issue 11; docs/benchmarks.md#where-the-automatic-methods-work-goes).

Runs the points of the 40 Fig. 7 accuracy cases (free angle 0, 4, 8, 10,
12, 14, 20, 30 deg x base stiffness 1, 3.5, 6, 9, 12 N*mm/rad; or --points)
with the run of a Fig. 7 sweep file (default examples/fig7_sweep_41.ini,
integrator.method = auto), and splits the right-hand sides the runs took:
RK4's stints (4 a step), the Jacobians (2 dof each, by forward
differences) and the implicit stages (the rest).  The counts are the runs'
own result values (steps, rk4_steps, rhs_evals, jac_evals, restarts,
switches), so the split is exact; the wall time is this machine's and
means nothing across sessions.

usage: bench/auto_split.py [--file FILE.ini] [--points TH:K,...] [--set KEY=VALUE ...]
Runs through the Python package (python/squama over build/libsquama.so, or
SQUAMA_LIBRARY).
"""
import argparse
import itertools
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(SRC, "python"))
import squama  # noqa: E402

THETAS = (0, 4, 8, 10, 12, 14, 20, 30)
KS = (1, 3.5, 6, 9, 12)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--file", default=os.path.join(SRC, "examples", "fig7_sweep_41.ini"))
    ap.add_argument("--points", help="TH:K,... (deg:N*mm/rad); default the 40 accuracy points")
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE, on every point")
    a = ap.parse_args()
    pts = ([tuple(float(v) for v in p.split(":")) for p in a.points.split(",")] if a.points
           else list(itertools.product(THETAS, KS)))
    # the sweep file's run, without its [sweep] section (a run file of one point)
    with open(a.file) as f:
        text = f.read()
    head = text.split("[sweep]")[0]
    tmp = os.path.join(os.environ.get("TMPDIR", "/tmp"), "auto_split_%d.ini" % os.getpid())
    with open(tmp, "w") as f:
        f.write(head)
    try:
        base = squama.Run(tmp)
    finally:
        os.remove(tmp)
    base.update(dict(s.split("=", 1) for s in a.set))
    keys = ("steps", "rk4_steps", "rhs_evals", "jac_evals", "restarts", "switches")
    tot = dict.fromkeys(keys, 0)
    t0 = time.time()
    for th, k in pts:
        r = base.copy()
        r.update({"scale.theta_free_deg": th, "scale.k_base_Nmm_per_rad": k})
        res = r.execute(check=False)
        for key in keys:
            tot[key] += int(res.values[key])
    wall = time.time() - t0
    # a Jacobian takes 2 dof right-hand sides: a flexible scale and pillar
    # have one degree of freedom a segment (an engagement has no carrier)
    per_jac = 2 * (base["scale.segments"] + base["pillar.segments"])
    rk4 = 4 * tot["rk4_steps"]
    jac = per_jac * tot["jac_evals"]
    stages = tot["rhs_evals"] - rk4 - jac
    imp_steps = tot["steps"] - tot["rk4_steps"]
    print("%d points of %s%s, %.1f s" % (len(pts), os.path.basename(a.file),
                                          " with " + " ".join(a.set) if a.set else "", wall))
    print("| | count | right-hand sides | share |")
    print("|---|---:|---:|---:|")
    print("| RK4 steps (stints) | %d | %d | %.1f %% |" % (tot["rk4_steps"], rk4, 100.0 * rk4 / tot["rhs_evals"]))
    print("| Jacobians | %d | %d | %.1f %% |" % (tot["jac_evals"], jac, 100.0 * jac / tot["rhs_evals"]))
    print("| implicit steps (stages) | %d | %d | %.1f %% |" % (imp_steps, stages,
                                                             100.0 * stages / tot["rhs_evals"]))
    print("| all | %d steps | %d | |" % (tot["steps"], tot["rhs_evals"]))
    print("restarts %d, hand-overs to RK4 %d; %.1f right-hand sides an implicit step"
          % (tot["restarts"], tot["switches"], stages / max(imp_steps, 1)))


if __name__ == "__main__":
    main()
