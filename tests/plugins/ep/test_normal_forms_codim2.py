"""Normal-form coefficients at Bautin, zero-Hopf and Hopf-Hopf points against closed forms.

Each is checked on its own truncated normal form (known coefficients) after a random linear
and a near-identity quadratic change of coordinates, where the expected values follow from
the scaling of the unit eigenvectors (``q_x = S^{-1} q_y / |S^{-1} q_y|``, so a complex
center-manifold coordinate scales by ``sigma = |S^{-1} q_y|`` and a real one by ``kappa``),
and on one classical model whose coefficients follow from averaging or polar coordinates.
"""

import numpy as np
import pytest

from contcore import ProblemSpecError
from contcore_model import VectorField
from contcore_ep.lyapunov_coefficient import first_lyapunov_coefficient
from contcore_ep.multilinear_forms import DifferenceForms
from contcore_ep.normal_forms_codim2 import (bautin_coefficients, hopf_hopf_coefficients,
                                            zero_hopf_coefficients)

from .normal_form_models import PolynomialNormalForm, random_change, rotation_block, transformed


def _block(*blocks):
    n = sum(np.atleast_2d(b).shape[0] for b in blocks)
    out, k = np.zeros((n, n)), 0
    for b in blocks:
        b = np.atleast_2d(b)
        out[k:k + b.shape[0], k:k + b.shape[0]] = b
        k += b.shape[0]
    return out


def _sigma(S, q):
    return float(np.linalg.norm(np.linalg.solve(S, q)))


# -- Bautin -----------------------------------------------------------------------------

OMEGA = 1.3


def _bautin_form(c1, c2):
    """``z' = i omega z + c1 z |z|^2 + c2 z |z|^4`` (``z = y_0 + i y_1``) beside ``y_2' = -y_2``."""
    return PolynomialNormalForm(3, _block(rotation_block(OMEGA), -1.0), [("z", 0, 1), ("w", 2)],
                                [(0, c1, (2, 1, 0)), (0, c2, (3, 2, 0))])


@pytest.mark.parametrize("seed", [1, pytest.param(3, marks=pytest.mark.slow)])
def test_second_lyapunov_coefficient_of_a_transformed_bautin_normal_form(seed):
    # seed 3 bends strongly: the step halving of the differences matters there
    c1, c2 = 0.4j, -0.35 + 0.2j            # Re c1 = 0: a Bautin point
    S, Q = random_change(3, seed)
    field = transformed(_bautin_form(c1, c2), S, Q)
    nf = bautin_coefficients(field, np.zeros(3), [0.0, 0.0])
    # unit q_y = (1, -i, 0) / sqrt 2 makes z = sqrt 2 z_unit: c_k -> 2^k c_k
    sigma = _sigma(S, np.array([1.0, -1j, 0.0]) / np.sqrt(2.0))
    assert nf.omega == pytest.approx(OMEGA, rel=1e-12)
    assert nf.l1 == pytest.approx(0.0, abs=1e-9)
    # fifth derivatives of a rational field by differences: about 1e-7 relative (docs)
    assert nf.l2 == pytest.approx(4.0 * c2.real / OMEGA / sigma ** 4, rel=1e-6)


def test_first_lyapunov_coefficient_agrees_with_the_closed_formula():
    # a Hopf point (Re c1 != 0) in bent coordinates: the homological equation at order 3
    # against Kuznetsov's l1 formula (contcore_ep.lyapunov_coefficient), an independent code
    S, Q = random_change(3, 7)
    field = transformed(_bautin_form(0.25 + 0.1j, 0.0), S, Q)
    nf = bautin_coefficients(field, np.zeros(3), [0.0, 0.0])
    A = field.jacobian_x(np.zeros(3), [0.0, 0.0])
    lam, vec = np.linalg.eig(A)
    k = int(np.argmax(lam.imag))
    l1 = first_lyapunov_coefficient(field, np.zeros(3), [0.0, 0.0], lam[k].imag, vec[:, k])
    assert nf.l1 == pytest.approx(l1, rel=1e-7)
    assert nf.l1 == pytest.approx(2.0 * 0.25 / OMEGA / _sigma(S, np.array([1.0, -1j, 0]) / np.sqrt(2)) ** 2,
                                  rel=1e-7)


