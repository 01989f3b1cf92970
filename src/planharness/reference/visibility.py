"""The exact reference's visibility graph over convex corners, pruned, and cached per process.

A shortest path among polygonal obstacles bends only at convex obstacle corners. On a grid those
are the vertices where exactly one of the four surrounding cells is occupied (the border counts as
occupied; pinch vertices are not bend points, the rule forbids passing them). So the optimum is a
shortest path in the visibility graph over those corners, plus start and goal, with edges that the
exact rule judges free (Lozano-Pérez & Wesley 1979).

Which corner pairs reach the exact rule, cheapest test first:

1. **Tangency** (the *reduced* or *tangent* visibility graph; Liu & Arimoto 1992, the sparse
   visibility graphs of Oh & Leong 2017): at a corner a shortest path only grazes the corner's
   occupied cell, so the line through an edge must not enter that cell on either side of the
   corner. Integer arithmetic on the edge's direction; it drops about three pairs in four.
2. **Rule 1 before the rule**: a pair whose segment enters an occupied cell's interior is
   dropped. With numba, a line-of-sight scan from each corner (:func:`planharness.kernels.
   _scan_loop`, in the spirit of Anya's interval projection) finds the corners it sees under
   rule 1 without looking at the others, at a cost set by the area it sees, not by ``m``. In
   numpy, the reference, probes (a point at 1/8 … 7/8 of the way strictly inside an occupied
   cell) and then the cells each segment enters (:func:`raster_blocked_numpy`) do it pair by
   pair. Axis-aligned pairs, which rule 1 cannot reject, are checked against prefix counts of
   their line's shared edges and pinch vertices (:func:`line_tables`).
3. **The exact rule** (:mod:`planharness.maps.collision`) judges every pair left; only it keeps an
   edge. So pruning never adds an edge, and tangency removes only edges no shortest path uses:
   ``prune=False`` builds the full graph (every pair, the exact rule alone) as the reference the
   tests compare shortest-path lengths with.

Both ways send the same pairs to the exact rule (the tests check it), so the graph and its count
of exact tests do not depend on whether numba is installed.

Graphs are cached per process (:func:`cached_graph`): every run gets its own fresh grid, so a cache
on the grid object alone would rebuild the graph for every run on a map. The cache is keyed by the
grid's content (:meth:`OccupancyGrid.digest`: cells, resolution, origin) and bounded (least recently
used out first).
"""

from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from scipy import sparse

from planharness import kernels
from planharness._typing import BoolArray, FloatArray, IntArray
from planharness.maps.collision import segments_free_uv
from planharness.maps.corners import convex_corners
from planharness.maps.grid import OccupancyGrid

#: Pairs handled per batch by the numpy stages, and line crossings per chunk of the numpy raster
#: (both bound their memory).
PAIR_BATCH = 200_000
CHUNK_CROSSINGS = 1_000_000
#: Graphs the per-process cache keeps, and the bytes they may hold together.
CACHE_GRAPHS = 16
CACHE_BYTES = 512 * 2**20


@dataclass(frozen=True, slots=True)
class VisibilityGraph:
    """Convex corners of a grid and the free, bitangent edges between them (grid units).

    Attributes
    ----------
    corners : (m, 2) float
        Corner positions in grid units.
    quadrant : (m, 2) int
        Sign ``(qx, qy)`` of the occupied cell's direction from each corner.
    edges : (e, 2) int
        Corner index pairs ``i < j``, sorted.
    weights : (e,) float
        Edge lengths in grid units.
    segment_tests : int
        Exact segment tests spent building it.
    build_s : float
        Wall seconds its build took (corners, pairs, weights, adjacency), where it was built.
    adjacency : (m, m) scipy.sparse.csr_matrix
        Both directions of every edge, weights at least 1e-12 (a sparse matrix drops zeros), for
        Dijkstra; a query appends the start's row to it.
    """

    corners: FloatArray
    quadrant: IntArray
    edges: IntArray
    weights: FloatArray
    segment_tests: int
    build_s: float
    adjacency: sparse.csr_matrix

    @property
    def nbytes(self) -> int:
        return int(self.corners.nbytes + self.quadrant.nbytes + self.edges.nbytes
                   + self.weights.nbytes + self.adjacency.data.nbytes
                   + self.adjacency.indices.nbytes + self.adjacency.indptr.nbytes)


