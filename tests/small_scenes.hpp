#pragma once
// Small scenes for the coupled-simulation tests, and host-side views of a snapshot that the
// physics checks read (masses, mean velocities, pressure extremes).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "solver/model/simulation.hpp"
#include "solver/scene/scene.hpp"

namespace grt::test {

/// A 3 mm x 4 mm cell with 150 grains of 140 um, about 20 grains across and 7 rows deep: a real
/// packing that settles in 20 ms. `extra` overrides are applied after these.
inline Scene small_scene(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"cell.width_m=0.003", "cell.height_m=0.004", "grains.count=150",
                                        "packing.max_time_s=0.02", "time.end_s=0.01"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return default_scene(overrides);
}

/// Mass of every grain of a snapshot (kg): spheres of the grain material, as the simulation has them.
inline std::vector<double> grain_masses_kg(const SimulationSnapshot& s, double density_kg_m3) {
  std::vector<double> m;
  for (const Real d : s.diameter_m) m.push_back(density_kg_m3 * sphere_volume_m3(d));
  return m;
}

/// Mean of velocity component `axis` (0 = x, 1 = y) over the grains (m/s).
inline double mean_velocity_mps(const SimulationSnapshot& s, int axis) {
  const std::size_t n = s.diameter_m.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += s.velocity_mps[2 * i + axis];
  return n > 0 ? sum / double(n) : 0.0;
}

/// Largest |p'| of the snapshot's pressure field (Pa; 0 with the gas off).
inline double max_abs_overpressure_Pa(const SimulationSnapshot& s) {
  double m = 0.0;
  for (const double p : s.overpressure_Pa) m = std::max(m, std::abs(p));
  return m;
}

}  // namespace grt::test
