// `grt-kokkos analyze` (apps/grt-kokkos/analyze_command.hpp) on small output files with synthetic frames of
// known interface wavelength: /analysis gets the documented shapes and the values of
// FrameAnalyzer on the same frames, the CSV files hold the same numbers to the bit, a second
// analysis replaces the group (also one the run wrote at its own cadence), and a missing file,
// a file that is not an output, a file without frames or a bad frame are errors that leave
// every file as it was. Host-only code (HDF5, FFTW): no backends to parametrise over.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "apps/grt-kokkos/analyze_command.hpp"
#include "kernels/kokkos_compat.hpp"
#include "solver/io/hdf5_io.hpp"
#include "solver/io/output_file.hpp"
#include "solver/scene/scene.hpp"
#include "temporary_directory.hpp"

namespace {

namespace fs = std::filesystem;
using grt::Real;
using grt::test::TemporaryDirectory;
using Shape = grt::h5::Shape;

constexpr int nx = 64, ny = 16;
constexpr double dx_m = 0.5e-3, dy_m = 0.5e-3;
constexpr double scene_threshold = 0.25;  // not the default 0.3, so the test sees where it came from
constexpr double packed = 0.6;
// Periods of the interface over nx·dx in each frame; 0 is a flat interface.
const std::vector<int> frame_modes{0, 4, 7};
constexpr double mean_height_m = 3.5e-3, amplitude_m = 1.0e-3;

double interface_m(int frame, int i) {
  return mean_height_m + amplitude_m * std::sin(2.0 * grt::pi * frame_modes[frame] * i / nx);
}

/// Dense above the interface, air below, linear in y through the scene's threshold from 1.7 dy
/// below it to 2.3 dy above, so the two nodes that bracket the crossing are on the straight part
/// and the interface finder recovers interface_m up to rounding.
std::vector<Real> solid_fraction(int frame) {
  std::vector<Real> rho(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      rho[std::size_t(j) * nx + i] =
          Real(std::clamp(scene_threshold + 0.15 * (j * dy_m - interface_m(frame, i)) / dy_m, 0.0, packed));
  return rho;
}

grt::OutputSetup sample_setup(const std::vector<Real>& diameter_m) {
  grt::OutputSetup s;
  s.run.program_version = "test";
  s.run.scene_toml = grt::to_toml(grt::default_scene({"analysis.interface_threshold=0.25"}));
  s.grid = {nx, ny, dx_m, dy_m, 0.0, 0.0};
  s.grain_diameter_m = diameter_m;
  s.write_xdmf = false;
  return s;
}

/// Appends the synthetic frames (all, or `frames` of them); `poisoned_frame` gets a NaN.
void write_frames(grt::OutputFile& out, std::size_t frames, int poisoned_frame = -1) {
  const std::vector<double> pressure(std::size_t(nx) * ny, 101325.0);
  const std::vector<Real> node_velocity(2 * pressure.size()), grains(2 * 3), spin(3);
  for (std::size_t f = 0; f < frames; ++f) {
    std::vector<Real> rho = solid_fraction(int(f));
    if (int(f) == poisoned_frame) rho[nx + 3] = std::numeric_limits<Real>::quiet_NaN();
    out.append_frame(
        {0.01 * double(f) + 1e-9, std::int64_t(100 * f + 3), rho, pressure, node_velocity, grains, grains, spin});
  }
}

/// What write_sample_output writes besides the frames.
struct SampleContent {
  std::size_t frames = frame_modes.size();
  int poisoned_frame = -1;       ///< this frame gets a NaN
  int inline_analysis_rows = 0;  ///< rows of /analysis as a run writes it, at its own cadence, with made-up values
};

/// A closed output file "run.h5" with the synthetic frames.
std::string write_sample_output(const TemporaryDirectory& dir, const SampleContent& content = {}) {
  const std::string path = dir.file("run.h5");
  const std::vector<Real> diameter_m(3, Real(140e-6));
  grt::OutputFile out(path, sample_setup(diameter_m));
  write_frames(out, content.frames, content.poisoned_frame);
  if (content.inline_analysis_rows > 0) {
    const std::vector<double> k_per_m(nx / 2, 1.0), heights(nx, 1e-3), spectrum(nx / 2, 1e-9);
    out.start_analysis(k_per_m, 0.3);
    for (int row = 0; row < content.inline_analysis_rows; ++row)
      out.append_analysis({0.004 * row, row, heights, spectrum, 1.0, 2.0, 3.0});
    out.append_value("/analysis/gas_content_pa_m2", 1.5, "Pa m^2");
  }
  out.close();
  return path;
}

grt::AnalyzeOptions options_for(const std::string& path) {
  grt::AnalyzeOptions o;
  o.output_path = path;
  return o;
}

/// analyze_command with its report on stderr captured; returns the exit code.
int analyze_quietly(const grt::AnalyzeOptions& options, std::string* messages = nullptr) {
  testing::internal::CaptureStderr();
  const int status = grt::analyze_command(options);
  const std::string captured = testing::internal::GetCapturedStderr();
  if (messages) *messages = captured;
  return status;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// analyze_command fails with `expected` in its message, leaves the output file's bytes as they
/// were and writes no CSV; returns the message.
std::string expect_failure_changing_nothing(const grt::AnalyzeOptions& options, const std::string& expected) {
  const std::string path = options.output_path, before = file_bytes(path);
  std::string messages;
  EXPECT_EQ(analyze_quietly(options, &messages), grt::analyze_error);
  EXPECT_NE(messages.find(expected), std::string::npos) << messages;
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_FALSE(fs::exists(grt::default_csv_path(path)));
  return messages;
}

/// Equal, or both NaN ("no structure" is NaN in the file and "nan" in the CSV).
bool same_value(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

double number(const std::string& cell) {
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a number: " << cell;
  return value;
}

const std::vector<std::string> analysis_datasets{"interface_height_m",
                                                 "interface_peak_k_per_m",
                                                 "interface_spectrum",
                                                 "k_per_m",
                                                 "mean_k_per_m",
                                                 "sigma_k_per_m",
                                                 "step",
                                                 "time_s"};

TEST(Analyze, WritesEveryFrameWithTheDocumentedShapesAndTheScenesThreshold) {
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);

  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  const std::size_t frames = frame_modes.size(), nk = nx / 2;
  EXPECT_EQ(file.member_names("/analysis"), analysis_datasets);
  EXPECT_EQ(file.shape("/analysis/time_s"), (Shape{frames}));
  EXPECT_EQ(file.shape("/analysis/step"), (Shape{frames}));
  EXPECT_EQ(file.shape("/analysis/k_per_m"), (Shape{nk}));
  EXPECT_EQ(file.shape("/analysis/interface_height_m"), (Shape{frames, nx}));
  EXPECT_EQ(file.shape("/analysis/interface_spectrum"), (Shape{frames, nk}));
  for (const char* name : {"mean_k_per_m", "sigma_k_per_m", "interface_peak_k_per_m"})
    EXPECT_EQ(file.shape(std::string("/analysis/") + name), (Shape{frames})) << name;
  EXPECT_EQ(file.attribute<double>("/analysis", "interface_threshold"), scene_threshold);
  EXPECT_EQ(file.read<double>("/analysis/time_s"), file.read<double>("/time"));
  EXPECT_EQ(file.read<std::int64_t>("/analysis/step"), file.read<std::int64_t>("/step"));
  EXPECT_EQ(file.string_attribute("/analysis/interface_spectrum", "units"), "m^2");

  // The known interfaces: heights to the rounding of the stored Real solid fraction (a float
  // build stores ρ to ~6e-8, which the ramp's slope 0.15/dy turns into ~4e-7 dy), and the
  // interface spectrum's peak at the mode's wave number m/(nx·dx); a flat interface has none.
  const auto k_per_m = file.read<double>("/analysis/k_per_m");
  const auto heights = file.read<double>("/analysis/interface_height_m");
  const auto peaks = file.read<double>("/analysis/interface_peak_k_per_m");
  const double height_tolerance_m = (sizeof(Real) == 4 ? 1e-6 : 1e-12) * dy_m;
  for (std::size_t f = 0; f < frames; ++f) {
    for (int i = 0; i < nx; ++i)
      EXPECT_NEAR(heights[f * nx + std::size_t(i)], interface_m(int(f), i), height_tolerance_m) << f << ", " << i;
    if (frame_modes[f] == 0) {
      EXPECT_TRUE(std::isnan(peaks[f])) << "a flat interface has no peak";
    } else {
      EXPECT_EQ(peaks[f], k_per_m[std::size_t(frame_modes[f]) - 1]) << f;
      EXPECT_NEAR(peaks[f], frame_modes[f] / (nx * dx_m), 1e-9 * peaks[f]);
    }
  }
}

TEST(Analyze, ValuesAreThoseOfFrameAnalyzerOnTheSameFrames) {
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);

  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  const auto mean_k = file.read<double>("/analysis/mean_k_per_m");
  const auto sigma_k = file.read<double>("/analysis/sigma_k_per_m");
  const auto spectra = file.read<double>("/analysis/interface_spectrum");
  grt::FrameAnalyzer analyzer(nx, dx_m, scene_threshold);
  EXPECT_EQ(file.read<double>("/analysis/k_per_m"), analyzer.k_per_m());
  for (std::size_t f = 0; f < frame_modes.size(); ++f) {
    const std::vector<Real> rho = solid_fraction(int(f));
    const grt::FrameAnalysis direct =
        analyzer.analyze({nx, ny, dx_m, dy_m, std::vector<double>(rho.begin(), rho.end())});
    EXPECT_TRUE(same_value(mean_k[f], direct.solid_fraction_moments.mean_k_per_m)) << f;
    EXPECT_TRUE(same_value(sigma_k[f], direct.solid_fraction_moments.sigma_k_per_m)) << f;
    const std::size_t nk = direct.interface_spectrum.size();
    EXPECT_EQ(std::vector<double>(spectra.begin() + f * nk, spectra.begin() + (f + 1) * nk), direct.interface_spectrum);
    if (frame_modes[f] != 0) {
      EXPECT_TRUE(std::isfinite(mean_k[f])) << "a wavy packing has structure";
    }
  }
  EXPECT_TRUE(std::isnan(mean_k[0])) << "every row of the flat frame is uniform: no structure";
}

TEST(Analyze, CsvFilesHoldTheFilesValuesBitForBit) {
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);
  EXPECT_EQ(grt::default_csv_path(path), dir.file("run.csv"));
  EXPECT_EQ(grt::interface_spectra_csv_path(dir.file("run.csv")), dir.file("run-interface-spectra.csv"));

  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  const auto time_s = file.read<double>("/analysis/time_s");
  const auto step = file.read<std::int64_t>("/analysis/step");
  const auto mean_k = file.read<double>("/analysis/mean_k_per_m");
  const auto sigma_k = file.read<double>("/analysis/sigma_k_per_m");
  const auto peak_k = file.read<double>("/analysis/interface_peak_k_per_m");
  const auto k_per_m = file.read<double>("/analysis/k_per_m");
  const auto spectra = file.read<double>("/analysis/interface_spectrum");
  const std::size_t frames = time_s.size(), nk = k_per_m.size();

  const auto table = read_csv(dir.file("run.csv"));
  ASSERT_EQ(table.size(), frames + 1);
  EXPECT_EQ(table[0], (std::vector<std::string>{"frame", "step", "time_s", "mean_k_per_m", "sigma_k_per_m",
                                                "interface_peak_k_per_m", "mean_k_per_mm", "sigma_k_per_mm"}));
  for (std::size_t f = 0; f < frames; ++f) {
    const auto& row = table[f + 1];
    ASSERT_EQ(row.size(), 8u);
    EXPECT_EQ(row[0], std::to_string(f));
    EXPECT_EQ(row[1], std::to_string(step[f]));
    EXPECT_EQ(number(row[2]), time_s[f]);
    EXPECT_TRUE(same_value(number(row[3]), mean_k[f])) << row[3];
    EXPECT_TRUE(same_value(number(row[4]), sigma_k[f])) << row[4];
    EXPECT_TRUE(same_value(number(row[5]), peak_k[f])) << row[5];
    EXPECT_TRUE(same_value(number(row[6]), mean_k[f] * 1e-3)) << row[6];
    EXPECT_TRUE(same_value(number(row[7]), sigma_k[f] * 1e-3)) << row[7];
  }

  const auto spectra_table = read_csv(dir.file("run-interface-spectra.csv"));
  ASSERT_EQ(spectra_table.size(), frames + 1);
  ASSERT_EQ(spectra_table[0].size(), 3 + nk);
  EXPECT_EQ(std::vector<std::string>(spectra_table[0].begin(), spectra_table[0].begin() + 3),
            (std::vector<std::string>{"frame", "step", "time_s"}));
  for (std::size_t m = 0; m < nk; ++m) EXPECT_EQ(number(spectra_table[0][3 + m]), k_per_m[m]);
  for (std::size_t f = 0; f < frames; ++f) {
    const auto& row = spectra_table[f + 1];
    ASSERT_EQ(row.size(), 3 + nk);
    EXPECT_EQ(row[1], std::to_string(step[f]));
    for (std::size_t m = 0; m < nk; ++m) EXPECT_EQ(number(row[3 + m]), spectra[f * nk + m]) << f << ", " << m;
  }
}

TEST(Analyze, CsvPathAndThresholdCanBeChosen) {
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  grt::AnalyzeOptions options = options_for(path);
  options.csv_path = dir.file("k.csv");
  options.interface_threshold = 0.4;
  ASSERT_EQ(analyze_quietly(options), grt::analyze_ok);
  EXPECT_TRUE(fs::exists(dir.file("k.csv")));
  EXPECT_TRUE(fs::exists(dir.file("k-interface-spectra.csv")));
  EXPECT_FALSE(fs::exists(dir.file("run.csv")));
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.attribute<double>("/analysis", "interface_threshold"), 0.4);
  // θ = 0.4 crosses the ramp 1 dy above the θ = 0.25 interface.
  EXPECT_NEAR(file.read<double>("/analysis/interface_height_m")[5], interface_m(0, 5) + dy_m, 1e-6 * dy_m);
}