def _lienard(b):
    """``x'' + (mu + a x^2 + b x^4) x' + x = 0``; Bautin point at ``mu = a = 0``."""
    def f(x, p):
        return np.array([x[1], -x[0] - (p[0] + p[1] * x[0] ** 2 + b * x[0] ** 4) * x[1]])

    def dfdx(x, p):
        damping = p[0] + p[1] * x[0] ** 2 + b * x[0] ** 4
        return np.array([[0.0, 1.0], [-1.0 - (2 * p[1] * x[0] + 4 * b * x[0] ** 3) * x[1], -damping]])

    return VectorField(dim=2, parameters=("mu", "a"), f=f, dfdx=dfdx, name="Lienard")


def test_second_lyapunov_coefficient_of_the_lienard_oscillator():
    # averaging x = r cos t: r' = -r (mu / 2 + a r^2 / 8 + b r^4 / 16) (exact for the first
    # nonvanishing coefficient); with q = (1, i) / sqrt 2, r = sqrt 2 |z|: l1 = -a / 4, l2 = -b / 4
    nf = bautin_coefficients(_lienard(0.7), [0.0, 0.0], [0.0, 0.0])
    assert nf.l1 == pytest.approx(0.0, abs=1e-10)
    assert nf.l2 == pytest.approx(-0.7 / 4.0, rel=1e-8)
    assert bautin_coefficients(_lienard(0.7), [0.0, 0.0], [0.0, 0.3]).l1 == pytest.approx(-0.3 / 4.0, rel=1e-9)


def _lienard_forms(a, b):
    """Analytic ``D^k f(0)``: ``D^3 (x^2 y) = 2 sum_j v_j,y prod_(i != j) v_i,x`` and
    ``D^5 (x^4 y) = 24 sum_j v_j,y prod_(i != j) v_i,x`` in ``y' = ... - (a x^2 + b x^4) y``."""
    def forms(*vs):
        k = len(vs)
        mixed = sum(vs[j][1] * np.prod([vs[i][0] for i in range(k) if i != j]) for j in range(k))
        factor = {3: -2.0 * a, 5: -24.0 * b}.get(k, 0.0)
        return np.array([0.0, factor * mixed])
    return forms


def test_analytic_forms_give_the_same_coefficients_as_the_differences():
    forms = _lienard_forms(0.3, 0.7)
    exact = bautin_coefficients(_lienard(0.7), [0.0, 0.0], [0.0, 0.3], forms=forms)
    assert exact.l1 == pytest.approx(-0.3 / 4.0, rel=1e-14)
    differences = bautin_coefficients(_lienard(0.7), [0.0, 0.0], [0.0, 0.3])
    assert differences.l2 == pytest.approx(exact.l2, rel=1e-8)


def test_bautin_coefficients_do_not_depend_on_the_eigenvector_scaling():
    S, Q = random_change(3, 3)
    field = transformed(_bautin_form(0.4j, -0.35 + 0.2j), S, Q)
    ref = bautin_coefficients(field, np.zeros(3), [0.0, 0.0])
    A = field.jacobian_x(np.zeros(3), [0.0, 0.0])
    lam, vec = np.linalg.eig(A)
    q = vec[:, int(np.argmax(lam.imag))]
    for factor in (-0.01j,):
        nf = bautin_coefficients(field, np.zeros(3), [0.0, 0.0], q=factor * q)
        # the same to the accuracy of the differences (other directions, other steps)
        assert nf.l2 == pytest.approx(ref.l2, rel=1e-6)
        assert abs(nf.c2 - ref.c2) <= 1e-6 * abs(ref.c2)


# -- zero-Hopf --------------------------------------------------------------------------

