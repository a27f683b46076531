"""Read-only numpy copies for the array fields of the frozen attrs classes of this package."""

from __future__ import annotations

from contcore.arrays import readonly, readonly_int

readonly_int_array = readonly_int


def readonly_array(a, dtype=float):
    """:func:`contcore.arrays.readonly` with a float default."""
    return readonly(a, dtype)
