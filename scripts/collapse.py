#!/usr/bin/python3
"""The data collapse of the paper's Fig. 4: d·<k>(t) of several runs of different grain
diameter d on one plot, <k>(t) itself in the inset. One PNG.

    scripts/collapse.py run_070um.h5 run_140um.h5 ... [-o collapse.png]

<k> comes from each file's /analysis group, or is computed from /fields/solid_fraction
(scripts/grt_analysis.py, docs/analysis.md); d from the root attribute grain_diameter_m.
"""

import argparse

import grt_analysis
from grt_plots import MEAN_K, PER_MM, add_threshold_option, finish_inset, plt, save


def collapse_axes(count):
    """The figure, its axes, the inset and one colour per size (smallest first) of a collapse."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8), constrained_layout=True)
    inset = ax.inset_axes([0.58, 0.56, 0.39, 0.4])
    colours = plt.cm.plasma([0.85 * i / max(count - 1, 1) for i in range(count)])
    return fig, ax, inset, colours


def size_label(grain_diameter_m):
    return f"d = {grain_diameter_m * 1e6:.0f} µm"


def finish_collapse(fig, ax, inset, path, title=r"Data collapse of $d\,\langle k\rangle$"):
    ax.set(xlabel="t (s)", ylabel=r"$d\,$" + MEAN_K, ylim=(0, None), title=title)
    ax.legend(loc="lower left", fontsize=8, title="grain diameter", title_fontsize=8)
    finish_inset(inset, MEAN_K + " (1/mm)")
    save(fig, path)


def collapse(runs, path):
    fig, ax, inset, colours = collapse_axes(len(runs))
    for colour, run in zip(colours, runs):
        ax.plot(run.time_s, run.grain_diameter_m * run.mean_k_per_m, color=colour, lw=1.4,
                label=size_label(run.grain_diameter_m))
        inset.plot(run.time_s, run.mean_k_per_m * PER_MM, color=colour, lw=1.0)
    finish_collapse(fig, ax, inset, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="grt-kokkos HDF5 output files of different grain diameters")
    parser.add_argument("-o", "--output", default="collapse.png", help="PNG to write (default: collapse.png)")
    add_threshold_option(parser)
    args = parser.parse_args()
    runs = sorted((grt_analysis.Run(p, args.threshold) for p in args.runs), key=lambda r: r.grain_diameter_m)
    collapse(runs, args.output)
    print(f"wrote {args.output} ({len(runs)} runs)")


if __name__ == "__main__":
    main()
