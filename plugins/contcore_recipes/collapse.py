r"""Where a family of ROM limit cycles collapses onto a fixed point: the end of an FRC-QO.

A family of cycles born at a Hopf point of the fixed points (an HB point of the FRC-PO) ends
at a Hopf point again, where its cycles shrink to zero size.  The continuation cannot reach
that point (the cycles degenerate into the fixed point; a step across it lands on the line of
constant "cycles" ``x = x^*``, any ``T``), so the run ends (EP) on the last cycles before it,
where the peak-to-peak size falls below ``max(threshold, fraction * largest size so far)``
(:func:`add_collapse_test`), and the collapse point itself is extrapolated.

**Extrapolation.**  Near a Hopf point at ``Omega_H`` the cycles of amplitude ``a`` satisfy
``Omega - Omega_H = l_1 a^2 + l_2 a^4 + ...`` (Hopf normal form: the parameter is an even,
smooth function of the amplitude; Kuznetsov, *Elements of Applied Bifurcation Theory*,
Sect. 3.5).  The amplitude measure is the cycle's root-mean-square deviation from its mean,

.. math:: A^2 = \sum_i w_i |x_i - \bar x|^2,\qquad \bar x = \sum_i w_i x_i,

over the collocation base points with the periodic trapezoid weights ``w_i`` (smooth in the
cycle, unlike the peak-to-peak size, whose maximising base point jumps from step to step);
``A^2 = c a^2 (1 + O(a^2))``, so ``Omega`` is a polynomial in ``A^2`` near the collapse.
The last accepted points of the run on which ``A`` decreases (at most
:data:`COLLAPSE_POINTS`, the evaluated point included) are fitted by polynomials in ``A^2``
of degree ``d = min(n - 2, 3)`` and ``d - 1`` (``n`` points, least squares); the collapse
point is the degree-``d`` fit at ``A = 0``, its error estimate the difference of the two fits
there (the error of the lower degree, which bounds the higher one's where the series
converges), and the rms residual of the degree-``d`` fit is kept.

**Match.**  Given the Hopf points of the fixed points (``hopf``: ``(label, Omega, tol)`` of
each HB point of the FRC-PO, ``tol`` its location accuracy), the collapse *is onto* the
nearest one when the two agree within ``MATCH_FACTOR`` times the error estimate (and the
residual) plus ``tol``.  Every point records the
columns ``collapse.size`` (peak-to-peak), ``collapse.Omega``, ``collapse.error``,
``collapse.residual`` and ``collapse.hopf`` (the matched HB label, -1 for none);
:func:`collapse_of` reads them at a run's end.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder, TestResult
from contcore.rebuild import RebuildSpec
from contcore.settings import Settings

#: points of the extrapolation fit (the evaluated point and the accepted ones before it)
COLLAPSE_POINTS = 5
#: the collapse is onto a Hopf point within this many error estimates of the extrapolation
MATCH_FACTOR = 10.0
#: relative size below which a "cycle" is the fixed point (measured 3e-13 / 0.59 where a step
#: of the two-dof's FRC-QO crossed HB2)
DEGENERATE = 1e-8


@frozen
class Collapse:
    """The extrapolated end of a cycle family (module docstring).

    Attributes
    ----------
    omega : float
        The parameter value where the cycle size extrapolates to zero.
    error : float
        Error estimate of ``omega`` (difference of the two fits).
    residual : float
        Rms residual of the fit.
    distance : float
        ``|omega - Omega|`` of the run's last point: how far it was extrapolated.
    hopf : int or None
        Label (in the FRC-PO run) of the HB point the family collapses onto, ``None`` if no
        HB point matches.
    hopf_omega : float
        ``Omega`` of that HB point (``nan`` without a match).
    """

    omega: float
    error: float
    residual: float
    distance: float
    hopf: int | None
    hopf_omega: float

    def describe(self) -> str:
        """One line: the collapse point and what it matches."""
        where = (f"onto HB label {self.hopf} (Omega = {self.hopf_omega:.9g}, "
                 f"{abs(self.omega - self.hopf_omega):.2g} away)" if self.hopf is not None
                 else "onto no HB point of the fixed points")
        return (f"cycles collapse at Omega = {self.omega:.9g} (extrapolated over {self.distance:.2g}, "
                f"error estimate {self.error:.2g}, fit residual {self.residual:.2g}) {where}")


def _cycle_size(x, dim):
    """Largest peak-to-peak range of a state over the base points ``x`` (flattened, ``(N, dim)``)."""
    return float(np.max(np.ptp(x.reshape(-1, dim), axis=0)))


def _weights(problem) -> np.ndarray:
    """Periodic trapezoid weights of the distinct base points ``0 .. N - 2`` of the problem's mesh."""
    breaks = np.asarray(problem.metadata["coll.mesh"], float)
    ncol = int(problem.metadata["coll.ncol"])
    # the collocation basis' base points are equispaced in each interval (contcore_po.collocation.basis)
    tau = np.append((breaks[:-1, None] + np.diff(breaks)[:, None] * np.arange(ncol)[None, :] / ncol).ravel(), 1.0)
    gaps = np.diff(tau)
    return 0.5 * (gaps + np.roll(gaps, 1))


