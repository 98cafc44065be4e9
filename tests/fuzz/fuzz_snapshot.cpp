// Fuzz target: a checkpoint or packing file, read as `grt-kokkos run --restart` and `--packing`
// read it (apps/grt-kokkos/run_command.cpp). The input is the file's bytes. read_checkpoint
// either gives a state whose arrays fit each other (CheckpointState::validate) or throws
// FileError; the file's scene either parses or throws SceneError; check_snapshot_values, as a
// restart and as a packing, passes or throws FileError naming the dataset or attribute
// (solver/io/checkpoint.hpp, solver/io/snapshot_checks.hpp).

#include <stdexcept>

#include "fuzz_input.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/io/file_io.hpp"
#include "solver/io/snapshot_checks.hpp"
#include "solver/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = grt::fuzz::input_file(data, size, "input.ckpt");
  grt::CheckpointState state;
  try {
    state = grt::read_checkpoint(path);
  } catch (const grt::FileError&) {
    return 0;
  }
  try {
    state.validate();
  } catch (const std::invalid_argument& error) {
    grt::fuzz::fail(std::string("read_checkpoint gave an inconsistent state: ") + error.what());
  }
  grt::Scene scene;
  try {
    scene = grt::parse_scene(state.scene_toml, path + " (scene)");
  } catch (const grt::SceneError&) {
    return 0;
  }
  for (const grt::SnapshotUse use : {grt::SnapshotUse::restart, grt::SnapshotUse::packing}) {
    try {
      grt::check_snapshot_values(state, scene, path, use);
    } catch (const grt::FileError&) {
    }
  }
  return 0;
}
