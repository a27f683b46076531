"""The maximum of a sampled periodic function, refined between the samples.

The maximum of ``|values|`` over samples on a uniform grid of one period along each axis (a
periodic orbit: one angle; an invariant torus: two) is refined by a parabola through the
largest sample and its periodic neighbours along each axis: the sampling error of a smooth
maximum is then fourth order in the grid spacing instead of second.
"""

from __future__ import annotations

import numpy as np


def refined_periodic_max(values: np.ndarray) -> float:
    """``max |values|`` of samples of a smooth function periodic along every axis.

    Each axis must sample one period without repeating the first sample.
    """
    a = np.abs(values)
    idx = np.unravel_index(int(np.argmax(a)), a.shape)
    peak = a[idx]
    gain = 0.0
    for axis, n in enumerate(a.shape):
        if n < 3:
            continue
        lo = list(idx)
        hi = list(idx)
        lo[axis] = (idx[axis] - 1) % n
        hi[axis] = (idx[axis] + 1) % n
        y0, y2 = a[tuple(lo)], a[tuple(hi)]
        curvature = y0 - 2 * peak + y2
        if curvature < 0:
            gain += -((y2 - y0) ** 2) / (8 * curvature)
    return float(peak + gain)
