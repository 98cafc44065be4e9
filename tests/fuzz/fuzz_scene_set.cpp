// Fuzz target: `--set key=value` arguments on the built-in scene. The input is the arguments,
// each ended by a NUL byte as in argv (the last one may lack it), so an argument can hold any other
// byte, line breaks included; default_scene either gives a scene that check_accepted_scene keeps,
// or throws SceneError naming the override (solver/scene/scene.hpp).

#include <vector>

#include "fuzz_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = grt::fuzz::text_of(data, size);
  std::vector<std::string> overrides;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\0', begin), text.size());
    overrides.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  grt::Scene scene;
  try {
    scene = grt::default_scene(overrides);
  } catch (const grt::SceneError&) {
    return 0;
  }
  grt::fuzz::check_accepted_scene(scene);
  return 0;
}
