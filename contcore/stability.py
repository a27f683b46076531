"""Which parts of a branch are stable: one definition for line styles, tables and reports.

A point is stable where the run's count of unstable eigenvalues or Floquet multipliers
(column ``n_unstable``, written by the stability monitors) is zero.  A special point where
stability changes (SN, HB, PD, NS) has a critical eigenvalue on the stability boundary,
so its own count says little; what a figure shows there is the change between the curve
before and after it.  :func:`segment_stable` marks each piece between consecutive points
stable when both ends are, and :func:`point_stability` describes a point by the pieces
on either side, in the order of the stored branch.
"""

from __future__ import annotations

import numpy as np

COLUMN = "n_unstable"


def segment_stable(branch, column: str = COLUMN):
    """Boolean array of ``n_points - 1`` entries (piece ``k`` joins points ``k`` and ``k + 1``),
    or ``None`` when the run has no stability column."""
    counts = branch.columns.get(column)
    if counts is None:
        return None
    stable = np.asarray(counts) == 0
    return stable[:-1] & stable[1:]


def point_stability(branch, index: int, column: str = COLUMN) -> str:
    """``"stable"``, ``"unstable"``, ``"stable->unstable"``, ``"unstable->stable"`` or ``""``.

    The words describe the curve just before and just after point ``index``; the end
    points of a branch have one side only.
    """
    pieces = segment_stable(branch, column)
    if pieces is None or pieces.size == 0:
        return ""
    sides = [pieces[i] for i in (index - 1, index) if 0 <= i < pieces.size]
    words = ["stable" if s else "unstable" for s in sides]
    return words[0] if len(set(words)) == 1 else "->".join(words)
