"""The hot-path helpers give the values of the numpy spelling they replace."""

from __future__ import annotations

import numpy as np

from planharness.arrays import as_complex, clip


def test_clip_is_np_clip_bit_for_bit_and_in_place() -> None:
    a = np.random.default_rng(0).normal(size=(7, 9)) * 3
    lo, hi = np.full(9, -1.0), 2.0
    np.testing.assert_array_equal(clip(a, lo, hi), np.clip(a, lo, hi))
    b = a.copy()
    assert clip(b, lo, hi, out=b) is b
    np.testing.assert_array_equal(b, np.clip(a, lo, hi))


def test_as_complex_views_contiguous_pairs_and_copies_otherwise() -> None:
    states = np.arange(24.0).reshape(2, 4, 3)  # (x, y, θ): the pairs are contiguous
    z = as_complex(states[..., :2])
    np.testing.assert_array_equal(z, states[..., 0] + 1j * states[..., 1])
    z += 1 + 1j  # a view: writes go through
    assert states[0, 0, 0] == 1.0 and states[0, 0, 1] == 2.0 and states[0, 0, 2] == 2.0
    columns = np.asfortranarray(np.arange(8.0).reshape(4, 2))  # pairs not contiguous: a copy
    np.testing.assert_array_equal(as_complex(columns), columns[:, 0] + 1j * columns[:, 1])
