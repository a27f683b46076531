"""Systems shared by the SSM plugin tests (built here: plugins are tested without problem packages)."""

import numpy as np
import pytest

from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor


def make_two_dof(c1=0.005, c2=0.01, b1=1.0, b2=1.0, f1=1.0, f2=0.0, eps=0.01):
    """Paper eq. (system1): x1'' + c1 x1' + x1 + b1 x1 x2 = eps f1 cos, x2'' + c2 x2' + 4 x2 + b2 x1^2 = eps f2 cos."""
    quadratic = PolynomialTensor(n=2, rows=[0, 1], cols=[[0, 1], [0, 0]], values=[b1, b2])
    return MechanicalSystem(
        M=np.eye(2), C=np.diag([c1, c2]), K=np.diag([1.0, 4.0]), nonlinearity=(quadratic,),
        forcing=HarmonicForcing(amplitude_cos=[f1, f2]), eps=eps, outputs={"x1": 0, "x2": 1},
        name="two-dof",
    )


@pytest.fixture(scope="session")
def two_dof():
    return make_two_dof()


@pytest.fixture(scope="session")
def two_dof_roms(two_dof):
    from contcore_ssm import reduce

    return {q: reduce(two_dof, master=(0, 1), order=q, resonance=(1, 2)) for q in (3, 5, 7)}


@pytest.fixture(scope="session")
def two_dof_factory():
    """``make_two_dof`` for tests that need other parameter values."""
    return make_two_dof
