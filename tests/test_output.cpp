// The output file, its XDMF sidecar and the checkpoint: what is written reads back with the
// documented shapes and bit for bit; an existing output is never overwritten without force;
// a second process can read the output while the writer runs and after the writer is killed;
// a checkpoint replaces the previous one atomically even when writing fails half-way.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <Kokkos_Core.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "solver/io/checkpoint.hpp"
#include "solver/io/hdf5_io.hpp"
#include "solver/io/output_file.hpp"
#include "solver/io/xdmf.hpp"
#include "solver/model/device_info.hpp"
#include "temporary_directory.hpp"

namespace {

namespace fs = std::filesystem;
using grt::Real;
using grt::test::TemporaryDirectory;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

template <class T>
std::vector<T> uniform(std::size_t n, double low, double high, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> value(low, high);
  std::vector<T> out(n);
  for (auto& v : out) v = T(value(rng));
  return out;
}

/// A small run: a 5 × 4 node grid (dx ≠ dy, shifted origin) and 7 grains of distinct sizes.
struct SampleRun {
  grt::OutputGrid grid{5, 4, 1.0e-3, 1.5e-3, 0.25e-3, -0.5e-3};
  std::vector<Real> diameter_m = uniform<Real>(7, 100e-6, 180e-6, 1);
  std::vector<std::string> phases{"contacts", "pressure", "sweeps"};

  grt::OutputSetup setup(bool force = false) const {
    grt::OutputSetup s;
    s.run.program_version = "0.1.0-test";
    s.run.git_revision = "abc1234";
    s.run.backend = "OpenMP";
    s.run.threads = 2;
    s.run.seed = std::numeric_limits<std::uint64_t>::max() - 5;  // beyond int64: checks the unsigned type
    s.run.scene_toml = "[cell]\nwidth_m = 0.056 # \"quoted\" and ünïcode\n";
    s.grid = grid;
    s.grain_diameter_m = diameter_m;
    s.phase_names = phases;
    s.force = force;
    return s;
  }
};

/// Host arrays of one frame; values differ between frames and between fields.
struct SampleFrame {
  double time_s;
  std::int64_t step;
  std::vector<Real> solid_fraction, grain_velocity, position, velocity, angular_velocity;
  std::vector<double> pressure;

  SampleFrame(const SampleRun& run, int frame)
      : time_s(0.01 * (frame + 1) + 1e-9),
        step(1000 * (frame + 1) + 7),
        solid_fraction(uniform<Real>(run.grid.node_count(), 0.0, 0.6, 10 + frame)),
        grain_velocity(uniform<Real>(2 * run.grid.node_count(), -0.1, 0.1, 20 + frame)),
        position(uniform<Real>(2 * run.diameter_m.size(), 0.0, 4e-3, 30 + frame)),
        velocity(uniform<Real>(2 * run.diameter_m.size(), -0.2, 0.2, 40 + frame)),
        angular_velocity(uniform<Real>(run.diameter_m.size(), -300.0, 300.0, 60 + frame)),
        pressure(uniform<double>(run.grid.node_count(), 101325.0 - 300.0, 101325.0 + 300.0, 50 + frame)) {}

