#include "bandwidth.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>

namespace grt::bench {
namespace {

double reference_gbps = 0.0;

using Space = Kokkos::DefaultExecutionSpace;
using Array = Kokkos::View<double*, Space::memory_space>;

void triad(const Array& a, const Array& b, const Array& c, double scalar) {
  Kokkos::parallel_for(
      "grt::bench::triad", Kokkos::RangePolicy<Space>(0, a.extent(0)),
      KOKKOS_LAMBDA(const std::size_t i) { a(i) = b(i) + scalar * c(i); });
}

}  // namespace

double measure_triad_gbps(std::size_t n, int repetitions) {
  Array a("triad_a", n), b("triad_b", n), c("triad_c", n);
  Kokkos::deep_copy(b, 1.0);
  Kokkos::deep_copy(c, 2.0);
  triad(a, b, c, 3.0);  // first touch and warm-up
  Kokkos::fence();
  double best_seconds = 1e300;
  for (int r = 0; r < repetitions; ++r)
    best_seconds = std::min(best_seconds, fenced_seconds([&] { triad(a, b, c, 3.0); }));
  return 3.0 * sizeof(double) * double(n) / best_seconds * 1e-9;
}

double triad_reference_gbps() {
  return reference_gbps;
}
void set_triad_reference_gbps(double gbps) {
  reference_gbps = gbps;
}

void report_bytes(benchmark::State& state, double bytes_per_iteration, double seconds) {
  const double gbps = seconds > 0.0 ? bytes_per_iteration * double(state.iterations()) / seconds * 1e-9 : 0.0;
  state.counters["bytes_per_iter"] = bytes_per_iteration;
  state.counters["GB/s"] = gbps;
  if (reference_gbps > 0.0) state.counters["triad_ratio"] = gbps / reference_gbps;
}

}  // namespace grt::bench
