#pragma once
// Multigrid (pressure_multigrid.hpp) run by the threads of one team inside a kernel: the
// setup's transfers and Galerkin operators level by level (MultigridSetupInTeam), and the
// preconditioning cycle (MultigridInTeam), whose coarsest level is solved with the
// factorisation copied to the device (kernels/sparse_ldlt.hpp). The same updates in the same
// order as the launches, so the same bits.

#include <Kokkos_Core.hpp>

#include "kernels/sparse_ldlt.hpp"
#include "kernels/stencil_team.hpp"

namespace grt {

template <class Mem>
struct MultigridInTeam {
  using Field = NodeFieldDouble<Mem>;
  /// Eight levels coarsen 4⁷-fold: 1.6e7 fine nodes over a coarsest level of 1024.
  static constexpr int max_levels = 8;
  struct Level {
    StencilOperator<Mem> op;
    Field b, x, r;                    ///< b and x unused on the fine level (the cycle's r and z)
    OperatorTransfer<Mem> to_coarse;  ///< to the next level (none on the coarsest)
  };
  Level levels[max_levels];
  int level_count = 0;
  int pre_sweeps = 0, post_sweeps = 0, coarse_sweeps = 0;
  SparseLdltFactor<Mem> coarsest;

  /// z = B r, B the symmetric V-cycle from zero (Multigrid::precondition with cycle_index 1).
  template <TeamLayout layout, class Member>
  KOKKOS_INLINE_FUNCTION void precondition(const Member& team, const Field& r, const Field& z) const {
    team_fill<layout>(team, z, 0.0);
    for (int l = 0; l + 1 < level_count; ++l) {
      const Level &here = levels[l], &below = levels[l + 1];
      const Field &b = l == 0 ? r : here.b, &x = l == 0 ? z : here.x;
      team_gauss_seidel_sweeps<layout>(team, here.op, b, x, l == 0 ? pre_sweeps : coarse_sweeps, false);
      team_residual<layout>(team, here.op, b, x, here.r);
      team_restrict<layout>(team, here.to_coarse, below.op, here.r, below.b);
      team_fill<layout>(team, below.x, 0.0);
    }
    const int bottom = level_count - 1;
    const Field &b_bottom = bottom == 0 ? r : levels[bottom].b, &x_bottom = bottom == 0 ? z : levels[bottom].x;
    Kokkos::single(Kokkos::PerTeam(team), [&]() { coarsest.solve(b_bottom.data(), x_bottom.data()); });
    team.team_barrier();
    for (int l = level_count - 2; l >= 0; --l) {
      const Level &here = levels[l], &below = levels[l + 1];
      const Field &b = l == 0 ? r : here.b, &x = l == 0 ? z : here.x;
      team_prolongate_add<layout>(team, here.to_coarse, below.x, x);
      team_gauss_seidel_sweeps<layout>(team, here.op, b, x, l == 0 ? post_sweeps : coarse_sweeps, true);
    }
  }
};

/// Multigrid::setup's kernels for every level in one team: the transfer to the next level,
/// then the next level's Galerkin operator, level after level.
template <class Mem, TeamLayout layout>
struct MultigridSetupInTeam {
  static constexpr int max_levels = MultigridInTeam<Mem>::max_levels;
  using Transfer = OperatorTransfer<Mem>;
  int level_count = 0;
  /// Per level l ≥ 1, from level l − 1.
  stencil_detail::TransferLineWeights<Mem> lines[max_levels];
  stencil_detail::TransferParentWeights<Mem> parents[max_levels];
  stencil_detail::CoarseStorage<Transfer, Mem> storage[max_levels];
  stencil_detail::CoarseCell<Transfer, Mem> cells[max_levels];
  stencil_detail::CoarseCouplings<Mem> couplings[max_levels];

  template <class Member>
  KOKKOS_INLINE_FUNCTION void operator()(const Member& team) const {
    for (int l = 1; l < level_count; ++l) {
      const int ny = lines[l].transfer.ay.fine_n, nx = lines[l].transfer.ax.fine_n;
      const int nyc = lines[l].transfer.ay.coarse_n, nxc = lines[l].transfer.ax.coarse_n;
      team_for_each_node<layout>(team, ny, nx, lines[l]);
      team_for_each_node<layout>(team, ny, nx, parents[l]);
      team_for_each_node<layout>(team, nyc, nxc, storage[l]);
      team_for_each_node<layout>(team, nyc - 1, nxc - 1, [&](int J, int I) { cells[l](J + 1, I + 1); });
      team_for_each_node<layout>(team, nyc + 1, nxc + 1, couplings[l]);
    }
  }
};

}  // namespace grt
