"""Fig. verify PO_z1z2: the shell's SSM FRC-PO against the full model's shooting FRC."""


import numpy as np
import pytest
from tests.examples.runner import run


@pytest.mark.slow  # several minutes: O(5) reduction, FRC-PO and two shooting steps of 1320 DOF
def test_full_system_shooting_lies_on_the_ssm_curve(tmp_path):
    result = run("fig_verify_PO_z1z2", tmp_path)
    # Newmark's O(h^2) error at 200 steps per period is about 2.5e-3 here (1e-2 at 100 steps),
    # the SSM's own 1e-3 (test_ssm_validation, 500 steps)
    assert result["full"].n_points == 3
    assert np.max(result["gaps"]) < 5e-3
    assert np.all(result["full_stable"])  # below the first fold the orbits are stable
