#pragma once
// The output of a run: one HDF5 file (layout and units: docs/output-format.md) that grows
// frame by frame and is flushed after each, so a run that is killed leaves a readable file,
// plus an XDMF sidecar beside it that ParaView opens as a time series. Host-side only: the
// time loop copies device data into host arrays and hands them over as ArrayRef.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "kernels/types/precision.hpp"
#include "solver/io/file_io.hpp"

namespace grt {

namespace build {
struct Info;
}
namespace h5 {
class File;
}  // namespace h5
struct FrameAnalysis;
class OutputDatasets;
class AnalysisWriter;

/// Root attribute format_version. Raised when a reader of the old layout would misread a file.
inline constexpr int output_format_version = 1;

/// What produced the run; the root attributes of the file.
struct RunMetadata {
  std::string program_version;
  std::string git_revision;
  std::string backend;  ///< the default execution space, e.g. "OpenMP", "Cuda"
  int threads = 0;      ///< its concurrency
  std::string precision = precision_name;
  std::uint64_t seed = 0;
  std::string scene_toml;  ///< the fully resolved scene

  /// Version, revision, backend, threads and precision from the build's own report.
  static RunMetadata for_build(const build::Info& info, std::uint64_t seed, std::string scene_toml);
};

/// The node grid as stored in /grid: nodes at (origin_x + i·dx, origin_y + j·dy),
/// i = 0..nx−1, j = 0..ny−1. Node fields are row-major (j, i): index j·nx + i.
struct OutputGrid {
  int nx = 0;
  int ny = 0;
  double dx_m = 0.0;
  double dy_m = 0.0;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;

  std::size_t node_count() const { return std::size_t(nx) * std::size_t(ny); }
};

/// Everything fixed for the whole run.
struct OutputSetup {
  RunMetadata run;
  OutputGrid grid;
  ArrayRef<Real> grain_diameter_m;       ///< N; the grain count of every frame
  std::vector<std::string> phase_names;  ///< columns of /stats/phase_wall_time_s; empty: no such dataset
  bool force = false;                    ///< overwrite an existing file (and sidecar)
  bool write_xdmf = true;                ///< keep the .xmf sidecar up to date after every frame
};

/// One output frame, host arrays, row-major. Grain and node vectors are interleaved (x, y) pairs:
/// position_m[2·k] = x of grain k. A Kokkos View<Real*[2]> host mirror is laid out like that
/// only with LayoutRight; a CUDA View's default LayoutLeft must be deep-copied into one first.
struct OutputFrame {
  double time_s = 0.0;
  std::int64_t step = 0;
  ArrayRef<Real> solid_fraction;          ///< ny·nx
  ArrayRef<double> pressure_pa;           ///< ny·nx, absolute pressure P (not P − P₀)
  ArrayRef<Real> grain_velocity_mps;      ///< ny·nx·2, the node field u
  ArrayRef<Real> position_m;              ///< N·2
  ArrayRef<Real> velocity_mps;            ///< N·2
  ArrayRef<Real> angular_velocity_radps;  ///< N (rad/s, counter-clockwise)
};

/// Solver statistics of one time step (one row of /stats).
struct StepStats {
  std::int64_t step = 0;
  double time_s = 0.0;  ///< simulated time at the end of the step
  double dt_s = 0.0;
  double max_speed_mps = 0.0;  ///< of the fastest grain after the step
  /// of grains within reach of each other or of a wall, after the step; NaN if the step limit does not use it
  double max_closing_speed_mps = std::numeric_limits<double>::quiet_NaN();
  std::int32_t contact_iterations = 0;
  double contact_residual_m = 0.0;       ///< natural residual × Δt of the last sweep (m)
  double contact_gap_violation_m = 0.0;  ///< largest overlap beyond its target left by the solve (m)
  std::int32_t pressure_iterations = 0;
  double pressure_residual = 0.0;
  double max_overlap_m = 0.0;  ///< largest grain–grain or grain–wall overlap
  double gas_content_Pa_m2 = std::numeric_limits<double>::quiet_NaN();  ///< Σ φ P A after the step; NaN with gas off
  std::vector<double> phase_wall_time_s;  ///< one per OutputSetup::phase_names, or empty (stored as NaN)
};

/// One row of /analysis (the paper's measures on one frame, docs/analysis.md).
struct AnalysisRecord {
  double time_s = 0.0;
  std::int64_t step = 0;
  ArrayRef<double> interface_height_m;  ///< nx, y(x) per node column
  ArrayRef<double> interface_spectrum;  ///< nk, power of y(x) − mean per k of /analysis/k_per_m (m²)
  double mean_k_per_m = 0.0;            ///< ⟨k⟩ of the line-averaged spectrum of ρ
  double sigma_k_per_m = 0.0;           ///< its σ_k
  double interface_peak_k_per_m = 0.0;  ///< k of the largest interface_spectrum entry
};

/// The row of one analysed frame (docs/analysis.md, "In the output file"); it refers to the
/// arrays of `analysis`, which must outlive it.
AnalysisRecord analysis_record(double time_s, std::int64_t step, const FrameAnalysis& analysis);

class OutputFile {
 public:
  /// Creates the file and writes the root attributes, /grid and /particles/diameter. An existing
  /// file (or sidecar) is left untouched and FileError thrown unless setup.force is set.
  OutputFile(const std::string& path, const OutputSetup& setup);
  /// Closes the file if close() was not called; errors are swallowed (call close() to see them).
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Appends one frame to /time, /step, /fields/... and /particles/..., writes the pending
  /// statistics, rewrites the XDMF sidecar and flushes. Throws FileError (naming the dataset) if
  /// an array has the wrong size.
  void append_frame(const OutputFrame& frame);

