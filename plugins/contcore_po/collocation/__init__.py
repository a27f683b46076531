"""contcore_po.collocation: collocation of trajectory segments on adaptive meshes.

A segment is a piecewise polynomial of degree ``ncol`` on ``ntst`` mesh intervals of the
rescaled time ``tau in [0, 1]``, collocated at Gauss-Legendre nodes (superconvergent of order
``2 ncol`` at the mesh points), with a sparse Jacobian on a fixed pattern and error-driven
mesh adaptation.
"""

from contcore.lazy_exports import lazy_exports

_EXPORTS = {
    "CollocationBasis": "contcore_po.collocation.basis",
    "Mesh": "contcore_po.collocation.mesh",
    "MeshAdaptation": "contcore_po.collocation.mesh_adaptation",
    "adapted_mesh": "contcore_po.collocation.mesh_adaptation",
    "error_estimate": "contcore_po.collocation.mesh_adaptation",
    "transfer": "contcore_po.collocation.mesh_adaptation",
    "CollocationSegment": "contcore_po.collocation.segment",
}

__all__ = [
    "CollocationBasis",
    "CollocationSegment",
    "Mesh",
    "MeshAdaptation",
    "adapted_mesh",
    "error_estimate",
    "transfer",
]

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
