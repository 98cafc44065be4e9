#pragma once
// What the two scene targets check of a scene that parse_scene accepted (solver/scene/scene.hpp):
// it passes validate_scene, and its fully resolved TOML (to_toml) parses back to the same scene.

#include "fuzz_input.hpp"
#include "solver/scene/scene.hpp"

namespace grt::fuzz {

inline void check_accepted_scene(const Scene& scene) {
  std::string resolved;
  try {
    validate_scene(scene);
    resolved = to_toml(scene);
    if (parse_scene(resolved, "resolved scene") != scene) fail("to_toml does not parse back to the same scene");
  } catch (const SceneError& error) {
    fail(std::string("an accepted scene is refused: ") + error.what() + "\n" + resolved);
  }
}

}  // namespace grt::fuzz
