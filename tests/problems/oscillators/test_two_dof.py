"""The coupled oscillators of eq. (system1): matrices, spectrum, forces, parameters."""

import numpy as np
import pytest
import scipy.linalg

from contcore.errors import ProblemSpecError
from contcore_oscillators import TwoDOFParameters, two_dof


def test_undamped_frequencies_are_one_and_two():
    system = two_dof()
    omega = np.sqrt(scipy.linalg.eigh(system.K, system.M, eigvals_only=True))
    np.testing.assert_allclose(omega, [1.0, 2.0], rtol=0, atol=1e-15)


def test_damped_eigenvalues_are_in_exact_one_to_two_resonance():
    # first-order form z' = A z, z = (x, x'); closed form lambda = -c/2 + i sqrt(k - c^2/4)
    system = two_dof()
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-system.K, -system.C]])
    lam = np.linalg.eigvals(a)
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(lam.imag)]
    expected = np.array([-0.0025 + 1j * np.sqrt(1 - 0.0025**2), -0.005 + 1j * np.sqrt(4 - 0.005**2)])
    np.testing.assert_allclose(lam, expected, rtol=1e-13)
    assert abs(lam[1] - 2 * lam[0]) < 1e-14


def test_internal_force_is_the_quadratic_coupling():
    rng = np.random.default_rng(1)
    b1, b2 = 0.7, -1.3
    system = two_dof(b1=b1, b2=b2)
    x, v = rng.normal(size=(2, 6)), rng.normal(size=(2, 6))
    expected = np.stack([b1 * x[0] * x[1], b2 * x[0] ** 2])
    np.testing.assert_allclose(system.internal_force(x, v), expected, rtol=1e-14)


def test_internal_force_jacobian_matches_central_differences():
    rng = np.random.default_rng(2)
    system = two_dof()
    x, v = rng.normal(size=2), rng.normal(size=2)
    dfdx, dfdv = system.internal_force_jacobian(x, v)
    h = 1e-6
    fd = np.column_stack(
        [(system.internal_force(x + h * e, v) - system.internal_force(x - h * e, v)) / (2 * h) for e in np.eye(2)]
    )
    np.testing.assert_allclose(dfdx.toarray(), fd, atol=1e-9)
    assert abs(dfdv).max() == 0


def test_forcing_is_eps_f_cos():
    system = two_dof(f1=0.5, f2=2.0, eps=0.03)
    phase = np.array([0.0, 1.0, 2.5])
    np.testing.assert_allclose(system.forcing_at(phase), 0.03 * np.outer([0.5, 2.0], np.cos(phase)), atol=1e-16)


def test_outputs_are_the_two_displacements():
    system = two_dof()
    np.testing.assert_array_equal(system.output_weights("x1"), [1.0, 0.0])
    np.testing.assert_array_equal(system.output_weights("x2"), [0.0, 1.0])


def test_defaults_are_the_paper_values():
    assert TwoDOFParameters() == TwoDOFParameters(c1=0.005, c2=0.01, b1=1.0, b2=1.0, f1=1.0, f2=0.0, eps=0.01)
    assert two_dof().parameters["eps"] == 0.01


def test_overrides_replace_single_parameters_of_params():
    system = two_dof(TwoDOFParameters(c1=0.02), eps=0.03)
    np.testing.assert_array_equal(system.C, np.diag([0.02, 0.01]))
    assert system.eps == 0.03


@pytest.mark.parametrize(
    "overrides, named",
    [
        ({"c1": -0.1}, "c1"),
        ({"c2": -1e-9}, "c2"),
        ({"eps": -0.01}, "eps"),
        ({"b1": float("nan")}, "b1"),
        ({"f1": float("inf")}, "f1"),
        ({"b2": "1"}, "b2"),
        ({"f2": True}, "f2"),
    ],
)
def test_bad_parameter_raises_problem_spec_error_naming_it(overrides, named):
    with pytest.raises(ProblemSpecError, match=f"`{named}`"):
        two_dof(**overrides)


def test_unknown_parameter_is_named():
    with pytest.raises(ProblemSpecError, match="c3"):
        two_dof(c3=1.0)


def test_params_of_wrong_type_raise():
    with pytest.raises(ProblemSpecError, match="params"):
        two_dof({"c1": 0.1})
