#include "solver/io/output_file.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include "solver/analysis/frame_analysis.hpp"
#include "solver/io/build_info.hpp"
#include "solver/io/hdf5_io.hpp"
#include "solver/io/xdmf.hpp"

namespace grt {
namespace {

constexpr const char* output_format_name = "grt-kokkos output";
constexpr std::size_t vector_components = 2;  // (x, y)

void refuse_to_overwrite(const std::string& path) {
  std::error_code ignored;
  if (std::filesystem::exists(std::filesystem::symlink_status(path, ignored)))
    throw FileError(path + ": exists; refusing to overwrite it (use --force to replace it)");
}

void validate(const std::string& path, const OutputGrid& grid) {
  const bool positive_spacing =
      grid.dx_m > 0.0 && grid.dy_m > 0.0 && std::isfinite(grid.dx_m) && std::isfinite(grid.dy_m);
  if (grid.nx < 1 || grid.ny < 1 || !positive_spacing)
    throw std::invalid_argument(path + ": invalid grid " + std::to_string(grid.nx) + " x " + std::to_string(grid.ny) +
                                " nodes at " + std::to_string(grid.dx_m) + " x " + std::to_string(grid.dy_m) + " m");
}

double mean_of(ArrayRef<Real> values) {
  if (values.size == 0) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::size_t k = 0; k < values.size; ++k) sum += double(values.data[k]);
  return sum / double(values.size);
}

h5::Shape to_shape(const std::vector<std::size_t>& extents) {
  return h5::Shape(extents.begin(), extents.end());
}

void describe(h5::File& file, const std::string& name, const std::string& units, const std::string& description) {
  file.set_attribute(name, "units", units);
  if (!description.empty()) file.set_attribute(name, "description", description);
}

/// Throws FileError unless `file` is a grt-kokkos output file that this program can read;
/// returns its format_version.
int checked_format_version(const h5::File& file) {
  if (!file.has_attribute("/", "format") || file.string_attribute("/", "format") != output_format_name)
    file.fail("", "not a grt-kokkos output file");
  const int version = file.attribute<std::int32_t>("/", "format_version");
  if (version > output_format_version)
    file.fail("", "format_version " + std::to_string(version) + " is newer than this program reads (" +
                      std::to_string(output_format_version) + ")");
  return version;
}

OutputGrid read_grid(const h5::File& file) {
  OutputGrid grid;
  grid.nx = file.attribute<std::int32_t>("/grid", "nx");
  grid.ny = file.attribute<std::int32_t>("/grid", "ny");
  grid.dx_m = file.attribute<double>("/grid", "dx_m");
  grid.dy_m = file.attribute<double>("/grid", "dy_m");
  const auto origin = file.attribute_values<double>("/grid", "origin_m");
  if (origin.size() != 2) file.fail("/grid attribute origin_m", "expected 2 values");
  grid.origin_x_m = origin[0];
  grid.origin_y_m = origin[1];
  return grid;
}

const std::string analysis_group = "/analysis";

}  // namespace

/// The extendible datasets one writer appends to, by absolute name, each described by the
/// attributes units and description (docs/output-format.md, Conventions).
class OutputDatasets {
 public:
  explicit OutputDatasets(h5::File& file) : file_(file) {}

  template <class T>
  void create(const std::string& name, const std::vector<std::size_t>& row_shape, const std::string& units,
              const std::string& description) {
    auto dataset =
        std::make_unique<h5::ExtendibleDataset>(h5::ExtendibleDataset::create<T>(file_, name, to_shape(row_shape)));
    describe(file_, name, units, description);
    datasets_[name] = std::move(dataset);
  }

  bool contains(const std::string& name) const { return datasets_.count(name) > 0; }
  std::size_t row_elements(const std::string& name) const { return std::size_t(at(name).row_elements()); }

  /// Appends row_count rows from `values`, which the caller has sized.
  template <class T>
  void append(const std::string& name, const T* values, std::size_t row_count) {
    h5::ExtendibleDataset& dataset = at(name);
    if (!dataset.holds<T>()) throw FileError(file_.path() + ": " + name + ": appending values of another type");
    dataset.append(values, row_count);
  }

  /// append() after checking that `values` fills exactly row_count rows.
  template <class T>
  void append_rows(const std::string& name, ArrayRef<T> values, std::size_t row_count) {
    check_size(name, values.size, row_elements(name) * row_count);
    append(name, values.data, row_count);
  }

