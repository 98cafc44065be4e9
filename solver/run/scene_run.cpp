#include "solver/run/scene_run.hpp"

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "solver/analysis/analysis_field.hpp"
#include "solver/analysis/frame_analysis.hpp"
#include "solver/io/cadence.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/io/file_io.hpp"
#include "solver/io/output_file.hpp"
#include "solver/io/snapshot_checks.hpp"
#include "solver/io/xdmf.hpp"
#include "solver/model/device_info.hpp"
#include "solver/model/frame_sampler.hpp"
#include "solver/model/phase_timer.hpp"
#include "solver/model/simulation.hpp"
#include "solver/model/simulation_checkpoint.hpp"
#include "solver/run/log_line.hpp"
#include "solver/run/run_packing.hpp"

namespace grt {
namespace {

using Space = Kokkos::DefaultExecutionSpace;
namespace fs = std::filesystem;

std::string stem_of(const std::string& path) {
  return fs::path(path).stem().string();
}

/// A file named after the output, beside it: <output stem><suffix>.
std::string beside_output(const std::string& output_path, const std::string& suffix) {
  return (fs::path(output_path).parent_path() / (stem_of(output_path) + suffix)).string();
}

std::string default_output_path(const RunOptions& o) {
  if (!o.restart_path.empty())
    return (fs::path(o.restart_path).parent_path() / (stem_of(o.restart_path) + "-restart.h5")).string();
  if (o.scene)
    throw std::invalid_argument("a run of a scene built in code needs an output path (RunOptions::output_path)");
  return o.scene_path.empty() ? "default.h5" : stem_of(o.scene_path) + ".h5";
}

/// A run's files, named after its output.
struct RunFiles {
  explicit RunFiles(std::string output)
      : output_path(std::move(output)),
        xdmf_path(xdmf_path_for(output_path)),
        checkpoint_path(fs::path(output_path).replace_extension(".ckpt").string()),
        default_packing_path(beside_output(output_path, "-packing.ckpt")),
        contact_problem_path(beside_output(output_path, "-contact-problems.h5")) {}

  std::string output_path, xdmf_path, checkpoint_path;
  /// Where a run that settles its packing keeps it when --save-packing names no file: beside the
  /// output, so that a rerun of the same output (after a kill, a failure, or with --force) reuses it.
  std::string default_packing_path;
  std::string contact_problem_path;  ///< where --contact-problems writes
};

OutputGrid output_grid(const NodeGrid& g) {
  return {g.nx, g.ny, g.dx_m, g.dy_m, 0.0, 0.0};
}

/// Everything of one run after its scene and start state are known: the flow.
class Run {
 public:
  Run(const Scene& scene, std::unique_ptr<Simulation<Space>> simulation, const RunFiles& files, bool force,
      const std::vector<long>& contact_problem_steps, RunObserver& observer)
      : scene_(scene),
        sim_(std::move(simulation)),
        sampler_(scene),
        files_(files),
        contact_problem_steps_(contact_problem_steps),
        observer_(observer),
        frames_(scene.output.frame_interval_s, sim_->time_s()),
        checkpoints_(scene.output.checkpoint_interval_s, sim_->time_s()),
        analysis_cadence_(scene.analysis.enabled ? scene.analysis.interval_s : 0.0, sim_->time_s()) {
    const auto diameters = sim_->snapshot().diameter_m;
    OutputSetup setup;
    setup.run = RunMetadata::for_build(build::collect_info(), scene.grains.seed, to_toml(scene));
    setup.grid = output_grid(sampler_.grid());
    setup.grain_diameter_m = diameters;
    for (const auto& p : sim_->timer().phases()) setup.phase_names.push_back(p.name);
    setup.force = force;
    output_ = std::make_unique<OutputFile>(files_.output_path, setup);
    sim_->capture_contact_problems(contact_problem_steps);
    if (scene.analysis.enabled) {
      analyzer_.emplace(sampler_.grid().nx, sampler_.grid().dx_m, scene.analysis.interface_threshold);
      output_->start_analysis(analyzer_->k_per_m(), analyzer_->interface_threshold());
    }
  }

  RunResult execute() {
    observer_.stage_started(RunStage::flow, sim_->time_s(), scene_.time.end_s);
    write_frame();
    if (analyzer_) analyze();
    const Kokkos::Timer wall;
    try {
      while (sim_->time_s() < scene_.time.end_s * (1.0 - 1e-12) && !observer_.stop_requested()) {
        const StepReport r = sim_->advance();
        record(r);
        observer_.progress(progress_of(r));
      }
    } catch (const SimulationError& error) {
      observer_.stage_finished(RunStage::flow);
      return fail(error, wall.seconds());
    }
    observer_.stage_finished(RunStage::flow);
    finish_outputs();
    RunResult result;
    result.summary = summary(wall.seconds());
    if (observer_.stop_requested()) result.status = RunStatus::stopped;
    return result;
  }

