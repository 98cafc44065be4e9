#include "solver/model/gas_stage.hpp"

#include <utility>

#include "kernels/execution_spaces.hpp"

namespace grt {

template <class ExecSpace>
GasStage<ExecSpace>::GasStage(const GasStageSettings& settings)
    : settings_(settings),
      now_(settings.grid),
      before_("solid_fraction_before", settings.grid.ny, settings.grid.nx),
      overpressure_("overpressure", settings.grid.ny, settings.grid.nx),
      next_overpressure_("next_overpressure", settings.grid.ny, settings.grid.nx),
      gradient_(settings.grid),
      pressure_(settings.gas, settings.open, settings.solver) {}

template <class ExecSpace>
void GasStage<ExecSpace>::smooth(const Grains<Mem>& grains) {
  if (have_now_) std::swap(before_, now_.solid_fraction);  // the last step's ρ becomes ρ⁻
  bin_grains<ExecSpace>(grains.position_m, cells_between_nodes(settings_.grid), bins_);
  smooth_grains_to_nodes<ExecSpace>(settings_.grid, grains, bins_, settings_.mean_diameter_m, now_,
                                    settings_.conversion);
  if (!have_before_) {
    Kokkos::deep_copy(before_, now_.solid_fraction);
    have_before_ = true;
  }
  have_now_ = true;
}

template <class ExecSpace>
SolveReport GasStage<ExecSpace>::advance_pressure(double dt_s) {
  const GasStepFields<Mem> fields{before_, now_.solid_fraction, now_.velocity_x_mps, now_.velocity_y_mps,
                                  overpressure_};
  SolveReport report = pressure_.advance(settings_.grid, fields, dt_s, next_overpressure_);
  if (report.converged()) std::swap(overpressure_, next_overpressure_);
  return report;
}

template <class ExecSpace>
void GasStage<ExecSpace>::gas_acceleration(const Grains<Mem>& grains,
                                           const typename Grains<Mem>::Vector& acceleration_mps2) {
  pressure_gradient_at_nodes<ExecSpace>(settings_.grid, overpressure_, gradient_);
  grt::gas_acceleration<ExecSpace>(settings_.grid, grains.position_m, gradient_, now_.solid_fraction,
                                   settings_.solid_density_kgpm3, settings_.solid_fraction_floor, acceleration_mps2);
}

template <class ExecSpace>
double GasStage<ExecSpace>::gas_content() const {
  return grt::gas_content<ExecSpace>(settings_.grid, now_.solid_fraction, overpressure_,
                                     settings_.gas.ambient_pressure_Pa);
}

template <class ExecSpace>
void GasStage<ExecSpace>::restore(const NodeFieldDouble<Mem>& overpressure_Pa,
                                  const NodeField<Mem>& solid_fraction_before) {
  Kokkos::deep_copy(overpressure_, overpressure_Pa);
  Kokkos::deep_copy(before_, solid_fraction_before);
  have_before_ = true;
  have_now_ = false;
}

#define GRT_INSTANTIATE(Space) template class GasStage<Space>;
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
