"""Hopf data at a labelled HB point: frequency and critical eigenvector."""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore_model.vector_field import VectorField


@frozen(kw_only=True, eq=False)
class HopfData:
    """At a Hopf point: state ``x``, parameters ``p``, frequency ``omega`` and the unit
    eigenvector ``q`` with ``A q = i omega q`` (first-Lyapunov gauge: ``q^H q = 1``,
    the largest component real positive)."""

    x: np.ndarray
    p: np.ndarray
    omega: float
    vector: np.ndarray

    @property
    def period(self) -> float:
        """``2 pi / omega``."""
        return 2 * np.pi / self.omega


def hopf_data(field: VectorField, x, p) -> HopfData:
    """Frequency and critical eigenvector of ``f_x(x, p)`` at a Hopf point."""
    A = field.jacobian_x(np.asarray(x, float), np.asarray(p, float))
    A = A.toarray() if hasattr(A, "toarray") else np.asarray(A)
    lam, vecs = np.linalg.eig(A)
    candidates = np.where(lam.imag > 1e-12)[0]
    if candidates.size == 0:
        raise ProblemSpecError("no complex eigenvalue pair at this point: it is not a Hopf point")
    k = candidates[np.argmin(np.abs(lam.real[candidates]))]
    q = vecs[:, k]
    q = q / np.linalg.norm(q)
    j = int(np.argmax(np.abs(q)))
    q = q * np.exp(-1j * np.angle(q[j]))
    return HopfData(x=np.asarray(x, float), p=np.asarray(p, float), omega=float(lam[k].imag), vector=q)
