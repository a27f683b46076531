"""Facet frames and local coordinates (spec shell_fe.md, Sect. 4)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_shell.facet_geometry import FacetGeometry


def test_frames_are_proper_rotations(spatial_facets):
    r = FacetGeometry.from_nodes(spatial_facets).rotation
    assert np.allclose(r @ np.swapaxes(r, 1, 2), np.eye(3), atol=1e-14)
    assert np.allclose(np.linalg.det(r), 1.0)


def test_local_x_axis_is_along_the_first_edge(spatial_facets):
    geo = FacetGeometry.from_nodes(spatial_facets)
    edge = geo.xy[:, 1] - geo.xy[:, 0]
    assert np.allclose(edge[:, 1], 0.0, atol=1e-15) and np.all(edge[:, 0] > 0)


def test_local_coordinates_preserve_lengths_and_area(spatial_facets):
    geo = FacetGeometry.from_nodes(spatial_facets)
    d = spatial_facets - np.roll(spatial_facets, -1, axis=1)
    d_local = geo.xy - np.roll(geo.xy, -1, axis=1)
    assert np.allclose(np.linalg.norm(d, axis=2), np.linalg.norm(d_local, axis=2), rtol=1e-13)
    area_3d = 0.5 * np.linalg.norm(np.cross(d[:, 0], d[:, 2]), axis=1)
    assert np.allclose(geo.area, area_3d, rtol=1e-13)


def test_collinear_nodes_are_rejected():
    with pytest.raises(ProblemSpecError, match="collinear"):
        FacetGeometry.from_nodes(np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0.0]]]))


def test_clockwise_local_nodes_are_rejected():
    with pytest.raises(ProblemSpecError, match="non-positive area"):
        FacetGeometry.from_local_coordinates(np.array([[[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]]))
