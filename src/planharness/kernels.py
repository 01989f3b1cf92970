"""Optional numba kernels for the two hot loops numpy handles worst, with numpy as the reference.

- :func:`segment_violation`: the search cost's sampled violation
  (:func:`planharness.optimize.costs.segment_violation`). A metaheuristic evaluates its whole
  population once per iteration; for N = 50, K = 6 on a 20×20 map that is about 8,400 pieces,
  which numpy tests against the grid in a dozen passes over ``(S, segments)`` arrays, each with a
  temporary, plus twenty small calls that cost more than their arithmetic.
- :func:`segments_free`: the exact collision rule (:mod:`planharness.maps.collision`). The
  repairs, the archive, pruning and polishing call it hundreds of times per plan on one to a few
  dozen segments, where numpy's fixed cost (about 150 µs a call) is everything.
- :func:`corner_scan`, :func:`star` and :func:`graph_astar`: the exact reference's corner graph
  (a line-of-sight scan from each corner), its start and goal edges, and its A* query
  (:mod:`planharness.reference.visibility`). The scan's reference is the numpy stages there,
  which send the same pairs to the exact rule; the A* runs as plain Python without numba.

numba is optional (``pip install "planharness[fast]"``; ``make`` installs it). Without it, or
with ``PLANHARNESS_NUMBA=0`` in the environment, both functions return ``None`` and the callers
run the numpy reference. The two give the same bits: each value is the same IEEE operations in
the same order (no fast-math, so no fused multiply-add), rounded and truncated the same way, and
the violation's sum over a path's segments stays numpy's (its pairwise summation orders the
additions differently from a loop). The tests compare them with Hypothesis on random grids,
origins and resolutions, on cell edges and vertices, and off the map. docs/global-planners.md
has the figures.

numba is imported on first use, not at import, so commands that never plan do not load it; the
compiled loops are cached on disk (``cache=True``), so a new process (a worker of ``harness
run``) loads them rather than compiling them again.
"""

from __future__ import annotations

import heapq
import math
import os
from collections.abc import Callable
from typing import Any

import numpy as np

from planharness.maps.grid import SNAP_TOLERANCE

#: ``PLANHARNESS_NUMBA=0`` (or ``false``, ``no``, ``off``) selects the numpy reference.
ENV_SWITCH = "PLANHARNESS_NUMBA"

Kernel = Callable[..., np.ndarray]


def _segment_violation_loop(paths: Any, ox: float, oy: float, scale: float, width: int,
                            height: int, cells: Any, step_cells: float, max_pieces: int,
                            pad: Any, resolution: float, pinch: float, exact: bool) -> Any:
    """:func:`planharness.optimize.costs.segment_violation`, one piece at a time; with
    ``exact``, :func:`planharness.optimize.costs.search_violation`'s per-segment values.

    Parameters
    ----------
    paths : (n, k, 2) float, C-contiguous, metres
    ox, oy, scale : float
        The grid's origin and 1 / resolution.
    width, height : int
        The map in cells.
    cells : ((height + 2) · (width + 2),) uint8
        The padded occupancy grid, flattened row by row (its ring, off the map, occupied).
    step_cells : float
    max_pieces : int
    pad : (height + 2, width + 2) uint8
        The same grid, 2-D, for the exact rule (used only with ``exact``).
    resolution, pinch : float
        Metres per cell, and the cells added to a segment the exact rule rejects.
    exact : bool
        Zero for a segment the exact rule passes (its pieces are not sampled at all), the
        sampled cells plus ``pinch`` for one it rejects; else the sampled cells alone.

    Returns
    -------
    (n, k−1) float, cells
    """
    n, k = paths.shape[0], paths.shape[1]
    ux = np.empty((n, k))
    uy = np.empty((n, k))
    lo_u = lo_v = math.inf
    hi_u = hi_v = -math.inf
    for i in range(n):
        for j in range(k):
            ux[i, j] = (paths[i, j, 0] - ox) * scale
            uy[i, j] = (paths[i, j, 1] - oy) * scale
            lo_u, hi_u = min(lo_u, ux[i, j]), max(hi_u, ux[i, j])
            lo_v, hi_v = min(lo_v, uy[i, j]), max(hi_v, uy[i, j])
    seg_len = np.empty((n, k - 1))
    longest = 0.0
    for i in range(n):
        for j in range(k - 1):
            dx, dy = ux[i, j + 1] - ux[i, j], uy[i, j + 1] - uy[i, j]
            seg_len[i, j] = np.sqrt(dx * dx + dy * dy)
            longest = max(longest, seg_len[i, j])
    S = min(max_pieces, max(1, math.ceil(longest / step_cells)))
    # No piece can leave the padded grid when every node is within a quarter cell of the map.
    near_map = lo_u >= -0.25 and lo_v >= -0.25 and hi_u <= width + 0.25 and hi_v <= height + 0.25
    row = width + 2
    out = np.empty((n, k - 1))
    for i in range(n):
        for j in range(k - 1):
            if exact and _segment_free(  # the exact rule's own grid units (a division)
                    pad, _snap((paths[i, j, 0] - ox) / resolution),
                    _snap((paths[i, j, 1] - oy) / resolution),
                    _snap((paths[i, j + 1, 0] - ox) / resolution),
                    _snap((paths[i, j + 1, 1] - oy) / resolution)):
                out[i, j] = 0.0
                continue
            u0, v0 = ux[i, j] + 1.0, uy[i, j] + 1.0
            dx, dy = ux[i, j + 1] - ux[i, j], uy[i, j + 1] - uy[i, j]
            count = 0
            for s in range(S):
                t = (s + 0.5) / S
                u, v = u0 + dx * t, v0 + dy * t
                if not near_map:
                    u = min(max(u, 0.5), width + 1.5)
                    v = min(max(v, 0.5), height + 1.5)
                count += cells[int(v) * row + int(u)]
            out[i, j] = count / S * seg_len[i, j] + pinch if exact else count / S * seg_len[i, j]
    return out


