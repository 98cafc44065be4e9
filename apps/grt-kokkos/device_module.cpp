#include "apps/grt-kokkos/device_module.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <filesystem>

#include "apps/grt-kokkos/device_session.hpp"

namespace grt {
namespace {

/// The module's entry points, or nullptr with the reason in `error`. Loaded once and never
/// unloaded: Kokkos lives in it until the process ends.
const DeviceCommands* load_device_commands(std::string& error) {
  std::error_code ignored;
  const auto path = std::filesystem::read_symlink("/proc/self/exe", ignored).parent_path() / "grt-kokkos-device.so";
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) {
    error = std::string("cannot load the device part: ") + dlerror();
    return nullptr;
  }
  using Entry = const DeviceCommands* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(module, "grt_device_commands"));
  if (entry == nullptr) {
    error = path.string() + ": not a grt-kokkos device module";
    return nullptr;
  }
  return entry();
}

}  // namespace

int run_on_device(const std::vector<std::string>& kokkos_arguments, const RunOptions& options) {
  std::string error;
  const DeviceCommands* device = load_device_commands(error);
  if (device == nullptr) {
    std::fprintf(stderr, "error: run needs a device: %s\n", error.c_str());
    return run_bad_input;
  }
  return device->run(kokkos_arguments, options);
}

build::Info device_info(const std::vector<std::string>& kokkos_arguments) {
  std::string error;
  const DeviceCommands* device = load_device_commands(error);
  if (device != nullptr) return device->info(kokkos_arguments);
  build::Info without_device = build::build_info();
  without_device.device_error = error;
  return without_device;
}

}  // namespace grt
