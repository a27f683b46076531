r"""Floquet multipliers of a collocated periodic orbit from the condensed collocation Jacobian.

On interval ``i`` the linearised collocation equations read ``C_i [y_{i0}; y_{i,1..ncol}] = 0``
with ``C_i = d r_i / d x`` the ``(ncol dim) x ((ncol + 1) dim)`` state block of the
collocation Jacobian.  Splitting off the first base point, ``C_i = [A_i  B_i]`` with square
``B_i``, the interior and end values follow from ``y_{i0}`` alone:

.. math:: [y_{i,1}; \dots; y_{i,ncol}] = -B_i^{-1} A_i \, y_{i0},

so the last ``dim`` rows give the interval transfer matrix ``Phi_i`` (condensation of
parameters, :mod:`contcore_po.collocation.condensation`; the corrector's solver uses the same blocks)
and the multipliers are the eigenvalues of ``M = Phi_{ntst-1} \cdots Phi_0``.

``M`` is never formed.  On long-period cycles (near homoclinic orbits) the product
overflows, and even where it does not, its small eigenvalues drown in the rounding errors of
the large ones.  Instead the chain ``-Phi_i y_i + y_{i+1} = 0`` with ``y_ntst = mu y_0`` is
reduced by orthogonal block cyclic reduction
(:func:`~contcore_po.collocation.condensation.end_pencil`) to one pencil ``P y_0 + R y_ntst = 0``,
whose generalized eigenvalues ``mu = alpha / beta`` (QZ) are the multipliers: a product-free,
backward stable method in the spirit of AUTO's (Fairgrieve & Jepson 1991), accurate for
every multiplier relative to its own size.

For an autonomous orbit ``Phi_i f(x_i) = s_i f(x_{i+1})`` up to the discretisation error:
the trivial multiplier ``prod s_i = 1`` is removed exactly by writing each ``y_i`` in an
orthonormal basis ``[q_i, Z_i]`` with ``q_i = f(x_i) / |f(x_i)|`` and keeping the equations
of the quotient by the flow direction (the last ``dim - 1`` rows after a Householder
reflection that makes the flow column of ``Phi_i``'s pencil upper triangular).  This stays
well conditioned at a fold of cycles, where the multiplier 1 becomes double with a Jordan
block.  The accuracy indicator of the trivial multiplier is AUTO's, the distance from 1 of
the multiplier closest to 1 of the chain without deflation, from its pencil (so that it does
not grow with the other multipliers as ``|M q - q|`` does), or where smaller the error of the
pair of multipliers nearest 1, which stays first order at a fold's Jordan block
(:func:`trivial_multiplier_error`).  Only the multipliers of that
pencil near 1 are used (here and in :func:`_near_one_from_chain`): on wide spectra its large
and small generalized eigenvalues lose their relative accuracy, or over- and underflow,
while those near 1 stay accurate, to about 1e-10 at 1e-7 from 1 and 1e-5 at 0.2 from 1
(against the orthogonal iteration on AUTO's demo ab at ``T`` up to 1000, log-moduli up to
95; on the tilted circle of the tests, whose perturbations grow by ``e^400`` within the
period, the pencil finds the trivial multiplier and the orthogonal iteration does not).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack
from attrs import field, frozen

from contcore.arrays import readonly
from contcore.errors import ConvergenceError
from contcore_po.collocation.condensation import ChainReduction, end_pencil

# flow vectors shorter than this have subnormal components, which carry no direction
_TINY_FLOW = np.finfo(float).tiny / np.finfo(float).eps


def interval_propagators(blocks: np.ndarray, dim: int) -> np.ndarray:
    """``-B_i^{-1} A_i`` for every interval: ``(ntst, ncol dim, dim)``.

    Row block ``j - 1`` maps ``y_{i0}`` to the linearised state at base point ``j`` of the
    interval (the last block is the transfer matrix ``Phi_i``).
    """
    return np.linalg.solve(blocks[:, :, dim:], -blocks[:, :, :dim])


def monodromy(blocks: np.ndarray, dim: int) -> np.ndarray:
    """The discrete monodromy matrix ``M = Phi_{ntst-1} ... Phi_0`` (``dim x dim``).

    Overflows on long-period cycles; the multipliers come from :func:`periodic_multipliers`.
    """
    return _product(interval_propagators(blocks, dim)[:, -dim:, :])


def _product(phi: np.ndarray) -> np.ndarray:
    m = np.eye(phi.shape[1])
    for p in phi:
        m = p @ m
    return m


def variational_solution(blocks: np.ndarray, dim: int, y0: np.ndarray) -> np.ndarray:
    """The discrete solution of the first variational equation from ``y(0) = y0``.

    Returns the values at the ``N = ntst ncol + 1`` base points, shape ``(N, dim)``
    (complex if ``y0`` is).
    """
    prop = interval_propagators(blocks, dim)
    ntst, ncol = blocks.shape[0], blocks.shape[1] // dim
    y = np.empty((ntst * ncol + 1, dim), dtype=np.result_type(y0, float))
    y[0] = y0
    for i in range(ntst):
        local = (prop[i] @ y[i * ncol]).reshape(ncol, dim)
        y[i * ncol + 1 : (i + 1) * ncol + 1] = local
    return y


@frozen(kw_only=True, eq=False)
class FloquetMultipliers:
    """Nontrivial Floquet multipliers of a periodic orbit.

    Attributes
    ----------
    multipliers : (k,) complex array
        The multipliers (the trivial one excluded for autonomous orbits), sorted by
        decreasing modulus; ``inf`` where ``|mu|`` exceeds the floating-point range.
    log_moduli : (k,) array
        ``log |mu|`` of each multiplier, finite also where ``|mu|`` over- or underflows.
    trivial_error : float
        The trivial multiplier's error from the pair of undeflated multipliers nearest 1
        (:func:`trivial_multiplier_error`), ``nan`` for forced orbits.
    transfers : (n, dim, dim) array
        The interval transfer matrices ``Phi_i`` (one matrix, ``M`` itself, when the
        multipliers were computed from a given monodromy).
    """

    multipliers: np.ndarray = field(converter=lambda a: readonly(a, complex))
    log_moduli: np.ndarray = field(converter=readonly)
    trivial_error: float
    transfers: np.ndarray = field(converter=readonly)

    @property
    def monodromy(self) -> np.ndarray:
        """The product ``M = Phi_{n-1} ... Phi_0``; it overflows on long-period cycles."""
        return _product(self.transfers)

    def count_unstable(self, tol: float = 1e-6) -> int:
        """Number of multipliers with ``|mu| > 1 + tol``."""
        return int(np.sum(self.log_moduli > np.log1p(tol)))


def floquet_multipliers(m: np.ndarray, flow_direction: np.ndarray | None = None) -> FloquetMultipliers:
    """Multipliers of a given monodromy ``m``, deflating the trivial one along ``flow_direction``.

    Parameters
    ----------
    m : (dim, dim) array
        Monodromy matrix.
    flow_direction : (dim,) array or None
        ``f(x(0))`` for an autonomous orbit; ``None`` for a forced orbit (no trivial multiplier).
    """
    m = np.asarray(m, float)
    flows = None if flow_direction is None else np.asarray(flow_direction, float)[None, :]
    return periodic_multipliers(-m[None], np.eye(m.shape[0])[None], flows)


def periodic_multipliers(a: np.ndarray, b: np.ndarray, flows: np.ndarray | None = None,
                         bordered=None) -> FloquetMultipliers:
    """Multipliers of the periodic chain ``a_i y_i + b_i y_{i+1} = 0``, ``y_n = mu y_0``.

    Parameters
    ----------
    a, b : (n, dim, dim) arrays
        Condensed blocks between mesh points ``i`` and ``i + 1`` (``b_i`` invertible; the
        transfer matrices are ``Phi_i = -b_i^{-1} a_i``).  ``b = None`` stands for identity
        blocks (the chain of the transfer matrices ``-a_i`` themselves, no solve).
    flows : (n, dim) array or None
        ``f(x_i)`` at the mesh points ``0 .. n - 1`` of an autonomous orbit (the trivial
        multiplier is deflated); ``None`` for a forced orbit.
    bordered : callable or None
        For an autonomous orbit, the multipliers of the bordered discretised problem
        (:func:`bordered_multipliers`), called only where a fold or branch point of cycles is
        near (:func:`_near_one_from_chain`).
    """
    if b is None:
        transfers, b = -a, np.broadcast_to(np.eye(a.shape[1]), a.shape)
    else:
        transfers = np.linalg.solve(b, -a)
    trivial = float("nan")
    if flows is not None:
        q = _flow_directions(flows, transfers)
        basis = np.linalg.qr(q[:, :, None], mode="complete")[0]  # first column +-q_i
        a_t = a @ basis
        b_t = b @ np.concatenate([basis[1:], basis[:1]])  # the basis at i + 1
        house = np.swapaxes(np.linalg.qr(b_t[:, :, :1], mode="complete")[0], 1, 2)
        a_h, b_h = house @ a_t, house @ b_t  # b_h[:, 1:, 0] = 0
        all_mu = _pencil_multipliers(a, b)[0]
        a, b = a_h[:, 1:, 1:], b_h[:, 1:, 1:]
        mu, logs = _chain_multipliers(a, b)
        trivial = trivial_multiplier_error(all_mu, mu)
        mu, logs = _near_one_from_chain(mu, logs, all_mu, bordered)
    else:
        mu, logs = _chain_multipliers(a, b)
    return FloquetMultipliers(multipliers=mu, log_moduli=logs, trivial_error=trivial,
                              transfers=transfers)


def trivial_multiplier_error(undeflated: np.ndarray, deflated: np.ndarray) -> float:
    r"""Error of the trivial multiplier, read from the pair of multipliers nearest 1.

    ``undeflated`` are the multipliers of the chain with the flow direction kept (its
    trivial multiplier should be exactly 1), ``deflated`` those of its quotient by the flow
    direction.  Let ``m_1, m_2`` be the two undeflated multipliers nearest 1 and ``d`` the
    deflated one nearest 1.  The estimate is

    .. math:: e = \min\bigl(|m_1 - 1|,\; |m_1 + m_2 - 1 - d|\bigr).

    Why the pair: the discretised monodromy is ``M + E`` with ``|E|`` of the size of the
    discretisation error, and ``M`` has the pair ``{1, lambda}``; in an orthonormal Schur
    basis ``[q, z]`` of their invariant subspace (``q`` the flow direction) ``M`` acts as
    ``[[1, gamma], [0, lambda]]``.  Each eigenvalue of the pair moves by ``kappa |E|``
    with the eigenvalue condition number ``kappa ~ 1 + |gamma / (lambda - 1)|``, and at a
    fold of cycles, where ``lambda = 1`` and the pair is a Jordan block (``gamma != 0``),
    by ``sqrt(|gamma E_{zq}|)``: AUTO's indicator ``|m_1 - 1|`` grows like the square
    root of the discretisation error there (the beam's isola folds: 0.057-0.059, above the
    0.05 that pauses the tests).  The
    *sum* of the pair, the trace of ``M + E`` on the perturbed invariant subspace, moves by
    ``tr(P E) + O(|E|^2)`` with ``P`` the pair's spectral projector, whose norm depends on
    the pair's distance from the other multipliers and not on ``lambda - 1``: no
    ``kappa``, no square root.  The deflated multiplier ``d`` is ``lambda`` to ``O(|E|)``
    as well (the quotient by ``q`` is well conditioned at the fold; module docstring), so
    ``m_1 + m_2 - 1 - d = tr(P E) - (d - lambda)`` is first order in ``|E|`` at and near a
    fold.  Both terms of the minimum estimate the same first-order quantity; away from a
    fold (``kappa ~ 1``) they agree in size, near one the first is inflated by ``kappa``
    and the second is taken.  Where ``m_2`` is far from 1 (no fold near) the trace carries
    the errors of a large multiplier and is the larger.  Without a deflated multiplier
    (``dim = 1``) the estimate is ``|m_1 - 1|``.

    Measured on a fold of sheared Bautin cycles (``tests/plugins/po/test_floquet_reliability.py``,
    10 x 4 mesh): ``|m_1 - 1| = 1.4e-5`` at the fold and ``2e-11 - 3e-8`` elsewhere; the
    estimate ``1.3e-9`` at the fold, at most ``5e-9`` along the run.
    """
    undeflated = np.asarray(undeflated, complex)
    order = np.argsort(np.abs(undeflated - 1.0), kind="stable")
    single = float(np.abs(undeflated[order[0]] - 1.0))
    deflated = np.asarray(deflated, complex)
    if undeflated.size < 2 or deflated.size == 0:
        return single
    d = deflated[np.argmin(np.abs(deflated - 1.0))]
    with np.errstate(invalid="ignore", over="ignore"):  # an overflowed (inf) multiplier: no pair
        pair = float(np.abs(undeflated[order[0]] + undeflated[order[1]] - 1.0 - d))
    return min(single, pair) if np.isfinite(pair) else single


def _flow_directions(flows: np.ndarray, transfers: np.ndarray) -> np.ndarray:
    r"""Unit flow directions ``q_i = f(x_i) / |f(x_i)|`` at the mesh points.

    Near a saddle a long-period orbit comes so close to the equilibrium that ``f(x_i)``
    underflows (AUTO demo ab at ``T = 1000``), and its direction is lost.  There the direction
    is carried from the previous mesh point by the transfer matrix, ``q_i \propto \Phi_{i-1}
    q_{i-1}``, which is how the flow itself is transported (``f(x_i) = \Phi_{i-1} f(x_{i-1})``
    to the discretisation error).
    """
    norms = np.linalg.norm(flows, axis=1)
    lost = ~(norms > _TINY_FLOW)
    if not np.any(lost):
        return flows / norms[:, None]
    if np.all(lost):
        raise ConvergenceError("periodic_multipliers: the flow vanishes at every mesh point: "
                               "the orbit is an equilibrium, not a cycle")
    q = np.zeros_like(flows)
    q[~lost] = flows[~lost] / norms[~lost, None]
    n = flows.shape[0]
    start = int(np.flatnonzero(~lost)[0])
    for k in range(1, n):
        i = (start + k) % n
        if lost[i]:
            carried = transfers[i - 1] @ q[i - 1]
            q[i] = carried / np.linalg.norm(carried)
    return q


# radius around 1 of the cluster of multipliers that :func:`_near_one_from_chain` treats
NEAR_ONE = 0.05


def _near_one_from_chain(mu: np.ndarray, logs: np.ndarray, chain_mu: np.ndarray, bordered):
    r"""The deflated multiplier near 1 replaced by the bordered problem's, where the chain has two.

    Deflating by the flow direction ``q_i`` drops ``Z_i^T \Phi_i q_i``, of the size ``e`` of
    the discretisation error: a multiplier ``mu`` near 1 is off by ``O(e)``.  Where
    ``mu = 1 - \delta`` only touches 1 (the start of a period-doubled family, a branch point
    of cycles where ``\delta \ge 0`` on the doubled branch) that error changes the sign of
    ``mu - 1`` where ``\delta < e`` and the SN test reports a false branch point (AUTO's lor:
    ``1 + 1.6e-6`` at the start, while the discretised problem has its branch point there).
    Nor does the chain tell the two apart: its trivial multiplier is ``1 + e`` as well, and
    their eigenvectors mix while ``\delta \lesssim e``.  The multipliers of the *bordered*
    problem, the discretised zero problem itself with ``y_n = mu y_0`` in place of periodicity
    (:func:`bordered_multipliers`), have the trivial one removed exactly by the period's column
    and the phase condition (which add one root of their own, away from 1), and ``mu = 1`` exactly where that problem is singular (its folds
    and branch points), so their sign of ``mu - 1`` is the discretised problem's.  The one of
    them nearest the deflated multiplier replaces it while exactly one deflated and two chain
    multipliers lie within :data:`NEAR_ONE` of 1 (a fold or branch point of cycles nearby);
    elsewhere the deflated multipliers stand.  At the cluster's edge the two differ by
    ``O(e)``, far from a sign change of any test.

    ``bordered`` is ``None`` (nothing replaced) or a callable giving the bordered multipliers.
    """
    near = np.flatnonzero(np.abs(mu - 1.0) < NEAR_ONE)
    if bordered is None or near.size != 1 or np.count_nonzero(np.abs(chain_mu - 1.0) < NEAR_ONE) != 2:
        return mu, logs
    candidates = np.asarray(bordered(), complex)
    k = int(np.argmin(np.abs(candidates - mu[near[0]])))
    if not abs(candidates[k] - mu[near[0]]) < NEAR_ONE or candidates[k].imag != 0:
        return mu, logs
    mu, logs = mu.copy(), logs.copy()
    mu[near[0]] = candidates[k]
    logs[near[0]] = np.log(abs(candidates[k]))
    order = np.argsort(-logs, kind="stable")
    return mu[order], logs[order]


def bordered_multipliers(state: np.ndarray, period_column: np.ndarray, phase_weights: np.ndarray) -> np.ndarray:
    r"""Multipliers of the discretised periodic problem bordered by its period and phase condition.

    ``J`` is the square Jacobian of collocation, periodicity ``-y_0 + y_n`` and phase
    condition with respect to the states and the period.  Replacing periodicity by
    ``y_n = mu y_0`` gives ``J(mu) = J - (mu - 1) U V^T`` (``U`` the periodicity rows, ``V^T``
    the columns of ``y_0``) and ``det J(mu) = det J det(I - (mu - 1) K)``,
    ``K = V^T J^{-1} U`` (``dim x dim``): the roots are ``1 + 1 / kappa`` for the eigenvalues
    ``kappa`` of ``K``.  In the continuous limit, with ``M q = q`` (``q = f(x_0)``), the
    period's column ``q`` and the phase row ``(phi^T, phi_T)``, ``det [[M - mu, q], [phi^T,
    phi_T]] = det(M_{22} - mu) ((1 - mu) phi_T - phi^T q)``: the ``dim - 1`` nontrivial
    multipliers and one root ``1 - phi^T q / phi_T`` of the border.  A root is 1 exactly
    where ``J``, the zero problem's Jacobian, is singular (the discretised problem's folds and
    branch points), and near them ``J^{-1} U`` is computed as accurately as in inverse
    iteration (a shift away from 1, e.g. ``y_n = 0``, is ill conditioned on strongly
    contracting cycles).  Only for the cluster near 1 (:func:`_near_one_from_chain`).

    ``J`` is never assembled: condensation of the intervals (one stacked solve) and the
    chain reduction (:class:`~contcore_po.collocation.condensation.ChainReduction`) with the
    periodicity and phase rows as borders and ``T`` as the free unknown leave the
    ``(2 dim + 1)``-square system in ``(y_0, y_n, T)``.  The right-hand sides ``U`` sit on
    border rows only, so they pass the reduction unchanged and ``K`` is a block of that
    system's inverse.

    Parameters
    ----------
    state : (ntst, ncol dim, (ncol + 1) dim) array
        Collocation state blocks (:meth:`~contcore_po.collocation.segment.CollocationSegment.state_blocks`).
    period_column : (ntst, ncol dim) array
        Their derivatives with respect to ``T``.
    phase_weights : (ntst ncol + 1, dim) array
        The phase condition's weights on the base points.
    """
    ntst, rows = state.shape[0], state.shape[1]
    dim = state.shape[2] - rows
    ncol = rows // dim
    first = np.linalg.solve(state[:, :, dim:], np.concatenate([state[:, :, :dim], period_column[:, :, None]], axis=2))
    # interior base points: y_I = -first_I (y_i, T); the phase row condensed onto (y_i, T)
    interior = phase_weights[:-1].reshape(ntst, ncol, dim)[:, 1:].reshape(ntst, 1, -1)
    on_interior = -(interior @ first[:, :-dim])[:, 0]  # (ntst, dim + 1)
    phase = np.zeros((ntst + 1, dim))
    phase[:] = phase_weights[::ncol]
    phase[:-1] += on_interior[:, :dim]
    borders = np.zeros((dim + 1, ntst + 1, dim))
    borders[np.arange(dim), 0, np.arange(dim)] = -1.0
    borders[np.arange(dim), ntst, np.arange(dim)] = 1.0
    borders[dim] = phase
    free = np.zeros((dim + 1, 1))
    free[dim, 0] = np.sum(on_interior[:, dim])
    try:
        chain = ChainReduction.reduce(first[:, -dim:, :dim], np.broadcast_to(np.eye(dim), (ntst, dim, dim)),
                                      first[:, -dim:, dim:], borders, free)
        last = np.block([[chain.a, chain.b, chain.t], [chain.w0, chain.wk, chain.v]])
        k = np.linalg.solve(last, np.eye(2 * dim + 1)[:, dim : 2 * dim])[:dim]
    except np.linalg.LinAlgError:  # exactly singular: 1 is a root
        return np.ones(1)
    kappa = np.linalg.eigvals(k)
    with np.errstate(divide="ignore"):
        return 1.0 + 1.0 / kappa[kappa != 0]


# log-modulus range of a spectrum up to which the pencil's multipliers are accurate to about
# 1e-10 relative; wider spectra (long periods) are split by :func:`_peeled_multipliers`
PENCIL_SPREAD = 30.0
# dominant-subspace split: the windows of :func:`_dominant_split` span this many periods; a split
# is taken where sigma_{r+1} / sigma_r of every window is below SPLIT_RATIO (the subspace is then
# converged to about that), and kept where the transformed factors' coupling of the remaining
# directions into it stays below SPLIT_COUPLING relative to the factor
WINDOW_PERIODS = 4
SPLIT_RATIO = 1e-13
SPLIT_COUPLING = 1e-10
# orthogonal iteration: sweeps that align Q with the Schur vectors before the measured one, and
# the log-modulus gap they close to below rounding (e^-36) between clusters of multipliers
BURN_IN_SWEEPS = 3
CLUSTER_GAP = 12.0


def _chain_multipliers(a: np.ndarray, b: np.ndarray):
    """``(mu, log|mu|)`` of the chain ``a_i y_i + b_i y_{i+1} = 0``, ``y_n = mu y_0``, by decreasing modulus."""
    if a.shape[1] == 0:
        return np.zeros(0, complex), np.zeros(0)
    if a.shape[1] == 1:
        return _scalar_multiplier(-a[:, 0, 0] / b[:, 0, 0])
    mu, logs = _pencil_multipliers(a, b)
    if np.all(np.isfinite(logs)) and logs[0] - logs[-1] <= PENCIL_SPREAD:
        return mu, logs
    phi = np.linalg.solve(b, -a)
    peeled = _peeled_multipliers(phi)
    return _iterated_multipliers(phi) if peeled is None else peeled


def _peeled_multipliers(phi: np.ndarray):
    r"""Multipliers of ``M = Phi_{n-1} \cdots Phi_0`` with a wide spectrum, dominant cluster first.

    :func:`_dominant_split` gives at every mesh point ``i`` an orthonormal basis
    ``[U_i, V_i]`` whose first ``r`` columns span the invariant subspace of the ``r`` largest
    multipliers (``Phi_i U_i = U_{i+1} T_i``).  In these bases the factors are block upper
    triangular, ``[U_{i+1}, V_{i+1}]^T Phi_i [U_i, V_i] = [[T_i, C_i], [0, D_i]]``, so the
    multipliers are those of the cluster chain ``T_i`` (``r = 1``: the product of the scalars
    ``T_i``, summed as logarithms, and its sign; else the pencil of the chain scaled interval by
    interval, whose spread is small) and those of the quotient chain ``D_i``, which
    :func:`_chain_multipliers` treats again (pencil or a further split).  Every step is a stacked
    ``numpy`` call over the intervals.  Returns ``None`` where no cluster separates below
    rounding in the windows, or where the lower-left blocks of the transformed factors exceed
    :data:`SPLIT_COUPLING` relative to the factor (strongly non-normal factors, whose explicit
    window products lose the subspace to cancellation: AUTO's ab near its homoclinic orbits);
    then :func:`_iterated_multipliers` sweeps interval by interval.
    """
    split = _dominant_split(phi)
    if split is None:
        return None
    basis, r = split
    t = np.swapaxes(np.roll(basis, -1, axis=0), 1, 2) @ phi @ basis
    coupling = np.max(np.abs(t[:, r:, :r]), axis=(1, 2)) / np.max(np.abs(t), axis=(1, 2))
    if not np.all(coupling <= SPLIT_COUPLING):
        return None
    top = t[:, :r, :r]
    if r == 1:
        mu_c, logs_c = _scalar_multiplier(top[:, 0, 0])
    else:
        scale = np.linalg.norm(top, axis=(1, 2))
        chain = top / scale[:, None, None]
        mu_c, logs_c = _pencil_multipliers(-chain, np.broadcast_to(np.eye(r), chain.shape))
        logs_c = logs_c + float(np.sum(np.log(scale)))
        mu_c = _polar(logs_c, mu_c / np.abs(mu_c))
    rest = t[:, r:, r:]
    mu_r, logs_r = _chain_multipliers(-rest, np.broadcast_to(np.eye(rest.shape[1]), rest.shape))
    mu, logs = np.concatenate([mu_c, mu_r]), np.concatenate([logs_c, logs_r])
    order = np.argsort(-logs, kind="stable")
    return mu[order], logs[order]


def _dominant_split(phi: np.ndarray):
    r"""Orthonormal bases ``(n, k, k)`` at the mesh points whose first ``r`` columns span the
    dominant invariant subspace of the periodic chain, and ``r``; ``None`` where there is none.

    The window products ``W_i = Phi_{i-1} Phi_{i-2} \cdots Phi_{i-L}`` (indices modulo ``n``)
    of :data:`WINDOW_PERIODS` periods are formed by doubling, ``W_i^{(2L)} = W_i^{(L)}
    W_{i-L}^{(L)}``: ``log2 L`` stacked products, each rescaled to unit largest entry (their
    size does not matter, their range does).  Over ``L`` the subspace of the ``r`` largest
    multipliers at ``i`` is stretched ``(|mu_r| / |mu_{r+1}|)^{L / n}`` times more than the
    rest, so the leading ``r`` left singular vectors of ``W_i`` span it to
    ``sigma_{r+1} / sigma_r`` once this is below :data:`SPLIT_RATIO` at every ``i`` (it is
    rounding-limited there, the computed ``sigma_{r+1}`` being about ``eps sigma_1``).  The
    smallest such ``r`` is taken.  This is orthogonal (subspace) iteration run on all mesh
    points at once instead of interval by interval.
    """
    n, k = phi.shape[0], phi.shape[1]
    w = np.roll(phi, 1, axis=0)  # w[i] = Phi_{i-1}, from mesh point i - 1 to i
    length = 1
    with np.errstate(all="ignore"):
        while length < WINDOW_PERIODS * n:
            w = w @ np.roll(w, length, axis=0)
            size = np.max(np.abs(w), axis=(1, 2))
            if not np.all(np.isfinite(size) & (size > 0)):
                return None
            w = w / size[:, None, None]
            length *= 2
    u, sigma, _ = np.linalg.svd(w)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.max(sigma[:, 1:] / sigma[:, :-1], axis=0)
    cuts = np.flatnonzero(ratio < SPLIT_RATIO)
    if cuts.size == 0:
        return None
    return u, int(cuts[0]) + 1


def _pencil_multipliers(a: np.ndarray, b: np.ndarray):
    """Multipliers as the generalized eigenvalues of the pencil left by cyclic reduction."""
    end_a, end_b = end_pencil(a, b)
    alphar, alphai, beta, *_, info = lapack.dggev(end_a, -end_b, compute_vl=0, compute_vr=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"QZ iteration of the Floquet pencil failed (LAPACK info {info})")
    alpha = alphar + 1j * alphai
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        logs = np.log(np.abs(alpha)) - np.log(np.abs(beta))
        mu = alpha / beta
    # a complex pair (alphai > 0 then < 0) is one conjugate pair exactly, as for a real matrix
    pair = np.flatnonzero(alphai > 0)
    mu[pair + 1], logs[pair + 1] = np.conj(mu[pair]), logs[pair]
    order = np.argsort(-logs, kind="stable")
    return mu[order], logs[order]


def _iterated_multipliers(phi: np.ndarray):
    r"""Multipliers of ``M = Phi_{n-1} ... Phi_0`` by orthogonal iteration, each to its own relative accuracy.

    A sweep ``Phi_i Q_i = Q_{i+1} R_i`` (QR of every factor in turn) gives
    ``M Q_0 = Q_n R_{n-1} \cdots R_0``; the diagonal of the triangular product, summed as
    logarithms, never over- or underflows.  :data:`BURN_IN_SWEEPS` sweeps from ``Q = I`` turn
    ``Q`` towards the Schur vectors of ``M`` and split the spectrum by the log-diagonal into
    clusters more than :data:`CLUSTER_GAP` apart, which they separate below rounding.  Over
    one more sweep from the aligned ``Q_0``, ``Z = Q_0^T Q_n`` is block diagonal, so the
    multipliers of a cluster are those of the chain of its diagonal blocks
    ``Z_cc (R_{n-1})_cc, ..., (R_0)_cc``, whose spread is small: the pencil of its cyclic
    reduction gives them accurately.
    """
    k = phi.shape[1]
    q = np.eye(k)
    with np.errstate(divide="ignore"):
        diagonals = np.empty((phi.shape[0], k))
        for _ in range(BURN_IN_SWEEPS):
            for i, p in enumerate(phi):
                q, r = _qr(p @ q)
                diagonals[i] = np.diagonal(r)
            logs = np.sum(np.log(np.abs(diagonals)), axis=0)
    cuts = [j + 1 for j in range(k - 1) if np.min(logs[: j + 1]) - np.max(logs[j + 1 :]) > CLUSTER_GAP]
    blocks = [slice(lo, hi) for lo, hi in zip([0] + cuts, cuts + [k])]
    q0 = q
    factors = np.empty_like(phi)
    for i, p in enumerate(phi):
        q, factors[i] = _qr(p @ q)
    factors = np.triu(factors)  # one call on the stack: the packed R's upper triangles
    z = q0.T @ q
    mu, out = [], []
    for block in blocks:
        chain = factors[:, block, block].copy()
        chain[-1] = z[block, block] @ chain[-1]
        # the cluster's common scale, factored out interval by interval
        scale = np.linalg.norm(chain, axis=(1, 2))
        chain = chain / scale[:, None, None]
        mu_c, logs_c = _pencil_multipliers(-chain, np.broadcast_to(np.eye(chain.shape[1]), chain.shape))
        log_scale = float(np.sum(np.log(scale)))
        mu.append(_polar(logs_c + log_scale, mu_c / np.abs(mu_c)))
        out.append(logs_c + log_scale)
    mu, logs = np.concatenate(mu), np.concatenate(out)
    order = np.argsort(-logs, kind="stable")
    return mu[order], logs[order]


def _scalar_multiplier(factors: np.ndarray):
    """``(mu, log|mu|)`` of a chain of scalar transfers (the deflated chain of a planar field,
    a split-off real multiplier): their product, summed as logarithms with its sign apart, so
    that it neither over- nor underflows."""
    with np.errstate(divide="ignore"):
        logs = np.array([np.sum(np.log(np.abs(factors)))])
    return _polar(logs, np.array([np.prod(np.sign(factors))], complex)), logs


def _qr(m: np.ndarray):
    """``(Q, packed R)`` of a square matrix by LAPACK directly (``numpy.linalg.qr`` calls the
    same routines, with a Python overhead that dominates in the sweeps over small factors);
    the upper triangle of the second result is ``R``."""
    packed, tau, _, _ = lapack.dgeqrf(m)
    q, _, _ = lapack.dorgqr(packed, tau)
    return q, packed


def _polar(logs: np.ndarray, phase: np.ndarray) -> np.ndarray:
    """``exp(logs) phase`` part by part, so that an overflow gives ``inf`` without a NaN part."""
    out = np.zeros(logs.shape, complex)
    with np.errstate(over="ignore", invalid="ignore"):
        magnitude = np.exp(logs)
        out.real = np.where(phase.real == 0, 0.0, magnitude * phase.real)
        out.imag = np.where(phase.imag == 0, 0.0, magnitude * phase.imag)
    return out
