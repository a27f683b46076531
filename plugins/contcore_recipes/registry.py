"""Turning a problem's declared defaults into registered recipes.

``recipe_entries(defaults)`` returns the :class:`~contcore.registry.RecipeEntry` objects of
one problem that declares its :class:`contcore_model.ProblemDefaults` (hook
``contcore_problem_defaults``; :mod:`contcore_recipes.plugin` registers them): ``frc-po``, ``frc-qo``,
``pd-curves``, ``sn-curves``, ``cascade``, ``tinf``, ``isolas``, ``attractors``,
``frc-po-full`` and ``validate``.  Every recipe accepts ``settings``: the problem's
parameters (``eps=0.03``), ``order`` and ``gauge`` of the SSM, ``forcing_order`` of its forced part, ranges such as ``Omega=(0.7, 1.1)``,
``ntst``, ``workers``, and its own options listed in :data:`RECIPE_OPTIONS`; the recipes
that start from the FRC-QO also take ``qo_steps`` (its maximum number of steps).  Each returns
the names of the runs it wrote (the diagram of ``attractors`` is not a run:
``<study>/attractors/diagram.npz`` and ``.png``).
"""

from __future__ import annotations

import contextlib
import logging
from typing import Callable

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore.registry import RecipeEntry
from contcore.settings import Settings
from contcore.study import Study
from contcore_recipes.attractors import attractors
from contcore_recipes.cascade import CASCADE_SETTINGS, period_doubling_cascade
from contcore_recipes.concurrent_runs import executor_for
from contcore_recipes.curves import CURVE_SETTINGS, bifurcation_curves
from contcore_recipes.frc import QO_SETTINGS, frc_po, frc_qo
from contcore_recipes.full_system import FULL_SETTINGS, frc_po_full
from contcore_recipes.homoclinic import (FAMILY_SETTINGS, TINF_ADAPTATION, frc_po_from_above, large_period_cycles,
                                        tinf_curve)
from contcore_recipes.isolas import ISOLA_SETTINGS, isolas
from contcore_recipes.options import RECIPES, check_settings, describe, recipe_options
from contcore_recipes.rebuilders import full_field_spec, full_system_spec, rom_spec, with_rebuild
from contcore_recipes.validation import validate
from contcore_hb import frc_po_hb
from contcore_hb.frc import HB_SETTINGS
from contcore_model import ProblemDefaults
from contcore_ssm import reduce

log = logging.getLogger(__name__)


#: ``forcing_order``: order ``k`` of the forced terms ``eps q^k`` of the ROM (0: the paper's leading order)
RECIPE_KEYS = {"order", "forcing_order", "Omega", "ntst", "workers", "executor", "gauge"}  # used by sweeps and curves

#: Options of individual recipes (``--set name=value``), with what they mean; their types and
#: ranges are declared in :data:`contcore_recipes.options.RECIPES`.
RECIPE_OPTIONS = {name: {o.name: o.help for o in options} for name, options in RECIPES.items()}


def split_settings(defaults: ProblemDefaults, settings: dict, options=()):
    """``(problem parameters, order, Omega range, ntst)``; unknown names raise ProblemSpecError.

    ``options`` are further names the calling recipe accepts (read them with
    :func:`recipe_option`).
    """
    accepted = RECIPE_KEYS | set(options)
    unknown = set(settings) - set(defaults.parameters) - accepted
    if unknown:
        raise ProblemSpecError(
            f"unknown setting(s) {sorted(unknown)} for problem {defaults.problem!r}; it takes "
            f"{sorted(defaults.parameters)} and the recipe options {sorted(accepted)}"
        )
    params = {k: v for k, v in settings.items() if k in defaults.parameters}
    options = {k: v for k, v in settings.items() if k in RECIPE_KEYS}
    order = int(options.get("order", defaults.order))
    if order < 1:
        raise ProblemSpecError(f"SSM `order` must be >= 1, got {order}")
    omega = tuple(float(w) for w in options.get("Omega", defaults.omega_range))
    if len(omega) != 2:
        raise ProblemSpecError(f"`Omega` must be a range lo:hi, got {options['Omega']!r}")
    return params, order, omega, int(options.get("ntst", 60))


