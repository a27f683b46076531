"""FRC-QO of the two-dof system (paper Sect. 3.1, Fig. HB2po_x1) and its tori against full-system simulation.

A limit cycle of the reduced model is an invariant torus of the full system; its stroboscopic
section ``t = 0 mod 2 pi / Omega`` is the closed curve ``rom.torus(...).poincare_curve``.  The
full first-order system ``two_dof().first_order_field()`` is integrated independently of the
SSM (DOP853, ``contcore_dynamics.stroboscopic_section``) and the distance of its section points
to that curve is measured (``curve_distance``, relative to the curve's diameter): a stable torus
attracts the points (they approach the curve and stay at the ROM's accuracy), an unstable one
is left (the distance grows to the size of the torus).  The tori are taken at O(5), whose
Hopf points sit 5e-5 and 2e-5 from the full system's NS points (O(3): 1.4e-4 and 4e-5).
"""

import attrs
import numpy as np
import pytest

from contcore import Study
from contcore_dynamics import stroboscopic_section
from contcore_dynamics.torus_reference import curve_distance
from contcore_oscillators.two_dof import two_dof
from contcore_po.periodic_orbit import segment_of
from contcore_recipes import frc_po, frc_qo
from contcore_recipes.collapse import collapse_of
from contcore_recipes.frc import QO_SETTINGS
from contcore_ssm import reduce

N_PERIODS = 200


def torus_of_point(rom, branch, k, n_cycle=400):
    """The full system's torus of cycle ``k`` of a ``frc_qo`` run (cycle resampled uniformly in time)."""
    field = rom.cartesian
    tau = segment_of(field, branch.special_points[0].metadata).mesh.base_times
    x = branch.solutions[k][: tau.size * field.dim].reshape(tau.size, field.dim)
    uniform = np.linspace(0.0, 1.0, n_cycle, endpoint=False)
    states = np.stack([np.interp(uniform, tau, x[:, i]) for i in range(field.dim)])
    period = branch.column("T")[k]
    return rom.torus(uniform * period, states, branch.column("Omega")[k], branch.column("eps")[k],
                     period=period, n_phase=3)


def section_distances(system, torus, x0, n_periods=N_PERIODS):
    """Relative distance of each full-system stroboscopic point from ``x0`` to the torus' curve."""
    curve = torus.poincare_curve
    points = stroboscopic_section(system.first_order_field(), x0, [torus.Omega, torus.eps],
                                  n_periods=n_periods, rtol=1e-8, atol=1e-11).states
    diameter = curve_distance(curve, curve).diameter
    return np.array([curve_distance(curve, points[:, k : k + 1]).off_curve for k in range(n_periods)]) / diameter


@pytest.fixture(scope="module")
def rom5():
    return reduce(two_dof(), master=(0, 1), order=5, resonance=(1, 2))


@pytest.fixture(scope="module")
def first_tori(tmp_path_factory, rom5):
    """The start of the O(5) FRC-QO from HB1: stable tori up to the first SN, unstable ones after."""
    study = Study(tmp_path_factory.mktemp("two_dof_tori"))
    frc_po(study, rom5, (0.6, 1.1))  # at O(5) the lower fold lies below 0.7
    return frc_qo(study, rom5, "frc_po", settings=attrs.evolve(QO_SETTINGS, max_steps=75))


def _stable_and_unstable(branch):
    fold = branch.special("SN")[0].index
    stable = fold - 4
    unstable = fold + 30
    unstable_count = branch.column("n_unstable")
    assert unstable_count[stable] == 0 and unstable_count[unstable] == 1
    return stable, unstable


@pytest.mark.slow
def test_stable_torus_attracts_full_system_trajectories(rom5, first_tori):
    stable, _ = _stable_and_unstable(first_tori)
    torus = torus_of_point(rom5, first_tori, stable)
    centre = torus.poincare_curve.mean(axis=1)
    off = centre + 0.7 * (torus.initial_state - centre)
    d = section_distances(two_dof(), torus, off)
    on = section_distances(two_dof(), torus, torus.initial_state)
    assert d[-50:].max() < 0.6 * d[0]  # measured 0.0217 from 0.049
    # both runs end on one attracting torus, 2 % of the curve's diameter from the prediction
    assert d[-50:].max() == pytest.approx(on[-50:].max(), rel=0.05)  # measured 0.021696 and 0.021699
    assert on[-50:].max() < 0.05


@pytest.mark.slow
def test_unstable_torus_is_left_by_full_system_trajectories(rom5, first_tori):
    stable, unstable = _stable_and_unstable(first_tori)
    on_unstable = section_distances(two_dof(), torus := torus_of_point(rom5, first_tori, unstable),
                                    torus.initial_state)
    on_stable = section_distances(two_dof(), torus := torus_of_point(rom5, first_tori, stable), torus.initial_state)
    # measured: unstable 0.016 (first 10 periods) -> 0.18 (last 50); stable stays below 0.022
    assert on_unstable[-50:].max() > 5 * on_unstable[:10].max()
    assert on_unstable[-50:].max() > 3 * on_stable[-50:].max()


@pytest.mark.slow
def test_frc_qo_from_hb1_ends_at_hb2_with_20_pd_and_20_sn(tmp_path):
    """Paper Fig. HB2po_x1 (O(3), eps = 0.01): 20 PD and 20 SN, the cycles collapse onto HB2.

    The run ends (EP) on the last cycles, 5 % of the largest size (3.7e-5 before HB2); the
    collapse point is extrapolated from them along the Hopf law (``contcore_recipes.collapse``)
    and must be the FRC-PO's HB2, found independently by the fixed points' HB test.
    """
    rom = reduce(two_dof(), master=(0, 1), order=3, resonance=(1, 2))
    study = Study(tmp_path)
    po = frc_po(study, rom, (0.7, 1.1))
    qo = frc_qo(study, rom, "frc_po")
    hb2 = max(po.special("HB"), key=lambda p: p.params["Omega"])
    end = collapse_of(qo)
    assert qo.special_points[-1].kind == "EP"
    assert end.hopf == hb2.label
    # measured 6.9e-8 (error estimate 3.8e-7, fit residual 1.2e-8), extrapolated over 3.7e-5
    assert end.omega == pytest.approx(hb2.params["Omega"], abs=1e-6)
    assert len(qo.special("PD")) == 20 and len(qo.special("SN")) == 20
