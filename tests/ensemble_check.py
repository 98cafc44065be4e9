"""Checks of `grt-kokkos ensemble` as a user runs it (README, docs/output-format.md "The ensemble
summary"): members bit-identical to the same runs alone, failures reported without stopping the
others, finished members skipped, Slurm-array style --member and --summary-only, and members
continued from their checkpoints to a later end time.

    ensemble_check.py mpi GRT_KOKKOS DIR MPIEXEC [MPIEXEC_ARG ...]   over 2 MPI ranks
    ensemble_check.py sequential GRT_KOKKOS DIR                     one process, members in turn

MPIEXEC is FindMPI's MPIEXEC_EXECUTABLE with its flags up to the program, or "none" in a build
without MPI: the check is then skipped (exit status 77). Run with /usr/bin/python3 (numpy, h5py) by
ctest; exit status 0 on success, else 1 with a message. Every rank and every run alone uses one
OpenMP thread, so that the root attribute `threads` is the same in both.
"""

import csv
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

SKIP = 77
BANDS_SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "ensemble_bands.py")
# 150 grains, 4 ms after the packing: about 0.3 s a member.
TINY = """[cell]
width_m = 0.003
height_m = 0.004

[grains]
count = 150

[time]
end_s = 0.004

[output]
frame_interval_s = 0.002
"""
BROKEN = TINY.replace("count = 150", "count = 150\npolydispersity = 2.0")  # refused by validation
UNSTABLE = TINY.replace("end_s = 0.004", "end_s = 0.004\ndt_mode = \"fixed\"\ndt_s = 0.003")  # settling fails
ANALYSIS_INTERVAL_S = 0.002  # the default [analysis] interval_s of TINY
# The one dataset whose values differ between two runs of one scene: wall times
# (docs/output-format.md, /stats/phase_wall_time_s).
WALL_TIME_DATASETS = {"stats/phase_wall_time_s"}


def fail(message):
    sys.stderr.write(message + "\n")
    sys.exit(1)


def run(command, cwd):
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    return done.returncode, done.stderr + done.stdout


def expect(command, cwd, status):
    code, output = run(command, cwd)
    if code != status:
        fail("%s: exit status %d, expected %d:\n%s" % (" ".join(command), code, status, output))
    return output


def write_scenes(directory):
    shutil.rmtree(directory, ignore_errors=True)
    os.makedirs(os.path.join(directory, "alone"))
    for name, text in (("tiny", TINY), ("broken", BROKEN), ("unstable", UNSTABLE)):
        open(os.path.join(directory, name + ".toml"), "w").write(text)


def run_alone(program, directory, seed, extra=()):
    """The member tiny-seed<seed> as `grt-kokkos run` alone; returns its output's path."""
    path = "alone/tiny-seed%d.h5" % seed
    expect([program, "run", "tiny.toml", "--set", "grains.seed=%d" % seed, *extra, "-o", path, "--force"], directory, 0)
    return os.path.join(directory, path)


def items(f):
    found = {}
    f.visititems(lambda name, item: found.__setitem__(name, item))
    return found


def same_attributes(a, b, where):
    if set(a.attrs) != set(b.attrs):
        fail("%s: attributes %s and %s" % (where, sorted(a.attrs), sorted(b.attrs)))
    for key in a.attrs:
        if not np.array_equal(np.asarray(a.attrs[key]), np.asarray(b.attrs[key])):
            fail("%s: attribute %s differs" % (where, key))


def same_output(member, alone):
    """Every dataset and attribute of the two files equal bit for bit, wall times aside."""
    with h5py.File(member, "r") as fa, h5py.File(alone, "r") as fb:
        same_attributes(fa, fb, member)
        a, b = items(fa), items(fb)
        if set(a) != set(b):
            fail("%s and %s hold different objects: %s" % (member, alone, sorted(set(a) ^ set(b))))
        for name in a:
            same_attributes(a[name], b[name], "%s:/%s" % (member, name))
            if isinstance(a[name], h5py.Dataset) and name not in WALL_TIME_DATASETS:
                x, y = a[name][()], b[name][()]
                if x.dtype != y.dtype or x.shape != y.shape or x.tobytes() != y.tobytes():
                    fail("/%s differs between %s and %s (run alone)" % (name, member, alone))


def summary_members(directory):
    with h5py.File(os.path.join(directory, "summary.h5"), "r") as f:
        names = [str(n) for n in f.attrs["member_names"]]
        return names, {n: dict(f["members"][n].attrs) for n in names}


def expect_statuses(directory, statuses):
    names, members = summary_members(directory)
    if names != list(statuses):
        fail("the summary lists %s, expected %s" % (names, list(statuses)))
    for name, status in statuses.items():
        if members[name]["status"] != status:
            fail("summary: %s is %s, expected %s (%s)" % (name, members[name]["status"], status, members[name]["error"]))
    rows = list(csv.DictReader(open(os.path.join(directory, "summary.csv"))))
    if [(r["member"], r["status"]) for r in rows] != list(statuses.items()):
        fail("summary.csv lists %s" % [(r["member"], r["status"]) for r in rows])
    return members


