#pragma once
// The coupled simulation: one object holds the state of a run on the device and advances it
// one time step at a time. Per step (DESIGN.md §4):
//
//   bins → contacts → smoothing (ρ, u) → pressure → gas force → free velocity → contact sweeps
//   → positions → checks
//
// With the gas off, smoothing, pressure and gas force do not run at all. A step that breaks
// (non-finite values, grains out of the cell, overlaps beyond the scene's bound, a pressure
// solve that did not converge, a step held at time.dt_min_s for time.max_steps_at_dt_min steps)
// throws SimulationError naming the step, the time and the quantity.

#include <Kokkos_Core.hpp>

#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernels/closing_speed.hpp"
#include "kernels/grains.hpp"
#include "kernels/state_checks.hpp"
#include "solver/model/contact_stage.hpp"
#include "solver/model/gas_stage.hpp"
#include "solver/model/grain_placement.hpp"
#include "solver/model/phase_timer.hpp"
#include "solver/model/time_step_control.hpp"
#include "solver/scene/scene.hpp"

namespace grt {

class SimulationError : public std::runtime_error {
 public:
  SimulationError(long step, double time_s, std::string quantity, const std::string& detail);
  long step() const { return step_; }
  double time_s() const { return time_s_; }
  const std::string& quantity() const { return quantity_; }

 private:
  long step_;
  double time_s_;
  std::string quantity_;
};

/// What one step did. `time_s` is the time reached, `dt_s` the step taken.
struct StepReport {
  long step = 0;
  double time_s = 0.0;
  double dt_s = 0.0;
  double next_dt_s = 0.0;
  int contact_count = 0;
  ProjectionReport contacts;
  bool gas_ran = false;
  SolveReport pressure;
  double max_overlap_m = 0.0;
  GrainHealth health;
  /// After the step (kernels/closing_speed.hpp); NaN unless time.step_limit = "closing_speed" asks for it.
  double max_closing_speed_mps = std::numeric_limits<double>::quiet_NaN();
};

/// Everything a run needs to continue bit for bit (host copies; a checkpoint stores this). Grains
/// are by their number (grain g in row g) and contact keys name grains by number.
struct SimulationSnapshot {
  long step = 0;
  double time_s = 0.0;
  double last_dt_s = 0.0;  ///< the step that made the grains' last move (0 before any)
  double next_dt_s = 0.0;
  std::vector<Real> position_m, velocity_mps;  ///< N×2, row-major
  /// N (rad/s, counter-clockwise); empty: every grain without spin (a run before friction)
  std::vector<Real> angular_velocity_radps;
  std::vector<Real> diameter_m;
  /// The number of the grain in each of the simulation's slots, the order it keeps them in
  /// (grains.sort_interval_steps); empty: slot g holds grain g.
  std::vector<int> slot_order;
  ContactMemory contacts;
  std::vector<double> overpressure_Pa;  ///< ny×nx; empty with the gas off
  std::vector<Real> solid_fraction;     ///< the last step's ρ, ny×nx; empty with the gas off
};

/// A step's contact problem is written of frictionless scenes only (the file holds no tangential
/// part): throws std::invalid_argument for a scene with friction.
void require_frictionless_for_contact_problems(const Scene& scene);

/// The node grid of a scene's gas (also used for output when the gas is off).
NodeGrid scene_node_grid(const Scene& scene);

/// The physical settings a simulation runs with, derived from a scene. Packing uses the same
/// scene with the gas off and gravity reversed.
struct SimulationPhysics {
  bool gas_enabled = true;
  double gravity_x_mps2 = 0.0, gravity_y_mps2 = -9.81;
  static SimulationPhysics of(const Scene& scene);
};

template <class ExecSpace>
class Simulation {
 public:
  using Mem = typename ExecSpace::memory_space;

