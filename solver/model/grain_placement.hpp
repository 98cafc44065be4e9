#pragma once
// The loose start of an initial packing: grains on a jittered triangular lattice hanging from
// the top wall, row by row downwards, before they are settled against the top wall under
// reversed gravity (solver/initial_packing). Host-side and seeded: the same seed gives the
// same grains on every machine.

#include <cstdint>
#include <random>
#include <vector>

#include "kernels/types/precision.hpp"

namespace grt {

struct PlacedGrains {
  std::vector<double> x_m, y_m, diameter_m;
};

struct PlacementRequest {
  double width_m = 0.0, height_m = 0.0;
  long count = 0;
  double mean_diameter_m = 0.0;
  double polydispersity = 0.0;  ///< diameters uniform in mean·[1 − p, 1 + p]
  double spacing_factor = 1.1;  ///< lattice spacing over the largest diameter (> 1: no overlaps)
};

/// Draws the diameters, then fills lattice rows from the top wall down. Each grain is jittered
/// inside its lattice site by at most half the free space, so no two grains overlap and none
/// touches a wall. Throws std::invalid_argument if the grains do not fit in the cell.
PlacedGrains place_grains_on_lattice(const PlacementRequest& request, std::mt19937_64& rng);

/// The grains of row-major host arrays (position N×2, diameter N), e.g. of a snapshot or a
/// checkpoint.
PlacedGrains placed_grains(const std::vector<Real>& position_m, const std::vector<Real>& diameter_m);

/// The inverse of placed_grains: row-major position (N×2) and diameter (N) arrays.
struct GrainRows {
  std::vector<Real> position_m, diameter_m;
};
GrainRows grain_rows(const PlacedGrains& grains);

/// Lattice rows that `count` grains of largest diameter `max_d` need in a cell `width_m` wide.
long lattice_rows_needed(long count, double width_m, double max_diameter_m, double spacing_factor);

}  // namespace grt
