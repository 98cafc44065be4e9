// Checkpoint and packing files are inputs: a value that no run could have written is an error
// (exit 2) naming the file, the dataset or attribute and the first bad index, before any output
// file exists. The corrupted files are single values edited in a good checkpoint of the built-in
// scene with the HDF5 C API, as a user would with h5py; each runs through --restart and
// --packing.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "apps/grt-kokkos/run_command.hpp"
#include "kernels/contact_detection.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/io/file_io.hpp"
#include "solver/io/hdf5_io.hpp"
#include "solver/io/snapshot_checks.hpp"
#include "solver/model/grain_placement.hpp"
#include "solver/model/simulation.hpp"
#include "solver/model/simulation_checkpoint.hpp"
#include "temporary_directory.hpp"

namespace {

namespace fs = std::filesystem;
using grt::test::TemporaryDirectory;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

/// A checkpoint of the built-in scene as a run would write it: its grains on the loose start
/// lattice (inside the cell, diameters of the scene's spread), moving slowly, warm-start
/// contacts of grain pairs and a wall, gas fields on the scene's grid.
grt::CheckpointState builtin_checkpoint() {
  const grt::Scene scene = grt::default_scene();
  grt::PlacementRequest request;
  request.width_m = scene.cell.width_m;
  request.height_m = scene.cell.height_m;
  request.count = long(grt::resolved_grain_count(scene));
  request.mean_diameter_m = scene.grains.diameter_m;
  request.polydispersity = scene.grains.polydispersity;
  std::mt19937_64 rng(scene.grains.seed);
  grt::GrainRows rows = grt::grain_rows(grt::place_grains_on_lattice(request, rng));

  grt::CheckpointState c;
  c.step = 120;
  c.time_s = 2.4e-3;
  c.dt_s = 2.5e-5;
  c.last_dt_s = 2e-5;
  c.position_m = std::move(rows.position_m);
  c.diameter_m = std::move(rows.diameter_m);
  c.velocity_mps.assign(c.position_m.size(), grt::Real(-1e-3));
  c.angular_velocity_radps.assign(c.diameter_m.size(), grt::Real(2.5));
  c.contact_keys = {grt::contact_key(0, 1),  grt::contact_key(0, grt::wall_code(int(grt::Wall::top))),
                    grt::contact_key(1, 2),  grt::contact_key(1, 87),
                    grt::contact_key(7, 8),  grt::contact_key(85, grt::wall_code(int(grt::Wall::right))),
                    grt::contact_key(90, 91)};
  c.contact_impulses = {1e-9, 2e-9, 0.0, 5e-10, 3e-9, 1e-10, 4e-9};
  c.contact_tangential_impulses = {-2e-10, 5e-10, 0.0, -1e-10, 1e-9, 0.0, -3e-9};
  c.contact_colours = {0, 1, 2, 3, 0, 0, 0};
  const grt::NodeGrid grid = grt::scene_node_grid(scene);
  c.grid_nx = grid.nx;
  c.grid_ny = grid.ny;
  c.pressure_pa.assign(std::size_t(grid.nx) * std::size_t(grid.ny), -2.5);
  c.solid_fraction.assign(c.pressure_pa.size(), grt::Real(0.55));
  c.rng_state = {scene.grains.seed};
  c.scene_toml = grt::to_toml(scene);
  return c;
}

/// The good file, written once per process and copied for each test.
const std::string& good_checkpoint_path() {
  static TemporaryDirectory dir;
  static const std::string path = [] {
    const std::string p = dir.file("good.ckpt");
    grt::write_checkpoint(p, builtin_checkpoint());
    return p;
  }();
  return path;
}

/// Writes `values` over the elements `coordinates` (rank numbers each) of an existing dataset,
/// in place, as `f[name][index] = value` does in h5py; no coordinates: the whole dataset.
template <class T>
void overwrite(const std::string& path, const std::string& dataset, const std::vector<hsize_t>& coordinates,
               const std::vector<T>& values) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0) << path;
  const hid_t set = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
  ASSERT_GE(set, 0) << dataset;
  hid_t file_space = H5S_ALL, memory_space = H5S_ALL;
  if (!coordinates.empty()) {
    file_space = H5Dget_space(set);
    ASSERT_GE(H5Sselect_elements(file_space, H5S_SELECT_SET, values.size(), coordinates.data()), 0);
    const hsize_t count = values.size();
    memory_space = H5Screate_simple(1, &count, nullptr);
  }
  EXPECT_GE(H5Dwrite(set, grt::h5::Type<T>::memory(), memory_space, file_space, H5P_DEFAULT, values.data()), 0);
  if (!coordinates.empty()) {
    H5Sclose(memory_space);
    H5Sclose(file_space);
  }
  H5Dclose(set);
  EXPECT_GE(H5Fclose(file), 0);
}

