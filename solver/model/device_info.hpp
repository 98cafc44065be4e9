#pragma once
// What the device side of this binary is: Kokkos, its backends and threads, filled into the
// build's report (solver/io/build_info.hpp).

#include "solver/io/build_info.hpp"

namespace grt::build {

/// build_info() and the default execution space with its threads; needs Kokkos to be initialised.
Info collect_info();

}  // namespace grt::build
