#!/usr/bin/python3
"""A movie of a grt-kokkos run: the solid fraction of every frame with the interface drawn on it
and the time written in, optionally the grains as disks coloured by their speed.

    scripts/movie.py run.h5 [-o run.mp4|run.gif] [--grains] [--fps N] [--every K] [--dpi D]

The output's extension chooses the format: MP4 through ffmpeg (Debian's ffmpeg, which
scripts/setup.sh installs), GIF through Pillow without it. Without -o: <run>.mp4 beside the run
if ffmpeg is installed, else <run>.gif. --every K draws every K-th frame (and the last one), for
a shorter movie. The interface comes from the file's /analysis where that was made at the frames'
times (grt-kokkos analyze), else it is computed from /fields/solid_fraction
(scripts/grt_analysis.py, docs/analysis.md). A progress bar goes to stderr while it renders.

Exit status 2, with one line naming the file, for a file that is not a grt-kokkos output, one
without frames, one without grains when --grains asks for them, or an output it cannot write.
"""

import argparse
import os
import pathlib
import sys

import h5py
import numpy as np
from matplotlib import animation
from matplotlib.collections import EllipseCollection

import grt_analysis
from grt_plots import MM, add_threshold_option, interface_line, plt, solid_fraction_image

PACKED = 0.6  # the grey scale's black: a settled packing's solid fraction (monolayer conversion)
CELL_WIDTH_IN = 3.0  # the cell's width in the picture; its labels and colour bars come beside


class MovieError(Exception):
    """Why there is no movie: one line naming the file."""


def check_run_file(path, grains):
    """Raises MovieError unless `path` is a grt-kokkos output with frames (and grains if asked)."""
    if not os.path.isfile(path):
        raise MovieError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError:
        raise MovieError(f"{path}: not an HDF5 file") from None
    with f:
        missing = [name for name in ("grid", "time", "fields/solid_fraction") if name not in f]
        if missing or "grain_diameter_m" not in f.attrs:
            absent = ", ".join("/" + name for name in missing) or "the root attribute grain_diameter_m"
            raise MovieError(f"{path}: not a grt-kokkos output (no {absent}; docs/output-format.md)")
        if f["time"].shape[0] == 0:
            raise MovieError(f"{path}: has no frames (/time is empty)")
        absent = [name for name in ("particles/position", "particles/velocity", "particles/diameter") if name not in f]
        if grains and absent:
            raise MovieError(f"{path}: has no grains to draw (no /{absent[0]}); leave out --grains")


def chosen_frames(count, every):
    """Frames 0, every, 2·every, ... of `count`, and the last one."""
    frames = list(range(0, count, every))
    if frames[-1] != count - 1:
        frames.append(count - 1)
    return frames


def writer_for(path, fps):
    suffix = pathlib.Path(path).suffix.lower()
    if suffix == ".gif":
        return animation.PillowWriter(fps=fps)
    if suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise MovieError(f"{path}: an MP4 needs ffmpeg, which is not installed (scripts/setup.sh installs it); "
                             "write a .gif instead")
        return animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    raise MovieError(f"{path}: the output must end in .mp4 or .gif")


def default_output(run_path):
    suffix = ".mp4" if animation.writers.is_available("ffmpeg") else ".gif"
    return str(pathlib.Path(run_path).with_suffix(suffix))


def even_figure_size(width_in, height_in, dpi):
    """The figure size nearest to the one asked for whose pixel counts are even (H.264 wants them so)."""
    return tuple(2 * max(1, round(inches * dpi / 2)) / dpi for inches in (width_in, height_in))


