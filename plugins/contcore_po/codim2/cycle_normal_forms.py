r"""Normal-form coefficients of the codimension-one bifurcations of cycles.

From the jets of the cycle's Poincaré map ``P`` (:mod:`contcore_po.codim2.poincare_map`;
the period map of a forced cycle) at its fixed point, with ``A = DP``, ``B = D^2 P``,
``C = D^3 P``, eigenvectors ``A q = \mu q``, ``A^T p = \bar\mu p``, ``|q| = 1``,
``\langle p, q \rangle = \bar p^T q = 1`` (Kuznetsov 2004, Sects. 4.4-4.7 and 5.4; the
center-manifold reductions of maps):

* fold of cycles (``\mu = 1``, ``\xi \mapsto \xi + b \xi^2``):
  :math:`b = \tfrac12 \langle p, B(q, q) \rangle`;
* period doubling (``\mu = -1``, ``\xi \mapsto -\xi + c \xi^3``):
  :math:`c = \tfrac16 \langle p, C(q, q, q) \rangle
  + \tfrac12 \langle p, B(q, (I - A)^{-1} B(q, q)) \rangle`;
* Neimark-Sacker (``\mu = e^{i\theta}``, ``z \mapsto e^{i\theta} z (1 + d |z|^2) + \dots``
  in the modulus):

  .. math:: d = \tfrac12 \mathrm{Re}\, e^{-i\theta} \big[ \langle p, C(q, q, \bar q) \rangle
            + 2 \langle p, B(q, (I - A)^{-1} B(q, \bar q)) \rangle
            + \langle p, B(\bar q, (e^{2 i \theta} I - A)^{-1} B(q, q)) \rangle \big].

Their zeros along a fold, period-doubling or Neimark-Sacker curve are the cusp of cycles
(CPC), the generalized period doubling (GPD) and the Chenciner point (CH).  ``c`` and ``d``
do not depend on the choice of ``q`` (``q -> -q``, ``q -> e^{i phi} q``); ``b`` changes sign
with ``q``, so :func:`fold_coefficient` orients ``q`` along a given vector.  With ``|q| = 1``
in the section coordinates (Euclidean, orthogonal to the flow at ``x(0)``) the values are
those of the map on that section; the periodic normal forms of Kuznetsov, Govaerts, Doedel
& Dhooge (2005) have other normalisations but the same zeros.
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_po.codim2.poincare_map import PoincareMap


#: a second eigenvalue of the map closer than this to the critical one makes it double: at a
#: located 1:1 or 1:2 resonance of a decoupled (semisimple) pair the two are ~1e-8 apart
SIMPLE_GAP = 1e-6


def _eigenpair(a: np.ndarray, target: complex):
    """``(mu, q, p)``: the eigenvalue of ``a`` closest to ``target``, ``|q| = 1``, ``conj(p) q = 1``.

    Raises :class:`ProblemSpecError` where that eigenvalue is not simple: another one within
    :data:`SIMPLE_GAP` (a semisimple double eigenvalue, whose eigenvector ``eig`` picks at
    random in the plane) or ``conj(p) q = 0`` (a Jordan block).
    """
    lam, right = np.linalg.eig(a)
    k = int(np.argmin(np.abs(lam - target)))
    others = np.delete(lam, k)
    if others.size and np.min(np.abs(others - lam[k])) < SIMPLE_GAP * (1.0 + abs(lam[k])):
        raise ProblemSpecError(f"the Poincaré map's eigenvalue {lam[k]:.6g} is double; no normal "
                               "form of a codimension-one bifurcation of cycles exists there")
    q = right[:, k] / np.linalg.norm(right[:, k])
    lam_t, left = np.linalg.eig(a.T)
    j = int(np.argmin(np.abs(lam_t - np.conj(lam[k]))))
    p = left[:, j]
    scale = np.vdot(p, q)
    if abs(scale) < 1e-12 * np.linalg.norm(p):
        raise ProblemSpecError(f"the Poincaré map's eigenvalue {lam[k]:.6g} is not simple; no normal "
                               "form of a codimension-one bifurcation of cycles exists there")
    return lam[k], q, p / np.conj(scale)


def _solve_off_resonance(a: np.ndarray, shift: complex, rhs: np.ndarray, point: str) -> np.ndarray:
    """``(shift I - a)^{-1} rhs``, the centre-manifold correction of a normal form.

    ``shift`` is ``1`` (the quadratic correction ``h``) or ``e^{2 i theta}`` (``h20``); the
    matrix is singular where ``shift`` is itself a multiplier, i.e. at the codimension-two
    point ``point`` (fold-flip, fold-Neimark-Sacker, the 1:2 resonance), where the
    codimension-one coefficient does not exist.  Raises :class:`ProblemSpecError` there.
    """
    try:
        return np.linalg.solve(shift * np.eye(a.shape[0]) - a, rhs)
    except np.linalg.LinAlgError as err:
        raise ProblemSpecError(
            f"the Poincaré map has the multiplier {complex(shift):.6g} as well: the cycle is at a "
            f"{point} point, where this normal-form coefficient does not exist; continue past it "
            "or start the curve elsewhere") from err


def fold_coefficient(jets: PoincareMap, orientation: np.ndarray | None = None) -> float:
    """``b`` of the fold of cycles (multiplier ``+1``).

    ``orientation`` (a state-space vector, e.g. the fold's eigenfunction at ``tau = 0``)
    fixes the sign of ``q``: ``q`` points along its projection onto the section.
    """
    _, q, p = _eigenpair(jets.linear(), 1.0)
    q, p = np.real(q), np.real(p)
    if orientation is not None and q @ (jets.basis.T @ orientation) < 0:
        q, p = -q, -p
    return float(0.5 * p @ jets.jets(q, order=2)[1])


def flip_coefficient(jets: PoincareMap) -> float:
    """``c`` of the period doubling (multiplier ``-1``)."""
    a = jets.linear()
    _, q, p = _eigenpair(a, -1.0)
    q, p = np.real(q), np.real(p)
    _, bqq, cqqq = jets.jets(q, order=3)
    h = _solve_off_resonance(a, 1.0, bqq, "fold-flip")
    return float(p @ cqqq / 6.0 + 0.5 * p @ np.real(jets.second(q, h)))


def neimark_sacker_coefficient(jets: PoincareMap, theta: float | None = None) -> float:
    """``d`` of the Neimark-Sacker bifurcation at the multipliers ``e^{+- i theta}``.

    ``theta`` (in ``(0, pi)``) selects the pair; ``None``: the complex pair closest to the unit
    circle.
    """
    a = jets.linear()
    if theta is None:
        lam = np.linalg.eigvals(a)
        upper = lam[lam.imag > 1e-10]
        if upper.size == 0:
            raise ProblemSpecError("the Poincaré map has no complex multipliers: no Neimark-Sacker "
                                   "normal form")
        theta = float(np.angle(upper[np.argmin(np.abs(np.abs(upper) - 1.0))]))
    mu, q, p = _eigenpair(a, np.exp(1j * abs(theta)))
    theta = float(np.angle(mu))
    qr, qi = np.real(q), np.imag(q)
    _, d2, d3 = jets.jets(np.column_stack([qr, qi, qr + qi, qr - qi]), order=3)
    c_aab = (d3[:, 2] - d3[:, 3] - 2.0 * d3[:, 1]) / 6.0
    c_abb = (d3[:, 2] + d3[:, 3] - 2.0 * d3[:, 0]) / 6.0
    cqqq_bar = d3[:, 0] + c_abb + 1j * (c_aab + d3[:, 1])
    b_ab = (d2[:, 2] - d2[:, 3]) / 4.0
    bqq, bqq_bar = d2[:, 0] - d2[:, 1] + 2j * b_ab, d2[:, 0] + d2[:, 1]
    h11 = _solve_off_resonance(a, 1.0, bqq_bar, "fold-Neimark-Sacker")
    h20 = _solve_off_resonance(a, np.exp(2j * theta), bqq, "strong-resonance")
    bq_h11, bqbar_h20 = jets.second_many([(q, h11), (np.conj(q), h20)])
    total = np.vdot(p, cqqq_bar) + 2.0 * np.vdot(p, bq_h11) + np.vdot(p, bqbar_h20)
    return float(0.5 * np.real(np.exp(-1j * theta) * total))
