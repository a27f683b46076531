"""The gauges of the resonant homological solves (spec ssm.md §2.4, issue 14)."""

import itertools
import warnings

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_ssm import linear_spectrum, reduce
from contcore_ssm.homological import EXACT_RESONANCE_TOL, NearExactResonanceWarning

from .conftest import make_two_dof


def _beta(rom, mode, exponents):
    return next(t.coefficient for t in rom.resonant_monomials if t.mode == mode and t.exponents == exponents)


def _ssmtool_reference_order3(system):
    """SSMTool's first-order path written out independently: dict polynomials, dense pinv.

    ``R_m,i = u_i^*(F_m - B Q_m)`` for the resonant ``i`` and ``W_m = pinv(Lambda_m B - A) b_m``
    (``lsqminnorm``: minimum-norm where the matrix is singular), all multi-indices of orders 2 and 3.
    """
    spec = linear_spectrum(system)
    n = system.n
    M, C, K = (np.asarray(a, dtype=float) for a in (system.M, system.C, system.K))
    A = np.block([[-K, np.zeros((n, n))], [np.zeros((n, n)), M]])
    B = np.block([[C, M], [M, np.zeros((n, n))]])
    lam = np.array([spec.eigenvalues[0], np.conj(spec.eigenvalues[0]), spec.eigenvalues[1], np.conj(spec.eigenvalues[1])])
    V = [spec.right_vector(0), np.conj(spec.right_vector(0)), spec.right_vector(1), np.conj(spec.right_vector(1))]
    U = [spec.left_vector(0), np.conj(spec.left_vector(0)), spec.left_vector(1), np.conj(spec.left_vector(1))]
    nu = np.array([1, -1, 2, -2])
    W, R = {}, {}
    for a in range(4):
        e = tuple(int(a == b) for b in range(4))
        W[e], R[e] = V[a], {a: lam[a]}
    for k in (2, 3):
        for m in (c for c in itertools.product(range(k + 1), repeat=4) if sum(c) == k):
            f = np.zeros(n, dtype=complex)  # [x1 x2, x1^2] at p^m, b1 = b2 = 1
            for al, be in itertools.product(list(W), repeat=2):
                if tuple(x + y for x, y in zip(al, be)) == m:
                    f += np.array([W[al][0] * W[be][1], W[al][0] * W[be][0]])
            Q = np.zeros(2 * n, dtype=complex)
            for al, be in itertools.product([x for x in W if sum(x) >= 2], repeat=2):
                for j, r in R[be].items():
                    if sum(be) >= 2 and tuple(x - (i == j) + y for i, (x, y) in enumerate(zip(al, be))) == m:
                        Q += al[j] * r * W[al]
            rhs = np.concatenate([-f, np.zeros(n)]) - B @ Q
            Lam = np.dot(m, lam)
            R[m] = {a: np.vdot(U[a], rhs) for a in range(4) if nu[a] == np.dot(m, nu)}
            b = rhs - sum(B @ V[a] * r for a, r in R[m].items())
            W[m] = np.linalg.pinv(Lam * B - A, rcond=1e-10) @ b
    return R


ISSUE_TABLE = {  # issue 14, "SSMTool's choices", two-dof O(3), eps = 0.01
    (0, (2, 1, 0, 0)): -6.25004e-05 - 1.50001e-01j,
    (1, (1, 1, 1, 0)): 8.59379e-05 - 1.250038e-02j,
    (0, (0, 1, 1, 0)): 0.2236075j,
    (1, (2, 0, 0, 0)): 0.2795094j,
}


