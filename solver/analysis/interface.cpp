#include "solver/analysis/interface.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace grt {

ColumnInterface find_column_interface(const AnalysisField& rho, int column, double threshold) {
  // The lid row is passed over (docs/analysis.md, "Interface y(x)"): a packing pressed against
  // the lid fills its half control area and can leave the row below it just under the threshold.
  int j = std::max(rho.ny - 2, 0);
  while (j >= 0 && rho.at(j, column) < threshold) --j;  // the dilute layer above the packing
  if (j < 0) return {rho.height_m(), ColumnInterfaceKind::no_grains};
  while (j > 0 && rho.at(j - 1, column) >= threshold) --j;  // down through the packing
  if (j == 0) return {0.0, ColumnInterfaceKind::dense_to_bottom};
  // rho(j) ≥ threshold > rho(j − 1): the fraction lies in (0, 1], so the interface lies in
  // (y_{j−1}, y_j]; a node exactly at the threshold counts as dense.
  const double above = rho.at(j, column), below = rho.at(j - 1, column);
  const double fraction = (threshold - below) / (above - below);
  return {rho.y_m(j - 1) + fraction * rho.dy_m, ColumnInterfaceKind::crossing};
}

InterfaceProfile find_interface(const AnalysisField& solid_fraction, double threshold) {
  solid_fraction.validate();
  if (!std::isfinite(threshold)) throw std::invalid_argument("interface threshold must be finite");
  InterfaceProfile profile;
  profile.height_m.reserve(solid_fraction.nx);
  profile.kind.reserve(solid_fraction.nx);
  for (int i = 0; i < solid_fraction.nx; ++i) {
    const ColumnInterface c = find_column_interface(solid_fraction, i, threshold);
    profile.height_m.push_back(c.height_m);
    profile.kind.push_back(c.kind);
  }
  return profile;
}

}  // namespace grt
