"""Runs and sweeps from run files: the library's sq_run_* and sq_sweep_*.

The numbers are the library's own, computed in this process by the same
code the squama command runs, so they are the command's numbers: r.summary
and r.timeseries hold what summary.csv and timeseries.csv hold (at full
precision; the CSV files print 10 significant digits), and a sweep's csv
is sweep.csv byte for byte.
"""
import math
import operator
import os
import threading
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ._lib import ffi, lib

_ERR = 2048
VALUE_NUMBER, VALUE_COUNT, VALUE_BOOL, VALUE_TEXT = 0, 1, 2, 3


class Error(Exception):
    """A failure of squama; .status is the library's status name."""

    def __init__(self, message, status="SQ_ERR_INPUT"):
        super().__init__(message)
        self.status = status


class InputError(Error, ValueError):
    """Bad input: a run file, key or value is wrong (the CLI's exit 2).
    The message names FILE:LINE, the key and the value at fault."""


class NumericalError(Error):
    """A run failed numerically (the CLI's exit 3); .result holds what it
    computed up to the failure, .message what to change.  A study with no
    result (squama.sensitivity with no estimate) raises it too, with the
    study's result and message."""

    def __init__(self, result, message=None, status=None):
        status = status if status is not None else result.status
        message = message if message is not None else result.message
        super().__init__("%s: %s" % (status, message), status)
        self.result = result


def _s(cdata):
    return ffi.string(cdata).decode("utf-8", "replace") if cdata != ffi.NULL else ""


def status_name(st):
    """The name of a library status code ("SQ_OK", "SQ_ERR_PENETRATION", ...)."""
    return _s(lib.sq_status_name(st))


def _raise(st, err, what=""):
    msg = _s(err) or status_name(st)
    if what:
        msg = "%s: %s" % (what, msg)
    if st in (lib.SQ_ERR_INPUT, lib.SQ_ERR_IO):
        raise InputError(msg, status_name(st))
    if st == lib.SQ_ERR_NOMEM:
        raise MemoryError(msg)
    raise Error(msg, status_name(st))


def _c_text(text, what):
    """text (a str) for the C library: a NUL would cut it short there."""
    if not isinstance(text, str):
        raise TypeError("%s must be a str, not %s" % (what, type(text).__name__))
    if "\0" in text:
        raise ValueError("%s %r holds a NUL character" % (what, text))
    return text.encode()


def _c_path(path, what="path"):
    """A file name for the C library (str, bytes or os.PathLike), without NUL."""
    b = os.fsencode(path)
    if b"\0" in b:
        raise ValueError("%s %r holds a NUL character" % (what, path))
    return b


def value_text(v):
    """A Python value as run-file text: True -> "true", 12 -> "12",
    0.1 -> "0.1" (the shortest text that reads back to the same double)."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (np.float16, np.float32)):  # what was meant: 12.1, not 12.100000381469727
        return repr(float(np.format_float_positional(v, unique=True, trim="-")))
    if isinstance(v, (float, np.floating)):
        return float.__repr__(float(v))
    return str(v)


def csv_number(x):
    """A number as squama's CSV files print it: %.10g, empty for NaN."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    return "0" if x == 0 else "%.10g" % x  # a negative zero as 0, as the CLI writes it


def _typed(v):
    """An sqValue as a Python value: bool, int, float (NaN: does not apply), str."""
    if v.kind == VALUE_BOOL:
        return v.number != 0.0
    if v.kind == VALUE_COUNT:
        return int(v.number)
    if v.kind == VALUE_TEXT:
        return _s(v.text)
    return float(v.number)


def _cell(v, kind):
    """A typed value as summary.csv prints it."""
    if kind == VALUE_BOOL:
        return "true" if v else "false"
    if kind == VALUE_COUNT:
        return "%d" % v
    if kind == VALUE_TEXT:
        return v
    return csv_number(v)


