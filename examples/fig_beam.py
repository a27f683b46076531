"""Paper Fig. beam: schematic of the pinned-pinned shallow curved beam and its first two modes.

Upper panel: the initial (imperfect) shape ``phi0(xi) = 4 a0 xi (1 - xi)`` (drawn to the scale
of its own rise: the beam is shallow in units of its radius of gyration, paper eq. overL),
the pinned supports at ``xi = 0, 1`` and the point load ``eps F cos(Omega tau)`` at
``xi = 0.25``.  Lower panel: the first two linear mode shapes ``eta(xi) = sum_j Phi_j(xi) v_j``,
with ``v`` the eigenvectors of the Galerkin stiffness ``K + H`` (``M = I``, five sine modes):
the lowest mode is the antisymmetric ``sin(2 pi xi)`` (it does not feel the curvature), the
second the symmetric mode stiffened by the curvature; ``a0 = 14.2365`` puts them in 1:2
resonance (paper: omega_1 = 39.4784, omega_2 = 78.9580).

Run ``python examples/fig_beam.py --out figures`` (under a second); ``--quick`` changes nothing.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import scipy.linalg  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_beam import BeamParameters, galerkin  # noqa: E402

N_XI = 401


def linear_modes(params: BeamParameters):
    """Undamped frequencies ``sqrt(eig(K + H))`` (ascending) and Galerkin eigenvectors (columns)."""
    stiffness = galerkin.linear_stiffness(params.n, params.kappa, params.a0)
    lam, vectors = scipy.linalg.eigh(stiffness)
    return np.sqrt(lam), vectors


def main(out_dir, quick: bool = False) -> dict:
    """Write ``beam.png``; return it with the two modal frequencies and the mode shapes drawn."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    params = BeamParameters()
    xi = np.linspace(0.0, 1.0, N_XI)
    omega, vectors = linear_modes(params)
    basis = galerkin.mode_shapes(params.n, xi)  # (n, N_XI)
    shapes = vectors[:, :2].T @ basis
    shapes /= np.max(np.abs(shapes), axis=1, keepdims=True)
    peak = shapes[np.arange(2), np.argmax(np.abs(shapes), axis=1)]
    shapes *= np.sign(peak)[:, None]  # largest deflection upwards

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6), gridspec_kw={"height_ratios": [1.2, 1]})
    rise = params.a0
    phi0 = 4.0 * params.a0 * xi * (1.0 - xi)
    top.plot(xi, phi0 / rise, "k", linewidth=2.5, label=r"$\varphi_0(\xi) = 4a_0\xi(1-\xi)$")
    top.plot([0.0, 1.0], [0.0, 0.0], ":", color="grey", linewidth=0.8)
    for x_support in (0.0, 1.0):  # pinned supports: triangles on hatched ground
        top.add_patch(plt.Polygon([[x_support, 0.0], [x_support - 0.035, -0.12], [x_support + 0.035, -0.12]],
                                  closed=True, facecolor="none", edgecolor="k"))
        top.plot([x_support - 0.06, x_support + 0.06], [-0.12, -0.12], "k")
        for h in np.linspace(x_support - 0.05, x_support + 0.05, 5):
            top.plot([h, h - 0.02], [-0.12, -0.17], "k", linewidth=0.7)
    xf = params.forcing_point
    yf = 4.0 * xf * (1.0 - xf)
    top.annotate("", xy=(xf, yf), xytext=(xf, yf + 0.45), arrowprops={"arrowstyle": "->", "linewidth": 1.5})
    top.text(xf + 0.02, yf + 0.3, r"$\epsilon \bar F \cos\Omega\tau$ at $\xi = 0.25$")
    top.annotate("", xy=(0.5, 1.0), xytext=(0.5, 0.0), arrowprops={"arrowstyle": "<->", "color": "grey"})
    top.text(0.52, 0.45, rf"$a_0 = {params.a0}$", color="grey")
    top.set_xlim(-0.1, 1.1)
    top.set_ylim(-0.25, 1.6)
    top.set_aspect("auto")
    top.set_xlabel(r"$\xi = x/L$")
    top.set_ylabel(r"$\varphi_0 / a_0$")
    top.legend(loc="upper right", fontsize=8)
    top.set_title("pinned-pinned shallow curved beam (shape scaled by its rise)")

    bottom.plot(xi, shapes[0], "b", label=rf"mode 1, $\omega_1$ = {omega[0]:.4f} (antisymmetric)")
    bottom.plot(xi, shapes[1], "r", label=rf"mode 2, $\omega_2$ = {omega[1]:.4f} (symmetric)")
    bottom.axhline(0.0, color="k", linewidth=0.6)
    bottom.axvline(xf, color="grey", linestyle=":", linewidth=0.8)
    bottom.set_xlabel(r"$\xi$")
    bottom.set_ylabel("normalised mode shape")
    bottom.set_ylim(-1.3, 1.6)
    bottom.legend(loc="upper right", fontsize=8)
    bottom.set_title(rf"$\omega_2/\omega_1$ = {omega[1] / omega[0]:.6f}, $n$ = {params.n} sine modes")
    path = out / "beam.png"
    save_figure(fig, path)
    return {"figures": [path], "omega": omega[:2].copy(), "xi": xi, "mode_shapes": shapes,
            "mode_vectors": vectors[:, :2].copy(), "a0": params.a0}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="no effect (the figure takes under a second)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print("omega_1, omega_2 =", ", ".join(f"{w:.6f}" for w in result["omega"]))
