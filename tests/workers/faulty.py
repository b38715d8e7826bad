"""tests/workers/faulty.py — a Python worker (workers/python/graze_worker.py)
whose sphere routines are the textbook test, but misbehave on purpose on
the cases faulty.c's crashy picks (the same hash of the inputs' bits): one
dies by SIGSEGV, one exits, one hangs, one writes garbage into the answer
channel, one raises; one is the textbook test throughout, and one the textbook
test after 20 µs of spinning (its cost known from below). The isolation
tests check that the findings are exactly those cases."""

import math
import os
import signal
import struct
import time

import graze_worker as gw


def fnv(o, d):
    h = 1469598103934665603
    for i in range(3):
        for x in (o[i], d[i]):
            u = struct.unpack("<Q", struct.pack("<d", x))[0]
            h = ((h ^ u) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h ^ (h >> 29)


def picked(o, d):
    return fnv(o, d) % 1000 == 7


def textbook(o, d, c, r):
    f = [o[i] - c[i] for i in range(3)]
    a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    b = 2 * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2])
    cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r
    disc = b * b - 4 * a * cc
    if disc < 0:
        return None
    s = math.sqrt(disc)
    t0, t1 = (-b - s) / (2 * a), (-b + s) / (2 * a)
    if t0 >= 0:
        return t0
    if t1 >= 0:
        return t1
    return None


@gw.sphere("textbook", "f64", "the textbook sphere test, in Python")
def plain(o, d, c, r):
    return textbook(o, d, c, r)


@gw.sphere("segfaults", "f64", "textbook; SIGSEGV on crashy's cases")
def segfaults(o, d, c, r):
    if picked(o, d):
        os.kill(os.getpid(), signal.SIGSEGV)
    return textbook(o, d, c, r)


@gw.sphere("exits", "f64", "textbook; os._exit(3) on crashy's cases")
def exits(o, d, c, r):
    if picked(o, d):
        os._exit(3)
    return textbook(o, d, c, r)


@gw.sphere("hangs", "f64", "textbook; never returns on crashy's cases")
def hangs(o, d, c, r):
    while picked(o, d):
        pass
    return textbook(o, d, c, r)


@gw.sphere("garbles", "f64", "textbook; writes into the answer channel on crashy's cases")
def garbles(o, d, c, r):
    if picked(o, d):
        os.write(4, b"faulty.py: hello, answer channel\n")
    return textbook(o, d, c, r)


@gw.sphere("raises", "f64", "textbook; raises ValueError on crashy's cases")
def raises(o, d, c, r):
    if picked(o, d):
        raise ValueError("no")
    return textbook(o, d, c, r)


@gw.sphere("slow", "f64", "textbook after 20 us of spinning")
def slow(o, d, c, r):
    start = time.perf_counter_ns()
    while time.perf_counter_ns() - start < 20000:
        pass
    return textbook(o, d, c, r)


@gw.polyhedron("lecture", "f64", "the lecture's clipping, in Python")
def lecture(o, d, hs):
    """graze's polyhedron/lecture (float/polyhedron.hpp), the same operations
    in the same order: the built-in's figures bit for bit."""
    t0, t1 = 0.0, math.inf
    for h in hs:
        num = h[0] * o[0] + h[1] * o[1] + h[2] * o[2] + h[3]
        den = h[0] * d[0] + h[1] * d[1] + h[2] * d[2]
        if den == 0:
            if num > 0:
                return None
            continue
        t = -num / den
        if den > 0:
            t1 = t if t < t1 else t1
        else:
            t0 = t if t0 < t else t0
        if t0 > t1:
            return None
    if not t0 <= t1:
        return None
    return (t0, t1) if t0 > 0 else ("inside", t1)


@gw.point_in_polygon("winding", "f64", "Sunday's winding number, in Python")
def winding(p, rings, rule):
    """graze's point-in-polygon/winding (float/point_in_polygon.hpp), the
    same operations in the same order: the built-in's figures bit for bit."""
    wn = 0
    for ring in rings:
        for i, a in enumerate(ring):
            b = ring[(i + 1) % len(ring)]
            left = (b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])
            if a[1] <= p[1]:
                if b[1] > p[1] and left > 0:
                    wn += 1
            elif b[1] <= p[1] and left < 0:
                wn -= 1
    return wn != 0 if rule == "nonzero" else wn % 2 != 0


@gw.point_in_polygon("winding-vertices", "f64", "the winding number; a vertex is boundary", boundary_reported=True)
def winding_vertices(p, rings, rule):
    if any(v[0] == p[0] and v[1] == p[1] for ring in rings for v in ring):
        return gw.BOUNDARY
    return winding(p, rings, rule)


gw.run("faultypy")
