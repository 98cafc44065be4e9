#pragma once
// The closing speed that bounds an adaptive step: the fastest rate at which two grains that may
// meet within the step approach each other, or a grain a wall. What contact detection needs of
// a step is that no pair outside the alert distance closes it; how fast the grains move does
// not matter when they move together (a finger or a packing falling as one, a grain flying
// alone).
//
// From the cell bins (cells of at least d_max + alert on each side): the box of each cell's
// grain velocities; two grains in cells at most `closing_reach_cells` apart along each axis close
// at most at the largest difference between the corners of their cells' boxes; a grain in the
// first `closing_reach_cells` columns or rows along a wall closes on it at most at its box's
// velocity towards it. Grains farther apart are more than far_gap_m(grid, d_max) from each other
// and from the walls, which the step's caller bounds with the fastest grain (TimeStepControl).
//
// Gather-only (a cell reads its own grains, then its neighbours' boxes) and deterministic: a max
// is exact in any order.

#include <Kokkos_Core.hpp>

#include "kernels/cell_binning.hpp"
#include "kernels/grains.hpp"
#include "kernels/kokkos_compat.hpp"

namespace grt {

/// Cells along each axis within which pairs are bounded by their velocity boxes.
inline constexpr int closing_reach_cells = 2;

/// The smallest gap between two grains whose cells are more than closing_reach_cells apart along an
/// axis, and between a wall and a grain beyond that many cells from it (m).
inline double far_gap_m(const CellGrid& grid, double max_diameter_m) {
  return closing_reach_cells * min_of(grid.cell_dx_m, grid.cell_dy_m) - max_diameter_m;
}

/// The velocity box of each cell: (min vx, max vx, min vy, max vy), m/s; empty cells unread.
template <class MemorySpace>
using VelocityBoxes = Kokkos::View<double* [4], MemorySpace>;

/// The largest closing speed of two grains within reach of each other, or of a grain and a wall
/// (m/s; 0 without grains). `bins` must hold the grains at the positions the velocities go with.
template <class ExecSpace>
double max_closing_speed_mps(const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                             const CellBins<typename ExecSpace::memory_space>& bins,
                             VelocityBoxes<typename ExecSpace::memory_space>& boxes) {
  using Policy = Kokkos::RangePolicy<ExecSpace>;
  const CellGrid grid = bins.grid;
  const int cells = grid.cell_count();
  if (int(boxes.extent(0)) != cells) boxes = VelocityBoxes<typename ExecSpace::memory_space>("velocity_boxes", cells);
  const auto offset = bins.offset;
  const auto grain = bins.sorted_grain;
  const auto box = boxes;
  Kokkos::parallel_for(
      "grt::closing_speed::boxes", Policy(0, cells), KOKKOS_LAMBDA(const int c) {
        double lo_x = 0.0, hi_x = 0.0, lo_y = 0.0, hi_y = 0.0;
        for (int k = offset(c); k < offset(c + 1); ++k) {
          const double vx = velocity_mps(grain(k), 0), vy = velocity_mps(grain(k), 1);
          const bool first = k == offset(c);
          lo_x = first ? vx : min_of(lo_x, vx), hi_x = first ? vx : max_of(hi_x, vx);
          lo_y = first ? vy : min_of(lo_y, vy), hi_y = first ? vy : max_of(hi_y, vy);
        }
        box(c, 0) = lo_x, box(c, 1) = hi_x, box(c, 2) = lo_y, box(c, 3) = hi_y;
      });
  double largest2 = 0.0;
  Kokkos::parallel_reduce(
      "grt::closing_speed::largest", Policy(0, cells),
      KOKKOS_LAMBDA(const int c, double& m2) {
        if (offset(c + 1) == offset(c)) return;
        const int cx = c % grid.nx, cy = c / grid.nx;
        // Towards a wall within reach: the component of the fastest approach, alone.
        double wall = 0.0;
        if (cx < closing_reach_cells) wall = max_of(wall, -box(c, 0));
        if (cx >= grid.nx - closing_reach_cells) wall = max_of(wall, box(c, 1));
        if (cy < closing_reach_cells) wall = max_of(wall, -box(c, 2));
        if (cy >= grid.ny - closing_reach_cells) wall = max_of(wall, box(c, 3));
        m2 = max_of(m2, wall * wall);
        // Pairs with the cells after this one in the window (each pair of cells once).
        for (int dy = 0; dy <= closing_reach_cells; ++dy)
          for (int dx = -closing_reach_cells; dx <= closing_reach_cells; ++dx) {
            const int column = cx + dx, row = cy + dy;
            if ((dy == 0 && dx < 0) || column < 0 || column >= grid.nx || row >= grid.ny) continue;
            const int n = row * grid.nx + column;
            if (offset(n + 1) == offset(n)) continue;
            const double ex = max_of(box(c, 1) - box(n, 0), box(n, 1) - box(c, 0));
            const double ey = max_of(box(c, 3) - box(n, 2), box(n, 3) - box(c, 2));
            m2 = max_of(m2, ex * ex + ey * ey);
          }
      },
      Kokkos::Max<double>(largest2));
  return largest2 > 0.0 ? math::sqrt(largest2) : 0.0;
}

}  // namespace grt