def _zero_hopf_form(b, c, d, f, a, g, h, omega=0.8):
    """``w' = b w^2 + c|z|^2 + d w^3 + f w|z|^2``, ``z' = i omega z + a w z + g w^2 z + h z|z|^2``
    (``w = y_0``, ``z = y_1 + i y_2``) beside ``y_3' = -y_3``."""
    return PolynomialNormalForm(
        4, _block(0.0, rotation_block(omega), -1.0), [("w", 0), ("z", 1, 2), ("w", 3)],
        [(0, b, (2, 0, 0, 0)), (0, c, (0, 1, 1, 0)), (0, d, (3, 0, 0, 0)), (0, f, (1, 1, 1, 0)),
         (1, a, (1, 1, 0, 0)), (1, g, (2, 1, 0, 0)), (1, h, (0, 2, 1, 0))])


def _expected_e(b, c, d, f, a, g, h):
    """``E`` of contcore_ep.normal_forms_codim2 in the unit normalisation of the y-form."""
    c, f, h = 2 * c, 2 * f, 2 * h   # |z|^2 = 2 |z_unit|^2
    ra = a.real
    return g.real + ra * f / (2 * c) + h.real * (ra - b) / c - 3 * ra * d / (2 * b)


@pytest.mark.parametrize("seed", [4, pytest.param(5, marks=pytest.mark.slow)])
def test_zero_hopf_coefficients_of_a_transformed_normal_form(seed):
    coefficients = dict(b=0.9, c=-0.6, d=0.3, f=-0.45, a=0.7 + 0.2j, g=-0.4 + 0.3j, h=0.5 - 0.1j)
    S, Q = random_change(4, seed)
    field = transformed(_zero_hopf_form(**coefficients), S, Q)
    nf = zero_hopf_coefficients(field, np.zeros(4), [0.0, 0.0])
    q0 = np.linalg.solve(S, [1.0, 0, 0, 0])
    kappa = np.linalg.norm(q0) * np.sign(q0[int(np.argmax(np.abs(q0)))])
    sigma = _sigma(S, np.array([0.0, 1.0, -1j, 0.0]) / np.sqrt(2.0))
    assert nf.omega == pytest.approx(0.8, rel=1e-12)
    assert nf.b == pytest.approx(0.9 / kappa, rel=1e-8)
    assert nf.c == pytest.approx(kappa * 2 * -0.6 / sigma ** 2, rel=1e-8)
    assert nf.s == -1.0
    assert nf.theta == pytest.approx(0.7 / 0.9, rel=1e-8)
    # E is invariant under the quadratic change (the cubic coefficients d, f, g, h are not)
    assert nf.E == pytest.approx(_expected_e(**coefficients) / kappa ** 2, rel=1e-7)
    assert nf.torus and nf.nondegenerate


def _langford(omega=0.25):
    """Langford's system ``x' = (lam - 3) x - omega y + x (z + rho (1 - z^2))`` (the same for
    ``y`` with ``omega x``), ``z' = lam z - (x^2 + y^2 + z^2)``: zero-Hopf at ``lam = 0``,
    ``rho = 3``, where in cylindrical coordinates ``r' = r (z - 3 z^2)``, ``z' = -r^2 - z^2``."""
    def f(x, p):
        lam, rho = p
        g = lam - 3 + x[2] + rho * (1 - x[2] ** 2)
        return np.array([g * x[0] - omega * x[1], omega * x[0] + g * x[1],
                         lam * x[2] - (x[0] ** 2 + x[1] ** 2 + x[2] ** 2)])

    def dfdx(x, p):
        lam, rho = p
        g = lam - 3 + x[2] + rho * (1 - x[2] ** 2)
        gz = 1 - 2 * rho * x[2]
        return np.array([[g, -omega, x[0] * gz], [omega, g, x[1] * gz],
                         [-2 * x[0], -2 * x[1], lam - 2 * x[2]]])

    return VectorField(dim=3, parameters=("lam", "rho"), f=f, dfdx=dfdx, name="Langford")


