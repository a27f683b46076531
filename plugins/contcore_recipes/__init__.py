"""contcore_recipes: the paper's analyses as reusable recipes.

A recipe writes a set of runs into a :class:`contcore.Study` for a problem reduced on its
SSM (:func:`contcore_ssm.reduce`):

* :func:`frc_po` — forced response of periodic orbits: fixed points of the reduced model
  over ``Omega`` (SN, HB);
* :func:`frc_qo` — forced response of quasi-periodic orbits: limit cycles of the reduced
  model from an HB point until they collapse again (PD, SN, NS, Tinf of tori);
* :func:`add_orbit_amplitudes` / :func:`add_torus_amplitudes` — the ``||output||_inf``
  columns of the full system along a run.

Problem packages register them with their own defaults through
``contcore_register_recipes`` (see :mod:`contcore_recipes.registry`).
"""

from contcore_recipes.amplitudes import add_orbit_amplitudes, add_torus_amplitudes
from contcore_recipes.frc import frc_po, frc_qo

__all__ = ["add_orbit_amplitudes", "add_torus_amplitudes", "frc_po", "frc_qo"]
