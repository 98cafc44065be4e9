#include "apps/grt-kokkos/run_command.hpp"

#include <Kokkos_Core.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>

#include "apps/grt-kokkos/interrupt.hpp"
#include "apps/grt-kokkos/progress.hpp"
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
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"
#include "solver/model/simulation_checkpoint.hpp"

namespace grt {
namespace {

using Space = Kokkos::DefaultExecutionSpace;
namespace fs = std::filesystem;

std::string stem_of(const std::string& path) {
  return fs::path(path).stem().string();
}

std::string default_output_path(const RunOptions& o) {
  if (!o.restart_path.empty())
    return (fs::path(o.restart_path).parent_path() / (stem_of(o.restart_path) + "-restart.h5")).string();
  return o.scene_path.empty() ? "default.h5" : stem_of(o.scene_path) + ".h5";
}

std::string checkpoint_path_for(const std::string& output_path) {
  return fs::path(output_path).replace_extension(".ckpt").string();
}

/// Where a run that settles its packing keeps it when --save-packing names no file: beside the
/// output, so that a rerun of the same output (after a kill, a failure, or with --force) reuses it.
std::string packing_path_for(const std::string& output_path) {
  return (fs::path(output_path).parent_path() / (stem_of(output_path) + "-packing.ckpt")).string();
}

/// Where --contact-problems writes: beside the output.
std::string contact_problem_path_for(const std::string& output_path) {
  return (fs::path(output_path).parent_path() / (stem_of(output_path) + "-contact-problems.h5")).string();
}

/// The scene as far as the packing depends on it: the settling's own (settling_scene: the flow's
/// step and contact solver do not matter), with the keys that settling does not read (the gas,
/// the pressure solver, output, analysis, the end time) set to their defaults.
std::string packing_toml(const Scene& flow) {
  Scene scene = settling_scene(flow);
  const Scene defaults;
  scene.gas = defaults.gas;
  scene.pressure = defaults.pressure;
  scene.output = defaults.output;
  scene.analysis = defaults.analysis;
  scene.time.end_s = defaults.time.end_s;
  return to_toml(scene);
}

/// A packing file is a checkpoint at t = 0 of grains at rest. It must fit the scene it is used in.
PlacedGrains load_packing(const std::string& path, const Scene& scene) {
  const CheckpointState c = read_checkpoint(path);
  const Scene packed = parse_scene(c.scene_toml, path);
  if (packed.cell.width_m != scene.cell.width_m || packed.cell.height_m != scene.cell.height_m ||
      long(c.grain_count()) != resolved_grain_count(scene) || packed.grains.diameter_m != scene.grains.diameter_m ||
      packed.grains.polydispersity != scene.grains.polydispersity)
    throw FileError(path +
                    ": the packing was made for another cell or other grains (cell, count, diameter and "
                    "polydispersity must match the scene)");
  check_snapshot_values(c, scene, path, SnapshotUse::packing);
  return placed_grains(c.position_m, c.diameter_m);
}

/// Wall time between saves of a settling in progress (each costs a checkpoint write).
constexpr double settling_save_interval_s = 10.0;

/// Settles the packing, saving the state at the start of a quench to `packing_path` (the first
/// quench, then at most every settling_save_interval_s), so that a run killed while settling
/// continues from there (`quenching_from`, that file's state) when run again.
PlacedGrains settle_packing(const Scene& scene, const std::string& packing_path,
                            const SimulationSnapshot* quenching_from) {
  std::fprintf(stderr, "packing: settling %lld grains against the top wall (gas off, gravity reversed)\n",
               static_cast<long long>(resolved_grain_count(scene)));
  Progress progress(stderr, quenching_from ? quenching_from->time_s : 0.0, scene.packing.max_time_s);
  std::optional<Kokkos::Timer> since_saved;
  const auto save_settling = [&](const Simulation<Space>& settling) {
    if (since_saved && since_saved->seconds() < settling_save_interval_s) return;
    write_checkpoint(packing_path, checkpoint_of(settling.snapshot(), NodeGrid{}, scene));
    if (!since_saved)
      std::fprintf(stderr,
                   "packing: landed at t = %.4f s; quenching, the state saved to %s (a killed run resumes from it)\n",
                   settling.time_s(), packing_path.c_str());
    since_saved.emplace();
  };
  const auto show = [&](const StepReport& r, double energy_mgd) {
    char extra[64];
    std::snprintf(extra, sizeof extra, "E = %.2e m g d per grain", energy_mgd);
    progress.update({r.step, r.time_s, r.dt_s, resolved_grain_count(scene), r.contacts.iterations, 0, extra});
  };
  const PackingResult packing = make_packing<Space>(scene, show, save_settling, quenching_from);
  progress.finish();
  std::fprintf(stderr, "packing: %s after %.4f s simulated (%ld steps, %.1f s wall), E = %.2e m g d per grain\n",
               packing.settled ? "settled" : "NOT settled (packing.max_time_s reached), using it as it is",
               packing.settle_time_s, packing.steps, progress.wall_seconds(), packing.final_energy_mgd);
  return packing.grains;
}

/// A packing file saved by an earlier run of a scene that settles the same packing (same seed,
/// cell, grains, contacts, time step and packing keys): the settled packing (step 0: grains at
/// rest), or a settling cut short at the start of a quench (step > 0). Settling is deterministic,
/// so using it instead of settling anew changes nothing, bit for bit. None if there is no such
/// file, or it is no checkpoint of such a scene (it is then replaced, with --force only).
std::optional<CheckpointState> saved_packing_of(const std::string& path, const Scene& scene) {
  if (!fs::exists(path)) return std::nullopt;
  try {
    CheckpointState c = read_checkpoint(path);
    if (packing_toml(parse_scene(c.scene_toml, path)) == packing_toml(scene)) return c;
  } catch (const FileError&) {
    // Not a checkpoint: not reusable, like a packing of another scene.
  } catch (const SceneError&) {
    // A checkpoint whose scene this program does not read: the same.
  }
  return std::nullopt;
}

void save_packing(const std::string& path, const Scene& scene, const PlacedGrains& g) {
  GrainRows rows = grain_rows(g);
  SimulationSnapshot at_rest;  // t = 0, no contacts, no gas fields
  at_rest.velocity_mps.assign(rows.position_m.size(), Real(0));
  at_rest.position_m = std::move(rows.position_m);
  at_rest.diameter_m = std::move(rows.diameter_m);
  write_checkpoint(path, checkpoint_of(at_rest, NodeGrid{}, scene));
  std::fprintf(stderr, "packing: saved to %s\n", path.c_str());
}

OutputGrid output_grid(const NodeGrid& g) {
  return {g.nx, g.ny, g.dx_m, g.dy_m, 0.0, 0.0};
}

/// Everything of one run after its scene and start state are known.
class Run {
 public:
  Run(const Scene& scene, std::unique_ptr<Simulation<Space>> simulation, const std::string& output_path, bool force,
      const std::vector<long>& contact_problem_steps)
      : scene_(scene),
        sim_(std::move(simulation)),
        sampler_(scene),
        output_path_(output_path),
        checkpoint_path_(checkpoint_path_for(output_path)),
        contact_problem_path_(contact_problem_path_for(output_path)),
        contact_problem_steps_(contact_problem_steps),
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
    output_ = std::make_unique<OutputFile>(output_path, setup);
    sim_->capture_contact_problems(contact_problem_steps);
    if (scene.analysis.enabled) {
      analyzer_.emplace(sampler_.grid().nx, sampler_.grid().dx_m, scene.analysis.interface_threshold);
      output_->start_analysis(analyzer_->k_per_m(), analyzer_->interface_threshold());
    }
  }

