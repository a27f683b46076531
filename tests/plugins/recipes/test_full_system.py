"""Full-system FRC-PO by forced collocation against the ROM's FRC-PO (two-dof, eps = 0.01)."""

import numpy as np
import pytest

from contcore import Study
from contcore.errors import ProblemSpecError
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.full_system import frc_po_full, linear_response_samples
from contcore_recipes.validation import bifurcation_check, validate


@pytest.fixture(scope="module")
def full(qo_study):
    names = frc_po_full(qo_study, two_dof(), (0.9, 1.1), ends=("hi",), ntst=30)
    return names


def test_neimark_sacker_points_match_the_rom_hopf_points(qo_study, full):
    rows = [r for r in bifurcation_check(qo_study, "frc_po", full) if r["kind"] == "HB"]
    assert len(rows) == 2
    assert max(r["relative_distance"] for r in rows) < 1e-3  # measured 1.4e-4, 4e-5


def test_amplitude_columns_match_a_direct_integration(qo_study, full):
    """The orbit's max |x1| from the collocation mesh vs DOP853 over one period from its start."""
    from contcore_dynamics import integrate

    branch = qo_study.load(full[0])
    k = branch.n_points // 2
    omega = branch.column("Omega")[k]
    field = two_dof().first_order_field()
    t = np.linspace(0, 2 * np.pi / omega, 4001)
    traj = integrate(field, branch.solutions[k][:4], [omega, 0.01], (0, t[-1]), t_eval=t)
    assert branch.column("amp.x1")[k] == pytest.approx(np.max(np.abs(traj.state[0])), rel=1e-5)


def test_linear_response_solves_the_linear_equations():
    system = two_dof()
    z = linear_response_samples(system, 0.8, 0.01, n_samples=4)
    x, v = z[:2, 0], z[2:, 0]
    # at t = 0 with cos forcing: the linear response of x1'' + c1 x1' + x1 = eps cos(Omega t)
    denom = (1 - 0.8**2) + 1j * 0.8 * 0.005
    assert x[0] == pytest.approx(np.real(0.01 / denom), rel=1e-12)
    assert v[0] == pytest.approx(np.real(1j * 0.8 * 0.01 / denom), rel=1e-12)


def test_validation_json_is_written(qo_study, full, rom3):
    result = validate(qo_study, rom3, po_run="frc_po", full_runs=full)
    assert (qo_study.folder / "validation.json").exists()
    assert {r["kind"] for r in result["bifurcations"]} == {"HB", "SN"}


def test_bad_window_is_named(tmp_path):
    with pytest.raises(ProblemSpecError, match="omega_range"):
        frc_po_full(Study(tmp_path), two_dof(), (1.1, 0.9))


def test_frc_gap_interpolates_on_every_bracketing_segment():
    from contcore.branch import Branch
    from contcore_recipes.full_system import frc_gap

    # a folded curve: Omega goes 1 -> 3 -> 2, amplitude 1 -> 3 -> 5
    branch = Branch(name="b", problem="p", active=("Omega",),
                    columns={"Omega": np.array([1.0, 3.0, 2.0]), "amp": np.array([1.0, 3.0, 5.0])},
                    solutions=(np.zeros(1),) * 3, special_points=(), status="ok", message="")
    # at Omega = 2.5: 2.5 on the first segment, 4.0 on the second
    assert frc_gap(branch, "amp", 2.5, 2.5) == 0.0
    assert frc_gap(branch, "amp", 2.5, 4.4) == pytest.approx(0.4 / 4.4)
    assert frc_gap(branch, "amp", 5.0, 1.0) == float("inf")