@pytest.fixture(scope="module")
def ssmtool_rom():
    return reduce(make_two_dof(), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")


def test_ssmtool_gauge_reproduces_the_issue_table(ssmtool_rom):
    for (mode, exps), value in ISSUE_TABLE.items():
        printed = 10.0 ** (np.floor(np.log10(max(abs(value.real), abs(value.imag)))) - 5)
        assert _beta(ssmtool_rom, mode, exps) == pytest.approx(value, abs=printed)  # to the printed digits


def test_ssmtool_gauge_matches_an_independent_lsqminnorm_solve(ssmtool_rom):
    R = _ssmtool_reference_order3(make_two_dof())
    for term in ssmtool_rom.resonant_monomials:
        assert term.coefficient == pytest.approx(R[term.exponents][2 * term.mode], abs=1e-9)


def test_normal_form_gauge_is_the_default_and_differs_from_ssmtool(ssmtool_rom):
    nf = reduce(make_two_dof(), master=(0, 1), order=3, resonance=(1, 2))
    assert nf.ssm.gauge == "normal-form"
    assert _beta(nf, 0, (2, 1, 0, 0)) == pytest.approx(-1.40626e-01j, abs=1e-6)
    assert _beta(nf, 1, (1, 1, 1, 0)) == pytest.approx(-3.9063e-05 - 3.12502e-02j, abs=1e-6)
    assert abs(_beta(nf, 0, (2, 1, 0, 0)) - _beta(ssmtool_rom, 0, (2, 1, 0, 0))) > 9e-3


def test_resonance_report_names_the_gauge(ssmtool_rom):
    assert "gauge ssmtool" in ssmtool_rom.resonance_report().splitlines()[0]


def test_ssmtool_gauge_is_minimum_norm_at_the_exact_resonance(ssmtool_rom):
    basis = ssmtool_rom.ssm.basis
    col = basis.position(np.array([2, 0, 0, 0]))
    v2 = ssmtool_rom.spectrum.right_vector(1)
    assert abs(np.vdot(v2, ssmtool_rom.ssm.W[:, col])) < 1e-13


@pytest.mark.parametrize("formulation", ["first", "second"])
def test_ssmtool_gauge_keeps_the_invariance_rate(formulation):
    rom = reduce(make_two_dof(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool", formulation=formulation)
    ratio = rom.invariance_residual(0.08) / rom.invariance_residual(0.04)
    assert ratio == pytest.approx(2.0**5, rel=0.1)


def test_ssmtool_gauge_formulations_agree():
    first, second = (reduce(make_two_dof(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool",
                            formulation=f) for f in ("first", "second"))
    np.testing.assert_allclose(first.dynamics.beta, second.dynamics.beta, rtol=1e-11, atol=1e-13)


def _detuned(relative):
    """Two-dof with ``lambda_2 = 2 lambda_1 (1 + ~relative)``: ``k_2 = 4 + 8 relative``."""
    system = make_two_dof()
    return type(system)(M=system.M, C=system.C, K=np.diag([1.0, 4.0 + 8.0 * relative]), nonlinearity=system.nonlinearity,
                        forcing=system.forcing, eps=system.eps, outputs={"x1": 0, "x2": 1})


def test_coefficients_are_continuous_as_the_detuning_vanishes_inside_the_tolerance(ssmtool_rom):
    rom = reduce(_detuned(0.01 * EXACT_RESONANCE_TOL), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    np.testing.assert_allclose(rom.dynamics.beta, ssmtool_rom.dynamics.beta, atol=1e-9)


def test_crossing_the_tolerance_warns_and_switches_to_the_regular_solve():
    with pytest.warns(NearExactResonanceWarning, match="EXACT_RESONANCE_TOL"):
        rom = reduce(_detuned(10 * EXACT_RESONANCE_TOL), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    nf = reduce(_detuned(10 * EXACT_RESONANCE_TOL), master=(0, 1), order=3, resonance=(1, 2))
    np.testing.assert_allclose(rom.dynamics.beta, nf.dynamics.beta, atol=1e-9)


def test_a_physical_detuning_solves_regularly_without_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", NearExactResonanceWarning)
        rom = reduce(_detuned(1e-3), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    nf = reduce(_detuned(1e-3), master=(0, 1), order=3, resonance=(1, 2))
    np.testing.assert_allclose(rom.dynamics.beta, nf.dynamics.beta, atol=1e-12)


def test_unknown_gauge_is_rejected():
    with pytest.raises(ProblemSpecError, match="gauge"):
        reduce(make_two_dof(), master=(0, 1), order=3, resonance=(1, 2), gauge="minimum-norm")
