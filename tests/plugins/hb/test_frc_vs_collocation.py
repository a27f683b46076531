"""Harmonic balance against forced collocation of the full systems: SN and NS frequencies."""

import numpy as np
import pytest

from contcore import Study
from contcore_beam.curved_beam import beam
from contcore_hb import frc_po_hb
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.full_system import frc_po_full


def _points(study, runs):
    return {kind: np.sort([p.params["Omega"] for r in runs for p in study.load(r).special(kind)])
            for kind in ("SN", "NS")}


@pytest.mark.slow
@pytest.mark.parametrize("system, window, harmonics, ntst", [
    (two_dof(), (0.9, 1.1), 7, 60),   # measured: 1e-11 relative
    (beam(), (39.2, 39.7), 7, 40),    # measured: 1e-12 relative
])
def test_bifurcation_frequencies_agree_to_1e_7(tmp_path, system, window, harmonics, ntst):
    study = Study(tmp_path, save_every=1000)
    hb = _points(study, frc_po_hb(study, system, window, harmonics=harmonics, ends=("hi",)))
    coll = _points(study, frc_po_full(study, system, window, ntst=ntst, ends=("hi",)))
    for kind in ("SN", "NS"):
        assert hb[kind].size == coll[kind].size >= 2
        assert np.allclose(hb[kind], coll[kind], rtol=1e-7, atol=0)


@pytest.mark.slow
def test_error_decreases_with_the_number_of_harmonics(tmp_path):
    """Two-dof fold frequency: the error against H = 10 falls by orders of magnitude from H = 2 to 7."""
    study = Study(tmp_path, save_every=1000)
    folds = {}
    for h in (2, 4, 7, 10):
        runs = frc_po_hb(study, two_dof(), (1.02, 1.1), harmonics=h, ends=("hi",), name=f"h{h}")
        folds[h] = np.sort([p.params["Omega"] for p in study.load(runs[0]).special("SN")])
    errors = [np.max(np.abs(folds[h] - folds[10]) / folds[10]) for h in (2, 4, 7)]
    assert errors[0] > 1e-3 > errors[1] > 1e-8 > errors[2]
