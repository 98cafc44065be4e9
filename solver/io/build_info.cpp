#include "solver/io/build_info.hpp"

#include <sstream>
#include <utility>

#include "kernels/types/precision.hpp"

namespace grt::build {

Info build_info() {
  Info info;
  info.version = version;
  info.git_revision = git_revision;
  info.kokkos_version = kokkos_version;
  info.backends = kokkos_backends;
  info.precision = precision_name;
  return info;
}

Info without_device(std::string reason) {
  Info info = build_info();
  info.device_error = std::move(reason);
  return info;
}

std::string format_info(const Info& info) {
  std::ostringstream out;
  out << "grt-kokkos:        " << info.version << "\n"
      << "git revision:      " << info.git_revision << "\n"
      << "Kokkos:            " << info.kokkos_version << "\n"
      << "backends:          " << info.backends << "\n";
  if (info.device_error.empty())
    out << "execution space:   " << info.default_execution_space << "\n"
        << "threads:           " << info.threads << "\n";
  else
    out << "device:            unavailable: " << info.device_error << "\n";
  out << "precision:         " << info.precision << "\n";
  return out.str();
}

}  // namespace grt::build
