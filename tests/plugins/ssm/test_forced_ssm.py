"""The time-periodic SSM beyond leading order: forced terms eps q^k (spec ssm.md §3.1).

Independent checks: closed forms (linear system; the order-1 forced coefficient from the bilinear
force), the invariance error of W + eps X with the exact nonlinear force, an exact linear change of
coordinates, and the full system's periodic orbits by shooting (test_against_full_system).
"""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_model import MechanicalSystem, PolynomialTensor
from contcore_ssm import LinearSpectrum, linear_spectrum, reduce
from contcore_ssm.forced_invariance import forced_invariance_error
from contcore_ssm.forced_ssm import compute_forced_ssm


@pytest.fixture(scope="module")
def forced_rom(two_dof):
    return reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), forcing_order=3)


def _sigma(rom, mode, exponents):
    d = rom.dynamics
    hits = [c for i, e, c in zip(d.forced_mode, d.forced_exponents, d.sigma) if i == mode and tuple(e) == exponents]
    assert len(hits) == 1
    return hits[0]


def _points(radius, n=8, seed=3):
    rng = np.random.default_rng(seed)
    q = radius * np.exp(2j * np.pi * rng.random((2, n)))
    p = np.empty((4, n), dtype=complex)
    p[0::2], p[1::2] = q, np.conj(q)
    return p, 2 * np.pi * rng.random(n)


def _first_order_error(system, rom, radius, eps=1e-3):
    """``max ||E_1||`` at ``|q_i| = radius``: the eps-linear part by a central difference (``E_1 + eps^2 E_3``)."""
    p, phase = _points(radius)
    Om = rom.base_frequency
    # forcing order 0 keeps no ForcedSSM in the model (the leading order of the paper): build it here
    forced = rom.forced or compute_forced_ssm(system, rom.spectrum, rom.master, rom.ssm, 0, Om)
    plus = forced_invariance_error(system, rom.ssm, forced, p, phase, eps, Om)
    minus = forced_invariance_error(system, rom.ssm, forced, p, phase, -eps, Om)
    return np.linalg.norm((plus - minus) / (2 * eps), axis=0).max()


def test_leading_order_term_is_the_modal_force_and_x0(two_dof, forced_rom):
    f = forced_rom.forced
    assert f.S[0, 0] == pytest.approx(forced_rom.modal_force[0], abs=1e-14)
    np.testing.assert_allclose(f.X[:, 0], forced_rom.forced_response_coefficient(f.Omega), atol=1e-13)


def test_linear_system_has_no_state_dependent_forcing_and_the_exact_response(two_dof_factory):
    system = two_dof_factory(b1=0.0, b2=0.0, f2=0.4)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), forcing_order=2)
    assert np.all(rom.dynamics.sigma == 0) and np.all(rom.forced.X[:, 1:] == 0)
    Omega = 1.03
    po = rom.periodic_orbit(rom.initial_fixed_point(Omega), Omega)
    H = np.diag([1.0, 4.0]) - Omega**2 * np.eye(2) + 1j * Omega * np.diag([0.005, 0.01])
    X = np.linalg.solve(H, 0.01 * np.array([1.0, 0.4]))
    np.testing.assert_allclose(po.z[:2], (X[:, None] * np.exp(1j * Omega * po.t)).real, atol=1e-12 * np.abs(X).max())


def test_order_one_forced_coefficient_matches_closed_form(two_dof, forced_rom):
    # q2 equation, term eps q1 e^{i phi}: sigma = theta_2^* (-Df(phi_1) x0) - 2 r u_2^* B W_(2,0,0,0)
    # with f = (x1 x2, x1^2): Df(phi) x0 = (x0_1 phi_2 + phi_1 x0_2, 2 phi_1 x0_1) (the bilinear force)
    rom = forced_rom
    phi, theta, lam = rom.spectrum.phi[:, :2], rom.spectrum.theta[:, :2], rom.spectrum.eigenvalues[:2]
    x0 = rom.forced.X[:2, 0]
    p1 = phi[:, 0]
    Df = np.array([x0[0] * p1[1] + p1[0] * x0[1], 2 * p1[0] * x0[0]])
    W2 = rom.ssm.W[:, rom.ssm.basis.position((2, 0, 0, 0))]
    th2 = theta[:, 1]
    u2B = np.concatenate([np.conj(th2) @ (two_dof.C + lam[1] * two_dof.M), np.conj(th2) @ two_dof.M])
    expected = np.vdot(th2, -Df) - 2 * rom.modal_force[0] * (u2B @ W2)
    assert _sigma(rom, 1, (1, 0, 0, 0)) == pytest.approx(expected, rel=1e-12)
    # the normal-form gauge makes the last term vanish: u_2^* B W_m = 0 on the resonant (2,0,0,0)
    assert abs(u2B @ W2) < 1e-12


def test_forced_terms_keep_only_rotating_frame_resonances(forced_rom):
    # exponents (l1, j1, l2, j2) of a q_i term with harmonic e^{+-i phi}: (l1-j1) + 2 (l2-j2) +- 1 = m_i
    d = forced_rom.dynamics
    m = np.array([1, 2])
    assert d.sigma.size > 0
    for i, e in zip(d.forced_mode, d.forced_exponents):
        net = (e[0] - e[1]) + 2 * (e[2] - e[3])
        assert net + 1 == m[i] or net - 1 == m[i]


