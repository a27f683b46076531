"""Diagonally lumped facet mass with rotational inertia (spec shell_fe.md, Sects. 7, 11, 12)."""

import numpy as np
import pytest

from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.lumped_mass import BENDING_DOFS, MEMBRANE_DOFS, lumped_mass_diagonal

RHO_H = 27.0


def _geometries():
    rng = np.random.default_rng(4)
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.3, 0.9]]) + 0.2 * rng.standard_normal((4, 3, 2))
    return FacetGeometry.from_local_coordinates(xy)


def test_reference_membrane_masses(reference_triangle):
    m = lumped_mass_diagonal(reference_triangle, 1.0)[0, MEMBRANE_DOFS] / 0.4
    expected = [0.31607, 0.33328, 0.010733, 0.32496, 0.344036, 0.016495, 0.347306, 0.322685, 0.013422]
    assert np.allclose(m, expected, rtol=2e-5)


def test_reference_bending_masses(reference_triangle):
    m = lumped_mass_diagonal(reference_triangle, 1.0)[0, BENDING_DOFS] / 0.4
    expected = [0.30659, 0.003553, 0.007135, 0.346705, 0.003553, 0.014549, 0.346705, 0.011461, 0.002686]
    assert np.allclose(m, expected, rtol=2e-4)


def test_vertical_and_v_masses_each_sum_to_the_element_mass():
    geo = _geometries()
    m = lumped_mass_diagonal(geo, RHO_H)
    m0 = RHO_H * geo.area
    assert np.allclose(m[:, [2, 8, 14]].sum(axis=1), m0, rtol=1e-14)
    assert np.allclose(m[:, [1, 7, 13]].sum(axis=1), m0, rtol=1e-14)


def test_vertical_masses_are_107_121_121_over_349():
    geo = _geometries()
    m = lumped_mass_diagonal(geo, RHO_H)[:, [2, 8, 14]] / (RHO_H * geo.area)[:, None]
    assert np.allclose(m, np.array([107, 121, 121]) / 349, rtol=1e-13)


def _pair_form(d_ij, d_ik, a, b, denominator):
    return (a * (d_ij**2 + d_ik**2) + b * d_ij * d_ik) / denominator


@pytest.mark.parametrize("axis, dof", [(1, 3), (0, 4)])
def test_rotary_masses_match_their_closed_form(axis, dof):
    geo = _geometries()
    m = lumped_mass_diagonal(geo, RHO_H)
    m0 = RHO_H * geo.area
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        c = geo.xy[:, :, axis]
        closed = m0 * _pair_form(c[:, j] - c[:, i], c[:, k] - c[:, i], 31, 38, 5584)
        assert np.allclose(m[:, 6 * i + dof], closed, rtol=1e-12)


def test_drilling_masses_are_proportional_to_their_closed_form():
    geo = _geometries()
    m = lumped_mass_diagonal(geo, RHO_H)[:, [5, 11, 17]]
    closed = []
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        e_ij, e_ik = geo.xy[:, j] - geo.xy[:, i], geo.xy[:, k] - geo.xy[:, i]
        closed.append(31 * (np.sum(e_ij**2, 1) + np.sum(e_ik**2, 1)) + 19 * np.sum(e_ij * e_ik, 1))
    ratio = m / np.array(closed).T
    assert np.allclose(ratio, ratio[:, :1], rtol=1e-12)


def test_lumping_depends_on_node_order_as_in_the_reference():
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.2, 0.8]])
    m = lumped_mass_diagonal(FacetGeometry.from_local_coordinates(xy[None]), 1.0)[0]
    rolled = lumped_mass_diagonal(FacetGeometry.from_local_coordinates(np.roll(xy, -1, axis=0)[None]), 1.0)[0]
    # Node 2 of the original is node 1 of the rolled facet, which is the lighter one.
    assert m[8] == pytest.approx(0.4 * 121 / 349) and rolled[2] == pytest.approx(0.4 * 107 / 349)
