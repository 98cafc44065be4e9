#pragma once
// What this binary is: version, revision, Kokkos and its backends, threads, precision. The
// build's part is known without starting Kokkos (build_info()); the device part is collected
// by collect_info() (solver/model/device_info.hpp).

#include <string>

namespace grt::build {

extern const char* const version;
extern const char* const git_revision;
extern const char* const kokkos_version;   ///< the Kokkos built against, e.g. "4.6.1"
extern const char* const kokkos_backends;  ///< its enabled execution spaces, e.g. "Serial, OpenMP"

struct Info {
  std::string version;
  std::string git_revision;
  std::string kokkos_version;           ///< e.g. "3.4.1"
  std::string backends;                 ///< enabled execution spaces, e.g. "Serial, OpenMP"
  std::string precision;                ///< "double" or "float"
  std::string default_execution_space;  ///< where kernels run, e.g. "OpenMP"; empty without a device
  int threads = 0;                      ///< concurrency of the default execution space
  std::string device_error;             ///< why the device could not be started; empty if it was
};

/// Everything but the device part (execution space, threads), without starting Kokkos.
Info build_info();
/// build_info() of a binary whose device cannot be started, with the reason.
Info without_device(std::string reason);

/// Multi-line human-readable report, one "key: value" per line; without a device, the device
/// line says why it is unavailable.
std::string format_info(const Info& info);

}  // namespace grt::build
