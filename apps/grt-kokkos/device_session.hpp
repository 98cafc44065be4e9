#pragma once
// The commands that need a device, `run` and `info`, as the host-only front end (main.cpp) calls
// them. They are built into a module, grt-kokkos-device.so beside the executable, that the front
// end loads only for these commands (device_module.hpp): the executable links neither Kokkos nor
// a GPU driver, so --help, --version and analyze work on a machine without a usable device.
// Plain C++: the front end is not compiled by nvcc.

#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "apps/grt-kokkos/run_command.hpp"
#include "solver/io/build_info.hpp"

namespace grt {

/// What run_many tells its caller, on the caller's thread: before run i starts, and after it ended.
struct RunListener {
  std::function<void(std::size_t run)> started;
  std::function<void(std::size_t run, const RunOutcome& outcome)> finished;
};

/// The module's entry points. `kokkos_arguments`: argv[0], then the --kokkos-... options; each
/// call starts Kokkos with them and finalises it before it returns. One call per process:
/// Kokkos cannot be started again once finalised.
struct DeviceCommands {
  /// `grt-kokkos run`; if Kokkos cannot start, one line on stderr and run_bad_input.
  int (*run)(const std::vector<std::string>& kokkos_arguments, const RunOptions& options);
  /// Several runs one after another in one Kokkos session (`grt-kokkos ensemble`). A run that
  /// fails does not stop the others; one that is interrupted (exit code 128 + signal) does, and
  /// its code is returned. Otherwise run_ok, or, if Kokkos cannot start, one line on stderr and
  /// run_bad_input before any run.
  int (*run_many)(const std::vector<std::string>& kokkos_arguments, const std::vector<RunOptions>& runs,
                  const RunListener& listener);
  /// The build's report with the device part, or with device_error if Kokkos cannot start.
  build::Info (*info)(const std::vector<std::string>& kokkos_arguments);
};

/// What `run` does when the device cannot be started, wherever that is found out (the module does
/// not load, or Kokkos does not start): one line on stderr, and run_bad_input.
inline int refuse_run_without_device(const std::string& reason) {
  std::fprintf(stderr, "error: run needs a device: %s\n", reason.c_str());
  return run_bad_input;
}

}  // namespace grt

/// The module's one exported symbol.
extern "C" const grt::DeviceCommands* grt_device_commands();
