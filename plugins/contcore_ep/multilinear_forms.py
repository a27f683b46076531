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
   ``O(h^{9-m})``, rounding ``O(eps / h^m)``; for ``m = 4`` the two balance at
   ``h ~ eps^{1/9}`` (about ``0.02``).  :data:`STEP` is that, relative to
   ``(1 + |x|_inf) / |w|_inf``.  For a polynomial field of degree ``<= 9`` the truncation
   error vanishes and only rounding (about ``1e-9`` relative for ``m = 4``) is left.
2. **Polarisation.**  With ``m = k - 1`` real vectors ``r_1..r_m`` in the polarised slots,

   .. math:: D^{m+1} f[r_1, \dots, r_m, u] = \frac{1}{2^{m-1} m!}
             \sum_{\epsilon \in \{\pm1\}^m,\ \epsilon_1 = 1} \epsilon_1\cdots\epsilon_m\,
             M_m\Big(\sum_i \epsilon_i r_i\Big) u

   (the terms of ``epsilon`` and ``-epsilon`` are equal, so half the signs suffice).
3. **Complex arguments** are split into real and imaginary parts by multilinearity; the
   free slot takes a complex vector directly.

Directions repeat across the forms of one normal-form computation (all the forms of the
critical eigenvectors lie in their real span), so the Taylor matrices are cached per
direction: the second Lyapunov coefficient of a 3-dimensional field costs a few thousand
Jacobian evaluations.

A field with analytic derivatives can pass its own forms to the normal-form functions
instead: any callable ``forms(*vectors)`` with this signature (see :class:`DifferenceForms`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_model.vector_field import VectorField

#: relative step of the nine-point Taylor fit (see the module docstring: ``eps^{1/9}``)
STEP = 0.02
#: nodes of the Taylor fit, in units of the step
NODES = np.arange(-4, 5, dtype=float)
#: highest order of the forms (``M_4``: fifth derivatives of ``f``)
MAX_ORDER = 5
_FIT = np.linalg.inv(np.vander(NODES, N=NODES.size, increasing=True))  # samples -> t^m coefficients


def _dense(a) -> np.ndarray:
    return a.toarray() if hasattr(a, "toarray") else np.asarray(a, dtype=float)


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
        self._centre = None

    def _jacobian(self, x) -> np.ndarray:
        self.calls += 1
        return _dense(self.field.jacobian_x(x, self.p))

    def taylor(self, w: np.ndarray) -> np.ndarray:
        """``M_0 .. M_4`` along the real direction ``w``: array ``(5, dim, dim)``."""
        key = w.tobytes()
        if key not in self._taylor:
            h = STEP * (1.0 + float(np.max(np.abs(self.x)))) / float(np.max(np.abs(w)))
            if self._centre is None:
                self._centre = self._jacobian(self.x)
            samples = np.stack([self._centre if t == 0 else self._jacobian(self.x + t * h * w)
                                for t in NODES])
            coefficients = np.tensordot(_FIT, samples, axes=1)[:MAX_ORDER]
            factors = np.array([math.factorial(m) / h ** m for m in range(MAX_ORDER)])
            self._taylor[key] = coefficients * factors[:, None, None]
        return self._taylor[key]

    def _real_form(self, reals: list, u: np.ndarray) -> np.ndarray:
        """``D^{m+1} f[r_1..r_m, u]`` for real ``r_i`` by polarisation (module docstring)."""
        m = len(reals)
        reals = sorted(reals, key=lambda r: r.tobytes())  # symmetric: one order, more cache hits
        if any(not np.any(r) for r in reals):
            return np.zeros(self.x.size, dtype=complex)
        total = np.zeros((self.x.size, self.x.size))
        for signs in itertools.product((1.0, -1.0), repeat=m - 1):
            eps = (1.0,) + signs
            direction = sum(e * r for e, r in zip(eps, reals))
            if not np.any(direction):
                continue
            total += np.prod(eps) * self.taylor(direction)[m]
        return (total @ u) / (2 ** (m - 1) * math.factorial(m))

    def __call__(self, *vectors) -> np.ndarray:
        k = len(vectors)
        if not 2 <= k <= MAX_ORDER:
            raise ProblemSpecError(f"DifferenceForms gives forms of order 2..{MAX_ORDER}, got {k} vectors")
        vectors = [np.asarray(v) for v in vectors]
        polarised, free = vectors[:-1], vectors[-1].astype(complex)
        # complex-multilinear split of the polarised slots into real and imaginary parts
        parts = [[(1.0, np.real(v).astype(float))] + ([(1j, np.imag(v).astype(float))]
                                                      if np.iscomplexobj(v) and np.any(np.imag(v)) else [])
                 for v in polarised]
        out = np.zeros(self.x.size, dtype=complex)
        for combo in itertools.product(*parts):
            factor = np.prod([c for c, _ in combo])
            out += factor * self._real_form([r for _, r in combo], free)
        if not any(np.iscomplexobj(v) for v in vectors):
            return out.real
        return out
