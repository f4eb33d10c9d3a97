"""Worlds built and stepped from Python: sq_model_build, sq_state_*,
sq_integrator_*, sq_step, without run files.

    w = squama.World()
    p = w.add_pillar(segments=8)
    w.add_load(p, segment=8, r_mm=w.segment(p, 8)["length_mm"], fx_N=0.1, ramp_s=2e-3)
    m = w.build()
    s = m.state()
    rk4 = m.integrator("rk4", dt_s=1e-6)
    rk4.advance(s, 20e-3)
    x, y = s.node(p, 8)
"""
import operator
import threading
import numpy as np

from ._lib import ffi, lib
from ._run import _ERR, Error, _raise, _s, status_name

_SECTIONS = {"rect": 0, "u": 1}
_PATHS = {"fixed": 0, "constant_velocity": 1, "table": 2}
_RULES = {"given": 0, "zero_slope": 1}
MATERIALS = {"scale": 0, "plastic": 1, "glass": 2, "wood": 3}


# the fields a World sets itself from its arguments: setting them by name
# would let a count disagree with the array it counts (the library then
# reads past the array)
_OWN = {"segment_count", "segments", "table", "name"}
# Integrator.advance's part: steps between two returns to Python, where
# Ctrl-C can stop it (about 6 ms of RK4 on an engagement, 0.1 s of the
# implicit method; a part costs Python microseconds)
_ADVANCE_STEPS = 2000


def _set_fields(cdata, fields, what):
    for k, v in fields.items():
        if k in _OWN:
            raise TypeError("%s: %r is set from the arguments (segments=..., path=..., name=...), "
                            "not as a field" % (what, k))
        try:
            setattr(cdata, k, v)
        except AttributeError:
            raise TypeError("%s has no field %r" % (what, k)) from None
        except (TypeError, OverflowError) as e:
            raise TypeError("%s.%s = %r: %s" % (what, k, v, e)) from None


def _choice(value, choices, what):
    """A choice given by its name (or its number, as the C enum)."""
    if isinstance(value, str):
        if value not in choices:
            raise ValueError("%s = %r: one of %s" % (what, value, ", ".join(choices)))
        return choices[value]
    return value


def _count(n, what, lo=1, hi=256):
    """A whole number of things, checked before cffi allocates for it."""
    try:
        k = operator.index(n)
    except TypeError:
        raise TypeError("%s = %r: a whole number" % (what, n)) from None
    if not lo <= k <= hi:
        raise ValueError("%s = %d: must be from %d to %d" % (what, k, lo, hi))
    return k


