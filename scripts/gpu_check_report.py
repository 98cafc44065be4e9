#!/usr/bin/python3
"""The report of scripts/gpu-check.sh: report.json and report.txt in its output folder.

Usage: gpu_check_report.py OUTPUT_FOLDER TOTAL_SECONDS

Reads what the check left there (steps.tsv, the logs, tests.xml, the run outputs, the benchmark
JSON); a part whose step did not run is reported as missing, never guessed.
"""

import json
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

# CUDA against OpenMP from the same packing: the largest difference of each quantity over all
# frames, relative to its scale, must stay below this. Both backends sum in the same fixed order
# (grt::deterministic_sum), but nvcc and g++ contract a*b+c into FMAs differently, so the last
# bit differs per operation; granular contact dynamics amplify such differences over many steps,
# which is why the comparison runs only 0.01 s (~100 steps). The scale of each quantity is
# in RELATIVE_TO.
OPENMP_TOLERANCE = 1e-6
RELATIVE_TO = {
    "particles/position": "mean grain diameter",
    "particles/velocity": "largest grain speed",
    "fields/pressure": "largest overpressure |P - P0|",
    "fields/solid_fraction": "1",
    "fields/grain_velocity": "largest node velocity",
}
P0_PA = 101325.0


def steps(out):
    rows = []
    path = out / "steps.tsv"
    for line in path.read_text().splitlines() if path.exists() else []:
        name, status, seconds, note = (line.split("\t") + [""] * 4)[:4]
        rows.append({"name": name, "status": status, "seconds": int(seconds), "note": note})
    return rows


def tests(out):
    path = out / "tests.xml"
    if not path.exists():
        return None
    suite = ET.parse(path).getroot()
    cases = suite.iter("testcase")
    failed = [c.get("name") for c in cases if c.find("failure") is not None or c.find("error") is not None]
    total = int(suite.get("tests", 0))
    skipped = int(suite.get("skipped", 0))
    return {"total": total, "passed": total - len(failed) - skipped, "failed": len(failed),
            "skipped": skipped, "failed_names": failed}


PHASE_ROW = re.compile(r"^(\S.*?)\s+([0-9.]+)\s+([0-9.]+)%\s+([0-9]+)\s+([0-9.]+)$")


def phase_times(log):
    """Seconds per step of every phase of the time step, from the table a run prints at its end
    ("time per phase:"); the steps are the calls of its first phase (bins+contacts, once a step)."""
    if not log.exists():
        return None
    lines = log.read_text(errors="replace").splitlines()
    if "time per phase:" not in lines:
        return None
    seconds, steps = {}, 0
    for line in lines[lines.index("time per phase:") + 2:]:
        row = PHASE_ROW.match(line)
        if not row:
            break  # "total": the end of the step's table
        seconds[row.group(1)] = float(row.group(5)) * 1e-6 * int(row.group(4))  # us/call: more digits
        steps = steps or int(row.group(4))
    grains = re.search(r"^count = ([0-9]+)", "\n".join(lines), re.M)
    return {"grains": int(grains.group(1)) if grains else None, "steps": steps,
            "s_per_step": {name: s / max(steps, 1) for name, s in seconds.items()},
            "total_s_per_step": sum(seconds.values()) / max(steps, 1)}


def compared_datasets(f):
    names = []
    f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
    return [n for n in names if n != "stats/phase_wall_time_s"]  # wall times differ by nature


def bitwise(path_a, path_b):
    if not (path_a.exists() and path_b.exists()):
        return None
    with h5py.File(path_a, "r") as a, h5py.File(path_b, "r") as b:
        names = compared_datasets(a)
        differ = [n for n in names if n not in b or a[n].shape != b[n].shape
                  or a[n][...].tobytes() != b[n][...].tobytes()]
    return {"datasets": len(names), "identical": not differ, "differing": differ}


def scale_of(name, f):
    values = f[name][...]
    if name == "particles/position":
        return float(np.mean(f["particles/diameter"][...]))
    if name == "fields/pressure":
        return float(np.max(np.abs(values - P0_PA)))
    if name == "fields/solid_fraction":
        return 1.0
    return float(np.max(np.linalg.norm(values, axis=-1)))


def against_openmp(cuda_path, openmp_path):
    if not (cuda_path.exists() and openmp_path.exists()):
        return None
    result = {"tolerance": OPENMP_TOLERANCE, "relative_to": RELATIVE_TO, "quantities": {}}
    with h5py.File(cuda_path, "r") as c, h5py.File(openmp_path, "r") as o:
        for name in RELATIVE_TO:
            if c[name].shape != o[name].shape:
                result["quantities"][name] = {"error": f"shapes {c[name].shape} and {o[name].shape}"}
                continue
            scale = scale_of(name, o)
            diff = float(np.max(np.abs(c[name][...] - o[name][...])))
            relative = diff / scale if scale > 0 else diff
            result["quantities"][name] = {"max_abs_difference": diff, "scale": scale,
                                          "relative": relative, "within": relative <= OPENMP_TOLERANCE}
    result["within"] = all(q.get("within", False) for q in result["quantities"].values())
    return result


