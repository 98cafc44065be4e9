#include "solver/pressure/pressure_solver.hpp"

#include <cmath>
#include <cstdio>

#include "kernels/execution_spaces.hpp"
#include "solver/pressure/cg_in_team.hpp"

namespace grt {

const char* to_string(SolverKind kind) {
  switch (kind) {
    case SolverKind::jacobi:
      return "jacobi";
    case SolverKind::gauss_seidel:
      return "gauss-seidel";
    case SolverKind::multigrid:
      return "multigrid";
    case SolverKind::multigrid_cg:
      return "multigrid-cg";
  }
  return "unknown";
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::converged:
      return "converged";
    case SolveStatus::iteration_limit:
      return "iteration limit";
    case SolveStatus::stalled:
      return "stalled";
    case SolveStatus::diverged:
      return "diverged";
    case SolveStatus::breakdown:
      return "breakdown";
    case SolveStatus::invalid_input:
      return "invalid input";
  }
  return "unknown";
}

std::optional<SolverKind> solver_kind_from_string(const std::string& name) {
  for (const auto kind :
       {SolverKind::jacobi, SolverKind::gauss_seidel, SolverKind::multigrid, SolverKind::multigrid_cg})
    if (name == to_string(kind)) return kind;
  return std::nullopt;
}

SolverSettings SolverSettings::defaults_for(SolverKind kind) {
  SolverSettings s;
  s.kind = kind;
  if (kind == SolverKind::jacobi || kind == SolverKind::gauss_seidel) {
    // One sweep costs a tenth of a residual check plus norm; progress per sweep is tiny.
    s.max_iterations = 1000000;
    s.check_interval = 10;
    s.stall_window = 100;
  }
  return s;
}

namespace pressure_detail {

constexpr const char* coarsest_not_positive_definite = "the coarsest multigrid operator is not positive definite";
constexpr const char* restarts_stalled = "the true residual did not fall by 1 % between two restarts";

/// Why CG broke down: `what` (r.Mr or p.Ap) is `value`.
std::string breakdown_detail(const char* what, double value) {
  char detail[160];
  std::snprintf(detail, sizeof detail, "%s = %.3e (the operator or the preconditioner is not positive definite)", what,
                value);
  return detail;
}

/// Applies the stopping rules of pressure_solver.hpp to the sequence of checked residuals, and
/// words the outcome.
class ConvergenceMonitor {
 public:
  ConvergenceMonitor(const SolverSettings& settings, double rhs_norm, double initial_residual_norm)
      : settings_(settings), rules_(settings, rhs_norm, initial_residual_norm) {}
  /// Continues from the rules' state after a solve that applied them elsewhere (in a kernel).
  ConvergenceMonitor(const SolverSettings& settings, const StoppingRules& rules) : settings_(settings), rules_(rules) {}

  /// Records the residual norm after `iteration`; returns the status that ends the solve, if any.
  std::optional<SolveStatus> check(int iteration, double residual_norm) {
    SolveStatus status;
    if (rules_.ends(iteration, residual_norm, status)) return status;
    return std::nullopt;
  }

  bool converged_at(double residual_norm) const { return rules_.converged_at(residual_norm); }

