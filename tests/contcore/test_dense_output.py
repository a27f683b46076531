"""Dense output of a run: Hermite interpolation of its columns with the derivatives along the
branch that the atlas records, against curves known in closed form and against a refined
run of cycles whose collocation mesh adapts along the run."""

import attrs
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from contcore import Settings, Study
from contcore.atlas import continuation
from contcore.dense_output import SCALE, DenseOutputUnavailable, check_dense, dense_columns
from contcore.plotting import dense_curve
from contcore.problem import ProblemBuilder


def _circle(matrix_free=False, stretch=None):
    """``x^2 + p^2 = 1`` with ``p`` the parameter and the output ``y = x^3``: the branch in
    ``(p, y)`` is the closed-form curve ``y = (1 - p^2)^{3/2}`` (``x > 0``).

    ``stretch`` makes the problem "adapt its mesh" at every step: the unknown is ``z = x / a``
    with ``a`` alternating between 1 and ``stretch``, which changes the unit of arclength the
    way a collocation mesh with more or fewer points does.
    """
    a = 1.0 if stretch is None else stretch
    return _stretched(a, matrix_free, stretch, np.array([1.0 / a, 0.0]))


def _stretched(a, matrix_free, stretch, u0):
    b = ProblemBuilder(name="circle")
    iz = b.add_unknowns("z", u0[:1])
    ip = b.add_unknowns("p", u0[1:])
    both = np.concatenate([iz, ip])

    def residual(v, d):
        return np.array([(a * v[0]) ** 2 + v[1] ** 2 - 1.0])

    if matrix_free:
        b.add_zero("circle", residual, both, dim=1, jvp=lambda v, w, d: np.array([2 * a * a * v[0] * w[0] + 2 * v[1] * w[1]]),
                   preconditioner=lambda v, d: (np.array([0]), lambda r: r / (2 * a * a * v[0])))
    else:
        b.add_zero("circle", residual, both, dim=1, jac=lambda v, d: np.array([[2 * a * a * v[0], 2 * v[1]]]))
    b.add_parameters(("p",), ip)
    b.add_output("cube", lambda v, d: np.array([(a * v[0]) ** 3]), iz, ("y",))
    if stretch is not None:
        def adapt(problem, u, t):
            new = stretch if a == 1.0 else 1.0
            factor = a / new
            moved = np.array([u[0] * factor, u[1]])
            return _stretched(new, matrix_free, stretch, moved), moved, np.array([t[0] * factor, t[1]])

        b.add_adapter(adapt)
    return b.build()


def _run(problem, h, lo=-0.95, hi=0.95, **settings):
    return continuation(problem, ("p",), bounds={"p": (lo, hi)},
                        settings=Settings(h0=h, hmin=h, hmax=h, max_steps=400, directions=(1, -1), **settings))


def _curve_error(p, y):
    return float(np.max(np.abs(y - (1 - p**2) ** 1.5)))


def _dense_error(branch, names=("p", "y")):
    dense = dense_columns(branch, list(names), per_interval=8, threshold=0.0)
    return _curve_error(np.concatenate(dense.values["p"]), np.concatenate(dense.values["y"]))


@pytest.fixture(scope="module")
def coarse():
    """A coarse run over p in [-0.95, 0.95]: steps of 0.3 in arclength."""
    return _run(_circle(), 0.3)


def test_the_recorded_derivatives_are_the_circles(coarse):
    # along the circle dy/dp = 3 x^2 dx/dp = -3 x p; the tangent is a unit vector over the
    # unknowns (x, p) and the active parameter p: dx^2 + 2 dp^2 = 1 with dx = -p dp / x
    x = coarse.column("y") ** (1 / 3)
    p = coarse.column("p")
    dp, dy = coarse.column("ds:p"), coarse.column("ds:y")
    assert dy == pytest.approx(-3 * x * p * dp, abs=2e-6)
    assert np.abs(dp) == pytest.approx(x / np.sqrt(p**2 + 2 * x**2), abs=1e-12)


