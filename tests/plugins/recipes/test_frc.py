"""The FRC recipes on the two-dof system (paper Sect. 3.1, O(3), eps = 0.01)."""

import numpy as np
import pytest

from contcore import Study
from contcore_oscillators.two_dof import two_dof
from contcore_recipes import frc_po, frc_qo
from contcore_ssm import reduce


@pytest.fixture(scope="module")
def rom():
    return reduce(two_dof(), master=(0, 1), order=3, resonance=(1, 2))


@pytest.fixture(scope="module")
def study(tmp_path_factory, rom):
    study = Study(tmp_path_factory.mktemp("frc"))
    frc_po(study, rom, (0.7, 1.1))
    return study


def test_frc_po_has_four_folds_and_two_hopf_points(study):
    po = study.load("frc_po")
    assert len(po.special("SN")) == 4 and len(po.special("HB")) == 2
    hb = sorted(p.params["Omega"] for p in po.special("HB"))
    assert 0.95 < hb[0] < 1.0 < hb[1] < 1.02
    n = po.columns["n_unstable"]
    between = (po.columns["Omega"] > hb[0] + 1e-4) & (po.columns["Omega"] < hb[1] - 1e-4) & (n > 0)
    assert between.any()


def test_orbit_amplitude_columns_match_direct_map_back(study, rom):
    po = study.load("frc_po")
    k = po.n_points // 3
    u, omega = po.solutions[k], po.columns["Omega"][k]
    response = rom.periodic_orbit(u[:4], omega, 0.01, n_samples=40001)  # max sampled to ~3e-9
    assert po.columns["amp.x1"][k] == pytest.approx(rom.amplitude("x1", response), rel=1e-6)
    assert po.columns["amp.x2"][k] == pytest.approx(rom.amplitude("x2", response), rel=1e-6)


def test_frc_qo_starts_at_hb1_and_records_the_graph_edge(study, rom):
    import attrs
    from contcore_recipes.frc import QO_SETTINGS

    qo = frc_qo(study, rom, "frc_po", settings=attrs.evolve(QO_SETTINGS, max_steps=60), ntst=40)
    hb1 = min(study.load("frc_po").special("HB"), key=lambda p: p.params["Omega"])
    # the first cycle has amplitude 1e-3: its frequency sits O(amplitude^2) off the Hopf point
    assert qo.columns["Omega"][0] == pytest.approx(hb1.params["Omega"], abs=1e-5)
    assert ("frc_po", "frc_qo") in study.graph.edges
    assert study.graph.edges["frc_po", "frc_qo"]["kind"] == "HB"
    amp = qo.columns["amp.x1"]
    assert np.all(np.isfinite(amp)) and amp[-1] > amp[0]