template <class T>
void overwrite_one(const std::string& path, const std::string& dataset, const std::vector<hsize_t>& index, T value) {
  overwrite<T>(path, dataset, index, {value});
}

void set_root_attribute(const std::string& path, const std::string& name, double value) {
  grt::h5::File file(path, grt::h5::File::Mode::read_write);
  file.set_attribute<double>("/", name, value);
  file.close();
}

void reverse_contact_keys(const std::string& path) {
  auto keys = grt::h5::File(path, grt::h5::File::Mode::read_only).read<std::int64_t>("/contacts/keys");
  std::reverse(keys.begin(), keys.end());
  overwrite<std::int64_t>(path, "/contacts/keys", {}, keys);
}

/// One row of issue 16's table: an edit of a good file and what the message must name.
struct Corruption {
  std::string name;
  std::function<void(const std::string& path)> edit;
  std::string object;  ///< the dataset or attribute, with the first bad index
};

using Real = grt::Real;

const std::vector<Corruption>& corruptions() {
  static const std::vector<Corruption> rows = {
      {"TimeIsNaN", [](const std::string& p) { set_root_attribute(p, "time_s", nan); }, "attribute time_s"},
      {"ImpulseIsNegative", [](const std::string& p) { overwrite_one<double>(p, "/contacts/impulses", {3}, -1.0); },
       "/contacts/impulses[3]"},
      {"GasPressureIsNegative",  // the dataset holds p' = P - P0: P = -5 Pa
       [](const std::string& p) {
         overwrite_one<double>(p, "/gas/pressure_pa", {5, 7}, -101325.0 - 5.0);
       },
       "/gas/pressure_pa[5, 7]"},
      {"ContactKeysAreInReverseOrder", reverse_contact_keys, "/contacts/keys[1]"},
      {"ColourIsOutOfRange", [](const std::string& p) { overwrite_one<std::int32_t>(p, "/contacts/colours", {4}, 7); },
       "/contacts/colours[4]"},
      {"DiameterIsNegative",
       [](const std::string& p) { overwrite_one<Real>(p, "/grains/diameter_m", {17}, Real(-1e-4)); },
       "/grains/diameter_m[17]"},
      {"DiameterIsZero", [](const std::string& p) { overwrite_one<Real>(p, "/grains/diameter_m", {23}, Real(0)); },
       "/grains/diameter_m[23]"},
      {"VelocityIsInfinite",
       [](const std::string& p) {
         overwrite_one<Real>(p, "/grains/velocity_mps", {31, 1}, Real(inf));
       },
       "/grains/velocity_mps[31]"},
      {"GrainIsOutsideTheCell",
       [](const std::string& p) {
         overwrite_one<Real>(p, "/grains/position_m", {41, 0}, Real(-1e-3));
       },
       "/grains/position_m[41]"},
      {"DtIsNegative", [](const std::string& p) { set_root_attribute(p, "dt_s", -1.0); }, "attribute dt_s"},
      {"PositionIsNaN",
       [](const std::string& p) {
         overwrite_one<Real>(p, "/grains/position_m", {53, 1}, Real(nan));
       },
       "/grains/position_m[53]"},
  };
  return rows;
}

enum class Flag { restart, packing };
void PrintTo(Flag flag, std::ostream* out) {
  *out << (flag == Flag::restart ? "--restart" : "--packing");
}

class CorruptedSnapshot : public ::testing::TestWithParam<std::tuple<std::size_t, Flag>> {};

TEST_P(CorruptedSnapshot, ExitsTwoWithinASecondNamingTheFileAndTheDatasetAndWritesNothing) {
  const auto [row, flag] = GetParam();
  const Corruption& corruption = corruptions()[row];
  TemporaryDirectory dir;
  const std::string input = dir.file("edited.ckpt");
  fs::copy_file(good_checkpoint_path(), input);
  corruption.edit(input);

  grt::RunOptions options;  // the built-in scene, as the file's own
  (flag == Flag::restart ? options.restart_path : options.packing_path) = input;
  options.output_path = dir.file("out.h5");
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const auto start = std::chrono::steady_clock::now();
  const int status = grt::run_command(options);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string errors = testing::internal::GetCapturedStderr();
  testing::internal::GetCapturedStdout();

  EXPECT_EQ(status, grt::run_bad_input) << errors;
  EXPECT_NE(errors.find("error: " + input + ": " + corruption.object + ": "), std::string::npos) << errors;
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(input).parent_path()))
    files.push_back(entry.path().filename().string());
  EXPECT_EQ(files, std::vector<std::string>{"edited.ckpt"}) << "an output file was created";
  // Issue 16 asks for "within a second". Measured: 1-2 ms here; 0.13-0.27 s for the whole
  // command line program (Kokkos start-up included) on a busy two-core machine.
  EXPECT_LT(wall_s, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Issue16Table, CorruptedSnapshot,
                         ::testing::Combine(::testing::Range(std::size_t(0), corruptions().size()),
                                            ::testing::Values(Flag::restart, Flag::packing)),
                         [](const ::testing::TestParamInfo<CorruptedSnapshot::ParamType>& info) {
                           return corruptions()[std::get<0>(info.param)].name +
                                  (std::get<1>(info.param) == Flag::restart ? "_Restart" : "_Packing");
                         });

