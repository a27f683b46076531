"""SSM predictions of the beam FRC-PO against the full Galerkin model continued by forced collocation.

Paper Appendix B (Fig. verify PO_q1q2): the O(3) ROM's SN and HB points over ``Omega in
[39.2, 39.7]`` are the folds and Neimark-Sacker points of the full 10-dimensional first-order
model ``beam().first_order_field()``, here computed by ``contcore_po`` from the linear response,
independently of the SSM.
"""

import numpy as np
import pytest

from contcore import Settings, Study, continuation
from contcore_beam import beam
from contcore_po import forced_periodic_orbit
from contcore_recipes import frc_po
from contcore_ssm import reduce

OMEGA_RANGE = (39.2, 39.7)


def linear_response_samples(system, omega, m=64):
    """``(x, x')`` of the linear forced response ``(K - Omega^2 M + i Omega C) X = eps f`` at ``m`` times."""
    M, C, K = (np.asarray(a.toarray() if hasattr(a, "toarray") else a) for a in (system.M, system.C, system.K))
    X = np.linalg.solve(K - omega**2 * M + 1j * omega * C, system.eps * np.asarray(system.forcing.amplitude_cos))
    phase = np.exp(1j * omega * np.arange(m) * 2 * np.pi / omega / m)
    return np.vstack([np.outer(X, phase).real, np.outer(1j * omega * X, phase).real])


def turning_points(branch):
    """``Omega`` at the branch's interior local extrema of ``Omega`` (folds, whatever their label)."""
    omega = branch.column("Omega")
    interior = (np.diff(omega[:-1]) * np.diff(omega[1:])) < 0
    return omega[1:-1][interior]


@pytest.fixture(scope="module")
def full():
    system = beam()
    start = OMEGA_RANGE[0]
    problem = forced_periodic_orbit(system.first_order_field(), linear_response_samples(system, start),
                                    [start, system.eps], ntst=20, ncol=4)
    return continuation(problem, active=("Omega",), bounds={"Omega": OMEGA_RANGE},
                        settings=Settings(h0=0.01, hmax=0.5, directions=(1,), max_steps=3000))


@pytest.fixture(scope="module")
def rom3(tmp_path_factory):
    rom = reduce(beam(), master=(0, 1), order=3, resonance=(1, 2))
    return frc_po(Study(tmp_path_factory.mktemp("beam")), rom, OMEGA_RANGE)


def test_full_system_run_covers_the_range(full):
    assert full.status == "ok"
    assert full.column("Omega").max() == pytest.approx(OMEGA_RANGE[1])


def test_hopf_points_of_the_rom_are_neimark_sacker_points_of_the_full_system(rom3, full):
    hb = sorted(p.params["Omega"] for p in rom3.special("HB"))
    ns = sorted(p.params["Omega"] for p in full.special("NS"))
    assert len(hb) == 2 and len(ns) == 2
    np.testing.assert_allclose(hb, ns, rtol=1e-4)  # measured 1.0e-7 and 8.1e-8


def test_folds_of_the_rom_are_folds_of_the_full_system(rom3, full):
    """The full run labels its folds BP (see docs/problems/beam.md, Validation): compare located
    SN-test events of either label, and check each is a turning point of Omega."""
    sn = sorted(p.params["Omega"] for p in rom3.special("SN"))
    events = sorted(p.params["Omega"] for p in full.special("SN") + full.special("BP"))
    assert len(sn) == 4 and len(events) == 4
    np.testing.assert_allclose(sn, events, rtol=1e-4)  # measured 1.1e-5, 1.2e-6, 1.3e-6, 1.4e-5
    np.testing.assert_allclose(sorted(turning_points(full)), events, rtol=1e-4)