def _rms_squared(x, dim, weights) -> float:
    """``A^2``: weighted mean squared deviation of the cycle from its mean (module docstring)."""
    states = x.reshape(-1, dim)[:-1]
    mean = weights @ states
    return float(weights @ np.sum((states - mean) ** 2, axis=1))


def extrapolate(omega, amp2):
    """``(omega at A = 0, error estimate, residual)`` from points ``(omega, A^2)`` (module docstring).

    ``nan`` values where fewer than 3 points are given.
    """
    omega, amp2 = np.asarray(omega, float), np.asarray(amp2, float)
    n = omega.size
    if n < 3:
        return float("nan"), float("nan"), float("nan")
    scale = float(np.max(amp2))
    degree = min(n - 2, 3)
    fits = [np.polynomial.polynomial.polyfit(amp2 / scale, omega, d) for d in (degree, degree - 1)]
    residual = omega - np.polynomial.polynomial.polyval(amp2 / scale, fits[0])
    return float(fits[0][0]), float(abs(fits[0][0] - fits[1][0])), float(np.sqrt(np.mean(residual ** 2)))


def matched_hopf(omega, error, residual, hopf):
    """``(label, Omega)`` of the HB point that ``omega`` matches, or ``(-1, nan)``.

    ``hopf`` holds ``(label, Omega, tol)`` per HB point, ``tol`` the accuracy of its location
    (the FRC-PO's ``event_tol``); the nearest one matches if it lies within
    ``MATCH_FACTOR * max(error, residual) + tol`` of ``omega``.
    """
    if not hopf or not np.isfinite(omega):
        return -1, float("nan")
    label, at, tol = min(hopf, key=lambda h: abs(h[1] - omega))
    if abs(at - omega) <= MATCH_FACTOR * max(error, residual) + tol:
        return int(label), float(at)
    return -1, float("nan")


def hopf_points(branch) -> list:
    """``(label, Omega, tol)`` of the HB points of a fixed-point run, ``tol`` its ``event_tol``."""
    located = float(branch.settings.get("event_tol", Settings().event_tol))
    return [(p.label, p.params["Omega"], located) for p in branch.special("HB")]


@frozen(eq=False)
class _State:
    """The collapse test's data: largest size so far and the fit's accepted points ``(Omega, A^2)``."""

    largest: float
    tail: tuple
    weights: np.ndarray


def _omega_index(problem, parameter):
    for monitor in problem.monitors:
        if parameter in monitor.params and monitor.name.startswith("parameters:"):
            return int(np.asarray(monitor.idx)[list(monitor.params).index(parameter)])
    raise ProblemSpecError(f"the collapse test needs `{parameter}` as a parameter of the cycle problem; it has "
                           f"{list(problem.parameters)}")


