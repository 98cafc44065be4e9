#pragma once
// What a run tells its caller while it runs (RunObserver) and how it ended (RunResult). Plain C++
// (no Kokkos): the command line prints them as `grt-kokkos run` does
// (apps/grt-kokkos/run_command.cpp); a test or a binding can keep them as data.

#include <cstddef>
#include <optional>
#include <string>

#include "solver/scene/scene.hpp"

namespace grt {

/// The parts of a run that step: settling the packing (gas off, gravity reversed), then the flow.
enum class RunStage { settling, flow };

/// One step, for a progress display.
struct RunProgress {
  RunStage stage = RunStage::flow;
  long step = 0;
  double time_s = 0.0;
  double dt_s = 0.0;
  long grains = 0;
  int contact_iterations = 0;
  int pressure_iterations = 0;       ///< 0 while settling: the gas is off
  std::optional<double> energy_mgd;  ///< settling: mean kinetic energy per grain in m̄ g d̄
  /// the flow: ⟨k⟩ of the latest analysis (1/m); none before the first, or with the analysis off
  std::optional<double> mean_k_per_m;
};

/// Called by run_scene on the caller's thread, in this order: scene_resolved once; then, for
/// each stage that runs, stage_started, progress (after every step of the flow, every few
/// steps of the settling), stage_finished; log lines in between. Every function has a
/// do-nothing default.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// The scene is resolved and every file the run will write is checked; nothing is written yet.
  virtual void scene_resolved(const Scene& /*scene*/) {}
  /// A line of the run's log: which packing it starts from, what it wrote where.
  virtual void log(const std::string& /*line*/) {}
  /// A stage begins at simulated time start_time_s; it ends at end_time_s at the latest.
  virtual void stage_started(RunStage /*stage*/, double /*start_time_s*/, double /*end_time_s*/) {}
  virtual void progress(const RunProgress& /*step*/) {}
  /// The stage stepped for the last time (or a step of it failed).
  virtual void stage_finished(RunStage /*stage*/) {}
  /// Asked before every step of the flow: true ends the run there as at its end time (the last
  /// frame, the checkpoint, the output closed), with RunStatus::stopped. Not asked while settling.
  virtual bool stop_requested() { return false; }
};

enum class RunStatus {
  done,       ///< ran to time.end_s
  stopped,    ///< RunObserver::stop_requested(); the checkpoint continues it
  bad_input,  ///< a bad scene, option or input file, or a path that cannot be written
  failed,     ///< the simulation failed: the settling or a step of the flow broke
};

/// What the run's files hold when it ended, once its output was open.
struct RunSummary {
  double time_s = 0.0;  ///< simulated time reached
  long step = 0;        ///< steps completed, counted from the start of the flow (a restart's too)
  long first_step = 0;  ///< the step this run's flow began at (0, or a restart's)
  long grains = 0;
  double wall_s = 0.0;       ///< of the flow's steps
  std::string phase_report;  ///< wall time per phase of the step, then output, analysis, checkpoint
  std::string output_path, xdmf_path, checkpoint_path, contact_problem_path;
  std::size_t frames = 0;  ///< in the output
  std::size_t contact_problems_written = 0;
  std::size_t contact_problems_asked = 0;
};

struct RunResult {
  RunStatus status = RunStatus::done;
  std::string error;  ///< bad_input and failed: what went wrong, one line
  /// Once the output was open: done, stopped, and a step of the flow that failed (the output
  /// then holds the frames up to the last one before the failure; the last checkpoint stays).
  std::optional<RunSummary> summary;
};

}  // namespace grt
