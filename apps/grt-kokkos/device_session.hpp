#pragma once
// Kokkos for the commands that need a device. This header is plain C++, so the host-only
// command line (main.cpp) can start Kokkos without being compiled by nvcc.

#include <memory>
#include <string>
#include <vector>

namespace grt {

/// Kokkos initialised for the object's lifetime with `kokkos_arguments` (argv[0] first, then
/// the --kokkos-... options); finalised when it is destroyed. One per process.
class DeviceSession {
 public:
  explicit DeviceSession(std::vector<std::string> kokkos_arguments);
  ~DeviceSession();
  DeviceSession(const DeviceSession&) = delete;
  DeviceSession& operator=(const DeviceSession&) = delete;

 private:
  struct Guard;
  std::unique_ptr<Guard> guard_;
};

/// `grt-kokkos info`: version, revision, Kokkos, backends, threads, precision (Kokkos started).
std::string info_report();

}  // namespace grt
