#pragma once
// Particle → grid smoothing (DESIGN.md §1): the node solid fraction ρ and the grain velocity
// field u from the grains, by bilinear (cloud-in-cell) weights.
//
// The cells here are those of the node grid: cell (cx, cy) is the rectangle between nodes
// (cx, cy) and (cx+1, cy+1). A grain gives each corner of its cell a bilinear weight w_in; the
// four weights sum to 1, so every grain's volume lands on the nodes in full (exact mass).
//
// Nodes gather, grains do not scatter: node (i, j) visits its (up to) four neighbouring cells
// in a fixed order and the grains of each cell in the bins' sorted order, so every sum has a
// fixed order at any thread count, with no atomics. Every grain is visited once per corner of
// its cell; weights are recomputed then rather than stored.

#include <Kokkos_Core.hpp>

#include "kernels/cell_binning.hpp"
#include "kernels/grains.hpp"
#include "kernels/kokkos_compat.hpp"
#include "kernels/node_grid.hpp"
#include "kernels/types/precision.hpp"
#include "kernels/types/solid_fraction_conversion.hpp"

namespace grt {

/// The (nx-1) × (ny-1) cells between the nodes of `grid`, of exactly dx × dy. Bin the grains with
/// these cells for smoothing.
inline CellGrid cells_between_nodes(const NodeGrid& grid) {
  return CellGrid::with_cells(grid.nx - 1, grid.ny - 1, grid.dx_m, grid.dy_m);
}

/// Where a point lies among the cells, and its bilinear weights to the cell's corners.
struct BilinearWeights {
  int column = 0;  ///< the cell: its lower-left node is (column, row)
  int row = 0;
  double fraction_x = 0;  ///< offset inside the cell along x, in cell widths, in [0, 1]
  double fraction_y = 0;

  /// Weight of corner node (column + a, row + b), a, b ∈ {0, 1}; the four weights sum to 1.
  KOKKOS_INLINE_FUNCTION double weight(int a, int b) const {
    return (a ? fraction_x : 1.0 - fraction_x) * (b ? fraction_y : 1.0 - fraction_y);
  }
};

/// The cloud-in-cell weights of a point (x, y) (metres) in cell (column, row) of `cells`: the one
/// function behind both directions of the grain–grid coupling. The fractions are clamped to
/// [0, 1], so a point on (or beyond) a wall, in its edge cell, weighs on the wall nodes only.
/// Inside the box, with the cell CellGrid assigns, x/dx − column is exact (Sterbenz), so a grain
/// gets bit-identical weights in both directions and the clamp only acts on walls and beyond.
KOKKOS_INLINE_FUNCTION BilinearWeights bilinear_weights_in_cell(const CellGrid& cells, int column, int row, double x_m,
                                                                double y_m) {
  BilinearWeights w;
  w.column = column;
  w.row = row;
  w.fraction_x = clamp_to(x_m / cells.cell_dx_m - column, 0.0, 1.0);
  w.fraction_y = clamp_to(y_m / cells.cell_dy_m - row, 0.0, 1.0);
  return w;
}

/// The weights of (x, y) in the cell bin_grains assigns it (CellGrid::column_of/row_of), so a
/// grain's weights always belong to the cell it is binned in. A point on an inner cell edge has
/// weight 0 on the far side, so it does not matter which of the two cells it is in; a grain on
/// x = W is in the last column of cells and gives all its x-weight to the last column of nodes.
KOKKOS_INLINE_FUNCTION BilinearWeights bilinear_weights(const CellGrid& cells, double x_m, double y_m) {
  return bilinear_weights_in_cell(cells, cells.column_of(x_m), cells.row_of(y_m), x_m, y_m);
}

/// The grain fields on the nodes, indexed (j, i) like every NodeField.
template <class MemorySpace>
struct SmoothedGrainFields {
  NodeField<MemorySpace> solid_fraction;  ///< ρ_n (dimensionless)
  NodeField<MemorySpace> velocity_x_mps;  ///< u_n, volume-weighted mean grain velocity; 0 where empty
  NodeField<MemorySpace> velocity_y_mps;

