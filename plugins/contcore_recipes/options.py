"""The options of every recipe, declared once: checked before any work, listed by ``run --help``.

A recipe's settings are the problem's parameters (``eps=0.03``, typed by their defaults),
the options every recipe takes (:data:`COMMON`: SSM ``order`` and ``gauge``, the ``Omega`` window,
``ntst``, ``workers``) and its own (:data:`RECIPES`).  :func:`check_settings` converts each
value (a ``--set`` string such as ``"0.7:1.1"`` or a Python value) to its declared type and
range and raises :class:`~contcore.errors.ProblemSpecError` with one line naming the option,
the value and what is allowed, before the recipe computes anything.
"""

from __future__ import annotations

import difflib
import math
import numbers
from typing import Any

from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore_model.problem_defaults import INTEGRATORS
from contcore_ssm.homological import GAUGES

#: What each kind of option accepts, in words (the ``allowed`` part of an error message).
KINDS = {
    "int": "an integer",
    "float": "a finite number",
    "range": "a range lo:hi of two finite numbers with lo < hi",
    "floats": "one finite number or several separated by ':' (a:b:c)",
    "ints": "one integer or several separated by ':' (4:7:9)",
    "bool": "true or false",
    "str": "a word",
    "event": "a parameter or output name and one or more values, NAME:v1:v2 (e.g. amp.x1:0.3)",
}


@frozen(kw_only=True)
class Option:
    """One ``--set name=value`` setting of a recipe.

    Parameters
    ----------
    name : str
        The setting's name.
    kind : str
        One of :data:`KINDS`.
    default : object
        Value used when the setting is absent (``None``: the recipe decides, see ``help``).
    help : str
        What it is, its unit, and what the default means.
    minimum, maximum : float or None
        Admissible range of the value (of every element, for ``floats``/``ints``/``range``),
        bounds included.
    required : bool
        The recipe cannot run without it.
    within : str or None
        Name of a ``range`` option every value must lie in (``at`` inside ``Omega``).
    choices : tuple of str
        The admissible words of a ``str`` option (empty: any word).
    group : str
        ``"parameter"`` (a problem parameter) or ``"option"`` (a recipe option).
    """

    name: str
    kind: str
    default: Any = None
    help: str = ""
    minimum: float | None = None
    maximum: float | None = None
    required: bool = False
    within: str | None = None
    choices: tuple = ()
    group: str = "option"

    def allowed(self) -> str:
        """``"an integer in [1, 15]"``: what the option accepts, in words."""
        if self.choices:
            return "one of " + ", ".join(self.choices)
        text = KINDS[self.kind]
        each = ", each" if self.kind in ("range", "floats", "ints") else ""
        if self.minimum is not None and self.maximum is not None:
            return f"{text}{each} in [{self.minimum:g}, {self.maximum:g}]"
        if self.minimum is not None:
            return f"{text}{each} >= {self.minimum:g}"
        if self.maximum is not None:
            return f"{text}{each} <= {self.maximum:g}"
        return text

    def convert(self, value):
        """``value`` (a string from the command line or a Python value) as this option's type.

        Raises :class:`ProblemSpecError`: "`order` = 'abc' is not allowed: order is an
        integer in [1, 15]".
        """
        try:
            if self.kind in ("int", "float"):
                out = _scalar(value, self.kind)
                self._check_range((out,))
            elif self.kind in ("range", "floats", "ints"):
                parts = _parts(value)
                out = tuple(_scalar(v, "int" if self.kind == "ints" else "float") for v in parts)
                if not out or (self.kind == "range" and (len(out) != 2 or not out[0] < out[1])):
                    raise ValueError
                self._check_range(out)
            elif self.kind == "bool":
                out = _boolean(value)
            elif self.kind == "event":
                out = _event(value)
            else:
                if not isinstance(value, str) or not value or (self.choices and value not in self.choices):
                    raise ValueError
                out = value
        except (TypeError, ValueError, OverflowError):
            raise ProblemSpecError(
                f"setting `{self.name}` = {value!r} is not allowed: {self.name} is {self.allowed()}"
            ) from None
        return out

    def _check_range(self, values) -> None:
        for v in values:
            if (self.minimum is not None and v < self.minimum) or (self.maximum is not None and v > self.maximum):
                raise ValueError

    def describe(self) -> str:
        """One ``--help`` line: name, what it accepts, default and meaning."""
        default = "required" if self.required else f"default {_show(self.default)}"
        return f"{self.name}: {self.help} ({self.allowed()}; {default})"


