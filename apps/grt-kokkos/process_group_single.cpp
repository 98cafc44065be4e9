// ProcessGroup of this process alone (process_group.hpp), in a build without MPI: an ensemble
// runs its members one after another.

#include "apps/grt-kokkos/process_group.hpp"

namespace grt {

ProcessGroup::ProcessGroup() = default;
ProcessGroup::~ProcessGroup() = default;

int ProcessGroup::max_over_ranks(int value) const {
  return value;
}

const char* ProcessGroup::build_description() {
  return "members in turn (built without MPI)";
}

}  // namespace grt
