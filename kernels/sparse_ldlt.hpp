#pragma once
// Solving with a sparse factorisation P A Pᵀ = L D Lᵀ (L unit lower triangular, stored by
// columns without its diagonal) in device code: multigrid's coarsest level inside a kernel
// (solver/pressure/cg_in_team.hpp). The factorisation itself is Eigen's SimplicialLDLT on the
// host (solver/pressure/coarsest_level_solver.hpp), and solve() repeats its solve operation
// for operation (permute, column-oriented forward substitution skipping zeros, multiply by
// the reciprocal diagonal, row-oriented back substitution, permute back), so the result is
// the host solve's bit for bit. Sequential: the coarsest level is small (≤ 1024 nodes).

#include <Kokkos_Core.hpp>

namespace grt {

template <class Mem>
struct SparseLdltFactor {
  int n = 0;
  Kokkos::View<int*, Mem> column_starts;        ///< n + 1: column c of L is [starts(c), starts(c+1))
  Kokkos::View<int*, Mem> rows;                 ///< row of each stored entry, ascending within a column
  Kokkos::View<double*, Mem> values;            ///< each stored entry of L
  Kokkos::View<double*, Mem> inverse_diagonal;  ///< 1 / D
  Kokkos::View<int*, Mem> permutation;          ///< (P b)(permutation(k)) = b(k)
  Kokkos::View<int*, Mem> inverse_permutation;  ///< x(inverse_permutation(k)) = y(k)
  Kokkos::View<double*, Mem> work;              ///< n

  /// x = A⁻¹ b for arrays of n entries (x may not alias b). One thread.
  KOKKOS_INLINE_FUNCTION void solve(const double* b, double* x) const {
    for (int k = 0; k < n; ++k) work(permutation(k)) = b[k];
    for (int c = 0; c < n; ++c) {
      const double y = work(c);
      if (y == 0.0) continue;
      for (int e = first_below(c); e < column_starts(c + 1); ++e) work(rows(e)) -= y * values(e);
    }
    for (int k = 0; k < n; ++k) work(k) = inverse_diagonal(k) * work(k);
    for (int c = n - 1; c >= 0; --c) {
      double y = work(c);
      for (int e = first_below(c); e < column_starts(c + 1); ++e) y -= values(e) * work(rows(e));
      work(c) = y;
    }
    for (int k = 0; k < n; ++k) x[inverse_permutation(k)] = work(k);
  }

 private:
  /// The first stored entry of column c strictly below the diagonal.
  KOKKOS_INLINE_FUNCTION int first_below(int c) const {
    int e = column_starts(c);
    while (e < column_starts(c + 1) && rows(e) <= c) ++e;
    return e;
  }
};

}  // namespace grt
