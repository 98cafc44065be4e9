#include "launch_counter.hpp"

#include <Kokkos_Core.hpp>

#include <atomic>

namespace grt::bench {
namespace {

std::atomic<std::uint64_t> parallel_for{0}, parallel_reduce{0}, parallel_scan{0}, deep_copy{0}, fence{0};

void count_for(const char*, std::uint32_t, std::uint64_t*) {
  ++parallel_for;
}
void count_reduce(const char*, std::uint32_t, std::uint64_t*) {
  ++parallel_reduce;
}
void count_scan(const char*, std::uint32_t, std::uint64_t*) {
  ++parallel_scan;
}
void count_fence(const char*, std::uint32_t, std::uint64_t*) {
  ++fence;
}
void count_deep_copy(Kokkos_Profiling_SpaceHandle, const char*, const void*, Kokkos_Profiling_SpaceHandle, const char*,
                     const void*, std::uint64_t) {
  ++deep_copy;
}

/// Installs the counting hooks, or removes them.
void install_hooks(bool on) {
  namespace tools = Kokkos::Tools::Experimental;
  tools::set_begin_parallel_for_callback(on ? count_for : nullptr);
  tools::set_begin_parallel_reduce_callback(on ? count_reduce : nullptr);
  tools::set_begin_parallel_scan_callback(on ? count_scan : nullptr);
  tools::set_begin_fence_callback(on ? count_fence : nullptr);
  tools::set_begin_deep_copy_callback(on ? count_deep_copy : nullptr);
}

}  // namespace

LaunchCounter::LaunchCounter() {
  for (auto* counter : {&parallel_for, &parallel_reduce, &parallel_scan, &deep_copy, &fence}) *counter = 0;
  install_hooks(true);
}

LaunchCounter::~LaunchCounter() {
  install_hooks(false);
}

LaunchCounts LaunchCounter::counts() const {
  return {parallel_for.load(), parallel_reduce.load(), parallel_scan.load(), deep_copy.load(), fence.load()};
}

}  // namespace grt::bench
