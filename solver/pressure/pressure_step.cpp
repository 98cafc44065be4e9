#include "solver/pressure/pressure_step.hpp"

#include "kernels/execution_spaces.hpp"

namespace grt {

template <class ExecSpace>
SolveReport GasPressureStep<ExecSpace>::advance(const NodeGrid& grid, const GasStepFields<Mem>& fields, double dt_s,
                                                const NodeFieldDouble<Mem>& overpressure_after_Pa) {
  std::string problem = check_gas_step<ExecSpace>(fields, gas_, dt_s);
  const auto& p = fields.overpressure_before_Pa;
  if (problem.empty() &&
      (int(p.extent(0)) != grid.ny || int(p.extent(1)) != grid.nx || overpressure_after_Pa.extent(0) != p.extent(0) ||
       overpressure_after_Pa.extent(1) != p.extent(1)))
    problem = "gas step fields do not match the node grid";
  if (problem.empty() && overpressure_after_Pa.data() == p.data())
    problem = "the new overpressure may not overwrite the old one";
  if (!problem.empty()) {
    SolveReport report;
    report.status = SolveStatus::invalid_input;
    report.message = "gas step not solved: " + problem;
    return report;
  }
  assemble_pressure_system<ExecSpace>(grid, fields, gas_, dt_s, open_, system_);
  Kokkos::deep_copy(overpressure_after_Pa, p);  // the initial guess (the solver zeroes fixed nodes)
  return solver_.solve(system_.op, system_.rhs, overpressure_after_Pa);
}

#define GRT_INSTANTIATE(Space) template class GasPressureStep<Space>;
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
