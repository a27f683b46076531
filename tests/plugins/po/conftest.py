"""Vector fields with closed-form periodic orbits, shared by the po tests."""

import numpy as np
import pytest

from contcore_model.vector_field import VectorField


def _stuart_landau(x, p):
    mu, omega, beta, lam = p
    r2 = x[0] ** 2 + x[1] ** 2
    return np.array([
        mu * x[0] - omega * x[1] - r2 * (x[0] - beta * x[1]),
        omega * x[0] + mu * x[1] - r2 * (beta * x[0] + x[1]),
        -lam * x[2] + 0.0 * x[0],
    ])


def _stuart_landau_dfdx(x, p):
    mu, omega, beta, lam = p
    a, b = x[0], x[1]
    r2 = a * a + b * b
    zero = np.zeros_like(a)
    return np.array([
        [mu - r2 - 2 * a * (a - beta * b), -omega + beta * r2 - 2 * b * (a - beta * b), zero],
        [omega - beta * r2 - 2 * a * (beta * a + b), mu - r2 - 2 * b * (beta * a + b), zero],
        [zero, zero, zero - lam],
    ])


def stuart_landau() -> VectorField:
    """``z' = (mu + i omega) z - (1 + i beta) |z|^2 z`` plus a decoupled ``w' = -lam w``.

    Cycle ``|z| = sqrt(mu)``, ``w = 0``, period ``T = 2 pi / (omega - beta mu)``; nontrivial
    Floquet multipliers ``exp(-2 mu T)`` (radial) and ``exp(-lam T)``.  With ``omega = 1,
    beta = 0`` it is the Hopf normal form (period ``2 pi``).
    """
    return VectorField(dim=3, parameters=("mu", "omega", "beta", "lam"), f=_stuart_landau,
                       dfdx=_stuart_landau_dfdx, name="Stuart-Landau")


def stuart_landau_samples(mu, omega, beta, m=64):
    """One period of the exact cycle: times ``t`` and states ``x`` (3, m)."""
    period = 2 * np.pi / (omega - beta * mu)
    t = np.linspace(0.0, period, m)
    phase = 2 * np.pi * t / period
    return t, np.sqrt(mu) * np.array([np.cos(phase), np.sin(phase), 0.0 * phase])


@pytest.fixture(scope="session")
def sl_field():
    """The Stuart-Landau field (see :func:`stuart_landau`)."""
    return stuart_landau()


@pytest.fixture(scope="session")
def sl_samples():
    """:func:`stuart_landau_samples`, for building start orbits."""
    return stuart_landau_samples
