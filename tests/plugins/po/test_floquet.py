"""Monodromy and multipliers by condensation against closed forms."""

import numpy as np
import pytest
from scipy.linalg import expm

from contcore_po.collocation.mesh import Mesh
from contcore_po.collocation.segment import CollocationSegment
from contcore_model.vector_field import VectorField
from contcore_po.floquet import floquet_multipliers, monodromy, variational_solution

A = np.array([[0.0, 1.0, 0.0], [-4.0, -0.3, 0.5], [0.2, 0.0, -1.0]])


def _linear_forced():
    def f(t, x, p):
        return np.einsum("ij,j...->i...", A, x) + np.array([[0.0], [1.0], [0.0]]) * np.cos(p[0] * t)

    return VectorField(dim=3, parameters=("Omega",), f=f, dfdx=lambda t, x, p: np.repeat(A[:, :, None], np.size(t), axis=2),
                       autonomous=False, period_parameter="Omega")


def test_monodromy_of_linear_system_is_matrix_exponential():
    segment = CollocationSegment(_linear_forced(), Mesh.uniform(40, 4))
    omega = 1.3
    v = np.concatenate([np.zeros(segment.n_states), [omega]])
    m = monodromy(segment.state_blocks(v), 3)
    assert np.max(np.abs(m - expm(A * 2 * np.pi / omega))) < 1e-10  # 2.4e-12 measured: O(h^8)


def test_variational_solution_is_fundamental_matrix_at_base_points():
    segment = CollocationSegment(_linear_forced(), Mesh(np.linspace(0, 1, 61) ** 1.5, Mesh.uniform(1, 4).basis))
    omega = 0.9
    v = np.concatenate([np.zeros(segment.n_states), [omega]])
    y0 = np.array([1.0, -0.5, 2.0])
    y = variational_solution(segment.state_blocks(v), 3, y0)
    times = segment.mesh.base_times * 2 * np.pi / omega
    exact = np.stack([expm(A * t) @ y0 for t in times])
    error = np.abs(y - exact)
    assert np.max(error[::4]) < 1e-10  # mesh points, superconvergent: 1.1e-11 measured
    assert np.max(error) < 2e-7  # interior base points, O(h^5): 4.2e-8 measured


def test_trivial_multiplier_is_deflated():
    # M with M q = q for the flow direction q and eigenvalues {1, 0.5, -2} otherwise
    rng = np.random.default_rng(4)
    basis = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    m = basis @ np.array([[1.0, 0.3, -0.2], [0.0, 0.5, 0.1], [0.0, 0.0, -2.0]]) @ basis.T
    res = floquet_multipliers(m, flow_direction=3.0 * basis[:, 0])
    assert np.allclose(res.multipliers, [-2.0, 0.5]) and res.trivial_error < 1e-14
    assert res.count_unstable() == 1


def test_deflation_is_well_conditioned_at_a_fold():
    # Jordan block at 1: eig(M) is ill conditioned, the deflated multiplier is not
    m = np.array([[1.0, 1.0], [0.0, 1.0 + 1e-9]])
    res = floquet_multipliers(m, flow_direction=np.array([1.0, 0.0]))
    assert abs(res.multipliers[0] - (1.0 + 1e-9)) < 1e-15


def test_inaccurate_multipliers_pause_the_bifurcation_tests():
    # van der Pol at mu = 5 on 3 intervals: the discrete monodromy is far from M f = f
    from scipy.integrate import solve_ivp

    from contcore_po import periodic_orbit

    def f(x, p):
        return np.array([x[1], p[0] * (1 - x[0] ** 2) * x[1] - x[0]])

    field = VectorField(dim=2, parameters=("mu",), f=f)
    sol = solve_ivp(lambda t, x: f(x, [5.0]), (0, 11.6), [2.0, 0.0], rtol=1e-10, dense_output=True)
    t = np.linspace(0, 11.6, 100)
    coarse = periodic_orbit(field, t, sol.sol(t), [5.0], ntst=3, ncol=2)
    unguarded = periodic_orbit(field, t, sol.sol(t), [5.0], ntst=3, ncol=2, trivial_tol=np.inf)
    result = coarse.test_results(coarse.u0)[0]
    assert result.columns["floquet.trivial_error"] > 0.05
    assert np.all(np.isnan(result.values)) and np.all(np.isfinite(unguarded.test_results(unguarded.u0)[0].values))


