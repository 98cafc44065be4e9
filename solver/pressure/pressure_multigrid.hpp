#pragma once
// Geometric multigrid for the pressure operator of kernels/stencil.hpp, on grids of any size.
//
// Levels: the fine operator, then Galerkin coarse operators A_{l+1} = P_lᵀ A_l P_l (nine
// points) on the (n + 1)/2 grids of CoarseAxis, until a level has at most max_coarsest_nodes
// nodes or an axis cannot shrink. P_l is operator-dependent (flux-continuous interpolation,
// kernels/stencil_transfer.hpp): with jumps of ~10³ in the permeability, linear interpolation
// leaves the coarse correction wrong by that factor next to every packing edge. The coarsest
// level is solved exactly by a sparse Cholesky factorisation (Eigen's SimplicialLDLT) on the
// host, computed once per setup.
//
// Cycle (index γ = 1: V, γ = 2: W), on level l with right-hand side b_l:
//   ν Gauss–Seidel sweeps (red–black on the five-point fine level, four colours on the
//   nine-point coarse levels), colours in increasing order;
//   r = b_l − A_l x_l;  b_{l+1} = P_lᵀ r (zero at fixed nodes);  x_{l+1} = 0;
//   γ cycles on level l + 1;  x_l += P_l x_{l+1};
//   ν sweeps;
// with ν = pre_sweeps / post_sweeps on the fine level and coarse_sweeps below it. Coarse
// levels get more sweeps because they are cheap (a quarter of the nodes per level) and their
// Galerkin operators smooth less well: on the paper cell 4× finer (641 × 983, six levels),
// V(2,2) with two sweeps everywhere reduces the residual by only 0.23 per cycle, with four on
// the coarse levels by 0.16, with an exact solve below the second level by 0.10.
// As a stationary solver (cycle) the post-sweeps keep the colour order: reversing it would
// repeat the last colour of one cycle at the start of the next, which does nothing, and
// measured V(1,1) then converges like V(1,0). As a preconditioner (precondition) the
// post-sweeps reverse the order, which makes the cycle symmetric positive definite (the
// post-smoother is the adjoint of the pre-smoother, restriction the transpose of
// prolongation, coarse operators Galerkin), as conjugate gradients requires.

#include <Kokkos_Core.hpp>

#include <memory>
#include <optional>
#include <vector>

#include "kernels/stencil.hpp"
#include "kernels/stencil_transfer.hpp"
#include "solver/pressure/coarsest_level_solver.hpp"
#include "solver/pressure/multigrid_in_team.hpp"

namespace grt {

struct MultigridSettings {
  int pre_sweeps = 2;              ///< Gauss–Seidel sweeps on the fine level before the coarse-grid correction
  int post_sweeps = 2;             ///< and after it
  int coarse_sweeps = 4;           ///< sweeps before and after on every coarser level (cheap there)
  int cycle_index = 1;             ///< coarse-level cycles per cycle: 1 = V-cycle, 2 = W-cycle
  long max_coarsest_nodes = 1024;  ///< coarsen until a level has at most this many nodes
};

template <class ExecSpace>
class Multigrid {
 public:
  using Mem = typename ExecSpace::memory_space;
  using Field = NodeFieldDouble<Mem>;

  explicit Multigrid(MultigridSettings settings = {});

  /// Builds the coarse levels of `fine` and factorises the coarsest one, reusing storage when
  /// the sizes are those of the previous setup: with a launch per kernel and level, or all
  /// levels in one team of `one_team_layout` (multigrid_in_team.hpp; the same bits). Returns
  /// false if the coarsest operator is not symmetric positive definite (then cycle() must not
  /// be called).
  bool setup(const StencilOperator<Mem>& fine, std::optional<TeamLayout> one_team_layout = std::nullopt);

  /// One cycle improving x towards A⁻¹ b on the fine level (x is updated in place).
  void cycle(const Field& b, const Field& x);
  /// z = B r with B the symmetric cycle from zero: the preconditioner of MG-CG.
  void precondition(const Field& r, const Field& z);

  /// The hierarchy of the last successful setup for preconditioning inside a kernel, with the
  /// coarsest factorisation copied to the device; none for W-cycles or beyond
  /// MultigridInTeam::max_levels levels.
  std::optional<MultigridInTeam<Mem>> in_team();

  int level_count() const { return int(levels_.size()); }
  const StencilOperator<Mem>& level_operator(int level) const { return levels_[level].op; }
  const MultigridSettings& settings() const { return settings_; }

 private:
  struct Level {
    StencilOperator<Mem> op;
    Field b, x, r;
    OperatorTransfer<Mem> to_coarse;                   ///< transfer to the next level (none on the coarsest)
    stencil_detail::CoarseCellSums<Mem> coarse_cells;  ///< scratch of the next level's Galerkin product
  };
  template <TeamLayout layout>
  void coarsen_in_one_team();
  void cycle_on(int level);
  void solve_coarsest();

  MultigridSettings settings_;
  bool symmetric_ = false;  // reverse the colour order of the post-sweeps (precondition)
  std::vector<Level> levels_;
  CoarsestLevelSolver coarsest_;
  typename Field::HostMirror coarsest_b_, coarsest_x_;
  SparseLdltFactor<Mem> device_factor_;
};

}  // namespace grt
