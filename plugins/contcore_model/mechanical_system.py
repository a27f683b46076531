"""The forced mechanical system ``M x'' + C x' + K x + f(x, x') = eps f_ext(Omega t)``.

Paper eq. (eom-second-full).  The nonlinearity is a sum of sparse polynomial tensors over
the stacked state ``z = (x, x')`` so that velocity-dependent terms are representable.
"""

from __future__ import annotations

import hashlib
from typing import Mapping

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.arrays import readonly, readonly_float
from contcore.errors import ProblemSpecError
from contcore_model.first_order_field import first_order_field


def _real(a, label: str) -> np.ndarray:
    """Read-only float copy of ``a``; complex or non-numeric input raises (no silent cast)."""
    arr = np.asarray(a)
    if arr.dtype.kind not in "biuf":
        raise ProblemSpecError(f"{label} has dtype {arr.dtype}; pass real numbers")
    return readonly_float(arr)


def _finite_real(label: str):
    """Converter to a finite real float: a string, complex number, NaN or inf raises."""

    def convert(value):
        try:
            kind, ndim = np.asarray(value).dtype.kind, np.ndim(value)
        except ValueError:
            kind, ndim = "O", -1
        if kind not in "iuf" or ndim != 0:
            raise ProblemSpecError(f"MechanicalSystem: `{label}` = {value!r} must be a real number")
        if not np.isfinite(value):
            raise ProblemSpecError(f"MechanicalSystem: `{label}` = {value!r} must be finite")
        return float(value)

    return convert


def _indices(a, label: str) -> np.ndarray:
    """Read-only int64 copy of ``a``; fractional or non-numeric indices raise (no truncation)."""
    arr = np.asarray(a)
    if arr.dtype.kind not in "iu" and not (arr.dtype.kind == "f" and np.all(arr == np.round(arr))):
        raise ProblemSpecError(
            f"PolynomialTensor: `{label}` must hold integer indices, got dtype {arr.dtype} "
            f"(e.g. {arr.reshape(-1)[:3].tolist()})"
        )
    return readonly(arr, np.int64)


def _matrix(label: str):
    """Converter keeping sparse matrices sparse (CSR), dense ones dense (read-only).

    Only real numeric entries are accepted: a complex, string or ragged matrix raises
    :class:`ProblemSpecError` naming ``label`` instead of being cast silently.
    """

    def convert(a):
        try:
            kind = a.dtype.kind if sp.issparse(a) else np.asarray(a).dtype.kind
        except ValueError as exc:
            raise ProblemSpecError(f"MechanicalSystem: `{label}` is not a numeric matrix ({exc})") from None
        if kind not in "biuf":
            dtype = a.dtype if sp.issparse(a) else np.asarray(a).dtype
            raise ProblemSpecError(
                f"MechanicalSystem: `{label}` has dtype {dtype}; pass a real (float) matrix"
            )
        if sp.issparse(a):
            return sp.csr_array(a, dtype=float)
        return readonly_float(a)

    return convert


def _check_positive_definite(M) -> None:
    r"""Raise unless ``M`` is (numerically) positive definite.

    By Sylvester's criterion the pivots of Gaussian elimination without row interchanges
    (``M = L D L^T``) are all positive exactly for a symmetric positive definite ``M``.
    Dense ``M``: Cholesky ``M = L L^T`` (pivots ``L_ii^2``).  Sparse ``M``: SuperLU with a
    symmetric fill-reducing ordering and diagonal pivoting only (``diag_pivot_thresh = 0``,
    ``SymmetricMode``), pivots ``U_ii``; a row interchange means a zero pivot.  The smallest
    pivot must exceed ``1e-13 max_i M_ii`` (a singular mass matrix has no second-order form).
    """
    diag = M.diagonal() if sp.issparse(M) else np.diag(M)
    scale = float(np.max(np.abs(diag))) if diag.size else 1.0
    if np.any(diag <= 0):
        raise ProblemSpecError(
            f"MechanicalSystem: `M` has non-positive diagonal entries at DOFs "
            f"{np.flatnonzero(diag <= 0)[:5].tolist()}; the mass matrix must be positive definite"
        )
    pivot = _smallest_pivot(M)
    if pivot < 1e-13 * scale:
        raise ProblemSpecError(
            f"MechanicalSystem: `M` is singular or not positive definite (smallest pivot "
            f"{pivot:.3e}, largest diagonal entry {scale:.3e}); give every DOF a positive mass"
        )


