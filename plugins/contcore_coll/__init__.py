"""contcore_coll: collocation of trajectory segments on adaptive meshes.

A segment is a piecewise polynomial of degree ``ncol`` on ``ntst`` mesh intervals of the
rescaled time ``tau in [0, 1]``, collocated at Gauss-Legendre nodes (superconvergent of order
``2 ncol`` at the mesh points), with a sparse Jacobian on a fixed pattern and error-driven
mesh adaptation.
"""

from contcore_coll.basis import CollocationBasis
from contcore_coll.mesh import Mesh
from contcore_coll.mesh_adaptation import MeshAdaptation, adapted_mesh, error_estimate, transfer
from contcore_coll.segment import CollocationSegment

__all__ = [
    "CollocationBasis",
    "CollocationSegment",
    "Mesh",
    "MeshAdaptation",
    "adapted_mesh",
    "error_estimate",
    "transfer",
]