  void check_size(const std::string& name, std::size_t actual, std::size_t expected) const {
    if (actual != expected)
      throw FileError(file_.path() + ": " + name + ": expected " + std::to_string(expected) + " values, got " +
                      std::to_string(actual));
  }

  /// Forgets the datasets (closing them), e.g. before the file is closed.
  void clear() { datasets_.clear(); }

 private:
  h5::ExtendibleDataset& at(const std::string& name) const {
    const auto found = datasets_.find(name);
    if (found == datasets_.end()) throw FileError(file_.path() + ": " + name + ": no such dataset open for appending");
    return *found->second;
  }

  h5::File& file_;
  std::map<std::string, std::unique_ptr<h5::ExtendibleDataset>> datasets_;
};

AnalysisRecord analysis_record(double time_s, std::int64_t step, const FrameAnalysis& analysis) {
  AnalysisRecord record;
  record.time_s = time_s;
  record.step = step;
  record.interface_height_m = analysis.interface.height_m;
  record.interface_spectrum = analysis.interface_spectrum;
  record.mean_k_per_m = analysis.solid_fraction_moments.mean_k_per_m;
  record.sigma_k_per_m = analysis.solid_fraction_moments.sigma_k_per_m;
  record.interface_peak_k_per_m = analysis.interface_moments.peak_k_per_m;
  return record;
}

/// /stats rows not yet in the file, one vector per column.
struct OutputFile::StatsColumns {
  std::vector<std::int64_t> step;
  std::vector<double> time_s, dt_s, max_speed_mps, max_closing_speed_mps, contact_residual_m, contact_gap_violation_m,
      pressure_residual, max_overlap_m, gas_content_Pa_m2;
  std::vector<std::int32_t> contact_iterations, pressure_iterations;
  std::vector<double> phase_wall_time_s;  // rows × phases

  std::size_t rows() const { return step.size(); }
  void clear() { *this = StatsColumns(); }
};

RunMetadata RunMetadata::for_build(const build::Info& info, std::uint64_t seed, std::string scene_toml) {
  RunMetadata run;
  run.program_version = info.version;
  run.git_revision = info.git_revision;
  run.backend = info.default_execution_space;
  run.threads = info.threads;
  run.precision = info.precision;
  run.seed = seed;
  run.scene_toml = std::move(scene_toml);
  return run;
}

OutputFile::OutputFile(const std::string& path, const OutputSetup& setup)
    : path_(path),
      xdmf_path_(xdmf_path_for(path)),
      write_xdmf_(setup.write_xdmf),
      grid_(setup.grid),
      grain_count_(setup.grain_diameter_m.size),
      phase_count_(setup.phase_names.size()),
      pending_stats_(std::make_unique<StatsColumns>()) {
  validate(path_, grid_);
  if (!setup.force) {
    refuse_to_overwrite(path_);
    if (write_xdmf_) refuse_to_overwrite(xdmf_path_);
  }
  file_ = std::make_unique<h5::File>(path_,
                                     setup.force ? h5::File::Mode::create_truncate : h5::File::Mode::create_exclusive);
  datasets_ = std::make_unique<OutputDatasets>(*file_);
  try {
    if (setup.force) remove_file_quietly(xdmf_path_);  // it described the file just replaced
    write_header(setup);
    file_->flush();
  } catch (...) {
    datasets_.reset();
    file_.reset();
    remove_file_quietly(path_);  // ours: created above, so nothing of the user's is lost
    throw;
  }
}

OutputFile::~OutputFile() {
  try {
    if (file_ && file_->is_open()) close();
  } catch (...) {
    // A destructor must not throw; close() reports the same error to a caller who asks.
  }
}

