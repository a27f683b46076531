r"""Normal-form coefficients of the Bautin, zero-Hopf and Hopf-Hopf points of equilibria.

All three come from :func:`contcore_ep.center_manifold.expand` (the homological equation
with the standard normalisation ``<p_i, h_alpha> = 0``; Kuznetsov 1999; Kuznetsov 2004,
Ch. 8) and the multilinear forms of :mod:`contcore_ep.multilinear_forms` (or
analytic ones passed as ``forms``).  Every critical eigenvector is scaled to
``<q, q> = 1`` (a real ``q_0`` with its largest component positive), which fixes the scale
of the coefficients; the phase of a complex ``q`` does not enter.  The conventions follow
the ``G`` coefficients of Kuznetsov (and MATCONT's and BifurcationKit's output), written
here with plain coefficients ``g`` (at GH and ZH ``G_{21} = 2 g_{21}``, ``G_{32} = 12 g_{32}``,
``G_{200} = 2 g_{200}``, ...; Kuznetsov's Hopf-Hopf ``G_{2100}, ...`` are plain already).

* **Bautin (GH)**, variables ``(z, conj z)``:
  ``z' = i omega z + c_1 z |z|^2 + c_2 z |z|^4 + O(|z|^6)``;
  ``l_1 = Re c_1 / omega`` (as :func:`~contcore_ep.lyapunov_coefficient.first_lyapunov_coefficient`),
  the **second Lyapunov coefficient** ``l_2 = Re c_2 / omega`` (Kuznetsov's
  ``Re G_32 / 12`` in the time in which the frequency is 1).  Nondegenerate if ``l_2 != 0``;
  ``l_2 < 0``: near the point a stable and an unstable cycle collide on a fold-of-cycles
  (LPC) curve on the side where ``l_1 > 0``; ``l_2 > 0``: the same with time reversed.
* **Zero-Hopf (ZH, fold-Hopf)**, variables ``(w, z, conj z)`` with eigenvalues
  ``0, +- i omega``:

  .. math:: w' = b w^2 + c |z|^2 + d w^3 + f w |z|^2, \qquad
            z' = i\omega z + a w z + g w^2 z + h z |z|^2

  (``b = G_200 / 2``, ``c = G_011``, ``a = G_110``, ...).  The unfolding type is
  ``s = sign(b c)`` and ``theta = Re a / b`` (Kuznetsov 2004, Ch. 8, fold-Hopf); the cubic
  coefficient that survives the orbital normalisation (``d``, ``f``, ``Re h`` removed by
  ``w -> w + k_1 w^2 + k_2 |z|^2``, ``|z|^2 -> |z|^2 (1 + k_3 w)`` and a time change
  ``dt = (1 + k_4 w) d tau``, derived in ``docs/two_parameter.md``) is

  .. math:: E = \operatorname{Re} g + \frac{\operatorname{Re}(a) f}{2 c}
            + \frac{\operatorname{Re}(h) (\operatorname{Re}(a) - b)}{c}
            - \frac{3 \operatorname{Re}(a)\, d}{2 b},

  the same as Kuznetsov's ``e(0)`` in the ``G`` coefficients.  Nondegenerate if
  ``b c theta E != 0``; a torus (a Neimark-Sacker curve of the cycles born on the Hopf
  curve) emanates iff ``s theta < 0`` (the amplitude system
  ``xi' = beta_1 + xi^2 + s r^2``, ``r' = r (beta_2 + theta xi + E xi^2)`` has a Hopf point
  of its nontrivial equilibrium exactly then).  ``E`` scales with ``q_0``; ``E / b^2`` does
  not.
* **Hopf-Hopf (HH, double Hopf)**, variables ``(z_1, conj z_1, z_2, conj z_2)`` with
  ``omega_1 > omega_2``, to fifth order:

  .. math:: z_1' = i\omega_1 z_1 + z_1 \big(g_{2100} |z_1|^2 + g_{1011} |z_2|^2
            + g_{3200} |z_1|^4 + g_{2111} |z_1|^2 |z_2|^2 + g_{1022} |z_2|^4\big),

            z_2' = i\omega_2 z_2 + z_2 \big(g_{1110} |z_1|^2 + g_{0021} |z_2|^2
            + g_{2210} |z_1|^4 + g_{1121} |z_1|^2 |z_2|^2 + g_{0032} |z_2|^4\big)

  (plain coefficients: BifurcationKit's ``G_{2100} = 2 g_{2100}``, ``G_{3200} = 12 g_{3200}``,
  ``G_{2111} = 2 g_{2111}``, ``G_{1022} = 4 g_{1022}``, and so on; MATCONT's ``g`` are ours).
  With ``p_11 = Re g_2100``, ``p_12 = Re g_1011``, ``p_21 = Re g_1110``, ``p_22 = Re g_0021``
  the amplitudes obey ``r_j' = r_j (mu_j + p_j1 r_1^2 + p_j2 r_2^2 + O(r^4))``,
  ``theta = p_12 / p_22``, ``delta = p_21 / p_11`` (Kuznetsov 2004, Sect. 8.6).  Simple case
  ``p_11 p_22 > 0``, difficult case ``p_11 p_22 < 0``; nondegenerate if every ``p_jk != 0``
  and ``theta delta != 1``.  Two Neimark-Sacker curves emanate from a nondegenerate HH point
  (the mixed-mode equilibrium of the amplitude system bifurcates from each single-mode one).

  In the difficult case the fifth-order terms decide the unfolding further (the Hopf point
  of the mixed-mode equilibrium of the amplitude system, whose criticality a cubic truncation
  leaves undetermined: Kuznetsov 2004, Sect. 8.6.2).  In ``xi_j = r_j^2`` the fifth-order
  amplitude terms are ``xi_1' = 2 xi_1 (... + a xi_1^2 + b xi_1 xi_2 + c xi_2^2)``,
  ``xi_2' = 2 xi_2 (... + d xi_1^2 + e xi_1 xi_2 + f xi_2^2)`` with ``a = Re g_3200``,
  ``b = Re g_2111``, ``c = Re g_1022``, ``d = Re g_2210``, ``e = Re g_1121``,
  ``f = Re g_0032``.  The time change ``dt = (1 + k_1 xi_1 + k_2 xi_2) d tau`` and
  ``xi_j -> xi_j (1 + beta_j xi_j)`` remove ``a, b, e, f`` (four linear equations in
  ``k_1, k_2, beta_1, beta_2``, solved by hand and checked symbolically) and leave

  .. math:: s_1 = c + p_{12} \Big(\frac{e}{p_{21}} - \frac{2 f}{p_{22}}
            - \frac{a\, p_{22}}{p_{11} p_{21}}\Big), \qquad
            s_2 = d + p_{21} \Big(\frac{b}{p_{12}} - \frac{2 a}{p_{11}}
            - \frac{f\, p_{11}}{p_{22} p_{12}}\Big),

  ``Theta = s_1 / p_22^2``, ``Delta = s_2 / p_11^2`` (independent of the eigenvector scaling):
  the normal form ``xi_1' = xi_1 (mu_1 + p_11 xi_1 + p_12 xi_2 + s_1 xi_2^2)``,
  ``xi_2' = xi_2 (mu_2 + p_21 xi_1 + p_22 xi_2 + s_2 xi_1^2)`` (in the time ``2 tau``), the quantities
  MATCONT's HH normal form reports besides ``sign(p_11 p_22), theta, delta``.  They are those
  of the standard normalisation ``<p_i, h_alpha> = 0``: the resonant changes
  ``z_1 -> z_1 (1 + gamma |z_2|^2)``, ``z_2 -> z_2 (1 + gamma' |z_1|^2)`` that another
  normalisation may make move ``(s_1, s_2)`` along ``(p_12 - p_22, p_21 (p_11 - p_21) / p_12)``,
  so the combination ``(s_1 p_21 (p_11 - p_21) / p_12 - s_2 (p_12 - p_22)) / (p_11^2 p_22)``
  ``= Theta delta (1 - delta) / theta - Delta (theta - 1)``
  (:attr:`HopfHopfCoefficients.invariant`) is the same in every coordinate system, while
  ``Theta`` and ``Delta`` separately are the same under linear changes of coordinates.
  (BifurcationKit computes only the cubic ``G_2100, G_1011, G_1110, G_0021``.)  They are
  computed in the difficult case only (NaN in the simple case, where the cubic coefficients
  decide; MATCONT computes them always).  The strong resonances
  ``omega_1 : omega_2 = 1 : 1, 1 : 2`` are refused; at ``1 : 3`` (a resonant fourth-order
  monomial) the fifth-order coefficients are NaN.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_ep.center_manifold import expand
from contcore_ep.multilinear_forms import DifferenceForms
from contcore_model.vector_field import VectorField

#: a real eigenvalue counts as zero, a pair as imaginary, below this |Re lambda| / (1 + |A|)
CRITICAL_TOLERANCE = 1e-6
#: a coefficient below this fraction of its scale (the size of the terms it is summed from,
#: :class:`~contcore_ep.center_manifold.CenterManifoldExpansion`) is zero: a degenerate point
#: (the fifth-order forms by differences are accurate to about 1e-7)
RELATIVE_ZERO = 1e-6


def _nonzero(value: float, scale: float) -> bool:
    return bool(np.isfinite(value)) and abs(value) > RELATIVE_ZERO * scale


@frozen(kw_only=True)
class BautinCoefficients:
    """``omega``, ``l1``, ``l2`` and the complex ``c1``, ``c2`` of the Bautin normal form."""

    omega: float
    l1: float
    l2: float
    c1: complex
    c2: complex
    #: scale of ``l2`` (the size of the terms it is summed from)
    l2_scale: float = 0.0

    @property
    def nondegenerate(self) -> bool:
        return _nonzero(self.l2, self.l2_scale)

    def columns(self) -> dict:
        """The point's columns (``nf.gh.*``)."""
        return {"nf.gh.l2": self.l2, "nf.gh.l1": self.l1, "nf.gh.omega": self.omega,
                "nf.gh.nondegenerate": float(self.nondegenerate)}


