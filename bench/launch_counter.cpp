#include "launch_counter.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>

namespace grt::bench {
namespace {

std::atomic<std::uint64_t> parallel_for{0}, parallel_reduce{0}, parallel_scan{0}, deep_copy{0}, fence{0};
std::mutex labels_mutex;
std::map<std::string, std::uint64_t> launches_per_label;

void count_label(const char* label) {
  const std::lock_guard<std::mutex> lock(labels_mutex);
  ++launches_per_label[label];
}
void count_for(const char* label, std::uint32_t, std::uint64_t*) {
  ++parallel_for;
  count_label(label);
}
void count_reduce(const char* label, std::uint32_t, std::uint64_t*) {
  ++parallel_reduce;
  count_label(label);
}
void count_scan(const char* label, std::uint32_t, std::uint64_t*) {
  ++parallel_scan;
  count_label(label);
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
  launches_per_label.clear();
  install_hooks(true);
}

LaunchCounter::~LaunchCounter() {
  install_hooks(false);
}

LaunchCounts LaunchCounter::counts() const {
  return {parallel_for.load(), parallel_reduce.load(), parallel_scan.load(), deep_copy.load(), fence.load()};
}

std::vector<std::pair<std::string, std::uint64_t>> LaunchCounter::launches_by_label() const {
  const std::lock_guard<std::mutex> lock(labels_mutex);
  std::vector<std::pair<std::string, std::uint64_t>> sorted(launches_per_label.begin(), launches_per_label.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  return sorted;
}

}  // namespace grt::bench
