#pragma once
// The multigrid's coarsest level, solved exactly by a sparse Cholesky factorisation (Eigen's
// SimplicialLDLT) on the host. Host-only: this header sees no Kokkos, and its source is
// compiled in a target that nvcc never compiles (Eigen's CUDA headers misbehave under nvcc).

#include <cstdint>
#include <memory>
#include <vector>

namespace grt {

class CoarsestLevelSolver {
 public:
  CoarsestLevelSolver();
  ~CoarsestLevelSolver();
  CoarsestLevelSolver(CoarsestLevelSolver&&) noexcept;
  CoarsestLevelSolver& operator=(CoarsestLevelSolver&&) noexcept;

  /// The row-major host arrays of a StencilOperator (kernels/stencil.hpp): storage (ny, nx),
  /// face_x (ny, nx+1), face_y (ny+1, nx), rising and falling (ny+1, nx+1) or null for five
  /// points, fixed (ny, nx) or null when no node is fixed. Valid while factorise() runs.
  struct HostOperator {
    int nx = 0, ny = 0;
    const double *storage = nullptr, *face_x = nullptr, *face_y = nullptr;
    const double *rising = nullptr, *falling = nullptr;
    const std::uint8_t* fixed = nullptr;
  };
  /// Factorises the operator with its fixed nodes eliminated (a fixed row is its storage
  /// alone, a coupling to a fixed node goes onto the diagonal), which is the symmetric matrix
  /// the masked operator is on vectors vanishing at fixed nodes. Returns false if it is not
  /// symmetric positive definite.
  bool factorise(const HostOperator& op);
  /// x = A⁻¹ b (host arrays of nx·ny entries, row by row).
  void solve(const double* b, double* x) const;

  /// The factorisation P A Pᵀ = L D Lᵀ as plain arrays, for solving it in device code
  /// (kernels/sparse_ldlt.hpp, which holds the meaning of each array and repeats solve()).
  struct Factor {
    int n = 0;
    std::vector<int> column_starts, rows, permutation, inverse_permutation;
    std::vector<double> values, inverse_diagonal;
  };
  /// The last factorisation's arrays.
  Factor factor() const;

 private:
  struct Factorisation;
  std::unique_ptr<Factorisation> factorisation_;
};

}  // namespace grt