@frozen(kw_only=True)
class ZeroHopfCoefficients:
    """The zero-Hopf coefficients of the module docstring (``a, g, h`` complex)."""

    omega: float
    b: float
    c: float
    d: float
    f: float
    a: complex
    g: complex
    h: complex
    #: scales of the coefficients (``{"b": .., "c": .., "d": .., "f": .., "a": .., "g": .., "h": ..}``)
    scales: dict = field(factory=dict)

    @property
    def s(self) -> float:
        return float(np.sign(self.b * self.c))

    @property
    def theta(self) -> float:
        return _ratio(self.a.real, self.b)

    @property
    def E(self) -> float:
        """NaN where ``b c = 0`` (a degenerate point: no such normal form)."""
        if self.b * self.c == 0.0:
            return float("nan")
        ra = self.a.real
        return (self.g.real + ra * self.f / (2.0 * self.c) + self.h.real * (ra - self.b) / self.c
                - 3.0 * ra * self.d / (2.0 * self.b))

    @property
    def nondegenerate(self) -> bool:
        """``b, c, theta, E`` nonzero (each against the rounding scale of its terms)."""
        sc = self.scales
        if not (_nonzero(self.b, sc["b"]) and _nonzero(self.c, sc["c"])
                and _nonzero(self.a.real, sc["a"])):
            return False
        ra = self.a.real
        scale_e = (sc["g"] + abs(ra / (2 * self.c)) * sc["f"] + abs((ra - self.b) / self.c) * sc["h"]
                   + abs(3 * ra / (2 * self.b)) * sc["d"])
        return _nonzero(self.E, scale_e)

    @property
    def torus(self) -> bool:
        """Whether a Neimark-Sacker (torus) curve emanates: ``s theta < 0``."""
        return self.s * self.theta < 0.0

    def columns(self) -> dict:
        """The point's columns (``nf.zh.*``)."""
        return {"nf.zh.omega": self.omega, "nf.zh.b": self.b, "nf.zh.c": self.c, "nf.zh.s": self.s,
                "nf.zh.theta": self.theta, "nf.zh.E": self.E, "nf.zh.torus": float(self.torus),
                "nf.zh.nondegenerate": float(self.nondegenerate)}