  RunOutcome execute() {
    install_interrupt_handlers();
    write_frame();
    if (analyzer_) analyze();
    Progress progress(stderr, sim_->time_s(), scene_.time.end_s);
    try {
      while (sim_->time_s() < scene_.time.end_s * (1.0 - 1e-12) && !interrupt_requested()) {
        const StepReport r = sim_->advance();
        record(r);
        progress.update({r.step, r.time_s, r.dt_s, long(sim_->grain_count()), r.contacts.iterations,
                         r.pressure.iterations, mean_k_text_});
      }
    } catch (const SimulationError& error) {
      progress.finish();
      return fail(error);
    }
    progress.finish();
    finish_outputs();
    summarise(progress.wall_seconds());
    if (interrupt_requested()) {
      char message[64];
      std::snprintf(message, sizeof message, "interrupted at t = %.6f s", sim_->time_s());
      std::fprintf(stderr, "%s: checkpoint %s written; continue with --restart %s\n", message, checkpoint_path_.c_str(),
                   checkpoint_path_.c_str());
      return {128 + interrupt_signal(), message};
    }
    return {};
  }

 private:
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
                             f.position_m, f.velocity_mps});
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
      char text[64];
      std::snprintf(text, sizeof text, "<k> = %.3f 1/mm", a.solid_fraction_moments.mean_k_per_m * 1e-3);
      mean_k_text_ = text;
    });
    analysis_cadence_.advance_past(sim_->time_s());
  }

  void write_checkpoint_now() {
    io_.time("checkpoint",
             [&] { write_checkpoint(checkpoint_path_, checkpoint_of(sim_->snapshot(), sampler_.grid(), scene_)); });
    checkpoints_.advance_past(sim_->time_s());
  }

  void write_contact_problem_now(const ContactProblem& problem) {
    io_.time("output", [&] { write_contact_problem(contact_problem_path_, problem, problems_written_ == 0); });
    ++problems_written_;
    std::fprintf(stderr, "contact problem of step %ld (%zu contacts) written to %s\n", long(problem.step),
                 problem.contact_count(), contact_problem_path_.c_str());
  }

  void finish_outputs() {
    if (last_frame_step_ != sim_->step()) write_frame();  // the end state, unless the cadence just wrote it
    write_checkpoint_now();
    output_->close();
  }

  RunOutcome fail(const SimulationError& error) {
    const std::string message = std::string("the simulation failed at ") + error.what();
    std::fprintf(stderr, "error: %s\n", message.c_str());
    output_->close();
    const std::size_t frames = output_->frame_count();
    std::fprintf(stderr, "  output %s is valid and holds %zu frame%s up to the last one before the failure\n",
                 output_path_.c_str(), frames, frames == 1 ? "" : "s");
    if (fs::exists(checkpoint_path_))
      std::fprintf(stderr, "  the last checkpoint %s is untouched\n", checkpoint_path_.c_str());
    return {run_failed, message};
  }

  void summarise(double wall_s) const {
    const double steps = double(sim_->step() - first_step_);
    std::fprintf(stderr, "done: t = %.6f s, %ld steps, %.2f s wall, %.3g grain-steps/s\n", sim_->time_s(), sim_->step(),
                 wall_s, steps * double(sim_->grain_count()) / wall_s);
    std::fprintf(stderr, "time per phase:\n%s%s", sim_->timer().report().c_str(), io_.report().c_str());
    std::fprintf(stderr, "output: %s (+ %s), checkpoint: %s\n", output_path_.c_str(), output_->xdmf_path().c_str(),
                 checkpoint_path_.c_str());
    if (problems_written_ < contact_problem_steps_.size())
      std::fprintf(stderr,
                   "contact problems: %zu of the %zu steps asked for were taken (the others are not steps %ld..%ld)\n",
                   problems_written_, contact_problem_steps_.size(), first_step_ + 1, sim_->step());
  }

  Scene scene_;
  std::unique_ptr<Simulation<Space>> sim_;
  FrameSampler<Space> sampler_;
  std::string output_path_, checkpoint_path_, contact_problem_path_;
  std::vector<long> contact_problem_steps_;
  std::size_t problems_written_ = 0;
  Cadence frames_, checkpoints_, analysis_cadence_;
  std::unique_ptr<OutputFile> output_;
  std::optional<FrameAnalyzer> analyzer_;
  PhaseTimer io_{{"output", "analysis", "checkpoint"}};
  std::string mean_k_text_;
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
  return o.scene_path.empty() ? default_scene(o.overrides) : parse_scene_file(o.scene_path, o.overrides);
}

