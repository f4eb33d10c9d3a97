#!/usr/bin/env python3
"""map_accuracy.py: whole Fig. 7 maps against a reference map, point by
point, by the summary bounds of issue 11 (bench/accuracy.py): the same
status, end_reason and engaged; max_horizontal_disp_mm within max(0.5 %,
2 um); peak_F_N within 2 %.  Where accuracy.py runs 40 chosen points with
their time series, this holds every point of a sweep (e.g. the 1681 of
examples/fig7_sweep_41.ini) to the summary bounds.

usage: bench/map_accuracy.py REF/sweep.csv CAND/sweep.csv [CAND2/sweep.csv ...]
                             [--check FINER/sweep.csv] [--list N] [--values NAME,...]
  REF      the reference map (e.g. RK4 at a quarter of the largest stable
           step: squama sweep MAP.ini --set integrator.dt_s=2.5e-7)
  CAND     candidate maps of the same grid (other steps or methods)
  --check  a map at a finer step still: a reference point that differs from
           it beyond the bounds is not converged there, and the candidates'
           failures at such points are counted apart
  --list   print up to N failing points per candidate (default 10)
  --values the values held to their bounds (default
           max_horizontal_disp_mm,peak_F_N; the outcome always is)

Prints, per candidate, the points that differ in outcome (status, end or
engaged), those beyond the displacement bound and those beyond the peak-force
bound, how many of them lie where the reference is converged, and the worst
ratio error / bound.  Needs only the CSV files (no library).  Exit status 1
if a candidate fails a bound at a point where the reference is converged.
"""
import argparse
import csv
import math
import sys

KEYS = ("scale.theta_free_deg", "scale.k_base_Nmm_per_rad")


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit("map_accuracy.py: %s: no rows" % path)
    params = [c for c in rows[0] if "." in c] or list(KEYS)
    return {tuple(r[p] for p in params): r for r in rows}, params


def number(r, key):
    try:
        return float(r[key])
    except (KeyError, ValueError):
        return math.nan


# The summary bounds of issue 11, (relative, floor): bench/accuracy.py uses
# them too (it imports this file, which needs no library).
BOUNDS = {"max_horizontal_disp_mm": (0.005, 0.002), "peak_F_N": (0.02, 0.0)}


def bound_ratio(key, a, b):
    """|a - b| over value key's bound about the reference a: 0 if both are
    missing (NaN or None), inf if one is; with a bound of 0 (a reference
    peak force of exactly 0) only equality passes."""
    rel, floor = BOUNDS[key]
    a = math.nan if a is None else a
    b = math.nan if b is None else b
    if math.isnan(a) and math.isnan(b):
        return 0.0
    if math.isnan(a) or math.isnan(b):
        return math.inf
    bound = max(rel * abs(a), floor)
    return abs(a - b) / bound if bound > 0 else (0.0 if a == b else math.inf)


def judge(ref, cand, held=BOUNDS):
    """(outcome differs, displacement ratio, peak-force ratio); ratio <= 1
    passes, and a value not held (--values) has ratio 0."""
    same = all(ref.get(k) == cand.get(k) for k in ("status", "end_reason", "engaged"))
    out = []
    for key in BOUNDS:
        out.append(bound_ratio(key, number(ref, key), number(cand, key)) if key in held else 0.0)
    return not same, out[0], out[1]


def fails(ref, cand, held=BOUNDS):
    diff, rd, rp = judge(ref, cand, held)
    return diff or rd > 1 or rp > 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ref")
    ap.add_argument("cand", nargs="+")
    ap.add_argument("--check")
    ap.add_argument("--list", type=int, default=10)
    ap.add_argument("--values", default=",".join(BOUNDS))
    a = ap.parse_args()
    held = set(a.values.split(","))
    for v in held - set(BOUNDS):
        raise SystemExit("map_accuracy.py: --values: %r is not one of %s" % (v, ", ".join(BOUNDS)))
    ref, params = load(a.ref)
    finer = load(a.check)[0] if a.check else None
    unconverged = set()
    if finer is not None:
        missing = set(ref) - set(finer)
        if missing:
            raise SystemExit("map_accuracy.py: %s lacks %d points of the reference" % (a.check, len(missing)))
        unconverged = {k for k in ref if fails(finer[k], ref[k], held)}
        print("reference %s against %s: not converged at %d of %d points"
              % (a.ref, a.check, len(unconverged), len(ref)))
        for k in sorted(unconverged, key=lambda k: tuple(map(float, k)))[:a.list]:
            print("  %s: %s %s mm against %s %s mm" % (
                ", ".join("%s = %s" % kv for kv in zip(params, k)), ref[k]["end_reason"],
                ref[k]["max_horizontal_disp_mm"], finer[k]["end_reason"],
                finer[k]["max_horizontal_disp_mm"]))
    status = 0
    for path in a.cand:
        cand = load(path)[0]
        if set(cand) != set(ref):
            raise SystemExit("map_accuracy.py: %s is not the grid of %s" % (path, a.ref))
        outcome, disp, peak, bad = [], [], [], []
        worst = (0.0, None, "")
        for k in ref:
            diff, rd, rp = judge(ref[k], cand[k], held)
            if diff:
                outcome.append(k)
            if rd > 1:
                disp.append(k)
            if rp > 1:
                peak.append(k)
            if diff or rd > 1 or rp > 1:
                bad.append(k)
            for r, what in ((rd, "max_horizontal_disp_mm"), (rp, "peak_F_N")):
                if not diff and r > worst[0]:
                    worst = (r, k, what)
        conv = [k for k in bad if k not in unconverged]
        print("%s: %d of %d points fail a bound (%d where the reference is converged): "
              "outcome differs at %d, max_horizontal_disp_mm at %d, peak_F_N at %d"
              % (path, len(bad), len(ref), len(conv), len(outcome), len(disp), len(peak)))
        if worst[1] is not None:
            print("  worst ratio with the same outcome: %.3g x its bound (%s at %s)"
                  % (worst[0], worst[2], ", ".join("%s = %s" % kv for kv in zip(params, worst[1]))))
        for k in sorted(bad, key=lambda k: tuple(map(float, k)))[:a.list]:
            diff, rd, rp = judge(ref[k], cand[k], held)
            print("  %s%s: %s %s mm %s N against %s %s mm %s N (r_disp %.3g, r_peak %.3g)" % (
                ", ".join("%s = %s" % kv for kv in zip(params, k)),
                " (reference not converged)" if k in unconverged else "",
                cand[k]["end_reason"], cand[k]["max_horizontal_disp_mm"], cand[k]["peak_F_N"],
                ref[k]["end_reason"], ref[k]["max_horizontal_disp_mm"], ref[k]["peak_F_N"], rd, rp))
        if conv:
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
