"""contcore_ep: equilibria of vector fields and their bifurcations.

``equilibrium_problem(field, x0, p0)`` builds the continuation problem; its stability test
reports SN (fold), HB (Hopf, with frequency) and BP (branch point) events.
``contcore_model.hopf_data(field, x, p)`` gives the frequency and eigenvector at a Hopf point;
``contcore.switching.switch_at_branch_point`` starts the crossing branch at a BP.
``fold_curve`` and ``hopf_curve`` continue SN and HB points in two parameters (CP, BT, GH, ZH,
HH; their points carry their normal-form coefficients, ``nf.<kind>.*``); ``hopf_curve_from_bt``
starts the Hopf curve at a BT point; ``contcore_ep.normal_forms`` gives cusp and
Bogdanov-Takens normal-form coefficients, ``contcore_ep.normal_forms_codim2`` the Bautin
(second Lyapunov coefficient), zero-Hopf and Hopf-Hopf ones.
"""

from contcore.lazy_exports import lazy_exports

_EXPORTS = {
    "hopf_curve_from_bt": "contcore_ep.hopf_curve",
    "equilibrium_problem": "contcore_ep.equilibrium",
    "equilibrium_state": "contcore_ep.equilibrium",
    "fold_curve": "contcore_ep.fold_curve",
    "hopf_curve": "contcore_ep.hopf_curve",
}

__all__ = ["equilibrium_problem", "equilibrium_state", "fold_curve", "hopf_curve", "hopf_curve_from_bt"]

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
