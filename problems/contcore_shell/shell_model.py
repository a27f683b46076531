"""The shallow-shell problem of the paper (Sect. 5) as a :class:`MechanicalSystem`.

``M x'' + C x' + K x + T2(x, x) + T3(x, x, x) = eps f_ext cos(Omega t)`` on the 1320 free
DOFs of a 400-facet cylindrical panel (2 m x 1 m, rise 0.041 m, translations fixed at the two
short ends), ``f_ext`` a 100 N vertical point load at output 1, ``C`` Rayleigh damping with
damping ratio 0.001 in modes 1 and 2.  Outputs ``z_out1`` and ``z_out2`` are the vertical
displacements at the paper's ``(x, y) = (0.25 L, 0.5 H)`` and ``(0.5 L, 0.5 H)``.
"""

from __future__ import annotations

import attrs
import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_shell.fe_model import ShellFEModel, supported_translations
from contcore_shell.force_tensors import cubic_tensor, quadratic_tensor
from contcore_shell.mesh import cylindrical_panel
from contcore_shell.rayleigh_damping import rayleigh_coefficients
from contcore_shell.shell_section import ShellSection
from contcore_model.mechanical_system import HarmonicForcing, MechanicalSystem

# Output points as fractions of (width, length) in mesh axes (X across, Y along the arc).
OUTPUT_POINTS = {"z_out1": (0.5, 0.25), "z_out2": (0.5, 0.5)}
VERTICAL = 2


@frozen(kw_only=True)
class ShellParameters:
    """Shallow shell of the paper (Sect. 5; spec shell_fe.md, Sect. 1).

    Parameters
    ----------
    length : float
        ``L``, curved length between the supported ends [m].
    width : float
        ``H``, straight width [m].
    thickness : float
        ``h`` [m].
    rise : float
        ``w``, height of the mid-line above the supports [m]; 0.041 gives the 1:2 resonance
        (see :func:`contcore_shell.rise_tuning.tune_rise`).
    youngs_modulus, poisson_ratio, density : float
        ``E`` [Pa], ``nu``, ``rho`` [kg/m^3].
    n_width, n_length : int
        Mesh cells across the width and along the length (``2 n_width n_length`` facets).
    load : float
        Point load ``F`` at output ``z_out1``, global +Z [N].
    eps : float
        Forcing amplitude factor ``eps`` (load ``eps F cos(Omega t)``).
    damping_ratio : float
        Damping ratio of modes 1 and 2 of the Rayleigh fit.
    """

    length: float = 2.0
    width: float = 1.0
    thickness: float = 0.01
    rise: float = 0.041
    youngs_modulus: float = 70e9
    poisson_ratio: float = 0.33
    density: float = 2700.0
    n_width: int = 10
    n_length: int = 20
    load: float = 100.0
    eps: float = 0.03
    damping_ratio: float = 0.001

    def section(self) -> ShellSection:
        """The material and thickness as a :class:`ShellSection`."""
        return ShellSection(
            youngs_modulus=self.youngs_modulus,
            poisson_ratio=self.poisson_ratio,
            density=self.density,
            thickness=self.thickness,
        )


def shell_fe_model(params: ShellParameters) -> ShellFEModel:
    """Mesh, supports and assembled linear model of ``params`` (no tensors)."""
    mesh = cylindrical_panel(
        length=params.length, width=params.width, rise=params.rise,
        n_width=params.n_width, n_length=params.n_length,
    )
    return ShellFEModel.build(mesh, params.section(), supported_translations(mesh))


def output_indices(model: ShellFEModel, params: ShellParameters) -> dict[str, int]:
    """Free index of the vertical DOF of the node nearest (in plan) to each output point."""
    return {
        name: model.free_index(model.mesh.nearest_node(fx * params.width, fy * params.length), VERTICAL)
        for name, (fx, fy) in OUTPUT_POINTS.items()
    }