TEST(Analyze, ASecondAnalysisReplacesTheGroup) {
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);
  const auto first_heights =
      grt::h5::File(path, grt::h5::File::Mode::read_only).read<double>("/analysis/interface_height_m");
  grt::AnalyzeOptions options = options_for(path);
  options.interface_threshold = 0.4;
  ASSERT_EQ(analyze_quietly(options), grt::analyze_ok);
  ASSERT_EQ(analyze_quietly(options), grt::analyze_ok);

  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.member_names("/"),
            (std::vector<std::string>{"analysis", "fields", "grid", "particles", "stats", "step", "time"}));
  EXPECT_EQ(file.member_names("/analysis"), analysis_datasets);
  EXPECT_EQ(file.shape("/analysis/interface_height_m"), (Shape{frame_modes.size(), nx}));
  EXPECT_EQ(file.shape("/analysis/mean_k_per_m"), (Shape{frame_modes.size()}));
  EXPECT_EQ(file.attribute<double>("/analysis", "interface_threshold"), 0.4);
  EXPECT_NE(file.read<double>("/analysis/interface_height_m"), first_heights);
}

TEST(Analyze, ReplacesTheInlineAnalysisOfARunAtItsOwnCadence) {
  TemporaryDirectory dir;
  SampleContent content;
  content.inline_analysis_rows = 5;
  const std::string path = write_sample_output(dir, content);
  ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);
  const grt::h5::File file(path, grt::h5::File::Mode::read_only);
  EXPECT_EQ(file.member_names("/analysis"), analysis_datasets) << "the whole group is replaced";
  EXPECT_EQ(file.shape("/analysis/interface_spectrum"), (Shape{frame_modes.size(), nx / 2}));
  EXPECT_EQ(file.read<double>("/analysis/time_s"), file.read<double>("/time"));
  EXPECT_EQ(file.attribute<double>("/analysis", "interface_threshold"), scene_threshold);
}

