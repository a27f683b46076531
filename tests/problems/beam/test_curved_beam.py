"""The curved-beam system of eq. (system 2): spectrum, nonlinear force, outputs, parameters."""

import numpy as np
import pytest
import scipy.linalg

from contcore.errors import ProblemSpecError
from contcore_beam import BeamParameters, beam

NODES = 80


def _frequencies(system):
    return np.sqrt(scipy.linalg.eigh(system.K, system.M, eigvals_only=True))


def test_first_two_frequencies_match_the_paper_at_a0_14_2365():
    omega = _frequencies(beam())
    np.testing.assert_allclose(omega[:2], [39.4784, 78.9580], rtol=1e-6)


def test_higher_frequencies_match_the_spec():
    omega = _frequencies(beam())
    np.testing.assert_allclose(omega[2:], [115.4765, 157.9137, 247.7944], rtol=1e-6)


def test_antisymmetric_modes_keep_their_flat_beam_frequencies():
    # d_j = 0 for even j, so q2 and q4 are untouched by the curvature: omega = (j pi)^2
    omega = _frequencies(beam(a0=7.3))
    for j in (2, 4):
        assert np.min(np.abs(omega - (j * np.pi) ** 2)) < 1e-9 * (j * np.pi) ** 2


def test_matrices_are_identity_mass_and_proportional_damping():
    system = beam(mu=0.03)
    np.testing.assert_array_equal(system.M, np.eye(5))
    np.testing.assert_array_equal(system.C, 0.06 * np.eye(5))


def _stretching_force(q, n, kappa, a0):
    """Galerkin projection of the PDE's stretching term by quadrature, split by degree in q.

    The term on the left-hand side is ``-kappa (eta'' + phi0'') S`` with
    ``S = int (eta'^2 / 2 + phi0' eta')``; returns its projections of degree 1, 2 and 3 in q.
    """
    x, w = np.polynomial.legendre.leggauss(NODES)
    xi, w = 0.5 * (x + 1), 0.5 * w
    k = np.pi * np.arange(1, n + 1)[:, None]
    phi = np.sqrt(2) * np.sin(k * xi)
    phi_x, phi_xx = np.sqrt(2) * k * np.cos(k * xi), -np.sqrt(2) * k**2 * np.sin(k * xi)
    eta_x, eta_xx = q @ phi_x, q @ phi_xx
    phi0_x, phi0_xx = 4 * a0 * (1 - 2 * xi), -8 * a0 * np.ones_like(xi)
    half_stretch, cross_stretch = np.sum(w * 0.5 * eta_x**2), np.sum(w * phi0_x * eta_x)
    bend, curve = (phi * w) @ eta_xx, (phi * w) @ phi0_xx
    return {
        1: -kappa * curve * cross_stretch,
        2: -kappa * (bend * cross_stretch + curve * half_stretch),
        3: -kappa * bend * half_stretch,
    }


@pytest.mark.parametrize("n, kappa, a0", [(5, 1.0, 14.2365), (7, 2.5, -4.0), (2, 0.3, 30.0)])
def test_restoring_force_equals_the_projected_pde_term(n, kappa, a0):
    rng = np.random.default_rng(n)
    system = beam(n=n, kappa=kappa, a0=a0)
    bending = np.diag((np.pi * np.arange(1, n + 1)) ** 4)
    for q in 0.05 * rng.normal(size=(3, n)):
        expected = sum(_stretching_force(q, n, kappa, a0).values())
        total = (system.K - bending) @ q + system.internal_force(q, np.zeros(n))
        np.testing.assert_allclose(total, expected, rtol=1e-11, atol=1e-11 * np.abs(expected).max())


@pytest.mark.parametrize("degree", [2, 3])
def test_each_tensor_is_the_projected_term_of_its_degree(degree):
    rng = np.random.default_rng(degree)
    n, kappa, a0 = 6, 1.7, 9.0
    system = beam(n=n, kappa=kappa, a0=a0)
    (tensor,) = [t for t in system.nonlinearity if t.degree == degree]
    q = rng.normal(size=n)
    expected = _stretching_force(q, n, kappa, a0)[degree]
    z = np.concatenate([q, np.zeros(n)])
    np.testing.assert_allclose(tensor.evaluate(z), expected, rtol=1e-11, atol=1e-11 * np.abs(expected).max())


def test_internal_force_is_vectorised_over_states():
    rng = np.random.default_rng(3)
    system = beam()
    q = rng.normal(size=(5, 4))
    stacked = system.internal_force(q, np.zeros_like(q))
    for col in range(4):
        np.testing.assert_allclose(stacked[:, col], system.internal_force(q[:, col], np.zeros(5)), rtol=1e-14)


def test_nonlinearity_is_velocity_independent_quadratic_plus_cubic():
    system = beam()
    assert sorted(t.degree for t in system.nonlinearity) == [2, 3]
    assert not any(t.velocity_dependent for t in system.nonlinearity)


def test_forcing_is_the_point_load_at_a_quarter_span():
    system = beam()
    np.testing.assert_allclose(system.forcing.amplitude_cos, [5, 7.0710678, 5, 0, -5], atol=1e-7)
    assert system.eps == 0.01


def test_deflection_output_evaluates_the_galerkin_sum():
    system = beam(deflection_point=0.3)
    q = np.array([0.1, -0.2, 0.05, 0.3, -0.01])
    eta = sum(q[j] * np.sqrt(2) * np.sin((j + 1) * np.pi * 0.3) for j in range(5))
    assert system.output_weights("w") @ q == pytest.approx(eta, rel=1e-14)


def test_outputs_q1_q2_are_the_first_two_coordinates():
    system = beam()
    np.testing.assert_array_equal(system.output_weights("q1"), np.eye(5)[0])
    np.testing.assert_array_equal(system.output_weights("q2"), np.eye(5)[1])


def test_defaults_are_the_paper_values():
    p = BeamParameters()
    assert (p.n, p.mu, p.kappa, p.eps, p.F, p.a0, p.forcing_point) == (5, 0.01, 1.0, 0.01, 5.0, 14.2365, 0.25)


@pytest.mark.parametrize(
    "overrides, named",
    [
        ({"n": 1}, "n"),
        ({"n": 5.0}, "n"),
        ({"mu": -0.01}, "mu"),
        ({"kappa": 0.0}, "kappa"),
        ({"eps": -1.0}, "eps"),
        ({"a0": float("nan")}, "a0"),
        ({"forcing_point": 1.5}, "forcing_point"),
        ({"deflection_point": -0.1}, "deflection_point"),
    ],
)
def test_bad_parameter_raises_problem_spec_error_naming_it(overrides, named):
    with pytest.raises(ProblemSpecError, match=f"`{named}`"):
        beam(**overrides)


def test_unknown_parameter_is_named():
    with pytest.raises(ProblemSpecError, match="modes"):
        beam(modes=5)
