#!/usr/bin/python3
"""Does each size of a scale series collapse onto the others? From an ensemble summary, per size
(scene): over which times its mean d·<k>(t) lies within the band of the other sizes, and where it
lies above or below it. A Markdown table on stdout.

    scripts/collapse_report.py DIR/summary.h5 [--from 0.02] [--to 0.3] [--csv within.csv]

The band of the others at time t is the mean ± one standard deviation (n - 1) of d·<k>(t) over
every member, every seed, of the other sizes that ran to its end (pooled from each size's mean,
spread and seed count in /scenes): if d·<k> collapses, these are realisations of one curve, and
the band is their seed-to-seed spread. d is each scene's grains.diameter_m. The times are the
instants of the analysis cadence every size has (/scenes/<name>/time_s), limited to [--from, --to]. The table also gives the largest distance of the size's mean from the
others', in units of that band's standard deviation, and the standard error of its own mean
(its seeds' spread / sqrt(seeds)) relative to the band: with 3 seeds a mean lies outside a band
of the same spread 8 % of the time by chance alone (|mean of 3| > 1 std has p = 0.083).
"""

import argparse
import csv
import sys

import numpy as np

from ensemble_bands import read_scenes


class SizeCurve:
    """d·<k> of one size at the report's times: its mean and standard deviation over the seeds,
    and their number."""

    def __init__(self, scene, time_s):
        rows = np.searchsorted(scene.time_s, time_s)
        self.grain_diameter_m = scene.grain_diameter_m
        self.seeds = len(scene.seeds)
        self.mean = scene.grain_diameter_m * scene.mean_k_per_m[rows]
        self.std = scene.grain_diameter_m * scene.std_k_per_m[rows]


def read_sizes(path, start_s, end_s):
    """The sizes of the summary with a member that ran to its end, smallest first, at the
    instants of the analysis cadence that all of them have (/scenes/<name>/time_s) within
    [start_s, end_s]; and those instants."""
    scenes = read_scenes(path, "std")
    if len(scenes) < 2:
        raise SystemExit(f"{path}: fewer than two sizes have a member that ran to its end")
    time_s = scenes[0].time_s
    for s in scenes[1:]:
        time_s = np.intersect1d(time_s, s.time_s)
    time_s = time_s[(time_s >= start_s) & (time_s <= end_s)]
    if time_s.size == 0:
        raise SystemExit(f"no analysed time in [{start_s}, {end_s}] s")
    return [SizeCurve(s, time_s) for s in scenes], time_s


def pooled(sizes):
    """Mean and standard deviation (n - 1) of d·<k> over every member of `sizes`, from each size's
    mean, standard deviation and number of seeds."""
    n = sum(s.seeds for s in sizes)
    mean = sum(s.seeds * s.mean for s in sizes) / n
    squares = sum((s.seeds - 1) * s.std ** 2 + s.seeds * (s.mean - mean) ** 2 for s in sizes)
    return mean, np.sqrt(squares / (n - 1))


def intervals(time_s, flags):
    """The runs of consecutive times where flags is true, as (first, last) times."""
    runs, start = [], None
    for i, flag in enumerate(flags):
        if flag and start is None:
            start = i
        if start is not None and (not flag or i == len(flags) - 1):
            last = i if flag else i - 1
            runs.append((time_s[start], time_s[last]))
            start = None
    return runs


def describe(runs):
    return ", ".join(f"{a:.3f}–{b:.3f}" if b > a else f"{a:.3f}" for a, b in runs) or "never"


def report(sizes, time_s):
    """One row per size: d, seeds, share of times within, where above and below, largest distance."""
    rows = []
    for s in sizes:
        centre, spread = pooled([o for o in sizes if o is not s])
        distance = (s.mean - centre) / spread
        worst = int(np.argmax(np.abs(distance)))
        rows.append({
            "d_um": round(s.grain_diameter_m * 1e6),
            "seeds": s.seeds,
            "within_share": float(np.mean(np.abs(distance) <= 1.0)),
            "above": describe(intervals(time_s, distance > 1.0)),
            "below": describe(intervals(time_s, distance < -1.0)),
            "largest_distance": float(distance[worst]),
            "at_s": float(time_s[worst]),
            "own_error_over_band": float(np.median(s.std / np.sqrt(s.seeds) / spread)),
        })
    return rows


def markdown(rows, time_s):
    lines = [f"Times {time_s[0]:.3f}–{time_s[-1]:.3f} s ({len(time_s)} analysed frames).", "",
             "| d (µm) | seeds | within the others' band | above it (s) | below it (s) | largest distance (band std) "
             "| its own standard error / band std (median) |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['d_um']} | {r['seeds']} | {100 * r['within_share']:.0f} % | {r['above']} | {r['below']} | "
                     f"{r['largest_distance']:+.2f} at {r['at_s']:.3f} s | {r['own_error_over_band']:.2f} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("summary", help="summary.h5 of grt-kokkos ensemble")
    parser.add_argument("--from", dest="start_s", type=float, default=0.0, help="first time (s) to judge")
    parser.add_argument("--to", dest="end_s", type=float, default=np.inf, help="last time (s) to judge")
    parser.add_argument("--csv", help="also write the rows to this CSV file")
    args = parser.parse_args()
    sizes, time_s = read_sizes(args.summary, args.start_s, args.end_s)
    rows = report(sizes, time_s)
    print(markdown(rows, time_s))
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)


if __name__ == "__main__":
    sys.exit(main())
