"""Single-mode SSM of a conservative Duffing oscillator x'' + w0^2 x + k3 x^3 = 0: the backbone.

References: the small-amplitude expansion w(a) = w0 + 3 k3 a^2 / (8 w0) + O(a^4), and the exact
period T(a) = 4 int_0^{pi/2} du / sqrt(w0^2 + k3 a^2 (1 + sin^2 u) / 2) (energy conservation).
"""

import numpy as np
import pytest
from scipy.integrate import quad

from contcore_model import MechanicalSystem, PolynomialTensor
from contcore_ssm import reduce

W0, K3 = 1.3, 0.8


def _duffing():
    cubic = PolynomialTensor(n=1, rows=[0], cols=[[0, 0, 0]], values=[K3])
    return MechanicalSystem(M=[[1.0]], C=[[0.0]], K=[[W0**2]], nonlinearity=(cubic,), outputs={"x": 0})


def _rom_backbone(rom, rho):
    """(amplitude of x, frequency) of the SSM periodic orbit q = rho e^{i w t}."""
    freq = rom.master_eigenvalues[0].imag + sum(
        t.coefficient.imag * rho ** (t.order - 1) for t in rom.resonant_monomials
    )
    phase = np.linspace(0, 2 * np.pi, 4001)
    q = rho * np.exp(1j * phase)
    x = rom.ssm.evaluate(np.stack([q, np.conj(q)]))[0]
    return np.max(np.abs(x)), freq


def _exact_frequency(a):
    T = 4 * quad(lambda u: 1 / np.sqrt(W0**2 + 0.5 * K3 * a**2 * (1 + np.sin(u) ** 2)), 0, np.pi / 2,
                 epsabs=1e-13, epsrel=1e-12)[0]
    return 2 * np.pi / T


@pytest.fixture(scope="module")
def duffing_roms():
    return {q: reduce(_duffing(), master=(0,), order=q, resonance=(1,)) for q in (3, 5, 7)}


def test_conservative_reduced_dynamics_is_purely_rotational(duffing_roms):
    for term in duffing_roms[7].resonant_monomials:
        assert abs(term.coefficient.real) < 1e-14


def test_backbone_matches_small_amplitude_expansion(duffing_roms):
    rom = duffing_roms[3]
    for rho in (0.02, 0.04):
        a, freq = _rom_backbone(rom, rho)
        shift = freq - W0
        assert shift == pytest.approx(3 * K3 * a**2 / (8 * W0), rel=0.5 * a**2)


def test_backbone_converges_to_exact_frequency_with_order(duffing_roms):
    errors = []
    for q in (3, 5, 7):
        a, freq = _rom_backbone(duffing_roms[q], 0.25)
        errors.append(abs(freq - _exact_frequency(a)) / W0)
    assert errors[0] > 3 * errors[1] > 9 * errors[2]
    assert errors[2] < 1e-5
