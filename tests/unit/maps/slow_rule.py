"""A slow, obviously-correct statement of the exact collision rule, in exact rational arithmetic.

Every crossing of a grid line is computed as a Fraction, the crossings are sorted, and each open
stretch between consecutive crossings is judged by the cell (or edge) holding its midpoint; each
vertex strictly inside the segment is checked for a pinch. No tolerance anywhere.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np


def occupied(occ: np.ndarray, i: int, j: int) -> bool:
    h, w = occ.shape
    if i < 0 or j < 0 or i >= h or j >= w:
        return True  # the border counts as occupied
    return bool(occ[i, j])


def segment_free_slow(occ: np.ndarray, a: tuple[float, float], b: tuple[float, float]) -> bool:
    h, w = occ.shape
    u0, v0 = Fraction(a[0]), Fraction(a[1])
    u1, v1 = Fraction(b[0]), Fraction(b[1])
    for u, v in ((u0, v0), (u1, v1)):
        if u < 0 or v < 0 or u > w or v > h:
            return False
    du, dv = u1 - u0, v1 - v0
    if du == 0 and dv == 0:
        return point_free_slow(occ, u0, v0)
    ts = {Fraction(0), Fraction(1)}
    if du != 0:
        for k in range(math.floor(min(u0, u1)), math.ceil(max(u0, u1)) + 1):
            t = (k - u0) / du
            if 0 < t < 1:
                ts.add(t)
    if dv != 0:
        for k in range(math.floor(min(v0, v1)), math.ceil(max(v0, v1)) + 1):
            t = (k - v0) / dv
            if 0 < t < 1:
                ts.add(t)
    order = sorted(ts)
    for t0, t1 in itertools.pairwise(order):
        tm = (t0 + t1) / 2
        um, vm = u0 + tm * du, v0 + tm * dv
        if um.denominator == 1 and dv == 0 and du != 0:
            pass  # impossible: a horizontal stretch has non-integer u at its midpoint
        if vm.denominator == 1 and dv == 0:  # along a horizontal grid line
            j = math.floor(um)
            if occupied(occ, int(vm) - 1, j) and occupied(occ, int(vm), j):
                return False
        elif um.denominator == 1 and du == 0:  # along a vertical grid line
            i = math.floor(vm)
            if occupied(occ, i, int(um) - 1) and occupied(occ, i, int(um)):
                return False
        elif occupied(occ, math.floor(vm), math.floor(um)):
            return False
    for t in order[1:-1]:
        u, v = u0 + t * du, v0 + t * dv
        if u.denominator == 1 and v.denominator == 1:
            i, j = int(v), int(u)
            sw, se = occupied(occ, i - 1, j - 1), occupied(occ, i - 1, j)
            nw, ne = occupied(occ, i, j - 1), occupied(occ, i, j)
            if (sw and ne and not se and not nw) or (se and nw and not sw and not ne):
                return False
    return True


def point_free_slow(occ: np.ndarray, u: Fraction, v: Fraction) -> bool:
    js = {math.floor(u)} | ({int(u) - 1} if u.denominator == 1 else set())
    is_ = {math.floor(v)} | ({int(v) - 1} if v.denominator == 1 else set())
    return any(not occupied(occ, i, j) for i in is_ for j in js)
