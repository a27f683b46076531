"""contcore_recipes: the paper's analyses as reusable recipes.

A recipe writes a set of runs into a :class:`contcore.Study` for a problem reduced on its
SSM (:func:`contcore_ssm.reduce`):

* :func:`frc_po` — forced response of periodic orbits: fixed points of the reduced model
  over ``Omega`` (SN, HB);
* :func:`frc_qo` — forced response of quasi-periodic orbits: limit cycles of the reduced
  model from an HB point until they collapse again (PD, SN, NS, Tinf of tori);
* :func:`pd_curves` / :func:`sn_curves` — PD and fold curves of tori in ``(Omega, eps)``;
* :func:`period_doubling_cascade` — period-2, period-4, ... tori from a PD label;
* :func:`large_period_cycles` + :func:`tinf_curve` — cycles of a fixed large period in
  ``(Omega, eps)`` (homoclinic bifurcations, critical ``eps``);
* :func:`isolas` — branches from ROM cycles found by simulation (isola or connected);
* :func:`attractors` — ROM attractor bifurcation diagram, ROM and stroboscopic sections;
* :func:`frc_po_full` — the full system's FRC-PO by forced collocation;
* :func:`validate` — full-system checks of a torus and of the FRC-PO bifurcations;
* :func:`add_orbit_amplitudes` / :func:`add_torus_amplitudes` — the ``||output||_inf``
  columns of the full system along a run;
* :func:`resumable` — a reduced model made in a script, its field carrying how to make it
  again (what every recipe function above applies to the model it is given).

Problem packages register them with their own defaults through
``contcore_register_recipes`` (see :mod:`contcore_recipes.registry`).
"""

from contcore_recipes.amplitudes import add_orbit_amplitudes, add_torus_amplitudes
from contcore_recipes.attractors import attractors, rom_attractors
from contcore_recipes.cascade import period_doubling_cascade
from contcore_recipes.curves import bifurcation_curves, level_crossings, pd_curves, sn_curves
from contcore_recipes.frc import frc_po, frc_qo
from contcore_recipes.full_system import frc_po_full
from contcore_recipes.homoclinic import frc_po_from_above, large_period_cycles, tinf_curve
from contcore_recipes.isolas import isolas, simulated_cycle
from contcore_recipes.rebuilders import resumable
from contcore_recipes.validation import validate

__all__ = [
    "add_orbit_amplitudes", "add_torus_amplitudes", "attractors", "bifurcation_curves", "frc_po",
    "frc_po_from_above", "frc_po_full", "frc_qo", "isolas", "large_period_cycles", "level_crossings",
    "pd_curves", "period_doubling_cascade", "resumable", "rom_attractors", "simulated_cycle", "sn_curves",
    "tinf_curve", "validate",
]
