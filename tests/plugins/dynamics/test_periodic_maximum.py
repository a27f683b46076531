"""The refined maximum of a sampled periodic function (``contcore_dynamics.periodic_maximum``)."""

import numpy as np
import pytest

from contcore_dynamics.periodic_maximum import refined_periodic_max


def test_refined_maximum_of_a_shifted_cosine_converges_at_fourth_order():
    errors = []
    for n in (12, 24, 48):
        t = np.arange(n) / n
        values = 1.3 * np.cos(2 * np.pi * (t - 0.37 / n))
        errors.append(abs(refined_periodic_max(values) - 1.3))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 4.0, atol=0.1)


def test_refined_maximum_on_a_torus_grid():
    s = np.arange(40) / 40
    t = np.arange(24) / 24
    grid = 0.8 * np.cos(2 * np.pi * (s[:, None] - 0.013)) * np.cos(2 * np.pi * (t[None, :] + 0.021)) + 0.1
    assert refined_periodic_max(grid) == pytest.approx(0.9, abs=2e-4)
