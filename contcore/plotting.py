r"""Branch figures in the paper's style, one style for the CLI, ``contcore plot``, the demo and the examples.

* Colours: periodic orbits blue, quasi-periodic orbits (limit cycles of a reduced model,
  period ``T`` free) magenta; two-parameter curves one colour per kind (PD black, SN red,
  as in the paper), other runs from :data:`OTHERS`.
* Solid where the curve is stable, dashed where it is unstable (:mod:`contcore.stability`).
* Special points: circles SN, squares HB, diamonds PD, triangles NS, crosses BP, stars
  Tinf.  Markers are placed when the figure is finished (:func:`finish_figure`, called by
  :func:`save_figure`), in display coordinates of the final axes: a marker closer than its
  size and a half to one already drawn is left out (HB, BP, NS, Tinf before PD and SN), so dense
  families of points never pile into a blob; the legend says how many of each kind are
  drawn.
* Curves are drawn from the solution (dense output, :mod:`contcore.dense_output`): between
  stored points every plotted parameter and output is the cubic Hermite interpolant in the
  arclength through its values and its derivatives along the branch, which the atlas
  records at every point (also where the mesh adapts along the run, also matrix-free).
  Where a run has no such derivatives (a test column, a column added after the run, a run
  stored before they were recorded) it is drawn through its stored points by a
  shape-preserving cubic (PCHIP) in normalised chord length, and the figure says so in a
  note under the axes and in the log.
* Labels in mathtext (:func:`axis_label`), a title naming problem, recipe and fixed
  parameters (:func:`title_for`), a legend explaining runs, line styles and markers.
"""

from __future__ import annotations

import logging

import numpy as np

from contcore.dense_output import DenseOutputUnavailable, dense_columns
from contcore.stability import segment_stable

MARKERS = {"SN": "o", "HB": "s", "PD": "D", "NS": "^", "BP": "x", "Tinf": "*", "UZ": "v", "EX": "P"}
KIND_NAMES = {"SN": "SN (fold)", "HB": "HB (Hopf)", "PD": "PD (period doubling)", "NS": "NS (torus)",
              "BP": "BP (branch point)", "Tinf": "Tinf (large period)", "UZ": "UZ (user value)",
              "EX": "EX (parameter extremum)"}
#: Markers kept first when two would overlap.
PRIORITY = ("HB", "BP", "NS", "Tinf", "PD", "SN", "UZ", "EX")
PERIODIC, QUASI_PERIODIC = "b", "m"
CURVE_COLOURS = {"PD": "k", "SN": "r", "HB": "g", "Tinf": "c", "NS": "tab:orange"}
OTHERS = ("tab:green", "tab:orange", "tab:brown", "tab:cyan", "tab:olive", "tab:purple", "tab:gray")
MARKER_SIZE = 6.0  # points
NOTE_SIZE = 6.0  # points: the notes under the axes
#: Smallest distance between drawn markers' centres, in marker sizes: 1.5 leaves half a
#: marker of the curve visible between two neighbours.
MARKER_SPACING = 1.5
_SYMBOLS = {"Omega": r"\Omega", "eps": r"\epsilon", "T": "T", "mu": r"\mu", "kappa": r"\kappa"}
_PENDING = "_contcore_special_points"
_NOTES = "_contcore_dense_notes"

log = logging.getLogger(__name__)


def axis_label(column: str, units: dict | None = None) -> str:
    r"""Mathtext label of a column: ``Omega`` -> :math:`\Omega`, ``amp.x1`` -> :math:`\Vert x_1 \Vert_\infty`.

    ``units`` maps column or output names to a unit appended in brackets (``{"w": "m"}``).
    """
    units = units or {}
    if column.startswith("amp."):
        output = column[4:]
        base, sep, sub = output.partition("_")
        if not sep:
            base, sub = output[0], output[1:]
        symbol = rf"\Vert {base}_{{\mathrm{{{sub}}}}} \Vert_\infty" if sub else rf"\Vert {base} \Vert_\infty"
        unit = units.get(column, units.get(output))
    else:
        name = _SYMBOLS.get(column)
        symbol = name if name is not None else rf"\mathrm{{{column.replace('_', '-')}}}"
        unit = units.get(column)
    return f"${symbol}$" + (f" [{unit}]" if unit else "")


def solution_kind(branch) -> str:
    """``"curve"`` (two parameters besides ``T`` active: a bifurcation curve), ``"quasi-periodic"``
    (period ``T`` active: limit cycles of a reduced model, tori of the full system) or
    ``"periodic"``."""
    active = tuple(branch.active)
    if len([a for a in active if a != "T"]) >= 2:
        return "curve"
    if "T" in active:
        return "quasi-periodic"
    return "periodic"


