#pragma once
// The XDMF sidecar of an output file (run.xmf beside run.h5): light XML that tells ParaView
// (its "XDMF Reader") and VisIt how to read the HDF5 datasets as a time series. Two temporal
// collections with one grid per frame: "grains", a Polyvertex point set with velocity,
// angular_velocity and diameter, and "fields", the node grid as a 3DCoRectMesh one node thick
// with solid_fraction, pressure and grain_velocity. Every array of a frame is a plain HDF
// DataItem naming that frame's view (/xdmf/frame_<k>/...), a virtual dataset that reads as row k
// of the (frames, ...) dataset: ParaView's Xdmf3 readers cannot read HyperSlab DataItems (5.11
// crashes on them), and views read the same in all three of its XDMF readers. The sidecar and
// the views hold no data.
// docs/output-format.md shows it.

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

/// A view of one frame's row of a frame dataset, in the shape the sidecar states for it (the
/// node fields keep a leading axis of 1, the z of their one-node-thick grid).
struct XdmfFrameView {
  std::string view;    ///< /xdmf/frame_<frame><dataset>, e.g. /xdmf/frame_3/fields/pressure
  std::string source;  ///< the (frames, ...) dataset, e.g. /fields/pressure
  std::vector<std::size_t> shape;
};

/// The views the sidecar reads frame `frame` through, for a grid and grain count.
std::vector<XdmfFrameView> xdmf_frame_views(std::size_t frame, const OutputGrid& grid, std::size_t grain_count);

/// The sidecar's path for an HDF5 path: its extension replaced by .xmf (run.h5 → run.xmf).
std::string xdmf_path_for(const std::string& hdf5_path);

}  // namespace grt