# -- the exact rule, one segment at a time (the batched numpy version's arithmetic) ------------
def _snap(x: float) -> float:
    r = np.rint(x)  # np.round's half-to-even, as snap_to_lines
    return float(r) if abs(x - r) < SNAP_TOLERANCE else x


def _cell(pad: Any, axis: int, along: int, other: int) -> bool:
    """Occupancy of the cell at index ``along`` on ``axis`` (0: column, 1: row) and ``other``."""
    if axis == 0:
        return bool(pad[other + 1, along + 1] != 0)
    return bool(pad[along + 1, other + 1] != 0)


def _point_touches_free(pad: Any, u: float, v: float) -> bool:
    """Whether a snapped point touches a free cell (``touching_cells``, clipped to the ring)."""
    height, width = pad.shape[0] - 2, pad.shape[1] - 2
    bj, bi = math.floor(u), math.floor(v)
    for dj in range(2 if u == bj else 1):
        for di in range(2 if v == bi else 1):
            j, i = min(max(bj - dj, -1), width), min(max(bi - di, -1), height)
            if pad[i + 1, j + 1] == 0:
                return True
    return False


def _segment_free(pad: Any, u0: float, v0: float, u1: float, v1: float) -> bool:
    """The exact rule for one segment in snapped grid units (``segments_free_uv``'s cases)."""
    height, width = pad.shape[0] - 2, pad.shape[1] - 2
    # Written so that NaN is outside, as np.minimum/np.maximum make it in the batched rule.
    if not (u0 >= 0 and u1 >= 0 and v0 >= 0 and v1 >= 0
            and u0 <= width and u1 <= width and v0 <= height and v1 <= height):
        return False
    du, dv = u1 - u0, v1 - v0
    if du == 0 and dv == 0:
        return _point_touches_free(pad, u0, v0)
    diagonal = du != 0 and dv != 0
    on_line = False
    crossings = 0
    for axis in range(2):
        a_ax, b_ax, d_ax = (u0, u1, du) if axis == 0 else (v0, v1, dv)
        a_ot, d_ot = (v0, dv) if axis == 0 else (u0, du)
        lo, hi = min(a_ax, b_ax), max(a_ax, b_ax)
        n_cross = max(math.ceil(hi) - math.floor(lo) - 1, 0)
        crossings += n_cross
        for c in range(n_cross):
            k = math.floor(lo) + 1 + c  # the integer line crossed
            w = _snap(a_ot + (k - a_ax) / d_ax * d_ot)  # the other coordinate there
            if w != np.rint(w):  # rule 1: the cells on both sides of the line are entered
                wf = math.floor(w)
                if _cell(pad, axis, k - 1, wf) or _cell(pad, axis, k, wf):
                    return False
                continue
            wi = int(np.rint(w))
            sw, se = _cell(pad, axis, k - 1, wi - 1), _cell(pad, axis, k, wi - 1)
            nw, ne = _cell(pad, axis, k - 1, wi), _cell(pad, axis, k, wi)
            if (sw and ne and not se and not nw) or (se and nw and not sw and not ne):
                return False  # rule 3: a pinch
            if diagonal:  # a diagonal pass enters the cells before and after the vertex
                up_ax, up_ot = d_ax > 0, d_ot > 0
                ahead = (ne if up_ot else se) if up_ax else (nw if up_ot else sw)
                behind = (sw if up_ot else nw) if up_ax else (se if up_ot else ne)
                if ahead or behind:
                    return False
        if d_ot == 0 and a_ot == np.rint(a_ot) and d_ax != 0:  # rule 2: along a grid line
            on_line = True
            line = int(np.rint(a_ot))
            for e in range(math.floor(lo), math.ceil(hi)):
                if _cell(pad, axis, e, line - 1) and _cell(pad, axis, e, line):
                    return False
    if not on_line and crossings == 0:  # inside the cell of its midpoint
        mu, mv = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
        return bool(pad[math.floor(mv) + 1, math.floor(mu) + 1] == 0)
    return True


