// ProcessGroup over MPI (process_group.hpp); compiled instead of process_group_single.cpp in a
// build with MPI.

#include <mpi.h>

#include "apps/grt-kokkos/process_group.hpp"

namespace grt {

ProcessGroup::ProcessGroup() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_rank(node, &local_rank_);
  MPI_Comm_free(&node);
}

ProcessGroup::~ProcessGroup() {
  MPI_Finalize();
}

int ProcessGroup::max_over_ranks(int value) const {
  int largest = value;
  MPI_Allreduce(&value, &largest, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return largest;
}

const char* ProcessGroup::build_description() {
  return "members spread over MPI ranks (built with MPI)";
}

}  // namespace grt
