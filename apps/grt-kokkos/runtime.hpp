#pragma once
// Process start-up shared by grt-kokkos, the tests and the benchmarks.

#include <string>
#include <vector>

namespace grt {

/// The command line split in two: `kokkos` gets argv[0] and every --kokkos-... argument,
/// `program` gets argv[0] and the rest. Kokkos would otherwise also claim unprefixed options
/// such as --help and --threads that belong to the program.
struct SplitArguments {
  std::vector<std::string> kokkos;
  std::vector<std::string> program;
};
SplitArguments split_kokkos_arguments(int argc, char* argv[]);

/// argc/argv views of a list of strings; valid while the list lives and is not changed.
class Argv {
 public:
  explicit Argv(std::vector<std::string>& args);
  int& argc() { return argc_; }
  char** argv() { return pointers_.data(); }

 private:
  std::vector<char*> pointers_;
  int argc_;
};

/// If OMP_PROC_BIND and OMP_PLACES are both unset, sets OMP_PROC_BIND=spread and
/// OMP_PLACES=cores and re-executes the program, so OpenMP threads land on distinct cores.
/// The OpenMP runtime reads these variables when it is loaded, before main runs, so setting
/// them in-process would have no effect. Setting either variable yourself disables this.
/// Returns only if no re-execution was needed (or it failed, which is harmless).
void ensure_openmp_thread_binding(int argc, char* argv[]);

}  // namespace grt
