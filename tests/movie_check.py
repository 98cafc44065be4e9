"""scripts/movie.py as a user meets it: a GIF of a synthetic run (scripts/synthetic_run.py) with a
picture per frame that changes as the fingers grow, a progress bar on stderr, --every K; the grains
of a real run's output (the tiny_run fixture) drawn with --grains; an MP4 through ffmpeg where it
is installed, a clear refusal where it is not; and one line on stderr, exit status 2, naming the
file, for every file it cannot make a movie of.

    movie_check.py WORKDIR TINY_RUN_H5

Run with /usr/bin/python3 (numpy, h5py, matplotlib, Pillow) by ctest. Exit status 0 on success,
else 1 with a message.
"""

import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
from PIL import Image

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts")
MOVIE = os.path.join(SCRIPTS, "movie.py")
FRAMES = 7


def fail(message):
    sys.stderr.write(message + "\n")
    sys.exit(1)


def movie(*args):
    done = subprocess.run([sys.executable, MOVIE] + [str(a) for a in args], capture_output=True, text=True,
                          timeout=300)
    return done.returncode, done.stdout, done.stderr


def make_movie(*args):
    status, out, err = movie(*args)
    if status != 0:
        fail(f"movie.py {' '.join(map(str, args))}: exit status {status}:\n{out}{err}")
    return err


def gif_frames(path):
    """The frames of a GIF as RGB arrays."""
    with Image.open(path) as gif:
        frames = []
        for k in range(gif.n_frames):
            gif.seek(k)
            frames.append(np.asarray(gif.convert("RGB"), dtype=np.int16))
        return frames


def frames_of_run(path):
    with h5py.File(path, "r") as f:
        return f["time"].shape[0]


def check_gif_of_synthetic_run(work):
    run = os.path.join(work, "synthetic.h5")
    subprocess.run([sys.executable, os.path.join(SCRIPTS, "synthetic_run.py"), run, "--frames", str(FRAMES)],
                   check=True)
    gif = os.path.join(work, "synthetic.gif")
    progress = make_movie(run, "-o", gif, "--fps", 5)
    frames = gif_frames(gif)
    if len(frames) != FRAMES:
        fail(f"{gif}: {len(frames)} frames, expected one per frame of the run ({FRAMES})")
    changes = [np.abs(b - a).sum() for a, b in zip(frames, frames[1:])]
    if min(changes) == 0:
        fail(f"{gif}: frames {changes.index(0)} and {changes.index(0) + 1} are the same picture")
    if f"{FRAMES}/{FRAMES} frames" not in progress:
        fail(f"movie.py printed no progress bar on stderr that reaches {FRAMES}/{FRAMES}:\n{progress}")
    every = os.path.join(work, "every3.gif")
    make_movie(run, "-o", every, "--every", 3)
    shown = len(gif_frames(every))
    if shown != 3:  # frames 0, 3 and 6 of 7
        fail(f"{every}: --every 3 of {FRAMES} frames gave {shown} frames, expected 3 (0, 3, 6)")
    print(f"a GIF of {FRAMES} frames of a synthetic run, each picture different; --every 3 keeps 3")
    return run


def check_grains(work, tiny_run):
    """--grains draws the grains where the file has them: a copy of the run with every grain moved
    gives other pictures with --grains and the same pictures without."""
    os.makedirs(os.path.join(work, "moved"))
    moved = os.path.join(work, "moved", os.path.basename(tiny_run))  # the same name: the same title
    shutil.copyfile(tiny_run, moved)
    with h5py.File(moved, "a") as f:
        position = f["particles/position"]
        position[..., 0] = 0.5 * position[..., 0]  # every grain into the left half of the cell
    gifs = {}
    for run, name in ((tiny_run, "as-run"), (moved, "moved")):
        for grains in (True, False):
            gifs[run, grains] = os.path.join(work, f"{name}-{'grains' if grains else 'field'}.gif")
            make_movie(run, "-o", gifs[run, grains], *(["--grains"] if grains else []))
    expected = frames_of_run(tiny_run)
    frames = {key: gif_frames(path) for key, path in gifs.items()}
    if any(len(f) != expected for f in frames.values()):
        fail(f"the GIFs of {tiny_run} have {[len(f) for f in frames.values()]} frames, expected {expected} each")
    if not all(np.array_equal(a, b) for a, b in zip(frames[tiny_run, False], frames[moved, False])):
        fail("without --grains, moving the grains in the file changed the pictures")
    if any(np.array_equal(a, b) for a, b in zip(frames[tiny_run, True], frames[moved, True])):
        fail("with --grains, moving the grains in the file left a picture as it was")
    print(f"--grains draws the grains of the {expected} frames of a real run where the file has them")


