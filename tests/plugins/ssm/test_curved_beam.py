"""Shallow curved beam (paper Sect. 4, spec ssm.md §6.2; system built here from the closed forms):
ROM periodic orbits against shooting on the full 10-dimensional system.  The beam's 1:2 resonance
is near, not exact (omega_2 / omega_1 = 2.0000307), so this exercises the bordered solves off
exact resonance.
"""

import logging

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor
from contcore_ssm import linear_spectrum, reduce

logger = logging.getLogger(__name__)


def curved_beam(n=5, a0=14.2365, mu=0.01, kappa=1.0, F=5.0, eps=0.01):
    j = np.arange(1, n + 1)
    Bd = -(j * np.pi) ** 2
    d = -8 * np.sqrt(2) * a0 * (1 - (-1.0) ** j) / (j * np.pi)
    K = np.diag((j * np.pi) ** 4) + kappa * np.outer(d, d)
    i_, a_ = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    i_, a_ = i_.ravel(), a_.ravel()
    rows2 = np.r_[i_, i_]
    cols2 = np.r_[np.stack([a_, i_], 1), np.stack([a_, a_], 1)]
    vals2 = np.r_[kappa * d[a_] * Bd[i_], 0.5 * kappa * Bd[a_] * d[i_]]
    T2 = PolynomialTensor(n=n, rows=rows2, cols=cols2, values=vals2)
    T3 = PolynomialTensor(n=n, rows=i_, cols=np.stack([a_, a_, i_, i_], 1)[:, :3], values=0.5 * kappa * Bd[a_] * Bd[i_])
    return MechanicalSystem(M=np.eye(n), C=2 * mu * np.eye(n), K=K, nonlinearity=(T2, T3),
                            forcing=HarmonicForcing(amplitude_cos=F * np.sqrt(2) * np.sin(j * np.pi / 4)), eps=eps,
                            outputs={"q1": 0, "q2": 1})


def _shoot(field, z0, Omega, eps, tol=1e-10):
    T, p, d = 2 * np.pi / Omega, np.array([Omega, eps]), z0.size

    def rhs(t, y):
        z, Phi = y[:d], y[d:].reshape(d, d)
        return np.concatenate([field.rhs(z, p, t), (field.jacobian_x(z, p, t) @ Phi).ravel()])

    for _ in range(15):
        sol = solve_ivp(rhs, (0, T), np.concatenate([z0, np.eye(d).ravel()]), method="DOP853",
                        rtol=1e-12, atol=1e-14)
        residual = sol.y[:d, -1] - z0
        if np.linalg.norm(residual) < tol * max(1.0, np.linalg.norm(z0)):
            break
        z0 = z0 - np.linalg.solve(sol.y[d:, -1].reshape(d, d) - np.eye(d), residual)
    else:
        raise AssertionError(f"shooting did not converge at Omega = {Omega}")
    t = np.linspace(0, T, 513)
    orbit = solve_ivp(lambda s, z: field.rhs(z, p, s), (0, T), z0, method="DOP853", rtol=1e-12,
                      atol=1e-14, t_eval=t)
    return np.max(np.abs(orbit.y[:2]), axis=1)


def test_beam_spectrum_matches_published_frequencies():
    spectrum = linear_spectrum(curved_beam())
    np.testing.assert_allclose(spectrum.frequencies,
                               np.sqrt(np.array([39.4784176, 78.9580458, 115.4765250, 157.9136704, 247.7943733]) ** 2
                                       - 0.01**2), rtol=2e-8)


# stable periodic orbits on the low-amplitude branches left of SN1 and right of the last SN,
# reached by Newton steps from the ends of the paper's range [39.2, 39.7]
PATHS = ((39.2, 39.25, 39.3), (39.7, 39.66, 39.62))


def _compare_along(path, orders, check):
    system = curved_beam()
    field = system.first_order_field()
    roms = {q: reduce(system, master=(0, 1), order=q, resonance=(1, 2)) for q in orders}
    guesses = {q: None for q in roms}
    for Omega in path:
        reference = None
        for q, rom in roms.items():
            x = rom.initial_fixed_point(Omega, guess=guesses[q])
            guesses[q] = x
            if Omega not in check:
                continue
            assert np.all(np.linalg.eigvals(rom.cartesian.jacobian_x(x, [Omega, 0.01])).real < 0)
            po = rom.periodic_orbit(x, Omega, n_samples=513)
            if reference is None:
                reference = _shoot(field, po.initial_state, Omega, 0.01)
            error = np.abs([rom.amplitude("q1", po), rom.amplitude("q2", po)] - reference) / reference
            logger.info("beam Omega %.3f O(%d): rel. errors q1 %.3e q2 %.3e", Omega, q, *error)
            # q2 is the forced mode; q1 (tiny, driven through the resonance) sees the eps-floor
            assert error[1] < 5e-4 and error[0] < 1e-2


def test_beam_rom_amplitude_matches_full_system_periodic_orbit():
    _compare_along(PATHS[0], (3,), check=(39.3,))


@pytest.mark.slow
@pytest.mark.parametrize("path", PATHS)
def test_beam_rom_amplitudes_match_full_system_along_both_branches(path):
    _compare_along(path, (3, 5), check=path)


def test_beam_forced_terms_remove_the_floor_of_the_unforced_mode():
    # O(3), Omega = 39.3: q1 (driven only through the resonance) has 0.43 % error at leading order,
    # 9e-6 with the eps q terms (docs/fidelity.md)
    system = curved_beam()
    errors = {}
    for k in (0, 1):
        rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), forcing_order=k)
        x = None
        for Omega in (39.2, 39.25, 39.3):
            x = rom.initial_fixed_point(Omega, guess=x)
        po = rom.periodic_orbit(x, 39.3, n_samples=513)
        if k == 0:
            reference = _shoot(system.first_order_field(), po.initial_state, 39.3, 0.01)
        errors[k] = np.abs([rom.amplitude("q1", po), rom.amplitude("q2", po)] - reference) / reference
    assert errors[0][0] > 2e-3
    assert errors[1][0] < 1e-4 and errors[1][1] < 5e-5
