#pragma once
// MG-CG (pressure_solver.hpp) as ONE kernel: a single team runs the whole solve, the initial
// checks, every conjugate-gradient iteration and every preconditioning cycle, with team
// barriers between the steps (kernels/stencil_team.hpp). The operations and their order are
// those of PressureLinearSolver::solve_cg, and the stopping rules are the same code
// (pressure_detail::StoppingRules), so the iterates, the report and the bits are the same as
// with a launch per step; a step costs one launch and one read of the outcome instead of
// ~30 launches per iteration.

#include <Kokkos_Core.hpp>

#include "kernels/kokkos_compat.hpp"
#include "kernels/stencil_team.hpp"
#include "solver/pressure/multigrid_in_team.hpp"
#include "solver/pressure/pressure_solver.hpp"

namespace grt::pressure_detail {

/// How a solve in one team ended, as the host words it (ConvergenceMonitor::finish).
enum class InTeamDetail {
  none,
  zero_rhs,
  rz_not_positive,
  pq_not_positive,
  stalled_between_restarts,
  coarsest_not_spd
};

/// The outcome's entries in CgInTeam::outcome.
enum InTeamOutcome {
  status_entry,
  detail_entry,
  detail_value_entry,
  residual_entry,  ///< ‖b − A x‖ of the returned x
  iterations_entry,
  rhs_norm_entry,
  outcome_entries
};

template <class ExecSpace, TeamLayout layout>
struct CgInTeam {
  using Mem = typename ExecSpace::memory_space;
  using Field = NodeFieldDouble<Mem>;
  using Member = typename Kokkos::TeamPolicy<ExecSpace>::member_type;

  StencilOperator<Mem> op;
  Field b, x, r, z, p, q;
  MultigridInTeam<Mem> multigrid;
  bool multigrid_ready = false;  ///< false: the coarsest operator is not positive definite
  Kokkos::View<double*, Mem> block_sums;
  StoppingRules rules;                 ///< the settings' rules; each thread applies its own copy
  Kokkos::View<double*, Mem> outcome;  ///< outcome_entries

  KOKKOS_INLINE_FUNCTION double dot(const Member& team, const Field& u, const Field& v) const {
    return team_node_dot(team, u, v, block_sums);
  }
  /// ‖b − A x‖, `scratch` overwritten by the residual.
  KOKKOS_INLINE_FUNCTION double residual_norm(const Member& team, const Field& scratch) const {
    team_residual<layout>(team, op, b, x, scratch);
    return math::sqrt(dot(team, scratch, scratch));
  }
  KOKKOS_INLINE_FUNCTION double precondition(const Member& team) const {
    multigrid.template precondition<layout>(team, r, z);
    return dot(team, r, z);
  }
  KOKKOS_INLINE_FUNCTION void finish(const Member& team, const StoppingRules& state, SolveStatus status,
                                     double residual, InTeamDetail detail = InTeamDetail::none,
                                     double detail_value = 0.0) const {
    Kokkos::single(Kokkos::PerTeam(team), [&]() {
      outcome(status_entry) = double(int(status));
      outcome(detail_entry) = double(int(detail));
      outcome(detail_value_entry) = detail_value;
      outcome(residual_entry) = residual;
      outcome(iterations_entry) = state.iterations;
      outcome(rhs_norm_entry) = state.rhs_norm;
    });
  }

  KOKKOS_INLINE_FUNCTION void operator()(const Member& team) const {
    StoppingRules state = rules;
    team_zero_fixed_nodes<layout>(team, op, x);
    const double rhs_norm = math::sqrt(dot(team, b, b));
    if (rhs_norm == 0.0) {
      team_fill<layout>(team, x, 0.0);
      return finish(team, state, SolveStatus::converged, 0.0, InTeamDetail::zero_rhs);
    }
    const double initial = residual_norm(team, r);
    state.rhs_norm = rhs_norm, state.initial = initial, state.best = initial;
    if (state.converged_at(initial)) return finish(team, state, SolveStatus::converged, initial);
    if (!(initial - initial == 0.0)) return finish(team, state, SolveStatus::diverged, initial);
    if (!multigrid_ready) return finish(team, state, SolveStatus::breakdown, initial, InTeamDetail::coarsest_not_spd);
    double rz = precondition(team);  // r = b − A x from the initial check
    team_copy<layout>(team, z, p);
    double restarted_at = 0.0;
    for (int it = 1;; ++it) {
      if (!(rz > 0.0))
        return finish(team, state, SolveStatus::breakdown, residual_norm(team, r), InTeamDetail::rz_not_positive, rz);
      team_apply<layout>(team, op, p, q);
      const double pq = dot(team, p, q);
      if (!(pq > 0.0))
        return finish(team, state, SolveStatus::breakdown, residual_norm(team, r), InTeamDetail::pq_not_positive, pq);
      const double alpha = rz / pq;
      team_axpby<layout>(team, alpha, p, 1.0, x);
      team_axpby<layout>(team, -alpha, q, 1.0, r);
      SolveStatus status = SolveStatus::converged;
      const bool ends = state.ends(it, math::sqrt(dot(team, r, r)), status);
      if (ends && status == SolveStatus::converged) {
        const double true_norm = residual_norm(team, q);
        if (state.converged_at(true_norm)) return finish(team, state, SolveStatus::converged, true_norm);
        if (it >= state.max_iterations) return finish(team, state, SolveStatus::iteration_limit, true_norm);
        if (restarted_at > 0.0 && true_norm > 0.99 * restarted_at)
          return finish(team, state, SolveStatus::stalled, true_norm, InTeamDetail::stalled_between_restarts);
        restarted_at = true_norm;
        team_residual<layout>(team, op, b, x, r);
        rz = precondition(team);
        team_copy<layout>(team, z, p);
        continue;
      }
      if (ends) return finish(team, state, status, residual_norm(team, q));
      const double rz_next = precondition(team);
      team_axpby<layout>(team, 1.0, z, rz_next / rz, p);
      rz = rz_next;
    }
  }
};

}  // namespace grt::pressure_detail