def test_zero_hopf_coefficients_of_langfords_system():
    # w = z, |zeta|^2 = r^2 = 2 |z_unit|^2: b = -1, c = -2, Re a = 1, Re g = -3, d = f = h = 0,
    # so s = 1, theta = -1 (a torus: s theta < 0, Langford's invariant torus) and E = -3
    nf = zero_hopf_coefficients(_langford(), [0.0, 0.0, 0.0], [0.0, 3.0])
    assert nf.omega == pytest.approx(0.25, rel=1e-12)
    assert (nf.b, nf.c) == pytest.approx((-1.0, -2.0), rel=1e-10)
    assert (nf.s, nf.theta, nf.E) == pytest.approx((1.0, -1.0, -3.0), rel=1e-9)
    assert nf.torus


def test_zero_hopf_coefficients_do_not_depend_on_the_eigenvector_scaling():
    field = transformed(_zero_hopf_form(0.9, -0.6, 0.3, -0.45, 0.7 + 0.2j, -0.4 + 0.3j, 0.5 - 0.1j),
                        *random_change(4, 6))
    ref = zero_hopf_coefficients(field, np.zeros(4), [0.0, 0.0])
    lam, vec = np.linalg.eig(field.jacobian_x(np.zeros(4), [0.0, 0.0]))
    q0, q1 = np.real(vec[:, int(np.argmin(np.abs(lam)))]), vec[:, int(np.argmax(lam.imag))]
    nf = zero_hopf_coefficients(field, np.zeros(4), [0.0, 0.0], q0=-7.0 * q0, q1=(0.2 + 5j) * q1)
    for name in ("b", "c", "theta", "E"):
        assert getattr(nf, name) == pytest.approx(getattr(ref, name), rel=1e-8)


# -- Hopf-Hopf --------------------------------------------------------------------------

def _hopf_hopf_form(g2100, g1011, g1110, g0021, w1=2.3, w2=1.0, fifth=(0.0,) * 6):
    """``z_1' = i w1 z_1 + z_1 (g2100 |z_1|^2 + g1011 |z_2|^2 + g3200 |z_1|^4 + g2111 |z_1 z_2|^2
    + g1022 |z_2|^4)``, ``z_2' = i w2 z_2 + z_2 (g1110 |z_1|^2 + g0021 |z_2|^2 + g2210 |z_1|^4
    + g1121 |z_1 z_2|^2 + g0032 |z_2|^4)`` beside ``y_4' = -y_4``; ``fifth = (g3200, g2111,
    g1022, g2210, g1121, g0032)``."""
    g3200, g2111, g1022, g2210, g1121, g0032 = fifth
    return PolynomialNormalForm(
        5, _block(rotation_block(w1), rotation_block(w2), -1.0), [("z", 0, 1), ("z", 2, 3), ("w", 4)],
        [(0, g2100, (2, 1, 0, 0, 0)), (0, g1011, (1, 0, 1, 1, 0)),
         (1, g1110, (1, 1, 1, 0, 0)), (1, g0021, (0, 0, 2, 1, 0)),
         (0, g3200, (3, 2, 0, 0, 0)), (0, g2111, (2, 1, 1, 1, 0)), (0, g1022, (1, 0, 2, 2, 0)),
         (1, g2210, (2, 2, 1, 0, 0)), (1, g1121, (1, 1, 2, 1, 0)), (1, g0032, (0, 0, 3, 2, 0))])


#: a difficult case (p11 p22 < 0) with fifth-order terms
HH_CUBIC = (-0.3 + 0.5j, 0.8 - 0.2j, -0.6 + 0.1j, 0.45 + 0.3j)
HH_FIFTH = (0.2 - 0.1j, -0.35 + 0.4j, 0.15 + 0.05j, -0.25 + 0.3j, 0.3 - 0.2j, -0.4 + 0.1j)


