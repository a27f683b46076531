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


def test_harmonic_balance_figure_texts():
    """``--method hb``: title, axis labels and legend name harmonic balance and its H (drawn from two
    small real runs with the figure's output columns)."""
    import attrs

    from contcore import Settings
    from contcore.atlas import continuation
    from contcore_hb import harmonic_balance_orbit
    from contcore_oscillators.two_dof import two_dof
    from tests.examples.runner import load

    system = attrs.evolve(two_dof(), outputs={"z_out1": 0, "z_out2": 1})
    branch = continuation(harmonic_balance_orbit(system, 1.1, harmonics=2), ("Omega",),
                          settings=Settings(h0=0.01, hmin=0.01, hmax=0.01, max_steps=2, directions=(-1,)))
    ax = load("fig_verify_PO_z1z2").axes(branch, branch, "z_out2", "hb", 3)
    assert ax.get_title() == "FRC-PO of the shell: SSM O(5) vs full-system harmonic balance (H = 3)"
    assert ax.get_xlabel() == r"$\Omega$ [rad/s]"
    assert ax.get_ylabel() == r"$\Vert z_{out,2} \Vert_\infty$ [m]"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "SSM O(5)", "harmonic balance, stable", "harmonic balance, unstable"]
