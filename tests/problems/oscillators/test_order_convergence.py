"""Convergence in the SSM order of the two-dof FRC-PO at eps = 0.03 toward the full system.

At eps = 0.03 (three times the paper's Fig. ep_x1_X2 forcing) the reference is the full
first-order system ``two_dof(eps=0.03).first_order_field()`` continued by forced collocation
(``contcore_po``), independent of the SSM.  Compared: the amplitude ``max_t |x1|`` on the stable
low-amplitude branch (from Omega = 0.7 up to 0.9, the full run's points), and the frequency of
that branch's fold near 0.923.  At this forcing the right peak leans past 1.1 and the left
branch folds back at 0.923, so the ROM runs from 0.6 over [0.6, 1.1] have no HB point.
"""

import numpy as np
import pytest

from contcore import Settings, Study, continuation
from contcore_oscillators.two_dof import two_dof
from contcore_po import forced_periodic_orbit
from contcore_recipes import frc_po
from contcore_ssm import reduce

EPS = 0.03
ORDERS = (3, 5, 7)


def full_system_frc(start, omega_range, direction, ntst=40):
    """Periodic orbits of the full first-order system from the linear response at ``start``."""
    field = two_dof(eps=EPS).first_order_field()
    t = np.arange(64) * 2 * np.pi / start / 64
    amplitude = EPS / (1 - start**2)
    samples = np.array([amplitude * np.cos(start * t), 0 * t, -amplitude * start * np.sin(start * t), 0 * t])
    problem = forced_periodic_orbit(field, samples, [start, EPS], ntst=ntst, ncol=4)
    return continuation(problem, active=("Omega",), bounds={"Omega": omega_range},
                        settings=Settings(h0=0.01, hmax=0.5, directions=(direction,), max_steps=3000))


def monotone_start(omega, amp):
    """``(Omega, amp)`` from the first point up to the first turning point of ``Omega``, sorted in Omega."""
    turn = np.flatnonzero(np.diff(np.sign(np.diff(omega))) != 0)
    end = turn[0] + 1 if turn.size else omega.size - 1
    order = np.argsort(omega[: end + 1])
    return omega[: end + 1][order], amp[: end + 1][order]


def full_amplitude(branch):
    """``max |x1|`` over the collocation base points (161 of them: sampling error < 2e-4 relative)."""
    return np.array([np.max(np.abs(u[: (u.size // 4) * 4].reshape(-1, 4)[:-1, 0]))
                     for u in branch.solutions])


@pytest.fixture(scope="module")
def full():
    """From Omega = 0.7 up: the low-amplitude branch to its fold near 0.923 (and back down)."""
    return full_system_frc(0.7, (0.7, 1.1), +1)


@pytest.fixture(scope="module")
def roms(tmp_path_factory):
    study = Study(tmp_path_factory.mktemp("order"))
    return {order: frc_po(study, reduce(two_dof(eps=EPS), master=(0, 1), order=order, resonance=(1, 2)),
                          (0.6, 1.1), name=f"o{order}", outputs=("x1",))
            for order in ORDERS}


def amplitude_errors(full, runs, omega_max=0.9):
    """Max relative ``|x1|`` error per order on the stable low-amplitude branch, ``Omega in [0.7, omega_max]``."""
    omega, amp = monotone_start(full.column("Omega"), full_amplitude(full))
    _, unstable = monotone_start(full.column("Omega"), full.column("n_unstable"))
    keep = (unstable == 0) & (omega <= omega_max)
    errors = {}
    for order, run in runs.items():
        om_r, amp_r = monotone_start(run.column("Omega"), run.column("amp.x1"))
        errors[order] = float(np.max(np.abs(np.interp(omega[keep], om_r, amp_r) - amp[keep]) / amp[keep]))
    return errors


def _fold(branch):
    (sn,) = [p.params["Omega"] for p in branch.special("SN") if p.params["Omega"] > 0.8]
    return sn


@pytest.mark.slow
def test_amplitude_error_of_the_low_amplitude_branch_is_the_order_independent_forcing_floor(full, roms):
    """Measured 1.228 %, 1.235 %, 1.235 % at O(3), O(5), O(7): off the internal resonance the
    response is the forced one, whose error is that of the leading-order non-autonomous part
    (spec ssm.md 8.7), which no autonomous order removes."""
    errors = amplitude_errors(full, roms)
    assert abs(errors[5] - errors[7]) < 1e-3 * errors[7]
    assert abs(errors[3] - errors[7]) < 2e-2 * errors[7]
    assert errors[7] < 0.015


@pytest.mark.slow
def test_fold_frequency_converges_with_the_order(full, roms):
    reference = _fold(full)
    errors = {order: abs(_fold(run) - reference) / reference for order, run in roms.items()}
    # measured: full 0.922874; relative errors 2.108e-3, 1.750e-3, 1.744e-3 (toward the same floor)
    assert errors[3] > errors[5] > errors[7]
    assert errors[5] - errors[7] < 0.1 * (errors[3] - errors[5])