 private:
  RunProgress progress_of(const StepReport& r) const {
    RunProgress p;
    p.stage = RunStage::flow;
    p.step = r.step;
    p.time_s = r.time_s;
    p.dt_s = r.dt_s;
    p.grains = long(sim_->grain_count());
    p.contact_iterations = r.contacts.iterations;
    p.pressure_iterations = r.pressure.iterations;
    p.mean_k_per_m = mean_k_per_m_;
    return p;
  }

  void record(const StepReport& r) {
    StepStats stats;
    stats.step = r.step;
    stats.time_s = r.time_s;
    stats.dt_s = r.dt_s;
    stats.max_speed_mps = r.health.max_speed_mps;
    stats.max_closing_speed_mps = r.max_closing_speed_mps;
    stats.contact_iterations = r.contacts.iterations;
    stats.contact_residual_m = r.contacts.residual_m;
    stats.contact_gap_violation_m = r.contacts.max_gap_violation_m;
    stats.pressure_iterations = r.pressure.iterations;
    stats.pressure_residual = r.pressure.relative_residual;
    stats.max_overlap_m = r.max_overlap_m;
    if (const auto* gas = sim_->gas()) stats.gas_content_Pa_m2 = gas->gas_content();
    stats.phase_wall_time_s = step_phase_seconds();
    output_->append_step_stats(stats);
    if (const auto& problem = sim_->contact_problem()) write_contact_problem_now(*problem);
    if (frames_.due(r.time_s)) write_frame();
    if (analysis_cadence_.due(r.time_s)) analyze();
    if (checkpoints_.due(r.time_s)) write_checkpoint_now();
  }

  /// Each phase's wall time in the last step: the growth of the timer's running totals.
  std::vector<double> step_phase_seconds() {
    const auto& phases = sim_->timer().phases();
    std::vector<double> seconds(phases.size());
    phase_totals_s_.resize(phases.size(), 0.0);
    for (std::size_t k = 0; k < phases.size(); ++k) {
      seconds[k] = phases[k].seconds - phase_totals_s_[k];
      phase_totals_s_[k] = phases[k].seconds;
    }
    return seconds;
  }

  void write_frame() {
    io_.time("output", [&] {
      const HostFrame f = sampler_.sample(*sim_);
      output_->append_frame({sim_->time_s(), sim_->step(), f.solid_fraction, f.pressure_Pa, f.grain_velocity_mps,
                             f.position_m, f.velocity_mps, f.angular_velocity_radps});
    });
    frames_.advance_past(sim_->time_s());
    last_frame_step_ = sim_->step();
  }

  void analyze() {
    io_.time("analysis", [&] {
      const NodeGrid& g = sampler_.grid();
      const auto rho = sampler_.solid_fraction(*sim_);
      const FrameAnalysis a =
          analyzer_->analyze({g.nx, g.ny, g.dx_m, g.dy_m, std::vector<double>(rho.begin(), rho.end())});
      output_->append_analysis(analysis_record(sim_->time_s(), sim_->step(), a));
      mean_k_per_m_ = a.solid_fraction_moments.mean_k_per_m;
    });
    analysis_cadence_.advance_past(sim_->time_s());
  }

  void write_checkpoint_now() {
    io_.time("checkpoint", [&] {
      write_checkpoint(files_.checkpoint_path, checkpoint_of(sim_->snapshot(), sampler_.grid(), scene_));
    });
    checkpoints_.advance_past(sim_->time_s());
  }

  void write_contact_problem_now(const ContactProblem& problem) {
    io_.time("output", [&] { write_contact_problem(files_.contact_problem_path, problem, problems_written_ == 0); });
    ++problems_written_;
    observer_.log(log_line("contact problem of step %ld (%zu contacts) written to %s", long(problem.step),
                           problem.contact_count(), files_.contact_problem_path.c_str()));
  }

  void finish_outputs() {
    if (last_frame_step_ != sim_->step()) write_frame();  // the end state, unless the cadence just wrote it
    write_checkpoint_now();
    output_->close();
  }

  RunResult fail(const SimulationError& error, double wall_s) {
    output_->close();
    RunResult result;
    result.status = RunStatus::failed;
    result.error = std::string("the simulation failed at ") + error.what();
    result.summary = summary(wall_s);
    return result;
  }

