"""graze_worker — audit a Python ray-intersection routine with graze.

A worker speaks graze's worker protocol (docs/protocol.md) on file
descriptors 3 (requests) and 4 (answers): it lists its routines, then
answers batches of cases until graze closes the pipe. Register each routine
by family, name and type, and call run():

    import graze_worker as gw

    @gw.sphere("mine", "f64", "my sphere test")
    def mine(o, d, c, r):          # lists of floats; return t, or None for a miss
        ...

    gw.run("mypy")                 # then: graze run --plugin mine.py ...

The families and their arguments (the same arrays as include/graze/plugin.h):
  sphere(o, d, center, radius)        -> t | None
  plane(o, d, plane)                  -> t | None        (plane: a, b, c, d of a x + b y + c z + d = 0)
  polygon(o, d, vertices)             -> t | None        (vertices: a list of [x, y, z])
  box(o, d, lo, hi)                   -> (t0, t1) | ("inside", t1) | None   (first_surface=True: t | None)
  polyhedron(o, d, halfspaces)        the same (halfspaces: a list of [a, b, c, d] of a x + b y + c z + d <= 0)
  mesh(prepare, intersect)            prepare(vertices, triangles) -> handle;
                                      intersect(handle, o, d) -> (t, triangle) | None
  point_in_polygon(point, rings, rule) -> True (inside) | False (outside) | gw.BOUNDARY
                                      (rings: lists of [x, y], the outer ring first, then
                                      the holes, each closed implicitly; rule: "even-odd"
                                      or "nonzero")
Each takes, as keyword arguments, the contract its library states
(include/graze/plugin.h's flags): first_surface, no_inside, parity,
cull_back; a point-in-polygon routine's boundary contract boundary_closed
(a point on an edge or at a vertex is inside), boundary_open (outside) or
boundary_reported (it answers gw.BOUNDARY); without one, boundary points
are not judged.

numpy routines over whole requests (one call a batch, so a vectorised
routine is audited at numpy's speed; needs numpy):

    @gw.batch("sphere", "mine-np", "f64", "my numpy sphere test")
    def mine_np(O, D, C, R):       # (n, 3) arrays and (n,) radii
        ...                        # return an (n,) array of t, NaN for a miss

A routine may return gw.NOT_APPLICABLE, or gw.OUTSIDE_RANGE (the input is
outside the library's stated working range: counted outside its contract). "f32" routines see every input
rounded to float32 (to nearest) and their t is taken as a float32. An
exception in a routine is that case's finding (crash:exception NAME); the
worker goes on.
"""

import math
import os
import struct
import sys
import time

try:  # numpy batch routines (gw.batch) need it; the rest does not
    import numpy as np
except ImportError:
    np = None

PROTOCOL_VERSION = "1.1"
NOT_APPLICABLE = object()
OUTSIDE_RANGE = object()
BOUNDARY = object()

_TABLE, _REQUEST, _ANSWER, _END = 0x47525A54, 0x47525A51, 0x47525A41, 0x47525A45
_RAY_ONLY, _RAY_REALS, _TIMED = 0x80000000, 6, 2
_clock = time.perf_counter_ns
_TYPES = {"f32": 1, "f64": 2}
_routines = []


# The contracts a library states (include/graze/plugin.h's flags), given as
# keyword arguments: first_surface, no_inside, parity, cull_back, and a
# point-in-polygon routine's boundary_closed, boundary_open, boundary_reported.
_FLAGS = {"first_surface": 4, "no_inside": 8, "parity": 16, "cull_back": 32,
          "boundary_closed": 64, "boundary_open": 128, "boundary_reported": 256}


def _flags(contract):
    f = 0
    for k, v in contract.items():
        if k not in _FLAGS:
            raise ValueError("graze_worker: no contract named %r (%s)" % (k, ", ".join(_FLAGS)))
        if v:
            f |= _FLAGS[k]
    return f


def _register(family, name, type_, description, call, contract=None, **extra):
    if type_ not in _TYPES:
        raise ValueError("graze_worker: type must be 'f32' or 'f64', not %r" % (type_,))
    r = {"family": family, "name": name, "type": type_, "description": description, "call": call,
         "flags": _flags(contract or {})}
    r.update(extra)
    _routines.append(r)


def sphere(name, type_="f64", description="", **contract):
    def add(f):
        _register("sphere", name, type_, description, lambda r: f(r[0:3], r[3:6], r[6:9], r[9]), contract)
        return f
    return add