@frozen(kw_only=True, eq=False)
class ShellSystem(MechanicalSystem):
    """:class:`MechanicalSystem` whose nonlinear force is evaluated element by element.

    ``nonlinearity`` holds the assembled tensors ``(T2, T3)`` (for reduction methods);
    :meth:`internal_force` and :meth:`internal_force_jacobian` give the same force (to
    round-off) from the element formulas, which is much faster for time integration.

    Parameters
    ----------
    fe_model : ShellFEModel
        The assembled model the system was built from (mesh, DOF numbering, evaluator).
    """

    fe_model: ShellFEModel = field(default=None)

    def __attrs_post_init__(self):
        super().__attrs_post_init__()
        if not isinstance(self.fe_model, ShellFEModel) or self.fe_model.n != self.n:
            raise ProblemSpecError(
                f"ShellSystem: `fe_model` must be a ShellFEModel with n = {self.n} free DOFs"
            )
        self._check_tensors_match_elements()

    def _check_tensors_match_elements(self):
        """Refuse a ``nonlinearity`` that the element-level force would silently ignore."""
        x = 1e-3 * np.random.default_rng(0).standard_normal(self.n)
        element = self.fe_model.internal_force.force(x)
        tensor = MechanicalSystem.internal_force(self, x, np.zeros_like(x))
        mismatch = np.linalg.norm(tensor - element) / max(np.linalg.norm(element), np.finfo(float).tiny)
        if mismatch > 1e-10:
            raise ProblemSpecError(
                f"ShellSystem: `nonlinearity` differs from the element force of `fe_model` (relative "
                f"mismatch {mismatch:.2e}); build a plain MechanicalSystem for a modified nonlinearity"
            )

    def internal_force(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Nonlinear force ``f(x) = T2(x, x) + T3(x, x, x)`` [N]; ``x, v`` (n,) or (n, m); ``v`` unused."""
        if np.shape(v) != np.shape(x):
            raise ProblemSpecError(
                f"ShellSystem.internal_force: `v` has shape {np.shape(v)}, expected {np.shape(x)} like `x`"
            )
        return self.fe_model.internal_force.force(x)

    def internal_force_jacobian(self, x: np.ndarray, v: np.ndarray):
        """``(df/dx, df/dx')`` as sparse (n, n) matrices; the force does not depend on velocity."""
        return self.fe_model.internal_force.jacobian(x), sp.csr_array((self.n, self.n))

    def tangent_stiffness(self, x: np.ndarray) -> sp.csr_array:
        """``K + df/dx`` at ``x`` (n,) on a fixed sparse pattern [N/m]."""
        return self.fe_model.internal_force.tangent_stiffness(x)


def _with_overrides(params: ShellParameters | None, overrides: dict) -> ShellParameters:
    params = ShellParameters() if params is None else params
    if not isinstance(params, ShellParameters):
        raise ProblemSpecError(f"shell: `params` is {type(params).__name__}, expected ShellParameters or None")
    known = {a.name for a in attrs.fields(ShellParameters)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise ProblemSpecError(f"shell: unknown parameter(s) {unknown}; known are {sorted(known)}")
    return attrs.evolve(params, **overrides)


def shell(params: ShellParameters | None = None, **overrides) -> ShellSystem:
    """Build the paper's shallow shell (Sect. 5) as a :class:`ShellSystem`.

    Parameters
    ----------
    params : ShellParameters, optional
        Defaults to the paper's values.
    **overrides
        Fields of :class:`ShellParameters` to change (e.g. ``rise=0.1``, ``n_width=4``).

    Returns
    -------
    ShellSystem
        Sparse ``M, C, K``, nonlinearity ``(T2, T3)`` indexing displacements only, forcing
        ``load`` at ``z_out1`` with amplitude factor ``eps``, outputs ``z_out1``, ``z_out2``.
        ``parameters`` records the inputs and the Rayleigh coefficients ``alpha``, ``beta``
        and the frequencies ``omega_1``, ``omega_2`` they were fitted to.
    """
    params = _with_overrides(params, overrides)
    if not np.isfinite(params.load) or not np.isfinite(params.eps):
        raise ProblemSpecError(f"shell: `load` = {params.load!r} and `eps` = {params.eps!r} must be finite")
    model = shell_fe_model(params)
    omega, _ = model.natural_modes(2)
    alpha, beta = rayleigh_coefficients(omega[0], omega[1], params.damping_ratio)
    outputs = output_indices(model, params)
    load = np.zeros(model.n)
    load[outputs["z_out1"]] = params.load
    evaluator = model.internal_force
    return ShellSystem(
        M=model.mass,
        C=alpha * model.mass + beta * model.stiffness,
        K=model.stiffness,
        nonlinearity=(
            quadratic_tensor(evaluator.facets, evaluator.assembler),
            cubic_tensor(evaluator.facets, evaluator.assembler),
        ),
        forcing=HarmonicForcing(amplitude_cos=load),
        eps=params.eps,
        outputs=outputs,
        name="shell",
        parameters={
            **attrs.asdict(params),
            "alpha": alpha,
            "beta": beta,
            "omega_1": float(omega[0]),
            "omega_2": float(omega[1]),
        },
        fe_model=model,
    )
