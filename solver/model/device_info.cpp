#include "solver/model/device_info.hpp"

#include <Kokkos_Core.hpp>

#include "kernels/types/precision.hpp"

namespace grt::build {
namespace {

std::string kokkos_version_string() {
  const int v = KOKKOS_VERSION;
  return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
}

std::vector<std::string> enabled_backends() {
  std::vector<std::string> names;
#if defined(KOKKOS_ENABLE_SERIAL)
  names.emplace_back("Serial");
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
  names.emplace_back("OpenMP");
#endif
#if defined(KOKKOS_ENABLE_THREADS)
  names.emplace_back("Threads");
#endif
#if defined(KOKKOS_ENABLE_CUDA)
  names.emplace_back("Cuda");
#endif
#if defined(KOKKOS_ENABLE_HIP)
  names.emplace_back("HIP");
#endif
  return names;
}

}  // namespace

Info collect_info() {
  Info info;
  info.version = version;
  info.git_revision = git_revision;
  info.kokkos_version = kokkos_version_string();
  info.backends = enabled_backends();
  info.default_execution_space = Kokkos::DefaultExecutionSpace::name();
  info.threads = Kokkos::DefaultExecutionSpace().concurrency();
  info.precision = precision_name;
  return info;
}

}  // namespace grt::build
