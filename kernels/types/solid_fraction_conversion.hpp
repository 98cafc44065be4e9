#pragma once
// How the 2D model turns grains into a solid fraction (DESIGN.md §1). Shared by the smoothing
// kernel and the scene description, so it lives apart from both and needs no Kokkos.

namespace grt {

/// The grains are spheres for volume and mass in a 2D model.
enum class SolidFractionConversion {
  /// ρ_n = Σ_i w_in V_i / (A_n · d̄): spheres in a layer one mean diameter d̄ thick. The default:
  /// close-packed disks give ρ ≈ 0.6, a realistic 3D packing.
  monolayer_of_spheres,
  /// ρ_n = Σ_i w_in (π d_i² / 4) / A_n: the plain 2D area fraction of the disks.
  area,
};

}  // namespace grt
