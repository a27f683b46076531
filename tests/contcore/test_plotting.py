"""The figure style: labels, titles, legends, stability line styles and non-overlapping markers."""

import itertools

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from contcore.branch import Branch, SpecialPoint  # noqa: E402
from contcore.plotting import (  # noqa: E402
    PERIODIC, QUASI_PERIODIC, axis_label, curves_figure, dense_curve, finish_figure, study_figures,
)


def make_branch(name, omega, amp, n_unstable, specials=(), active=("Omega",), eps=0.01, parent=None):
    """A branch of given columns; ``specials`` are (kind, index) pairs."""
    n = len(omega)
    points = tuple(
        SpecialPoint(label=k + 1, kind=kind, index=i, u=np.zeros(1), tangent=np.zeros(1),
                     params={"Omega": float(omega[i]), "eps": eps})
        for k, (kind, i) in enumerate(specials))
    columns = {"Omega": np.asarray(omega, float), "amp.x1": np.asarray(amp, float),
               "n_unstable": np.asarray(n_unstable, float)}
    if "eps" in active:
        columns["eps"] = np.asarray(amp, float)
    return Branch(name=name, problem="two-dof:rom-ep", active=active, columns=columns,
                  solutions=tuple(np.zeros(1) for _ in range(n)), special_points=points, status="ok",
                  message="done", parent=parent)


def crowded_qo():
    """A torus family with 40 alternating PD/SN points packed into a narrow Omega window."""
    omega = np.linspace(0.98, 1.01, 400)
    amp = 0.2 + 0.01 * np.sin(40 * omega)
    idx = np.linspace(10, 390, 40).astype(int)
    unstable = np.zeros(400)
    for a, b in zip(idx[::2], idx[1::2]):
        unstable[a:b] = 1
    specials = [("PD" if k % 2 else "SN", int(i)) for k, i in enumerate(idx)]
    return make_branch("frc_qo", omega, amp, unstable, specials, active=("Omega", "T"))


def frc_po():
    omega = np.linspace(0.7, 1.1, 60)
    unstable = (omega > 0.95) & (omega < 1.0)
    return make_branch("frc_po", omega, 1 / (1 + 50 * (omega - 0.99) ** 2), unstable.astype(float),
                       [("SN", 15), ("HB", 40), ("HB", 45)])


def special_markers(fig):
    """(centre in display pixels, size in pixels) of every special-point marker drawn."""
    out = []
    for ax in fig.axes:
        for line in ax.get_lines():
            if (line.get_gid() or "").startswith("special:"):
                (x,), (y,) = line.get_data()
                out.append((ax.transData.transform((x, y)), line.get_markersize() * fig.dpi / 72))
    return out


def assert_no_marker_overlaps_by_half(fig):
    markers = special_markers(fig)
    assert markers
    for (a, size_a), (b, size_b) in itertools.combinations(markers, 2):
        assert np.hypot(*(a - b)) >= 0.5 * max(size_a, size_b)


def legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


@pytest.fixture
def figures():
    out = dict(study_figures([frc_po(), crowded_qo()], ("x1",), "two-dof", "frc-qo", order=3))
    yield out
    import matplotlib.pyplot as plt

    plt.close("all")


def test_frc_figure_has_mathtext_labels_title_and_an_explaining_legend(figures):
    fig = figures["Omega_x1.png"]
    finish_figure(fig)
    ax, = fig.axes
    assert ax.get_xlabel() == r"$\Omega$" and ax.get_ylabel() == r"$\Vert x_{\mathrm{1}} \Vert_\infty$"
    assert ax.get_title() == r"two-dof O(3), frc-qo: $\epsilon$ = 0.01"
    texts = legend_texts(ax)
    assert texts[:4] == ["frc_po (periodic)", "frc_qo (quasi-periodic)", "stable", "unstable"]
    assert "HB (Hopf): 2" in texts and any(t.startswith("PD (period doubling): 20") for t in texts)
    assert_no_marker_overlaps_by_half(fig)


def test_crowded_markers_are_thinned_and_the_legend_says_so(figures):
    fig = figures["Omega_x1.png"]
    finish_figure(fig)
    texts = legend_texts(fig.axes[0])
    assert any("drawn)" in t for t in texts)
    assert len(special_markers(fig)) < 3 + 40


def test_zoom_figure_shows_the_narrow_run_without_overlapping_markers(figures):
    fig = figures["Omega_x1_zoom.png"]
    finish_figure(fig)
    ax, = fig.axes
    lo, hi = ax.get_xlim()
    assert lo < 0.98 and hi > 1.01 and hi - lo < 0.05
    assert ax.get_title() == r"two-dof O(3), frc-qo: $\epsilon$ = 0.01"
    assert ax.get_xlabel() == r"$\Omega$" and ax.get_ylabel() == r"$\Vert x_{\mathrm{1}} \Vert_\infty$"
    texts = legend_texts(ax)
    assert texts[:4] == ["frc_po (periodic)", "frc_qo (quasi-periodic)", "stable", "unstable"]
    assert {t.split(":")[0] for t in texts[4:]} == {"HB (Hopf)", "PD (period doubling)", "SN (fold)"}
    assert_no_marker_overlaps_by_half(fig)