def plane(name, type_="f64", description="", **contract):
    def add(f):
        _register("plane", name, type_, description, lambda r: f(r[0:3], r[3:6], r[6:10]), contract)
        return f
    return add


def polygon(name, type_="f64", description="", **contract):
    def add(f):
        _register("polygon", name, type_, description,
                  lambda r: f(r[0:3], r[3:6], [r[i:i + 3] for i in range(6, len(r), 3)]), contract)
        return f
    return add


def box(name, type_="f64", description="", **contract):
    """An axis-aligned box lo <= x <= hi: f(o, d, lo, hi) returns None (a
    miss), (t0, t1) (enters at t0, leaves at t1; a touch has t0 == t1), or
    ("inside", t1) (the origin in the box, leaving at t1). With
    first_surface=True it returns the first surface point's t alone."""
    def add(f):
        _register("box", name, type_, description, lambda r: f(r[0:3], r[3:6], r[6:9], r[9:12]), contract,
                  interval=True)
        return f
    return add


def polyhedron(name, type_="f64", description="", **contract):
    """A convex polyhedron, the intersection of halfspaces a x + b y + c z +
    d <= 0 (f(o, d, halfspaces), halfspaces a list of [a, b, c, d]; possibly
    unbounded): answers as a box routine does."""
    def add(f):
        _register("polyhedron", name, type_, description,
                  lambda r: f(r[0:3], r[3:6], [r[i:i + 4] for i in range(6, len(r) - 3, 4)]), contract,
                  interval=True)
        return f
    return add


def mesh(name, prepare, intersect, type_="f64", description="", **contract):
    state = {"key": None, "handle": None}

    def call(r, ints):
        key = (tuple(r[6:]), tuple(ints))
        if state["key"] != key:
            verts = [r[i:i + 3] for i in range(6, len(r), 3)]
            tris = [ints[i:i + 3] for i in range(0, len(ints), 3)]
            state["handle"], state["key"] = prepare(verts, tris), key
        return intersect(state["handle"], r[0:3], r[3:6])
    _register("mesh", name, type_, description, call, contract, mesh=True)
    _routines[-1]["flags"] |= 2  # GRAZE_REPORTS_HITS: a mesh routine may list every triangle it hits


def point_in_polygon(name, type_="f64", description="", **contract):
    """A 2D point against rings (the outer ring, then its holes) under a fill
    rule: f(point, rings, rule) returns True (inside), False (outside) or
    gw.BOUNDARY (on an edge or at a vertex; only with boundary_reported=True).
    The record: the point, then every ring's vertices; its integers the rule
    (0 even-odd, 1 nonzero), then each ring's size."""
    def add(f):
        state = {"key": None, "rings": None}

        def call(r, ints):
            key = (tuple(r[2:]), tuple(ints))
            if state["key"] != key:
                rings, k = [], 2
                for size in ints[1:]:
                    rings.append([r[i:i + 2] for i in range(k, k + 2 * size, 2)])
                    k += 2 * size
                if k != len(r):
                    raise ValueError("graze_worker: a point-in-polygon record whose ring sizes do not add up")
                state["rings"], state["key"] = rings, key
            return f(r[0:2], state["rings"], "nonzero" if ints and ints[0] == 1 else "even-odd")
        _register("point-in-polygon", name, type_, description, call, contract, mesh=True, region=True)
        return f
    return add


# ---------------------------------------------------------------- numpy batches

# A batch routine sees a whole request at once, as numpy arrays, so that a
# vectorised routine is audited at numpy's speed: one call a request, not one
# a case. The families whose cases are all alike (sphere, plane, box):
#   sphere: f(O, D, C, R) -> T      O, D, C: (n, 3); R: (n,)
#   plane:  f(O, D, P) -> T         P: (n, 4), a b c d of a x + b y + c z + d = 0
#   box:    f(O, D, LO, HI) -> T    LO, HI: (n, 3); T the first surface point
#                                   (the entry, or the exit from inside): the
#                                   first_surface contract, always
# T is an (n,) array, NaN for a miss; float32 arrays for "f32" routines. An
# exception in the call is no one case's: the request's cases are then
# called one at a time, each exception that case's finding. A crash or a
# hang ends the worker as any routine's does (graze finds the case by
# sending the cases one at a time); a batch must finish within the case
# timeout (--case-timeout) as a whole.
_BATCH = {"sphere": (10, lambda f, r: f(r[:, 0:3], r[:, 3:6], r[:, 6:9], r[:, 9])),
          "plane": (10, lambda f, r: f(r[:, 0:3], r[:, 3:6], r[:, 6:10])),
          "box": (12, lambda f, r: f(r[:, 0:3], r[:, 3:6], r[:, 6:9], r[:, 9:12]))}