  grt::OutputFrame view() const {
    grt::OutputFrame f;
    f.time_s = time_s;
    f.step = step;
    f.solid_fraction = solid_fraction;
    f.pressure_pa = pressure;
    f.grain_velocity_mps = grain_velocity;
    f.position_m = position;
    f.velocity_mps = velocity;
    f.angular_velocity_radps = angular_velocity;
    return f;
  }
};

grt::StepStats sample_stats(int step, std::size_t phases) {
  grt::StepStats s;
  s.step = step;
  s.time_s = 1e-5 * step;
  s.dt_s = 1e-5 + 1e-9 * step;
  s.contact_iterations = 10 + step;
  s.contact_residual_m = 1e-7 / (step + 1);
  s.contact_gap_violation_m = 1e-8 / (step + 2);
  s.max_speed_mps = 0.01 * step;
  s.max_closing_speed_mps = 0.005 * step;
  s.pressure_iterations = 3 * step;
  s.pressure_residual = 1e-10 * step;
  s.max_overlap_m = 1e-9 * step;
  s.gas_content_Pa_m2 = 17.0 + 1e-12 * step;
  for (std::size_t p = 0; p < phases; ++p) s.phase_wall_time_s.push_back(1e-3 * (p + 1) + 1e-6 * step);
  return s;
}

/// Writes `frames` frames, each preceded by the statistics of two steps (steps 2f and 2f + 1),
/// which reach the file with that frame.
void write_sample(grt::OutputFile& out, const SampleRun& run, int frames) {
  for (int f = 0; f < frames; ++f) {
    out.append_step_stats(sample_stats(2 * f, run.phases.size()));
    out.append_step_stats(sample_stats(2 * f + 1, run.phases.size()));
    out.append_frame(SampleFrame(run, f).view());
  }
}

template <class T>
std::vector<T> frame_row(const grt::h5::File& file, const std::string& name, std::size_t frame, std::size_t count) {
  std::vector<T> values(count);
  file.read_rows<T>(name, frame, 1, values.data());
  return values;
}

/// Runs a command, returns its exit status and standard output.
std::pair<int, std::string> run_command(const std::string& command) {
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, ""};
  std::array<char, 256> buffer;
  while (fgets(buffer.data(), int(buffer.size()), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

/// The independent reader (h5py) if this machine has it; tests that need it skip otherwise.
bool have_h5py() {
  static const bool available = run_command(std::string(GRT_TEST_PYTHON) + " -c 'import h5py' 2>/dev/null").first == 0;
  return available;
}

std::string output_check(const std::string& mode, const std::string& path) {
  return std::string(GRT_TEST_PYTHON) + " " + GRT_TEST_SOURCE_DIR + "/output_check.py " + mode + " '" + path + "' 2>&1";
}

/// Writes a closed output file of `frames` frames (write_sample) and returns its path.
std::string write_sample_file(const TemporaryDirectory& dir, const SampleRun& run, int frames) {
  const std::string path = dir.file("run.h5");
  grt::OutputFile out(path, run.setup());
  write_sample(out, run, frames);
  EXPECT_EQ(out.frame_count(), std::size_t(frames));
  out.close();
  return path;
}

TEST(OutputFile, WritesFramesWithTheDocumentedShapesAndValues) {
  TemporaryDirectory dir;
  const SampleRun run;
  const grt::h5::File file(write_sample_file(dir, run, 3), grt::h5::File::Mode::read_only);
  const std::size_t nx = 5, ny = 4, n = 7;
  using Shape = grt::h5::Shape;
  EXPECT_EQ(file.shape("/time"), (Shape{3}));
  EXPECT_EQ(file.shape("/step"), (Shape{3}));
  EXPECT_EQ(file.shape("/fields/solid_fraction"), (Shape{3, ny, nx}));
  EXPECT_EQ(file.shape("/fields/pressure"), (Shape{3, ny, nx}));
  EXPECT_EQ(file.shape("/fields/grain_velocity"), (Shape{3, ny, nx, 2}));
  EXPECT_EQ(file.shape("/particles/position"), (Shape{3, n, 2}));
  EXPECT_EQ(file.shape("/particles/velocity"), (Shape{3, n, 2}));
  EXPECT_EQ(file.shape("/particles/angular_velocity"), (Shape{3, n}));
  EXPECT_EQ(file.shape("/particles/diameter"), (Shape{n}));
  for (int f = 0; f < 3; ++f) {
    const SampleFrame expected(run, f);
    EXPECT_TRUE(same_bits(frame_row<Real>(file, "/fields/solid_fraction", f, nx * ny), expected.solid_fraction));
    EXPECT_TRUE(same_bits(frame_row<double>(file, "/fields/pressure", f, nx * ny), expected.pressure));
    EXPECT_TRUE(same_bits(frame_row<Real>(file, "/fields/grain_velocity", f, 2 * nx * ny), expected.grain_velocity));
    EXPECT_TRUE(same_bits(frame_row<Real>(file, "/particles/position", f, 2 * n), expected.position));
    EXPECT_TRUE(same_bits(frame_row<Real>(file, "/particles/velocity", f, 2 * n), expected.velocity));
    EXPECT_TRUE(same_bits(frame_row<Real>(file, "/particles/angular_velocity", f, n), expected.angular_velocity));
    EXPECT_EQ(file.read<double>("/time")[f], expected.time_s);
    EXPECT_EQ(file.read<std::int64_t>("/step")[f], expected.step);
  }
  EXPECT_TRUE(same_bits(file.read<Real>("/particles/diameter"), run.diameter_m));
  EXPECT_EQ(file.string_attribute("/fields/pressure", "units"), "Pa");
  EXPECT_EQ(file.string_attribute("/particles/velocity", "units"), "m/s");
  EXPECT_EQ(file.string_attribute("/particles/angular_velocity", "units"), "rad/s");
}

TEST(OutputFile, WritesTheRunAndGridAttributes) {
  TemporaryDirectory dir;
  const SampleRun run;
  const grt::h5::File file(write_sample_file(dir, run, 1), grt::h5::File::Mode::read_only);
  const auto setup = run.setup();
  EXPECT_EQ(file.attribute<std::int32_t>("/", "format_version"), grt::output_format_version);
  EXPECT_EQ(file.string_attribute("/", "program_version"), setup.run.program_version);
  EXPECT_EQ(file.string_attribute("/", "git_revision"), setup.run.git_revision);
  EXPECT_EQ(file.string_attribute("/", "backend"), "OpenMP");
  EXPECT_EQ(file.attribute<std::int32_t>("/", "threads"), 2);
  EXPECT_EQ(file.string_attribute("/", "precision"), grt::precision_name);
  EXPECT_EQ(file.attribute<std::uint64_t>("/", "seed"), setup.run.seed);
  EXPECT_EQ(file.string_attribute("/", "scene"), setup.run.scene_toml);
  double mean = 0.0;
  for (Real d : run.diameter_m) mean += d;
  EXPECT_DOUBLE_EQ(file.attribute<double>("/", "grain_diameter_m"), mean / 7);
  EXPECT_EQ(file.attribute<std::int32_t>("/grid", "nx"), 5);
  EXPECT_EQ(file.attribute<std::int32_t>("/grid", "ny"), 4);
  EXPECT_EQ(file.attribute<double>("/grid", "dx_m"), run.grid.dx_m);
  EXPECT_EQ(file.attribute<double>("/grid", "dy_m"), run.grid.dy_m);
  EXPECT_EQ(file.attribute_values<double>("/grid", "origin_m"), (std::vector<double>{0.25e-3, -0.5e-3}));
}

TEST(OutputFile, RunMetadataComesFromTheBuildReport) {
  const auto info = grt::build::collect_info();
  const auto run = grt::RunMetadata::for_build(info, 42, "[grains]\n");
  EXPECT_EQ(run.program_version, grt::build::version);
  EXPECT_EQ(run.git_revision, grt::build::git_revision);
  EXPECT_EQ(run.backend, Kokkos::DefaultExecutionSpace::name());
  EXPECT_EQ(run.threads, Kokkos::DefaultExecutionSpace().concurrency());
  EXPECT_EQ(run.precision, grt::precision_name);
  EXPECT_EQ(run.seed, 42u);
  EXPECT_EQ(run.scene_toml, "[grains]\n");
}

TEST(OutputFile, WritesOneStatsRowPerStep) {
  TemporaryDirectory dir;
  const SampleRun run;
  const grt::h5::File file(write_sample_file(dir, run, 3), grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.shape("/stats/step"), (grt::h5::Shape{6}));
  EXPECT_EQ(file.shape("/stats/phase_wall_time_s"), (grt::h5::Shape{6, 3}));
  const auto stats_steps = file.read<std::int64_t>("/stats/step");
  const auto time = file.read<double>("/stats/time_s");
  const auto dt = file.read<double>("/stats/dt_s");
  const auto contact_iterations = file.read<std::int32_t>("/stats/contact_iterations");
  const auto contact_residual = file.read<double>("/stats/contact_residual_m");
  const auto gap_violation = file.read<double>("/stats/contact_gap_violation_m");
  const auto max_speed = file.read<double>("/stats/max_speed_mps");
  const auto max_closing_speed = file.read<double>("/stats/max_closing_speed_mps");
  const auto pressure_iterations = file.read<std::int32_t>("/stats/pressure_iterations");
  const auto pressure_residual = file.read<double>("/stats/pressure_residual");
  const auto max_overlap = file.read<double>("/stats/max_overlap_m");
  const auto gas_content = file.read<double>("/stats/gas_content_Pa_m2");
  const auto phase_times = file.read<double>("/stats/phase_wall_time_s");
  for (int s = 0; s < 6; ++s) {
    const auto expected = sample_stats(s, 3);
    EXPECT_EQ(stats_steps[s], expected.step);
    EXPECT_EQ(time[s], expected.time_s);
    EXPECT_EQ(dt[s], expected.dt_s);
    EXPECT_EQ(contact_iterations[s], expected.contact_iterations);
    EXPECT_EQ(contact_residual[s], expected.contact_residual_m);
    EXPECT_EQ(gap_violation[s], expected.contact_gap_violation_m);
    EXPECT_EQ(max_speed[s], expected.max_speed_mps);
    EXPECT_EQ(max_closing_speed[s], expected.max_closing_speed_mps);
    EXPECT_EQ(pressure_iterations[s], expected.pressure_iterations);
    EXPECT_EQ(pressure_residual[s], expected.pressure_residual);
    EXPECT_EQ(max_overlap[s], expected.max_overlap_m);
    EXPECT_EQ(gas_content[s], expected.gas_content_Pa_m2);
    for (int p = 0; p < 3; ++p) EXPECT_EQ(phase_times[3 * s + p], expected.phase_wall_time_s[p]);
  }
}

TEST(OutputReader, ReadsGridTimesAndSolidFractionFrames) {
  TemporaryDirectory dir;
  const SampleRun run;
  const grt::OutputReader reader(write_sample_file(dir, run, 2));
  EXPECT_EQ(reader.format_version(), grt::output_format_version);
  EXPECT_EQ(reader.grid().nx, 5);
  EXPECT_EQ(reader.grid().ny, 4);
  EXPECT_EQ(reader.grid().dx_m, run.grid.dx_m);
  EXPECT_EQ(reader.grid().dy_m, run.grid.dy_m);
  EXPECT_EQ(reader.grid().origin_x_m, run.grid.origin_x_m);
  EXPECT_EQ(reader.grid().origin_y_m, run.grid.origin_y_m);
  EXPECT_EQ(reader.frame_count(), 2u);
  EXPECT_EQ(reader.grain_count(), 7u);
  EXPECT_EQ(reader.scene_toml(), run.setup().run.scene_toml);
  EXPECT_EQ(reader.time_s(), (std::vector<double>{SampleFrame(run, 0).time_s, SampleFrame(run, 1).time_s}));
  EXPECT_EQ(reader.steps(), (std::vector<std::int64_t>{SampleFrame(run, 0).step, SampleFrame(run, 1).step}));
  for (int f = 0; f < 2; ++f) {
    const auto expected = SampleFrame(run, f).solid_fraction;
    const auto read = reader.solid_fraction(f);
    ASSERT_EQ(read.size(), expected.size());
    for (std::size_t k = 0; k < read.size(); ++k) EXPECT_EQ(read[k], double(expected[k]));  // float → double is exact
  }
  EXPECT_THROW(reader.solid_fraction(2), grt::FileError);
}

TEST(OutputFile, RefusesToOverwriteAnExistingFileUnlessForced) {
  TemporaryDirectory dir;
  const SampleRun run;
  const std::string path = write_sample_file(dir, run, 2);
  const std::string before = file_bytes(path), sidecar_before = file_bytes(grt::xdmf_path_for(path));
  try {
    grt::OutputFile again(path, run.setup());
    FAIL() << "an existing output file was overwritten without force";
  } catch (const grt::FileError& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("--force"), std::string::npos) << error.what();
  }
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_EQ(file_bytes(grt::xdmf_path_for(path)), sidecar_before);

  // A sidecar alone is output too.
  fs::remove(path);
  EXPECT_THROW(grt::OutputFile(path, run.setup()), grt::FileError);
  EXPECT_FALSE(fs::exists(path));

  {
    grt::OutputFile forced(path, run.setup(/*force=*/true));
    EXPECT_FALSE(fs::exists(grt::xdmf_path_for(path))) << "the stale sidecar of the replaced run must go";
  }
  EXPECT_EQ(grt::OutputReader(path).frame_count(), 0u);
}

TEST(OutputFile, RejectsArraysOfTheWrongSizeBeforeWritingAnything) {
  TemporaryDirectory dir;
  const SampleRun run;
  const std::string path = dir.file("run.h5");
  {
    grt::OutputFile out(path, run.setup());
    const SampleFrame frame(run, 0);
    auto view = frame.view();
    view.velocity_mps.size -= 1;
    try {
      out.append_frame(view);
      FAIL() << "a short velocity array was accepted";
    } catch (const grt::FileError& error) {
      EXPECT_NE(std::string(error.what()).find("/particles/velocity"), std::string::npos) << error.what();
    }
    // Spin of another grain count, or none: a frictionless run writes ω = 0, not nothing.
    for (const std::size_t size : {run.diameter_m.size() + 1, std::size_t(0)}) {
      auto spin = frame.view();
      spin.angular_velocity_radps.size = size;
      try {
        out.append_frame(spin);
        ADD_FAILURE() << "an angular velocity array of " << size << " values was accepted";
      } catch (const grt::FileError& error) {
        EXPECT_NE(std::string(error.what())
                      .find("/particles/angular_velocity: expected 7 values, got " + std::to_string(size)),
                  std::string::npos)
            << error.what();
      }
    }
    auto stats = sample_stats(0, 2);  // two phase times for three phases
    EXPECT_THROW(out.append_step_stats(stats), grt::FileError);
    EXPECT_EQ(out.frame_count(), 0u);
  }
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.shape("/fields/solid_fraction"), (grt::h5::Shape{0, 4, 5}));
  EXPECT_EQ(file.shape("/time"), (grt::h5::Shape{0}));
}

TEST(OutputFile, StepStatsWithoutPhaseTimesAreStoredAsNaN) {
  TemporaryDirectory dir;
  const SampleRun run;
  const std::string path = dir.file("run.h5");
  {
    grt::OutputFile out(path, run.setup());
    out.append_step_stats(sample_stats(0, 0));
  }
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  for (double t : file.read<double>("/stats/phase_wall_time_s")) EXPECT_TRUE(std::isnan(t));
  EXPECT_EQ(file.read<std::int32_t>("/stats/pressure_iterations"), (std::vector<std::int32_t>{0}));
}

TEST(OutputFile, AppendsAnalysisRowsAndGenericSeries) {
  TemporaryDirectory dir;
  const SampleRun run;
  const std::string path = dir.file("run.h5");
  const std::vector<double> k_per_m{178.6, 357.1};
  {
    grt::OutputFile out(path, run.setup());
    out.start_analysis(k_per_m, 0.3);
    EXPECT_THROW(out.start_analysis(k_per_m, 0.3), grt::FileError) << "a second /analysis";
    for (int f = 0; f < 3; ++f) {
      const std::vector<double> height = uniform<double>(5, 0.0, 4e-3, 60 + f), spectrum{1e-9 * f, 2e-9};
      grt::AnalysisRecord record;
      record.time_s = 0.02 * f;
      record.step = 100 * f;
      record.interface_height_m = height;
      record.interface_spectrum = spectrum;
      record.mean_k_per_m = 200.0 + f;
      record.sigma_k_per_m = 50.0 - f;
      record.interface_peak_k_per_m = k_per_m[f % 2];
      out.append_analysis(record);
    }
    grt::AnalysisRecord wrong;
    wrong.interface_height_m = std::vector<double>(4);  // nx is 5
    EXPECT_THROW(out.append_analysis(wrong), grt::FileError);
    const std::vector<double> height(5), three_bins(3);
    wrong.interface_height_m = height;
    wrong.interface_spectrum = three_bins;  // k_per_m has 2
    EXPECT_THROW(out.append_analysis(wrong), grt::FileError);

    out.append_value("/analysis/gas_content_pa_m2", 12.5, "Pa m^2");
    out.append_value("/analysis/gas_content_pa_m2", 12.25, "Pa m^2");
    out.append_row("/analysis/extra_profile", std::vector<double>{1.0, 2.0, 3.0}, "1");
    EXPECT_THROW(out.append_row("/analysis/extra_profile", std::vector<double>{1.0}, "1"), grt::FileError);
    EXPECT_THROW(out.append_value("/step", 1.0, "1"), grt::FileError) << "doubles appended to an int64 column";
  }
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  using Shape = grt::h5::Shape;
  EXPECT_EQ(file.read<double>("/analysis/k_per_m"), k_per_m);
  EXPECT_EQ(file.attribute<double>("/analysis", "interface_threshold"), 0.3);
  EXPECT_EQ(file.shape("/analysis/interface_height_m"), (Shape{3, 5}));
  EXPECT_EQ(file.shape("/analysis/interface_spectrum"), (Shape{3, 2}));
  EXPECT_EQ(file.read<double>("/analysis/mean_k_per_m"), (std::vector<double>{200.0, 201.0, 202.0}));
  EXPECT_EQ(file.read<double>("/analysis/sigma_k_per_m"), (std::vector<double>{50.0, 49.0, 48.0}));
  EXPECT_EQ(file.read<double>("/analysis/interface_peak_k_per_m"), (std::vector<double>{178.6, 357.1, 178.6}));
  EXPECT_EQ(file.read<std::int64_t>("/analysis/step"), (std::vector<std::int64_t>{0, 100, 200}));
  EXPECT_TRUE(
      same_bits(frame_row<double>(file, "/analysis/interface_height_m", 2, 5), uniform<double>(5, 0.0, 4e-3, 62)));
  EXPECT_EQ(file.read<double>("/analysis/gas_content_pa_m2"), (std::vector<double>{12.5, 12.25}));
  EXPECT_EQ(file.string_attribute("/analysis/gas_content_pa_m2", "units"), "Pa m^2");
  EXPECT_EQ(file.shape("/analysis/extra_profile"), (Shape{1, 3}));
  EXPECT_EQ(file.shape("/step"), (Shape{0}));
}

TEST(OutputFile, FailuresAreMessagesNamingTheFileNotHdf5Printouts) {
  TemporaryDirectory dir;
  const std::string missing = dir.file("missing.h5");
  testing::internal::CaptureStderr();
  try {
    grt::OutputReader reader(missing);
    FAIL() << "opened a missing file";
  } catch (const grt::FileError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(missing), std::string::npos) << message;
    EXPECT_NE(message.find("No such file"), std::string::npos) << message;
  }
  EXPECT_THROW(grt::OutputFile(dir.file("no-such-dir/run.h5"), SampleRun().setup()), grt::FileError);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "HDF5 printed its error stack";

