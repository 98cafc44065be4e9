#include "solver/run/run_packing.hpp"

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <filesystem>
#include <utility>

#include "solver/io/file_io.hpp"
#include "solver/io/snapshot_checks.hpp"
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"
#include "solver/model/simulation_checkpoint.hpp"
#include "solver/run/log_line.hpp"

namespace grt {
namespace {

using Space = Kokkos::DefaultExecutionSpace;
namespace fs = std::filesystem;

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
                            const SimulationSnapshot* quenching_from, RunObserver& observer) {
  const long grains = long(resolved_grain_count(scene));
  observer.log(log_line("packing: settling %ld grains against the top wall (gas off, gravity reversed)", grains));
  observer.stage_started(RunStage::settling, quenching_from ? quenching_from->time_s : 0.0, scene.packing.max_time_s);
  const Kokkos::Timer wall;
  std::optional<Kokkos::Timer> since_saved;
  const auto save_settling = [&](const Simulation<Space>& settling) {
    if (since_saved && since_saved->seconds() < settling_save_interval_s) return;
    write_checkpoint(packing_path, checkpoint_of(settling.snapshot(), NodeGrid{}, scene));
    if (!since_saved)
      observer.log(
          log_line("packing: landed at t = %.4f s; quenching, the state saved to %s (a killed run resumes from it)",
                   settling.time_s(), packing_path.c_str()));
    since_saved.emplace();
  };
  const auto show = [&](const StepReport& r, double energy_mgd) {
    RunProgress step;
    step.stage = RunStage::settling;
    step.step = r.step;
    step.time_s = r.time_s;
    step.dt_s = r.dt_s;
    step.grains = grains;
    step.contact_iterations = r.contacts.iterations;
    step.energy_mgd = energy_mgd;
    observer.progress(step);
  };
  const PackingResult packing = make_packing<Space>(scene, show, save_settling, quenching_from);
  observer.stage_finished(RunStage::settling);
  observer.log(log_line("packing: %s after %.4f s simulated (%ld steps, %.1f s wall), E = %.2e m g d per grain",
                        packing.settled ? "settled" : "NOT settled (packing.max_time_s reached), using it as it is",
                        packing.settle_time_s, packing.steps, wall.seconds(), packing.final_energy_mgd));
  return packing.grains;
}

void save_packing(const std::string& path, const Scene& scene, const PlacedGrains& g, RunObserver& observer) {
  GrainRows rows = grain_rows(g);
  SimulationSnapshot at_rest;  // t = 0, no contacts, no gas fields
  at_rest.velocity_mps.assign(rows.position_m.size(), Real(0));
  at_rest.position_m = std::move(rows.position_m);
  at_rest.diameter_m = std::move(rows.diameter_m);
  write_checkpoint(path, checkpoint_of(at_rest, NodeGrid{}, scene));
  observer.log("packing: saved to " + path);
}

}  // namespace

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

PlacedGrains packing_for(const Scene& scene, const std::string& given_path, const std::string& packing_path,
                         RunObserver& observer) {
  if (!given_path.empty()) return load_packing(given_path, scene);
  const std::optional<CheckpointState> saved = saved_packing_of(packing_path, scene);
  if (saved && saved->step == 0) {
    observer.log("packing: reusing the settled packing in " + packing_path + ", saved by an earlier run of this scene");
    return placed_grains(saved->position_m, saved->diameter_m);
  }
  std::optional<SimulationSnapshot> quenching_from;
  if (saved) {
    observer.log(log_line("packing: resuming the settling saved in %s by an earlier run at t = %.4f s",
                          packing_path.c_str(), saved->time_s));
    quenching_from = snapshot_of(*saved);
  }
  const PlacedGrains packing =
      settle_packing(scene, packing_path, quenching_from ? &*quenching_from : nullptr, observer);
  save_packing(packing_path, scene, packing, observer);
  return packing;
}

}  // namespace grt
