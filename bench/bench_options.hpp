#pragma once
// Options of one benchmark binary beside Google Benchmark's own ("--problem FILE"): each is
// registered by the file that uses it, at static initialisation, and taken out of the command
// line by the benchmark main before Google Benchmark reads it. An option's handler may register
// benchmarks of its own (benchmark::RegisterBenchmark), e.g. one per step of a file.

#include <functional>
#include <string>

namespace grt::bench {

struct BenchOption {
  std::string name;  ///< "--problem": given as "--problem VALUE" or "--problem=VALUE"
  std::string help;  ///< printed by --help beside Google Benchmark's
  std::function<void(const std::string& value)> apply;
};

/// Registers an option; returns true, so that a file can write
/// `const bool registered = add_bench_option({...});` at namespace scope.
bool add_bench_option(BenchOption option);

/// Whether the environment asks for the long cases too (GRT_BENCH_LONG=1): without it every
/// benchmark binary, run with no arguments, finishes within about two minutes on two cores.
/// Read from the environment, not the command line, so that benchmarks registered at static
/// initialisation can see it.
bool long_benchmarks();

/// Applies and removes every registered option in argv; prints their help (before Google
/// Benchmark's) when argv has --help. Throws std::invalid_argument for an option without value.
void take_bench_options(int& argc, char** argv);

}  // namespace grt::bench
