#pragma once
// Solvers for A x = b with the pressure operator of kernels/stencil.hpp, behind one interface:
// weighted Jacobi, red–black Gauss–Seidel, geometric multigrid cycles, and conjugate gradients
// preconditioned by one multigrid cycle.
//
// Stopping: the relative residual ‖b − A x‖₂ / ‖b‖₂ (Euclidean norm of the integrated
// residual, deterministic sums) reaches relative_tolerance → converged. Otherwise the solve
// ends with a status that is not `converged`, and a message that says why:
// - iteration_limit: max_iterations done;
// - stalled: the residual did not fall by 1 % over stall_window consecutive checks (round-off
//   floor, or an iteration that cannot converge);
// - diverged: the residual grew past divergence_factor × the initial one, or is not finite;
// - breakdown: CG met a direction of non-positive curvature (the operator or the
//   preconditioner is not positive definite), or the coarsest operator could not be factorised.
// The reported residual is always recomputed from x, never a recurrence value.
// b = 0 gives x = 0 exactly, converged after 0 iterations.

#include <Kokkos_Core.hpp>

#include <functional>
#include <optional>
#include <string>

#include "kernels/stencil.hpp"
#include "kernels/stencil_team.hpp"
#include "solver/pressure/pressure_multigrid.hpp"

namespace grt {

enum class SolverKind { jacobi, gauss_seidel, multigrid, multigrid_cg };
enum class SolveStatus { converged, iteration_limit, stalled, diverged, breakdown, invalid_input };

const char* to_string(SolverKind kind);
const char* to_string(SolveStatus status);
std::optional<SolverKind> solver_kind_from_string(const std::string& name);

/// The defaults, MG-CG at a relative residual of 1e-8, are the recommended setting: as fast as
/// plain multigrid, robust where V-cycles stall, and an error six orders below the
/// discretisation error (docs/pressure-solver.md §5).
/// Where MG-CG runs: inside one kernel of one team (cg_in_team.hpp: one launch per solve, the
/// same bits) or a launch per vector operation, smoothing and transfer. `automatic` takes one
/// team on host spaces, and on devices for grids of at most one_team_max_device_nodes nodes,
/// where launches cost more than the work; a solve with an observer always launches.
enum class SolveExecution { automatic, launches, one_team };

struct SolverSettings {
  SolverKind kind = SolverKind::multigrid_cg;
  SolveExecution execution = SolveExecution::automatic;
  /// On devices one team runs on one multiprocessor, so beyond some size launches win. This
  /// bound is an estimate (one sweep over 16384 nodes ~ 16 per thread of a 1024-thread team),
  /// not measured on a GPU.
  long one_team_max_device_nodes = 16384;
  /// The team's layout; default the memory space's (team_layout_for). Set, the tests run the
  /// device layout on the host.
  std::optional<TeamLayout> one_team_layout;
  double relative_tolerance = 1e-8;
  int max_iterations = 50;         ///< sweeps (Jacobi, GS), cycles (MG) or CG iterations
  int check_interval = 1;          ///< iterations between residual checks
  int stall_window = 10;           ///< checks without a 1 % residual decrease = stalled; 0: never
  double divergence_factor = 1e6;  ///< residual above this × initial = diverged
  double jacobi_weight = 1.0;      ///< ω of x ← x + ω D⁻¹ r
  MultigridSettings multigrid;

  /// Settings that suit `kind`: relaxation is checked every 10 sweeps and allowed many more
  /// iterations; multigrid and MG-CG every iteration.
  static SolverSettings defaults_for(SolverKind kind);
};

struct SolveReport {
  SolveStatus status = SolveStatus::invalid_input;
  int iterations = 0;
  double relative_residual = 0.0;  ///< ‖b − A x‖ / ‖b‖ of the returned x
  std::string message;             ///< one line: solver, status, iterations, residual, reason

  bool converged() const { return status == SolveStatus::converged; }
};

namespace pressure_detail {

/// The stopping rules above on the sequence of checked residual norms, in device code too (a
/// solve inside a kernel stops where a launched one does).
struct StoppingRules {
  double relative_tolerance = 0.0, divergence_factor = 0.0;
  int max_iterations = 0, stall_window = 0;
  double rhs_norm = 1.0, best = 0.0, initial = 0.0;
  int checks_since_best = 0, iterations = 0;

