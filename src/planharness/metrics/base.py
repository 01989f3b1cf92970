"""A metric: a name, a unit, which direction is better, and a function."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal


@dataclass(frozen=True, slots=True)
class Metric:
    """A measure registered through ``planharness_register_metrics``.

    Attributes
    ----------
    id : str
        Column name in results (``length``, ``turns``, ...).
    unit : str
        SI unit or ``"count"``.
    better : {"lower", "higher"}
    fn : callable
        ``fn(grid, path) -> float`` for path metrics.
    description : str
    """

    id: str
    unit: str
    better: Literal["lower", "higher"]
    fn: Callable[..., float]
    description: str = ""

    def __call__(self, *args: Any) -> float:
        return float(self.fn(*args))
