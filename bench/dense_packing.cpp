#include "dense_packing.hpp"

#include <cmath>
#include <random>

#include "kernels/kokkos_compat.hpp"
#include "solver/model/grain_placement.hpp"

namespace grt::bench {
namespace {

Packing to_device(const PlacedGrains& placed, double width_m, double height_m) {
  const std::size_t n = placed.x_m.size();
  Packing p;
  p.grains = Grains<Space::memory_space>(n, "bench_grains");
  p.width_m = width_m;
  p.height_m = height_m;
  auto pos = Kokkos::create_mirror_view(p.grains.position_m);
  auto dia = Kokkos::create_mirror_view(p.grains.diameter_m);
  auto vol = Kokkos::create_mirror_view(p.grains.volume_m3);
  auto inv = Kokkos::create_mirror_view(p.grains.inv_mass_per_kg);
  double area_m2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = placed.diameter_m[i];
    pos(i, 0) = Real(placed.x_m[i]);
    pos(i, 1) = Real(placed.y_m[i]);
    dia(i) = Real(d);
    vol(i) = Real(pi * d * d * d / 6.0);
    inv(i) = Real(1.0 / (bench_density_kg_m3 * pi * d * d * d / 6.0));
    area_m2 += 0.25 * pi * d * d;
    p.largest_diameter_m = d > p.largest_diameter_m ? d : p.largest_diameter_m;
  }
  Kokkos::deep_copy(p.grains.position_m, pos);
  Kokkos::deep_copy(p.grains.diameter_m, dia);
  Kokkos::deep_copy(p.grains.volume_m3, vol);
  Kokkos::deep_copy(p.grains.inv_mass_per_kg, inv);
  p.area_fraction = area_m2 / (width_m * height_m);
  return p;
}

/// Makes the cell just tall enough for the lattice rows, plus `free_below_m`, and places.
PlacedGrains place_in_fitted_height(PlacementRequest& r, double free_below_m) {
  const double largest = r.mean_diameter_m * (1.0 + r.polydispersity);
  const long rows = lattice_rows_needed(r.count, r.width_m, largest, r.spacing_factor);
  const double rows_m = r.spacing_factor * largest * (1.0 + double(rows - 1) * std::sqrt(3.0) / 2.0);
  r.height_m = rows_m * (1.0 + 1e-12) + free_below_m;
  std::mt19937_64 rng(20070727);
  return place_grains_on_lattice(r, rng);
}

}  // namespace

Packing random_dense_packing(long count) {
  PlacementRequest r;
  r.count = count;
  r.mean_diameter_m = bench_diameter_m;
  r.polydispersity = 0.05;
  // A triangular lattice of spacing a holds an area fraction (π d²/4) / (√3 a²/2): 0.8 for
  // a = 1.0647 d; the placement's spacing is relative to the largest diameter.
  const double spacing_m = bench_diameter_m * std::sqrt(pi / (2.0 * std::sqrt(3.0) * 0.8));
  r.spacing_factor = spacing_m / (bench_diameter_m * (1.0 + r.polydispersity));
  r.width_m = std::sqrt(double(count) * 0.25 * pi * bench_diameter_m * bench_diameter_m / 0.8);
  const auto placed = place_in_fitted_height(r, 0.0);
  return to_device(placed, r.width_m, r.height_m);
}

Packing resting_packing(long count) {
  PlacementRequest r;
  r.count = count;
  r.mean_diameter_m = bench_diameter_m;
  r.polydispersity = 1e-5;
  r.spacing_factor = 1.0;
  // Square-ish: per_row·d wide, count/per_row rows of √3/2·d. The width is a hair over per_row
  // spacings, so that the full rows touch both walls without overlapping them.
  const long per_row = std::lround(std::sqrt(double(count) * std::sqrt(3.0) / 2.0));
  r.width_m = double(per_row) * bench_diameter_m * (1.0 + r.polydispersity) * (1.0 + 1e-12);
  const auto placed = place_in_fitted_height(r, 10.0 * bench_diameter_m);
  return to_device(placed, r.width_m, r.height_m);
}

}  // namespace grt::bench
