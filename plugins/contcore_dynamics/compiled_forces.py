r"""The polynomial internal force ``f(x, v)`` and its sparse Jacobian, prepared for many calls.

:class:`~contcore_model.MechanicalSystem` evaluates its tensors generally (scatter-adds, a
sparse matrix built per Jacobian). A time integrator evaluates the same tensors thousands
of times, so here the index work is done once: the force is ``bincount(rows, v * prod z[cols])``
and the Jacobian entries ``v_k prod_{b != a} z[c_{k,b}]`` are summed into the data arrays
of fixed CSR patterns of ``df/dx`` and ``df/dv``. Products run over contiguous per-factor
index arrays (a reduction along the short factor axis is several times slower).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


class _Pattern:
    """Fixed CSR pattern of an ``(n, n)`` block and where each Jacobian entry lands in it."""

    def __init__(self, n, rows, cols):
        keys = rows * n + cols
        unique, self.slot = np.unique(keys, return_inverse=True)
        self.size = unique.size
        urows = unique // n
        self.indices = (unique % n).astype(np.int32)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(urows, minlength=n))]).astype(np.int32)
        self.n = n

    def matrix(self, entries) -> sp.csr_array:
        data = np.bincount(self.slot, weights=entries, minlength=self.size)
        return sp.csr_array((data, self.indices, self.indptr), shape=(self.n, self.n))


class CompiledForces:
    """``f(x, v)`` and ``(df/dx, df/dv)`` of a system's polynomial tensors.

    Parameters
    ----------
    system : MechanicalSystem
        Source of the tensors (read once).
    """

    def __init__(self, system):
        self.n = system.n
        self.tensors = [
            (t.rows, [np.ascontiguousarray(t.cols[:, a]) for a in range(t.degree)], t.values)
            for t in system.nonlinearity if t.nnz
        ]
        entry_rows, entry_cols = [], []
        for rows, factors, _ in self.tensors:
            for index in factors:
                entry_rows.append(rows)
                entry_cols.append(index)
        rows = np.concatenate(entry_rows) if entry_rows else np.zeros(0, np.int64)
        cols = np.concatenate(entry_cols) if entry_cols else np.zeros(0, np.int64)
        self.on_x = cols < self.n
        self.x_pattern = _Pattern(self.n, rows[self.on_x], cols[self.on_x])
        self.v_pattern = _Pattern(self.n, rows[~self.on_x], cols[~self.on_x] - self.n)

    def force(self, x, v) -> np.ndarray:
        """``f(x, v)`` at one state."""
        z = np.concatenate([x, v])
        out = np.zeros(self.n)
        for rows, factors, values in self.tensors:
            term = values * z[factors[0]]
            for index in factors[1:]:
                term = term * z[index]
            out += np.bincount(rows, weights=term, minlength=self.n)
        return out

    def jacobian(self, x, v):
        """``(df/dx, df/dv)`` as CSR arrays at one state."""
        z = np.concatenate([x, v])
        entries = []
        for _, factors, values in self.tensors:
            zs = [z[index] for index in factors]
            for a in range(len(zs)):
                others = values
                for b, zb in enumerate(zs):
                    if b != a:
                        others = others * zb
                entries.append(others)
        entries = np.concatenate(entries) if entries else np.zeros(0)
        return self.x_pattern.matrix(entries[self.on_x]), self.v_pattern.matrix(entries[~self.on_x])


class SystemForces:
    """The system's own ``internal_force`` / ``internal_force_jacobian``.

    Used when a problem package overrides them with something faster than the tensors
    (the shell's element-level von Karman force is about 30x cheaper than its assembled
    cubic tensor).
    """

    def __init__(self, system):
        self.system = system

    def force(self, x, v) -> np.ndarray:
        """``f(x, v)`` at one state."""
        return np.asarray(self.system.internal_force(x, v))

    def jacobian(self, x, v):
        """``(df/dx, df/dv)`` at one state."""
        return self.system.internal_force_jacobian(x, v)


def forces_of(system):
    """:class:`SystemForces` if the system's class overrides the tensor force, else
    :class:`CompiledForces`."""
    from contcore_model import MechanicalSystem

    overridden = type(system).internal_force is not MechanicalSystem.internal_force
    return SystemForces(system) if overridden else CompiledForces(system)
