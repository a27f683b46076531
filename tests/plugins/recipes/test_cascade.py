"""Period-doubling cascade of tori from the PD label of a short two-dof FRC-QO."""

import attrs
import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_recipes.cascade import CASCADE_SETTINGS, period_doubling_cascade


@pytest.fixture(scope="module")
def cascade(qo_study, rom3):
    settings = attrs.evolve(CASCADE_SETTINGS, max_steps=30)
    names = period_doubling_cascade(qo_study, rom3, "frc_qo", 4, depth=2, max_branches=1, settings=settings)
    return names, [qo_study.load(n) for n in names]


def test_doubled_branch_starts_at_twice_the_period(qo_study, cascade):
    _, (p2, _) = cascade
    pd = [p for p in qo_study.load("frc_qo").special("PD") if p.label == 4][0]
    # the first cycle sits 1e-3 along the eigenfunction off the PD point: T moves O(1e-6)
    assert p2.column("T")[0] == pytest.approx(2 * pd.params["T"], rel=5e-5)  # measured 5.8e-6
    assert p2.column("Omega")[0] == pytest.approx(pd.params["Omega"], abs=1e-6)


def test_period_two_branch_has_its_own_pd_and_starts_period_four(qo_study, cascade):
    names, (p2, p4) = cascade
    pd2 = p2.special("PD")
    assert pd2, "the period-2 branch has a PD point within 30 steps (measured at Omega 0.98384)"
    assert p4.column("T")[0] == pytest.approx(2 * pd2[0].params["T"], rel=5e-5)
    assert qo_study.graph.edges["frc_qo", names[0]]["kind"] == "PD"
    assert qo_study.graph.edges[names[0], names[1]]["kind"] == "PD"


def test_doubled_cycle_is_not_the_single_one(cascade, rom3):
    """A genuine period-2 cycle: its half-period shift differs from itself (beyond the start offset)."""
    _, (p2, _) = cascade
    u = p2.solutions[-1]
    n = (u.size - 2) // 4
    x = u[: n * 4].reshape(n, 4)
    half = (n - 1) // 2
    assert np.max(np.abs(x[half] - x[0])) > 1e-3


def test_depth_must_be_positive(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="depth"):
        period_doubling_cascade(qo_study, rom3, "frc_qo", 4, depth=0)


@pytest.mark.slow
def test_cascade_from_pd9_matches_the_paper(tmp_path, rom3):
    """Paper Fig. L3_x2 (spec ssm.md §7.3): period-2 from PD9 with PDs near 1.0025 and 1.003,
    period-4 with two PDs of its own.  Measured (O(3), ntst 40): PD9 at 1.000488; period-2 PDs
    1.002408, 1.002917; period-4 PDs 1.002525, 1.002890."""
    from contcore import Study
    from contcore_recipes import frc_po, frc_qo

    study = Study(tmp_path, save_every=10_000)
    frc_po(study, rom3, (0.7, 1.1))
    qo = frc_qo(study, rom3, "frc_po", ntst=40)
    pd9 = qo.special("PD")[8]
    assert pd9.params["Omega"] == pytest.approx(1.0005, abs=2e-4)
    names = period_doubling_cascade(study, rom3, "frc_qo", pd9.label, depth=2, max_branches=1)
    p2, p4 = (study.load(n) for n in names)
    omegas2 = sorted({round(p.params["Omega"], 5) for p in p2.special("PD")})
    assert omegas2 == pytest.approx([1.0024, 1.0029], abs=2e-4)
    omegas4 = sorted({round(p.params["Omega"], 5) for p in p4.special("PD")})
    assert len(omegas4) == 2 and omegas2[0] < omegas4[0] < omegas4[1] < omegas2[1]