void OutputFile::write_header(const OutputSetup& setup) {
  h5::File& file = *file_;
  const RunMetadata& run = setup.run;
  file.set_attribute("/", "format", std::string(output_format_name));
  file.set_attribute<std::int32_t>("/", "format_version", output_format_version);
  file.set_attribute("/", "program_version", run.program_version);
  file.set_attribute("/", "git_revision", run.git_revision);
  file.set_attribute("/", "backend", run.backend);
  file.set_attribute<std::int32_t>("/", "threads", run.threads);
  file.set_attribute("/", "precision", run.precision);
  file.set_attribute<std::uint64_t>("/", "seed", run.seed);
  file.set_attribute<double>("/", "grain_diameter_m", mean_of(setup.grain_diameter_m));
  file.set_attribute("/", "scene", run.scene_toml);

  file.create_group("/grid");
  file.set_attribute<std::int32_t>("/grid", "nx", grid_.nx);
  file.set_attribute<std::int32_t>("/grid", "ny", grid_.ny);
  file.set_attribute<double>("/grid", "dx_m", grid_.dx_m);
  file.set_attribute<double>("/grid", "dy_m", grid_.dy_m);
  file.set_attribute("/grid", "origin_m", std::vector<double>{grid_.origin_x_m, grid_.origin_y_m});

  file.write<Real>("/particles/diameter", setup.grain_diameter_m.data, {grain_count_});
  describe(file, "/particles/diameter", "m", "grain diameter d, (grain)");

  OutputDatasets& datasets = *datasets_;
  const std::size_t nx = std::size_t(grid_.nx), ny = std::size_t(grid_.ny), n = grain_count_;
  datasets.create<double>("/time", {}, "s", "simulated time of each frame, (frame)");
  datasets.create<std::int64_t>("/step", {}, "1", "time step number of each frame, (frame)");
  datasets.create<Real>("/fields/solid_fraction", {ny, nx}, "1", "solid fraction rho at the nodes, (frame, j, i)");
  datasets.create<double>("/fields/pressure", {ny, nx}, "Pa", "absolute gas pressure P at the nodes, (frame, j, i)");
  datasets.create<Real>("/fields/grain_velocity", {ny, nx, vector_components}, "m/s",
                        "grain velocity field u at the nodes, (frame, j, i, component x|y)");
  datasets.create<Real>("/particles/position", {n, vector_components}, "m",
                        "grain centres, (frame, grain, component x|y)");
  datasets.create<Real>("/particles/velocity", {n, vector_components}, "m/s",
                        "grain velocities, (frame, grain, component x|y)");
  datasets.create<Real>("/particles/angular_velocity", {n}, "rad/s",
                        "grain angular velocities, counter-clockwise positive, (frame, grain)");

  datasets.create<std::int64_t>("/stats/step", {}, "1", "time step number, (step)");
  datasets.create<double>("/stats/time_s", {}, "s", "simulated time at the end of the step, (step)");
  datasets.create<double>("/stats/dt_s", {}, "s", "time step, (step)");
  datasets.create<double>("/stats/max_speed_mps", {}, "m/s",
                          "speed of the fastest grain after the step, which bounds the next adaptive step, (step)");
  datasets.create<double>("/stats/max_closing_speed_mps", {}, "m/s",
                          "largest closing speed of grains within reach of each other or of a wall after the step, "
                          "which bounds the next adaptive step with time.step_limit = closing_speed; NaN with "
                          "fastest_grain, (step)");
  datasets.create<std::int32_t>("/stats/contact_iterations", {}, "1", "contact sweeps, (step)");
  datasets.create<double>("/stats/contact_residual_m", {}, "m",
                          "natural residual of the last contact sweep times the step: the largest gap error, (step)");
  datasets.create<double>("/stats/contact_gap_violation_m", {}, "m",
                          "largest overlap beyond its target that the contact solve left the step to make, (step)");
  datasets.create<std::int32_t>("/stats/pressure_iterations", {}, "1", "pressure solver iterations, (step)");
  datasets.create<double>("/stats/pressure_residual", {}, "1", "pressure solver residual, (step)");
  datasets.create<double>("/stats/max_overlap_m", {}, "m",
                          "largest overlap of two grains or a grain and a wall, (step)");
  datasets.create<double>("/stats/gas_content_Pa_m2", {}, "Pa m^2",
                          "gas content sum of porosity x pressure x control area, conserved in the closed cell; "
                          "NaN with the gas off, (step)");
  if (phase_count_ > 0) {
    datasets.create<double>("/stats/phase_wall_time_s", {phase_count_}, "s",
                            "wall time of each phase of the step, phases named in attribute 'phases', (step, phase)");
    file.set_attribute("/stats/phase_wall_time_s", "phases", setup.phase_names);
  }
}

