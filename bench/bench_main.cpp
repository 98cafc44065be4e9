// Benchmark main: initialises Kokkos, measures the triad reference on the default execution
// space (printed and stored in the benchmark context), then runs the selected benchmarks.
// JSON: --benchmark_format=json or --benchmark_out=FILE --benchmark_out_format=json.

#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "apps/grt-kokkos/runtime.hpp"
#include "bandwidth.hpp"
#include "bench_options.hpp"
#include "solver/model/device_info.hpp"

int main(int argc, char* argv[]) {
  grt::ensure_openmp_thread_binding(argc, argv);
  Kokkos::ScopeGuard kokkos(argc, argv);
  try {
    grt::bench::take_bench_options(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  // Three arrays of 128 MiB each: far beyond any cache.
  constexpr std::size_t triad_entries = std::size_t(1) << 24;
  const double gbps = grt::bench::measure_triad_gbps(triad_entries, 20);
  grt::bench::set_triad_reference_gbps(gbps);

  const auto info = grt::build::collect_info();
  std::printf("triad reference: %.2f GB/s on %s with %d threads (3 x %zu doubles, best of 20)\n", gbps,
              info.default_execution_space.c_str(), info.threads, triad_entries);
  std::fflush(stdout);
  benchmark::AddCustomContext("triad_GBps", std::to_string(gbps));
  benchmark::AddCustomContext("execution_space", info.default_execution_space);
  benchmark::AddCustomContext("threads", std::to_string(info.threads));
  benchmark::AddCustomContext("precision", info.precision);
  benchmark::AddCustomContext("git_revision", info.git_revision);

  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