def branch_colour(branch, index: int = 0, curve_kind: str | None = None) -> str:
    """The palette colour of a run (``index`` picks among :data:`OTHERS` for unknown kinds)."""
    kind = solution_kind(branch)
    if kind == "curve":
        return CURVE_COLOURS.get(curve_kind, OTHERS[index % len(OTHERS)])
    return QUASI_PERIODIC if kind == "quasi-periodic" else PERIODIC


def fixed_parameters(branches) -> dict:
    """Parameters constant over every special point of ``branches`` and not active in any."""
    active = {a for b in branches for a in b.active}
    values = {}
    for b in branches:
        for sp_ in b.special_points:
            for k, v in sp_.params.items():
                if k not in active:
                    values.setdefault(k, set()).add(round(float(v), 12))
    return {k: next(iter(v)) for k, v in values.items() if len(v) == 1}


def title_for(problem: str, recipe: str | None, fixed: dict) -> str:
    """``"two-dof, frc-qo: $\\epsilon$ = 0.01"``."""
    head = problem + (f", {recipe}" if recipe else "")
    params = ", ".join(f"{axis_label(k)} = {v:g}" for k, v in sorted(fixed.items()))
    return head + (f": {params}" if params else "")


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.figure(figsize=(8.0, 4.4)).add_subplot(1, 1, 1)


