#!/usr/bin/python3
"""Friction against the paper's frictionless result: <k>(t), sigma_k(t) and the fall of the
grains' centre of mass for several friction coefficients, each the mean over its seeds with the
seed-to-seed spread as a band, and the onset of the fingers per coefficient. One PNG, and a
table on standard output.

    scripts/friction_study.py DIR/summary.h5 [DIR/summary.h5 ...] [-o friction.png]

Each DIR is the output directory of one `grt-kokkos ensemble` of one scene and several seeds at
one friction (e.g. `--set contacts.friction=0.3 --set contacts.wall_friction=0.3`), named by its
summary or by itself: the members are read, not the summary, so a directory whose ensemble has
not finished counts with the members that have. Its label is the friction its members' resolved
scene says (the `scene` attribute of each output). Read from each member that ran to its end (its
record says status = ok), its resumed parts joined (docs/output-format.md): /analysis/{time_s,
mean_k_per_m, sigma_k_per_m, interface_height_m}, /particles/{position, diameter} and /time of
the frames. The band is the smallest to the largest seed's value; the onset is the first analysed
time at which the interface's RMS over the interior columns reaches one node spacing
(docs/analysis.md, "Onset"), as the ensemble summary takes it.
"""

import argparse
import glob
import os
import re

import h5py
import numpy as np

from grt_analysis import onset_time_s
from grt_plots import PER_MM, save


def scene_value(scene_toml, section, key):
    """A number of the resolved scene TOML (0 if absent: friction before the keys existed)."""
    block = re.search(r"^\[" + section + r"\]\n(.*?)(?=^\[|\Z)", scene_toml, re.S | re.M)
    found = re.search(r"^" + key + r" = ([^\n#]+)", block.group(1), re.M) if block else None
    return float(found.group(1)) if found else 0.0


def output_parts(path):
    """The output of a member and those of the calls that continued it (NAME-resumeK.h5, K = 1,
    2, ...), in order."""
    parts, k = [path], 1
    while os.path.exists(path[: -len(".h5")] + f"-resume{k}.h5"):
        parts.append(path[: -len(".h5")] + f"-resume{k}.h5")
        k += 1
    return parts


class Member:
    """One seed's run, its resumed parts joined: its analysis series, the height its grains'
    centre of mass has fallen at each frame (m, weighted by mass), and its onset time."""

    def __init__(self, path):
        series = {"time_s": [], "mean_k": [], "sigma_k": [], "interface": [], "frame_time_s": [], "com_m": []}
        for part in output_parts(path):
            with h5py.File(part, "r") as f:
                scene = f.attrs["scene"]
                scene = scene.decode() if isinstance(scene, bytes) else str(scene)
                a = f["analysis"]
                t = a["time_s"][()]
                keep = t > (series["time_s"][-1][-1] if series["time_s"] else -1.0)
                series["time_s"].append(t[keep])
                series["mean_k"].append(a["mean_k_per_m"][()][keep])
                series["sigma_k"].append(a["sigma_k_per_m"][()][keep])
                series["interface"].append(a["interface_height_m"][()][keep])
                frame_t = f["time"][()]
                new = np.nonzero(frame_t > (series["frame_time_s"][-1][-1] if series["frame_time_s"] else -1.0))[0]
                mass = f["particles/diameter"][()] ** 3
                series["frame_time_s"].append(frame_t[new])
                series["com_m"].append(np.array([(f["particles/position"][i, :, 1] * mass).sum() / mass.sum() for i in new]))
        joined = {key: np.concatenate(values) for key, values in series.items()}
        self.friction = scene_value(scene, "contacts", "friction")
        self.wall_friction = scene_value(scene, "contacts", "wall_friction")
        self.time_s, self.mean_k, self.sigma_k = joined["time_s"], joined["mean_k"], joined["sigma_k"]
        dx_m = scene_value(scene, "cell", "width_m") / (joined["interface"].shape[1] - 1)
        self.onset_s = onset_time_s(self.time_s, joined["interface"], dx_m)
        self.frame_time_s = joined["frame_time_s"]
        self.fall_m = joined["com_m"][0] - joined["com_m"]


