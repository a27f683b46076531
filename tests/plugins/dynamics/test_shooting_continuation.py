"""The two-dof full system's FRC by shooting and the kernel, against forced collocation."""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_dynamics import OdeShooting, first_order_field
from contcore_dynamics.shooting_continuation import shooting_problem
from contcore_oscillators.two_dof import two_dof
from contcore_po import forced_periodic_orbit

pytestmark = pytest.mark.slow  # ~150 periods with variational equations: minutes on 2 cores

EPS = 0.01


def linear_start(omega):
    amplitude = EPS / (1 - omega**2)
    return np.array([amplitude, 0.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def field():
    return first_order_field(two_dof(eps=EPS))


@pytest.fixture(scope="module")
def shooting_frc(field):
    residual = OdeShooting(field=field, p=[1.1, EPS])
    problem = shooting_problem(residual, linear_start(1.1), 1.1, EPS)
    return continuation(problem, ("Omega",), bounds={"Omega": (0.95, 1.1)},
                        settings=Settings(h0=0.01, hmax=0.1, directions=(-1,), max_steps=500))


@pytest.fixture(scope="module")
def collocation_frc(field):
    t = np.arange(64) * 2 * np.pi / 1.1 / 64
    a = EPS / (1 - 1.1**2)
    samples = np.array([a * np.cos(1.1 * t), 0 * t, -a * 1.1 * np.sin(1.1 * t), 0 * t])
    problem = forced_periodic_orbit(field, samples, [1.1, EPS], ntst=40, ncol=4)
    return continuation(problem, ("Omega",), bounds={"Omega": (0.95, 1.1)},
                        settings=Settings(h0=0.01, hmax=0.5, directions=(-1,), max_steps=3000))


@pytest.mark.parametrize("kind", ["SN", "NS"])
def test_shooting_and_collocation_find_the_same_points(shooting_frc, collocation_frc, kind):
    a = sorted(p.params["Omega"] for p in shooting_frc.special(kind))
    b = sorted(p.params["Omega"] for p in collocation_frc.special(kind))
    assert len(a) == len(b) == 2
    np.testing.assert_allclose(a, b, rtol=1e-7)


def test_orbits_are_unstable_between_the_neimark_sacker_points(shooting_frc):
    ns = sorted(p.index for p in shooting_frc.special("NS"))
    n = shooting_frc.columns["n_unstable"]
    assert np.all(n[ns[0] + 1 : ns[1]] == 2)
