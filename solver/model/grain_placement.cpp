#include "solver/model/grain_placement.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace grt {
namespace {

struct Lattice {
  double spacing_m, row_height_m;
  long per_row;  ///< sites in a row (odd rows are shifted by half a spacing, one site fewer)
};

Lattice lattice_for(double width_m, double max_diameter_m, double spacing_factor) {
  Lattice l;
  l.spacing_m = spacing_factor * max_diameter_m;
  l.row_height_m = l.spacing_m * std::sqrt(3.0) / 2.0;
  // Sites at least half a spacing from the walls, so a jittered grain never touches one.
  l.per_row = long(std::floor((width_m - l.spacing_m) / l.spacing_m)) + 1;
  return l;
}

long sites_in_rows(const Lattice& l, long rows) {
  return rows / 2 * (2 * l.per_row - 1) + rows % 2 * l.per_row;
}

}  // namespace

long lattice_rows_needed(long count, double width_m, double max_diameter_m, double spacing_factor) {
  const Lattice l = lattice_for(width_m, max_diameter_m, spacing_factor);
  if (l.per_row < 2) return -1;
  long rows = 0;
  while (sites_in_rows(l, rows) < count) ++rows;
  return rows;
}

PlacedGrains placed_grains(const std::vector<Real>& position_m, const std::vector<Real>& diameter_m) {
  PlacedGrains g;
  for (std::size_t i = 0; i < diameter_m.size(); ++i) {
    g.x_m.push_back(position_m[2 * i]);
    g.y_m.push_back(position_m[2 * i + 1]);
    g.diameter_m.push_back(diameter_m[i]);
  }
  return g;
}

GrainRows grain_rows(const PlacedGrains& grains) {
  GrainRows rows;
  for (std::size_t i = 0; i < grains.diameter_m.size(); ++i) {
    rows.position_m.push_back(Real(grains.x_m[i]));
    rows.position_m.push_back(Real(grains.y_m[i]));
    rows.diameter_m.push_back(Real(grains.diameter_m[i]));
  }
  return rows;
}

PlacedGrains place_grains_on_lattice(const PlacementRequest& r, std::mt19937_64& rng) {
  const double max_d = r.mean_diameter_m * (1.0 + r.polydispersity);
  const Lattice l = lattice_for(r.width_m, max_d, r.spacing_factor);
  const long rows = lattice_rows_needed(r.count, r.width_m, max_d, r.spacing_factor);
  if (rows < 0 || l.spacing_m + (rows - 1) * l.row_height_m > r.height_m)
    throw std::invalid_argument(std::to_string(r.count) + " grains of up to " + std::to_string(max_d * 1e6) +
                                " um do not fit in a " + std::to_string(r.width_m * 1e3) + " mm x " +
                                std::to_string(r.height_m * 1e3) + " mm cell");

  PlacedGrains g;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (long i = 0; i < r.count; ++i)
    g.diameter_m.push_back(r.mean_diameter_m * (1.0 + r.polydispersity * (2.0 * unit(rng) - 1.0)));

  // Centre the lattice horizontally so both side walls have the same margin.
  const double row_span = (l.per_row - 1) * l.spacing_m;
  const double x0 = 0.5 * (r.width_m - row_span);
  long placed = 0;
  for (long row = 0; placed < r.count; ++row) {
    const bool shifted = row % 2 == 1;
    const long sites = shifted ? l.per_row - 1 : l.per_row;
    const double y = r.height_m - 0.5 * l.spacing_m - row * l.row_height_m;
    for (long s = 0; s < sites && placed < r.count; ++s, ++placed) {
      const double free = 0.5 * (l.spacing_m - g.diameter_m[placed]);
      g.x_m.push_back(x0 + (s + (shifted ? 0.5 : 0.0)) * l.spacing_m + free * (unit(rng) - 0.5));
      g.y_m.push_back(y + free * (unit(rng) - 0.5) * 0.5);
    }
  }
  return g;
}

}  // namespace grt