def same_series(directory, member, alone):
    """The member's ⟨k⟩(t) and σ_k(t) in summary.h5 are those in /analysis of the run alone."""
    with h5py.File(os.path.join(directory, "summary.h5"), "r") as s, h5py.File(alone, "r") as a:
        for name in ("time_s", "mean_k_per_m", "sigma_k_per_m"):
            if s["members"][member][name][()].tobytes() != a["analysis"][name][()].tobytes():
                fail("summary.h5: /members/%s/%s is not /analysis/%s of %s" % (member, name, name, alone))


def check_bands(directory, scene, members):
    """The scene's mean and spread are those of its members' series (numpy's sums; ddof = 1)."""
    with h5py.File(os.path.join(directory, "summary.h5"), "r") as f:
        k = np.array([f["members"][m]["mean_k_per_m"][()] for m in members])
        group = f["scenes"][scene]
        for suffix, expected in (("mean", k.mean(axis=0)), ("std", k.std(axis=0, ddof=1)), ("min", k.min(axis=0)),
                                 ("max", k.max(axis=0))):
            if not np.allclose(group["mean_k_per_m_" + suffix][()], expected, rtol=1e-12, atol=0.0):
                fail("summary.h5: /scenes/%s/mean_k_per_m_%s is not the %s over %s" % (scene, suffix, suffix, members))
        if list(group.attrs["seeds"]) != [int(m.rsplit("seed", 1)[1]) for m in members]:
            fail("summary.h5: /scenes/%s seeds %s" % (scene, list(group.attrs["seeds"])))
        # The instants of the default 2 ms analysis cadence, which the members' analysed times
        # reach at the end of a step, about 0.1 ms later.
        if not np.array_equal(group["time_s"][()], ANALYSIS_INTERVAL_S * np.arange(k.shape[1])):
            fail("summary.h5: /scenes/%s/time_s %s are not instants of the cadence" % (scene, group["time_s"][()]))


def check_step_wall_time(directory, member, parts):
    """The member's step_wall_time_s is the sum of its parts' phase times, every row of each (a
    different order of summation: to 1e-12); its scene's total is the sum over its members."""
    with h5py.File(os.path.join(directory, "summary.h5"), "r") as f:
        attrs = f["members"][member].attrs
        expected = 0.0
        for part in parts:
            with h5py.File(os.path.join(directory, part), "r") as p:
                expected += float(np.nansum(p["stats/phase_wall_time_s"][()]))
        if list(attrs["outputs"]) != parts or not expected > 0.0 or \
                not np.isclose(attrs["step_wall_time_s"], expected, rtol=1e-12, atol=0.0):
            fail("summary.h5: %s step_wall_time_s %r over %s, expected %r over %s" %
                 (member, attrs["step_wall_time_s"], list(attrs["outputs"]), expected, parts))
        scene = f["scenes"][str(attrs["scene_name"])]
        members = [n for n in f["members"] if f["members"][n].attrs["scene_name"] == attrs["scene_name"]]
        total = sum(f["members"][n].attrs["step_wall_time_s"] for n in members)
        if not np.isclose(scene.attrs["step_wall_time_s_total"], total, rtol=1e-12, atol=0.0):
            fail("summary.h5: step_wall_time_s_total %r, its members' sum %r" %
                 (scene.attrs["step_wall_time_s_total"], total))


def mtimes(directory, names):
    return {n: os.stat(os.path.join(directory, n)).st_mtime_ns for n in names}


def check_mpi(program, directory, mpiexec):
    write_scenes(directory)
    seeds = (1, 2, 3, 4)
    ensemble = mpiexec + [program, "ensemble", "broken.toml", "tiny.toml", "unstable.toml", "--seeds", "1,2,3,4",
                          "-o", "ens"]
    output = expect(ensemble, directory, 3)
    statuses = {"%s-seed%d" % (scene, s): status for scene, status in (("broken", "failed"), ("tiny", "ok"),
                                                                       ("unstable", "failed")) for s in seeds}
    members = expect_statuses(os.path.join(directory, "ens"), statuses)
    for index, name in enumerate(statuses):
        if "(rank %d)" % (index % 2) not in next((l for l in output.splitlines() if name in l), ""):
            fail("member %d (%s) was not reported by rank %d:\n%s" % (index, name, index % 2, output))
    for s in seeds:
        if "grains.polydispersity" not in members["broken-seed%d" % s]["error"]:
            fail("broken-seed%d's error does not name the key: %s" % (s, members["broken-seed%d" % s]["error"]))
        if "settling the packing failed" not in members["unstable-seed%d" % s]["error"]:
            fail("unstable-seed%d's error: %s" % (s, members["unstable-seed%d" % s]["error"]))
        alone = run_alone(program, directory, s)
        same_output(os.path.join(directory, "ens", "tiny-seed%d.h5" % s), alone)
        same_series(os.path.join(directory, "ens"), "tiny-seed%d" % s, alone)
    check_bands(os.path.join(directory, "ens"), "tiny", ["tiny-seed%d" % s for s in seeds])

    finished = ["tiny-seed%d.%s" % (s, ext) for s in seeds for ext in ("h5", "ckpt", "member")]
    before = mtimes(os.path.join(directory, "ens"), finished)
    output = expect(ensemble, directory, 3)
    for s in seeds:
        if "tiny-seed%d (rank %d): ran to its end in an earlier call; skipped" % (s, (3 + s) % 2) not in output:
            fail("the rerun did not skip tiny-seed%d:\n%s" % (s, output))
        if "unstable-seed%d (rank %d): its simulation failed in an earlier call" % (s, (7 + s) % 2) not in output:
            fail("the rerun did not skip the failed unstable-seed%d:\n%s" % (s, output))
    if "started" in output or mtimes(os.path.join(directory, "ens"), finished) != before:
        fail("the rerun ran or rewrote a finished member:\n%s" % output)
    expect_statuses(os.path.join(directory, "ens"), statuses)
    print("2 ranks: 4 members bit-identical to runs alone, 8 failed members reported with their errors, "
          "the rerun skipped the finished ones")


