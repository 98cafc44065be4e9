#pragma once
// The processes that share the work of one `grt-kokkos ensemble`: the ranks of an MPI job
// started by mpirun or srun in a build with MPI (GRT_ENABLE_MPI), or this process alone. MPI is
// started here, in the host-only front end, and nowhere else: the device module (Kokkos, nvcc)
// never sees it.

namespace grt {

class ProcessGroup {
 public:
  /// Starts MPI (MPI_Init) in a build with MPI, also when the program was not started by an MPI
  /// launcher (one rank then); without MPI, a group of one.
  ProcessGroup();
  /// Ends MPI (MPI_Finalize).
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// The rank among the ranks on this node (MPI_Comm_split_type shared memory): which of the
  /// node's GPUs a rank of a GPU build takes.
  int local_rank() const { return local_rank_; }
  /// The largest `value` over all ranks, on every rank; returns only once every rank has called
  /// it (a barrier).
  int max_over_ranks(int value) const;

  /// How this build spreads an ensemble, for --help.
  static const char* build_description();

 private:
  int rank_ = 0;
  int size_ = 1;
  int local_rank_ = 0;
};

}  // namespace grt
