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

TRIVIAL = """
[suite]
name = "trivial"
seed = 1
repetitions = {runs}

[[scenario]]
id = "dense"
map = "paper/static-dense"
start = [0.5, 0.5]
goal = [19.5, 19.5]

[[planner]]
plugin = "exact"

[report]
optimum = false
"""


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

        with Client(address, timeout="60s") as client:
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


def run(suite: Path, out: Path, *args: str) -> float:
    """Wall seconds of ``harness run SUITE --out OUT ARGS --fresh --no-report --quiet``."""
    t0 = time.perf_counter()
    subprocess.run([HARNESS, "run", str(suite), "--out", str(out), "--fresh", "--no-report",
                    "--quiet", *args], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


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


def contenders(suite: Path, rounds: int, tmp: Path) -> dict[str, list[tuple[float, Path]]]:
    """``-j 1``, ``-j 2`` and a two-worker dask cluster, interleaved over ``rounds``."""
    times: dict[str, list[tuple[float, Path]]] = {"-j 1": [], "-j 2": [], "dask (2 workers)": []}
    with dask_cluster(tmp) as address:
        for r in range(rounds):
            for name, args in (("-j 1", ["-j", "1"]), ("-j 2", ["-j", "2"]),
                               ("dask (2 workers)", ["--scheduler", address, "-j", "2"])):
                out = tmp / f"{name.split()[0].strip('-')}-{r}"
                times[name].append((run(suite, out, *args), out))
                print(f"  round {r + 1} {name}: {times[name][-1][0]:.2f} s", flush=True)
    return times


def report(times: dict[str, list[tuple[float, Path]]]) -> None:
    base = statistics.median(t for t, _ in times["-j 1"])
    print("| contender | median wall s | runs/s | harness ms/run (outside the planner) | "
          "ratio to -j 1 |")
    print("|---|---|---|---|---|")
    for name, rows in times.items():
        wall = statistics.median(t for t, _ in rows)
        n, own, _ = planning_s(rows[0][1])
        slots = 1 if name == "-j 1" else 2
        # Everything the harness adds: start-up, messages, checks, metrics, SQLite; per run,
        # per worker slot (the planner's own seconds taken out).
        harness_ms = 1e3 * (wall * slots - own) / n
        print(f"| {name} | {wall:.2f} | {n / wall:.0f} | {harness_ms:.2f} | {wall / base:.2f} |")


def cmd_trivial(args: argparse.Namespace) -> None:
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        suite = tmp / "trivial.toml"
        suite.write_text(TRIVIAL.format(runs=args.runs))
        print(f"{args.runs} runs of exact on paper/static-dense, {args.rounds} rounds; load "
              f"average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
        times = contenders(suite, args.rounds, tmp)
        report(times)
        n, own, wall = planning_s(times["-j 1"][0][1])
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
        suite_path.write_text(TRIVIAL.format(runs=50))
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
