#include "bench_options.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace grt::bench {
namespace {

std::vector<BenchOption>& registered_options() {
  static std::vector<BenchOption> options;
  return options;
}

/// The value of `option` at argv[k] (in the same or the next word), and how many words it took.
int match(const BenchOption& option, int k, int argc, char** argv, std::string& value) {
  const std::string word = argv[k];
  if (word.rfind(option.name + "=", 0) == 0) {
    value = word.substr(option.name.size() + 1);
    return 1;
  }
  if (word != option.name) return 0;
  if (k + 1 >= argc) throw std::invalid_argument(option.name + " needs a value");
  value = argv[k + 1];
  return 2;
}

}  // namespace

bool long_benchmarks() {
  const char* value = std::getenv("GRT_BENCH_LONG");
  return value != nullptr && std::strcmp(value, "1") == 0;
}

bool add_bench_option(BenchOption option) {
  registered_options().push_back(std::move(option));
  return true;
}

void take_bench_options(int& argc, char** argv) {
  int kept = 1;
  for (int k = 1; k < argc;) {
    int taken = 0;
    for (const BenchOption& option : registered_options()) {
      std::string value;
      taken = match(option, k, argc, argv, value);
      if (taken == 0) continue;
      option.apply(value);
      break;
    }
    if (taken == 0) {
      if (std::strcmp(argv[k], "--help") == 0)
        for (const BenchOption& option : registered_options())
          std::printf("  %s VALUE\n      %s\n", option.name.c_str(), option.help.c_str());
      argv[kept++] = argv[k++];
    } else {
      k += taken;
    }
  }
  argc = kept;
  argv[argc] = nullptr;
}

}  // namespace grt::bench
