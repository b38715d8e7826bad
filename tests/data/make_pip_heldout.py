#!/usr/bin/env python3
"""The point-in-polygon held-out check's cases and their answers
(tests/data/pip_heldout.jsonl), computed independently of graze: Python's
exact rationals (fractions.Fraction) on the doubles, the even-odd crossing
number of a ray to +x by the half-open rule, each crossing's x found as a
rational and compared with the point's, and the boundary by an exact cross
product and the edge's box. Categories: points on edges, at vertices, level
with vertices, beside edges (2^-k), at UTM magnitudes, in and around holes.

Usage: python3 tests/data/make_pip_heldout.py > tests/data/pip_heldout.jsonl
(seeded: the same file every run)."""
import json
import math
import random
from fractions import Fraction as F

rng = random.Random(20261225)


def grid(x, step=2.0 ** -10):
    return round(x / step) * step


def star(cx, cy, m, rmin, rmax):
    """m vertices at angles in m equal sectors (jittered), radii in [rmin, rmax], on a 2^-10 grid."""
    pts = []
    for i in range(m):
        a = 2 * math.pi * (i + rng.uniform(0.2, 0.8)) / m
        r = rng.uniform(rmin, rmax)
        pts.append((cx + grid(r * math.cos(a)), cy + grid(r * math.sin(a))))
    return pts


def cross(a, b, q):
    return (F(b[0]) - F(a[0])) * (F(q[1]) - F(a[1])) - (F(q[0]) - F(a[0])) * (F(b[1]) - F(a[1]))


def locate(q, rings):
    """('boundary', ring, 'edge'|'vertex', index) or ('inside'|'outside',)."""
    for k, ring in enumerate(rings):
        n = len(ring)
        for i in range(n):
            if q == ring[i]:
                return ("boundary", k, "vertex", i)
        for i in range(n):
            a, b = ring[i], ring[(i + 1) % n]
            if cross(a, b, q) == 0 and min(a[0], b[0]) <= q[0] <= max(a[0], b[0]) and \
                    min(a[1], b[1]) <= q[1] <= max(a[1], b[1]):
                return ("boundary", k, "edge", i)
    inside = False
    qx, qy = F(q[0]), F(q[1])
    for ring in rings:
        n = len(ring)
        for i in range(n):
            a, b = ring[i], ring[i - 1]
            ay, by = F(a[1]), F(b[1])
            if (ay > qy) != (by > qy):
                x = F(a[0]) + (qy - ay) * (F(b[0]) - F(a[0])) / (by - ay)
                if qx < x:
                    inside = not inside
    return ("inside" if inside else "outside",)


def edge_point(ring, i, j):
    a, b = ring[i], ring[(i + 1) % len(ring)]
    return (a[0] + (b[0] - a[0]) * j / 16, a[1] + (b[1] - a[1]) * j / 16)


def case(kind, q, rings):
    loc = locate(q, rings)
    c = {"kind": "point-in-polygon", "point": [q[0].hex(), q[1].hex()],
         "polygon": [[x.hex(), y.hex()] for x, y in rings[0]]}
    if len(rings) > 1:
        c["holes"] = [[[x.hex(), y.hex()] for x, y in r] for r in rings[1:]]
    want = {"location": loc[0]}
    if loc[0] == "boundary":
        want.update({"ring": loc[1], "on": loc[2], "index": loc[3]})
    return {"category": kind, "case": c, "expected": want}


out = []
for n in range(400):
    kind = ["edge", "vertex", "level", "beside", "utm", "hole"][n % 6]
    ring = star(0.0, 0.0, rng.randint(3, 10), 1.0, 4.0)
    rings = [ring]
    i = rng.randrange(len(ring))
    if kind == "edge":
        q = edge_point(ring, i, rng.randint(1, 15))
    elif kind == "vertex":
        q = ring[i]
    elif kind == "level":
        q = (grid(rng.uniform(-5, 5)), ring[i][1])
    elif kind == "beside":
        a, b = ring[i], ring[(i + 1) % len(ring)]
        p = edge_point(ring, i, rng.randint(1, 15))
        s = rng.choice([-1, 1]) * 2.0 ** -rng.randint(20, 52)
        q = (p[0] - (b[1] - a[1]) * s, p[1] + (b[0] - a[0]) * s)
    elif kind == "utm":
        cx, cy = 500000.0 + grid(rng.uniform(-1000, 1000)), 5400000.0 + grid(rng.uniform(-1000, 1000))
        ring = [(cx + x, cy + y) for x, y in ring]
        rings = [ring]
        j = rng.randrange(3)
        if j == 0:
            q = edge_point(ring, i, rng.randint(1, 15))
        elif j == 1:
            p = edge_point(ring, i, rng.randint(1, 15))
            q = (math.nextafter(p[0], math.inf) if rng.random() < 0.5 else math.nextafter(p[0], -math.inf), p[1])
        else:
            q = (cx + grid(rng.uniform(-5, 5)), ring[i][1])
    else:  # hole
        outer = [(-8.0, -8.0), (8.0, -8.0), (8.0, 8.0), (-8.0, 8.0)]
        hole = star(rng.choice([-4.0, 4.0]), rng.choice([-4.0, 4.0]), rng.randint(3, 8), 0.5, 2.0)
        rings = [outer, hole]
        j = rng.randrange(4)
        h = rng.randrange(len(hole))
        q = [edge_point(hole, h, rng.randint(1, 15)), hole[h], (hole[h][0] * 0.5 + hole[(h + 2) % len(hole)][0] * 0.5,
             hole[h][1]), (grid(rng.uniform(-9, 9)), grid(rng.uniform(-9, 9)))][j]
    out.append(case(kind, q, rings))

for c in out:
    print(json.dumps(c))
