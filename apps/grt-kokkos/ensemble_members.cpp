#include "apps/grt-kokkos/ensemble_members.hpp"

#include <filesystem>
#include <set>
#include <stdexcept>

namespace grt {
namespace {

/// Whether a --set override names `key` ("key=value", spaces allowed around the key).
bool overrides_key(const std::string& setting, const std::string& key) {
  const std::size_t equals = setting.find('=');
  std::string name = setting.substr(0, equals);
  name.erase(0, name.find_first_not_of(" \t"));
  name.erase(name.find_last_not_of(" \t") + 1);
  return name == key;
}

}  // namespace

std::vector<EnsembleMember> ensemble_members(const EnsembleOptions& options) {
  if (options.seeds.empty()) throw std::invalid_argument("--seeds: give at least one seed");
  for (const std::string& setting : options.overrides)
    if (overrides_key(setting, "grains.seed"))
      throw std::invalid_argument("--set " + setting + ": the seeds of --seeds set grains.seed");
  const std::vector<std::string> scenes =
      options.scene_paths.empty() ? std::vector<std::string>{""} : options.scene_paths;
  std::vector<EnsembleMember> members;
  std::set<std::string> names;
  for (const std::string& scene_path : scenes) {
    for (std::uint64_t seed : options.seeds) {
      EnsembleMember m;
      m.index = members.size();
      m.scene_path = scene_path;
      m.scene_name = scene_path.empty() ? "default" : std::filesystem::path(scene_path).stem().string();
      m.seed = seed;
      m.name = m.scene_name + "-seed" + std::to_string(seed);
      m.overrides = options.overrides;
      m.overrides.push_back("grains.seed=" + std::to_string(seed));
      if (!names.insert(m.name).second)
        throw std::invalid_argument("two members would be called " + m.name +
                                    " (a seed given twice, or two scene files named " + m.scene_name + ")");
      members.push_back(m);
    }
  }
  return members;
}

Scene member_scene(const EnsembleMember& m) {
  return m.scene_path.empty() ? default_scene(m.overrides) : parse_scene_file(m.scene_path, m.overrides);
}

}  // namespace grt
