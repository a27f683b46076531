"""The full first-order system as a forced VectorField."""

import numpy as np
import pytest
import scipy.sparse as sp

from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor


def _fd(fun, y, h=1e-7):
    cols = []
    for j in range(y.size):
        e = np.zeros_like(y)
        e[j] = h
        cols.append((fun(y + e) - fun(y - e)) / (2 * h))
    return np.stack(cols, axis=1)


def _system(sparse: bool, lumped: bool):
    rng = np.random.default_rng(7)
    n = 4
    M = np.diag(1 + rng.random(n)) if lumped else np.eye(n) + 0.1 * (np.eye(n, k=1) + np.eye(n, k=-1))
    K = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    C = 0.01 * np.eye(n)
    cubic = PolynomialTensor(n=n, rows=[0, 2, 3], cols=[[0, 0, 1], [2, 5, 5], [7, 3, 3]], values=[1.0, -0.5, 0.3])
    quad = PolynomialTensor(n=n, rows=[1, 1], cols=[[0, 1], [4, 6]], values=[0.7, 0.2])
    mats = [sp.csr_array(a) for a in (M, C, K)] if sparse else [M, C, K]
    return MechanicalSystem(
        M=mats[0], C=mats[1], K=mats[2], nonlinearity=(quad, cubic),
        forcing=HarmonicForcing(amplitude_cos=[1.0, 0, 0, 0.5], amplitude_sin=[0, 0.2, 0, 0]), eps=0.1,
    )


def test_rhs_matches_the_equations_of_motion():
    quadratic = PolynomialTensor(n=2, rows=[0, 1], cols=[[0, 1], [0, 0]], values=[1.0, 1.0])
    two_dof = MechanicalSystem(  # paper eq. (system1)
        M=np.eye(2), C=np.diag([0.005, 0.01]), K=np.diag([1.0, 4.0]), nonlinearity=(quadratic,),
        forcing=HarmonicForcing(amplitude_cos=[1.0, 0.0]), eps=0.01,
    )
    field = two_dof.first_order_field()
    z = np.array([0.1, -0.2, 0.3, 0.05])
    t, Omega, eps = 0.7, 1.1, 0.02
    x1, x2, v1, v2 = z
    expected = [v1, v2, eps * np.cos(Omega * t) - 0.005 * v1 - x1 - x1 * x2, -0.01 * v2 - 4 * x2 - x1**2]
    np.testing.assert_allclose(field.rhs(z, [Omega, eps], t), expected, rtol=1e-14)
    assert field.parameters == ("Omega", "eps") and field.period_parameter == "Omega"


@pytest.mark.parametrize("sparse, lumped", [(False, False), (True, True), (True, False)])
def test_jacobians_match_finite_differences(sparse, lumped):
    field = _system(sparse, lumped).first_order_field()
    z = np.random.default_rng(8).normal(size=8) * 0.3
    p, t = np.array([1.3, 0.1]), 0.4
    J = field.jacobian_x(z, p, t)
    J = J.toarray() if sp.issparse(J) else J
    np.testing.assert_allclose(J, _fd(lambda y: field.rhs(y, p, t), z), rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(field.jacobian_p(z, p, t), _fd(lambda q: field.rhs(z, q, t), p), rtol=1e-6, atol=1e-8)


def test_sparse_and_dense_storage_give_the_same_field():
    dense, sparse = _system(False, False).first_order_field(), _system(True, False).first_order_field()
    Z = np.random.default_rng(9).normal(size=(8, 5))
    P = np.array([[1.0, 1.1, 1.2, 1.3, 1.4], [0.1] * 5])
    T = np.linspace(0, 1, 5)
    np.testing.assert_allclose(sparse.rhs(Z, P, T), dense.rhs(Z, P, T), rtol=1e-12)
    Jd = dense.jacobian_x(Z, P, T)
    for k, Js in enumerate(sparse.jacobian_x(Z, P, T)):
        np.testing.assert_allclose(Js.toarray() if sp.issparse(Js) else Js, Jd[:, :, k], rtol=1e-12, atol=1e-14)
