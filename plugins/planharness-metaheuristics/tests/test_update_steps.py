"""One update step of each algorithm against hand-computed values, with injected draws."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planharness_metaheuristics.chaos import improved_tent, tent_population
from planharness_metaheuristics.dbo import (
    ball_rolling,
    brood_ball,
    brood_bounds,
    dancing,
    inertia_weight,
    sine_amplitude,
    sine_rolling,
    small_beetle,
    thief,
)
from planharness_metaheuristics.gwo import gwo_update
from planharness_metaheuristics.ssa import producer_update, scrounger_update, vigilant_update


def test_ball_rolling_eq2() -> None:
    x, xp, xw = np.array([1.0, -2.0]), np.array([0.5, 0.5]), np.array([3.0, 0.0])
    got = ball_rolling(x, xp, xw, k=0.1, b=0.3, alpha=np.array([-1.0]))
    # x + α k x(t-1) + b |x - Xw| = [1 - 0.05 + 0.6, -2 - 0.05 + 0.6]
    np.testing.assert_allclose(got, [1.55, -1.45])


def test_dancing_eq3_and_its_still_angles() -> None:
    x, xp = np.array([[2.0], [2.0], [2.0]]), np.array([[1.0], [1.0], [1.0]])
    theta = np.array([[np.pi / 4], [np.pi / 2], [np.pi]])
    np.testing.assert_allclose(dancing(x, xp, theta), [[3.0], [2.0], [2.0]])


def test_sine_rolling_eq12_and_schedules() -> None:
    got = sine_rolling(np.array([2.0]), np.array([1.0]), w_t=0.5, r1=0.8, r2=np.array([np.pi / 2]),
                       r3=np.array([1.5]))
    np.testing.assert_allclose(got, [0.5 * 2 + 0.8 * 1.0 * (1.5 - 2.0)])
    assert inertia_weight(0, 100, 0.9, 0.35) == pytest.approx(0.35 + 0.55 / (1 + math.exp(-6)))
    assert inertia_weight(100, 100, 0.9, 0.35) == pytest.approx(0.35 + 0.55 / (1 + math.exp(5)))
    assert sine_amplitude(0, 100, 0.9, 0.35) == pytest.approx(0.9)
    assert sine_amplitude(100, 100, 0.9, 0.35) == pytest.approx(0.35)


def test_brood_region_and_ball_eqs4_5() -> None:
    lo, hi = brood_bounds(np.array([4.0, -4.0]), 0.25, np.array([0.0, -10.0]), np.array([10.0, 10.0]))
    np.testing.assert_allclose(lo, [3.0, -5.0])  # X*(1-R), X*(1+R), ordered
    np.testing.assert_allclose(hi, [5.0, -3.0])
    b = brood_ball(np.array([4.5, -3.5]), np.array([4.0, -4.0]), lo, hi, np.array([0.5, 0.5]),
                   np.array([0.5, 0.5]))
    # X* + 0.5 (B - Lb*) + 0.5 (B - Ub*) = [4 + 0.75 - 0.25, -4 + 0.75 - 0.25]
    np.testing.assert_allclose(b, [4.5, -3.5])
    lo_c, hi_c = brood_bounds(np.array([4.0]), 0.5, np.array([0.0]), np.array([10.0]), "centered")
    np.testing.assert_allclose([lo_c[0], hi_c[0]], [1.5, 6.5])


def test_small_beetle_and_thief_eqs6_7() -> None:
    x = np.array([2.0])
    got = small_beetle(x, np.array([1.0]), np.array([3.0]), C1=np.array([-0.5]), C2=np.array([0.25]))
    np.testing.assert_allclose(got, [2.0 - 0.5 * 1.0 + 0.25 * -1.0])
    got = thief(x, np.array([1.0]), np.array([4.0]), S=0.5, g=np.array([2.0]))
    np.testing.assert_allclose(got, [4.0 + 0.5 * 2.0 * (1.0 + 2.0)])


def test_improved_tent_eq8() -> None:
    z = improved_tent(np.array([0.2, 0.7, 0.45]), np.array([0.5, 0.5, 1.0]))
    np.testing.assert_allclose(z, [0.5, 0.5, (2 * 0.55) % 1.0])
    pop = tent_population(50, 3, np.random.default_rng(0))
    assert pop.shape == (50, 3) and (pop > 0).all() and (pop < 1).all()


def test_ssa_updates() -> None:
    x = np.array([[[2.0, 4.0]]])
    safe = producer_update(x, np.array([[[1.0]]]), np.array([[[0.5]]]), T=10,
                           alarm=np.array([[[False]]]), Q=np.array([[[0.3]]]))
    np.testing.assert_allclose(safe, x * math.exp(-1 / 5))
    alarm = producer_update(x, np.array([[[1.0]]]), np.array([[[0.5]]]), T=10,
                            alarm=np.array([[[True]]]), Q=np.array([[[0.3]]]))
    np.testing.assert_allclose(alarm, x + 0.3)
    xp = np.array([[[1.0, 1.0]]])
    follow = scrounger_update(x, np.array([[[2.0]]]), 5.0, np.zeros((1, 1, 2)), xp,
                              np.array([[[1.0]]]), np.array([[[1.0, -1.0]]]))
    np.testing.assert_allclose(follow, xp + (1.0 - 3.0) / 2)  # X_P + (Σ|x - X_P|·A)/d
    hungry = scrounger_update(x, np.array([[[4.0]]]), 1.0, np.zeros((1, 1, 2)), xp,
                              np.array([[[2.0]]]), np.ones((1, 1, 2)))
    np.testing.assert_allclose(hungry, 2.0 * np.exp(-x / 16.0))
    edge = vigilant_update(x, np.array([[5.0]]), np.zeros((1, 1, 2)), np.array([[1.0]]),
                           np.ones((1, 1, 2)), np.array([[9.0]]), np.full((1, 1, 2), 0.5),
                           np.array([[[0.1]]]))
    np.testing.assert_allclose(edge, 0.5 * np.abs(x))
    centre = vigilant_update(x, np.array([[1.0]]), np.zeros((1, 1, 2)), np.array([[1.0]]),
                             np.ones((1, 1, 2)), np.array([[3.0]]), np.full((1, 1, 2), 0.5),
                             np.array([[[0.4]]]))
    np.testing.assert_allclose(centre, x + 0.4 * np.abs(x - 1.0) / (1.0 - 3.0))


def test_gwo_update() -> None:
    X = np.zeros((1, 1, 1))
    leaders = np.array([[[1.0], [2.0], [3.0]]])
    r1 = np.full((3, 1, 1, 1), 0.75)
    r2 = np.full((3, 1, 1, 1), 0.5)
    # a = 1: A = 2·1·0.75 − 1 = 0.5, C = 1, D = |L − 0| = L, X_L = L − 0.5 L = 0.5 L
    np.testing.assert_allclose(gwo_update(X, leaders, 1.0, r1, r2), [[[1.0]]])


def test_tent_population_draws_like_row_by_row_even_when_a_dimension_sticks(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from planharness_metaheuristics import chaos

    for seed in range(5):
        np.testing.assert_array_equal(tent_population(50, 12, np.random.default_rng(seed)),
                                      chaos._tent_row_by_row(50, 12, np.random.default_rng(seed)))
    # Force fixed points (exact zeros), decided by the values alone so that both paths meet the
    # same ones: each re-seed draws numbers in between, and the population still equals the
    # row-by-row sequence from the same seed.
    original = chaos.improved_tent

    def sticky(z: np.ndarray, r: np.ndarray) -> np.ndarray:
        out = original(z, r)
        out[out < 0.05] = 0.0
        return out

    monkeypatch.setattr(chaos, "improved_tent", sticky)
    fast = tent_population(50, 4, np.random.default_rng(3))
    slow = chaos._tent_row_by_row(50, 4, np.random.default_rng(3))
    np.testing.assert_array_equal(fast, slow)
    assert (fast != 0).all()
    monkeypatch.undo()  # and the re-seeds did happen: without them the population differs
    assert not np.array_equal(fast, tent_population(50, 4, np.random.default_rng(3)))
