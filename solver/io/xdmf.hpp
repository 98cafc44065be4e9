#pragma once
// The XDMF sidecar of an output file (run.xmf beside run.h5): light XML that tells ParaView
// (its "XDMF Reader") and VisIt how to read the HDF5 datasets as a time series. Two temporal
// collections with one grid per frame: "grains", a Polyvertex point set with velocity and
// diameter, and "fields", the node grid as a 3DCoRectMesh one node thick with solid_fraction,
// pressure and grain_velocity. Every array is a HyperSlab DataItem selecting that frame's row of
// the (frames, ...) HDF5 dataset, so the sidecar holds no data. docs/output-format.md shows it.

#include <string>
#include <vector>

#include "solver/io/output_file.hpp"

namespace grt {

/// What the sidecar describes: the datasets OutputFile writes, with their current frame count.
struct XdmfSeries {
  std::string hdf5_file;  ///< as written into the DataItems: relative to the .xmf (its file name)
  OutputGrid grid;
  std::size_t grain_count = 0;
  int real_bytes = 8;           ///< 8 or 4: the precision of the Real datasets
  std::vector<double> times_s;  ///< one per frame in the file
};

/// The XDMF 2 document for `series`.
std::string xdmf_document(const XdmfSeries& series);

/// Writes the document to `xmf_path` atomically (a temporary file beside it, then rename), so
/// a reader never sees a half-written sidecar. Throws FileError.
void write_xdmf(const std::string& xmf_path, const XdmfSeries& series);

/// The sidecar's path for an HDF5 path: its extension replaced by .xmf (run.h5 → run.xmf).
std::string xdmf_path_for(const std::string& hdf5_path);

}  // namespace grt