  grt::write_checkpoint(dir.file("ckpt.h5"), grt::CheckpointState{});
  try {
    grt::OutputReader reader(dir.file("ckpt.h5"));
    FAIL() << "read a checkpoint as an output file";
  } catch (const grt::FileError& error) {
    EXPECT_NE(std::string(error.what()).find("not a grt-kokkos output file"), std::string::npos) << error.what();
  }
}

TEST(Hdf5File, ReadsOnlyValuesTheFileHolds) {
  // A shape is a number in a header (found by tests/fuzz): unwritten storage is refused before
  // a read allocates for it, rather than read as HDF5's fill values.
  TemporaryDirectory dir;
  const std::string path = dir.file("shapes.h5");
  {
    grt::h5::File file(path, grt::h5::File::Mode::create_exclusive);
    const std::vector<double> written{1.0, 2.0, 3.0};
    file.write<double>("/written", written.data(), {3});
    const hsize_t huge = hsize_t(1) << 37, one = 1, unlimited = H5S_UNLIMITED;
    const hid_t contiguous = H5Screate_simple(1, &huge, nullptr), extendible = H5Screate_simple(1, &huge, &unlimited);
    const hid_t chunked = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(chunked, 1, &one);
    H5Dclose(
        H5Dcreate2(file.id(), "/never_written", H5T_IEEE_F64LE, contiguous, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Dclose(H5Dcreate2(file.id(), "/no_chunks", H5T_IEEE_F64LE, extendible, H5P_DEFAULT, chunked, H5P_DEFAULT));
    H5Pclose(chunked);
    H5Sclose(extendible);
    H5Sclose(contiguous);
    file.close();
  }
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.read<double>("/written"), (std::vector<double>{1.0, 2.0, 3.0}));
  for (const std::string name : {"/never_written", "/no_chunks"}) {
    try {
      file.read<double>(name);
      ADD_FAILURE() << "read " << name;
    } catch (const grt::FileError& error) {
      EXPECT_NE(std::string(error.what()).find(path + ": " + name + ": the file does not hold its values ("),
                std::string::npos)
          << error.what();
    }
  }
  double value = 0.0;
  EXPECT_THROW(file.read_rows<double>("/no_chunks", 5, 1, &value), grt::FileError);
}

/// A forked child that is killed and reaped when this goes out of scope, so a failed check in
/// the parent never leaves it behind.
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) kill_and_wait();
  }
  /// SIGKILL, then the wait status.
  int kill_and_wait() {
    kill(pid_, SIGKILL);
    return wait();
  }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_;
};

