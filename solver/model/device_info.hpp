#pragma once
// What the device side of this binary is: Kokkos, its backends and threads, filled into the
// build's report (solver/io/build_info.hpp).

#include "solver/io/build_info.hpp"

namespace grt::build {

/// Needs Kokkos to be initialised (for the thread count).
Info collect_info();

}  // namespace grt::build
