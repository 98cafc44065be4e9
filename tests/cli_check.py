"""Checks of the grt-kokkos program as a user meets it: exit codes, early path checks, kills.

    cli_check.py usage  GRT_KOKKOS          every command-line usage error exits 2 with a message
    cli_check.py paths  GRT_KOKKOS          unwritable or existing paths fail before any work
    cli_check.py kills  GRT_KOKKOS          SIGKILL during the packing and during the run
    cli_check.py tiny-run GRT_KOKKOS DIR    writes DIR/run.h5 (+ .xmf) of a tiny scene for other checks

Run with /usr/bin/python3 (numpy, h5py) by ctest. Exit status 0 on success, else 1 with a message.
The "fails in under a second" checks allow 1 s for what takes ~0.2 s (no packing, no Kokkos
kernels: the paths are checked before either).
"""

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import h5py
import numpy as np

# A scene that settles 150 grains in a few seconds and runs 3 frames in about one.
TINY = ["--set", "cell.width_m=0.003", "--set", "cell.height_m=0.004", "--set", "grains.count=150", "--set",
        "time.end_s=0.004", "--set", "output.frame_interval_s=0.002"]
PHYSICS = ["fields/solid_fraction", "fields/pressure", "fields/grain_velocity", "particles/position",
           "particles/velocity", "particles/angular_velocity", "time", "step", "stats/dt_s",
           "stats/gas_content_Pa_m2"]


def fail(message):
    sys.stderr.write(message + "\n")
    sys.exit(1)


def run(program, args, cwd):
    start = time.monotonic()
    done = subprocess.run([program] + args, cwd=cwd, capture_output=True, text=True, timeout=600)
    return done.returncode, done.stderr + done.stdout, time.monotonic() - start


def check_usage(program):
    with tempfile.TemporaryDirectory() as d:
        open(os.path.join(d, "scene.toml"), "w").write("")
        open(os.path.join(d, "x.ckpt"), "w").write("")
        usage_errors = [
            (["run", "scene.toml", "--restart", "x.ckpt"], "excludes"),  # CLI11 exits 108 for this one
            (["run", "--packing", "x.ckpt", "--restart", "x.ckpt"], "excludes"),
            (["run", "--no-such-option"], "--no-such-option"),
            (["run", "missing.toml"], "missing.toml"),
            (["run", "--set"], "--set"),
            (["analyze"], "output"),
            (["no-such-command"], "subcommand"),
            ([], "subcommand"),
        ]
        for args, named in usage_errors:
            status, output, _ = run(program, args, d)
            if status != 2 or named not in output:
                fail("grt-kokkos %s: exit status %d (expected 2) and a message naming %r, got:\n%s" %
                     (" ".join(args), status, named, output))
        for args in (["--help"], ["run", "--help"], ["--version"]):
            status, output, _ = run(program, args, d)
            if status != 0:
                fail("grt-kokkos %s: exit status %d, expected 0:\n%s" % (" ".join(args), status, output))
    print("usage errors exit 2 with a message; --help and --version exit 0")


def expect_early_failure(program, args, cwd, named):
    status, output, seconds = run(program, args, cwd)
    if status != 2 or named not in output or seconds >= 1.0 or "packing:" in output:
        fail("grt-kokkos %s: expected exit status 2 within 1 s before any packing, naming %s; got %d after %.2f s:\n%s"
             % (" ".join(args), named, status, seconds, output))
    return seconds


def check_paths(program):
    with tempfile.TemporaryDirectory() as d:
        slowest = 0.0
        slowest = max(slowest, expect_early_failure(program, ["run", "-o", "/nonexistent-dir/out.h5"], d,
                                                    "/nonexistent-dir/out.h5"))
        # A directory that exists but takes no new file, even for root.
        slowest = max(slowest, expect_early_failure(program, ["run", "-o", "/proc/out.h5"], d, "/proc/out.h5"))
        os.mkdir(os.path.join(d, "out.ckpt"))  # the checkpoint path of out.h5 cannot be a file
        slowest = max(slowest, expect_early_failure(program, ["run", "-o", "out.h5", "--force"], d, "out.ckpt"))
        os.rmdir(os.path.join(d, "out.ckpt"))
        slowest = max(slowest, expect_early_failure(program, ["run", "-o", "out.h5", "--save-packing",
                                                              "/nonexistent-dir/p.ckpt"], d, "/nonexistent-dir/p.ckpt"))
        for existing in ("out.h5", "out.xmf", "out.ckpt", "out-packing.ckpt"):
            path = os.path.join(d, existing)
            open(path, "w").write("the user's file")
            slowest = max(slowest, expect_early_failure(program, ["run", "-o", "out.h5"], d, existing))
            if open(path).read() != "the user's file":
                fail("%s was changed although --force was not given" % existing)
            os.remove(path)
        open(os.path.join(d, "p.ckpt"), "w").write("the user's file")
        slowest = max(slowest, expect_early_failure(program, ["run", "-o", "out.h5", "--save-packing", "p.ckpt"], d,
                                                    "p.ckpt"))
        left = sorted(set(os.listdir(d)) - {"p.ckpt"})
        if left:
            fail("the refused runs left files behind: %s" % left)
    print("unwritable and existing paths fail with exit status 2 before any packing, the slowest in %.2f s" % slowest)