def _tilted_circle():
    """``r' = (a sin(theta) + c) r (1 - r^2)``, ``theta' = w``: the unit circle is a cycle of
    period ``2 pi / w`` with the nontrivial multiplier ``exp(-2 c T)``; along it the radial
    perturbations grow by ``exp(4 a / w)`` over the half period from ``theta = pi``."""
    def f(x, p):
        a, c, w = p
        r2 = x[0] ** 2 + x[1] ** 2
        g = a * x[1] / np.sqrt(r2) + c
        return np.array([g * x[0] * (1 - r2) - w * x[1], g * x[1] * (1 - r2) + w * x[0]])

    def dfdx(x, p):
        a, c, w = p
        X, Y = x[0], x[1]
        r2 = X ** 2 + Y ** 2
        r = np.sqrt(r2)
        g, s = a * Y / r + c, 1 - r2
        gx, gy = -a * X * Y / r ** 3, a * X ** 2 / r ** 3
        return np.array([[gx * X * s + g * s - 2 * g * X ** 2, gy * X * s - 2 * g * X * Y - w],
                         [gx * Y * s - 2 * g * X * Y + w, gy * Y * s + g * s - 2 * g * Y ** 2]])

    return VectorField(dim=2, parameters=("a", "c", "w"), f=f, dfdx=dfdx)


def test_multiplier_of_a_1000_period_cycle_is_the_closed_form():
    # the explicit monodromy product reaches 1e137 and gives 1e122 for the multiplier 3.7e-44
    from contcore_po import multipliers_at

    period, a, c = 1000.0, 0.63, 0.05
    segment = CollocationSegment(_tilted_circle(), Mesh.uniform(1000, 7))
    theta = np.pi + 2 * np.pi * segment.mesh.base_times
    x = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    res = multipliers_at(segment, np.concatenate([x.ravel(), [period, a, c, 2 * np.pi / period]]))
    assert res.multipliers.size == 1 and np.isfinite(res.multipliers[0])
    assert res.log_moduli[0] == pytest.approx(-2 * c * period, rel=1e-10)  # 4.5e-14 measured
    assert res.multipliers[0].real > 0 and res.multipliers[0].imag == 0
    assert res.trivial_error < 1e-8 and res.count_unstable() == 0


@pytest.mark.parametrize("rates", [(0.01, -0.02), (0.3, -0.5), (0.8, -0.8)])
def test_multipliers_of_long_products_of_conjugated_maps(rates):
    # Phi_i = G_{i+1} diag(e^l1, e^l2) G_i^{-1}: M = G_0 diag(e^{n l1}, e^{n l2}) G_0^{-1}; at
    # n l = +-800 the product overflows, the log-moduli stay exact
    from contcore_po.floquet import periodic_multipliers

    n = 1000
    g = np.random.default_rng(0).standard_normal((n, 2, 2)) + 2 * np.eye(2)
    phi = np.roll(g, -1, axis=0) @ np.diag(np.exp(rates)) @ np.linalg.inv(g)
    res = periodic_multipliers(-phi, np.broadcast_to(np.eye(2), phi.shape))
    assert np.allclose(res.log_moduli, n * np.array(rates), rtol=1e-10, atol=0)
    assert np.all(res.multipliers.imag == 0) and np.all(res.multipliers.real >= 0)
    assert res.count_unstable() == 1


def test_bordered_multipliers_contain_the_nontrivial_closed_form():
    # tilted circle with c = 0.002, T = 2 pi: the nontrivial multiplier exp(-2 c T) = 0.975 lies
    # within NEAR_ONE of 1, where multipliers_at takes it from the bordered discretised problem
    from contcore_po import multipliers_at

    period, a, c = 2 * np.pi, 0.3, 0.002
    segment = CollocationSegment(_tilted_circle(), Mesh.uniform(40, 4))
    theta = np.pi + 2 * np.pi * segment.mesh.base_times
    x = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    v = np.concatenate([x.ravel(), [period, a, c, 2 * np.pi / period]])
    roots = _bordered_roots(segment, v)
    exact = np.exp(-2 * c * period)
    assert np.min(np.abs(roots - exact)) < 1e-9  # the other root is the border's
    res = multipliers_at(segment, v)
    assert res.multipliers.size == 1 and abs(res.multipliers[0] - exact) < 1e-9