class Grains:
    """The grains of a run as disks on the axes, coloured by speed up to the 99th percentile of
    the drawn frames' speeds."""

    def __init__(self, ax, f, frames):
        self.position, self.velocity = f["particles/position"], f["particles/velocity"]
        diameter_mm = np.asarray(f["particles/diameter"][...], dtype=float) * MM
        top_speed_mm_s = max(np.percentile(self.speed_mm_s(frame), 99) for frame in frames)
        self.disks = EllipseCollection(diameter_mm, diameter_mm, np.zeros_like(diameter_mm), units="xy",
                                       offsets=self.position_mm(frames[0]), offset_transform=ax.transData,
                                       cmap="plasma", zorder=2)
        self.disks.set_clim(0.0, max(top_speed_mm_s, 1e-9))
        ax.add_collection(self.disks)

    def speed_mm_s(self, frame):
        return np.hypot(*np.asarray(self.velocity[frame], dtype=float).T) * MM

    def position_mm(self, frame):
        return np.asarray(self.position[frame], dtype=float) * MM

    def show(self, frame):
        self.disks.set_offsets(self.position_mm(frame))
        self.disks.set_array(self.speed_mm_s(frame))


def progress_bar(done, total, width=40):
    filled = width * done // total
    sys.stderr.write(f"\rrendering [{'#' * filled}{'.' * (width - filled)}] {done}/{total} frames")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def render(run, output, frames, fps, dpi, with_grains):
    writer = writer_for(output, fps)
    out_dir = pathlib.Path(output).resolve().parent
    if not out_dir.is_dir():
        raise MovieError(f"{output}: its directory {out_dir} does not exist")
    colour_bars = 2 if with_grains else 1
    width_in = CELL_WIDTH_IN + 0.75 + 0.95 * colour_bars
    size = even_figure_size(width_in, CELL_WIDTH_IN * run.height_m / run.width_m + 0.75, dpi)
    fig, ax = plt.subplots(figsize=size, dpi=dpi, constrained_layout=True)
    image = solid_fraction_image(ax, run, run.solid_fraction(frames[0]), PACKED)
    line = interface_line(ax, run, frames[0])
    line.set_zorder(3)
    clock = ax.text(0.03, 0.97, "", transform=ax.transAxes, va="top", fontsize=9, zorder=4,
                    bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.9))
    ax.set(xlabel="x (mm)", ylabel="y (mm)")
    ax.set_title(f"{pathlib.Path(run.path).name}, d = {run.grain_diameter_m * 1e6:.0f} µm", fontsize=8)
    fig.colorbar(image, ax=ax, label="solid fraction ρ", shrink=0.7)
    with h5py.File(run.path, "r") as f:
        grains = Grains(ax, f, frames) if with_grains else None
        if grains:
            fig.colorbar(grains.disks, ax=ax, label="grain speed (mm/s)", shrink=0.7)
        with writer.saving(fig, output, dpi):
            for done, frame in enumerate(frames, start=1):
                image.set_data(run.solid_fraction(frame))
                line.set_ydata(run.interface_height_m[frame] * MM)
                clock.set_text(f"t = {run.time_s[frame]:.3f} s")
                if grains:
                    grains.show(frame)
                writer.grab_frame()
                progress_bar(done, len(frames))
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", help="a grt-kokkos HDF5 output file")
    parser.add_argument("-o", "--output", help="the movie, .mp4 or .gif (default: <run>.mp4 with ffmpeg, else .gif)")
    parser.add_argument("--grains", action="store_true", help="draw the grains as disks, coloured by speed")
    parser.add_argument("--fps", type=int, default=10, help="frames per second of the movie (default 10)")
    parser.add_argument("--every", type=int, default=1, metavar="K", help="draw every K-th frame (default 1)")
    parser.add_argument("--dpi", type=int, default=100,
                        help="pixels per inch; the cell is drawn 3 inches wide (default 100)")
    add_threshold_option(parser)
    args = parser.parse_args()
    for name in ("fps", "every", "dpi"):
        if getattr(args, name) < 1:
            parser.error(f"--{name} must be at least 1")
    output = args.output or default_output(args.run)
    try:
        check_run_file(args.run, args.grains)
        run = grt_analysis.Run(args.run, args.threshold)
        frames = chosen_frames(len(run.time_s), args.every)
        render(run, output, frames, args.fps, args.dpi, args.grains)
    except MovieError as error:
        sys.stderr.write(f"movie.py: error: {error}\n")
        sys.exit(2)
    print(f"wrote {output}: {len(frames)} frames, t = {run.time_s[frames[0]]:.3f} to {run.time_s[frames[-1]]:.3f} s, "
          f"{os.path.getsize(output) / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
