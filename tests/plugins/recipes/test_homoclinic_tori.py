"""Sampled ROM cycles, their section curves and the saddle (contcore_recipes.homoclinic_tori)."""

import attrs
import numpy as np
import pytest

from contcore import Study
from contcore.errors import ProblemSpecError
from contcore_dynamics import integrate
from contcore_recipes.homoclinic import APPROACH_SETTINGS
from contcore_recipes.homoclinic_tori import (
    cycle_nodes,
    distance_to_curve,
    eps_level_crossings,
    eps_minimum_before_return,
    homoclinic_approach,
    saddle_fixed_point,
    section_curve,
)


@pytest.fixture(scope="module")
def approach(tmp_path_factory, rom3):
    study = Study(tmp_path_factory.mktemp("homoclinic_tori"), save_every=1000)
    return homoclinic_approach(study, rom3, period=220.0, sample_periods=(200.0, 210.0), ntst=40,
                               settings=attrs.evolve(APPROACH_SETTINGS, hmax=5.0, max_steps=300))


def test_samples_are_the_labelled_periods_and_the_end(approach):
    periods = [q.params["T"] for q in approach.samples]
    assert periods[-1] == pytest.approx(220.0, rel=1e-12)
    assert {200.0, 210.0} <= {round(t, 9) for t in periods[:-1]}  # the cycles start at T_s = 193.6
    assert periods == sorted(periods)


def test_section_curve_holds_the_rom_trajectory_mapped_to_the_section(approach, rom3):
    q = approach.samples[-1]
    times, states = cycle_nodes(rom3.cartesian, q)
    assert times[0] == 0.0 and times[-1] < q.params["T"]
    p = [q.params["Omega"], q.params["eps"]]
    # the reduced flow from one node: after T_s it is back (a cycle), and every state on the
    # way maps onto the section curve (any time of the cycle is a point of the torus' curve)
    t_eval = np.linspace(0.0, q.params["T"], 23)
    traj = integrate(rom3.cartesian, states[:, 0], p, (0.0, q.params["T"]), t_eval=t_eval)
    assert np.linalg.norm(traj.state[:, -1] - states[:, 0]) < 1e-6 * np.linalg.norm(states[:, 0])
    curve = section_curve(rom3, q, n_refine=16)
    points = rom3.poincare_points(traj.state, p[0], p[1])
    size = np.ptp(curve, axis=1).max()
    # measured 1.4e-5 of the curve size (polygon through 16 samples per base-point gap)
    assert max(distance_to_curve(curve, z) for z in points.T) < 1e-4 * size


def test_saddle_is_a_fixed_point_with_two_unstable_eigenvalues(approach, rom3):
    hb = sorted(p.params["Omega"] for p in approach.po.special("HB"))
    omega = 0.5 * (hb[0] + hb[1])
    x = saddle_fixed_point(rom3, approach.po, omega)
    p = np.array([omega, rom3.eps])
    assert np.abs(rom3.cartesian.rhs(x, p)).max() < 1e-10
    assert np.sum(np.linalg.eigvals(rom3.cartesian.jacobian_x(x, p)).real > 0) == 2
    with pytest.raises(ProblemSpecError, match="between the HB points"):
        saddle_fixed_point(rom3, approach.po, hb[0] - 0.01)


def test_sample_periods_beyond_the_period_are_named(tmp_path, rom3):
    with pytest.raises(ProblemSpecError, match="sample_periods"):
        homoclinic_approach(Study(tmp_path), rom3, period=100.0, sample_periods=(150.0,))


class _Curve:
    """Columns of a two-direction curve run (what the level functions read)."""

    def __init__(self, omega, eps, direction):
        self._c = {"Omega": np.asarray(omega, float), "eps": np.asarray(eps, float),
                   "direction": np.asarray(direction)}

    def column(self, name):
        return self._c[name]


def test_level_crossings_per_direction_and_the_dip_between_them():
    # direction -1 rises from the start; direction +1 dips to 0.027 and returns at Omega = 0.9966
    curve = _Curve(omega=[1.0, 1.001, 1.002, 1.0, 0.999, 0.998, 0.997, 0.996],
                   eps=[0.03, 0.035, 0.04, 0.03, 0.028, 0.027, 0.029, 0.031],
                   direction=[-1, -1, -1, 1, 1, 1, 1, 1])
    assert eps_level_crossings(curve, 0.03) == pytest.approx([0.9965])
    assert eps_minimum_before_return(curve, 0.03) == pytest.approx(0.027)
    assert np.isnan(eps_minimum_before_return(curve, 0.02))


def test_distance_to_a_closed_polygon_includes_the_closing_segment():
    square = np.array([[0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]])
    assert distance_to_curve(square, np.array([0.0, 0.5])) == 0.0  # on the closing side
    assert distance_to_curve(square, np.array([0.5, 0.4])) == pytest.approx(0.4)
    assert distance_to_curve(square, np.array([2.0, 2.0])) == pytest.approx(np.sqrt(2.0))


def test_full_system_circle_turns_like_the_rom_cycle(approach, rom3):
    """eps = 0.01, T_s = 200, just past HB1: the full system's circle by Newton from the ROM curve.

    Its rotation number is the ROM's ``2 pi T / T_s`` within 1 % (measured 0.19793 vs 0.19976);
    the circle itself is 20 % larger than the ROM curve here, because the torus has just been
    born and its size grows like the square root of the distance to the (slightly different)
    Neimark-Sacker point of the full system: the figure test compares curves far from onset.
    """
    from contcore_recipes.homoclinic_tori import full_system_circle

    q = next(p for p in approach.samples if abs(p.params["T"] - 200.0) < 1e-6)
    circle, rho_rom = full_system_circle(rom3, q, n_modes=12)
    assert rho_rom == pytest.approx(2 * np.pi * (2 * np.pi / q.params["Omega"]) / 200.0, rel=1e-12)
    assert circle.rho == pytest.approx(rho_rom, rel=0.02)
    assert circle.residual_history[-1] < 1e-8 * np.abs(circle.points).max()
