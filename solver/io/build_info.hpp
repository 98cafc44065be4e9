#pragma once
// What this binary is: version, revision, Kokkos and its backends, threads, precision. The
// device part is collected by collect_info() (solver/model/device_info.hpp).

#include <string>
#include <vector>

namespace grt::build {

extern const char* const version;
extern const char* const git_revision;

struct Info {
  std::string version;
  std::string git_revision;
  std::string kokkos_version;           ///< e.g. "3.4.1"
  std::vector<std::string> backends;    ///< enabled execution spaces, e.g. {"Serial", "OpenMP"}
  std::string default_execution_space;  ///< where kernels run, e.g. "OpenMP"
  int threads = 0;                      ///< concurrency of the default execution space
  std::string precision;                ///< "double" or "float"
};

/// Multi-line human-readable report, one "key: value" per line.
std::string format_info(const Info& info);

}  // namespace grt::build
