#!/usr/bin/env python3
"""accuracy.py: a candidate integrator against RK4 at a quarter of its
largest stable step (issue 11, item 2; docs/benchmarks.md#accuracy).

Cases: the shipped engagement, glass-arm and load-cell examples and 40
points of the Fig. 7 map (examples/fig7_sweep.ini without its [sweep]
section: theta_free 0, 4, 8, 10, 12, 14, 20, 30 deg x k_base 1, 3.5, 6, 9,
12 N*mm/rad).

Reference: RK4 at dt_ref = the output interval divided by the smallest
whole number that makes it at most a quarter of the largest stable RK4 step
(the smallest min_stable_dt_s of an RK4 run at the example's own step), so
that both runs sample the same output times.

Bounds (each printed as a ratio error / bound; <= 1 passes):
  summary      the same end_reason and engaged; max_horizontal_disp_mm
               within max(0.5 %, 2 um); peak_F_N within 2 %
  time series  at every common output time: *_mm columns within
               max(0.5 % of the column's largest |value|, 2 um), *_deg within
               0.5 % of its largest |value|, *_N within 2 % of its largest
               |value| (t_s, counts and labels are not compared; a row where
               only one run has a value, e.g. a contact place, is counted
               apart as a one-sided row and does not fail)

usage: bench/accuracy.py [--candidate implicit:TOL | auto:TOL | rk4:FACTOR | rk4:example | rk4ev:example |
                          rk4dt:DT]
                         [--cases NAME,...] [--cache DIR] [--csv OUT] [--check-reference]
  implicit:TOL   integrator.method = implicit, abs_tol = rel_tol = TOL (default 1e-5)
  rk4:FACTOR     RK4 at FACTOR times the reference's step (rk4:0.5: the
                 reference's own convergence)
  rk4:example    RK4 at the example's own step
  rk4ev:example  the same with integrator.contact_events = true
  rk4dt:DT       RK4 at the step DT (s)
  --check-reference  also run RK4 at half the reference's step and hold
                 the reference to the same bounds against it: a case whose
                 reference fails them (column "ref", CSV ref_converged = 0)
                 has bounds below the reference's own discretisation error
                 there, and the last lines list the candidate's failures on
                 such cases
Verdicts: ok (every bound), sum (the summary bounds only), FAIL (a summary
bound), END (end_reason or engaged differ).

Documented run (docs/benchmarks.md#accuracy):
  SQUAMA_LIBRARY=build/libsquama.so /usr/bin/python3 bench/accuracy.py \
      --check-reference --cache /tmp/acc --candidate implicit:1e-5

Runs through the Python package (python/squama over build/libsquama.so, or
SQUAMA_LIBRARY).  Exit status 1 if a case fails a bound.
"""
import argparse
import math
import os
import pickle
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(SRC, "python"))
import numpy as np  # noqa: E402

import squama  # noqa: E402

sys.path.insert(0, HERE)
from map_accuracy import bound_ratio  # noqa: E402  (the summary bounds, shared)

EX = os.path.join(SRC, "examples")
EXAMPLES = ["engagement_active", "engagement_passive", "glass_arm_a3", "glass_arm_a3.5",
            "load_cell_scale1", "load_cell_scale2", "load_cell_scale3", "load_cell_scale4"]
FIG7_THETA = [0, 4, 8, 10, 12, 14, 20, 30]
FIG7_K = [1, 3.5, 6, 9, 12]


def fig7_ini(tmp):
    """fig7_sweep.ini without its [sweep] section, for `run`."""
    out, skip = [], False
    for line in open(os.path.join(EX, "fig7_sweep.ini")):
        s = line.strip()
        if s.startswith("["):
            skip = s == "[sweep]"
        if not skip:
            out.append(line)
    path = os.path.join(tmp, "fig7_point.ini")
    with open(path, "w") as f:
        f.writelines(out)
    return path


