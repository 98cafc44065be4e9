#!/usr/bin/python3
"""The paper's Fig. 4a from an ensemble: d·<k>(t) per size (scene) as the mean over its seeds with
the seed-to-seed spread as a band, <k>(t) the same way in the inset. One PNG.

    scripts/ensemble_bands.py DIR/summary.h5 [-o collapse-bands.png] [--band std|minmax]

Reads the summary `grt-kokkos ensemble` writes (docs/output-format.md, "The ensemble summary"):
per scene /scenes/<name>/mean_k_per_m_{mean,std,min,max} at its time_s, over the members that ran
to their end, and d = its attribute grain_diameter_m (the scene's grains.diameter_m). The band is
mean ± one standard deviation over the seeds (n - 1 in the denominator; absent for a single seed)
with --band std, the default, or the smallest to the largest seed's value with --band minmax. A
scene without a member that ran to its end is left out, and said so.
"""

import argparse
import os

import h5py
import numpy as np

from collapse import collapse_axes, finish_collapse, size_label
from grt_plots import PER_MM


class SceneBand:
    """One scene of the summary: d, times, mean <k>, its standard deviation over the seeds (0 for
    one seed) and the band's lower and upper edge (1/m)."""

    def __init__(self, name, group, band):
        self.name = name
        self.grain_diameter_m = float(group.attrs["grain_diameter_m"])
        self.seeds = [int(s) for s in group.attrs["seeds"]]
        self.time_s = group["time_s"][()]
        self.mean_k_per_m = group["mean_k_per_m_mean"][()]
        self.std_k_per_m = np.nan_to_num(group["mean_k_per_m_std"][()])  # one seed: no band
        if band == "std":
            self.low_k_per_m = self.mean_k_per_m - self.std_k_per_m
            self.high_k_per_m = self.mean_k_per_m + self.std_k_per_m
        else:
            self.low_k_per_m, self.high_k_per_m = group["mean_k_per_m_min"][()], group["mean_k_per_m_max"][()]


def read_scenes(path, band):
    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != "grt-kokkos ensemble summary":
            raise SystemExit(f"{path}: not a grt-kokkos ensemble summary")
        scenes = [SceneBand(str(n), f["scenes"][str(n)], band) for n in f.attrs["scene_names"]]
    for s in scenes:
        if s.time_s.size == 0:
            print(f"{s.name}: no member ran to its end; left out")
    return sorted((s for s in scenes if s.time_s.size > 0), key=lambda s: s.grain_diameter_m)


def draw(scenes, band, path):
    fig, ax, inset, colours = collapse_axes(len(scenes))
    for colour, s in zip(colours, scenes):
        d = s.grain_diameter_m
        label = f"{size_label(d)} ({len(s.seeds)} seed{'s' if len(s.seeds) != 1 else ''})"
        ax.fill_between(s.time_s, d * s.low_k_per_m, d * s.high_k_per_m, color=colour, alpha=0.25, lw=0)
        ax.plot(s.time_s, d * s.mean_k_per_m, color=colour, lw=1.4, label=label)
        inset.fill_between(s.time_s, s.low_k_per_m * PER_MM, s.high_k_per_m * PER_MM, color=colour, alpha=0.25, lw=0)
        inset.plot(s.time_s, s.mean_k_per_m * PER_MM, color=colour, lw=1.0)
    spread = "mean ± std over seeds" if band == "std" else "mean, min–max over seeds"
    finish_collapse(fig, ax, inset, path, title=r"Data collapse of $d\,\langle k\rangle$: " + spread)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("summary", help="summary.h5 of grt-kokkos ensemble")
    parser.add_argument("-o", "--output", help="PNG to write (default: collapse-bands.png beside the summary)")
    parser.add_argument("--band", choices=("std", "minmax"), default="std",
                        help="the band: mean ± standard deviation (default) or min to max over the seeds")
    args = parser.parse_args()
    output = args.output or os.path.join(os.path.dirname(args.summary), "collapse-bands.png")
    scenes = read_scenes(args.summary, args.band)
    if not scenes:
        raise SystemExit(f"{args.summary}: no scene has a member that ran to its end")
    draw(scenes, args.band, output)
    print(f"wrote {output} ({len(scenes)} sizes)")


if __name__ == "__main__":
    main()
