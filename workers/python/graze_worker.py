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
  mesh(prepare, intersect)            prepare(vertices, triangles) -> handle;
                                      intersect(handle, o, d) -> (t, triangle) | None
A routine may return gw.NOT_APPLICABLE, or gw.OUTSIDE_RANGE (the input is
outside the library's stated working range: counted outside its contract). "f32" routines see every input
rounded to float32 (to nearest) and their t is taken as a float32. An
exception in a routine is that case's finding (crash:exception NAME); the
worker goes on. Nothing here is numpy-specific: a routine may use numpy.
"""

import math
import os
import struct
import sys
import time

PROTOCOL_VERSION = "1.1"
NOT_APPLICABLE = object()
OUTSIDE_RANGE = object()

_TABLE, _REQUEST, _ANSWER, _END = 0x47525A54, 0x47525A51, 0x47525A41, 0x47525A45
_RAY_ONLY, _RAY_REALS, _TIMED = 0x80000000, 6, 2
_clock = time.perf_counter_ns
_TYPES = {"f32": 1, "f64": 2}
_routines = []


def _register(family, name, type_, description, call):
    if type_ not in _TYPES:
        raise ValueError("graze_worker: type must be 'f32' or 'f64', not %r" % (type_,))
    _routines.append({"family": family, "name": name, "type": type_, "description": description, "call": call})


def sphere(name, type_="f64", description=""):
    def add(f):
        _register("sphere", name, type_, description, lambda r: f(r[0:3], r[3:6], r[6:9], r[9]))
        return f
    return add


def plane(name, type_="f64", description=""):
    def add(f):
        _register("plane", name, type_, description, lambda r: f(r[0:3], r[3:6], r[6:10]))
        return f
    return add


def polygon(name, type_="f64", description=""):
    def add(f):
        _register("polygon", name, type_, description,
                  lambda r: f(r[0:3], r[3:6], [r[i:i + 3] for i in range(6, len(r), 3)]))
        return f
    return add


def mesh(name, prepare, intersect, type_="f64", description=""):
    state = {"key": None, "handle": None}

    def call(r, ints):
        key = (tuple(r[6:]), tuple(ints))
        if state["key"] != key:
            verts = [r[i:i + 3] for i in range(6, len(r), 3)]
            tris = [ints[i:i + 3] for i in range(0, len(ints), 3)]
            state["handle"], state["key"] = prepare(verts, tris), key
        return intersect(state["handle"], r[0:3], r[3:6])
    _routines.append({"family": "mesh", "name": name, "type": type_, "description": description,
                      "call": call, "mesh": True})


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


def _answer(seq, index, hit=False, t=0.0, applicable=True, triangle=-1, hits=(), fault="", outside_range=False):
    f = fault.encode("utf-8")[:4096] if fault else b""
    head = _HEAD.pack(_ANSWER, seq, index, 0, 1 if hit else 0, 0, 1 if applicable else 0, 1 if outside_range else 0,
                      0, triangle)
    body = (_x87(t) if t else _ZERO_X87) + _ZERO_X87 * 4 + _TAIL.pack(len(hits), len(f))
    if hits:
        body += struct.pack("<%di" % len(hits), *hits)
    return head + body + f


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
    if r.get("mesh"):
        t, tri = result[0], result[1]
        hits = list(result[2]) if len(result) > 2 else []
        return {"hit": True, "t": float(t), "triangle": int(tri), "hits": hits}
    t = float(result)
    return {"hit": True, "t": _f32(t) if r["type"] == "f32" else t}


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
        hello += struct.pack("<I", 2 if r.get("mesh") else 0)  # GRAZE_REPORTS_HITS for meshes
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
        fast = not r.get("mesh")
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