def _expected_fifth_order(cubic, fifth):
    """``(Theta, Delta, invariant)`` of the model, from the real parts of its coefficients.

    An independent route to the reduction of ``normal_forms_codim2`` (there a closed formula):
    the time change ``dt = (1 + k1 xi1 + k2 xi2) d tau`` and ``xi_j -> xi_j (1 + beta_j xi_j)``
    move the fifth-order amplitude coefficients ``(a, b, c, d, e, f)`` linearly (the
    ``xi``-series of the transformed system, worked out by hand and checked symbolically):
    ``a += p11 k1``, ``b += p12 k1 + p11 k2 - p12 beta1``, ``c += p12 k2 + p12 beta2``,
    ``d += p21 k1 + p21 beta1``, ``e += p22 k1 + p21 k2 - p21 beta2``, ``f += p22 k2``;
    ``a = b = e = f = 0`` is solved numerically here and leaves ``s1 = c``, ``s2 = d``.
    """
    p11, p12, p21, p22 = (g.real for g in cubic)
    a, b, c, d, e, f = (g.real for g in fifth)
    change = np.array([[p11, 0, 0, 0], [p12, p11, -p12, 0], [0, p12, 0, p12],
                       [p21, 0, p21, 0], [p22, p21, 0, -p21], [0, p22, 0, 0]])
    removed = [0, 1, 4, 5]
    k = np.linalg.solve(change[removed], -np.array([a, b, e, f]))
    s1, s2 = np.array([c, d]) + change[[2, 3]] @ k
    theta, delta, big_theta, big_delta = p12 / p22, p21 / p11, s1 / p22 ** 2, s2 / p11 ** 2
    return big_theta, big_delta, big_theta * delta * (1 - delta) / theta - big_delta * (theta - 1)


def test_fifth_order_hopf_hopf_coefficients_of_a_linearly_changed_normal_form():
    # a linear change keeps the normalisation <p, h> = 0: Theta and Delta are MATCONT's
    S, _ = random_change(5, 4)
    field = transformed(_hopf_hopf_form(*HH_CUBIC, fifth=HH_FIFTH), S, np.zeros((5, 5, 5)))
    nf = hopf_hopf_coefficients(field, np.zeros(5), [0.0, 0.0])
    big_theta, big_delta, invariant = _expected_fifth_order(HH_CUBIC, HH_FIFTH)
    assert not nf.simple  # the difficult case, where the fifth order matters
    # fifth derivatives by differences: ~2e-6 relative here (rounding-limited on a polynomial)
    assert (nf.Theta, nf.Delta) == pytest.approx((big_theta, big_delta), rel=1e-5)
    # the invariant is a difference of terms of size ~5 (Theta delta (1 - delta) / theta ~ -4.3)
    assert nf.invariant == pytest.approx(invariant, abs=1e-4)
    columns = nf.columns()
    assert (columns["nf.hh.Theta"], columns["nf.hh.Delta"]) == (nf.Theta, nf.Delta)


def test_fifth_order_hopf_hopf_invariant_survives_a_quadratic_change_of_coordinates(transformed_hopf_hopf):
    # x = y + Q(y) shifts the normalisation by resonant terms z_1 |z_2|^2, z_2 |z_1|^2, which
    # move Theta and Delta (3.10 and -5.50 here, against 3.81 and -6.53) but not the invariant
    _, nf = transformed_hopf_hopf
    assert nf.invariant == pytest.approx(_expected_fifth_order(HH_CUBIC, HH_FIFTH)[2], abs=1e-4)


def test_hopf_hopf_fifth_order_is_nan_at_the_one_to_three_resonance():
    form = _hopf_hopf_form(*HH_CUBIC, w1=3.0, w2=1.0)
    field = VectorField(dim=5, parameters=("a", "b"), f=lambda x, p: form.rhs(x),
                        dfdx=lambda x, p: form.jacobian(x))
    nf = hopf_hopf_coefficients(field, np.zeros(5), [0.0, 0.0])
    assert np.isnan(nf.Theta) and np.isnan(nf.Delta)
    assert nf.theta == pytest.approx(HH_CUBIC[1].real / HH_CUBIC[3].real, rel=1e-9)