def _smallest_pivot(M) -> float:
    """Smallest pivot of the symmetric elimination of ``M`` (0 if it breaks down)."""
    if not sp.issparse(M):
        try:
            return float(np.min(np.diag(np.linalg.cholesky(M))) ** 2)
        except np.linalg.LinAlgError:
            return 0.0
    if M.nnz == M.shape[0]:  # diagonal (lumped) mass: the diagonal is the pivots
        return float(np.min(M.diagonal()))
    try:
        lu = spla.splu(sp.csc_matrix(M), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError:
        return 0.0
    if not np.array_equal(lu.perm_r, lu.perm_c):
        return 0.0
    return float(np.min(lu.U.diagonal()))


@frozen(kw_only=True, eq=False)
class PolynomialTensor:
    r"""One homogeneous degree-``d`` term of the nonlinearity.

    .. math:: f_i(z) \mathrel{+}= \sum_k v_k \prod_{a=1}^{d} z_{c_{k,a}}, \quad i = r_k,

    with ``z = (x, x')`` of length ``2 n``.

    Parameters
    ----------
    n : int
        Number of degrees of freedom.
    rows : (nnz,) int array
        Output index ``r_k`` of each term, ``0 <= r_k < n``.
    cols : (nnz, d) int array
        Indices ``c_{k,a}`` into ``z``, ``0 <= c < 2 n`` (``>= n`` means a velocity).
    values : (nnz,) float array
        Coefficients ``v_k``.
    """

    n: int
    rows: np.ndarray = field(converter=lambda a: _indices(a, "rows"))
    cols: np.ndarray = field(converter=lambda a: np.atleast_2d(_indices(a, "cols")))
    values: np.ndarray = field(converter=lambda a: _real(a, "PolynomialTensor: `values`"))

    def __attrs_post_init__(self):
        nnz = self.values.shape[0]
        if self.values.ndim != 1 or self.rows.shape != (nnz,) or self.cols.shape[0] != nnz:
            raise ProblemSpecError(
                f"PolynomialTensor: `rows` {self.rows.shape}, `cols` {self.cols.shape} and "
                f"`values` {self.values.shape} must describe the same number of terms"
            )
        if nnz and (self.rows.min() < 0 or self.rows.max() >= self.n):
            raise ProblemSpecError(f"PolynomialTensor: `rows` must lie in [0, {self.n})")
        if nnz and (self.cols.min() < 0 or self.cols.max() >= 2 * self.n):
            raise ProblemSpecError(
                f"PolynomialTensor: `cols` must index z = (x, x') in [0, {2 * self.n})"
            )
        if not np.all(np.isfinite(self.values)):
            raise ProblemSpecError("PolynomialTensor: `values` contains NaN or inf")

    @property
    def degree(self) -> int:
        """Polynomial degree ``d``."""
        return self.cols.shape[1]

    @property
    def nnz(self) -> int:
        """Number of stored terms."""
        return self.values.shape[0]

    @property
    def velocity_dependent(self) -> bool:
        """Whether any term reads a velocity."""
        return bool(self.nnz and self.cols.max() >= self.n)

    def evaluate(self, z: np.ndarray) -> np.ndarray:
        """Force of this term at ``z`` of shape ``(2n,)`` or ``(2n, m)`` (m states)."""
        z = np.asarray(z)
        prod = self.values.reshape((-1,) + (1,) * (z.ndim - 1)) * np.prod(z[self.cols], axis=1)
        out = np.zeros((self.n,) + z.shape[1:], dtype=np.result_type(z, float))
        np.add.at(out, self.rows, prod)
        return out

    def jacobian(self, z: np.ndarray) -> sp.csr_array:
        """Sparse ``(n, 2n)`` derivative of this term with respect to ``z``."""
        z = np.asarray(z)
        d = self.degree
        data, rr, cc = [], [], []
        zc = z[self.cols]
        for a in range(d):
            others = np.prod(np.delete(zc, a, axis=1), axis=1) if d > 1 else np.ones(self.nnz)
            data.append(self.values * others)
            rr.append(self.rows)
            cc.append(self.cols[:, a])
        return sp.csr_array(
            (np.concatenate(data), (np.concatenate(rr), np.concatenate(cc))),
            shape=(self.n, 2 * self.n),
        )


@frozen(kw_only=True, eq=False)
class HarmonicForcing:
    r"""``f_ext(Omega t) = a_c cos(Omega t) + a_s sin(Omega t)`` (multiplied by ``eps``)."""

    amplitude_cos: np.ndarray = field(converter=lambda a: _real(a, "HarmonicForcing: `amplitude_cos`"))
    amplitude_sin: np.ndarray = field(default=None)

    def __attrs_post_init__(self):
        if self.amplitude_sin is None:
            object.__setattr__(self, "amplitude_sin", readonly_float(np.zeros_like(self.amplitude_cos)))
        else:
            object.__setattr__(self, "amplitude_sin", _real(self.amplitude_sin, "HarmonicForcing: `amplitude_sin`"))
        for label, amplitude in (("amplitude_cos", self.amplitude_cos), ("amplitude_sin", self.amplitude_sin)):
            if not np.all(np.isfinite(amplitude)):
                raise ProblemSpecError(f"HarmonicForcing: `{label}` contains NaN or inf")
        if self.amplitude_sin.shape != self.amplitude_cos.shape or self.amplitude_cos.ndim != 1:
            raise ProblemSpecError(
                "HarmonicForcing: `amplitude_cos` and `amplitude_sin` must be vectors of one length"
            )

    def complex_amplitude(self) -> np.ndarray:
        r"""``F`` with ``f_ext = Re(F e^{i Omega t})``, i.e. ``F = a_c - i a_s``."""
        return self.amplitude_cos - 1j * self.amplitude_sin

    def at(self, phase) -> np.ndarray:
        """Force at ``Omega t = phase`` (scalar or array of phases, last axis)."""
        phase = np.asarray(phase, dtype=float)
        return (
            np.multiply.outer(self.amplitude_cos, np.cos(phase))
            + np.multiply.outer(self.amplitude_sin, np.sin(phase))
        )


@frozen(kw_only=True, eq=False)
class MechanicalSystem:
    r"""``M x'' + C x' + K x + f(x, x') = eps (a_c cos(Omega t) + a_s sin(Omega t))``.

    Parameters
    ----------
    M, C, K : (n, n) dense arrays or scipy.sparse matrices
        Mass (symmetric positive definite), damping and stiffness.
    nonlinearity : tuple of PolynomialTensor
        Terms of ``f``; each of degree >= 2.
    forcing : HarmonicForcing
        Shape of the external load.
    eps : float
        Forcing amplitude ``eps`` (paper notation).
    outputs : mapping of str to int or (n,) array
        Named outputs: a DOF index, or weights ``w`` giving the output ``w @ x``.
    name : str
        Human-readable name.
    parameters : mapping
        The parameters the system was built from (for provenance only).
    """

    M: object = field(converter=_matrix("M"))
    C: object = field(converter=_matrix("C"))
    K: object = field(converter=_matrix("K"))
    nonlinearity: tuple = field(converter=tuple, default=())
    forcing: HarmonicForcing = field(default=None)
    eps: float = field(default=0.0, converter=_finite_real("eps"))
    outputs: Mapping = field(factory=dict, converter=dict)
    name: str = "system"
    parameters: Mapping = field(factory=dict, converter=dict)

    def __attrs_post_init__(self):
        if self.M.ndim != 2 or self.M.shape[0] < 1:
            raise ProblemSpecError(
                f"MechanicalSystem: `M` has shape {self.M.shape}; pass an (n, n) mass matrix with n >= 1"
            )
        n = self.M.shape[0]
        for label, mat in (("M", self.M), ("C", self.C), ("K", self.K)):
            if mat.ndim != 2 or mat.shape != (n, n):
                raise ProblemSpecError(
                    f"MechanicalSystem: `{label}` has shape {mat.shape}, expected ({n}, {n}) like `M`"
                )
            values = mat.data if sp.issparse(mat) else mat
            if not np.all(np.isfinite(values)):
                raise ProblemSpecError(f"MechanicalSystem: `{label}` contains NaN or inf")
        asym = abs(self.M - self.M.T)
        asym = asym.max() if sp.issparse(asym) else np.max(asym)
        scale = abs(self.M).max() if sp.issparse(self.M) else np.max(np.abs(self.M))
        if asym > 1e-10 * scale:
            raise ProblemSpecError(
                f"MechanicalSystem: `M` is not symmetric (max |M - M^T| = {asym:.3e}); "
                "the mass matrix of a mechanical system must be symmetric positive definite"
            )
        _check_positive_definite(self.M)
        for k, tensor in enumerate(self.nonlinearity):
            if not isinstance(tensor, PolynomialTensor):
                raise ProblemSpecError(
                    f"MechanicalSystem: `nonlinearity[{k}]` is {type(tensor).__name__}, "
                    "expected PolynomialTensor"
                )
            if tensor.n != n or tensor.degree < 2:
                raise ProblemSpecError(
                    f"MechanicalSystem: `nonlinearity[{k}]` has n={tensor.n}, degree "
                    f"{tensor.degree}; expected n={n} and degree >= 2"
                )
        if self.forcing is None:
            object.__setattr__(self, "forcing", HarmonicForcing(amplitude_cos=np.zeros(n)))
        if not isinstance(self.forcing, HarmonicForcing):
            raise ProblemSpecError(
                f"MechanicalSystem: `forcing` is {type(self.forcing).__name__}, expected HarmonicForcing"
            )
        if self.forcing.amplitude_cos.shape != (n,):
            raise ProblemSpecError(
                f"MechanicalSystem: forcing has length {self.forcing.amplitude_cos.shape[0]}, "
                f"expected {n}"
            )
        for key, out in self.outputs.items():
            try:
                w = np.asarray(out)
            except ValueError as exc:
                raise ProblemSpecError(f"MechanicalSystem: output {key!r} is not a DOF index or weights ({exc})") from None
            if w.dtype.kind not in "biuf":
                raise ProblemSpecError(f"MechanicalSystem: output {key!r} has dtype {w.dtype}; "
                                       "pass a DOF index or real weights")
            if not np.all(np.isfinite(w)):
                raise ProblemSpecError(f"MechanicalSystem: output {key!r} contains NaN or inf")
            if w.ndim == 0:
                if w.dtype.kind not in "iu" or not 0 <= int(w) < n:
                    raise ProblemSpecError(f"MechanicalSystem: output {key!r} = {w.item()!r} is not a DOF index in [0, {n})")
            elif w.shape != (n,):
                raise ProblemSpecError(f"MechanicalSystem: output {key!r} has shape {w.shape}, expected ({n},)")

    @property
    def n(self) -> int:
        """Number of degrees of freedom."""
        return self.M.shape[0]

    @property
    def is_sparse(self) -> bool:
        """Whether the matrices are stored sparse."""
        return sp.issparse(self.K)

    @property
    def max_degree(self) -> int:
        """Highest polynomial degree in the nonlinearity (1 if linear)."""
        return max((t.degree for t in self.nonlinearity), default=1)

    def output_weights(self, name: str) -> np.ndarray:
        """Weights ``w`` (length ``n``) with output ``name`` equal to ``w @ x``."""
        if name not in self.outputs:
            raise ProblemSpecError(f"unknown output {name!r}; this system has {sorted(self.outputs)}")
        out = np.asarray(self.outputs[name])
        if out.ndim == 0:
            w = np.zeros(self.n)
            w[int(out)] = 1.0
            return w
        return out.astype(float)

    def internal_force(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Nonlinear force ``f(x, x')``; ``x, v`` of shape ``(n,)`` or ``(n, m)``."""
        z = np.concatenate([np.asarray(x), np.asarray(v)], axis=0)
        out = np.zeros(np.shape(x), dtype=np.result_type(z, float))
        for tensor in self.nonlinearity:
            out = out + tensor.evaluate(z)
        return out

    def internal_force_jacobian(self, x: np.ndarray, v: np.ndarray):
        """``(df/dx, df/dx')`` as sparse ``(n, n)`` matrices at one state."""
        z = np.concatenate([x, v])
        jac = sp.csr_array((self.n, 2 * self.n))
        for tensor in self.nonlinearity:
            jac = jac + tensor.jacobian(z)
        jac = sp.csr_array(jac)
        return jac[:, : self.n], jac[:, self.n :]

    def fingerprint(self) -> str:
        """A SHA-256 digest of the equations of motion: ``M``, ``C``, ``K``, every term of the
        nonlinearity, the forcing shape, ``eps`` and the outputs (not ``name`` or ``parameters``).

        Two systems with the same digest have the same equations bit for bit; a saved run
        records it, so that a system rebuilt from its recorded problem and parameters is
        checked to be the one the run was computed with (:mod:`contcore.rebuild`).
        """
        digest = hashlib.sha256()

        def add(label: str, array) -> None:
            if sp.issparse(array):
                csr = sp.csr_array(array)
                csr.sum_duplicates()
                csr.sort_indices()
                parts = (np.asarray(csr.shape), csr.indptr, csr.indices, csr.data)
            else:
                array = np.asarray(array)
                parts = (np.asarray(array.shape), array)
            digest.update(label.encode())
            for part in parts:
                digest.update(np.ascontiguousarray(part, dtype=np.float64 if part.dtype.kind == "f" else np.int64))

        for label, matrix in (("M", self.M), ("C", self.C), ("K", self.K)):
            add(label, matrix)
        for k, tensor in enumerate(self.nonlinearity):
            for label, array in (("rows", tensor.rows), ("cols", tensor.cols), ("values", tensor.values)):
                add(f"f{k}.{label}", array)
        if self.forcing is not None:
            add("forcing.cos", self.forcing.amplitude_cos)
            add("forcing.sin", self.forcing.amplitude_sin)
        add("eps", np.array([self.eps]))
        for name in sorted(self.outputs):
            add(f"output.{name}", self.output_weights(name))
        return digest.hexdigest()

    def forcing_at(self, phase, eps: float | None = None) -> np.ndarray:
        """``eps f_ext`` at ``Omega t = phase``."""
        return (self.eps if eps is None else eps) * self.forcing.at(phase)

    def first_order_field(self):
        """The full system ``z' = (v, M^{-1}(eps f_ext - C v - K x - f))`` as a forced VectorField.

        Parameters ``("Omega", "eps")``, ``period_parameter="Omega"``, analytic Jacobians; see
        :mod:`contcore_model.first_order_field`.
        """
        return first_order_field(self)
