#!/usr/bin/python3
"""scripts/collapse_report.py on a summary whose answer is known: three sizes of three seeds with
the same d<k> and seed spread s, but for the largest, 2 s higher over 0.1-0.2 s. The band of the
other two there is their pooled mean ± sqrt(4/5) s (six members, one mean), so the largest lies
2/sqrt(4/5) = 2.24 band deviations above it; each smaller size lies -s / (sqrt(2) s) = -0.71
deviations from the pooled band of the other two and is within it throughout.

    tests/collapse_report_check.py WORKDIR
"""

import csv
import os
import subprocess
import sys

import h5py
import numpy as np

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "collapse_report.py")
SPREAD = 0.002  # s: the seed spread of d<k>
DIAMETERS_M = (70e-6, 140e-6, 210e-6)


def write_summary(path):
    time_s = 0.002 * np.arange(151)
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "grt-kokkos ensemble summary"
        names = ["glass-%03dum" % round(d * 1e6) for d in DIAMETERS_M]
        f.attrs["scene_names"] = names
        for name, d in zip(names, DIAMETERS_M):
            g = f.create_group("scenes/" + name)
            g.attrs["grain_diameter_m"] = d
            g.attrs["seeds"] = np.array([1, 2, 3], dtype=np.uint64)
            d_k = np.full(time_s.size, 0.05)
            if d == DIAMETERS_M[-1]:
                d_k[(time_s >= 0.1 - 1e-9) & (time_s <= 0.2 + 1e-9)] += 2 * SPREAD
            g["time_s"] = time_s
            g["mean_k_per_m_mean"] = d_k / d
            g["mean_k_per_m_std"] = np.full(time_s.size, SPREAD / d)


def main():
    work = sys.argv[1]
    os.makedirs(work, exist_ok=True)
    summary, rows_csv = os.path.join(work, "summary.h5"), os.path.join(work, "within.csv")
    write_summary(summary)
    subprocess.run([sys.executable, SCRIPT, summary, "--csv", rows_csv], check=True, stdout=subprocess.DEVNULL)
    rows = {int(r["d_um"]): r for r in csv.DictReader(open(rows_csv))}
    expected = {70: (1.0, "never", "never", -1 / np.sqrt(2)), 140: (1.0, "never", "never", -1 / np.sqrt(2)),
                210: (100 / 151, "0.100–0.200", "never", 2 / np.sqrt(0.8))}
    for d_um, (share, above, below, distance) in expected.items():
        r = rows[d_um]
        got = (float(r["within_share"]), r["above"], r["below"], float(r["largest_distance"]))
        if not (np.isclose(got[0], share, rtol=1e-12) and got[1:3] == (above, below) and
                np.isclose(got[3], distance, rtol=1e-9)):
            sys.exit("collapse_report: %d um gave %s, expected %s" % (d_um, got, (share, above, below, distance)))
        # Its seeds' standard error s/sqrt(3) over the band's sqrt(4/5) s, the band of the times
        # outside 0.1-0.2 s (the median's) for every size.
        if int(r["seeds"]) != 3 or not np.isclose(float(r["own_error_over_band"]), 1 / np.sqrt(3 * 0.8), rtol=1e-9):
            sys.exit("collapse_report: %d um: seeds %s, own error %s" % (d_um, r["seeds"], r["own_error_over_band"]))
    print("collapse_report: the deviating size found above the band over 0.100-0.200 s, the others within")


if __name__ == "__main__":
    main()
