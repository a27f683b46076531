"""Composition of the polynomial nonlinearity with the parametrisation."""

import itertools

import numpy as np

from contcore_model import MechanicalSystem, PolynomialTensor
from contcore_ssm.composition import NonlinearComposition
from contcore_ssm.multi_index import MonomialBasis


def _random_system(rng, n=3):
    terms = []
    for degree, nnz in ((2, 7), (3, 9), (4, 4)):
        terms.append(PolynomialTensor(
            n=n, rows=rng.integers(0, n, nnz), cols=rng.integers(0, 2 * n, (nnz, degree)),
            values=rng.normal(size=nnz),
        ))
    eye = np.eye(n)
    return MechanicalSystem(M=eye, C=0.1 * eye, K=eye, nonlinearity=tuple(terms))


def _naive_coefficient(system, basis, W, m):
    """Independent reference: explicit sum over ordered splittings alpha_1 + ... + alpha_d = m."""
    out = np.zeros(system.n, dtype=complex)
    for tensor in system.nonlinearity:
        d = tensor.degree
        low = [c for c in range(basis.size) if basis.orders[c] <= sum(m) - d + 1]
        for split in itertools.product(low, repeat=d):
            if tuple(basis.indices[list(split)].sum(axis=0)) != tuple(m):
                continue
            prod = tensor.values.astype(complex)
            for a, c in enumerate(split):
                prod = prod * W[tensor.cols[:, a], c]
            np.add.at(out, tensor.rows, prod)
    return out


def test_composition_matches_naive_sum_including_velocity_terms():
    rng = np.random.default_rng(4)
    system = _random_system(rng)
    basis = MonomialBasis(4, 4)
    W = rng.normal(size=(6, basis.size)) + 1j * rng.normal(size=(6, basis.size))
    comp = NonlinearComposition(system, basis)
    for k in (2, 3, 4):
        targets = basis.of_order(k)
        fast = comp.coefficients(W, k, targets)
        for t, col in enumerate(targets[::3]):
            ref = _naive_coefficient(system, basis, W, basis.indices[col])
            np.testing.assert_allclose(fast[:, 3 * t], ref, rtol=1e-12, atol=1e-12)
