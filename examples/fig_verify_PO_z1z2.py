"""Paper Fig. verify PO_z1z2: the shell's FRC-PO by SSM against the full system, from stored runs.

Lines: the SSM prediction over Omega in [144, 153] (solid stable, dashed unstable, as in Fig.
ep_z1_z2; its SN and HB points filled blue). Markers: periodic orbits of the 1320-DOF model,
circles stable, squares unstable, with their SN (down triangles) and NS (up triangles) at the
positions the runs stored, from two independent methods:

* harmonic balance (green; ``contcore_shell.hb_frc.frc_po_balance``, H harmonics, stability by
  Hill's method), e.g. ``contcore run shell frc-po-full --set method=hb --out STUDY`` (about 10
  minutes; the same as ``nice python benchmarks/bench_shell_hb.py 3 600 factorised 1.0 STUDY``);
* Newmark shooting (black, the paper's reference; ``contcore_shell.full_frc.frc_po_shooting``,
  N steps per period, the dominant Floquet multipliers by ARPACK with a residual bound each),
  e.g. ``contcore run shell frc-po-full --out STUDY``.

The two differ by Newmark's O(h^2) error (docs/benchmarks.md, "HB vs shooting on the shell";
``contcore_recipes.newmark_error``): the orbits' frequencies are lowered by the period
elongation of the trapezoidal rule, about ``(2 pi / N)^2 / 12`` of the first mode and four
times that of the second at ``2 Omega``.

The expensive runs are made once and the figure is drawn from their study folders:

    python examples/fig_verify_PO_z1z2.py --out figures --rom S/frc_po --hb S7/frc_po_hb.up \\
        --shooting S8/frc_po_full.up

``--rom`` is a stored SSM FRC-PO (``contcore run shell frc-po --out S``: run ``S/frc_po``).
A full-system continuation stored in pieces (a run and the runs resumed from its labels, e.g.
``--shooting W/frc_po_full.up W/frc_po_full.up-from3 W/frc_po_full.up-from3-from6``) is given as
all of its runs: they are drawn as one method, with one legend entry and their special points
counted together.  Either full run may be left out, and the title and the log say which is missing (at least one
is needed).  ``--compute hb`` / ``--compute shooting`` instead compute the ROM and a full-system
method into ``--out``'s study and draw from it (``--quick``: two continuation steps from 144, a
few minutes).
"""

from __future__ import annotations

import argparse
import logging
import time
from pathlib import Path

import attrs
import numpy as np

from contcore.errors import ProblemSpecError, StorageError
from contcore.plotting import plot_branch, save_figure
from contcore.study import Study
from contcore_recipes.figures import fresh_study
from contcore_recipes.frc import PO_SETTINGS, frc_po
from contcore_recipes.full_system import frc_gap
from contcore_shell import shell
from contcore_shell.full_frc import SHOOTING_SETTINGS, frc_po_shooting
from contcore_shell.hb_frc import frc_po_balance
from contcore_ssm import reduce

log = logging.getLogger("fig_verify_PO_z1z2")

OUTPUTS = ("z_out1", "z_out2")
LABELS = {"z_out1": r"$\Vert z_{out,1} \Vert_\infty$ [m]", "z_out2": r"$\Vert z_{out,2} \Vert_\infty$ [m]"}

#: How the full system's orbits were computed, as the figure names it.
METHODS = {"hb": "harmonic balance", "shooting": "shooting"}
#: Colour and orbit marker size of each source.
STYLE = {"rom": ("b", 0), "hb": ("g", 4), "shooting": ("k", 6)}
#: Markers of the special points (filled); the ROM's HB is the full system's NS.
SPECIAL = {"SN": "v", "NS": "^", "HB": "^"}


