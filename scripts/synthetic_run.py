#!/usr/bin/python3
"""Writes a synthetic run file in grt-kokkos' HDF5 layout, to try figures.py and collapse.py
without a simulation: a packing (solid fraction 0.58 with node noise) above air, whose lower
front y(x, t) carries fingers whose wavelength grows with time (coarsening), falling as a
whole, with a dilute gap opening at the top. Lengths scale with the grain diameter d at a
fixed node count, as in the paper's scale series, so d<k> of several such files collapse.

    scripts/synthetic_run.py out.h5 [--diameter-um 140] [--frames 60] [--without-analysis]
"""

import argparse

import h5py
import numpy as np

import grt_analysis

PACKED = 0.58


def interface_m(x_m, t_s, d_m, mean_height_m, rng):
    """Fingers of wavelength 25 d at t = 0 growing to about 120 d, plus a little noise."""
    wavelength_m = d_m * (25.0 + 95.0 * (1.0 - np.exp(-t_s / 0.08)))
    amplitude_m = d_m * (2.0 + 60.0 * (1.0 - np.exp(-t_s / 0.05)))
    phase = 2.0 * np.pi * x_m / wavelength_m
    # Rounded bubble roofs between narrow fingers of grains that point down.
    fingers = amplitude_m * np.abs(np.sin(0.5 * phase)) ** 0.6
    return mean_height_m + fingers + 0.5 * d_m * rng.standard_normal(x_m.size)


def solid_fraction(x_m, y_m, front_m, top_m, dy_m, rng):
    """PACKED between front and top, a one-node linear edge at both, noise in the packing."""
    below_top = np.clip((top_m - y_m[:, None]) / dy_m + 0.5, 0.0, 1.0)
    above_front = np.clip((y_m[:, None] - front_m[None, :]) / dy_m + 0.5, 0.0, 1.0)
    rho = PACKED * below_top * above_front
    return np.clip(rho * (1.0 + 0.05 * rng.standard_normal(rho.shape)), 0.0, 0.64)


def write(path, d_m, frames, duration_s, with_analysis, seed):
    nx, ny = 161, 195  # the paper's scale series: 28 mm x 34 mm at d = 70 um, spacing 2.5 d
    dx_m = dy_m = 2.5 * d_m
    width_m, height_m = (nx - 1) * dx_m, (ny - 1) * dy_m
    x_m, y_m = np.arange(nx) * dx_m, np.arange(ny) * dy_m
    time_s = np.linspace(0.0, duration_s, frames)
    rng = np.random.default_rng(seed)
    rho = np.empty((frames, ny, nx))
    for f, t in enumerate(time_s):
        fall_m = 0.25 * height_m * t / duration_s
        front_m = interface_m(x_m, t, d_m, 0.4 * height_m - fall_m, rng)
        rho[f] = solid_fraction(x_m, y_m, front_m, height_m - 0.4 * fall_m, dy_m, rng)
    scene = (
        f'name = "synthetic coarsening, d = {d_m * 1e6:.0f} um"\n'
        f"[cell]\nwidth_m = {width_m!r}\nheight_m = {height_m!r}\n"
        f"[grains]\ndiameter_m = {d_m!r}\n[analysis]\ninterface_threshold = 0.3\n"
    )
    with h5py.File(path, "w") as h5:
        h5.attrs["scene"] = scene
        h5.attrs["grain_diameter_m"] = d_m
        h5["time"] = time_s
        grid = h5.create_group("grid")
        for name, value in (("nx", nx), ("ny", ny), ("dx_m", dx_m), ("dy_m", dy_m)):
            grid.attrs[name] = value
        h5.create_dataset("fields/solid_fraction", data=rho, compression="gzip", chunks=(1, ny, nx))
    if with_analysis:
        add_analysis(path)


def add_analysis(path):
    """Writes /analysis as grt-kokkos would, computed with the numpy definitions."""
    run = grt_analysis.Run(path)
    with h5py.File(path, "a") as h5:
        a = h5.create_group("analysis")
        a.attrs["interface_threshold"] = run.threshold
        a["time_s"] = run.time_s
        for name in ("interface_height_m", "interface_spectrum", "k_per_m", "mean_k_per_m", "sigma_k_per_m",
                     "interface_peak_k_per_m"):
            a[name] = getattr(run, name)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", help="HDF5 file to write")
    parser.add_argument("--diameter-um", type=float, default=140.0, help="grain diameter d (um)")
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--duration-s", type=float, default=0.3)
    parser.add_argument("--without-analysis", action="store_true", help="write no /analysis group")
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    write(args.output, args.diameter_um * 1e-6, args.frames, args.duration_s, not args.without_analysis, args.seed)


if __name__ == "__main__":
    main()