  StoppingRules() = default;
  StoppingRules(const SolverSettings& s, double rhs_norm_in, double initial_residual_norm)
      : relative_tolerance(s.relative_tolerance),
        divergence_factor(s.divergence_factor),
        max_iterations(s.max_iterations),
        stall_window(s.stall_window),
        rhs_norm(rhs_norm_in),
        best(initial_residual_norm),
        initial(initial_residual_norm) {}

  KOKKOS_INLINE_FUNCTION bool converged_at(double residual_norm) const {
    return residual_norm <= relative_tolerance * rhs_norm;
  }
  /// Records the residual norm after `iteration`; true, with `status`, when that ends the solve.
  KOKKOS_INLINE_FUNCTION bool ends(int iteration, double residual_norm, SolveStatus& status) {
    iterations = iteration;
    const bool finite = residual_norm - residual_norm == 0.0;  // false for NaN and ±inf
    if (!finite || residual_norm > divergence_factor * initial) return status = SolveStatus::diverged, true;
    if (converged_at(residual_norm)) return status = SolveStatus::converged, true;
    if (residual_norm < 0.99 * best) {
      best = residual_norm;
      checks_since_best = 0;
    } else if (stall_window > 0 && ++checks_since_best >= stall_window) {
      return status = SolveStatus::stalled, true;
    }
    if (iteration >= max_iterations) return status = SolveStatus::iteration_limit, true;
    return false;
  }
};

class ConvergenceMonitor;

}  // namespace pressure_detail

template <class ExecSpace>
class PressureLinearSolver {
 public:
  using Mem = typename ExecSpace::memory_space;
  using Field = NodeFieldDouble<Mem>;

  explicit PressureLinearSolver(SolverSettings settings = {});

  /// Called at every residual check with the iteration count, the relative residual (for CG
  /// the recurrence's) and the current iterate: for convergence histories and logging.
  using Observer = std::function<void(int iteration, double relative_residual, const Field& x)>;

  /// Solves A x = b; x holds the initial guess on entry and the result on return. b must be 0
  /// at fixed nodes (assembly makes it so); x is set to 0 there.
  SolveReport solve(const StencilOperator<Mem>& op, const Field& b, const Field& x, const Observer& observe = {});

  const SolverSettings& settings() const { return settings_; }
  /// The hierarchy of the last multigrid or MG-CG solve.
  const Multigrid<ExecSpace>& multigrid() const { return multigrid_; }

 private:
  using Monitor = pressure_detail::ConvergenceMonitor;
  void allocate_work(int nx, int ny);
  SolveReport solve_relaxation(const StencilOperator<Mem>& op, const Field& b, const Field& x, Monitor& monitor);
  SolveReport solve_multigrid(const StencilOperator<Mem>& op, const Field& b, const Field& x, Monitor& monitor);
  SolveReport solve_cg(const StencilOperator<Mem>& op, const Field& b, const Field& x, Monitor& monitor);
  /// Whether this solve runs in one team (SolveExecution).
  bool runs_in_one_team(const StencilOperator<Mem>& op) const;
  /// MG-CG in one kernel (cg_in_team.hpp); none when the hierarchy cannot run there.
  std::optional<SolveReport> solve_cg_in_team(const StencilOperator<Mem>& op, const Field& b, const Field& x);
  template <TeamLayout layout>
  SolveReport launch_cg_in_team(const StencilOperator<Mem>& op, const Field& b, const Field& x, bool multigrid_ready);
  /// ‖b − A x‖, with `scratch` overwritten by the residual.
  double residual_norm(const StencilOperator<Mem>& op, const Field& b, const Field& x, const Field& scratch);
  /// Tells the observer, then applies the stopping rules.
  std::optional<SolveStatus> check(Monitor& monitor, int iteration, double residual_norm, const Field& x);

  SolverSettings settings_;
  Observer observe_;
  double rhs_norm_ = 0.0;
  Multigrid<ExecSpace> multigrid_;
  Field r_, z_, p_, q_;  // residual and work vectors (Jacobi's second iterate is z_)
  Kokkos::View<double*, Mem> block_sums_, in_team_outcome_;  // for the solve in one team
};

}  // namespace grt
