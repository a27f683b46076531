"""A study as one self-contained HTML page, and the notebook display of studies, runs and points.

:func:`write_report` writes ``STUDY/report.html``: the runs with their status and message,
the branch graph drawn as inline SVG (a node per run, an edge from the run and label a run
started from, each node a link to the run's section), every figure as an embedded PNG
(``data:`` URI, so the file can be mailed or archived alone), and the special points of
each run.  The page has no scripts and loads nothing from elsewhere.

:func:`branch_html`, :func:`point_html` and :func:`study_html` are the ``_repr_html_`` of
:class:`~contcore.branch.Branch`, :class:`~contcore.branch.SpecialPoint` and
:class:`~contcore.study.Study` (small tables for Jupyter).
"""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path

from contcore.tables import MEANING, columns_of, run_rows

_STYLE = """
body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1100px;color:#222}
table{border-collapse:collapse;font-size:13px;margin:.5em 0}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}
th{background:#f0f0f0}td.t,th.t{text-align:left}
.ok{color:#060}.stopped{color:#850}.failed,.interrupted{color:#a00}.running{color:#05a}
img{max-width:100%;border:1px solid #ddd;margin:4px 0}
svg a:hover rect{fill:#dde8ff}
section{border-top:1px solid #bbb;margin-top:1.5em}
"""


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def anchor(run: str) -> str:
    """The id of a run's section in the report."""
    return f"run-{run}"


def _cell(value) -> str:
    return f"{value:.8g}" if isinstance(value, float) else _e(value)


def points_html(rows) -> str:
    """An HTML table of special-point rows (:func:`contcore.tables.run_rows`)."""
    if not rows:
        return "<p>(no special points)</p>"
    keys = columns_of(rows)
    head = "".join(f'<th class="t" title="{_e(MEANING.get(k, ""))}">{_e(k)}</th>' if k in ("run", "type", "stable")
                   else f'<th title="{_e(MEANING.get(k, ""))}">{_e(k)}</th>' for k in keys)
    body = "".join("<tr>" + "".join(f'<td class="t">{_cell(r.get(k, ""))}</td>' if k in ("run", "type", "stable")
                                    else f"<td>{_cell(r.get(k, ''))}</td>" for k in keys) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def point_html(point) -> str:
    """Notebook display of one special point: label, type, index, parameters, scalar columns
    (not the derivatives along the branch that the dense output uses)."""
    from contcore.dense_output import bookkeeping

    values = {**{k: float(v) for k, v in point.params.items()},
              **{k: float(v) for k, v in point.columns.items()
                 if (getattr(v, "ndim", 1) == 0 or isinstance(v, float)) and not bookkeeping(k)}}
    cells = "".join(f"<tr><th class=\"t\">{_e(k)}</th><td>{_cell(v)}</td></tr>" for k, v in values.items())
    return (f"<div><b>{_e(point.kind)} {point.label}</b> (point {point.index} of its run)"
            f"<table>{cells}</table></div>")


def branch_html(branch) -> str:
    """Notebook display of a run: name, problem, status, message and its special points."""
    parent = f" from {_e(branch.parent[0])}:{_e(branch.parent[1])}" if branch.parent else ""
    return (f"<div><b>{_e(branch.name)}</b> ({_e(branch.problem)}{parent}): "
            f'<span class="{_e(branch.status)}">{_e(branch.status)}</span>, {branch.n_points} points, '
            f"active {_e(', '.join(branch.active))} &mdash; {_e(branch.message)}{points_html(run_rows(branch))}</div>")


def study_html(study) -> str:
    """Notebook display of a study: one row per run (status, points, special points, message)."""
    rows = []
    for name in study.runs:
        m = study.manifest(name)
        kinds = {}
        for sp_ in m.get("special_points", []):
            kinds[sp_.get("type")] = kinds.get(sp_.get("type"), 0) + 1
        found = ", ".join(f"{k} {n}" for k, n in kinds.items())
        parent = ":".join(map(str, m["parent"])) if m.get("parent") else ""
        rows.append(f'<tr><td class="t">{_e(name)}</td><td class="t">{_e(parent)}</td>'
                    f'<td class="t {_e(m.get("status"))}">{_e(m.get("status"))}</td><td>{_e(m.get("n_points"))}</td>'
                    f'<td class="t">{_e(found)}</td><td class="t">{_e(m.get("message", ""))}</td></tr>')
    return (f"<div><b>Study</b> {_e(study.folder)}: {len(rows)} runs<table><tr><th class=\"t\">run</th>"
            "<th class=\"t\">from</th><th class=\"t\">status</th><th>points</th><th class=\"t\">special points</th>"
            f"<th class=\"t\">message</th></tr>{''.join(rows)}</table></div>")


def graph_svg(branches) -> str:
    """The branch graph as inline SVG: runs in columns by generation, edges labelled with
    the label (and its kind) each run started from; each node links to ``#run-<name>``."""
    names = [b.name for b in branches]
    by_name = {b.name: b for b in branches}
    depth = {}

    def level(name, seen=()):
        if name in depth:
            return depth[name]
        parent = by_name[name].parent
        up = parent[0] if parent and parent[0] in by_name and parent[0] not in seen else None
        depth[name] = 0 if up is None else level(up, (*seen, name)) + 1
        return depth[name]

    for n in names:
        level(n)
    columns = {}
    for n in names:
        columns.setdefault(depth[n], []).append(n)
    width, height, gap_x, gap_y = 180, 28, 90, 14
    pos = {n: (20 + d * (width + gap_x), 20 + i * (height + gap_y)) for d, col in columns.items() for i, n in enumerate(col)}
    total_w = 40 + (max(columns) + 1) * (width + gap_x) - gap_x if columns else 100
    total_h = 40 + max((len(c) for c in columns.values()), default=1) * (height + gap_y)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{total_w}" height="{total_h}" '
             f'viewBox="0 0 {total_w} {total_h}" role="img" aria-label="branch graph">',
             '<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" '
             'orient="auto"><path d="M0,0L10,5L0,10z" fill="#555"/></marker></defs>']
    for b in branches:
        if not (b.parent and b.parent[0] in pos):
            continue
        (x0, y0), (x1, y1) = pos[b.parent[0]], pos[b.name]
        kind = next((sp_.kind for sp_ in by_name[b.parent[0]].special_points if sp_.label == int(b.parent[1])), "")
        ax, ay, bx, by = x0 + width, y0 + height / 2, x1, y1 + height / 2
        parts.append(f'<line class="edge" x1="{ax}" y1="{ay}" x2="{bx}" y2="{by}" stroke="#555" '
                     'marker-end="url(#arrow)"/>')
        # the label near the child's end, where fanned-out edges are apart
        parts.append(f'<text x="{ax + 0.7 * (bx - ax):.1f}" y="{ay + 0.7 * (by - ay) - 3:.1f}" font-size="10" '
                     'text-anchor="middle" '
                     f'fill="#333">{_e(kind)}{_e(b.parent[1])}</text>')
    for b in branches:
        x, y = pos[b.name]
        colour = {"ok": "#e8f5e8", "stopped": "#fff4d8", "running": "#e4eefd"}.get(b.status, "#fde4e4")
        parts.append(f'<a class="node" href="#{_e(anchor(b.name))}"><rect x="{x}" y="{y}" width="{width}" '
                     f'height="{height}" rx="5" fill="{colour}" stroke="#447"/><text x="{x + width / 2}" '
                     f'y="{y + height / 2 + 4}" font-size="12" text-anchor="middle">{_e(b.name)} '
                     f"({b.n_points})</text><title>{_e(b.name)}: {_e(b.status)} {_e(b.message)}</title></a>")
    parts.append("</svg>")
    return "".join(parts)