@attrs.frozen
class StoredRun:
    """A run read from a study folder.

    Parameters
    ----------
    method : str
        ``"rom"``, ``"hb"`` or ``"shooting"``.
    path : Path
        ``STUDY/RUN``.
    branch : Branch
        Its last committed save.
    detail : str
        What the run records of its discretisation (``H = 3``, ``N = 200``, ``O(5)``), or that it
        records none.
    """

    method: str
    path: Path
    branch: object = attrs.field(eq=False)
    detail: str

    @property
    def method_name(self) -> str:
        """``SSM``, ``harmonic balance`` or ``shooting``."""
        return "SSM" if self.method == "rom" else METHODS[self.method]

    @property
    def name(self) -> str:
        """The legend's name: method and detail."""
        return f"SSM {self.detail}" if self.method == "rom" else f"{self.method_name} ({self.detail})"


def _kwargs(manifest: dict, key: str):
    """The first ``key`` in the kwargs of the run's rebuild specs (nested), or None."""
    def search(value):
        if isinstance(value, dict):
            if key in value:
                return value[key]
            value = list(value.values())
        if isinstance(value, list):
            for item in value:
                found = search(item)
                if found is not None:
                    return found
        return None
    return search(manifest.get("rebuild") or [])


def _detail(method: str, manifest: dict, branch, dofs: int | None) -> str:
    """``O(5)`` / ``H = 3`` / ``N = 200`` from the run's records; for a harmonic-balance run that
    saved no rebuild spec, ``H`` from its unknowns ``n (2 H + 1) + 2`` and the model's ``dofs``."""
    if method == "rom":
        order = _kwargs(manifest, "order")
        return f"O({order})" if order is not None else "(order not recorded)"
    if method == "hb":
        harmonics = _kwargs(manifest, "harmonics")
        if harmonics is None and dofs:
            blocks = (np.asarray(branch.solutions[0]).size - 2) / dofs
            if blocks == int(blocks) and int(blocks) % 2 == 1:
                harmonics = (int(blocks) - 1) // 2
                log.info("%s: H = %d from its %d unknowns (no rebuild spec saved)", branch.name, harmonics,
                         np.asarray(branch.solutions[0]).size)
        return f"H = {harmonics}" if harmonics is not None else "H not recorded"
    steps = _kwargs(manifest, "steps_per_period")
    return f"N = {steps} steps per period" if steps is not None else "steps per period not recorded"


def read_run(method: str, path, dofs: int | None = None) -> StoredRun:
    """The run ``STUDY/RUN`` of ``method`` (``rom``, ``hb``, ``shooting``), logged as used.

    Raises
    ------
    StorageError
        If ``path`` is not a run folder of a study.
    """
    path = Path(path)
    if not (path / "run.json").is_file() or not (path.parent / "study.json").is_file():
        raise StorageError(f"{path}: not a stored run (expected STUDY/RUN with STUDY/study.json and "
                           "STUDY/RUN/run.json); give the folder of the run, e.g. S/frc_po_hb.up")
    study = Study(path.parent)
    branch, manifest = study.load(path.name), study.manifest(path.name)
    detail = _detail(method, manifest, branch, dofs)
    if branch.status != "ok":  # a run cut short, failed or still running says so in the legend
        detail += f"; {branch.status} at {branch.column('Omega')[-1]:.2f}"
    run = StoredRun(method=method, path=path, branch=branch, detail=detail)
    log.info("figure source %s: %s, %d points, %s (%s), special points %s", method, path, branch.n_points,
             branch.status, branch.message, ", ".join(f"{p.kind} {p.params['Omega']:.5f}"
                                                      for p in branch.special_points if p.kind in SPECIAL))
    return run


def special_points(run: StoredRun, output: str) -> list:
    """``(kind, Omega, amplitude)`` of the run's SN and NS (HB for the ROM) at their stored points."""
    amp = run.branch.column(f"amp.{output}")
    return [(p.kind, float(p.params["Omega"]), float(amp[p.index])) for p in run.branch.special_points
            if p.kind in SPECIAL and 0 <= p.index < amp.size]


def _by_method(full: list) -> dict:
    """``{method: [StoredRun, ...]}``: the pieces of each method's continuation, in the order given."""
    pieces = {}
    for run in full:
        pieces.setdefault(run.method, []).append(run)
    return pieces


