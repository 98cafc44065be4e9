#!/usr/bin/python3
"""The paper's scale series (Fig. 4a; docs/validation.md): the seven glass scenes of
scenes/scale-series/, d = 70…490 µm, run and analysed, then the d<k> collapse plotted.

    scripts/scale_series.py --grt build/release/bin/grt-kokkos --out-dir /tmp/scale [--shrink 4]
        [--narrow 1] [--sizes 70 140 ...]

The paper's size is 80 000 grains per run. Smaller versions keep the ratios that matter in
grain diameters:
  --shrink s divides every length by s and the grain count by s² (a cell s times smaller in d:
    the packing is thinner and lands on the floor sooner);
  --narrow w divides the width and the grain count by w and keeps the height (the packing falls
    as in the paper, with w times fewer fingers side by side).
Frames every 2 ms, the paper's camera. Runs already done are not repeated (scripts/grt_runs.py),
so several processes with different --sizes can share the work and a last one without --sizes
makes the table and the plot.
"""

import argparse
import glob
import os
import tomllib

import collapse
import grt_analysis
import grt_runs
import run_summary

SCENE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "scale-series")


def load_scene(scene_path):
    with open(scene_path, "rb") as f:
        return tomllib.load(f)


def reduced_settings(scene, shrink, narrow):
    return {
        "cell.width_m": f"{scene['cell']['width_m'] / (shrink * narrow):.6g}",
        "cell.height_m": f"{scene['cell']['height_m'] / shrink:.6g}",
        "grains.count": str(round(scene["grains"]["count"] / (shrink**2 * narrow))),
        "output.frame_interval_s": "0.002",
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grt", default="build/release/bin/grt-kokkos", help="the grt-kokkos program")
    parser.add_argument("--out-dir", required=True, help="where runs, table and plot go")
    parser.add_argument("--shrink", type=float, default=4.0, help="divide lengths by this, counts by its square")
    parser.add_argument("--narrow", type=float, default=1.0, help="divide the width and the count by this")
    parser.add_argument("--sizes", type=int, nargs="+", help="only these diameters (µm); no table or plot")
    parser.add_argument("--end-s", type=float, default=None, help="simulated time (default: the scenes' 0.3 s)")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)

    paths = []
    for scene_path in sorted(glob.glob(os.path.join(SCENE_DIR, "glass-*um.toml"))):
        scene = load_scene(scene_path)
        if args.sizes and round(scene["grains"]["diameter_m"] * 1e6) not in args.sizes:
            continue
        settings = reduced_settings(scene, args.shrink, args.narrow)
        if args.end_s is not None:
            settings["time.end_s"] = str(args.end_s)
        path = os.path.join(args.out_dir, os.path.basename(scene_path).replace(".toml", ".h5"))
        grt_runs.timed_run([args.grt, "run", scene_path] + grt_runs.settings_arguments(settings), path)
        paths.append(path)

    if args.sizes:
        return
    print(run_summary.markdown([run_summary.summary(p, [0.05, 0.1, 0.2, 0.3]) for p in paths]))
    collapse.collapse([grt_analysis.Run(p) for p in paths], os.path.join(args.out_dir, "collapse.png"))


if __name__ == "__main__":
    main()
