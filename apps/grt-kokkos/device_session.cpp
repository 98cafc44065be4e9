#include "apps/grt-kokkos/device_session.hpp"

#include <Kokkos_Core.hpp>

#include "apps/grt-kokkos/runtime.hpp"
#include "solver/model/device_info.hpp"

namespace grt {

struct DeviceSession::Guard {
  std::vector<std::string> arguments;
  Argv argv;
  Kokkos::ScopeGuard kokkos;
  explicit Guard(std::vector<std::string> args)
      : arguments(std::move(args)), argv(arguments), kokkos(argv.argc(), argv.argv()) {}
};

DeviceSession::DeviceSession(std::vector<std::string> kokkos_arguments)
    : guard_(std::make_unique<Guard>(std::move(kokkos_arguments))) {}

DeviceSession::~DeviceSession() = default;

std::string info_report() {
  return build::format_info(build::collect_info());
}

}  // namespace grt
