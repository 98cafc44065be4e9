#!/usr/bin/python3
"""Run time against error at the scene level (docs/validation.md): the built-in scene is run
from one saved packing with one numerical setting changed at a time, and each run's <k>(t) is
compared with a tight reference run. Writes a CSV table and a PNG of CPU time against error.

    scripts/convergence.py --grt build/release/bin/grt-kokkos --out-dir /tmp/convergence

Every run uses one thread (OMP_NUM_THREADS=1) and is timed by the CPU time the process used,
which is the wall time of that run on one otherwise idle core, whatever else the machine does.
Runs whose output already exists are not repeated, so an interrupted study resumes.

Error of a run: the RMS over the analysed times t >= --from-s of <k>(t)/<k>_ref(t) - 1. The
fall of the packing (the mean interface height) is compared the same way, as a quantity that
the chaos of the instability does not scramble. A second reference with another packing seed
(at the defaults, against the default run) measures how far two statistically equivalent runs
differ: errors below that are noise.
"""

import argparse
import csv
import os

import grt_analysis
import grt_runs
import numpy as np
from grt_plots import plt, save

REFERENCE = {
    "time.max_displacement_d": "0.05",
    "contacts.tolerance": "1e-4",
    "contacts.max_iterations": "400",
    "pressure.tolerance": "1e-12",
}

# (setting, the values tried); the default of each is among them, "default" marks it.
SWEEPS = [
    ("time.max_displacement_d", ["0.4", "0.2", "0.1", "0.05"], "0.1"),
    ("contacts.tolerance", ["1e-2", "1e-3", "1e-4"], "1e-3"),
    ("contacts.max_iterations", ["10", "20", "50", "200"], "50"),
    ("pressure.tolerance", ["1e-3", "1e-5", "1e-8", "1e-11"], "1e-8"),
    ("gas.grid_spacing_d", ["4", "3", "2.5", "2"], "2.5"),
]


def run_name(settings):
    if not settings:
        return "default"
    return "_".join(f"{key.split('.')[-1]}={value}" for key, value in sorted(settings.items()))


def run(grt, packing, out_dir, name, settings):
    """Runs the built-in scene from `packing` with `settings`; returns (output path, CPU s)."""
    path = os.path.join(out_dir, name + ".h5")
    return path, grt_runs.timed_run([grt, "run", "--packing", packing] + grt_runs.settings_arguments(settings), path)


def series(path):
    """(t, <k>, mean interface height) at the run's analysis times."""
    r = grt_analysis.Run(path)
    return r.time_s, r.mean_k_per_m, r.interface_height_m.mean(axis=-1)


def relative_rms(t, values, t_ref, reference, from_s):
    """RMS of values/reference - 1 over the reference's times >= from_s, values interpolated."""
    keep = t_ref >= from_s
    on_reference_times = np.interp(t_ref[keep], t, values)
    return float(np.sqrt(np.mean((on_reference_times / reference[keep] - 1.0) ** 2)))


def plot(rows, noise, path):
    fig, ax = plt.subplots(figsize=(6.4, 4.8), constrained_layout=True)
    for setting in dict.fromkeys(r["setting"] for r in rows if r["setting"] not in ("reference", "seed")):
        mine = [r for r in rows if r["setting"] == setting]
        ax.plot([r["cpu_s"] for r in mine], [r["error_k"] for r in mine], "o-", label=setting)
        for r in mine:
            ax.annotate(r["value"], (r["cpu_s"], r["error_k"]), fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
    ax.axhline(noise, color="grey", ls="--", lw=1, label="another packing seed (noise)")
    ax.set(xscale="log", yscale="log", xlabel="CPU time of the run, one thread (s)",
           ylabel=r"RMS relative error of $\langle k\rangle(t)$",
           title="Built-in scene: run time against error")
    ax.legend(fontsize=7)
    save(fig, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grt", default="build/release/bin/grt-kokkos", help="the grt-kokkos program")
    parser.add_argument("--out-dir", required=True, help="where runs, table and plot go")
    parser.add_argument("--from-s", type=float, default=0.03, help="errors from this time on (s)")
    parser.add_argument("--plot", default=None, help="PNG path (default: <out-dir>/convergence.png)")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)

    packing = grt_runs.saved_packing(args.grt, {}, os.path.join(args.out_dir, "packing.h5"))

    cases = [("reference", "tight", dict(REFERENCE)), ("default", "default", {})]
    for setting, values, default in SWEEPS:
        cases += [(setting, value, {setting: value}) for value in values if value != default]
    results = {}
    for setting, value, settings in cases:
        name = "reference" if settings == REFERENCE else run_name(settings)
        results[(setting, value)] = run(args.grt, packing, args.out_dir, name, settings)

    t_ref, k_ref, h_ref = series(results[("reference", "tight")][0])
    rows = []
    for (setting, value), (path, cpu_s) in results.items():
        t, k, h = series(path)
        rows.append(dict(setting=setting, value=value, cpu_s=round(cpu_s, 1),
                         error_k=relative_rms(t, k, t_ref, k_ref, args.from_s),
                         error_height=relative_rms(t, h, t_ref, h_ref, args.from_s)))
    # The default's own row stands in each sweep at the default value.
    for setting, _, default in SWEEPS:
        d = next(r for r in rows if r["setting"] == "default")
        rows.append(dict(d, setting=setting, value=default + " (default)"))
    rows = [r for r in rows if r["setting"] != "default"]
    rows.sort(key=lambda r: (r["setting"], r["cpu_s"]))

    seed_path, seed_cpu_s = run(args.grt, grt_runs.saved_packing(args.grt, {"grains.seed": "2"}, os.path.join(args.out_dir, "packing-seed2.h5")), args.out_dir, "seed2", {"grains.seed": "2"})
    t_default, k_default, h_default = series(results[("default", "default")][0])
    t, k, h = series(seed_path)
    noise = relative_rms(t, k, t_default, k_default, args.from_s)
    rows.append(dict(setting="seed", value="defaults, seed 2 against seed 1", cpu_s=round(seed_cpu_s, 1),
                     error_k=noise, error_height=relative_rms(t, h, t_default, h_default, args.from_s)))

    table = os.path.join(args.out_dir, "convergence.csv")
    with open(table, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    for r in rows:
        print(f"| {r['setting']} | {r['value']} | {r['cpu_s']} | {r['error_k']:.3g} | {r['error_height']:.3g} |")
    plot(rows, noise, args.plot or os.path.join(args.out_dir, "convergence.png"))


if __name__ == "__main__":
    main()
