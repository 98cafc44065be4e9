#include "solver/model/device_info.hpp"

#include <Kokkos_Core.hpp>

namespace grt::build {

Info collect_info() {
  Info info = build_info();
  info.default_execution_space = Kokkos::DefaultExecutionSpace::name();
  info.threads = Kokkos::DefaultExecutionSpace().concurrency();
  return info;
}

}  // namespace grt::build
