"""The outer fold of the two-dof FRC-PO: a gauge artifact at the paper's truncation, a prediction with k raised.

Issue #14, docs/fidelity.md ("Outer SN of the FRC-PO"): at the paper's leading-order forcing
(``forcing_order=0``) the right fold of the FRC-PO at eps = 0.01 depends on the gauge of the
resonant solves (O(5): 1.078139 in SSMTool's gauge, 1.079908 in the normal-form gauge, 1.8e-3
apart); with the forced terms ``eps q^2`` the two gauges give the same fold (measured 1.077963
and 1.077926), which is the full system's fold (forced collocation of the full equations,
40 intervals, ``frc_po_full``: 1.078209, docs/fidelity.md) to 2.8e-4, the size of the
``eps^2`` part no ``k`` includes (O(7), ``k = 4``: 1.1e-4).  The inner fold (1.0378 in both) is
a turning point of the same runs.

The Tinf critical eps (the smallest eps of the family of cycles of period T = 1000 from HB1 at
eps = 0.03, docs/fidelity.md "Tinf critical eps and the homoclinic end A") is the most
gauge-sensitive number of the paper: 0.02318 (ssmtool) against 0.02789 (normal-form) at O(5),
``k = 0``, 4.7e-3 apart; with ``eps q^3`` the gauges agree to 2.9e-7 (0.02700; O(7), ``k = 4``:
0.02708 / 0.02709), which is the value the full system's tori support (docs/fidelity.md).
"""

import numpy as np
import pytest

from contcore import Study
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.homoclinic import (TINF_ADAPTATION, critical_eps, frc_po_from_above,
                                         large_period_cycles, tinf_curve)
from contcore_ssm import reduce

FULL_SYSTEM_OUTER_SN = 1.078209  # frc_po_full, forced collocation of the full system (docs/fidelity.md)
WINDOW = (1.03, 1.09)  # from above: the low branch, the inner fold 1.038, the middle branch, the outer fold


@pytest.fixture(scope="module")
def outer_folds(tmp_path_factory):
    """``{gauge: Omega}`` of the outer SN of the O(5), ``forcing_order=2`` reduced model."""
    found = {}
    for gauge in ("ssmtool", "normal-form"):
        rom = reduce(two_dof(eps=0.01), master=(0, 1), order=5, resonance=(1, 2), gauge=gauge, forcing_order=2)
        study = Study(tmp_path_factory.mktemp(f"outer_sn_{gauge}"), save_every=100_000)
        folds = [p.params["Omega"] for p in frc_po_from_above(study, rom, WINDOW).special("SN")]
        assert len(folds) == 2, folds
        found[gauge] = max(folds)
    return found


def test_gauges_give_the_same_outer_fold_once_the_forced_terms_are_raised(outer_folds):
    assert outer_folds["ssmtool"] == pytest.approx(outer_folds["normal-form"], abs=1e-4)


def test_outer_fold_with_the_forced_terms_is_the_full_systems(outer_folds):
    np.testing.assert_allclose(list(outer_folds.values()), FULL_SYSTEM_OUTER_SN, atol=5e-4)


@pytest.mark.slow  # two approaches to T = 1000 and their fixed-period families, adapted meshes: minutes each
def test_gauges_give_the_same_tinf_critical_eps_once_the_forced_terms_are_raised(tmp_path):
    """O(5), ``forcing_order=3``, T = 1000, the runs of ``benchmarks/nonautonomous_order.py --parts tinf``.

    Measured 0.0269954 (ssmtool) and 0.0269951 (normal-form), 2.9e-7 apart (314 s at load 8).
    """
    found = {}
    for gauge in ("ssmtool", "normal-form"):
        rom = reduce(two_dof(eps=0.03), master=(0, 1), order=5, resonance=(1, 2), gauge=gauge, forcing_order=3)
        study = Study(tmp_path / gauge, save_every=100_000)
        po = frc_po_from_above(study, rom, (0.8, 1.3))
        hb1 = int(np.argmin([p.params["Omega"] for p in po.special("HB")]))
        large_period_cycles(study, rom, "frc_po", hb=hb1, period=1000.0, ntst=60, adaptation=TINF_ADAPTATION)
        found[gauge] = min(critical_eps(tinf_curve(study, rom, "tinf_approach", adaptation=TINF_ADAPTATION)))
    assert found["ssmtool"] == pytest.approx(found["normal-form"], abs=1e-3), found
