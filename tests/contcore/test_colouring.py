import numpy as np
import scipy.sparse as sp

from contcore.colouring import GroupedDifferences, column_groups


def test_tridiagonal_pattern_needs_three_groups():
    n = 10_000
    pattern = sp.diags([1, 1, 1], [-1, 0, 1], shape=(n, n))
    assert column_groups(pattern).max() + 1 == 3


def test_groups_are_structurally_orthogonal():
    rng = np.random.default_rng(1)
    pattern = sp.random(60, 40, density=0.08, random_state=rng) != 0
    group = column_groups(pattern)
    dense = pattern.toarray()
    for g in np.unique(group):
        assert dense[:, group == g].sum(axis=1).max() <= 1


def test_grouped_differences_match_analytic_jacobian():
    n = 50

    def fun(v):
        out = -2 * v + np.sin(v)
        out[1:] += v[:-1] ** 2
        out[:-1] += np.exp(v[1:] / 10)
        return out

    v = np.linspace(-1, 1, n)
    exact = (np.diag(-2 + np.cos(v)) + np.diag(2 * v[:-1], -1) + np.diag(np.exp(v[1:] / 10) / 10, 1))
    fd = GroupedDifferences(sp.diags([1, 1, 1], [-1, 0, 1], shape=(n, n)))
    jac = fd(fun, v, fun(v)).toarray()
    assert fd.n_groups == 3
    np.testing.assert_allclose(jac, exact, atol=1e-6)
