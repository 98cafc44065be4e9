#pragma once
// Bandwidth reporting against a STREAM-like triad measured in the same run, so numbers stay
// comparable on a noisy, shared machine: every kernel benchmark reports bytes moved per
// iteration, GB/s, and its GB/s divided by the triad's.

#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <cstddef>

namespace grt::bench {

/// The triad a(i) = b(i) + s*c(i) over three double arrays of `n` entries on the default
/// execution space: best GB/s over `repetitions` runs (24 bytes per entry).
double measure_triad_gbps(std::size_t n, int repetitions);

/// Wall time of kernel() including a fence, so asynchronous backends are timed fully.
template <class Kernel>
double fenced_seconds(Kernel&& kernel) {
  Kokkos::Timer timer;
  kernel();
  Kokkos::fence();
  return timer.seconds();
}

/// The reference measured at start-up by the benchmark main (GB/s); 0 before it ran.
double triad_reference_gbps();
void set_triad_reference_gbps(double gbps);

/// Adds the counters bytes_per_iter, GB/s and triad_ratio to a benchmark that moved
/// `bytes_per_iteration` bytes per iteration in `seconds` of wall time over all iterations.
void report_bytes(benchmark::State& state, double bytes_per_iteration, double seconds);

/// The benchmark loop for a kernel on the default execution space: times each call of
/// `kernel` up to a fence and reports bandwidth. Register the benchmark with ->UseManualTime().
template <class Kernel>
void run_kernel(benchmark::State& state, double bytes_per_iteration, Kernel&& kernel) {
  double seconds = 0.0;
  for (auto _ : state) {
    const double t = fenced_seconds(kernel);
    state.SetIterationTime(t);
    seconds += t;
  }
  report_bytes(state, bytes_per_iteration, seconds);
}

}  // namespace grt::bench
