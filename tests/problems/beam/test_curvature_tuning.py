r"""``tune_a0`` against closed forms of the rank-one eigenproblem ``diag(k) + kappa d d^T``.

Independent reference: ``lambda`` (not one of the ``k_j``) is an eigenvalue iff the secular
equation ``1 + kappa a0^2 sum_j delta_j^2 / (k_j - lambda) = 0`` holds, ``d = a0 delta``,
``delta_j = -16 sqrt(2) / (j pi)`` for odd j. So the rise that puts the first symmetric
frequency at a given ``omega`` is ``a0 = (-kappa sum_j delta_j^2 / (k_j - omega^2))^(-1/2)``.
"""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_beam import crossing_a0, linear_frequencies, tune_a0


def _secular_a0(n, kappa, omega):
    j = np.arange(1, n + 1, 2)
    delta2 = (16 * np.sqrt(2) / (j * np.pi)) ** 2
    return (-kappa * np.sum(delta2 / ((j * np.pi) ** 4 - omega**2))) ** -0.5


def _ratio(n, kappa, a0):
    omega = linear_frequencies(n, kappa, a0)
    return omega[1] / omega[0]


def test_tuned_ratio_is_two_to_1e10():
    assert abs(_ratio(5, 1.0, tune_a0()) - 2.0) < 1e-10


def test_tuned_a0_is_close_to_the_paper_value():
    assert tune_a0() == pytest.approx(14.2365, abs=1.5e-3)


@pytest.mark.parametrize("n, kappa", [(5, 1.0), (2, 1.0), (9, 0.4)])
def test_tuned_a0_puts_the_symmetric_mode_at_twice_the_antisymmetric_one(n, kappa):
    # above the crossing the lowest mode is sin(2 pi xi) (omega = 4 pi^2): target 8 pi^2
    assert tune_a0(n=n, kappa=kappa) == pytest.approx(_secular_a0(n, kappa, 8 * np.pi**2), rel=1e-11)


def test_two_mode_model_has_the_elementary_closed_form():
    # n = 2: pi^4 + kappa d_1^2 = (8 pi^2)^2 with d_1 = -16 sqrt(2) a0 / pi
    assert tune_a0(n=2) == pytest.approx(np.sqrt(63 * np.pi**6 / 512), rel=1e-12)


def test_lower_branch_puts_the_symmetric_mode_at_half_the_antisymmetric_one():
    a0 = tune_a0(bracket=(0.0, crossing_a0(5, 1.0)))
    assert a0 == pytest.approx(_secular_a0(5, 1.0, 2 * np.pi**2), rel=1e-11)
    assert abs(_ratio(5, 1.0, a0) - 2.0) < 1e-10


def test_a0_scales_with_one_over_sqrt_kappa():
    assert tune_a0(kappa=4.0) == pytest.approx(tune_a0(kappa=1.0) / 2, rel=1e-11)


def test_crossing_a0_makes_the_two_lowest_frequencies_equal():
    omega = linear_frequencies(5, 1.0, crossing_a0(5, 1.0))
    assert omega[1] - omega[0] < 1e-9 * omega[0]
    assert omega[0] == pytest.approx(4 * np.pi**2, rel=1e-12)


def test_other_ratios_are_met_exactly():
    a0 = tune_a0(ratio=1.5)
    assert abs(_ratio(5, 1.0, a0) - 1.5) < 1e-10


def test_unreachable_ratio_raises_with_the_ratios_at_the_bracket_ends():
    # on the upper branch the ratio stays below 9/4
    with pytest.raises(ProblemSpecError, match="ratio is 1 at a0"):
        tune_a0(ratio=2.3)


def test_bracket_without_a_root_raises():
    with pytest.raises(ProblemSpecError, match="bracket"):
        tune_a0(bracket=(20.0, 30.0))


@pytest.mark.parametrize(
    "kwargs, named",
    [
        ({"ratio": 1.0}, "ratio"),
        ({"kappa": -1.0}, "kappa"),
        ({"n": 1}, "n"),
        ({"bracket": (5.0, 2.0)}, "bracket"),
        ({"bracket": (-1.0, 2.0)}, "bracket"),
    ],
)
def test_bad_request_raises_problem_spec_error_naming_it(kwargs, named):
    with pytest.raises(ProblemSpecError, match=f"`{named}`"):
        tune_a0(**kwargs)


def test_bracket_that_is_not_a_pair_raises():
    with pytest.raises(ProblemSpecError, match="`bracket`"):
        tune_a0(bracket=(1.0, 2.0, 3.0))


def test_crossing_a0_rejects_a_model_without_the_antisymmetric_mode():
    with pytest.raises(ProblemSpecError, match="`n`"):
        crossing_a0(1, 1.0)
