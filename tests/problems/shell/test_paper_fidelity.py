"""A nonlinear number of the paper's shell that is converged in the SSM order (issue #14, docs/fidelity.md).

The HB points of the shell's FRC-PO (eps = 0.03; paper Sect. 5: "two HB and four SN points")
are Neimark-Sacker points of the full 1320-DOF model.  They are physical predictions of the
reduced model, not truncation artifacts: the O(3) and O(5) reduced models (the paper's order)
put them at the same Omega to 7e-7 relative (measured 148.912528 / 148.912626 and
149.789242 / 149.789213), and both agree with the full model's NS points computed without
the SSM, by harmonic balance of the 1320-DOF equations (H = 3, 115 points over [144, 153],
`benchmarks/bench_shell_hb.py 3 600 factorised`, table in docs/benchmarks.md: NS 148.91157 and
149.78807), to 6e-6 / 8e-6 relative.  The bound 3e-5 is the largest difference of that run's
six special points from the SSM's (at the 1.3 mm fold, where H = 3 is least converged).

The shell's resonance is detuned (1.1e-3), so the two gauges give the same model here (tested
below at O(3): ``W`` and ``R`` to 1e-10 of their size, measured 6e-12 / 7e-14); the paper's one
is used.  Cost: three reductions (0.6 s, 0.6 s, 4.5 s CPU) and two short equilibrium runs.
"""

import attrs
import numpy as np
import pytest

from contcore import Study
from contcore_ep import equilibrium_problem
from contcore_recipes.frc import PO_SETTINGS
from contcore_ssm import reduce

FULL_MODEL_NS = (148.91157, 149.78807)  # harmonic balance of the full model, H = 3 (docs/benchmarks.md)
# the branch through both HB points from just above the left peak's fold (147.544) to above HB2;
# the HB points are located by the kernel's event location whatever the step, so the steps may
# be five times the recipe's (the FRC-PO over the whole window costs 5 times more)
START, WINDOW = 147.6, (147.6, 150.2)
SETTINGS = attrs.evolve(PO_SETTINGS, hmax=0.25)


@pytest.fixture(scope="module")
def hopf_points(paper_system, tmp_path_factory):
    """``{order: (HB1, HB2)}`` of the FRC-PO of the O(3) and O(5) reduced models.

    Newton from the linear response reaches the fixed point at 147.6 at O(3); the O(5) start is
    Newton's from the O(3) fixed point (the linear response is too far from it so near the peak).
    """
    found, guess = {}, None
    for order in (3, 5):
        rom = reduce(paper_system, master=(0, 1), order=order, resonance=(1, 2), gauge="ssmtool")
        guess = rom.initial_fixed_point(START, guess=guess)
        problem = equilibrium_problem(rom.cartesian, guess, [START, rom.eps])
        study = Study(tmp_path_factory.mktemp(f"shell_hb_o{order}"), save_every=100_000)
        branch = study.run("frc_po", problem, ("Omega",), bounds={"Omega": WINDOW}, settings=SETTINGS)
        found[order] = np.sort([p.params["Omega"] for p in branch.special("HB")])
    return found


def test_shell_hopf_points_are_converged_in_the_ssm_order(hopf_points):
    assert hopf_points[3].size == hopf_points[5].size == 2
    np.testing.assert_allclose(hopf_points[3], hopf_points[5], rtol=5e-6)


@pytest.mark.parametrize("order", (3, 5))
def test_shell_hopf_points_are_the_full_models_neimark_sacker_points(hopf_points, order):
    np.testing.assert_allclose(hopf_points[order], FULL_MODEL_NS, rtol=3e-5)


def test_both_gauges_give_the_same_shell_model_on_the_detuned_resonance(paper_system):
    """No resonant solve is singular on the detuned resonance: SSMTool's minimum-norm solve is the
    regular one, which is the normal-form one (docs/fidelity.md, "Which gauge the resonances see")."""
    ssm = {gauge: reduce(paper_system, master=(0, 1), order=3, resonance=(1, 2), gauge=gauge).ssm
           for gauge in ("ssmtool", "normal-form")}
    for part in ("W", "R"):
        a, b = getattr(ssm["ssmtool"], part), getattr(ssm["normal-form"], part)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.abs(a).max())