def benchmarks(out):
    results = {}
    for path in sorted(out.glob("bench-*.json")):
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError:
            continue
        context = data.get("context", {})
        rows = []
        for b in data.get("benchmarks", []):
            row = {"name": b["name"], "real_time": b.get("real_time"), "time_unit": b.get("time_unit")}
            for key, value in b.items():
                if key in ("GB/s", "triad_ratio", "grain_steps_per_s") or key.startswith("s_per_step:"):
                    row[key] = value
            rows.append(row)
        results[path.stem.removeprefix("bench-")] = {
            "triad_GBps": float(context["triad_GBps"]) if "triad_GBps" in context else None,
            "execution_space": context.get("execution_space"), "benchmarks": rows}
    return results


def text_report(r):
    lines = [f"grt-kokkos GPU check, {r['total_seconds']} s", ""]
    lines += [f"GPU: {r['gpu'] or 'none found'}", "", "steps:"]
    for s in r["steps"]:
        lines.append(f"  {s['name']:<28} {s['status']:<8} {s['seconds']:>5} s  {s['note']}")
    lines += ["", f"build warnings: {r['build_warnings'] if r['build_warnings'] is not None else 'not built'}"]
    t = r["tests"]
    lines.append("tests: " + (f"{t['passed']} passed, {t['failed']} failed, {t['skipped']} skipped of {t['total']}"
                              + (f" (failed: {', '.join(t['failed_names'])})" if t["failed_names"] else "")
                              if t else "not run"))
    d = r["determinism"]
    for key, title in (("cuda_twice", "two CUDA runs"), ("cuda_twice_friction", "two CUDA runs with friction")):
        lines.append(f"determinism, {title}: " + (
            ("bit-identical" if d[key]["identical"] else "DIFFER in " + ", ".join(d[key]["differing"]))
            + f" ({d[key]['datasets']} datasets)" if d.get(key) else "not run"))
    o = d["cuda_vs_openmp"]
    if o:
        lines.append(f"CUDA vs OpenMP (same packing, 0.01 s; tolerance {o['tolerance']:g} relative):")
        for name, q in o["quantities"].items():
            lines.append(f"  {name:<24} " + (q["error"] if "error" in q else
                         f"max |diff| {q['max_abs_difference']:.3e} = {q['relative']:.3e} of "
                         f"{RELATIVE_TO[name]} ({q['scale']:.3e}): {'ok' if q['within'] else 'OUTSIDE'}"))
    else:
        lines.append("CUDA vs OpenMP: not run")
    for key, title in (("builtin", "built-in scene"), ("paper", "paper scene")):
        p = r["scenes"][key]
        if not p:
            lines.append(f"{title}: not run (or not finished within its time limit)")
            continue
        lines.append(f"{title}: {p['grains']} grains, {p['steps']} steps, "
                     f"{p['total_s_per_step'] * 1e3:.3f} ms per step:")
        for name, s in p["s_per_step"].items():
            lines.append(f"  {name:<16} {s * 1e3:9.4f} ms")
    for name, b in r["benchmarks"].items():
        lines.append(f"grt-bench-{name}: triad reference {b['triad_GBps'] or float('nan'):.1f} GB/s "
                     f"on {b['execution_space']}")
        for row in b["benchmarks"]:
            extra = "".join(f"  {k} {v:.4g}" for k, v in row.items()
                            if k in ("GB/s", "triad_ratio", "grain_steps_per_s") or k.startswith("s_per_step:"))
            lines.append(f"  {row['name']:<56} {row['real_time']:.4g} {row['time_unit']}{extra}")
    return "\n".join(lines) + "\n"


def main():
    out = Path(sys.argv[1])
    warnings_file = out / "build-warnings.txt"
    gpu_file = out / "gpu.txt"
    det = out / "determinism"
    report = {
        "total_seconds": int(sys.argv[2]),
        "gpu": gpu_file.read_text().strip() if gpu_file.exists() else None,
        "info": (out / "info.log").read_text().splitlines() if (out / "info.log").exists() else None,
        "steps": steps(out),
        "build_warnings": int(warnings_file.read_text()) if warnings_file.exists() else None,
        "tests": tests(out),
        "determinism": {"cuda_twice": bitwise(det / "cuda-a.h5", det / "cuda-b.h5"),
                        "cuda_twice_friction": bitwise(det / "cuda-friction-a.h5", det / "cuda-friction-b.h5"),
                        "cuda_vs_openmp": against_openmp(det / "cuda-packed.h5", det / "openmp.h5")},
        "scenes": {"builtin": phase_times(out / "builtin_scene.log"), "paper": phase_times(out / "paper_scene.log")},
        "benchmarks": benchmarks(out),
    }
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    (out / "report.txt").write_text(text_report(report))
    sys.stdout.write(text_report(report))


if __name__ == "__main__":
    main()
