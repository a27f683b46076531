"""The beam's reduced model does not depend on the gauge of the resonant solves (docs/fidelity.md).

The beam's 1:2 resonance is detuned (``2 lambda_1`` is 1.3e-4 relative from ``lambda_2``, above
``EXACT_RESONANCE_TOL``), so no homological solve is singular and SSMTool's minimum-norm choice
is the regular solve, which ``u_i^* b_m = 0`` makes the normal-form one: the two gauges give the
same parametrisation ``W`` and reduced dynamics ``R``.  On the two-dof system, whose resonance is
exact, the same comparison differs by 4 % in ``W`` and 1 % in ``R`` (``tests/plugins/ssm/test_gauge.py``).
"""

import numpy as np

from contcore_beam import beam
from contcore_ssm import reduce


def test_both_gauges_give_the_same_reduced_model_on_the_detuned_resonance():
    ssm = {gauge: reduce(beam(), master=(0, 1), order=3, resonance=(1, 2), gauge=gauge).ssm
           for gauge in ("ssmtool", "normal-form")}
    np.testing.assert_allclose(ssm["ssmtool"].W, ssm["normal-form"].W, rtol=0, atol=1e-10 * np.abs(ssm["ssmtool"].W).max())
    np.testing.assert_allclose(ssm["ssmtool"].R, ssm["normal-form"].R, rtol=0, atol=1e-10 * np.abs(ssm["ssmtool"].R).max())