/// Child process: writes two frames, reports on `ready`, then waits to be killed with the file open.
[[noreturn]] void write_and_wait(const std::string& path, const SampleRun& run, int ready) {
  try {
    grt::OutputFile out(path, run.setup());
    write_sample(out, run, 2);
    out.append_step_stats(sample_stats(4, run.phases.size()));
    out.flush();
    if (write(ready, "r", 1) != 1) _exit(2);
    for (;;) pause();
  } catch (...) {
    _exit(1);
  }
}

void expect_two_frames(const std::string& path, const SampleRun& run) {
  const grt::OutputReader reader(path);
  ASSERT_EQ(reader.frame_count(), 2u);
  const auto read = reader.solid_fraction(1);
  const auto expected = SampleFrame(run, 1).solid_fraction;
  for (std::size_t k = 0; k < read.size(); ++k) EXPECT_EQ(read[k], double(expected[k]));
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.read<std::int64_t>("/stats/step"), (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(same_bits(frame_row<Real>(file, "/particles/position", 1, 14), SampleFrame(run, 1).position));
  if (have_h5py()) {  // a reader with HDF5's default file locking, as users have it
    const auto [status, output] = run_command(output_check("frames", path));
    EXPECT_EQ(status, 0) << output;
    EXPECT_EQ(output, "2 5\n");
  }
}

TEST(OutputFile, ReadableByAnotherProcessWhileOpenAndAfterTheWriterIsKilled) {
  TemporaryDirectory dir;
  const SampleRun run;
  const std::string path = dir.file("run.h5");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) write_and_wait(path, run, ready[1]);
  Child writer(pid);
  close(ready[1]);
  char signal_byte = 0;
  const bool writer_ready = read(ready[0], &signal_byte, 1) == 1;
  close(ready[0]);
  ASSERT_TRUE(writer_ready) << "the writer failed";

  expect_two_frames(path, run);  // the writer still has the file open

  const int status = writer.kill_and_wait();
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  expect_two_frames(path, run);  // the writer died without closing it
}