def pair_stages_numpy(pad: np.ndarray, a: FloatArray, qa: IntArray, b: FloatArray,
                      qb: IntArray, raster: bool = False) -> np.ndarray:
    """:func:`planharness.kernels._pair_stage` over a batch: the numpy reference.

    Parameters
    ----------
    pad : (H+2, W+2) bool
    a, b : (n, 2) float
        Snapped endpoints in grid units.
    qa, qb : (n, 2) int
        Quadrants of the ends (``(0, 0)``: a point with no tangency condition).
    raster : bool
        Reject by rule 1's cells (:func:`raster_blocked_numpy`) and, for axis-aligned pairs, by
        :func:`line_tables` before the exact rule; for pairs of grid vertices only.

    Returns
    -------
    (n,) int8
        :data:`~planharness.kernels.NOT_TANGENT`, ``PROBED``, ``RASTER``, ``BLOCKED`` or
        ``KEPT``.
    """
    e = b - a
    stage = np.full(len(a), kernels.KEPT, dtype=np.int8)
    tangent = np.ones(len(a), dtype=bool)
    for q in (qa, qb):
        su, sv = q[:, 0] * e[:, 0], q[:, 1] * e[:, 1]
        tangent &= ~(((su > 0) & (sv > 0)) | ((su < 0) & (sv < 0)))
    stage[~tangent] = kernels.NOT_TANGENT
    todo = np.flatnonzero(tangent)
    height, width = pad.shape[0] - 2, pad.shape[1] - 2
    margin = kernels.PROBE_MARGIN
    for k in kernels.PROBE_EIGHTHS:
        if len(todo) == 0:
            break
        t = k * 0.125
        u = a[todo, 0] + e[todo, 0] * t
        v = a[todo, 1] + e[todo, 1] * t
        fu, fv = np.floor(u), np.floor(v)
        inner = ((u - fu > margin) & (fu + 1 - u > margin) & (v - fv > margin)
                 & (fv + 1 - v > margin) & (fu >= -1) & (fu <= width) & (fv >= -1)
                 & (fv <= height))
        hit = np.zeros(len(todo), dtype=bool)
        hit[inner] = pad[fv[inner].astype(np.intp) + 1, fu[inner].astype(np.intp) + 1]
        stage[todo[hit]] = kernels.PROBED
        todo = todo[~hit]
    if raster and len(todo):
        ai, bi = a[todo].astype(np.int64), b[todo].astype(np.int64)
        hit = raster_blocked_numpy(pad, ai, bi) | axis_blocked_numpy(line_tables(pad), ai, bi)
        stage[todo[hit]] = kernels.RASTER
        todo = todo[~hit]
    if len(todo):
        free = segments_free_uv(pad, a[todo], b[todo])
        stage[todo[~free]] = kernels.BLOCKED
    return stage


def raster_blocked_numpy(pad: np.ndarray, a: IntArray, b: IntArray) -> BoolArray:
    """Whether segments between grid vertices enter the open interior of an occupied cell.

    Rule 1 of the exact rule alone (axis-aligned segments, which enter no interior, are never
    rejected), in integer arithmetic: the cells entered are the first and last cell, the cells on
    both sides of every crossing of a grid line that is not a vertex, and the cells before and
    after every vertex passed diagonally (found in the pass over vertical lines).

    Parameters
    ----------
    pad : (H+2, W+2) bool
    a, b : (n, 2) int
        Segment ends, grid vertices.

    Returns
    -------
    (n,) bool
    """
    d = b - a
    out = np.zeros(len(a), dtype=bool)
    todo = np.flatnonzero((d[:, 0] != 0) & (d[:, 1] != 0))
    s = np.sign(d)
    n = np.abs(d)
    # The first and last cells.
    for end, back in ((a, s < 0), (b, s > 0)):
        cell = end[todo] - back[todo]
        out[todo] |= pad[cell[:, 1] + 1, cell[:, 0] + 1]
    todo = todo[~out[todo]]
    for axis in (0, 1):
        other = 1 - axis
        # Chunks of bounded crossings (a segment is never split).
        count = n[todo, axis] - 1
        ends = np.cumsum(count)
        cuts = np.searchsorted(ends, np.arange(CHUNK_CROSSINGS, ends[-1] if len(ends) else 0,
                                               CHUNK_CROSSINGS))
        for idx in np.split(todo, np.unique(cuts[cuts > 0])):
            if len(idx) == 0:
                continue
            c = n[idx, axis] - 1
            seg = np.repeat(idx, c)
            k = np.arange(len(seg)) - np.repeat(np.cumsum(c) - c, c) + 1  # 1 … n - 1
            line = a[seg, axis] + s[seg, axis] * k  # the line crossed, on ``axis``
            num = a[seg, other] * n[seg, axis] + d[seg, other] * k  # the other coordinate × n
            w, rem = np.divmod(num, n[seg, axis])
            cells = []
            side = rem != 0
            cells += [(line[side] - 1, w[side]), (line[side], w[side])]
            if axis == 0:  # vertices: the cells before and after, diagonally
                vx = ~side
                for sgn in (1, -1):
                    cells.append((line[vx] - (s[seg[vx], 0] * sgn > 0),
                                  w[vx] - (s[seg[vx], 1] * sgn > 0)))
            owners = [seg[side], seg[side]] + ([seg[~side]] * 2 if axis == 0 else [])
            for (along, across), owner in zip(cells, owners, strict=True):
                u, v = (along, across) if axis == 0 else (across, along)
                out[owner[pad[v + 1, u + 1]]] = True
        todo = todo[~out[todo]]
    return out


