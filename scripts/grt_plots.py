"""Plotting pieces shared by figures.py and collapse.py: the Agg backend, units, labels."""

import matplotlib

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


def save(fig, path):
    fig.savefig(path, dpi=150)
    plt.close(fig)
