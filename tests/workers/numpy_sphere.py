"""tests/workers/numpy_sphere.py — numpy batch routines (graze_worker.batch):
the textbook sphere test vectorised over a whole request, which must give
the built-in textbook's figures bit for bit (the same operations in the
same order, each correctly rounded); the same test raising ValueError
whenever its batch holds one of faulty.c's crashy cases, so that graze's
worker calls those cases alone and blames exactly them; and a vectorised
slab test for boxes (the first surface point). The isolation and batch
tests check each."""

import struct

import numpy as np

import graze_worker as gw


def textbook(O, D, C, R):
    F = O - C
    a = D[:, 0] * D[:, 0] + D[:, 1] * D[:, 1] + D[:, 2] * D[:, 2]
    b = 2 * (D[:, 0] * F[:, 0] + D[:, 1] * F[:, 1] + D[:, 2] * F[:, 2])
    c = F[:, 0] * F[:, 0] + F[:, 1] * F[:, 1] + F[:, 2] * F[:, 2] - R * R
    disc = b * b - 4 * a * c
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.sqrt(disc)
        t0, t1 = (-b - s) / (2 * a), (-b + s) / (2 * a)
    t = np.where(t0 >= 0, t0, np.where(t1 >= 0, t1, np.nan))
    return np.where(disc < 0, np.nan, t)


def picked(o, d):  # faulty.c's choice: an FNV hash of the ray's bits
    h = 1469598103934665603
    for i in range(3):
        for x in (o[i], d[i]):
            u = struct.unpack("<Q", struct.pack("<d", float(x)))[0]
            h = ((h ^ u) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return (h ^ (h >> 29)) % 1000 == 7


@gw.batch("sphere", "textbook", "f64", "the textbook sphere test, numpy over whole batches")
def batch_textbook(O, D, C, R):
    return textbook(O, D, C, R)


@gw.batch("sphere", "raises", "f64", "textbook; raises ValueError on a batch holding one of crashy's cases")
def batch_raises(O, D, C, R):
    if any(picked(O[i], D[i]) for i in range(len(O))):
        raise ValueError("no")
    return textbook(O, D, C, R)


@gw.batch("box", "slab", "f64", "the slab test with division, numpy: the entry, or the exit from inside")
def batch_slab(O, D, LO, HI):
    with np.errstate(invalid="ignore", divide="ignore"):
        a, b = (LO - O) / D, (HI - O) / D
    near, far = np.fmin(a, b), np.fmax(a, b)
    t0, t1 = near.max(axis=1), far.min(axis=1)
    t = np.where(t0 >= 0, t0, t1)
    return np.where((t0 <= t1) & (t1 >= 0), t, np.nan)


gw.run("numpy")
