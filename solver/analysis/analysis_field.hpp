#pragma once
// A node field on the host, as the analysis reads it: the simulation copies ρ off the device
// into one, and `grt-kokkos analyze` fills one per frame from /fields/solid_fraction. Same
// layout as the device NodeField (kernels/node_grid.hpp): ny rows × nx columns, row-major,
// row j at height y_j = j·dy, column i at x_i = i·dx, nodes on the walls.

#include <cstddef>
#include <vector>

namespace grt {

struct AnalysisField {
  int nx = 0;                  ///< nodes along x (columns)
  int ny = 0;                  ///< nodes along y (rows)
  double dx_m = 0.0;           ///< node spacing along x
  double dy_m = 0.0;           ///< node spacing along y
  std::vector<double> values;  ///< values[j·nx + i] at (x_i, y_j)

  double at(int j, int i) const { return values[std::size_t(j) * std::size_t(nx) + std::size_t(i)]; }
  /// The horizontal line of nodes at height y_j: nx contiguous values.
  const double* row(int j) const { return values.data() + std::size_t(j) * std::size_t(nx); }
  double y_m(int j) const { return dy_m * j; }
  /// Height of the top row, (ny − 1)·dy: the cell height H.
  double height_m() const { return dy_m * (ny - 1); }

  /// Throws std::invalid_argument unless nx ≥ 2, ny ≥ 1, the spacings are positive and finite,
  /// values holds nx·ny entries and all of them are finite.
  void validate() const;
};

}  // namespace grt
