"""Curved-beam figures of paper Sect. 4 (group ``beam``): each runs with ``quick=True``, writes its
PNGs and gets one number right against something computed independently of the example.
"""

from __future__ import annotations


import numpy as np
import pytest
from tests.examples.runner import run


def test_beam_schematic_modes_have_the_rom_spectrum_frequencies(tmp_path):
    from contcore_beam import beam
    from contcore_ssm import reduce

    result = run("fig_beam", tmp_path)
    # the SSM's linear spectrum of the damped first-order system (C = 2 mu I): |lambda_j| is the
    # undamped frequency; computed by the reduction, not by the schematic's eigh of K + H
    rom = reduce(beam(), master=(0, 1), order=3, resonance=(1, 2))
    undamped = np.abs(rom.spectrum.eigenvalues[:2])
    np.testing.assert_allclose(result["omega"], undamped, rtol=1e-10)  # measured 1e-15
    # paper Sect. 4.1: omega_1 = 39.4784, omega_2 = 78.9580 (printed to 4 decimals)
    np.testing.assert_allclose(result["omega"], [39.4784, 78.9580], atol=5e-5)
    # the lowest mode is the antisymmetric sin(2 pi xi), untouched by the curvature (closed form)
    exact = np.sin(2 * np.pi * result["xi"])
    assert np.max(np.abs(result["mode_shapes"][0] - exact)) < 1e-12


@pytest.mark.slow  # about 30 s quiet, 56 s on a loaded machine: four full-system runs and Lyapunov exponents
def test_coexisting_attractors_full_system_stays_on_the_rom_sections(tmp_path):
    result = run("fig_chaos_isola", tmp_path)
    for torus, chaos, published in zip(result["torus"], result["chaos"], (0.0038, 0.0041)):
        # full 10-dim Galerkin model (DOP853) from the predicted section point, 60 forcing periods:
        # distance to the ROM's torus curve / its diameter, measured 3.6e-3 (E) and 2.9e-3 (F)
        assert torus["distance"].max() < 1e-2
        # chaotic: distance to the nearest of 4000 ROM section points / their diameter,
        # measured 1.1e-2 and 3.9e-3 (the cloud's spacing is part of it)
        assert chaos["distance"].max() < 3e-2
        # a strange attractor: positive maximum exponent (quick: 3000 time units after 3000 of
        # transient, measured 3.27e-3 and 4.03e-3; paper 0.0038 and 0.0041)
        # (a torus would give 0: its finite-time estimate decays like 1/t)
        assert chaos["lyapunov"] == pytest.approx(published, rel=0.3)


@pytest.mark.slow
def test_isola_torus_at_e_is_where_the_full_system_goes(tmp_path):
    result = run("fig_isola_q2_L3", tmp_path)
    # the full 10-dim Galerkin model, started on the predicted section curve of the stable torus
    # E (first point of Isola1), 10 + 60 forcing periods: distance / curve diameter, measured 3.6e-3
    check = result["torus_check_E"]
    assert check["n_unstable"] == 0
    assert check["max_distance_to_diameter"] < 1e-2
    # paper Sect. 4.4: each isola has 4 SN and 2 PD points (the isolas close; gaps 9.5e-3, 1.4e-2)
    for isola in result["isolas"]:
        assert isola["closed"]
        assert (len(isola["SN"]), len(isola["PD"])) == (4, 2)


def _monodromy_by_integration(field, x0, p, period):
    """``Phi(T)`` of ``Phi' = f_x(x(t), p) Phi``, ``Phi(0) = I``, integrated with the orbit (DOP853)."""
    from scipy.integrate import solve_ivp

    n = field.dim

    def rhs(t, y):
        phi = y[n:].reshape(n, n)
        return np.concatenate([field.f(y[:n], p), (field.dfdx(y[:n], p) @ phi).ravel()])

    sol = solve_ivp(rhs, (0.0, period), np.concatenate([x0, np.eye(n).ravel()]), method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return sol.y[n:, -1].reshape(n, n)


@pytest.mark.slow  # about 35 s: two isolas (collocation, 260 points) and two 50-point fold curves
def test_fold_curve_ends_have_a_double_multiplier_one_by_direct_integration(tmp_path):
    from contcore_beam import beam
    from contcore_ssm import reduce

    result = run("fig_isolapo2SN", tmp_path)
    field = reduce(beam(), master=(0, 1), order=3, resonance=(1, 2)).cartesian
    for curve in result["curves"]:
        end = curve["end"]
        # a fold cycle away from the start SN1 / SN7 (measured |eps - 0.01| = 1.4e-3 and 1.2e-4:
        # the second curve turns at an eps maximum, 0.010127, within its 25 steps)
        assert abs(end["eps"] - 0.01) > 5e-5
        mu = np.linalg.eigvals(_monodromy_by_integration(field, end["x0"], np.array([end["Omega"], end["eps"]]),
                                                         end["T"]))
        near = mu[np.argsort(np.abs(mu - 1.0))]
        # trivial multiplier and the fold's: a Jordan block at 1, split to 1 +- 0.05 by the
        # orbit's collocation error (the integrated orbit closes to 2e-5 only), but the pair's
        # mean stays at 1 (measured 1 + 1.1e-3 and 1 - 2.4e-3); the other two are ~1e-4
        assert abs(np.mean(near[:2]) - 1.0) < 5e-3
        assert np.max(np.abs(near[2:])) < 1e-2


@pytest.mark.slow  # about 40 s: two isolas, two 50-point fold curves, two level runs at eps = 0.01
def test_level_run_from_the_fold_cycle_finds_the_isolas_folds(tmp_path):
    result = run("fig_isolapo2SN_3D", tmp_path)
    for panel in result["panels"]:
        # the eps = 0.01 branch starts from the fold curve's cycle at its UZ point (not from the
        # simulated attractor as the isola did): its own SN test locates the isola's folds again
        # (its start fold is not an event of its own run); measured agreement 1e-9
        level, isola = np.array(panel["level_SN"][0.01]), np.array(panel["isola_SN"])
        assert level.size >= 3
        assert np.max(np.min(np.abs(level[:, None] - isola[None, :]), axis=1)) < 1e-6