def _segments_free_loop(pad: Any, a: Any, b: Any) -> Any:
    """:func:`planharness.maps.collision.segments_free_uv`, one segment at a time.

    Parameters
    ----------
    pad : (H+2, W+2) uint8
        The padded occupancy (:meth:`OccupancyGrid.padded` as bytes).
    a, b : (n, 2) float
        Endpoints in grid units, not yet snapped.

    Returns
    -------
    (n,) bool
    """
    out = np.empty(a.shape[0], dtype=np.bool_)
    for i in range(a.shape[0]):
        out[i] = _segment_free(pad, _snap(a[i, 0]), _snap(a[i, 1]), _snap(b[i, 0]),
                               _snap(b[i, 1]))
    return out


# -- corner pairs of the exact reference's visibility graph -------------------------------------
#: Fractions of a segment probed before the exact rule, midpoint first (cheap rejection).
PROBE_EIGHTHS = (4, 2, 6, 1, 3, 5, 7)
#: A probe rejects only at least this far (grid units) inside an occupied cell, well clear of the
#: rule's snapping (1e-9) and of rounding in ``a + (b - a) · t``: a rejection is always the rule's.
PROBE_MARGIN = 1e-6
#: Pair stages, in order: not tangent, rejected by a probe, by the cell raster walk, by the exact
#: rule, and kept.
NOT_TANGENT, PROBED, RASTER, BLOCKED, KEPT = 0, 1, 2, 3, 4
# (RASTER: the cells a segment between grid vertices enters, or for an axis-aligned one the
# prefix counts of its line, show it breaks the rule before the exact rule runs.)


def _not_tangent(qx: int, qy: int, eu: float, ev: float) -> bool:
    """Whether the line along ``(eu, ev)`` through a corner with quadrant ``(qx, qy)`` enters its
    occupied cell on either side (``(0, 0)``: no corner, never)."""
    return (qx * eu > 0 and qy * ev > 0) or (qx * eu < 0 and qy * ev < 0)


def _pair_stage(pad: Any, u0: float, v0: float, qx0: int, qy0: int, u1: float, v1: float,
                qx1: int, qy1: int) -> int:
    """Where a candidate edge ``(u0, v0) -> (u1, v1)`` (snapped grid units) stops.

    1. Tangency: the line through each end that has a quadrant ``(qx, qy)`` (``(0, 0)``: none)
       must not enter that corner's occupied cell on either side, so ``e = b - a`` must not
       point into the cell's cone or out of the opposite one. A shortest path only ever grazes
       a corner, and an edge that leaves into the cell is blocked anyway.
    2. Probes: a point at ``k/8`` of the way strictly inside an occupied cell (by
       :data:`PROBE_MARGIN`) rejects it in O(1), where the exact rule would walk to it.
    3. The exact rule judges every pair left.
    """
    eu, ev = u1 - u0, v1 - v0
    if _not_tangent(qx0, qy0, eu, ev) or _not_tangent(qx1, qy1, eu, ev):
        return NOT_TANGENT
    height, width = pad.shape[0] - 2, pad.shape[1] - 2
    for k in PROBE_EIGHTHS:
        t = k * 0.125
        u, v = u0 + eu * t, v0 + ev * t
        fu, fv = math.floor(u), math.floor(v)
        if (u - fu > PROBE_MARGIN and fu + 1 - u > PROBE_MARGIN and v - fv > PROBE_MARGIN
                and fv + 1 - v > PROBE_MARGIN and -1 <= fu <= width and -1 <= fv <= height
                and pad[fv + 1, fu + 1] != 0):
            return PROBED
    return KEPT if _segment_free(pad, u0, v0, u1, v1) else BLOCKED


