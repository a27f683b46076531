"""CSC assembly on a cached triplet pattern equals scipy's COO conversion."""

import numpy as np
import scipy.sparse as sp

from contcore.assembly import CscAssembly


def _triplets(seed, n=400):
    rng = np.random.default_rng(seed)
    return rng.integers(0, 30, n), rng.integers(0, 20, n), rng.standard_normal(n)  # with duplicates


def test_repeated_pattern_with_new_values_equals_coo_conversion():
    rows, cols, vals = _triplets(0)
    assembly = CscAssembly()
    for scale in (1.0, -2.5, 0.0):
        got = assembly.csc(rows, cols, scale * vals, (30, 20))
        expected = sp.csc_matrix((scale * vals, (rows, cols)), shape=(30, 20))
        # duplicates may be summed in another order: equal to rounding
        assert got.nnz == expected.nnz and np.allclose(got.toarray(), expected.toarray(), rtol=1e-15, atol=1e-15)


def test_pattern_without_duplicates_is_bit_identical():
    rng = np.random.default_rng(2)
    flat = rng.choice(600, size=200, replace=False)
    rows, cols, vals = flat // 20, flat % 20, rng.standard_normal(200)
    got = CscAssembly().csc(rows, cols, vals, (30, 20))
    expected = sp.csc_matrix((vals, (rows, cols)), shape=(30, 20))
    assert np.array_equal(got.indices, expected.indices) and np.array_equal(got.data, expected.data)


def test_changed_pattern_is_rebuilt():
    assembly = CscAssembly()
    assembly.csc(*_triplets(0), (30, 20))
    rows, cols, vals = _triplets(1)
    got = assembly.csc(rows, cols, vals, (30, 20))
    expected = sp.csc_matrix((vals, (rows, cols)), shape=(30, 20)).toarray()
    assert np.allclose(got.toarray(), expected, rtol=1e-15, atol=1e-15)
