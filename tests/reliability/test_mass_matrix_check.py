"""The mass-matrix definiteness check agrees with the eigenvalues (dense and sparse paths)."""

import numpy as np
import pytest
import scipy.sparse as sp

from contcore.errors import ProblemSpecError
from contcore_model import MechanicalSystem


def _random_symmetric(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 40))
    A = sp.random(n, n, density=0.2, random_state=seed).toarray()
    S = A @ A.T + rng.uniform(-0.5, 0.5) * np.eye(n)
    np.fill_diagonal(S, np.abs(np.diag(S)) + 1e-3)  # positive diagonal: only the pivots decide
    return S


def _accepted(M):
    n = M.shape[0]
    try:
        MechanicalSystem(M=M, C=sp.csr_array((n, n)) if sp.issparse(M) else np.zeros((n, n)),
                         K=sp.identity(n, format="csr") if sp.issparse(M) else np.eye(n))
    except ProblemSpecError as exc:
        assert "`M` is singular or not positive definite" in str(exc)
        return False
    return True


@pytest.mark.parametrize("storage", ["dense", "sparse"])
def test_definiteness_check_matches_the_smallest_eigenvalue(storage):
    verdicts, truths = [], []
    for seed in range(60):
        S = _random_symmetric(seed)
        truths.append(np.linalg.eigvalsh(S).min() > 1e-10)
        verdicts.append(_accepted(sp.csr_array(S) if storage == "sparse" else S))
    assert verdicts == truths
    assert 10 < sum(truths) < 50  # both kinds occur


def test_sparse_tridiagonal_mass_is_accepted():
    n = 2000
    M = sp.diags([np.full(n - 1, 1.0), np.full(n, 4.0), np.full(n - 1, 1.0)], [-1, 0, 1], format="csr")
    assert _accepted(M)
