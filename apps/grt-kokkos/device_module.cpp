#include "apps/grt-kokkos/device_module.hpp"

#include <dlfcn.h>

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
  return device != nullptr ? device->run(kokkos_arguments, options) : refuse_run_without_device(error);
}

int run_many_on_device(const std::vector<std::string>& kokkos_arguments, const std::vector<RunOptions>& runs,
                       const RunListener& listener) {
  std::string error;
  const DeviceCommands* device = load_device_commands(error);
  return device != nullptr ? device->run_many(kokkos_arguments, runs, listener) : refuse_run_without_device(error);
}

build::Info device_info(const std::vector<std::string>& kokkos_arguments) {
  std::string error;
  const DeviceCommands* device = load_device_commands(error);
  return device != nullptr ? device->info(kokkos_arguments) : build::without_device(error);
}

}  // namespace grt
