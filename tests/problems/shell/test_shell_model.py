"""The paper's shell as a MechanicalSystem: wiring, damping, outputs (spec shell_fe.md, Sects. 3, 10)."""

import attrs
import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_shell.shell_model import ShellParameters, shell
from contcore_model.mechanical_system import MechanicalSystem


def test_system_size_and_outputs(paper_system):
    assert paper_system.n == 1320 and paper_system.is_sparse
    assert paper_system.outputs == {"z_out1": 989, "z_out2": 659}


def test_outputs_are_global_vertical_displacements_of_the_paper_points(paper_system):
    model = paper_system.fe_model
    for name, node in (("z_out1", 170), ("z_out2", 115)):
        assert paper_system.outputs[name] == model.free_index(node, 2)
    assert np.allclose(model.mesh.nodes[170, :2], [0.5, 0.5]) and np.allclose(model.mesh.nodes[115, :2], [0.5, 1.0])


def test_load_is_one_100_newton_point_force_at_output_1(paper_system):
    load = paper_system.forcing.amplitude_cos
    assert np.flatnonzero(load).tolist() == [989] and load[989] == 100.0
    assert not np.any(paper_system.forcing.amplitude_sin) and paper_system.eps == 0.03


def test_rayleigh_coefficients_of_the_paper(paper_system):
    assert paper_system.parameters["alpha"] == pytest.approx(0.1990393, rel=1e-6)
    assert paper_system.parameters["beta"] == pytest.approx(4.464234e-6, rel=1e-6)


def test_modal_damping_ratios_of_the_assembled_damping(paper_system):
    omega, phi = paper_system.fe_model.natural_modes(5)
    zeta = np.einsum("ik,ik->k", phi, paper_system.C @ phi) / (2 * omega)
    assert np.allclose(zeta, [1e-3, 1e-3, 1.051262e-3, 1.070669e-3, 1.184778e-3], rtol=2e-6)


def test_fast_force_equals_the_generic_tensor_force(paper_system):
    x = 1e-3 * np.random.default_rng(3).standard_normal((paper_system.n, 2))
    generic = MechanicalSystem.internal_force(paper_system, x, np.zeros_like(x))
    fast = paper_system.internal_force(x, np.zeros_like(x))
    assert np.linalg.norm(fast - generic) <= 1e-14 * np.linalg.norm(generic)


def test_fast_jacobian_equals_the_generic_tensor_jacobian(paper_system):
    x = 1e-3 * np.random.default_rng(4).standard_normal(paper_system.n)
    dx, dv = paper_system.internal_force_jacobian(x, np.zeros_like(x))
    gx, gv = MechanicalSystem.internal_force_jacobian(paper_system, x, np.zeros_like(x))
    assert abs(dx - gx).max() <= 1e-12 * abs(gx).max() and dv.nnz == 0 and abs(gv).max() == 0


def test_velocity_of_the_wrong_shape_is_rejected(paper_system):
    with pytest.raises(ProblemSpecError, match="`v`"):
        paper_system.internal_force(np.zeros(paper_system.n), np.zeros(3))


def test_overrides_build_a_refined_or_coarsened_mesh():
    system = shell(n_width=4, n_length=8)
    assert system.n == 6 * 45 - 30
    assert system.parameters["n_width"] == 4 and "z_out1" in system.outputs


def test_overrides_apply_on_top_of_given_parameters():
    system = shell(ShellParameters(n_width=2, n_length=4), eps=0.01, damping_ratio=0.002)
    assert system.eps == 0.01 and system.parameters["damping_ratio"] == 0.002 and system.n == 6 * 15 - 18


def test_unknown_parameter_is_rejected_by_name():
    with pytest.raises(ProblemSpecError, match="rize"):
        shell(rize=0.04)


def test_non_finite_load_is_rejected():
    with pytest.raises(ProblemSpecError, match="load"):
        shell(n_width=2, n_length=4, load=np.inf)


def test_changed_nonlinearity_is_refused_rather_than_silently_ignored(paper_system):
    with pytest.raises(ProblemSpecError, match="nonlinearity"):
        attrs.evolve(paper_system, nonlinearity=paper_system.nonlinearity[:1])


def test_evolving_the_forcing_amplitude_keeps_the_fast_force(paper_system):
    assert attrs.evolve(paper_system, eps=0.06).eps == 0.06
