#pragma once
// What a run is asked to do, as `grt-kokkos run`'s options or a C++ caller give it: the scene,
// what it starts from, where its files go. Plain C++ (no Kokkos), so that the command line's
// host-only front end fills it in; run_scene (scene_run.hpp) runs it.

#include <optional>
#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace grt {

struct RunOptions {
  std::string scene_path;  ///< empty: the built-in scene, unless `scene` is given
  /// A scene built in code, instead of scene_path; `overrides` apply to it as to a file's, and
  /// output_path must be given (there is no file name to take one from).
  std::optional<Scene> scene;
  std::vector<std::string> overrides;  ///< --set key=value, applied before validation
  std::string output_path;             ///< empty: <scene name>.h5 (restart: <checkpoint>-restart.h5)
  std::string restart_path;            ///< continue from this checkpoint, its scene (scene_path, scene unused)
  std::string packing_path;            ///< use this saved packing instead of settling one
  std::string save_packing_path;       ///< save the settled packing here
  /// steps whose contact problem goes to <output>-contact-problems.h5 (contact_problem_file.hpp)
  std::vector<long> contact_problem_steps;
  bool force = false;  ///< overwrite existing output and checkpoint files
};

}  // namespace grt