def _show(value) -> str:
    if value is None:
        return "see text"
    if isinstance(value, tuple):
        return ":".join(f"{v:g}" if isinstance(v, float) else str(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def _parts(value) -> tuple:
    if isinstance(value, str):
        return tuple(value.split(":"))
    if isinstance(value, (tuple, list)):
        return tuple(value)
    return (value,)


def _scalar(value, kind: str):
    """A finite float or an exact integer from a string or a number; ValueError otherwise."""
    if isinstance(value, str):
        text = value.strip()
        if kind == "int":
            return int(text)  # "1.5", "inf", "abc" raise ValueError
        out = float(text)
    elif isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError
    elif kind == "int":
        if isinstance(value, numbers.Integral):
            return int(value)
        if not (math.isfinite(value) and float(value).is_integer()):
            raise ValueError
        return int(value)
    else:
        out = float(value)
    if not math.isfinite(out):
        raise ValueError
    return out


def _event(value) -> dict:
    """``{name: (v1, ...)}`` of ``"name:v1:..."`` or of a ``{name: values}`` dict with one name."""
    if isinstance(value, dict):
        if len(value) != 1:
            raise ValueError
        (name, values), = value.items()
        parts = (name, *(values if isinstance(values, (tuple, list)) else (values,)))
    else:
        parts = _parts(value)
    name, values = parts[0], tuple(_scalar(v, "float") for v in parts[1:])
    if not isinstance(name, str) or not name or not values:
        raise ValueError
    return {name: values}


def _boolean(value) -> bool:
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.lower() in ("true", "false"):
        return value.lower() == "true"
    raise ValueError


#: Highest SSM order accepted: the number of expansion coefficients grows like order^4 for
#: a 4-D SSM and an O(15) reduction of the shell already takes hours.
MAX_ORDER = 15


def common_options(order: int, omega_range: tuple) -> tuple:
    """The options every recipe takes, with a problem's default ``order`` and ``Omega`` window."""
    return (
        Option(name="order", kind="int", default=order, minimum=1, maximum=MAX_ORDER,
               help="order of the SSM expansion"),
        Option(name="forcing_order", kind="int", default=0, minimum=0, maximum=MAX_ORDER - 1,
               help="order k of the forced terms eps q^k of the ROM (0: the paper's leading order; <= order - 1)"),
        Option(name="Omega", kind="range", default=tuple(omega_range), minimum=0.0,
               help="window of the forcing frequency Omega (rad per time unit of the problem)"),
        Option(name="ntst", kind="int", default=60, minimum=4, maximum=2000,
               help="mesh intervals of the collocation of limit cycles (tori)"),
        Option(name="workers", kind="int", default=1, minimum=1, maximum=1024,
               help="worker processes for a recipe's independent runs (curves from every label) "
                    "and sweeps; 1: one after the other in this process"),
        Option(name="executor", kind="str", default="process",
               help="executor of those workers: process (local process pool), dask (dask.distributed) "
                    "or serial; the stored study is the same for every choice"),
        Option(name="gauge", kind="str", default="ssmtool", choices=GAUGES,
               help="gauge of the SSM's resonant solves: ssmtool (the paper's) or normal-form (docs/ssm.md)"),
    )


#: maximum number of steps of an FRC-QO (``contcore_recipes.frc.QO_SETTINGS``)
QO_MAX_STEPS = 4000

_QO_STEPS = Option(name="qo_steps", kind="int", default=QO_MAX_STEPS, minimum=1,
                   help="maximum number of steps of the FRC-QO")
_METHOD = Option(name="method", kind="str",
                 help="full-system FRC-PO method: hb for harmonic balance (default: forced collocation, "
                      "or the problem's own method, e.g. shooting for the shell)")
_HARMONICS = Option(name="harmonics", kind="int", minimum=1, maximum=200,
                    help="harmonics of method=hb (default: the problem's own, e.g. 3 for the shell; else 7)")
_FULL_STEPS = Option(name="full_steps", kind="int", minimum=1,
                     help="maximum steps of each full-system FRC-PO run (default: that of its method)")
_STEPS = {n: Option(name="steps", kind="int", default=n, minimum=1, help="maximum steps per direction")
          for n in (400, 2000)}

_UZ = Option(name="uz", kind="event",
             help="user values labelled UZ on the FRC-PO (frc-qo: on the FRC-QO), of a parameter or of an output "
                  "such as amp.x1 (default: none)")
_STOP = Option(name="stop", kind="event",
               help="parameter values at which the FRC-PO (frc-qo: the FRC-QO) stops with a UZ, as AUTO's UZSTOP "
                    "(default: none)")

#: Each recipe's own options (beyond :func:`common_options` and the problem's parameters).
RECIPES = {
    "frc-po": (_UZ, _STOP),
    "frc-qo": (_QO_STEPS, _UZ, _STOP),
    "pd-curves": (
        Option(name="labels", kind="ints", minimum=1, help="PD labels of frc_qo to start from (default: all)"),
        Option(name="eps_max", kind="float", default=0.03, minimum=0.0, help="upper bound of eps"),
        _STEPS[400], _QO_STEPS),
    "sn-curves": (
        Option(name="labels", kind="ints", minimum=1, help="SN labels of frc_qo to start from (default: all)"),
        Option(name="eps_max", kind="float", default=0.03, minimum=0.0, help="upper bound of eps"),
        _STEPS[400], _QO_STEPS),
    "cascade": (
        Option(name="label", kind="int", minimum=1, help="PD label of frc_qo to start at (default: the first)"),
        Option(name="depth", kind="int", default=2, minimum=1, maximum=8, help="number of period doublings"),
        Option(name="steps", kind="int", default=400, minimum=1, help="maximum steps per branch"),
        _QO_STEPS),
    "tinf": (
        Option(name="period", kind="float", default=5000.0, minimum=0.0,
               help="fixed period of the large-period cycles (time units of the problem)"),
        Option(name="hb", kind="int", default=0, minimum=0, help="HB point of the FRC-PO (0 = lowest Omega)"),
        Option(name="eps_max", kind="float", default=0.05, minimum=0.0, help="upper bound of eps"),
        _STEPS[400]),
    "isolas": (
        Option(name="at", kind="floats", minimum=0.0, within="Omega",
               help="Omega value(s) where the reduced model is simulated (default: the problem's)"),
        Option(name="transient", kind="float", default=4000.0, minimum=0.0,
               help="simulated time of the reduced model discarded as transient"),
        _STEPS[2000], _QO_STEPS),
    "attractors": (
        Option(name="n_values", kind="int", default=41, minimum=2, maximum=100000,
               help="number of Omega values of the diagram"),
        Option(name="transient", kind="float", default=3000.0, minimum=0.0,
               help="simulated time of the reduced model discarded at each Omega"),
        Option(name="record", kind="float", default=1500.0, minimum=0.0,
               help="simulated time of the reduced model recorded at each Omega"),
    ),
    "frc-po-full": (_METHOD, _HARMONICS, _FULL_STEPS),
    "validate": (
        _METHOD, _HARMONICS, _FULL_STEPS,
        Option(name="index", kind="int", minimum=0,
               help="frc_qo point of the torus check (default: the largest stable torus)"),
        Option(name="periods", kind="int", default=200, minimum=1, help="simulated forcing periods"),
        Option(name="transient_periods", kind="int", default=20, minimum=0,
               help="forcing periods simulated and discarded before the torus check records"),
        Option(name="integrator", kind="str", choices=INTEGRATORS,
               help="full-system simulator of the torus check: dop853 (adaptive Runge-Kutta) or "
                    "newmark (average acceleration, fixed steps; default: the problem's, "
                    "newmark for the shell's FE model, else dop853)"),
        Option(name="steps_per_period", kind="int", default=500, minimum=8,
               help="steps per forcing period of integrator=newmark (second-order error)"),
        _QO_STEPS),
}


def parameter_options(parameters: dict) -> tuple:
    """The problem's parameters as options typed by their default values."""
    kinds = {bool: "bool", int: "int", float: "float", str: "str"}
    out = []
    for name, default in parameters.items():
        kind = kinds.get(type(default))
        if kind is not None:
            out.append(Option(name=name, kind=kind, default=default, help="problem parameter", group="parameter"))
    return tuple(out)


def recipe_options(recipe: str, parameters: dict, order: int, omega_range: tuple,
                   ntst: int | None = None) -> tuple:
    """Every option of ``recipe`` for a problem: its parameters, the common ones, the recipe's.

    ``ntst`` replaces the default mesh of the common options (``frc-po-full``: 40).
    """
    common = common_options(order, omega_range)
    if ntst is not None:
        common = tuple(Option(name=o.name, kind=o.kind, default=ntst, minimum=o.minimum, maximum=o.maximum,
                              help="mesh intervals of the full system's periodic orbits")
                       if o.name == "ntst" else o for o in common)
    return parameter_options(parameters) + common + RECIPES[recipe]


def check_settings(options: tuple, settings: dict, context: str) -> dict:
    """``settings`` converted by ``options``; unknown names and bad values raise ProblemSpecError.

    ``context`` (``"two-dof isolas"``) starts the messages.  Options that are absent keep
    their absence (the recipe applies the default); a missing required option is an error.
    """
    by_name = {o.name: o for o in options}
    unknown = sorted(set(settings) - set(by_name))
    if unknown:
        close = [m for u in unknown for m in difflib.get_close_matches(u, list(by_name), n=1, cutoff=0.6)]
        hint = f"did you mean {', '.join(repr(c) for c in close)}? " if close else ""
        raise ProblemSpecError(
            f"{context}: unknown setting(s) {unknown}; {hint}it takes {sorted(by_name)} (see `run ... --help`)"
        )
    try:
        out = {name: by_name[name].convert(value) for name, value in settings.items()}
    except ProblemSpecError as exc:
        raise ProblemSpecError(f"{context}: {exc}") from None
    for o in options:
        window = None if o.within is None else out.get(o.within, by_name[o.within].default)
        where = "" if window is None else f" inside {o.within} = {_show(window)}"
        if o.required and o.name not in out:
            example = "" if window is None else f" (e.g. --set {o.name}={_show(0.5 * (window[0] + window[1]))})"
            raise ProblemSpecError(f"{context}: setting `{o.name}` is required: {o.help}; "
                                   f"give {o.allowed()}{where}{example}")
        if window is not None and o.name in out:
            values = out[o.name] if isinstance(out[o.name], tuple) else (out[o.name],)
            outside = [v for v in values if not window[0] <= v <= window[1]]
            if outside:
                raise ProblemSpecError(f"{context}: setting `{o.name}` = {_show(tuple(outside))} lies outside "
                                       f"{o.within} = {_show(window)}; give values{where}")
    if "forcing_order" in out and "order" in by_name:
        order = out.get("order", by_name["order"].default)
        if out["forcing_order"] > order - 1:
            # the forced terms of order k meet the SSM coefficients of order k + 1 (contcore_ssm.forced_ssm)
            raise ProblemSpecError(f"{context}: setting `forcing_order` = {out['forcing_order']} must be at most "
                                   f"order - 1 = {order - 1}; raise `order` or lower `forcing_order`")
    return out


def describe(options: tuple) -> str:
    """The ``run PROBLEM RECIPE --help`` text: problem parameters, then recipe options."""
    params = [o for o in options if o.group == "parameter"]
    rest = [o for o in options if o.group != "parameter"]
    lines = ["problem parameters (--set name=value):"]
    lines += [f"  {o.name} = {_show(o.default)}" for o in params]
    lines.append("recipe options (--set name=value):")
    lines += [f"  {o.describe()}" for o in rest]
    return "\n".join(lines)
