#pragma once
// Counts what Kokkos reports through its tool hooks while a LaunchCounter lives: kernel launches
// (parallel_for, parallel_reduce, parallel_scan), deep copies and fences. Every launch is a fixed
// cost (microseconds on a GPU) and every reduction into a host value, deep copy and fence is a
// host–device synchronisation, so these counts per step say what a step costs beyond its work.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace grt::bench {

struct LaunchCounts {
  std::uint64_t parallel_for = 0, parallel_reduce = 0, parallel_scan = 0, deep_copy = 0, fence = 0;
  std::uint64_t launches() const { return parallel_for + parallel_reduce + parallel_scan; }
  /// Reductions (their result is read on the host), deep copies and fences.
  std::uint64_t synchronisations() const { return parallel_reduce + deep_copy + fence; }
};

/// Installs the counting hooks (Kokkos must be initialised, and no other tool loaded); removes
/// them when destroyed. One at a time.
class LaunchCounter {
 public:
  LaunchCounter();
  ~LaunchCounter();
  LaunchCounter(const LaunchCounter&) = delete;
  LaunchCounter& operator=(const LaunchCounter&) = delete;

  /// Counted since construction.
  LaunchCounts counts() const;
  /// Kernel launches since construction per kernel label, most launched first: where the
  /// count comes from.
  std::vector<std::pair<std::string, std::uint64_t>> launches_by_label() const;
};

}  // namespace grt::bench
