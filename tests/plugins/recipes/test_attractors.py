"""ROM attractor diagrams of the two-dof system (O(3), eps = 0.01)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore.storage import read_npz
from contcore_dynamics.attractor_diagram import count_distinct
from contcore_recipes.attractors import attractors


def _fixed_point_near(po, omega):
    """A stable FRC-PO fixed point and its Omega (continuation, not simulation)."""
    k = np.argmin(np.abs(po.column("Omega") - omega) + 1e3 * (po.column("n_unstable") > 0)
                  + po.column("amp.x1"))
    return po.column("Omega")[k], po.solutions[k][:4]


@pytest.fixture(scope="module")
def stable(qo_study, rom3):
    omega, x = _fixed_point_near(qo_study.load("frc_po"), 1.09)
    points = attractors(qo_study, rom3, (omega, omega), n_values=1, initial_states=[x * 1.001],
                        n_transient=3000.0, n_record=500.0, n_strobe=8)
    return omega, x, points


def test_stable_periodic_orbit_gives_one_point_per_chain(stable):
    _, x, points = stable
    for chain in np.unique(points.chain):
        assert count_distinct(points.section[points.chain == chain], 1e-4) == 1
    assert np.max(np.abs(points.section - x[0])) < 1e-5 * abs(x[0])


def test_stroboscopic_points_match_the_frc_po_orbit(stable, rom3):
    omega, x, points = stable
    strobe = rom3.poincare_points(x[:, None], omega)[:2, 0]
    assert np.max(np.abs(points.strobe["x1"] - strobe[0])) < 1e-6
    assert np.max(np.abs(points.strobe["x2"] - strobe[1])) < 1e-6
    # the full system started there stays there (to the O(3) SSM's accuracy), integrated independently
    from contcore_dynamics import stroboscopic_section

    z0 = rom3.poincare_points(x[:, None], omega)[:, 0]
    section = stroboscopic_section(rom3.system.first_order_field(), z0, [omega, 0.01], n_periods=3)
    assert np.max(np.abs(section.states[0] - strobe[0])) < 1e-3 * abs(strobe[0])


def test_diagram_is_stored_with_a_figure(qo_study, stable):
    data = read_npz(qo_study.folder / "attractors" / "diagram.npz", required=("omega", "section", "strobe.x1"))
    assert data["omega"].size == stable[2].omega.size
    assert (qo_study.folder / "attractors" / "diagram.png").stat().st_size > 1000


def test_workers_use_a_process_pool_with_the_same_result(qo_study, rom3, stable):
    omega, x, serial = stable
    pooled = attractors(qo_study, rom3, (omega, omega), n_values=1, initial_states=[x * 1.001],
                        n_transient=3000.0, n_record=500.0, n_strobe=8, workers=2, name="attractors_pool")
    np.testing.assert_allclose(pooled.strobe["x1"], serial.strobe["x1"], rtol=0, atol=1e-14)


def test_empty_window_is_named(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="omega_range"):
        attractors(qo_study, rom3, (1.0, 0.9))
