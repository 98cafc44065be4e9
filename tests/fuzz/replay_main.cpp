// A main for a fuzz target without libFuzzer: feeds it every file named on the command line, or
// in a directory named there (in name order), once each. CTest runs it over the target's corpus
// in the normal build (tests/fuzz/CMakeLists.txt), so every input found by fuzzing stays fixed.
// A crash or a broken promise of a reader ends the process; the last "replay:" line names the input.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_input.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_named_by(const fs::path& argument) {
  std::vector<fs::path> inputs;
  if (!fs::is_directory(argument)) return {argument};
  for (const auto& entry : fs::directory_iterator(argument))
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t replayed = 0;
  for (int a = 1; a < argc; ++a)
    for (const fs::path& input : inputs_named_by(argv[a])) {
      std::ifstream in(input, std::ios::binary);
      if (!in) grt::fuzz::fail("cannot read " + input.string());
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::printf("replay: %s (%zu bytes)\n", input.c_str(), bytes.size());
      std::fflush(stdout);
      LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      ++replayed;
    }
  std::printf("replayed %zu inputs\n", replayed);
  return replayed > 0 ? 0 : 1;  // no input: a corpus that went missing would pass unnoticed
}