TEST(Analyze, AReplacementThatFailsHalfWayLeavesAValidOutputWithoutAPartialGroup) {
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);

  const std::vector<double> k_per_m(nx / 2, 1.0), heights(nx, 1e-3), short_heights(nx - 1), spectrum(nx / 2);
  const std::vector<grt::AnalysisRecord> records{{0.0, 0, heights, spectrum, 1.0, 2.0, 3.0},
                                                 {0.1, 1, short_heights, spectrum, 1.0, 2.0, 3.0}};
  EXPECT_THROW(grt::replace_analysis(path, k_per_m, 0.3, records), grt::FileError);
  {
    const grt::h5::File file(path, grt::h5::File::Mode::read_only);
    EXPECT_FALSE(file.exists("/analysis"));
    EXPECT_FALSE(file.exists("/analysis_incomplete"));
  }
  {
    const grt::OutputReader reader(path);
    EXPECT_EQ(reader.frame_count(), frame_modes.size());
    const std::vector<Real> rho = solid_fraction(2);
    EXPECT_EQ(reader.solid_fraction(2), std::vector<double>(rho.begin(), rho.end()));
  }
  EXPECT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok) << "and it can be analysed again";
}

TEST(Analyze, RepeatedAnalysesReuseTheSpaceOfTheGroupTheyReplace) {
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  const auto size_before = fs::file_size(path);
  ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);
  const auto size_analysed = fs::file_size(path);
  for (int again = 0; again < 3; ++again) ASSERT_EQ(analyze_quietly(options_for(path)), grt::analyze_ok);
  // Removing the old group before writing the new one lets HDF5 reuse its chunks; only some
  // metadata is new each time (a few KiB). Removed last, each analysis would add the group's size.
  EXPECT_LT(fs::file_size(path) - size_analysed, (size_analysed - size_before) / 4);
}