def test_hopf_hopf_fifth_order_is_left_out_in_the_simple_case():
    nf = hopf_hopf_coefficients(_coupled_van_der_pol(((1.0, 0.5), (-0.7, 2.0))), np.zeros(4), [0.0, 0.0])
    assert nf.simple and np.isnan(nf.Theta) and np.isnan(nf.Delta) and np.isnan(nf.invariant)


@pytest.fixture(scope="module")
def transformed_hopf_hopf():
    """``(S, coefficients)`` of the difficult-case form with fifth-order terms after a random
    linear and quadratic change of coordinates (the fifth-order terms leave the cubic ones be)."""
    S, Q = random_change(5, 8)
    field = transformed(_hopf_hopf_form(*HH_CUBIC, fifth=HH_FIFTH), S, Q)
    return S, hopf_hopf_coefficients(field, np.zeros(5), [0.0, 0.0])


def test_hopf_hopf_coefficients_of_a_transformed_normal_form(transformed_hopf_hopf):
    g = HH_CUBIC
    S, nf = transformed_hopf_hopf
    s1 = _sigma(S, np.array([1.0, -1j, 0, 0, 0]) / np.sqrt(2.0))
    s2 = _sigma(S, np.array([0, 0, 1.0, -1j, 0]) / np.sqrt(2.0))
    assert (nf.omega1, nf.omega2) == pytest.approx((2.3, 1.0), rel=1e-12)
    expected = (2 * g[0].real / s1 ** 2, 2 * g[1].real / s2 ** 2, 2 * g[2].real / s1 ** 2,
                2 * g[3].real / s2 ** 2)
    assert (nf.p11, nf.p12, nf.p21, nf.p22) == pytest.approx(expected, rel=1e-8)
    assert nf.theta == pytest.approx(g[1].real / g[3].real, rel=1e-8)
    assert nf.delta == pytest.approx(g[2].real / g[0].real, rel=1e-8)
    assert not nf.simple and nf.nondegenerate


def _coupled_van_der_pol(a, w1=np.sqrt(5.0), w2=1.0):
    """``x_j'' + w_j^2 x_j = (mu_j - a_j1 x_1^2 - a_j2 x_2^2) x_j'``: Hopf-Hopf at ``mu = 0``."""
    (a11, a12), (a21, a22) = a

    def f(x, p):
        return np.array([x[1], -w1 ** 2 * x[0] + (p[0] - a11 * x[0] ** 2 - a12 * x[2] ** 2) * x[1],
                         x[3], -w2 ** 2 * x[2] + (p[1] - a21 * x[0] ** 2 - a22 * x[2] ** 2) * x[3]])

    def dfdx(x, p):
        return np.array([
            [0, 1, 0, 0],
            [-w1 ** 2 - 2 * a11 * x[0] * x[1], p[0] - a11 * x[0] ** 2 - a12 * x[2] ** 2, -2 * a12 * x[2] * x[1], 0],
            [0, 0, 0, 1],
            [-2 * a21 * x[0] * x[3], 0, -w2 ** 2 - 2 * a22 * x[2] * x[3], p[1] - a21 * x[0] ** 2 - a22 * x[2] ** 2]])

    return VectorField(dim=4, parameters=("mu1", "mu2"), f=f, dfdx=dfdx, name="coupled van der Pol")


def test_hopf_hopf_coefficients_of_coupled_van_der_pol_oscillators():
    # averaging x_j = R_j cos(w_j t + phi_j) (no quadratic terms: exact at third order):
    # R_1' = R_1 (mu_1 / 2 - a11 R_1^2 / 8 - a12 R_2^2 / 4), and with the unit eigenvectors
    # (1, i w_j) / sqrt(1 + w_j^2), R_j^2 = 4 |z_j|^2 / (1 + w_j^2)
    a = ((1.0, 0.5), (-0.7, 2.0))
    w1, w2 = np.sqrt(5.0), 1.0
    nf = hopf_hopf_coefficients(_coupled_van_der_pol(a), np.zeros(4), [0.0, 0.0])
    expected = (-a[0][0] / (2 * (1 + w1 ** 2)), -a[0][1] / (1 + w2 ** 2),
                -a[1][0] / (1 + w1 ** 2), -a[1][1] / (2 * (1 + w2 ** 2)))
    assert (nf.p11, nf.p12, nf.p21, nf.p22) == pytest.approx(expected, rel=1e-9)
    assert nf.simple


