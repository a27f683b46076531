"""Gauss-Legendre nodes and Lagrange matrices against closed forms."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_po.collocation.basis import CollocationBasis, highest_derivative


@pytest.mark.parametrize("ncol", [1, 2, 3, 4, 6])
def test_nodes_are_roots_of_shifted_legendre(ncol):
    basis = CollocationBasis(ncol)
    legendre = np.polynomial.legendre.Legendre.basis(ncol, domain=[0, 1])
    assert np.max(np.abs(legendre(basis.nodes))) < 1e-12


@pytest.mark.parametrize("ncol", [1, 2, 3, 4, 6])
def test_quadrature_exact_to_degree_2ncol_minus_1(ncol):
    basis = CollocationBasis(ncol)
    for degree in range(2 * ncol):
        exact = 1.0 / (degree + 1)
        assert abs(basis.weights @ basis.nodes**degree - exact) < 1e-14


@pytest.mark.parametrize("ncol", [2, 3, 4, 5])
def test_lagrange_matrices_reproduce_polynomials_of_degree_ncol(ncol):
    basis = CollocationBasis(ncol)
    coeffs = np.random.default_rng(ncol).standard_normal(ncol + 1)
    poly = np.polynomial.Polynomial(coeffs)
    at_base = poly(basis.base)
    assert np.max(np.abs(basis.values @ at_base - poly(basis.nodes))) < 1e-12
    assert np.max(np.abs(basis.derivatives @ at_base - poly.deriv()(basis.nodes))) < 1e-10
    top = highest_derivative(basis.base) @ at_base
    assert abs(top - poly.deriv(ncol)(0.0)) < 1e-8 * max(1.0, abs(top))
    assert basis.highest @ at_base == top  # the basis keeps the same constants


def test_rejects_bad_ncol():
    with pytest.raises(ProblemSpecError, match="ncol"):
        CollocationBasis(0)