/// The packing a run starts from: --packing's, else the one saved by an earlier run of this
/// scene, else settled now (continuing a settling an earlier run saved, if any) and saved at
/// once (so that a run killed later keeps it).
PlacedGrains packing_for(const RunOptions& options, const Scene& scene, const std::string& packing_path) {
  if (!options.packing_path.empty()) return load_packing(options.packing_path, scene);
  const std::optional<CheckpointState> saved = saved_packing_of(packing_path, scene);
  if (saved && saved->step == 0) {
    std::fprintf(stderr, "packing: reusing the settled packing in %s, saved by an earlier run of this scene\n",
                 packing_path.c_str());
    return placed_grains(saved->position_m, saved->diameter_m);
  }
  std::optional<SimulationSnapshot> quenching_from;
  if (saved) {
    std::fprintf(stderr, "packing: resuming the settling saved in %s by an earlier run at t = %.4f s\n",
                 packing_path.c_str(), saved->time_s);
    quenching_from = snapshot_of(*saved);
  }
  const PlacedGrains packing = settle_packing(scene, packing_path, quenching_from ? &*quenching_from : nullptr);
  save_packing(packing_path, scene, packing);
  return packing;
}

/// Every file the run will write, checked before any work (the packing takes minutes): each
/// must be creatable and, without --force, must not exist. The packing file is exempt from the
/// latter when it is reused.
void check_paths(const RunOptions& options, const Scene& scene, const std::string& output_path,
                 const std::string& packing_path) {
  check_can_create(output_path, options.force);
  check_can_create(xdmf_path_for(output_path), options.force);
  check_can_create(checkpoint_path_for(output_path), options.force);
  if (!options.contact_problem_steps.empty()) check_can_create(contact_problem_path_for(output_path), options.force);
  if (packing_path.empty()) return;
  check_can_create(packing_path, options.force || saved_packing_of(packing_path, scene).has_value());
}