  SolveReport finish(SolveStatus status, double residual_norm, const std::string& detail = {}) const {
    SolveReport report;
    report.status = status;
    report.iterations = rules_.iterations;
    report.relative_residual = residual_norm / rules_.rhs_norm;
    const int iterations = rules_.iterations;
    char line[320];
    const char* kind = to_string(settings_.kind);
    const double r = report.relative_residual, tol = settings_.relative_tolerance;
    switch (status) {
      case SolveStatus::converged:
        std::snprintf(line, sizeof line, "%s converged in %d iterations: relative residual %.3e <= tolerance %.1e",
                      kind, iterations, r, tol);
        break;
      case SolveStatus::iteration_limit:
        std::snprintf(line, sizeof line,
                      "%s reached its iteration limit (%d) at relative residual %.3e > tolerance %.1e", kind,
                      iterations, r, tol);
        break;
      case SolveStatus::stalled:
        if (detail.empty())
          std::snprintf(line, sizeof line,
                        "%s stalled after %d iterations at relative residual %.3e (tolerance %.1e): no 1 %% "
                        "decrease over %d checks",
                        kind, iterations, r, tol, settings_.stall_window);
        else
          std::snprintf(line, sizeof line,
                        "%s stalled after %d iterations at relative residual %.3e (tolerance %.1e): %s", kind,
                        iterations, r, tol, detail.c_str());
        break;
      case SolveStatus::diverged:
        std::snprintf(line, sizeof line,
                      "%s diverged after %d iterations: relative residual %.3e is not finite or above %.0e x the "
                      "initial one",
                      kind, iterations, r, settings_.divergence_factor);
        break;
      default:
        std::snprintf(line, sizeof line, "%s %s after %d iterations: %s", kind, to_string(status), iterations,
                      detail.c_str());
        break;
    }
    report.message = line;
    return report;
  }

 private:
  const SolverSettings& settings_;
  StoppingRules rules_;
};

}  // namespace pressure_detail

template <class ExecSpace>
PressureLinearSolver<ExecSpace>::PressureLinearSolver(SolverSettings settings)
    : settings_(settings), multigrid_(settings.multigrid) {}

template <class ExecSpace>
void PressureLinearSolver<ExecSpace>::allocate_work(int nx, int ny) {
  if (int(r_.extent(0)) == ny && int(r_.extent(1)) == nx) return;
  r_ = Field("pressure_solver.r", ny, nx);
  z_ = Field("pressure_solver.z", ny, nx);
  p_ = Field("pressure_solver.p", ny, nx);
  q_ = Field("pressure_solver.q", ny, nx);
  const std::size_t blocks = reduction_block_count(std::size_t(nx) * ny);
  block_sums_ = Kokkos::View<double*, Mem>("pressure_solver.block_sums", blocks);
  in_team_outcome_ = Kokkos::View<double*, Mem>("pressure_solver.in_team_outcome", pressure_detail::outcome_entries);
}

template <class ExecSpace>
double PressureLinearSolver<ExecSpace>::residual_norm(const StencilOperator<Mem>& op, const Field& b, const Field& x,
                                                      const Field& scratch) {
  compute_residual<ExecSpace>(op, b, x, scratch);
  return node_norm<ExecSpace>(scratch);
}

template <class ExecSpace>
std::optional<SolveStatus> PressureLinearSolver<ExecSpace>::check(Monitor& monitor, int iteration, double residual_norm,
                                                                  const Field& x) {
  if (observe_) observe_(iteration, residual_norm / rhs_norm_, x);
  return monitor.check(iteration, residual_norm);
}

template <class ExecSpace>
SolveReport PressureLinearSolver<ExecSpace>::solve(const StencilOperator<Mem>& op, const Field& b, const Field& x,
                                                   const Observer& observe) {
  observe_ = observe;
  allocate_work(op.nx, op.ny);
  if (runs_in_one_team(op))
    if (auto report = solve_cg_in_team(op, b, x)) return *report;
  zero_fixed_nodes<ExecSpace>(op, x);  // the masked operator is symmetric on such vectors
  const double rhs_norm = node_norm<ExecSpace>(b);
  rhs_norm_ = rhs_norm;
  if (rhs_norm == 0.0) {
    Kokkos::deep_copy(x, 0.0);
    return pressure_detail::ConvergenceMonitor(settings_, 1.0, 0.0).finish(SolveStatus::converged, 0.0);
  }
  const double initial = residual_norm(op, b, x, r_);
  pressure_detail::ConvergenceMonitor monitor(settings_, rhs_norm, initial);
  if (monitor.converged_at(initial)) return monitor.finish(SolveStatus::converged, initial);
  if (!std::isfinite(initial)) return monitor.finish(SolveStatus::diverged, initial);
  switch (settings_.kind) {
    case SolverKind::jacobi:
    case SolverKind::gauss_seidel:
      return solve_relaxation(op, b, x, monitor);
    case SolverKind::multigrid:
      return solve_multigrid(op, b, x, monitor);
    case SolverKind::multigrid_cg:
      return solve_cg(op, b, x, monitor);
  }
  return monitor.finish(SolveStatus::invalid_input, initial, "unknown solver kind");
}