def batch(family, name, type_="f64", description="", **contract):
    """Registers a numpy routine over whole requests (see above)."""
    if np is None:
        raise ImportError("graze_worker: batch routines need numpy (Debian: apt-get install python3-numpy)")
    if family not in _BATCH:
        raise ValueError("graze_worker: batch routines are for %s, not %r" % (", ".join(_BATCH), family))
    if family == "box":
        contract["first_surface"] = True

    def add(f):
        _register(family, name, type_, description, f, contract, batch=_BATCH[family])
        return f
    return add


# ---------------------------------------------------------------- the wire

def _f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def _x87(x):
    """x as the 16 bytes of an x87 80-bit extended value (exact: every double is one)."""
    if x != x:
        return struct.pack("<QH6x", 0xC000000000000000, 0x7FFF)
    sign = 0x8000 if math.copysign(1.0, x) < 0 else 0
    x = abs(x)
    if x == 0:
        return struct.pack("<QH6x", 0, sign)
    if math.isinf(x):
        return struct.pack("<QH6x", 0x8000000000000000, sign | 0x7FFF)
    m, e = math.frexp(x)  # x = m 2^e, 0.5 <= m < 1
    return struct.pack("<QH6x", int(m * 2.0 ** 64), sign | (e - 1 + 16383))


def _str(s):
    b = s.encode("utf-8")
    return struct.pack("<I", len(b)) + b


class _In:
    def __init__(self, fd):
        self.f = os.fdopen(fd, "rb", buffering=1 << 16)

    def read(self, n):
        b = self.f.read(n)
        if b is None or len(b) < n:
            raise EOFError
        return b


_HEAD = struct.Struct("<IIIIBBBBii4x")
_TAIL = struct.Struct("<II8x")
_PAIR = struct.Struct("<II")
_ZERO_X87 = b"\0" * 16


def _answer(seq, index, hit=False, t=0.0, applicable=True, triangle=-1, hits=(), fault="", outside_range=False,
            inside=False, t1=0.0):
    f = fault.encode("utf-8")[:4096] if fault else b""
    head = _HEAD.pack(_ANSWER, seq, index, 0, 1 if hit else 0, int(inside), 1 if applicable else 0,
                      1 if outside_range else 0, 0, triangle)
    body = ((_x87(t) if t else _ZERO_X87) + (_x87(t1) if t1 else _ZERO_X87) + _ZERO_X87 * 3 +
            _TAIL.pack(len(hits), len(f)))
    if hits:
        body += struct.pack("<%di" % len(hits), *hits)
    return head + body + f


# An answer record as numpy sees it (docs/protocol.md), for batch answers.
_RECORD = None if np is None else np.dtype(
    [("magic", "<u4"), ("seq", "<u4"), ("index", "<u4"), ("fpenv", "<u4"), ("hit", "u1"), ("inside", "u1"),
     ("applicable", "u1"), ("outside_range", "u1"), ("root_count", "<i4"), ("triangle", "<i4"), ("pad0", "V4"),
     ("t_mant", "<u8"), ("t_se", "<u2"), ("pad1", "V6"), ("rest", "V64"), ("hits", "<u4"), ("fault_len", "<u4"),
     ("pad2", "V8")])

# The answer of a ray routine that missed or hit at t (no triangles, no
# fault): the common case, built from two packed halves.
_MISS_TAIL = _ZERO_X87 * 5 + _TAIL.pack(0, 0)
_HIT_TAIL = _ZERO_X87 * 4 + _TAIL.pack(0, 0)


def _ray_answer(seq, index, t):
    if t is None:
        return _HEAD.pack(_ANSWER, seq, index, 0, 0, 0, 1, 0, 0, -1) + _MISS_TAIL
    return _HEAD.pack(_ANSWER, seq, index, 0, 1, 0, 1, 0, 0, -1) + _x87(t) + _HIT_TAIL


