"""Checks on the scalar parameters of a problem package, raising :class:`ProblemSpecError`.

A problem's parameters are a frozen attrs class; these validators make a bad value fail at
construction with a message that names the parameter, its value and the admissible range.
"""

from __future__ import annotations

import math
import numbers

import attrs

from contcore.errors import ProblemSpecError


def real_number(minimum: float | None = None, strict: bool = False, maximum: float | None = None):
    """An attrs validator: a finite real number in ``[minimum, maximum]``.

    Parameters
    ----------
    minimum : float or None
        Lower bound of the admissible values; ``None`` for no bound.
    strict : bool
        Exclude ``minimum`` itself.
    maximum : float or None
        Upper bound (included); ``None`` for no bound.
    """

    def check(instance, attribute, value):
        owner = type(instance).__name__
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
            raise ProblemSpecError(
                f"{owner}: `{attribute.name}` = {value!r} is not a finite real number; pass a float"
            )
        if minimum is not None and (value < minimum or (strict and value == minimum)):
            bound = ">" if strict else ">="
            raise ProblemSpecError(
                f"{owner}: `{attribute.name}` = {value!r} must be {bound} {minimum}; "
                "pass an admissible value"
            )
        if maximum is not None and value > maximum:
            raise ProblemSpecError(
                f"{owner}: `{attribute.name}` = {value!r} must be <= {maximum}; "
                "pass an admissible value"
            )

    return check


def integer(minimum: int):
    """An attrs validator: an integer (not a bool) ``>= minimum``."""

    def check(instance, attribute, value):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
            raise ProblemSpecError(
                f"{type(instance).__name__}: `{attribute.name}` = {value!r} must be an integer "
                f">= {minimum}"
            )

    return check


def with_overrides(params, cls, overrides: dict):
    """``params`` (an instance of ``cls``, or ``None`` for the defaults) with ``overrides`` applied.

    Raises :class:`ProblemSpecError` for an object of another type or an unknown parameter name.
    """
    if params is None:
        params = cls()
    elif not isinstance(params, cls):
        raise ProblemSpecError(
            f"`params` is a {type(params).__name__}, expected {cls.__name__} or None"
        )
    known = [a.name for a in attrs.fields(cls)]
    unknown = sorted(set(overrides) - set(known))
    if unknown:
        raise ProblemSpecError(
            f"unknown parameter(s) {unknown} for {cls.__name__}; known parameters: {known}"
        )
    return attrs.evolve(params, **overrides)


def described(params: dict) -> str:
    """``Omega=1.024507, eps=0.01``: parameter values to 7 significant digits for messages.

    Messages name where a run stopped; full float precision (``0.7000000000000002``) hides
    the value a reader is looking for, and the stored points keep every digit.
    """
    return ", ".join(f"{name}={float(value):.7g}" for name, value in params.items())

