"""Element matrices in global axes and the assembled linear model (spec shell_fe.md, Sects. 7-12)."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from contcore.errors import ProblemSpecError
from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.fe_model import ShellFEModel, global_element_matrices, local_stiffness, supported_translations
from contcore_shell.mesh import cylindrical_panel

REFERENCE_OMEGA = [149.2239, 298.7812, 339.7355, 353.5618, 426.1677, 485.6313, 555.7873, 602.9003]


def _rigid_motions(positions):
    """Six global rigid motions (6, 18) of a facet with node positions (3, 3)."""
    motions = []
    for axis in np.eye(3):
        motions.append(np.concatenate([np.r_[axis, 0, 0, 0]] * 3))
    for axis in np.eye(3):
        motions.append(np.concatenate([np.r_[np.cross(axis, p), axis] for p in positions]))
    return np.array(motions)


def test_local_stiffness_has_exactly_six_zero_modes(spatial_facets, section):
    k = local_stiffness(FacetGeometry.from_nodes(spatial_facets), section)
    lam = np.linalg.eigvalsh(k)
    small = np.abs(lam) < 1e-8 * lam[:, -1:]
    assert np.all(small.sum(axis=1) == 6)


def test_global_rigid_motions_are_zero_energy(spatial_facets, section):
    k, _ = global_element_matrices(FacetGeometry.from_nodes(spatial_facets), section)
    for e, positions in enumerate(spatial_facets):
        for motion in _rigid_motions(positions):
            assert np.linalg.norm(k[e] @ motion) <= 1e-12 * np.linalg.norm(k[e]) * np.linalg.norm(motion)


def test_element_matrices_are_symmetric(spatial_facets, section):
    k, m = global_element_matrices(FacetGeometry.from_nodes(spatial_facets), section)
    assert np.allclose(k, np.swapaxes(k, 1, 2), rtol=0, atol=1e-12 * np.abs(k).max())
    assert np.allclose(m, np.swapaxes(m, 1, 2), rtol=0, atol=1e-15 * np.abs(m).max())


def test_cyclic_node_order_leaves_global_stiffness_unchanged(spatial_facets, section):
    k, _ = global_element_matrices(FacetGeometry.from_nodes(spatial_facets), section)
    k_rolled, _ = global_element_matrices(FacetGeometry.from_nodes(np.roll(spatial_facets, -1, axis=1)), section)
    perm = np.roll(np.arange(18), -6)  # rolled element DOF a is original DOF perm[a]
    assert np.allclose(k_rolled, k[:, perm][:, :, perm], rtol=0, atol=1e-12 * np.abs(k).max())


def test_paper_model_sizes_and_outputs(paper_model):
    assert paper_model.n == 1320 and paper_model.numbering.size == 1386
    assert paper_model.free_index(170, 2) == 989 and paper_model.free_index(115, 2) == 659


def test_constrained_dof_has_no_free_index(paper_model):
    with pytest.raises(ProblemSpecError, match="constrained"):
        paper_model.free_index(0, 1)


def test_assembled_matrices_are_symmetric_and_mass_is_block_diagonal(paper_model):
    k, m = paper_model.stiffness, paper_model.mass
    assert abs(k - k.T).max() <= 1e-12 * abs(k).max()
    assert abs(m - m.T).max() <= 1e-15 * abs(m).max()
    assert m.nnz == 3956


def test_natural_frequencies_match_the_reference_model(paper_model):
    omega, _ = paper_model.natural_modes(8)
    assert np.allclose(omega, REFERENCE_OMEGA, rtol=1e-6)


def test_first_two_frequencies_match_the_paper(paper_model):
    omega, _ = paper_model.natural_modes(2)
    assert omega[0] == pytest.approx(149.22, rel=5e-4) and omega[1] == pytest.approx(298.78, rel=5e-4)


def test_mode_shapes_match_the_reference(mode_pair):
    _, phi1, phi2 = mode_pair
    assert phi1[989] == pytest.approx(0.184826, rel=1e-5) and abs(phi1[659]) < 1e-4
    assert phi2[659] == pytest.approx(0.256674, rel=1e-5) and phi2[989] == pytest.approx(-0.008929, rel=1e-3)


def test_linear_static_deflection_under_the_point_load(paper_model):
    load = np.zeros(paper_model.n)
    load[989] = 100.0
    u = spla.spsolve(paper_model.stiffness.tocsc(), load)
    assert u[989] == pytest.approx(2.15255e-4, rel=1e-5) and u[659] == pytest.approx(2.4675e-6, rel=1e-4)


def test_free_panel_has_exactly_six_rigid_body_modes(free_free_model):
    lam = spla.eigsh(free_free_model.stiffness.tocsc(), k=8, M=free_free_model.mass.tocsc(), sigma=-10.0,
                     which="LM", return_eigenvectors=False)
    lam = np.sort(lam)
    assert np.all(np.abs(lam[:6]) < 1e-5) and lam[6] == pytest.approx(6935.4, rel=1e-5)


def test_rigid_translation_masses(free_free_model):
    m = free_free_model.mass
    masses = [np.ones(231) @ m[axis::6][:, axis::6] @ np.ones(231) for axis in range(3)]
    assert np.allclose(masses, [54.1332, 54.7230, 54.0618], rtol=2e-6)


def test_supports_remove_three_translations_of_22_nodes():
    mesh = cylindrical_panel()
    dofs = supported_translations(mesh)
    assert dofs.size == 66 and set(dofs % 6) == {0, 1, 2}


@pytest.mark.parametrize("nd, omega_1", [(4, 149.276), (6, 149.238), (8, 149.228)])
def test_coarse_mesh_frequencies_match_the_convergence_table(nd, omega_1, section):
    mesh = cylindrical_panel(n_width=nd, n_length=2 * nd)
    model = ShellFEModel.build(mesh, section, supported_translations(mesh))
    omega, _ = model.natural_modes(1)
    assert omega[0] == pytest.approx(omega_1, abs=6e-4)


def test_first_frequency_decreases_monotonically_under_refinement(section):
    omegas = []
    for nd in (2, 4, 6, 8, 10, 12):
        mesh = cylindrical_panel(n_width=nd, n_length=2 * nd)
        omegas.append(ShellFEModel.build(mesh, section, supported_translations(mesh)).natural_modes(1)[0][0])
    assert np.all(np.diff(omegas) < 0)


@pytest.mark.parametrize(
    "nd, expected",
    [(12, (149.221, 298.534, 341.258)), (16, (149.218, 298.288, 342.773)), (20, (149.217, 298.173, 343.475))],
)
def test_fine_mesh_frequencies_match_the_convergence_table(nd, expected, section):
    mesh = cylindrical_panel(n_width=nd, n_length=2 * nd)
    omega, _ = ShellFEModel.build(mesh, section, supported_translations(mesh)).natural_modes(3)
    assert np.allclose(omega, expected, rtol=0, atol=6e-4)


def test_rigidly_shifted_mesh_has_the_same_frequencies(paper_model, section):
    mesh = cylindrical_panel()
    shifted = type(mesh)(nodes=mesh.nodes + [3.0, -7.0, 5.0], triangles=mesh.triangles,
                         supported_nodes=mesh.supported_nodes)
    omega, _ = ShellFEModel.build(shifted, section, supported_translations(shifted)).natural_modes(5)
    assert np.allclose(omega, paper_model.natural_modes(5)[0], rtol=1e-10)


def test_natural_modes_are_the_same_bit_for_bit_on_every_call(paper_model):
    # ARPACK's own random start changed them at 1e-11 from call to call and process to process,
    # so two runs of one command stored different models
    first, second = paper_model.natural_modes(4), paper_model.natural_modes(4)
    assert np.array_equal(first[0], second[0]) and np.array_equal(first[1], second[1])
