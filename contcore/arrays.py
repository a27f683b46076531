"""Read-only array copies: the plain numpy arrays inside frozen definitions and results."""

from __future__ import annotations

import numpy as np


def readonly(a, dtype=None) -> np.ndarray:
    """A copy of ``a`` as an array (of ``dtype``, if given) that cannot be written to."""
    arr = np.array(a, dtype=dtype, copy=True)
    arr.setflags(write=False)
    return arr


def readonly_float(a) -> np.ndarray:
    """:func:`readonly` as a float array (an attrs converter)."""
    return readonly(a, float)


def readonly_int(a) -> np.ndarray:
    """:func:`readonly` as an int64 array (an attrs converter)."""
    return readonly(a, np.int64)


def readonly_complex(a) -> np.ndarray:
    """:func:`readonly` as a complex array (an attrs converter)."""
    return readonly(a, complex)
