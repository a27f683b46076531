"""Small problems with closed-form solution curves, shared by the kernel tests."""

import numpy as np
import pytest

from contcore.problem import ProblemBuilder


def fold_problem(x0=1.0, with_test=True, test=None):
    """``p - x^2 = 0`` with the SN test function ``test(v, data)`` (default ``x``, zero at the
    fold ``p = 0``)."""
    b = ProblemBuilder("fold")
    ix = b.add_unknowns("x", [x0])
    ip = b.add_unknowns("p", [x0 * x0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    b.add_parameters(["p"], ip)
    if with_test:
        b.add_test("t", test or (lambda v, d: [v[0]]), ix, events=["SN"])
    return b.build()


def circle_problem():
    """The isola ``x^2 + p^2 = 1``."""
    b = ProblemBuilder("circle")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[0] ** 2 + v[1] ** 2 - 1.0], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    return b.build()


@pytest.fixture
def fold():
    return fold_problem()


@pytest.fixture
def make_fold():
    """:func:`fold_problem` itself, for tests that choose the start or the test function."""
    return fold_problem


@pytest.fixture
def circle():
    return circle_problem()
