r"""Derivatives of the Poincaré map of a collocated cycle, from the variational equations.

For the cycle ``x_0(t)`` of period ``T`` through ``x_0 = x_0(0)`` let
``X(t, s) = \Phi^t(x_0 + s u)`` be the flow from the line through ``x_0`` in the direction
``u``.  Its ``s``-derivatives at ``s = 0`` solve the variational equations of first to third
order along the cycle (``A, B, C``: the first, second and third derivatives of ``f`` at
``x_0(t)``):

.. math::
    X_1' = A X_1,\ X_1(0) = u; \qquad X_2' = A X_2 + B(X_1, X_1),\ X_2(0) = 0;

    X_3' = A X_3 + 3 B(X_1, X_2) + C(X_1, X_1, X_1),\ X_3(0) = 0.

They are solved on the cycle's own mesh by the cycle's own collocation scheme (the rows
``r_x y = h_i T g(c_{ik})`` of the linearised collocation residual with the inhomogeneity
``g`` at the Gauss nodes, closed by ``y(0)``; one sparse LU serves every order and line), so
the jets are those of the discrete map whose fixed point the discrete cycle is exactly.

*Autonomous cycle.*  The section is the hyperplane ``\Sigma = \{n^T (x - x_0) = 0\}``,
``n = f(x_0)``, with an orthonormal basis ``Q`` of ``n^\perp`` as coordinates ``\xi``.  The
map is ``P(\xi) = Q^T (X(\tau(\xi), \xi) - x_0)`` with the return time ``\tau`` from
``n^T (X(\tau, \xi) - x_0) = 0``.  Along the line ``\tau(s) = T + \delta_1 s + \delta_2 s^2/2
+ \delta_3 s^3 / 6`` and, by Faà di Bruno for ``Y(s) = X(\tau(s), s)``,

.. math::
    Y_1 = X_s + X_t \delta_1, \quad
    Y_2 = X_{ss} + 2 X_{ts} \delta_1 + X_{tt} \delta_1^2 + X_t \delta_2,

    Y_3 = X_{sss} + 3 X_{tss} \delta_1 + 3 X_{tts} \delta_1^2 + X_{ttt} \delta_1^3
          + 3 X_{ts} \delta_2 + 3 X_{tt} \delta_1 \delta_2 + X_t \delta_3,

where, at ``t = T`` (``x = x_0``), ``X_t = f``, ``X_{tt} = A f``, ``X_{ttt} = B(f, f) + A^2 f``,
``X_{ts} = A X_1``, ``X_{tss} = B(X_1, X_1) + A X_2``, ``X_{tts} = B(X_1, f) + A^2 X_1``, and
each ``\delta_k`` makes ``n^T Y_k = 0``.  Then ``D^k P(0)[\xi^k] = Q^T Y_k``.

*Forced cycle.*  The map is the period map ``x(0) -> x(T)`` of the whole state space (no
section, no return time): ``D^k P[u^k] = X_k(T)``.

Mixed derivatives come from lines by polarisation:
``B(u, v) = (D^2 P[(u + v)^2] - D^2 P[(u - v)^2]) / 4`` and
``C(u, u, v) = (D^3 P[(u + v)^3] - D^3 P[(u - v)^3] - 2 D^3 P[v^3]) / 6``.
The field's second and third derivatives are differences at all nodes at once: of an
analytic Jacobian, central differences for ``B`` (error ``O(h^2)``) and second differences
with Richardson extrapolation for ``C`` (error ``O(h^4)``), as in
:mod:`contcore_model.directional_derivatives`; without one, second and third differences of
``f`` along lines (a difference Jacobian differenced again would keep only ~5 digits).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.errors import ConvergenceError
from contcore_po.collocation.segment import CollocationSegment
from contcore_model.directional_derivatives import RELATIVE_STEP, SECOND_DIFFERENCE_STEP


#: relative steps of the differences of ``f`` itself (fields without an analytic Jacobian,
#: whose difference Jacobian is too noisy to be differenced again): second differences,
#: error ``O(h^2)`` + rounding ``O(eps / h^2)``; third differences with Richardson
#: extrapolation, ``O(h^4)`` + ``O(eps / h^3)``
VALUE_SECOND_STEP = 1e-4
VALUE_THIRD_STEP = 2e-3


@frozen(kw_only=True, eq=False)
class _Derivatives:
    """``A``, ``B`` and ``C`` of the field at the points ``x`` (``(dim, m)``), times ``t``.

    The forms act on ``k`` directions at once, arrays ``(dim, m, k)`` (one field call for all
    ``m k`` points; each direction its own difference step).  With an analytic Jacobian ``B``
    and ``C`` are central and (Richardson-extrapolated) second differences of ``f_x``;
    otherwise differences of ``f`` along lines.
    """

    segment: CollocationSegment
    x: np.ndarray
    t: np.ndarray
    p: np.ndarray
    jac: np.ndarray = field(init=False)

    def __attrs_post_init__(self):
        object.__setattr__(self, "jac", np.asarray(self.segment.field.jacobian_x(self.x, self.p, self.t), float))

    @property
    def _analytic(self) -> bool:
        return self.segment.field.dfdx is not None

    def _flat(self, fun, shifted):
        """``fun`` at the points ``x + shifted`` (``(dim, m, k)``), reshaped to ``(..., m, k)``."""
        dim, m, k = shifted.shape
        points = (self.x[:, :, None] + shifted).reshape(dim, m * k)
        out = np.asarray(fun(points, self.p, np.repeat(self.t, k)), float)
        return out.reshape(out.shape[:-1] + (m, k))

    def _jacobian(self, shifted):
        return self._flat(self.segment.field.jacobian_x, shifted)

    def _values(self, shifted):
        return self._flat(self.segment.field.rhs, shifted)

    def _steps(self, relative, u):
        """Per-direction steps ``relative (1 + |x|) / max |u_k|`` (0 for a zero direction)."""
        size = np.max(np.abs(u), axis=(0, 1))
        scale = relative * (1.0 + float(np.max(np.abs(self.x))))
        return np.divide(scale, size, out=np.zeros_like(size), where=size > 0)

    def linear(self, u):
        """``A u`` at every point."""
        return np.einsum("dem,emk->dmk", self.jac, u)

    def _square(self, u):
        """``B(u, u)`` from values of ``f``."""
        h = self._steps(VALUE_SECOND_STEP, u)
        inv = np.divide(1.0, h * h, out=np.zeros_like(h), where=h > 0)
        return (self._values(h * u) - 2.0 * self._values(0.0 * u) + self._values(-h * u)) * inv

    def second(self, u, w):
        """``B(u, w)`` at every point."""
        if not self._analytic:
            # polarisation of unit-size vectors: no cancellation when |u| and |w| differ
            su, sw = np.max(np.abs(u), axis=(0, 1)), np.max(np.abs(w), axis=(0, 1))
            a = np.divide(u, su, out=np.zeros_like(u), where=su > 0)
            b = np.divide(w, sw, out=np.zeros_like(w), where=sw > 0)
            return su * sw * (self._square(a + b) - self._square(a - b)) / 4.0
        h = self._steps(RELATIVE_STEP, u)
        inv = np.divide(1.0, 2.0 * h, out=np.zeros_like(h), where=h > 0)
        diff = self._jacobian(h * u) - self._jacobian(-h * u)
        return np.einsum("demk,emk->dmk", diff, w) * inv

    def third(self, u):
        """``C(u, u, u)`` at every point."""
        if self._analytic:
            h = self._steps(SECOND_DIFFERENCE_STEP, u)

            def difference(step):
                jp, jm = self._jacobian(step * u), self._jacobian(-step * u)
                inv = np.divide(1.0, step * step, out=np.zeros_like(step), where=step > 0)
                return np.einsum("demk,emk->dmk", jp - 2.0 * self.jac[..., None] + jm, u) * inv
        else:
            h = self._steps(VALUE_THIRD_STEP, u)

            def difference(step):
                values = [self._values(c * step * u) for c in (2.0, 1.0, -1.0, -2.0)]
                inv = np.divide(1.0, 2.0 * step ** 3, out=np.zeros_like(step), where=step > 0)
                return (values[0] - 2.0 * values[1] + 2.0 * values[2] - values[3]) * inv

        return (4.0 * difference(h) - difference(2.0 * h)) / 3.0


@frozen(kw_only=True, eq=False)
class PoincareMap:
    """Jets of the Poincaré (autonomous) or period (forced) map of the cycle ``v = (x, [T], p)``.

    Build with :meth:`at`.  Section coordinates ``xi`` have ``m = dim - 1`` (autonomous) or
    ``m = dim`` (forced) components; ``basis`` (``(dim, m)``) maps them to the state space.
    """

    segment: CollocationSegment
    v: np.ndarray
    basis: np.ndarray
    x0: np.ndarray
    flow: np.ndarray | None
    nodes: _Derivatives
    start: _Derivatives
    lu: object

    @classmethod
    def at(cls, segment: CollocationSegment, v: np.ndarray) -> "PoincareMap":
        """Factorise the cycle's variational problem at ``v``."""
        x, period, p = segment.split(v)
        mesh, dim, nx = segment.mesh, segment.dim, segment.n_states
        xm = segment.node_states(x).reshape(-1, dim).T
        tm = period * mesh.node_times.ravel()
        initial = sp.csr_matrix((np.ones(dim), (np.arange(dim), np.arange(dim))), shape=(dim, nx))
        system = sp.vstack([segment.jacobian(v)[:, :nx], initial]).tocsc()
        try:
            lu = spla.splu(system)
        except RuntimeError:
            raise ConvergenceError("the cycle's variational equations are singular on its mesh; "
                                   "refine the mesh") from None
        x0 = np.array(x[0], float)
        start = _Derivatives(segment=segment, x=x0[:, None], t=np.zeros(1), p=p)
        if segment.field.autonomous:
            flow = np.asarray(segment.field.rhs(x0, p), float)
            basis = np.linalg.qr(np.column_stack([flow, np.eye(dim)]))[0][:, 1:dim]
        else:
            flow, basis = None, np.eye(dim)
        return cls(segment=segment, v=np.asarray(v, float), basis=basis, x0=x0, flow=flow,
                   nodes=_Derivatives(segment=segment, x=xm, t=tm, p=p), start=start, lu=lu)

    @property
    def dimension(self) -> int:
        """``m``, the number of section coordinates."""
        return self.basis.shape[1]

    def _solve(self, forcing, y0):
        """End values ``y(T)`` and node values of ``y' = T (A y + g)``, ``y(0) = y0``.

        ``forcing`` is ``g`` at the nodes, ``(dim, m_nodes, k)``, or None; ``y0`` is ``(dim, k)``.
        """
        seg = self.segment
        mesh, dim = seg.mesh, seg.dim
        k = y0.shape[1]
        period = seg.period(self.v)
        if forcing is None:
            top = np.zeros((seg.n_equations, k))
        else:
            g = np.moveaxis(forcing, 0, 1).reshape(mesh.ntst, mesh.ncol, dim, k)
            top = (mesh.h[:, None, None, None] * period * g).reshape(seg.n_equations, k)
        y = self.lu.solve(np.vstack([top, y0]))
        states = y.reshape(mesh.npoints, dim, k)
        node = np.einsum("kj,ijdl->ikdl", mesh.basis.values,
                         np.stack([mesh.interval_states(states[..., i]) for i in range(k)], axis=-1))
        return states[-1], node.reshape(-1, dim, k).transpose(1, 0, 2)

    def linear(self) -> np.ndarray:
        """``DP(0)``, ``(m, m)``."""
        return self.jets(np.eye(self.dimension), order=1)[0]

    def jets(self, xi: np.ndarray, order: int = 3):
        """``(D P[xi], D^2 P[xi, xi], D^3 P[xi, xi, xi])`` (up to ``order``) for each column of ``xi``.

        ``xi`` is ``(m,)`` or ``(m, k)`` (real); every result has the same shape.
        """
        xi = np.asarray(xi, float)
        single = xi.ndim == 1
        xi = xi[:, None] if single else xi
        u = self.basis @ xi
        nodes = self.nodes
        e1, n1 = self._solve(None, u)
        ends = [e1]
        if order >= 2:
            e2, n2 = self._solve(nodes.second(n1, n1), np.zeros_like(u))
            ends.append(e2)
        if order >= 3:
            g3 = 3.0 * nodes.second(n1, n2) + nodes.third(n1)
            ends.append(self._solve(g3, np.zeros_like(u))[0])
        if self.flow is not None:
            ends = self._with_return_time(ends)
        out = [self.basis.T @ e for e in ends]
        return [o[:, 0] for o in out] if single else out

    def _with_return_time(self, ends):
        """``Y_1 .. Y_3`` of the module docstring from the flow's ``X_1 .. X_3`` at ``t = T``."""
        s = self.start
        a0 = s.jac[:, :, 0]

        def b0(u, w):  # B(u_i, w_i) at x_0 for the columns of u, w
            return s.second(u[:, None, :], w[:, None, :])[:, 0, :]

        n = self.flow
        f = n[:, None]
        nf = float(n @ n)
        x1 = ends[0]
        ff = np.repeat(f, x1.shape[1], axis=1)
        d1 = -(n @ x1) / nf
        y = [x1 + f * d1]
        if len(ends) >= 2:
            x2 = ends[1]
            xts, xtt = a0 @ x1, a0 @ f
            y2 = x2 + 2.0 * xts * d1 + xtt * d1 ** 2
            d2 = -(n @ y2) / nf
            y.append(y2 + f * d2)
        if len(ends) >= 3:
            xttt = b0(f, f) + a0 @ (a0 @ f)
            xtss = b0(x1, x1) + a0 @ x2
            xtts = b0(x1, ff) + a0 @ (a0 @ x1)
            y3 = (ends[2] + 3.0 * xtss * d1 + 3.0 * xtts * d1 ** 2 + xttt * d1 ** 3
                  + 3.0 * xts * d2 + 3.0 * xtt * d1 * d2)
            d3 = -(n @ y3) / nf
            y.append(y3 + f * d3)
        return y

    def second(self, u: np.ndarray, w: np.ndarray) -> np.ndarray:
        """``B(u, w) = D^2 P(0)[u, w]`` for real or complex section vectors (bilinear)."""
        return self.second_many([(u, w)])[0]

    def second_many(self, pairs) -> list:
        """``[B(u, w) for (u, w) in pairs]``, all lines in one solve."""
        terms, lines = [], []
        for n, (u, w) in enumerate(pairs):
            for a, ca in ((np.real(u), 1.0), (np.imag(u), 1j)):
                for b, cb in ((np.real(w), 1.0), (np.imag(w), 1j)):
                    if np.any(a) and np.any(b):
                        terms.append((n, ca * cb))
                        lines += [a + b, a - b]
        out = [np.zeros(self.dimension, complex) for _ in pairs]
        if lines:
            d2 = self.jets(np.column_stack(lines), order=2)[1]
            for j, (n, c) in enumerate(terms):
                out[n] = out[n] + c * (d2[:, 2 * j] - d2[:, 2 * j + 1]) / 4.0
        return out