/// Child process: writes frames of 2000 grains until files are limited to `limit_bytes`; exits
/// through exit() (running HDF5's and everyone's exit handlers) with 0 if that was a FileError.
[[noreturn]] void write_until_the_disk_is_full(const std::string& path, rlim_t limit_bytes) {
  signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{limit_bytes, limit_bytes};
  if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(4);
  SampleRun run;
  run.diameter_m.assign(2000, Real(140e-6));
  const std::vector<Real> position(4000, Real(1e-3));
  try {
    grt::OutputFile out(path, run.setup());
    SampleFrame frame(run, 0);
    frame.position = frame.velocity = position;
    for (int f = 0; f < 100; ++f) out.append_frame(frame.view());
  } catch (const grt::FileError&) {
    std::exit(0);
  }
  _exit(2);
}

TEST(OutputFile, AFullDiskIsAnErrorAndTheProcessStillExitsCleanly) {
  TemporaryDirectory dir;
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) write_until_the_disk_is_full(dir.file("run.h5"), 256 * 1024);  // ~4 frames of 64 KiB
  const int status = Child(pid).wait();
  ASSERT_TRUE(WIFEXITED(status)) << "the writer crashed (signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0)
                                 << "), e.g. in HDF5's exit handler";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the write beyond the limit did not fail with FileError";
}