@pytest.mark.parametrize("k", [0, 1, 2, 3])
def test_forced_invariance_error_decays_like_rho_to_k_plus_one(two_dof, k):
    rom = reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), forcing_order=k)
    rate = np.log2(_first_order_error(two_dof, rom, 0.02) / _first_order_error(two_dof, rom, 0.01))
    assert rate > k + 1 - 0.25


def test_full_invariance_error_scales_like_eps_rho_and_eps_squared(two_dof):
    # E(eps) - E(0) = eps E_1 + eps^2 E_2 + ...: E_1 = O(rho^{k+1}) and E_2 = O(1)
    rom = reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), forcing_order=2)
    Om = rom.base_frequency

    def forced_part(radius, eps):
        p, phase = _points(radius)
        E = forced_invariance_error(two_dof, rom.ssm, rom.forced, p, phase, eps, Om)
        E0 = forced_invariance_error(two_dof, rom.ssm, rom.forced, p, phase, 0.0, Om)
        return np.linalg.norm(E - E0, axis=0).max()

    assert forced_part(0.1, 1e-6) / forced_part(0.1, 1e-7) == pytest.approx(10.0, rel=0.01)
    assert forced_part(0.1, 1e-6) / forced_part(0.05, 1e-6) == pytest.approx(2.0**3, rel=0.05)
    assert forced_part(0.1, 0.08) / forced_part(0.1, 0.04) == pytest.approx(4.0, rel=0.02)
    assert forced_part(0.1, 0.08) / forced_part(0.05, 0.08) == pytest.approx(1.0, rel=0.02)


def test_velocity_dependent_force_keeps_the_forced_rate(two_dof):
    extra = (
        PolynomialTensor(n=2, rows=[1], cols=[[2, 3]], values=[0.2]),  # 0.2 v1 v2 in row 2
        PolynomialTensor(n=2, rows=[0], cols=[[0, 0, 2]], values=[0.3]),  # 0.3 x1^2 v1 in row 1
    )
    system = MechanicalSystem(M=two_dof.M, C=two_dof.C, K=two_dof.K, nonlinearity=two_dof.nonlinearity + extra,
                              forcing=two_dof.forcing, eps=two_dof.eps)
    rom = reduce(system, master=(0, 1), order=4, resonance=(1, 2), forcing_order=2)
    rate = np.log2(_first_order_error(system, rom, 0.02) / _first_order_error(system, rom, 0.01))
    assert rate > 3 - 0.25


def test_first_and_second_order_forced_solves_agree(two_dof, forced_rom):
    first = compute_forced_ssm(two_dof, forced_rom.spectrum, (0, 1), forced_rom.ssm, 3, 1.0, formulation="first")
    second = compute_forced_ssm(two_dof, forced_rom.spectrum, (0, 1), forced_rom.ssm, 3, 1.0)
    np.testing.assert_allclose(first.S, second.S, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(first.X, second.X, rtol=1e-10, atol=1e-12)


def test_physical_response_with_forced_terms_independent_of_eigenvector_gauge(two_dof, forced_rom):
    spec = linear_spectrum(two_dof)
    c = np.array([0.3 * np.exp(0.7j), 2.5 * np.exp(-2.1j)])
    regauged = LinearSpectrum(spec.eigenvalues, spec.phi * c, spec.theta / np.conj(c), "dense")
    other = reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), spectrum=regauged, forcing_order=3)
    assert abs(_sigma(other, 1, (1, 0, 0, 0)) - _sigma(forced_rom, 1, (1, 0, 0, 0))) > 1e-2
    for Omega in (0.95, 1.06):
        a = forced_rom.fixed_point_amplitudes(("x1", "x2"), forced_rom.initial_fixed_point(Omega), Omega)
        b = other.fixed_point_amplitudes(("x1", "x2"), other.initial_fixed_point(Omega), Omega)
        for out in ("x1", "x2"):
            assert b[out] == pytest.approx(a[out], rel=1e-10)


def test_output_series_equals_the_full_state_map(forced_rom):
    x = forced_rom.initial_fixed_point(1.06)
    po = forced_rom.periodic_orbit(x, 1.06, n_samples=65)
    series = forced_rom.fixed_point_output_series(("x1", "x2"), x, 1.06, n_samples=65)
    np.testing.assert_allclose(series["x1"], po.z[0], atol=1e-14)
    np.testing.assert_allclose(series["x2"], po.z[1], atol=1e-14)


def test_forcing_order_beyond_the_autonomous_order_is_refused(two_dof):
    with pytest.raises(ProblemSpecError, match="forcing_order"):
        reduce(two_dof, master=(0, 1), order=3, resonance=(1, 2), forcing_order=3)


def _fd(fun, y, h=1e-7):
    cols = []
    for j in range(y.size):
        e = np.zeros_like(y)
        e[j] = h
        cols.append((fun(y + e) - fun(y - e)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.mark.parametrize("which", ["cartesian", "polar"])
def test_jacobians_with_forced_terms_match_finite_differences(forced_rom, which):
    field = getattr(forced_rom, which)
    x, p = np.array([0.11, 0.3, 0.07, 0.2]), np.array([1.01, 0.02])
    np.testing.assert_allclose(field.jacobian_x(x, p), _fd(lambda y: field.rhs(y, p), x), rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(field.jacobian_p(x, p), _fd(lambda q: field.rhs(x, q), p), rtol=1e-6, atol=1e-9)
