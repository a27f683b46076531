"""The shell's FRC-PO by shooting (``contcore_shell.full_frc``) on a coarse panel."""

import attrs
import numpy as np
import pytest

from contcore import Study
from contcore.errors import ProblemSpecError
from contcore_shell.full_frc import SHOOTING_SETTINGS, frc_po_shooting, linear_response_state
from contcore_shell.shell_model import shell

OMEGA, EPS = 100.0, 1e-3  # far below omega_1 = 149.9: the response is linear


@pytest.fixture(scope="module")
def coarse():
    return shell(n_width=2, n_length=4)


def _start_amplitude(system, tmp_path, steps_per_period, max_steps=0):
    study = Study(tmp_path / str(steps_per_period))
    settings = attrs.evolve(SHOOTING_SETTINGS, max_steps=max_steps, h0=0.05)
    (run,) = frc_po_shooting(study, system, (OMEGA, OMEGA + 1.0), eps=EPS, steps_per_period=steps_per_period,
                             length=1e-6, settings=settings)
    return study.load(run)


def _linear_amplitude(system):
    linear = linear_response_state(system, OMEGA, EPS)
    weights = system.output_weights("z_out1")
    t = np.linspace(0, 2 * np.pi, 2001)
    a, b = linear[: system.n] @ weights, linear[system.n :] @ weights / OMEGA
    return np.max(np.abs(a * np.cos(t) + b * np.sin(t)))


def test_run_continues_from_the_window_end(coarse, tmp_path):
    branch = _start_amplitude(coarse, tmp_path, 40, max_steps=2)
    assert branch.name == "frc_po_full.up" and branch.n_points == 3
    assert np.all(np.diff(branch.column("Omega")) > 0)
    assert np.all(branch.column("n_unstable") == 0)


def test_start_orbit_converges_to_the_linear_response_at_second_order(coarse, tmp_path):
    exact = _linear_amplitude(coarse)
    errors = [abs(_start_amplitude(coarse, tmp_path, n).column("amp.z_out1")[0] / exact - 1) for n in (40, 80)]
    # Newmark O(h^2) error of the discrete response and its sampling: measured 2.7e-3, 6.8e-4
    assert errors[1] < 1e-3
    assert errors[0] / errors[1] == pytest.approx(4.0, abs=0.5)


def test_bad_window_is_named(coarse, tmp_path):
    with pytest.raises(ProblemSpecError, match="omega_range"):
        frc_po_shooting(Study(tmp_path), coarse, (101.0, 100.0))
    with pytest.raises(ProblemSpecError, match="ends"):
        frc_po_shooting(Study(tmp_path), coarse, (100.0, 101.0), ends=("middle",))