def _call(r, reals, ints):
    if r["type"] == "f32":
        reals = [_f32(x) for x in reals]
    result = r["call"](reals, ints) if r.get("mesh") else r["call"](reals)
    if result is NOT_APPLICABLE:
        return {"applicable": False}
    if result is OUTSIDE_RANGE:
        return {"outside_range": True}
    if result is None:
        return {}
    if r.get("region"):
        if result is BOUNDARY:
            if not r["flags"] & _FLAGS["boundary_reported"]:
                raise ValueError("BOUNDARY answered by a routine without the boundary_reported contract")
            return {"inside": 2}
        if not isinstance(result, bool):
            raise TypeError("a point-in-polygon routine answers True, False or gw.BOUNDARY")
        return {"hit": True} if result else {}
    rnd = _f32 if r["type"] == "f32" else float
    if r.get("mesh"):
        t, tri = result[0], result[1]
        hits = list(result[2]) if len(result) > 2 else []
        return {"hit": True, "t": rnd(float(t)), "triangle": int(tri), "hits": hits}
    if r.get("interval") and isinstance(result, (tuple, list)):
        if result[0] == "inside":
            return {"hit": True, "inside": True, "t1": rnd(float(result[1]))}
        return {"hit": True, "t": rnd(float(result[0])), "t1": rnd(float(result[1]))}
    return {"hit": True, "t": rnd(float(result))}


def _x87_rows(t):
    """The answer records' t field for a float64 array: (n,) uint64
    significands and (n,) uint16 sign-and-exponent words, exact (every
    double is an x87 value); subnormal and non-finite values are left to
    _x87 by the caller (marked in the returned mask)."""
    bits = t.view(np.uint64)
    e = ((bits >> np.uint64(52)) & np.uint64(0x7FF)).astype(np.int64)
    frac = bits & np.uint64((1 << 52) - 1)
    sign = ((bits >> np.uint64(63)) << np.uint64(15)).astype(np.uint16)
    zero = (e == 0) & (frac == 0)
    mant = np.where(zero, np.uint64(0), (np.uint64(1) << np.uint64(63)) | (frac << np.uint64(11)))
    exp = np.where(zero, 0, e - 1023 + 16383).astype(np.uint16)
    odd = ((e == 0) & (frac != 0)) | (e == 0x7FF)
    return mant, sign | exp, odd


def _batch_answers(seq, t, faults):
    """The records of a batch routine's answers: t (float64, NaN a miss),
    faults {index: finding}; one numpy pass for the common records."""
    n = len(t)
    rec = np.zeros(n, dtype=_RECORD)
    rec["magic"], rec["seq"], rec["index"], rec["applicable"], rec["triangle"] = _ANSWER, seq, np.arange(n), 1, -1
    hit = ~np.isnan(t)
    rec["hit"] = hit
    tt = np.where(hit, t, 0.0)
    mant, se, odd = _x87_rows(tt)
    rec["t_mant"], rec["t_se"] = mant, se
    out = bytearray(rec.tobytes())
    for i in np.nonzero(odd & hit)[0]:
        out[128 * i + 32:128 * i + 48] = _x87(float(tt[i]))
    if not faults:
        return bytes(out)
    parts, at = [], 0
    for i in sorted(faults):
        parts.append(bytes(out[128 * at:128 * i]))
        parts.append(_answer(seq, i, fault=faults[i]))
        at = i + 1
    parts.append(bytes(out[128 * at:]))
    return b"".join(parts)


def _run_batch(r, seq, rows):
    """A batch routine over a request's rows (an (n, width) float64 array):
    (answer bytes, the call's time in ns)."""
    n = len(rows)
    apply = r["batch"][1]
    f32 = r["type"] == "f32"
    if f32:
        rows = rows.astype(np.float32)
    kind = np.float32 if f32 else np.float64

    def one(x):
        got = np.asarray(apply(r["call"], x), dtype=kind).reshape(len(x))
        return got.astype(np.float64)
    faults = {}
    start = _clock()
    try:
        t = one(rows)
        ns = _clock() - start - _clock_cost()
    except Exception:  # no one case's: each case alone, each exception its own (not timed)
        ns = None
        t = np.full(n, np.nan)
        for i in range(n):
            try:
                t[i] = one(rows[i:i + 1])[0]
            except Exception as e:
                faults[i] = "crash:exception " + type(e).__name__
    return _batch_answers(seq, t, faults), None if ns is None else max(0, round(ns))


