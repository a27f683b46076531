"""More paper-figure examples: each runs with ``quick=True``, writes its PNGs, gets one number right.

The reference values are independent of the example's own continuation: the linear natural
frequency of the finite-element shell (an eigenvalue problem), the first HB point of the
FRC-PO, and the full system integrated from the SSM prediction.
"""

from __future__ import annotations


import numpy as np
import pytest
from tests.examples.runner import run


def test_frc_po_shell_brackets_the_linear_natural_frequency(tmp_path):
    result = run("fig_ep_z1_z2", tmp_path)
    assert len(result["SN"]) == 4 and len(result["HB"]) == 2
    assert all(148.5 < w < 150.0 for w in result["HB"])
    # the resonance peak bends around omega_1 (eigenvalue of K, M): the unstable window
    # HB1-HB2 and the inner folds SN2, SN3 enclose it, the first fold lies below it
    omega_1 = result["omega_1"]
    assert result["HB"][0] < omega_1 < result["HB"][1]
    assert result["SN"][1] < omega_1 < result["SN"][2]
    assert result["SN"][0] < omega_1


@pytest.mark.slow  # about 30 s: O(5) shell reduction, FRC-PO and 60 FRC-QO steps
def test_frc_qo_shell_starts_at_hb1_with_the_hopf_period(tmp_path):
    from contcore_shell import shell
    from contcore_ssm import reduce

    result = run("fig_HB2po_z1_z2", tmp_path)
    assert result["qo_start"] == pytest.approx(result["HB"][0], abs=1e-5)
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2))
    p = np.array([result["hb1_omega"], result["eps"]])
    eigenvalues = np.linalg.eigvals(rom.cartesian.jacobian_x(result["hb1_state"], p))
    hopf = eigenvalues[np.argmin(np.abs(eigenvalues.real))]
    # the first cycle (amplitude 1e-3) has the linearisation's period; measured rel. 4e-7
    assert result["qo_start_T"] == pytest.approx(2 * np.pi / abs(hopf.imag), rel=1e-4)
    assert len(result["SN"]) >= 1


@pytest.mark.slow
def test_psd_of_the_quasi_periodic_section_peaks_where_the_full_systems_does(tmp_path):
    result = run("fig_PSD_qusia", tmp_path)
    rom, full = result["dominant_frequency"]
    step = result["frequency_step"]
    # a torus, not a cycle locked to the forcing: the peak is away from frequency 0
    assert rom > 2 * step
    # measured: both at 0.02734 cycles per forcing period (7 bins of 1/256)
    assert abs(rom - full) <= step
    assert min(result["peak_power_fraction"]) > 0.99


def test_lyapunov_beam_attractor_is_chaotic_with_the_published_exponent(tmp_path):
    result = run("fig_lyapuv_ex2_chaos", tmp_path)
    running = result["running"]
    assert running[len(running) // 2 :].min() > 0.0
    # measured (quick, 5000 time units): final 3.83e-3, last-quarter range 22 % of it
    tail = running[3 * len(running) // 4 :]
    assert tail.max() - tail.min() < 0.3 * result["lyapunov"]
    # paper: 0.0038 (ROM and full system); the full 20000-unit run here gives 3.66e-3
    assert result["lyapunov"] == pytest.approx(0.0038, rel=0.3)


@pytest.mark.slow
def test_period2_torus_section_is_where_the_full_system_goes(tmp_path):
    result = run("fig_verify_L2_stable", tmp_path)
    # the Period2 branch leaves PD9 towards larger Omega (paper: between PD9 and PD10)
    assert result["Omega_PD9"] < result["Omega"] < 1.003
    size = np.ptp(result["rom_curve"], axis=1).max()
    distance = result["distance"]
    # measured (eps q^2 forcing terms, Omega = 1.00076): at most 3.7e-3 (0.53 % of the curve's
    # size 0.71), median 1.6e-3 over the second half, over 100 periods; at the paper's leading order 5.2e-2 (7.3 %)
    assert distance.max() < 0.03 * size
    # a stable torus: the full system does not drift off the predicted curve
    assert np.median(distance[len(distance) // 2 :]) < 0.01 * size
