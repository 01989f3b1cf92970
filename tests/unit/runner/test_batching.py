"""Batch sizes: about BATCH_S of work, bounded, and a balanced end of the suite."""

from __future__ import annotations

from planharness.runner.drive import BATCH_S, MAX_BATCH, batch_size


def test_batches_aim_at_a_fixed_amount_of_work() -> None:
    assert batch_size(None, 10_000, 2) == 2  # nothing seen yet
    assert batch_size(BATCH_S / 10, 10_000, 2) == 10
    assert batch_size(1e-6, 10_000, 2) == MAX_BATCH
    assert batch_size(10.0, 10_000, 2) == 1  # a long run goes alone


def test_the_last_runs_are_shared_out_over_the_slots() -> None:
    assert batch_size(1e-4, 80, 2) == 10  # four batches per slot remain
    assert batch_size(1e-4, 3, 4) == 1
