"""Paper Fig. lyapuv-ex2-chaos: the maximum Lyapunov exponent of the curved beam's strange attractor.

Curved beam (eq. system 2), O(3) reduced model on the 1:2 resonant SSM, eps = 0.01,
Omega = 39.4745. A chaotic and a quasi-periodic attractor coexist there (paper Sect. 4.3);
the start below, in the reduced model's Cartesian coordinates, lies in the basin of the
chaotic one. The running estimate of the maximum Lyapunov exponent (QR re-orthonormalisation
of the variational equations every 5 time units) is drawn against time after a transient;
the paper reports 0.0038.

Run ``python examples/fig_lyapuv_ex2_chaos.py --out figures``; ``--quick`` averages over
5000 instead of 20000 time units.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_dynamics import lyapunov_spectrum  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OMEGA = 39.4745
EPS = 0.01
# found by trying perturbations of the (unstable) fixed point; from the fixed point itself
# the reduced model settles on the coexisting limit cycle (exponent -> 0)
START = np.array([-0.1197, -0.1439, 0.1971, 0.4459])
TRANSIENT = 3000.0  # time units of eq. system 2


def main(out_dir, quick: bool = False) -> dict:
    """Write ``lyapuv_ex2_chaos.png``; return it with the running estimate and its final value."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(beam(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    lyap = lyapunov_spectrum(rom.cartesian, START, [OMEGA, EPS], t_total=5000.0 if quick else 20000.0,
                             t_transient=TRANSIENT, dt=5.0, rtol=1e-8, atol=1e-10)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(lyap.times, lyap.running[:, 0], color="b", label="SSM-based ROM")
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_ylim(-0.005, 0.02)
    ax.set_xlabel("time after the transient")
    ax.set_ylabel("maximum Lyapunov exponent")
    ax.set_title(rf"curved beam, $\Omega$ = {OMEGA}: final estimate {lyap.maximum:.2e}")
    ax.legend(fontsize=8)
    path = out / "lyapuv_ex2_chaos.png"
    save_figure(fig, path)
    return {"figures": [path], "lyapunov": lyap.maximum, "lyapunov_spread": lyap.spread(),
            "times": lyap.times, "running": lyap.running[:, 0]}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"maximum Lyapunov exponent {result['lyapunov']:.3e} (spread {result['lyapunov_spread']:.1e})")