def test_hopf_hopf_coefficients_do_not_depend_on_the_eigenvector_scaling():
    field = _coupled_van_der_pol(((1.0, 0.5), (-0.7, 2.0)))
    ref = hopf_hopf_coefficients(field, np.zeros(4), [0.0, 0.0])
    lam, vec = np.linalg.eig(field.jacobian_x(np.zeros(4), [0.0, 0.0]))
    upper = sorted(np.flatnonzero(lam.imag > 0), key=lambda i: -lam[i].imag)
    nf = hopf_hopf_coefficients(field, np.zeros(4), [0.0, 0.0], q1=(4 - 1j) * vec[:, upper[0]],
                                q2=-0.03j * vec[:, upper[1]])
    assert (nf.p11, nf.p12, nf.p21, nf.p22) == pytest.approx((ref.p11, ref.p12, ref.p21, ref.p22), rel=1e-9)


def test_hopf_hopf_refuses_the_one_to_two_resonance():
    form = _hopf_hopf_form(-0.3, 0.8, -0.6, 0.45, w1=2.0, w2=1.0)
    field = VectorField(dim=5, parameters=("a", "b"), f=lambda x, p: form.rhs(x),
                        dfdx=lambda x, p: form.jacobian(x))
    with pytest.raises(ProblemSpecError, match="resonan"):
        hopf_hopf_coefficients(field, np.zeros(5), [0.0, 0.0])


def test_normal_forms_refuse_a_point_without_the_critical_eigenvalues():
    with pytest.raises(ProblemSpecError, match="imaginary"):
        bautin_coefficients(_langford(), [0.0, 0.0, 0.0], [0.0, 2.0])
    with pytest.raises(ProblemSpecError, match="zero eigenvalue"):
        zero_hopf_coefficients(_lienard(0.7), [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(ProblemSpecError, match="not an eigenvector"):
        bautin_coefficients(_lienard(0.7), [0.0, 0.0], [0.0, 0.0], q=[1.0, 0.0])


# -- the multilinear forms ---------------------------------------------------------------

def test_difference_forms_match_the_derivatives_of_a_transcendental_field():
    # ridge functions phi(c_i . x): D^k f_i[v_1..v_k] = phi^(k)(c_i . x) prod_j c_i . v_j
    rng = np.random.default_rng(0)
    C = 0.7 * rng.standard_normal((3, 3))
    x0 = 0.5 * rng.standard_normal(3)
    sin = [np.sin, np.cos, lambda t: -np.sin(t), lambda t: -np.cos(t)] * 2
    field = VectorField(dim=3, parameters=("a",),
                        f=lambda x, p: np.array([np.sin(C[0] @ x), np.exp(C[1] @ x), np.sin(C[2] @ x)]),
                        dfdx=lambda x, p: np.array([np.cos(C[0] @ x) * C[0], np.exp(C[1] @ x) * C[1],
                                                    np.cos(C[2] @ x) * C[2]]))
    derivative = [lambda k, t: sin[k](t), lambda k, t: np.exp(t), lambda k, t: sin[k](t)]
    forms = DifferenceForms(field, x0, [0.0])
    worst = {}
    for k in range(2, 6):
        vs = [rng.standard_normal(3) + 1j * rng.standard_normal(3) for _ in range(k)]
        exact = np.array([derivative[i](k, C[i] @ x0) * np.prod([C[i] @ v for v in vs]) for i in range(3)])
        worst[k] = np.linalg.norm(forms(*vs) - exact) / np.linalg.norm(exact)
    # measured 2.5e-12, 2e-10, 1.1e-9, 2e-8 (steps chosen by halving from 0.004 and 0.02)
    assert worst[2] < 1e-10 and worst[3] < 1e-9 and worst[4] < 1e-7 and worst[5] < 1e-6
