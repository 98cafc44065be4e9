"""Plotting pieces shared by figures.py, collapse.py and movie.py: the Agg backend, units, labels,
the solid fraction of a frame with its interface."""

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)

MM = 1e3  # metres to millimetres
PER_MM = 1e-3  # 1/m to 1/mm
MEAN_K = r"$\langle k\rangle$"
SIGMA_K = r"$\sigma_k$"


def add_threshold_option(parser):
    parser.add_argument("--threshold", type=float,
                        help="interface threshold when computing the analysis (default: the file's, else 0.3)")


def finish_inset(inset, ylabel):
    """Small labels on an inset of t (s) against `ylabel`, from zero up."""
    inset.set_xlabel("t (s)", fontsize=7)
    inset.set_ylabel(ylabel, fontsize=7)
    inset.set_ylim(0, None)
    inset.tick_params(labelsize=7)


def solid_fraction_image(ax, run, rho, vmax):
    """rho (ny, nx) of `run` (a grt_analysis.Run) on the cell in mm, white (0) to black (vmax),
    each node's value over its own cell."""
    half_dx, half_dy = 0.5 * run.dx_m * MM, 0.5 * run.dy_m * MM
    extent = (-half_dx, run.width_m * MM + half_dx, -half_dy, run.height_m * MM + half_dy)
    return ax.imshow(rho, origin="lower", extent=extent, cmap="gray_r", vmin=0.0, vmax=vmax, interpolation="nearest")


def interface_line(ax, run, frame):
    """The interface y(x) of a frame of `run`, in mm, over its solid fraction."""
    x_mm = np.arange(run.nx) * run.dx_m * MM
    return ax.plot(x_mm, run.interface_height_m[frame] * MM, color="tab:red", lw=1.4,
                   label=f"interface y(x), ρ = {run.threshold:g}")[0]


def save(fig, path):
    fig.savefig(path, dpi=150)
    plt.close(fig)
