#pragma once
// Cell binning: grains into a uniform grid of square-ish cells over the box [0,W]×[0,H].
//
// Output is a CSR layout: offset(c) .. offset(c+1) indexes sorted_grain, which lists the grains
// of cell c in increasing grain index (stable), built by the deterministic bucket_sort.
//
// Cells are numbered row by row: c = cy·nx + cx. A grain outside the box is binned into the
// nearest edge cell (detecting that is the caller's job, at the edge of the step).

#include <Kokkos_Core.hpp>

#include "kernels/bucket_sort.hpp"
#include "kernels/kokkos_compat.hpp"
#include "kernels/types/precision.hpp"

namespace grt {

struct CellGrid {
  int nx = 1;
  int ny = 1;
  double cell_dx_m = 0.0;
  double cell_dy_m = 0.0;

  /// The coarsest grid over a W×H box whose cells are at least `min_cell_m` on each side (so
  /// neighbours within min_cell_m of a grain are always in the 3×3 block around its cell).
  static CellGrid for_box(double width_m, double height_m, double min_cell_m) {
    CellGrid g;
    g.nx = count(width_m, min_cell_m);
    g.ny = count(height_m, min_cell_m);
    g.cell_dx_m = width_m / g.nx;
    g.cell_dy_m = height_m / g.ny;
    return g;
  }

  /// Exactly nx × ny cells of cell_dx × cell_dy from the origin, e.g. the cells between the nodes
  /// of a node grid (see cells_between_nodes in particle_to_grid.hpp).
  static CellGrid with_cells(int nx, int ny, double cell_dx_m, double cell_dy_m) {
    CellGrid g;
    g.nx = nx;
    g.ny = ny;
    g.cell_dx_m = cell_dx_m;
    g.cell_dy_m = cell_dy_m;
    return g;
  }

  KOKKOS_INLINE_FUNCTION int cell_count() const { return nx * ny; }
  KOKKOS_INLINE_FUNCTION int column_of(double x_m) const {
    return clamp_to(int(math::floor(x_m / cell_dx_m)), 0, nx - 1);
  }
  KOKKOS_INLINE_FUNCTION int row_of(double y_m) const { return clamp_to(int(math::floor(y_m / cell_dy_m)), 0, ny - 1); }
  KOKKOS_INLINE_FUNCTION int cell_of(double x_m, double y_m) const { return row_of(y_m) * nx + column_of(x_m); }

 private:
  static int count(double length_m, double min_cell_m) {
    const int n = int(length_m / min_cell_m);
    return n < 1 ? 1 : n;
  }
};

template <class MemorySpace>
struct CellBins {
  using IndexView = Kokkos::View<int*, MemorySpace>;
  CellGrid grid;
  IndexView cell_of_grain;  ///< [N] cell of each grain
  IndexView offset;         ///< [cells + 1] CSR offsets into sorted_grain
  IndexView sorted_grain;   ///< [N] grain indices, by cell, increasing within a cell

  KOKKOS_INLINE_FUNCTION int count(int cell) const { return offset(cell + 1) - offset(cell); }
};

/// Bins `positions` (N×2, metres) into `grid`. Reuses the Views of `bins` when their sizes fit.
template <class ExecSpace, class Positions>
void bin_grains(const Positions& positions, const CellGrid& grid, CellBins<typename ExecSpace::memory_space>& bins) {
  using Policy = Kokkos::RangePolicy<ExecSpace>;
  const int n = int(positions.extent(0));
  const int cells = grid.cell_count();
  if (int(bins.cell_of_grain.extent(0)) != n) {
    bins.cell_of_grain = decltype(bins.cell_of_grain)("cell_of_grain", n);
    bins.sorted_grain = decltype(bins.sorted_grain)("sorted_grain", n);
  }
  if (int(bins.offset.extent(0)) != cells + 1) bins.offset = decltype(bins.offset)("cell_offset", cells + 1);
  bins.grid = grid;

  auto cell_of_grain = bins.cell_of_grain;
  Kokkos::parallel_for(
      "grt::bin_grains::assign", Policy(0, n),
      KOKKOS_LAMBDA(const int i) { cell_of_grain(i) = grid.cell_of(positions(i, 0), positions(i, 1)); });
  bucket_sort<ExecSpace>(cell_of_grain, n, bins.offset, bins.sorted_grain);
}

/// Permutation that puts grains in cell order: new grain k is old grain permutation(k).
/// Apply it with permute_rows to every per-grain View, then rebin.
template <class ExecSpace, class View>
View permute_rows(const View& source, const Kokkos::View<int*, typename ExecSpace::memory_space>& permutation) {
  View result(Kokkos::view_alloc(source.label(), Kokkos::WithoutInitializing), source.layout());
  const int n = int(permutation.extent(0));
  if constexpr (View::rank == 1) {
    Kokkos::parallel_for(
        "grt::permute_rows", Kokkos::RangePolicy<ExecSpace>(0, n),
        KOKKOS_LAMBDA(const int k) { result(k) = source(permutation(k)); });
  } else {
    Kokkos::parallel_for(
        "grt::permute_rows", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int k) {
          for (int d = 0; d < int(source.extent(1)); ++d) result(k, d) = source(permutation(k), d);
        });
  }
  return result;
}

}  // namespace grt
