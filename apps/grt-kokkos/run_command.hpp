#pragma once
// `grt-kokkos run`: hands the options to the library's run (solver/run/scene_run.hpp) and prints
// what it reports: the resolved scene, its log, the progress line, the summary and the errors;
// Ctrl-C and SIGTERM stop it; and the exit code.

#include <string>

#include "solver/run/run_options.hpp"

namespace grt {

/// Exit codes of run_command.
enum RunExit : int { run_ok = 0, run_bad_input = 2, run_failed = 3, run_interrupted = 130 };

/// How a run ended: its exit code and, unless run_ok, the error it reported on stderr (one line,
/// without "error: "), for callers that report runs of their own (`grt-kokkos ensemble`).
struct RunOutcome {
  int exit_code = run_ok;
  std::string error;
};

/// Runs; every error is reported on stderr and returned in the outcome.
RunOutcome run_with_outcome(const RunOptions& options);

/// Runs and returns the exit code; every error is reported on stderr.
inline int run_command(const RunOptions& options) {
  return run_with_outcome(options).exit_code;
}

}  // namespace grt
