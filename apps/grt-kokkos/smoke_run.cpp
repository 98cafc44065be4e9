#include "apps/grt-kokkos/smoke_run.hpp"

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <cmath>

#include "kernels/reductions.hpp"

namespace grt::app {
namespace {

// Sum of i for i in [0, n): exact in double for n up to 2^26, so every backend must match.
template <class ExecSpace>
double sum_of_indices(std::size_t n) {
  return deterministic_sum<ExecSpace>(
      "grt::smoke", n, KOKKOS_LAMBDA(const std::size_t i) { return double(i); });
}

}  // namespace

int smoke_run(std::ostream& out) {
  constexpr std::size_t n = std::size_t(1) << 24;
  const double expected = double(n) * double(n - 1) / 2.0;
  Kokkos::Timer timer;
  const double on_default = sum_of_indices<Kokkos::DefaultExecutionSpace>(n);
  const double seconds = timer.seconds();
  out << "smoke run: sum of " << n << " indices on " << Kokkos::DefaultExecutionSpace::name() << " ("
      << Kokkos::DefaultExecutionSpace().concurrency() << " threads) = " << on_default << " in " << seconds
      << " s; expected " << expected << "\n";
  if (on_default != expected) {
    out << "smoke run FAILED\n";
    return 1;
  }
  out << "smoke run passed (the simulation itself is not implemented yet)\n";
  return 0;
}

}  // namespace grt::app
