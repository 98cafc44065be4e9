#pragma once
// The node grid of the gas: nodes at (i·dx, j·dy), i = 0..nx-1, j = 0..ny-1, covering the cell
// [0,W]×[0,H] exactly, nodes on the walls. Each node owns a control volume (finite volumes
// around nodes): dx·dy inside, halved on a wall, quartered in a corner, so the control volumes
// tile the cell and sum to W·H.
//
// Node fields are rank-2 Views indexed (j, i) — row (y) first — with LayoutRight on every
// backend, so a horizontal line of nodes is contiguous (the analysis transforms those lines).

#include <Kokkos_Core.hpp>

#include "kernels/types/precision.hpp"

namespace grt {

template <class MemorySpace>
using NodeField = Kokkos::View<Real**, Kokkos::LayoutRight, MemorySpace>;

template <class MemorySpace>
using NodeFieldDouble = Kokkos::View<double**, Kokkos::LayoutRight, MemorySpace>;

struct NodeGrid {
  int nx = 0;         ///< nodes along x
  int ny = 0;         ///< nodes along y
  double dx_m = 0.0;  ///< node spacing along x
  double dy_m = 0.0;  ///< node spacing along y

  /// The grid for a W×H cell with spacing as close to `spacing_m` as fits a whole number of
  /// intervals, never finer: n_intervals = floor(L / spacing) (at least 1). The paper's cell,
  /// 56 mm × 86 mm at 0.35 mm, gives 161 × 246 nodes.
  static NodeGrid for_cell(double width_m, double height_m, double spacing_m) {
    NodeGrid g;
    const int ix = intervals(width_m, spacing_m), iy = intervals(height_m, spacing_m);
    g.nx = ix + 1;
    g.ny = iy + 1;
    g.dx_m = width_m / ix;
    g.dy_m = height_m / iy;
    return g;
  }

  KOKKOS_INLINE_FUNCTION double width_m() const { return dx_m * (nx - 1); }
  KOKKOS_INLINE_FUNCTION double height_m() const { return dy_m * (ny - 1); }
  KOKKOS_INLINE_FUNCTION double x_m(int i) const { return dx_m * i; }
  KOKKOS_INLINE_FUNCTION double y_m(int j) const { return dy_m * j; }
  KOKKOS_INLINE_FUNCTION long node_count() const { return long(nx) * long(ny); }

  /// Area of node (i, j)'s control volume (m²).
  KOKKOS_INLINE_FUNCTION double control_area_m2(int i, int j) const {
    const double fx = (i == 0 || i == nx - 1) ? 0.5 : 1.0;
    const double fy = (j == 0 || j == ny - 1) ? 0.5 : 1.0;
    return fx * dx_m * fy * dy_m;
  }

 private:
  static int intervals(double length_m, double spacing_m) {
    const int n = int(length_m / spacing_m * (1.0 + 1e-12));
    return n < 1 ? 1 : n;
  }
};

}  // namespace grt
