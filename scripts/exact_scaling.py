"""The exact reference's cost on every shipped MovingAI map and on generated maps up to 1024 × 1024.

    .venv/bin/python scripts/exact_scaling.py [--rounds 5] [--sizes 256 512 1024]

For each map it prints the convex corners, the kept graph edges, the exact planner's cold time
(per-process cache cleared, a fresh grid: graph build and first query), its warm time (graph
from the per-process cache, a fresh grid as every run gets) and A*'s time, all medians over
``--rounds`` rounds with the three contenders interleaved in each round, then the least-squares
exponent ``k`` of ``cold ∝ corners^k`` over the maps with at least 100 corners. The query is the
map's longest ``.scen`` problem, or corner to corner on a generated map. docs/global-planners.md
("The exact reference's cost") has a table it printed.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from planharness import kernels
from planharness.maps import OccupancyGrid, builtin_map_names, load_map, read_scen
from planharness.maps.builtin import builtin_scen_path
from planharness.maps.generate import random_blocks, rooms
from planharness.planning import Budget, PlanningQuery
from planharness.reference import AStar, Exact
from planharness.reference.visibility import clear_cache


def maps(sizes: list[int]) -> list[tuple[str, PlanningQuery]]:
    out = []
    for name in builtin_map_names():
        if name.startswith("movingai/"):
            grid = load_map(name)
            p = read_scen(builtin_scen_path(name))[-1]  # type: ignore[arg-type]
            out.append((name.removeprefix("movingai/"), PlanningQuery(grid, p.start, p.goal)))
    generated: list[Callable[[int], OccupancyGrid]] = [
        lambda n: random_blocks(n, 0), lambda n: rooms(n, 0),
        lambda n: random_blocks(n, 0, block=(4, 16)), lambda n: rooms(n, 0, room=32)]
    labels = ("random", "rooms", "random 4-16", "rooms 32")
    for size in sizes:
        for label, make in zip(labels, generated, strict=True):
            grid = make(size)
            if any(np.array_equal(grid.occ, q.grid.occ) for _, q in out):
                continue  # rooms 32 is the default room at 512
            out.append((f"{label} {size}", PlanningQuery(
                grid, np.array([0.5, 0.5]), np.array([size - 0.5, size - 0.5]))))
    return out


def fresh(q: PlanningQuery) -> PlanningQuery:
    """The query on a new grid of the same content, as a run gets it."""
    return PlanningQuery(OccupancyGrid(q.grid.occ, q.grid.resolution, q.grid.origin),
                         q.start, q.goal)


def measure(q: PlanningQuery, rounds: int) -> dict[str, float]:
    rng = np.random.default_rng(0)
    cold, warm, astar = [], [], []
    for _ in range(rounds):
        clear_cache()
        run = fresh(q)
        t0 = time.perf_counter()
        res = Exact().plan(run, Budget(), rng)
        cold.append(time.perf_counter() - t0)
        run = fresh(q)
        t0 = time.perf_counter()
        Exact().plan(run, Budget(), rng)
        warm.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        AStar().plan(q, Budget(), rng)
        astar.append(time.perf_counter() - t0)
    return {"corners": res.extra["corners"], "edges": res.extra["graph_edges"],
            "cold": 1e3 * float(np.median(cold)), "warm": 1e3 * float(np.median(warm)),
            "astar": 1e3 * float(np.median(astar))}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--sizes", type=int, nargs="*", default=[256, 512, 1024])
    args = ap.parse_args(argv)
    # Compile (or load) the kernels before any timing.
    warm_up = load_map("paper/static-dense")
    Exact().plan(PlanningQuery(warm_up, np.array([0.5, 0.5]), np.array([19.5, 19.5])),
                 Budget(), np.random.default_rng(0))
    print(f"kernels: {kernels.describe()}; medians of {args.rounds} rounds")
    print("| map | corners | kept edges | exact cold ms | exact warm ms | A* ms |")
    print("|---|---:|---:|---:|---:|---:|")
    rows = []
    for label, q in maps(args.sizes):
        r = measure(q, args.rounds)
        rows.append(r)
        print(f"| {label} | {r['corners']:.0f} | {r['edges']:.0f} | {r['cold']:.1f} | "
              f"{r['warm']:.2f} | {r['astar']:.1f} |", flush=True)
    fit = [r for r in rows if r["corners"] >= 100]
    k, _ = np.polyfit(np.log([r["corners"] for r in fit]), np.log([r["cold"] for r in fit]), 1)
    print(f"\ncold time grows as corners^{k:.2f} (least squares over {len(fit)} maps with "
          f">= 100 corners)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