def test_dense_output_lies_on_the_closed_form_curve(coarse):
    dense = dense_columns(coarse, ["p", "y"], per_interval=8, threshold=0.0)
    p, y = np.concatenate(dense.values["p"]), np.concatenate(dense.values["y"])
    assert dense.dense.all() and p.size == 9 * (coarse.n_points - 1)
    # the stored points are reproduced, and between them the curve is followed far more
    # closely than by the shape-preserving interpolant of the stored (p, y) (PCHIP) or by chords
    assert [row[0] for row in dense.values["y"]] == list(coarse.column("y")[:-1])
    pchip_p, pchip_y = dense_curve(coarse.column("p"), coarse.column("y"), per_interval=9)
    dense_error, pchip_error = _curve_error(p, y), _curve_error(pchip_p, pchip_y)
    # half a pixel of a 1000-pixel axis over the curve's range (1): 3.5e-4 measured, PCHIP 4.8e-3
    assert dense_error < 5e-4 and dense_error < pchip_error / 10, (dense_error, pchip_error)


def test_the_error_falls_as_the_fourth_power_of_the_step():
    errors = [_dense_error(_run(_circle(), h, -0.9, 0.9)) for h in (0.2, 0.1)]
    assert 2 ** 3.5 < errors[0] / errors[1] < 2 ** 4.5, errors


def test_a_mesh_that_changes_the_arclength_unit_at_every_step_is_drawn_as_accurately():
    # the unknown's scale alternates 1, 3, 1, ...: without the arclength-scale correction the
    # derivatives at one end of every interval would be 3 times too large or too small
    fixed, adapting = _run(_circle(), 0.3), _run(_circle(stretch=3.0), 0.3)
    scales = adapting.column(SCALE)
    assert (scales > 1.01).sum() >= 3 and (scales < 0.99).sum() >= 3
    assert _dense_error(adapting) < 5e-4 and _dense_error(adapting) < 2 * _dense_error(fixed)


def test_a_matrix_free_run_is_drawn_from_its_solution(coarse):
    free = _run(_circle(matrix_free=True), 0.3, detect_bp=False)
    assert free.column("p") == pytest.approx(coarse.column("p"), abs=1e-9)
    assert _dense_error(free) == pytest.approx(_dense_error(coarse), rel=1e-3)


def test_intervals_are_cut_into_pieces_no_longer_than_the_threshold(coarse):
    dense = dense_columns(coarse, ["p", "y"], threshold=0.1)
    moves = np.maximum(np.abs(np.diff(coarse.column("p"))) / np.ptp(coarse.column("p")),
                       np.abs(np.diff(coarse.column("y"))) / np.ptp(coarse.column("y")))
    assert list(dense.pieces) == list(np.clip(np.ceil(moves / 0.1), 1, 64).astype(int))
    assert 1 in dense.pieces and dense.pieces.max() > 1
    assert [len(row) for row in dense.values["y"]] == list(dense.pieces + 1)


def test_the_derivatives_are_saved_and_loaded_with_the_run(tmp_path):
    study = Study(tmp_path / "s")
    branch = study.run("circle", _circle(), ("p",), bounds={"p": (-0.95, 0.95)},
                       settings=Settings(h0=0.3, hmin=0.3, hmax=0.3, max_steps=40, directions=(1, -1)))
    loaded = Study(tmp_path / "s").load("circle")
    a, b = dense_columns(branch, ["p", "y"]), dense_columns(loaded, ["p", "y"])
    assert all(np.array_equal(x, y) for x, y in zip(a.values["y"], b.values["y"]))


def test_a_column_without_derivatives_is_refused_with_its_reason(coarse):
    with pytest.raises(DenseOutputUnavailable, match="no derivative along the branch for 'step'"):
        check_dense(coarse, ["p", "step"])
    # a run stored before the derivatives were recorded
    old = attrs.evolve(coarse, columns={k: v for k, v in coarse.columns.items() if not k.startswith("ds:")})
    with pytest.raises(DenseOutputUnavailable, match=r"for 'p', 'y' .*older contcore have none: rerun it"):
        check_dense(old, ["p", "y"])


# -- cycles on an adapting collocation mesh ------------------------------------------------