def cases(tmp):
    for n in EXAMPLES:
        yield n, os.path.join(EX, n + ".ini"), {}
    point = fig7_ini(tmp)
    for th in FIG7_THETA:
        for k in FIG7_K:
            yield ("fig7_%g_%g" % (th, k), point,
                   {"scale.theta_free_deg": str(th), "scale.k_base_Nmm_per_rad": str(k)})


def execute(ini, sets):
    r = squama.run(ini, set=sets, check=False)
    v = r.values
    keep = ["engaged", "end_reason", "max_horizontal_disp_mm", "peak_F_N", "steps", "rhs_evals",
            "jac_evals", "events", "restarts", "unlocated_events", "min_stable_dt_s", "dt_s"]
    return {"values": {k: v.get(k) for k in keep}, "wall_s": r.wall_s,
            "ts": {k: np.asarray(a) for k, a in r.timeseries.items()}}


def reference(name, ini, sets, cache):
    path = os.path.join(cache, name + ".pickle") if cache else None
    if path and os.path.exists(path):
        with open(path, "rb") as f:
            return pickle.load(f)
    run = squama.Run(ini, set=sets)
    interval = float(run["run.output_interval_s"])
    own = execute(ini, dict(sets, **{"integrator.method": "rk4"}))
    stable = own["values"]["min_stable_dt_s"]
    if not (stable and math.isfinite(stable)):
        stable = 4 * float(run["integrator.dt_s"])
    dt = interval / math.ceil(interval / (0.25 * stable) - 1e-9)
    ref = execute(ini, dict(sets, **{"integrator.method": "rk4", "integrator.dt_s": repr(dt)}))
    ref["dt_ref_s"] = dt
    ref["stable_s"] = stable
    ref["own"] = own
    if path:
        os.makedirs(cache, exist_ok=True)
        with open(path, "wb") as f:
            pickle.dump(ref, f)
    return ref


def half_reference(name, ini, sets, ref, cache):
    """RK4 at half the reference's step: the reference's own convergence."""
    path = os.path.join(cache, name + ".half.pickle") if cache else None
    if path and os.path.exists(path):
        with open(path, "rb") as f:
            return pickle.load(f)
    half = execute(ini, dict(sets, **{"integrator.method": "rk4",
                                      "integrator.dt_s": repr(0.5 * ref["dt_ref_s"])}))
    if path:
        os.makedirs(cache, exist_ok=True)
        with open(path, "wb") as f:
            pickle.dump(half, f)
    return half


def candidate(spec, ini, sets, ref):
    kind, _, arg = spec.partition(":")
    if kind == "implicit":
        tol = arg or "1e-5"
        return execute(ini, dict(sets, **{"integrator.method": "implicit",
                                          "integrator.abs_tol": tol, "integrator.rel_tol": tol}))
    if kind == "auto":
        tol = arg or "1e-6"
        return execute(ini, dict(sets, **{"integrator.method": "auto",
                                          "integrator.abs_tol": tol, "integrator.rel_tol": tol}))
    if kind == "rk4" and arg == "example":
        return ref["own"]
    if kind == "rk4ev" and arg == "example":
        return execute(ini, dict(sets, **{"integrator.method": "rk4",
                                          "integrator.contact_events": "true"}))
    if kind == "rk4dt":
        return execute(ini, dict(sets, **{"integrator.method": "rk4", "integrator.dt_s": arg}))
    if kind == "rk4":
        dt = ref["dt_ref_s"] * float(arg)
        return execute(ini, dict(sets, **{"integrator.method": "rk4", "integrator.dt_s": repr(dt)}))
    raise SystemExit("accuracy.py: unknown candidate %r (implicit:TOL, auto:TOL, rk4:FACTOR, "
                     "rk4:example, rk4ev:example, rk4dt:DT)" % spec)


