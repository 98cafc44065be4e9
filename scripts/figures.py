#!/usr/bin/python3
"""The paper's figures of one grt-kokkos run, as PNG files:

  <stem>_snapshot.png            solid fraction at one time with the interface drawn on it
  <stem>_interface_evolution.png interfaces of successive frames, offset in time (Fig. 2b/e)
  <stem>_interface_spectra.png   interface power spectra over time, maxima circled (Fig. 2c/f)
  <stem>_mean_k.png              <k>(t) of the solid fraction, sigma_k(t) in the inset (Fig. 3)

    scripts/figures.py run.h5 [--out-dir DIR] [--time 0.2] [--threshold 0.3]

The analysis comes from the file's /analysis group, or, if it has none, is computed from
/fields/solid_fraction with the definitions of docs/analysis.md (scripts/grt_analysis.py).
"""

import argparse
import pathlib

import matplotlib
import numpy as np

import grt_analysis
from grt_plots import (MEAN_K, MM, PER_MM, SIGMA_K, add_threshold_option, finish_inset, interface_line, plt, save,
                       solid_fraction_image)


def evenly_spaced_frames(count, wanted):
    """At most `wanted` frame indices spread evenly over [0, count), the last one included."""
    return np.unique(np.linspace(0, count - 1, min(wanted, count)).round().astype(int))


def time_colours(run, frames):
    norm = matplotlib.colors.Normalize(run.time_s[0], max(run.time_s[-1], run.time_s[0] + 1e-12))
    mappable = matplotlib.cm.ScalarMappable(norm=norm, cmap="viridis")
    return [mappable.to_rgba(run.time_s[f]) for f in frames], mappable


def title(run, what):
    return f"{what} — {pathlib.Path(run.path).name}, d = {run.grain_diameter_m * 1e6:.0f} µm"


def snapshot(run, time_s, path):
    frame = int(np.argmin(np.abs(run.time_s - time_s)))
    rho = run.solid_fraction(frame)
    aspect = run.height_m / run.width_m
    fig, ax = plt.subplots(figsize=(6.4, 4.9 * aspect + 1.0), constrained_layout=True)
    image = solid_fraction_image(ax, run, rho, max(0.6, rho.max()))
    interface_line(ax, run, frame)
    ax.set(xlabel="x (mm)", ylabel="y (mm)", title=f"t = {run.time_s[frame]:.3f} s")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    fig.colorbar(image, ax=ax, label="solid fraction ρ", shrink=0.8)
    fig.suptitle(title(run, "Solid fraction"), fontsize=9)
    save(fig, path)


def nice_length(upper):
    """The largest of 1, 2, 5 × 10^n not above `upper` (> 0)."""
    decade = 10.0 ** np.floor(np.log10(upper))
    return max(f * decade for f in (1.0, 2.0, 5.0) if f * decade <= upper)


def interface_evolution(run, path, count=30):
    frames = evenly_spaced_frames(len(run.time_s), count)
    deviation_m = run.interface_height_m[frames] - run.interface_height_m[frames].mean(axis=1, keepdims=True)
    spacing_s = np.diff(run.time_s[frames]).mean() if len(frames) > 1 else 1.0
    largest_m = max(np.abs(deviation_m).max(), 1e-12)
    seconds_per_m = 2.5 * spacing_s / largest_m  # the largest excursion spans 2.5 frame spacings
    colours, _ = time_colours(run, frames)
    x_mm = np.arange(run.nx) * run.dx_m * MM
    fig, ax = plt.subplots(figsize=(6.4, 6.0), constrained_layout=True)
    for colour, f, dev in zip(colours, frames, deviation_m):
        ax.plot(x_mm, run.time_s[f] + dev * seconds_per_m, color=colour, lw=1.0)
    bar_mm = nice_length(largest_m * MM)
    bar_s = bar_mm / MM * seconds_per_m
    x_bar = x_mm[-1] * 1.03
    ax.plot([x_bar, x_bar], [run.time_s[frames[0]], run.time_s[frames[0]] + bar_s], color="k", lw=2.5,
            clip_on=False)
    ax.annotate(f"{bar_mm:g} mm", (x_bar, run.time_s[frames[0]] + 0.5 * bar_s), xytext=(4, 0),
                textcoords="offset points", va="center", fontsize=8, annotation_clip=False)
    ax.set(xlabel="x (mm)", ylabel="t (s)", xlim=(x_mm[0], x_mm[-1]),
           title=title(run, "Interface evolution") + "\neach interface y(x) − mean drawn at its time, to the scale bar")
    ax.title.set_fontsize(9)
    save(fig, path)