void OutputFile::append_frame(const OutputFrame& frame) {
  const std::size_t nodes = grid_.node_count(), vectors = vector_components;
  OutputDatasets& datasets = *datasets_;
  datasets.check_size("/fields/solid_fraction", frame.solid_fraction.size, nodes);
  datasets.check_size("/fields/pressure", frame.pressure_pa.size, nodes);
  datasets.check_size("/fields/grain_velocity", frame.grain_velocity_mps.size, nodes * vectors);
  datasets.check_size("/particles/position", frame.position_m.size, grain_count_ * vectors);
  datasets.check_size("/particles/velocity", frame.velocity_mps.size, grain_count_ * vectors);
  datasets.check_size("/particles/angular_velocity", frame.angular_velocity_radps.size, grain_count_);

  datasets.append("/fields/solid_fraction", frame.solid_fraction.data, 1);
  datasets.append("/fields/pressure", frame.pressure_pa.data, 1);
  datasets.append("/fields/grain_velocity", frame.grain_velocity_mps.data, 1);
  datasets.append("/particles/position", frame.position_m.data, 1);
  datasets.append("/particles/velocity", frame.velocity_mps.data, 1);
  datasets.append("/particles/angular_velocity", frame.angular_velocity_radps.data, 1);
  if (write_xdmf_)
    for (const XdmfFrameView& v : xdmf_frame_views(times_s_.size(), grid_, grain_count_))
      file_->create_row_view(v.view, v.source, times_s_.size(), to_shape(v.shape));
  // /time last: a reader counts a frame as complete once its time is there.
  datasets.append("/step", &frame.step, 1);
  datasets.append("/time", &frame.time_s, 1);
  times_s_.push_back(frame.time_s);
  flush();
  if (write_xdmf_) write_xdmf();
}

void OutputFile::append_step_stats(const StepStats& stats) {
  const std::size_t phases = stats.phase_wall_time_s.size();
  if (phases != 0 && phases != phase_count_)
    throw FileError(path_ + ": /stats/phase_wall_time_s: expected " + std::to_string(phase_count_) +
                    " phase times, got " + std::to_string(phases));
  StatsColumns& rows = *pending_stats_;
  rows.step.push_back(stats.step);
  rows.time_s.push_back(stats.time_s);
  rows.dt_s.push_back(stats.dt_s);
  rows.max_speed_mps.push_back(stats.max_speed_mps);
  rows.max_closing_speed_mps.push_back(stats.max_closing_speed_mps);
  rows.contact_iterations.push_back(stats.contact_iterations);
  rows.contact_residual_m.push_back(stats.contact_residual_m);
  rows.contact_gap_violation_m.push_back(stats.contact_gap_violation_m);
  rows.pressure_iterations.push_back(stats.pressure_iterations);
  rows.pressure_residual.push_back(stats.pressure_residual);
  rows.max_overlap_m.push_back(stats.max_overlap_m);
  rows.gas_content_Pa_m2.push_back(stats.gas_content_Pa_m2);
  if (phases != 0)
    rows.phase_wall_time_s.insert(rows.phase_wall_time_s.end(), stats.phase_wall_time_s.begin(),
                                  stats.phase_wall_time_s.end());
  else
    rows.phase_wall_time_s.insert(rows.phase_wall_time_s.end(), phase_count_, std::numeric_limits<double>::quiet_NaN());
}

void OutputFile::write_pending_stats() {
  StatsColumns& rows = *pending_stats_;
  const std::size_t count = rows.rows();
  if (count == 0) return;
  OutputDatasets& datasets = *datasets_;
  datasets.append("/stats/step", rows.step.data(), count);
  datasets.append("/stats/time_s", rows.time_s.data(), count);
  datasets.append("/stats/dt_s", rows.dt_s.data(), count);
  datasets.append("/stats/max_speed_mps", rows.max_speed_mps.data(), count);
  datasets.append("/stats/max_closing_speed_mps", rows.max_closing_speed_mps.data(), count);
  datasets.append("/stats/contact_iterations", rows.contact_iterations.data(), count);
  datasets.append("/stats/contact_residual_m", rows.contact_residual_m.data(), count);
  datasets.append("/stats/contact_gap_violation_m", rows.contact_gap_violation_m.data(), count);
  datasets.append("/stats/pressure_iterations", rows.pressure_iterations.data(), count);
  datasets.append("/stats/pressure_residual", rows.pressure_residual.data(), count);
  datasets.append("/stats/max_overlap_m", rows.max_overlap_m.data(), count);
  datasets.append("/stats/gas_content_Pa_m2", rows.gas_content_Pa_m2.data(), count);
  if (phase_count_ > 0) datasets.append("/stats/phase_wall_time_s", rows.phase_wall_time_s.data(), count);
  rows.clear();
}