TEST(Xdmf, SidecarIsWellFormedAndReferencesTheDatasetsWithTheirShapes) {
  if (!have_h5py()) GTEST_SKIP() << GRT_TEST_PYTHON << " with h5py is needed to check the sidecar";
  TemporaryDirectory dir;
  const SampleRun run;
  const std::string path = dir.file("run.h5");
  grt::OutputFile out(path, run.setup());
  EXPECT_EQ(out.xdmf_path(), dir.file("run.xmf"));
  write_sample(out, run, 1);
  auto [status, output] = run_command(output_check("xdmf", out.xdmf_path()));
  EXPECT_EQ(status, 0) << output;
  EXPECT_EQ(output, "1\n");
  write_sample(out, run, 2);  // rewritten after each frame
  std::tie(status, output) = run_command(output_check("xdmf", out.xdmf_path()));
  EXPECT_EQ(status, 0) << output;
  EXPECT_EQ(output, "3\n");
  EXPECT_FALSE(fs::exists(out.xdmf_path() + ".tmp"));
}

TEST(Xdmf, DocumentNamesTheFileSafelyAndUsesTheRealPrecision) {
  grt::XdmfSeries series;
  series.hdf5_file = "a&b<c>.h5";
  series.grid = SampleRun().grid;
  series.grain_count = 3;
  series.real_bytes = 4;
  series.times_s = {0.1, 0.2};
  const std::string text = grt::xdmf_document(series);
  EXPECT_NE(text.find("a&amp;b&lt;c&gt;.h5:/xdmf/frame_1/particles/position"), std::string::npos);
  EXPECT_EQ(text.find("a&b"), std::string::npos);
  EXPECT_EQ(text.find("HyperSlab"), std::string::npos) << "ParaView's Xdmf3 readers crash on HyperSlab DataItems";
  EXPECT_NE(text.find("Dimensions=\"3 2\" NumberType=\"Float\" Precision=\"4\""), std::string::npos) << text;
  EXPECT_NE(text.find("Dimensions=\"1 4 5\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">a&amp;b&lt;c&gt;"
                      ".h5:/xdmf/frame_1/fields/pressure"),
            std::string::npos);
  EXPECT_NE(text.find("<Time Value=\"0.20000000000000001\"/>"), std::string::npos) << "times must read back exactly";
  EXPECT_EQ(grt::xdmf_path_for("out/run.h5"), "out/run.xmf");
  EXPECT_EQ(grt::xdmf_path_for("run"), "run.xmf");
  EXPECT_EQ(grt::xdmf_path_for("a.b/run.v2.h5"), "a.b/run.v2.xmf");
}

/// A state with every array filled, including values whose bits a conversion would change.
grt::CheckpointState sample_state(std::size_t grains, unsigned seed) {
  grt::CheckpointState s;
  s.step = 123456789012LL + seed;
  s.time_s = 0.1 + 1e-17 * seed;
  s.dt_s = std::nextafter(2.5e-5, 1.0);
  s.position_m = uniform<Real>(2 * grains, 0.0, 0.056, seed);
  s.velocity_mps = uniform<Real>(2 * grains, -0.5, 0.5, seed + 1);
  s.diameter_m = uniform<Real>(grains, 120e-6, 160e-6, seed + 2);
  if (grains >= 5) {
    using Bits = std::conditional_t<sizeof(Real) == 8, std::uint64_t, std::uint32_t>;
    const Bits quiet_nan_with_payload = sizeof(Real) == 8 ? Bits(0x7ff8000000000123ULL) : Bits(0x7fc00123u);
    const Real special[] = {-Real(0), std::numeric_limits<Real>::denorm_min(), std::numeric_limits<Real>::infinity(),
                            std::numeric_limits<Real>::lowest()};
    for (int k = 0; k < 4; ++k) s.velocity_mps[k] = special[k];
    std::memcpy(&s.velocity_mps[4], &quiet_nan_with_payload, sizeof(Real));
  }
  s.angular_velocity_radps = uniform<Real>(grains, -300.0, 300.0, seed + 3);
  if (grains >= 3) {
    s.angular_velocity_radps[0] = -Real(0);
    s.angular_velocity_radps[1] = std::numeric_limits<Real>::denorm_min();
    s.angular_velocity_radps[2] = std::numeric_limits<Real>::max();
  }
  s.last_dt_s = 1.5e-5;
  s.contact_keys = {-1, 0, 42, std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min()};
  s.contact_impulses = uniform<double>(5, 0.0, 1e-9, seed + 5);
  s.contact_tangential_impulses = {-3e-10, -0.0, std::nextafter(1e-9, 0.0), 0.0, 4.9406564584124654e-324};
  s.contact_colours = {0, 3, 1, std::numeric_limits<std::int32_t>::max(), 2};
  s.grid_nx = 6;
  s.grid_ny = 3;
  s.pressure_pa = uniform<double>(18, -300.0, 300.0, seed + 6);
  s.solid_fraction = uniform<Real>(18, 0.0, 0.6, seed + 7);
  s.rng_state = {0, 1, std::numeric_limits<std::uint64_t>::max(), 0x9e3779b97f4a7c15ULL};
  s.scene_toml = "seed = " + std::to_string(seed) + "\n[gas]\nenabled = true\n";
  return s;
}