def recipe_option(settings: dict, name: str, default, cast=float):
    """``cast(settings[name])`` (or ``default``); a value that does not convert raises ProblemSpecError."""
    if name not in settings:
        return default
    value = settings[name]
    try:
        return tuple(cast(v) for v in value) if isinstance(value, tuple) else cast(value)
    except (TypeError, ValueError):
        raise ProblemSpecError(f"setting `{name}` = {value!r} is not a valid {cast.__name__}") from None


def _as_tuple(value):
    return value if isinstance(value, tuple) or value is None else (value,)


def _rom(defaults, params, order, settings):
    """The reduced model, its Cartesian field carrying its rebuild spec (``contcore resume``)."""
    system = defaults.build(**params)
    forcing_order = recipe_option(settings, "forcing_order", 0, int)
    gauge = str(settings.get("gauge", defaults.gauge))
    rom = reduce(system, master=defaults.master, order=order, resonance=defaults.resonance,
                 forcing_order=forcing_order, gauge=gauge)
    spec = rom_spec(defaults.problem, {**defaults.parameters, **params}, defaults.master, defaults.resonance,
                    order, gauge=gauge, forcing_order=forcing_order)
    return with_rebuild(rom, spec)


def _steps(settings, base: Settings) -> Settings:
    return attrs.evolve(base, max_steps=recipe_option(settings, "steps", base.max_steps, int))


def _frc(defaults, study, settings, name):
    """Reduction, FRC-PO and FRC-QO from HB1 (the runs most recipes start from)."""
    params, order, omega, ntst = split_settings(defaults, settings, set(RECIPE_OPTIONS[name]) | {"qo_steps"})
    rom = _rom(defaults, params, order, settings)
    frc_po(study, rom, omega, outputs=defaults.outputs)
    qo = attrs.evolve(QO_SETTINGS, max_steps=recipe_option(settings, "qo_steps", QO_SETTINGS.max_steps, int))
    frc_qo(study, rom, "frc_po", hb=0, ntst=ntst, settings=qo, outputs=defaults.outputs, uz=settings.get("uz"),
           stop=settings.get("stop"))
    return rom, omega


