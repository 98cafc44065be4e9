// The deterministic dot product against the triad: one pass over two arrays (16 bytes/entry).

#include <Kokkos_Core.hpp>

#include "bandwidth.hpp"
#include "kernels/reductions.hpp"

namespace {

using Space = Kokkos::DefaultExecutionSpace;

void BM_DeterministicDot(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0));
  Kokkos::View<double*, Space::memory_space> a("a", n), b("b", n);
  Kokkos::deep_copy(a, 1.0);
  Kokkos::deep_copy(b, 0.5);
  grt::bench::run_kernel(state, 2.0 * sizeof(double) * double(n),
                         [&] { benchmark::DoNotOptimize(grt::dot<Space>(a, b)); });
}

}  // namespace

BENCHMARK(BM_DeterministicDot)
    ->Arg(1 << 14)
    ->Arg(1 << 20)
    ->Arg(1 << 24)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
