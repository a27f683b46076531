"""Scatter, gather and fixed-pattern sparse assembly against a plain COO reference."""

import numpy as np
import pytest
import scipy.sparse as sp

from contcore.errors import ProblemSpecError
from contcore_shell.assembly import ElementAssembler, element_global_dofs, free_dof_numbering
from contcore_shell.mesh import cylindrical_panel


@pytest.fixture(scope="module")
def setup():
    mesh = cylindrical_panel(n_width=2, n_length=3)
    constrained = np.array([0, 1, 2, 7, 20, 50])
    numbering = free_dof_numbering(mesh.n_nodes, constrained)
    dofs = element_global_dofs(mesh.triangles)
    return mesh, constrained, numbering, dofs, ElementAssembler.from_numbering(dofs, numbering)


def test_free_numbering_keeps_ascending_order(setup):
    mesh, constrained, numbering, _, _ = setup
    free = np.setdiff1d(np.arange(6 * mesh.n_nodes), constrained)
    assert np.array_equal(numbering[free], np.arange(free.size)) and np.all(numbering[constrained] == -1)


def test_matrix_equals_coo_assembly_with_rows_and_columns_deleted(setup):
    mesh, constrained, _, dofs, assembler = setup
    blocks = np.random.default_rng(0).standard_normal((mesh.n_elements, 18, 18))
    rows = np.repeat(dofs[:, :, None], 18, axis=2).ravel()
    cols = np.repeat(dofs[:, None, :], 18, axis=1).ravel()
    full = sp.coo_array((blocks.ravel(), (rows, cols)), shape=(6 * mesh.n_nodes,) * 2).toarray()
    free = np.setdiff1d(np.arange(6 * mesh.n_nodes), constrained)
    assert np.allclose(assembler.matrix(blocks).toarray(), full[np.ix_(free, free)], rtol=1e-14, atol=1e-14)


def test_scatter_is_the_adjoint_of_gather(setup):
    mesh, _, _, _, assembler = setup
    rng = np.random.default_rng(1)
    x = rng.standard_normal((assembler.n, 2))
    v = rng.standard_normal((mesh.n_elements, 18, 2))
    lhs = np.sum(assembler.scatter(v) * x, axis=0)
    rhs = np.einsum("eim,eim->m", v, assembler.gather(x))
    assert np.allclose(lhs, rhs, rtol=1e-13)


def test_gather_is_zero_on_constrained_dofs(setup):
    _, _, _, _, assembler = setup
    xe = assembler.gather(np.ones((assembler.n, 1)))
    assert np.array_equal(xe[..., 0] == 0, assembler.element_dofs < 0)


def test_out_of_range_constraint_is_rejected():
    with pytest.raises(ProblemSpecError, match="constrained"):
        free_dof_numbering(3, np.array([18]))
