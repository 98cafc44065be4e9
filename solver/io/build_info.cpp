#include "solver/io/build_info.hpp"

#include <sstream>

namespace grt::build {
std::string format_info(const Info& info) {
  std::ostringstream out;
  out << "grt-kokkos:        " << info.version << "\n"
      << "git revision:      " << info.git_revision << "\n"
      << "Kokkos:            " << info.kokkos_version << "\n"
      << "backends:          ";
  for (std::size_t i = 0; i < info.backends.size(); ++i) out << (i ? ", " : "") << info.backends[i];
  out << "\n"
      << "execution space:   " << info.default_execution_space << "\n"
      << "threads:           " << info.threads << "\n"
      << "precision:         " << info.precision << "\n";
  return out.str();
}

}  // namespace grt::build
