r"""A fill-reducing ordering of the degrees of freedom: nested dissection by level structures.

The harmonic-balance Jacobian of a finite-element model couples every harmonic of a DOF with
every harmonic of its neighbours, so in DOF-major order (all ``2 H + 1`` coefficients of one
DOF together) it is the DOF graph of ``K`` with dense ``(2 H + 1)``-blocks.  A fill-reducing
ordering of the small DOF graph (``n`` vertices, not ``n (2 H + 1)``) is therefore one of the
whole matrix.  SuperLU's own orderings do badly on it: for the shell at ``H = 3`` (9240
unknowns) minimum degree on ``A^T + A`` fills to 68 million entries, COLAMD to 10.6 million,
this ordering to 8.8 million, and the factorisation is 2x faster than with COLAMD
(``docs/benchmarks.md``).

Nested dissection (George 1973; George & Liu, *Computer Solution of Large Sparse Positive
Definite Systems*, 1981, ch. 8): a separator ``S`` splits the graph into two parts ``A``,
``B`` with no edge between them; ordering ``A``, then ``B``, then ``S`` confines the fill of
the elimination of ``A`` and ``B`` to themselves and to ``S``.  The separator is the middle
level of a breadth-first level structure rooted at a pseudo-peripheral vertex (the level
containing the median vertex); parts are dissected recursively down to ``leaf`` vertices.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from contcore.errors import ProblemSpecError


def _levels(adjacency: sp.csr_array, root: int) -> np.ndarray:
    """Breadth-first level of every vertex from ``root`` (the subgraph is connected)."""
    level = np.full(adjacency.shape[0], -1, dtype=np.int64)
    level[root] = 0
    frontier, depth = np.array([root]), 0
    while frontier.size:
        neighbours = adjacency.indices[np.concatenate(
            [np.arange(adjacency.indptr[v], adjacency.indptr[v + 1]) for v in frontier])]
        frontier = np.unique(neighbours[level[neighbours] < 0])
        depth += 1
        level[frontier] = depth
    return level


def _dissect(adjacency: sp.csr_array, vertices: np.ndarray, leaf: int, order: list) -> None:
    if vertices.size <= leaf:
        order.append(vertices)
        return
    sub = sp.csr_array(adjacency[vertices][:, vertices])
    n_parts, labels = connected_components(sub, directed=False)
    if n_parts > 1:
        for part in range(n_parts):
            _dissect(adjacency, vertices[labels == part], leaf, order)
        return
    root = 0
    for _ in range(3):  # pseudo-peripheral root: repeatedly the farthest vertex
        level = _levels(sub, root)
        root = int(np.argmax(level))
    level = _levels(sub, root)
    if level.max() < 2:  # (nearly) complete graph: no separator helps
        order.append(vertices)
        return
    middle = int(np.searchsorted(np.cumsum(np.bincount(level)), vertices.size / 2))
    middle = min(max(middle, 1), int(level.max()) - 1)
    _dissect(adjacency, vertices[level < middle], leaf, order)
    _dissect(adjacency, vertices[level > middle], leaf, order)
    order.append(vertices[level == middle])


def nested_dissection(pattern, leaf: int = 16) -> np.ndarray:
    """A nested-dissection order of the vertices of the symmetric graph of ``pattern``.

    Parameters
    ----------
    pattern : (n, n) sparse or dense
        Its nonzeros (of ``pattern + pattern^T``, diagonal ignored) are the edges.
    leaf : int
        Parts of at most ``leaf`` vertices are not dissected further.

    Returns
    -------
    (n,) int array
        ``order[a]`` is the vertex eliminated ``a``-th (a permutation of ``range(n)``).
    """
    graph = sp.csr_array(pattern)
    if graph.ndim != 2 or graph.shape[0] != graph.shape[1]:
        raise ProblemSpecError(f"nested_dissection: `pattern` must be square, got shape {graph.shape}")
    graph = sp.csr_array((abs(graph) + abs(graph.T)) != 0, dtype=np.int8)
    graph.setdiag(0)
    graph.eliminate_zeros()
    graph.sort_indices()
    order: list = []
    _dissect(graph, np.arange(graph.shape[0]), max(int(leaf), 1), order)
    return np.concatenate(order) if order else np.zeros(0, dtype=np.int64)