void OutputFile::start_analysis(ArrayRef<double> k_per_m, double interface_threshold) {
  if (analysis_) throw FileError(path_ + ": " + analysis_group + ": already started");
  analysis_ =
      std::make_unique<AnalysisWriter>(*file_, analysis_group, std::size_t(grid_.nx), k_per_m, interface_threshold);
  flush();
}

void OutputFile::append_analysis(const AnalysisRecord& record) {
  if (!analysis_) throw FileError(path_ + ": " + analysis_group + ": start_analysis was not called");
  analysis_->append(record);
  flush();
}

void OutputFile::append_row(const std::string& name, ArrayRef<double> row, const std::string& units) {
  if (!datasets_->contains(name)) datasets_->create<double>(name, {row.size}, units, "");
  datasets_->append_rows(name, row, 1);
}

void OutputFile::append_value(const std::string& name, double value, const std::string& units) {
  if (!datasets_->contains(name)) datasets_->create<double>(name, {}, units, "");
  datasets_->append_rows(name, ArrayRef<double>(&value, 1), 1);
}

void OutputFile::flush() {
  if (!file_ || !file_->is_open()) throw FileError(path_ + ": already closed");
  write_pending_stats();
  file_->flush();
}

void OutputFile::close() {
  flush();
  datasets_->clear();
  analysis_.reset();
  file_->close();
}

void OutputFile::write_xdmf() const {
  XdmfSeries series;
  series.hdf5_file = std::filesystem::path(path_).filename().string();
  series.grid = grid_;
  series.grain_count = grain_count_;
  series.real_bytes = int(sizeof(Real));
  series.times_s = times_s_;
  grt::write_xdmf(xdmf_path_, series);
}

OutputReader::OutputReader(const std::string& path)
    : path_(path), file_(std::make_unique<h5::File>(path, h5::File::Mode::read_only)) {
  const h5::File& file = *file_;
  format_version_ = checked_format_version(file);
  grid_ = read_grid(file);
  try {
    validate(path, grid_);
  } catch (const std::invalid_argument&) {
    file.fail("/grid", "nx = " + std::to_string(grid_.nx) + ", ny = " + std::to_string(grid_.ny) +
                           ", dx_m = " + std::to_string(grid_.dx_m) + ", dy_m = " + std::to_string(grid_.dy_m) +
                           ": expected at least 1 x 1 nodes at finite spacings > 0");
  }
  const auto rows_of = [&](const std::string& name, std::size_t rank) {
    const h5::Shape dims = file.shape(name);
    if (dims.size() != rank) file.fail(name, "expected a " + std::to_string(rank) + "-D dataset");
    return std::size_t(dims[0]);
  };
  frame_count_ = rows_of("/time", 1);
  grain_count_ = rows_of("/particles/diameter", 1);
  // Each frame's datasets are appended before its time (OutputFile::append_frame).
  if (rows_of("/step", 1) < frame_count_) file.fail("/step", "fewer rows than /time has frames");
  const h5::Shape rho = file.shape("/fields/solid_fraction");
  if (rho.size() != 3 || rho[0] < frame_count_ || rho[1] != std::size_t(grid_.ny) || rho[2] != std::size_t(grid_.nx))
    file.fail("/fields/solid_fraction", "expected (frames, ny, nx) = (at least " + std::to_string(frame_count_) + ", " +
                                            std::to_string(grid_.ny) + ", " + std::to_string(grid_.nx) + ")");
  file.require_stored("/fields/solid_fraction", 0, frame_count_);
}

OutputReader::~OutputReader() = default;

std::string OutputReader::scene_toml() const {
  return file_->string_attribute("/", "scene");
}

std::vector<double> OutputReader::time_s() const {
  auto times = file_->read<double>("/time");
  times.resize(frame_count_);  // frames appended after opening are not this reader's
  return times;
}

std::vector<std::int64_t> OutputReader::steps() const {
  auto steps = file_->read<std::int64_t>("/step");
  steps.resize(frame_count_);
  return steps;
}

std::vector<double> OutputReader::solid_fraction(std::size_t frame) const {
  if (frame >= frame_count_)
    file_->fail("/fields/solid_fraction",
                "frame " + std::to_string(frame) + " out of range (" + std::to_string(frame_count_) + " frames)");
  std::vector<double> values(grid_.node_count());
  file_->read_rows<double>("/fields/solid_fraction", frame, 1, values.data());
  return values;
}

