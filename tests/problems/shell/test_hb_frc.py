"""The shell's harmonic-balance FRC-PO setting (``contcore_shell.hb_frc``) on a coarse panel."""

import numpy as np
import pytest

from contcore import Study
from contcore_shell import plugin
from contcore_shell.hb_frc import SHELL_HARMONICS, frc_po_balance
from contcore_shell.shell_model import shell

OMEGA = (100.0, 101.0)  # far below omega_1 = 149.9: one orbit, near-linear


@pytest.fixture(scope="module")
def coarse():
    return shell(n_width=2, n_length=4)


def test_the_shell_runs_method_hb_in_its_own_setting():
    (defaults,) = plugin.contcore_problem_defaults()
    assert defaults.full_hb is frc_po_balance


@pytest.mark.parametrize("harmonics", [None, 2])
def test_one_run_from_the_lower_end_with_the_shells_harmonics(coarse, tmp_path, harmonics):
    study = Study(tmp_path)
    assert frc_po_balance(study, coarse, OMEGA, harmonics=harmonics, max_steps=2) == ["frc_po_hb.up"]
    branch = study.load("frc_po_hb.up")
    assert branch.n_points == 3 and np.all(np.diff(branch.column("Omega")) > 0)
    # one state of n (2 H + 1) Fourier coefficients (H = 3 unless told) and the two parameters
    h = SHELL_HARMONICS if harmonics is None else harmonics
    assert branch.point(1).u.size == coarse.n * (2 * h + 1) + 2
