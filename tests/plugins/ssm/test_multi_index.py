"""Multi-index bookkeeping: counts, conjugation, truncated products."""

import numpy as np
import pytest

from contcore_ssm.multi_index import MonomialBasis, conjugate_multi_index
from contcore_ssm.composition import _chunked_product, _pairs


@pytest.mark.parametrize(
    "order, solved, total", [(2, 6, 10), (3, 10, 20), (4, 19, 35), (5, 28, 56), (6, 44, 84), (7, 60, 120)]
)
def test_conjugate_centre_counts_match_spec_table(order, solved, total):
    basis = MonomialBasis(4, 7)
    assert basis.of_order(order).size == total
    assert basis.representatives(order).size == solved


def test_conjugate_of_monomial_is_complex_conjugate_on_real_ssm():
    basis = MonomialBasis(4, 4)
    rng = np.random.default_rng(1)
    q = rng.normal(size=2) + 1j * rng.normal(size=2)
    p = np.array([q[0], np.conj(q[0]), q[1], np.conj(q[1])])
    values = basis.evaluate(p)
    np.testing.assert_allclose(values[basis.conjugate], np.conj(values), rtol=1e-14)
    assert tuple(conjugate_multi_index(np.array([2, 1, 0, 3]))) == (1, 2, 3, 0)


def test_truncated_product_equals_product_of_polynomials():
    basis = MonomialBasis(4, 5)
    rng = np.random.default_rng(2)
    P = np.where(basis.orders <= 3, rng.normal(size=(3, basis.size)), 0)
    Q = np.where(basis.orders <= 2, rng.normal(size=(3, basis.size)), 0)
    targets = basis.of_order(4)
    left, right, dest = _pairs(basis, targets, 1, 3)
    prod = _chunked_product(P, np.arange(3), Q, np.arange(3), left, right, dest, targets.size)
    # the order-4 part of P(p) Q(p), isolated by scaling p -> s p and fitting in s
    p = rng.normal(size=4) + 1j * rng.normal(size=4)
    s = np.linspace(0.2, 1.0, 9)
    full = np.array([(P @ basis.evaluate(si * p)) * (Q @ basis.evaluate(si * p)) for si in s])  # (9, 3)
    vander = np.vander(s, 6, increasing=True)  # degrees 0..5 of the product
    coef = np.linalg.lstsq(vander, full, rcond=None)[0]
    np.testing.assert_allclose(prod @ basis.evaluate(p)[targets], coef[4], rtol=1e-8)


def test_derivatives_of_monomials_match_finite_differences():
    basis = MonomialBasis(4, 4)
    rng = np.random.default_rng(3)
    p = rng.normal(size=4) + 1j * rng.normal(size=4)
    d = basis.evaluate_derivatives(p)
    h = 1e-7
    for a in range(4):
        e = np.zeros(4)
        e[a] = h
        fd = (basis.evaluate(p + e) - basis.evaluate(p - e)) / (2 * h)
        np.testing.assert_allclose(d[a], fd, rtol=1e-6, atol=1e-9)