def dense_curve(xs: np.ndarray, ys: np.ndarray, per_interval: int = 8):
    """Points along the PCHIP interpolant through ``(xs, ys)`` in normalised chord length.

    Non-finite points split the curve (NaN rows in the result); at most ~20000 points.
    """
    from scipy.interpolate import PchipInterpolator

    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    good = np.isfinite(xs) & np.isfinite(ys)
    if xs.size < 3 or not good.any():
        return xs, ys
    per_interval = int(max(1, min(per_interval, 20000 // max(xs.size, 1))))
    sx = np.ptp(xs[good]) or 1.0
    sy = np.ptp(ys[good]) or 1.0
    out_x, out_y = [], []
    for piece in np.split(np.arange(xs.size), np.flatnonzero(~good)):
        piece = piece[good[piece]]
        if piece.size < 2:
            continue
        px, py = xs[piece], ys[piece]
        chord = np.hypot(np.diff(px) / sx, np.diff(py) / sy)
        keep = np.concatenate([[True], chord > 0])
        px, py = px[keep], py[keep]
        s = np.concatenate([[0.0], np.cumsum(chord[chord > 0])])
        if s.size < 3:
            out_x += [px, [np.nan]]
            out_y += [py, [np.nan]]
            continue
        fine = np.concatenate([np.linspace(a, b, per_interval, endpoint=False) for a, b in zip(s[:-1], s[1:])] + [s[-1:]])
        out_x += [PchipInterpolator(s, px)(fine), [np.nan]]
        out_y += [PchipInterpolator(s, py)(fine), [np.nan]]
    if not out_x:
        return xs, ys
    return np.concatenate(out_x[:-1]), np.concatenate(out_y[:-1])


def plot_branch(branch, x: str, y: str, ax=None, color=None, label=None, stability: str = "n_unstable",
                markers: bool = True, dense: bool = True, units: dict | None = None):
    """Draw column ``y`` against column ``x`` of ``branch``; return the axes.

    Parameters
    ----------
    branch : Branch
        The run to draw.
    x, y : str
        Column names (parameters, monitors, test columns such as ``amp.x1``).
    color : str or None
        Line colour (default :func:`branch_colour`).
    label : str or None
        Legend entry of the run.
    stability : str
        Column counting unstable eigenvalues/multipliers: solid where it is zero on both
        ends of a piece, dashed elsewhere.
    markers : bool
        Mark the special points (placed by :func:`finish_figure`).
    dense : bool
        Draw between the points from the solution (:func:`contcore.dense_output.dense_columns`),
        or where the run cannot be drawn so with the PCHIP interpolant of :func:`dense_curve`
        (the reason is logged and written under the axes when the figure is finished);
        ``False`` joins the points by straight lines.
    units : dict or None
        Units of columns/outputs for the axis labels.
    """
    ax = _axes(ax)
    color = color or branch_colour(branch)
    xs, ys = np.asarray(branch.column(x), float), np.asarray(branch.column(y), float)
    pieces = segment_stable(branch, stability)
    if pieces is None:
        pieces = np.ones(max(xs.size - 1, 0), dtype=bool)
    solution = None
    if dense and xs.size > 1:
        try:
            solution = dense_columns(branch, [x, y])
        except DenseOutputUnavailable as exc:
            _note(ax, exc.run, exc.reason)
    first = True
    for start, stop, stable in _runs(pieces):
        px, py = xs[start:stop + 1], ys[start:stop + 1]
        if dense and solution is not None:
            px, py = _from_solution(solution, x, start, stop), _from_solution(solution, y, start, stop)
        elif dense:
            px, py = dense_curve(px, py)
        ax.plot(px, py, color=color, linestyle="-" if stable else "--", linewidth=1.4,
                label=label if first else None)
        first = False
    if xs.size == 1:
        ax.plot(xs, ys, color=color, marker=".", linestyle="none", label=label)
    if markers:
        pending = getattr(ax, _PENDING, [])
        pending += [(sp_.kind, float(xs[sp_.index]), float(ys[sp_.index])) for sp_ in branch.special_points
                    if sp_.kind in MARKERS and 0 <= sp_.index < xs.size]
        setattr(ax, _PENDING, pending)
    ax.set_xlabel(axis_label(x, units))
    ax.set_ylabel(axis_label(y, units))
    return ax


def _from_solution(solution, name: str, start: int, stop: int) -> np.ndarray:
    """Dense values of ``name`` from point ``start`` to point ``stop`` (each interval's rows joined)."""
    rows = solution.values[name][start:stop]
    if not rows:
        return np.zeros(0)
    return np.concatenate([row[:-1] for row in rows] + [rows[-1][-1:]])


def _note(ax, run: str, reason: str) -> None:
    """Record (and log) why run ``run`` of ``ax`` is not drawn from its solution."""
    notes = getattr(ax, _NOTES, None) or {}
    runs = notes.setdefault(reason, [])
    if run not in runs:
        log.warning("figure: run %r drawn through its stored points (PCHIP), not from the solution: %s", run, reason)
        runs.append(run)
    setattr(ax, _NOTES, notes)


def dense_notes(fig) -> list:
    """The notes of every axes of ``fig``: the runs not drawn from their solution, and why
    (one line per reason, naming its runs)."""
    lines = []
    for ax in fig.axes:
        for reason, runs in (getattr(ax, _NOTES, None) or {}).items():
            line = (f"{', '.join(runs)}: drawn through the stored points (PCHIP), not from the solution: "
                    f"{reason}")
            if line not in lines:
                lines.append(line)
    return lines


def _runs(flags: np.ndarray):
    """``(first point, last point, flag)`` of each maximal run of equal piece flags."""
    if flags.size == 0:
        return []
    edges = np.flatnonzero(np.diff(flags.astype(np.int8))) + 1
    starts = np.concatenate([[0], edges])
    stops = np.concatenate([edges, [flags.size]])
    return [(int(a), int(b), bool(flags[a])) for a, b in zip(starts, stops)]


def place_markers(ax) -> dict:
    """Draw the pending special points of ``ax`` without overlaps; return ``{kind: (drawn, inside)}``
    (``inside``: the points of that kind within the axes limits).

    Works in display coordinates of the axes as they are now (call after limits and layout
    are final; calling it again redraws them): a marker whose centre is closer than :data:`MARKER_SPACING` marker sizes to
    a drawn one, or that lies outside the axes, is left out.
    """
    pending = getattr(ax, _PENDING, None) or []
    for line in [ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith("special:")]:
        line.remove()  # a second placement (after the layout changed) starts afresh
    size_px = MARKER_SIZE * ax.figure.dpi / 72.0
    order = sorted(pending, key=lambda p: PRIORITY.index(p[0]) if p[0] in PRIORITY else len(PRIORITY))
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    drawn, counts = [], {}
    for kind, x, y in order:
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            continue  # outside the axes (a zoom): neither drawn nor counted
        total = counts.setdefault(kind, [0, 0])
        total[1] += 1
        here = ax.transData.transform((x, y))
        if any(np.hypot(*(here - other)) < MARKER_SPACING * size_px for other in drawn):
            continue
        drawn.append(here)
        total[0] += 1
        ax.plot(x, y, marker=MARKERS[kind], color="k", markersize=MARKER_SIZE, markerfacecolor="none",
                linestyle="none", zorder=5, gid=f"special:{kind}")
    return {k: tuple(v) for k, v in counts.items()}


def _legend(ax, counts: dict, entries=None):
    """Legend of runs, line styles and markers, outside the axes on the right (it never
    hides a curve); ``entries`` are the caller's own ``(handles, labels)`` to keep."""
    from matplotlib.lines import Line2D

    handles, labels = entries if entries is not None else ax.get_legend_handles_labels()
    # a run's entry shows its colour; the line styles have entries of their own
    handles = [Line2D([], [], color=h.get_color(), linestyle="-") if isinstance(h, Line2D) and h.get_marker() in
               ("None", None, "") else h for h in handles]
    styles = {ln.get_linestyle() for ln in ax.get_lines() if ln.get_gid() is None}
    if "--" in styles:
        handles += [Line2D([], [], color="0.3", linestyle="-"), Line2D([], [], color="0.3", linestyle="--")]
        labels += ["stable", "unstable"]
    for kind in PRIORITY:
        if kind in counts:
            drawn, total = counts[kind]
            handles.append(Line2D([], [], marker=MARKERS[kind], color="k", markerfacecolor="none", linestyle="none"))
            labels.append(f"{KIND_NAMES[kind]}: {total}" + (f" ({drawn} drawn)" if drawn < total else ""))
    if handles:
        ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                  fontsize=7, frameon=False)


def finish_figure(fig) -> None:
    """Lay out ``fig``, place every axes' special points without overlap, add the legends.

    Axes that had special points or labelled runs get the legend explaining runs, line
    styles and markers, beside the axes.  The markers are placed twice: once to know what
    the legend says, again after the layout made room for the legend (display coordinates
    changed).  Calling it again does nothing new.
    """
    todo = [ax for ax in fig.axes if getattr(ax, _PENDING, None) is not None]
    kept = {}
    for ax in todo:
        existing = ax.get_legend()
        if existing is not None:  # a legend the caller made: keep its entries
            kept[ax] = (list(existing.legend_handles), [t.get_text() for t in existing.get_texts()])
        else:
            kept[ax] = ax.get_legend_handles_labels()
    notes = _wrapped(dense_notes(fig), fig)
    if notes and not getattr(fig, "_contcore_noted", False):
        fig.text(0.01, 0.005, "\n".join(notes), fontsize=NOTE_SIZE, va="bottom", ha="left", gid="dense-notes")
        fig._contcore_noted = True
    # room under the axes for the notes' lines (1.25 line heights each) and a margin
    height = (1.25 * NOTE_SIZE * len(notes) + 4.0) / (72.0 * fig.get_figheight())
    layout = {"rect": (0, height, 1, 1)} if notes else {}
    fig.tight_layout(**layout)
    for ax in todo:
        _legend(ax, place_markers(ax), (list(kept[ax][0]), list(kept[ax][1])))
    fig.tight_layout(**layout)
    for ax in todo:
        _legend(ax, place_markers(ax), (list(kept[ax][0]), list(kept[ax][1])))
        setattr(ax, _PENDING, None)


def _wrapped(notes, fig) -> list:
    """The notes as lines that fit the figure's width (an average glyph is ~0.55 of the font size)."""
    import textwrap

    width = max(40, int(0.97 * 72.0 * fig.get_figwidth() / (0.55 * NOTE_SIZE)))
    return [line for note in notes for line in textwrap.wrap(note, width, subsequent_indent="    ")]


def save_figure(ax, path) -> None:
    """Finish ``ax``'s figure (or ``ax`` itself, a Figure), save it as PNG (130 dpi) and close it."""
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    fig = ax if isinstance(ax, Figure) else ax.figure
    finish_figure(fig)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def frc_figure(branches, x: str, y: str, title: str = "", units: dict | None = None, window=None):
    """One axes with every branch that has columns ``x`` and ``y``; ``None`` if none has.

    ``window`` = ``(lo, hi)`` zooms the x axis and fits the y axis to what lies inside.
    """
    ax = None
    inside = []
    for branch in branches:
        if x not in branch.columns or y not in branch.columns:
            continue
        ax = plot_branch(branch, x, y, ax=ax, label=_run_label(branch), units=units)
        if window is not None:
            xs = branch.columns[x]
            inside.append(branch.columns[y][(xs >= window[0]) & (xs <= window[1])])
    if ax is None:
        return None
    if window is not None:
        values = np.concatenate(inside) if inside else np.zeros(0)
        values = values[np.isfinite(values)]
        ax.set_xlim(*window)
        if values.size:
            margin = 0.05 * (values.max() - values.min() + 1e-12)
            ax.set_ylim(values.min() - margin, values.max() + margin)
    if title:
        ax.set_title(title, fontsize=10)
    return ax.figure


def _run_label(branch) -> str:
    kind = solution_kind(branch)
    return f"{branch.name} ({kind})" if kind != "curve" else branch.name


def curves_figure(branches, kinds: dict, x: str = "Omega", y: str = "eps", title: str = "",
                  units: dict | None = None):
    """Two-parameter curves in the ``(x, y)`` plane, one colour and one legend entry per kind.

    ``kinds`` maps a run name to the kind of the point it started from (``"PD"``, ``"SN"``);
    special points along the curves are not marked (they would hide the curves).
    """
    drawable = [b for b in branches if x in b.columns and y in b.columns]
    totals = {}
    for branch in drawable:
        totals[kinds.get(branch.name)] = totals.get(kinds.get(branch.name), 0) + 1
    ax, seen = None, set()
    for k, branch in enumerate(drawable):
        kind = kinds.get(branch.name)
        label = None if kind in seen else f"{kind or 'other'} curves ({totals[kind]})"
        seen.add(kind)
        ax = plot_branch(branch, x, y, ax=ax, color=branch_colour(branch, k, kind), markers=False,
                         label=label, units=units)
    if ax is None:
        return None
    setattr(ax, _PENDING, [])
    if title:
        ax.set_title(title, fontsize=10)
    return ax.figure


def parent_kinds(study, branches) -> dict:
    """Run name -> kind of the labelled point it started from (``PD``, ``SN``, ...)."""
    from contcore.errors import ContcoreError

    kinds = {}
    for b in branches:
        if b.parent is None:
            continue
        try:
            kinds[b.name] = study.load(b.parent[0]).point(int(b.parent[1])).kind
        except ContcoreError:
            continue
    return kinds


def zoom_window(branches, x: str):
    """The x-range of the narrowest run when it covers under half of the widest (e.g. FRC-QO)."""
    spans = [(float(np.nanmin(c)), float(np.nanmax(c))) for c in
             (b.columns.get(x) for b in branches) if c is not None and c.size]
    if len(spans) < 2:
        return None
    widest = max(hi - lo for lo, hi in spans)
    lo, hi = min(spans, key=lambda s: s[1] - s[0])
    if hi - lo >= 0.5 * widest or hi <= lo:
        return None
    pad = 0.1 * (hi - lo)
    return lo - pad, hi + pad


def study_figures(branches, outputs, problem: str, recipe: str | None = None, kinds=None, units=None,
                  order=None, x: str = "Omega") -> list:
    """``(file name, Figure)`` of a study: one per output over every one-parameter run, a zoom
    on the narrowest run when it is much narrower (the FRC-QO), and the two-parameter curves
    in ``(Omega, eps)`` (``kinds``: run -> kind of its start point, :func:`parent_kinds`).

    ``outputs`` ``None`` takes every ``amp.*`` column of the runs.
    """
    lines = [b for b in branches if solution_kind(b) != "curve"]
    curves = [b for b in branches if solution_kind(b) == "curve"]
    if outputs is None:
        outputs = list(dict.fromkeys(c[4:] for b in lines for c in b.columns if c.startswith("amp.")))
    head = problem + (f" O({order})" if order else "")
    title = title_for(head, recipe, fixed_parameters(lines))
    zoom = zoom_window(lines, x)
    out = []
    for output in outputs:
        for suffix, window in (("", None), ("_zoom", zoom)):
            if suffix and window is None:
                continue
            fig = frc_figure(lines, x, f"amp.{output}", title=title, units=units, window=window)
            if fig is not None:
                out.append((f"{x}_{output}{suffix}.png", fig))
    if curves:
        fig = curves_figure(curves, kinds or {}, x, "eps", title=title_for(head, recipe, fixed_parameters(curves)),
                            units=units)
        if fig is not None:
            out.append((f"{x}_eps.png", fig))
    return out


def recipe_of(branches) -> str | None:
    """The one recipe that wrote ``branches`` (:attr:`Branch.recipe`; runs continued by hand
    name none), or ``None`` where they name none or several."""
    names = {b.recipe for b in branches} - {None}
    return next(iter(names)) if len(names) == 1 else None


def root_problem(study, branch) -> str:
    """The problem name (before any ``:``) of the run ``branch`` descends from: a run
    started from a labelled point is often named after its toolbox (``po``)."""
    from contcore.errors import ContcoreError

    seen = set()
    while branch.parent is not None and branch.parent[0] not in seen:
        seen.add(branch.name)
        try:
            branch = study.load(branch.parent[0])
        except ContcoreError:
            break
    return branch.problem.split(":")[0]