def run_frc_po(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """SSM reduction and the FRC of periodic orbits."""
    params, order, omega, _ = split_settings(defaults, settings, RECIPE_OPTIONS["frc-po"])
    rom = _rom(defaults, params, order, settings)
    frc_po(study, rom, omega, outputs=defaults.outputs, uz=settings.get("uz"), stop=settings.get("stop"))
    return ["frc_po"]


def run_frc_qo(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """SSM reduction, FRC-PO, and the FRC of quasi-periodic orbits from HB1."""
    _frc(defaults, study, settings, "frc-qo")
    return ["frc_po", "frc_qo"]


def _curves(kind, name, defaults, study, settings):
    rom, omega = _frc(defaults, study, settings, name)
    labels = _as_tuple(recipe_option(settings, "labels", None, int))
    eps_max = recipe_option(settings, "eps_max", 0.03)
    with _executor(settings) as executor:
        return ["frc_po", "frc_qo"] + bifurcation_curves(
            study, rom, "frc_qo", kind, labels=labels, omega_range=omega, eps_range=(1e-4, eps_max),
            settings=_steps(settings, CURVE_SETTINGS), outputs=defaults.outputs, executor=executor)


@contextlib.contextmanager
def _executor(settings):
    """The executor of the ``workers`` / ``executor`` options (``None``: serial), shut down after."""
    executor = executor_for(recipe_option(settings, "workers", 1, int),
                            recipe_option(settings, "executor", "process", str))
    try:
        yield executor
    finally:
        if executor is not None:
            executor.shutdown()


def run_pd_curves(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """FRC-PO, FRC-QO, and the PD curves of tori in (Omega, eps) from its PD labels."""
    return _curves("PD", "pd-curves", defaults, study, settings)


def run_sn_curves(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """FRC-PO, FRC-QO, and the fold curves of tori in (Omega, eps) from its SN labels."""
    return _curves("SN", "sn-curves", defaults, study, settings)


def run_cascade(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """FRC-PO, FRC-QO, and the period-doubling cascade from one of its PD labels."""
    rom, omega = _frc(defaults, study, settings, "cascade")
    pds = study.load("frc_qo").special("PD")
    if not pds and "label" not in settings:
        raise ProblemSpecError("cascade: the FRC-QO has no PD point; widen `Omega` or change `eps`")
    label = recipe_option(settings, "label", pds[0].label if pds else None, int)
    with _executor(settings) as executor:
        return ["frc_po", "frc_qo"] + period_doubling_cascade(
            study, rom, "frc_qo", label, depth=recipe_option(settings, "depth", 2, int), omega_range=omega,
            settings=_steps(settings, CASCADE_SETTINGS), outputs=defaults.outputs, executor=executor)


def run_tinf(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """FRC-PO from above, cycles from an HB point up to the fixed period, then the fixed-period family."""
    params, order, omega, ntst = split_settings(defaults, settings, RECIPE_OPTIONS["tinf"])
    rom = _rom(defaults, params, order, settings)
    po = frc_po_from_above(study, rom, omega, outputs=defaults.outputs)
    by_omega = sorted(range(len(po.special("HB"))), key=lambda i: po.special("HB")[i].params["Omega"])
    hb = recipe_option(settings, "hb", 0, int)
    if hb >= len(by_omega):
        raise ProblemSpecError(f"tinf: `hb` = {hb} but the FRC-PO has {len(by_omega)} HB points")
    period = recipe_option(settings, "period", 5000.0)
    approach = large_period_cycles(study, rom, "frc_po", hb=by_omega[hb], period=period, omega_range=omega,
                                   ntst=max(ntst, 80), adaptation=TINF_ADAPTATION, outputs=defaults.outputs)
    end = approach.special_points[-1]
    if not abs(end.params["T"] - period) <= 1e-6 * period:
        # no cycle of the family reaches the period (below the critical eps, or a family that
        # wanders without approaching a homoclinic orbit): that is the analysis's answer here
        log.warning("%s tinf: the cycles from HB%d end at T = %.6g, Omega = %.6g (%s) without reaching "
                    "T = %g: no homoclinic orbit is approached at eps = %g, so there is no fixed-period "
                    "family; raise `eps` (paper Sect. 3.3: eps = 0.03 for the two-dof system) or lower "
                    "`period`", defaults.problem, hb + 1, end.params["T"], end.params["Omega"],
                    approach.message, period, end.params["eps"])
        return ["frc_po", "tinf_approach"]
    tinf_curve(study, rom, "tinf_approach", eps_range=(1e-4, recipe_option(settings, "eps_max", 0.05)),
               omega_range=omega, settings=_steps(settings, FAMILY_SETTINGS), outputs=defaults.outputs,
               adaptation=TINF_ADAPTATION)
    return ["frc_po", "tinf_approach", "tinf"]


def _fixed_points_near(po, omega):
    """The FRC-PO fixed points at the sampled ``Omega`` nearest ``omega`` on each of its passes."""
    w = po.column("Omega")
    crossings = np.flatnonzero(np.diff(np.sign(w - omega)) != 0)
    return [po.solutions[k] for k in crossings]


def run_isolas(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """FRC-PO, FRC-QO, then branches from ROM cycles simulated at ``at`` (isola or connected)."""
    rom, omega = _frc(defaults, study, settings, "isolas")
    at = _as_tuple(recipe_option(settings, "at", defaults.at))
    po = study.load("frc_po")
    dim = rom.cartesian.dim
    names = ["frc_po", "frc_qo"]
    for i, w in enumerate(at):
        # the fixed points there, pushed off by 1 %: unstable ones spiral onto the attractors around them
        starts = [1.01 * u[:dim] for u in _fixed_points_near(po, w)] or [rom.initial_fixed_point(w)]
        with _executor(settings) as executor:
            reports = isolas(study, rom, [w], starts, reference="frc_qo", omega_range=omega, prefix=f"isola{i}",
                             settings=_steps(settings, ISOLA_SETTINGS), outputs=defaults.outputs,
                             t_transient=recipe_option(settings, "transient", 4000.0), executor=executor)
        for report in reports:
            log.info("%s from Omega = %g: closed %s, connects to frc_qo %s", report.run, report.omega,
                     report.closed, report.connects)
        names += [r.run for r in reports]
    return names


def run_attractors(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """FRC-PO over the problem's window, then the attractor diagram over ``Omega`` (npz + png).

    The chains start from the FRC-PO fixed points at the lower end of ``Omega``, pushed off
    by 1 % (unstable ones spiral onto the attractors around them).
    """
    params, order, omega, _ = split_settings(defaults, settings, RECIPE_OPTIONS["attractors"])
    rom = _rom(defaults, params, order, settings)
    po = frc_po(study, rom, defaults.omega_range, outputs=defaults.outputs)
    starts = [1.01 * u[: rom.cartesian.dim] for u in _fixed_points_near(po, omega[0])]
    if not starts:
        raise ProblemSpecError(
            f"attractors: Omega = {omega[0]} is outside the FRC-PO window {defaults.omega_range}; "
            "no fixed point to start from"
        )
    with _executor(settings) as executor:
        attractors(study, rom, omega, n_values=recipe_option(settings, "n_values", 41, int),
                   n_transient=recipe_option(settings, "transient", 3000.0),
                   n_record=recipe_option(settings, "record", 1500.0), initial_states=starts,
                   executor=executor, outputs=defaults.outputs)
    return ["frc_po"]


def _full_method(defaults: ProblemDefaults, settings: dict, params: dict) -> Callable:
    """``full(study, system, omega_range) -> runs``: ``method=hb`` (harmonic balance with
    ``harmonics`` harmonics, in the problem's own setting ``ProblemDefaults.full_hb`` where it
    has one) or the default, the problem's own method or forced collocation."""
    method = settings.get("method", "default")
    source = full_system_spec(defaults.problem, {**defaults.parameters, **params})
    steps = recipe_option(settings, "full_steps", None, int)
    if method == "hb" and defaults.full_hb is not None:
        harmonics = recipe_option(settings, "harmonics", None, int)
        return lambda study, system, omega: defaults.full_hb(study, system, omega, source=source,
                                                             harmonics=harmonics, max_steps=steps)
    if method == "hb":
        harmonics = recipe_option(settings, "harmonics", 7, int)
        hb = HB_SETTINGS if steps is None else attrs.evolve(HB_SETTINGS, max_steps=steps)
        return lambda study, system, omega: frc_po_hb(study, system, omega, harmonics=harmonics, source=source,
                                                      settings=hb)
    if method != "default":
        raise ProblemSpecError(f"setting `method` = {method!r} is not known; use method=hb or leave it out")
    if defaults.full_frc is not None:
        return lambda study, system, omega: defaults.full_frc(study, system, omega, source=source, max_steps=steps)
    ntst = recipe_option(settings, "ntst", 40, int)
    rebuild = full_field_spec(defaults.problem, {**defaults.parameters, **params})
    collocation = FULL_SETTINGS if steps is None else attrs.evolve(FULL_SETTINGS, max_steps=steps)
    return lambda study, system, omega: frc_po_full(study, system, omega, ntst=ntst, rebuild=rebuild,
                                                    settings=collocation)


def run_frc_po_full(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """The full system's periodic orbits over ``Omega``: forced collocation from both ends, the
    problem's own method (``ProblemDefaults.full_frc``, e.g. shooting for FE models), or
    harmonic balance (``method=hb``)."""
    params, _, omega, _ = split_settings(defaults, settings, RECIPE_OPTIONS["frc-po-full"])
    return _full_method(defaults, settings, params)(study, defaults.build(**params), omega)


def run_validate(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """FRC-PO, FRC-QO, full-system FRC-PO; torus and HB/NS, SN/SN checks written to validation.json."""
    rom, omega = _frc(defaults, study, settings, "validate")
    params = split_settings(defaults, settings, set(RECIPE_OPTIONS["validate"]) | {"qo_steps"})[0]
    full = _full_method(defaults, {k: v for k, v in settings.items() if k != "ntst"}, params)(
        study, rom.system, omega)
    index = recipe_option(settings, "index", None, int)
    validate(study, rom, qo_run="frc_qo", index=index, po_run="frc_po", full_runs=full,
             n_periods=recipe_option(settings, "periods", 200, int),
             n_transient=recipe_option(settings, "transient_periods", 20, int),
             integrator=recipe_option(settings, "integrator", defaults.integrator, str),
             steps_per_period=recipe_option(settings, "steps_per_period", 500, int))
    return ["frc_po", "frc_qo", *full]


_RECIPES = (
    ("frc-po", run_frc_po, "SSM reduction; periodic orbits over Omega (SN, HB)"),
    ("frc-qo", run_frc_qo, "FRC-PO, then quasi-periodic orbits (ROM cycles) from HB1 (PD, SN, NS)"),
    ("pd-curves", run_pd_curves, "FRC-QO, then PD curves of tori in (Omega, eps) from every PD label"),
    ("sn-curves", run_sn_curves, "FRC-QO, then fold curves of tori in (Omega, eps) from every SN label"),
    ("cascade", run_cascade, "FRC-QO, then period-2, period-4, ... tori from a PD label"),
    ("tinf", run_tinf, "cycles of a fixed large period in (Omega, eps): homoclinic curve, critical eps"),
    ("isolas", run_isolas, "branches from ROM cycles found by simulation: isolas or connected"),
    ("attractors", run_attractors, "ROM attractor bifurcation diagram over Omega (max Re z1, stroboscopic outputs)"),
    ("frc-po-full", run_frc_po_full,
     "full-system periodic orbits by forced collocation, shooting for FE models, or method=hb (NS ~ ROM HB)"),
    ("validate", run_validate, "full-system checks: simulated torus vs ROM Poincare curve, HB/NS and SN distances"),
)


def _check_default_at(defaults: ProblemDefaults, omega) -> None:
    """``isolas`` without ``at`` simulates at the problem's ``at``, which must lie in the window."""
    lo, hi = map(float, omega)
    if not defaults.at or not all(lo <= w <= hi for w in defaults.at):
        raise ProblemSpecError(
            f"{defaults.problem} isolas: setting `at` is required here: the problem's default at = "
            f"{defaults.at or 'none'} is not inside Omega = {lo:g}:{hi:g}; give the Omega value(s) to "
            f"simulate at (e.g. --set at={0.5 * (lo + hi):g})")


def recipe_entries(problem: ProblemDefaults) -> list:
    """The registered recipes of one problem; their settings are checked before any work.

    Each recipe starts from the problem's defaults for it (:meth:`ProblemDefaults.for_analysis`),
    which its ``--help`` shows."""
    def entry(name, fn, text):
        defaults = problem.for_analysis(name)
        # the analysis's own parameter values, unless the user sets them
        own = problem.per_analysis.get(name, {}).get("parameters", {})
        options = recipe_options(name, defaults.parameters, defaults.order, defaults.omega_range,
                                 ntst=40 if name == "frc-po-full" else None)

        def check(settings):
            checked = check_settings(options, settings, f"{defaults.problem} {name}")
            if name == "isolas" and "at" not in checked:
                _check_default_at(defaults, checked.get("Omega", defaults.omega_range))
            return checked

        return RecipeEntry(problem=defaults.problem, name=name, description=text, check=check,
                           help=describe(options),
                           run=lambda study, **settings: fn(defaults, study, **{**own, **check(settings)}))

    return [entry(name, fn, text) for name, fn, text in _RECIPES]
