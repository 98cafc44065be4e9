#!/usr/bin/python3
"""A markdown table of the paper's measures for grt-kokkos runs (docs/validation.md): the
fingers' onset time, <k> and sigma_k at a few times, d<k>, the run's steps and duration, and how
well the closed cell kept its gas.

    scripts/run_summary.py run_a.h5 run_b.h5 ... [--times 0.05 0.1 0.2 0.3]

Onset: the first frame at which the interface's RMS deviation from its mean height reaches one
node spacing of the grid (2.5 d by default), the smallest finger the solid fraction resolves.
"""

import argparse

import grt_analysis
import h5py
import numpy as np
from grt_plots import PER_MM


def value_at(time_s, values, t):
    """The value of the frame nearest to t, NaN if t is outside the run."""
    if t > time_s[-1] + 1e-9:
        return float("nan")
    return float(values[np.argmin(np.abs(time_s - t))])


def gas_content_drift(f, run):
    """The largest |G(t)/G(0) - 1| of the closed cell's gas content G = sum of (1 - rho) P A
    (DESIGN.md §1): from /stats/gas_content_Pa_m2, the solver's own value after every step, or
    else from the frames, with A the node's control area (halved on walls, quartered in
    corners); a frame's rho is smoothed after the step's move, one step ahead of its P, so that
    estimate carries an error of the order of one step's change, and says "(frames)"."""
    if "stats/gas_content_Pa_m2" in f:
        content = np.asarray(f["stats/gas_content_Pa_m2"][...], dtype=float)
        return f"{np.max(np.abs(content / content[0] - 1.0)):.1e}" if np.isfinite(content[0]) else "no gas"
    if "fields/pressure" not in f:
        return "no gas"
    area = grt_analysis.control_areas_m2(run.nx, run.ny, run.dx_m, run.dy_m)
    pressure, rho = f["fields/pressure"], f["fields/solid_fraction"]
    content = np.array([np.sum((1.0 - rho[t]) * pressure[t] * area) for t in range(pressure.shape[0])])
    return f"{np.max(np.abs(content / content[0] - 1.0)):.1e} (frames)"


def summary(path, times):
    run = grt_analysis.Run(path)
    with h5py.File(path, "r") as f:
        steps = int(f["stats/step"].shape[0]) if "stats/step" in f else 0
        drift = gas_content_drift(f, run)
    row = {
        "d (µm)": f"{run.grain_diameter_m * 1e6:.0f}",
        "cell (mm)": f"{run.width_m * 1e3:.1f} × {run.height_m * 1e3:.1f}",
        "t end (s)": f"{run.time_s[-1]:.3f}",
        "steps": str(steps),
        "onset (s)": f"{grt_analysis.onset_time_s(run.time_s, run.interface_height_m, run.dx_m):.3f}",
        "gas content drift": drift,
    }
    for t in times:
        k = value_at(run.time_s, run.mean_k_per_m, t)
        row[f"⟨k⟩ {t:g} s (1/mm)"] = f"{k * PER_MM:.3f}"
        row[f"σ_k {t:g} s (1/mm)"] = f"{value_at(run.time_s, run.sigma_k_per_m, t) * PER_MM:.3f}"
        row[f"d⟨k⟩ {t:g} s"] = f"{k * run.grain_diameter_m:.4f}"
    return row


def markdown(rows):
    header = list(rows[0])
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r[h] for h in header) + " |" for r in rows]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="grt-kokkos HDF5 output files")
    parser.add_argument("--times", type=float, nargs="+", default=[0.05, 0.1, 0.2, 0.3],
                        help="times at which <k> and sigma_k are reported (s)")
    args = parser.parse_args()
    print(markdown([summary(path, args.times) for path in args.runs]))


if __name__ == "__main__":
    main()