def line_tables(pad: np.ndarray) -> tuple[IntArray, IntArray, IntArray, IntArray]:
    """Prefix counts along every grid line of what breaks rules 2 and 3 there.

    Parameters
    ----------
    pad : (H+2, W+2) bool

    Returns
    -------
    h_edges : (H+1, W+1) int64
        ``h_edges[v, x]``: edges of horizontal line ``v`` left of ``x`` shared by two occupied
        cells.
    v_edges : (W+1, H+1) int64
        The same for vertical line ``u``, below ``y``.
    h_pinch : (H+1, W+2) int64
        ``h_pinch[v, x]``: pinch vertices on line ``v`` left of ``x``.
    v_pinch : (W+1, H+2) int64
        ``v_pinch[u, y]``: pinch vertices on column line ``u`` below ``y``.
    """
    sw, se, nw, ne = pad[:-1, :-1], pad[:-1, 1:], pad[1:, :-1], pad[1:, 1:]  # around vertices
    pinch = ((sw & ne & ~se & ~nw) | (se & nw & ~sw & ~ne)).astype(np.int64)  # (H+1, W+1)
    h_shared = (pad[:-1, 1:-1] & pad[1:, 1:-1]).astype(np.int64)  # (H+1, W): below and above
    v_shared = (pad[1:-1, :-1] & pad[1:-1, 1:]).T.astype(np.int64)  # (W+1, H): left and right

    def prefix(x: np.ndarray) -> IntArray:
        return np.ascontiguousarray(np.pad(np.cumsum(x, axis=1), ((0, 0), (1, 0))))

    return prefix(h_shared), prefix(v_shared), prefix(pinch), prefix(pinch.T)


def axis_blocked_numpy(tables: tuple[IntArray, ...], a: IntArray, b: IntArray) -> BoolArray:
    """:func:`planharness.kernels._axis_blocked` over a batch (``False`` where not axis-aligned).

    Parameters
    ----------
    tables : :func:`line_tables`
    a, b : (n, 2) int
        Segment ends, grid vertices.
    """
    h_edges, v_edges, h_pinch, v_pinch = tables
    out = np.zeros(len(a), dtype=bool)
    for axis, edges, pinch in ((1, h_edges, h_pinch), (0, v_edges, v_pinch)):
        # axis 1: a horizontal segment (v fixed) runs along u; axis 0: vertical, along v.
        along = 1 - axis
        rows = np.flatnonzero((a[:, axis] == b[:, axis]) & (a[:, along] != b[:, along]))
        line = a[rows, axis]
        lo = np.minimum(a[rows, along], b[rows, along])
        hi = np.maximum(a[rows, along], b[rows, along])
        out[rows] = ((edges[line, hi] > edges[line, lo])
                     | (pinch[line, hi] > pinch[line, lo + 1]))
    return out


def build_graph(grid: OccupancyGrid, prune: bool = True) -> VisibilityGraph:
    """Build the corner graph of ``grid`` (no cache).

    ``prune=False`` tests every corner pair with the exact rule alone and keeps every free one,
    tangent or not: the full visibility graph, slower, the reference of the pruned one.
    """
    t0 = time.perf_counter()
    corners, quadrant = convex_corners(grid)
    pad = grid.padded()
    m = len(corners)
    kernel = kernels.corner_scan() if prune else None
    if kernel is not None:
        ci = corners.astype(np.int64)
        edges, tests = kernel(np.ascontiguousarray(pad).view(np.uint8), ci,
                              quadrant.astype(np.int64), *scan_tables(pad, ci),
                              line_tables(pad))
        edges = np.asarray(edges, dtype=np.intp).reshape(-1, 2)
        edges = edges[np.lexsort((edges[:, 1], edges[:, 0]))]
    else:
        ii, jj = np.triu_indices(m, k=1)
        kept: list[IntArray] = [np.zeros(0, np.intp)]
        tests = 0
        for lo in range(0, len(ii), PAIR_BATCH):
            i, j = ii[lo:lo + PAIR_BATCH], jj[lo:lo + PAIR_BATCH]
            if prune:
                stage = pair_stages_numpy(pad, corners[i], quadrant[i], corners[j], quadrant[j],
                                          raster=True)
            else:
                free = segments_free_uv(pad, corners[i], corners[j])
                stage = np.where(free, kernels.KEPT, kernels.BLOCKED).astype(np.int8)
            tests += int(np.count_nonzero(stage >= kernels.BLOCKED))
            kept.append(lo + np.flatnonzero(stage == kernels.KEPT))
        flat = np.concatenate(kept)
        edges = np.stack([ii[flat], jj[flat]], axis=1).astype(np.intp)
    weights = np.hypot(*(corners[edges[:, 0]] - corners[edges[:, 1]]).T)
    both = np.concatenate([edges, edges[:, ::-1]])
    adjacency = sparse.coo_matrix((np.maximum(np.concatenate([weights, weights]), 1e-12),
                                   (both[:, 0], both[:, 1])), shape=(m, m)).tocsr()
    for array in (corners, quadrant, edges, weights, adjacency.data, adjacency.indices,
                  adjacency.indptr):
        array.setflags(write=False)  # shared by every run in the process that hits the cache
    return VisibilityGraph(corners, quadrant, edges, weights, int(tests),
                           time.perf_counter() - t0, adjacency)