TEST(Analyze, AMissingFileIsAnErrorAndWritesNothing) {
  TemporaryDirectory dir;
  const std::string missing = dir.file("missing.h5");
  const std::string messages = expect_failure_changing_nothing(options_for(missing), "No such file");
  EXPECT_NE(messages.find(missing), std::string::npos) << messages;
}

TEST(Analyze, AnHdf5FileThatIsNoOutputIsAnErrorAndLeftAsItWas) {
  TemporaryDirectory dir;
  const std::string path = dir.file("other.h5");
  {
    grt::h5::File other(path, grt::h5::File::Mode::create_exclusive);
    const std::vector<double> time_s{0.0, 0.1};
    other.write<double>("/time", time_s.data(), {2});
    other.set_attribute("/", "format", std::string("something else"));
  }
  expect_failure_changing_nothing(options_for(path), "not a grt-kokkos output file");
}

TEST(Analyze, AFileWithoutFramesIsAnError) {
  TemporaryDirectory dir;
  SampleContent content;
  content.frames = 0;
  expect_failure_changing_nothing(options_for(write_sample_output(dir, content)), "has no frames");
}

TEST(Analyze, ABadFrameFailsBeforeAnythingIsWrittenAndTheOldAnalysisStays) {
  TemporaryDirectory dir;
  SampleContent content;
  content.poisoned_frame = 2;
  content.inline_analysis_rows = 1;
  expect_failure_changing_nothing(options_for(write_sample_output(dir, content)), "frame 2");
}

