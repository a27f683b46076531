r"""Curves of cycles that emanate from codimension-two points of equilibria.

* Bautin (generalised Hopf, ``GH``) -> the fold curve of cycles (LPC);
* zero-Hopf (fold-Hopf, ``ZH``) -> the Neimark-Sacker (torus) curve of cycles;
* Hopf-Hopf (double Hopf, ``HH``) -> the Neimark-Sacker curves of both families of cycles.

Near such a point ``(x_*, p_*)`` the cycle bifurcation happens on cycles of small amplitude
born at nearby Hopf points.  The predictor is therefore a small-amplitude cycle near the
point on the right side, converged onto the curve's condition by continuation:

1. for each Hopf pair ``+- i omega`` of ``f_x(x_*, p_*)`` (one at GH and ZH, two at HH) the
   Hopf point of that pair with one curve parameter fixed at ``p_* +- distance`` is solved
   for ``(x, other parameter, omega, q)`` from ``f = 0``, ``f_x q = i omega q``,
   ``\bar q_*^T q = 1`` (Newton from the codim-2 point's data);
2. the family of cycles born there (:func:`contcore_po.cycles_from_hopf`, amplitude
   ``amplitude``) is continued in ``(other parameter, T)`` until its first ``SN`` (GH) or
   ``NS`` (ZH, HH) -- on one side of the point the family has one at amplitude
   ``O(sqrt(distance))``, on the other none; both sides and both roles of the parameters
   are tried, in the order ``params[1]`` fixed then ``params[0]`` fixed, ``+`` then ``-``
   (at HH the two Hopf curves cross, so each pair may need the other role);
3. the labelled point starts :func:`~contcore_po.codim2.cycle_fold_curve` or
   :func:`~contcore_po.codim2.ns_curve` in ``params``.

No normal-form coefficient of the equilibrium is needed (nor used): the one-parameter run
finds the side and the amplitude.  The predictor is as good as the one-parameter run: a
``distance`` too small puts the cycle bifurcation at amplitudes the run's first steps jump
over, one too large leaves the neighbourhood where the curve is the one from the point.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import fsolve

from contcore.atlas import continuation
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.settings import Settings
from contcore_model.vector_field import check_curve_parameters
from contcore.curve_start import CurveStart
from contcore_model.vector_field import VectorField
from contcore_po.codim2.fold_curve import cycle_fold_curve
from contcore_po.codim2.ns_curve import ns_curve
from contcore_po.periodic_orbit import PERIOD
from contcore_po.switching import cycles_from_hopf

#: eigenvalues with ``|Re| <= IMAGINARY_AXIS (1 + |lambda|)`` count as critical at the point
IMAGINARY_AXIS = 1e-6


def _state(field: VectorField, point):
    x = np.asarray(point.u, float)[: field.dim]
    p = np.array([point.params[n] for n in field.parameters], float)
    return x, p


def hopf_pairs(field: VectorField, x: np.ndarray, p: np.ndarray):
    """``[(omega, q), ...]``: the eigenvalues ``i omega`` (``omega > 0``) of ``f_x`` on the imaginary axis."""
    lam, vecs = np.linalg.eig(np.asarray(field.jacobian_x(x, p), float))
    keep = (lam.imag > IMAGINARY_AXIS * (1.0 + np.abs(lam))) & \
        (np.abs(lam.real) <= IMAGINARY_AXIS * (1.0 + np.abs(lam)))
    order = np.argsort(lam.imag[keep])
    return [(float(lam[keep][k].imag), vecs[:, keep][:, k]) for k in order]


def hopf_point(field: VectorField, x, p, omega: float, q: np.ndarray, free: str, fixed: str, value: float):
    """The Hopf point of the pair ``(omega, q)`` with ``p[fixed] = value``, ``p[free]`` solved.

    Returns ``(x, p, omega, q)``; raises :class:`ConvergenceError` if Newton fails.
    """
    n = field.dim
    i_free, i_fixed = field.parameter_index(free), field.parameter_index(fixed)
    ref = np.conj(q) / np.vdot(q, q)

    def unpack(z):
        pp = np.array(p, float)
        pp[i_free], pp[i_fixed] = z[n], value
        return z[:n], pp, z[n + 1], z[n + 2 : 2 * n + 2] + 1j * z[2 * n + 2 :]

    def equations(z):
        xx, pp, om, qq = unpack(z)
        a = np.asarray(field.jacobian_x(xx, pp), float)
        eig = a @ qq - 1j * om * qq
        norm = ref @ qq - 1.0
        return np.concatenate([field.rhs(xx, pp), eig.real, eig.imag, [norm.real, norm.imag]])

    # at a zero-Hopf point f_x is singular and the nearby equilibria lie O(sqrt(offset)) away
    # along its null vector: Newton starts from there too
    lam, vecs = np.linalg.eig(np.asarray(field.jacobian_x(x, p), float))
    null = np.real(vecs[:, int(np.argmin(np.abs(lam)))])
    offset = np.sqrt(abs(value - p[i_fixed])) * (1.0 + float(np.max(np.abs(x))))
    message = ""
    for guess in (x, x + offset * null, x - offset * null):
        z0 = np.concatenate([guess, [p[i_free], omega], np.real(q), np.imag(q)])
        z, _, ok, message = fsolve(equations, z0, full_output=True, xtol=1e-12)
        if ok == 1 and np.max(np.abs(equations(z))) <= 1e-9:
            return unpack(z)
    raise ConvergenceError(f"no Hopf point of the pair i {omega:.6g} at {fixed} = {value:.6g}: {message}")


def _first_cycle_point(field, hopf, free, event, amplitude, ntst, settings, window):
    """The first ``event`` point of the cycles born at ``hopf``, continued in ``free``, or None."""
    x, p, omega, q = hopf
    start = cycles_from_hopf(field, x=x, p=p, omega=omega, eigenvector=q, amplitude=amplitude, ntst=ntst)
    centre = p[field.parameter_index(free)]
    run = continuation(start.problem, (free, PERIOD), start_tangent=start.start_tangent((free, PERIOD)),
                       bounds={free: (centre - window, centre + window)}, settings=settings,
                       name="cycles near the codim-2 point")
    found = run.special(event)
    return found[0] if found else None


def _curves(field, point, params, event, pairs_wanted, constructor, *, distance, amplitude, ntst,
            settings, window, name):
    if not field.autonomous:
        raise ProblemSpecError(f"{field.name!r} is forced; codim-2 points of equilibria need x' = f(x, p)")
    params = check_curve_parameters(field, params)
    x, p = _state(field, point)
    pairs = hopf_pairs(field, x, p)
    if len(pairs) < pairs_wanted:
        raise ProblemSpecError(
            f"the point has {len(pairs)} pair(s) of eigenvalues on the imaginary axis, a "
            f"{'Hopf-Hopf' if pairs_wanted == 2 else 'Bautin or zero-Hopf'} point has {pairs_wanted}; "
            "pass a GH, ZH or HH point of a Hopf or fold curve")
    settings = settings or Settings(h0=0.02, hmax=0.05, max_steps=80, directions=(1,))
    window = 50.0 * distance if window is None else window
    curves, tried = [], []
    for omega, q in pairs:
        found = None
        for free, fixed in (params, params[::-1]):
            for side in (1.0, -1.0):
                value = p[field.parameter_index(fixed)] + side * distance
                try:
                    hopf = hopf_point(field, x, p, omega, q, free, fixed, value)
                except ConvergenceError as err:
                    tried.append(str(err))
                    continue
                found = _first_cycle_point(field, hopf, free, event, amplitude, ntst, settings, window)
                if found is not None:
                    break
                tried.append(f"no {event} on the cycles born at {fixed} = {value:.6g}")
            if found is not None:
                curves.append(constructor(field, found, params, name=name))
                break
    if len(curves) < pairs_wanted:
        raise ConvergenceError(
            f"no {event} of small cycles found near the point ({'; '.join(tried)}); change `distance` "
            "(the side of the point at which the cycles bifurcate is tried both ways) or `settings`")
    return curves


def lpc_curve_from_bautin(field: VectorField, point, params, *, distance: float = 1e-2,
                          amplitude: float = 1e-3, ntst: int = 20, settings: Settings | None = None,
                          window: float | None = None, name: str = "lpc_curve") -> CurveStart:
    """The fold curve of cycles (LPC) that starts at a Bautin (``GH``) point of a Hopf curve.

    Parameters
    ----------
    field : VectorField
        Autonomous field.
    point : SpecialPoint
        A ``GH`` point of a :func:`contcore_ep.hopf_curve.hopf_curve` run (``u[:dim]`` is the
        state, ``params`` the parameters).
    params : pair of str
        The curve parameters; nearby Hopf points are solved with one of them fixed at its
        value ``+- distance`` (module docstring).
    distance : float
        Offset of the nearby Hopf points in the fixed parameter.
    amplitude : float
        Amplitude of the first cycle of the one-parameter run.
    ntst : int
        Mesh of the cycles (and of the curve, fixed).
    settings : Settings, optional
        Of the one-parameter cycle runs (default: ``h0 = 0.02, hmax = 0.05, max_steps = 80``).
    window : float, optional
        Half-width of those runs' parameter window (default ``50 distance``).
    name : str
        Problem name of the curve.

    Returns
    -------
    CurveStart
        As :func:`~contcore_po.codim2.cycle_fold_curve` (its ``u0`` on the LPC curve).
    """
    return _curves(field, point, params, "SN", 1, cycle_fold_curve, distance=distance, amplitude=amplitude,
                   ntst=ntst, settings=settings, window=window, name=name)[0]


def ns_curve_from_zero_hopf(field: VectorField, point, params, *, distance: float = 1e-2,
                            amplitude: float = 1e-3, ntst: int = 20, settings: Settings | None = None,
                            window: float | None = None, name: str = "ns_curve") -> CurveStart:
    """The Neimark-Sacker curve of cycles that starts at a zero-Hopf (``ZH``) point.

    Parameters as :func:`lpc_curve_from_bautin`; ``point`` is a ``ZH`` point of a Hopf or
    fold curve.  Returns a :func:`~contcore_po.codim2.ns_curve` start.  (In the unfolding of
    a ZH point a torus curve exists only for one sign of the normal form's ``s theta``;
    otherwise no NS is found and :class:`ConvergenceError` says so.)
    """
    return _curves(field, point, params, "NS", 1, ns_curve, distance=distance, amplitude=amplitude,
                   ntst=ntst, settings=settings, window=window, name=name)[0]


def ns_curves_from_hopf_hopf(field: VectorField, point, params, *, distance: float = 1e-2,
                             amplitude: float = 1e-3, ntst: int = 20, settings: Settings | None = None,
                             window: float | None = None, name: str = "ns_curve") -> tuple:
    """The Neimark-Sacker curves of the two families of cycles at a Hopf-Hopf (``HH``) point.

    Parameters as :func:`lpc_curve_from_bautin`; ``point`` is an ``HH`` point of a Hopf
    curve.  Returns two :func:`~contcore_po.codim2.ns_curve` starts, on the cycles of the
    pair of smaller and of larger frequency.
    """
    return tuple(_curves(field, point, params, "NS", 2, ns_curve, distance=distance, amplitude=amplitude,
                         ntst=ntst, settings=settings, window=window, name=name))
