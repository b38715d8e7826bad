"""tests/workers/version10.py — a worker written from docs/protocol.md alone,
without graze_worker, that speaks version 1.0: its end records carry no
routine time (status 0). One sphere routine, the textbook test. graze must
judge it as any worker and give it no cost figure."""

import math
import os
import struct

TABLE, REQUEST, ANSWER, END = 0x47525A54, 0x47525A51, 0x47525A41, 0x47525A45
RAY_ONLY = 0x80000000


def read(f, n):
    b = b""
    while len(b) < n:
        more = f.read(n - len(b))
        if not more:
            raise EOFError
        b += more
    return b


def x87(t):
    """t as the 16 bytes of an x87 extended value (t finite)."""
    if t == 0:
        return struct.pack("<QH6x", 0, 0x8000 if math.copysign(1, t) < 0 else 0)
    m, e = math.frexp(abs(t))  # abs(t) = m 2^e, 0.5 <= m < 1
    return struct.pack("<QH6x", int(m * 2.0**64), (0x8000 if t < 0 else 0) | (e - 1 + 16383))


def textbook(o, d, c, r):
    f = [o[i] - c[i] for i in range(3)]
    a = sum(x * x for x in d)
    b = 2 * sum(d[i] * f[i] for i in range(3))
    disc = b * b - 4 * a * (sum(x * x for x in f) - r * r)
    if disc < 0:
        return None
    s = math.sqrt(disc)
    for t in ((-b - s) / (2 * a), (-b + s) / (2 * a)):
        if t >= 0:
            return t
    return None


def string(s):
    b = s.encode()
    return struct.pack("<I", len(b)) + b


inp, out = os.fdopen(3, "rb"), os.fdopen(4, "wb", buffering=0)
out.write(struct.pack("<II", TABLE, 0) + string("version10") + struct.pack("<I", 1) + string("textbook") +
          string("sphere") + struct.pack("<I", 2) + string("the textbook test, protocol 1.0") + struct.pack("<I", 0))
while True:
    try:
        magic, seq, routine, n, flags = struct.unpack("<5I", read(inp, 20))
    except EOFError:
        break
    cases, reals = [], []
    for i in range(n):
        nr, ni = struct.unpack("<II", read(inp, 8))
        if nr & RAY_ONLY:
            reals = list(struct.unpack("<6d", read(inp, 48))) + reals[6:]
        else:
            reals = list(struct.unpack("<%dd" % nr, read(inp, 8 * nr)))
            read(inp, 8 * ni)
        cases.append(reals)
    answers = b""
    for i, r in enumerate(cases):
        t = textbook(r[0:3], r[3:6], r[6:9], r[9])
        answers += struct.pack("<4I4B2i4x", ANSWER, seq, i, 0, t is not None, 0, 1, 0, 0, -1)
        answers += x87(t if t is not None else 0) + bytes(64) + struct.pack("<II8x", 0, 0)
    out.write(answers + struct.pack("<4I", END, seq, n, 0))
