"""Batch sizes: about BATCH_S of work, bounded, and a balanced end of the suite."""

from __future__ import annotations

from pathlib import Path

from planharness.runner.drive import BATCH_S, MAX_BATCH, batch_size


def test_batches_aim_at_a_fixed_amount_of_work() -> None:
    assert batch_size(None, 10_000, 2) == 2  # nothing seen yet
    assert batch_size(BATCH_S / 10, 10_000, 2) == 10
    assert batch_size(1e-6, 10_000, 2) == MAX_BATCH
    assert batch_size(10.0, 10_000, 2) == 1  # a long run goes alone


def test_the_last_runs_are_shared_out_over_the_slots() -> None:
    assert batch_size(1e-4, 80, 2) == 10  # four batches per slot remain
    assert batch_size(1e-4, 3, 4) == 1


def test_the_driver_streams_a_bounded_window_of_batches(tmp_path: Path) -> None:
    from typing import Any

    from planharness.plugins import load_registry
    from planharness.runner.drive import IN_FLIGHT_PER_SLOT, _stream
    from planharness.runner.isolation import IsolatedPool
    from planharness.suites.expand import expand
    from planharness.suites.load import load_suite

    path = tmp_path / "s.toml"
    path.write_text('[suite]\nname = "s"\nseed = 1\nrepetitions = 60\n\n[[scenario]]\n'
                    'id = "dense"\nmap = "paper/static-dense"\nstart = [0.5, 0.5]\n'
                    'goal = [19.5, 19.5]\n\n[[planner]]\nplugin = "gwo"\nparams = { n_pop = 10 }\n'
                    'budget = { max_iterations = 2 }\n\n[report]\n'
                    'optimum = false\n')
    specs = expand(load_suite(path, load_registry()))

    class Counting(IsolatedPool):
        def __init__(self, workers: int) -> None:
            super().__init__(workers)
            self.futures: list[Any] = []
            self.most = 0

        def submit_batch(self, fn: Any, batch: Any) -> Any:
            self.most = max(self.most, sum(not f.done() for f in self.futures) + 1)
            self.futures.append(super().submit_batch(fn, batch))
            return self.futures[-1]

    pool = Counting(2)
    try:
        stored = [spec.run_key for batch in _stream(pool, specs, 2) for spec, _ in batch]
    finally:
        pool.shutdown()
    assert sorted(stored) == sorted(s.run_key for s in specs)  # each run once
    assert pool.most <= IN_FLIGHT_PER_SLOT * 2
    assert len(pool.futures) < len(specs)  # batched: fewer messages than runs
