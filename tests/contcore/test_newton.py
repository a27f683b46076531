"""Signs of permutations (the determinant signs of LU factorisations are built from them)."""

import itertools

import numpy as np
import pytest

from contcore.newton import permutation_sign


@pytest.mark.parametrize("n", [0, 1, 2, 3, 4, 5])
def test_permutation_sign_is_the_determinant_of_the_permutation_matrix(n):
    for perm in itertools.permutations(range(n)):
        matrix = np.eye(n)[list(perm)] if n else np.eye(0)
        assert permutation_sign(np.array(perm, dtype=np.int64)) == round(np.linalg.det(matrix))


def test_permutation_sign_of_long_cycles_and_products():
    rng = np.random.default_rng(5)
    for n in (1024, 1025, 1777):
        cycle = np.roll(np.arange(n), 1)  # one n-cycle: n - 1 transpositions
        assert permutation_sign(cycle) == (-1) ** (n - 1)
        p, q = rng.permutation(n), rng.permutation(n)
        # the sign is a homomorphism: sign(p o q) = sign(p) sign(q)
        assert permutation_sign(p[q]) == permutation_sign(p) * permutation_sign(q)
