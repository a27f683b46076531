"""Truncated normal forms with known coefficients, in real coordinates, and the same fields
after an invertible linear and a near-identity quadratic change of coordinates.

A normal form is given by its real variables (``("w",)`` for a real one, ``("z", a, b)`` for
``z = y_a + i y_b``) and its terms ``(variable, coefficient, exponents)``, the exponents
over the symbols ``w`` (one per real variable) and ``z, conj z`` (two per complex one);
``y' = L y + terms`` with ``L`` the given linear part.  Values and Jacobians are exact
(monomials are differentiated by ``d/dy_a = d/dz + d/dconj z``, ``d/dy_b = i (d/dz - d/dconj z)``).
"""

import numpy as np

from contcore_model import VectorField


class PolynomialNormalForm:
    def __init__(self, dim, linear, variables, terms):
        self.dim = dim
        self.linear = np.asarray(linear, float)
        self.variables = variables  # list of ("w", i) or ("z", a, b)
        self.terms = terms          # list of (variable index, complex coefficient, exponents)

    def _symbols(self, y):
        out = []
        for var in self.variables:
            if var[0] == "w":
                out.append(complex(y[var[1]]))
            else:
                z = y[var[1]] + 1j * y[var[2]]
                out += [z, np.conj(z)]
        return np.array(out)

    def _slots(self):
        """(symbol index, real index, factor) for d symbol / d y."""
        slots, k = [], 0
        for var in self.variables:
            if var[0] == "w":
                slots.append([(k, var[1], 1.0)])
                k += 1
            else:
                a, b = var[1], var[2]
                slots.append([(k, a, 1.0), (k, b, 1j)])
                slots.append([(k + 1, a, 1.0), (k + 1, b, -1j)])
                k += 2
        return [s for group in slots for s in group]

    @staticmethod
    def _monomial(s, exps):
        value = 1.0
        for base, e in zip(s, exps):
            if e:
                value *= base ** e
        return value

    def _fill(self, out, values):
        for i, var in enumerate(self.variables):
            out[var[1]] += values[i].real
            if var[0] == "z":
                out[var[2]] += values[i].imag
        return out

    def rhs(self, y):
        s = self._symbols(y).tolist()
        values = [0j] * len(self.variables)
        for i, coefficient, exps in self.terms:
            values[i] += coefficient * self._monomial(s, exps)
        return self._fill(self.linear @ y, values)

    def jacobian(self, y):
        s = self._symbols(y).tolist()
        dvalues = np.zeros((len(self.variables), self.dim), complex)
        for i, coefficient, exps in self.terms:
            for k, j, factor in self._slots():
                if exps[k]:
                    e = list(exps)
                    e[k] -= 1
                    dvalues[i, j] += factor * coefficient * exps[k] * self._monomial(s, e)
        return self._fill(self.linear.copy(), dvalues)


def transformed(form, S, Q, name="transformed normal form"):
    """``x' = f(x)`` for ``y = psi(x) = S x + Q(S x, S x)`` (``Q`` a symmetric ``(n, n, n)``
    tensor): ``f = Dpsi^{-1} g(psi)``, ``f_x = Dpsi^{-1} (Dg Dpsi - D^2 psi[f, .])``."""
    S, Q = np.asarray(S, float), np.asarray(Q, float)

    def psi(x):
        v = S @ x
        return v + np.einsum("ijk,j,k->i", Q, v, v)

    def dpsi(x):
        return S + 2.0 * np.einsum("ijk,j->ik", Q, S @ x) @ S

    def f(x, p):
        return np.linalg.solve(dpsi(x), form.rhs(psi(x)))

    def dfdx(x, p):
        d = dpsi(x)
        y = psi(x)
        fx = np.linalg.solve(d, form.rhs(y))
        second = 2.0 * np.einsum("ijk,j->ik", Q, S @ fx) @ S  # D^2 psi[f, .]
        return np.linalg.solve(d, form.jacobian(y) @ d - second)

    return VectorField(dim=form.dim, parameters=("a", "b"), f=f, dfdx=dfdx, name=name)


def random_change(dim, seed, quadratic=0.3):
    """A random well-conditioned ``S`` and symmetric quadratic tensor ``Q`` of size ``quadratic``."""
    rng = np.random.default_rng(seed)
    S = np.eye(dim) + 0.4 * rng.standard_normal((dim, dim))
    Q = quadratic * rng.standard_normal((dim, dim, dim))
    return S, 0.5 * (Q + Q.transpose(0, 2, 1))


def rotation_block(omega):
    """Linear part of ``z' = i omega z`` for ``z = y_a + i y_b``."""
    return np.array([[0.0, -omega], [omega, 0.0]])
