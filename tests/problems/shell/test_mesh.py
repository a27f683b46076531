"""Mesh generator of the cylindrical panel (spec shell_fe.md, Sect. 2)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_shell.mesh import arc_height, cylindrical_panel


def test_paper_mesh_has_231_nodes_and_400_triangles():
    mesh = cylindrical_panel()
    assert (mesh.n_nodes, mesh.n_elements) == (231, 400)


def test_node_order_runs_across_x_then_down_y():
    mesh = cylindrical_panel()
    assert np.allclose(mesh.nodes[:11, 0], np.linspace(0, 1, 11))
    assert np.allclose(mesh.nodes[:11, 1], 2.0)
    assert np.allclose(mesh.nodes[220:, 1], 0.0)
    assert np.allclose(mesh.nodes[170, :2], [0.5, 0.5]) and np.allclose(mesh.nodes[115, :2], [0.5, 1.0])


def test_arc_is_zero_at_supports_and_rise_at_midspan():
    assert np.allclose(arc_height(np.array([0.0, 2.0]), 2.0, 0.041), 0.0, atol=1e-15)
    assert arc_height(1.0, 2.0, 0.041) == pytest.approx(0.041, rel=1e-14)


def test_arc_points_lie_on_one_circle():
    mesh = cylindrical_panel()
    radius = (0.041**2 + 1.0) / (2 * 0.041)
    centre_z = 0.041 - radius
    dist = np.hypot(mesh.nodes[:, 1] - 1.0, mesh.nodes[:, 2] - centre_z)
    assert np.allclose(dist, radius, rtol=1e-13)


def test_first_cell_triangles_follow_the_reference_node_order():
    mesh = cylindrical_panel()
    assert mesh.triangles[0].tolist() == [0, 12, 1]
    assert mesh.triangles[1].tolist() == [0, 11, 12]


def test_triangles_are_counter_clockwise_seen_from_plus_z():
    mesh = cylindrical_panel(n_width=3, n_length=5)
    p = mesh.nodes[mesh.triangles]
    normal_z = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]
    assert np.all(normal_z > 0)


def test_supported_nodes_are_the_two_short_ends():
    mesh = cylindrical_panel()
    assert mesh.supported_nodes.tolist() == list(range(11)) + list(range(220, 231))


def test_nearest_node_finds_output_points():
    mesh = cylindrical_panel()
    assert mesh.nearest_node(0.5, 0.5) == 170 and mesh.nearest_node(0.5, 1.0) == 115


@pytest.mark.parametrize("kwargs", [{"rise": 0.0}, {"length": -1.0}, {"n_width": 0}, {"n_length": 2.5}, {"rise": 1.5}])
def test_bad_geometry_is_rejected_naming_the_argument(kwargs):
    with pytest.raises(ProblemSpecError, match=next(iter(kwargs))):
        cylindrical_panel(**kwargs)
