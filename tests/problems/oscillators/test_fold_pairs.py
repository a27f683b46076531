"""Fold pairs of a reduced model's FRC are not lost to the step size (issue #14).

Two folds inside one continuation step leave no sign change of the fold test.  The ROM's
FRC-PO of the two coupled oscillators (O(3), the paper's gauge) at ``eps = 0.00072`` sits just
above the cusps where its two fold pairs are born (below ``eps = 0.0007`` the FRC-PO has no
fold): the left pair is 2.6e-4 apart in ``Omega`` and the right pair 8e-6.  The reference is
independent of the fold test: the turning points of ``Omega`` counted from the stored points
of a run with ten times smaller steps than the recipe's.  Steps long enough to cross the whole
resonance peak (from 3x the recipe's ``hmax``) are refused by the recipe's chord check
(``Settings.chord_probes``, :mod:`contcore.chord_check`).  ``docs/fidelity.md`` ("Fold pairs and
the step size") has the measurements.
"""

import attrs
import numpy as np
import pytest

from contcore import Study
from contcore_oscillators.two_dof import two_dof
from contcore_recipes import frc_po
from contcore_recipes.frc import PO_SETTINGS
from contcore_ssm import reduce

EPS = 0.00072
WINDOW = (0.7, 1.1)


@pytest.fixture(scope="module")
def rom():
    return reduce(two_dof(eps=0.01), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")


def _run(rom, folder, hmax, chord_probes=PO_SETTINGS.chord_probes):
    settings = attrs.evolve(PO_SETTINGS, hmax=hmax, h0=min(hmax, PO_SETTINGS.h0), max_steps=5000,
                            chord_probes=chord_probes)
    return frc_po(Study(folder, save_every=10**6), rom, WINDOW, eps=EPS, settings=settings, outputs=())


def _turning_points(branch):
    """``Omega`` at the stored points where it changes direction, the located special points
    left out: the count and the places come from the continuation steps alone, not from any
    test function."""
    located = {p.index for p in branch.special_points}
    w = branch.column("Omega")[[i for i in range(branch.n_points) if i not in located]]
    d = np.diff(w)
    turns = np.flatnonzero(np.sign(d[1:]) != np.sign(d[:-1]))
    return np.sort(w[turns + 1])


@pytest.fixture(scope="module")
def reference(rom, tmp_path_factory):
    # without the chord check: the reference owes nothing to it either
    return _turning_points(_run(rom, tmp_path_factory.mktemp("dense"), PO_SETTINGS.hmax / 10, chord_probes=0))


def test_the_dense_run_resolves_two_fold_pairs_just_above_their_cusps(reference):
    assert reference.size == 4
    gaps = np.diff(reference)[[0, 2]]  # within the left pair, within the right pair
    assert np.all(gaps < 3e-4) and gaps[1] < 1e-5


@pytest.mark.parametrize("factor", [1, 2])
def test_the_recipes_step_and_twice_it_find_every_fold_of_the_pairs(rom, reference, tmp_path, factor):
    branch = _run(rom, tmp_path, factor * PO_SETTINGS.hmax)
    folds = np.sort([p.params["Omega"] for p in branch.special("SN")])
    assert folds.size == reference.size
    # each located fold lies within the dense run's Omega spacing at its turning point
    np.testing.assert_allclose(folds, reference, atol=2e-6)
    assert len(branch.special("HB")) == 2


@pytest.mark.parametrize("factor", [3, 5])
def test_three_and_five_times_the_recipes_step_find_the_folds(rom, reference, tmp_path, factor):
    # from 3x on, one step of a run without the chord check crosses the whole resonance peak
    # (16 points, no HB, no SN: docs/fidelity.md); the recipe's midpoint probe refuses it
    assert PO_SETTINGS.chord_probes >= 1
    branch = _run(rom, tmp_path, factor * PO_SETTINGS.hmax)
    folds = np.sort([p.params["Omega"] for p in branch.special("SN")])
    assert folds.size == reference.size and branch.settings["work"]["chord_refusals"] >= 1
    np.testing.assert_allclose(folds, reference, atol=2e-6)
    assert len(branch.special("HB")) == 2
