#include "apps/grt-kokkos/runtime.hpp"

#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace grt {

void ensure_openmp_thread_binding(int argc, char* argv[]) {
  if (std::getenv("OMP_PROC_BIND") != nullptr || std::getenv("OMP_PLACES") != nullptr) return;
  setenv("OMP_PROC_BIND", "spread", 0);
  setenv("OMP_PLACES", "cores", 0);
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  execv("/proc/self/exe", args.data());
  // execv only returns on failure; the run then goes on with the runtime's default binding.
}

SplitArguments split_kokkos_arguments(int argc, char* argv[]) {
  SplitArguments split;
  split.kokkos.emplace_back(argv[0]);
  split.program.emplace_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    (arg.rfind("--kokkos-", 0) == 0 ? split.kokkos : split.program).push_back(arg);
  }
  return split;
}

Argv::Argv(std::vector<std::string>& args) : argc_(int(args.size())) {
  for (auto& a : args) pointers_.push_back(a.data());
  pointers_.push_back(nullptr);
}

}  // namespace grt
