#include "apps/grt-kokkos/run_command.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "apps/grt-kokkos/interrupt.hpp"
#include "apps/grt-kokkos/progress.hpp"
#include "solver/io/build_info.hpp"
#include "solver/run/scene_run.hpp"

namespace grt {
namespace {

/// The run's report on the terminal: the resolved scene on stdout, the log and a progress line
/// per stage on stderr. Ctrl-C and SIGTERM are caught once the flow begins (a settling killed
/// leaves its state to resume from) and stop it after the step.
class TerminalReport final : public RunObserver {
 public:
  void scene_resolved(const Scene& scene) override {
    std::printf("# grt-kokkos %s: resolved scene\n%s\n", build::version, to_toml(scene).c_str());
    std::fflush(stdout);
  }

  void log(const std::string& line) override { std::fprintf(stderr, "%s\n", line.c_str()); }

  void stage_started(RunStage stage, double start_time_s, double end_time_s) override {
    if (stage == RunStage::flow) install_interrupt_handlers();
    progress_.emplace(stderr, start_time_s, end_time_s);
  }

  void progress(const RunProgress& s) override {
    char extra[64] = "";
    if (s.energy_mgd)
      std::snprintf(extra, sizeof extra, "E = %.2e m g d per grain", *s.energy_mgd);
    else if (s.mean_k_per_m)
      std::snprintf(extra, sizeof extra, "<k> = %.3f 1/mm", *s.mean_k_per_m * 1e-3);
    progress_->update({s.step, s.time_s, s.dt_s, s.grains, s.contact_iterations, s.pressure_iterations, extra});
  }

  void stage_finished(RunStage) override { end_progress_line(); }

  bool stop_requested() override { return interrupt_requested(); }

  /// Ends a live progress line that a failure left open.
  void end_progress_line() {
    if (progress_) progress_->finish();
  }

 private:
  std::optional<Progress> progress_;
};

void print_summary(const RunSummary& s) {
  const double steps = double(s.step - s.first_step);
  std::fprintf(stderr, "done: t = %.6f s, %ld steps, %.2f s wall, %.3g grain-steps/s\n", s.time_s, s.step, s.wall_s,
               steps * double(s.grains) / s.wall_s);
  std::fprintf(stderr, "time per phase:\n%s", s.phase_report.c_str());
  std::fprintf(stderr, "output: %s (+ %s), checkpoint: %s\n", s.output_path.c_str(), s.xdmf_path.c_str(),
               s.checkpoint_path.c_str());
  if (s.contact_problems_written < s.contact_problems_asked)
    std::fprintf(stderr,
                 "contact problems: %zu of the %zu steps asked for were taken (the others are not steps %ld..%ld)\n",
                 s.contact_problems_written, s.contact_problems_asked, s.first_step + 1, s.step);
}

/// What a step that failed left behind.
void print_failure_notes(const RunSummary& s) {
  std::fprintf(stderr, "  output %s is valid and holds %zu frame%s up to the last one before the failure\n",
               s.output_path.c_str(), s.frames, s.frames == 1 ? "" : "s");
  if (std::filesystem::exists(s.checkpoint_path))
    std::fprintf(stderr, "  the last checkpoint %s is untouched\n", s.checkpoint_path.c_str());
}

int exit_code_of(RunStatus status) {
  switch (status) {
    case RunStatus::done:
      return run_ok;
    case RunStatus::stopped:
      return 128 + interrupt_signal();
    case RunStatus::bad_input:
      return run_bad_input;
    case RunStatus::failed:
      return run_failed;
  }
  return run_failed;
}

}  // namespace

RunOutcome run_with_outcome(const RunOptions& options) {
  TerminalReport report;
  const RunResult result = run_scene(options, report);
  report.end_progress_line();
  RunOutcome outcome{exit_code_of(result.status), result.error};
  switch (result.status) {
    case RunStatus::done:
      print_summary(*result.summary);
      break;
    case RunStatus::stopped: {
      print_summary(*result.summary);
      const RunSummary& s = *result.summary;
      char message[64];
      std::snprintf(message, sizeof message, "interrupted at t = %.6f s", s.time_s);
      std::fprintf(stderr, "%s: checkpoint %s written; continue with --restart %s\n", message,
                   s.checkpoint_path.c_str(), s.checkpoint_path.c_str());
      outcome.error = message;
      break;
    }
    case RunStatus::bad_input:
    case RunStatus::failed:
      std::fprintf(stderr, "error: %s\n", result.error.c_str());
      if (result.summary) print_failure_notes(*result.summary);
      break;
  }
  return outcome;
}

}  // namespace grt
