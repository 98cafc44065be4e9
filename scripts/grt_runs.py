"""Running grt-kokkos from the study scripts (convergence.py, scale_series.py): one thread per
run, timed by the CPU time the process used (= its wall time on one otherwise idle core, however
busy the machine is), and not repeated when its output and timing already exist, so an
interrupted study resumes where it stopped."""

import os
import resource
import subprocess
import time


def settings_arguments(settings):
    arguments = []
    for key, value in settings.items():
        arguments += ["--set", f"{key}={value}"]
    return arguments


def timed_run(arguments, output_path):
    """Runs `grt-kokkos <arguments> -o output_path --force` (arguments[0] is the program) unless
    output_path and its timing exist; returns the run's CPU seconds. The log goes next to the
    output, <output>.log."""
    timing_path = output_path + ".cpu_s"
    if os.path.exists(output_path) and os.path.exists(timing_path):
        with open(timing_path) as f:
            return float(f.read())
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.time()
    with open(output_path + ".log", "w") as log:
        subprocess.run(list(arguments) + ["-o", output_path, "--force"], check=True, stdout=log,
                       stderr=subprocess.STDOUT, env=dict(os.environ, OMP_NUM_THREADS="1"))
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_s = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    print(f"{os.path.basename(output_path)}: {cpu_s:.1f} s CPU, {time.time() - started:.1f} s wall", flush=True)
    with open(timing_path, "w") as f:
        f.write(f"{cpu_s:.3f}")
    return cpu_s


def saved_packing(grt, settings, path):
    """Settles the packing of the scene given by `settings` (built-in scene plus overrides; a
    "scene" entry names a scene file) and saves it to path, unless it exists."""
    if not os.path.exists(path):
        scene = settings.get("scene")
        overrides = {k: v for k, v in settings.items() if k != "scene"}
        timed_run([grt, "run"] + ([scene] if scene else []) + settings_arguments(overrides) +
                  ["--set", "time.end_s=2e-5", "--save-packing", path],
                  path + "-run.h5")
    return path