void expect_bitwise_equal(const grt::CheckpointState& a, const grt::CheckpointState& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.time_s, b.time_s));
  EXPECT_TRUE(same_bits(a.dt_s, b.dt_s));
  EXPECT_TRUE(same_bits(a.position_m, b.position_m));
  EXPECT_TRUE(same_bits(a.velocity_mps, b.velocity_mps));
  EXPECT_TRUE(same_bits(a.diameter_m, b.diameter_m));
  EXPECT_TRUE(same_bits(a.angular_velocity_radps, b.angular_velocity_radps));
  EXPECT_TRUE(same_bits(a.last_dt_s, b.last_dt_s));
  EXPECT_TRUE(same_bits(a.contact_keys, b.contact_keys));
  EXPECT_TRUE(same_bits(a.contact_impulses, b.contact_impulses));
  EXPECT_TRUE(same_bits(a.contact_tangential_impulses, b.contact_tangential_impulses));
  EXPECT_EQ(a.contact_colours, b.contact_colours);
  EXPECT_EQ(a.grid_nx, b.grid_nx);
  EXPECT_EQ(a.grid_ny, b.grid_ny);
  EXPECT_TRUE(same_bits(a.pressure_pa, b.pressure_pa));
  EXPECT_TRUE(same_bits(a.solid_fraction, b.solid_fraction));
  EXPECT_TRUE(same_bits(a.rng_state, b.rng_state));
  EXPECT_EQ(a.scene_toml, b.scene_toml);
}

TEST(Checkpoint, RoundTripIsBitwise) {
  TemporaryDirectory dir;
  const std::string path = dir.file("ckpt.h5");
  const auto state = sample_state(50, 7);
  grt::write_checkpoint(path, state);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  expect_bitwise_equal(grt::read_checkpoint(path), state);

  const grt::CheckpointState empty;  // no grains, no contacts, gas off
  grt::write_checkpoint(path, empty);
  expect_bitwise_equal(grt::read_checkpoint(path), empty);
}

/// sample_state without spin and tangential impulses, as a frictionless run has them.
grt::CheckpointState frictionless_state(std::size_t grains, unsigned seed) {
  grt::CheckpointState s = sample_state(grains, seed);
  s.angular_velocity_radps.clear();
  s.contact_tangential_impulses.clear();
  return s;
}

TEST(Checkpoint, AFrictionlessStateHasNoFrictionDatasetsAndReadsBackWithout) {
  TemporaryDirectory dir;
  const std::string path = dir.file("ckpt.h5");
  const auto state = frictionless_state(20, 4);
  grt::write_checkpoint(path, state);
  {
    const grt::h5::File file(path, grt::h5::File::Mode::read_only);
    EXPECT_EQ(file.attribute<std::int32_t>("/", "checkpoint_format_version"), 2);
    EXPECT_FALSE(file.exists("/grains/angular_velocity_radps"));
    EXPECT_FALSE(file.exists("/contacts/tangential_impulses"));
  }
  expect_bitwise_equal(grt::read_checkpoint(path), state);

  // With friction: (N,) and (M,), beside their grains and contacts.
  grt::write_checkpoint(path, sample_state(20, 4));
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.shape("/grains/angular_velocity_radps"), (grt::h5::Shape{20}));
  EXPECT_EQ(file.shape("/contacts/tangential_impulses"), (grt::h5::Shape{5}));
}

/// Sets the root attribute checkpoint_format_version of an existing checkpoint.
void set_checkpoint_version(const std::string& path, std::int32_t version) {
  grt::h5::File file(path, grt::h5::File::Mode::read_write);
  file.set_attribute<std::int32_t>("/", "checkpoint_format_version", version);
  file.close();
}

TEST(Checkpoint, AVersionOneFileReadsAsAStateWithoutSpinOrTangentialImpulses) {
  TemporaryDirectory dir;
  // A checkpoint as version 1 wrote it: the layout of version 2 without the friction datasets.
  const std::string path = dir.file("v1.ckpt");
  const auto state = frictionless_state(12, 6);
  grt::write_checkpoint(path, state);
  set_checkpoint_version(path, 1);
  expect_bitwise_equal(grt::read_checkpoint(path), state);

  // Version 1 has no friction datasets: any there are not read as its state.
  const std::string edited = dir.file("v1-edited.ckpt");
  grt::write_checkpoint(edited, sample_state(12, 6));
  set_checkpoint_version(edited, 1);
  const grt::CheckpointState read = grt::read_checkpoint(edited);
  EXPECT_TRUE(read.angular_velocity_radps.empty());
  EXPECT_TRUE(read.contact_tangential_impulses.empty());
  expect_bitwise_equal(read, state);
}