def scan_tables(pad: np.ndarray, corners: IntArray) -> tuple[IntArray, ...]:
    """The arguments of :func:`planharness.kernels._scan_loop` after ``pad``: corners by line
    and by column, and each row's runs of occupied cells (the ring's included), as CSR tables.

    Parameters
    ----------
    pad : (H+2, W+2) bool
    corners : (m, 2) int
        Convex corners in grid units, with their quadrants computed by the caller.
    """
    height, width = pad.shape[0] - 2, pad.shape[1] - 2
    u, v = corners[:, 0], corners[:, 1]
    line_order = np.lexsort((u, v)).astype(np.int64)
    line_ptr = np.searchsorted(v[line_order], np.arange(height + 2)).astype(np.int64)
    col_order = np.lexsort((v, u)).astype(np.int64)
    col_ptr = np.searchsorted(u[col_order], np.arange(width + 2)).astype(np.int64)
    rows = pad[1:-1].astype(np.int8)  # row r of the map, columns -1 … W (the ring at both ends)
    step = np.diff(rows, axis=1, prepend=0, append=0)
    r_lo, c_lo = np.nonzero(step == 1)  # run starts and (exclusive) ends, row by row, sorted
    _, c_hi = np.nonzero(step == -1)
    run_ptr = np.searchsorted(r_lo, np.arange(height + 1)).astype(np.int64)
    return (line_ptr, line_order, run_ptr, (c_lo - 1).astype(np.int64),
            (c_hi - 1).astype(np.int64), col_ptr, col_order)


_graphs: OrderedDict[str, VisibilityGraph] = OrderedDict()


def cached_graph(grid: OccupancyGrid) -> tuple[VisibilityGraph, bool]:
    """The pruned corner graph of ``grid`` and whether it was already built in this process.

    Looked up on the grid object first, then in the per-process cache by the grid's content
    (:meth:`OccupancyGrid.digest`), and built only if neither has it; the cache then drops its
    least recently used graphs beyond :data:`CACHE_GRAPHS` graphs or :data:`CACHE_BYTES` bytes.
    """
    graph = grid._cache.get("visibility_graph")
    if isinstance(graph, VisibilityGraph):
        return graph, True
    key = grid.digest()
    graph = _graphs.get(key)
    hit = graph is not None
    if graph is None:
        graph = build_graph(grid)
        _graphs[key] = graph
        while len(_graphs) > 1 and (len(_graphs) > CACHE_GRAPHS or sum(
                g.nbytes for g in _graphs.values()) > CACHE_BYTES):
            _graphs.popitem(last=False)
    _graphs.move_to_end(key)
    grid._cache["visibility_graph"] = graph
    return graph, hit


def visibility_graph(grid: OccupancyGrid) -> VisibilityGraph:
    """The pruned corner graph of ``grid``, built once per process and map (:func:`cached_graph`)."""
    return cached_graph(grid)[0]


def clear_cache() -> None:
    """Forget every graph this process cached (for cold timings and tests)."""
    _graphs.clear()


def star_stages(grid: OccupancyGrid, graph: VisibilityGraph, point: FloatArray) -> np.ndarray:
    """``(m,)`` int8: each corner's :func:`~planharness.kernels._pair_stage` from one snapped point
    (grid units), tangent at the corner only (a start or goal is no bend point)."""
    pad = grid.padded()
    kernel = kernels.star()
    if kernel is not None:
        return np.asarray(kernel(np.ascontiguousarray(pad).view(np.uint8), float(point[0]),
                                 float(point[1]), graph.corners,
                                 np.ascontiguousarray(graph.quadrant, dtype=np.int64)))
    m = len(graph.corners)
    a = np.broadcast_to(np.asarray(point, dtype=float), (m, 2))
    return pair_stages_numpy(pad, a, np.zeros((m, 2), np.intp), graph.corners, graph.quadrant)
