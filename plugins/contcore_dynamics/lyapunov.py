r"""Lyapunov exponents by the discrete QR method (Geist, Parlitz, Lauterborn 1990).

For a flow ``x' = f(t, x, p)`` the state is integrated together with ``k`` tangent vectors,
``Q' = D_x f(t, x, p) Q``; every ``dt`` time units the tangent matrix is re-orthonormalised,
``Q(t_j) = Q_j R_j``, and

.. math:: \lambda_i \approx \frac{1}{t_N - t_0} \sum_{j=1}^{N} \log |(R_j)_{ii}|, \quad i = 1..k.

The running value of that average after each re-orthonormalisation is kept, so a user can
see it settle (paper Fig. ``chaos_x2``, right panel). For a map ``x_{j+1} = g(x_j)`` the
tangent matrix is multiplied by ``D g`` every iterate and the average is per iterate.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen
from scipy.integrate import solve_ivp

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.ode_integration import check_state


@frozen(kw_only=True, eq=False)
class LyapunovEstimate:
    """Lyapunov exponents with their running estimates.

    Parameters
    ----------
    exponents : (k,) array
        Final estimates, in decreasing order (units: 1 / time unit, or per iterate for maps).
    times : (N,) array
        Elapsed time (or iterate count) since the end of the transient at each
        re-orthonormalisation.
    running : (N, k) array
        Estimates after each re-orthonormalisation.
    final_state : (dim,) array
        The state at the end (to continue or to start the next run from).
    """

    exponents: np.ndarray = field(converter=readonly_float)
    times: np.ndarray = field(converter=readonly_float)
    running: np.ndarray = field(converter=readonly_float)
    final_state: np.ndarray = field(converter=readonly_float)

    @property
    def maximum(self) -> float:
        """The largest exponent."""
        return float(self.exponents[0])

    def spread(self, fraction: float = 0.5) -> float:
        """Range of the running maximum exponent over the last ``fraction`` of the run.

        A convergence indicator: the estimate wanders by about this much.
        """
        if not 0 < fraction <= 1:
            raise ProblemSpecError(f"`fraction` = {fraction} must lie in (0, 1]")
        tail = self.running[int((1 - fraction) * len(self.times)) :, 0]
        return float(tail.max() - tail.min())


def _augmented_rhs(field_, p, k):
    dim = field_.dim

    def rhs(t, y):
        x = y[:dim]
        q = y[dim:].reshape(dim, k)
        return np.concatenate([field_.rhs(x, p, t), (field_.jacobian_x(x, p, t) @ q).ravel()])

    return rhs


def lyapunov_spectrum(
    field_,
    x0,
    p,
    *,
    t_total: float,
    n_exponents: int = 1,
    t_transient: float = 0.0,
    dt: float = 1.0,
    t0: float = 0.0,
    method: str = "DOP853",
    rtol: float = 1e-9,
    atol: float = 1e-11,
    seed: int = 0,
) -> LyapunovEstimate:
    """The ``n_exponents`` largest Lyapunov exponents of the attractor reached from ``x0``.

    Parameters
    ----------
    field_ : VectorField
        Autonomous or forced field; its ``jacobian_x`` drives the variational equations.
    x0 : (dim,) array
        Initial state.
    p : (npar,) array
        Parameters.
    t_total : float
        Averaging time after the transient.
    n_exponents : int
        How many exponents (1 = the maximum exponent; ``dim`` = the whole spectrum).
    t_transient : float
        Time integrated first and discarded.
    dt : float
        Time between re-orthonormalisations (for a forced field a forcing period is natural).
    t0 : float
        Initial time (matters for forced fields).
    method, rtol, atol :
        solve_ivp settings for the augmented system.
    seed : int
        Seed of the generic initial tangent basis (see :func:`_generic_basis`).

    Raises
    ------
    ConvergenceError
        If the integrator fails (e.g. the trajectory escapes to infinity).
    """
    x0, p = check_state(field_, x0, p)
    if not 1 <= n_exponents <= field_.dim:
        raise ProblemSpecError(
            f"`n_exponents` = {n_exponents} must lie in [1, {field_.dim}] for {field_.name}"
        )
    if not (t_total > 0 and dt > 0 and t_transient >= 0):
        raise ProblemSpecError(
            f"`t_total` = {t_total}, `dt` = {dt} must be > 0 and `t_transient` = {t_transient} >= 0"
        )
    t = float(t0)
    x = x0
    if t_transient > 0:
        sol = solve_ivp(lambda s, y: field_.rhs(y, p, s), (t, t + t_transient), x,
                        method=method, rtol=rtol, atol=atol)
        _raise_unless(sol, "transient", field_)
        t, x = t + t_transient, sol.y[:, -1]
    rhs = _augmented_rhs(field_, p, n_exponents)
    q = _generic_basis(field_.dim, n_exponents, seed)
    n_steps = max(1, int(round(t_total / dt)))
    sums = np.zeros(n_exponents)
    running = np.empty((n_steps, n_exponents))
    for j in range(n_steps):
        sol = solve_ivp(rhs, (t, t + dt), np.concatenate([x, q.ravel()]),
                        method=method, rtol=rtol, atol=atol)
        _raise_unless(sol, f"segment {j}", field_)
        t += dt
        y = sol.y[:, -1]
        x = y[: field_.dim]
        q, r = np.linalg.qr(y[field_.dim :].reshape(field_.dim, n_exponents))
        sums += np.log(np.abs(np.diag(r)))
        running[j] = sums / ((j + 1) * dt)
    return LyapunovEstimate(
        exponents=running[-1], times=dt * np.arange(1, n_steps + 1), running=running, final_state=x
    )


def _generic_basis(dim: int, k: int, seed: int) -> np.ndarray:
    """An orthonormal ``(dim, k)`` basis in general position.

    Coordinate vectors would stay inside invariant subspaces of decoupled systems and
    return the exponents unsorted; a generic basis lets the QR iteration order them.
    """
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((dim, k)))
    return q


def _raise_unless(sol, what, field_):
    if not sol.success:
        raise ConvergenceError(
            f"integrating {field_.name} failed in the {what} of the Lyapunov run: {sol.message}; "
            "check that the trajectory stays bounded or loosen the tolerances"
        )


def map_lyapunov_spectrum(
    dmap, x0, p, *, n_iterations: int, n_exponents: int = 1, n_transient: int = 0, seed: int = 0
) -> LyapunovEstimate:
    """Lyapunov exponents (per iterate) of a :class:`DiscreteMap`, QR every iterate.

    Parameters
    ----------
    dmap : DiscreteMap
        The map and its Jacobian.
    x0 : (dim,) array
        Initial state.
    p : (npar,) array
        Parameters.
    n_iterations : int
        Iterates averaged over after the transient.
    n_exponents : int
        How many exponents.
    n_transient : int
        Iterates discarded first.
    seed : int
        Seed of the generic initial tangent basis.
    """
    x = np.asarray(x0, float)
    p = np.asarray(p, float)
    if x.shape != (dmap.dim,) or p.shape != (dmap.npar,):
        raise ProblemSpecError(
            f"`x0` {x.shape} / `p` {p.shape} do not match {dmap.name} "
            f"(dim {dmap.dim}, parameters {dmap.parameters})"
        )
    if not (n_iterations >= 1 and n_transient >= 0 and 1 <= n_exponents <= dmap.dim):
        raise ProblemSpecError(
            f"`n_iterations` = {n_iterations} must be >= 1, `n_transient` = {n_transient} >= 0, "
            f"`n_exponents` = {n_exponents} in [1, {dmap.dim}]"
        )
    for _ in range(n_transient):
        x = dmap.image(x, p)
    q = _generic_basis(dmap.dim, n_exponents, seed)
    sums = np.zeros(n_exponents)
    running = np.empty((n_iterations, n_exponents))
    for j in range(n_iterations):
        q, r = np.linalg.qr(dmap.jacobian(x, p) @ q)
        x = dmap.image(x, p)
        sums += np.log(np.abs(np.diag(r)))
        running[j] = sums / (j + 1)
    if not np.all(np.isfinite(x)):
        raise ConvergenceError(f"the orbit of {dmap.name} from {x0} escaped to infinity")
    return LyapunovEstimate(
        exponents=running[-1], times=np.arange(1, n_iterations + 1), running=running, final_state=x
    )