template <class ExecSpace>
SolveReport PressureLinearSolver<ExecSpace>::solve_relaxation(const StencilOperator<Mem>& op, const Field& b,
                                                              const Field& x, Monitor& monitor) {
  const bool jacobi = settings_.kind == SolverKind::jacobi;
  Field current = x, other = z_;  // Jacobi alternates between x and z_
  std::optional<SolveStatus> status;
  for (int it = 1; !status; ++it) {
    if (jacobi) {
      jacobi_sweep<ExecSpace>(op, b, current, other, settings_.jacobi_weight);
      std::swap(current, other);
    } else {
      gauss_seidel_sweep<ExecSpace>(op, b, current);
    }
    if (it % settings_.check_interval == 0 || it >= settings_.max_iterations)
      status = check(monitor, it, residual_norm(op, b, current, r_), current);
  }
  if (current.data() != x.data()) Kokkos::deep_copy(x, current);
  return monitor.finish(*status, residual_norm(op, b, x, r_));
}

template <class ExecSpace>
SolveReport PressureLinearSolver<ExecSpace>::solve_multigrid(const StencilOperator<Mem>& op, const Field& b,
                                                             const Field& x, Monitor& monitor) {
  if (!multigrid_.setup(op))
    return monitor.finish(SolveStatus::breakdown, residual_norm(op, b, x, r_),
                          pressure_detail::coarsest_not_positive_definite);
  std::optional<SolveStatus> status;
  for (int it = 1; !status; ++it) {
    multigrid_.cycle(b, x);
    status = check(monitor, it, residual_norm(op, b, x, r_), x);
  }
  return monitor.finish(*status, residual_norm(op, b, x, r_));
}

template <class ExecSpace>
SolveReport PressureLinearSolver<ExecSpace>::solve_cg(const StencilOperator<Mem>& op, const Field& b, const Field& x,
                                                      Monitor& monitor) {
  if (!multigrid_.setup(op))
    return monitor.finish(SolveStatus::breakdown, residual_norm(op, b, x, r_),
                          pressure_detail::coarsest_not_positive_definite);
  auto precondition = [&] {  // z = M⁻¹ r: one symmetric cycle from zero
    multigrid_.precondition(r_, z_);
    return node_dot<ExecSpace>(r_, z_);
  };
  auto breakdown = [&](const char* what, double value) {
    return monitor.finish(SolveStatus::breakdown, residual_norm(op, b, x, r_),
                          pressure_detail::breakdown_detail(what, value));
  };
  compute_residual<ExecSpace>(op, b, x, r_);
  double rz = precondition();
  Kokkos::deep_copy(p_, z_);
  double restarted_at = 0.0;  // true residual norm at the last restart (0: none yet)
  for (int it = 1;; ++it) {
    if (!(rz > 0.0)) return breakdown("r.Mr", rz);
    apply_operator<ExecSpace>(op, p_, q_);
    const double pq = node_dot<ExecSpace>(p_, q_);
    if (!(pq > 0.0)) return breakdown("p.Ap", pq);
    const double alpha = rz / pq;
    node_axpby<ExecSpace>(alpha, p_, 1.0, x);
    node_axpby<ExecSpace>(-alpha, q_, 1.0, r_);
    auto status = check(monitor, it, node_norm<ExecSpace>(r_), x);
    if (status == SolveStatus::converged) {
      // The recurrence residual drifts from b − A x by round-off; confirm, else restart from x.
      const double true_norm = residual_norm(op, b, x, q_);
      if (monitor.converged_at(true_norm)) return monitor.finish(SolveStatus::converged, true_norm);
      if (it >= settings_.max_iterations) return monitor.finish(SolveStatus::iteration_limit, true_norm);
      // The recurrence keeps falling below round-off while b − A x does not: that is a stall.
      if (restarted_at > 0.0 && true_norm > 0.99 * restarted_at)
        return monitor.finish(SolveStatus::stalled, true_norm, pressure_detail::restarts_stalled);
      restarted_at = true_norm;
      compute_residual<ExecSpace>(op, b, x, r_);
      rz = precondition();
      Kokkos::deep_copy(p_, z_);
      continue;
    }
    if (status) return monitor.finish(*status, residual_norm(op, b, x, q_));
    const double rz_next = precondition();
    node_axpby<ExecSpace>(1.0, z_, rz_next / rz, p_);
    rz = rz_next;
  }
}