def check_usage(program, directory):
    for args, named in ((["--seeds", "1", "--set", "grains.seed=3"], "grains.seed"),
                        (["--seeds", "1,1"], "tiny-seed1"), (["--seeds", "1,2", "--member", "2"], "--member"),
                        ([], "--seeds"), (["--seeds", "1", "--member", "0", "--summary-only"], "excludes")):
        code, output = run([program, "ensemble", "tiny.toml", "-o", "usage"] + args, directory)
        if code != 2 or named not in output:
            fail("ensemble %s: exit status %d (expected 2) naming %r:\n%s" % (" ".join(args), code, named, output))


def check_sequential(program, directory):
    write_scenes(directory)
    check_usage(program, directory)
    ens = os.path.join(directory, "ens")
    ensemble = [program, "ensemble", "tiny.toml", "--seeds", "5,6", "-o", "ens"]
    expect(ensemble + ["--member", "1"], directory, 0)
    if sorted(n for n in os.listdir(ens) if n.endswith(".h5")) != ["tiny-seed6.h5"]:
        fail("--member 1 wrote %s, expected tiny-seed6.h5 and no summary" % sorted(os.listdir(ens)))
    expect(ensemble + ["--summary-only"], directory, 3)
    expect_statuses(ens, {"tiny-seed5": "incomplete", "tiny-seed6": "ok"})
    output = expect(ensemble, directory, 0)
    if "tiny-seed6 (rank 0): ran to its end in an earlier call; skipped" not in output or "tiny-seed5 (rank 0): ok" \
            not in output:
        fail("the plain call after --member 1 did not run just the other member:\n%s" % output)
    expect_statuses(ens, {"tiny-seed5": "ok", "tiny-seed6": "ok"})
    same_output(os.path.join(ens, "tiny-seed5.h5"), run_alone(program, directory, 5))

    # A later end time: each member goes on from its last checkpoint into tiny-seed<N>-resume1.h5,
    # and its series in the summary are those of one run to that time.
    later = ["--set", "time.end_s=0.008"]
    output = expect(ensemble + later, directory, 0)
    for s in (5, 6):
        if "tiny-seed%d (rank 0): continued from ens/tiny-seed%d.ckpt" % (s, s) not in output or \
                not os.path.exists(os.path.join(ens, "tiny-seed%d-resume1.h5" % s)):
            fail("tiny-seed%d was not continued from its checkpoint:\n%s" % (s, output))
        same_series(ens, "tiny-seed%d" % s, run_alone(program, directory, s, later))
    expect_statuses(ens, {"tiny-seed5": "ok", "tiny-seed6": "ok"})
    check_step_wall_time(ens, "tiny-seed5", ["tiny-seed5.h5", "tiny-seed5-resume1.h5"])
    for band in ("std", "minmax"):
        png = os.path.join(ens, "bands-%s.png" % band)
        expect([sys.executable, BANDS_SCRIPT, os.path.join(ens, "summary.h5"), "--band", band, "-o", png], directory, 0)
        if os.path.getsize(png) == 0:
            fail("scripts/ensemble_bands.py wrote an empty %s" % png)
    print("one process: --member, --summary-only, the rest run by a plain call, bit-identical to a run alone; "
          "continued from checkpoints to a later end, the series those of one run and the step wall time that "
          "of both parts; the bands drawn")


def main():
    if len(sys.argv) < 4:
        fail(__doc__)
    mode, program, directory = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
    if mode == "mpi" and len(sys.argv) >= 5:
        if sys.argv[4] == "none":
            print("grt-kokkos was built without MPI (GRT_ENABLE_MPI); skipped")
            sys.exit(SKIP)
        check_mpi(program, directory, sys.argv[4:])
    elif mode == "sequential" and len(sys.argv) == 4:
        check_sequential(program, directory)
    else:
        fail(__doc__)


if __name__ == "__main__":
    main()