double OutputReader::grain_diameter_m() const {
  return file_->attribute<double>("/", "grain_diameter_m");
}

bool OutputReader::has_dataset(const std::string& name) const {
  return file_->exists(name);
}

std::vector<double> OutputReader::doubles(const std::string& name, std::vector<std::size_t>* shape) const {
  if (shape != nullptr) {
    const h5::Shape dims = file_->shape(name);
    shape->assign(dims.begin(), dims.end());
  }
  return file_->read<double>(name);
}

AnalysisWriter::AnalysisWriter(h5::File& file, const std::string& group, std::size_t nx, ArrayRef<double> k_per_m,
                               double interface_threshold)
    : datasets_(std::make_unique<OutputDatasets>(file)), prefix_(group + "/") {
  file.write<double>(prefix_ + "k_per_m", k_per_m.data, {k_per_m.size});
  describe(file, prefix_ + "k_per_m", "1/m", "wave number k = 1/wavelength of each spectrum column, (k)");
  file.set_attribute<double>(group, "interface_threshold", interface_threshold);
  OutputDatasets& datasets = *datasets_;
  datasets.create<double>(prefix_ + "time_s", {}, "s", "simulated time of each analysed frame, (frame)");
  datasets.create<std::int64_t>(prefix_ + "step", {}, "1", "time step of each analysed frame, (frame)");
  datasets.create<double>(prefix_ + "interface_height_m", {nx}, "m",
                          "interface height y(x) per node column, (frame, i)");
  datasets.create<double>(prefix_ + "interface_spectrum", {k_per_m.size}, "m^2",
                          "power spectrum of y(x) - mean per k of k_per_m, (frame, k)");
  datasets.create<double>(prefix_ + "mean_k_per_m", {}, "1/m", "mean wave number <k> of rho, (frame)");
  datasets.create<double>(prefix_ + "sigma_k_per_m", {}, "1/m", "spread sigma_k of the wave number, (frame)");
  datasets.create<double>(prefix_ + "interface_peak_k_per_m", {}, "1/m",
                          "wave number of the interface spectrum's peak, (frame)");
}

AnalysisWriter::~AnalysisWriter() = default;

void AnalysisWriter::append(const AnalysisRecord& record) {
  OutputDatasets& datasets = *datasets_;
  const std::string heights = prefix_ + "interface_height_m", spectrum = prefix_ + "interface_spectrum";
  datasets.check_size(heights, record.interface_height_m.size, datasets.row_elements(heights));
  datasets.check_size(spectrum, record.interface_spectrum.size, datasets.row_elements(spectrum));
  datasets.append(heights, record.interface_height_m.data, 1);
  datasets.append(spectrum, record.interface_spectrum.data, 1);
  datasets.append(prefix_ + "mean_k_per_m", &record.mean_k_per_m, 1);
  datasets.append(prefix_ + "sigma_k_per_m", &record.sigma_k_per_m, 1);
  datasets.append(prefix_ + "interface_peak_k_per_m", &record.interface_peak_k_per_m, 1);
  datasets.append(prefix_ + "step", &record.step, 1);
  datasets.append(prefix_ + "time_s", &record.time_s, 1);
}

void replace_analysis(const std::string& path, ArrayRef<double> k_per_m, double interface_threshold,
                      const std::vector<AnalysisRecord>& records) {
  h5::File file(path, h5::File::Mode::read_write);
  checked_format_version(file);
  const OutputGrid grid = read_grid(file);
  // The old group goes first, so the new one reuses its space (HDF5 reuses freed space only
  // while the file stays open; removed last, every analysis would grow the file by the old
  // group's chunks). The new group is written under another name and renamed once complete,
  // so a reader never sees a partial /analysis.
  const std::string incomplete = analysis_group + "_incomplete";
  for (const std::string& stale : {analysis_group, incomplete})
    if (file.exists(stale)) file.remove(stale);
  try {
    AnalysisWriter writer(file, incomplete, std::size_t(grid.nx), k_per_m, interface_threshold);
    for (const AnalysisRecord& record : records) writer.append(record);
  } catch (const FileError&) {
    try {
      if (file.exists(incomplete)) file.remove(incomplete);
    } catch (const FileError&) {
      // The write's error is the one to report; the next replace_analysis removes the rest.
    }
    throw;
  }
  file.move(incomplete, analysis_group);
  file.close();
}

}  // namespace grt
