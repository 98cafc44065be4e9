#pragma once
// The node-grid kernels of stencil.hpp and stencil_transfer.hpp for the threads of ONE team,
// for solvers that run a whole solve in one parallel region (solver/pressure/cg_in_team.hpp):
// the same per-node updates and the same blocked sums, so the same bits as the launches, with
// a team barrier where a launch would end. On a small grid a launch costs more than its work
// (microseconds on a GPU); one team has no launches to pay, and on host spaces no fork and
// join either. Multigrid's smoother, gauss_seidel_sweeps, is one team on host spaces too.
//
// Layouts: TeamLayout::rows gives each thread whole rows, the row as an inner loop (host
// spaces, as stencil.hpp's for_each_node); TeamLayout::nodes gives each thread single nodes,
// consecutive threads along i (devices: coalesced). Both run on any space, so the tests check
// the device layout on the host.

#include <Kokkos_Core.hpp>

#include <cstddef>
#include <type_traits>

#include "kernels/reductions.hpp"
#include "kernels/stencil.hpp"
#include "kernels/stencil_transfer.hpp"

namespace grt {

enum class TeamLayout { rows, nodes };

/// A policy of one team with as many threads as suit `functor`: every thread of a host space,
/// at most 1024 on a device.
template <class ExecSpace, class Functor>
Kokkos::TeamPolicy<ExecSpace> one_team_policy(const Functor& functor) {
  using Policy = Kokkos::TeamPolicy<ExecSpace>;
  if constexpr (std::is_same_v<typename ExecSpace::memory_space, Kokkos::HostSpace>) {
    return Policy(1, ExecSpace().concurrency());
  } else {
    const int most = Policy(1, 1).team_size_max(functor, Kokkos::ParallelForTag());
    return Policy(1, most < 1024 ? most : 1024);
  }
}

/// The layout that suits a memory space: rows on the host, nodes on devices.
template <class Mem>
inline constexpr TeamLayout team_layout_for =
    std::is_same_v<Mem, Kokkos::HostSpace> ? TeamLayout::rows : TeamLayout::nodes;

/// f(j, i) for every node of an ny × nx grid by the team's threads, then a barrier.
template <TeamLayout layout, class Member, class F>
KOKKOS_INLINE_FUNCTION void team_for_each_node(const Member& team, int ny, int nx, const F& f) {
  if constexpr (layout == TeamLayout::rows) {
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, ny), [&](const int j) {
      for (int i = 0; i < nx; ++i) f(j, i);
    });
  } else {
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, ny * nx), [&](const int k) { f(k / nx, k % nx); });
  }
  team.team_barrier();
}

/// `sweeps` Gauss–Seidel sweeps, colours in increasing order or decreasing when `reversed`
/// (gauss_seidel_sweeps).
template <TeamLayout layout, class Member, class Mem>
KOKKOS_INLINE_FUNCTION void team_gauss_seidel_sweeps(const Member& team, const StencilOperator<Mem>& op,
                                                     const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                                                     int sweeps, bool reversed) {
  const int colours = colour_count(op.nine_point());
  for (int s = 0; s < sweeps; ++s)
    for (int c = 0; c < colours; ++c) {
      const int colour = reversed ? colours - 1 - c : c;
      if constexpr (layout == TeamLayout::rows)
        Kokkos::parallel_for(Kokkos::TeamThreadRange(team, stencil_detail::colour_row_count(op)),
                             [&](const int row) { stencil_detail::update_colour_row(op, b, x, colour, row); });
      else
        Kokkos::parallel_for(Kokkos::TeamThreadRange(team, stencil_detail::colour_node_count(op)),
                             [&](const int k) { stencil_detail::update_colour_node(op, b, x, colour, k); });
      team.team_barrier();
    }
}

/// `sweeps` Gauss–Seidel sweeps (gauss_seidel_sweep, in the same colour order). On host spaces
/// all of them in one team (team_gauss_seidel_sweeps), a barrier after each colour: the same
/// updates, so the same bits, without a fork and join per colour and sweep (multigrid smooths
/// each coarse level with 4 sweeps of 4 colours, twice per cycle). On devices a launch per colour.
template <class ExecSpace, class Mem>
void gauss_seidel_sweeps(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                         int sweeps, bool reversed = false) {
  if constexpr (!std::is_same_v<Mem, Kokkos::HostSpace>) {
    for (int s = 0; s < sweeps; ++s) gauss_seidel_sweep<ExecSpace>(op, b, x, reversed);
  } else {
    const auto smooth = [=](const typename Kokkos::TeamPolicy<ExecSpace>::member_type& team) {
      team_gauss_seidel_sweeps<TeamLayout::rows>(team, op, b, x, sweeps, reversed);
    };
    Kokkos::parallel_for("grt::gauss_seidel_sweeps_region", one_team_policy<ExecSpace>(smooth), smooth);
  }
}

/// r = b − A x (compute_residual).
template <TeamLayout layout, class Member, class Mem>
KOKKOS_INLINE_FUNCTION void team_residual(const Member& team, const StencilOperator<Mem>& op,
                                          const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                                          const NodeFieldDouble<Mem>& r) {
  const bool nine = op.nine_point(), masked = op.has_fixed_nodes();
  team_for_each_node<layout>(team, op.ny, op.nx, [&](int j, int i) {
    r(j, i) = b(j, i) - stencil_detail::apply_at(op, nine, masked, x, j, i);
  });
}