class Child:
    """grt-kokkos in the background, its stderr collected line by line."""

    def __init__(self, program, args, cwd):
        self.process = subprocess.Popen([program] + args, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                        text=True)
        self.lines = []
        self.reader = threading.Thread(target=lambda: self.lines.extend(iter(self.process.stderr.readline, "")))
        self.reader.start()

    def wait_for(self, text, timeout_s=300):
        deadline = time.monotonic() + timeout_s
        while not any(text in line for line in list(self.lines)):
            if self.process.poll() is not None or time.monotonic() > deadline:
                fail("grt-kokkos never printed %r:\n%s" % (text, "".join(self.lines)))
            time.sleep(0.02)

    def kill(self):
        if self.process.poll() is not None:
            fail("grt-kokkos ended before it could be killed:\n%s" % "".join(self.lines))
        self.process.send_signal(signal.SIGKILL)
        self.process.wait()
        self.reader.join()


def frames_in(path):
    """Frames of an output file that another process may be writing, 0 while it cannot be read yet."""
    try:
        with h5py.File(path, "r") as f:
            return f["time"].shape[0]
    except (OSError, KeyError):
        return 0


def same_physics(a, b):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        for name in PHYSICS:
            if not np.array_equal(fa[name][()], fb[name][()], equal_nan=True):
                fail("%s differs between %s and %s" % (name, a, b))


def check_kills(program):
    # Five quenches (~1 s) after landing instead of one, so that a kill lands inside the quenching.
    scene = TINY + ["--set", "packing.settled_kinetic_energy_mgd=0.002"]
    with tempfile.TemporaryDirectory() as d:
        os.mkdir(os.path.join(d, "reference"))
        status, output, _ = run(program, ["run"] + scene + ["-o", "reference/run.h5"], d)
        if status != 0:
            fail("the reference run failed:\n%s" % output)

        # Killed while settling, once landed: the settling state at the start of a quench is saved.
        child = Child(program, ["run"] + scene + ["-o", "run.h5"], d)
        child.wait_for("packing: landed")
        child.kill()
        if any("packing: settled" in line for line in child.lines):
            fail("the packing had settled before the kill; the test needs a longer quenching")
        if sorted(os.listdir(d)) != ["reference", "run-packing.ckpt"]:
            fail("a run killed while quenching left %s (docs/output-format.md: run-packing.ckpt)" % os.listdir(d))

        # The rerun resumes that settling; killed while running, it leaves the settled packing and
        # the output with the frames flushed so far.
        child = Child(program, ["run"] + scene + ["-o", "run.h5"], d)
        child.wait_for("packing: saved to run-packing.ckpt")
        if not any("packing: resuming the settling saved in run-packing.ckpt" in line for line in child.lines):
            fail("the rerun did not resume the saved settling:\n%s" % "".join(child.lines))
        deadline = time.monotonic() + 300
        while frames_in(os.path.join(d, "run.h5")) < 1 or not os.path.exists(os.path.join(d, "run.xmf")):
            if time.monotonic() > deadline:
                fail("no frame was written:\n%s" % "".join(child.lines))
            time.sleep(0.01)
        child.kill()
        left = sorted(os.listdir(d))
        if not {"run.h5", "run.xmf", "run-packing.ckpt"} <= set(left) or any(n.endswith((".tmp", ".probe"))
                                                                               for n in left):
            fail("a run killed while running left %s (docs: run.h5, run.xmf, run-packing.ckpt, maybe run.ckpt)" % left)

        # The third run reuses the settled packing; resumed settling and reused packing give the
        # uninterrupted run's results bit for bit.
        status, output, _ = run(program, ["run"] + scene + ["-o", "run.h5", "--force"], d)
        if status != 0 or "reusing the settled packing in run-packing.ckpt" not in output or "settling" in output:
            fail("the rerun did not reuse the saved packing (exit status %d):\n%s" % (status, output))
        same_physics(os.path.join(d, "reference", "run.h5"), os.path.join(d, "run.h5"))
    print("killed while quenching: the settling state left, and resumed; killed while running: output, sidecar "
          "and packing left, and reused; the result matches the uninterrupted run bit for bit")


def tiny_run(program, directory):
    shutil.rmtree(directory, ignore_errors=True)
    os.makedirs(directory)
    status, output, _ = run(program, ["run"] + TINY + ["-o", "run.h5"], directory)
    if status != 0:
        fail("the tiny run failed:\n%s" % output)
    print("wrote %s" % os.path.join(directory, "run.h5"))


def main():
    if len(sys.argv) < 3:
        fail(__doc__)
    mode, program = sys.argv[1], os.path.abspath(sys.argv[2])
    if mode == "usage":
        check_usage(program)
    elif mode == "paths":
        check_paths(program)
    elif mode == "kills":
        check_kills(program)
    elif mode == "tiny-run" and len(sys.argv) == 4:
        tiny_run(program, sys.argv[3])
    else:
        fail(__doc__)


if __name__ == "__main__":
    main()