def check_mp4(work, run):
    mp4 = os.path.join(work, "synthetic.mp4")
    status, out, err = movie(run, "-o", mp4)
    if shutil.which("ffmpeg") is None:
        if status != 2 or "ffmpeg" not in err or os.path.exists(mp4):
            fail(f"without ffmpeg, an MP4 should be refused with exit status 2 naming ffmpeg; got {status}:\n{err}")
        print("without ffmpeg installed, an MP4 is refused with a line naming it")
        return
    if status != 0:
        fail(f"movie.py {run} -o {mp4}: exit status {status}:\n{out}{err}")
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames,codec_name", "-of", "csv=p=0", mp4],
                           capture_output=True, text=True, check=True).stdout.strip()
    if probe != f"h264,{FRAMES}":
        fail(f"{mp4}: ffprobe says {probe!r}, expected h264 with {FRAMES} frames")
    print(f"an MP4 through ffmpeg: H.264, {FRAMES} frames")


def write_without_frames(path):
    with h5py.File(path, "w") as f:
        f.attrs["grain_diameter_m"] = 140e-6
        f["time"] = np.zeros(0)
        grid = f.create_group("grid")
        for name, value in (("nx", 5), ("ny", 4), ("dx_m", 3.5e-4), ("dy_m", 3.5e-4)):
            grid.attrs[name] = value
        f.create_dataset("fields/solid_fraction", shape=(0, 4, 5), maxshape=(None, 4, 5), dtype="f8")


def check_errors(work, synthetic):
    not_hdf5, other_hdf5 = os.path.join(work, "notes.h5"), os.path.join(work, "other.h5")
    open(not_hdf5, "w").write("not a run\n")
    with h5py.File(other_hdf5, "w") as f:
        f["data"] = np.arange(3)
    empty = os.path.join(work, "empty.h5")
    write_without_frames(empty)
    cases = [
        ([os.path.join(work, "missing.h5")], "missing.h5", "no such file"),
        ([not_hdf5], not_hdf5, "not an HDF5 file"),
        ([other_hdf5], other_hdf5, "not a grt-kokkos output"),
        ([empty], empty, "no frames"),
        ([synthetic, "--grains"], synthetic, "no grains"),
        ([synthetic, "-o", os.path.join(work, "movie.avi")], "movie.avi", ".mp4 or .gif"),
        ([synthetic, "-o", os.path.join(work, "no-such-dir", "m.gif")], "m.gif", "does not exist"),
    ]
    for args, named, what in cases:
        before = set(os.listdir(work))
        status, out, err = movie(*args)
        lines = err.strip().split("\n")
        if status != 2 or len(lines) != 1 or named not in lines[0] or what not in lines[0]:
            fail(f"movie.py {' '.join(args)}: expected exit status 2 and one line naming {named} ({what}); got "
                 f"{status}:\n{err}")
        if set(os.listdir(work)) != before:
            fail(f"movie.py {' '.join(args)} left {sorted(set(os.listdir(work)) - before)} behind")
    print(f"{len(cases)} files and outputs it cannot use: exit status 2, one line naming the file")


def main():
    work, tiny_run = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    synthetic = check_gif_of_synthetic_run(work)
    check_grains(work, tiny_run)
    check_mp4(work, synthetic)
    check_errors(work, synthetic)


if __name__ == "__main__":
    main()