def _axis_blocked(tables: Any, u0: int, v0: int, u1: int, v1: int) -> bool:
    """Whether an axis-aligned segment between grid vertices breaks rule 2 or 3, in O(1).

    ``tables`` is :func:`planharness.reference.visibility.line_tables`: per grid line, prefix
    counts of edges shared by two occupied cells and of pinch vertices. Such a segment runs
    along its line, so rule 1 cannot apply: this is the whole exact rule for it.
    """
    h_edges, v_edges, h_pinch, v_pinch = tables
    if v0 == v1:
        a, b = min(u0, u1), max(u0, u1)
        return bool(h_edges[v0, b] > h_edges[v0, a] or h_pinch[v0, b] > h_pinch[v0, a + 1])
    a, b = min(v0, v1), max(v0, v1)
    return bool(v_edges[u0, b] > v_edges[u0, a] or v_pinch[u0, b] > v_pinch[u0, a + 1])


# The scan: from each corner, the rays of the upper half-plane that enter no occupied cell, swept
# line by line. A ray is a direction (dx, dy) of integers with dy >= 0; rays are ordered by where
# they cross a line above the source ("x-order"), horizontal ones at -inf and +inf.
def _x_less(ax: int, ay: int, bx: int, by: int) -> bool:
    """Whether ray ``a`` crosses lines above the source left of ray ``b`` (strictly)."""
    cross = ax * by - ay * bx
    if cross != 0:
        return cross < 0
    return ay == 0 and by == 0 and ax < 0 < bx


