#pragma once
// Geometric multigrid for the pressure operator of kernels/stencil.hpp, on grids of any size.
//
// Levels: the fine operator, then coefficient-averaged coarse operators (coarsen_operator:
// series/parallel face conductances, lumped Galerkin storage) on the n/2 + 1 grids of
// CoarseAxis, until a level has at most max_coarsest_nodes nodes or an axis cannot shrink.
// The coarsest level is solved exactly by a sparse Cholesky (Eigen's SimplicialLDLT) on the
// host, factorised once per setup.
//
// Cycle (index γ = 1: V, γ = 2: W), on level l with right-hand side b_l:
//   pre_sweeps red–black Gauss–Seidel sweeps (red first);
//   r = b_l − A_l x_l;  b_{l+1} = Pᵀ r (zero at fixed nodes);  x_{l+1} = 0;
//   γ cycles on level l + 1;  x_l += P x_{l+1};
//   post_sweeps sweeps in the reverse colour order (black first).
// With pre_sweeps = post_sweeps the cycle is a symmetric positive definite preconditioner
// (the post-smoother is the adjoint of the pre-smoother, restriction the transpose of
// prolongation), as multigrid-preconditioned CG requires.

#include <Kokkos_Core.hpp>

#include <memory>
#include <vector>

#include "kernels/stencil.hpp"

namespace grt {

struct MultigridSettings {
  int pre_sweeps = 2;              ///< red–black GS sweeps before the coarse-grid correction
  int post_sweeps = 2;             ///< and after it
  int cycle_index = 1;             ///< coarse-level cycles per cycle: 1 = V-cycle, 2 = W-cycle
  long max_coarsest_nodes = 1024;  ///< coarsen until a level has at most this many nodes
};

/// The coarsest level's exact solver: a sparse Cholesky factorisation on the host.
class CoarsestLevelSolver {
 public:
  CoarsestLevelSolver();
  ~CoarsestLevelSolver();
  /// Factorises the operator given by host arrays in the layout of StencilOperator.
  /// Returns false if it is not symmetric positive definite.
  bool factorise(int nx, int ny, const double* storage, const double* face_x, const double* face_y);
  /// x = A⁻¹ b (host arrays of nx·ny entries, row by row).
  void solve(const double* b, double* x) const;

 private:
  struct Factorisation;
  std::unique_ptr<Factorisation> factorisation_;
};

template <class ExecSpace>
class Multigrid {
 public:
  using Mem = typename ExecSpace::memory_space;
  using Field = NodeFieldDouble<Mem>;

  explicit Multigrid(MultigridSettings settings = {});

  /// Builds the coarse levels of `fine` and factorises the coarsest one, reusing storage when
  /// the sizes are those of the previous setup. Returns false if the coarsest operator is not
  /// symmetric positive definite (then cycle() must not be called).
  bool setup(const StencilOperator<Mem>& fine);

  /// One cycle improving x towards A⁻¹ b on the fine level (x is updated in place).
  void cycle(const Field& b, const Field& x);

  int level_count() const { return int(levels_.size()); }
  const StencilOperator<Mem>& level_operator(int level) const { return levels_[level].op; }
  const MultigridSettings& settings() const { return settings_; }

 private:
  struct Level {
    StencilOperator<Mem> op;
    Field b, x, r;
  };
  void cycle_on(int level);
  void solve_coarsest();

  MultigridSettings settings_;
  std::vector<Level> levels_;
  CoarsestLevelSolver coarsest_;
  typename Field::HostMirror coarsest_b_, coarsest_x_;
};

}  // namespace grt
