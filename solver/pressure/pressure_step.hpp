#pragma once
// One gas step: checks the inputs, assembles the conservative semi-implicit system
// (solver/pressure/pressure_system.hpp) and solves it for the new overpressure p'⁺ = P⁺ − P₀, starting
// from the old one. Owns the system and the solver, so their storage (and the multigrid
// hierarchy) is reused from step to step.

#include <Kokkos_Core.hpp>

#include "solver/pressure/pressure_solver.hpp"
#include "solver/pressure/pressure_system.hpp"

namespace grt {

template <class ExecSpace>
class GasPressureStep {
 public:
  using Mem = typename ExecSpace::memory_space;

  GasPressureStep(const GasParameters& gas, const OpenWalls& open, const SolverSettings& solver)
      : gas_(gas), open_(open), solver_(solver) {}

  /// Writes p'⁺ to overpressure_after_Pa (which may not alias fields.overpressure_before_Pa).
  /// Invalid inputs leave it untouched and return status invalid_input with the reason.
  SolveReport advance(const NodeGrid& grid, const GasStepFields<Mem>& fields, double dt_s,
                      const NodeFieldDouble<Mem>& overpressure_after_Pa);

 private:
  GasParameters gas_;
  OpenWalls open_;
  PressureLinearSolver<ExecSpace> solver_;
  PressureSystem<Mem> system_;
};

}  // namespace grt
