"""The harness's own figures (docs/cluster.md): throughput, per-run overhead, -j 1 / -j 2 / dask
wall-time ratios, worker start-up, and the report build of a big campaign.

    .venv/bin/python scripts/scaling.py trivial [--runs 2000] [--rounds 3]
    .venv/bin/python scripts/scaling.py paper [--rounds 1]
    .venv/bin/python scripts/scaling.py startup
    .venv/bin/python scripts/scaling.py campaign [--out DIR]   # suites/scale.toml: run, kill, resume, report

Contenders run interleaved (round 1: -j 1, -j 2, dask; round 2: ...) and medians are printed, so
a machine shared with other work skews them alike. Every figure comes from the harness CLI in a
subprocess and from the results database it wrote.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import signal
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
HARNESS = str(BIN / "harness")

def trivial_suite(runs: int) -> str:
    """``runs`` one-run problems for ``exact`` (deterministic: one run per problem) on the 20 x 20
    paper map, start and goal drawn from its free cells with a fixed seed."""
    import numpy as np

    from planharness.maps import load_map

    grid = load_map("paper/static-dense")
    rows, cols = np.nonzero(~grid.occ)
    # Cell centres in the world frame (row 0 is the bottom row, resolution 1 m).
    free = np.column_stack([cols + 0.5, rows + 0.5])
    rng = np.random.default_rng(1)
    text = ['[suite]\nname = "trivial"\nseed = 1\n\n[[planner]]\nplugin = "exact"\n\n'
            '[report]\noptimum = false\n']
    for n in range(runs):
        a, b = rng.choice(len(free), size=2, replace=False)
        text.append(f'\n[[scenario]]\nid = "p{n}"\nmap = "paper/static-dense"\n'
                    f"start = [{free[a][0]}, {free[a][1]}]\ngoal = [{free[b][0]}, {free[b][1]}]\n")
    return "".join(text)


@contextmanager
def dask_cluster(tmp: Path, workers: int = 2) -> Iterator[str]:
    """``dask scheduler`` and ``workers`` x ``dask worker --nthreads 1`` on localhost, as
    docs/cluster.md starts them; yields the scheduler's address."""
    info = tmp / "scheduler.json"
    procs = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port",
                               "0", "--no-dashboard", "--scheduler-file", str(info)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        while not (info.exists() and "address" in info.read_text()):
            time.sleep(0.1)
        address = json.loads(info.read_text())["address"]
        procs += [subprocess.Popen([str(BIN / "dask"), "worker", address, "--nthreads", "1",
                                    "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                  for _ in range(workers)]
        from distributed import Client

        with Client(address, timeout="60s") as client:  # type: ignore[no-untyped-call]
            client.wait_for_workers(workers, timeout=120)
            # Each worker's supervised process starts (imports, kernels) before the timing.
            client.run(_warm)
        yield address
    finally:
        for proc in reversed(procs):
            proc.kill()
            proc.wait()


def _warm() -> None:
    from planharness.runner.isolation import call_isolated

    call_isolated(abs, (1,))


def _cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def run(suite: Path, out: Path, *args: str) -> tuple[float, float]:
    """Wall seconds of ``harness run SUITE --out OUT ARGS --fresh --no-report --quiet``, and the
    CPU seconds of its process tree (the driver and its worker processes; a dask cluster's
    workers are not its children, so there only the driver's)."""
    t0, c0 = time.perf_counter(), _cpu()
    subprocess.run([HARNESS, "run", str(suite), "--out", str(out), "--fresh", "--no-report",
                    "--quiet", *args], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0, _cpu() - c0


def planning_s(out: Path) -> tuple[int, float, float]:
    """Runs, the planners' own seconds (planning and post-processing) and the runs' timers."""
    with sqlite3.connect(out / "results.sqlite") as conn:
        n = conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        own = conn.execute("SELECT COALESCE(SUM(value), 0) FROM run_values WHERE name IN "
                           "('planning_time_s', 'postprocess_s', 'global_planning_time_s', "
                           "'global_postprocess_s')").fetchone()[0]
        wall = conn.execute("SELECT COALESCE(SUM(value), 0) FROM run_values "
                            "WHERE name = 'wall_s'").fetchone()[0]
    return int(n), float(own), float(wall)


Timing = dict[str, list[tuple[float, float, Path]]]


def contenders(suite: Path, rounds: int, tmp: Path, one: Path | None = None) -> Timing:
    """``-j 1``, ``-j 2`` and a two-worker dask cluster, interleaved over ``rounds``; with
    ``one`` (the same suite cut to two runs) each process contender also runs that, under
    ``NAME start-up``, to tell the fixed start-up from the cost per run."""
    times: Timing = {"-j 1": [], "-j 2": [], "dask (2 workers)": []}
    with dask_cluster(tmp) as address:
        for r in range(rounds):
            for name, args in (("-j 1", ["-j", "1"]), ("-j 2", ["-j", "2"]),
                               ("dask (2 workers)", ["--scheduler", address, "-j", "2"])):
                out = tmp / f"{name.split()[0].strip('-')}-{r}"
                times[name].append((*run(suite, out, *args), out))
                print(f"  round {r + 1} {name}: {times[name][-1][0]:.2f} s", flush=True)
                if one is not None and not name.startswith("dask"):
                    out = tmp / f"{name.split()[0].strip('-')}-{r}-one"
                    times.setdefault(f"{name} start-up", []).append((*run(one, out, *args), out))
    return times


def report(times: Timing) -> None:
    base = statistics.median(t for t, _, _ in times["-j 1"])
    print("| contender | median wall s | runs/s | harness CPU ms/run | ratio to -j 1 |")
    print("|---|---|---|---|---|")
    for name, rows in times.items():
        if name.endswith("start-up"):
            continue
        wall = statistics.median(t for t, _, _ in rows)
        cpu = statistics.median(c for _, c, _ in rows)
        n, own, _ = planning_s(rows[0][2])
        # Everything the harness adds per run (messages, input checks, metrics, SQLite): its
        # process tree's CPU less the planners' own seconds, past the fixed start-up that the
        # one-run suite measures (a dask cluster's workers are not ours to count).
        harness = "-"
        if f"{name} start-up" in times:
            one = times[f"{name} start-up"]
            cpu1 = statistics.median(c for _, c, _ in one)
            n1, own1, _ = planning_s(one[0][2])
            harness = f"{1e3 * ((cpu - own) - (cpu1 - own1)) / (n - n1):.2f}"
        print(f"| {name} | {wall:.2f} | {n / wall:.0f} | {harness} | {wall / base:.2f} |")
    for name, rows in times.items():
        if name.endswith("start-up"):
            print(f"{name} (a two-run suite): {statistics.median(t for t, _, _ in rows):.2f} s "
                  f"wall, {statistics.median(c for _, c, _ in rows):.2f} s CPU")


def cmd_trivial(args: argparse.Namespace) -> None:
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        suite = tmp / "trivial.toml"
        suite.write_text(trivial_suite(args.runs))
        one = tmp / "one.toml"
        one.write_text(trivial_suite(2))  # two: so -j 2 starts both its workers
        print(f"{args.runs} problems for exact on paper/static-dense, {args.rounds} rounds; load "
              f"average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
        times = contenders(suite, args.rounds, tmp, one)
        report(times)
        n, own, wall = planning_s(times["-j 1"][0][2])
        print(f"inside the worker: the run's timer {1e3 * wall / n:.2f} ms/run, of which the "
              f"planner {1e3 * own / n:.2f} ms")


def cmd_paper(args: argparse.Namespace) -> None:
    with tempfile.TemporaryDirectory() as d:
        print(f"suites/paper.toml, {args.rounds} rounds; load average {os.getloadavg()[0]:.1f} "
              f"on {os.cpu_count()} CPUs")
        report(contenders(ROOT / "suites" / "paper.toml", args.rounds, Path(d)))


def cmd_startup(args: argparse.Namespace) -> None:
    """A worker's start-up against its runs' timers: paid once, before the first run."""
    from planharness.plugins import load_registry
    from planharness.runner.isolation import Slot
    from planharness.runner.run import run_one
    from planharness.suites.expand import expand
    from planharness.suites.load import load_suite

    with tempfile.TemporaryDirectory() as d:
        suite_path = Path(d) / "trivial.toml"
        suite_path.write_text(trivial_suite(50))
        specs = expand(load_suite(suite_path, load_registry()))
        slot = Slot()
        t0 = time.perf_counter()
        slot.start()
        started = time.perf_counter() - t0
        records = slot.call_many(run_one, [(s,) for s in specs])
        slot.stop()
    walls = [r.values["wall_s"] for r in records]
    print(f"worker start-up {started:.2f} s (warm-up {slot.ready_info['warm_up_s']:.2f} s, "
          f"kernels: {slot.ready_info['kernels']}); first run's timer {1e3 * walls[0]:.2f} ms, "
          f"median of the other {len(walls) - 1} {1e3 * statistics.median(walls[1:]):.2f} ms")


def cmd_campaign(args: argparse.Namespace) -> None:
    """suites/scale.toml end to end: run, SIGKILL the driver mid-way, resume, build the report."""
    out = Path(args.out)
    suite = ROOT / "suites" / "scale.toml"
    t0 = time.perf_counter()
    proc = subprocess.Popen([HARNESS, "run", str(suite), "--out", str(out), "--fresh", "-j", "2",
                             "--no-report", "--quiet"], stdout=subprocess.DEVNULL)
    time.sleep(args.kill_after)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    with sqlite3.connect(out / "results.sqlite") as conn:
        before = conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    print(f"killed the driver after {args.kill_after:g} s: {before} runs stored")
    first = time.perf_counter() - t0
    t1 = time.perf_counter()
    text = subprocess.run([HARNESS, "run", str(suite), "--out", str(out), "-j", "2",
                           "--no-report", "--quiet"], check=True, capture_output=True,
                          text=True).stdout
    resumed = time.perf_counter() - t1
    peak_run = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(text.strip())
    with sqlite3.connect(out / "results.sqlite") as conn:
        n, distinct = conn.execute("SELECT COUNT(*), COUNT(DISTINCT run_key) FROM runs").fetchone()
    total = first + resumed
    print(f"{n} runs stored ({distinct} distinct) in {total:.1f} s of running: {n / total:.0f} "
          f"runs/s; peak RSS of a run {peak_run:.0f} MiB")
    t2 = time.perf_counter()
    build = subprocess.run([sys.executable, "-c", REPORT, str(out)], check=True,
                           capture_output=True, text=True).stdout.split()
    print(f"harness report: {time.perf_counter() - t2:.1f} s wall, report build {build[0]} s, "
          f"peak RSS {build[1]} MiB")


#: The report build in a fresh process, which prints its own seconds and peak RSS in MiB.
REPORT = """
import resource, sys, time
t = time.perf_counter()
from planharness.report.build import build_report
build_report(sys.argv[1])
print(f"{time.perf_counter() - t:.1f}", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024)
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="what", required=True)
    p = sub.add_parser("trivial")
    p.add_argument("--runs", type=int, default=2000)
    p.add_argument("--rounds", type=int, default=3)
    p = sub.add_parser("paper")
    p.add_argument("--rounds", type=int, default=1)
    sub.add_parser("startup")
    p = sub.add_parser("campaign")
    p.add_argument("--out", default=str(Path(tempfile.gettempdir()) / "planharness-scale"))
    p.add_argument("--kill-after", type=float, default=30.0)
    args = parser.parse_args()
    {"trivial": cmd_trivial, "paper": cmd_paper, "startup": cmd_startup,
     "campaign": cmd_campaign}[args.what](args)


if __name__ == "__main__":
    main()
