"""What the repetitions can show: the smallest p-value a test can give with ``n`` runs.

With ``n`` paired repetitions the exact two-sided Wilcoxon signed-rank test cannot go below
``2 / 2**n`` (every difference the same sign): 0.0625 for 5 pairs, so a 5-repetition suite can
never be significant at 0.05. Unpaired, the exact Mann-Whitney U test cannot go below
``2 / C(n_x + n_y, n_x)``. Holm over a family of ``m`` tests multiplies the smallest p by ``m``.
"""

from __future__ import annotations

import math


def min_p(n_x: int, n_y: int | None = None) -> float:
    """Smallest two-sided p of the exact Wilcoxon (``n_y is None``: ``n_x`` pairs) or
    Mann-Whitney (``n_x``, ``n_y`` runs) test; 1 when there is nothing to test."""
    if n_y is None:
        return min(1.0, 2.0 / 2.0 ** n_x) if n_x > 0 else 1.0
    if n_x <= 0 or n_y <= 0:
        return 1.0
    # int / int: the binomial overflows a float for large groups, the quotient does not.
    return min(1.0, 2 / math.comb(n_x + n_y, n_x))


def power_note(repetitions: int, alpha: float, *, paired: bool, family: int = 1) -> str:
    """A warning when ``repetitions`` per planner cannot reach ``alpha`` after Holm over a
    family of ``family`` tests (empty string when they can)."""
    p = min_p(repetitions) if paired else min_p(repetitions, repetitions)
    test = "Wilcoxon signed-rank" if paired else "Mann-Whitney U"
    if p >= alpha:
        return (f"{repetitions} {'paired ' if paired else ''}repetitions cannot reach alpha = "
                f"{alpha:g}: the smallest two-sided p of the {test} test is {p:.3g}")
    if family > 1 and p * family >= alpha:
        return (f"{repetitions} {'paired ' if paired else ''}repetitions cannot reach alpha = "
                f"{alpha:g} after Holm over {family} tests: the smallest p of the {test} test "
                f"is {p:.3g}, times {family} is {min(1.0, p * family):.3g}")
    return ""