  /// Queues one row of /stats; rows reach the file at the next frame, analysis row, flush() or
  /// close(), so a killed run loses at most the steps since its last frame.
  void append_step_stats(const StepStats& stats);

  /// Creates the /analysis group (AnalysisWriter) for spectra over k_per_m and interfaces drawn
  /// at interface_threshold, then flushes; once, before the first append_analysis.
  void start_analysis(ArrayRef<double> k_per_m, double interface_threshold);
  /// Appends one row to the /analysis datasets (AnalysisWriter::append), then flushes.
  void append_analysis(const AnalysisRecord& record);

  /// Appends one row to the extendible dataset `name` (an absolute path), created at the first
  /// row with shape (0, row.size) and the given units; later rows must have the same length.
  void append_row(const std::string& name, ArrayRef<double> row, const std::string& units);
  /// Appends one value to the extendible 1-D dataset `name`, created at the first value.
  void append_value(const std::string& name, double value, const std::string& units);

  /// Writes the queued statistics and flushes the file (H5Fflush).
  void flush();
  /// flush(), then closes the file; throws FileError if HDF5 cannot.
  void close();

  const std::string& path() const { return path_; }
  const std::string& xdmf_path() const { return xdmf_path_; }
  std::size_t frame_count() const { return times_s_.size(); }
  std::size_t grain_count() const { return grain_count_; }

 private:
  struct StatsColumns;
  void write_header(const OutputSetup& setup);
  void write_pending_stats();
  void write_xdmf() const;