/// The message of check_snapshot_values on `state`, or "" if it passes.
std::string rejection(const grt::CheckpointState& state, grt::SnapshotUse use = grt::SnapshotUse::restart) {
  try {
    grt::check_snapshot_values(state, grt::default_scene(), "x.ckpt", use);
  } catch (const grt::FileError& error) {
    return error.what();
  }
  return "";
}

TEST(SnapshotChecks, AGoodCheckpointOfTheBuiltInScenePassesAsRestartAndAsPacking) {
  const grt::CheckpointState good = grt::read_checkpoint(good_checkpoint_path());
  EXPECT_EQ(rejection(good, grt::SnapshotUse::restart), "");
  EXPECT_EQ(rejection(good, grt::SnapshotUse::packing), "");
}

TEST(SnapshotChecks, ASnapshotsSpinAndTangentialImpulsesGoToTheCheckpointAndBack) {
  const grt::Scene scene = grt::default_scene();
  const grt::CheckpointState c = builtin_checkpoint();
  const grt::SimulationSnapshot s = grt::snapshot_of(c);
  EXPECT_EQ(s.angular_velocity_radps, c.angular_velocity_radps);
  EXPECT_EQ(s.contacts.tangential_impulse_Ns, c.contact_tangential_impulses);
  const grt::CheckpointState again = grt::checkpoint_of(s, grt::scene_node_grid(scene), scene);
  EXPECT_EQ(again.angular_velocity_radps, c.angular_velocity_radps);
  EXPECT_EQ(again.contact_tangential_impulses, c.contact_tangential_impulses);

  // A frictionless snapshot has neither, and its checkpoint neither.
  grt::SimulationSnapshot frictionless = s;
  frictionless.angular_velocity_radps.clear();
  frictionless.contacts.tangential_impulse_Ns.clear();
  const grt::CheckpointState without = grt::checkpoint_of(frictionless, grt::scene_node_grid(scene), scene);
  EXPECT_TRUE(without.angular_velocity_radps.empty());
  EXPECT_TRUE(without.contact_tangential_impulses.empty());
}

TEST(SnapshotChecks, ASavedPackingHasNoStepToContinueWithSoItIsNoRestart) {
  // --save-packing writes t = 0, dt_s = 0, no contacts and no gas fields.
  grt::CheckpointState packing = builtin_checkpoint();
  packing.step = 0;
  packing.time_s = packing.dt_s = packing.last_dt_s = 0.0;
  packing.contact_keys.clear();
  packing.contact_impulses.clear();
  packing.contact_colours.clear();
  packing.contact_tangential_impulses.clear();
  packing.pressure_pa.clear();
  packing.solid_fraction.clear();
  packing.grid_nx = packing.grid_ny = 0;
  EXPECT_EQ(rejection(packing, grt::SnapshotUse::packing), "");
  EXPECT_NE(rejection(packing).find("x.ckpt: attribute dt_s: 0 s, expected a finite step > 0"), std::string::npos);
}

