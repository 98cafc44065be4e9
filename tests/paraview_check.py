"""Opens a run's XDMF sidecar in ParaView's three XDMF readers and checks what they read against the HDF5 file.

    paraview_check.py RUN.xmf        (with /usr/bin/python3; run by ctest as paraview_readers)

For each of XDMFReader, Xdmf3ReaderS and Xdmf3ReaderT, in a pvpython of its own (so that a
reader that crashes is reported by name, with its exit status): the time steps must be /time,
every frame must hold a grain point set with the arrays velocity, angular_velocity and diameter
and a node grid with solid_fraction, pressure and grain_velocity, and the points, the grid's
origin and spacing and every value must equal the HDF5 datasets bit for bit (the readers copy
the values, they compute nothing). Exit status 0 on success, 77 (ctest's skip) without
pvpython, else 1.
"""

import os
import shutil
import subprocess
import sys

READERS = ("XDMFReader", "Xdmf3ReaderS", "Xdmf3ReaderT")
GRAIN_ARRAYS = {"velocity", "angular_velocity", "diameter"}
FIELD_ARRAYS = {"solid_fraction", "pressure", "grain_velocity"}
SKIP = 77


def fail(message):
    sys.stderr.write(message + "\n")
    sys.exit(1)


def leaves(data):
    """The datasets of a (possibly nested) composite dataset, or the dataset itself."""
    if not data.IsA("vtkCompositeDataSet"):
        return [data]
    found, it = [], data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        found.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return found


def check_in_paraview(reader_name, xmf):
    import h5py
    import numpy as np
    import paraview.simple as pv
    from vtkmodules.util.numpy_support import vtk_to_numpy

    h5_path = os.path.join(os.path.dirname(xmf), os.path.splitext(os.path.basename(xmf))[0] + ".h5")
    if reader_name == "XDMFReader":
        reader = pv.XDMFReader(FileNames=[xmf])
    else:
        reader = getattr(pv, reader_name)(FileName=[xmf])
    reader.UpdatePipelineInformation()
    with h5py.File(h5_path, "r") as h5:
        times = list(h5["time"][()])
        if list(reader.TimestepValues) != times:
            fail("%s: time steps %s, /time %s" % (reader_name, list(reader.TimestepValues), times))
        grid = h5["grid"].attrs
        nx, ny = int(grid["nx"]), int(grid["ny"])
        for frame, time in enumerate(times):
            reader.UpdatePipeline(time)
            grains = fields = None
            for leaf in leaves(pv.servermanager.Fetch(reader)):
                if leaf.IsA("vtkImageData"):
                    fields = leaf
                elif leaf.IsA("vtkPointSet"):
                    grains = leaf
            if grains is None or fields is None:
                fail("%s, frame %d: expected a grain point set and a node grid" % (reader_name, frame))

            def arrays(data, names, where):
                point_data = data.GetPointData()
                found = {point_data.GetArrayName(k) for k in range(point_data.GetNumberOfArrays())}
                if found != names:
                    fail("%s, frame %d, %s: arrays %s, expected %s" % (reader_name, frame, where, sorted(found),
                                                                      sorted(names)))
                return {name: vtk_to_numpy(point_data.GetArray(name)) for name in names}

            def same(name, actual, expected):
                expected = np.asarray(expected)
                if actual.ndim == 2 and actual.shape[1] == 3 and expected.ndim == 2 and expected.shape[1] == 2:
                    same(name + " (z)", actual[:, 2], np.zeros(len(actual)))  # VTK vectors have 3 components
                    actual = actual[:, :2]
                if actual.shape != expected.shape or not np.array_equal(actual, expected):
                    fail("%s, frame %d: %s differs from the HDF5 file (shapes %s, %s)" %
                         (reader_name, frame, name, actual.shape, expected.shape))

            position = h5["particles/position"][frame]
            points = vtk_to_numpy(grains.GetPoints().GetData())
            same("grain positions (x, y)", points[:, :2], position)
            same("grain positions (z)", points[:, 2], np.zeros(len(position)))
            values = arrays(grains, GRAIN_ARRAYS, "grains")
            same("velocity", values["velocity"], h5["particles/velocity"][frame])
            same("angular_velocity", values["angular_velocity"], h5["particles/angular_velocity"][frame])
            same("diameter", values["diameter"], h5["particles/diameter"][()])

            if tuple(fields.GetDimensions()) != (nx, ny, 1):
                fail("%s, frame %d: grid of %s nodes, /grid has (%d, %d, 1)" %
                     (reader_name, frame, fields.GetDimensions(), nx, ny))
            same("grid origin", np.array(fields.GetOrigin()[:2]), grid["origin_m"])
            same("grid spacing", np.array(fields.GetSpacing()[:2]), np.array([grid["dx_m"], grid["dy_m"]]))
            values = arrays(fields, FIELD_ARRAYS, "fields")
            for name in ("solid_fraction", "pressure"):
                same(name, values[name], h5["fields/" + name][frame].reshape(-1))
            same("grain_velocity", values["grain_velocity"], h5["fields/grain_velocity"][frame].reshape(-1, 2))
    print("%s: %d time steps, grains %s, fields %s equal to the HDF5 file" %
          (reader_name, len(times), sorted(GRAIN_ARRAYS), sorted(FIELD_ARRAYS)))


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--reader":
        check_in_paraview(sys.argv[2], os.path.abspath(sys.argv[3]))
        return
    if len(sys.argv) != 2:
        fail(__doc__)
    pvpython = shutil.which("pvpython")
    if pvpython is None:
        print("SKIP: pvpython not found; ParaView's Python is installed by scripts/setup.sh --paraview")
        sys.exit(SKIP)
    xmf = os.path.abspath(sys.argv[1])
    for reader in READERS:
        done = subprocess.run([pvpython, "--force-offscreen-rendering", os.path.abspath(__file__), "--reader", reader,
                               xmf], capture_output=True, text=True, timeout=300)
        if done.returncode != 0:
            fail("%s failed with exit status %d (139: a segmentation fault):\n%s%s" %
                 (reader, done.returncode, done.stdout[-2000:], done.stderr[-4000:]))
        print(done.stdout.strip())


if __name__ == "__main__":
    main()