def finished_outputs(directory):
    """The outputs of the members whose record says they ran to their end (status = ok): a
    member still running, or interrupted, has none."""
    outputs = []
    for record in sorted(glob.glob(os.path.join(directory, "*.member"))):
        with open(record) as f:
            fields = dict(line.split(" = ", 1) for line in f.read().splitlines() if " = " in line)
        if fields.get("status") == "ok":
            outputs.append(record[: -len(".member")] + ".h5")
    return outputs


class Ensemble:
    """The members of one directory, on the times of the shortest."""

    def __init__(self, path):
        directory = os.path.dirname(path) if path.endswith(".h5") else path
        self.members = [Member(p) for p in finished_outputs(directory)]
        if not self.members:
            raise SystemExit(f"{directory}: no member ran to its end")
        self.friction = self.members[0].friction
        self.wall_friction = self.members[0].wall_friction
        n = min(len(m.time_s) for m in self.members)
        self.time_s = self.members[0].time_s[:n]
        nf = min(len(m.frame_time_s) for m in self.members)
        self.frame_time_s = self.members[0].frame_time_s[:nf]
        self.mean_k = np.array([m.mean_k[:n] for m in self.members])
        self.sigma_k = np.array([m.sigma_k[:n] for m in self.members])
        self.fall_m = np.array([m.fall_m[:nf] for m in self.members])
        self.onsets_s = [m.onset_s for m in self.members]

    def label(self):
        mu = f"μ = {self.friction:g}"
        if self.wall_friction != self.friction:
            mu += f", μ_w = {self.wall_friction:g}"
        return f"{mu} ({len(self.members)} seeds)"


def band(ax, t, values, scale, label, color):
    ax.fill_between(t, values.min(axis=0) * scale, values.max(axis=0) * scale, color=color, alpha=0.25, lw=0)
    ax.plot(t, values.mean(axis=0) * scale, color=color, label=label)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("directories", nargs="+")
    parser.add_argument("-o", "--output", default="friction.png")
    args = parser.parse_args()
    ensembles = sorted((Ensemble(d) for d in args.directories), key=lambda e: e.friction)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for e, color in zip(ensembles, colors):
        band(axes[0], e.time_s, e.mean_k, PER_MM, e.label(), color)
        band(axes[1], e.time_s, e.sigma_k, PER_MM, e.label(), color)
        band(axes[2], e.frame_time_s, e.fall_m, 1e3, e.label(), color)
    for ax, ylabel in zip(axes, ["⟨k⟩ (1/mm)", "σ_k (1/mm)", "fall of the centre of mass (mm)"]):
        ax.set_xlabel("t (s)")
        ax.set_ylabel(ylabel)
    axes[0].legend()
    fig.suptitle("Friction: seed mean and seed range (band)")
    fig.tight_layout()
    save(fig, args.output)

    print("| μ = μ_w | seeds | onset (s) | ⟨k⟩ at 0.1 / 0.2 / 0.3 s (1/mm) | σ_k at 0.3 s (1/mm) | fall at 0.3 s (mm) |")
    print("|---|---|---|---|---|---|")
    for e in ensembles:
        at = [np.argmin(np.abs(e.time_s - t)) for t in (0.1, 0.2, 0.3)]
        k = " / ".join(f"{e.mean_k[:, i].mean() * PER_MM:.3f} ± {e.mean_k[:, i].std(ddof=1) * PER_MM if len(e.members) > 1 else 0:.3f}" for i in at)
        onset = ", ".join(f"{t:.3f}" for t in e.onsets_s)
        print(f"| {e.friction:g} | {len(e.members)} | {onset} | {k} | "
              f"{e.sigma_k[:, at[-1]].mean() * PER_MM:.3f} | {e.fall_m[:, -1].mean() * 1e3:.2f} |")


if __name__ == "__main__":
    main()