def _floor_x(su: int, dx: int, dy: int, h: int, width: int) -> int:
    """``floor`` of where ray ``(dx, dy)`` from column ``su`` crosses the line ``h`` above, in
    ``[-1, width + 1]``."""
    if dy == 0:
        return -1 if dx < 0 else width + 1
    return min(max(su + (dx * h) // dy, -1), width + 1)


def _ceil_x(su: int, dx: int, dy: int, h: int, width: int) -> int:
    if dy == 0:
        return -1 if dx < 0 else width + 1
    return min(max(su - ((-dx * h) // dy), -1), width + 1)


def _scan_loop(pad: Any, corners: Any, quadrant: Any, line_ptr: Any, line_order: Any,
               run_ptr: Any, run_lo: Any, run_hi: Any, col_ptr: Any, col_order: Any,
               tables: Any) -> Any:
    """The corner graph by a line-of-sight scan from each corner instead of all pairs.

    From corner ``i`` at ``(su, sv)`` it keeps the closed intervals of rays (x-order) that enter
    no occupied cell so far, starting with the whole upper half-plane, and goes up band by band:
    each run of occupied cells in row ``r`` removes its *open* shadow, the rays strictly between
    its leftmost and rightmost corner seen from the source (a ray through a cell's interior
    enters it; one grazing a corner does not). Corners on line ``r + 1`` inside the intervals
    are then exactly those seen under rule 1 of the exact rule, the same set the raster of
    :func:`_corner_graph_loop` lets through; they go through tangency and the exact rule. The
    scan stops when no ray is left, so its cost is the visible area's runs, not ``m``.
    Pairs on one line (horizontal) or one column (vertical), which rule 1 never rejects, are
    all tangent; :func:`_axis_blocked` rejects them first. Each pair is found once.

    Parameters
    ----------
    pad : (H+2, W+2) uint8
    corners, quadrant : (m, 2) int64
    line_ptr : (H+2,) int64
        Corners on line ``v`` are ``line_order[line_ptr[v]:line_ptr[v + 1]]``, sorted by ``u``.
    line_order : (m,) int64
    run_ptr : (H+1,) int64
        Occupied runs of row ``r`` (the ring's cells included) are ``[run_lo[k], run_hi[k])``
        for ``k`` in ``run_ptr[r]:run_ptr[r + 1]``, sorted.
    run_lo, run_hi : (n_runs,) int64
    col_ptr : (W+2,) int64
        Corners on column ``u`` are ``col_order[col_ptr[u]:col_ptr[u + 1]]``.
    col_order : (m,) int64
    tables : tuple of four 2-D int64 arrays
        :func:`planharness.reference.visibility.line_tables`.

    Returns
    -------
    edges : (e, 2) int64
        Kept pairs ``i < j`` (unsorted).
    tests : int
        Exact-rule tests spent (the numpy stages' ``BLOCKED + KEPT``).
    """
    m = corners.shape[0]
    height, width = pad.shape[0] - 2, pad.shape[1] - 2
    capacity = 8 * m + 16
    edges = np.empty((capacity, 2), dtype=np.int64)
    n = 0
    tests = 0
    # Interval buffers: rays (lx, ly) .. (rx, ry), double-buffered.
    line_u = np.empty(m, dtype=np.int64)  # u of line_order's corners, for binary search
    for k in range(m):
        line_u[k] = corners[line_order[k], 0]
    cap_iv = 64
    cur = np.empty((cap_iv, 4), dtype=np.int64)
    nxt = np.empty((cap_iv, 4), dtype=np.int64)
    for step in range(3):
        # 0: the scan (pairs across lines); 1: pairs on one line; 2: pairs on one column.
        for i in range(m):
            su, sv = corners[i, 0], corners[i, 1]
            if step == 1 or step == 2:
                ptr, order, at = (line_ptr, line_order, sv) if step == 1 else (col_ptr,
                                                                               col_order, su)
                for k in range(ptr[at], ptr[at + 1]):
                    j = order[k]
                    if j <= i:
                        continue
                    eu, ev = corners[j, 0] - su, corners[j, 1] - sv
                    if _not_tangent(quadrant[i, 0], quadrant[i, 1], eu, ev) or _not_tangent(
                            quadrant[j, 0], quadrant[j, 1], eu, ev):
                        continue
                    if _axis_blocked(tables, su, sv, corners[j, 0], corners[j, 1]):
                        continue
                    tests += 1
                    if _segment_free(pad, float(su), float(sv), float(corners[j, 0]),
                                     float(corners[j, 1])):
                        if n == capacity:
                            capacity *= 2
                            grown = np.empty((capacity, 2), dtype=np.int64)
                            grown[:n] = edges[:n]
                            edges = grown
                        edges[n, 0], edges[n, 1] = i, j
                        n += 1
                continue
            cur[0, 0], cur[0, 1], cur[0, 2], cur[0, 3] = -1, 0, 1, 0
            count = 1
            r = sv
            while count > 0 and r < height:
                h0, h1 = r - sv, r + 1 - sv
                # The band's x-extent within the rays, to find the runs that can matter.
                lx, ly, rx, ry = cur[0, 0], cur[0, 1], cur[count - 1, 2], cur[count - 1, 3]
                xlo = min(_floor_x(su, lx, ly, h0, width) if h0 > 0 or ly == 0 else su,
                          _floor_x(su, lx, ly, h1, width))
                xhi = max(_ceil_x(su, rx, ry, h0, width) if h0 > 0 or ry == 0 else su,
                          _ceil_x(su, rx, ry, h1, width))
                lo_k, hi_k = run_ptr[r], run_ptr[r + 1]
                k = lo_k + np.searchsorted(run_hi[lo_k:hi_k], xlo, side="right")
                while k < hi_k and run_lo[k] < xhi and count > 0:
                    x0, x1 = run_lo[k], run_hi[k]
                    k += 1
                    # The run's leftmost and rightmost corners seen from the source.
                    have = False
                    ax = ay = bx = by = 0
                    for c in range(4):
                        cx = (x0 if c % 2 == 0 else x1) - su
                        cy = h0 if c < 2 else h1
                        if cx == 0 and cy == 0:
                            continue
                        if not have:
                            ax, ay, bx, by, have = cx, cy, cx, cy, True
                            continue
                        if _x_less(cx, cy, ax, ay):
                            ax, ay = cx, cy
                        if _x_less(bx, by, cx, cy):
                            bx, by = cx, cy
                    # Remove the open shadow (a, b) from every interval.
                    if 2 * count > nxt.shape[0]:
                        nxt = np.empty((2 * count + 4, 4), dtype=np.int64)
                    kept = 0
                    for q in range(count):
                        lx, ly, rx, ry = cur[q, 0], cur[q, 1], cur[q, 2], cur[q, 3]
                        if not (_x_less(ax, ay, rx, ry) and _x_less(lx, ly, bx, by)):
                            nxt[kept, 0], nxt[kept, 1], nxt[kept, 2], nxt[kept, 3] = \
                                lx, ly, rx, ry
                            kept += 1
                            continue
                        # [l, a] and [b, r] survive, unless only horizontal rays are left in
                        # them (they reach no line above: pairs on the source's line are
                        # step 1's).
                        if not _x_less(ax, ay, lx, ly) and not (ay == 0 and ax < 0):
                            nxt[kept, 0], nxt[kept, 1], nxt[kept, 2], nxt[kept, 3] = \
                                lx, ly, ax, ay
                            kept += 1
                        if not _x_less(rx, ry, bx, by) and not (by == 0 and bx > 0):
                            nxt[kept, 0], nxt[kept, 1], nxt[kept, 2], nxt[kept, 3] = \
                                bx, by, rx, ry
                            kept += 1
                    cur, nxt = nxt, cur
                    count = kept
                # Corners on line r + 1 within the rays.
                y = r + 1
                last = -2
                for q in range(count):
                    x_from = max(_ceil_x(su, cur[q, 0], cur[q, 1], h1, width), last + 1)
                    x_to = _floor_x(su, cur[q, 2], cur[q, 3], h1, width)
                    if x_to < x_from:
                        continue
                    last = x_to
                    lo_c, hi_c = line_ptr[y], line_ptr[y + 1]
                    kk = lo_c + np.searchsorted(line_u[lo_c:hi_c], x_from)
                    while kk < hi_c and line_u[kk] <= x_to:
                        j = line_order[kk]
                        kk += 1
                        eu, ev = corners[j, 0] - su, corners[j, 1] - sv
                        if eu == 0:  # vertical: step 2
                            continue
                        if _not_tangent(quadrant[i, 0], quadrant[i, 1], eu, ev) or \
                                _not_tangent(quadrant[j, 0], quadrant[j, 1], eu, ev):
                            continue
                        tests += 1
                        if _segment_free(pad, float(su), float(sv), float(corners[j, 0]),
                                         float(corners[j, 1])):
                            if n == capacity:
                                capacity *= 2
                                grown = np.empty((capacity, 2), dtype=np.int64)
                                grown[:n] = edges[:n]
                                edges = grown
                            edges[n, 0], edges[n, 1] = min(i, j), max(i, j)
                            n += 1
                r += 1
    return edges[:n].copy(), tests


def _star_loop(pad: Any, u: float, v: float, corners: Any, quadrant: Any) -> Any:
    """:func:`_pair_stage` from one snapped point (no quadrant) to every corner: ``(m,)`` int8."""
    m = corners.shape[0]
    out = np.empty(m, dtype=np.int8)
    for j in range(m):
        out[j] = _pair_stage(pad, u, v, 0, 0, float(corners[j, 0]), float(corners[j, 1]),
                             quadrant[j, 0], quadrant[j, 1])
    return out


# -- the exact reference's query ----------------------------------------------------------------
def _graph_astar_loop(indptr: Any, indices: Any, data: Any, corners: Any, gu: float, gv: float,
                      from_s: Any, w_s: Any, goal_w: Any) -> Any:
    """A* from the start to the goal over the corner graph, Euclidean heuristic, with reopening.

    Parameters
    ----------
    indptr, indices, data : (m+1,) int, (nnz,) int, (nnz,) float
        CSR arrays of the symmetric corner adjacency.
    corners : (m, 2) float
    gu, gv : float
        The goal in grid units.
    from_s, w_s : (k,) int64, (k,) float
        Corners the start sees and the edges' lengths.
    goal_w : (m,) float
        Length of each corner's edge to the goal, ``inf`` where it has none.

    Returns
    -------
    length : float
        ``inf`` if the goal is unreachable.
    last : int
        The corner before the goal (``-1`` if unreachable).
    pred : (m,) int64
        Each settled corner's predecessor (``-1``: the start).

    Runs compiled and as plain Python (:func:`graph_astar`) with the same operations in the same
    order (``sqrt`` of a sum of squares, ``heapq`` on ``(f, corner)`` tuples), so both return the
    same path. The heuristic is a straight line, never longer than any path, and a corner is
    reopened if a shorter way to it turns up, so the result is the optimum.
    """
    m = corners.shape[0]
    g = np.full(m, np.inf)
    pred = np.full(m, -1, dtype=np.int64)
    heap: list[tuple[float, Any]] = [(0.0, np.int64(-1))]
    heap.pop()  # a typed, empty heap
    for k in range(from_s.shape[0]):
        c = np.int64(from_s[k])
        if w_s[k] < g[c]:
            g[c] = w_s[k]
            du, dv = corners[c, 0] - gu, corners[c, 1] - gv
            heapq.heappush(heap, (g[c] + math.sqrt(du * du + dv * dv), c))
    best: float = np.inf
    last: Any = -1
    while len(heap) > 0:
        f, c = heapq.heappop(heap)
        if f >= best:
            break
        du, dv = corners[c, 0] - gu, corners[c, 1] - gv
        if f > g[c] + math.sqrt(du * du + dv * dv):
            continue  # a stale entry: c was pushed again with a shorter way
        if g[c] + goal_w[c] < best:
            best, last = g[c] + goal_w[c], c
        for k in range(indptr[c], indptr[c + 1]):
            n = np.int64(indices[k])
            through = g[c] + data[k]
            if through < g[n]:
                g[n] = through
                pred[n] = c
                du, dv = corners[n, 0] - gu, corners[n, 1] - gv
                heapq.heappush(heap, (through + math.sqrt(du * du + dv * dv), n))
    return best, last, pred


# -- compilation and choice ---------------------------------------------------------------------
NAMES = ("segment_violation", "segments_free", "corner_scan", "star", "graph_astar")

#: The scalar helpers as plain Python (the numpy choice's scalar rule, and what numba compiles).
_PYTHON_HELPERS: dict[str, Callable[..., Any]] = {
    "_snap": _snap, "_cell": _cell, "_point_touches_free": _point_touches_free,
    "_segment_free": _segment_free, "_not_tangent": _not_tangent,
    "_pair_stage": _pair_stage, "_axis_blocked": _axis_blocked, "_x_less": _x_less,
    "_floor_x": _floor_x, "_ceil_x": _ceil_x}
#: The numba loops, compiled (or loaded from the disk cache) once per process.
_numba_loops: dict[str, Kernel] | None = None
#: What the callers get: name -> loop, or ``None`` for the numpy reference; empty until decided.
_chosen: dict[str, Kernel | None] = {}


def _switched_off() -> bool:
    return os.environ.get(ENV_SWITCH, "1").strip().lower() in ("0", "false", "no", "off")


def _numba() -> dict[str, Kernel] | None:
    """The numba loops by name, or ``None`` when numba is not installed."""
    global _numba_loops
    if _numba_loops is None:
        try:
            import numba
        except ImportError:
            return None
        try:
            _numba_loops = _jit_all(numba.njit(cache=True, nogil=True))
        except RuntimeError:  # no writable cache directory anywhere: compile in memory
            _numba_loops = _jit_all(numba.njit(cache=False, nogil=True))
    return _numba_loops


def _jit_all(jit: Callable[[Callable[..., Any]], Any]) -> dict[str, Kernel]:
    # numba calls only compiled functions: the helpers become their compiled selves (the same
    # results from Python), then the loops are compiled around them.
    g = globals()
    for helper in _PYTHON_HELPERS:
        g[helper] = jit(_PYTHON_HELPERS[helper])
    return {"segment_violation": jit(_segment_violation_loop),
            "segments_free": jit(_segments_free_loop),
            "corner_scan": jit(_scan_loop), "graph_astar": jit(_graph_astar_loop),
            "star": jit(_star_loop)}


def _choose(use_numba: bool) -> None:
    loops = _numba() if use_numba else None
    _chosen.update({name: None if loops is None else loops[name] for name in NAMES})


def select(use_numba: bool) -> bool:
    """Choose for this process: the numba kernels (if numba is importable) or the numpy
    references. Returns the previous choice (:func:`compiled` before the call), so that
    ``previous = select(False); ...; select(previous)`` restores it. For benchmarks and tests
    that time or compare both; results are the same either way.
    """
    previous = compiled()
    _choose(use_numba)
    return previous


def _get(name: str) -> Kernel | None:
    if not _chosen:
        _choose(not _switched_off())
    return _chosen[name]


def segment_violation() -> Kernel | None:
    """The compiled loop of :func:`planharness.optimize.costs.segment_violation` (and, with
    ``exact``, of :func:`~planharness.optimize.costs.search_violation`), or ``None``.

    Called as ``(paths, origin_x, origin_y, 1 / resolution, width, height, padded_cells,
    step_cells, max_pieces, padded_2d, resolution, pinch, exact)``; see
    :func:`_segment_violation_loop`.
    """
    return _get("segment_violation")


def segments_free() -> Kernel | None:
    """The compiled :func:`planharness.maps.collision.segments_free_uv` loop, or ``None``.

    Called as ``(padded_uint8, a_uv, b_uv)``; see :func:`_segments_free_loop`.
    """
    return _get("segments_free")


def corner_scan() -> Kernel | None:
    """The compiled line-of-sight scan that builds the corner graph, or ``None``; see
    :func:`_scan_loop` for its arguments."""
    return _get("corner_scan")


def star() -> Kernel | None:
    """The compiled start/goal-to-corners loop, or ``None``. Called as ``(padded_uint8, u, v,
    corners, quadrant)``; see :func:`_star_loop`."""
    return _get("star")


def graph_astar() -> Callable[..., Any]:
    """The exact reference's A* over its corner graph (:func:`_graph_astar_loop`): compiled when
    :func:`compiled`, else the same function as plain Python (the reference; same answers)."""
    loop = _get("graph_astar")
    return _graph_astar_loop if loop is None else loop


def scalar_rule() -> tuple[Callable[[float], float], Callable[..., bool], Callable[..., bool]]:
    """``(snap, segment_free, point_touches_free)``: the exact rule for one segment or point.

    ``segment_free(pad, u0, v0, u1, v1)`` and ``point_touches_free(pad, u, v)`` take snapped
    grid units and the padded occupancy as uint8 (:class:`planharness.maps.collision.ScalarRule`
    wraps them in world coordinates). Compiled when :func:`compiled`, plain Python otherwise.
    """
    names = ("_snap", "_segment_free", "_point_touches_free")
    if compiled():
        g = globals()
        return g[names[0]], g[names[1]], g[names[2]]
    return (_PYTHON_HELPERS[names[0]], _PYTHON_HELPERS[names[1]],
            _PYTHON_HELPERS[names[2]])


def compiled() -> bool:
    """Whether this process runs the numba kernels: numba installed and :data:`ENV_SWITCH` not
    off, decided on first use, or as :func:`select` chose."""
    return _get("segments_free") is not None


#: Plugins' loops compiled by :func:`plugin_kernel`, by the Python function.
_plugin_loops: dict[Callable[..., Any], Kernel] = {}


def plugin_kernel(loop: Callable[..., Any]) -> Callable[[], Kernel | None]:
    """A plugin's own hot loop under this module's choice: the returned getter gives ``loop``
    compiled by numba (once per process, cached on disk) when :func:`compiled` is true, and
    ``None`` otherwise, so the plugin runs its numpy reference. ``PLANHARNESS_NUMBA=0`` and
    :func:`select` therefore switch plugins' kernels with the core's, and a plugin need not know
    how numba is found or cached. ``loop`` may use only what numba compiles (``math``, arrays).
    """
    def get() -> Kernel | None:
        if not compiled():
            return None
        kernel = _plugin_loops.get(loop)
        if kernel is None:
            import numba

            try:
                kernel = numba.njit(cache=True, nogil=True)(loop)
            except RuntimeError:  # no writable cache directory anywhere: compile in memory
                kernel = numba.njit(cache=False, nogil=True)(loop)
            _plugin_loops[loop] = kernel
        return kernel
    return get


def describe() -> str:
    """What the hot loops run as, for provenance: ``"numba 0.68.1"`` or ``"numpy (why)"``.

    Reads the choice if it is made, and otherwise predicts it without importing numba.
    """
    from importlib import metadata

    try:
        version = metadata.version("numba")
    except metadata.PackageNotFoundError:
        return "numpy (numba not installed)"
    if _chosen:
        return f"numba {version}" if compiled() else "numpy (selected)"
    if _switched_off():
        return f"numpy ({ENV_SWITCH} is off)"
    return f"numba {version}"

