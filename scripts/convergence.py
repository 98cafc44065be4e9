#!/usr/bin/python3
"""Run time against error at the scene level (docs/validation.md): the built-in scene is run
from one saved packing with one numerical setting changed at a time, and each run is compared
with a tight reference run. Writes a CSV table and a PNG of CPU time against error.

    scripts/convergence.py --grt build/release/bin/grt-kokkos --out-dir /tmp/convergence

Every run uses one thread and is timed by its CPU time (scripts/grt_runs.py); runs already done
are not repeated, so an interrupted study resumes.

Measures, all from the grains of the output frames, so that every run is analysed alike:
- <k>(t) of rho smoothed from the grains onto the reference's grid (a run on another grid is
  not measured on its own grid, whose spacing would change <k> by itself), as the RMS over the
  frames of <k>/<k>_ref - 1 in two windows: before --chaos-s, while runs still follow the same
  fingers, and after it, when the instability has amplified every difference into other
  fingers and only the statistics can agree;
- the fall of the grains' centre of mass, RMS of fall/fall_ref - 1 over t >= --from-s: a bulk
  quantity the chaos does not scramble.
The default scene from another packing seed (against the default run) measures how far two
statistically equivalent runs differ: errors near it are noise, not error.
"""

import argparse
import csv
import os

import grt_analysis
import grt_runs
import h5py
import numpy as np
from grt_plots import plt, save
from matplotlib.ticker import LogLocator, NullFormatter, ScalarFormatter

REFERENCE = {
    "contacts.scheme": '"gauss_seidel"',
    "time.step_limit": '"fastest_grain"',
    "time.max_displacement_d": "0.05",
    "time.dt_max_s": "5e-5",
    "contacts.tolerance_d": "1e-6",
    "contacts.max_iterations": "1000",
    "pressure.tolerance": "1e-12",
    "contacts.overlap_slop_d": "0",
}

# (setting, the values tried); the default of each is among them, "default" marks it. A
# setting of several keys joins them with "+" and their values with ",": the alert distance
# must cover two grains each moving max_displacement_d towards each other.
SWEEPS = [
    ("time.max_displacement_d+contacts.alert_distance_d", ["0.4,0.8", "0.2,0.4", "0.1,0.2", "0.05,0.1"], "0.2,0.4"),
    ("time.step_limit", ['"closing_speed"', '"fastest_grain"'], '"closing_speed"'),
    ("time.dt_max_s", ["4e-4", "2e-4", "1e-4", "5e-5"], "1e-4"),
    ("contacts.tolerance_d", ["1e-3", "1e-4", "1e-5"], "1e-5"),
    ("contacts.max_iterations", ["20", "30", "40", "60", "100"], "30"),
    ("contacts.overlap_slop_d", ["0", "1e-3", "3e-3"], "1e-3"),
    ("contacts.scheme+contacts.max_iterations+contacts.relaxation",
     ['"apgd",30,1.0', '"gauss_seidel",50,1.0', '"gauss_seidel",40,1.0', '"gauss_seidel",50,1.6'], '"apgd",30,1.0'),
    ("pressure.tolerance", ["1e-3", "1e-5", "1e-8", "1e-11"], "1e-8"),
    ("gas.grid_spacing_d", ["4", "3", "2.5", "2", "1.5"], "2.5"),
]


def settings_of(setting, value):
    """The keys and values of one point of a sweep."""
    return dict(zip(setting.split("+"), value.split(",")))


def run_name(settings):
    if not settings:
        return "default"
    return "_".join(f"{key}={value}" for key, value in sorted(settings.items()))


def run(grt, packing, out_dir, name, settings):
    """Runs the built-in scene from `packing` with `settings`; returns (output path, CPU s)."""
    path = os.path.join(out_dir, name + ".h5")
    return path, grt_runs.timed_run([grt, "run", "--packing", packing] + grt_runs.settings_arguments(settings), path)


class Measures:
    """<k>(t) on a given grid and the centre-of-mass fall of one run, at its frames."""

    def __init__(self, path, grid=None):
        with h5py.File(path, "r") as f:
            g = f["grid"].attrs
            self.grid = grid or (int(g["nx"]), int(g["ny"]), float(g["dx_m"]), float(g["dy_m"]))
            mean_diameter_m = float(f.attrs["grain_diameter_m"])
            self.time_s = np.asarray(f["time"][...], dtype=float)
            diameter_m = f["particles/diameter"][...]
            positions = f["particles/position"]
            heights, self.mean_k = [], []
            for frame in range(self.time_s.size):
                xy = positions[frame]
                heights.append(float(np.mean(xy[:, 1])))
                rho = grt_analysis.solid_fraction_of_grains(xy, diameter_m, *self.grid, mean_diameter_m)
                self.mean_k.append(grt_analysis.mean_k_of_field(rho, self.grid[2])[0])
        self.fall_m = heights[0] - np.asarray(heights)
        self.mean_k = np.asarray(self.mean_k)


def solver_stats(path):
    """Steps, mean contact iterations per step and the largest overlap (in d̄) of one run."""
    with h5py.File(path, "r") as f:
        d = float(f.attrs["grain_diameter_m"])
        return dict(steps=int(f["stats/step"].shape[0]),
                    iterations_per_step=round(float(np.mean(f["stats/contact_iterations"][...])), 1),
                    max_overlap_d=round(float(np.max(f["stats/max_overlap_m"][...])) / d, 4))