template <class ExecSpace>
bool PressureLinearSolver<ExecSpace>::runs_in_one_team(const StencilOperator<Mem>& op) const {
  if (settings_.kind != SolverKind::multigrid_cg || observe_ || settings_.multigrid.cycle_index != 1) return false;
  switch (settings_.execution) {
    case SolveExecution::launches:
      return false;
    case SolveExecution::one_team:
      return true;
    case SolveExecution::automatic:
      break;
  }
  return std::is_same_v<Mem, Kokkos::HostSpace> || long(op.nx) * op.ny <= settings_.one_team_max_device_nodes;
}

template <class ExecSpace>
std::optional<SolveReport> PressureLinearSolver<ExecSpace>::solve_cg_in_team(const StencilOperator<Mem>& op,
                                                                             const Field& b, const Field& x) {
  const TeamLayout layout = settings_.one_team_layout.value_or(team_layout_for<Mem>);
  const bool ready = multigrid_.setup(op, layout);
  if (ready && multigrid_.level_count() > MultigridInTeam<Mem>::max_levels) return std::nullopt;
  if (layout == TeamLayout::rows) return launch_cg_in_team<TeamLayout::rows>(op, b, x, ready);
  return launch_cg_in_team<TeamLayout::nodes>(op, b, x, ready);
}

template <class ExecSpace>
template <TeamLayout layout>
SolveReport PressureLinearSolver<ExecSpace>::launch_cg_in_team(const StencilOperator<Mem>& op, const Field& b,
                                                               const Field& x, bool multigrid_ready) {
  using namespace pressure_detail;
  CgInTeam<ExecSpace, layout> solve;
  solve.op = op;
  solve.b = b, solve.x = x, solve.r = r_, solve.z = z_, solve.p = p_, solve.q = q_;
  if (multigrid_ready) solve.multigrid = *multigrid_.in_team();
  solve.multigrid_ready = multigrid_ready;
  solve.block_sums = block_sums_;
  solve.rules = StoppingRules(settings_, 1.0, 0.0);
  solve.outcome = in_team_outcome_;
  Kokkos::parallel_for("grt::multigrid_cg_in_one_team", one_team_policy<ExecSpace>(solve), solve);
  const auto outcome = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), in_team_outcome_);
  StoppingRules state(settings_, outcome(rhs_norm_entry), 0.0);
  state.iterations = int(outcome(iterations_entry));
  rhs_norm_ = state.rhs_norm;
  const ConvergenceMonitor monitor(settings_, state);
  const auto status = SolveStatus(int(outcome(status_entry)));
  const double residual = outcome(residual_entry), value = outcome(detail_value_entry);
  std::string detail;
  switch (InTeamDetail(int(outcome(detail_entry)))) {
    case InTeamDetail::zero_rhs:
      return ConvergenceMonitor(settings_, 1.0, 0.0).finish(SolveStatus::converged, 0.0);
    case InTeamDetail::rz_not_positive:
      detail = breakdown_detail("r.Mr", value);
      break;
    case InTeamDetail::pq_not_positive:
      detail = breakdown_detail("p.Ap", value);
      break;
    case InTeamDetail::stalled_between_restarts:
      detail = restarts_stalled;
      break;
    case InTeamDetail::coarsest_not_spd:
      detail = coarsest_not_positive_definite;
      break;
    case InTeamDetail::none:
      break;
  }
  return monitor.finish(status, residual, detail);
}

#define GRT_INSTANTIATE(Space) template class PressureLinearSolver<Space>;
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