TEST(Checkpoint, AFrictionDatasetOfAnotherSizeIsRefused) {
  TemporaryDirectory dir;
  const std::string path = dir.file("ckpt.h5");
  for (const std::string dataset : {"/grains/angular_velocity_radps", "/contacts/tangential_impulses"}) {
    SCOPED_TRACE(dataset);
    grt::write_checkpoint(path, sample_state(12, 6));
    {
      grt::h5::File file(path, grt::h5::File::Mode::read_write);
      file.remove(dataset);
      const std::vector<double> three{1.0, 2.0, 3.0};
      if (dataset == "/grains/angular_velocity_radps")
        file.write<Real>(dataset, std::vector<Real>(three.begin(), three.end()).data(), {3});
      else
        file.write<double>(dataset, three.data(), {3});
      file.close();
    }
    EXPECT_THROW(grt::read_checkpoint(path), grt::FileError);
  }
}

TEST(Checkpoint, AFailedRenameLeavesTheTargetAndNoTemporaryFile) {
  TemporaryDirectory dir;
  const std::string target = dir.file("ckpt.h5");
  fs::create_directory(target);  // rename() of a file onto a directory fails
  std::ofstream(target + "/keep") << "x";
  EXPECT_THROW(grt::write_checkpoint(target, sample_state(10, 1)), grt::FileError);
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_TRUE(fs::exists(target + "/keep"));
  EXPECT_FALSE(fs::exists(target + ".tmp"));
}

/// Child process: writes a large checkpoint with files limited to `limit_bytes`, so the write
/// fails part-way; exit status 0 if that surfaced as FileError.
[[noreturn]] void write_with_file_size_limit(const std::string& path, rlim_t limit_bytes) {
  signal(SIGXFSZ, SIG_IGN);  // a write beyond the limit then fails with EFBIG instead of killing us
  const rlimit limit{limit_bytes, limit_bytes};
  if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(4);
  try {
    grt::write_checkpoint(path, sample_state(100000, 2));
  } catch (const grt::FileError&) {
    _exit(0);
  } catch (...) {
    _exit(3);
  }
  _exit(2);
}

TEST(Checkpoint, AWriteThatFailsHalfWayKeepsThePreviousCheckpoint) {
  TemporaryDirectory dir;
  const std::string path = dir.file("ckpt.h5");
  const auto previous = sample_state(20, 5);
  grt::write_checkpoint(path, previous);
  const std::string previous_bytes = file_bytes(path);

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) write_with_file_size_limit(path, 256 * 1024);  // far below the ~5 MB it needs
  const int status = Child(pid).wait();
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "the limited write did not fail with FileError";

  EXPECT_EQ(file_bytes(path), previous_bytes);
  expect_bitwise_equal(grt::read_checkpoint(path), previous);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(Checkpoint, RejectsInconsistentStatesBeforeTouchingTheFile) {
  TemporaryDirectory dir;
  const std::string path = dir.file("ckpt.h5");
  auto state = sample_state(10, 3);
  state.position_m.pop_back();
  EXPECT_THROW(grt::write_checkpoint(path, state), std::invalid_argument);
  state = sample_state(10, 3);
  state.contact_impulses.push_back(0);
  EXPECT_THROW(grt::write_checkpoint(path, state), std::invalid_argument);
  state = sample_state(10, 3);
  state.solid_fraction.pop_back();
  EXPECT_THROW(grt::write_checkpoint(path, state), std::invalid_argument);
  state = sample_state(10, 3);
  state.grid_nx = 7;
  EXPECT_THROW(grt::write_checkpoint(path, state), std::invalid_argument);
  state = sample_state(10, 3);
  state.angular_velocity_radps.pop_back();
  EXPECT_THROW(grt::write_checkpoint(path, state), std::invalid_argument);
  state = sample_state(10, 3);
  state.contact_tangential_impulses.push_back(0);
  EXPECT_THROW(grt::write_checkpoint(path, state), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(Checkpoint, RefusesFilesOfAnotherVersionOrKind) {
  TemporaryDirectory dir;
  const std::string path = dir.file("ckpt.h5");
  grt::write_checkpoint(path, sample_state(4, 9));
  {
    grt::h5::File file(path + ".v99", grt::h5::File::Mode::create_exclusive);
    file.set_attribute("/", "format", std::string("grt-kokkos checkpoint"));
    file.set_attribute<std::int32_t>("/", "checkpoint_format_version", 99);
  }
  try {
    grt::read_checkpoint(path + ".v99");
    FAIL() << "read a checkpoint of version 99";
  } catch (const grt::FileError& error) {
    EXPECT_NE(std::string(error.what()).find("checkpoint_format_version 99"), std::string::npos) << error.what();
  }
  // The next version, and none before the first, are refused too.
  for (const std::int32_t version : {grt::checkpoint_format_version + 1, 0, -1}) {
    SCOPED_TRACE(version);
    grt::write_checkpoint(path, sample_state(4, 9));
    set_checkpoint_version(path, version);
    try {
      grt::read_checkpoint(path);
      ADD_FAILURE() << "read a checkpoint of version " << version;
    } catch (const grt::FileError& error) {
      EXPECT_NE(std::string(error.what())
                    .find("checkpoint_format_version " + std::to_string(version) + ", this program reads 1 to 2"),
                std::string::npos)
          << error.what();
    }
  }
  { grt::OutputFile out(dir.file("run.h5"), SampleRun().setup()); }
  EXPECT_THROW(grt::read_checkpoint(dir.file("run.h5")), grt::FileError);
  EXPECT_THROW(grt::read_checkpoint(dir.file("missing.h5")), grt::FileError);
}

}  // namespace