class Run:
    """A run: a kind and every key of it ("section.key"), from a run file
    (Run(path)) or a kind's defaults (Run.new("engagement")).  Keys are set
    with the run file's checks: run["scale.theta_free_deg"] = 12."""

    def __init__(self, path, set=None):
        err = ffi.new("char[]", _ERR)
        out = ffi.new("sqRun **")
        st = lib.sq_run_load(_c_path(path), out, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        self._ptr = ffi.gc(out[0], lib.sq_run_free)
        self.path = path
        if set:
            self.update(set)

    @classmethod
    def new(cls, kind, base_dir="."):
        """A run of `kind` with its defaults; relative file names are
        resolved from base_dir."""
        self = cls.__new__(cls)
        err = ffi.new("char[]", _ERR)
        out = ffi.new("sqRun **")
        st = lib.sq_run_new(_c_text(kind, "kind"), _c_path(base_dir, "base_dir"), out, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        self._ptr = ffi.gc(out[0], lib.sq_run_free)
        self.path = None
        return self

    @classmethod
    def _wrap(cls, ptr):
        self = cls.__new__(cls)
        self._ptr = ffi.gc(ptr, lib.sq_run_free)
        self.path = None
        return self

    def copy(self):
        """An independent copy of the run (its keys)."""
        return Run._wrap(lib.sq_run_copy(self._ptr))

    @property
    def kind(self):
        """The run's kind: engagement, glass_arm, load_cell or belly."""
        return _s(lib.sq_run_kind(self._ptr))

    def __setitem__(self, key, value):
        """Set a key (\"section.key\") to a number, bool or text, as --set does."""
        err = ffi.new("char[]", _ERR)
        st = lib.sq_run_set(self._ptr, _c_text(key, "key"), _c_text(value_text(value), "value of " + key),
                            err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)

    def __getitem__(self, key):
        """A key's value: a float for a real number, an int for a whole
        number, a bool for a switch, a str for a choice ("table") or a text
        (path.file); KeyError if the kind has no such key."""
        k = _c_text(key, "key")
        v = ffi.new("double *")
        if lib.sq_run_get(self._ptr, k, v) == lib.SQ_OK:
            # sq_run_get reads a choice as its index, and 'initial' (an
            # angle key's start) as the angle it resolves to: the text says
            text = self._resolved(key)
            if text is None:
                return v[0]
            if text in ("true", "false"):
                return text == "true"
            try:
                float(text)
            except ValueError:
                return text  # a choice's name, or 'initial'
            return v[0] if lib.sq_run_key_is_real(self._ptr, k) else int(v[0])
        buf = ffi.new("char[]", 8192)
        if lib.sq_run_get_text(self._ptr, k, buf, 8192) == lib.SQ_OK:
            return _s(buf)
        raise KeyError("%s: no such key of kind %s" % (key, self.kind))

    def _resolved(self, key):
        """The text of key's value in to_ini() (None if it is not there)."""
        section, _, name = key.rpartition(".")  # "scale.3.segments": [scale.3] segments
        current = None
        for line in self.to_ini().splitlines():
            line = line.strip()
            if line.startswith("["):
                current = line.strip("[]")
            elif current == section and "=" in line and not line.startswith("#"):
                k, _, val = line.partition("=")
                if k.strip() == name:
                    return val.split(";")[0].strip()
        return None

    def update(self, values):
        """Set several keys ({"scale.k_base_Nmm_per_rad": 5.12, ...}), then
        check the keys against each other, as `squama run --set` does.  All
        or nothing: if a key or the check is refused, the run is as it was."""
        trial = self.copy()
        for k, v in values.items():
            trial[k] = v
        trial.validate()
        self._ptr = trial._ptr

    def validate(self):
        """Check the keys against each other (InputError naming the first fault)."""
        err = ffi.new("char[]", _ERR)
        st = lib.sq_run_validate(self._ptr, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)

    def keys(self):
        """The kind's keys, in the order of the key table."""
        return [k for k, _, _ in keys(self.kind)]

    def to_ini(self):
        """Every key with its resolved value, as the text of a run file."""
        p = lib.sq_run_to_ini(self._ptr)
        try:
            return _s(p)
        finally:
            lib.sq_free(p)

    def notes(self):
        """Remarks on the inputs that are not errors (units taken from a
        path file's header, frames skipped or dropped), one per line."""
        buf = ffi.new("char[]", 4096)
        lib.sq_run_notes(self._ptr, buf, 4096)
        return [x for x in _s(buf).split("\n") if x]

    def check(self):
        """Everything run() checks before it integrates, without integrating."""
        err = ffi.new("char[]", _ERR)
        st = lib.sq_run_check(self._ptr, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)

    def execute(self, frames=False, progress=None, check=True):
        """Run it: a Result.  frames=True also keeps every body's nodes at
        each frame time (frames.csv); progress(t_s, t_end_s) is called now
        and then.  A numerical failure raises NumericalError (check=False:
        the Result says so instead)."""
        return _execute(self, frames, progress, check)


def key_range(name):
    """(lo, hi), the inclusive range of a numeric run-file key in its unit
    (as `squama run --keys` prints it), or None for a switch, a choice, a
    text or an unknown key."""
    lo = ffi.new("double *")
    hi = ffi.new("double *")
    if not lib.sq_run_key_range(_c_text(name, "key"), lo, hi):
        return None
    return (lo[0], hi[0])


def keys(kind=None):
    """(name, unit, meaning) of every run-file key of `kind` (None: all)."""
    out = []
    name = ffi.new("char[]", 128)
    unit = ffi.new("char **")
    doc = ffi.new("char **")
    if kind is None:
        k = ffi.NULL
    else:
        k = _c_text(kind, "kind")
        names = []
        while lib.sq_run_kind_name(len(names)) != ffi.NULL:
            names.append(_s(lib.sq_run_kind_name(len(names))))
        if kind not in names:
            raise ValueError("kind %r: not one of %s" % (kind, ", ".join(names)))
    i = 0
    while lib.sq_run_key(k, i, name, 128, unit, doc):
        out.append((_s(name), _s(unit[0]), _s(doc[0])))
        i += 1
    return out


class Result:
    """What a run gave.

    status, ok, end_reason, message (what went wrong and what to change)
    fail_t_s    where a failed run stopped (s; NaN if it did not fail)
    wall_s      the integration's wall time (s; the only value that differs
                between identical runs)
    summary     the values of summary.csv, in its order: bool, int, float
                (NaN where the CSV is empty) or str
    values      every named result value (summary's and more)
    timeseries  column name -> numpy array (float64; int64 for counts;
                str for labels), the columns of timeseries.csv
    frames      with frames=True: t_s, body, node, x_mm, y_mm arrays
    run_ini     the resolved run file
    """

    def __init__(self):
        self.timeseries = {}
        self.frames = None

    def frame(self):
        """The time series as a pandas DataFrame (pandas must be installed)."""
        import pandas as pd
        return pd.DataFrame(self.timeseries)

    def summary_csv(self):
        """summary.csv's text, as `squama run` writes it."""
        names = list(self.summary)
        cells = [_cell(self.summary[n], self._kinds[n]) for n in names]
        return ",".join(names) + "\n" + ",".join(cells) + "\n"

    def timeseries_csv(self):
        """timeseries.csv's text, as `squama run` writes it."""
        names = list(self.timeseries)
        cols = []
        for n in names:
            a = self.timeseries[n]
            if a.dtype.kind in "US":
                cols.append([str(x) for x in a])
            elif a.dtype.kind == "i":
                cols.append(["%d" % x for x in a])
            else:
                cols.append([csv_number(x) for x in a.tolist()])
        lines = [",".join(names)] + [",".join(r) for r in zip(*cols)]
        return "\n".join(lines) + "\n"

    def __repr__(self):
        return "<squama.Result %s %s>" % (self.status, self.summary)


class _Collect:
    def __init__(self, progress):
        self.names = None
        self.kinds = None
        self.cols = None
        self.frames = None
        self.progress = progress
        self.error = None


def _execute(run, want_frames, progress, check, stacklevel=3):
    c = _Collect(progress)

    stop = ffi.new("int *")

    def on_error(exc, val, tb):
        if c.error is None:
            c.error = val if val is not None else exc()
        stop[0] = 1  # the run stops at its next step (progress returns nothing to say so)
        return 1

    def on_error_void(exc, val, tb):
        on_error(exc, val, tb)  # a void callback's onerror returns None (cffi refuses a value)

    def sample(user, row):
        n = row.count
        if c.names is None:
            c.names = [_s(row.names[i]) for i in range(n)]
            c.kinds = [row.kinds[i] for i in range(n)]
            c.cols = [[] for _ in range(n)]
        vals = ffi.unpack(row.values, n)
        for i in range(n):
            if c.kinds[i] == VALUE_TEXT:
                c.cols[i].append(_s(row.texts[i]))
            else:
                c.cols[i].append(vals[i])
        return 0

    def frame(user, m, s):
        if c.frames is None:
            c.frames = ([], [], [], [], [])
        t = lib.sq_state_time_s(s)
        x = ffi.new("double *")
        y = ffi.new("double *")
        for b in range(lib.sq_model_body_count(m)):
            name = _s(lib.sq_model_body_name(m, b))
            for k in range(lib.sq_model_segment_count(m, b) + 1):
                lib.sq_state_node(m, s, b, k, x, y)
                for lst, v in zip(c.frames, (t, name, k, x[0], y[0])):
                    lst.append(v)
        return 0

    def prog(user, t, t_end):
        if c.error is None:
            c.progress(t, t_end)

    cb_sample = ffi.callback("int(void *, const sqRow *)", sample, onerror=on_error)
    cb_frame = ffi.callback("int(void *, const sqModel *, const sqState *)", frame,
                            onerror=on_error)
    cb_prog = ffi.callback("void(void *, double, double)", prog, onerror=on_error_void)
    cb = ffi.new("sqRunCallbacks *")
    cb.sample = cb_sample
    cb.interrupt = ffi.cast("volatile int *", stop)
    if want_frames:
        cb.frame = cb_frame
    if progress is not None:
        cb.progress = cb_prog
    res = ffi.new("sqRunResult *")
    err = ffi.new("char[]", _ERR)
    for note in run.notes():  # pointing at the user's call: run() is one frame deeper
        warnings.warn("squama: " + note, stacklevel=stacklevel)
    st = lib.sq_run_execute(run._ptr, cb, res, err, _ERR)
    if c.error is not None:  # an exception in a callback (KeyboardInterrupt too)
        raise c.error
    if st in (lib.SQ_ERR_INPUT, lib.SQ_ERR_IO, lib.SQ_ERR_NOMEM):
        _raise(st, err)
    r = Result()
    r.status = status_name(res.status)
    r.ok = res.status == lib.SQ_OK
    r.end_reason = _s(res.end_reason)
    r.message = _s(res.message)
    r.fail_t_s = float(res.fail_t_s)
    r.wall_s = float(res.wall_s)
    r.values = {}
    kinds = {}
    for i in range(res.count):
        v = res.values[i]
        r.values[_s(v.name)] = _typed(v)
        kinds[_s(v.name)] = v.kind
    names = ffi.new("char ***")
    n = lib.sq_run_columns(run._ptr, 1, ffi.cast("const char *const **", names))
    r.summary = {}
    r._kinds = {}
    for i in range(n):
        key = _s(names[0][i])
        if key in r.values:
            r.summary[key] = r.values[key]
            r._kinds[key] = kinds[key]
    for i, name in enumerate(c.names or []):
        k = c.kinds[i]
        if k == VALUE_TEXT:
            a = np.array(c.cols[i], dtype=str)
        elif k == VALUE_COUNT and not any(math.isnan(x) for x in c.cols[i]):
            a = np.array(c.cols[i], dtype=np.int64)
        else:
            a = np.array(c.cols[i], dtype=np.float64)
        r.timeseries[name] = a
    if c.frames is not None:
        t, body, node, x, y = c.frames
        r.frames = {"t_s": np.array(t), "body": np.array(body, dtype=str),
                    "node": np.array(node, dtype=np.int64), "x_mm": np.array(x),
                    "y_mm": np.array(y)}
    r.run_ini = run.to_ini()
    if check and not r.ok:
        raise NumericalError(r)
    return r


def run(path, set=None, frames=False, progress=None, check=True):
    """Run a run file, as `squama run FILE --set K=V ...` does, in this
    process: a Result with .summary, .timeseries, .frame().

        r = squama.run("examples/engagement_active.ini",
                       set={"scale.theta_free_deg": 12})
    """
    rr = path if isinstance(path, Run) else Run(path)
    if set:
        if not hasattr(set, "items"):
            raise TypeError("set = %r: a dict of keys and values, {\"section.key\": value}" % (set,))
        if isinstance(path, Run):
            rr = rr.copy()
        rr.update(set)
    return _execute(rr, frames, progress, check, stacklevel=4)


class SweepResult:
    """What a sweep gave.

    params   the swept keys, in order
    csv      sweep.csv's text, byte for byte what `squama sweep` writes
    columns  column name -> numpy array: index, the parameters, status,
             level, then the run kind's sweep values (float64 with NaN where
             empty; int64, bool or str where every point has one)
    shape    the grid's counts of the parameters, in order
    failures {index: message} of every point whose status is not ok: why
             (what the command prints for the first of them)
    """

    def frame(self):
        """The columns as a pandas DataFrame."""
        import pandas as pd
        return pd.DataFrame(self.columns)

    def grid(self, column):
        """A column's grid points (level 0; a refined sweep's other points
        follow them) as an array shaped like the grid (counts of the
        parameters in order; the last varies fastest)."""
        n = int(np.prod(self.shape))
        return np.asarray(self.columns[column])[:n].reshape(self.shape)

    def __repr__(self):
        return "<squama.SweepResult %s over %s>" % ("x".join(map(str, self.shape)), self.params)


class _Points:
    """The points of a sweep (or of a sensitivity design, a sweep over a
    list), run as `squama sweep` runs them: each point's sweep row (text,
    byte for byte the command's), its status and its typed result values."""

    def __init__(self, sw, base, progress, record=()):
        self.sw, self.base, self.progress = sw, base, progress
        self.record = [k.encode() for k in record]  # keys whose values each point keeps
        self.at = []
        names = ffi.new("char ***")
        nm = lib.sq_run_columns(base, 2, ffi.cast("const char *const **", names))
        self.metrics = [_s(names[0][i]) for i in range(nm)]
        hdr = ffi.new("char[]", 8192)
        lib.sq_sweep_header(sw, base, hdr, 8192)
        self.header = _s(hdr)
        self.stop = ffi.new("int *")
        self.rows, self.crows, self.values, self.kinds = [], [], [], {}
        self.messages = []  # a failed point's message (the library's), else None
        self.lock = threading.Lock()
        self.done = 0
        self.total = 0

    def _point(self, i):
        if self.stop[0]:
            return
        perr = ffi.new("char[]", _ERR)
        pdef = ffi.new("sqRun **")
        res = ffi.new("sqRunResult *")
        pst = lib.sq_sweep_point(self.sw, self.base, i, pdef, perr, _ERR)
        at = []
        for key in self.record:
            v = ffi.new("double *", math.nan)
            if pst == lib.SQ_OK:
                lib.sq_run_get(pdef[0], key, v)
            at.append(v[0])
        if pst == lib.SQ_OK:
            cb = ffi.new("sqRunCallbacks *")
            cb.interrupt = ffi.cast("volatile int *", self.stop)
            pst = lib.sq_run_execute(pdef[0], cb, res, perr, _ERR)
        lib.sq_run_free(pdef[0])
        if pst == lib.SQ_ERR_INTERRUPTED:
            return
        row = ffi.new("char[]", 8192)
        lib.sq_sweep_row(self.sw, self.base, i, pst, res, row, 8192)
        msg = None
        if pst != lib.SQ_OK:  # why: bad input's message, or a failed run's advice
            msg = _s(perr) if pst == lib.SQ_ERR_INPUT or not res.message[0] else _s(res.message)
        got = {}
        if pst != lib.SQ_ERR_INPUT:
            for m in self.metrics:
                v = lib.sq_result_find(res, m.encode())
                if v != ffi.NULL:
                    got[m] = _typed(v)
                    with self.lock:
                        self.kinds[m] = v.kind
        with self.lock:
            self.rows[i] = _s(row)
            self.crows[i] = row
            self.values[i] = (status_name(pst) if pst != lib.SQ_OK else "ok", got)
            self.at[i] = at
            self.messages[i] = msg
            self.done += 1
            if self.progress is not None:
                self.progress(self.done, self.total)

    def run(self, first, n, workers):
        """Points first..n-1, on `workers` threads."""
        self.total = n
        grow = n - len(self.rows)
        for lst in (self.rows, self.crows, self.values, self.at, self.messages):
            lst.extend([None] * grow)
        ex = ThreadPoolExecutor(max_workers=workers)
        try:
            for f in [ex.submit(self._point, i) for i in range(first, n)]:
                f.result()
        except BaseException:
            # an interrupt or a failing progress callback: points in flight
            # stop at their next step, the queued ones do not start
            self.stop[0] = 1
            ex.shutdown(wait=True, cancel_futures=True)
            raise
        ex.shutdown(wait=True)

    def column(self, m):
        """Result value m of every point as a numpy array (float64 with NaN
        where empty; int64, bool or str where every point has one)."""
        col = [v[1].get(m) for v in self.values]
        k = self.kinds.get(m, VALUE_NUMBER)
        if k == VALUE_TEXT:
            return np.array(["" if x is None else x for x in col], dtype=str)
        if k == VALUE_BOOL and None not in col:
            return np.array(col, dtype=bool)
        if k == VALUE_COUNT and None not in col:
            return np.array(col, dtype=np.int64)
        return np.array([math.nan if x is None else float(x) for x in col])


def _load_with(loader, path, ctype, free):
    """A run file's base run and the object its section describes (a sweep,
    a sensitivity design), by loader (sq_sweep_load, sq_sensitivity_load)."""
    err = ffi.new("char[]", _ERR)
    pbase = ffi.new("sqRun **")
    pobj = ffi.new(ctype + " **")
    st = loader(_c_path(path), pbase, pobj, err, _ERR)
    if st != lib.SQ_OK:
        _raise(st, err)
    return ffi.gc(pbase[0], lib.sq_run_free), ffi.gc(pobj[0], free)


def _with_set(base, values, swept, check, obj, path,
              why="is swept (param{n}); change its values in {path}"):
    """base with `values` set ({"section.key": value}), as the command's
    --set: a swept key is refused, the keys all or nothing, then every
    point checked again (check: sq_sweep_check or sq_sensitivity_check)."""
    if not values:
        return base
    if not hasattr(values, "items"):
        raise TypeError("set = %r: a dict of keys and values, {\"section.key\": value}" % (values,))
    for key in values:
        if key in swept:
            msg = "set: %s %s" % (key, why.format(n=swept.index(key) + 1, path=path))
            _raise(lib.SQ_ERR_INPUT, ffi.new("char[]", msg.encode()))
    r = Run._wrap(lib.sq_run_copy(base))
    r.update(values)
    err = ffi.new("char[]", _ERR)
    st = check(obj, r._ptr, _c_path(path), err, _ERR)
    if st != lib.SQ_OK:
        _raise(st, err)
    return r._ptr


def _workers(threads):
    if threads is None:
        return os.cpu_count() or 1
    try:  # any whole number, numpy's too (np.int64(2)); not a bool, not 2.0
        k = None if isinstance(threads, bool) else operator.index(threads)
    except TypeError:
        k = None
    if k == 0:
        return os.cpu_count() or 1
    if k is None or not 1 <= k <= 1024:
        raise ValueError("threads = %r: a whole number from 1 to 1024 (None or 0: every core)" % (threads,))
    return k


def sweep(path, threads=None, progress=None, set=None):
    """Run every point of a sweep file (a run file with a [sweep] section),
    as `squama sweep FILE [--set K=V ...]` does, on `threads` threads
    (default: every core): a SweepResult whose .csv equals the command's
    sweep.csv.  set ({"section.key": value}) changes the run of every point
    (not a swept key).  A refined sweep (refine_levels) runs level by
    level, as the command does.  progress(done, total) is called as points
    finish (total grows with the levels)."""
    base, sw = _load_with(lib.sq_sweep_load, path, "sqSweep", lib.sq_sweep_free)
    err = ffi.new("char[]", _ERR)
    dims = lib.sq_sweep_dims(sw)
    params = [_s(lib.sq_sweep_param(sw, d)) for d in range(dims)]
    base = _with_set(base, set, params, lib.sq_sweep_check, sw, path)
    shape = tuple(lib.sq_sweep_count(sw, d) for d in range(dims))
    pts = _Points(sw, base, progress)
    first = 0
    while True:
        n = lib.sq_sweep_points(sw)
        pts.run(first, n, _workers(threads))
        first = n
        if lib.sq_sweep_refine_levels(sw) == 0:
            break
        added = ffi.new("long *")
        carr = ffi.new("char *[]", pts.crows)
        st = lib.sq_sweep_refine(sw, base, ffi.cast("const char *const *", carr), added, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        if added[0] == 0:
            break
    npts = first
    rows, values = pts.rows, pts.values
    r = SweepResult()
    r.params = params
    r.shape = shape
    r.csv = pts.header + "\n" + "".join(rows)
    cols = {"index": np.arange(npts, dtype=np.int64)}
    pv = [[] for _ in range(dims)]
    ngrid = lib.sq_sweep_grid_points(sw)
    for i in range(npts):
        if i < ngrid:  # the grid's values, exactly
            j = i
            for d in reversed(range(dims)):
                pv[d].append(lib.sq_sweep_value(sw, d, j % shape[d]))
                j //= shape[d]
        else:  # a refined point's, as its row prints them
            f = rows[i].split(",")
            for d in range(dims):
                pv[d].append(float(f[1 + d]) if f[1 + d] else math.nan)
    for d in range(dims):
        cols[params[d]] = np.array(pv[d], dtype=np.float64)
    cols["status"] = np.array([v[0] for v in values], dtype=str)
    cols["level"] = np.array([lib.sq_sweep_level(sw, i) for i in range(npts)], dtype=np.int64)
    for m in pts.metrics:
        cols[m] = pts.column(m)
    r.columns = cols
    r.failures = {i: m for i, m in enumerate(pts.messages[:npts]) if m is not None}
    return r