def _bordered_roots(segment, v):
    from contcore_po.floquet import bordered_multipliers
    from contcore_po.phase_condition import PhaseCondition

    state, tail = segment.jacobian_blocks(v)
    x = segment.split(v)[0]
    weights = PhaseCondition.from_orbit(segment.mesh, x).weights.reshape(-1, segment.dim)
    return bordered_multipliers(state, tail[:, :, 0], weights)


@pytest.mark.parametrize("ntst", [40, 13])  # 13: equations wait for the next reduction level
def test_bordered_multipliers_are_the_roots_of_the_assembled_bordered_jacobian(ntst):
    # against det J(mu) = 0 by a sparse LU of the assembled zero problem's Jacobian
    # (collocation, periodicity, phase condition; states and period), J(mu) = J - (mu - 1) U V^T
    import scipy.sparse.linalg as spla

    from contcore_po.periodic_orbit import zero_jacobian

    period, a, c = 2 * np.pi, 0.3, 0.2
    segment = CollocationSegment(_tilted_circle_with_decay(0.1), Mesh.uniform(ntst, 4))
    theta = np.pi + 2 * np.pi * segment.mesh.base_times
    x = np.stack([np.cos(theta), 1.1 * np.sin(theta), 0.05 * np.cos(2 * theta)], axis=1)  # off the cycle
    v = np.concatenate([x.ravel(), [period, a, c, 2 * np.pi / period]])
    n, dim = segment.n_states, 3
    jac = zero_jacobian(segment, v)[:, : n + 1].tocsc()
    unit = np.zeros((n + 1, dim))
    unit[n - dim : n] = np.eye(dim)
    kappa = np.linalg.eigvals(spla.splu(jac).solve(unit)[:dim])
    expected = np.sort_complex(1.0 + 1.0 / kappa)
    np.testing.assert_allclose(np.sort_complex(_bordered_roots(segment, v)), expected, rtol=1e-10)


def _circle_chain(n, lam, period=2 * np.pi):
    """Transfer blocks of the unit-circle cycle of a planar field whose radial perturbations
    decay like exp(-lam t): Phi_i = R(theta_{i+1}) diag(exp(-lam dt), 1) R(theta_i)^T."""
    theta = 2 * np.pi * np.arange(n + 1) / n
    dt = period / n

    def frame(t):  # columns: radial, tangential
        return np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])

    phi = np.stack([frame(theta[i + 1]) @ np.diag([np.exp(-lam * dt), 1.0]) @ frame(theta[i]).T
                    for i in range(n)])
    flows = np.stack([-np.sin(theta[:n]), np.cos(theta[:n])], axis=1)
    return -phi, np.broadcast_to(np.eye(2), phi.shape).copy(), flows


def test_multipliers_survive_a_flow_that_underflows_at_a_mesh_point():
    # near a saddle the flow of a long-period orbit underflows to 0 (AUTO demo ab at T = 1000);
    # the deflation carries the direction from the previous mesh point instead of dividing by 0
    from contcore_po.floquet import periodic_multipliers

    a, b, flows = _circle_chain(16, lam=0.3)
    exact = periodic_multipliers(a, b, flows).multipliers
    assert exact[0] == pytest.approx(np.exp(-0.3 * 2 * np.pi), rel=1e-12)
    lost = flows.copy()
    lost[[0, 5, 6]] = [[0.0, 0.0], [1e-310, 0.0], [0.0, 0.0]]
    with np.errstate(divide="raise", invalid="raise"):
        carried = periodic_multipliers(a, b, lost).multipliers
    np.testing.assert_allclose(carried, exact, rtol=1e-12)


def test_identity_blocks_given_as_none_give_the_same_multipliers_bit_for_bit():
    # b = None: the chain of the transfer matrices -a themselves, without the solve with b = I
    from contcore_po.floquet import periodic_multipliers

    a, b, flows = _circle_chain(16, lam=0.3)
    given, implied = periodic_multipliers(a, b, flows), periodic_multipliers(a, None, flows)
    np.testing.assert_array_equal(implied.multipliers, given.multipliers)
    np.testing.assert_array_equal(implied.transfers, given.transfers)
    assert implied.trivial_error == given.trivial_error


def test_a_flow_that_vanishes_everywhere_is_refused():
    from contcore.errors import ConvergenceError
    from contcore_po.floquet import periodic_multipliers

    a, b, flows = _circle_chain(8, lam=0.3)
    with pytest.raises(ConvergenceError, match="equilibrium"):
        periodic_multipliers(a, b, np.zeros_like(flows))


