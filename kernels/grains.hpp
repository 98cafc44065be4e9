#pragma once
// Grain state on a memory space: structure of arrays, one entry per grain. 2D disks treated
// as spheres for volume and mass (DESIGN.md §1): V = π d³/6, m = ρ_s V.

#include <Kokkos_Core.hpp>

#include <string>

#include "kernels/types/precision.hpp"

namespace grt {

template <class MemorySpace>
struct Grains {
  using Vector = Kokkos::View<Real* [2], MemorySpace>;
  using Scalar = Kokkos::View<Real*, MemorySpace>;

  Vector position_m;    ///< (x, y) of the centre
  Vector velocity_mps;  ///< (vx, vy)
  /// ω, counter-clockwise (rad/s); moment of inertia m d²/8 (kernels/contact_friction.hpp).
  /// Only the frictional contact solve changes it.
  Scalar angular_velocity_radps;
  Scalar diameter_m;
  Scalar volume_m3;        ///< π d³ / 6
  Scalar inv_mass_per_kg;  ///< 1 / (ρ_s V)

  Grains() = default;
  explicit Grains(std::size_t n, const std::string& label = "grains")
      : position_m(label + "_position", n),
        velocity_mps(label + "_velocity", n),
        angular_velocity_radps(label + "_angular_velocity", n),
        diameter_m(label + "_diameter", n),
        volume_m3(label + "_volume", n),
        inv_mass_per_kg(label + "_inv_mass", n) {}

  std::size_t size() const { return position_m.extent(0); }
};

KOKKOS_INLINE_FUNCTION double sphere_volume_m3(double diameter_m) {
  return 3.14159265358979323846 / 6.0 * diameter_m * diameter_m * diameter_m;
}

/// volume = π d³/6 and inverse mass 1/(ρ_s V) from the diameters.
template <class ExecSpace>
void set_mass_properties(const Grains<typename ExecSpace::memory_space>& grains, double density_kgpm3) {
  const auto d = grains.diameter_m;
  const auto volume = grains.volume_m3;
  const auto inv_mass = grains.inv_mass_per_kg;
  Kokkos::parallel_for(
      "grt::set_mass_properties", Kokkos::RangePolicy<ExecSpace>(0, grains.size()), KOKKOS_LAMBDA(const int i) {
        const double v = sphere_volume_m3(d(i));
        volume(i) = Real(v);
        inv_mass(i) = Real(1.0 / (density_kgpm3 * v));
      });
}

}  // namespace grt