/// Ax = A x (apply_operator).
template <TeamLayout layout, class Member, class Mem>
KOKKOS_INLINE_FUNCTION void team_apply(const Member& team, const StencilOperator<Mem>& op,
                                       const NodeFieldDouble<Mem>& x, const NodeFieldDouble<Mem>& Ax) {
  const bool nine = op.nine_point(), masked = op.has_fixed_nodes();
  team_for_each_node<layout>(team, op.ny, op.nx,
                             [&](int j, int i) { Ax(j, i) = stencil_detail::apply_at(op, nine, masked, x, j, i); });
}

/// coarse = Pᵀ fine, and 0 at the coarse fixed nodes (restrict_transpose, then zero_fixed_nodes).
template <TeamLayout layout, class Member, class Transfer, class Mem>
KOKKOS_INLINE_FUNCTION void team_restrict(const Member& team, const Transfer& transfer,
                                          const StencilOperator<Mem>& coarse_op, const NodeFieldDouble<Mem>& fine,
                                          const NodeFieldDouble<Mem>& coarse) {
  const bool masked = coarse_op.has_fixed_nodes();
  team_for_each_node<layout>(team, transfer.ay.coarse_n, transfer.ax.coarse_n, [&](int J, int I) {
    coarse(J, I) =
        stencil_detail::fixed_at(coarse_op, masked, J, I) ? 0.0 : stencil_detail::restricted(transfer, fine, J, I);
  });
}

/// fine += P coarse (prolongate with `add`).
template <TeamLayout layout, class Member, class Transfer, class Mem>
KOKKOS_INLINE_FUNCTION void team_prolongate_add(const Member& team, const Transfer& transfer,
                                                const NodeFieldDouble<Mem>& coarse, const NodeFieldDouble<Mem>& fine) {
  team_for_each_node<layout>(team, transfer.ay.fine_n, transfer.ax.fine_n, [&](int j, int i) {
    const auto p = stencil_detail::parents(transfer, j, i);
    fine(j, i) = fine(j, i) + (p.w[0] * coarse(p.jl, p.il) + p.w[1] * coarse(p.jl, p.ih) + p.w[2] * coarse(p.jh, p.il) +
                               p.w[3] * coarse(p.jh, p.ih));
  });
}

/// y = alpha x + beta y (node_axpby).
template <TeamLayout layout, class Member, class Mem>
KOKKOS_INLINE_FUNCTION void team_axpby(const Member& team, double alpha, const NodeFieldDouble<Mem>& x, double beta,
                                       const NodeFieldDouble<Mem>& y) {
  team_for_each_node<layout>(team, int(y.extent(0)), int(y.extent(1)),
                             [&](int j, int i) { y(j, i) = alpha * x(j, i) + beta * y(j, i); });
}

/// v = value everywhere.
template <TeamLayout layout, class Member, class Mem>
KOKKOS_INLINE_FUNCTION void team_fill(const Member& team, const NodeFieldDouble<Mem>& v, double value) {
  team_for_each_node<layout>(team, int(v.extent(0)), int(v.extent(1)), [&](int j, int i) { v(j, i) = value; });
}

/// to = from.
template <TeamLayout layout, class Member, class Mem>
KOKKOS_INLINE_FUNCTION void team_copy(const Member& team, const NodeFieldDouble<Mem>& from,
                                      const NodeFieldDouble<Mem>& to) {
  team_for_each_node<layout>(team, int(to.extent(0)), int(to.extent(1)), [&](int j, int i) { to(j, i) = from(j, i); });
}

/// v = 0 at the fixed nodes of op (zero_fixed_nodes).
template <TeamLayout layout, class Member, class Mem>
KOKKOS_INLINE_FUNCTION void team_zero_fixed_nodes(const Member& team, const StencilOperator<Mem>& op,
                                                  const NodeFieldDouble<Mem>& v) {
  if (!op.has_fixed_nodes()) return;
  team_for_each_node<layout>(team, op.ny, op.nx, [&](int j, int i) {
    if (op.fixed(j, i) != 0) v(j, i) = 0.0;
  });
}

/// Σ_n a_n b_n in node_dot's order (deterministic_sum's blocks, then the blocks in order),
/// the same value in every thread. `block_sums` holds at least one entry per block.
template <class Member, class Mem>
KOKKOS_INLINE_FUNCTION double team_node_dot(const Member& team, const NodeFieldDouble<Mem>& a,
                                            const NodeFieldDouble<Mem>& b,
                                            const Kokkos::View<double*, Mem>& block_sums) {
  const std::size_t nx = a.extent(1), n = a.extent(0) * nx;
  const std::size_t blocks = reduction_block_count(n);
  Kokkos::parallel_for(Kokkos::TeamThreadRange(team, blocks), [&](const std::size_t block) {
    double sum{};
    fold_block(
        block, n, [&](const std::size_t k, double& acc) { acc += a(k / nx, k % nx) * b(k / nx, k % nx); }, sum);
    block_sums(block) = sum;
  });
  team.team_barrier();
  double total{};
  for (std::size_t block = 0; block < blocks; ++block) total += block_sums(block);
  team.team_barrier();  // before anyone overwrites the block sums
  return total;
}

}  // namespace grt
