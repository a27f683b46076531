"""Special-point codes shared by every plugin."""

from __future__ import annotations

from enum import Enum

from contcore.errors import ProblemSpecError


class PointType(str, Enum):
    """Codes of labelled points (COCO/AUTO vocabulary).

    EP end point or boundary, MX corrector failure, UZ user value, BP branch point,
    SN saddle-node (fold of equilibria or of cycles), HB Hopf, PD period doubling,
    NS Neimark-Sacker (torus), Tinf period passing a threshold (homoclinic approach),
    EX extremum of one parameter with respect to another along a curve.
    """

    EP = "EP"
    MX = "MX"
    UZ = "UZ"
    BP = "BP"
    SN = "SN"
    HB = "HB"
    PD = "PD"
    NS = "NS"
    Tinf = "Tinf"
    EX = "EX"

    def __str__(self) -> str:
        return self.value


_ALIASES = {"LP": "SN", "FP": "SN", "FOLD": "SN", "TR": "NS", "H": "HB", "HOPF": "HB", "BT": "BT"}


def point_type(code: str) -> str:
    """Normalise a user-given code (aliases LP, FP -> SN; TR -> NS) to its canonical string.

    Codes a plugin defines beyond :class:`PointType` (e.g. ``CP`` cusp) pass through unchanged
    if they are short upper-case identifiers.
    """
    if isinstance(code, PointType):
        return code.value
    if not isinstance(code, str) or not code:
        raise ProblemSpecError(f"special-point code {code!r} must be a non-empty string such as 'SN'")
    canonical = _ALIASES.get(code.upper(), code)
    for member in PointType:
        if canonical.upper() == member.value.upper():
            return member.value
    if not canonical.replace("_", "").isalnum():
        raise ProblemSpecError(f"special-point code {code!r} must be alphanumeric (e.g. 'SN', 'CP')")
    return canonical