class World:
    """Definitions of bodies, loads and contact, turned into a Model by
    build().  Bodies are numbered in the order they are added."""

    def __init__(self, gravity_mm_s2=(0.0, 0.0), **contact):
        """gravity_mm_s2: the gravity vector (x, y) in mm/s^2, e.g.
        (0, -9806.65); contact: sqContactDef's fields (enabled, band_mm,
        geometry, ...)."""
        self._def = ffi.new("sqWorldDef *", lib.sq_default_world_def())
        g = [float(v) for v in gravity_mm_s2]
        if len(g) != 2:
            raise ValueError("gravity_mm_s2 = %r: two values (x, y) in mm/s^2" % (gravity_mm_s2,))
        self._def.gravity_mm_s2 = g
        _set_fields(self._def.contact, contact, "sqContactDef")
        self._bodies = []  # (sqBodyDef, segments, keep-alive)
        self._loads = []

    def _add(self, body, segs, keep, fields, path):
        name = fields.pop("name", None)
        if name is not None:
            if not isinstance(name, str) or "\0" in name:
                raise TypeError("name = %r: a text without NUL" % (name,))
            keep.append(ffi.new("char[]", name.encode()))
            body.name = keep[-1]
        if "base_rule" in fields:
            fields["base_rule"] = _choice(fields["base_rule"], _RULES, "base_rule")
        if "material" in fields:
            fields["material"] = _choice(fields["material"], MATERIALS, "material")
        _set_fields(body, fields, "sqBodyDef")
        if path:
            path = dict(path)
            body.path.kind = _choice(path.pop("kind", "fixed"), _PATHS, "path kind")
            table = {k: path.pop(k) for k in ("t_s", "dx_mm", "dy_mm") if k in path}
            if table:
                missing = [k for k in ("t_s", "dx_mm", "dy_mm") if k not in table]
                if missing:
                    raise ValueError("path table: %s missing (t_s, dx_mm and dy_mm, one value "
                                     "each per row)" % ", ".join(missing))
                lens = {k: len(table[k]) for k in ("t_s", "dx_mm", "dy_mm")}
                if len(set(lens.values())) != 1:
                    raise ValueError("path table: t_s, dx_mm and dy_mm have %d, %d and %d values: "
                                     "one each per row" % tuple(lens.values()))
                arrs = [ffi.new("double[]", [float(v) for v in table[k]])
                        for k in ("t_s", "dx_mm", "dy_mm")]
                keep.extend(arrs)
                body.path.table.count = lens["t_s"]
                body.path.table.t_s, body.path.table.dx_mm, body.path.table.dy_mm = arrs
            _set_fields(body.path, path, "sqPathDef")
        self._bodies.append((body, segs, keep))
        return len(self._bodies) - 1

    def add_pillar(self, segments=8, base_x_mm=0.0, **fields):
        """The paper's pillar (sq_pillar_def); fields override its sqBodyDef."""
        segments = _count(segments, "segments", 2)
        body = ffi.new("sqBodyDef *")
        segs = ffi.new("sqSegmentDef[]", segments)
        err = ffi.new("char[]", _ERR)
        st = lib.sq_pillar_def(body, segs, segments, base_x_mm, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        return self._add(body, segs, [], fields, fields.pop("path", None))

    def add_scale(self, segments=8, theta0_deg=0.0, k_base_Nmm_per_rad=4.0, **fields):
        """The paper's scale (sq_scale_def) at base angle theta0_deg below
        the horizontal; fields override its sqBodyDef."""
        segments = _count(segments, "segments", 2)
        body = ffi.new("sqBodyDef *")
        segs = ffi.new("sqSegmentDef[]", segments)
        err = ffi.new("char[]", _ERR)
        st = lib.sq_scale_def(body, segs, segments, theta0_deg, k_base_Nmm_per_rad, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        return self._add(body, segs, [], fields, fields.pop("path", None))

    def add_body(self, segments, **fields):
        """Any chain: segments is a list of dicts with length_mm,
        thickness_mm, width_mm (and wall_height_mm, kind "rect" or "u");
        fields are sqBodyDef's (youngs_modulus_MPa, density_kg_m3, ...),
        path a dict of sqPathDef's fields (kind "fixed",
        "constant_velocity" or "table" with t_s, dx_mm, dy_mm lists)."""
        segments = list(segments)
        _count(len(segments), "the number of segments")
        body = ffi.new("sqBodyDef *", lib.sq_default_body_def())
        segs = ffi.new("sqSegmentDef[]", len(segments))
        for i, sd in enumerate(segments):
            sd = dict(sd)
            if "kind" in sd:
                sd["kind"] = _choice(sd["kind"], _SECTIONS, "segment %d kind" % (i + 1))
            _set_fields(segs[i], sd, "sqSegmentDef")
        body.segment_count = len(segments)
        body.segments = segs
        return self._add(body, segs, [], fields, fields.pop("path", None))

    def segment(self, body, seg):
        """Segment seg (1..n) of a body's definition, as a dict (lengths in
        mm; kind 0 a rectangle, 1 a U)."""
        body = operator.index(body)
        if not 0 <= body < len(self._bodies):
            raise IndexError("body %d: the world has bodies 0 to %d" % (body, len(self._bodies) - 1))
        n = len(self._bodies[body][1])
        seg = operator.index(seg)
        if not 1 <= seg <= n:
            raise IndexError("segment %d of body %d: 1 to %d" % (seg, body, n))
        s = self._bodies[body][1][seg - 1]
        return {k: getattr(s, k) for k in ("length_mm", "thickness_mm", "width_mm",
                                          "wall_height_mm", "kind")}

    def add_load(self, body, segment, r_mm, fx_N=0.0, fy_N=0.0, ramp_s=0.0):
        """A dead point force on a body's segment (1..n) at r_mm from its
        proximal node, raised over ramp_s."""
        self._loads.append((body, segment, r_mm, fx_N, fy_N, ramp_s))

    def build(self):
        """Validate the definitions: an immutable Model."""
        nb = len(self._bodies)
        bodies = ffi.new("sqBodyDef[]", max(nb, 1))
        for i, (b, _, _) in enumerate(self._bodies):
            bodies[i] = b[0]
        loads = ffi.new("sqLoadDef[]", max(len(self._loads), 1))
        for i, L in enumerate(self._loads):
            loads[i] = L
        self._def.body_count = nb
        self._def.bodies = bodies
        self._def.load_count = len(self._loads)
        self._def.loads = loads
        out = ffi.new("sqModel **")
        err = ffi.new("char[]", _ERR)
        st = lib.sq_model_build(self._def, out, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        return Model(ffi.gc(out[0], lib.sq_model_free))


class Model:
    """An immutable model (sqModel): bodies, their derived properties."""

    def __init__(self, ptr):
        self._ptr = ptr

    @property
    def body_count(self):
        """The number of bodies."""
        return lib.sq_model_body_count(self._ptr)

    @property
    def dof(self):
        """Degrees of freedom: every flexible segment's angle, then the carriers' free
        coordinates (the state vector holds these, then their rates)."""
        return lib.sq_model_dof(self._ptr)

    def _body(self, body):
        """body as an int (numpy's too) in range, or IndexError (the C
        functions give 0 or "" for a body the model lacks)."""
        body = operator.index(body)
        nb = lib.sq_model_body_count(self._ptr)
        if not 0 <= body < nb:
            raise IndexError("body %d: the model has bodies 0 to %d" % (body, nb - 1))
        return body

    def body_name(self, body):
        """Body `body`'s name (IndexError for a body the model lacks)."""
        return _s(lib.sq_model_body_name(self._ptr, self._body(body)))

    def find_body(self, name):
        """The index of the first body called `name`, or -1."""
        if not isinstance(name, str):
            raise TypeError("find_body: a body's name (str), not %s" % type(name).__name__)
        return lib.sq_model_find_body(self._ptr, name.encode())

    def segment_count(self, body):
        """The number of segments of body `body`."""
        return lib.sq_model_segment_count(self._ptr, self._body(body))

    def segment(self, body, seg):
        """Derived properties of segment seg (1..n): mass_kg, k_joint_Nmm_per_rad, ..."""
        body, seg = self._body(body), operator.index(seg)
        p = ffi.new("sqSegmentProps *")
        if lib.sq_model_segment(self._ptr, body, seg, p) != lib.SQ_OK:
            raise IndexError("body %d has no segment %d" % (body, seg))
        return {k: getattr(p, k) for k in dir(p)}

    def max_frequency_rad_s(self):
        """The highest natural frequency of the model at rest (rad/s): RK4's
        stable step is about 2.785 over it."""
        w = ffi.new("double *")
        st = lib.sq_model_max_frequency(self._ptr, w)
        if st != lib.SQ_OK:
            raise Error(status_name(st), status_name(st))
        return w[0]

    def state(self):
        """A new state at t = 0: straight bodies at their initial directions, at rest."""
        out = ffi.new("sqState **")
        st = lib.sq_state_new(self._ptr, out)
        if st != lib.SQ_OK:
            raise MemoryError(status_name(st))
        return State(self, ffi.gc(out[0], lib.sq_state_free))

    def integrator(self, kind="rk4", dt_s=1e-6, **fields):
        """An integrator: "rk4" (fixed step dt_s), "rkf45" or "rk8pd"
        (adaptive; abs_tol, rel_tol, min_dt_s ...), "implicit" (stiff,
        error-controlled, with contact events; abs_tol, rel_tol) or "auto"
        (the implicit method, RK4 at dt_s where its steps would be short;
        switch_ratio); implicit and auto default to abs_tol = rel_tol =
        1e-6, as in run files.  One integrator may step many states, in turn
        or one after another: what it remembers of a run is kept with each
        state, and a state changed with set_vector (or reset) starts as with
        a new one (sq_integrator_new in squama.h says what is bit-identical)."""
        d = ffi.new("sqIntegratorDef *", lib.sq_default_integrator_def())
        if isinstance(kind, str):
            k = lib.sq_integrator_kind_from_name(kind.encode())
        elif isinstance(kind, (int, np.integer)) and not isinstance(kind, bool):
            k = int(kind)
        else:
            k = -1
        if not 0 <= k <= lib.SQ_INTEGRATOR_AUTO:
            raise ValueError("integrator %r: rk4, rkf45, rk8pd, implicit or auto" % (kind,))
        d.kind = k
        d.dt_s = dt_s
        if k in (lib.SQ_INTEGRATOR_IMPLICIT, lib.SQ_INTEGRATOR_AUTO):
            # the run files' default for these methods (docs/model.md)
            d.abs_tol = d.rel_tol = lib.sq_default_tolerance(k)
        _set_fields(d, fields, "sqIntegratorDef")
        out = ffi.new("sqIntegrator **")
        err = ffi.new("char[]", _ERR)
        st = lib.sq_integrator_new(self._ptr, d, out, err, _ERR)
        if st != lib.SQ_OK:
            _raise(st, err)
        return Integrator(self, ffi.gc(out[0], lib.sq_integrator_free))


class State:
    """Everything that changes during a run (sqState)."""

    def __init__(self, model, ptr):
        self.model = model
        self._ptr = ptr

    @property
    def time_s(self):
        """The state's time (s)."""
        return lib.sq_state_time_s(self._ptr)

    def _index(self, body, k, lo, what):
        """body and k as ints (numpy's too), each in range, or IndexError
        (the library reads NaN for an index it does not have)."""
        body, k = self.model._body(body), operator.index(k)
        n = lib.sq_model_segment_count(self.model._ptr, body)
        if not lo <= k <= n:
            raise IndexError("%s %d of body %d: %d to %d" % (what, k, body, lo, n))
        return body, k

    def node(self, body, node):
        """(x_mm, y_mm) of node 0..n of a body."""
        body, node = self._index(body, node, 0, "node")
        x = ffi.new("double *")
        y = ffi.new("double *")
        lib.sq_state_node(self.model._ptr, self._ptr, body, node, x, y)
        return x[0], y[0]

    def nodes(self, body):
        """Every node of a body: two arrays x_mm, y_mm (base to tip)."""
        n = self.model.segment_count(body) + 1
        pts = [self.node(body, k) for k in range(n)]
        return np.array([p[0] for p in pts]), np.array([p[1] for p in pts])

    def angle_rad(self, body, seg):
        """The direction (rad) of segment 1..n of a body."""
        body, seg = self._index(body, seg, 1, "segment")
        return lib.sq_state_angle_rad(self.model._ptr, self._ptr, body, seg)

    def vector(self):
        """The state vector: angles (rad), then rates (rad/s)."""
        n = lib.sq_model_state_size(self.model._ptr)
        y = ffi.new("double[]", n)
        lib.sq_state_get(self.model._ptr, self._ptr, y)
        return np.array(ffi.unpack(y, n))

    def set_vector(self, t_s, y):
        """Set the time (s) and the state vector: angles (rad) and carrier
        coordinates (mm), then their rates (rad/s, mm/s); the contact
        history is rebuilt before the next step."""
        n = lib.sq_model_state_size(self.model._ptr)
        y = [float(v) for v in y]
        if len(y) != n:
            raise ValueError("the state vector has %d values, not %d" % (n, len(y)))
        if not (np.isfinite(t_s) and all(np.isfinite(y))):
            raise ValueError("set_vector: the time (s) and every angle (rad) and rate (rad/s) "
                             "must be finite numbers")
        st = lib.sq_state_set(self.model._ptr, self._ptr, t_s, ffi.new("double[]", y))
        if st != lib.SQ_OK:
            raise Error(status_name(st), status_name(st))

    def reset(self):
        """Back to the model's initial state at t = 0."""
        lib.sq_state_reset(self.model._ptr, self._ptr)

    def copy(self):
        """An independent copy (time, vector, contact history, counters)."""
        s = self.model.state()
        lib.sq_state_copy(self.model._ptr, s._ptr, self._ptr)
        return s

    def energy(self):
        """kinetic_mJ, spring_mJ, gravity_mJ, load_mJ, contact_mJ."""
        e = lib.sq_state_energy(self.model._ptr, self._ptr)
        return {k: getattr(e, k) for k in ("kinetic_mJ", "spring_mJ", "gravity_mJ", "load_mJ",
                                           "contact_mJ")}

    def contacts(self):
        """The tracked contacts, as dicts of sqContactInfo's fields."""
        out = []
        info = ffi.new("sqContactInfo *")
        for i in range(lib.sq_state_contact_count(self._ptr)):
            lib.sq_state_contact(self._ptr, i, info)
            out.append({k: getattr(info, k) for k in dir(info)})
        return out

    @property
    def steps(self):
        """Accepted steps taken on this state."""
        return int(lib.sq_state_stats(self._ptr).steps)


class StepError(Error):
    """A step failed numerically; the state is left at the last good step."""

    def __init__(self, status, t_s):
        super().__init__("%s at t = %.9g s" % (status, t_s), status)
        self.t_s = t_s


def _time(t, what):
    """A time in s as a float (a TypeError naming it otherwise)."""
    try:
        return float(t)
    except (TypeError, ValueError):
        raise TypeError("%s = %r: a time in s (a number)" % (what, t)) from None


class Integrator:
    """A stepper and its buffers (sqIntegrator).  Its buffers serve one step
    at a time: two threads that step states with one Integrator take turns
    (each step or advance holds its lock); for steps in parallel give each
    thread its own Integrator (model.integrator(...)), which costs little."""

    def __init__(self, model, ptr):
        self.model = model
        self._ptr = ptr
        self._lock = threading.Lock()

    @staticmethod
    def _check(st, state):
        if st == lib.SQ_ERR_INPUT:
            # the library refuses a state whose model has another shape
            raise ValueError("the state does not fit this integrator's model: it was made by "
                             "a model of another shape (bodies, segments, carriers)")
        if st != lib.SQ_OK:
            raise StepError(status_name(st), state.time_s)

    def step(self, state, t_max_s):
        """One step (RK4: dt, or t_max_s - t if shorter; adaptive: one
        accepted step of at most t_max_s - t); t_max_s in s, inf for no
        limit; at or before the state's time it takes no step."""
        t_max_s = _time(t_max_s, "step: t_max_s")
        if np.isnan(t_max_s):
            raise ValueError("step: t_max_s = nan s: a time, or inf for no limit")
        if not isinstance(state, State):
            raise TypeError("step: a State, not %s" % type(state).__name__)
        with self._lock:
            st = lib.sq_step(self.model._ptr, state._ptr, self._ptr, t_max_s)
        self._check(st, state)

    def advance(self, state, t_end_s):
        """Step to t_end_s (s) exactly (the last fixed step is shortened)."""
        t_end_s = _time(t_end_s, "advance: t_end_s")
        if not np.isfinite(t_end_s):
            raise ValueError("advance: t_end_s = %r s: a finite time" % (t_end_s,))
        if not isinstance(state, State):
            raise TypeError("advance: a State, not %s" % type(state).__name__)
        done = ffi.new("int *")
        with self._lock:
            # in parts of _ADVANCE_STEPS steps (milliseconds), so that Ctrl-C
            # (KeyboardInterrupt) stops a long advance between two of them,
            # the state at a step; the parts give one sq_advance's bits
            while True:
                st = lib.sq_advance_steps(self.model._ptr, state._ptr, self._ptr, t_end_s,
                                          _ADVANCE_STEPS, done)
                if st != lib.SQ_OK or done[0]:
                    break
        self._check(st, state)
