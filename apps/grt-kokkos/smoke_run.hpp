#pragma once
#include <ostream>

namespace grt::app {

/// Runs the deterministic reduction kernel on the default execution space, checks it
/// against the closed-form value and prints the result. Returns the exit status.
int smoke_run(std::ostream& out);

}  // namespace grt::app