def compare(ref, cand, interval):
    rv, cv = ref["values"], cand["values"]
    out = {"same": rv["end_reason"] == cv["end_reason"] and rv["engaged"] == cv["engaged"]}
    out["r_disp"] = bound_ratio("max_horizontal_disp_mm", rv["max_horizontal_disp_mm"],
                                cv["max_horizontal_disp_mm"])
    out["r_peak"] = bound_ratio("peak_F_N", rv["peak_F_N"], cv["peak_F_N"])
    # time series at the common output times
    rt, ct = ref["ts"]["t_s"], cand["ts"]["t_s"]

    def grid(ts):  # output index of each row on the grid (a run's last row may be off it)
        k = np.rint(ts / interval)
        return {int(x): i for i, x in enumerate(k) if abs(ts[i] - x * interval) <= 1e-6 * interval}
    ri, ci = grid(rt), grid(ct)
    pairs = sorted((ri[k], ci[k]) for k in ri if k in ci)
    ia = np.array([p[0] for p in pairs], dtype=int)
    ja = np.array([p[1] for p in pairs], dtype=int)
    worst, worst_col, worst_t, onesided = 0.0, "", float("nan"), 0
    for col, a in ref["ts"].items():
        if col == "t_s" or a.dtype.kind not in "f" or col not in cand["ts"]:
            continue
        if col.endswith("_mm"):
            bound = lambda m: max(0.005 * m, 0.002)  # noqa: E731
        elif col.endswith("_deg"):
            bound = lambda m: 0.005 * m  # noqa: E731
        elif col.endswith("_N"):
            bound = lambda m: 0.02 * m  # noqa: E731
        else:
            continue
        x, y = a[ia], cand["ts"][col][ja]
        fin = np.isfinite(x) & np.isfinite(y)
        onesided += int(np.sum(np.isfinite(x) != np.isfinite(y)))
        big = np.nanmax(np.abs(a)) if np.any(np.isfinite(a)) else 0.0
        b = bound(big)
        if not fin.any() or not b > 0:
            continue
        e = np.abs(x[fin] - y[fin]) / b
        k = int(np.argmax(e))
        if e[k] > worst:
            worst, worst_col, worst_t = float(e[k]), col, float(rt[ia[fin][k]])
    out.update(r_ts=worst, ts_col=worst_col, ts_t=worst_t, onesided=onesided,
               rows=len(pairs), rows_ref=len(rt), rows_cand=len(ct))
    out["ok_summary"] = out["same"] and out["r_disp"] <= 1 and out["r_peak"] <= 1
    out["ok"] = out["ok_summary"] and out["r_ts"] <= 1
    return out


