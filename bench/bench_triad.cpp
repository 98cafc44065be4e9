// The triad itself as a benchmark at several sizes: from in-cache to memory-bound. At the
// largest size its triad_ratio is ~1 by construction, a sanity check of the reporting.

#include <Kokkos_Core.hpp>

#include "bandwidth.hpp"

namespace {

using Space = Kokkos::DefaultExecutionSpace;
using Array = Kokkos::View<double*, Space::memory_space>;

void run_triad(const Array& a, const Array& b, const Array& c) {
  Kokkos::parallel_for(
      "bench_triad", Kokkos::RangePolicy<Space>(0, a.extent(0)),
      KOKKOS_LAMBDA(const std::size_t i) { a(i) = b(i) + 3.0 * c(i); });
}

void BM_Triad(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0));
  Array a("a", n), b("b", n), c("c", n);
  Kokkos::deep_copy(b, 1.0);
  Kokkos::deep_copy(c, 2.0);
  grt::bench::run_kernel(state, 3.0 * sizeof(double) * double(n), [&] { run_triad(a, b, c); });
}

}  // namespace

BENCHMARK(BM_Triad)->RangeMultiplier(16)->Range(1 << 12, 1 << 24)->UseManualTime()->Unit(benchmark::kMicrosecond);
