"""Executors: where runs execute. One code path; sequential is ``process`` with one worker.

An executor factory builds a ``concurrent.futures.Executor``-like object (``submit`` returning a
future with ``result()``), so a suite runner does not care whether runs go to local processes or a
cluster. ``process`` is core's; the dask executor joins with the runner issue.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class ExecutorFactory:
    """A named way to build an executor: ``factory(workers) -> Executor``."""

    id: str
    factory: Callable[[int], Executor]
    description: str = ""

    def __call__(self, workers: int) -> Executor:
        return self.factory(workers)


def process_executor(workers: int) -> Executor:
    """A pool of ``workers`` fresh processes (spawned, so no state leaks from the driver)."""
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))


PROCESS = ExecutorFactory("process", process_executor,
                          "local worker processes (concurrent.futures, spawn); -j N workers")
