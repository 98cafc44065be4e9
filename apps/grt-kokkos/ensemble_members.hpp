#pragma once
// The members of `grt-kokkos ensemble`: every scene file (or the built-in scene) with every
// seed, in that order, each with the ensemble's --set overrides and its seed as grains.seed.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace grt {

struct EnsembleOptions {
  std::vector<std::string> scene_paths;  ///< empty: the built-in scene
  std::vector<std::uint64_t> seeds;      ///< one member per scene and seed
  std::vector<std::string> overrides;    ///< --set key=value, for every member
  std::string directory;                 ///< where the members' files and the summary go
  std::optional<std::size_t> member;     ///< run only this member (a Slurm array task)
  bool summary_only = false;             ///< run nothing; write the summary of what is in `directory`
};

struct EnsembleMember {
  std::size_t index = 0;   ///< scene-major: scene s, seed k is s × (number of seeds) + k
  std::string name;        ///< <scene name>-seed<seed>: the stem of its files in the directory
  std::string scene_name;  ///< the scene file's stem; "default" for the built-in scene
  std::string scene_path;  ///< empty: the built-in scene
  std::uint64_t seed = 0;
  std::vector<std::string> overrides;  ///< the ensemble's, then grains.seed=<seed>
};

/// The members, in index order. Throws std::invalid_argument for what the command line cannot
/// mean: no seed, a --set of grains.seed (the seeds set it), or two members of the same name (a
/// seed given twice, or two scene files with the same stem).
std::vector<EnsembleMember> ensemble_members(const EnsembleOptions& options);

/// The member's resolved scene. Throws SceneError.
Scene member_scene(const EnsembleMember& member);

}  // namespace grt