def verdict(c):
    """ok: every bound; sum: the summary bounds only; FAIL: a summary bound;
    END: end_reason or engaged differ."""
    if not c["same"]:
        return "END"
    return "ok" if c["ok"] else ("sum" if c["ok_summary"] else "FAIL")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--candidate", default="implicit:1e-5")
    ap.add_argument("--cases", default="", help="comma-separated case names (default: all 48)")
    ap.add_argument("--cache", default="", help="folder keeping the reference runs")
    ap.add_argument("--csv", default="", help="write one row per case here")
    ap.add_argument("--check-reference", action="store_true",
                    help="hold the reference to the bounds against RK4 at half its step")
    a = ap.parse_args()
    want = set(a.cases.split(",")) if a.cases else None
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        todo = [c for c in cases(tmp) if want is None or c[0] in want]
        if want and len(todo) != len(want):
            raise SystemExit("accuracy.py: unknown case in %s" % a.cases)
        print("%-22s %-4s %8s %7s %7s %7s  %-22s %9s %9s %8s %8s %6s %6s" % (
            "case", "pass", "dt_ref", "r_disp", "r_peak", "r_ts", "worst column (t s)", "ref wall",
            "cand wall", "steps", "rhs", "jac", "events") + ("  ref" if a.check_reference else ""))
        for name, ini, sets in todo:
            ref = reference(name, ini, sets, a.cache)
            interval = float(squama.Run(ini, set=sets)["run.output_interval_s"])
            cand = candidate(a.candidate, ini, sets, ref)
            c = compare(ref, cand, interval)
            cv = cand["values"]
            flag = verdict(c)
            refflag = ""
            if a.check_reference:
                c["ref"] = compare(half_reference(name, ini, sets, ref, a.cache), ref, interval)
                refflag = "  " + verdict(c["ref"])
            print("%-22s %-4s %8.3g %7.3f %7.3f %7.3f  %-22s %9.3f %9.3f %8d %8d %6d %6d" % (
                name, flag, ref["dt_ref_s"], c["r_disp"], c["r_peak"], c["r_ts"],
                "%s (%.4g)" % (c["ts_col"], c["ts_t"]) if c["ts_col"] else "", ref["wall_s"],
                cand["wall_s"], cv["steps"], cv["rhs_evals"], cv["jac_evals"] or 0,
                cv["events"] or 0) + refflag, flush=True)
            if not c["same"]:
                print("    end_reason %s / %s, engaged %s / %s" % (
                    ref["values"]["end_reason"], cv["end_reason"], ref["values"]["engaged"],
                    cv["engaged"]))
            rows.append((name, ref, cand, c))
    n = len(rows)
    ok_sum = sum(r[3]["ok_summary"] for r in rows)
    ok_all = sum(r[3]["ok"] for r in rows)
    print("\n%s against RK4 at a quarter of its largest stable step: %d of %d cases pass the "
          "summary bounds, %d of %d the summary and every time series" % (
              a.candidate, ok_sum, n, ok_all, n))
    for key, label in (("r_disp", "max_horizontal_disp_mm"), ("r_peak", "peak_F_N"),
                       ("r_ts", "time series")):
        w = max(rows, key=lambda r: r[3][key])
        extra = " (%s at t = %.4g s)" % (w[3]["ts_col"], w[3]["ts_t"]) if key == "r_ts" else ""
        print("worst %-24s %8.3f x its bound: %s%s" % (label, w[3][key], w[0], extra))
    ends = [r[0] for r in rows if not r[3]["same"]]
    print("end_reason or engaged differ: %s" % (", ".join(ends) if ends else "none"))
    fails = [r for r in rows if not r[3]["ok"]]
    print("cases failing a bound: %s" % (", ".join(
        "%s (%s)" % (r[0], verdict(r[3])) for r in fails) if fails else "none"))
    if a.check_reference:
        unconv = [r[0] for r in rows if not r[3]["ref"]["ok"]]
        print("reference not converged to the bounds (RK4 at half its step differs by more): "
              "%d of %d: %s" % (len(unconv), n, ", ".join(unconv) if unconv else "none"))
        both = [r[0] for r in fails if not r[3]["ref"]["ok"]]
        print("of the candidate's failures, %d are on such cases: %s" % (
            len(both), ", ".join(both) if both else "none"))
    print("wall: reference %.1f s, candidate %.1f s" % (
        sum(r[1]["wall_s"] for r in rows), sum(r[2]["wall_s"] for r in rows)))
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("case,pass,dt_ref_s,r_disp,r_peak,r_ts,ts_column,ref_wall_s,cand_wall_s,"
                    "ref_steps,cand_steps,cand_rhs_evals,cand_jac_evals,cand_events,"
                    "cand_unlocated,onesided_rows,ref_converged\n")
            for name, ref, cand, c in rows:
                cv = cand["values"]
                f.write("%s,%d,%.6g,%.4g,%.4g,%.4g,%s,%.4f,%.4f,%d,%d,%d,%d,%d,%d,%d,%s\n" % (
                    name, c["ok"], ref["dt_ref_s"], c["r_disp"], c["r_peak"], c["r_ts"],
                    c["ts_col"], ref["wall_s"], cand["wall_s"], ref["values"]["steps"],
                    cv["steps"], cv["rhs_evals"], cv["jac_evals"] or 0, cv["events"] or 0,
                    cv["unlocated_events"] or 0, c["onesided"],
                    ("%d" % c["ref"]["ok"]) if "ref" in c else ""))
    return 0 if ok_all == n else 1


if __name__ == "__main__":
    sys.exit(main())