/// Each check beyond the table: the value, and the object the message must name.
TEST(SnapshotChecks, EveryValueOutsideWhatARunWritesIsNamedWithItsFirstIndex) {
  const grt::Scene scene = grt::default_scene();
  const double d = scene.grains.diameter_m, p = scene.grains.polydispersity;
  const auto n = std::int64_t(grt::resolved_grain_count(scene));
  const std::vector<std::pair<std::function<void(grt::CheckpointState&)>, std::string>> cases = {
      {[](auto& c) { c.step = -1; }, "attribute step: -1"},
      {[](auto& c) { c.time_s = -1e-3; }, "attribute time_s"},
      {[](auto& c) { c.time_s = inf; }, "attribute time_s"},
      {[](auto& c) { c.dt_s = nan; }, "attribute dt_s"},
      {[](auto& c) { c.last_dt_s = -1e-5; }, "attribute last_dt_s"},
      // 1 % beyond the spread on either side
      {[=](auto& c) { c.diameter_m[4] = Real(d * (1 + p) * 1.01); }, "/grains/diameter_m[4]"},
      {[=](auto& c) { c.diameter_m[5] = Real(d * (1 - p) * 0.99); }, "/grains/diameter_m[5]"},
      {[](auto& c) { c.diameter_m[6] = Real(nan); }, "/grains/diameter_m[6]"},
      // centre inside, but the disk 0.3 d into the left wall (contacts.max_overlap_d = 0.2)
      {[=](auto& c) { c.position_m[2 * 9] = Real(0.5 * c.diameter_m[9] - 0.3 * d); }, "/grains/position_m[9]"},
      {[=](auto& c) { c.position_m[2 * 10 + 1] = Real(scene.cell.height_m + 1e-5); }, "/grains/position_m[10]"},
      {[](auto& c) { c.velocity_mps[2 * 11] = Real(nan); }, "/grains/velocity_mps[11]"},
      {[](auto& c) { c.angular_velocity_radps[12] = Real(nan); }, "/grains/angular_velocity_radps[12]: nan rad/s"},
      {[](auto& c) { c.angular_velocity_radps[13] = Real(-inf); }, "/grains/angular_velocity_radps[13]: -inf"},
      {[](auto& c) { c.contact_keys[2] = c.contact_keys[1]; }, "/contacts/keys[2]"},  // twice
      {[=](auto& c) { c.contact_keys.back() = grt::contact_key(int(n), int(n) + 1); }, "/contacts/keys[6]"},
      {[=](auto& c) { c.contact_keys.back() = grt::contact_key(90, int(n)); }, "/contacts/keys[6]"},
      {[](auto& c) { c.contact_keys.back() = grt::contact_key(90, 89); }, "/contacts/keys[6]"},  // j < i
      {[](auto& c) { c.contact_keys[0] = -5; }, "/contacts/keys[0]"},
      {[](auto& c) { c.contact_impulses[4] = nan; }, "/contacts/impulses[4]"},
      {[](auto& c) { c.contact_tangential_impulses[5] = inf; }, "/contacts/tangential_impulses[5]: inf N s"},
      {[](auto& c) { c.contact_tangential_impulses[6] = nan; }, "/contacts/tangential_impulses[6]"},
      {[](auto& c) { c.pressure_pa[3] = inf; }, "/gas/pressure_pa[0, 3]"},
      {[](auto& c) { c.pressure_pa[c.grid_nx + 2] = nan; }, "/gas/pressure_pa[1, 2]"},
      {[](auto& c) { c.solid_fraction[c.grid_nx] = Real(1.0); }, "/gas/solid_fraction[1, 0]"},
      {[](auto& c) { c.solid_fraction[1] = Real(-0.01); }, "/gas/solid_fraction[0, 1]"},
      {[](auto& c) { c.solid_fraction[2] = Real(nan); }, "/gas/solid_fraction[0, 2]"},
  };
  const grt::CheckpointState good = builtin_checkpoint();
  ASSERT_EQ(rejection(good), "");
  for (const auto& [edit, object] : cases) {
    grt::CheckpointState bad = good;
    edit(bad);
    EXPECT_NE(rejection(bad).find("x.ckpt: " + object), std::string::npos)
        << "expected " << object << ", got: " << rejection(bad);
  }
}

TEST(SnapshotChecks, ValuesAtTheEdgesOfWhatIsAllowedPass) {
  const grt::Scene scene = grt::default_scene();
  const double d = scene.grains.diameter_m, p = scene.grains.polydispersity;
  grt::CheckpointState edges = builtin_checkpoint();
  edges.diameter_m[0] = Real(d * (1 + p));
  edges.diameter_m[1] = Real(d * (1 - p));
  // grain 2 touches the left wall, overlapping it by 0.1 d (contacts.max_overlap_d = 0.2)
  edges.position_m[2 * 2] = Real(0.5 * edges.diameter_m[2] - 0.1 * d);
  edges.solid_fraction[0] = Real(0.0);
  edges.contact_impulses[0] = 0.0;
  // Spin and tangential impulses of either sign; none at all (a frictionless run) passes too.
  edges.angular_velocity_radps[3] = Real(-1e4);
  edges.contact_tangential_impulses[1] = -1e-6;
  edges.pressure_pa[0] = -0.5 * scene.gas.initial_pressure_Pa;  // half a vacuum
  edges.step = 0;
  edges.time_s = edges.last_dt_s = 0.0;  // a run interrupted before its first step
  EXPECT_EQ(rejection(edges), "");
  edges.angular_velocity_radps.clear();
  edges.contact_tangential_impulses.clear();
  EXPECT_EQ(rejection(edges), "");
}

}  // namespace