  RunSummary summary(double wall_s) const {
    RunSummary s;
    s.time_s = sim_->time_s();
    s.step = sim_->step();
    s.first_step = first_step_;
    s.grains = long(sim_->grain_count());
    s.wall_s = wall_s;
    s.phase_report = sim_->timer().report() + io_.report();
    s.output_path = files_.output_path;
    s.xdmf_path = output_->xdmf_path();
    s.checkpoint_path = files_.checkpoint_path;
    s.contact_problem_path = files_.contact_problem_path;
    s.frames = output_->frame_count();
    s.contact_problems_written = problems_written_;
    s.contact_problems_asked = contact_problem_steps_.size();
    return s;
  }

  Scene scene_;
  std::unique_ptr<Simulation<Space>> sim_;
  FrameSampler<Space> sampler_;
  RunFiles files_;
  std::vector<long> contact_problem_steps_;
  RunObserver& observer_;
  std::size_t problems_written_ = 0;
  Cadence frames_, checkpoints_, analysis_cadence_;
  std::unique_ptr<OutputFile> output_;
  std::optional<FrameAnalyzer> analyzer_;
  PhaseTimer io_{{"output", "analysis", "checkpoint"}};
  std::optional<double> mean_k_per_m_;  ///< of the latest analysis
  std::vector<double> phase_totals_s_;  ///< the timer's totals after the last recorded step
  long first_step_ = sim_->step();
  long last_frame_step_ = -1;  ///< step of the last frame written; none yet
};

Scene resolve_scene(const RunOptions& o, std::optional<CheckpointState>& restart) {
  if (!o.restart_path.empty()) {
    restart = read_checkpoint(o.restart_path);
    Scene scene = parse_scene(restart->scene_toml, o.restart_path + " (scene)", o.overrides);
    check_snapshot_values(*restart, scene, o.restart_path, SnapshotUse::restart);
    return scene;
  }
  if (o.scene) return parse_scene(to_toml(*o.scene), "the scene built in code", o.overrides);
  return o.scene_path.empty() ? default_scene(o.overrides) : parse_scene_file(o.scene_path, o.overrides);
}

/// Every file the run will write, checked before any work (the packing takes minutes): each
/// must be creatable and, without --force, must not exist. The packing file is exempt from the
/// latter when it is reused.
void check_paths(const RunOptions& options, const Scene& scene, const RunFiles& files,
                 const std::string& packing_path) {
  check_can_create(files.output_path, options.force);
  check_can_create(files.xdmf_path, options.force);
  check_can_create(files.checkpoint_path, options.force);
  if (!options.contact_problem_steps.empty()) check_can_create(files.contact_problem_path, options.force);
  if (packing_path.empty()) return;
  check_can_create(packing_path, options.force || saved_packing_of(packing_path, scene).has_value());
}

RunResult refused(RunStatus status, const std::string& message) {
  RunResult result;
  result.status = status;
  result.error = message;
  return result;
}

}  // namespace

RunResult run_scene(const RunOptions& options, RunObserver& observer) {
  try {
    std::optional<CheckpointState> restart;
    const Scene scene = resolve_scene(options, restart);
    const RunFiles files(options.output_path.empty() ? default_output_path(options) : options.output_path);
    const bool settles = !restart && options.packing_path.empty();
    const std::string packing_path = !settles                             ? std::string()
                                     : !options.save_packing_path.empty() ? options.save_packing_path
                                                                          : files.default_packing_path;
    if (!options.contact_problem_steps.empty()) require_frictionless_for_contact_problems(scene);
    check_paths(options, scene, files, packing_path);
    observer.scene_resolved(scene);

    const SimulationPhysics physics = SimulationPhysics::of(scene);
    std::unique_ptr<Simulation<Space>> simulation;
    if (restart) {
      observer.log(log_line("restart: from %s at step %lld, t = %.6f s", options.restart_path.c_str(),
                            static_cast<long long>(restart->step), restart->time_s));
      simulation = std::make_unique<Simulation<Space>>(scene, physics, snapshot_of(*restart));
    } else {
      simulation = std::make_unique<Simulation<Space>>(
          scene, physics, packing_for(scene, options.packing_path, packing_path, observer));
    }
    Run run(scene, std::move(simulation), files, options.force, options.contact_problem_steps, observer);
    return run.execute();
  } catch (const SceneError& error) {
    return refused(RunStatus::bad_input, error.what());
  } catch (const FileError& error) {
    return refused(RunStatus::bad_input, error.what());
  } catch (const std::invalid_argument& error) {
    return refused(RunStatus::bad_input, error.what());
  } catch (const SimulationError& error) {
    return refused(RunStatus::failed, std::string("settling the packing failed at ") + error.what());
  }
}

}  // namespace grt