def test_colours_follow_one_palette(figures):
    colours = {ln.get_label(): ln.get_color() for ln in figures["Omega_x1.png"].axes[0].get_lines()
               if not ln.get_label().startswith("_")}
    assert colours == {"frc_po (periodic)": PERIODIC, "frc_qo (quasi-periodic)": QUASI_PERIODIC}


def test_line_style_changes_where_the_stability_column_does():
    import matplotlib.pyplot as plt

    fig = dict(study_figures([frc_po()], ("x1",), "two-dof"))["Omega_x1.png"]
    dashed = [ln for ln in fig.axes[0].get_lines() if ln.get_linestyle() == "--"]
    assert len(dashed) == 1
    xs = dashed[0].get_xdata()
    omega = np.linspace(0.7, 1.1, 60)
    unstable = np.flatnonzero((omega > 0.95) & (omega < 1.0))
    # the dashed piece joins the last stable point before to the first stable point after
    assert xs.min() == pytest.approx(omega[unstable[0] - 1]) and xs.max() == pytest.approx(omega[unstable[-1] + 1])
    plt.close(fig)


def test_two_parameter_curves_are_drawn_in_omega_eps_one_entry_per_kind():
    import matplotlib.pyplot as plt

    curves = [make_branch(f"{k.lower()}_curve_{i}", np.linspace(0.9, 1.0, 20) + 0.01 * i, np.linspace(0.001, 0.03, 20),
                          np.zeros(20), active=("Omega", "eps", "T")) for i, k in enumerate(["PD"] * 5 + ["SN"] * 4)]
    kinds = {b.name: b.name[:2].upper() for b in curves}
    fig = curves_figure(curves, kinds, title="two-dof, pd-curves")
    finish_figure(fig)
    ax, = fig.axes
    assert ax.get_title() == "two-dof, pd-curves"
    assert ax.get_xlabel() == r"$\Omega$" and ax.get_ylabel() == r"$\epsilon$"
    assert special_markers(fig) == []  # the points along the curves are not marked
    assert legend_texts(ax) == ["PD curves (5)", "SN curves (4)"]
    assert {ln.get_color() for ln in ax.get_lines()} == {"k", "r"}
    plt.close(fig)


def test_dense_curve_passes_through_the_points_without_new_extrema():
    x = np.array([0.0, 1.0, 2.0, 2.5, 2.0])  # a fold at x = 2.5
    y = np.array([0.0, 1.0, 1.5, 2.0, 2.5])
    fx, fy = dense_curve(x, y)
    assert fx.size > 4 * x.size
    for px, py in zip(x, y):
        assert np.min(np.hypot(fx - px, fy - py)) < 1e-12
    assert fx.max() == pytest.approx(2.5) and fy.min() == pytest.approx(0.0) and fy.max() == pytest.approx(2.5)


def test_axis_labels_take_units_when_declared():
    assert axis_label("amp.w", {"w": "m"}) == r"$\Vert w \Vert_\infty$ [m]"
    assert axis_label("amp.z_out1") == r"$\Vert z_{\mathrm{out1}} \Vert_\infty$"
    assert axis_label("kappa") == r"$\kappa$"


def test_runs_without_the_drawn_columns_are_left_out_not_fatal():
    import matplotlib.pyplot as plt

    tinf = make_branch("tinf", np.linspace(0.9, 1.0, 5), np.zeros(5), np.zeros(5), active=("Omega", "eps"))
    del tinf.columns["amp.x1"]
    names = [n for n, _ in study_figures([frc_po(), tinf], ("x1", "x2"), "two-dof", "tinf")]
    assert names == ["Omega_x1.png", "Omega_eps.png"]  # no x2 column anywhere, no amp column on tinf
    plt.close("all")


def test_the_legend_counts_only_the_points_inside_a_zoom(figures):
    fig = figures["Omega_x1_zoom.png"]
    finish_figure(fig)
    texts = legend_texts(fig.axes[0])
    # frc_po: HB at Omega = 0.971 (outside) and 0.995 (inside), SN at 0.80 (outside); frc_qo: 20 SN inside
    assert "HB (Hopf): 1" in texts and any(t.startswith("SN (fold): 20") for t in texts)


def test_a_run_without_derivatives_is_noted_under_the_axes_without_covering_them():
    import matplotlib.pyplot as plt

    runs = [frc_po(), make_branch("frc_po_2", np.linspace(0.7, 1.1, 30), np.linspace(0.1, 0.3, 30), np.zeros(30))]
    fig = dict(study_figures(runs, ("x1",), "two-dof", "frc-po"))["Omega_x1.png"]
    finish_figure(fig)
    note, = [t for t in fig.texts if t.get_gid() == "dense-notes"]
    # one line per reason, naming both runs (these hand-made runs store no derivatives)
    assert note.get_text().startswith("frc_po, frc_po_2: drawn through the stored points (PCHIP)")
    renderer = fig.canvas.get_renderer()
    box = note.get_window_extent(renderer)
    ax, = fig.axes
    assert box.x0 >= 0 and box.y0 >= 0 and box.x1 <= fig.bbox.x1
    covered = [ax.xaxis.label, *ax.get_xticklabels()]
    assert all(box.y1 < t.get_window_extent(renderer).y0 for t in covered if t.get_text())
    plt.close(fig)