/// Replaces `name` of the closed output file `path` by a dataset of `dims`, values 0.5.
void replace_dataset(const std::string& path, const std::string& name, const Shape& dims) {
  grt::h5::File file(path, grt::h5::File::Mode::read_write);
  file.remove(name);
  const std::vector<double> values(grt::h5::File::element_count(dims), 0.5);
  file.write<double>(name, values.data(), dims);
  file.close();
}

TEST(Analyze, DatasetsThatDoNotFitTheGridAreErrorsNamingThem) {
  // Found by tests/fuzz (fuzz_output): a scalar /time ended the program (std::out_of_range), a
  // negative nx asked for 2^64 nodes, and a frame wider than the grid overflowed its buffer.
  struct Edit {
    std::function<void(const std::string& path)> edit;
    std::string message;
  };
  const std::vector<Edit> edits = {
      {[](const std::string& p) { replace_dataset(p, "/time", {}); }, "/time: expected a 1-D dataset"},
      {[](const std::string& p) {
         replace_dataset(p, "/particles/diameter", {3, 1});
       },
       "/particles/diameter: expected a 1-D dataset"},
      {[](const std::string& p) { replace_dataset(p, "/step", {2}); }, "/step: fewer rows than /time has frames"},
      {[](const std::string& p) {
         replace_dataset(p, "/fields/solid_fraction", {3, ny, nx + 1});
       },
       "/fields/solid_fraction: expected (frames, ny, nx) = (at least 3, 16, 64)"},
      {[](const std::string& p) {
         replace_dataset(p, "/fields/solid_fraction", {2, ny, nx});
       },
       "/fields/solid_fraction: expected (frames, ny, nx)"},
      {[](const std::string& p) {
         grt::h5::File file(p, grt::h5::File::Mode::read_write);
         file.set_attribute<std::int32_t>("/grid", "nx", -5);
         file.close();
       },
       "/grid: nx = -5, ny = 16"},
  };
  for (const Edit& e : edits) {
    TemporaryDirectory dir;
    const std::string path = write_sample_output(dir);
    e.edit(path);
    expect_failure_changing_nothing(options_for(path), "error: " + path + ": " + e.message);
  }
}