  /// Starts at t = 0 from `grains` at rest, the gas at P₀ (the snapshot constructor from a
  /// snapshot at rest).
  Simulation(const Scene& scene, const SimulationPhysics& physics, const PlacedGrains& grains);
  /// Continues from a snapshot of the same scene. With the gas on, a snapshot without gas fields
  /// (of a run with the gas off) continues with the gas at P₀; gas fields that do not fit the
  /// scene's node grid throw std::invalid_argument.
  Simulation(const Scene& scene, const SimulationPhysics& physics, const SimulationSnapshot& snapshot);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  StepReport advance();

  long step() const { return step_; }
  double time_s() const { return time_s_; }
  double next_dt_s() const { return next_dt_s_; }
  std::size_t grain_count() const { return grains_.size(); }
  /// The grains in the simulation's order of slots, which sorting changes (grain_numbers()).
  const Grains<Mem>& grains() const { return grains_; }
  /// The number of the grain in each slot of grains().
  const Kokkos::View<int*, Mem>& grain_numbers() const { return grain_number_; }
  /// Host rows (N×2) of positions and velocities, grain g in row g.
  std::vector<Real> position_rows_m() const;
  std::vector<Real> velocity_rows_mps() const;
  /// Host rows (N) of the angular velocities, grain g in row g.
  std::vector<Real> angular_velocity_rows_radps() const;
  /// The gas stage, or nullptr with the gas off.
  const GasStage<ExecSpace>* gas() const { return gas_.get(); }
  const ContactStage<ExecSpace>& contacts() const { return contacts_; }
  const PhaseTimer& timer() const { return timer_; }
  /// Of translation, and of rotation with friction (J).
  double kinetic_energy_J() const;

  SimulationSnapshot snapshot() const;
  /// The steps whose contact problem advance() copies out (contact_problem()), e.g. for
  /// grt-bench-contacts --problem; by step number, as StepReport::step counts them.
  /// Frictional runs have none (std::invalid_argument).
  void capture_contact_problems(std::vector<long> steps);
  /// The contact problem of the last step taken, if it was one of those; empty otherwise.
  const std::optional<ContactProblem>& contact_problem() const { return contact_problem_; }
  /// Sets all grain velocities to zero (the packing at rest before the cell is turned).
  void stop_grains();

 private:
  void check(const StepReport& report) const;
  /// Counts the steps in a row that a limit holds at time.dt_min_s; throws at time.max_steps_at_dt_min.
  void check_step_collapse(const StepReport& report, const std::string& held_by);
  void allocate_grains(std::size_t n);
  void restore_gas(const SimulationSnapshot& snapshot);
  /// The snapshot's angular velocities into the slots of `order` (none: all 0, as allocated).
  void restore_spins(const SimulationSnapshot& snapshot, const std::vector<int>& order);
  /// Renumbers the slots in the order of the grains' cells, the warm-start contacts with them.
  void sort_grains();
  /// The step, time, scene sizes and grain numbers of a captured contact problem.
  void describe_contact_problem(ContactProblem& problem, long step) const;

  Scene scene_;
  SimulationPhysics physics_;
  Grains<Mem> grains_;
  Kokkos::View<int*, Mem> grain_number_;  ///< of the grain in each slot
  typename Grains<Mem>::Vector free_velocity_, gas_acceleration_;
  ContactStage<ExecSpace> contacts_;
  VelocityBoxes<Mem> velocity_boxes_;  ///< of the closing speed's cells (time.step_limit)
  std::unique_ptr<GasStage<ExecSpace>> gas_;
  TimeStepControl dt_control_;
  PhaseTimer timer_;
  long step_ = 0;
  double time_s_ = 0.0, last_dt_s_ = 0.0, next_dt_s_ = 0.0;
  long steps_at_dt_min_ = 0;  ///< in a row, held there by a limit (not part of a snapshot)
  /// The fastest grain's speed now: at the start of the next step, as the step control compares
  /// it with the speed after (derived from the velocities, so not part of a snapshot either).
  double max_speed_mps_ = 0.0;
  std::vector<long> capture_steps_;
  std::optional<ContactProblem> contact_problem_;
};

}  // namespace grt