def title(rom: StoredRun, full: list, missing: list) -> str:
    """``FRC-PO of the shell: SSM O(5) vs full-system ...``, naming what is missing."""
    names = [runs[0].name + (f", in {len(runs)} runs" if len(runs) > 1 else "") for runs in _by_method(full).values()]
    text = f"FRC-PO of the shell: {rom.name} vs the full system by\n" + ";\n".join(names)
    if missing:
        text += "\n(no " + " and no ".join(f"{METHODS[m]} run" for m in missing) + " given)"
    return text


def axes(rom: StoredRun, full: list, missing: list, output: str):
    """The axes of one output: the ROM's FRC-PO (line), each full run's orbits and special points."""
    colour = STYLE["rom"][0]
    ax = plot_branch(rom.branch, "Omega", f"amp.{output}", color=colour, label=rom.name, markers=False)
    for kind, w, a in special_points(rom, output):
        ax.plot(w, a, SPECIAL[kind], color=colour, ms=10, linestyle="none", zorder=6, gid=f"rom:{kind}")
    pieces = _by_method(full)
    for run in full:
        colour, size = STYLE[run.method]
        omega, amp = run.branch.column("Omega"), run.branch.column(f"amp.{output}")
        stable = run.branch.column("n_unstable") == 0
        # one legend entry per method: a later piece of the same continuation has none
        name = pieces[run.method][0].name if run is pieces[run.method][0] else None
        ax.plot(omega[stable], amp[stable], "o", mfc="none", color=colour, ms=size, linestyle="none",
                gid=f"{run.method}:stable", label=f"{name}, stable" if name else "_nolegend_")
        ax.plot(omega[~stable], amp[~stable], "s", mfc="none", color=colour, ms=size, linestyle="none",
                gid=f"{run.method}:unstable", label=f"{name}, unstable" if name else "_nolegend_")
        for kind, w, a in special_points(run, output):
            ax.plot(w, a, SPECIAL[kind], color=colour, ms=8, mec="w", mew=0.5, linestyle="none", zorder=7,
                    gid=f"{run.method}:{kind}")
    for runs in ([rom], *pieces.values()):  # one legend entry per kind and source, with its count
        for kind in ("SN", "HB", "NS"):
            count = sum(1 for run in runs for p in run.branch.special_points if p.kind == kind)
            if count:
                ax.plot([], [], SPECIAL[kind], color=STYLE[runs[0].method][0], ms=7, linestyle="none",
                        label=f"{runs[0].method_name}: {kind} ({count})")
    ax.set_xlabel(r"$\Omega$ [rad/s]")
    ax.set_ylabel(LABELS[output])
    ax.set_title(title(rom, full, missing), fontsize=9)
    ax.figure.set_size_inches(11.0, 5.0)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=7, frameon=False)
    return ax


def figure(out_dir, rom, hb=None, shooting=None, dofs: int | None = None) -> dict:
    """``verify_PO_z1z2_<output>.png`` drawn from stored runs (``STUDY/RUN`` paths).

    ``rom``: the SSM FRC-PO; ``hb``, ``shooting``: the full-system runs, each a ``STUDY/RUN``
    path or a list of them (the pieces of one continuation, drawn as one method); either may be
    None (logged, and named in the title as missing), not both.  ``dofs``: the model's DOF count,
    to read ``H`` off a harmonic-balance run that saved no rebuild spec.

    Returns ``{"figures", "rom", "full", "missing", "titles"}`` (``full``: the :class:`StoredRun` s).
    """
    given = {"hb": hb, "shooting": shooting}
    if not any(given.values()):
        raise ProblemSpecError("fig_verify_PO_z1z2: give at least one full-system run (--hb or --shooting), "
                               "or --compute a method")
    missing = [m for m, p in given.items() if not p]
    for m in missing:
        log.warning("figure: no %s run given; the figure draws the others and says so in its title", METHODS[m])
    rom_run = read_run("rom", rom)
    full = [read_run(m, path, dofs) for m, p in given.items() if p
            for path in ([p] if isinstance(p, (str, Path)) else p)]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    figures = []
    for output in OUTPUTS:
        ax = axes(rom_run, full, missing, output)
        path = out / f"verify_PO_z1z2_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return {"figures": figures, "rom": rom_run, "full": full, "missing": missing,
            "titles": [title(rom_run, full, missing)]}


