r"""Multilinear forms of a vector field up to order five, from its Jacobian by differences.

The normal forms of codimension-two equilibria need the symmetric forms

.. math:: D^k f(x)[v_1, \dots, v_k], \qquad k = 2, \dots, 5,

for real and complex arguments (complex-multilinear, no conjugation).  A field
``VectorField`` gives ``f`` and ``f_x`` only, so they are built from ``f_x``:

1. **Taylor matrices along a direction.**  For a real direction ``w`` the matrix function
   ``J(t) = f_x(x + t w)`` has the Taylor coefficients
   ``M_m(w) = d^m J / dt^m (0) = D^{m+1} f(x)[w^m, .]`` (a matrix: the last slot is free).
   ``J`` is sampled at the nine points ``t_j = j h``, ``j = -4..4``, and the interpolating
   polynomial of degree 8 gives ``M_0 .. M_4`` at once.  Error of ``M_m``: truncation
   ``O((h / L)^{9-m})`` (``L`` the length over which ``f`` is far from its Taylor
   polynomial, unknown), rounding ``O(eps / h^m)``.  So the step is chosen per direction by
   halving: from ``h_0`` (:data:`STEP` for ``m >= 3``, a quarter of it for ``m <= 2``,
   relative to ``(1 + |x|_inf) / |w|_inf``), ``M_m(h / 2)`` is compared with ``M_m(h)`` (the
   even nodes of the finer fit are the nodes of the coarser one, so a halving costs four
   evaluations).  The halving stops once two fits agree to :data:`AGREEMENT`, where their
   difference grows again (rounding dominates) or after :data:`HALVINGS` halvings; the
   coarser fit of the closest pair is taken (its error is at most about their difference,
   its rounding error the smaller).  For a polynomial field of degree ``<= 9`` the truncation
   error vanishes and one comparison suffices.
2. **Polarisation.**  With ``m = k - 1`` real vectors ``r_1..r_m`` in the polarised slots,

   .. math:: D^{m+1} f[r_1, \dots, r_m, u] = \frac{1}{2^{m-1} m!}
             \sum_{\epsilon \in \{\pm1\}^m,\ \epsilon_1 = 1} \epsilon_1\cdots\epsilon_m\,
             M_m\Big(\sum_i \epsilon_i r_i\Big) u

   (the terms of ``epsilon`` and ``-epsilon`` are equal, so half the signs suffice).  Where
   the ``r_i`` are copies of only two vectors ``v_1, v_2`` (the real and imaginary parts of
   an eigenvector: most of the forms), all ``D^{m+1} f[v_1^j, v_2^{m-j}, .]`` come at once
   from ``M_m`` along ``m + 1`` directions ``cos t_k v_1 + sin t_k v_2`` (a homogeneous
   polynomial of degree ``m`` in ``(cos t, sin t)``), and a single vector needs ``M_m``
   along itself only.
3. **Complex arguments** are split into real and imaginary parts by multilinearity; the
   free slot takes a complex vector directly.

Directions repeat across the forms of one normal-form computation (all the forms of the
critical eigenvectors lie in their real span), so the samples and the Taylor matrices are
cached per direction, and real vectors are turned to have their largest component positive
(``conj q`` and ``q`` then share directions): the second Lyapunov coefficient of a
3-dimensional field costs about 470 Jacobian evaluations (measured on a bent Bautin form).

A field with analytic derivatives can pass its own forms to the normal-form functions
instead: any callable ``forms(*vectors)`` with this signature (see :class:`DifferenceForms`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_model.vector_field import VectorField

#: first relative step of the nine-point Taylor fit for ``M_3, M_4`` (the balance of
#: truncation and rounding for a field that is smooth on the unit scale); ``M_0..M_2`` start
#: at a quarter of it (their rounding error is smaller), on the nodes of the same ladder
STEP = 0.02
#: relative agreement of two successive fits that ends the halving of the step
AGREEMENT = 1e-9
#: most halvings of the step per direction
HALVINGS = 5
#: nodes of the Taylor fit, in units of the step
NODES = np.arange(-4, 5, dtype=float)
#: highest order of the forms (``M_4``: fifth derivatives of ``f``)
MAX_ORDER = 5
_FIT = np.linalg.inv(np.vander(NODES, N=NODES.size, increasing=True))  # samples -> t^m coefficients


def _dense(a) -> np.ndarray:
    return a.toarray() if hasattr(a, "toarray") else np.asarray(a, dtype=float)


def _signed(factor, r):
    """``(factor, r)`` with ``r`` turned so that its largest component is positive (the
    sign goes to ``factor``): ``conj q`` and ``q`` then share their real directions."""
    r = np.asarray(r, dtype=float)
    if np.any(r) and r[int(np.argmax(np.abs(r)))] < 0:
        return -factor, -r
    return factor, r


class DifferenceForms:
    """``D^k f(x, p)[v_1, ..., v_k]`` (``k = 2..5``) from differences of ``f_x``.

    Call it with ``k`` vectors (real or complex, length ``dim``); the result is the
    ``(dim,)`` vector of the symmetric form, complex when any argument is.  ``calls``
    counts the Jacobian evaluations.  One instance belongs to one point ``(x, p)``: it
    caches the Taylor matrices of every direction it has used.
    """

    def __init__(self, field: VectorField, x, p):
        self.field = field
        self.x = np.asarray(x, dtype=float)
        self.p = np.asarray(p, dtype=float)
        self.calls = 0
        self._taylor: dict = {}
        self._samples: dict = {}  # direction -> {t: f_x(x + t w)}, shared by the orders
        self._centre = None

    def _jacobian(self, x) -> np.ndarray:
        self.calls += 1
        return _dense(self.field.jacobian_x(x, self.p))

    def _fit(self, w: np.ndarray, h: float, samples: dict) -> np.ndarray:
        """``M_0 .. M_4`` from the nine nodes ``j h``; ``samples`` caches ``J`` by node."""
        def at(t):
            if t not in samples:
                if t == 0.0:
                    if self._centre is None:
                        self._centre = self._jacobian(self.x)
                    samples[t] = self._centre
                else:
                    samples[t] = self._jacobian(self.x + t * w)
            return samples[t]

        values = np.stack([at(j * h) for j in NODES])
        coefficients = np.tensordot(_FIT, values, axes=1)[:MAX_ORDER]
        factors = np.array([math.factorial(m) / h ** m for m in range(MAX_ORDER)])
        return coefficients * factors[:, None, None]

    def taylor(self, w: np.ndarray, order: int = MAX_ORDER - 1) -> np.ndarray:
        """``M_0 .. M_4`` along the real direction ``w``: array ``(5, dim, dim)``, with the
        step chosen for ``M_order`` (module docstring)."""
        key = (order, w.tobytes())
        if key not in self._taylor:
            h = STEP * (1.0 + float(np.max(np.abs(self.x)))) / float(np.max(np.abs(w)))
            if order <= 2:
                h = 0.25 * h
            samples = self._samples.setdefault(w.tobytes(), {})
            coarse = self._fit(w, h, samples)
            best, best_change = coarse, np.inf
            for _ in range(HALVINGS):
                h = 0.5 * h
                fine = self._fit(w, h, samples)
                change = float(np.max(np.abs(fine[order] - coarse[order])))
                if change >= best_change:
                    break  # rounding dominates from here on
                # the coarser fit of the closest pair: its error is at most about the change
                # (truncation) and it carries the smaller rounding error
                best, best_change = coarse, change
                if change <= AGREEMENT * float(np.max(np.abs(fine[order]))):
                    break
                coarse = fine
            self._taylor[key] = best
        return self._taylor[key]

    def _pair_forms(self, v1: np.ndarray, v2: np.ndarray, m: int) -> np.ndarray:
        """``T_j = D^{m+1} f[v1^j, v2^(m-j), .]`` for ``j = 0..m``: array ``(m+1, dim, dim)``.

        ``M_m(cos t v1 + sin t v2) = sum_j C(m, j) cos^j t sin^(m-j) t T_j`` at the ``m + 1``
        angles ``t_k = k pi / (m + 1)`` is solved for the ``T_j``.
        """
        key = ("pair", m, v1.tobytes(), v2.tobytes())
        if key not in self._taylor:
            angles = np.arange(m + 1) * np.pi / (m + 1)
            c, s = np.cos(angles), np.sin(angles)
            basis = np.array([[math.comb(m, j) * c[k] ** j * s[k] ** (m - j) for j in range(m + 1)]
                              for k in range(m + 1)])
            values = np.stack([self.taylor(c[k] * v1 + s[k] * v2, m)[m] for k in range(m + 1)])
            self._taylor[key] = np.tensordot(np.linalg.inv(basis), values, axes=1)
        return self._taylor[key]

    def _real_form(self, reals: list, u: np.ndarray) -> np.ndarray:
        """``D^{m+1} f[r_1..r_m, u]`` for real ``r_i`` (module docstring): directly for one
        distinct vector, from :meth:`_pair_forms` for two, by polarisation for more."""
        m = len(reals)
        if any(not np.any(r) for r in reals):
            return np.zeros(self.x.size, dtype=complex)
        distinct = {}
        for r in reals:
            distinct.setdefault(r.tobytes(), [r, 0])[1] += 1
        groups = sorted(distinct.items())  # symmetric: one order, more cache hits
        if len(groups) == 1:
            return self.taylor(reals[0], m)[m] @ u
        if len(groups) == 2:
            (_, (v1, n1)), (_, (v2, _)) = groups
            return self._pair_forms(v1, v2, m)[n1] @ u
        reals = [r for _, (r, n) in groups for _ in range(n)]
        total = np.zeros((self.x.size, self.x.size))
        for signs in itertools.product((1.0, -1.0), repeat=m - 1):
            eps = (1.0,) + signs
            direction = sum(e * r for e, r in zip(eps, reals))
            if not np.any(direction):
                continue
            total += np.prod(eps) * self.taylor(direction, m)[m]
        return (total @ u) / (2 ** (m - 1) * math.factorial(m))

    def __call__(self, *vectors) -> np.ndarray:
        k = len(vectors)
        if not 2 <= k <= MAX_ORDER:
            raise ProblemSpecError(f"DifferenceForms gives forms of order 2..{MAX_ORDER}, got {k} vectors")
        vectors = [np.asarray(v) for v in vectors]
        polarised, free = vectors[:-1], vectors[-1].astype(complex)
        # complex-multilinear split of the polarised slots into real and imaginary parts
        parts = [[_signed(1.0, np.real(v))] + ([_signed(1j, np.imag(v))]
                                               if np.iscomplexobj(v) and np.any(np.imag(v)) else [])
                 for v in polarised]
        out = np.zeros(self.x.size, dtype=complex)
        for combo in itertools.product(*parts):
            factor = np.prod([c for c, _ in combo])
            out += factor * self._real_form([r for _, r in combo], free)
        if not any(np.iscomplexobj(v) for v in vectors):
            return out.real
        return out