/// An error that ends the run before its time loop: reported on stderr, and its outcome.
RunOutcome refused(int exit_code, const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return {exit_code, message};
}

}  // namespace

RunOutcome run_with_outcome(const RunOptions& options) {
  try {
    std::optional<CheckpointState> restart;
    const Scene scene = resolve_scene(options, restart);
    const std::string output_path = options.output_path.empty() ? default_output_path(options) : options.output_path;
    const bool settles = !restart && options.packing_path.empty();
    const std::string packing_path = !settles                             ? std::string()
                                     : !options.save_packing_path.empty() ? options.save_packing_path
                                                                          : packing_path_for(output_path);
    check_paths(options, scene, output_path, packing_path);
    std::printf("# grt-kokkos %s: resolved scene\n%s\n", build::version, to_toml(scene).c_str());
    std::fflush(stdout);

    const SimulationPhysics physics = SimulationPhysics::of(scene);
    std::unique_ptr<Simulation<Space>> simulation;
    if (restart) {
      std::fprintf(stderr, "restart: from %s at step %lld, t = %.6f s\n", options.restart_path.c_str(),
                   static_cast<long long>(restart->step), restart->time_s);
      simulation = std::make_unique<Simulation<Space>>(scene, physics, snapshot_of(*restart));
    } else {
      simulation = std::make_unique<Simulation<Space>>(scene, physics, packing_for(options, scene, packing_path));
    }
    Run run(scene, std::move(simulation), output_path, options.force, options.contact_problem_steps);
    return run.execute();
  } catch (const SceneError& error) {
    return refused(run_bad_input, error.what());
  } catch (const FileError& error) {
    return refused(run_bad_input, error.what());
  } catch (const std::invalid_argument& error) {
    return refused(run_bad_input, error.what());
  } catch (const SimulationError& error) {
    return refused(run_failed, std::string("settling the packing failed at ") + error.what());
  }
}

}  // namespace grt
