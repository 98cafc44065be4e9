#pragma once
// `grt-kokkos run`: from a scene (a file or the built-in one) or a checkpoint to an output file,
// with the initial packing, the time loop, output frames, inline analysis, checkpoints, progress
// and the handling of failures and interrupts.

#include <string>
#include <vector>

namespace grt {

struct RunOptions {
  std::string scene_path;              ///< empty: the built-in scene
  std::vector<std::string> overrides;  ///< --set key=value, applied before validation
  std::string output_path;             ///< empty: <scene name>.h5 (restart: <checkpoint>-restart.h5)
  std::string restart_path;            ///< continue from this checkpoint
  std::string packing_path;            ///< use this saved packing instead of settling one
  std::string save_packing_path;       ///< save the settled packing here
  /// steps whose contact problem goes to <output>-contact-problems.h5 (contact_problem_file.hpp)
  std::vector<long> contact_problem_steps;
  bool force = false;  ///< overwrite existing output and checkpoint files
};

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
