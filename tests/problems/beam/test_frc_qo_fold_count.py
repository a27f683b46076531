"""Why the beam's FRC-QO has 16 SN at eps = 0.01 where the paper has 20 (issue 14, docs/fidelity.md).

The main branch's fold count is counted twice, by the SN test function and by the turning points
of ``Omega`` along the stored points; it changes with eps through the isolas: just below
eps = 0.01 the branch carries folds that at eps = 0.01 belong to the isolas of the paper's
Fig. isolapo2SN (windows [39.47, 39.476] and [39.482, 39.486]). The fold curve through such a
fold, continued in (Omega, eps), crosses eps = 0.01 inside its isola window and turns in eps
(EX) below 0.01, where the isola family meets the main branch.
"""

import attrs
import numpy as np
import pytest

from contcore import Study
from contcore_beam import beam
from contcore_recipes import frc_po, frc_qo, sn_curves
from contcore_recipes.curves import CURVE_SETTINGS
from contcore_ssm import reduce

ISOLA_WINDOWS = ((39.47, 39.476), (39.482, 39.486))  # paper Fig. isolapo2SN


def _turning_points(branch):
    w = branch.column("Omega")
    return np.flatnonzero(np.sign(np.diff(w[1:])) != np.sign(np.diff(w[:-1]))) + 1


def _in_windows(omega):
    return any(lo <= omega <= hi for lo, hi in ISOLA_WINDOWS)


@pytest.fixture(scope="module")
def below(tmp_path_factory):
    """FRC-QO from HB1 at eps = 0.0095 (O(3), the paper's gauge), to HB2."""
    rom = reduce(beam(eps=0.0095), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = Study(tmp_path_factory.mktemp("beam_qo_0095"), save_every=100000)
    frc_po(study, rom, (39.2, 39.7))
    branch = frc_qo(study, rom, "frc_po", amplitude=3e-3, collapse=4e-3)
    return rom, study, branch


@pytest.mark.slow  # a 1000-point FRC-QO: the two tests take 3.5 minutes together at load 7 on 2 cores (19 at load 15)
def test_below_eps_0_01_the_main_branch_carries_two_more_folds_in_the_isola_windows(below):
    _, _, branch = below
    assert branch.special_points[-1].kind == "EP"  # the collapse at HB2 (measured 39.50052)
    sn = [p.params["Omega"] for p in branch.special("SN")]
    turns = branch.column("Omega")[_turning_points(branch)]
    # measured 18 SN and 24 PD (eps = 0.01: 16 and 20), each SN a turning point to 1e-6
    assert len(sn) == len(turns) == 18
    assert np.max(np.min(np.abs(np.subtract.outer(sorted(sn), turns)), axis=1)) < 1e-5
    assert sorted(w for w in sn if _in_windows(w)) == pytest.approx([39.47410, 39.48291], abs=5e-5)


@pytest.mark.slow  # one fold curve of about 120 points
def test_the_extra_fold_is_an_isola_fold_at_eps_0_01(below):
    rom, study, branch = below
    (label,) = [p.label for p in branch.special("SN") if ISOLA_WINDOWS[0][0] <= p.params["Omega"] <= ISOLA_WINDOWS[0][1]]
    (name,) = sn_curves(study, rom, branch.name, labels=[label], eps_range=(0.009, 0.0115),
                        settings=attrs.evolve(CURVE_SETTINGS, max_steps=300), outputs=("q2",))
    curve = study.load(name)
    eps, omega = curve.column("eps"), curve.column("Omega")
    crossings = omega[np.flatnonzero(np.diff(np.sign(eps - 0.01)) != 0)]
    # no cusp between 0.0095 and 0.01: the fold persists to eps = 0.01 (measured at 39.47503),
    # inside Isola1's window, where the main branch has no fold from eps = 0.01 on (its 16 SN at
    # eps = 0.0105 and 0.011 all lie outside the windows)
    assert crossings.size == 1 and ISOLA_WINDOWS[0][0] < crossings[0] < ISOLA_WINDOWS[0][1]
    # and the curve turns in eps just below 0.01 (measured 0.00960, 0.00964): the isola meets the branch there
    turns = [p.params["eps"] for p in curve.special("EX")]
    assert turns and all(0.009 < e < 0.01 for e in turns)
