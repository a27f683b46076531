r"""Center-manifold normal forms of an equilibrium by the homological equation, order by order.

At an equilibrium ``x_0`` with ``A = f_x(x_0)``, let ``lambda_1..lambda_c`` be the critical
eigenvalues (``0`` or ``+- i omega``), ``q_i`` their eigenvectors and ``p_i`` the adjoint
ones with ``<p_i, q_j> = conj(p_i)^T q_j = delta_ij``.  The center manifold is
parametrised by ``xi in C^c`` (with ``xi_j = conj(xi_i)`` for conjugate pairs),

.. math:: x = x_0 + H(\xi) = x_0 + \sum_i q_i \xi_i + \sum_{|\alpha| \ge 2} h_\alpha \xi^\alpha,
          \qquad \dot\xi_i = \lambda_i \xi_i + \sum_{\alpha\ \text{resonant for}\ i}
          g_{i,\alpha} \xi^\alpha,

(plain coefficients, no factorials: ``g_{z,(2,1)}`` is ``c_1`` of
``z' = i omega z + c_1 z |z|^2``).  Substituting into ``x' = f(x)`` gives the homological
equation (Kuznetsov 1999; Kuznetsov 2004, Ch. 8, critical normal forms of n-dimensional systems)

.. math:: A H(\xi) + F(H(\xi)) = D H(\xi)\,\big(\Lambda \xi + G(\xi)\big), \qquad
          F(y) = \sum_{k \ge 2} \tfrac{1}{k!} D^k f(x_0)[y, \dots, y],

and, collecting ``xi^alpha`` (``mu_alpha = sum_j alpha_j lambda_j``),

.. math:: (A - \mu_\alpha I)\, h_\alpha = \sum_{i \in S_\alpha} q_i g_{i,\alpha}
          + R_\alpha - F_\alpha,

with ``F_alpha`` the ``xi^alpha`` coefficient of ``F(H)`` (a sum over multisets
``{beta_1..beta_k}`` of lower monomials with ``sum beta = alpha``, weight
``1 / prod(multiplicities!)``, of ``D^k f[h_beta_1, ..., h_beta_k]``) and
``R_alpha = sum_i sum_gamma beta_i h_beta g_{i,gamma}`` (``beta = alpha - gamma + e_i``,
``|beta| >= 2``) the terms of ``DH G`` from lower coefficients.  ``S_alpha`` is the set of
variables ``i`` for which ``alpha`` is resonant, ``mu_alpha = lambda_i``; there ``A - mu I``
is singular, solvability gives

.. math:: g_{i,\alpha} = \langle p_i, F_\alpha - R_\alpha \rangle,

and ``h_alpha`` is the solution with ``<p_i, h_alpha> = 0`` (bordered solve), the standard
choice of Kuznetsov 1999.  Resonance is decided structurally, from integer frequency
signatures ``sigma_i`` (``lambda_i = i sigma_i . omega``): ``alpha`` is resonant for ``i``
iff ``sum_j alpha_j sigma_j = sigma_i``, so nearby numerical coincidences are not mistaken
for resonances; a non-resonant ``A - mu I`` that is numerically singular (a strong
resonance ``omega_1 : omega_2 = 1 : 2`` at a Hopf-Hopf point, say) is refused.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError

#: largest condition number of a non-resonant ``A - mu I`` (beyond: a strong resonance)
RESONANCE_CONDITION = 1e10


@frozen(kw_only=True, eq=False)
class CenterManifoldExpansion:
    """Result of :func:`expand`: ``g[(i, alpha)]`` (resonant coefficients), ``h[alpha]``, and
    ``scale[(i, alpha)] = |p_i| (|F_alpha| + |R_alpha|)``, the size of what ``g`` is made of
    (a coefficient far below its scale is zero up to rounding)."""

    g: dict
    h: dict
    scale: dict


def monomials(count: int, degree: int) -> list:
    """Exponent tuples of ``count`` variables with total degree ``degree``."""
    return [a for a in itertools.product(range(degree + 1), repeat=count) if sum(a) == degree]


def _multisets(alpha: tuple, keys: list, start: int = 0):
    """Multisets (non-decreasing index lists into ``keys``) of monomials summing to ``alpha``."""
    if not any(alpha):
        yield []
        return
    for j in range(start, len(keys)):
        beta = keys[j]
        rest = tuple(a - b for a, b in zip(alpha, beta))
        if min(rest) < 0:
            continue
        for tail in _multisets(rest, keys, j):
            yield [j] + tail


def _nonlinear_term(alpha, h, forms) -> np.ndarray:
    """``F_alpha``: the ``xi^alpha`` coefficient of ``F(H(xi))`` (module docstring)."""
    keys = sorted(h, key=sum)
    total = 0.0
    for parts in _multisets(alpha, keys):
        if len(parts) < 2:
            continue
        weight = 1.0 / math.prod(math.factorial(parts.count(j)) for j in set(parts))
        # lowest orders first: the highest-order vector goes to the forms' free slot
        args = [h[keys[j]] for j in sorted(parts, key=lambda j: sum(keys[j]))]
        total = total + weight * forms(*args)
    return np.asarray(total, dtype=complex)


def _feedback(alpha, h, g, count) -> np.ndarray:
    """``R_alpha``: ``xi^alpha`` terms of ``DH(xi) G(xi)`` with ``|beta| >= 2``."""
    total = 0.0
    for (i, gamma), coefficient in g.items():
        beta = tuple(a - c + (1 if j == i else 0) for j, (a, c) in enumerate(zip(alpha, gamma)))
        if min(beta) < 0 or sum(beta) < 2 or beta not in h:
            continue
        total = total + beta[i] * coefficient * h[beta]
    return np.asarray(total, dtype=complex)


def expand(A: np.ndarray, eigenvalues, right, left, signatures, forms, order: int) -> CenterManifoldExpansion:
    """Resonant coefficients ``g_{i, alpha}`` for ``2 <= |alpha| <= order`` and the
    ``h_alpha`` for ``|alpha| < order`` (the module docstring).

    Parameters
    ----------
    A : (n, n) array
        ``f_x`` at the equilibrium (dense).
    eigenvalues : (c,) complex
        Critical eigenvalues ``lambda_i`` (exactly ``0`` or ``+- i omega``).
    right, left : (n, c) complex
        ``q_i`` and ``p_i`` with ``conj(p_i)^T q_j = delta_ij``.
    signatures : (c, r) int
        Frequency signatures: ``alpha`` is resonant for ``i`` iff ``alpha . sigma = sigma_i``.
    forms : callable
        ``forms(v_1, ..., v_k)`` = ``D^k f(x_0)[v_1, ..., v_k]``, ``k = 2..order``.
    order : int
        Highest order of the coefficients.
    """
    A = np.asarray(A, dtype=complex)
    n = A.shape[0]
    lam = np.asarray(eigenvalues, dtype=complex)
    right, left = np.asarray(right, complex), np.asarray(left, complex)
    sig = np.asarray(signatures, dtype=int)
    count = lam.size
    # the variable conjugate to each (itself for a real one): sigma_j = -sigma_i
    mirror = [next(j for j in range(count) if np.array_equal(sig[j], -sig[i])) for i in range(count)]
    h = {tuple(int(j == i) for j in range(count)): right[:, i] for i in range(count)}
    g, scale = {}, {}
    for degree in range(2, order + 1):
        for alpha in monomials(count, degree):
            resonant = [i for i in range(count) if np.array_equal(np.asarray(alpha) @ sig, sig[i])]
            if degree == order and not resonant:
                continue  # no h of the highest order is needed
            image = tuple(alpha[mirror[j]] for j in range(count))
            if image in h or (degree == order and all((mirror[i], image) in g for i in resonant)):
                # a real field: h_conj(alpha) = conj(h_alpha), g_{conj i, conj alpha} = conj(g_{i, alpha})
                for i in resonant:
                    g[(i, alpha)] = np.conj(g[(mirror[i], image)])
                    scale[(i, alpha)] = scale[(mirror[i], image)]
                if degree < order:
                    h[alpha] = np.conj(h[image])
                continue
            feedback, nonlinear = _feedback(alpha, h, g, count), _nonlinear_term(alpha, h, forms)
            rhs = feedback - nonlinear
            for i in resonant:
                g[(i, alpha)] = complex(-(np.conj(left[:, i]) @ rhs))
                scale[(i, alpha)] = float(np.linalg.norm(left[:, i])
                                          * (np.linalg.norm(feedback) + np.linalg.norm(nonlinear)))
            if degree == order:
                continue
            rhs = rhs + sum(right[:, i] * g[(i, alpha)] for i in resonant)
            shifted = A - (np.asarray(alpha) @ lam) * np.eye(n)
            if resonant:
                border = len(resonant)
                m = np.block([[shifted, right[:, resonant]],
                              [np.conj(left[:, resonant]).T, np.zeros((border, border))]])
                h[alpha] = np.linalg.solve(m, np.concatenate([rhs, np.zeros(border)]))[:n]
            else:
                if np.linalg.cond(shifted) > RESONANCE_CONDITION:
                    raise ProblemSpecError(
                        f"the monomial {alpha} of the center-manifold variables is numerically "
                        "resonant (A - mu I is singular for a mu that is not a critical "
                        "eigenvalue): a strong resonance such as omega_1 = 2 omega_2, where "
                        "this normal form does not apply")
                h[alpha] = np.linalg.solve(shifted, rhs)
    return CenterManifoldExpansion(g=g, h=h, scale=scale)
