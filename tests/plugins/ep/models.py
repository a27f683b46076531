"""Vector fields with closed-form bifurcations, for the equilibrium tests."""

import numpy as np
import scipy.sparse as sp

from contcore_model import VectorField


def scalar(f, dfdx, name):
    return VectorField(dim=1, parameters=("p",), f=lambda x, p: np.array([f(x[0], p[0])]),
                       dfdx=lambda x, p: np.array([[dfdx(x[0], p[0])]]), name=name)


FOLD = scalar(lambda x, p: p - x * x, lambda x, p: -2 * x, "fold")
TRANSCRITICAL = scalar(lambda x, p: p * x - x * x, lambda x, p: p - 2 * x, "transcritical")
PITCHFORK = scalar(lambda x, p: p * x - x ** 3, lambda x, p: p - 3 * x * x, "pitchfork")
ISOLA = scalar(lambda x, p: x * x + p * p - 1.0, lambda x, p: 2 * x, "isola")


def brusselator():
    """``u' = A - (B+1) u + u^2 v``, ``v' = B u - u^2 v``: Hopf at ``B = 1 + A^2``, frequency ``A``."""
    def f(x, p):
        A, B = p[0], p[1]
        u, v = x[0], x[1]
        return np.array([A - (B + 1) * u + u * u * v, B * u - u * u * v])

    def dfdx(x, p):
        B = p[1]
        u, v = x[0], x[1]
        return np.array([[-(B + 1) + 2 * u * v, u * u], [B - 2 * u * v, -u * u]])

    return VectorField(dim=2, parameters=("A", "B"), f=f, dfdx=dfdx, name="brusselator")


def bratu(n):
    """``u'' + lam e^u = 0`` on (0, 1), u = 0 at both ends, central differences on n interior nodes."""
    h = 1.0 / (n + 1)
    lap = sp.diags([np.ones(n - 1), -2 * np.ones(n), np.ones(n - 1)], [-1, 0, 1], format="csr") / h ** 2

    def f(x, p):
        return lap @ x + p[0] * np.exp(x)

    def dfdx(x, p):
        return sp.csr_array(lap + sp.diags(p[0] * np.exp(x)))

    def dfdp(x, p):
        return np.exp(x).reshape(-1, 1)

    return VectorField(dim=n, parameters=("lam",), f=f, dfdx=dfdx, dfdp=dfdp, name=f"bratu{n}")


def brusselator_with_slaved_chain(n):
    """A Brusselator driving ``n`` damped linear cells that do not feed back.

    The Jacobian is block lower-triangular, so its eigenvalues are the Brusselator's and
    the cells' (``-2 - 0.01 k``): the Hopf point stays at ``B = 1 + A^2`` in ``2 + n``
    dimensions, with a spectrum a sparse eigensolver separates easily.
    """
    decay = -2.0 - 0.01 * np.arange(n)
    core = brusselator()

    def f(x, p):
        return np.concatenate([core.f(x[:2], p), decay * x[2:] + x[0] - p[0]])

    def dfdx(x, p):
        coupling = sp.csr_array((np.ones(n), (np.arange(n), np.zeros(n, dtype=int))), shape=(n, 2))
        return sp.csr_array(sp.block_array([[sp.csr_array(core.dfdx(x[:2], p)), None],
                                            [coupling, sp.diags(decay)]]))

    return VectorField(dim=2 + n, parameters=("A", "B"), f=f, dfdx=dfdx, name=f"brusselator+{n}")


def predator_prey():
    """AUTO's ``pp2`` demo: fish ``u1`` and sharks ``u2`` with a harvesting ``quota``,
    ``u1' = a u1 (1 - u1) - u1 u2 - quota (1 - exp(-c u1))``, ``u2' = -u2 + d u1 u2``.

    With ``(a, c, d) = (3, 5, 3)`` the trivial state is a transcritical branch point at
    ``quota = a / c = 0.6`` (AUTO-07p: BP at 0.6000003).
    """
    def f(x, p):
        q, a, c, d = p
        return np.array([a * x[0] * (1 - x[0]) - x[0] * x[1] - q * (1 - np.exp(-c * x[0])),
                         -x[1] + d * x[0] * x[1]])

    return VectorField(dim=2, parameters=("quota", "a", "c", "d"), f=f, name="pp2")
