"""Read-only numpy copies for the array fields of the frozen attrs classes of this package."""

from __future__ import annotations

import numpy as np


def readonly_array(a, dtype=float) -> np.ndarray:
    """A read-only copy of ``a`` as an array of ``dtype``."""
    arr = np.array(a, dtype=dtype, copy=True)
    arr.setflags(write=False)
    return arr


def readonly_int_array(a) -> np.ndarray:
    """A read-only copy of ``a`` as an int64 array."""
    return readonly_array(a, np.int64)