def relative_rms(t, values, t_ref, reference, window):
    """RMS of values/reference - 1 over the reference's times in [window), values interpolated."""
    keep = (t_ref >= window[0]) & (t_ref < window[1])
    on_reference_times = np.interp(t_ref[keep], t, values)
    return float(np.sqrt(np.mean((on_reference_times / reference[keep] - 1.0) ** 2)))


def errors(run, reference, args):
    early, late, fall = (args.from_s, args.chaos_s), (args.chaos_s, np.inf), (args.from_s, np.inf)
    return dict(error_k_early=relative_rms(run.time_s, run.mean_k, reference.time_s, reference.mean_k, early),
                error_k_late=relative_rms(run.time_s, run.mean_k, reference.time_s, reference.mean_k, late),
                error_fall=relative_rms(run.time_s, run.fall_m, reference.time_s, reference.fall_m, fall))


def plot(rows, noise, path):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.4), constrained_layout=True, sharex=True)
    measures = [("error_k_early", r"$\langle k\rangle$ before the chaos"),
                ("error_k_late", r"$\langle k\rangle$ after it"), ("error_fall", "fall of the grains")]
    for ax, (measure, label) in zip(axes, measures):
        for setting in dict.fromkeys(r["setting"] for r in rows if r["setting"] not in ("reference", "seed")):
            mine = sorted((r for r in rows if r["setting"] == setting), key=lambda r: r["cpu_s"])
            ax.plot([r["cpu_s"] for r in mine], [max(r[measure], 1e-5) for r in mine], "o-", label=setting)
            for r in mine:
                ax.annotate(r["value"].replace(" (default)", "*"), (r["cpu_s"], max(r[measure], 1e-5)),
                            fontsize=6, xytext=(3, 3), textcoords="offset points")
        ax.axhline(noise[measure], color="grey", ls="--", lw=1, label="another packing seed")
        ax.set(xscale="log", yscale="log", xlabel="CPU time of the run, one thread (s)",
               ylabel="RMS relative error", title=label)
        # A study may span less than a decade of CPU time: label 1, 2, 5 × 10^k, plainly.
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())
    axes[0].legend(fontsize=7)
    fig.suptitle("Built-in scene against a tight reference (* = default)")
    save(fig, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grt", default="build/release/bin/grt-kokkos", help="the grt-kokkos program")
    parser.add_argument("--out-dir", required=True, help="where runs, table and plot go")
    parser.add_argument("--from-s", type=float, default=0.02, help="errors from this time on (s)")
    parser.add_argument("--chaos-s", type=float, default=0.08,
                        help="time after which runs follow different fingers (s; the built-in scene's)")
    parser.add_argument("--plot", default=None, help="PNG path (default: <out-dir>/convergence.png)")
    parser.add_argument("--only", nargs="+", default=None, metavar="SETTING",
                        help="run only these sweeps (their setting, e.g. contacts.max_iterations), with the reference, "
                             "the default and the other seed")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)

    packing = grt_runs.saved_packing(args.grt, {}, os.path.join(args.out_dir, "packing.h5"))

    cases = [("reference", "tight", dict(REFERENCE)), ("default", "default", {})]
    sweeps = [sweep for sweep in SWEEPS if args.only is None or sweep[0] in args.only]
    for setting, values, default in sweeps:
        cases += [(setting, value, settings_of(setting, value)) for value in values if value != default]
    results = {}
    for setting, value, settings in cases:
        name = "reference" if settings == REFERENCE else run_name(settings)
        results[(setting, value)] = run(args.grt, packing, args.out_dir, name, settings)

    reference = Measures(results[("reference", "tight")][0])
    rows = []
    for (setting, value), (path, cpu_s) in results.items():
        rows.append(dict(setting=setting, value=value, cpu_s=round(cpu_s, 1), **solver_stats(path),
                         **errors(Measures(path, reference.grid), reference, args)))
    # The default run stands in each sweep at the default value.
    default_row = next(r for r in rows if r["setting"] == "default")
    rows += [dict(default_row, setting=setting, value=default + " (default)") for setting, _, default in sweeps]
    rows = [r for r in rows if r["setting"] != "default"]
    rows.sort(key=lambda r: (r["setting"], r["cpu_s"]))

    seed_packing = grt_runs.saved_packing(args.grt, {"grains.seed": "2"}, os.path.join(args.out_dir, "packing-seed2.h5"))
    seed_path, seed_cpu_s = run(args.grt, seed_packing, args.out_dir, "seed2", {"grains.seed": "2"})
    noise = errors(Measures(seed_path, reference.grid), Measures(results[("default", "default")][0], reference.grid),
                   args)
    rows.append(dict(setting="seed", value="defaults, seed 2 against seed 1", cpu_s=round(seed_cpu_s, 1),
                     **solver_stats(seed_path), **noise))

    table = os.path.join(args.out_dir, "convergence.csv")
    with open(table, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    for r in rows:
        print(f"| {r['setting']} | {r['value']} | {r['cpu_s']} | {r['steps']} | {r['iterations_per_step']} "
              f"| {r['error_k_early']:.2g} | {r['error_k_late']:.2g} | {r['error_fall']:.2g} | {r['max_overlap_d']} |")
    plot(rows, noise, args.plot or os.path.join(args.out_dir, "convergence.png"))


if __name__ == "__main__":
    main()