def _van_der_pol(hmax, h0=0.1):
    """Van der Pol cycles ``x'' - mu (1 - x^2) x' + x = 0`` for mu in [1, 4] on a mesh that
    adapts (20 intervals at mu = 1, several times more at mu = 4), with the output ``rms``,
    the root mean square of ``x`` over the cycle (trapezoidal rule on the mesh's base points,
    re-read from every new mesh)."""
    from contcore_po.collocation import MeshAdaptation
    from contcore_model.vector_field import VectorField
    from contcore_po import periodic_orbit, segment_of

    def rhs(x, p):
        return np.array([x[1], p[0] * (1 - x[0] ** 2) * x[1] - x[0]])

    def dfdx(x, p):
        zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
        return np.array([[zero, one], [-2 * p[0] * x[0] * x[1] - one, p[0] * (1 - x[0] ** 2)]])

    def upward(t, x):
        return x[1]

    upward.direction = 1.0
    field = VectorField(dim=2, parameters=("mu",), f=rhs, dfdx=dfdx, name="van der Pol")
    sol = solve_ivp(lambda t, x: rhs(x, [1.0]), (0, 100), [2.0, 0.0], rtol=1e-11, atol=1e-12,
                    dense_output=True, events=upward)
    t = np.linspace(*sol.t_events[0][-2:], 200)
    base = periodic_orbit(field, t, sol.sol(t), [1.0], ntst=20, ncol=4,
                          adaptation=MeshAdaptation(tol=1e-6, ntst_min=10, ntst_max=300))

    def on_mesh(problem, data=None):
        tau = segment_of(field, problem.metadata).mesh.base_times
        return np.arange(2 * tau.size), tau

    def rms(v, tau):
        x = v.reshape(tau.size, 2)[:, 0]
        return [np.sqrt(np.sum(0.5 * (x[1:] ** 2 + x[:-1] ** 2) * np.diff(tau)))]

    b = ProblemBuilder.extend(base)
    idx, tau = on_mesh(base)
    b.add_output("rms", rms, idx, ("rms",), data=tau, remesh=on_mesh)
    return continuation(b.build(), active=("mu", "T"), bounds={"mu": (1.0, 4.0)},
                        settings=Settings(h0=h0, hmax=hmax, directions=(1,), detect_bp=False))


@pytest.fixture(scope="module")
def cycles():
    """The coarse run and a reference with steps 4 times smaller."""
    return _van_der_pol(hmax=4.0, h0=1.0), _van_der_pol(hmax=1.0)


def test_cycles_on_an_adapting_mesh_are_drawn_from_the_solution(cycles):
    coarse, fine = cycles
    assert (coarse.column(SCALE) != 1.0).sum() >= 3  # the mesh moved (and grew) along the run
    dense = dense_columns(coarse, ["mu", "T", "rms"], per_interval=8, threshold=0.0)
    # from the second point on: the start is on the initial 20-interval mesh, too coarse for
    # its tolerance, which the first adaptation corrects
    mu = np.concatenate(dense.values["mu"][1:])
    pchip_mu = dense_curve(coarse.column("mu")[1:], coarse.column("mu")[1:], per_interval=9)[0]
    errors = {}
    for name in ("T", "rms"):
        # mu grows along the family: the reference is the function name(mu) of the fine run
        reference = CubicSpline(fine.column("mu"), fine.column(name))
        value = np.concatenate(dense.values[name][1:])
        pchip = dense_curve(coarse.column("mu")[1:], coarse.column(name)[1:], per_interval=9)[1]
        errors[name] = (np.max(np.abs(value - reference(mu))) / np.ptp(fine.column(name)),
                        np.max(np.abs(pchip - reference(pchip_mu))) / np.ptp(fine.column(name)))
    # within a tenth of a pixel of a 1000-pixel axis, and far closer than PCHIP through the
    # same points (measured, of each range: T 2.9e-6 against 3.1e-4; rms 4.2e-5 against
    # 7.0e-4, where the two runs' meshes differ by up to 4e-5 at the stored points themselves)
    assert all(dense < 1e-4 for dense, _ in errors.values()), errors
    assert errors["T"][0] < errors["T"][1] / 20 and errors["rms"][0] < errors["rms"][1] / 5, errors
