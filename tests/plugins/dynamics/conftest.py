"""Small mechanical systems with closed-form responses, shared by the dynamics tests
(through the ``chains`` fixture: test modules are imported in importlib mode)."""

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg as sl

from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor

MASS = np.diag([1.0, 2.0, 1.5])
STIFFNESS = np.array([[3.0, -1.0, 0.0], [-1.0, 2.5, -1.5], [0.0, -1.5, 1.5]])
RAYLEIGH = (0.02, 0.01)
LOAD = np.array([1.0, 0.0, 0.5])


def linear_chain(eps=0.1):
    """Three masses, Rayleigh damping ``C = 0.02 M + 0.01 K``: exactly modally decoupled."""
    a, b = RAYLEIGH
    return MechanicalSystem(M=MASS, C=a * MASS + b * STIFFNESS, K=STIFFNESS,
                            forcing=HarmonicForcing(amplitude_cos=LOAD), eps=eps, name="linear chain")


def nonlinear_chain(eps=0.5):
    """The chain with quadratic and cubic terms, one of them velocity dependent."""
    quad = PolynomialTensor(n=3, rows=[0, 1], cols=[[0, 1], [0, 0]], values=[0.5, 0.3])
    cub = PolynomialTensor(n=3, rows=[2, 0], cols=[[2, 2, 2], [0, 0, 3]], values=[1.0, 0.2])
    base = linear_chain(eps)
    return MechanicalSystem(M=base.M, C=base.C, K=base.K, nonlinearity=(quad, cub),
                            forcing=base.forcing, eps=eps, name="nonlinear chain")


def exact_linear_chain(t, x0, v0, Omega, eps=0.1):
    r"""Closed-form response of :func:`linear_chain` by modal superposition.

    Each mode obeys ``q'' + 2 zeta w q' + w^2 q = phi^T eps f cos(Omega t)``: the steady part
    ``Re(Q e^{i Omega t})`` with ``Q = F / (w^2 - Omega^2 + 2 i zeta w Omega)`` plus the free
    damped oscillation matching the initial conditions.
    """
    a, b = RAYLEIGH
    w2, phi = sl.eigh(STIFFNESS, MASS)
    w = np.sqrt(w2)
    zeta = (a / w + b * w) / 2
    q0, qd0 = phi.T @ MASS @ x0, phi.T @ MASS @ v0
    amp = (phi.T @ (eps * LOAD)) / (w2 - Omega**2 + 2j * zeta * w * Omega)
    wd = w * np.sqrt(1 - zeta**2)
    c_cos = q0 - amp.real
    c_sin = (qd0 - (1j * Omega * amp).real + zeta * w * c_cos) / wd
    t = np.atleast_1d(t)[None, :]
    free = np.exp(-zeta[:, None] * w[:, None] * t) * (
        c_cos[:, None] * np.cos(wd[:, None] * t) + c_sin[:, None] * np.sin(wd[:, None] * t)
    )
    forced = (amp[:, None] * np.exp(1j * Omega * t)).real
    return phi @ (free + forced)


def steady_linear_chain(Omega, eps=0.1):
    """``(x(0), x'(0))`` of the periodic steady state of :func:`linear_chain`."""
    w2, phi = sl.eigh(STIFFNESS, MASS)
    a, b = RAYLEIGH
    cdamp = a * MASS + b * STIFFNESS
    amp = np.linalg.solve(STIFFNESS - Omega**2 * MASS + 1j * Omega * cdamp, eps * LOAD)
    return amp.real, (1j * Omega * amp).real


@pytest.fixture(scope="session")
def chains():
    """The three-mass chains and their closed-form responses."""
    return SimpleNamespace(linear=linear_chain, nonlinear=nonlinear_chain,
                           exact=exact_linear_chain, steady=steady_linear_chain)