TEST(Analyze, FramesTheFileDoesNotHoldAreAnErrorBeforeAnythingIsAllocated) {
  // Found by tests/fuzz: a shape is a number in a header. 2^40 frames of which none is stored
  // were 8 TiB to allocate; HDF5 would have read them as fill values.
  TemporaryDirectory dir;
  const std::string path = write_sample_output(dir);
  {
    grt::h5::File file(path, grt::h5::File::Mode::read_write);
    const std::vector<double> time_s(3, 0.0);
    file.remove("/time");
    file.write<double>("/time", time_s.data(), {3});
    const hsize_t rows = hsize_t(1) << 40, dims[] = {rows, ny, nx}, chunk[] = {1, ny, nx};
    const hsize_t most[] = {H5S_UNLIMITED, ny, nx};
    file.remove("/fields/solid_fraction");
    const hid_t space = H5Screate_simple(3, dims, most), properties = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(properties, 3, chunk);
    H5Dclose(
        H5Dcreate2(file.id(), "/fields/solid_fraction", H5T_IEEE_F64LE, space, H5P_DEFAULT, properties, H5P_DEFAULT));
    H5Pclose(properties);
    H5Sclose(space);
    file.close();
  }
  expect_failure_changing_nothing(
      options_for(path), "/fields/solid_fraction: the file does not hold its values (3 chunks needed, 0 stored)");
}

TEST(Analyze, AThresholdOutsideZeroToOneIsAnError) {
  TemporaryDirectory dir;
  grt::AnalyzeOptions options = options_for(write_sample_output(dir));
  for (double threshold : {0.0, 1.0, 1.5, -0.2, std::numeric_limits<double>::quiet_NaN()}) {
    options.interface_threshold = threshold;
    expect_failure_changing_nothing(options, "not in (0, 1)");
  }
}

}  // namespace