def _clock_cost():
    """The clock's own cost in ns, taken off each call's time: the mean of
    many back-to-back readings, the slowest tenth left out (a preemption is not the clock's
    cost). The mean, not the least, keeps the sum over many calls unbiased."""
    deltas = []
    for _ in range(256):
        start = _clock()
        deltas.append(_clock() - start)
    deltas.sort()
    kept = deltas[: len(deltas) * 9 // 10]
    return sum(kept) / len(kept)


def run(name):
    """Lists the registered routines to graze and answers its requests until it closes the pipe."""
    out = os.fdopen(4, "wb", buffering=0)
    hello = struct.pack("<II", _TABLE, 0) + _str(name) + struct.pack("<I", len(_routines))
    for r in _routines:
        hello += _str(r["name"]) + _str(r["family"]) + struct.pack("<I", _TYPES[r["type"]]) + _str(r["description"])
        hello += struct.pack("<I", r["flags"])  # GRAZE_REPORTS_HITS for meshes, and the stated contracts
    out.write(hello)
    inp = _In(3)
    while True:
        try:
            magic, seq, routine, n, _flags = struct.unpack("<IIIII", inp.read(20))
        except EOFError:
            return
        if magic != _REQUEST or routine >= len(_routines):
            sys.exit(2)
        r = _routines[routine]
        # The whole request is read before any answer is written, so that
        # neither side blocks on a full pipe (graze writes it all first).
        if r.get("batch"):
            # A batch family's records are all whole and alike (graze sends
            # cases of fewer than 64 reals whole): read at once, as one array.
            width = r["batch"][0]
            raw = inp.read(n * (8 + 8 * width)) if n else b""
            rec = np.frombuffer(raw, dtype=np.dtype([("nr", "<u4"), ("ni", "<u4"), ("reals", "<f8", (width,))]))
            if n and (np.any(rec["nr"] != width) or np.any(rec["ni"] != 0)):
                sys.exit(2)  # not this family's records: the stream cannot be read on
            answers, routine_ns = _run_batch(r, seq, np.ascontiguousarray(rec["reals"]))
            end = (struct.pack("<IIII", _END, seq, n, 0) if routine_ns is None else
                   struct.pack("<IIIIQ", _END, seq, n, _TIMED, routine_ns))
            out.write(answers + end)
            continue
        cases = []
        reals, ints = [], []
        for i in range(n):
            nr, ni = _PAIR.unpack(inp.read(8))
            if nr & _RAY_ONLY:
                reals = list(struct.unpack("<%dd" % _RAY_REALS, inp.read(8 * _RAY_REALS))) + reals[_RAY_REALS:]
            else:
                reals = list(struct.unpack("<%dd" % nr, inp.read(8 * nr)))
                ints = list(struct.unpack("<%dq" % ni, inp.read(8 * ni)))
            cases.append((reals, ints))
        pending, last = [], time.perf_counter_ns()
        f32 = r["type"] == "f32"
        fast = not r.get("mesh") and not r.get("interval")
        call = r["call"]
        routine_ns = 0
        for i, (reals, ints) in enumerate(cases):
            a = res = None
            start = _clock()
            try:
                if fast:  # a ray routine: t, None, or one of the markers
                    res = call([_f32(x) for x in reals] if f32 else reals)
                else:
                    a = _call(r, reals, ints)
            except Exception as e:  # the routine's own failure: a finding on this case
                a = {"fault": "crash:exception " + type(e).__name__}
            # The call's own time (the routine and its arguments' unpacking,
            # as a built-in's call is timed); the clock's own cost is taken
            # off after the loop.
            now = _clock()
            routine_ns += now - start
            if fast and a is None:
                if res is NOT_APPLICABLE:
                    a = {"applicable": False}
                elif res is OUTSIDE_RANGE:
                    a = {"outside_range": True}
                else:
                    t = None if res is None else float(res)
                    pending.append(_ray_answer(seq, i, _f32(t) if f32 and t is not None else t))
            if a is not None:
                pending.append(_answer(seq, i, **a))
            # Answers go out at least every tenth of a second (graze's deadline
            # for the next answer is the case timeout and half a second).
            if now - last >= 100_000_000 or len(pending) >= 512:
                out.write(b"".join(pending))
                pending.clear()
                last = now
        routine_ns -= n * _clock_cost()
        # The end record, with the routine's time (version 1.1: status bit 2).
        pending.append(struct.pack("<IIIIQ", _END, seq, n, _TIMED, max(0, round(routine_ns))))
        out.write(b"".join(pending))
        pending.clear()
