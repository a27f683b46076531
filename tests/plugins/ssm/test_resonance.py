"""Resonant monomials of the 1:2 normal form and the resonance checks."""

import numpy as np
import pytest

from contcore_ssm import ResonanceError
from contcore_ssm import reduce
from contcore_ssm.multi_index import multi_indices_of_order
from contcore_ssm.resonance import coordinate_frequencies, resonant_coordinates

# spec ssm.md §2.3 table: (l1, j1, l2, j2) of the q1 and q2 equations
SPEC_TABLE = {
    2: ({(0, 1, 1, 0)}, {(2, 0, 0, 0)}),
    3: ({(2, 1, 0, 0), (1, 0, 1, 1)}, {(1, 1, 1, 0), (0, 0, 2, 1)}),
    4: ({(1, 2, 1, 0), (0, 1, 2, 1), (3, 0, 0, 1)}, {(3, 1, 0, 0), (2, 0, 1, 1), (0, 2, 2, 0)}),
    5: (
        {(3, 2, 0, 0), (2, 1, 1, 1), (1, 0, 2, 2), (0, 3, 2, 0)},
        {(4, 0, 0, 1), (2, 2, 1, 0), (1, 1, 2, 1), (0, 0, 3, 2)},
    ),
}


@pytest.mark.parametrize("order", [2, 3, 4, 5])
def test_resonant_sets_match_spec_table(order):
    nu = coordinate_frequencies((1, 2))
    found = ({tuple(m) for m in multi_indices_of_order(4, order) if 0 in resonant_coordinates(m, nu)},
             {tuple(m) for m in multi_indices_of_order(4, order) if 2 in resonant_coordinates(m, nu)})
    assert found == SPEC_TABLE[order]


def test_reduced_model_reports_the_resonant_monomials(two_dof_roms):
    rom = two_dof_roms[5]
    for order, (q1_set, q2_set) in SPEC_TABLE.items():
        terms = [t for t in rom.resonant_monomials if t.order == order]
        assert {t.exponents for t in terms if t.mode == 0} == q1_set
        assert {t.exponents for t in terms if t.mode == 1} == q2_set
    assert "q2' : order 2  exponents (2, 0, 0, 0)" in rom.resonance_report()


def test_wrong_declared_resonance_raises_naming_frequencies(two_dof):
    with pytest.raises(ResonanceError, match=r"0\.99999688.*1\.99999375|1, 3"):
        reduce(two_dof, master=(0, 1), order=3, resonance=(1, 3))


def test_undeclared_inner_resonance_raises(two_dof):
    # a 1:1 declaration passes a loose frequency check but q1^2 is then near resonant with q2
    with pytest.raises(ResonanceError, match="near resonant"):
        reduce(two_dof, master=(0, 1), order=3, resonance=(1, 1), frequency_tol=1.0)


def test_one_to_three_resonance_keeps_its_own_monomials():
    from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor

    cubic = PolynomialTensor(n=2, rows=[0, 0, 1], cols=[[0, 0, 1], [0, 0, 0], [0, 0, 0]], values=[1.0, 0.5, 0.3])
    system = MechanicalSystem(M=np.eye(2), C=np.diag([0.002, 0.006]), K=np.diag([1.0, 9.0]), nonlinearity=(cubic,),
                              forcing=HarmonicForcing(amplitude_cos=[1.0, 0.0]), eps=0.01)
    rom = reduce(system, master=(0, 1), order=5, resonance=(1, 3))
    cubic_terms = {(t.mode, t.exponents) for t in rom.resonant_monomials if t.order == 3}
    assert (0, (0, 2, 1, 0)) in cubic_terms and (1, (3, 0, 0, 0)) in cubic_terms
    assert (0, (2, 1, 0, 0)) in cubic_terms and (1, (1, 1, 1, 0)) in cubic_terms
    assert all(sum((l - j) * m for l, j, m in zip(e[0::2], e[1::2], (1, 3))) == (1, 3)[i] for i, e in cubic_terms)
    beta = {(t.mode, t.exponents): t.coefficient for t in rom.resonant_monomials}
    assert abs(beta[1, (3, 0, 0, 0)]) > 1e-3  # the 1:3 coupling is active
    # odd nonlinearity: even orders of W vanish, so the O(5) residual starts at rho^7 (relative rho^6)
    ratio = rom.invariance_residual(0.08) / rom.invariance_residual(0.04)
    assert ratio == pytest.approx(2.0**6, rel=0.15)


def test_resonance_without_a_forced_mode_is_rejected(two_dof):
    from contcore.errors import ProblemSpecError

    with pytest.raises(ProblemSpecError, match="m_i = 1"):
        reduce(two_dof, master=(0, 1), order=3, resonance=(2, 4))
