"""Small mechanical systems with closed-form harmonic-balance checks, shared by the hb tests."""

import numpy as np

from contcore_model.mechanical_system import HarmonicForcing, MechanicalSystem, PolynomialTensor


def duffing(c=0.02, gamma=0.5, force=1.0, eps=0.05) -> MechanicalSystem:
    """``x'' + c x' + x + gamma x^3 = eps F cos(Omega t)``."""
    return MechanicalSystem(
        M=np.eye(1), C=c * np.eye(1), K=np.eye(1),
        nonlinearity=(PolynomialTensor(n=1, rows=[0], cols=[[0, 0, 0]], values=[gamma]),),
        forcing=HarmonicForcing(amplitude_cos=[force]), eps=eps, outputs={"x": 0}, name="duffing")


def velocity_coupled() -> MechanicalSystem:
    """Two DOFs with a quadratic, a cubic and velocity-dependent terms (Jacobian checks)."""
    n = 2
    quadratic = PolynomialTensor(n=n, rows=[0, 1, 1], cols=[[0, 1], [0, 0], [2, 1]], values=[0.7, -0.4, 0.3])
    cubic = PolynomialTensor(n=n, rows=[0, 1], cols=[[0, 0, 2], [1, 3, 3]], values=[0.5, 0.2])
    return MechanicalSystem(
        M=np.diag([1.0, 2.0]), C=np.array([[0.03, 0.01], [0.01, 0.05]]), K=np.array([[1.0, -0.2], [-0.2, 3.0]]),
        nonlinearity=(quadratic, cubic), forcing=HarmonicForcing(amplitude_cos=[1.0, 0.0], amplitude_sin=[0.0, 0.5]),
        eps=0.02, outputs={"x1": 0, "x2": 1}, name="velocity-coupled")