@frozen(kw_only=True)
class HopfHopfCoefficients:
    """``omega_1 > omega_2``, ``p_11, p_12, p_21, p_22`` and the fifth-order ``a .. f`` of the
    module docstring."""

    omega1: float
    omega2: float
    p11: float
    p12: float
    p21: float
    p22: float
    #: real parts of ``g_3200, g_2111, g_1022`` (first equation) and ``g_2210, g_1121, g_0032``
    fifth: tuple = (np.nan,) * 6
    #: scales of ``p11, p12, p21, p22``
    scales: tuple = (0.0, 0.0, 0.0, 0.0)

    @property
    def theta(self) -> float:
        return _ratio(self.p12, self.p22)

    @property
    def delta(self) -> float:
        return _ratio(self.p21, self.p11)

    @property
    def simple(self) -> bool:
        """Kuznetsov's simple case ``p_11 p_22 > 0`` (otherwise the difficult one)."""
        return self.p11 * self.p22 > 0.0

    @property
    def s1(self) -> float:
        """``s_1`` of the module docstring (NaN where a ``p_jk`` vanishes)."""
        a, _, c, _, e, f = self.fifth
        if 0.0 in (self.p11, self.p21, self.p22):
            return float("nan")
        return c + self.p12 * (e / self.p21 - 2.0 * f / self.p22 - a * self.p22 / (self.p11 * self.p21))

    @property
    def s2(self) -> float:
        """``s_2`` of the module docstring (NaN where a ``p_jk`` vanishes)."""
        a, b, _, d, _, f = self.fifth
        if 0.0 in (self.p11, self.p12, self.p22):
            return float("nan")
        return d + self.p21 * (b / self.p12 - 2.0 * a / self.p11 - f * self.p11 / (self.p22 * self.p12))

    @property
    def Theta(self) -> float:
        """``s_1 / p_22^2``."""
        return _ratio(self.s1, self.p22 ** 2)

    @property
    def Delta(self) -> float:
        """``s_2 / p_11^2``."""
        return _ratio(self.s2, self.p11 ** 2)

    @property
    def invariant(self) -> float:
        """``Theta delta (1 - delta) / theta - Delta (theta - 1)``: the fifth-order quantity that no
        resonant change of the normal-form coordinates moves (module docstring)."""
        return _ratio(self.Theta * self.delta * (1.0 - self.delta), self.theta) - self.Delta * (self.theta - 1.0)

    @property
    def nondegenerate(self) -> bool:
        """Every ``p_jk`` nonzero (against its scale) and ``theta delta != 1``."""
        ps = (self.p11, self.p12, self.p21, self.p22)
        return (all(_nonzero(v, sc) for v, sc in zip(ps, self.scales))
                and abs(self.theta * self.delta - 1.0) > RELATIVE_ZERO)

    def columns(self) -> dict:
        """The point's columns (``nf.hh.*``)."""
        return {"nf.hh.omega1": self.omega1, "nf.hh.omega2": self.omega2, "nf.hh.p11": self.p11,
                "nf.hh.p12": self.p12, "nf.hh.p21": self.p21, "nf.hh.p22": self.p22,
                "nf.hh.theta": self.theta, "nf.hh.delta": self.delta,
                "nf.hh.Theta": self.Theta, "nf.hh.Delta": self.Delta, "nf.hh.invariant": self.invariant,
                "nf.hh.simple": float(self.simple), "nf.hh.nondegenerate": float(self.nondegenerate)}


