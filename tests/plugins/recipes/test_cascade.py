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