def _tilted_circle_with_decay(rate):
    """The tilted circle (:func:`_tilted_circle`) times ``z' = -rate z``: the unit circle at
    ``z = 0`` is a cycle with the nontrivial multipliers ``exp(-2 c T)`` and ``exp(-rate T)``."""
    planar = _tilted_circle()

    def f(x, p):
        return np.concatenate([planar.f(x[:2], p), [-rate * x[2]]])

    def dfdx(x, p):
        j = np.zeros((3, 3) + np.shape(x[0]))
        j[:2, :2] = planar.dfdx(x[:2], p)
        j[2, 2] = -rate
        return j

    return VectorField(dim=3, parameters=("a", "c", "w"), f=f, dfdx=dfdx)


def test_multipliers_of_a_1000_period_cycle_in_three_dimensions_are_the_closed_forms():
    # two nontrivial multipliers, e^-100 and e^-20 (their deflated chain is a 2 x 2 one with a
    # log-modulus spread of 80, beyond the pencil's), while the radial perturbations grow by
    # e^400 within the period
    from contcore_po import multipliers_at

    period, a, c, rate = 1000.0, 0.63, 0.05, 0.02
    segment = CollocationSegment(_tilted_circle_with_decay(rate), Mesh.uniform(1000, 7))
    theta = np.pi + 2 * np.pi * segment.mesh.base_times
    x = np.stack([np.cos(theta), np.sin(theta), np.zeros_like(theta)], axis=1)
    res = multipliers_at(segment, np.concatenate([x.ravel(), [period, a, c, 2 * np.pi / period]]))
    assert res.multipliers.size == 2 and np.all(np.isfinite(res.multipliers))
    np.testing.assert_allclose(res.log_moduli, [-rate * period, -2 * c * period], rtol=1e-10)
    assert np.all(res.multipliers.real > 0) and np.all(res.multipliers.imag == 0)
    assert res.trivial_error < 1e-8 and res.count_unstable() == 0


def _conjugated_chain(n, blocks, seed=0):
    """``Phi_i = G_{i+1} B G_i^{-1}`` (random ``G_i``, ``G_n = G_0``): ``M`` is similar to ``B^n``."""
    k = blocks.shape[0]
    g = np.random.default_rng(seed).standard_normal((n, k, k)) + 2 * np.eye(k)
    return np.roll(g, -1, axis=0) @ blocks @ np.linalg.inv(g)


def test_a_dominant_complex_pair_splits_off_a_wide_spectrum():
    # B = diag(e^0.2 R(0.3), e^-0.4): multipliers e^(0.2 n +- 0.3 n i) and e^(-0.4 n), n = 400;
    # the pair is split off as a 2-dimensional dominant subspace (no interval-by-interval sweep)
    from contcore_po.floquet import _peeled_multipliers

    n, angle = 400, 0.3
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    blocks = np.zeros((3, 3))
    blocks[:2, :2], blocks[2, 2] = np.exp(0.2) * rotation, np.exp(-0.4)
    mu, logs = _peeled_multipliers(_conjugated_chain(n, blocks))
    np.testing.assert_allclose(logs, [0.2 * n, 0.2 * n, -0.4 * n], rtol=1e-10)
    phases = np.sort(np.angle(mu[:2]))
    exact = np.angle(np.exp(1j * angle * n))
    np.testing.assert_allclose(phases, np.sort([exact, -exact]), atol=1e-8)
    assert mu[2].real > 0 and mu[2].imag == 0


def test_without_a_split_the_orthogonal_iteration_gives_the_multipliers():
    # ten log-moduli 3.5 apart (spread 31.5, beyond the pencil's): over windows of 4 periods no
    # subspace separates below rounding (e^-14), so _peeled_multipliers declines and
    # periodic_multipliers sweeps interval by interval; orthogonal G_i keep the chain well
    # conditioned
    from contcore_po.floquet import _peeled_multipliers, periodic_multipliers

    n, k = 16, 10
    logs = -3.5 * np.arange(k)
    g = np.linalg.qr(np.random.default_rng(3).standard_normal((n, k, k)))[0]
    phi = np.roll(g, -1, axis=0) @ np.diag(np.exp(logs / n)) @ np.swapaxes(g, 1, 2)
    assert _peeled_multipliers(phi) is None
    res = periodic_multipliers(-phi, np.broadcast_to(np.eye(k), phi.shape))
    np.testing.assert_allclose(res.log_moduli, logs, rtol=1e-10, atol=1e-10)
