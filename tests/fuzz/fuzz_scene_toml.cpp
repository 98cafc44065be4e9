// Fuzz target: a scene file. The input is the file's text; parse_scene either gives a scene that
// check_accepted_scene keeps, or throws SceneError naming where and what (solver/scene/scene.hpp).

#include "fuzz_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  grt::Scene scene;
  try {
    scene = grt::parse_scene(grt::fuzz::text_of(data, size), "fuzz.toml");
  } catch (const grt::SceneError&) {
    return 0;
  }
  grt::fuzz::check_accepted_scene(scene);
  return 0;
}
