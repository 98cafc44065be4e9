"""Checks of grt-kokkos output files by an independent reader (h5py, xml.etree), run by test_output.

    output_check.py frames FILE.h5       prints the number of frames (/time) and of /stats rows
    output_check.py xdmf FILE.xmf        validates the XDMF sidecar against the HDF5 file it names: each frame's
                                         view /xdmf/frame_<k>/... reads as row k of its dataset

Exit status 0 on success; otherwise a message on stderr.
"""

import math
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np


def fail(message):
    sys.stderr.write(message + "\n")
    sys.exit(1)


def dims(item):
    return tuple(int(v) for v in item.get("Dimensions").split())


def numbers(item):
    return [float(v) for v in item.text.split()]


def dtype_matches(item, dataset):
    kind = item.get("NumberType", "Float")
    precision = int(item.get("Precision", "4"))
    if kind == "Float":
        return dataset.dtype.kind == "f" and dataset.dtype.itemsize == precision
    return dataset.dtype.kind in "iu" and dataset.dtype.itemsize == precision


def open_heavy(item, directory, files):
    """The h5py dataset an HDF DataItem names, after checking its stated shape and type."""
    if item.get("Format") != "HDF":
        fail("expected Format=HDF: %s" % ET.tostring(item, encoding="unicode"))
    file_name, _, path = item.text.strip().partition(":")
    full = os.path.join(directory, file_name)
    if full not in files:
        files[full] = h5py.File(full, "r")
    if path not in files[full]:
        fail("%s: no dataset %s" % (full, path))
    dataset = files[full][path]
    if dataset.shape != dims(item):
        fail("%s: shape %s, the XDMF says %s" % (path, dataset.shape, dims(item)))
    if not dtype_matches(item, dataset):
        fail("%s: type %s, the XDMF says %s %s" % (path, dataset.dtype, item.get("NumberType"), item.get("Precision")))
    return dataset


def resolve(item, directory, files):
    """The values a DataItem stands for: XML numbers or an HDF dataset (a per-frame view)."""
    if item.get("ItemType", "Uniform") != "Uniform":
        fail("ParaView's Xdmf3 readers read plain DataItems only, not %s" % item.get("ItemType"))
    if item.get("Format", "XML") == "XML":
        return np.array(numbers(item)).reshape(dims(item))
    return np.asarray(open_heavy(item, directory, files)[()])


def view_source(item):
    """(dataset, frame) of a per-frame view /xdmf/frame_<k>/<dataset>, or None for another dataset."""
    path = item.text.strip().partition(":")[2]
    parts = path.split("/")
    if len(parts) < 4 or parts[1] != "xdmf" or not parts[2].startswith("frame_"):
        return None
    return "/" + "/".join(parts[3:]), int(parts[2][len("frame_"):])


def check_grains(grid, directory, files):
    """Checks a grains grid; returns its grain count."""
    topology = grid.find("Topology")
    if topology.get("TopologyType") != "Polyvertex" or topology.get("NodesPerElement") != "1":
        fail("grains: expected a Polyvertex topology, one node per element")
    count = int(topology.get("NumberOfElements"))
    geometry = grid.find("Geometry")
    if geometry.get("GeometryType") != "XY":
        fail("grains: expected XY geometry")
    points = resolve(geometry.find("DataItem"), directory, files)
    if points.shape != (count, 2):
        fail("grains: %s points for %d elements" % (points.shape, count))
    names = set()
    for attribute in grid.findall("Attribute"):
        values = resolve(attribute.find("DataItem"), directory, files)
        if values.shape[0] != count:
            fail("grains attribute %s: %d values for %d points" % (attribute.get("Name"), values.shape[0], count))
        names.add(attribute.get("Name"))
    if names != {"velocity", "angular_velocity", "diameter"}:
        fail("grains: attributes %s" % sorted(names))
    return count


def check_fields(grid, directory, files):
    """Checks a fields grid; returns its node extents, origin and (dy, dx) to compare with /grid."""
    topology = grid.find("Topology")
    if topology.get("TopologyType") != "3DCoRectMesh":
        fail("fields: expected a 3DCoRectMesh")
    nodes = dims(topology)
    origin, spacing = (resolve(item, directory, files) for item in grid.find("Geometry").findall("DataItem"))
    if grid.find("Geometry").get("GeometryType") != "ORIGIN_DXDYDZ" or origin.shape != (3,) or np.any(spacing <= 0):
        fail("fields: bad ORIGIN_DXDYDZ geometry")
    names = set()
    for attribute in grid.findall("Attribute"):
        values = resolve(attribute.find("DataItem"), directory, files)
        expected = nodes if attribute.get("AttributeType") == "Scalar" else nodes + (2,)
        if values.shape != expected:
            fail("fields attribute %s: shape %s, expected %s" % (attribute.get("Name"), values.shape, expected))
        names.add(attribute.get("Name"))
    if names != {"solid_fraction", "pressure", "grain_velocity"}:
        fail("fields: attributes %s" % sorted(names))
    return nodes, tuple(origin), tuple(spacing[1:])


def check_series(series, check_grid, directory, files):
    """The frames of one temporal collection: their times, and each grid checked."""
    if series.get("GridType") != "Collection" or series.get("CollectionType") != "Temporal":
        fail("%s: expected a temporal collection" % series.get("Name"))
    times, shapes = [], set()
    for frame, grid in enumerate(series.findall("Grid")):
        times.append(float(grid.find("Time").get("Value")))
        shapes.add(check_grid(grid, directory, files))
        for item in grid.iter("DataItem"):
            source = view_source(item) if item.get("Format") == "HDF" else None
            if source is None:
                continue
            dataset, selected = source
            if selected != frame:
                fail("%s frame %d reads frame %d" % (series.get("Name"), frame, selected))
            h5 = next(iter(files.values()))
            view = h5[item.text.strip().partition(":")[2]][()]
            if not np.array_equal(view.reshape(h5[dataset].shape[1:]), h5[dataset][frame], equal_nan=True):
                fail("%s differs from row %d of %s" % (item.text.strip(), frame, dataset))
    return times, shapes


def check_xdmf(path):
    directory = os.path.dirname(os.path.abspath(path))
    root = ET.parse(path).getroot()
    if root.tag != "Xdmf":
        fail("root element %s" % root.tag)
    series = {grid.get("Name"): grid for grid in root.find("Domain").findall("Grid")}
    if set(series) != {"grains", "fields"}:
        fail("expected the series grains and fields, found %s" % sorted(series))
    files = {}
    grain_times, _ = check_series(series["grains"], check_grains, directory, files)
    field_times, shapes = check_series(series["fields"], check_fields, directory, files)
    (h5,) = files.values()
    if list(h5["time"][()]) != grain_times or grain_times != field_times:
        fail("Time values %s / %s differ from /time %s" % (grain_times, field_times, list(h5["time"][()])))
    grid = h5["grid"].attrs
    expected = ((1, grid["ny"], grid["nx"]), (0.0, grid["origin_m"][1], grid["origin_m"][0]),
                (grid["dy_m"], grid["dx_m"]))
    if shapes != {expected}:
        fail("fields grids %s differ from /grid %s" % (shapes, expected))
    print(len(grain_times))


def main():
    if len(sys.argv) != 3:
        fail(__doc__)
    mode, path = sys.argv[1:]
    if mode == "frames":
        with h5py.File(path, "r") as f:
            print(f["time"].shape[0], f["stats/step"].shape[0])
    elif mode == "xdmf":
        check_xdmf(path)
    else:
        fail(__doc__)


if __name__ == "__main__":
    main()
