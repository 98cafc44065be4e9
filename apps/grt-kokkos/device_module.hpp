#pragma once
// The front end's side of the device module (device_session.hpp): loads grt-kokkos-device.so
// from beside the executable when a command needs a device, and says why when it cannot (on a
// CUDA build without a GPU driver, the module's libcuda.so.1 is missing).

#include <string>
#include <vector>

#include "apps/grt-kokkos/device_session.hpp"
#include "apps/grt-kokkos/run_command.hpp"
#include "solver/io/build_info.hpp"

namespace grt {

/// `grt-kokkos run` on the device; without one, one line on stderr and run_bad_input.
int run_on_device(const std::vector<std::string>& kokkos_arguments, const RunOptions& options);

/// DeviceCommands::run_many on the device; without one, one line on stderr and run_bad_input.
int run_many_on_device(const std::vector<std::string>& kokkos_arguments, const std::vector<RunOptions>& runs,
                       const RunListener& listener);

/// `grt-kokkos info`: the build's report, with the device part or the reason it is unavailable.
build::Info device_info(const std::vector<std::string>& kokkos_arguments);

}  // namespace grt
