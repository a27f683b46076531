"""Two-parameter continuation of cycles: PD, fold-of-cycle and Neimark-Sacker curves, fixed-period families,
their codimension-two points, and the switches onto them from GH, ZH and HH points of equilibria.

Each constructor takes the vector field, a labelled point of a :mod:`contcore_po` run and the
two parameters, and returns a :class:`~contcore.curve_start.CurveStart` whose
``continuation(...)`` (or ``study_arguments()``) runs the curve with the right active
parameters, ``EX`` events for both parameters and the parent label.
"""

from contcore_po.codim2.fixed_period import fixed_period_family
from contcore_po.codim2.fold_curve import cycle_fold_curve
from contcore_po.codim2.from_equilibria import (lpc_curve_from_bautin, ns_curve_from_zero_hopf,
                                                ns_curves_from_hopf_hopf)
from contcore_po.codim2.ns_curve import ns_curve
from contcore_po.codim2.pd_curve import pd_curve

__all__ = ["cycle_fold_curve", "fixed_period_family", "lpc_curve_from_bautin", "ns_curve",
           "ns_curve_from_zero_hopf", "ns_curves_from_hopf_hopf", "pd_curve"]
