#include "solver/output_file.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "solver/build_info.hpp"
#include "solver/hdf5_io.hpp"
#include "solver/xdmf.hpp"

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

}  // namespace

/// /stats rows not yet in the file, one vector per column.
struct OutputFile::StatsColumns {
  std::vector<std::int64_t> step;
  std::vector<double> time_s, dt_s, contact_residual, pressure_residual;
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
  try {
    if (setup.force) remove_file_quietly(xdmf_path_);  // it described the file just replaced
    write_header(setup);
    file_->flush();
  } catch (...) {
    datasets_.clear();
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

  const std::size_t nx = std::size_t(grid_.nx), ny = std::size_t(grid_.ny), n = grain_count_;
  create_extendible<double>("/time", {}, "s", "simulated time of each frame, (frame)");
  create_extendible<std::int64_t>("/step", {}, "1", "time step number of each frame, (frame)");
  create_extendible<Real>("/fields/solid_fraction", {ny, nx}, "1", "solid fraction rho at the nodes, (frame, j, i)");
  create_extendible<double>("/fields/pressure", {ny, nx}, "Pa", "absolute gas pressure P at the nodes, (frame, j, i)");
  create_extendible<Real>("/fields/grain_velocity", {ny, nx, vector_components}, "m/s",
                          "grain velocity field u at the nodes, (frame, j, i, component x|y)");
  create_extendible<Real>("/particles/position", {n, vector_components}, "m",
                          "grain centres, (frame, grain, component x|y)");
  create_extendible<Real>("/particles/velocity", {n, vector_components}, "m/s",
                          "grain velocities, (frame, grain, component x|y)");

  create_extendible<std::int64_t>("/stats/step", {}, "1", "time step number, (step)");
  create_extendible<double>("/stats/time_s", {}, "s", "simulated time at the end of the step, (step)");
  create_extendible<double>("/stats/dt_s", {}, "s", "time step, (step)");
  create_extendible<std::int32_t>("/stats/contact_iterations", {}, "1", "contact sweeps, (step)");
  create_extendible<double>("/stats/contact_residual", {}, "1",
                            "largest relative impulse change of the last contact sweep, (step)");
  create_extendible<std::int32_t>("/stats/pressure_iterations", {}, "1", "pressure solver iterations, (step)");
  create_extendible<double>("/stats/pressure_residual", {}, "1", "pressure solver residual, (step)");
  if (phase_count_ > 0) {
    create_extendible<double>("/stats/phase_wall_time_s", {phase_count_}, "s",
                              "wall time of each phase of the step, (step, phase); phases in attribute 'phases'");
    file.set_attribute("/stats/phase_wall_time_s", "phases", setup.phase_names);
  }
}

template <class T>
void OutputFile::create_extendible(const std::string& name, const std::vector<std::size_t>& row_shape,
                                   const std::string& units, const std::string& description) {
  auto dataset =
      std::make_unique<h5::ExtendibleDataset>(h5::ExtendibleDataset::create<T>(*file_, name, to_shape(row_shape)));
  describe(*file_, name, units, description);
  datasets_[name] = std::move(dataset);
}

template <class T>
void OutputFile::append_to(const std::string& name, const T* values, std::size_t row_count) {
  h5::ExtendibleDataset& dataset = *datasets_.at(name);
  if (!dataset.holds<T>()) throw FileError(path_ + ": " + name + ": appending values of another type");
  dataset.append(values, row_count);
}

template <class T>
void OutputFile::append_rows(const std::string& name, ArrayRef<T> values, std::size_t row_count) {
  check_size(name, values.size, std::size_t(datasets_.at(name)->row_elements()) * row_count);
  append_to(name, values.data, row_count);
}

void OutputFile::check_size(const std::string& name, std::size_t actual, std::size_t expected) const {
  if (actual != expected)
    throw FileError(path_ + ": " + name + ": expected " + std::to_string(expected) + " values, got " +
                    std::to_string(actual));
}

void OutputFile::append_frame(const OutputFrame& frame) {
  const std::size_t nodes = grid_.node_count(), vectors = vector_components;
  check_size("/fields/solid_fraction", frame.solid_fraction.size, nodes);
  check_size("/fields/pressure", frame.pressure_pa.size, nodes);
  check_size("/fields/grain_velocity", frame.grain_velocity_mps.size, nodes * vectors);
  check_size("/particles/position", frame.position_m.size, grain_count_ * vectors);
  check_size("/particles/velocity", frame.velocity_mps.size, grain_count_ * vectors);

  append_to("/fields/solid_fraction", frame.solid_fraction.data, 1);
  append_to("/fields/pressure", frame.pressure_pa.data, 1);
  append_to("/fields/grain_velocity", frame.grain_velocity_mps.data, 1);
  append_to("/particles/position", frame.position_m.data, 1);
  append_to("/particles/velocity", frame.velocity_mps.data, 1);
  // /time last: a reader counts a frame as complete once its time is there.
  append_to("/step", &frame.step, 1);
  append_to("/time", &frame.time_s, 1);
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
  rows.contact_iterations.push_back(stats.contact_iterations);
  rows.contact_residual.push_back(stats.contact_residual);
  rows.pressure_iterations.push_back(stats.pressure_iterations);
  rows.pressure_residual.push_back(stats.pressure_residual);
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
  append_to("/stats/step", rows.step.data(), count);
  append_to("/stats/time_s", rows.time_s.data(), count);
  append_to("/stats/dt_s", rows.dt_s.data(), count);
  append_to("/stats/contact_iterations", rows.contact_iterations.data(), count);
  append_to("/stats/contact_residual", rows.contact_residual.data(), count);
  append_to("/stats/pressure_iterations", rows.pressure_iterations.data(), count);
  append_to("/stats/pressure_residual", rows.pressure_residual.data(), count);
  if (phase_count_ > 0) append_to("/stats/phase_wall_time_s", rows.phase_wall_time_s.data(), count);
  rows.clear();
}

void OutputFile::write_analysis_wave_numbers(ArrayRef<double> k_per_m) {
  file_->write<double>("/analysis/k_per_m", k_per_m.data, {k_per_m.size});
  describe(*file_, "/analysis/k_per_m", "1/m", "wave number k = 1/wavelength of each spectrum column, (k)");
  flush();
}

void OutputFile::append_analysis(const AnalysisRecord& record) {
  const std::string prefix = "/analysis/";
  check_size(prefix + "interface_height_m", record.interface_height_m.size, std::size_t(grid_.nx));
  if (!datasets_.count(prefix + "time_s")) {
    const std::string k_per_m = prefix + "k_per_m";  // spectrum rows have one value per wave number
    const std::size_t nk = file_->exists(k_per_m) ? file_->shape(k_per_m).at(0) : record.interface_spectrum.size;
    create_extendible<double>(prefix + "time_s", {}, "s", "simulated time of each analysed frame, (frame)");
    create_extendible<std::int64_t>(prefix + "step", {}, "1", "time step of each analysed frame, (frame)");
    create_extendible<double>(prefix + "interface_height_m", {std::size_t(grid_.nx)}, "m",
                              "interface height y(x) per node column, (frame, i)");
    create_extendible<double>(prefix + "interface_spectrum", {nk}, "m^2",
                              "power spectrum of y(x) - mean per k of k_per_m, (frame, k)");
    create_extendible<double>(prefix + "mean_k_per_m", {}, "1/m", "mean wave number <k> of rho, (frame)");
    create_extendible<double>(prefix + "sigma_k_per_m", {}, "1/m", "spread sigma_k of the wave number, (frame)");
    create_extendible<double>(prefix + "interface_peak_k_per_m", {}, "1/m",
                              "wave number of the interface spectrum's peak, (frame)");
  }
  check_size(prefix + "interface_spectrum", record.interface_spectrum.size,
             std::size_t(datasets_.at(prefix + "interface_spectrum")->row_elements()));
  append_to(prefix + "interface_height_m", record.interface_height_m.data, 1);
  append_to(prefix + "interface_spectrum", record.interface_spectrum.data, 1);
  append_to(prefix + "mean_k_per_m", &record.mean_k_per_m, 1);
  append_to(prefix + "sigma_k_per_m", &record.sigma_k_per_m, 1);
  append_to(prefix + "interface_peak_k_per_m", &record.interface_peak_k_per_m, 1);
  append_to(prefix + "step", &record.step, 1);
  append_to(prefix + "time_s", &record.time_s, 1);
  flush();
}

void OutputFile::append_row(const std::string& name, ArrayRef<double> row, const std::string& units) {
  const bool is_new = !datasets_.count(name);
  if (is_new) create_extendible<double>(name, {row.size}, units, "");
  append_rows(name, row, 1);
}

void OutputFile::append_value(const std::string& name, double value, const std::string& units) {
  const bool is_new = !datasets_.count(name);
  if (is_new) create_extendible<double>(name, {}, units, "");
  append_rows(name, ArrayRef<double>(&value, 1), 1);
}

void OutputFile::flush() {
  if (!file_ || !file_->is_open()) throw FileError(path_ + ": already closed");
  write_pending_stats();
  file_->flush();
}

void OutputFile::close() {
  flush();
  datasets_.clear();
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
  if (!file.has_attribute("/", "format") || file.string_attribute("/", "format") != output_format_name)
    file.fail("", "not a grt-kokkos output file");
  format_version_ = file.attribute<std::int32_t>("/", "format_version");
  if (format_version_ > output_format_version)
    file.fail("", "format_version " + std::to_string(format_version_) + " is newer than this program reads (" +
                      std::to_string(output_format_version) + ")");
  grid_.nx = file.attribute<std::int32_t>("/grid", "nx");
  grid_.ny = file.attribute<std::int32_t>("/grid", "ny");
  grid_.dx_m = file.attribute<double>("/grid", "dx_m");
  grid_.dy_m = file.attribute<double>("/grid", "dy_m");
  const auto origin = file.attribute_values<double>("/grid", "origin_m");
  if (origin.size() != 2) file.fail("/grid attribute origin_m", "expected 2 values");
  grid_.origin_x_m = origin[0];
  grid_.origin_y_m = origin[1];
  frame_count_ = std::size_t(file.shape("/time").at(0));
  grain_count_ = std::size_t(file.shape("/particles/diameter").at(0));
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

}  // namespace grt