def _ratio(a: float, b: float) -> float:
    """``a / b``, NaN for ``b = 0`` (the coefficient is undefined at a degenerate point)."""
    return a / b if b != 0.0 else float("nan")


def _dense_jacobian(field: VectorField, x, p) -> np.ndarray:
    A = field.jacobian_x(np.asarray(x, float), np.asarray(p, float))
    return A.toarray() if hasattr(A, "toarray") else np.asarray(A, float)


def _critical(A: np.ndarray, what: str, zeros: int, pairs: int):
    """Indices of ``zeros`` real eigenvalues near 0 and ``pairs`` eigenvalues ``+ i omega``
    nearest the imaginary axis (largest frequency first), with the spectrum and eigenvectors."""
    lam, vl, vr = scipy.linalg.eig(A, left=True, right=True)
    scale = 1.0 + float(np.max(np.abs(A)))
    order = np.argsort(np.abs(lam))
    zero_idx = [int(i) for i in order[:zeros]]
    for i in zero_idx:
        if abs(lam[i]) > CRITICAL_TOLERANCE * scale:
            raise ProblemSpecError(f"{what}: f_x has no zero eigenvalue here (nearest {lam[i]:.3g}); "
                                   "pass a labelled point of the curve")
    upper = [i for i in range(lam.size) if lam[i].imag > CRITICAL_TOLERANCE * scale and i not in zero_idx]
    upper = sorted(upper, key=lambda i: abs(lam[i].real))[:pairs]
    if len(upper) < pairs or any(abs(lam[i].real) > CRITICAL_TOLERANCE * scale for i in upper):
        raise ProblemSpecError(
            f"{what}: f_x has fewer than {pairs} pair(s) of imaginary eigenvalues here "
            f"(spectrum {np.sort_complex(lam)}); pass a labelled point of the curve")
    upper = sorted(upper, key=lambda i: -lam[i].imag)
    return lam, vl, vr, zero_idx, upper


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _adjoint(vl_column: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The left eigenvector scaled to ``conj(p)^T q = 1``."""
    return vl_column / np.conj(np.conj(vl_column) @ q)


def _checked_vector(v, A, lam, what):
    v = np.asarray(v, dtype=complex).reshape(-1)
    if v.shape != (A.shape[0],) or not np.any(v):
        raise ProblemSpecError(f"{what}: an eigenvector must be a nonzero vector of length {A.shape[0]}")
    if np.linalg.norm(A @ v - lam * v) > 1e-6 * (1.0 + np.linalg.norm(A)) * np.linalg.norm(v):
        raise ProblemSpecError(f"{what}: the given vector is not an eigenvector for {lam:.6g}")
    return _unit(v)


def _forms(field, x, p, forms):
    return DifferenceForms(field, x, p) if forms is None else forms


def bautin_coefficients(field: VectorField, x, p, *, q=None, forms=None) -> BautinCoefficients:
    """``l_1``, ``l_2`` at a Bautin point ``(x, p)`` (module docstring).

    ``q`` (optional) is an eigenvector of the critical pair ``+ i omega`` in any scale and
    phase; ``forms`` (optional) analytic multilinear forms ``forms(v_1..v_k)``, ``k <= 5``.
    """
    A = _dense_jacobian(field, x, p)
    lam, vl, vr, _, (k,) = _critical(A, "bautin_coefficients", 0, 1)
    omega = float(lam[k].imag)
    q = _unit(vr[:, k]) if q is None else _checked_vector(q, A, lam[k], "bautin_coefficients")
    padj = _adjoint(vl[:, k], q)
    nf = expand(A, [1j * omega, -1j * omega], np.stack([q, np.conj(q)], 1),
                np.stack([padj, np.conj(padj)], 1), [[1], [-1]], _forms(field, x, p, forms), 5)
    c1, c2 = nf.g[(0, (2, 1))], nf.g[(0, (3, 2))]
    return BautinCoefficients(omega=omega, l1=c1.real / omega, l2=c2.real / omega, c1=c1, c2=c2,
                              l2_scale=nf.scale[(0, (3, 2))] / omega)


def zero_hopf_coefficients(field: VectorField, x, p, *, q0=None, q1=None, forms=None) -> ZeroHopfCoefficients:
    """The zero-Hopf coefficients at ``(x, p)`` (module docstring); ``q0``, ``q1``
    optional eigenvectors of ``0`` and ``+ i omega`` (any scale), ``forms`` as in
    :func:`bautin_coefficients`."""
    A = _dense_jacobian(field, x, p)
    lam, vl, vr, (k0,), (k1,) = _critical(A, "zero_hopf_coefficients", 1, 1)
    omega = float(lam[k1].imag)
    if q0 is None:
        q0 = np.real(vr[:, k0])
    q0 = np.real(_checked_vector(q0, A, 0.0, "zero_hopf_coefficients"))
    q0 = q0 * np.sign(q0[int(np.argmax(np.abs(q0)))])  # the sign of b, c, a is fixed by q0
    q1 = _unit(vr[:, k1]) if q1 is None else _checked_vector(q1, A, lam[k1], "zero_hopf_coefficients")
    p0 = np.real(vl[:, k0]) / (np.real(vl[:, k0]) @ q0)
    p1 = _adjoint(vl[:, k1], q1)
    nf = expand(A, [0.0, 1j * omega, -1j * omega], np.stack([q0, q1, np.conj(q1)], 1),
                np.stack([p0, p1, np.conj(p1)], 1), [[0], [1], [-1]], _forms(field, x, p, forms), 3)
    keys = {"b": (0, (2, 0, 0)), "c": (0, (0, 1, 1)), "d": (0, (3, 0, 0)), "f": (0, (1, 1, 1)),
            "a": (1, (1, 1, 0)), "g": (1, (2, 1, 0)), "h": (1, (0, 2, 1))}
    values = {name: nf.g[key] for name, key in keys.items()}
    for name in ("b", "c", "d", "f"):
        values[name] = values[name].real  # real by the symmetry of the w equation
    return ZeroHopfCoefficients(omega=omega, scales={name: nf.scale[key] for name, key in keys.items()},
                                **values)


def hopf_hopf_coefficients(field: VectorField, x, p, *, q1=None, q2=None, forms=None) -> HopfHopfCoefficients:
    """``p_11 .. p_22`` and, in the difficult case ``p_11 p_22 < 0``, the fifth-order ``a .. f`` at
    a Hopf-Hopf point ``(x, p)`` (module docstring; NaN in the simple case and at the 1:3
    resonance); ``q1``, ``q2`` optional eigenvectors of ``+ i omega_1`` and ``+ i omega_2``
    (``omega_1 > omega_2``, any scale), ``forms`` as in :func:`bautin_coefficients`."""
    A = _dense_jacobian(field, x, p)
    lam, vl, vr, _, (k1, k2) = _critical(A, "hopf_hopf_coefficients", 0, 2)
    w1, w2 = float(lam[k1].imag), float(lam[k2].imag)
    q1 = _unit(vr[:, k1]) if q1 is None else _checked_vector(q1, A, lam[k1], "hopf_hopf_coefficients")
    q2 = _unit(vr[:, k2]) if q2 is None else _checked_vector(q2, A, lam[k2], "hopf_hopf_coefficients")
    p1, p2 = _adjoint(vl[:, k1], q1), _adjoint(vl[:, k2], q2)
    forms = _forms(field, x, p, forms)

    def expansion(order):
        return expand(A, [1j * w1, -1j * w1, 1j * w2, -1j * w2],
                      np.stack([q1, np.conj(q1), q2, np.conj(q2)], 1),
                      np.stack([p1, np.conj(p1), p2, np.conj(p2)], 1),
                      [[1, 0], [-1, 0], [0, 1], [0, -1]], forms, order)

    keys = [(0, (2, 1, 0, 0)), (0, (1, 0, 1, 1)), (2, (1, 1, 1, 0)), (2, (0, 0, 2, 1))]
    fifth = [(0, (3, 2, 0, 0)), (0, (2, 1, 1, 1)), (0, (1, 0, 2, 2)),
             (2, (2, 2, 1, 0)), (2, (1, 1, 2, 1)), (2, (0, 0, 3, 2))]
    nf = expansion(3)
    p11, p12, p21, p22 = (nf.g[k].real for k in keys)
    values = (np.nan,) * 6
    if p11 * p22 < 0.0:
        # the difficult case, where the fifth order decides (about 15 times the cost of the
        # cubic expansion, by differences of a 4-dimensional field)
        try:
            values = tuple(float(expansion(5).g[k].real) for k in fifth)
        except ProblemSpecError:
            pass  # a resonant fourth-order monomial (omega_1 = 3 omega_2): no fifth-order normal form
    return HopfHopfCoefficients(omega1=w1, omega2=w2, p11=p11, p12=p12, p21=p21, p22=p22,
                                fifth=values, scales=tuple(nf.scale[k] for k in keys))