def _png(fig) -> str:
    import matplotlib.pyplot as plt

    from contcore.plotting import finish_figure

    buffer = io.BytesIO()
    finish_figure(fig)
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def report_html(study) -> str:
    """The whole report page of ``study`` as a string."""
    from contcore.plotting import parent_kinds, recipe_of, root_problem, study_figures

    branches = [study.load(r) for r in study.runs]
    problem = root_problem(study, branches[0]) if branches else ""
    title = f"contcore study {Path(study.folder).name}"
    parts = [f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{_e(title)}</title>'
             f"<style>{_STYLE}</style></head><body><h1>{_e(title)}</h1>",
             f"<p>Folder <code>{_e(Path(study.folder).resolve())}</code>; problem {_e(problem)}; "
             f"{len(branches)} runs.</p>", "<h2>Runs</h2>", study_html(study),
             "<h2>Branch graph</h2><p>Each box is a run (number of points); an arrow goes from the run "
             "and label a run started from. Click a box for its section.</p>", graph_svg(branches),
             "<h2>Figures</h2>"]
    figures = study_figures(branches, None, problem, recipe_of(branches), parent_kinds(study, branches))
    for name, fig in figures:
        parts.append(f'<figure><img alt="{_e(name)}" src="data:image/png;base64,{_png(fig)}">'
                     f"<figcaption>{_e(name)}</figcaption></figure>")
    for path in sorted(Path(study.folder).glob("*/*.png")):
        if path.parent.name == "figures":
            continue
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        parts.append(f'<figure><img alt="{_e(path.name)}" src="data:image/png;base64,{data}">'
                     f"<figcaption>{_e(path.relative_to(study.folder))}</figcaption></figure>")
    if not figures:
        parts.append("<p>(no run has an Omega column and amplitudes to draw)</p>")
    parts.append("<h2>Special points per run</h2><p>Column meanings: hover a column header; "
                 "<code>stable</code> describes the curve before and after the point (solid/dashed in the figures); "
                 f"<code>T</code>: {_e(MEANING['T'])}.</p>")
    for b in branches:
        parent = (f' from <a href="#{_e(anchor(b.parent[0]))}">{_e(b.parent[0])}</a> label {_e(b.parent[1])}'
                  if b.parent else "")
        parts.append(f'<section id="{_e(anchor(b.name))}"><h3>{_e(b.name)}</h3><p>{_e(b.problem)}{parent}; status '
                     f'<b class="{_e(b.status)}">{_e(b.status)}</b>, {b.n_points} points, active '
                     f"{_e(', '.join(b.active))}: {_e(b.message)}</p>{points_html(run_rows(b))}</section>")
    parts.append("</body></html>")
    return "\n".join(parts)


def write_report(study, out=None) -> Path:
    """Write :func:`report_html` of ``study`` to ``out`` (default ``STUDY/report.html``); return the path."""
    path = Path(out) if out is not None else Path(study.folder) / "report.html"
    path.write_text(report_html(study), encoding="utf-8")
    return path
