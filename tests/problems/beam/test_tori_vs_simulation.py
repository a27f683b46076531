"""FRC-QO of the beam (paper Sect. 4, Fig. HB2po_q1_q2) and its tori against the full Galerkin model.

The run starts at HB1 of the O(3) FRC-PO over [39.2, 39.7] and must end where the cycles
collapse at HB2.  Tori G (unstable, Omega ~ 39.4599) and H (stable, ~ 39.48) of the paper's
appendix are checked for invariance under the full model's period map: each point of the
predicted Poincare curve ``rom.torus(...).poincare_curve`` is integrated over one forcing period
with ``beam().first_order_field()`` (DOP853, independent of the SSM) and must land on the curve
again (``curve_distance``, relative to the curve's diameter); and long full-model runs (1500
forcing periods) leave G and come back to H.
"""

import numpy as np
import pytest

from contcore import Study
from contcore_beam import beam
from contcore_dynamics import stroboscopic_section
from contcore_dynamics.torus_reference import curve_distance
from contcore_po.periodic_orbit import segment_of
from contcore_recipes import frc_po, frc_qo
from contcore_recipes.collapse import collapse_of
from contcore_ssm import reduce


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


def period_map_invariance(system, torus, n_points=24):
    """Largest relative distance to the curve of its points mapped by one full-system period."""
    curve = torus.poincare_curve
    field = system.first_order_field()
    starts = curve[:, :: curve.shape[1] // n_points]
    mapped = np.stack([stroboscopic_section(field, z, [torus.Omega, torus.eps], n_periods=1).final_state
                       for z in starts.T], axis=1)
    distance = curve_distance(curve, mapped)
    return distance.off_curve / distance.diameter


@pytest.fixture(scope="module")
def qo(tmp_path_factory):
    rom = reduce(beam(), master=(0, 1), order=3, resonance=(1, 2))
    study = Study(tmp_path_factory.mktemp("beam_qo"))
    po = frc_po(study, rom, (39.2, 39.7))
    # with the default first cycle (1e-3) and threshold (5e-4) the run steps over the collapse at
    # HB2 (closest cycle size 2.4e-3) and retraces the curve back to HB1
    branch = frc_qo(study, rom, "frc_po", amplitude=3e-3, collapse=4e-3)
    return rom, po, branch


def _torus_near(branch, omega, unstable):
    """The point nearest ``omega`` with ``unstable`` unstable multipliers, >= 5 points from any event."""
    events = np.array([p.index for p in branch.special_points])
    ok = [k for k in range(branch.n_points)
          if branch.column("n_unstable")[k] == unstable and np.min(np.abs(events - k)) >= 5]
    return min(ok, key=lambda k: abs(branch.column("Omega")[k] - omega))


@pytest.mark.slow
def test_frc_qo_from_hb1_ends_at_hb2(qo):
    # the run ends (EP) on its last cycles; their extrapolated collapse point
    # (contcore_recipes.collapse) is the FRC-PO's HB2, found by the fixed points' HB test
    _, po, branch = qo
    hb2 = max(po.special("HB"), key=lambda p: p.params["Omega"])
    end = collapse_of(branch)
    assert branch.special_points[-1].kind == "EP"
    assert end.hopf == hb2.label
    # measured 4.3e-9 (error estimate 3.4e-7, fit residual 4.6e-10), extrapolated over 5.1e-5
    assert end.omega == pytest.approx(hb2.params["Omega"], abs=1e-6)


@pytest.mark.slow
def test_frc_qo_pd_and_sn_counts(qo):
    """Measured 20 PD (paper 20) and 16 SN (paper 20) between HB1 and HB2."""
    _, _, branch = qo
    assert len(branch.special("PD")) == 20
    assert len(branch.special("SN")) == 16


@pytest.mark.slow
@pytest.mark.parametrize("omega, unstable", [(39.4599, 1), (39.48, 0)], ids=["G", "H"])
def test_predicted_tori_are_invariant_under_the_full_period_map(qo, omega, unstable):
    rom, _, branch = qo
    torus = torus_of_point(rom, branch, _torus_near(branch, omega, unstable))
    error = period_map_invariance(beam(), torus)
    assert error < 1e-3  # measured 7.6e-5 (G, Omega 39.45989) and 2.1e-4 (H, 39.47993)


def section_distances(system, torus, x0, n_periods):
    """Relative distance of each full-system stroboscopic point from ``x0`` to the torus' curve."""
    curve = torus.poincare_curve
    points = stroboscopic_section(system.first_order_field(), x0, [torus.Omega, torus.eps],
                                  n_periods=n_periods, rtol=1e-8, atol=1e-12).states
    diameter = curve_distance(curve, curve).diameter
    return np.array([curve_distance(curve, points[:, k : k + 1]).off_curve for k in range(n_periods)]) / diameter


@pytest.mark.slow
def test_unstable_torus_g_is_left_by_the_full_model(qo):
    """ROM multiplier 27 per cycle period (T_s = 135, 850 forcing periods): over 1500 periods a
    start on the predicted curve drifts away by more than two orders of magnitude."""
    rom, _, branch = qo
    torus = torus_of_point(rom, branch, _torus_near(branch, 39.4599, 1))
    d = section_distances(beam(), torus, torus.initial_state, 1500)
    assert d[-100:].max() > 20 * d[:10].max()  # measured 9.2e-5 -> 0.106


@pytest.mark.slow
def test_stable_torus_h_attracts_the_full_model(qo):
    """ROM multipliers 0.21 per cycle period (T_s = 157, 1000 forcing periods): a start 5 % off
    the predicted curve first drifts (transient, largest distance 0.036 near period 400), then
    comes back at the predicted rate (factor 5.6 over the last 1050 periods; ROM: 5.3)."""
    rom, _, branch = qo
    torus = torus_of_point(rom, branch, _torus_near(branch, 39.48, 0))
    centre = torus.poincare_curve.mean(axis=1)
    d = section_distances(beam(), torus, centre + 0.95 * (torus.initial_state - centre), 1500)
    blocks = np.array([b.max() for b in np.array_split(d, 10)])
    assert blocks[-1] < 0.3 * blocks.max()  # measured 0.0065 / 0.0364
    assert blocks[-1] < d[0]  # measured 0.0065 < 0.0097
