"""Branches from simulated ROM attractors: a stable cycle near HB1 lies on the FRC-QO (two-dof, eps = 0.01)."""

import attrs
import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_recipes.isolas import ISOLA_SETTINGS, isolas, simulated_cycle


def _unstable_fixed_point(po, omega):
    k = np.flatnonzero(po.column("n_unstable") > 0)
    k = k[np.argmin(np.abs(po.column("Omega")[k] - omega))]
    return po.column("Omega")[k], po.solutions[k][:4]


@pytest.fixture(scope="module")
def start(qo_study):
    return _unstable_fixed_point(qo_study.load("frc_po"), 0.9884)


@pytest.fixture(scope="module")
def reports(qo_study, rom3, start):
    omega, x = start
    return isolas(qo_study, rom3, [omega], [1.01 * x], reference="frc_qo",
                  settings=attrs.evolve(ISOLA_SETTINGS, max_steps=30))


def test_simulated_period_matches_the_collocated_cycle(qo_study, reports, start):
    """Period between returns of the simulation (DOP853) vs the Newton-converged collocation orbit."""
    omega, _ = start
    (report,) = reports
    branch = qo_study.load(report.run)
    (k,) = np.flatnonzero(np.abs(branch.column("Omega") - omega) < 1e-12)[:1]
    assert branch.column("n_unstable")[k] == 0
    # the simulated period carries what is left of the transient (a multiplier near 1 close to the fold)
    assert report.period == pytest.approx(branch.column("T")[k], rel=1e-4)  # measured 4.9e-6


def test_branch_from_the_simulated_cycle_connects_to_the_frc_qo(reports):
    (report,) = reports
    assert report.connects and not report.closed
    assert report.reference_distance < 1e-3  # measured 8.4e-5


def test_stable_fixed_point_is_not_a_cycle(rom3):
    """Above the right fold the only fixed point is stable: no cycle to continue."""
    x = rom3.initial_fixed_point(1.09)
    assert simulated_cycle(rom3, 1.09, 1.001 * x, t_transient=2000.0, t_record=1000.0) is None


def test_empty_inputs_are_named(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="initial_states"):
        isolas(qo_study, rom3, [0.98], [])