  std::string path_;
  std::string xdmf_path_;
  bool write_xdmf_ = true;
  OutputGrid grid_;
  std::size_t grain_count_ = 0;
  std::size_t phase_count_ = 0;
  std::vector<double> times_s_;
  std::unique_ptr<h5::File> file_;
  std::unique_ptr<OutputDatasets> datasets_;  ///< all but those of analysis_
  std::unique_ptr<AnalysisWriter> analysis_;
  std::unique_ptr<StatsColumns> pending_stats_;
};

/// Writes the /analysis group of an output file (docs/output-format.md): its wave numbers
/// k_per_m, the attribute interface_threshold and one row per analysed frame. The one writer of
/// that layout: OutputFile uses it during a run, replace_analysis() on an existing file.
class AnalysisWriter {
 public:
  /// Writes <group>/k_per_m and the attribute interface_threshold of the group and creates the
  /// empty row datasets, for interfaces of nx columns; `group` ("/analysis" in a finished file)
  /// must not hold them yet.
  AnalysisWriter(h5::File& file, const std::string& group, std::size_t nx, ArrayRef<double> k_per_m,
                 double interface_threshold);
  ~AnalysisWriter();
  AnalysisWriter(const AnalysisWriter&) = delete;
  AnalysisWriter& operator=(const AnalysisWriter&) = delete;

  /// Appends to <group>/time_s, step, interface_height_m, interface_spectrum, mean_k_per_m,
  /// sigma_k_per_m and interface_peak_k_per_m (time_s last, as /time of a frame). Throws
  /// FileError, naming the dataset, if an array has the wrong size. Does not flush.
  void append(const AnalysisRecord& record);

 private:
  std::unique_ptr<OutputDatasets> datasets_;
  std::string prefix_;  ///< the group's name and "/"
};

/// Replaces the /analysis group of the existing output file `path` by one that holds `records`
/// (one per analysed frame), written by AnalysisWriter, and closes the file. The old group is
/// removed first, so that the new one reuses its space, and the new one is written under
/// another name and renamed to /analysis once complete: if a write fails the file is a valid
/// output without /analysis, never one with a partial group. Nothing but /analysis is touched.
/// Throws FileError if the file cannot be opened for writing or is not a grt-kokkos output file
/// (both before anything is changed), or if a write fails.
void replace_analysis(const std::string& path, ArrayRef<double> k_per_m, double interface_threshold,
                      const std::vector<AnalysisRecord>& records);

/// Reads an output file back: its grid, frame times and the solid fraction of any frame (what
/// `grt-kokkos analyze` needs). Works on a file still being written; it sees the frames flushed
/// before it was opened.
class OutputReader {
 public:
  /// Throws FileError if the file cannot be opened, is not a grt-kokkos output file, has a
  /// format_version newer than this program's, or a grid (at least 1 x 1 nodes, finite spacings
  /// > 0), /time, /step, /particles/diameter and /fields/solid_fraction that do not fit each
  /// other, or does not hold its frames' solid fraction (h5::File::require_stored).
  explicit OutputReader(const std::string& path);
  ~OutputReader();
  OutputReader(const OutputReader&) = delete;
  OutputReader& operator=(const OutputReader&) = delete;

  const std::string& path() const { return path_; }
  int format_version() const { return format_version_; }
  const OutputGrid& grid() const { return grid_; }
  std::size_t frame_count() const { return frame_count_; }
  std::size_t grain_count() const { return grain_count_; }
  std::string scene_toml() const;
  std::vector<double> time_s() const;
  std::vector<std::int64_t> steps() const;
  /// ny·nx values, row-major (j, i), of /fields/solid_fraction[frame], as double whatever the
  /// file's precision (the conversion from float is exact).
  std::vector<double> solid_fraction(std::size_t frame) const;
  /// The root attribute grain_diameter_m.
  double grain_diameter_m() const;
  /// Whether the file holds the dataset `name` ("/analysis/mean_k_per_m").
  bool has_dataset(const std::string& name) const;
  /// Every value of a floating-point dataset, row-major, as double; with its shape in `shape`
  /// if given. For the series of /analysis and /stats.
  std::vector<double> doubles(const std::string& name, std::vector<std::size_t>* shape = nullptr) const;

 private:
  std::string path_;
  std::unique_ptr<h5::File> file_;
  int format_version_ = 0;
  OutputGrid grid_;
  std::size_t frame_count_ = 0;
  std::size_t grain_count_ = 0;
};

}  // namespace grt