  SmoothedGrainFields() = default;
  explicit SmoothedGrainFields(const NodeGrid& grid)
      : solid_fraction("solid_fraction", grid.ny, grid.nx),
        velocity_x_mps("grain_velocity_x", grid.ny, grid.nx),
        velocity_y_mps("grain_velocity_y", grid.ny, grid.nx) {}
};

/// Smooths `grains` onto the nodes of `grid`: solid fraction (by `conversion`) and grain velocity
/// field u_n = Σ_i w_in V_i v_i / Σ_i w_in V_i (0 where no grain weighs on the node).
///
/// `bins` must come from bin_grains over cells_between_nodes(grid) for the current positions.
/// `mean_diameter_m` is d̄, the layer thickness of the monolayer conversion: the scene's mean grain
/// diameter (its nominal d), the same value for every step so that Σ_n ρ_n A_n d̄ = Σ_i V_i holds
/// exactly; `area` ignores it. Results are written into `fields`, which must have grid.ny × grid.nx
/// entries. Sums are accumulated in double whatever Real is.
template <class ExecSpace>
void smooth_grains_to_nodes(const NodeGrid& grid, const Grains<typename ExecSpace::memory_space>& grains,
                            const CellBins<typename ExecSpace::memory_space>& bins, double mean_diameter_m,
                            const SmoothedGrainFields<typename ExecSpace::memory_space>& fields,
                            SolidFractionConversion conversion = SolidFractionConversion::monolayer_of_spheres) {
  const CellGrid cells = cells_between_nodes(grid);
  const bool by_area = conversion == SolidFractionConversion::area;
  const double layer_thickness_m = by_area ? 1.0 : mean_diameter_m;
  const auto position = grains.position_m;
  const auto velocity = grains.velocity_mps;
  const auto volume = grains.volume_m3;
  const auto diameter = grains.diameter_m;
  const auto offset = bins.offset;
  const auto sorted = bins.sorted_grain;
  const auto rho = fields.solid_fraction;
  const auto ux = fields.velocity_x_mps;
  const auto uy = fields.velocity_y_mps;
  const int nx = grid.nx;
  Kokkos::parallel_for(
      "grt::smooth_grains_to_nodes", Kokkos::RangePolicy<ExecSpace>(0, int(grid.node_count())),
      KOKKOS_LAMBDA(const int node) {
        const int j = node / nx, i = node - j * nx;
        double solid = 0.0, weighted_volume = 0.0, momentum_x = 0.0, momentum_y = 0.0;
        for (int cy = max_of(j - 1, 0); cy <= min_of(j, cells.ny - 1); ++cy) {
          for (int cx = max_of(i - 1, 0); cx <= min_of(i, cells.nx - 1); ++cx) {
            const int cell = cy * cells.nx + cx;
            for (int k = offset(cell); k < offset(cell + 1); ++k) {
              const int g = sorted(k);
              const double w =
                  bilinear_weights_in_cell(cells, cx, cy, position(g, 0), position(g, 1)).weight(i - cx, j - cy);
              const double wv = w * volume(g);
              weighted_volume += wv;
              momentum_x += wv * velocity(g, 0);
              momentum_y += wv * velocity(g, 1);
              solid += by_area ? w * (0.25 * pi) * diameter(g) * diameter(g) : wv;
            }
          }
        }
        rho(j, i) = Real(solid / (grid.control_area_m2(i, j) * layer_thickness_m));
        ux(j, i) = weighted_volume > 0.0 ? Real(momentum_x / weighted_volume) : Real(0);
        uy(j, i) = weighted_volume > 0.0 ? Real(momentum_y / weighted_volume) : Real(0);
      });
}

}  // namespace grt
