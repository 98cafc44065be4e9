#pragma once
// The gas half of the time step: smoothing (ρ, u at the nodes) → pressure (one conservative
// semi-implicit step over the grains' last move) → gas acceleration of every grain.
//
// The pressure step at step n integrates over the move x^{n-1} → x^n that the grains just
// made: ρ⁻ is the solid fraction smoothed at the previous step, ρ⁺ the one at x^n, u the grain
// velocity field of the velocities that made the move, and Δt that move's step. Then the gas
// force from the new pressure acts on the next move. Before the first move ρ⁻ = ρ⁺ and the
// pressure stays at P₀.

#include <Kokkos_Core.hpp>

#include "kernels/cell_binning.hpp"
#include "kernels/grains.hpp"
#include "kernels/grid_to_particle.hpp"
#include "kernels/node_grid.hpp"
#include "kernels/particle_to_grid.hpp"
#include "solver/pressure/pressure_step.hpp"

namespace grt {

struct GasStageSettings {
  NodeGrid grid;
  GasParameters gas;
  OpenWalls open;
  SolverSettings solver;
  SolidFractionConversion conversion = SolidFractionConversion::monolayer_of_spheres;
  double mean_diameter_m = 0.0;       ///< d̄ of the monolayer conversion
  double solid_density_kgpm3 = 0.0;   ///< ρ_s
  double solid_fraction_floor = 0.0;  ///< lower bound of ρ(x_i) in the gas force
};

template <class ExecSpace>
class GasStage {
 public:
  using Mem = typename ExecSpace::memory_space;

  explicit GasStage(const GasStageSettings& settings);

  /// Smooths the grains at their current positions (ρ⁺, u); the previous call's ρ becomes ρ⁻.
  /// On the first call (and after no restore) ρ⁻ = ρ⁺.
  void smooth(const Grains<Mem>& grains);

  /// Advances the pressure over the grains' last move of `dt_s` (see the header comment).
  SolveReport advance_pressure(double dt_s);

  /// The gas acceleration −∇P/(ρ_s ρ) of every grain into `acceleration_mps2`.
  void gas_acceleration(const Grains<Mem>& grains, const typename Grains<Mem>::Vector& acceleration_mps2);

  const NodeGrid& grid() const { return settings_.grid; }
  const SmoothedGrainFields<Mem>& fields() const { return now_; }
  const NodeFieldDouble<Mem>& overpressure_Pa() const { return overpressure_; }
  const NodeField<Mem>& solid_fraction_before() const { return before_; }
  double ambient_pressure_Pa() const { return settings_.gas.ambient_pressure_Pa; }

  /// Total gas content Σ φ P A_n at the current solid fraction and pressure (Pa·m²).
  double gas_content() const;

  /// For restarts: the pressure, and the solid fraction smoothed in the last step, which the
  /// next smooth() takes as ρ⁻.
  void restore(const NodeFieldDouble<Mem>& overpressure_Pa, const NodeField<Mem>& solid_fraction_before);

 private:
  GasStageSettings settings_;
  CellBins<Mem> bins_;
  SmoothedGrainFields<Mem> now_;
  NodeField<Mem> before_;
  NodeFieldDouble<Mem> overpressure_, next_overpressure_;
  PressureGradient<Mem> gradient_;
  GasPressureStep<ExecSpace> pressure_;
  bool have_before_ = false;  ///< before_ holds a solid fraction
  bool have_now_ = false;     ///< now_ holds this step's fields
};

}  // namespace grt
