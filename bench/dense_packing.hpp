#pragma once
// Grain packings for the contact benchmarks, built from the solver's seeded lattice placement
// (solver/grain_placement) and copied to the default execution space.

#include <Kokkos_Core.hpp>

#include "kernels/grains.hpp"

namespace grt::bench {

using Space = Kokkos::DefaultExecutionSpace;

struct Packing {
  Grains<Space::memory_space> grains;
  double width_m = 0.0, height_m = 0.0;
  double largest_diameter_m = 0.0;
  double area_fraction = 0.0;  ///< Σ π d²/4 over W·H
};

inline constexpr double bench_diameter_m = 140e-6;     ///< the paper's polystyrene grains
inline constexpr double bench_density_kg_m3 = 1050.0;  ///< polystyrene

/// A random dense packing of `count` grains: a jittered triangular lattice, diameters within
/// ±5 % of 140 µm, in a square-ish box sized for a solid area fraction of about 0.8. Grains are
/// numbered lattice row by lattice row, as they would be after a reordering by cell.
Packing random_dense_packing(long count);

/// A packing at rest against the top wall: lattice spacing equal to the largest diameter,
/// polydispersity 1e-5 (gaps of at most ~3e-9 m), rows touching both side walls alternating with
/// rows in their grooves, square-ish, and 10 diameters of free space below. Under gravity
/// towards the top wall it is a settled packing, like the solver's initial state.
Packing resting_packing(long count);

}  // namespace grt::bench