def interface_spectra(run, path, count=15):
    # The paper transforms every second interface; we take at most `count` of them.
    every_second = np.arange(0, len(run.time_s), 2)
    frames = every_second[evenly_spaced_frames(len(every_second), count)]
    colours, mappable = time_colours(run, frames)
    k_mm = run.k_per_m * PER_MM
    fig, ax = plt.subplots(figsize=(6.4, 4.8), constrained_layout=True)
    highest_mm2 = 0.0
    for colour, f in zip(colours, frames):
        peak = run.interface_peak_k_per_m[f]
        if not np.isfinite(peak):
            continue  # a flat interface: no spectrum to draw
        power_mm2 = run.interface_spectrum[f] * MM * MM
        ax.plot(k_mm, power_mm2, color=colour, lw=1.0)
        highest_mm2 = max(highest_mm2, power_mm2.max())
        m = int(np.argmin(np.abs(run.k_per_m - peak)))
        ax.plot(k_mm[m], power_mm2[m], "o", mfc="none", mec=colour, ms=8, mew=1.5)
    ax.plot([], [], "o", mfc="none", mec="k", label="maximum")
    if highest_mm2 > 0:
        ax.set(xscale="log", yscale="log", ylim=(1e-7 * highest_mm2, 3 * highest_mm2))  # seven decades
    else:
        ax.text(0.5, 0.5, "every interface is flat: no structure", ha="center", transform=ax.transAxes)
    ax.set(xlabel="k (1/mm)", ylabel="interface power S(k) (mm²)", title=title(run, "Interface power spectra"))
    ax.title.set_fontsize(9)
    ax.legend(loc="lower left", fontsize=8)
    fig.colorbar(mappable, ax=ax, label="t (s)")
    save(fig, path)


def mean_k(run, path):
    fig, ax = plt.subplots(figsize=(6.4, 4.8), constrained_layout=True)
    ax.plot(run.time_s, run.mean_k_per_m * PER_MM, "-", color="tab:blue", lw=1.6,
            label=MEAN_K + r" of $\bar S(k)$ (all rows of ρ)")
    ax.plot(run.time_s, run.interface_peak_k_per_m * PER_MM, ".", color="0.5", ms=4,
            label="maximum of the interface spectrum")
    if not np.isfinite(run.mean_k_per_m).any():
        ax.text(0.5, 0.5, "ρ is flat in every frame: no structure", ha="center", transform=ax.transAxes)
    ax.set(xlabel="t (s)", ylabel=MEAN_K + " (1/mm)", ylim=(0, None), title=title(run, "Mean wave number"))
    ax.title.set_fontsize(9)
    ax.legend(loc="center right", bbox_to_anchor=(0.98, 0.42), fontsize=8)
    inset = ax.inset_axes([0.6, 0.6, 0.37, 0.35])
    inset.plot(run.time_s, run.sigma_k_per_m * PER_MM, color="tab:orange", lw=1.2)
    finish_inset(inset, SIGMA_K + " (1/mm)")
    save(fig, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", help="a grt-kokkos HDF5 output file")
    parser.add_argument("--out-dir", help="where the PNGs go (default: next to the run file)")
    parser.add_argument("--time", type=float, default=0.2, help="time of the snapshot, s (nearest frame)")
    add_threshold_option(parser)
    args = parser.parse_args()
    run = grt_analysis.Run(args.run, args.threshold)
    source = pathlib.Path(args.run)
    out_dir = pathlib.Path(args.out_dir) if args.out_dir else source.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    print(f"{source}: {len(run.time_s)} frames, {run.nx} × {run.ny} nodes, analysis {run.analysis_source}")
    for name, draw in (("snapshot", lambda p: snapshot(run, args.time, p)),
                       ("interface_evolution", lambda p: interface_evolution(run, p)),
                       ("interface_spectra", lambda p: interface_spectra(run, p)),
                       ("mean_k", lambda p: mean_k(run, p))):
        path = out_dir / f"{source.stem}_{name}.png"
        draw(path)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
