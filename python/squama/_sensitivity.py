"""squama.sensitivity: Sobol indices over a parameter box, as `squama
sensitivity FILE` computes them (docs/run-files.md#sensitivity)."""
import numpy as np

from ._lib import ffi, lib
from ._run import (_ERR, NumericalError, _load_with, _Points, _raise, _s, _with_set, _workers,
                   csv_number)

_INDEX = ("S1", "S1_lo", "S1_hi", "ST", "ST_lo", "ST_hi")


class SensitivityResult:
    """What a sensitivity design gave.

    params       the design's parameters (run keys), in order
    samples      the base samples n (the design ran n (k + 2) runs)
    outputs      the outputs analysed (of max_horizontal_disp_mm, peak_F_N,
                 engaged: the share of runs that engage)
    indices      output -> parameter -> {"S1", "S1_lo", "S1_hi", "ST",
                 "ST_lo", "ST_hi"}: first-order and total indices with their
                 bootstrap intervals (dimensionless; NaN where the output
                 does not vary)
    stats        output -> {"mean", "min", "max" (the output's unit),
                 "runs", "runs_with_value", "base_samples_used"}
    sobol_csv, outputs_csv, samples_csv
                 the texts of the command's sobol.csv, outputs.csv and
                 samples.csv, byte for byte
    columns      samples.csv's columns: index, sample, matrix (A, B, AB1..ABk),
                 the parameters, status, and the run kind's sweep values
                 (numpy arrays, as SweepResult.columns)
    failures     {index: message} of every run whose status is not ok: why
    """

    def frame(self):
        """sobol.csv as a pandas DataFrame."""
        import pandas as pd
        return pd.DataFrame([dict(output=o, parameter=p, **self.indices[o][p])
                             for o in self.outputs for p in self.params])

    def __repr__(self):
        return "<squama.SensitivityResult %d parameters x %d samples: %s>" % (
            len(self.params), self.samples, ", ".join(self.outputs))


def _matrix(r):
    """The design matrix of run r of a base sample: A, B, AB1..ABk."""
    return "A" if r == 0 else "B" if r == 1 else "AB%d" % (r - 1)


def sensitivity(path, threads=None, progress=None, check=True, set=None):
    """Run a sensitivity file (a run file with a [sensitivity] section) as
    `squama sensitivity FILE [--set K=V ...]` does (set: {"section.key":
    value}, not a varied key), on `threads` threads (default: every
    core), and analyse it: a SensitivityResult whose sobol_csv,
    outputs_csv and samples_csv equal the command's files.  The same inputs
    give the same bits at any thread count.  progress(done, total) is
    called as runs finish.  Bad input raises InputError before any run.  A
    study with no estimate (no base sample has a value of any output in
    all its runs: the command's exit 3) raises NumericalError, whose
    .result is the SensitivityResult, unless check=False."""
    base, sens = _load_with(lib.sq_sensitivity_load, path, "sqSensitivity",
                            lib.sq_sensitivity_free)
    base = _with_set(base, set, [_s(lib.sq_sensitivity_param(sens, i))
                                 for i in range(lib.sq_sensitivity_params(sens))],
                     lib.sq_sensitivity_check, sens, path,
                     why="is a parameter of the design; change its range in {path}")
    err = ffi.new("char[]", _ERR)
    names = ffi.new("const char *[4]")
    no = lib.sq_sensitivity_outputs(base, names, 4)
    if no == 0:
        _raise(lib.SQ_ERR_INPUT, ffi.new("char[]", (
            "%s: a %s run has none of max_horizontal_disp_mm, peak_F_N, engaged"
            % (path, _s(lib.sq_run_kind(base)))).encode()))
    outputs = [_s(names[i]) for i in range(no)]
    k = lib.sq_sensitivity_params(sens)
    params = [_s(lib.sq_sensitivity_param(sens, i)) for i in range(k)]
    praw = lib.sq_sensitivity_points(sens)
    if praw == ffi.NULL:
        raise MemoryError("squama.sensitivity: out of memory")
    sw = ffi.gc(praw, lib.sq_sweep_free)
    pts = _Points(sw, base, progress, record=params)
    n = lib.sq_sweep_points(sw)
    pts.run(0, n, _workers(threads))
    rows = ffi.new("char *[]", pts.crows)
    r = SensitivityResult()
    r.params, r.samples, r.outputs = params, lib.sq_sensitivity_samples(sens), outputs
    r.indices, r.stats = {}, {}
    sobol = ["output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi\n"]
    outs = ["output,mean,min,max,runs,runs_with_value,base_samples_used\n"]
    ix = ffi.new("sqSobolIndex[]", max(k, 1))
    stt = ffi.new("sqSensitivityStats *")

    def cell(v):
        return "," + (csv_number(v) if np.isfinite(v) else "")
    for o in outputs:
        st = lib.sq_sensitivity_analyse(sens, sw, base, ffi.cast("const char *const *", rows),
                                        o.encode(), ix, stt, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        r.stats[o] = {"mean": stt.mean, "min": stt.min, "max": stt.max, "runs": stt.runs,
                      "runs_with_value": stt.finite, "base_samples_used": stt.used}
        outs.append(o + cell(stt.mean) + cell(stt.min) + cell(stt.max)
                    + ",%d,%d,%d\n" % (stt.runs, stt.finite, stt.used))
        r.indices[o] = {}
        for i, p in enumerate(params):
            v = {name: getattr(ix[i], name) for name in _INDEX}
            r.indices[o][p] = v
            sobol.append("%s,%s%s\n" % (o, p, "".join(cell(v[name]) for name in _INDEX)))
    r.sobol_csv, r.outputs_csv = "".join(sobol), "".join(outs)
    def after_index(text, none):  # from the first comma on, as strchr gives it
        i = text.find(",")
        return text[i:] if i >= 0 else none
    lines = ["index,sample,matrix%s\n" % after_index(pts.header, "")]
    for p, row in enumerate(pts.rows):
        j, m = divmod(p, k + 2)
        lines.append("%d,%d,%s%s" % (p, j, _matrix(m), after_index(row, "\n")))
    r.samples_csv = "".join(lines)
    cols = {"index": np.arange(n, dtype=np.int64),
            "sample": np.arange(n, dtype=np.int64) // (k + 2),
            "matrix": np.array([_matrix(p % (k + 2)) for p in range(n)], dtype=str)}
    for d, name in enumerate(params):  # each run's value, exactly
        cols[name] = np.array([pts.at[p][d] for p in range(n)], dtype=np.float64)
    cols["status"] = np.array([v[0] for v in pts.values], dtype=str)
    for m in pts.metrics:
        cols[m] = pts.column(m)
    r.columns = cols
    r.failures = {i: m for i, m in enumerate(pts.messages) if m is not None}
    if check and not any(r.stats[o]["base_samples_used"] > 0 for o in outputs):
        failed = [s for s in cols["status"] if s != "ok"]
        first = ("; run %d: %s" % next(iter(r.failures.items()))) if r.failures else ""
        raise NumericalError(r, "no estimate: no base sample has a value of any output in all "
                             "its runs (each had a failed run, or the outputs do not apply); "
                             ".result.failures says why each failed%s" % first,
                             failed[0] if failed else "SQ_OK")
    return r
