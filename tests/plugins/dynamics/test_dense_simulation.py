"""The dense-tensor right-hand side equals the general first-order field of the same system."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_beam import beam
from contcore_dynamics import stroboscopic_section
from contcore_dynamics.dense_simulation import DenseFirstOrder
from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor


def chain():
    """Three masses with quadratic and cubic terms, one velocity dependent, sine and cosine load."""
    K = np.array([[3.0, -1.0, 0.0], [-1.0, 2.5, -1.5], [0.0, -1.5, 1.5]])
    M = np.diag([1.0, 2.0, 1.5])
    quad = PolynomialTensor(n=3, rows=[0, 1], cols=[[0, 1], [0, 0]], values=[0.5, 0.3])
    cub = PolynomialTensor(n=3, rows=[2, 0], cols=[[2, 2, 2], [0, 0, 3]], values=[1.0, 0.2])
    return MechanicalSystem(M=M, C=0.02 * M + 0.01 * K, K=K, nonlinearity=(quad, cub),
                            forcing=HarmonicForcing(amplitude_cos=[1.0, 0.0, 0.5], amplitude_sin=[0.0, 0.3, 0.0]),
                            eps=0.2, name="chain")


@pytest.mark.parametrize("system", [chain(), beam()], ids=["chain", "beam"])
def test_right_hand_side_matches_the_first_order_field(system):
    field = system.first_order_field()
    fast = DenseFirstOrder(system, 1.7)
    rng = np.random.default_rng(0)
    for _ in range(5):
        z, t = 0.1 * rng.normal(size=2 * system.n), rng.uniform(0, 5)
        reference = field.rhs(z, [1.7, system.eps], t)
        assert np.max(np.abs(fast(t, z) - reference)) <= 1e-13 * np.max(np.abs(reference))


def test_simulation_matches_the_stroboscopic_section():
    system = chain()
    z0 = np.array([0.1, -0.2, 0.05, 0.0, 0.3, 0.1])
    fast = DenseFirstOrder(system, 1.3).simulate(z0, 5, samples_per_period=4, rtol=1e-11, atol=1e-13)
    section = stroboscopic_section(system.first_order_field(), z0, [1.3, system.eps], n_periods=5,
                                   rtol=1e-11, atol=1e-13)
    assert fast.shape == (6, 21)
    n = section.states.shape[1]  # the section starts with z0
    np.testing.assert_allclose(fast[:, ::4][:, :n], section.states, atol=1e-9)


def test_too_large_tensors_are_refused(monkeypatch):
    import contcore_dynamics.dense_simulation as module

    monkeypatch.setattr(module, "MAX_DENSE_ENTRIES", 10)
    with pytest.raises(ProblemSpecError, match="dense entries"):
        DenseFirstOrder(chain(), 1.0)