def compute(out_dir, quick: bool = False, methods=("shooting",), harmonics: int = 3) -> dict:
    """Run the ROM's FRC-PO and each of ``methods`` into ``out_dir/study_verify_PO_z1z2``, then
    draw the figure from that study (:func:`figure`).

    Returns :func:`figure`'s dict and ``full`` (the first method's branch), its ``Omega``, its
    amplitude ``gaps`` to the ROM curve, ``full_stable``, and the timings.
    """
    unknown = set(methods) - set(METHODS)
    if unknown or not methods:
        raise ProblemSpecError(f"methods {tuple(methods)}: choose from {sorted(METHODS)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    window = (144.0, 144.5) if quick else (144.0, 153.0)
    system = shell()
    study = fresh_study(out / "study_verify_PO_z1z2")
    started = time.perf_counter()
    rom = reduce(system, master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    frc_po(study, rom, (144.0, 153.0), settings=PO_SETTINGS, name="frc_po", outputs=OUTPUTS)
    seconds = {"ssm": time.perf_counter() - started}
    runs = {}
    for method in methods:
        started = time.perf_counter()
        if method == "shooting":
            settings = attrs.evolve(SHOOTING_SETTINGS, max_steps=2) if quick else SHOOTING_SETTINGS
            (runs[method],) = frc_po_shooting(study, system, window, steps_per_period=200, settings=settings)
        else:
            # the shell's own setting, that of `contcore run shell frc-po-full --set method=hb`
            (runs[method],) = frc_po_balance(study, system, window, harmonics=harmonics,
                                             max_steps=2 if quick else None)
        seconds[method] = time.perf_counter() - started
    result = figure(out, study.folder / "frc_po", dofs=system.n,
                    **{m: study.folder / r for m, r in runs.items()})
    po, full = result["rom"].branch, result["full"][0].branch
    gaps = [frc_gap(po, "amp.z_out1", w, a) for w, a in zip(full.column("Omega"), full.column("amp.z_out1"))]
    return {**result, "full": full, "Omega": full.column("Omega"), "gaps": np.array(gaps),
            "full_stable": full.column("n_unstable") == 0, "seconds": seconds}


def main(out_dir, quick: bool = False) -> dict:
    """The paper's figure with full-system shooting (:func:`compute`)."""
    return compute(out_dir, quick)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs (and a computed study)")
    parser.add_argument("--rom", help="stored SSM FRC-PO run STUDY/RUN (default: computed, with --compute)")
    parser.add_argument("--hb", nargs="+", help="stored harmonic-balance run STUDY/RUN (or its pieces)")
    parser.add_argument("--shooting", nargs="+", help="stored shooting run STUDY/RUN (or its pieces: a run "
                                                       "and the runs resumed from its labels)")
    parser.add_argument("--compute", action="append", choices=sorted(METHODS),
                        help="compute this full-system method (and the ROM) into --out first")
    parser.add_argument("--quick", action="store_true", help="with --compute: two continuation steps")
    parser.add_argument("--harmonics", type=int, default=3, help="harmonics of --compute hb")
    args = parser.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if args.compute:
        result = compute(args.out, quick=args.quick, methods=tuple(args.compute), harmonics=args.harmonics)
        print("seconds:", {k: round(v, 1) for k, v in result["seconds"].items()})
    else:
        if args.rom is None:
            parser.error("--rom STUDY/RUN is needed unless --compute runs the ROM")
        result = figure(args.out, args.rom, hb=args.hb, shooting=args.shooting, dofs=shell().n)
    for path in result["figures"]:
        print(path)