def add_collapse_test(problem, dim: int, threshold: float, fraction: float, largest: float | None = None,
                      hopf=(), parameter: str = "Omega"):
    """EP where the cycle's size falls below ``max(threshold, fraction * largest size so far)``.

    The relative part matters on large models, whose continuation can step across the
    collapse at HB2 and retrace the family; the largest size is carried in the test's data
    and updated at every accepted point, with the points of the extrapolation (module
    docstring).  ``hopf``: ``(label, Omega, tol)`` of the HB points the collapse may match
    (:func:`matched_hopf`).  A "cycle" of size below :data:`DEGENERATE` times the largest is
    the fixed point itself (a step across the collapse lands there): no extrapolation from it.
    The test reads the base-point states ``po.x`` whatever their number and ``parameter``,
    so it survives mesh adaptation (``remesh``) and is rebuilt at a saved point by the
    registered rebuilder ``recipes.collapse``.
    """
    hopf = tuple((int(label), float(at), float(tol)) for label, at, tol in hopf)

    def evaluate(v, state):
        x, omega = v[:-1], float(v[-1])
        size = _cycle_size(x, dim)
        amp2 = _rms_squared(x, dim, state.weights)
        tail = state.tail if state.tail and amp2 < state.tail[-1][1] else ()
        points = tail + ((omega, amp2),) if size > DEGENERATE * state.largest else ()
        at, error, residual = extrapolate([p[0] for p in points], [p[1] for p in points])
        label, hopf_omega = matched_hopf(at, error, residual, hopf)
        limit = max(threshold, fraction * state.largest)
        return TestResult(values=[size - limit],
                          columns={"collapse.size": size, "collapse.limit": limit, "collapse.Omega": at,
                                   "collapse.error": error, "collapse.residual": residual,
                                   "collapse.hopf": label, "collapse.hopf_Omega": hopf_omega})

    def track(v, state):
        x, omega = v[:-1], float(v[-1])
        amp2 = _rms_squared(x, dim, state.weights)
        shrinking = state.tail and amp2 < state.tail[-1][1]
        tail = (state.tail if shrinking else ()) + ((omega, amp2),)
        return _State(largest=max(state.largest, _cycle_size(x, dim)), tail=tail[-(COLLAPSE_POINTS - 1):],
                      weights=state.weights)

    def indices(p):
        return np.append(p.slices["po.x"], _omega_index(p, parameter))

    idx = indices(problem)
    start = _cycle_size(problem.u0[problem.slices["po.x"]], dim) if largest is None else float(largest)
    b = ProblemBuilder.extend(problem)
    b.add_test("recipes.collapse", evaluate, idx, events=("EP",),
               data=_State(largest=start, tail=(), weights=_weights(problem)), update=track,
               remesh=lambda new, state: (indices(new), _State(largest=state.largest, tail=state.tail,
                                                               weights=_weights(new))),
               rebuild=RebuildSpec(name="recipes.collapse",
                                   kwargs={"dim": dim, "threshold": threshold, "fraction": fraction,
                                           "hopf": [list(h) for h in hopf], "parameter": parameter}))
    return b.build()


def rebuild_collapse_test(point, base, plugins, *, dim, threshold, fraction, hopf=(), parameter="Omega"):
    """Rebuilder ``recipes.collapse``: the collapse test on a rebuilt cycle problem.

    The largest size so far is that of the saved point's cycle (the saved run's own maximum
    is not stored), so a resumed run ends where its cycles shrink below the fraction of the
    start's size; the extrapolation restarts from the saved point.
    """
    return add_collapse_test(base, dim, threshold, fraction, hopf=hopf, parameter=parameter)


def collapse_of(branch, parameter: str = "Omega") -> Collapse | None:
    """The collapse point of a run that ended on the collapse test (its last label an EP there), else ``None``.

    ``None`` also where the fit had too few points.  ``parameter`` as in :func:`add_collapse_test`.
    """
    if not branch.special_points:
        return None
    end = branch.special_points[-1]
    columns = end.columns
    if end.kind != "EP" or "collapse.Omega" not in columns \
            or not columns["collapse.size"] <= columns["collapse.limit"] * (1 + 1e-6):
        return None
    omega = float(columns["collapse.Omega"])
    if not np.isfinite(omega):
        return None
    label = int(columns["collapse.hopf"])
    return Collapse(omega=omega, error=float(columns["collapse.error"]), residual=float(columns["collapse.residual"]),
                    distance=abs(omega - float(end.params[parameter])),
                    hopf=None if label < 0 else label, hopf_omega=float(columns["collapse.hopf_Omega"]))
