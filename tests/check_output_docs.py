"""Checks docs/output-format.md against a real output file, dataset by dataset.

    check_output_docs.py DOCS.md RUN.h5     (with /usr/bin/python3; run by ctest as output_docs)

Reads the dataset tables (| dataset | shape | type | units | content |) of the section on the
output file and checks, both ways, that the file holds exactly the documented datasets and that
each has the documented shape (symbols F, S, A, N, nx, ny, nk, P resolved from the file), type,
`units` attribute (the table's text exactly) and a `description` attribute that ends with its
axes in parentheses, named as the Conventions say. Chunks: a dataset that grows (unlimited first
axis) is chunked by whole rows, ⌊64 KiB / row size⌋ rows clamped to [1, 8192], as documented; a
dataset written once is contiguous. The per-frame views /xdmf/frame_<k>/... of the sidecar are
checked apart: one per frame and frame dataset, virtual (no data of their own). Exit status 0
when everything matches, else 1 with every mismatch listed.
"""

import re
import sys

import h5py
import numpy as np

AXIS_NAMES = {"F": "frame", "A": "frame", "S": "step", "N": "grain", "ny": "j", "nx": "i", "nk": "k", "P": "phase",
              "2": "component x|y"}
VIEWED = ("/fields/solid_fraction", "/fields/pressure", "/fields/grain_velocity", "/particles/position",
          "/particles/velocity", "/particles/angular_velocity")


def documented_datasets(markdown):
    """{name: (shape symbols, type, units)} from the dataset tables of the output file's section."""
    section = markdown.split("## The output file `run.h5`", 1)[1].split("\n## ", 1)[0]
    rows, in_table = {}, False
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")] if line.startswith("|") else None
        if cells is None:
            in_table = False
        elif cells[:5] == ["dataset", "shape", "type", "units", "content"]:
            in_table = True
        elif in_table and not set(cells[0]) <= set("-: "):
            name = cells[0].strip("`")
            shape = tuple(s.strip() for s in cells[1].strip("()").split(",") if s.strip())
            rows[name] = (shape, cells[2], cells[3].strip("`"))
    return rows


def file_datasets(h5):
    found = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            found["/" + name] = obj

    h5.visititems(visit)
    return found


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        sys.exit(1)
    docs = documented_datasets(open(sys.argv[1], encoding="utf-8").read())
    problems = []
    with h5py.File(sys.argv[2], "r") as h5:
        datasets = file_datasets(h5)
        frames = h5["time"].shape[0]
        views = {n for n in datasets if n.startswith("/xdmf/")}
        expected_views = {"/xdmf/frame_%d%s" % (k, d) for k in range(frames) for d in VIEWED}
        if views != expected_views:
            problems.append("views: %d in the file, %d expected (one per frame and frame dataset)" %
                            (len(views), len(expected_views)))
        for name in views & expected_views:
            if not datasets[name].is_virtual:
                problems.append("%s: not a virtual dataset" % name)
        grid = h5["grid"].attrs
        sizes = {"F": frames, "S": h5["stats/step"].shape[0], "N": h5["particles/diameter"].shape[0],
                 "nx": int(grid["nx"]), "ny": int(grid["ny"]), "2": 2,
                 "P": len(h5["stats/phase_wall_time_s"].attrs.get("phases", []))}
        if "analysis" in h5:
            sizes.update(A=h5["analysis/time_s"].shape[0], nk=h5["analysis/k_per_m"].shape[0])
        real = {"double": "float64", "float": "float32"}[h5.attrs["precision"]]
        actual = set(datasets) - views
        for name in sorted(set(docs) - actual):
            problems.append("%s: documented, not in the file" % name)
        for name in sorted(actual - set(docs)):
            problems.append("%s: in the file, not documented" % name)
        for name in sorted(actual & set(docs)):
            d, (symbols, kind, units) = datasets[name], docs[name]
            shape = tuple(sizes.get(s) for s in symbols)
            if d.shape != shape:
                problems.append("%s: shape %s, documented (%s) = %s" % (name, d.shape, ", ".join(symbols), shape))
            if str(d.dtype) != (real if kind == "Real" else kind):
                problems.append("%s: type %s, documented %s" % (name, d.dtype, kind))
            if d.attrs.get("units") != units:
                problems.append("%s: units %r, documented %r" % (name, d.attrs.get("units"), units))
            axes = "(" + ", ".join(AXIS_NAMES.get(s, s) for s in symbols) + ")"
            description = d.attrs.get("description", "")
            if not description.endswith(axes):
                problems.append("%s: description %r does not end with its axes %s" % (name, description, axes))
            if d.maxshape[:1] == (None,):
                row_bytes = d.dtype.itemsize * int(np.prod(d.shape[1:], dtype=np.int64))
                chunk = (min(max((64 << 10) // max(row_bytes, 1), 1), 8192),) + d.shape[1:]
                if d.chunks != chunk:
                    problems.append("%s: chunks %s, documented %s" % (name, d.chunks, chunk))
            elif d.chunks is not None:
                problems.append("%s: written once but chunked %s" % (name, d.chunks))
    if problems:
        sys.stderr.write("docs/output-format.md and %s disagree:\n  %s\n" % (sys.argv[2], "\n  ".join(problems)))
        sys.exit(1)
    print("%d datasets and %d views as documented" % (len(actual), len(views)))


if __name__ == "__main__":
    main()
